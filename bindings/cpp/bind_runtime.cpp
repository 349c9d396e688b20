#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "mvp/runtime/simulated_loop.hpp"
#include <limits>

#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

template <typename T>
py::array_t<T> as_numpy(const std::vector<T>& v, int rows, int cols) {
  if (cols <= 0) return py::array_t<T>(std::vector<py::ssize_t>{rows});
  py::array_t<T> out(std::vector<py::ssize_t>{rows, cols});
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

template <typename T>
py::array_t<T> as_numpy1(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

/// The log as a dict of numpy arrays, one row per control cycle (docs/log_format.md).
py::dict log_dict(const LoopLog& log) {
  py::dict d;
  const int n = log.rows, nt = log.thrusters;
  d["time_s"] = as_numpy1(log.time_s);
  d["state"] = as_numpy(log.state, n, 12);
  d["setpoint"] = as_numpy(log.setpoint, n, 12);
  d["mode"] = as_numpy1(log.mode);
  d["tau_desired"] = as_numpy(log.tau_desired, n, 12);
  d["tau_achieved"] = as_numpy(log.tau_achieved, n, 12);
  d["force_N"] = as_numpy(log.force_N, n, nt);
  d["command"] = as_numpy(log.command, n, nt);
  d["servo_rad"] = as_numpy(log.servo_rad, n, nt);
  d["thrust_actual_N"] = as_numpy(log.thrust_actual_N, n, nt);
  d["control_status"] = as_numpy1(log.control_status);
  d["allocation_status"] = as_numpy1(log.allocation_status);
  d["helm_state"] = as_numpy1(log.helm_state);
  d["helm_progress"] = as_numpy1(log.helm_progress);
  d["helm_owner"] = as_numpy(log.helm_owner, n, 12);
  if (log.navigation) {
    d["nav_state"] = as_numpy(log.nav_state, n, 12);
    d["nav_position_std_m"] = as_numpy(log.nav_position_std_m, n, 3);
    d["nav_position_nees"] = as_numpy1(log.nav_position_nees);
    d["nav_status"] = as_numpy1(log.nav_status);
    d["nav_rejected"] = as_numpy1(log.nav_rejected);
    d["nav_accepted"] = as_numpy1(log.nav_accepted);
  }
  return d;
}

/// The recorded raw sensor samples as numpy columns per stream.
py::dict recorded_readings_dict(const std::vector<SensorReadings>& rec) {
  std::size_t n[7] = {0, 0, 0, 0, 0, 0, 0};
  for (const SensorReadings& r : rec) {
    n[6] += r.has_magnetometer;
    n[0] += r.has_imu;
    n[1] += r.has_dvl;
    n[2] += r.has_depth;
    n[3] += r.has_gps && r.gps_status == Status::ok;
    n[4] += r.has_attitude;
    n[5] += r.has_position;
  }
  auto vec = [](std::size_t rows) { return py::array_t<double>(static_cast<py::ssize_t>(rows)); };
  auto mat = [](std::size_t rows) { return py::array_t<double>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows), 3}); };
  py::array_t<double> imu_t = vec(n[0]), imu_w = mat(n[0]), imu_f = mat(n[0]);
  py::array_t<double> dvl_t = vec(n[1]), dvl_v = mat(n[1]), dvl_s = mat(n[1]);
  py::array_t<bool> dvl_ok(static_cast<py::ssize_t>(n[1]));
  py::array_t<double> dep_t = vec(n[2]), dep_p = vec(n[2]), dep_s = vec(n[2]);
  py::array_t<double> gps_t = vec(n[3]), gps_lat = vec(n[3]), gps_lon = vec(n[3]), gps_alt = vec(n[3]),
                      gps_h = vec(n[3]), gps_v = vec(n[3]);
  py::array_t<double> ahrs_t = vec(n[4]), ahrs_rpy = mat(n[4]), ahrs_s = mat(n[4]);
  py::array_t<double> usbl_t = vec(n[5]), usbl_p = mat(n[5]), usbl_s = vec(n[5]);
  py::array_t<double> mag_t = vec(n[6]), mag_b = mat(n[6]), mag_s = vec(n[6]);
  std::size_t k[7] = {0, 0, 0, 0, 0, 0, 0};
  auto row3 = [](py::array_t<double>& a, std::size_t i, const Vector3& v) {
    auto m = a.mutable_unchecked<2>();
    for (int j = 0; j < 3; ++j) m(static_cast<py::ssize_t>(i), j) = v[j];
  };
  auto set = [](py::array_t<double>& a, std::size_t i, double v) { a.mutable_data()[i] = v; };
  for (const SensorReadings& r : rec) {
    if (r.has_imu) {
      set(imu_t, k[0], r.imu.time_s);
      row3(imu_w, k[0], r.imu.angular_rate_rad_s);
      row3(imu_f, k[0], r.imu.specific_force_m_s2);
      ++k[0];
    }
    if (r.has_dvl) {
      set(dvl_t, k[1], r.dvl.time_s);
      row3(dvl_v, k[1], r.dvl.velocity_m_s);
      row3(dvl_s, k[1], r.dvl.std_m_s);
      dvl_ok.mutable_data()[k[1]] = r.dvl_status == Status::ok && r.dvl.bottom_lock && r.dvl.valid[0] &&
                                    r.dvl.valid[1] && r.dvl.valid[2];
      ++k[1];
    }
    if (r.has_depth) {
      set(dep_t, k[2], r.depth.time_s);
      set(dep_p, k[2], r.depth.pressure_Pa);
      set(dep_s, k[2], r.depth.std_Pa);
      ++k[2];
    }
    if (r.has_gps && r.gps_status == Status::ok) {
      set(gps_t, k[3], r.gps.time_s);
      set(gps_lat, k[3], r.gps.lat_deg);
      set(gps_lon, k[3], r.gps.lon_deg);
      set(gps_alt, k[3], r.gps.alt_m);
      set(gps_h, k[3], r.gps.horizontal_std_m);
      set(gps_v, k[3], r.gps.vertical_std_m);
      ++k[3];
    }
    if (r.has_attitude) {
      set(ahrs_t, k[4], r.attitude.time_s);
      row3(ahrs_rpy, k[4], r.attitude.rpy_rad);
      row3(ahrs_s, k[4], r.attitude.std_rad);
      ++k[4];
    }
    if (r.has_position) {
      set(usbl_t, k[5], r.position.time_s);
      row3(usbl_p, k[5], r.position.position);
      set(usbl_s, k[5], std::sqrt(std::max(0.0, r.position.covariance_m2.trace() / 3.0)));
      ++k[5];
    }
    if (r.has_magnetometer) {
      set(mag_t, k[6], r.magnetometer.time_s);
      row3(mag_b, k[6], r.magnetometer.field_T);
      set(mag_s, k[6], r.magnetometer.std_T);
      ++k[6];
    }
  }
  py::dict d, imu, dvl, depth, gps, ahrs, usbl, mag;
  imu["time_s"] = imu_t; imu["gyro"] = imu_w; imu["accel"] = imu_f;
  dvl["time_s"] = dvl_t; dvl["velocity"] = dvl_v; dvl["valid"] = dvl_ok; dvl["std"] = dvl_s;
  depth["time_s"] = dep_t; depth["pressure_Pa"] = dep_p; depth["std_Pa"] = dep_s;
  gps["time_s"] = gps_t; gps["lat_deg"] = gps_lat; gps["lon_deg"] = gps_lon; gps["alt_m"] = gps_alt;
  gps["horizontal_std_m"] = gps_h; gps["vertical_std_m"] = gps_v;
  ahrs["time_s"] = ahrs_t; ahrs["rpy"] = ahrs_rpy; ahrs["std"] = ahrs_s;
  usbl["time_s"] = usbl_t; usbl["position"] = usbl_p; usbl["std_m"] = usbl_s;
  mag["time_s"] = mag_t; mag["field"] = mag_b; mag["std_T"] = mag_s;
  d["imu"] = imu; d["dvl"] = dvl; d["depth"] = depth; d["gps"] = gps; d["ahrs"] = ahrs; d["usbl"] = usbl;
  d["magnetometer"] = mag;
  return d;
}

}  // namespace

