// The constant-velocity position-fix filter (navigation/constant_velocity.hpp).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "mvp/navigation/constant_velocity.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

void bind_constant_velocity(py::module_& parent) {
  // Navigation's submodule (its docstring is bind_navigation's).
  py::module_ m = parent.def_submodule("navigation");
  py::class_<ConstantVelocityUpdate>(m, "ConstantVelocityUpdate", "Outcome of one position fix.")
      .def_readonly("status", &ConstantVelocityUpdate::status, "ok (fused) or rejected.")
      .def_property_readonly("reason", [](const ConstantVelocityUpdate& u) { return std::string(u.reason); })
      .def_readonly("nis", &ConstantVelocityUpdate::nis, "Normalised innovation squared yᵀS⁻¹y.")
      .def_readonly("innovation_m", &ConstantVelocityUpdate::innovation_m,
                    "(3,) y = z − p̂ at the fix time, m.")
      .def_readonly("innovation_covariance_m2", &ConstantVelocityUpdate::innovation_covariance_m2,
                    "(3, 3) S = P_pp + R, m².")
      .def("__repr__", [](const ConstantVelocityUpdate& u) {
        return std::string("ConstantVelocityUpdate(") + to_string(u.status) + ", '" + u.reason +
               "', nis=" + format_short(u.nis) + ")";
      });

  py::class_<ConstantVelocityFilter>(m, "ConstantVelocityFilter", R"doc(
Constant-velocity Kalman filter for position fixes (USBL / acoustic positions): state (p, v) in the
fixes' Cartesian frame (m, m/s), white-noise acceleration of spectral density
acceleration_noise_m2_s3 per axis, fixes z = p + n with their own 3×3 covariance, χ²₃ gate on the
normalised innovation (on by default), Joseph-form update. The first fix initialises (v = 0,
σ_v = initial_velocity_std_m_s). Fixes must come in time order. Equations in
cpp/include/mvp/navigation/constant_velocity.hpp.
)doc")
      .def(py::init([](double acceleration_noise_m2_s3, double initial_velocity_std_m_s, bool gating,
                       double gate_probability) {
             ConstantVelocitySettings s;
             s.acceleration_noise_m2_s3 = acceleration_noise_m2_s3;
             s.initial_velocity_std_m_s = initial_velocity_std_m_s;
             s.gating = gating;
             s.gate_probability = gate_probability;
             return ConstantVelocityFilter(s);
           }),
           py::arg("acceleration_noise_m2_s3") = 0.05, py::arg("initial_velocity_std_m_s") = 1.0,
           py::arg("gating") = true, py::arg("gate_probability") = 0.999,
           R"doc(A constant-velocity position filter.

Parameters
----------
acceleration_noise_m2_s3 : float
    White-acceleration spectral density, m²/s³.
initial_velocity_std_m_s : float
    Velocity uncertainty at the first fix, m/s.
gating : bool
    Reject fixes whose NIS exceeds the χ² gate.
gate_probability : float
    The gate's probability (3 DOF χ² quantile).
)doc")
      .def("reset", &ConstantVelocityFilter::reset, "Forget everything; the next fix initialises.")
      .def("update",
           [](ConstantVelocityFilter& f, double time_s, const py::object& position_m,
              const py::object& covariance_m2) {
             return f.update(time_s, py_args::vector<3>(position_m, "position_m"),
                             py_args::matrix<3, 3>(covariance_m2, "covariance_m2"));
           },
           py::arg("time_s"), py::arg("position_m"), py::arg("covariance_m2"),
           R"doc(Fuse one position fix.

Parameters
----------
time_s : float
    Time of the fix, s.
position_m : array_like, shape (3,)
    Position, m (the fixes' frame, e.g. local NED).
covariance_m2 : array_like, shape (3, 3)
    Its covariance, m² (symmetric positive definite).

Returns
-------
ConstantVelocityUpdate
    Status (ok: fused, rejected), reason, innovation and NIS.
)doc")
      .def("predict", &ConstantVelocityFilter::predict, py::arg("time_s"),
           R"doc(Predict to a later time.

Parameters
----------
time_s : float
    s.

Returns
-------
Status
    ok; fallback for an earlier or non-finite time.
)doc")
      .def("run",
           [](ConstantVelocityFilter& f, const py::object& time_s, const py::object& position_m,
              const py::object& covariance_m2) {
             auto t = py_args::as_array(time_s, "time_s");
             auto p = py_args::as_array(position_m, "position_m");
             auto c = py_args::as_array(covariance_m2, "covariance_m2");
             if (t.ndim() != 1) {
               throw InputError("time_s", "shape " + py_args::shape_text(t), "expected shape (N,)");
             }
             const py::ssize_t n = t.shape(0);
             if (p.ndim() != 2 || p.shape(0) != n || p.shape(1) != 3) {
               throw InputError("position_m", "shape " + py_args::shape_text(p),
                                "expected shape (" + std::to_string(n) + ", 3)");
             }
             if (c.ndim() != 3 || c.shape(0) != n || c.shape(1) != 3 || c.shape(2) != 3) {
               throw InputError("covariance_m2", "shape " + py_args::shape_text(c),
                                "expected shape (" + std::to_string(n) + ", 3, 3)");
             }
             py::array_t<double> pos({n, py::ssize_t(3)}), vel({n, py::ssize_t(3)}),
                 innov({n, py::ssize_t(3)}), nis(n);
             py::array_t<bool> fused(n);
             py::list reasons;
             auto tp = t.unchecked<1>();
             auto pp = p.unchecked<2>();
             auto cp = c.unchecked<3>();
             auto po = pos.mutable_unchecked<2>();
             auto vo = vel.mutable_unchecked<2>();
             auto io = innov.mutable_unchecked<2>();
             auto no = nis.mutable_unchecked<1>();
             auto fo = fused.mutable_unchecked<1>();
             for (py::ssize_t k = 0; k < n; ++k) {
               Vector3 z(pp(k, 0), pp(k, 1), pp(k, 2));
               Matrix3 r;
               for (int i = 0; i < 3; ++i)
                 for (int j = 0; j < 3; ++j) r(i, j) = cp(k, i, j);
               const ConstantVelocityUpdate u = f.update(tp(k), z, r);
               const Vector3 x = f.position(), v = f.velocity();
               for (int i = 0; i < 3; ++i) {
                 po(k, i) = x[i];
                 vo(k, i) = v[i];
                 io(k, i) = u.innovation_m[i];
               }
               no(k) = u.nis;
               fo(k) = u.status == Status::ok;
               reasons.append(u.reason);
             }
             py::dict out;
             out["position_m"] = pos;
             out["velocity_m_s"] = vel;
             out["innovation_m"] = innov;
             out["nis"] = nis;
             out["fused"] = fused;
             out["reason"] = reasons;
             return out;
           },
           py::arg("time_s"), py::arg("position_m"), py::arg("covariance_m2"), R"doc(
Fuse N fixes in order.

Parameters
----------
time_s : array_like, shape (N,)
    s.
position_m : array_like, shape (N, 3)
    m.
covariance_m2 : array_like, shape (N, 3, 3)
    m².

Returns
-------
dict
    position_m and velocity_m_s (N, 3) (the estimate after each fix), innovation_m (N, 3),
    nis (N,), fused (N,) bool, reason (list of N str).
)doc")
      .def_property_readonly("initialized", &ConstantVelocityFilter::initialized)
      .def_property_readonly("time_s", &ConstantVelocityFilter::time_s, "Filter time, s.")
      .def_property_readonly("position", &ConstantVelocityFilter::position, "(3,) m.")
      .def_property_readonly("velocity", &ConstantVelocityFilter::velocity, "(3,) m/s.")
      .def_property_readonly("state", [](const ConstantVelocityFilter& f) { return f.state(); },
                             "(6,) (p, v).")
      .def_property_readonly("covariance", [](const ConstantVelocityFilter& f) { return f.covariance(); },
                             "(6, 6) covariance of (p, v).")
      .def_property_readonly("gate_threshold", &ConstantVelocityFilter::gate_threshold,
                             "χ²₃ quantile of gate_probability.")
      .def_property_readonly("fused", &ConstantVelocityFilter::fused, "Fixes fused so far.")
      .def_property_readonly("rejected", &ConstantVelocityFilter::rejected, "Fixes rejected so far.");
}
