#include "mvp/runtime/simulated_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <utility>

#include "mvp/core/error.hpp"
#include "mvp/runtime/mcu_protocol.hpp"
#include "mvp/simulation/random.hpp"

namespace mvp {

SimulatorSettings simulated_plant_settings(const SimulatedLoopSettings& s) {
  const double rate = s.loop.control_rate_Hz;
  if (!(rate > 0.0 && std::isfinite(rate))) {
    throw InputError("control_rate_Hz", format_number(rate), "must be > 0");
  }
  if (!(s.physics_rate_Hz >= rate && std::isfinite(s.physics_rate_Hz))) {
    throw InputError("physics_rate_Hz", format_number(s.physics_rate_Hz),
                     "must be >= control_rate_Hz (" + format_number(rate) + ")");
  }
  SimulatorSettings sim;
  // The physics step divides the control period exactly.
  const double steps = std::max(1.0, std::round(s.physics_rate_Hz / rate));
  sim.dt_s = 1.0 / (rate * steps);
  sim.thruster_time_constant_s = s.thruster_time_constant_s;
  sim.current_ned_m_s = s.current_ned_m_s;
  return sim;
}

Vehicle simulated_plant_vehicle(const Vehicle& vehicle, const SimulatedLoopSettings& s) {
  for (const auto& [name, value] : {std::pair{"plant_mass_scale", s.plant_mass_scale},
                                    std::pair{"plant_damping_scale", s.plant_damping_scale}}) {
    if (!(value > 0.0 && std::isfinite(value))) throw InputError(name, format_number(value), "must be > 0 and finite");
  }
  Vehicle plant = vehicle;
  plant.body.mass_kg *= s.plant_mass_scale;
  plant.body.inertia_kg_m2 *= s.plant_mass_scale;
  plant.body.volume_m3 *= s.plant_mass_scale;
  plant.hydrodynamics.linear_damping *= s.plant_damping_scale;
  plant.hydrodynamics.quadratic_damping *= s.plant_damping_scale;
  return plant;
}

Vehicle simulated_sensor_vehicle(const Vehicle& vehicle, const SimulatedLoopSettings& settings) {
  Vehicle v = vehicle;
  if (!settings.loop.navigation) return v;
  const SimulatedNavigationSettings& nav = settings.navigation;
  auto first = [&v](SensorType type) -> SensorConfig* {
    for (auto& c : v.sensors)
      if (c.type == type) return &c;
    return nullptr;
  };
  auto set = [&](SensorType type, const std::string& preset, const char* path) {
    if (preset.empty()) return;
    SensorConfig* c = first(type);
    if (!c) throw InputError(path, preset, std::string("the vehicle has no ") + to_string(type) + " sensor");
    c->preset = preset;
  };
  set(SensorType::imu, nav.imu_preset, "navigation.imu_preset");
  set(SensorType::dvl, nav.dvl_preset, "navigation.dvl_preset");
  if (nav.ahrs_preset == "none") {
    std::vector<SensorConfig> kept;
    for (auto& c : v.sensors)
      if (c.type != SensorType::ahrs) kept.push_back(c);
    v.sensors = kept;
  } else {
    set(SensorType::ahrs, nav.ahrs_preset, "navigation.ahrs_preset");
  }
  if (!nav.sensor_constant_errors) {
    auto zero = [](SensorConfig& c, const char* name) {
      for (auto& [key, value] : c.specs)
        if (key == name) { value = 0.0; return; }
      c.specs.emplace_back(name, 0.0);
    };
    for (auto& c : v.sensors) {
      if (c.type == SensorType::dvl) zero(c, "scale_error");
      if (c.type == SensorType::ahrs) zero(c, "heading_bias_rad");
      if (c.type == SensorType::depth) zero(c, "bias_m");
      if (c.type == SensorType::magnetometer) {
        zero(c, "hard_iron_T");
        zero(c, "soft_iron");
      }
    }
  }
  if (!first(SensorType::imu))
    throw InputError("navigation.source", "ekf", "the vehicle needs an imu sensor (the EKF is driven by it)");
  const double floor = nav.seafloor_depth_m;
  if (!(floor > 0.0 && std::isfinite(floor)))
    throw InputError("navigation.seafloor_depth_m", format_number(floor), "must be > 0 and finite");
  return v;
}

namespace {

template <typename T>
void fit(std::vector<T>& v, std::size_t size, T value) {
  v.assign(size, value);
}

}  // namespace

FaultInjector::FaultInjector(const Vehicle& vehicle, const MissionFaults& faults,
                             const Vehicle* sensor_vehicle)
    : faults_(faults), water_density_kg_m3_(vehicle.body.water_density_kg_m3) {
  thruster_down_.assign(vehicle.thrusters.size(), 0);
  const MissionFaults& f = faults_;
  for (std::size_t i = 0; i < f.thrusters.size(); ++i) {
    const std::string path = "simulation.faults.thrusters[" + std::to_string(i) + "]";
    int found = -1;
    std::string names;
    for (std::size_t j = 0; j < vehicle.thrusters.size(); ++j) {
      if (vehicle.thrusters[j].name == f.thrusters[i].thruster) found = static_cast<int>(j);
      names += (names.empty() ? "" : ", ") + vehicle.thrusters[j].name;
    }
    if (found < 0)
      throw InputError(path + ".thruster", f.thrusters[i].thruster, "expected a thruster of " + vehicle.name + " (" + names + ")");
    check_fault_window(path, f.thrusters[i].from_s, f.thrusters[i].to_s);
    fault_thruster_.push_back(found);
  }
  for (std::size_t i = 0; i < f.sensors.size(); ++i) {
    const SensorFault& sf = f.sensors[i];
    const std::string path = "simulation.faults.sensors[" + std::to_string(i) + "]";
    check_fault_window(path, sf.from_s, sf.to_s);
    if (!sf.offset.allFinite()) throw InputError(path + ".offset", "non-finite", "must be finite");
    if (sf.kind == SensorFaultKind::offset && !sensor_fault_offset_allowed(sf.sensor))
      throw InputError(path + ".offset", to_string(sf.sensor), "an offset applies to depth, dvl, ahrs or usbl");
    if (sensor_vehicle && std::none_of(sensor_vehicle->sensors.begin(), sensor_vehicle->sensors.end(),
                                       [&](const SensorConfig& c) { return c.type == sf.sensor; }))
      throw InputError(path + ".sensor", to_string(sf.sensor), "the vehicle has no such sensor");
  }
  for (std::size_t i = 0; i < f.motor_link.size(); ++i)
    check_fault_window("simulation.faults.motor_link[" + std::to_string(i) + "]", f.motor_link[i].from_s,
                       f.motor_link[i].to_s);
}

double FaultInjector::link_down_for_s(double t) const noexcept {
  for (const MotorLinkFault& f : faults_.motor_link)
    if (t >= f.from_s - 1e-9 && t < f.to_s - 1e-9) return std::max(0.0, t - f.from_s);
  return kNaN;
}

void FaultInjector::apply_thrusters(Simulator& simulator) noexcept {
  const double t = simulator.state().time_s;
  std::fill(thruster_down_.begin(), thruster_down_.end(), 0);
  for (std::size_t i = 0; i < fault_thruster_.size(); ++i) {
    const ThrusterFault& f = faults_.thrusters[i];
    if (t >= f.from_s - 1e-9 && t < f.to_s - 1e-9) thruster_down_[static_cast<std::size_t>(fault_thruster_[i])] = 1;
  }
  for (std::size_t j = 0; j < thruster_down_.size(); ++j) {
    const bool down = thruster_down_[j] != 0;
    if (simulator.thruster_failed(static_cast<int>(j)) != down) simulator.set_thruster_failed(static_cast<int>(j), down);
  }
}

void FaultInjector::apply_sensors(double t, SensorReadings& r) const noexcept {
  for (const SensorFault& f : faults_.sensors) {
    if (!(t >= f.from_s - 1e-9 && t < f.to_s - 1e-9)) continue;
    const bool outage = f.kind == SensorFaultKind::outage;
    switch (f.sensor) {
      case SensorType::imu: r.has_imu = false; break;
      case SensorType::gps: r.has_gps = false; break;
      case SensorType::dvl:
        if (outage) r.has_dvl = false;
        else r.dvl.velocity_m_s += f.offset;
        break;
      case SensorType::depth:
        if (outage) r.has_depth = false;
        else r.depth.pressure_Pa += water_density_kg_m3_ * kGravity * f.offset.x();
        break;
      case SensorType::ahrs:
        if (outage) r.has_attitude = false;
        else r.attitude.rpy_rad += f.offset;
        break;
      case SensorType::usbl:
        if (outage) r.has_position = false;
        else r.position.position += f.offset;
        break;
      case SensorType::magnetometer: r.has_magnetometer = false; break;  // outages only
      case SensorType::camera: break;  // not simulated (mission faults never name it)
    }
  }
}

SensorSuiteSettings simulated_sensor_settings(const Vehicle& vehicle, const SimulatedLoopSettings& settings) {
  SensorSuiteSettings suite;
  suite.environment.seafloor_depth_m = std::isfinite(settings.loop.seabed_depth_m)
                                           ? settings.loop.seabed_depth_m
                                           : settings.navigation.seafloor_depth_m;
  suite.environment.water_density_kg_m3 = vehicle.body.water_density_kg_m3;
  suite.datum = settings.loop.datum;
  suite.seed = settings.navigation.seed;
  suite.mount_errors = settings.mount_errors;
  // The Earth's field at the datum: GeographicLib's model where its data is installed, else the
  // default field (sensors/geodesy.hpp); a fixed epoch, so that a run does not depend on the date.
  suite.environment.magnetic_field_ned_T = earth_magnetic_field(settings.loop.datum, kSimulatedMagneticEpoch).field_ned_T;
  return suite;
}

EkfInitialState draw_navigation_start(const SimState& truth, const SimulatedNavigationSettings& nav) {
  Random rng(splitmix64(nav.seed ^ 0x6e61766c6f6f70ULL));  // "navloop": not a sensor's stream
  EkfInitialState init;
  init.time_s = truth.time_s;
  init.position_std_m = nav.initial_position_std_m;
  init.velocity_std_m_s = nav.initial_velocity_std_m_s;
  init.attitude_std_rad = nav.initial_attitude_std_rad;
  Vector3 dp, dv, dth;
  for (int i = 0; i < 3; ++i) {
    dp[i] = nav.initial_position_std_m[i] * rng.normal();
    dv[i] = nav.initial_velocity_std_m_s[i] * rng.normal();
    dth[i] = nav.initial_attitude_std_rad[i] * rng.normal();
  }
  init.position_m = truth.position_m + dp;
  init.velocity_m_s = truth.orientation * truth.velocity.head<3>() + dv;
  const double angle = dth.norm();
  const Quaternion dq = angle > 0.0 ? Quaternion(Eigen::AngleAxisd(angle, dth / angle))
                                    : Quaternion::Identity();
  init.orientation = (truth.orientation * dq).normalized();
  return init;
}

SimulatedLoopSettings simulated_loop_settings(const MissionSimulation& sim) {
  SimulatedLoopSettings s;
  s.loop.control_rate_Hz = sim.control_rate_Hz;
  s.loop.seabed_depth_m = sim.seabed_depth_m;
  s.loop.navigation = true;
  s.physics_rate_Hz = sim.physics_rate_Hz;
  s.thruster_time_constant_s = sim.thruster_time_constant_s;
  s.current_ned_m_s = sim.current_ned_m_s;
  s.faults = sim.faults;
  s.mount_errors = sim.mount_errors;
  return s;
}

SimulatedLoop::SimulatedLoop(const Vehicle& vehicle, SimulatedLoopSettings settings)
    : vehicle_(vehicle),
      settings_(std::move(settings)),
      sensor_vehicle_(simulated_sensor_vehicle(vehicle, settings_)),
      simulator_(simulated_plant_vehicle(vehicle, settings_), simulated_plant_settings(settings_)),
      loop_(sensor_vehicle_, settings_.loop),
      faults_(vehicle, settings_.faults, settings_.loop.navigation ? &sensor_vehicle_ : nullptr) {
  log_.thrusters = static_cast<int>(vehicle.thrusters.size());
  if (!(settings_.link_timeout_s > 0.0 && std::isfinite(settings_.link_timeout_s)))
    throw InputError("link_timeout_s", format_number(settings_.link_timeout_s), "must be > 0 and finite");
  zero_commands_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vehicle.thrusters.size()));
  hold_servos_ = Eigen::VectorXd::Constant(zero_commands_.size(), kNaN);
  physics_dt_s_ = simulated_plant_settings(settings_).dt_s;
  physics_steps_ = std::max(1, static_cast<int>(std::lround(1.0 / (settings_.loop.control_rate_Hz * physics_dt_s_))));
  // Builds the sensors once here, so that bad specs fail at construction.
  if (navigation()) start_sensors();
}

