#include "mvp/runtime/closed_loop.hpp"

#include <cmath>
#include <limits>

#include "mvp/core/error.hpp"
#include "mvp/simulation/random.hpp"

namespace mvp {
namespace {

SimulatorSettings simulator_settings(const ClosedLoopSettings& s) {
  if (!(s.control_rate_Hz > 0.0 && std::isfinite(s.control_rate_Hz))) {
    throw InputError("control_rate_Hz", format_number(s.control_rate_Hz), "must be > 0");
  }
  if (!(s.physics_rate_Hz >= s.control_rate_Hz && std::isfinite(s.physics_rate_Hz))) {
    throw InputError("physics_rate_Hz", format_number(s.physics_rate_Hz),
                     "must be >= control_rate_Hz (" + format_number(s.control_rate_Hz) + ")");
  }
  SimulatorSettings sim;
  // The physics step divides the control period exactly.
  const double steps = std::max(1.0, std::round(s.physics_rate_Hz / s.control_rate_Hz));
  sim.dt_s = 1.0 / (s.control_rate_Hz * steps);
  sim.thruster_time_constant_s = s.thruster_time_constant_s;
  sim.current_ned_m_s = s.current_ned_m_s;
  return sim;
}

/// The vehicle whose sensors the loop samples: the presets overridden as the settings say.
Vehicle vehicle_for_sensors(const Vehicle& vehicle, const LoopNavigationSettings& nav) {
  Vehicle v = vehicle;
  if (nav.source != NavSource::ekf) return v;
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
    }
  }
  if (!first(SensorType::imu))
    throw InputError("navigation.source", "ekf", "the vehicle needs an imu sensor (the EKF is driven by it)");
  return v;
}

}  // namespace

ClosedLoop::ClosedLoop(const Vehicle& vehicle, ClosedLoopSettings settings)
    : vehicle_(vehicle),
      settings_(settings),
      simulator_(vehicle, simulator_settings(settings)),
      controller_(vehicle, settings.controller),
      allocator_(vehicle, settings.allocator),
      sensor_vehicle_(vehicle_for_sensors(vehicle, settings.navigation)) {
  log_.thrusters = static_cast<int>(vehicle.thrusters.size());
  const SimulatorSettings sim = simulator_settings(settings);
  physics_steps_ = std::max(1, static_cast<int>(std::lround(1.0 / (settings.control_rate_Hz * sim.dt_s))));
  physics_dt_s_ = sim.dt_s;
  if (settings.navigation.source == NavSource::ekf) {
    const double floor = settings.navigation.seafloor_depth_m;
    if (!(floor > 0.0 && std::isfinite(floor)))
      throw InputError("navigation.seafloor_depth_m", format_number(floor), "must be > 0 and finite");
    // Builds the sensors once here, so that bad specs fail at construction.
    start_navigation_models();
  }
}

void ClosedLoop::start_navigation_models() {
  const LoopNavigationSettings& nav = settings_.navigation;
  SensorSuiteSettings suite;
  suite.environment.seafloor_depth_m =
      std::isfinite(settings_.seabed_depth_m) ? settings_.seabed_depth_m : nav.seafloor_depth_m;
  suite.environment.water_density_kg_m3 = vehicle_.body.water_density_kg_m3;
  suite.datum = nav.datum;
  suite.seed = nav.seed;
  sensors_.reset();
  sensors_.emplace(sensor_vehicle_, suite);
  EkfSettings es = EkfSettings::from_vehicle(sensor_vehicle_);
  es.datum = nav.datum;
  ekf_.reset();
  ekf_.emplace(es);
  nav_counts_ = LoopNavigationCounts{};
}

void ClosedLoop::start_navigation() {
  const LoopNavigationSettings& nav = settings_.navigation;
  start_navigation_models();  // fresh sensor streams and filter: every reset() is the same run
  const SimState& truth = simulator_.state();
  if (nav.initialisation == NavInitialisation::gps) {
    sensors_->poll(simulator_, readings_);
    if (!(readings_.has_gps && readings_.gps_status == Status::ok && readings_.has_attitude)) {
      throw InputError("navigation.initialisation", "gps",
                       "needs a GPS fix and an AHRS attitude at the start (gps and ahrs sensors, "
                       "the antenna at the surface); use truth otherwise");
    }
    ekf_->initialise_from_gps(readings_.gps, readings_.attitude);
    if (readings_.has_imu) ekf_->predict(readings_.imu);
    if (readings_.has_depth) count(ekf_->update_depth(readings_.depth));
    if (readings_.has_dvl) count(ekf_->update_dvl(readings_.dvl));
    return;
  }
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
  ekf_->initialise(init);
  navigate();
}

