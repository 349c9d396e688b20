#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/gil_safe_call_once.h>
#include <pybind11/stl.h>

#include "mvp/core/dof.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/numerics.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/core/status.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

// The Python class mvp_gnc.ConfigError, kept safely across interpreter shutdown.
PYBIND11_CONSTINIT py::gil_safe_call_once_and_store<py::object> g_config_error;

Eigen::Vector4d wxyz(const Quaternion& q) { return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()); }

}  // namespace

void bind_core(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "core", "Core: DOF names and parsing, rotations (ZYX Euler, quaternions), statuses, "
      "configuration errors.");
  py::class_<ConfigIssue>(m, "ConfigIssue",
                          "One configuration error or warning: `path = value: expected`.")
      .def(py::init<std::string, std::string, std::string>(), py::arg("path"), py::arg("value"),
           py::arg("expected"))
      .def_readonly("path", &ConfigIssue::path, "Where, e.g. `thrusters[2].limits_N.max`.")
      .def_readonly("value", &ConfigIssue::value, "What came, as written.")
      .def_readonly("expected", &ConfigIssue::expected, "What was expected.")
      .def("__str__", &ConfigIssue::to_string)
      .def("__repr__", [](const ConfigIssue& i) { return "ConfigIssue(" + i.to_string() + ")"; })
      .def("__eq__", &ConfigIssue::operator==);

  // ConfigError(ValueError): carries every issue in `.issues`.
  g_config_error.call_once_and_store_result([&m]() -> py::object {
    py::exception<ConfigError> error(m, "ConfigError", PyExc_ValueError);
    error.doc() =
        "A configuration that violates the schema (a ValueError). str() lists every violation, "
        "one per line, in the form `path = value: expected`; `.issues` holds them as ConfigIssue "
        "objects.";
    return std::move(error);
  });
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      const py::object& type = g_config_error.get_stored();
      py::object err = type(e.what());
      err.attr("issues") = py::cast(e.issues());
      PyErr_SetObject(type.ptr(), err.ptr());
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::enum_<Status>(m, "Status", "Runtime outcome shared by every module.")
      .value("ok", Status::ok, "as requested")
      .value("saturated", Status::saturated, "the best within the limits")
      .value("fallback", Status::fallback, "no usable solution or bad input: a safe output")
      .value("rejected", Status::rejected, "a measurement that was not used")
      .def("__str__", [](Status s) { return std::string(to_string(s)); });

  py::enum_<Dof> dof(m, "Dof", "The 12 DOFs in MVP's order: x y z roll pitch yaw u v w p q r.");
  for (Dof d : kAllDofs) dof.value(to_string(d), d);
  dof.def("__str__", [](Dof d) { return std::string(to_string(d)); });
  dof.def_property_readonly("is_angle", [](Dof d) { return is_angle(d); },
                            "roll, pitch or yaw (errors wrap at ±π)");
  dof.def_property_readonly("is_world", [](Dof d) { return is_world(d); },
                            "x .. yaw, world (NED) frame; else a body (FRD) velocity");
  m.attr("DOF_NAMES") = [] {
    py::list names;
    for (Dof d : kAllDofs) names.append(to_string(d));
    return py::tuple(names);
  }();
  m.def("parse_dof", [](const std::string& name) { return dof_from_string(name, "dof"); },
        py::arg("name"), R"doc(The DOF of a name.

Parameters
----------
name : str
    Canonical (x y z roll pitch yaw u v w p q r) or an alias (surge=u, sway=v, heave=w, depth=z,
    heading=yaw).

Returns
-------
Dof
    ValueError, listing the names, otherwise.
)doc");

  m.def("rotation_from_euler",
        [](const py::object& rpy) { return rotation_from_euler(py_args::vector<3>(rpy, "rpy")); },
        py::arg("rpy"), R"doc(Rotation matrix of ZYX Euler angles.

Parameters
----------
rpy : array_like, shape (3,)
    Roll, pitch, yaw, rad.

Returns
-------
numpy.ndarray, shape (3, 3)
    R = Rz(yaw)·Ry(pitch)·Rx(roll): rotates body (FRD) vectors into the world (NED) frame.
)doc");
  m.def("quaternion_from_euler",
        [](const py::object& rpy) {
          return wxyz(quaternion_from_euler(py_args::vector<3>(rpy, "rpy")));
        },
        py::arg("rpy"), R"doc(Quaternion of ZYX Euler angles.

Parameters
----------
rpy : array_like, shape (3,)
    Roll, pitch, yaw, rad.

Returns
-------
numpy.ndarray, shape (4,)
    Unit quaternion (w, x, y, z) of R(rpy) (body to world).
)doc");
  m.def("euler_from_rotation",
        [](const py::object& r) { return euler_from_rotation(py_args::matrix<3, 3>(r, "rotation")); },
        py::arg("rotation"), R"doc(ZYX Euler angles of a rotation matrix.

Parameters
----------
rotation : array_like, shape (3, 3)
    Body-to-world rotation.

Returns
-------
numpy.ndarray, shape (3,)
    Roll, pitch, yaw, rad; pitch in [-π/2, π/2]; at gimbal lock roll = 0.
)doc");
  m.def("euler_from_quaternion",
        [](const py::object& q) {
          const Eigen::Vector4d v = py_args::vector<4>(q, "quaternion_wxyz");
          if (v.norm() < 1e-12) throw InputError("quaternion_wxyz", "0", "must be non-zero");
          return euler_from_quaternion(Quaternion(v[0], v[1], v[2], v[3]));
        },
        py::arg("quaternion_wxyz"), R"doc(ZYX Euler angles of a quaternion.

Parameters
----------
quaternion_wxyz : array_like, shape (4,)
    (w, x, y, z), non-zero (normalised here), body to world.

Returns
-------
numpy.ndarray, shape (3,)
    Roll, pitch, yaw, rad.
)doc");
  m.def("euler_rate_matrix",
        [](const py::object& rpy, double min_cos_pitch) {
          bool clamped = false;
          Matrix3 t = euler_rate_matrix(py_args::vector<3>(rpy, "rpy"), min_cos_pitch, &clamped);
          return py::make_tuple(t, clamped);
        },
        py::arg("rpy"), py::arg("min_cos_pitch") = kMinCosPitch,
        R"doc(Euler-rate matrix T(Θ) (Fossen Eq. 2.41), Θ̇ = T·(p, q, r); the paper's J in Eq. 1.

Parameters
----------
rpy : array_like, shape (3,)
    Roll, pitch, yaw, rad.
min_cos_pitch : float
    |cos pitch| is kept at least this, so that T stays finite near ±90° pitch.

Returns
-------
tuple of (numpy.ndarray, bool)
    T, shape (3, 3), and whether the pitch guard acted.
)doc");
  m.attr("MIN_COS_PITCH") = kMinCosPitch;
  m.def("wrap_angle", py::vectorize(&wrap_angle), py::arg("angle"), R"doc(Wrap angles.

Parameters
----------
angle : float or array_like
    Angle(s), rad.

Returns
-------
float or numpy.ndarray
    The same angle(s) in (-π, π].
)doc");
  m.def("chi_square_quantile", &chi_square_quantile, py::arg("dof"), py::arg("probability"),
        R"doc(Quantile of the χ² distribution.

Parameters
----------
dof : int
    Degrees of freedom, 1, 2 or 3.
probability : float
    In (0, 1).

Returns
-------
float
    x with P(χ²_dof ≤ x) = probability.
)doc");
}