void SimulatedLoop::start_sensors() {
  sensors_.reset();
  sensors_.emplace(sensor_vehicle_, simulated_sensor_settings(vehicle_, settings_));
}

void SimulatedLoop::start_navigation() {
  start_sensors();  // fresh sensor streams: every reset() is the same run
  const SimState& truth = simulator_.state();
  if (settings_.navigation.initialisation == SimulatedNavigationSettings::Initialisation::gps) {
    sensors_->poll(simulator_, readings_);
    faults_.apply_sensors(simulator_.state().time_s, readings_);
    loop_.initialise_navigation(readings_);
    nav_start_ = EkfInitialState{};
    nav_start_.time_s = truth.time_s;
    return;
  }
  nav_start_ = draw_navigation_start(truth, settings_.navigation);
  loop_.initialise_navigation(nav_start_);
  navigate();
}

void SimulatedLoop::navigate() noexcept {
  sensors_->poll(simulator_, readings_);
  faults_.apply_sensors(simulator_.state().time_s, readings_);
  loop_.fuse(readings_);
  if (settings_.record_readings && (readings_.any() || readings_.has_magnetometer)) {
    try {  // the recording may allocate (it grows with the run); a full memory ends it, not the run
      recorded_.push_back(readings_);
      recorded_cycle_.push_back(cycles_since_reset_);
    } catch (const std::bad_alloc&) {
      recorded_.resize(std::min(recorded_.size(), recorded_cycle_.size()));
    }
  }
}

