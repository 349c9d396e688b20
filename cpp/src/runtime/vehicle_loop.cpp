#include "mvp/runtime/vehicle_loop.hpp"

#include <cmath>
#include <limits>

#include "mvp/core/error.hpp"

namespace mvp {
namespace {

double checked_period(const VehicleLoopSettings& s) {
  if (!(s.control_rate_Hz > 0.0 && std::isfinite(s.control_rate_Hz))) {
    throw InputError("control_rate_Hz", format_number(s.control_rate_Hz), "must be > 0");
  }
  return 1.0 / s.control_rate_Hz;
}

}  // namespace

void check_events(const Vehicle& vehicle, const std::vector<LoopEvent>& events) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    const LoopEvent& e = events[i];
    if (e.mode >= static_cast<int>(vehicle.control_modes.size()) || e.mode < -1) {
      throw InputError("events[" + std::to_string(i) + "].mode", std::to_string(e.mode),
                       "must index vehicle.control_modes (or -1 to keep the mode)");
    }
    if (i > 0 && e.time_s < events[i - 1].time_s) {
      throw InputError("events[" + std::to_string(i) + "].time_s", format_number(e.time_s),
                       "events must be sorted by time");
    }
  }
}

double horizontal_position_std_m(const Ekf& ekf) noexcept {
  const Eigen::Matrix2d p = ekf.covariance().block<2, 2>(0, 0);
  // Larger eigenvalue of the symmetric 2×2 horizontal position covariance.
  const double mean = 0.5 * (p(0, 0) + p(1, 1));
  const double diff = 0.5 * (p(0, 0) - p(1, 1));
  return std::sqrt(std::max(0.0, mean + std::hypot(diff, p(0, 1))));
}

VehicleLoop::VehicleLoop(const Vehicle& vehicle, VehicleLoopSettings settings)
    : vehicle_(vehicle),
      settings_(settings),
      dt_(checked_period(settings)),
      controller_(vehicle, settings.controller),
      allocator_(vehicle, settings.allocator) {
  // Builds the filter once here, so that bad sensor specs fail at construction.
  if (settings_.navigation) start_filter();
  const auto n = static_cast<std::size_t>(vehicle.thrusters.size());
  suspect_since_s_ = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), kNaN);
  recent_ask_N_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  declared_failed_.assign(n, 0);
  failures_.reserve(n);
  stopped_ = allocator_.last();  // sizes its vectors once
  if (!(settings_.thruster_fault_min_force_N > 0.0) || !(settings_.thruster_fault_ratio > 0.0 && settings_.thruster_fault_ratio < 1.0) ||
      !(settings_.thruster_fault_s >= 0.0 && std::isfinite(settings_.thruster_fault_s))) {
    throw InputError("thruster_fault_*",
                     format_number(settings_.thruster_fault_min_force_N) + ", " + format_number(settings_.thruster_fault_ratio) +
                         ", " + format_number(settings_.thruster_fault_s),
                     "min_force_N > 0, 0 < ratio < 1, time >= 0 and finite");
  }
  if (!(settings_.thruster_runaway_ratio >= 1.0 && std::isfinite(settings_.thruster_runaway_ratio))) {
    throw InputError("thruster_runaway_ratio", format_number(settings_.thruster_runaway_ratio), "must be >= 1 and finite");
  }
}

void VehicleLoop::set_helm(std::shared_ptr<Helm> helm) noexcept {
  helm_ = std::move(helm);
  watchdog_ = HealthWatchdog(helm_ ? helm_->config().health : HealthConfig{});
  health_trip_ = nullptr;
  health_trip_time_s_ = kNaN;
}

void VehicleLoop::motor_link_lost(double time_s) noexcept {
  if (link_lost_) return;
  link_lost_ = true;
  stopped_reason_ = "motor link lost: thrust held at zero";
  stopped_time_s_ = time_s;
  // With the watchdog on, its first check trips at the next step (the trip is logged as such).
  if (helm_ && !watchdog_.enabled()) helm_->fail("motor link lost");
}

