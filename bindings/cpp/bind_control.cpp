// mvp_gnc.Pid, PidSettings, PidOutput, Controller, ControllerSettings, ControlOutput.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "mvp/control/controller.hpp"
#include "mvp/control/pid.hpp"
#include "field_binding.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

Dof dof_arg(const py::handle& obj) {
  if (py::isinstance<Dof>(obj)) return obj.cast<Dof>();
  return dof_from_string(py::str(obj).cast<std::string>(), "dof");
}

py::list dof_names(DofSet s) {
  py::list out;
  for (Dof d : s.to_vector()) out.append(to_string(d));
  return out;
}

// A 12-vector in DOF order, or a dict {DOF name or alias: value} applied over `base`.
Vector12 dof_vector(const py::object& obj, const std::string& name, const Vector12& base) {
  if (py::isinstance<py::dict>(obj)) {
    Vector12 v = base;
    for (const auto& [key, value] : obj.cast<py::dict>()) {
      Dof d;
      if (py::isinstance<Dof>(key)) {
        d = key.cast<Dof>();
      } else {
        d = dof_from_string(py::str(key).cast<std::string>(), name + " key");
      }
      v[index(d)] = py_args::number(value, name + "." + to_string(d));
    }
    return v;
  }
  return py_args::vector<12>(obj, name);
}

PidGains gains_from(double p, double i, double d, double integral_limit, double output_limit) {
  PidGains g;
  g.p = p;
  g.i = i;
  g.d = d;
  g.integral_limit = integral_limit;
  g.output_limit = output_limit;
  return g;
}

}  // namespace