void SimulatedLoop::reset(const Vector12& state) {
  recorded_.clear();
  recorded_cycle_.clear();
  cycles_since_reset_ = 0;
  simulator_.reset(state);
  faults_.apply_thrusters(simulator_);  // the simulator keeps failed thrusters failed across reset()
  loop_.reset(state, simulator_.state().servo_angles_rad);
  if (navigation()) start_navigation();
}

void SimulatedLoop::begin_log(int capacity_rows) {
  const auto rows = static_cast<std::size_t>(std::max(0, capacity_rows));
  const auto nt = static_cast<std::size_t>(log_.thrusters);
  const std::size_t nav_rows = navigation() ? rows : 0;
  LoopLog& log = log_;
  log.rows = 0;
  log.navigation = navigation();
  fit(log.time_s, rows, 0.0);
  fit(log.state, rows * 12, 0.0);
  fit(log.setpoint, rows * 12, 0.0);
  fit(log.mode, rows, 0);
  fit(log.tau_desired, rows * 12, 0.0);
  fit(log.tau_achieved, rows * 12, 0.0);
  fit(log.force_N, rows * nt, 0.0);
  fit(log.command, rows * nt, 0.0);
  fit(log.servo_rad, rows * nt, 0.0);
  fit(log.thrust_actual_N, rows * nt, 0.0);
  fit(log.control_status, rows, 0);
  fit(log.allocation_status, rows, 0);
  fit(log.helm_state, rows, -1);
  fit(log.helm_progress, rows, -1);
  fit(log.helm_owner, rows * 12, kOwnerNone);
  fit(log.nav_state, nav_rows * 12, 0.0);
  fit(log.nav_position_std_m, nav_rows * 3, 0.0);
  fit(log.nav_position_nees, nav_rows, 0.0);
  fit(log.nav_status, nav_rows, 0);
  fit(log.nav_rejected, nav_rows, 0);
  fit(log.nav_accepted, nav_rows, 0);
  log_capacity_ = capacity_rows;
}

