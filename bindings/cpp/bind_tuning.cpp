// mvp_gnc._core.tuning: model identification from logs (mvp/tuning/identification.hpp).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "mvp/tuning/identification.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

std::vector<Dof> dof_names(const std::vector<std::string>& names, const std::string& path) {
  std::vector<Dof> out;
  for (const auto& n : names) out.push_back(dof_from_string(n, path));
  return out;
}

std::vector<std::string> names_of(const std::vector<Dof>& dofs) {
  std::vector<std::string> out;
  for (Dof d : dofs) out.emplace_back(to_string(d));
  return out;
}

}  // namespace

void bind_tuning(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "tuning", "Model identification from logs with Ceres (use mvp_gnc.tuning).");

  py::class_<IdentificationData>(m, "IdentificationData", R"doc(
Uniformly sampled log data for identify_model: N samples of period dt_s. pose (N, 6) x y z roll
pitch yaw (NED, ZYX Euler; m, rad); velocity (N, 6) body u v w p q r (FRD; m/s, rad/s); wrench (N, 6)
commanded body wrench X Y Z K M N (N, N m); segments: [begin, end) sample ranges to fit.
)doc")
      .def(py::init<>())
      .def_readwrite("dt_s", &IdentificationData::dt_s)
      .def_readwrite("pose", &IdentificationData::pose)
      .def_readwrite("velocity", &IdentificationData::velocity)
      .def_readwrite("wrench", &IdentificationData::wrench)
      .def_readwrite("segments", &IdentificationData::segments);

  py::class_<IdentificationOptions>(m, "IdentificationOptions", "Settings of identify_model().")
      .def(py::init<>())
      .def_property(
          "dofs", [](const IdentificationOptions& o) { return names_of(o.dofs); },
          [](IdentificationOptions& o, const std::vector<std::string>& n) { o.dofs = dof_names(n, "dofs"); },
          "Velocity DOFs identified together (1 to 3 of u v w p q r; aliases accepted).")
      .def_readwrite("fit_inertia", &IdentificationOptions::fit_inertia)
      .def_readwrite("fit_linear_damping", &IdentificationOptions::fit_linear_damping)
      .def_readwrite("fit_quadratic_damping", &IdentificationOptions::fit_quadratic_damping)
      .def_readwrite("fit_bias", &IdentificationOptions::fit_bias,
                     "Fit a constant wrench bias per DOF (net buoyancy, trim).")
      .def_readwrite("fit_lag", &IdentificationOptions::fit_lag)
      .def_readwrite("fit_delay", &IdentificationOptions::fit_delay)
      .def_readwrite("lag_s", &IdentificationOptions::lag_s, "Initial (or fixed) thruster lag T, s.")
      .def_readwrite("delay_s", &IdentificationOptions::delay_s, "Initial (or fixed) input delay, s.")
      .def_readwrite("min_lag_s", &IdentificationOptions::min_lag_s)
      .def_readwrite("max_lag_s", &IdentificationOptions::max_lag_s)
      .def_readwrite("max_delay_s", &IdentificationOptions::max_delay_s)
      .def_readwrite("shoot_s", &IdentificationOptions::shoot_s, "Multiple-shooting interval, s.")
      .def_readwrite("substep_s", &IdentificationOptions::substep_s, "Largest RK4 step, s.")
      .def_readwrite("continuity_weight", &IdentificationOptions::continuity_weight)
      .def_readwrite("loss", &IdentificationOptions::loss, "mvp_gnc.calibration.RobustLoss.")
      .def_readwrite("loss_scale", &IdentificationOptions::loss_scale, "Units of the noise sigma.")
      .def_readwrite("max_iterations", &IdentificationOptions::max_iterations)
      .def_readwrite("correlation_threshold", &IdentificationOptions::correlation_threshold);

  py::class_<IdentifiedModel>(m, "IdentifiedModel", R"doc(
Identified parameters per DOF of `dofs`: inertia M_ii = m_RB + m_A (kg, kg m^2), linear_damping,
quadratic_damping (positive magnitudes), bias (N, N m); shared lag_s and delay_s (s).
)doc")
      .def(py::init<>())
      .def_property(
          "dofs", [](const IdentifiedModel& o) { return names_of(o.dofs); },
          [](IdentifiedModel& o, const std::vector<std::string>& n) { o.dofs = dof_names(n, "dofs"); })
      .def_readwrite("inertia", &IdentifiedModel::inertia)
      .def_readwrite("linear_damping", &IdentifiedModel::linear_damping)
      .def_readwrite("quadratic_damping", &IdentifiedModel::quadratic_damping)
      .def_readwrite("bias", &IdentifiedModel::bias)
      .def_readwrite("lag_s", &IdentifiedModel::lag_s)
      .def_readwrite("delay_s", &IdentifiedModel::delay_s);

  py::class_<IdentificationResult>(m, "IdentificationResult", "What identify_model() found.")
      .def_readonly("model", &IdentificationResult::model)
      .def_readonly("names", &IdentificationResult::names, "Parameter names (M_u, Dl_u, Dq_u, b_u, ..., lag_s, delay_s).")
      .def_readonly("values", &IdentificationResult::values)
      .def_readonly("sigma", &IdentificationResult::sigma, "1 sigma; nan where held fixed or undetermined.")
      .def_readonly("correlation", &IdentificationResult::correlation)
      .def_readonly("covariance_ok", &IdentificationResult::covariance_ok)
      .def_readonly("not_separable", &IdentificationResult::not_separable)
      .def_readonly("noise_std", &IdentificationResult::noise_std, "Noise level per DOF used to weight the fit.")
      .def_readonly("rms_normalised", &IdentificationResult::rms_normalised)
      .def_readonly("residuals", &IdentificationResult::residuals)
      .def_readonly("iterations", &IdentificationResult::iterations)
      .def_readonly("termination", &IdentificationResult::termination);

  m.def(
      "identify_model",
      [](const Vehicle& v, const IdentificationData& d, const IdentificationOptions& o) {
        py::gil_scoped_release release;
        return identify_model(v, d, o);
      },
      py::arg("vehicle"), py::arg("data"), py::arg("options"),
      "Fit the simulator's model of options.dofs to the data, starting from the vehicle's values "
      "(mvp/tuning/identification.hpp). Raises ValueError naming the field on bad input.");
  m.def("simulate_model", &simulate_model, py::arg("vehicle"), py::arg("data"), py::arg("model"),
        py::arg("begin"), py::arg("end"), py::arg("substep_s") = 0.025,
        "Open-loop prediction of the model's DOFs over samples [begin, end), from the measured "
        "velocity at begin: shape (end - begin, len(model.dofs)).");
  m.def("apply_model", &apply_model, py::arg("vehicle"), py::arg("model"),
        "A copy of the vehicle with the model's DOFs' added mass (M_ii - M_RB,ii), linear and "
        "quadratic damping diagonal terms replaced.");
  m.def("model_acceleration", &model_acceleration, py::arg("vehicle"), py::arg("model"),
        py::arg("velocity"), py::arg("pose"), py::arg("wrench"),
        "The model's acceleration of its DOFs at one state (velocity (6,), pose (6,), lagged "
        "wrench (6,)).");
}
