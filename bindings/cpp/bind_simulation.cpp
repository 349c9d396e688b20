#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "mvp/simulation/sensors.hpp"
#include "mvp/simulation/simulator.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

Eigen::Vector4d wxyz(const Quaternion& q) { return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()); }

// A Python-owned Simulator that remembers its thruster names (thrusters by name or index).
struct PySimulator {
  std::vector<std::string> names;
  Simulator sim;
  PySimulator(const Vehicle& v, const SimulatorSettings& s) : sim(v, s) {
    for (const ThrusterConfig& t : v.thrusters) names.push_back(t.name);
  }
  int index(const py::object& which) const {
    if (py::isinstance<py::str>(which)) {
      const std::string name = which.cast<std::string>();
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (names[k] == name) return static_cast<int>(k);
      }
      throw InputError("thruster", name, "unknown thruster");
    }
    return py_args::integer(which, "thruster");
  }
};

void bind_sensors(py::module_& m);  // below

}  // namespace

void bind_simulation(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "simulation", "Simulation: 6-DOF vehicle simulator, sensor models (IMU, DVL, depth, AHRS, "
      "GPS, USBL, magnetometer) and faults.");
  py::class_<SimulatorSettings>(m, "SimulatorSettings", "Settings of the simulator.")
      .def(py::init([](double dt, double thruster_time_constant, const py::object& current,
                       std::uint64_t seed) {
             SimulatorSettings s;
             s.dt_s = dt;
             s.thruster_time_constant_s = thruster_time_constant;
             s.current_ned_m_s = py_args::vector<3>(current, "current");
             s.seed = seed;
             return s;
           }),
           py::arg("dt") = SimulatorSettings{}.dt_s, py::arg("thruster_time_constant") = SimulatorSettings{}.thruster_time_constant_s,
           py::arg("current") = py::make_tuple(0.0, 0.0, 0.0), py::arg("seed") = 0)
      .def_readwrite("dt_s", &SimulatorSettings::dt_s, "RK4 step, s (> 0).")
      .def_readwrite("thruster_time_constant_s", &SimulatorSettings::thruster_time_constant_s,
                     "First-order lag on thruster force, s (0: instantaneous).")
      .def_property("current_ned_m_s",
                    [](const SimulatorSettings& s) { return s.current_ned_m_s; },
                    [](SimulatorSettings& s, const py::object& c) {
                      s.current_ned_m_s = py_args::vector<3>(c, "current_ned_m_s");
                    },
                    "(3,) ocean current, NED, m/s.")
      .def_readwrite("seed", &SimulatorSettings::seed);

  py::class_<SimState>(m, "SimState", "Simulator state: everything needed to restart a run.")
      .def_readonly("time_s", &SimState::time_s)
      .def_property_readonly("position_m", [](const SimState& s) { return s.position_m; },
                             "(3,) CG position, NED, m.")
      .def_property_readonly("quaternion_wxyz", [](const SimState& s) { return wxyz(s.orientation); },
                             "(4,) orientation body → NED, (w, x, y, z).")
      .def_property_readonly("velocity", [](const SimState& s) { return s.velocity; },
                             "(6,) ν = (u v w p q r), body frame, relative to the ground.")
      .def_property_readonly("thruster_forces_N", [](const SimState& s) { return s.thruster_forces_N; },
                             "(N,) actual (lagged) thruster forces, N.")
      .def_property_readonly("servo_angles_rad", [](const SimState& s) { return s.servo_angles_rad; },
                             "(N,) actual servo angles, rad (0 for fixed thrusters).")
      .def("__repr__", [](const SimState& s) {
        return "SimState(t=" + format_number(s.time_s) + " s, position_m=[" +
               format_short(s.position_m.x()) + ", " + format_short(s.position_m.y()) + ", " +
               format_short(s.position_m.z()) + "])";
      });

  py::class_<PySimulator>(m, "Simulator", R"doc(
6-DOF AUV simulator after Fossen: M ν̇ + C(ν)ν + D(ν_r)ν_r + g(η) = τ with rigid-body and added-mass
Coriolis (Munk moment), linear + quadratic damping and added-mass terms on the velocity relative to the
ocean current, weight at the CG and buoyancy at the CB scaled by the hull's submerged fraction at the
surface; thrusters with a first-order lag on the thrust-curve force, rate- and angle-limited servos,
failure injection; fixed-step RK4. World NED, body FRD about the CG, SI units, radians. The equations
are in cpp/include/mvp/simulation/simulator.hpp.
)doc")
      .def(py::init([](const Vehicle& v, double dt, double thruster_time_constant,
                       const py::object& current, std::uint64_t seed) {
             SimulatorSettings s;
             s.dt_s = dt;
             s.thruster_time_constant_s = thruster_time_constant;
             s.current_ned_m_s = py_args::vector<3>(current, "current");
             s.seed = seed;
             return new PySimulator(v, s);
           }),
           py::arg("vehicle"), py::arg("dt") = SimulatorSettings{}.dt_s, py::arg("thruster_time_constant") = SimulatorSettings{}.thruster_time_constant_s,
           py::arg("current") = py::make_tuple(0.0, 0.0, 0.0), py::arg("seed") = 0,
           R"doc(A plant for a vehicle.

Parameters
----------
vehicle : Vehicle
    From load_vehicle().
dt : float
    RK4 step, s.
thruster_time_constant : float
    First-order lag of the thrusters, s.
current : array_like, shape (3,)
    Ocean current, NED m/s.
seed : int
    Seed of the plant's random draws.
)doc")
      .def(py::init([](const Vehicle& v, const SimulatorSettings& s) { return new PySimulator(v, s); }),
           py::arg("vehicle"), py::arg("settings"), R"doc(A plant for a vehicle, from settings.

Parameters
----------
vehicle : Vehicle
    From load_vehicle().
settings : SimulatorSettings
    dt_s, thruster_time_constant_s, current_ned_m_s, seed, ...
)doc")
      .def("reset",
           [](PySimulator& p, const py::object& state) {
             p.sim.reset(state.is_none() ? Vector12::Zero() : py_args::vector<12>(state, "dof_state"));
           },
           py::arg("dof_state") = py::none(), R"doc(Start again: forces 0, servos 0, t = 0.

Parameters
----------
dof_state : array_like, shape (12,), optional
    x y z roll pitch yaw (NED m, ZYX Euler rad) u v w p q r (body m/s, rad/s); None: at rest at
    the origin.
)doc")
      .def("set_state", [](PySimulator& p, const SimState& s) { p.sim.set_state(s); },
           py::arg("state"), R"doc(Restore a state.

Parameters
----------
state : SimState
    Taken from the ``state`` property earlier.
)doc")
      .def("set_commands",
           [](PySimulator& p, const py::object& commands, const py::object& servo_setpoints) {
             const long n = p.sim.num_thrusters();
             const Eigen::VectorXd c = py_args::dynamic_vector(commands, "commands", n);
             const Eigen::VectorXd s = servo_setpoints.is_none()
                                           ? Eigen::VectorXd(p.sim.servo_setpoints_rad())
                                           : py_args::dynamic_vector(servo_setpoints,
                                                                     "servo_setpoints", n);
             return p.sim.set_commands(c, s);
           },
           py::arg("commands"), py::arg("servo_setpoints") = py::none(),
           R"doc(Set the thruster commands and servo setpoints.

Parameters
----------
commands : array_like, shape (N,)
    Per thruster, normalised, through its thrust curve; NaN stops a thruster.
servo_setpoints : array_like, shape (N,), optional
    rad (ignored for fixed thrusters; NaN holds a servo); None keeps the current setpoints.

Returns
-------
Status
    ok; saturated when values were clamped to their range; fallback for NaN entries.
)doc")
      .def("step", [](PySimulator& p, double duration) { return p.sim.step(duration); },
           py::arg("duration"), R"doc(Advance the plant in RK4 steps of dt (the last shortened).

Parameters
----------
duration : float
    Simulated time to advance, s.

Returns
-------
Status
    ok; fallback (state unchanged) on a negative or non-finite duration.
)doc")
      .def_property_readonly("state", [](const PySimulator& p) { return p.sim.state(); },
                             "SimState (a copy).")
      .def_property_readonly("dof_state", [](const PySimulator& p) { return p.sim.dof_state(); },
                             "(12,) x y z roll pitch yaw u v w p q r.")
      .def_property_readonly("time", [](const PySimulator& p) { return p.sim.state().time_s; },
                             "Simulated time, s.")
      .def_property_readonly("thrust_wrench_body",
                             [](const PySimulator& p) { return p.sim.thrust_wrench_body(); },
                             "(6,) body-frame wrench of the actual thruster forces (N, N·m).")
      .def_property_readonly("restoring_wrench_body",
                             [](const PySimulator& p) { return p.sim.restoring_wrench_body(); },
                             "(6,) body-frame restoring wrench −g(η) (weight and buoyancy).")
      .def_property_readonly("acceleration", [](const PySimulator& p) { return p.sim.acceleration(); },
                             "(6,) ν̇ at the current state.")
      .def_property("current", [](const PySimulator& p) { return p.sim.current(); },
                    [](PySimulator& p, const py::object& c) {
                      const Vector3 v = py_args::vector<3>(c, "current");
                      if (!v.allFinite()) throw InputError("current", "(not finite)", "must be finite");
                      p.sim.set_current(v);
                    },
                    "(3,) ocean current, NED, m/s.")
      .def("set_current",
           [](PySimulator& p, const py::object& c) {
             const Vector3 v = py_args::vector<3>(c, "current");
             if (!v.allFinite()) throw InputError("current", "(not finite)", "must be finite");
             p.sim.set_current(v);
           },
           py::arg("current"), R"doc(Set the ocean current.

Parameters
----------
current : array_like, shape (3,)
    World frame (NED), m/s.
)doc")
      .def("set_thruster_failed",
           [](PySimulator& p, const py::object& which, bool failed) {
             p.sim.set_thruster_failed(p.index(which), failed);
           },
           py::arg("thruster"), py::arg("failed") = true,
           R"doc(Fail (zero force at once) or restore a thruster.

Parameters
----------
thruster : str or int
    Name or index.
failed : bool
    True: failed; False: restored.
)doc")
      .def("thruster_failed",
           [](const PySimulator& p, const py::object& which) {
             return p.sim.thruster_failed(p.index(which));
           },
           py::arg("thruster"), R"doc(Whether a thruster is failed.

Parameters
----------
thruster : str or int
    Name or index.

Returns
-------
bool
)doc")
      .def_property_readonly("submerged_fraction",
                             [](const PySimulator& p) { return p.sim.submerged_fraction(); })
      .def_property_readonly("energy", [](const PySimulator& p) { return p.sim.energy_J(); },
                             "½νᵀMν − W z + B₀ Φ(z_b), J.")
      .def_property_readonly("mass_matrix", [](const PySimulator& p) { return p.sim.mass_matrix(); },
                             "(6, 6) M = M_RB + M_A.")
      .def_property_readonly("target_forces_N",
                             [](const PySimulator& p) { return p.sim.target_forces_N(); })
      .def_property_readonly("num_thrusters", [](const PySimulator& p) { return p.sim.num_thrusters(); })
      .def_property_readonly("dt", [](const PySimulator& p) { return p.sim.settings().dt_s; })
      .def_property_readonly("thruster_names", [](const PySimulator& p) { return p.names; });

  bind_sensors(m);
}