void SimulatedLoop::end_log() {
  // Shrinks the arrays to the rows written (no reallocation): the log's arrays are exactly rows long.
  LoopLog& log = log_;
  const auto rows = static_cast<std::size_t>(log.rows);
  const auto nt = static_cast<std::size_t>(log.thrusters);
  const std::size_t nav_rows = log.navigation ? rows : 0;
  log.time_s.resize(rows);
  log.state.resize(rows * 12);
  log.setpoint.resize(rows * 12);
  log.mode.resize(rows);
  log.tau_desired.resize(rows * 12);
  log.tau_achieved.resize(rows * 12);
  log.force_N.resize(rows * nt);
  log.command.resize(rows * nt);
  log.servo_rad.resize(rows * nt);
  log.thrust_actual_N.resize(rows * nt);
  log.control_status.resize(rows);
  log.allocation_status.resize(rows);
  log.helm_state.resize(rows);
  log.helm_progress.resize(rows);
  log.helm_owner.resize(rows * 12);
  log.nav_state.resize(nav_rows * 12);
  log.nav_position_std_m.resize(nav_rows * 3);
  log.nav_position_nees.resize(nav_rows);
  log.nav_status.resize(nav_rows);
  log.nav_rejected.resize(nav_rows);
  log.nav_accepted.resize(nav_rows);
  log_capacity_ = log.rows;
}

