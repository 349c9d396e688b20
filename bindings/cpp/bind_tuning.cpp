// mvp_gnc._core.tuning: model identification from logs (mvp/tuning/identification.hpp).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "mvp/tuning/identification.hpp"
#ifdef MVP_HAVE_AUTOTUNE
#include <pybind11/functional.h>

#include "mvp/tuning/autotune.hpp"
#include "numpy_args.hpp"
#endif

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

#ifdef MVP_HAVE_AUTOTUNE
// (n, 3) p i d per DOF of the mode (DOF order) -> the mode with those gains (limits kept).
ControlMode mode_with(const Vehicle& v, const std::string& mode, const py::handle& gains) {
  const ControlMode* m = v.find_mode(mode);
  if (m == nullptr) {
    std::string names;
    for (const auto& c : v.control_modes) names += (names.empty() ? "" : ", ") + c.name;
    throw InputError("mode", mode, "expected a control mode of vehicle " + v.name + " (defined: " +
                                       (names.empty() ? "none" : names) + ")");
  }
  const auto dofs = m->dofs.to_vector();
  auto a = py_args::as_array(gains, "gains");
  if (a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(dofs.size()) || a.shape(1) != 3)
    throw InputError("gains", "shape " + py_args::shape_text(a),
                     "expected shape (" + std::to_string(dofs.size()) + ", 3): p i d per DOF of " +
                         m->dofs.to_string());
  ControlMode out = *m;
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    PidGains& g = out.gains[static_cast<std::size_t>(index(dofs[k]))];
    const double pid[3] = {a.at(static_cast<py::ssize_t>(k), 0), a.at(static_cast<py::ssize_t>(k), 1),
                           a.at(static_cast<py::ssize_t>(k), 2)};
    for (int j = 0; j < 3; ++j)
      if (!(pid[j] >= 0.0) || !std::isfinite(pid[j]))
        throw InputError("gains[" + std::to_string(k) + "][" + std::to_string(j) + "]",
                         format_number(pid[j]), "must be >= 0 and finite");
    g.p = pid[0];
    g.i = pid[1];
    g.d = pid[2];
  }
  return out;
}

py::array_t<double> gains_array(const ControlMode& m) {
  const auto dofs = m.dofs.to_vector();
  py::array_t<double> out({static_cast<py::ssize_t>(dofs.size()), static_cast<py::ssize_t>(3)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    const PidGains& g = m.gain(dofs[k]);
    w(static_cast<py::ssize_t>(k), 0) = g.p;
    w(static_cast<py::ssize_t>(k), 1) = g.i;
    w(static_cast<py::ssize_t>(k), 2) = g.d;
  }
  return out;
}
#endif

}  // namespace