void bind_runtime(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "runtime", "Runtime: the simulated closed loop (sensors, EKF, helm, controller, allocation, "
      "simulator in C++).");
  m.attr("SIMULATED_MAGNETIC_EPOCH") = kSimulatedMagneticEpoch;
  // The keyword defaults are those of the settings structs, so that they live in one place.
  const SimulatedLoopSettings d{};
  const SimulatedNavigationSettings& dn = d.navigation;
  const auto tuple3 = [](const Vector3& v) { return py::make_tuple(v[0], v[1], v[2]); };
  py::class_<SimulatedLoop>(m, "SimulatedLoop", R"doc(
The vehicle loop against the simulator, in C++: the vehicle's GNC loop (navigation → helm →
controller → allocator, runtime/vehicle_loop.hpp) fed by the simulated plant and sensors, at
control_rate_Hz, with the plant integrated at physics_rate_Hz (RK4). Use mvp_gnc.sim and
mvp_gnc.missions for the Python face.
)doc")
      .def(py::init([](const Vehicle& v, double control_rate_Hz, double physics_rate_Hz,
                       double thruster_time_constant_s, const py::object& current,
                       bool restoring_feedforward, double seabed_depth_m, const std::string& navigation,
                       std::uint64_t nav_seed, const std::string& nav_initialisation,
                       const std::string& imu_preset, const std::string& dvl_preset,
                       const std::string& ahrs_preset, const py::object& initial_position_std_m,
                       const py::object& initial_velocity_std_m_s,
                       const py::object& initial_attitude_std_rad, double nav_seafloor_depth_m,
                       bool sensor_constant_errors, const MissionFaults& faults,
                       double plant_mass_scale, double plant_damping_scale,
                       const MountErrors& mount_errors, bool record_readings) {
             SimulatedLoopSettings s;
             auto& n = s.navigation;
             if (navigation == "ekf") s.loop.navigation = true;
             else if (navigation != "truth")
               throw InputError("navigation", navigation, "expected ekf or truth");
             if (nav_initialisation == "gps") n.initialisation = SimulatedNavigationSettings::Initialisation::gps;
             else if (nav_initialisation != "truth")
               throw InputError("nav_initialisation", nav_initialisation, "expected truth or gps");
             n.seed = nav_seed;
             n.imu_preset = imu_preset;
             n.dvl_preset = dvl_preset;
             n.ahrs_preset = ahrs_preset;
             n.initial_position_std_m = py_args::vector<3>(initial_position_std_m, "initial_position_std_m");
             n.initial_velocity_std_m_s = py_args::vector<3>(initial_velocity_std_m_s, "initial_velocity_std_m_s");
             n.initial_attitude_std_rad = py_args::vector<3>(initial_attitude_std_rad, "initial_attitude_std_rad");
             n.seafloor_depth_m = nav_seafloor_depth_m;
             n.sensor_constant_errors = sensor_constant_errors;
             s.faults = faults;
             s.plant_mass_scale = plant_mass_scale;
             s.plant_damping_scale = plant_damping_scale;
             s.mount_errors = mount_errors;
             s.record_readings = record_readings;
             s.loop.control_rate_Hz = control_rate_Hz;
             s.physics_rate_Hz = physics_rate_Hz;
             s.thruster_time_constant_s = thruster_time_constant_s;
             s.current_ned_m_s = py_args::vector<3>(current, "current_ned_m_s");
             s.loop.controller.restoring_feedforward = restoring_feedforward;
             s.loop.seabed_depth_m = seabed_depth_m;
             return std::make_unique<SimulatedLoop>(v, s);
           }),
           py::arg("vehicle"), py::arg("control_rate_Hz") = d.loop.control_rate_Hz,
           py::arg("physics_rate_Hz") = d.physics_rate_Hz,
           py::arg("thruster_time_constant_s") = d.thruster_time_constant_s,
           py::arg("current_ned_m_s") = tuple3(d.current_ned_m_s),
           py::arg("restoring_feedforward") = d.loop.controller.restoring_feedforward,
           py::arg("seabed_depth_m") = d.loop.seabed_depth_m,
           py::arg("navigation") = d.loop.navigation ? "ekf" : "truth", py::arg("nav_seed") = dn.seed,
           py::arg("nav_initialisation") =
               dn.initialisation == SimulatedNavigationSettings::Initialisation::gps ? "gps" : "truth", py::arg("imu_preset") = dn.imu_preset,
           py::arg("dvl_preset") = dn.dvl_preset, py::arg("ahrs_preset") = dn.ahrs_preset,
           py::arg("initial_position_std_m") = tuple3(dn.initial_position_std_m),
           py::arg("initial_velocity_std_m_s") = tuple3(dn.initial_velocity_std_m_s),
           py::arg("initial_attitude_std_rad") = tuple3(dn.initial_attitude_std_rad),
           py::arg("nav_seafloor_depth_m") = dn.seafloor_depth_m,
           py::arg("sensor_constant_errors") = dn.sensor_constant_errors,
           py::arg("faults") = MissionFaults{}, py::arg("plant_mass_scale") = d.plant_mass_scale,
           py::arg("plant_damping_scale") = d.plant_damping_scale, py::arg("mount_errors") = MountErrors{},
           py::arg("record_readings") = d.record_readings,
           R"doc(The vehicle's loop (navigation, helm, controller, allocator) against the simulator.

Parameters
----------
vehicle : Vehicle
    From load_vehicle().
control_rate_Hz, physics_rate_Hz : float
    Loop and plant rates, Hz.
thruster_time_constant_s : float
    First-order lag of the thrusters, s.
current_ned_m_s : array_like, shape (3,)
    Ocean current, NED m/s.
restoring_feedforward : bool
    Add g(η) to the PID outputs.
seabed_depth_m : float
    Flat seabed depth, m (inf: none).
navigation : {'truth', 'ekf'}
    The controller sees the true state, or the EKF's estimate fed by the vehicle's simulated
    sensors (streams seeded by nav_seed).
nav_seed : int
    Seed of the sensor noise.
nav_initialisation : {'truth', 'gps'}
    'truth': the true pose plus an error drawn from initial_*_std (NED m, NED m/s, rad); 'gps':
    first GPS fix + AHRS attitude (the vehicle must start at the surface).
imu_preset, dvl_preset, ahrs_preset : str
    Override the vehicle's sensor presets ('' keeps them; ahrs 'none' drops the AHRS).
initial_position_std_m, initial_velocity_std_m_s, initial_attitude_std_rad : array_like, shape (3,)
    Initial estimate errors (NED m, NED m/s, rad).
nav_seafloor_depth_m : float
    The DVL's seabed when seabed_depth_m is inf, m.
sensor_constant_errors : bool
    False zeroes the DVL scale error, AHRS heading bias and depth bias.
faults : MissionFaults
    Injected into the plant and sensors; the loop detects a failed thruster from its telemetry.
plant_mass_scale, plant_damping_scale : float
    The plant's model error (> 0): mass, inertia and volume (trim kept) / damping times these;
    the loop keeps the nominal model.
mount_errors : MountErrors
    The simulated sensors' true mountings (the filter keeps the file's).
