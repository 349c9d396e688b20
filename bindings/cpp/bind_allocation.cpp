#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <string>

#include "mvp/allocation/allocator.hpp"
#include "mvp/allocation/qp_solver.hpp"
#include "mvp/runtime/vehicle_loop.hpp"
#include "dof_args.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

py::list dof_names(DofSet s) {
  py::list out;
  for (Dof d : s.to_vector()) out.append(to_string(d));
  return out;
}

// allocate()'s DOF selection: `mode_or_dofs`, or `dofs=` (its former name, still taken).
py::object mode_or_dofs_arg(const py::object& given, const py::kwargs& kwargs, const char* method) {
  py::object selection = given;
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    if (key != "dofs" || !selection.is_none()) {
      throw py::type_error(std::string(method) + "() got an unexpected keyword argument '" + key + "'");
    }
    selection = py::reinterpret_borrow<py::object>(item.second);
  }
  if (selection.is_none()) {
    throw InputError("mode_or_dofs", "(missing)", "expected a control mode name or DOF names");
  }
  return selection;
}

// The control period allocate() assumes when none is given: the closed loop's default rate, taken
// from its settings (the one place that default lives).
double control_period(const py::object& dt) {
  return dt.is_none() ? 1.0 / VehicleLoopSettings{}.control_rate_Hz : dt.cast<double>();
}

std::string vector_text(const Eigen::VectorXd& v) {
  std::string out = "[";
  char buf[32];
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.4g", i ? ", " : "", v[i]);
    out += buf;
  }
  return out + "]";
}

// A Python-owned Allocator that remembers its vehicle (for mode names).
struct PyAllocator {
  Vehicle vehicle;
  Allocator allocator;
  PyAllocator(const Vehicle& v, const AllocatorSettings& s) : vehicle(v), allocator(v, s) {}
};

/// A thruster given by name or by index, as the vehicle lists them; InputError naming `thruster`.
int thruster_index(const PyAllocator& a, const py::object& which) {
  const int n = a.allocator.num_thrusters();
  if (py::isinstance<py::str>(which)) {
    const std::string name = which.cast<std::string>();
    for (int i = 0; i < n; ++i)
      if (a.vehicle.thrusters[static_cast<std::size_t>(i)].name == name) return i;
    throw InputError("thruster", name, "unknown thruster");
  }
  const int k = py_args::integer(which, "thruster");
  if (k < 0 || k >= n) {
    throw InputError("thruster", std::to_string(k),
                     "expected a name or an index in 0.." + std::to_string(n - 1));
  }
  return k;
}

}  // namespace