// ---- simulated sensors (simulation/sensors.hpp) ---------------------------------------------------
namespace {

// The mount of a settings struct as two (3,) properties and a read-only Pose.
template <class S>
void mount_properties(py::class_<S>& c) {
  c.def_property("mount_position_m", [](const S& s) { return s.mount.position_m; },
                 [](S& s, const py::object& v) { s.mount.position_m = py_args::vector<3>(v, "mount_position_m"); },
                 "(3,) sensor origin in the body frame (FRD, about the CG), m.")
      .def_property("mount_rpy_rad", [](const S& s) { return s.mount.rpy(); },
                    [](S& s, const py::object& v) {
                      s.mount.orientation = quaternion_from_euler(py_args::vector<3>(v, "mount_rpy_rad"));
                    },
                    "(3,) ZYX roll, pitch, yaw of the sensor frame in the body frame, rad.")
      .def_property_readonly("mount", [](const S& s) { return s.mount; }, "Pose in the body frame.");
}

// Keyword construction: any field by name (unknown names raise ValueError naming them).
template <class S>
S settings_from(S s, const py::kwargs& kw, const char* what) {
  py::object obj = py::cast(s);
  for (auto item : kw) {
    const std::string key = item.first.cast<std::string>();
    if (!py::hasattr(obj, key.c_str()) || key == "mount") {
      throw InputError(std::string(what) + "." + key, py::repr(item.second).cast<std::string>(),
                       "unknown setting");
    }
    obj.attr(key.c_str()) = item.second;
  }
  return obj.cast<S>();
}

// Truth arrays (N rows) as SensorTruth, with shapes checked.
struct TruthArrays {
  py::array_t<double, py::array::c_style | py::array::forcecast> t, p, q, v, a, w;
  py::ssize_t n = 0;
  static void check(const py::array& x, const char* name, py::ssize_t n, py::ssize_t cols) {
    const bool ok = cols == 0 ? (x.ndim() == 1 && x.shape(0) == n)
                              : (x.ndim() == 2 && x.shape(0) == n && x.shape(1) == cols);
    if (!ok) {
      throw InputError(name, "shape " + py_args::shape_text(x),
                       cols == 0 ? "expected shape (" + std::to_string(n) + ",)"
                                 : "expected shape (" + std::to_string(n) + ", " + std::to_string(cols) + ")");
    }
  }
  explicit TruthArrays(const py::dict& d) {
    const char* keys[] = {"time_s", "position_m", "quaternion_wxyz", "velocity",
                          "linear_acceleration_body", "angular_acceleration_body"};
    for (const char* k : keys) {
      if (!d.contains(k)) throw InputError(std::string("truth.") + k, "(missing)", "expected an array");
    }
    t = py_args::as_array(d["time_s"], "truth.time_s");
    if (t.ndim() != 1) throw InputError("truth.time_s", "shape " + py_args::shape_text(t), "expected shape (N,)");
    n = t.shape(0);
    p = py_args::as_array(d["position_m"], "truth.position_m");
    q = py_args::as_array(d["quaternion_wxyz"], "truth.quaternion_wxyz");
    v = py_args::as_array(d["velocity"], "truth.velocity");
    a = py_args::as_array(d["linear_acceleration_body"], "truth.linear_acceleration_body");
    w = py_args::as_array(d["angular_acceleration_body"], "truth.angular_acceleration_body");
    check(p, "truth.position_m", n, 3);
    check(q, "truth.quaternion_wxyz", n, 4);
    check(v, "truth.velocity", n, 6);
    check(a, "truth.linear_acceleration_body", n, 3);
    check(w, "truth.angular_acceleration_body", n, 3);
  }
  SensorTruth row(py::ssize_t k) const {
    SensorTruth s;
    s.time_s = t.at(k);
    s.position_m = Vector3(p.at(k, 0), p.at(k, 1), p.at(k, 2));
    s.orientation = Quaternion(q.at(k, 0), q.at(k, 1), q.at(k, 2), q.at(k, 3)).normalized();
    for (int i = 0; i < 6; ++i) s.velocity[i] = v.at(k, i);
    s.linear_acceleration_body = Vector3(a.at(k, 0), a.at(k, 1), a.at(k, 2));
    s.angular_acceleration_body = Vector3(w.at(k, 0), w.at(k, 1), w.at(k, 2));
    return s;
  }
};

py::array_t<double> rows3(const std::vector<Vector3>& v) {
  py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int i = 0; i < 3; ++i) o(static_cast<py::ssize_t>(k), i) = v[k][i];
  return out;
}

