// mvp_gnc._core.reference: the Ipopt reference for articulated allocation (offline).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <limits>
#include <string>

#include "mvp/reference/articulated_reference.hpp"
#include "dof_args.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

// (T, 12) array.
Eigen::MatrixXd wrenches_of(const py::object& obj, const std::string& name) {
  auto a = py_args::as_array(obj, name);
  if (a.ndim() != 2 || a.shape(1) != kNumDofs || a.shape(0) < 1) {
    throw InputError(name, "shape " + py_args::shape_text(a), "expected shape (T, 12) with T >= 1");
  }
  Eigen::MatrixXd m(a.shape(0), kNumDofs);
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < kNumDofs; ++j) m(i, j) = a.at(i, j);
  return m;
}

// (3,) → 1 × 3, or (T, 3).
Eigen::MatrixXd attitudes_of(const py::object& obj, Eigen::Index cycles) {
  auto a = py_args::as_array(obj, "attitudes");
  if (a.ndim() == 1 && a.shape(0) == 3) {
    Eigen::MatrixXd m(1, 3);
    for (int j = 0; j < 3; ++j) m(0, j) = a.at(j);
    return m;
  }
  if (a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) != cycles) {
    throw InputError("attitudes", "shape " + py_args::shape_text(a),
                     "expected shape (3,) or (" + std::to_string(cycles) + ", 3)");
  }
  Eigen::MatrixXd m(cycles, 3);
  for (Eigen::Index i = 0; i < cycles; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = a.at(i, j);
  return m;
}

Eigen::VectorXd angles_of(const py::object& obj, int n, const std::string& name) {
  if (obj.is_none()) return {};
  return py_args::dynamic_vector(obj, name, n);
}

py::dict run_dict(const AllocationRun& r) {
  py::dict d;
  d["forces_N"] = r.forces_N;
  d["servo_angles_rad"] = r.servo_angles_rad;
  d["wrench_achieved"] = r.wrench_achieved;
  d["residual"] = r.residual;
  d["weighted_error"] = r.weighted_error;
  d["rms_error"] = r.rms_error;
  d["max_error"] = r.max_error;
  d["max_rate_violation"] = r.max_rate_violation;
  d["max_angle_violation"] = r.max_angle_violation;
  d["max_force_violation"] = r.max_force_violation;
  d["windows"] = r.windows;
  d["unsolved_windows"] = r.unsolved_windows;
  d["iterations"] = r.iterations;
  d["time_s"] = r.time_s;
  return d;
}

// A Python-owned reference that remembers its vehicle (mode names, thruster count).
struct PyReference {
  Vehicle vehicle;
  ArticulatedReference reference;
  PyReference(const Vehicle& v, const ReferenceSettings& s) : vehicle(v), reference(v, s) {}
};

// convex / reference, with errors below `threshold` (the demand met) counted as 0: inf when only the
// reference meets the demand, 1 when both do.
double ratio(double convex, double reference, double threshold) {
  if (reference > threshold) return convex / reference;
  return convex > threshold ? std::numeric_limits<double>::infinity() : 1.0;
}

}  // namespace