record_readings : bool
    Keep every raw sensor sample the filter was fed (recorded_readings()).
)doc")
      .def("recorded_readings", [](const SimulatedLoop& c) { return recorded_readings_dict(c.recorded_readings()); },
           R"doc(The raw sensor streams of the run since reset() (record_readings=True), each sensor's
samples at its own times in its own frame, as {stream: {column: array}}: imu (time_s, gyro (n, 3)
rad/s, accel (n, 3) m/s², IMU frame); dvl (time_s, velocity (n, 3) m/s DVL frame, valid (n,) bool:
bottom lock and every axis valid, std (n, 3) m/s); depth (time_s, pressure_Pa, std_Pa); gps
(time_s, lat_deg, lon_deg, alt_m, horizontal_std_m, vertical_std_m; fixes only); ahrs (time_s, rpy
(n, 3) rad of the AHRS frame, std (n, 3)); usbl (time_s, position (n, 3) NED m, std_m);
magnetometer (time_s, field (n, 3) T in its frame, std_T). time_s is
each sample's stamp (a DVL time offset included), s.

Returns
-------
dict of str to dict of str to numpy.ndarray
    {stream: {column: array}} as above.
)doc")
      .def("reset",
           [](SimulatedLoop& c, const py::object& state) { c.reset(py_args::vector<12>(state, "state")); },
           py::arg("state"), R"doc(Start again from a true state (the setpoints hold it).

Parameters
----------
state : array_like, shape (12,)
    DOF order: NED pose (m, ZYX Euler rad), body velocities (m/s, rad/s).
)doc")
      .def("run",
           [](SimulatedLoop& c, double duration_s, const py::list& events) {
             std::vector<LoopEvent> ev;
             for (const py::handle& item : events) {
               if (!py::isinstance<py::tuple>(item) || py::len(item) != 3)
                 throw InputError("events", py::repr(item).cast<std::string>(),
                                  "expected (time_s, mode_index, {dof: value})");
               const auto t = py::reinterpret_borrow<py::tuple>(item);
               LoopEvent e;
               e.time_s = py_args::number(t[0], "events.time_s");
               e.mode = py_args::integer(t[1], "events.mode_index");
               if (!py::isinstance<py::dict>(t[2]))
                 throw InputError("events.setpoint", py_args::repr_short(t[2]), "expected a dict {dof: value}");
               for (auto kv : py::reinterpret_borrow<py::dict>(t[2])) {
                 const Dof d = dof_from_string(py::str(kv.first).cast<std::string>(), "events.setpoint");
                 e.dofs.insert(d);
                 e.setpoint[index(d)] = py_args::number(kv.second, "events.setpoint");
               }
               ev.push_back(e);
             }
             const LoopLog* log = nullptr;
             {
               py::gil_scoped_release release;
               log = &c.run(duration_s, ev);
             }
             return log_dict(*log);
           },
           py::arg("duration_s"), py::arg("events") = py::list(), R"doc(Run the loop on an event schedule.

Parameters
----------
duration_s : float
    Simulated time, s.
events : list of (float, int, dict)
    (time_s from the run's start, mode index or -1, {dof: setpoint}).

Returns
-------
dict of str to numpy.ndarray
    The log, one row per control cycle.
)doc")
      .def("run_mission",
           [](SimulatedLoop& c, double duration_s, const py::object& requests, double chunk_s,
              const std::string& end_state, double end_after_s) {
             std::vector<OperatorRequest> req;
             for (const py::handle& item : requests) {
               if (!py::isinstance<py::tuple>(item) || py::len(item) != 2)
                 throw InputError("operator", py_args::repr_short(item), "expected (time_s, state)");
               const auto t = py::reinterpret_borrow<py::tuple>(item);
               if (!py::isinstance<py::str>(t[1]))
                 throw InputError("operator.state", py_args::repr_short(t[1]), "expected a helm state name");
               req.push_back(OperatorRequest{py_args::number(t[0], "operator.time_s"), t[1].cast<std::string>()});
             }
             c.vehicle_loop().set_mission_end(end_state, end_after_s);
             const LoopLog* log = nullptr;
             {
               py::gil_scoped_release release;
               log = &c.run_mission(duration_s, std::move(req), chunk_s);
             }
             py::list answers;
             for (const OperatorAnswer& a : c.operator_answers()) {
               py::dict one;
               one["time_s"] = a.time_s;
               one["state"] = a.state;
               one["accepted"] = a.accepted;
               one["reason"] = a.reason;
               answers.append(one);
             }
             return py::make_tuple(log_dict(*log), answers);
           },
           py::arg("duration_s"), py::arg("operator") = py::list(), py::arg("chunk_s") = 10.0,
           py::arg("end_state") = "", py::arg("end_after_s") = 0.0,
           R"doc(Runs the helm's mission (set_helm first).

Parameters
----------
duration_s : float
    Longest run, s.
operator : list of (float, str)
    (time_s, state) requests, made at the first chunk boundary at or after their time (a chunk
    ends at the cycle nearest a pending request).
chunk_s : float
    The run stops at the first chunk boundary (every chunk_s, s) at which the helm has been in
    end_state for end_after_s.
end_state : str
    '' : never stop early.
end_after_s : float
    s.

Returns
-------
tuple of (dict, list)
    The log (numpy arrays per control cycle) and the answers [{time_s, state, accepted, reason}].
)doc")
      .def("set_helm", &SimulatedLoop::set_helm, py::arg("helm").none(true),
           R"doc(Let a Helm drive mode and setpoints each cycle.

Parameters
----------
helm : Helm or None
    None: the event schedule only.
)doc")
      .def_property_readonly("helm", &SimulatedLoop::helm)
      .def_property_readonly(
          "navigation_counts",
          [](const SimulatedLoop& c) {
            const LoopNavigationCounts& k = c.navigation_counts();
            py::dict d;
            d["imu_samples"] = k.imu_samples;
            d["predict_failed"] = k.predict_failed;
            d["accepted"] = k.accepted;
            d["rejected"] = k.rejected;
            d["nis_sum"] = k.nis_sum;
            d["nis_dimensions"] = k.nis_dimensions;
            d["nis_mean"] = k.nis_dimensions > 0 ? k.nis_sum / static_cast<double>(k.nis_dimensions)
                                                 : std::numeric_limits<double>::quiet_NaN();
            if (const Ekf* e = c.ekf()) {
              py::dict sensors;
              for (int i = 0; i < kNumNavSensors; ++i) {
                const SensorHealth h = e->health(static_cast<NavSensor>(i));
                py::dict one;
                one["accepted"] = h.accepted;
                one["rejected_gate"] = h.rejected_gate;
                one["rejected_invalid"] = h.rejected_invalid;
                one["rejected_late"] = h.rejected_late;
                one["rejected_other"] = h.rejected_other;
                one["replayed"] = h.replayed;
                one["healthy"] = h.healthy;
                sensors[to_string(static_cast<NavSensor>(i))] = one;
              }
              d["sensors"] = sensors;
            }
            return d;
          },
          "Navigation counters since it started: imu_samples, predict_failed, accepted, rejected, "
          "nis_sum and nis_dimensions (sum of NIS and of the update dimensions over every computed innovation, gated ones too), "
          "nis_mean = their ratio (~1 when consistent) and per-sensor "
          "EKF health ('sensors'); empty counts without navigation.")
      .def_property_readonly("time_s", [](SimulatedLoop& c) { return c.simulator().state().time_s; })
      .def_property_readonly(
          "datum",
          [](const SimulatedLoop& c) {
            const GeodeticPosition& d = c.settings().loop.datum;
            return py::make_tuple(d.lat_deg, d.lon_deg, d.h_m);
          },
          "(lat_deg, lon_deg, h_m): the WGS84 origin of the simulator's NED frame (the GPS fixes' datum).")
      .def_property_readonly(
          "health",
          [](const SimulatedLoop& c) {
            const VehicleLoop& l = c.vehicle_loop();
            py::dict d;
            d["trip"] = l.health_trip() ? py::object(py::str(l.health_trip())) : py::object(py::none());
            d["trip_time_s"] = l.health_trip() ? py::object(py::float_(l.health_trip_time_s())) : py::object(py::none());
            py::list failed;
            for (const ThrusterFailure& f : l.thruster_failures()) {
              py::dict one;
              one["thruster"] = c.vehicle().thrusters[static_cast<std::size_t>(f.thruster)].name;
              one["time_s"] = f.time_s;
              one["how"] = f.reported ? "reported" : "detected";
              one["evidence"] = f.reported ? "reported" : f.runaway ? "gives far more than asked" : "gives far less than asked";
              failed.append(one);
            }
            d["thruster_failures"] = failed;
            d["thrust_stopped"] = l.thrust_stopped() ? py::object(py::str(l.thrust_stopped())) : py::object(py::none());
            d["thrust_stopped_time_s"] = l.thrust_stopped() ? py::object(py::float_(l.thrust_stopped_time_s())) : py::object(py::none());
            return d;
          },
          "The vehicle loop's health: trip (the watchdog check that moved the helm to its fail state, "
          "or None), trip_time_s (None without a trip), thruster_failures [{thruster, time_s, how: detected|reported, evidence}], and "
          "thrust_stopped (why all thrust was stopped after a failure, or None) with its time.");
}