void ClosedLoop::count(const UpdateResult& r) noexcept {
  // Every innovation the filter computed counts in the NIS, the gated ones too: leaving them out
  // truncates the chi-square tail (at the 99.9 % gate, ~1.3 % of a 1-D NIS's mean), and a filter
  // that gates its way out of trouble would look consistent. Only a gated result carries a
  // dimension among the rejected ones (ekf.cpp: every other rejection returns before S is formed).
  if (r.dimension > 0) {
    nav_counts_.nis_sum += r.mahalanobis_sq;
    nav_counts_.nis_dimensions += r.dimension;
  }
  if (r.status == Status::ok) {
    ++nav_counts_.accepted;
  } else {
    ++nav_counts_.rejected;
    ++cycle_rejections_;
  }
}

void ClosedLoop::navigate() noexcept {
  SensorReadings& r = readings_;
  sensors_->poll(simulator_, r);
  Ekf& ekf = *ekf_;
  if (r.has_imu) {
    ++nav_counts_.imu_samples;
    if (ekf.predict(r.imu).status != Status::ok) ++nav_counts_.predict_failed;
  }
  if (r.has_dvl) count(ekf.update_dvl(r.dvl));
  if (r.has_depth) count(ekf.update_depth(r.depth));
  if (r.has_gps && r.gps_status == Status::ok) count(ekf.update_gps(r.gps));  // at the surface only
  if (r.has_attitude) count(ekf.update_attitude(r.attitude));
  if (r.has_position) count(ekf.update_position(r.position));
}

void ClosedLoop::reset(const Vector12& state) {
  simulator_.reset(state);
  controller_.reset();
  allocator_.reset();
  // The allocator's servo angles are where the last run left them: start them where the simulator's
  // servos now are, so that every run after reset() is the same run.
  allocator_.set_servo_angles(simulator_.state().servo_angles_rad);
  setpoint_ = state;
  for (int i = 6; i < 12; ++i) setpoint_[i] = 0.0;  // velocities: hold still
  controller_.set_setpoint(setpoint_);
  if (settings_.navigation.source == NavSource::ekf) start_navigation();
}