void VehicleLoop::set_thruster_health(int j, bool healthy, double time_s) noexcept {
  if (j < 0 || j >= static_cast<int>(declared_failed_.size())) return;
  const auto k = static_cast<std::size_t>(j);
  if (healthy) {
    if (declared_failed_[k]) {
      declared_failed_[k] = 0;
      allocator_.set_failed(j, false);
      for (std::size_t i = 0; i < failures_.size(); ++i)
        if (failures_[i].thruster == j) { failures_.erase(failures_.begin() + static_cast<std::ptrdiff_t>(i)); break; }
    }
    suspect_since_s_[j] = kNaN;
    return;
  }
  if (declared_failed_[k]) return;
  declared_failed_[k] = 1;
  allocator_.set_failed(j, true);
  if (failures_.size() < failures_.capacity()) failures_.push_back(ThrusterFailure{j, time_s, true});
}

void VehicleLoop::report_thrust(const Eigen::VectorXd& forces_N, double time_s) noexcept {
  if (forces_N.size() != suspect_since_s_.size() || !out_.allocation) return;
  const Eigen::VectorXd& asked = out_.allocation->forces_N;
  const double since_s = std::isnan(last_thrust_report_s_) ? 0.0 : std::max(0.0, time_s - last_thrust_report_s_);
  last_thrust_report_s_ = time_s;
  const double decay = std::exp(-since_s / std::max(settings_.thruster_fault_s, 1e-3));
  for (Eigen::Index j = 0; j < forces_N.size(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double want = std::abs(asked[j]);
    recent_ask_N_[j] = std::isfinite(want) ? std::max(want, recent_ask_N_[j] * decay) : recent_ask_N_[j];
    if (declared_failed_[k]) continue;
    const double given = std::abs(forces_N[j]);
    const bool short_of_it = want >= settings_.thruster_fault_min_force_N &&
                             !(given >= settings_.thruster_fault_ratio * want);
    // NaN telemetry is "short of it" above and never a runaway here.
    const bool runs_away =
        given > settings_.thruster_runaway_ratio * recent_ask_N_[j] + settings_.thruster_fault_min_force_N;
    if (!short_of_it && !runs_away) {
      suspect_since_s_[j] = kNaN;
    } else if (std::isnan(suspect_since_s_[j])) {
      suspect_since_s_[j] = time_s;
    } else if (time_s - suspect_since_s_[j] >= settings_.thruster_fault_s) {
      declared_failed_[k] = 1;
      allocator_.set_failed(static_cast<int>(j), true);
      if (failures_.size() < failures_.capacity())
        failures_.push_back(ThrusterFailure{static_cast<int>(j), time_s, false, runs_away && !short_of_it});
    }
  }
}

void VehicleLoop::start_filter() {
  EkfSettings es = EkfSettings::from_vehicle(vehicle_);
  es.datum = settings_.datum;
  ekf_.reset();
  ekf_.emplace(es);
  nav_counts_ = LoopNavigationCounts{};
  cycle_rejections_ = 0;
}

void VehicleLoop::reset(const Vector12& state, const Eigen::VectorXd& servo_angles_rad) {
  controller_.reset();
  allocator_.reset();
  teleop_until_s_ = -kInf;
  // The allocator's servo angles are where the last run left them: start them where the servos now
  // are, so that every run after reset() is the same run.
  if (servo_angles_rad.size() > 0) allocator_.set_servo_angles(servo_angles_rad);
  setpoint_ = state;
  for (int i = 6; i < 12; ++i) setpoint_[i] = 0.0;  // velocities: hold still
  controller_.set_setpoint(setpoint_);
  out_ = CycleOutput{};
  out_.state = state;
  watchdog_.reset();
  health_trip_ = nullptr;
  health_trip_time_s_ = kNaN;
  // Thrusters start healthy; a failure reported or detected before stays known to the allocator
  // only until reset.
  for (std::size_t j = 0; j < declared_failed_.size(); ++j) {
    if (declared_failed_[j]) allocator_.set_failed(static_cast<int>(j), false);
    declared_failed_[j] = 0;
  }
  suspect_since_s_.setConstant(kNaN);
  recent_ask_N_.setZero();
  last_thrust_report_s_ = kNaN;
  failures_.clear();
  stopped_reason_ = nullptr;
  link_lost_ = false;
  stopped_time_s_ = kNaN;
  if (settings_.navigation) start_filter();  // a fresh, uninitialised filter
}

void VehicleLoop::initialise_navigation(const EkfInitialState& initial) {
  if (!ekf_) throw InputError("navigation", "off", "initialise_navigation needs settings.navigation = true");
  ekf_->initialise(initial);
}

void VehicleLoop::initialise_navigation(const SensorReadings& r) {
  if (!ekf_) throw InputError("navigation", "off", "initialise_navigation needs settings.navigation = true");
  if (!(r.has_gps && r.gps_status == Status::ok && r.has_attitude)) {
    throw InputError("navigation.initialisation", "gps",
                     "needs a GPS fix and an AHRS attitude at the start (gps and ahrs sensors, "
                     "the antenna at the surface); use truth otherwise");
  }
  ekf_->initialise_from_gps(r.gps, r.attitude);
  if (r.has_imu) ekf_->predict(r.imu);
  if (r.has_depth) count(ekf_->update_depth(r.depth));
  if (r.has_dvl) count(ekf_->update_dvl(r.dvl));
}

void VehicleLoop::count(const UpdateResult& r) noexcept {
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

void VehicleLoop::fuse(const SensorReadings& r) noexcept {
  if (!navigation_initialised()) return;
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

void VehicleLoop::apply(const LoopEvent& e) noexcept {
  if (e.mode >= 0 && e.mode < static_cast<int>(vehicle_.control_modes.size())) controller_.set_mode(e.mode);
  for (Dof d : kAllDofs) {
    if (e.dofs.contains(d)) setpoint_[index(d)] = e.setpoint[index(d)];
  }
  controller_.set_setpoint(setpoint_);
}

void VehicleLoop::teleoperate(int mode, DofSet dofs, const Vector12& setpoint, double until_s) noexcept {
  if (mode < 0 || mode >= static_cast<int>(vehicle_.control_modes.size())) return;
  teleop_mode_ = mode;
  teleop_dofs_ = dofs;
  teleop_setpoint_ = setpoint;
  teleop_until_s_ = until_s;
}

TransitionResult VehicleLoop::request(const std::string& state) {
  if (!helm_) return TransitionResult{false, "no helm"};
  return helm_->request_transition(state);
}

void VehicleLoop::set_mission_end(const std::string& state, double after_s) {
  if (!(after_s >= 0.0 && std::isfinite(after_s)))
    throw InputError("end_after_s", format_number(after_s), "must be >= 0 and finite");
  if (!state.empty() && helm_ && helm_->find_state(state) < 0)
    throw InputError("end_state", state, "not a state of the helm");
  end_state_ = state;
  end_after_s_ = after_s;
}

bool VehicleLoop::mission_complete(double time_s) const noexcept {
  if (end_state_.empty() || !helm_ || !helm_->started()) return false;
  if (helm_->state_name() != end_state_) return false;
  return time_s - helm_->state_entered_s() >= end_after_s_;
}

const CycleOutput& VehicleLoop::step(double time_s) noexcept {
  return step(time_s, navigation_initialised() ? ekf_->state12() : out_.state);
}

const CycleOutput& VehicleLoop::step(double time_s, const Vector12& state) noexcept {
  CycleOutput& out = out_;
  out.time_s = time_s;
  out.state = state;
  out.nav_status = !navigation_initialised()     ? Status::ok
                   : !ekf_->imu_healthy(time_s) ? Status::fallback
                   : cycle_rejections_ > 0      ? Status::rejected
                                                : Status::ok;
  cycle_rejections_ = 0;
  out.helm = nullptr;
  out.health = nullptr;
  const double position_std_m = navigation_initialised() ? horizontal_position_std_m(*ekf_) : 0.0;
  if (helm_ && watchdog_.enabled() && !health_trip_) {  // one trip per run: the fail state's own
                                                        // transitions (e.g. surfaced → done) stand
    HealthInput in;
    in.time_s = time_s;
    in.state = state;
    in.position_std_m = position_std_m;
    in.has_progress = helm_->started() && helm_->output().progress >= 0;
    in.cross_track_m = helm_->started() ? helm_->output().cross_track_m : kNaN;
    in.thruster_failed = !failures_.empty();
    in.motor_link_lost = link_lost_;
    if (const char* why = watchdog_.check(in)) {
      health_trip_ = why;
      health_trip_time_s_ = time_s;
      helm_->fail(why);
      out.health = why;
    }
  }
  if (helm_) {
    guidance_.state = state;
    guidance_.time_s = time_s;
    guidance_.dt_s = dt_;
    // NaN (a poisoned filter) is the watchdog's to report; the behaviors then see no margin.
    guidance_.position_std_m = std::isfinite(position_std_m) ? position_std_m : 0.0;
    guidance_.altitude_m = std::isfinite(settings_.seabed_depth_m)
                               ? settings_.seabed_depth_m - state[index(Dof::z)]
                               : std::numeric_limits<double>::quiet_NaN();
    const HelmOutput& h = helm_->step(guidance_);
    const bool teleop = teleoperating(time_s);
    const int mode = teleop ? teleop_mode_ : h.mode;
    if (mode != controller_.mode_index()) controller_.set_mode(mode);
    for (Dof d : kAllDofs) {
      if (h.dofs.contains(d)) setpoint_[index(d)] = h.setpoint[index(d)];
      if (teleop && teleop_dofs_.contains(d)) setpoint_[index(d)] = teleop_setpoint_[index(d)];
    }
    controller_.set_setpoint(setpoint_);
    out.helm = &h;
  } else if (teleoperating(time_s)) {
    if (teleop_mode_ != controller_.mode_index()) controller_.set_mode(teleop_mode_);
    for (Dof d : kAllDofs)
      if (teleop_dofs_.contains(d)) setpoint_[index(d)] = teleop_setpoint_[index(d)];
    controller_.set_setpoint(setpoint_);
  }
  if (!stopped_reason_ && !failures_.empty() && watchdog_.enabled() &&
      (std::abs(state[index(Dof::roll)]) > watchdog_.config().max_roll_pitch_rad ||
       std::abs(state[index(Dof::pitch)]) > watchdog_.config().max_roll_pitch_rad)) {
    stopped_reason_ = "attitude not held without the failed thruster: thrust stopped";
    stopped_time_s_ = time_s;
  }
  const ControlOutput& control = controller_.step(state, dt_);
  const AllocationResult* result = &allocator_.allocate(control.tau, control.dofs, state.segment<3>(3), dt_);
  if (stopped_reason_) {
    stopped_ = *result;  // same sizes: no allocation
    stopped_.forces_N.setZero();
    stopped_.commands.setZero();
    stopped_.achieved_forces_N.setZero();
    stopped_.wrench_achieved.setZero();
    stopped_.residual = stopped_.wrench_desired;
    stopped_.status = Status::fallback;
    stopped_.reason = stopped_reason_;
    result = &stopped_;
  }
  const AllocationResult& alloc = *result;
  controller_.feedback(alloc.wrench_achieved);
  out.setpoint = setpoint_;
  out.mode = controller_.mode_index();
  out.control = &control;
  out.allocation = &alloc;
  return out;
}

}  // namespace mvp