void bind_allocation(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "allocation", "Allocation: body wrench -> thruster forces (weighted QP with limits) and the "
      "dense QP solver.");
  py::enum_<QpStatus>(m, "QpStatus", "Outcome of the dense QP solver.")
      .value("optimal", QpStatus::optimal)
      .value("iteration_limit", QpStatus::iteration_limit)
      .value("infeasible", QpStatus::infeasible)
      .value("invalid_input", QpStatus::invalid_input)
      .def("__str__", [](QpStatus s) { return std::string(to_string(s)); });

  py::class_<QpSettings>(m, "QpSettings")
      .def(py::init([](int max_iterations, double primal_tolerance, double dual_tolerance) {
             return QpSettings{max_iterations, primal_tolerance, dual_tolerance};
           }),
           py::arg("max_iterations") = 200, py::arg("primal_tolerance") = 1e-10,
           py::arg("dual_tolerance") = 1e-12)
      .def_readwrite("max_iterations", &QpSettings::max_iterations)
      .def_readwrite("primal_tolerance", &QpSettings::primal_tolerance)
      .def_readwrite("dual_tolerance", &QpSettings::dual_tolerance);

  py::class_<DenseQpSolver>(m, "DenseQpSolver", R"doc(
Dense dual active-set QP solver (Goldfarb-Idnani, bounds handled natively, warm-started):
    minimise ½ xᵀHx + fᵀx  subject to  lb ≤ x ≤ ub,  A x ≤ b.
H must be symmetric positive definite. Sized once at construction; solve() allocates nothing.
)doc")
      .def(py::init<int, int, QpSettings>(), py::arg("max_variables"), py::arg("max_inequalities"),
           py::arg("settings") = QpSettings{})
      .def("solve",
           [](DenseQpSolver& s, const py::object& H, const py::object& f, const py::object& lb,
              const py::object& ub, const py::object& A, const py::object& b, bool warm_start) {
             const Eigen::VectorXd fv = py_args::dynamic_vector(f, "f");
             const long n = fv.size();
             auto Ha = py_args::as_array(H, "H");
             if (Ha.ndim() != 2 || Ha.shape(0) != n || Ha.shape(1) != n)
               throw InputError("H", "shape " + py_args::shape_text(Ha),
                                "expected (" + std::to_string(n) + ", " + std::to_string(n) + ")");
             Eigen::MatrixXd Hm(n, n);
             for (long i = 0; i < n; ++i)
               for (long j = 0; j < n; ++j) Hm(i, j) = Ha.at(i, j);
             const Eigen::VectorXd lbv = py_args::dynamic_vector(lb, "lb", n);
             const Eigen::VectorXd ubv = py_args::dynamic_vector(ub, "ub", n);
             Eigen::MatrixXd Am(0, n);
             Eigen::VectorXd bv(0);
             if (!A.is_none()) {
               auto Aa = py_args::as_array(A, "A");
               if (Aa.ndim() != 2 || Aa.shape(1) != n)
                 throw InputError("A", "shape " + py_args::shape_text(Aa),
                                  "expected (m, " + std::to_string(n) + ")");
               Am.resize(Aa.shape(0), n);
               for (long i = 0; i < Aa.shape(0); ++i)
                 for (long j = 0; j < n; ++j) Am(i, j) = Aa.at(i, j);
               bv = py_args::dynamic_vector(b, "b", Aa.shape(0));
             }
             const QpProblemView problem{Hm, fv, lbv, ubv, Am, bv};
             const QpStatus status = s.solve(problem, warm_start);
             return py::make_tuple(Eigen::VectorXd(s.solution()), status);
           },
           py::arg("H"), py::arg("f"), py::arg("lb"), py::arg("ub"), py::arg("A") = py::none(),
           py::arg("b") = py::none(), py::arg("warm_start") = true,
           "Solve; returns (x (n,), QpStatus). Arrays are copied (this wrapper is for tests and "
           "scripting; the C++ call itself allocates nothing).")
      .def_property_readonly("iterations", &DenseQpSolver::iterations)
      .def_property_readonly("objective", &DenseQpSolver::objective)
      .def_property_readonly("max_violation", &DenseQpSolver::max_violation)
      .def("reset_warm_start", &DenseQpSolver::reset_warm_start);

  py::class_<AllocatorSettings>(m, "AllocatorSettings", "Settings of the thruster allocator.")
      .def(py::init<>())
      .def_property("dof_weights",
                    [](const AllocatorSettings& s) { return s.dof_weights; },
                    [](AllocatorSettings& s, const std::array<double, kNumDofs>& w) { s.dof_weights = w; },
                    "Per-DOF weights (12, DOF order); nan = default (1 forces, 1/lever arm moments).")
      .def_readwrite("regularization", &AllocatorSettings::regularization,
                     "ε relative to max diag(MᵀW²M): least-norm tie-breaking.")
      .def_readwrite("polygon_sides", &AllocatorSettings::polygon_sides,
                     "Sides of the polygon inscribed in |F| ≤ T_max (articulated thrusters).")
      .def_readwrite("tolerance", &AllocatorSettings::tolerance,
                     "Relative wrench error below which the status is ok.")
      .def_readwrite("qp", &AllocatorSettings::qp);

  py::class_<AllocationResult>(m, "AllocationResult", "Outputs of one allocation cycle.")
      .def_property_readonly("forces_N", [](const AllocationResult& r) { return r.forces_N; },
                             "(N,) signed force along each thruster's direction, N.")
      .def_property_readonly("servo_angles_rad", [](const AllocationResult& r) { return r.servo_angles_rad; },
                             "(N,) servo angles after this cycle, rad (0 for fixed thrusters).")
      .def_property_readonly("commands", [](const AllocationResult& r) { return r.commands; },
                             "(N,) thruster commands through the thrust curves.")
      .def_property_readonly("achieved_forces_N", [](const AllocationResult& r) { return r.achieved_forces_N; },
                             "(N,) forces the commands give, N.")
      .def_property_readonly("variables", [](const AllocationResult& r) { return r.variables; },
                             "(N + 2M,) QP solution (X, Y for articulated thrusters).")
      .def_property_readonly("wrench_desired", [](const AllocationResult& r) { return r.wrench_desired; })
      .def_property_readonly("wrench_achieved", [](const AllocationResult& r) { return r.wrench_achieved; },
                             "(12,) wrench the commands give, DOF order (N, N·m).")
      .def_property_readonly("residual", [](const AllocationResult& r) { return r.residual; },
                             "(12,) desired − achieved on the controlled DOFs, 0 elsewhere.")
      .def_property_readonly("dofs", [](const AllocationResult& r) { return dof_names(r.dofs); })
      .def_readonly("status", &AllocationResult::status)
      .def_property_readonly("reason", [](const AllocationResult& r) { return std::string(r.reason); })
      .def_readonly("qp_status", &AllocationResult::qp_status)
      .def_readonly("qp_iterations", &AllocationResult::qp_iterations)
      .def("__repr__", [](const AllocationResult& r) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.4g", r.residual.norm());
        const std::string status = to_string(r.status);
        const std::string reason = r.reason;
        return "AllocationResult(status=" + status +
               (reason.empty() || reason == status ? "" : " (" + reason + ")") + ", dofs=" + r.dofs.to_string() +
               ", forces_N=" + vector_text(r.forces_N) + ", commands=" + vector_text(r.commands) +
               ", |residual|=" + buf + ")";
      });

  py::class_<PyAllocator>(m, "Allocator", R"doc(
Thruster allocator for a vehicle (paper Eqs. 1-8): allocation matrix 12 × (N + 2M) from the thruster
poses, a weighted least-squares QP with least-norm tie-breaking, hard force limits, servo angle and
rate limits (the fan), slew limits and failed thrusters, then thrust-curve commands.
)doc")
      .def(py::init<const Vehicle&, const AllocatorSettings&>(), py::arg("vehicle"),
           py::arg("settings") = AllocatorSettings{}, R"doc(An allocator for a vehicle.

Parameters
----------
vehicle : Vehicle
    From load_vehicle(): its thrusters' poses, curves, limits and articulations.
settings : AllocatorSettings, optional
    DOF weights, tie-breaking, servo fan and polygon settings (docs/vehicle_config.md).
)doc")
      .def("allocation_matrix",
           [](const PyAllocator& a, const py::object& attitude) {
             return a.allocator.allocation_matrix(py_args::vector<3>(attitude, "attitude"));
           },
           py::arg("attitude") = py::make_tuple(0.0, 0.0, 0.0), R"doc(The allocation matrix.

Parameters
----------
attitude : array_like, shape (3,)
    Roll, pitch, yaw, rad (rotates the world rows into the body).

Returns
-------
numpy.ndarray, shape (12, N + 2M)
    Wrench per allocation variable at that attitude and the current servo angles (paper Eqs. 1, 5).
)doc")
      .def("allocate",
           [](PyAllocator& a, const py::object& tau, const py::object& mode_or_dofs,
              const py::object& attitude, const py::object& dt, const py::kwargs& kwargs) {
             const py::object sel = mode_or_dofs_arg(mode_or_dofs, kwargs, "allocate");
             const Vector12 t = py_args::vector<12>(tau, "tau_desired");
             const Vector3 rpy = py_args::vector<3>(attitude, "attitude");
             return a.allocator.allocate(t, py_args::dofs(sel, &a.vehicle, "mode_or_dofs"), rpy, control_period(dt));
           },
           py::arg("tau_desired"), py::arg("mode_or_dofs") = py::none(),
           py::arg("attitude") = py::make_tuple(0.0, 0.0, 0.0), py::arg("dt") = py::none(),
           R"doc(One allocation cycle: thruster forces, servo angles and commands for a desired wrench.

Parameters
----------
tau_desired : array_like, shape (12,)
    Desired wrench in DOF order: world rows x..yaw and body rows u..r, N and N·m.
mode_or_dofs : str or sequence of str
    A control mode of the vehicle ("flight") or DOF names (["u", "yaw"]); aliases accepted. The
    former keyword ``dofs=`` is still taken.
attitude : array_like, shape (3,)
    Roll, pitch, yaw, rad (the world rows are rotated into the body with it).
dt : float, optional
    Control period, s (servo rate and slew limits). Default: the closed loop's, 1/20 Hz = 0.05 s.

Returns
-------
AllocationResult
    A copy: forces_N, commands, servo_angles_rad (N,), wrench_achieved, residual (12,), status.
)doc")
      .def("qp_problem",
           [](PyAllocator& a, const py::object& tau, const py::object& mode_or_dofs,
              const py::object& attitude, const py::object& dt, const py::kwargs& kwargs) {
             const py::object sel = mode_or_dofs_arg(mode_or_dofs, kwargs, "qp_problem");
             const Vector12 t = py_args::vector<12>(tau, "tau_desired");
             const Vector3 rpy = py_args::vector<3>(attitude, "attitude");
             if (!a.allocator.build_problem(t, py_args::dofs(sel, &a.vehicle, "mode_or_dofs"), rpy, control_period(dt))) {
               throw InputError("tau_desired", "(this cycle)",
                                std::string("no problem to build: ") + a.allocator.last().reason);
             }
             const QpProblemView p = a.allocator.qp_problem();
             py::dict d;
             d["H"] = Eigen::MatrixXd(p.H);
             d["f"] = Eigen::VectorXd(p.f);
             d["lb"] = Eigen::VectorXd(p.lb);
             d["ub"] = Eigen::VectorXd(p.ub);
             d["A"] = Eigen::MatrixXd(p.A);
             d["b"] = Eigen::VectorXd(p.b);
             return d;
           },
           py::arg("tau_desired"), py::arg("mode_or_dofs") = py::none(),
           py::arg("attitude") = py::make_tuple(0.0, 0.0, 0.0), py::arg("dt") = py::none(),
           R"doc(The QP that allocate() would solve this cycle, without solving it.

Parameters
----------
tau_desired, mode_or_dofs, attitude, dt
    As for allocate().

Returns
-------
dict
    H (n, n), f (n,), lb, ub (n,), A (m, n), b (m,) of min ½xᵀHx + fᵀx, lb ≤ x ≤ ub, Ax ≤ b. The
    allocator's state (servo angles, slew reference) is not changed.
)doc")
      .def("set_failed", [](PyAllocator& a, const py::object& which, bool failed) {
             a.allocator.set_failed(thruster_index(a, which), failed);
           }, py::arg("thruster"), py::arg("failed") = true, R"doc(Mark a thruster failed (forced to 0) or healthy.

Parameters
----------
thruster : str or int
    Name or index.
failed : bool
    True: failed; False: healthy again.
)doc")
      .def("set_servo_angles", [](PyAllocator& a, const py::object& angles) {
             a.allocator.set_servo_angles(
                 py_args::dynamic_vector(angles, "servo_angles_rad", a.allocator.num_thrusters()));
           }, py::arg("servo_angles_rad"), R"doc(Set the servo angles, e.g. from servo feedback.

Parameters
----------
servo_angles_rad : array_like, shape (N,)
    Per thruster, rad (ignored for fixed thrusters).
)doc")
      .def("failed", [](const PyAllocator& a, const py::object& which) {
             return a.allocator.failed(thruster_index(a, which));
           }, py::arg("thruster"), R"doc(Whether a thruster is marked failed.

Parameters
----------
thruster : str or int
    Name or index.

Returns
-------
bool
)doc")
      .def_property_readonly("num_thrusters", [](const PyAllocator& a) { return a.allocator.num_thrusters(); },
                             "Number of thrusters N.")
      .def("reset", [](PyAllocator& a) { a.allocator.reset(); })
      .def_property_readonly("num_columns", [](const PyAllocator& a) { return a.allocator.num_columns(); })
      .def_property_readonly("dof_weights", [](const PyAllocator& a) { return a.allocator.dof_weights(); })
      .def_property_readonly("lever_arm_m", [](const PyAllocator& a) { return a.allocator.lever_arm_m(); })
      .def_property_readonly("polygon_loss", [](const PyAllocator& a) { return a.allocator.polygon_loss(); },
                             "Worst-case loss of reach of the inscribed polygon, 1 − cos(π/sides).")
      .def("column", [](const PyAllocator& a, int k) { return a.allocator.column(k); }, py::arg("thruster"),
           R"doc(Column of a thruster's (first) allocation variable.

Parameters
----------
thruster : int
    Index.

Returns
-------
int
    Column in allocation_matrix() (an articulated thruster has two: this and the next).
)doc");
}