#ifdef MVP_HAVE_AUTOTUNE
namespace {
void bind_autotune(py::module_& m) {
  m.attr("HAVE_AUTOTUNE") = true;
  py::class_<TuningStep>(m, "TuningStep", R"doc(
One step of the tuning set and its bounds: dof (name), step (m, rad, m/s or rad/s), settle_s (2 %
band, s), overshoot_percent (% of the step), sse (steady-state error bound, the DOF's unit),
duration_s (run after the step, s; 0: 1.4 settle_s + 2 s).
)doc")
      .def(py::init([](const std::string& dof, double step, double settle_s, double overshoot_percent,
                       double sse, double duration_s) {
             TuningStep s;
             s.dof = dof_from_string(dof, "dof");
             s.step = step;
             s.settle_s = settle_s;
             s.overshoot_percent = overshoot_percent;
             s.sse = sse;
             s.duration_s = duration_s;
             return s;
           }),
           py::arg("dof"), py::arg("step"), py::arg("settle_s") = 30.0, py::arg("overshoot_percent") = 10.0,
           py::arg("sse") = 0.01, py::arg("duration_s") = 0.0)
      .def_property("dof", [](const TuningStep& s) { return std::string(to_string(s.dof)); },
                    [](TuningStep& s, const std::string& n) { s.dof = dof_from_string(n, "dof"); })
      .def_readwrite("step", &TuningStep::step)
      .def_readwrite("settle_s", &TuningStep::settle_s)
      .def_readwrite("overshoot_percent", &TuningStep::overshoot_percent)
      .def_readwrite("sse", &TuningStep::sse)
      .def_readwrite("duration_s", &TuningStep::duration_s)
      .def("__repr__", [](const TuningStep& s) {
        return std::string("TuningStep(") + to_string(s.dof) + ", " + format_number(s.step) +
               ", settle_s=" + format_number(s.settle_s) + ", overshoot_percent=" +
               format_number(s.overshoot_percent) + ", sse=" + format_number(s.sse) + ")";
      });

  py::enum_<TuningAlgorithm>(m, "TuningAlgorithm", "NLopt algorithm of tune_mode().")
      .value("cobyla", TuningAlgorithm::cobyla, "LN_COBYLA: the constraints taken directly")
      .value("auglag_bobyqa", TuningAlgorithm::auglag_bobyqa, "AUGLAG around LN_BOBYQA");

  py::class_<TuningOptions>(m, "TuningOptions", R"doc(
Settings of tune_mode() and TuningObjective (mvp/tuning/autotune.hpp). Spreads are relative
half-widths of the robustness corners per velocity DOF u v w p q r, arrays of shape (6,).
)doc")
      .def(py::init<>())
      .def_readwrite("mode", &TuningOptions::mode)
      .def_readwrite("steps", &TuningOptions::steps, "list[TuningStep]; empty: default_tuning_steps().")
      .def_readwrite("settle_s", &TuningOptions::settle_s, "Settling bound of the default steps, s.")
      .def_property("current_ned_m_s", [](const TuningOptions& o) { return o.current_ned_m_s; },
                    [](TuningOptions& o, const py::object& v) {
                      o.current_ned_m_s = py_args::vector<3>(v, "current_ned_m_s");
                    }, "Disturbance current, NED, m/s, shape (3,).")
      .def_readwrite("current_duration_s", &TuningOptions::current_duration_s, "s (0: no disturbance run).")
      .def_readwrite("held_position_m", &TuningOptions::held_position_m)
      .def_readwrite("held_angle_rad", &TuningOptions::held_angle_rad)
      .def_readwrite("corners", &TuningOptions::corners, "Fly the four robustness corners too.")
      .def_property("spread_inertia", [](const TuningOptions& o) { return o.spread.inertia; },
                    [](TuningOptions& o, const py::object& v) { o.spread.inertia = py_args::vector<6>(v, "spread_inertia"); })
      .def_property("spread_linear_damping", [](const TuningOptions& o) { return o.spread.linear_damping; },
                    [](TuningOptions& o, const py::object& v) {
                      o.spread.linear_damping = py_args::vector<6>(v, "spread_linear_damping");
                    })
      .def_property("spread_quadratic_damping", [](const TuningOptions& o) { return o.spread.quadratic_damping; },
                    [](TuningOptions& o, const py::object& v) {
                      o.spread.quadratic_damping = py_args::vector<6>(v, "spread_quadratic_damping");
                    })
      .def_readwrite("effort_weight", &TuningOptions::effort_weight)
      .def_readwrite("itae_ratio", &TuningOptions::itae_ratio,
                     "Per step and model, ITAE <= itae_ratio x the config gains' (tune_mode; 0: no such constraint).")
      .def_readwrite("control_rate_Hz", &TuningOptions::control_rate_Hz)
      .def_readwrite("physics_rate_Hz", &TuningOptions::physics_rate_Hz)
      .def_readwrite("thruster_time_constant_s", &TuningOptions::thruster_time_constant_s)
      .def_readwrite("step_time_s", &TuningOptions::step_time_s)
      .def_readwrite("threads", &TuningOptions::threads)
      .def_readwrite("algorithm", &TuningOptions::algorithm)
      .def_readwrite("dof_evaluations", &TuningOptions::dof_evaluations,
                     "Stage 1 budget per DOF (its gains alone on its step and the disturbance).")
      .def_readwrite("max_evaluations", &TuningOptions::max_evaluations,
                     "Stage 2 budget (every gain on every scenario; 0: no joint stage).")
      .def_readwrite("dof_initial_step", &TuningOptions::dof_initial_step, "Stage 1's NLopt initial step in ln(gain).")
      .def_readwrite("initial_step", &TuningOptions::initial_step, "Stage 2's NLopt initial step in ln(gain).")
      .def_readwrite("gain_range", &TuningOptions::gain_range)
      .def_readwrite("gain_floor", &TuningOptions::gain_floor)
      .def_readwrite("xtol_rel", &TuningOptions::xtol_rel);

  py::class_<ScenarioFigures>(m, "ScenarioFigures", R"doc(
Figures of one run: itae (s^2, error over the step), overshoot_percent, settling_time_s (nan: never),
steady_state_error (the DOF's unit), effort_s, max_held_deviation (disturbance, per bound),
max_thrust_N; corner 0 nominal, 1..4 M+D-, M-D+, M+D+, M-D-.
)doc")
      .def_readonly("name", &ScenarioFigures::name)
      .def_property_readonly("dof", [](const ScenarioFigures& f) { return std::string(to_string(f.dof)); })
      .def_readonly("corner", &ScenarioFigures::corner)
      .def_readonly("disturbance", &ScenarioFigures::disturbance)
      .def_readonly("itae", &ScenarioFigures::itae)
      .def_readonly("overshoot_percent", &ScenarioFigures::overshoot_percent)
      .def_readonly("settling_time_s", &ScenarioFigures::settling_time_s)
      .def_readonly("steady_state_error", &ScenarioFigures::steady_state_error)
      .def_readonly("effort_s", &ScenarioFigures::effort_s)
      .def_readonly("max_held_deviation", &ScenarioFigures::max_held_deviation)
      .def_readonly("max_thrust_N", &ScenarioFigures::max_thrust_N)
      .def_readonly("met", &ScenarioFigures::met);

  py::class_<TuningEvaluation>(m, "TuningEvaluation", R"doc(
Judgement of a set of gains: objective (mean over the models of sum ITAE + effort_weight effort),
constraints (figure / bound - 1 per step: overshoot, settling, sse; then held; then per step ITAE /
(itae_ratio x the reference's) - 1, -1 without a reference), max_violation, met (the bounds),
runs (list[ScenarioFigures]), itae_nominal (per mode DOF, s^2; nan: not stepped).
)doc")
      .def_readonly("objective", &TuningEvaluation::objective)
      .def_readonly("constraints", &TuningEvaluation::constraints)
      .def_readonly("max_violation", &TuningEvaluation::max_violation)
      .def_readonly("met", &TuningEvaluation::met)
      .def_readonly("runs", &TuningEvaluation::runs)
      .def_readonly("itae_nominal", &TuningEvaluation::itae_nominal);

  py::class_<TuningResult>(m, "TuningResult", R"doc(
What tune_mode() found: initial (config), simc and tuned ControlMode with their evaluations;
evaluations (objective evaluations; stage 1's fly one DOF's step and the disturbance),
full_evaluations (of which on every scenario), simulations (runs flown), reused (runs taken from
those flown already: each (gains, model, run) is flown once), seconds (wall), algorithm,
termination, start ("config" or "simc"), history (objective per evaluation).
)doc")
      .def_readonly("mode", &TuningResult::mode)
      .def_property_readonly("dofs", [](const TuningResult& r) { return names_of(r.dofs); })
      .def_readonly("steps", &TuningResult::steps)
      .def_readonly("initial", &TuningResult::initial)
      .def_readonly("simc", &TuningResult::simc)
      .def_readonly("tuned", &TuningResult::tuned)
      .def_readonly("start", &TuningResult::start)
      .def_readonly("initial_eval", &TuningResult::initial_eval)
      .def_readonly("simc_eval", &TuningResult::simc_eval)
      .def_readonly("tuned_eval", &TuningResult::tuned_eval)
      .def_readonly("evaluations", &TuningResult::evaluations)
      .def_readonly("full_evaluations", &TuningResult::full_evaluations)
      .def_readonly("simulations", &TuningResult::simulations)
      .def_readonly("reused", &TuningResult::reused)
      .def_readonly("seconds", &TuningResult::seconds)
      .def_readonly("algorithm", &TuningResult::algorithm)
      .def_readonly("termination", &TuningResult::termination)
      .def_readonly("history", &TuningResult::history);

  m.def("default_tuning_steps", &default_tuning_steps, py::arg("vehicle"), py::arg("mode"),
        py::arg("settle_s") = 30.0,
        "One step per DOF of the mode with the control_figures bounds (list[TuningStep]).");
  m.def(
      "corner_vehicle",
      [](const Vehicle& v, const std::string& mode, const TuningOptions& o, int corner,
         const std::vector<std::string>& dofs) {
        DofSet vel;
        if (dofs.empty()) {
          const ControlMode* cm = v.find_mode(mode);
          if (cm == nullptr) throw InputError("mode", mode, "expected a control mode of vehicle " + v.name);
          for (Dof d : cm->dofs.to_vector()) vel.insert(static_cast<Dof>(6 + index(d) % 6));
        } else {
          for (const auto& n : dofs) vel.insert(static_cast<Dof>(6 + index(dof_from_string(n, "dofs")) % 6));
        }
        return corner_vehicle(v, vel, o.spread, corner);
      },
      py::arg("vehicle"), py::arg("mode"), py::arg("options"), py::arg("corner"),
      py::arg("dofs") = std::vector<std::string>{},
      "The vehicle on robustness corner 0 (nominal) .. 4 (M+D-, M-D+, M+D+, M-D-) for the mode's "
      "velocity DOFs (or those of `dofs`, e.g. all six), spreads from options.");
  m.def("available_wrench", &available_wrench, py::arg("vehicle"), py::arg("mode"),
        "Largest wrench the allocator gives on each DOF of the mode, at rest and level: shape (12,), "
        "N or N m (0 outside the mode).");
  m.def(
      "simc_gains",
      [](const Vehicle& v, const std::string& mode, const std::vector<TuningStep>& steps,
         double rate, double lag) { return gains_array(simc_gains(v, mode, steps, rate, lag)); },
      py::arg("vehicle"), py::arg("mode"), py::arg("steps") = std::vector<TuningStep>{},
      py::arg("control_rate_Hz") = kDefaultControlRate_Hz, py::arg("thruster_time_constant_s") = kDefaultThrusterTimeConstant_s,
      "SIMC (Skogestad 2003) p, i, d per DOF of the mode on a first-order-plus-delay fit of the "
      "model: shape (n_dofs, 3).");
  m.def("gains_array", &gains_array, py::arg("mode"),
        "p, i, d per DOF of a ControlMode (DOF order): shape (n_dofs, 3).");
  m.def(
      "with_gains",
      [](const Vehicle& v, const std::string& mode, const py::object& gains) {
        return with_gains(v, mode_with(v, mode, gains));
      },
      py::arg("vehicle"), py::arg("mode"), py::arg("gains"),
      "A copy of the vehicle with the mode's p, i, d replaced by gains (n_dofs, 3) in DOF order.");
  m.def("with_mode", py::overload_cast<const Vehicle&, const ControlMode&>(&with_gains),
        py::arg("vehicle"), py::arg("mode"),
        "A copy of the vehicle with mode.name's gains (p, i, d and limits) replaced by mode's.");
  m.def(
      "evaluate_gains",
      [](const Vehicle& v, const TuningOptions& o, const py::object& gains) {
        const ControlMode g = mode_with(v, o.mode, gains);
        TuningObjective obj(v, o);
        py::gil_scoped_release release;
        return obj.evaluate(g);
      },
      py::arg("vehicle"), py::arg("options"), py::arg("gains"),
      "Fly every scenario of the objective with gains (n_dofs, 3) and judge them (TuningEvaluation).");
  m.def(
      "tune_mode",
      [](const Vehicle& v, const TuningOptions& o, const py::object& progress) {
        TuningProgress cb;
        if (!progress.is_none()) {
          cb = [progress](int i, double f, double viol) {
            py::gil_scoped_acquire acquire;
            progress(i, f, viol);
          };
        }
        py::gil_scoped_release release;
        return tune_mode(v, o, cb);
      },
      py::arg("vehicle"), py::arg("options"), py::arg("progress") = py::none(),
      "Tune the p, i, d of options.mode on the vehicle's model with NLopt; progress(evaluation, "
      "objective, max_violation) after each evaluation. Raises ValueError naming the field on bad "
      "input (unknown mode, a step outside the mode).");
}
}  // namespace
#endif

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
#ifdef MVP_HAVE_AUTOTUNE
  bind_autotune(m);
#endif
}