const LoopLog& ClosedLoop::run(double duration_s, const std::vector<LoopEvent>& events) {
  if (!(duration_s > 0.0 && std::isfinite(duration_s))) {
    throw InputError("duration_s", format_number(duration_s), "must be > 0 and finite");
  }
  for (std::size_t i = 0; i < events.size(); ++i) {
    const LoopEvent& e = events[i];
    if (e.mode >= static_cast<int>(vehicle_.control_modes.size()) || e.mode < -1) {
      throw InputError("events[" + std::to_string(i) + "].mode", std::to_string(e.mode),
                       "must index vehicle.control_modes (or -1 to keep the mode)");
    }
    if (i > 0 && e.time_s < events[i - 1].time_s) {
      throw InputError("events[" + std::to_string(i) + "].time_s", format_number(e.time_s),
                       "events must be sorted by time");
    }
  }
  const double dt = 1.0 / settings_.control_rate_Hz;
  const int rows = static_cast<int>(std::floor(duration_s / dt + 1e-9));
  const int nt = log_.thrusters;
  LoopLog& log = log_;
  log.rows = rows;
  log.time_s.assign(static_cast<std::size_t>(rows), 0.0);
  log.state.assign(static_cast<std::size_t>(rows) * 12, 0.0);
  log.setpoint.assign(static_cast<std::size_t>(rows) * 12, 0.0);
  log.mode.assign(static_cast<std::size_t>(rows), 0);
  log.tau_desired.assign(static_cast<std::size_t>(rows) * 12, 0.0);
  log.tau_achieved.assign(static_cast<std::size_t>(rows) * 12, 0.0);
  log.force_N.assign(static_cast<std::size_t>(rows) * nt, 0.0);
  log.command.assign(static_cast<std::size_t>(rows) * nt, 0.0);
  log.servo_rad.assign(static_cast<std::size_t>(rows) * nt, 0.0);
  log.thrust_actual_N.assign(static_cast<std::size_t>(rows) * nt, 0.0);
  log.control_status.assign(static_cast<std::size_t>(rows), 0);
  log.allocation_status.assign(static_cast<std::size_t>(rows), 0);
  log.helm_state.assign(static_cast<std::size_t>(rows), -1);
  log.helm_progress.assign(static_cast<std::size_t>(rows), -1);
  log.helm_owner.assign(static_cast<std::size_t>(rows) * 12, kOwnerNone);
  const bool nav = settings_.navigation.source == NavSource::ekf;
  if (nav && !ekf_->initialised()) start_navigation();  // run() without reset(): start here
  log.navigation = nav;
  const std::size_t nav_rows = nav ? static_cast<std::size_t>(rows) : 0;
  log.nav_state.assign(nav_rows * 12, 0.0);
  log.nav_position_std_m.assign(nav_rows * 3, 0.0);
  log.nav_position_nees.assign(nav_rows, 0.0);
  log.nav_status.assign(nav_rows, 0);
  log.nav_rejected.assign(nav_rows, 0);
  log.nav_accepted.assign(nav_rows, 0);
  BehaviorInput guidance;

  const double t0 = simulator_.state().time_s;
  std::size_t next_event = 0;
  for (int k = 0; k < rows; ++k) {
    const double t = k * dt;
    while (next_event < events.size() && events[next_event].time_s <= t + 1e-12) {
      const LoopEvent& e = events[next_event++];
      if (e.mode >= 0) controller_.set_mode(e.mode);
      for (Dof d : kAllDofs) {
        if (e.dofs.contains(d)) setpoint_[index(d)] = e.setpoint[index(d)];
      }
      controller_.set_setpoint(setpoint_);
    }
    const Vector12 truth = simulator_.dof_state();
    const Vector12 state = nav ? ekf_->state12() : truth;  // what guidance and control act on
    if (nav) {
      const auto row = static_cast<std::size_t>(k);
      for (int i = 0; i < 12; ++i) log.nav_state[row * 12 + static_cast<std::size_t>(i)] = state[i];
      const Matrix3 ppp = ekf_->covariance().block<3, 3>(0, 0);
      for (int i = 0; i < 3; ++i)
        log.nav_position_std_m[row * 3 + static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, ppp(i, i)));
      const Vector3 e = ekf_->position() - simulator_.state().position_m;
      log.nav_position_nees[row] = e.dot(ppp.ldlt().solve(e));
      log.nav_status[row] = static_cast<int>(
          !ekf_->imu_healthy(simulator_.state().time_s) ? Status::fallback
          : cycle_rejections_ > 0                      ? Status::rejected
                                                       : Status::ok);
      log.nav_rejected[row] = static_cast<int>(nav_counts_.rejected);
      log.nav_accepted[row] = static_cast<int>(nav_counts_.accepted);
      cycle_rejections_ = 0;
    }
    if (helm_) {
      guidance.state = state;
      guidance.time_s = t0 + t;
      guidance.dt_s = dt;
      guidance.altitude_m = std::isfinite(settings_.seabed_depth_m)
                                ? settings_.seabed_depth_m - state[index(Dof::z)]
                                : std::numeric_limits<double>::quiet_NaN();
      const HelmOutput& h = helm_->step(guidance);
      if (h.mode != controller_.mode_index()) controller_.set_mode(h.mode);
      for (Dof d : kAllDofs) {
        if (h.dofs.contains(d)) setpoint_[index(d)] = h.setpoint[index(d)];
      }
      controller_.set_setpoint(setpoint_);
      log.helm_state[static_cast<std::size_t>(k)] = h.state;
      log.helm_progress[static_cast<std::size_t>(k)] = h.progress;
      for (int i = 0; i < 12; ++i) {
        log.helm_owner[static_cast<std::size_t>(k) * 12 + static_cast<std::size_t>(i)] =
            h.owner[static_cast<std::size_t>(i)];
      }
    }
    const ControlOutput& out = controller_.step(state, dt);
    const AllocationResult& alloc =
        allocator_.allocate(out.tau, out.dofs, state.segment<3>(3), dt);
    controller_.feedback(alloc.wrench_achieved);
    simulator_.set_commands(alloc.commands, alloc.servo_angles_rad);

    const auto row = static_cast<std::size_t>(k);
    log.time_s[row] = t0 + t;
    for (int i = 0; i < 12; ++i) {
      log.state[row * 12 + static_cast<std::size_t>(i)] = truth[i];
      log.setpoint[row * 12 + static_cast<std::size_t>(i)] = setpoint_[i];
      log.tau_desired[row * 12 + static_cast<std::size_t>(i)] = out.tau[i];
      log.tau_achieved[row * 12 + static_cast<std::size_t>(i)] = alloc.wrench_achieved[i];
    }
    log.mode[row] = controller_.mode_index();
    for (int j = 0; j < nt; ++j) {
      const std::size_t c = row * static_cast<std::size_t>(nt) + static_cast<std::size_t>(j);
      log.force_N[c] = alloc.forces_N[j];
      log.command[c] = alloc.commands[j];
      log.servo_rad[c] = alloc.servo_angles_rad[j];
      log.thrust_actual_N[c] = simulator_.state().thruster_forces_N[j];
    }
    log.control_status[row] = static_cast<int>(out.status);
    log.allocation_status[row] = static_cast<int>(alloc.status);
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
  return log;
}

}  // namespace mvp