void bind_control(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "control", "Control: PID per DOF with anti-windup and the vehicle's controller.");
  py::enum_<AntiWindup>(m, "AntiWindup", "How a PID's integral is kept from winding up (pid.hpp).")
      .value("back_calculation", AntiWindup::back_calculation,
             "track the achieved value with Kt = c / Tt (default)")
      .value("conditional", AntiWindup::conditional,
             "stop integrating while the error pushes the output further into the limit; no tracking "
             "(no tail after a shortfall when Ki is small)")
      .def("__str__", [](AntiWindup a) { return std::string(to_string(a)); });

  py::class_<PidSettings> pid_settings(m, "PidSettings", "Settings of one PID loop (see Pid).");
  field_binding::bind_fields(pid_settings, [](const PidSettings& s) { validate(s); });

  py::class_<PidOutput>(m, "PidOutput", "What one Pid step produced.")
      .def_readonly("output", &PidOutput::output, "u = clip(v, ±output_limit).")
      .def_readonly("unsaturated", &PidOutput::unsaturated, "v = p + i + d + feedforward.")
      .def_readonly("error", &PidOutput::error, "setpoint − measurement (wrapped when angle).")
      .def_readonly("p", &PidOutput::p)
      .def_readonly("i", &PidOutput::i)
      .def_readonly("d", &PidOutput::d)
      .def_readonly("feedforward", &PidOutput::feedforward)
      .def_readonly("filtered_rate", &PidOutput::filtered_rate)
      .def_readonly("restarted", &PidOutput::restarted)
      .def_readonly("feedback_limited", &PidOutput::feedback_limited)
      .def_readonly("status", &PidOutput::status)
      .def_property_readonly("reason", [](const PidOutput& o) { return std::string(o.reason); });

  py::class_<Pid>(m, "Pid", R"doc(
One PID loop (cpp/include/mvp/control/pid.hpp): derivative on the measurement through a first-order
filter, back-calculation anti-windup from the achieved value given to feedback(), integral and output
limits, restart when dt > max_dt_s. Discretisation (dt from the caller's clock):
    I   = clip(I + Ki·e_prev·dt + min(Kt·dt, 1)·(a_prev − v_prev), ±integral_limit)
          (settings.anti_windup = AntiWindup.conditional: no tracking term, and Ki·e_prev·dt is
          skipped while a_prev fell short of v_prev and e_prev pushes the same way)
    ẏf  = (Tf·ẏf + dt·rate) / (Tf + dt)   or   (Tf·ẏf + (y − y_prev)) / (Tf + dt)
    v   = Kp·e + I − Kd·ẏf + feedforward,  u = clip(v, ±output_limit)
Pid(gains, settings) or Pid(p=..., i=..., d=..., integral_limit=inf, output_limit=inf, settings=...).
)doc")
      .def(py::init<const PidGains&, const PidSettings&>(), py::arg("gains"),
           py::arg("settings") = PidSettings{}, R"doc(A PID loop.

Parameters
----------
gains : PidGains
    p, i, d, integral_limit, output_limit (output units: N, N·m).
settings : PidSettings, optional
    Derivative filter, anti-windup, angle wrapping.
)doc")
      .def(py::init([](double p, double i, double d, double integral_limit, double output_limit,
                       const PidSettings& settings) {
             return Pid(gains_from(p, i, d, integral_limit, output_limit), settings);
           }),
           py::arg("p") = 0.0, py::arg("i") = 0.0, py::arg("d") = 0.0,
           py::arg("integral_limit") = kInf, py::arg("output_limit") = kInf,
           py::arg("settings") = PidSettings{}, R"doc(A PID loop from its gains.

Parameters
----------
p, i, d : float
    Gains (≥ 0).
integral_limit, output_limit : float
    Bounds of the integral term and of the output, output units (inf: unbounded).
settings : PidSettings, optional
    Derivative filter, anti-windup, angle wrapping.
)doc")
      .def("step",
           [](Pid& pid, double setpoint, double measurement, double dt_s, double feedforward,
              const py::object& rate) {
             if (rate.is_none()) return pid.step(setpoint, measurement, dt_s, feedforward);
             return pid.step_with_rate(setpoint, measurement, py_args::number(rate, "rate"), dt_s, feedforward);
           },
           py::arg("setpoint"), py::arg("measurement"), py::arg("dt_s"), py::arg("feedforward") = 0.0,
           py::arg("rate") = py::none(),
           R"doc(One PID step.

Parameters
----------
setpoint, measurement : float
    In the loop's unit (m, rad, m/s ...); angles wrap when the settings say ``angle``.
dt_s : float
    Time since the last step, s (caller's clock).
feedforward : float
    Added to the output, output units.
rate : float, optional
    Measured derivative of the measurement; None: a filtered finite difference.

Returns
-------
PidOutput
    A copy: output, error, P/I/D terms, status.
)doc")
      .def("feedback", &Pid::feedback, py::arg("achieved"),
           R"doc(What the actuators achieved for the last output (back-calculation anti-windup).

Parameters
----------
achieved : float
    Output units (N, N·m).
)doc")
      .def("reset", &Pid::reset)
      .def("set_gains", &Pid::set_gains, py::arg("gains"), R"doc(Replace the gains (bumpless).

Parameters
----------
gains : PidGains
    p, i, d, integral_limit, output_limit.
)doc")
      .def_property_readonly("gains", &Pid::gains)
      .def_property_readonly("settings", &Pid::settings)
      .def_property_readonly("tracking_gain", &Pid::tracking_gain, "Kt, 1/s.")
      .def_property_readonly("integral", &Pid::integral, "I, in output units.")
      .def_property_readonly("filtered_rate", &Pid::filtered_rate)
      .def_property_readonly("primed", &Pid::primed)
      .def_property_readonly("last", &Pid::last);

  py::class_<ControllerSettings> controller_settings(m, "ControllerSettings", "Settings of the Controller.");
  field_binding::bind_fields(controller_settings, [](const ControllerSettings& s) { validate(s); });

  py::class_<ControlOutput>(m, "ControlOutput", "One Controller step (arrays (12,), DOF order).")
      .def_property_readonly("tau", [](const ControlOutput& o) { return o.tau; },
                             "(12,) desired wrench on the mode's DOFs, 0 elsewhere: world rows "
                             "x y z (N, NED) and roll pitch yaw (Euler-axis N·m), body rows u v w "
                             "(N) and p q r (N·m). The allocator's tau_desired.")
      .def_property_readonly("error", [](const ControlOutput& o) { return o.error; },
                             "(12,) setpoint − state on the mode's DOFs (angles wrapped).")
      .def_property_readonly("unsaturated", [](const ControlOutput& o) { return o.unsaturated; })
      .def_property_readonly("integral", [](const ControlOutput& o) { return o.integral; })
      .def_property_readonly("feedforward", [](const ControlOutput& o) { return o.feedforward; })
      .def_property_readonly("dofs", [](const ControlOutput& o) { return dof_names(o.dofs); })
      .def_readonly("restarted", &ControlOutput::restarted)
      .def_readonly("status", &ControlOutput::status)
      .def_property_readonly("reason", [](const ControlOutput& o) { return std::string(o.reason); });

  py::class_<Controller>(m, "Controller", R"doc(
PID per DOF of the active control mode (gains from the vehicle's control_modes), see
cpp/include/mvp/control/controller.hpp. World DOFs (x y z roll pitch yaw) act in the world frame with
derivatives from the state's velocities; body DOFs (u v w p q r) in the body frame. Mode switches are
bumpless; DOFs leaving a mode are reset. Starts in the vehicle's first mode.
)doc")
      .def(py::init<const Vehicle&, ControllerSettings>(), py::arg("vehicle"),
           py::arg("settings") = ControllerSettings{}, R"doc(A controller for a vehicle's control modes.

Parameters
----------
vehicle : Vehicle
    From load_vehicle(): its control_modes (PID gains per DOF) and body (restoring feed-forward).
settings : ControllerSettings, optional
    Derivative filter, anti-windup, feed-forward, bumpless transfer.
)doc")
      .def("set_mode",
           [](Controller& c, const py::object& mode) {
             if (py::isinstance<py::str>(mode)) {
               c.set_mode(mode.cast<std::string>());
               return;
             }
             const int i = py_args::integer(mode, "mode");
             if (c.set_mode(i) != Status::ok) {
               throw InputError("mode", std::to_string(i),
                                "expected a mode index in [0, " + std::to_string(c.modes().size()) + ")");
             }
           },
           py::arg("mode"), R"doc(Switch the control mode.

Parameters
----------
mode : str or int
    Name or index in vehicle.control_modes; ValueError, listing the modes, if there is none.
)doc")
      .def_property_readonly("mode", [](const Controller& c) { return c.mode().name; })
      .def_property_readonly("mode_index", &Controller::mode_index)
      .def_property_readonly("modes", [](const Controller& c) {
        py::list names;
        for (const auto& m : c.modes()) names.append(m.name);
        return names;
      })
      .def_property_readonly("dofs", [](const Controller& c) { return dof_names(c.mode().dofs); })
      .def("set_setpoint",
           [](Controller& c, const py::object& setpoint) {
             c.set_setpoint(dof_vector(setpoint, "setpoint", c.setpoint()));
           },
           py::arg("setpoint"), R"doc(Set the setpoint (keeps the integrals).

Parameters
----------
setpoint : array_like, shape (12,), or dict
    DOF order (world pose NED m / ZYX Euler rad, body velocities m/s, rad/s), or a dict
    {DOF name or alias: value} that changes only those DOFs. Only the mode's DOFs are used.
)doc")
      .def_property_readonly("setpoint", [](const Controller& c) { return c.setpoint(); })
      .def("step",
           [](Controller& c, const py::object& state, double dt_s) {
             return c.step(py_args::vector<12>(state, "state"), dt_s);
           },
           py::arg("state"), py::arg("dt_s"), R"doc(One control cycle.

Parameters
----------
state : array_like, shape (12,)
    x y z (NED, m) roll pitch yaw (ZYX Euler, rad) u v w (m/s) p q r (rad/s, body FRD).
dt_s : float
    Time since the last step, s (caller's clock).

Returns
-------
ControlOutput
    A copy: tau (12,), the allocator's desired wrench (world rows in NED, body rows in FRD), the
    errors, integrals and status.
)doc")
      .def("feedback",
           [](Controller& c, const py::object& achieved) {
             c.feedback(py_args::vector<12>(achieved, "achieved"));
           },
           py::arg("achieved"), R"doc(Anti-windup: what the allocator achieved for the last tau.

Parameters
----------
achieved : array_like, shape (12,)
    AllocationResult.wrench_achieved, N and N·m, DOF order.
)doc")
      .def("reset", &Controller::reset, "Integrals and filters to zero; keeps mode and setpoint.")
      .def_property_readonly("last", &Controller::last)
      .def("pid", [](const Controller& c, const py::object& dof) { return c.pid(dof_arg(dof)); },
           py::arg("dof"), R"doc(One DOF's PID.

Parameters
----------
dof : str or Dof
    Name or alias.

Returns
-------
Pid
    A copy (its state and gains).
)doc")
      .def_property_readonly("integrals", [](const Controller& c) {
        Vector12 v;
        for (Dof d : kAllDofs) v[index(d)] = c.pid(d).integral();
        return v;
      }, "(12,) every DOF's integral term (0 outside the mode).")
      .def("restoring_feedforward",
           [](const Controller& c, const py::object& attitude) {
             return c.restoring_feedforward(py_args::vector<3>(attitude, "attitude"));
           },
           py::arg("attitude"), R"doc(The restoring feed-forward g(η).

Parameters
----------
attitude : array_like, shape (3,)
    Roll, pitch, yaw, rad.

Returns
-------
numpy.ndarray, shape (12,)
    Weight/buoyancy wrench on every DOF's row, N and N·m.
)doc")
      .def_property_readonly("settings", &Controller::settings);
}