void bind_reference(py::module_& parent) {
  py::module_ m = parent.def_submodule("reference", R"doc(
Offline Ipopt reference for articulated-thruster allocation (not for the vehicle loop): the
non-convex problem that the real-time Allocator convexifies — signed thruster forces and servo
angles as variables, the servo rate limit over a receding horizon of a few cycles — and the
comparison that reports what the convex formulation gives up (see
cpp/include/mvp/reference/articulated_reference.hpp).
)doc");

  py::enum_<ReferenceThrust>(m, "ReferenceThrust", "Thrust directions allowed to articulated thrusters.")
      .value("as_configured", ReferenceThrust::as_configured)
      .value("forward_only", ReferenceThrust::forward_only)
      .value("reversible", ReferenceThrust::reversible)
      .def("__str__", [](ReferenceThrust t) { return std::string(to_string(t)); });

  py::class_<ReferenceSettings>(m, "ReferenceSettings", "Settings of the Ipopt reference.")
      .def(py::init([](int horizon, const py::object& thrust, const AllocatorSettings& allocator,
                       bool convex_seed, bool target_seed, int max_iterations, double tolerance,
                       int print_level) {
             ReferenceSettings s;
             s.horizon = horizon;
             s.thrust = py::isinstance<py::str>(thrust)
                            ? reference_thrust_from_string(thrust.cast<std::string>(), "thrust")
                            : thrust.cast<ReferenceThrust>();
             s.allocator = allocator;
             s.convex_seed = convex_seed;
             s.target_seed = target_seed;
             s.max_iterations = max_iterations;
             s.tolerance = tolerance;
             s.print_level = print_level;
             return s;
           }),
           py::arg("horizon") = 4, py::arg("thrust") = "reversible",
           py::arg("allocator") = AllocatorSettings{}, py::arg("convex_seed") = true,
           py::arg("target_seed") = true, py::arg("max_iterations") = 200,
           py::arg("tolerance") = 1e-8, py::arg("print_level") = 0)
      .def_readwrite("horizon", &ReferenceSettings::horizon, "Cycles per window H (>= 1).")
      .def_readwrite("thrust", &ReferenceSettings::thrust)
      .def_readwrite("allocator", &ReferenceSettings::allocator,
                     "W, ε and the convex seed's settings (as the Allocator's).")
      .def_readwrite("convex_seed", &ReferenceSettings::convex_seed)
      .def_readwrite("target_seed", &ReferenceSettings::target_seed)
      .def_readwrite("max_iterations", &ReferenceSettings::max_iterations)
      .def_readwrite("tolerance", &ReferenceSettings::tolerance)
      .def_readwrite("print_level", &ReferenceSettings::print_level);

  py::class_<PyReference>(m, "ArticulatedReference", R"doc(
Receding-horizon Ipopt solution of the articulated allocation problem for a vehicle:
minimise Σ_t ‖W(τ*_t − M(α_t) F_t)‖² + ε‖F_t‖² over signed forces F and servo angles α, with force
limits, angle limits and |α_t − α_{t−1}| ≤ ω δt. W and ε as the Allocator's.
)doc")
      .def(py::init<const Vehicle&, const ReferenceSettings&>(), py::arg("vehicle"),
           py::arg("settings") = ReferenceSettings{})
      .def("run",
           [](PyReference& r, const py::object& wrenches, const py::object& dofs,
              const py::object& attitudes, double dt, const py::object& initial_angles) {
             const Eigen::MatrixXd w = wrenches_of(wrenches, "wrenches");
             const Eigen::MatrixXd a = attitudes_of(attitudes, w.rows());
             const Eigen::VectorXd q =
                 angles_of(initial_angles, r.reference.num_thrusters(), "initial_angles_rad");
             AllocationRun run;
             {
               py::gil_scoped_release release;
               run = r.reference.run(w, py_args::dofs(dofs, &r.vehicle), a, dt, q);
             }
             return run_dict(run);
           },
           py::arg("wrenches"), py::arg("dofs"), py::arg("attitudes") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("dt") = 0.1, py::arg("initial_angles_rad") = py::none(),
           "Receding horizon over T cycles. wrenches: (T, 12) desired wrenches, DOF order (N, N·m); "
           "dofs: a control mode name or DOF names; attitudes: (3,) or (T, 3) rad; dt: control "
           "period, s; initial_angles_rad: (N,) or None (all 0). Returns a dict: forces_N (T, N), "
           "servo_angles_rad (T, N), wrench_achieved (T, 12), residual (T, 12), weighted_error (T,), "
           "rms_error, max_error, max_rate_violation, max_angle_violation, max_force_violation, "
           "windows, unsolved_windows, iterations, time_s.")
      .def("solve_window",
           [](PyReference& r, const py::object& wrenches, const py::object& dofs,
              const py::object& attitudes, double dt, const py::object& angles,
              const py::object& previous_forces) {
             const Eigen::MatrixXd w = wrenches_of(wrenches, "wrenches");
             const Eigen::MatrixXd a = attitudes_of(attitudes, w.rows());
             const int n = r.reference.num_thrusters();
             const Eigen::VectorXd q = angles.is_none() ? Eigen::VectorXd::Zero(n)
                                                        : py_args::dynamic_vector(angles, "angles_rad", n);
             const Eigen::VectorXd f = angles_of(previous_forces, n, "previous_forces_N");
             const ReferencePlan p = r.reference.solve_window(w, py_args::dofs(dofs, &r.vehicle), a, dt, q, f);
             py::dict d;
             d["forces_N"] = p.forces_N;
             d["servo_angles_rad"] = p.servo_angles_rad;
             d["weighted_error"] = p.weighted_error;
             d["objective"] = p.objective;
             d["start"] = p.start;
             d["ipopt_status"] = p.ipopt_status;
             d["iterations"] = p.iterations;
             d["solved"] = p.solved;
             return d;
           },
           py::arg("wrenches"), py::arg("dofs"), py::arg("attitudes") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("dt") = 0.1, py::arg("angles_rad") = py::none(),
           py::arg("previous_forces_N") = py::none(),
           "One window of H = len(wrenches) cycles from servo angles angles_rad (N,). Returns a dict: "
           "forces_N (H, N), servo_angles_rad (H, N), weighted_error (H,), objective, start, "
           "ipopt_status, iterations, solved.")
      .def_property_readonly("settings", [](const PyReference& r) { return r.reference.settings(); })
      .def_property_readonly("dof_weights", [](const PyReference& r) { return r.reference.dof_weights(); })
      .def("force_limits", [](const PyReference& r, int k) {
             const Limits l = r.reference.force_limits(k);
             return py::make_tuple(l.min, l.max);
           }, py::arg("thruster"), "(min, max) N in this reference's thrust mode.")
      .def("angle_limits", [](const PyReference& r, int k) {
             const Limits l = r.reference.angle_limits(k);
             return py::make_tuple(l.min, l.max);
           }, py::arg("thruster"), "(min, max) rad.");

  m.def("run_convex",
        [](const Vehicle& vehicle, const py::object& wrenches, const py::object& dofs,
           const py::object& attitudes, double dt, const AllocatorSettings& settings,
           const py::object& initial_angles) {
          const Eigen::MatrixXd w = wrenches_of(wrenches, "wrenches");
          const Eigen::MatrixXd a = attitudes_of(attitudes, w.rows());
          const Eigen::VectorXd q = angles_of(initial_angles, static_cast<int>(vehicle.thrusters.size()),
                                              "initial_angles_rad");
          return run_dict(run_convex(vehicle, w, py_args::dofs(dofs, &vehicle), a, dt, settings, q));
        },
        py::arg("vehicle"), py::arg("wrenches"), py::arg("dofs"),
        py::arg("attitudes") = py::make_tuple(0.0, 0.0, 0.0), py::arg("dt") = 0.1,
        py::arg("settings") = AllocatorSettings{}, py::arg("initial_angles_rad") = py::none(),
        "The real-time convex Allocator run cycle by cycle (vehicle as configured); the same dict "
        "as ArticulatedReference.run (windows = iterations = 0).");

  m.def("articulated_auv_manoeuvres",
        [](int cycles, double dt) {
          py::list out;
          for (const Manoeuvre& mv : articulated_auv_manoeuvres(cycles, dt)) {
            py::dict d;
            d["name"] = mv.name;
            d["description"] = mv.description;
            d["wrenches"] = mv.wrenches;
            d["attitudes"] = mv.attitudes.rows() == 1 ? py::cast(Eigen::Vector3d(mv.attitudes.row(0).transpose()))
                                                      : py::cast(mv.attitudes);
            out.append(d);
          }
          return out;
        },
        py::arg("cycles") = 60, py::arg("dt") = 0.1,
        "The seven manoeuvres for examples/articulated_auv (mode flight5): list of dicts with name, "
        "description, wrenches (cycles, 12), attitudes (3,) or (cycles, 3).");

  m.def("compare",
        [](const Vehicle& vehicle, const py::object& dofs, const py::object& manoeuvres, double dt,
           int cycles, const ReferenceSettings& settings) {
          std::vector<Manoeuvre> list;
          if (manoeuvres.is_none()) {
            list = articulated_auv_manoeuvres(cycles, dt);
          } else {
            int i = 0;
            for (const py::handle& item : manoeuvres) {
              const py::dict d = py::reinterpret_borrow<py::dict>(item);
              const std::string path = "manoeuvres[" + std::to_string(i++) + "]";
              Manoeuvre mv;
              mv.name = d.contains("name") ? py::str(d["name"]).cast<std::string>() : path;
              mv.wrenches = wrenches_of(d[py::str("wrenches")], path + ".wrenches");
              mv.attitudes = d.contains("attitudes")
                                 ? attitudes_of(d[py::str("attitudes")], mv.wrenches.rows())
                                 : Eigen::MatrixXd::Zero(1, 3);
              list.push_back(std::move(mv));
            }
          }
          const DofSet set = py_args::dofs(dofs, &vehicle);
          std::vector<ComparisonRow> rows;
          {
            py::gil_scoped_release release;
            rows = compare_articulated(vehicle, set, list, dt, settings);
          }
          py::list out;
          for (const ComparisonRow& r : rows) {
            py::dict d;
            d["manoeuvre"] = r.manoeuvre;
            d["cycles"] = r.cycles;
            d["demand_rms"] = r.demand_rms;
            d["convex_rms"] = r.convex.rms_error;
            d["convex_max"] = r.convex.max_error;
            d["reference_rms"] = r.reference.rms_error;
            d["reference_max"] = r.reference.max_error;
            d["forward_rms"] = r.reference_forward.rms_error;
            d["forward_max"] = r.reference_forward.max_error;
            const double met = 1e-6 * (1.0 + r.demand_rms);
            d["ratio_rms"] = ratio(r.convex.rms_error, r.reference.rms_error, met);
            d["ratio_max"] = ratio(r.convex.max_error, r.reference.max_error, met);
            d["forward_ratio_rms"] = ratio(r.convex.rms_error, r.reference_forward.rms_error, met);
            double rate = 0.0, force = 0.0, angle = 0.0;
            for (const AllocationRun* run : {&r.convex, &r.reference, &r.reference_forward}) {
              rate = std::max(rate, run->max_rate_violation);
              force = std::max(force, run->max_force_violation);
              angle = std::max(angle, run->max_angle_violation);
            }
            d["max_rate_violation"] = rate;
            d["max_angle_violation"] = angle;
            d["max_force_violation"] = force;
            d["unsolved_windows"] = r.reference.unsolved_windows + r.reference_forward.unsolved_windows;
            d["convex_time_s"] = r.convex.time_s;
            d["reference_time_s"] = r.reference.time_s;
            d["forward_time_s"] = r.reference_forward.time_s;
            d["convex"] = run_dict(r.convex);
            d["reference"] = run_dict(r.reference);
            d["reference_forward"] = run_dict(r.reference_forward);
            out.append(d);
          }
          return out;
        },
        py::arg("vehicle"), py::arg("dofs") = "flight5", py::arg("manoeuvres") = py::none(),
        py::arg("dt") = 0.1, py::arg("cycles") = 60, py::arg("settings") = ReferenceSettings{},
        R"doc(
Per manoeuvre: (a) the real-time convex Allocator as configured, (b) the Ipopt reference with
reversible thrusters, (c) the Ipopt reference with forward thrust only, all from servo angles 0.
manoeuvres: None (articulated_auv_manoeuvres(cycles, dt)) or a list of dicts with wrenches (T, 12)
and optional name, attitudes. Returns one record per manoeuvre (pandas.DataFrame-ready scalars:
demand_rms, convex_rms/max, reference_rms/max, forward_rms/max — weighted wrench errors ‖W(τ* − τ)‖
— ratio_rms = convex_rms / reference_rms (errors below 1e-6 (1 + demand_rms) count as 0: inf when
only the reference meets the demand, 1 when both do),
violations, times, and the full runs under convex, reference, reference_forward).
)doc");
}
