// Guidance: behaviors (C++ built-ins and Python subclasses through a trampoline), the registry,
// the helm, and missions (the loader lives in config; it is bound here with the helm it builds).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <pybind11/stl.h>

#include <mutex>
#include <set>

#include "dof_args.hpp"
#include "mvp/config/mission.hpp"
#include "mvp/config/mission_yaml.hpp"
#include "mvp/guidance/mission_helm.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/guidance/behaviors.hpp"
#include "mvp/guidance/helm.hpp"
#include "mvp/guidance/registry.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

/// Reasons set from Python must outlive the call: kept once each, for the process.
const char* intern(const std::string& text) {
  static std::mutex mutex;
  static std::set<std::string>* pool = new std::set<std::string>();
  std::lock_guard<std::mutex> lock(mutex);
  return pool->insert(text).first->c_str();
}

py::list dof_names(DofSet set) {
  py::list out;
  for (Dof d : set.to_vector()) out.append(to_string(d));
  return out;
}

/// Python subclasses of Behavior. request() and activate() are noexcept in C++: a Python exception
/// becomes a failed status whose reason is the exception text.
class PyBehavior : public Behavior, public py::trampoline_self_life_support {
 public:
  using Behavior::Behavior;
  void activate(const BehaviorInput& in) noexcept override {
    py::gil_scoped_acquire gil;
    try {
      py::function f = py::get_override(static_cast<const Behavior*>(this), "activate");
      if (f) f(in);
    } catch (py::error_already_set& e) {
      error_ = intern(std::string("activate raised: ") + e.what());
    }
  }
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override {
    py::gil_scoped_acquire gil;
    try {
      py::function f = py::get_override(static_cast<const Behavior*>(this), "request");
      if (!f) {
        out.status = BehaviorStatus::failed;
        out.reason = "request() is not implemented";
        return;
      }
      f(in, py::cast(&out, py::return_value_policy::reference));
      if (error_) {
        out.status = BehaviorStatus::failed;
        out.reason = error_;
      }
    } catch (py::error_already_set& e) {
      out = BehaviorOutput{};
      out.status = BehaviorStatus::failed;
      out.reason = intern(std::string("request raised: ") + e.what());
    }
  }
  void on_sensor(std::string_view sensor, double time_s) noexcept override {
    py::gil_scoped_acquire gil;
    try {
      py::function f = py::get_override(static_cast<const Behavior*>(this), "on_sensor");
      if (f) f(std::string(sensor), time_s);
    } catch (py::error_already_set&) {
    }
  }

 private:
  const char* error_ = nullptr;
};

py::dict output_dict(const Helm& helm) {
  const HelmOutput& o = helm.output();
  py::dict d;
  d["state"] = helm.state_name();
  d["mode"] = o.mode;
  d["progress"] = o.progress;
  d["cross_track_m"] = o.cross_track_m;
  d["transitioned"] = o.transitioned;
  py::dict sp, owners;
  for (Dof dof : o.dofs.to_vector()) {
    sp[to_string(dof)] = o.setpoint[index(dof)];
    owners[to_string(dof)] = helm.owner_name(dof);
  }
  d["setpoint"] = sp;
  d["owners"] = owners;
  return d;
}

}  // namespace