const LoopLog& SimulatedLoop::run(double duration_s, const std::vector<LoopEvent>& events) {
  if (!(duration_s > 0.0 && std::isfinite(duration_s))) {
    throw InputError("duration_s", format_number(duration_s), "must be > 0 and finite");
  }
  check_events(vehicle_, events);
  const double dt = loop_.period_s();
  const int rows = static_cast<int>(std::floor(duration_s / dt + 1e-9));
  if (navigation() && !loop_.navigation_initialised()) start_navigation();  // run() without reset()
  begin_log(rows);
  run_rows(rows, events);
  end_log();
  return log_;
}

const LoopLog& SimulatedLoop::run_mission(double duration_s, std::vector<OperatorRequest> requests,
                                          double chunk_s) {
  if (!(duration_s > 0.0 && std::isfinite(duration_s))) {
    throw InputError("duration_s", format_number(duration_s), "must be > 0 and finite");
  }
  if (!(chunk_s > 0.0 && std::isfinite(chunk_s))) {
    throw InputError("chunk_s", format_number(chunk_s), "must be > 0 and finite");
  }
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (!std::isfinite(requests[i].time_s))
      throw InputError("operator[" + std::to_string(i) + "].time_s", format_number(requests[i].time_s),
                       "must be finite");
  }
  std::stable_sort(requests.begin(), requests.end(), [](const OperatorRequest& a, const OperatorRequest& b) {
    return a.time_s < b.time_s || (a.time_s == b.time_s && a.state < b.state);
  });
  if (navigation() && !loop_.navigation_initialised()) start_navigation();
  const double rate = settings_.loop.control_rate_Hz;
  const double dt = loop_.period_s();
  // Each chunk runs floor(step / dt + 1e-9) rows and the steps add up to at most duration_s.
  begin_log(static_cast<int>(std::ceil(duration_s / dt)) + 1);
  answers_.clear();
  const std::vector<LoopEvent> none;
  std::size_t next = 0;
  double done = 0.0;
  while (done < duration_s - 1e-9) {
    while (next < requests.size() && requests[next].time_s <= done + 1e-9) {
      const OperatorRequest& q = requests[next++];
      const TransitionResult r = loop_.request(q.state);
      answers_.push_back(OperatorAnswer{q.time_s, q.state, r.accepted, r.reason});
    }
    double step = std::min(chunk_s, duration_s - done);
    if (next < requests.size()) {
      // The chunk ends at the cycle nearest the next request (at least one cycle); nearbyint
      // rounds halves to even.
      step = std::min(step, std::max(dt, std::nearbyint((requests[next].time_s - done) / dt) * dt));
    }
    if (step * rate < 1.0 - 1e-9) break;
    const int rows = static_cast<int>(std::floor(step / dt + 1e-9));
    if (log_.rows + rows > log_capacity_) break;  // cannot happen: the capacity covers duration_s
    run_rows(rows, none);
    done += step;
    if (loop_.mission_complete(simulator_.state().time_s)) break;
  }
  end_log();
  return log_;
}

