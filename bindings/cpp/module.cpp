// mvp_gnc._core: the C++ core exposed to Python. One bind_<module>.cpp per C++ module, each binding
// into the submodule _core.<module> (the constant-velocity filter into navigation, beside the EKF),
// so that the stubs split the same way; __version__ and the HAVE_* flags stay at the root. The
// calls keep their order: a default argument's value must have its type bound already.
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bind_core(py::module_& m);
void bind_actuators(py::module_& m);
void bind_config(py::module_& m);
void bind_allocation(py::module_& m);
void bind_control(py::module_& m);
void bind_simulation(py::module_& m);
void bind_guidance(py::module_& m);
void bind_runtime(py::module_& m);
void bind_constant_velocity(py::module_& m);
void bind_navigation(py::module_& m);
#ifdef MVP_HAVE_CALIBRATION
void bind_calibration(py::module_& m);
#endif
#ifdef MVP_HAVE_TUNING
void bind_tuning(py::module_& m);
#endif
#ifdef MVP_HAVE_REFERENCE
void bind_reference(py::module_& m);
#endif
#ifdef MVP_HAVE_IMAGING
void bind_imaging(py::module_& m);
#endif

PYBIND11_MODULE(_core, m) {
  m.doc() = "mvp-gnc C++ core (use the mvp_gnc package, which re-exports it).";
  m.attr("__version__") = MVP_VERSION;
  bind_core(m);
  bind_actuators(m);
  bind_config(m);
  bind_allocation(m);
  bind_control(m);
  bind_simulation(m);
  bind_guidance(m);
  bind_runtime(m);
  bind_constant_velocity(m);
  bind_navigation(m);
#ifdef MVP_HAVE_CALIBRATION
  bind_calibration(m);
  m.attr("HAVE_CALIBRATION") = true;
#else
  m.attr("HAVE_CALIBRATION") = false;
#endif
#ifdef MVP_HAVE_TUNING
  bind_tuning(m);
  m.attr("HAVE_TUNING") = true;
#else
  m.attr("HAVE_TUNING") = false;
#endif
#ifdef MVP_HAVE_REFERENCE
  bind_reference(m);
  m.attr("HAVE_REFERENCE") = true;
#else
  m.attr("HAVE_REFERENCE") = false;
#endif
#ifdef MVP_HAVE_IMAGING
  bind_imaging(m);
  m.attr("HAVE_IMAGING") = true;
#else
  m.attr("HAVE_IMAGING") = false;
#endif
}