void bind_guidance(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "guidance", "Guidance: behaviors (Python subclasses work), the helm, missions and their "
      "faults.");
  py::enum_<BehaviorStatus>(m, "BehaviorStatus", "Outcome of a behavior's cycle.")
      .value("running", BehaviorStatus::running)
      .value("done", BehaviorStatus::done)
      .value("failed", BehaviorStatus::failed)
      .def("__str__", [](BehaviorStatus s) { return std::string(to_string(s)); });

  py::class_<BehaviorInput>(m, "BehaviorInput", R"doc(
What a behavior sees each cycle: state (12,) = x y z roll pitch yaw (NED m, ZYX Euler rad) then
u v w p q r (FRD body m/s, rad/s); time_s (mission clock, s); dt_s (control period, s);
state_time_s (time in the helm's current state, s); altitude_m (above the seabed, m; NaN unknown);
position_std_m (horizontal 1-sigma of the navigation estimate, m; 0 unknown).
)doc")
      .def(py::init<>())
      .def_property("state", [](const BehaviorInput& i) { return Vector12(i.state); },
                    [](BehaviorInput& i, const py::object& v) { i.state = py_args::vector<12>(v, "state"); },
                    "(12,) navigation state in DOF order.")
      .def_readwrite("time_s", &BehaviorInput::time_s)
      .def_readwrite("dt_s", &BehaviorInput::dt_s)
      .def_readwrite("state_time_s", &BehaviorInput::state_time_s)
      .def_readwrite("altitude_m", &BehaviorInput::altitude_m)
      .def_readwrite("position_std_m", &BehaviorInput::position_std_m)
      .def_property_readonly("last_setpoint", [](const BehaviorInput& i) { return Vector12(i.last_setpoint); },
                             "(12,) the helm's setpoints of the previous cycle (valid when has_last_setpoint).")
      .def_readonly("has_last_setpoint", &BehaviorInput::has_last_setpoint)
      .def("value", [](const BehaviorInput& i, const std::string& dof) {
             return i.state[index(dof_from_string(dof, "dof"))];
           }, py::arg("dof"), "The state of one DOF (canonical name or alias).");

  py::class_<BehaviorOutput>(m, "BehaviorOutput", R"doc(
A behavior's proposal for one cycle: set(dof, value) per DOF it sets (SI units, rad; only DOFs the
behavior declared count), status (BehaviorStatus) and reason (text), progress (an index, -1 none),
cross_track_m (m, positive to starboard of the followed leg while on its line; NaN: none — the health
watchdog's corridor judges it).
)doc")
      .def(py::init<>())
      .def("set", [](BehaviorOutput& o, const std::string& dof, double value) {
             const Dof d = dof_from_string(dof, "dof");
             o.dofs.insert(d);
             o.setpoint[index(d)] = value;
           }, py::arg("dof"), py::arg("value"), "Propose `value` for `dof` this cycle.")
      .def_property_readonly("setpoint", [](const BehaviorOutput& o) {
             py::dict d;
             for (Dof dof : o.dofs.to_vector()) d[to_string(dof)] = o.setpoint[index(dof)];
             return d;
           }, "{dof: value} proposed this cycle.")
      .def_readwrite("status", &BehaviorOutput::status)
      .def_property("reason", [](const BehaviorOutput& o) { return std::string(o.reason); },
                    [](BehaviorOutput& o, const std::string& r) { o.reason = intern(r); })
      .def_readwrite("progress", &BehaviorOutput::progress)
      .def_readwrite("cross_track_m", &BehaviorOutput::cross_track_m);

  py::class_<Behavior, PyBehavior, py::smart_holder>(m, "Behavior", R"doc(
Base class of guidance behaviors. Subclass it in Python:

    class Cruise(mvp_gnc.Behavior):
        def __init__(self, name, speed_m_s):
            super().__init__("cruise", name, ["u"])   # type, instance name, DOFs it may set
            self.speed_m_s = speed_m_s
        def request(self, inp, out):                  # BehaviorInput, BehaviorOutput
            out.set("u", self.speed_m_s)

The helm may own the object (it stays alive while the helm refers to it). An exception in
request() becomes a failed status with the exception text as reason.
)doc")
      .def(py::init([](const std::string& type, const std::string& name, const py::object& dofs) {
             return std::make_unique<PyBehavior>(type, name, py_args::dofs(dofs, nullptr));
           }),
           py::arg("type"), py::arg("name"), py::arg("dofs"))
      .def_property_readonly("type", &Behavior::type)
      .def_property_readonly("name", &Behavior::name)
      .def_property_readonly("dofs", [](const Behavior& b) { return dof_names(b.dofs()); })
      .def("activate", &Behavior::activate, py::arg("inp"), "Called on entering a state that attaches it.")
      .def("request", [](Behavior& b, const BehaviorInput& in) {
             BehaviorOutput out;
             b.request(in, out);
             return out;
           }, py::arg("inp"), "One cycle; returns a BehaviorOutput (Python subclasses override request(inp, out)).")
      .def("on_sensor", [](Behavior& b, const std::string& s, double t) { b.on_sensor(s, t); },
           py::arg("sensor"), py::arg("time_s"));

  py::class_<PathFollowingBehavior, Behavior, py::smart_holder>(m, "PathFollowingBehavior",
                                                                "Integral LOS path following (guidance/behaviors.hpp).")
      .def_property_readonly("segment", &PathFollowingBehavior::segment)
      .def_property_readonly("segments", &PathFollowingBehavior::segments)
      .def_property_readonly("waypoints_reached", &PathFollowingBehavior::waypoints_reached)
      .def_property_readonly("waypoints_missed", &PathFollowingBehavior::waypoints_missed)
      .def_property_readonly("cross_track_m", &PathFollowingBehavior::cross_track_m)
      .def_property_readonly("on_line", &PathFollowingBehavior::on_line,
                             "On the active leg's line: along-track in [line_start_fraction · length, length − "
                             "acceptance_radius_m] (the part the corridor and the track figures judge).")
      .def_property_readonly_static("line_start_fraction", [](const py::object&) {
             return PathFollowingBehavior::kLineStartFraction;
           }, "A leg's line starts this fraction of its length along it (the turn onto it excluded).")
      .def_property_readonly("lookahead_m", &PathFollowingBehavior::lookahead_m)
      .def_property_readonly("acceptance_radius_m", [](const PathFollowingBehavior& b) { return b.settings().acceptance_radius_m; })
      .def_property_readonly("final_acceptance_sigma", [](const PathFollowingBehavior& b) { return b.settings().final_acceptance_sigma; })
      .def_property_readonly("lookahead_max_m", [](const PathFollowingBehavior& b) { return b.settings().lookahead_max_m; })
      .def_property_readonly("points", [](const PathFollowingBehavior& b) {
             Eigen::MatrixXd p(static_cast<Eigen::Index>(b.points().size()), 3);
             for (std::size_t i = 0; i < b.points().size(); ++i) p.row(static_cast<Eigen::Index>(i)) = b.points()[i].transpose();
             return p;
           }, "(n, 3) segment end points in use, NED m (the start position first when from_start).");
  py::class_<PeriodicSurfacingBehavior, Behavior, py::smart_holder>(m, "PeriodicSurfacingBehavior")
      .def_property_readonly("surfacings", &PeriodicSurfacingBehavior::surfacings)
      .def_property_readonly("surfacing", &PeriodicSurfacingBehavior::surfacing);
  py::class_<TeleoperationBehavior, Behavior, py::smart_holder>(m, "TeleoperationBehavior")
      .def("command", [](TeleoperationBehavior& b, const py::dict& values, double time_s) {
             Vector12 v = Vector12::Zero();
             for (auto kv : values) {
               const Dof d = dof_from_string(py::str(kv.first).cast<std::string>(), "values");
               if (!b.dofs().contains(d)) {
                 throw InputError("values." + std::string(to_string(d)), py::str(kv.second).cast<std::string>(),
                                  "not a DOF of this teleoperation behavior " + b.dofs().to_string());
               }
               v[index(d)] = py_args::number(kv.second, "values." + std::string(to_string(d)));
             }
             return b.command(v, time_s);
           }, py::arg("values"), py::arg("time_s"),
           "Operator input {dof: value} (SI units, clamped to the limits) at time_s; False if not finite.");
  py::class_<TimerBehavior, Behavior, py::smart_holder>(m, "TimerBehavior");
  py::class_<DepthBehavior, Behavior, py::smart_holder>(m, "DepthBehavior");
  py::class_<AltitudeBehavior, Behavior, py::smart_holder>(m, "AltitudeBehavior");
  py::class_<SensorTimeoutBehavior, Behavior, py::smart_holder>(m, "SensorTimeoutBehavior");
  py::class_<HoldPositionBehavior, Behavior, py::smart_holder>(m, "HoldPositionBehavior");

  py::class_<BehaviorParams>(m, "BehaviorParams", R"doc(
A behavior's parameters as the mission gives them, read strictly: every key a factory does not ask
for is an error, every missing required one too (units in the names).
)doc")
      .def_property_readonly("path", &BehaviorParams::path)
      .def("number", [](BehaviorParams& p, const std::string& key, const std::string& what) { return p.number(key, what); },
           py::arg("key"), py::arg("what") = "a number")
      .def("number_or", [](BehaviorParams& p, const std::string& key, double fallback, const std::string& what) {
             return p.number_or(key, fallback, what);
           }, py::arg("key"), py::arg("fallback"), py::arg("what") = "a number")
      .def("text", &BehaviorParams::text, py::arg("key"), py::arg("what") = "text")
      .def("boolean_or", &BehaviorParams::boolean_or, py::arg("key"), py::arg("fallback"), py::arg("what") = "true or false")
      .def("table", &BehaviorParams::table, py::arg("key"), py::arg("columns"), py::arg("min_rows") = 1,
           py::arg("what") = "a table")
      .def("error", &BehaviorParams::error, py::arg("key"), py::arg("value"), py::arg("expected"))
      .def("keys", [](const BehaviorParams& p) {
             py::list out;
             for (const auto& kv : p.values()) out.append(kv.first);
             return out;
           });

  m.def("behavior_types", [] { return default_registry().types(); },
        R"doc(Behavior types a mission may name.

Returns
-------
list of str
    The built-ins and the registered plugins.
)doc");
  m.def("register_behavior",
        [](const std::string& type, const py::object& factory, const std::string& description, bool replace) {
          // Kept for the process (the registry is static); never destroyed after the interpreter.
          auto* held = new py::object(factory);
          default_registry().add(type, [held](const std::string& name, BehaviorParams& params) {
            py::gil_scoped_acquire gil;
            py::object obj = (*held)(name, py::cast(&params, py::return_value_policy::reference));
            return obj.cast<std::shared_ptr<Behavior>>();
          }, description, replace);
        },
        py::arg("type"), py::arg("factory"), py::arg("description") = "", py::arg("replace") = false,
        R"doc(Registers a behavior type for missions.

Parameters
----------
type : str
    The name missions use (``type:`` of a behavior).
factory : callable
    factory(name, params: BehaviorParams) -> Behavior; read every parameter through params
    (strict: unknown or missing ones are named in the error).
description : str
    One line for ``behavior_types`` listings.
replace : bool
    Replace an existing type of that name (else ValueError).
)doc");

  py::class_<Helm, py::smart_holder>(m, "Helm", R"doc(
The helm FSM: states (each a control mode + behaviors at priorities), per-DOF priority arbitration,
unowned mode DOFs held (declared hold or last setpoint, never 0), transitions by behaviors
(on_done / on_failed), by the operator (request_transition) and by timeouts. Build it from a mission
(Mission.build_helm) and give it to SimulatedLoop.set_helm, or step it yourself.
)doc")
      .def("start", [](Helm& h, const py::object& state, double time_s) { h.start(py_args::vector<12>(state, "state"), time_s); },
           py::arg("state"), py::arg("time_s"), R"doc(Enter the initial state.

Parameters
----------
state : array_like, shape (12,)
    The vehicle's state in DOF order (NED pose, ZYX Euler rad, body velocities).
time_s : float
    Mission time, s.
)doc")
      .def("step", [](Helm& h, const py::object& state, double time_s, double dt_s, double altitude_m) {
             BehaviorInput in;
             in.state = py_args::vector<12>(state, "state");
             in.time_s = time_s;
             in.dt_s = dt_s;
             in.altitude_m = altitude_m;
             h.step(in);
             return output_dict(h);
           }, py::arg("state"), py::arg("time_s"), py::arg("dt_s"),
           py::arg("altitude_m") = std::numeric_limits<double>::quiet_NaN(),
           R"doc(One helm cycle: behaviors, arbitration, transitions.

Parameters
----------
state : array_like, shape (12,)
    The vehicle's (estimated) state in DOF order.
time_s, dt_s : float
    Mission time and time since the last step, s.
altitude_m : float
    Height above the seabed, m (NaN: unknown).

Returns
-------
dict
    {state, mode, progress, transitioned, setpoint: {dof: value}, owners: {dof: name}}.
)doc")
      .def("request_transition", [](Helm& h, const std::string& state) {
             TransitionResult r = h.request_transition(state);
             return py::make_tuple(r.accepted, r.reason);
           }, py::arg("state"), R"doc(Operator request for a state change (applied at the next step).

Parameters
----------
state : str
    The helm state to go to.

Returns
-------
tuple of (bool, str)
    (accepted, reason).
)doc")
      .def("sensor_update", &Helm::sensor_update, py::arg("sensor"), py::arg("time_s"),
           R"doc(Report a sensor's reading (for sensor-timeout behaviors).

Parameters
----------
sensor : str
    The sensor's name.
time_s : float
    Time of the reading, s.
)doc")
      .def_property_readonly("state", [](const Helm& h) { return h.state_name(); })
      .def_property_readonly("states", [](const Helm& h) {
             py::list out;
             for (const auto& s : h.config().states) out.append(s.name);
             return out;
           })
      .def("owner", [](const Helm& h, const std::string& dof) { return h.owner_name(dof_from_string(dof, "dof")); },
           py::arg("dof"), R"doc(Who set a DOF in the last cycle.

Parameters
----------
dof : str
    DOF name or alias.

Returns
-------
str
    A behavior name, 'hold', 'last' or 'none'.
)doc")
      .def("owner_code_name", &Helm::owner_code_name, py::arg("code"), R"doc(Name of an owner code.

Parameters
----------
code : int
    As in the log column helm_owner (-1 last, -2 hold, -3 none).

Returns
-------
str
)doc")
      .def_property_readonly("owner_names", [](const Helm& h) {
             py::list out;
             for (const auto& b : h.behaviors()) out.append(b->name());
             return out;
           }, "Behavior names by owner code (log column helm_owner); -1 last, -2 hold, -3 none.")
      .def("behavior", &Helm::behavior, py::arg("name"), R"doc(A behavior of the helm.

Parameters
----------
name : str
    The behavior's name in the mission.

Returns
-------
Behavior
)doc")
      .def("behavior_status", [](const Helm& h, const std::string& name) {
             const int i = h.find_behavior(name);
             if (i < 0) throw InputError("name", name, "no behavior of that name in this helm");
             return py::make_tuple(h.behavior_status(i), std::string(h.behavior_reason(i)));
           }, py::arg("name"), R"doc(What a behavior reported in the last step.

Parameters
----------
name : str
    The behavior's name.

Returns
-------
tuple of (BehaviorStatus, str)
    (status, reason).
)doc")
      .def_property_readonly("behaviors", &Helm::behaviors)
      .def_property_readonly("history", [](const Helm& h) {
             py::list out;
             for (const auto& t : h.history()) {
               out.append(py::make_tuple(t.time_s, t.from >= 0 ? h.state_name(t.from) : std::string(),
                                         h.state_name(t.to), std::string(to_string(t.cause)), std::string(t.reason)));
             }
             return out;
           }, "Transitions: (time_s, from, to, cause, reason).")
      .def("set_entry_hook", [](Helm& h, const std::string& state, py::function f) {
             auto* held = new py::object(f);  // owned by the hook for the helm's life
             std::shared_ptr<py::object> keep(held, [](py::object* o) { py::gil_scoped_acquire g; delete o; });
             h.set_entry_hook(state, [keep, &h](const HelmTransition& t) {
               py::gil_scoped_acquire g;
               try {
                 (*keep)(t.from >= 0 ? h.state_name(t.from) : std::string(), h.state_name(t.to), std::string(to_string(t.cause)));
               } catch (py::error_already_set&) {
               }
             });
           }, py::arg("state"), py::arg("hook"), R"doc(Call a hook on entering a state.

Parameters
----------
state : str
    The helm state.
hook : callable
    hook(from_state, to_state, cause).
)doc")
      .def("set_exit_hook", [](Helm& h, const std::string& state, py::function f) {
             std::shared_ptr<py::object> keep(new py::object(f), [](py::object* o) { py::gil_scoped_acquire g; delete o; });
             h.set_exit_hook(state, [keep, &h](const HelmTransition& t) {
               py::gil_scoped_acquire g;
               try {
                 (*keep)(h.state_name(t.from), h.state_name(t.to), std::string(to_string(t.cause)));
               } catch (py::error_already_set&) {
               }
             });
           }, py::arg("state"), py::arg("hook"), R"doc(Call a hook on leaving a state.

Parameters
----------
state : str
    The helm state.
hook : callable
    hook(from_state, to_state, cause).
)doc");

  py::class_<ThrusterFault>(m, "ThrusterFault",
                            "A thruster that gives no thrust from from_s until to_s (s from the start; simulation only).")
      .def(py::init([](const std::string& thruster, const py::object& from_s, const py::object& to_s) {
             ThrusterFault f;
             f.thruster = thruster;
             f.from_s = py_args::number(from_s, "from_s");
             f.to_s = py_args::number(to_s, "to_s");
             check_fault_window("ThrusterFault", f.from_s, f.to_s);
             return f;
           }),
           py::arg("thruster"), py::arg("from_s") = 0.0, py::arg("to_s") = kInf)
      .def_readonly("thruster", &ThrusterFault::thruster)
      .def_readonly("from_s", &ThrusterFault::from_s)
      .def_readonly("to_s", &ThrusterFault::to_s)
      .def("__repr__", [](const ThrusterFault& f) {
        return "ThrusterFault('" + f.thruster + "', from_s=" + format_number(f.from_s) + ", to_s=" + format_number(f.to_s) + ")";
      });
  py::class_<SensorFault>(m, "SensorFault",
                          "A sensor's outage (offset None) or offset (depth m; DVL m/s in its frame; AHRS rpy rad; "
                          "USBL NED m) from from_s until to_s (s from the start; simulation only).")
      .def(py::init([](const std::string& sensor, const py::object& from_s, const py::object& to_s,
                       const py::object& offset) {
             SensorFault f;
             const auto type = sensor_type_from_string(sensor);
             if (!type) throw InputError("sensor", sensor, std::string("expected ") + kSensorTypeNames);
             f.sensor = *type;
             f.from_s = py_args::number(from_s, "from_s");
             f.to_s = py_args::number(to_s, "to_s");
             check_fault_window("SensorFault", f.from_s, f.to_s);
             if (!offset.is_none()) {
               f.kind = SensorFaultKind::offset;
               if (!sensor_fault_offset_allowed(f.sensor))
                 throw InputError("offset", sensor, "an offset applies to depth, dvl, ahrs or usbl");
               if (f.sensor == SensorType::depth) f.offset.x() = py_args::number(offset, "offset");
               else f.offset = py_args::vector<3>(offset, "offset");
             }
             return f;
           }),
           py::arg("sensor"), py::arg("from_s") = 0.0, py::arg("to_s") = kInf, py::arg("offset") = py::none())
      .def_property_readonly("sensor", [](const SensorFault& f) { return std::string(to_string(f.sensor)); })
      .def_property_readonly("kind", [](const SensorFault& f) { return std::string(to_string(f.kind)); })
      .def_readonly("from_s", &SensorFault::from_s)
      .def_readonly("to_s", &SensorFault::to_s)
      .def_property_readonly("offset", [](const SensorFault& f) { return Vector3(f.offset); })
      .def("__repr__", [](const SensorFault& f) {
        return std::string("SensorFault('") + to_string(f.sensor) + "', " + to_string(f.kind) +
               ", from_s=" + format_number(f.from_s) + ", to_s=" + format_number(f.to_s) + ")";
      });
  py::class_<MotorLinkFault>(m, "MotorLinkFault",
                             "The motor-controller link carrying nothing either way from from_s until to_s (s from the "
                             "start; simulation only): the board keeps its last commands for its channel timeout (3 s), "
                             "then neutral; the loop declares the link lost after 0.4 s without telemetry, goes to the "
                             "helm's fail state and holds thrust at zero.")
      .def(py::init([](const py::object& from_s, const py::object& to_s) {
             MotorLinkFault f;
             f.from_s = py_args::number(from_s, "from_s");
             f.to_s = py_args::number(to_s, "to_s");
             check_fault_window("MotorLinkFault", f.from_s, f.to_s);
             return f;
           }),
           py::arg("from_s") = 0.0, py::arg("to_s") = kInf)
      .def_readonly("from_s", &MotorLinkFault::from_s)
      .def_readonly("to_s", &MotorLinkFault::to_s)
      .def("__repr__", [](const MotorLinkFault& f) {
        return "MotorLinkFault(from_s=" + format_number(f.from_s) + ", to_s=" + format_number(f.to_s) + ")";
      });
  py::class_<MissionFaults>(m, "MissionFaults", "The faults a simulated mission injects (simulation.faults).")
      .def(py::init([](std::vector<ThrusterFault> thrusters, std::vector<SensorFault> sensors,
                       std::vector<MotorLinkFault> motor_link) {
             return MissionFaults{std::move(thrusters), std::move(sensors), std::move(motor_link)};
           }),
           py::arg("thrusters") = std::vector<ThrusterFault>{}, py::arg("sensors") = std::vector<SensorFault>{},
           py::arg("motor_link") = std::vector<MotorLinkFault>{})
      .def_readonly("thrusters", &MissionFaults::thrusters)
      .def_readonly("sensors", &MissionFaults::sensors)
      .def_readonly("motor_link", &MissionFaults::motor_link)
      .def("__repr__", [](const MissionFaults& f) {
        return "MissionFaults(" + std::to_string(f.thrusters.size()) + " thruster, " +
               std::to_string(f.sensors.size()) + " sensor, " + std::to_string(f.motor_link.size()) +
               " motor link faults)";
      });

  py::class_<MountErrors>(m, "MountErrors", R"doc(
The simulated sensors' true mountings' departure from the vehicle file's (simulation.mount_errors;
simulation only: the navigation filter keeps the file's mountings). dvl_rpy_rad: roll, pitch, yaw
(rad) of the true DVL mount after the file's (R_true = R_file · Rz Ry Rx); dvl_scale: added to the
DVL's scale-factor error (0.01 = +1 %); dvl_time_offset_s: stamp minus true time of each DVL
velocity, s (> 0: stamped late); gps_lever_arm_m: true antenna minus the file's, body frame, m;
depth_offset_m: zero offset added to the pressure sensor's depth, m; mag_rpy_rad: roll, pitch, yaw
of the true magnetometer mount after the file's; mag_hard_iron_T: hard iron added to the unit's,
its frame, T; mag_soft_iron: (3, 3) symmetric soft-iron deviation added to the unit's (W = I + D).)doc")
      .def(py::init([](const py::object& dvl_rpy_rad, double dvl_scale, double dvl_time_offset_s,
                       const py::object& gps_lever_arm_m, double depth_offset_m, const py::object& mag_rpy_rad,
                       const py::object& mag_hard_iron_T, const py::object& mag_soft_iron) {
             MountErrors e;
             e.mag_rpy_rad = py_args::vector<3>(mag_rpy_rad, "mag_rpy_rad");
             e.mag_hard_iron_T = py_args::vector<3>(mag_hard_iron_T, "mag_hard_iron_T");
             if (!mag_soft_iron.is_none()) {
               const Matrix3 d = py_args::matrix<3, 3>(mag_soft_iron, "mag_soft_iron");
               if (!d.allFinite() || !d.isApprox(d.transpose(), 1e-12) || !(d.cwiseAbs().maxCoeff() < 0.5))
                 throw InputError("mag_soft_iron", "(not symmetric, not finite or an entry >= 0.5)",
                                  "expected a symmetric (3, 3) deviation with entries in (-0.5, 0.5)");
               e.mag_soft_iron = d;
             }
             e.dvl_rpy_rad = py_args::vector<3>(dvl_rpy_rad, "dvl_rpy_rad");
             e.dvl_scale = dvl_scale;
             e.dvl_time_offset_s = dvl_time_offset_s;
             e.gps_lever_arm_m = py_args::vector<3>(gps_lever_arm_m, "gps_lever_arm_m");
             e.depth_offset_m = depth_offset_m;
             if (!(std::fabs(dvl_scale) < 0.5))
               throw InputError("dvl_scale", format_number(dvl_scale), "must be in (-0.5, 0.5)");
             if (!(std::fabs(dvl_time_offset_s) <= 5.0))
               throw InputError("dvl_time_offset_s", format_number(dvl_time_offset_s), "must be in [-5, 5] s");
             if (!std::isfinite(depth_offset_m))
               throw InputError("depth_offset_m", format_number(depth_offset_m), "must be finite");
             return e;
           }),
           py::arg("dvl_rpy_rad") = py::make_tuple(0.0, 0.0, 0.0), py::arg("dvl_scale") = 0.0,
           py::arg("dvl_time_offset_s") = 0.0, py::arg("gps_lever_arm_m") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("depth_offset_m") = 0.0, py::arg("mag_rpy_rad") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("mag_hard_iron_T") = py::make_tuple(0.0, 0.0, 0.0), py::arg("mag_soft_iron") = py::none())
      .def_property_readonly("dvl_rpy_rad", [](const MountErrors& e) { return Vector3(e.dvl_rpy_rad); })
      .def_readonly("dvl_scale", &MountErrors::dvl_scale)
      .def_readonly("dvl_time_offset_s", &MountErrors::dvl_time_offset_s)
      .def_property_readonly("gps_lever_arm_m", [](const MountErrors& e) { return Vector3(e.gps_lever_arm_m); })
      .def_readonly("depth_offset_m", &MountErrors::depth_offset_m)
      .def_property_readonly("mag_rpy_rad", [](const MountErrors& e) { return Vector3(e.mag_rpy_rad); })
      .def_property_readonly("mag_hard_iron_T", [](const MountErrors& e) { return Vector3(e.mag_hard_iron_T); })
      .def_property_readonly("mag_soft_iron", [](const MountErrors& e) { return Matrix3(e.mag_soft_iron); })
      .def("any", &MountErrors::any, "Whether any error is non-zero.")
      .def("__repr__", [](const MountErrors& e) {
        return "MountErrors(dvl_rpy_rad=[" + format_number(e.dvl_rpy_rad.x()) + ", " + format_number(e.dvl_rpy_rad.y()) +
               ", " + format_number(e.dvl_rpy_rad.z()) + "], dvl_scale=" + format_number(e.dvl_scale) +
               ", dvl_time_offset_s=" + format_number(e.dvl_time_offset_s) + ", gps_lever_arm_m=[" +
               format_number(e.gps_lever_arm_m.x()) + ", " + format_number(e.gps_lever_arm_m.y()) + ", " +
               format_number(e.gps_lever_arm_m.z()) + "], depth_offset_m=" + format_number(e.depth_offset_m) +
               (e.mag_rpy_rad.isZero(0.0) && e.mag_hard_iron_T.isZero(0.0) && e.mag_soft_iron.isZero(0.0)
                    ? std::string() : ", magnetometer errors") + ")";
      });

  py::class_<Mission>(m, "Mission", "A mission file (docs/missions.md), loaded strictly.")
      .def_readonly("name", &Mission::name)
      .def_readonly("source", &Mission::source)
      .def_readonly("vehicle_path", &Mission::vehicle_path)
      .def_property_readonly("datum", [](const Mission& ms) -> py::object {
             if (!ms.datum) return py::none();
             return py::make_tuple(ms.datum->lat_deg, ms.datum->lon_deg, ms.datum->h_m);
           }, "(lat_deg, lon_deg, h_m) or None.")
      .def_property_readonly("waypoints", [](const Mission& ms) {
             py::dict d;
             const auto lists = waypoints_ned(ms);
             for (std::size_t k = 0; k < lists.size(); ++k) {
               const auto& w = lists[k];
               Eigen::MatrixXd p(static_cast<Eigen::Index>(w.size()), 3);
               for (std::size_t i = 0; i < w.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = w[i].transpose();
               d[py::str(ms.waypoints[k].name)] = p;
             }
             return d;
           }, "{list name: (n, 3) NED m about the datum}.")
      .def_property_readonly("behaviors", [](const Mission& ms) {
             py::list out;
             for (const auto& b : ms.behaviors) out.append(py::make_tuple(b.name, b.type));
             return out;
           }, "[(instance name, type)].")
      .def_property_readonly("states", [](const Mission& ms) {
             py::list out;
             for (const auto& s : ms.helm.states) out.append(s.name);
             return out;
           })
      .def_property_readonly("initial", [](const Mission& ms) { return ms.helm.initial; })
      .def_property_readonly("simulation", [](const Mission& ms) {
             const MissionSimulation& s = ms.simulation;
             py::dict d;
             d["duration_s"] = s.duration_s;
             d["control_rate_Hz"] = s.control_rate_Hz;
             d["physics_rate_Hz"] = s.physics_rate_Hz;
             d["thruster_time_constant_s"] = s.thruster_time_constant_s;
             d["initial_state"] = Vector12(s.initial_state);
             d["seabed_depth_m"] = s.seabed_depth_m;
             d["current_ned_m_s"] = Vector3(s.current_ned_m_s);
             d["slew_limits"] = s.slew_limits;
             d["end_state"] = s.end_state;
             d["end_after_s"] = s.end_after_s;
             d["faults"] = s.faults;
             d["mount_errors"] = s.mount_errors;
             return d;
           }, "How `mvp-gnc sim` runs it (docs/missions.md, simulation).")
      .def_property_readonly("health", [](const Mission& ms) {
             const HealthConfig& h = ms.helm.health;
             py::dict d;
             d["fail_state"] = h.fail_state;
             d["max_roll_pitch_deg"] = h.max_roll_pitch_rad * 180.0 / kPi;
             d["attitude_for_s"] = h.attitude_for_s;
             d["max_depth_m"] = h.max_depth_m;
             d["stall_s"] = h.stall_s;
             d["stall_distance_m"] = h.stall_distance_m;
             d["max_position_std_m"] = h.max_position_std_m;
             d["max_cross_track_m"] = h.max_cross_track_m;
             d["cross_track_for_s"] = h.cross_track_for_s;
             d["cross_track_sigma"] = h.cross_track_sigma;
             d["thruster_failure"] = h.thruster_failure;
             return d;
           }, "The vehicle-health watchdog (docs/missions.md, health); fail_state '' = off.")
      .def("vehicle", &load_mission_vehicle,
           "The mission's vehicle (its file), thruster slew limits removed when simulation.slew_limits is false.")
      .def("build_helm", [](const Mission& ms, const Vehicle& v) { return build_helm(ms, v, default_registry()); },
           py::arg("vehicle"), "A new helm for this mission on `vehicle` (behaviors from the registry).");
  // Loading from Python also converts the waypoint lists once, so that a bad datum or geodetic
  // point is reported when the mission is loaded rather than when its helm is built.
  m.def("load_mission", [](const std::string& path) {
          Mission ms = load_mission(path);
          waypoints_ned(ms);
          return ms;
        }, py::arg("path"),
        "Loads a mission YAML strictly (raises ConfigError listing every violation).");
  m.def("load_mission_from_string", [](const std::string& yaml, const std::string& source, const std::string& base_dir) {
          Mission ms = load_mission_from_string(yaml, source, base_dir);
          waypoints_ned(ms);
          return ms;
        }, py::arg("yaml"), py::arg("source") = "<string>", py::arg("base_dir") = ".",
        R"doc(Load and validate a mission from YAML text (see load_mission for files).

Parameters
----------
yaml : str or bytes
    The mission YAML.
source : str
    Name used in error messages.
base_dir : str
    Folder the mission's relative paths (its vehicle file) are resolved against.

Returns
-------
Mission
    ConfigError, listing every violation, otherwise.
)doc");
}