void SimulatedLoop::run_rows(int rows, const std::vector<LoopEvent>& events) noexcept {
  const double dt = loop_.period_s();
  const int nt = log_.thrusters;
  const bool nav = navigation();
  LoopLog& log = log_;
  const double t0 = simulator_.state().time_s;
  std::size_t next_event = 0;
  for (int k = 0; k < rows; ++k) {
    const double t = k * dt;
    while (next_event < events.size() && events[next_event].time_s <= t + 1e-12) {
      loop_.apply(events[next_event++]);
    }
    faults_.apply_thrusters(simulator_);
    // A motor-link loss: nothing crosses (no telemetry, no commands); the host notices after
    // link_timeout_s without a report.
    const double link_down_s = faults_.link_down_for_s(t0 + t);
    const bool link_down = !std::isnan(link_down_s);
    // The thrusters' telemetry: the force each gives now (what an ESC's RPM report tells).
    if (!link_down) loop_.report_thrust(simulator_.state().thruster_forces_N, t0 + t);
    else if (link_down_s >= settings_.link_timeout_s - 1e-9) loop_.motor_link_lost(t0 + t);
    const Vector12 truth = simulator_.dof_state();
    const CycleOutput& c = nav ? loop_.step(t0 + t) : loop_.step(t0 + t, truth);
    const AllocationResult& alloc = *c.allocation;
    if (!link_down) {
      simulator_.set_commands(alloc.commands, alloc.servo_angles_rad);
    } else if (link_down_s >= mcu::kChannelTimeout_s - 1e-9) {
      // The board's channel timeout: thrusters to neutral, servos where they are (NaN: hold).
      simulator_.set_commands(zero_commands_, hold_servos_);
    }  // else the board keeps the last commands it received

    const auto row = static_cast<std::size_t>(log.rows);
    if (nav) {
      const Ekf& ekf = *loop_.ekf();
      for (int i = 0; i < 12; ++i) log.nav_state[row * 12 + static_cast<std::size_t>(i)] = c.state[i];
      const Matrix3 ppp = ekf.covariance().block<3, 3>(0, 0);
      for (int i = 0; i < 3; ++i)
        log.nav_position_std_m[row * 3 + static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, ppp(i, i)));
      const Vector3 e = ekf.position() - simulator_.state().position_m;
      log.nav_position_nees[row] = e.dot(ppp.ldlt().solve(e));
      log.nav_status[row] = static_cast<int>(c.nav_status);
      log.nav_rejected[row] = static_cast<int>(loop_.navigation_counts().rejected);
      log.nav_accepted[row] = static_cast<int>(loop_.navigation_counts().accepted);
    }
    if (c.helm) {
      log.helm_state[row] = c.helm->state;
      log.helm_progress[row] = c.helm->progress;
      for (int i = 0; i < 12; ++i)
        log.helm_owner[row * 12 + static_cast<std::size_t>(i)] = c.helm->owner[static_cast<std::size_t>(i)];
    }
    log.time_s[row] = t0 + t;
    for (int i = 0; i < 12; ++i) {
      log.state[row * 12 + static_cast<std::size_t>(i)] = truth[i];
      log.setpoint[row * 12 + static_cast<std::size_t>(i)] = c.setpoint[i];
      log.tau_desired[row * 12 + static_cast<std::size_t>(i)] = c.control->tau[i];
      log.tau_achieved[row * 12 + static_cast<std::size_t>(i)] = alloc.wrench_achieved[i];
    }
    log.mode[row] = c.mode;
    for (int j = 0; j < nt; ++j) {
      const std::size_t cell = row * static_cast<std::size_t>(nt) + static_cast<std::size_t>(j);
      log.force_N[cell] = alloc.forces_N[j];
      log.command[cell] = alloc.commands[j];
      log.servo_rad[cell] = alloc.servo_angles_rad[j];
      log.thrust_actual_N[cell] = simulator_.state().thruster_forces_N[j];
    }
    log.control_status[row] = static_cast<int>(c.control->status);
    log.allocation_status[row] = static_cast<int>(alloc.status);
    ++log.rows;
    ++cycles_since_reset_;
    if (nav) {
      // The sensors see every RK4 step (the IMU averages over its interval), the filter fuses them.
      for (int j = 0; j < physics_steps_; ++j) {
        simulator_.step(physics_dt_s_);
        navigate();
      }
    } else {
      simulator_.step(dt);
    }
  }
}

}  // namespace mvp