const char* kRunDoc = R"doc(
Sample a recorded true trajectory (a dict of arrays, N rows, as made by
mvp_gnc.sensors.record_truth): time_s (N,) s, position_m (N, 3) NED, quaternion_wxyz (N, 4) body →
NED, velocity (N, 6) body u v w p q r, linear_acceleration_body (N, 3) m/s², angular_acceleration_body
(N, 3) rad/s². Every row is shown to the model; a sample is taken at each row where one is due (the
model's rate on the rows' clock). Returns a dict of arrays with one row per sample.
)doc";

void bind_sensors(py::module_& m) {
  py::class_<SensorEnvironment>(m, "SensorEnvironment", "What the sensors know of the world.")
      .def(py::init([](double seafloor_depth_m, double water_density_kg_m3, double atmospheric_pressure_Pa) {
             return SensorEnvironment{seafloor_depth_m, water_density_kg_m3, atmospheric_pressure_Pa};
           }),
           py::arg("seafloor_depth_m") = 100.0, py::arg("water_density_kg_m3") = 1025.0,
           py::arg("atmospheric_pressure_Pa") = 101325.0)
      .def_readwrite("seafloor_depth_m", &SensorEnvironment::seafloor_depth_m, "Flat seafloor, NED z, m.")
      .def_readwrite("water_density_kg_m3", &SensorEnvironment::water_density_kg_m3, "kg/m³.")
      .def_readwrite("atmospheric_pressure_Pa", &SensorEnvironment::atmospheric_pressure_Pa, "Pa.")
      .def_property("usbl_transceiver_ned_m",
                    [](const SensorEnvironment& e) { return e.usbl_transceiver_ned_m; },
                    [](SensorEnvironment& e, const py::object& v) {
                      e.usbl_transceiver_ned_m = py_args::vector<3>(v, "usbl_transceiver_ned_m");
                    },
                    "(3,) topside USBL transceiver, NED, m.");

  py::class_<ImuSettings> imu(m, "ImuSettings", R"doc(
IMU model settings (1σ figures; densities per √Hz). ImuSettings(**fields) or ImuSettings.preset(name)
with name `mems` (Xsens MTi-630 class) or `tactical` (Honeywell HG1700 class). Sources:
docs/navigation_sensors.md.
)doc");
  imu.def(py::init([](const py::kwargs& kw) { return settings_from(ImuSettings{}, kw, "imu"); }))
      .def_static("preset", &ImuSettings::preset, py::arg("name"))
      .def_readwrite("rate_Hz", &ImuSettings::rate_Hz, "Sample rate, Hz.")
      .def_readwrite("gyro_noise_rad_s_sqrtHz", &ImuSettings::gyro_noise_rad_s_sqrtHz, "Angle random walk, rad/s/√Hz.")
      .def_readwrite("accel_noise_m_s2_sqrtHz", &ImuSettings::accel_noise_m_s2_sqrtHz, "Velocity random walk, m/s²/√Hz.")
      .def_readwrite("gyro_bias_instability_rad_s", &ImuSettings::gyro_bias_instability_rad_s, "Gauss–Markov σ, rad/s.")
      .def_readwrite("accel_bias_instability_m_s2", &ImuSettings::accel_bias_instability_m_s2, "Gauss–Markov σ, m/s².")
      .def_readwrite("gyro_turn_on_bias_rad_s", &ImuSettings::gyro_turn_on_bias_rad_s, "1σ constant per run, rad/s.")
      .def_readwrite("accel_turn_on_bias_m_s2", &ImuSettings::accel_turn_on_bias_m_s2, "1σ constant per run, m/s².")
      .def_readwrite("gyro_bias_time_constant_s", &ImuSettings::gyro_bias_time_constant_s, "Gauss–Markov τ, s.")
      .def_readwrite("accel_bias_time_constant_s", &ImuSettings::accel_bias_time_constant_s, "Gauss–Markov τ, s.");
  mount_properties(imu);

  py::class_<DvlSettings> dvl(m, "DvlSettings", R"doc(
DVL model settings. DvlSettings(**fields) or DvlSettings.preset(name) with name `a50` (Water Linked
A50, ±1.01 % long-term) or `dvl_0p2` (0.2 %-class, Teledyne RDI Workhorse Navigator 600 kHz).
)doc");
  dvl.def(py::init([](const py::kwargs& kw) { return settings_from(DvlSettings{}, kw, "dvl"); }))
      .def_static("preset", &DvlSettings::preset, py::arg("name"))
      .def_readwrite("rate_Hz", &DvlSettings::rate_Hz, "Ping rate, Hz.")
      .def_readwrite("velocity_noise_m_s", &DvlSettings::velocity_noise_m_s, "Per-axis 1σ, m/s.")
      .def_readwrite("scale_error", &DvlSettings::scale_error, "1σ scale-factor error (0.01 = 1 %).")
      .def_readwrite("max_altitude_m", &DvlSettings::max_altitude_m, "Bottom lock lost above, m.")
      .def_readwrite("min_altitude_m", &DvlSettings::min_altitude_m, "Bottom lock lost below, m.")
      .def_readwrite("dropout_probability", &DvlSettings::dropout_probability, "Per ping, in [0, 1).");
  mount_properties(dvl);

  py::class_<DepthSettings> depth(m, "DepthSettings", "Pressure-depth sensor settings.");
  depth.def(py::init([](const py::kwargs& kw) { return settings_from(DepthSettings{}, kw, "depth"); }))
      .def_readwrite("rate_Hz", &DepthSettings::rate_Hz, "Hz.")
      .def_readwrite("noise_m", &DepthSettings::noise_m, "1σ white noise, m.")
      .def_readwrite("bias_m", &DepthSettings::bias_m, "1σ constant offset per run, m.");
  mount_properties(depth);

  py::class_<GpsSettings> gps(m, "GpsSettings", "GPS settings: a fix only while the antenna is at the surface.");
  gps.def(py::init([](const py::kwargs& kw) { return settings_from(GpsSettings{}, kw, "gps"); }))
      .def_readwrite("rate_Hz", &GpsSettings::rate_Hz, "Hz.")
      .def_readwrite("horizontal_noise_m", &GpsSettings::horizontal_noise_m, "1σ per horizontal axis, m.")
      .def_readwrite("vertical_noise_m", &GpsSettings::vertical_noise_m, "1σ, m.")
      .def_readwrite("max_depth_m", &GpsSettings::max_depth_m, "Fix only while antenna NED z ≤ this, m.");
  mount_properties(gps);

  py::class_<AhrsSettings> ahrs(m, "AhrsSettings", "AHRS settings; AhrsSettings.preset('mems'): 1° magnetic heading.");
  ahrs.def(py::init([](const py::kwargs& kw) { return settings_from(AhrsSettings{}, kw, "ahrs"); }))
      .def_static("preset", &AhrsSettings::preset, py::arg("name"))
      .def_readwrite("rate_Hz", &AhrsSettings::rate_Hz, "Hz.")
      .def_readwrite("heading_noise_rad", &AhrsSettings::heading_noise_rad, "1σ white, rad.")
      .def_readwrite("attitude_noise_rad", &AhrsSettings::attitude_noise_rad, "1σ white on roll and pitch, rad.")
      .def_readwrite("heading_bias_rad", &AhrsSettings::heading_bias_rad, "1σ constant per run, rad.");
  mount_properties(ahrs);

  py::class_<UsblSettings> usbl(m, "UsblSettings",
                                 "USBL settings: σ = √(position_noise_m² + (range_noise_fraction·range)²), "
                                 "fixes delivered latency_s after their stamp.");
  usbl.def(py::init([](const py::kwargs& kw) { return settings_from(UsblSettings{}, kw, "usbl"); }))
      .def_readwrite("rate_Hz", &UsblSettings::rate_Hz, "Hz.")
      .def_readwrite("position_noise_m", &UsblSettings::position_noise_m, "1σ per NED axis at zero range, m.")
      .def_readwrite("range_noise_fraction", &UsblSettings::range_noise_fraction, "1σ fraction of the slant range.")
      .def_readwrite("latency_s", &UsblSettings::latency_s, "Delivery delay after the stamp, s.");
  mount_properties(usbl);
  py::class_<MagnetometerSettings> mag(m, "MagnetometerSettings",
                                       "3-axis magnetometer settings (T): white noise per axis, and the 1σ of the "
                                       "per-run hard iron (per axis) and soft iron (each symmetric entry); "
                                       "MagnetometerSettings.preset('mems').");
  mag.def(py::init([](const py::kwargs& kw) { return settings_from(MagnetometerSettings{}, kw, "magnetometer"); }))
      .def_static("preset", &MagnetometerSettings::preset, py::arg("name"))
      .def_readwrite("rate_Hz", &MagnetometerSettings::rate_Hz, "Hz.")
      .def_readwrite("noise_T", &MagnetometerSettings::noise_T, "White noise per axis per sample, 1σ, T.")
      .def_readwrite("hard_iron_T", &MagnetometerSettings::hard_iron_T, "1σ per axis of the per-run hard iron, T.")
      .def_readwrite("soft_iron", &MagnetometerSettings::soft_iron, "1σ of each soft-iron entry (deviation from I).");
  mount_properties(mag);

  m.def("imu_settings", &imu_settings, py::arg("sensor"), R"doc(ImuSettings of a vehicle's imu sensor (preset, then specs).

Parameters
----------
sensor : Sensor
    A vehicle's sensor of type imu (Vehicle.sensors).

Returns
-------
ImuSettings
    Its noise, rate and mounting as the simulator and the filter use them.
)doc");
  m.def("dvl_settings", &dvl_settings, py::arg("sensor"), R"doc(DvlSettings of a vehicle's dvl sensor.

Parameters
----------
sensor : Sensor
    A vehicle's sensor of type dvl (Vehicle.sensors).

Returns
-------
DvlSettings
    Its noise, rate and mounting as the simulator and the filter use them.
)doc");
  m.def("depth_settings", &depth_settings, py::arg("sensor"), R"doc(DepthSettings of a vehicle's depth sensor.

Parameters
----------
sensor : Sensor
    A vehicle's sensor of type depth (Vehicle.sensors).

Returns
-------
DepthSettings
    Its noise, rate and mounting as the simulator and the filter use them.
)doc");
  m.def("gps_settings", &gps_settings, py::arg("sensor"), R"doc(GpsSettings of a vehicle's gps sensor.

Parameters
----------
sensor : Sensor
    A vehicle's sensor of type gps (Vehicle.sensors).

Returns
-------
GpsSettings
    Its noise, rate and mounting as the simulator and the filter use them.
)doc");
  m.def("ahrs_settings", &ahrs_settings, py::arg("sensor"), R"doc(AhrsSettings of a vehicle's ahrs sensor.

Parameters
----------
sensor : Sensor
    A vehicle's sensor of type ahrs (Vehicle.sensors).

Returns
-------
AhrsSettings
    Its noise, rate and mounting as the simulator and the filter use them.
)doc");
  m.def("usbl_settings", &usbl_settings, py::arg("sensor"), R"doc(UsblSettings of a vehicle's usbl sensor.

Parameters
----------
sensor : Sensor
    A vehicle's sensor of type usbl (Vehicle.sensors).

Returns
-------
UsblSettings
    Its noise, rate and mounting as the simulator and the filter use them.
)doc");

  m.def("magnetometer_settings", &magnetometer_settings, py::arg("sensor"),
        R"doc(MagnetometerSettings of a vehicle's magnetometer sensor (preset, then specs).

Parameters
----------
sensor : Sensor
    A vehicle's sensor of type magnetometer (Vehicle.sensors).

Returns
-------
MagnetometerSettings
    Its noise, per-run iron figures, rate and mounting as the simulator uses them.
)doc");
  auto field_dict = [](const EarthMagneticField& f) {
    py::dict d;
    d["field_ned_T"] = Eigen::Vector3d(f.field_ned_T);
    d["declination_rad"] = f.declination_rad;
    d["inclination_rad"] = f.inclination_rad;
    d["total_T"] = f.total_T;
    d["source"] = f.source;
    return d;
  };
  m.def("magnetic_model_field",
        [field_dict](double lat_deg, double lon_deg, double h_m, double year) -> py::object {
          const auto f = magnetic_model_field(GeodeticPosition{lat_deg, lon_deg, h_m}, year);
          if (!f) return py::none();
          return field_dict(*f);
        },
        py::arg("lat_deg"), py::arg("lon_deg"), py::arg("h_m"), py::arg("year"),
        R"doc(The Earth's main field from GeographicLib's MagneticModel (its default model and data path, or
$GEOGRAPHICLIB_MAGNETIC_PATH), or None when its data is not installed.

Parameters
----------
lat_deg, lon_deg, h_m : float
    WGS84 latitude and longitude (degrees) and height above the ellipsoid (m).
year : float
    Decimal year.

Returns
-------
dict or None
    field_ned_T (3,) T, declination_rad (east of true north +), inclination_rad (down +),
    total_T, source.
)doc");
  m.def("given_magnetic_field",
        [field_dict](double d, double i, double f, const std::string& source) {
          return field_dict(given_magnetic_field(d, i, f, source));
        },
        py::arg("declination_rad"), py::arg("inclination_rad"), py::arg("total_T"), py::arg("source") = "given",
        "The field of a given declination, inclination (rad) and intensity (T), as magnetic_model_field's dict.");
  m.def("default_magnetic_field", [field_dict]() { return field_dict(default_magnetic_field()); },
        "The simulator's field where GeographicLib's magnetic model data is not installed (dict as magnetic_model_field).");
  m.def("earth_magnetic_field",
        [field_dict](double lat_deg, double lon_deg, double h_m, double year) {
          return field_dict(earth_magnetic_field(GeodeticPosition{lat_deg, lon_deg, h_m}, year));
        },
        py::arg("lat_deg"), py::arg("lon_deg"), py::arg("h_m"), py::arg("year"),
        R"doc(magnetic_model_field where its data is installed, else default_magnetic_field() (the simulator's field).

Parameters
----------
lat_deg, lon_deg, h_m : float
    WGS84 latitude and longitude (degrees) and height above the ellipsoid (m).
year : float
    Decimal year.

Returns
-------
dict
    field_ned_T (3,) T, declination_rad, inclination_rad, total_T, source (which of the two).
)doc");

  m.def("sensor_truth",
        [](const PySimulator& p) {
          const SensorTruth t = sensor_truth(p.sim);
          py::dict d;
          d["time_s"] = t.time_s;
          d["position_m"] = Eigen::Vector3d(t.position_m);
          d["quaternion_wxyz"] = wxyz(t.orientation);
          d["velocity"] = Vector6(t.velocity);
          d["linear_acceleration_body"] = Eigen::Vector3d(t.linear_acceleration_body);
          d["angular_acceleration_body"] = Eigen::Vector3d(t.angular_acceleration_body);
          return d;
        },
        py::arg("simulator"), R"doc(The simulator's true motion, as the sensor models take it.

Parameters
----------
simulator : Simulator

Returns
-------
dict
    time_s, position_m (3,) NED, quaternion_wxyz (4,), velocity (6,) body, linear_acceleration_body
    (3,) = v̇ + ω × v, m/s², angular_acceleration_body (3,), rad/s².
)doc");

  py::class_<ImuModel>(m, "ImuModel", "Simulated IMU (equations in simulation/sensors.hpp).")
      .def(py::init<const ImuSettings&, std::uint64_t>(), py::arg("settings"), py::arg("seed") = 0)
      .def_property_readonly("settings", &ImuModel::settings)
      .def_property_readonly("gyro_bias", &ImuModel::gyro_bias, "(3,) true gyro bias now, IMU frame, rad/s.")
      .def_property_readonly("accel_bias", &ImuModel::accel_bias, "(3,) true accelerometer bias now, m/s².")
      .def("run",
           [](ImuModel& model, const py::dict& truth) {
             const TruthArrays ta(truth);
             std::vector<double> t;
             std::vector<Vector3> w, f, bg, ba;
             for (py::ssize_t k = 0; k < ta.n; ++k) {
               ImuSample s;
               if (model.poll(ta.row(k), s)) {
                 t.push_back(s.time_s);
                 w.push_back(s.angular_rate_rad_s);
                 f.push_back(s.specific_force_m_s2);
                 bg.push_back(model.gyro_bias());
                 ba.push_back(model.accel_bias());
               }
             }
             py::dict d;
             d["time_s"] = py::array_t<double>(static_cast<py::ssize_t>(t.size()), t.data());
             d["angular_rate_rad_s"] = rows3(w);
             d["specific_force_m_s2"] = rows3(f);
             d["gyro_bias_rad_s"] = rows3(bg);
             d["accel_bias_m_s2"] = rows3(ba);
             return d;
           },
           py::arg("truth"),
           (std::string(kRunDoc) + "Keys: time_s, angular_rate_rad_s (M, 3) and specific_force_m_s2 (M, 3) "
                                   "in the IMU frame (interval means), the true gyro_bias_rad_s and "
                                   "accel_bias_m_s2 (M, 3).").c_str());

  py::class_<DvlModel>(m, "DvlModel", "Simulated DVL: bottom lock over a flat seafloor, scale error, dropouts.")
      .def(py::init<const DvlSettings&, const SensorEnvironment&, std::uint64_t>(), py::arg("settings"),
           py::arg("environment") = SensorEnvironment{}, py::arg("seed") = 0)
      .def_property_readonly("settings", &DvlModel::settings)
      .def_property_readonly("scale_factor_error", &DvlModel::scale_factor_error, "This unit's s.")
      .def("run",
           [](DvlModel& model, const py::dict& truth) {
             const TruthArrays ta(truth);
             std::vector<double> t, alt;
             std::vector<Vector3> v;
             std::vector<bool> ok, lock;
             py::list reasons;
             for (py::ssize_t k = 0; k < ta.n; ++k) {
               DvlMeasurement s;
               Status st;
               const char* why = "";
               if (model.poll(ta.row(k), s, st, &why)) {
                 t.push_back(s.time_s);
                 v.push_back(s.velocity_m_s);
                 alt.push_back(model.altitude_m());
                 ok.push_back(st == Status::ok);
                 lock.push_back(s.bottom_lock);
                 reasons.append(why);
               }
             }
             const auto n = static_cast<py::ssize_t>(t.size());
             py::array_t<bool> okv(n), lockv(n);
             for (py::ssize_t k = 0; k < n; ++k) {
               okv.mutable_at(k) = ok[static_cast<std::size_t>(k)];
               lockv.mutable_at(k) = lock[static_cast<std::size_t>(k)];
             }
             py::dict d;
             d["time_s"] = py::array_t<double>(n, t.data());
             d["velocity_m_s"] = rows3(v);
             d["altitude_m"] = py::array_t<double>(n, alt.data());
             d["valid"] = okv;
             d["bottom_lock"] = lockv;
             d["reason"] = reasons;
             d["std_m_s"] = std::max(model.settings().velocity_noise_m_s, 1e-3);
             return d;
           },
           py::arg("truth"),
           (std::string(kRunDoc) + "Keys: time_s, velocity_m_s (M, 3) over the ground in the DVL frame "
                                   "(0 when invalid), altitude_m (M,) true, valid (M,) bool, bottom_lock "
                                   "(M,) bool, reason (list), std_m_s (the reported 1σ).").c_str());

  py::class_<DepthModel>(m, "DepthModel", "Simulated pressure sensor (absolute pressure at its port).")
      .def(py::init<const DepthSettings&, const SensorEnvironment&, std::uint64_t>(), py::arg("settings"),
           py::arg("environment") = SensorEnvironment{}, py::arg("seed") = 0)
      .def_property_readonly("bias_m", &DepthModel::bias_m, "This unit's depth offset, m.")
      .def("run",
           [](DepthModel& model, const py::dict& truth) {
             const TruthArrays ta(truth);
             std::vector<double> t, pa;
             for (py::ssize_t k = 0; k < ta.n; ++k) {
               DepthMeasurement s;
               if (model.poll(ta.row(k), s)) {
                 t.push_back(s.time_s);
                 pa.push_back(s.pressure_Pa);
               }
             }
             const auto n = static_cast<py::ssize_t>(t.size());
             py::dict d;
             d["time_s"] = py::array_t<double>(n, t.data());
             d["pressure_Pa"] = py::array_t<double>(n, pa.data());
             return d;
           },
           py::arg("truth"), (std::string(kRunDoc) + "Keys: time_s, pressure_Pa (M,) absolute.").c_str());

  py::class_<GpsModel>(m, "GpsModel", "Simulated GPS: WGS84 fixes of the antenna, only at the surface.")
      .def(py::init([](const GpsSettings& s, double lat_deg, double lon_deg, double h_m, std::uint64_t seed) {
             return GpsModel(s, LocalNed(lat_deg, lon_deg, h_m), seed);
           }),
           py::arg("settings"), py::arg("datum_lat_deg"), py::arg("datum_lon_deg"),
           py::arg("datum_h_m") = 0.0, py::arg("seed") = 0,
           "datum_*: the WGS84 origin of the simulator's NED frame (degrees, m).")
      .def("run",
           [](GpsModel& model, const py::dict& truth) {
             const TruthArrays ta(truth);
             std::vector<double> t, lat, lon, alt;
             for (py::ssize_t k = 0; k < ta.n; ++k) {
               GpsFix s;
               Status st;
               if (model.poll(ta.row(k), s, st) && st == Status::ok) {
                 t.push_back(s.time_s);
                 lat.push_back(s.lat_deg);
                 lon.push_back(s.lon_deg);
                 alt.push_back(s.alt_m);
               }
             }
             const auto n = static_cast<py::ssize_t>(t.size());
             py::dict d;
             d["time_s"] = py::array_t<double>(n, t.data());
             d["lat_deg"] = py::array_t<double>(n, lat.data());
             d["lon_deg"] = py::array_t<double>(n, lon.data());
             d["alt_m"] = py::array_t<double>(n, alt.data());
             return d;
           },
           py::arg("truth"), (std::string(kRunDoc) + "Keys (fixes only): time_s, lat_deg, lon_deg, alt_m (M,).").c_str());

  py::class_<UsblModel>(m, "UsblModel", "Simulated USBL: NED fixes of the transponder, delivered late.")
      .def(py::init<const UsblSettings&, const SensorEnvironment&, std::uint64_t>(), py::arg("settings"),
           py::arg("environment") = SensorEnvironment{}, py::arg("seed") = 0)
      .def_property_readonly("pending", &UsblModel::pending, "Fixes taken, not yet delivered.")
      .def("run",
           [](UsblModel& model, const py::dict& truth) {
             const TruthArrays ta(truth);
             std::vector<double> t, delivered, sd;
             std::vector<Vector3> pos;
             for (py::ssize_t k = 0; k < ta.n; ++k) {
               PositionFix f;
               const SensorTruth row = ta.row(k);
               if (model.poll(row, f)) {
                 t.push_back(f.time_s);
                 delivered.push_back(row.time_s);
                 pos.push_back(f.position);
                 sd.push_back(std::sqrt(f.covariance_m2(0, 0)));
               }
             }
             const auto n = static_cast<py::ssize_t>(t.size());
             py::dict d;
             d["time_s"] = py::array_t<double>(n, t.data());
             d["delivered_s"] = py::array_t<double>(n, delivered.data());
             d["position_m"] = rows3(pos);
             d["std_m"] = py::array_t<double>(n, sd.data());
             return d;
           },
           py::arg("truth"),
           (std::string(kRunDoc) + "Keys (one row per delivered fix): time_s (its stamp), delivered_s, "
                                   "position_m (M, 3) NED, std_m (M,) the reported 1σ per axis.").c_str());

  py::class_<AhrsModel>(m, "AhrsModel", "Simulated AHRS: attitude of its frame with heading bias and noise.")
      .def(py::init<const AhrsSettings&, std::uint64_t>(), py::arg("settings"), py::arg("seed") = 0)
      .def_property_readonly("heading_bias_rad", &AhrsModel::heading_bias_rad, "This unit's heading error, rad.")
      .def("run",
           [](AhrsModel& model, const py::dict& truth) {
             const TruthArrays ta(truth);
             std::vector<double> t;
             std::vector<Vector3> rpy;
             for (py::ssize_t k = 0; k < ta.n; ++k) {
               AttitudeMeasurement s;
               if (model.poll(ta.row(k), s)) {
                 t.push_back(s.time_s);
                 rpy.push_back(s.rpy_rad);
               }
             }
             py::dict d;
             d["time_s"] = py::array_t<double>(static_cast<py::ssize_t>(t.size()), t.data());
             d["rpy_rad"] = rows3(rpy);
             return d;
           },
           py::arg("truth"), (std::string(kRunDoc) + "Keys: time_s, rpy_rad (M, 3) of the AHRS frame.").c_str());
}

}  // namespace
