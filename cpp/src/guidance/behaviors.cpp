#include "mvp/guidance/behaviors.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/guidance/registry.hpp"

namespace mvp {

double RateLimited::update(double goal, double dt) noexcept {
  double diff = goal - value;
  if (angle) diff = wrap_angle(diff);
  const double step = rate * dt;
  value += std::clamp(diff, -step, step);
  if (angle) value = wrap_angle(value);
  return value;
}

void SmoothReference::reset(double x, double v) noexcept {
  value = x;
  rate = std::isfinite(v) ? std::clamp(v, -rate_max, rate_max) : 0.0;
  accel = 0.0;
}

double SmoothReference::update(double goal, double goal_rate, double dt) noexcept {
  double err = goal - value;
  if (angle) err = wrap_angle(err);
  if (!std::isfinite(accel_max)) {  // no acceleration bound: a plain rate limit
    const double step = rate_max * dt;
    const double move = std::clamp(err, -step, step);
    rate = dt > 0.0 ? move / dt : 0.0;
    accel = 0.0;
    value += move;
  } else {
    const double w = bandwidth_rad_s;
    // Approach speed: linear near the goal, and never faster than what half the acceleration
    // bound can brake within the distance left (the rest covers the jerk stage's lag): no overshoot.
    const double speed = std::min({rate_max, w / 3.0 * std::abs(err), std::sqrt(accel_max * std::abs(err))});
    const double v_goal = goal_rate + std::copysign(speed, err);
    const double a_goal = std::clamp(w * (v_goal - rate), -accel_max, accel_max);
    // Exact first-order step of a toward a_goal (stable for any dt·3ω).
    accel += (1.0 - std::exp(-3.0 * w * dt)) * (a_goal - accel);
    const double v_max = rate_max + std::abs(goal_rate);
    rate = std::clamp(rate + dt * accel, -v_max, v_max);
    value += dt * rate;
  }
  if (angle) value = wrap_angle(value);
  return value;
}

// --- timer ------------------------------------------------------------------------------------------

TimerBehavior::TimerBehavior(std::string name, double duration_s)
    : Behavior("timer", std::move(name), DofSet{}), duration_s_(duration_s) {}
void TimerBehavior::activate(const BehaviorInput& in) noexcept { start_s_ = in.time_s; }
void TimerBehavior::request(const BehaviorInput& in, BehaviorOutput& out) noexcept {
  if (in.time_s - start_s_ >= duration_s_ - 1e-9) {
    out.status = BehaviorStatus::done;
    out.reason = "timer elapsed";
  }
}

// --- hold position ----------------------------------------------------------------------------------

HoldPositionBehavior::HoldPositionBehavior(std::string name, bool fixed, const Vector3& position_m,
                                           double yaw_rad, bool fixed_yaw)
    : Behavior("hold_position", std::move(name), DofSet{Dof::x, Dof::y, Dof::z, Dof::yaw}),
      fixed_(fixed), fixed_yaw_(fixed_yaw), position_m_(position_m), target_m_(position_m),
      yaw_rad_(yaw_rad) {}
void HoldPositionBehavior::activate(const BehaviorInput& in) noexcept {
  target_m_ = fixed_ ? position_m_ : Vector3(in.state.head<3>());
  target_yaw_ = fixed_yaw_ ? yaw_rad_ : in.state[index(Dof::yaw)];
}
void HoldPositionBehavior::request(const BehaviorInput&, BehaviorOutput& out) noexcept {
  out.dofs = dofs();
  out.setpoint.head<3>() = target_m_;
  out.setpoint[index(Dof::yaw)] = target_yaw_;
}

// --- depth ------------------------------------------------------------------------------------------

DepthBehavior::DepthBehavior(std::string name, double depth_m, double rate_max_m_s, double tolerance_m)
    : Behavior("depth", std::move(name), DofSet{Dof::z}), depth_m_(depth_m), tolerance_m_(tolerance_m) {
  ref_.rate = rate_max_m_s;
}
void DepthBehavior::activate(const BehaviorInput& in) noexcept { ref_.value = in.state[index(Dof::z)]; }
void DepthBehavior::request(const BehaviorInput& in, BehaviorOutput& out) noexcept {
  if (in.has_last_setpoint) ref_.value = in.last_setpoint[index(Dof::z)];
  out.dofs = dofs();
  out.setpoint[index(Dof::z)] = ref_.update(depth_m_, in.dt_s);
  if (std::abs(in.state[index(Dof::z)] - depth_m_) <= tolerance_m_) {
    out.status = BehaviorStatus::done;
    out.reason = "depth reached";
  }
}

// --- altitude ---------------------------------------------------------------------------------------

AltitudeBehavior::AltitudeBehavior(std::string name, double altitude_m, double min_altitude_m,
                                   double rate_max_m_s)
    : Behavior("altitude", std::move(name), DofSet{Dof::z}), altitude_m_(altitude_m),
      min_altitude_m_(min_altitude_m) {
  ref_.rate = rate_max_m_s;
}
void AltitudeBehavior::activate(const BehaviorInput& in) noexcept { ref_.value = in.state[index(Dof::z)]; }
void AltitudeBehavior::request(const BehaviorInput& in, BehaviorOutput& out) noexcept {
  const double z = in.state[index(Dof::z)];
  if (!std::isfinite(in.altitude_m)) {
    ref_.value = z;
    out.reason = "no altitude fix";
    return;
  }
  const double seabed = z + in.altitude_m;
  out.dofs = dofs();
  if (in.altitude_m < min_altitude_m_) {
    ref_.value = seabed - min_altitude_m_;  // climb to the floor now
    out.setpoint[index(Dof::z)] = ref_.value;
    out.status = BehaviorStatus::failed;
    out.reason = "below the safety floor";
    return;
  }
  const double goal = seabed - std::max(altitude_m_, min_altitude_m_);
  out.setpoint[index(Dof::z)] = std::min(ref_.update(goal, in.dt_s), seabed - min_altitude_m_);
}

// --- periodic surfacing -----------------------------------------------------------------------------

PeriodicSurfacingBehavior::PeriodicSurfacingBehavior(std::string name, double interval_s,
                                                     double duration_s, double surface_depth_m,
                                                     double surge_speed_m_s, double rate_max_m_s)
    : Behavior("periodic_surfacing", std::move(name), DofSet{Dof::z, Dof::u}),
      interval_s_(interval_s), duration_s_(duration_s), surface_depth_m_(surface_depth_m),
      surge_speed_m_s_(surge_speed_m_s) {
  ref_.rate = rate_max_m_s;
}
void PeriodicSurfacingBehavior::request(const BehaviorInput& in, BehaviorOutput& out) noexcept {
  const double period = interval_s_ + duration_s_;
  const double phase = std::fmod(in.state_time_s, period);
  const bool now = phase >= interval_s_;
  if (now && !surfacing_) {
    ref_.value = in.has_last_setpoint ? in.last_setpoint[index(Dof::z)] : in.state[index(Dof::z)];
    ++count_;
  }
  surfacing_ = now;
  if (!now) return;
  out.dofs = dofs();
  out.setpoint[index(Dof::z)] = ref_.update(surface_depth_m_, in.dt_s);
  out.setpoint[index(Dof::u)] = surge_speed_m_s_;
  out.reason = "surfacing";
}

// --- sensor timeout ---------------------------------------------------------------------------------

SensorTimeoutBehavior::SensorTimeoutBehavior(std::string name, std::string sensor, double timeout_s,
                                             double surface_depth_m, double rate_max_m_s)
    : Behavior("sensor_timeout", std::move(name), DofSet{Dof::z, Dof::u}), sensor_(std::move(sensor)),
      timeout_s_(timeout_s), surface_depth_m_(surface_depth_m) {
  ref_.rate = rate_max_m_s;
}
void SensorTimeoutBehavior::activate(const BehaviorInput& in) noexcept {
  last_s_ = std::max(last_s_, in.time_s);
  active_ = false;
}
void SensorTimeoutBehavior::on_sensor(std::string_view sensor, double time_s) noexcept {
  if (sensor == sensor_) last_s_ = std::max(last_s_, time_s);
}
void SensorTimeoutBehavior::request(const BehaviorInput& in, BehaviorOutput& out) noexcept {
  const bool timed_out = in.time_s - last_s_ > timeout_s_;
  if (!timed_out) {
    active_ = false;
    return;
  }
  if (!active_) ref_.value = in.state[index(Dof::z)];
  active_ = true;
  out.dofs = dofs();
  out.setpoint[index(Dof::z)] = ref_.update(surface_depth_m_, in.dt_s);
  out.setpoint[index(Dof::u)] = 0.0;
  out.status = BehaviorStatus::failed;
  out.reason = "sensor timeout";
}

// --- teleoperation ----------------------------------------------------------------------------------

TeleoperationBehavior::TeleoperationBehavior(std::string name, DofSet dofs, const Vector12& limits,
                                             double deadman_timeout_s)
    : Behavior("teleoperation", std::move(name), dofs), limits_(limits),
      deadman_timeout_s_(deadman_timeout_s) {}
void TeleoperationBehavior::activate(const BehaviorInput& in) noexcept {
  // Entering the state is not an input: start from "hold still here".
  for (Dof d : kAllDofs) input_[index(d)] = is_world(d) ? in.state[index(d)] : 0.0;
  has_input_ = false;
}
bool TeleoperationBehavior::command(const Vector12& values, double time_s) noexcept {
  for (Dof d : kAllDofs) {
    if (dofs().contains(d) && !std::isfinite(values[index(d)])) return false;
  }
  if (!std::isfinite(time_s)) return false;
  for (Dof d : kAllDofs) {
    if (!dofs().contains(d)) continue;
    const double lim = limits_[index(d)];
    input_[index(d)] = std::clamp(values[index(d)], -lim, lim);
  }
  last_input_s_ = time_s;
  has_input_ = true;
  return true;
}
void TeleoperationBehavior::request(const BehaviorInput& in, BehaviorOutput& out) noexcept {
  out.dofs = dofs();
  if (!has_input_ || in.time_s - last_input_s_ > deadman_timeout_s_) {
    for (Dof d : kAllDofs) {
      if (dofs().contains(d)) out.setpoint[index(d)] = is_world(d) ? in.state[index(d)] : 0.0;
    }
    if (has_input_) {
      out.status = BehaviorStatus::failed;
      out.reason = "dead-man timeout";
    } else {
      out.reason = "no input yet";
    }
    return;
  }
  out.setpoint = input_;
}

// --- path following ---------------------------------------------------------------------------------

PathFollowingBehavior::PathFollowingBehavior(std::string name, Settings settings)
    : Behavior("path_following", std::move(name), DofSet{Dof::u, Dof::z, Dof::pitch, Dof::yaw}),
      s_(std::move(settings)) {
  if (s_.waypoints.size() < (s_.from_start ? 1u : 2u)) {
    throw InputError("waypoints", std::to_string(s_.waypoints.size()) + " points",
                     s_.from_start ? "expected at least 1 waypoint" : "expected at least 2 waypoints");
  }
  if (!(s_.lookahead_min_m > 0.0 && s_.lookahead_max_m >= s_.lookahead_min_m)) {
    throw InputError("lookahead_max_m", format_number(s_.lookahead_max_m),
                     "must be >= lookahead_min_m (" + format_number(s_.lookahead_min_m) + ") > 0");
  }
  for (auto [field, value] : {std::pair<const char*, double>{"yaw_accel_max_rad_s2", s_.yaw_accel_max_rad_s2},
                              {"depth_accel_max_m_s2", s_.depth_accel_max_m_s2},
                              {"pitch_accel_max_rad_s2", s_.pitch_accel_max_rad_s2}}) {
    if (!(value > 0.0)) throw InputError(field, format_number(value), "must be > 0 (inf: a plain rate limit)");
  }
  if (!(std::isfinite(s_.reference_bandwidth_rad_s) && s_.reference_bandwidth_rad_s > 0.0)) {
    throw InputError("reference_bandwidth_rad_s", format_number(s_.reference_bandwidth_rad_s),
                     "must be finite and > 0 (rad/s)");
  }
  points_.assign(s_.waypoints.size() + (s_.from_start ? 1 : 0), Vector3::Zero());
  std::copy(s_.waypoints.begin(), s_.waypoints.end(), points_.begin() + (s_.from_start ? 1 : 0));
  yaw_ref_.angle = true;
  yaw_ref_.rate_max = s_.yaw_rate_max_rad_s;
  yaw_ref_.accel_max = s_.yaw_accel_max_rad_s2;
  depth_ref_.rate_max = s_.depth_rate_max_m_s;
  depth_ref_.accel_max = s_.depth_accel_max_m_s2;
  pitch_ref_.rate_max = s_.pitch_rate_max_rad_s;
  pitch_ref_.accel_max = s_.pitch_accel_max_rad_s2;
  for (SmoothReference* f : {&yaw_ref_, &depth_ref_, &pitch_ref_}) f->bandwidth_rad_s = s_.reference_bandwidth_rad_s;
  surge_ref_.rate = s_.surge_accel_max_m_s2;
}

void PathFollowingBehavior::follow_owner(SmoothReference& f, double& mine, double& seen, double last,
                                         double dt) noexcept {
  double moved = last - mine;
  if (f.angle) moved = wrap_angle(moved);
  if (!have_out_) {
    f.reset(last, 0.0);
  } else if (std::abs(moved) > 1e-9) {  // another owner set it: continue from there, at its rate
    double d = last - seen;
    if (f.angle) d = wrap_angle(d);
    f.reset(last, dt > 0.0 ? d / dt : 0.0);
  }
  seen = last;
}

void PathFollowingBehavior::activate(const BehaviorInput& in) noexcept {
  if (s_.from_start) points_[0] = in.state.head<3>();
  segment_ = 0;
  reached_ = missed_ = 0;
  y_int_ = 0.0;
  finished_ = false;
  yaw_ref_.reset(in.state[index(Dof::yaw)]);
  depth_ref_.reset(in.state[index(Dof::z)]);
  surge_ref_.value = in.state[index(Dof::u)];
  pitch_ref_.reset(0.0);
  have_out_ = false;
  have_goal_ = false;
  geometry(in.state.head<3>());
}

void PathFollowingBehavior::geometry(const Vector3& p) noexcept {
  const Vector3& a = points_[static_cast<std::size_t>(segment_)];
  const Vector3& b = points_[static_cast<std::size_t>(segment_) + 1];
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  length_ = std::hypot(dx, dy);
  alpha_ = length_ > 1e-9 ? std::atan2(dy, dx) : alpha_;
  const double ca = std::cos(alpha_), sa = std::sin(alpha_);
  along_ = (p.x() - a.x()) * ca + (p.y() - a.y()) * sa;
  e_ = -(p.x() - a.x()) * sa + (p.y() - a.y()) * ca;
}

void PathFollowingBehavior::request(const BehaviorInput& in, BehaviorOutput& out) noexcept {
  const Vector3 p = in.state.head<3>();
  const int last = segments() - 1;
  bool switched = false;
  if (!finished_) {
    geometry(p);
    // Switch: reached (acceptance sphere) or overshoot (past the end plane); at most one per cycle.
    const Vector3& b = points_[static_cast<std::size_t>(segment_) + 1];
    // The last waypoint: no turn follows that would bring the true track closer, so the estimate
    // must be within the radius by a margin of its own uncertainty.
    const double radius = segment_ == last && s_.final_acceptance_sigma > 0.0
                              ? s_.acceptance_radius_m - s_.final_acceptance_sigma * std::max(0.0, in.position_std_m)
                              : s_.acceptance_radius_m;
    const bool reached = (p - b).norm() <= radius;
    const bool overshoot = !reached && along_ >= length_;
    if (reached || overshoot) {
      reached ? ++reached_ : ++missed_;
      if (overshoot && s_.fail_on_overshoot) {
        finished_ = true;
        out.status = BehaviorStatus::failed;
        out.reason = "overshoot: passed a waypoint outside its acceptance radius";
      } else if (segment_ == last) {
        finished_ = true;
      } else {
        ++segment_;
        switched = true;
        y_int_ = 0.0;
        geometry(p);
      }
    }
  }
  out.progress = segment_;
  out.cross_track_m = on_line() ? e_ : kNaN;
  const double dt = in.dt_s;
  if (in.has_last_setpoint) {  // continue from what was commanded, whoever commanded it
    follow_owner(yaw_ref_, yaw_out_, yaw_seen_, in.last_setpoint[index(Dof::yaw)], dt);
    follow_owner(depth_ref_, depth_out_, depth_seen_, in.last_setpoint[index(Dof::z)], dt);
    follow_owner(pitch_ref_, pitch_out_, pitch_seen_, in.last_setpoint[index(Dof::pitch)], dt);
    surge_ref_.value = in.last_setpoint[index(Dof::u)];
  }
  const Vector3& a = points_[static_cast<std::size_t>(segment_)];
  const Vector3& b = points_[static_cast<std::size_t>(segment_) + 1];
  delta_ = (s_.lookahead_max_m - s_.lookahead_min_m) * std::exp(-s_.lookahead_gamma_per_m * std::abs(e_)) +
           s_.lookahead_min_m;
  auto depth_at = [&](double s) {
    const double f = length_ > 1e-9 ? std::clamp(s / length_, 0.0, 1.0) : 1.0;
    return a.z() + f * (b.z() - a.z());
  };
  double surge = s_.surge_speed_m_s, yaw_goal = yaw_ref_.value, depth_goal = depth_at(along_);
  double depth_goal_rate = 0.0;
  if (finished_) {
    surge = 0.0;
    depth_goal = b.z();
  } else {
    // Feed-forward of the leg's depth rate: slope · along-track speed ṡ (horizontal velocity from
    // u, v and the heading, projected on the leg), while the along-track position is on the leg.
    if (length_ > 1e-9 && along_ > 0.0 && along_ < length_) {
      const double rel = in.state[index(Dof::yaw)] - alpha_;
      const double s_dot = in.state[index(Dof::u)] * std::cos(rel) - in.state[index(Dof::v)] * std::sin(rel);
      depth_goal_rate = (b.z() - a.z()) / length_ * s_dot;
    }
    const double ei = e_ + s_.integral_gain * y_int_;
    yaw_goal = alpha_ - std::atan(ei / delta_);
    // Conditional integration: only once the heading is within integral_heading_band_rad of the
    // leg, so that the turn onto a new leg does not wind the integral up (unwinding it would take
    // Δ/(σ·u) seconds); a crab angle against a current stays inside the band.
    const double heading_off = std::abs(wrap_angle(in.state[index(Dof::yaw)] - alpha_));
    if (heading_off < s_.integral_heading_band_rad) y_int_ += dt * delta_ * e_ / (delta_ * delta_ + ei * ei);
    if (s_.integral_gain > 0.0) {
      const double bound = s_.integral_limit_m / s_.integral_gain;
      y_int_ = std::clamp(y_int_, -bound, bound);
    }
  }
  out.dofs = dofs();
  out.setpoint[index(Dof::u)] = surge_ref_.update(surge, dt);
  // The LOS heading's own rate as feed-forward (no lag in the LOS loop), except across a switch
  // or the first cycle, where the goal jumps: that jump is what the filter smooths.
  double yaw_goal_rate = 0.0;
  if (have_goal_ && !switched && !finished_ && dt > 0.0) {
    yaw_goal_rate = std::clamp(wrap_angle(yaw_goal - yaw_goal_prev_) / dt, -s_.yaw_rate_max_rad_s,
                               s_.yaw_rate_max_rad_s);
  }
  yaw_goal_prev_ = yaw_goal;
  have_goal_ = !finished_;
  out.setpoint[index(Dof::yaw)] = yaw_out_ = yaw_ref_.update(yaw_goal, yaw_goal_rate, dt);
  out.setpoint[index(Dof::z)] = depth_out_ = depth_ref_.update(depth_goal, depth_goal_rate, dt);
  double pitch = 0.0;
  if (s_.pitch_assist_max_rad > 0.0 && !finished_) {
    const double dz = depth_at(along_ + delta_) - p.z();
    pitch = std::clamp(-std::atan(dz / delta_), -s_.pitch_assist_max_rad, s_.pitch_assist_max_rad);
  }
  out.setpoint[index(Dof::pitch)] = pitch_out_ = pitch_ref_.update(pitch, 0.0, dt);
  have_out_ = true;
  if (finished_ && out.status == BehaviorStatus::running) {
    out.status = BehaviorStatus::done;
    out.reason = missed_ > 0 ? "path complete (some waypoints overshot)" : "path complete";
  }
  if (!finished_ && in.state_time_s > s_.timeout_s) {
    out.status = BehaviorStatus::failed;
    out.reason = "path timeout";
  }
}

// --- setpoint schedule -------------------------------------------------------------------------------

SetpointScheduleBehavior::SetpointScheduleBehavior(std::string name, std::vector<Dof> order,
                                                   std::vector<double> times_s,
                                                   std::vector<double> values,
                                                   Interpolation interpolation)
    : Behavior("setpoint_schedule", std::move(name), DofSet{}),
      order_(std::move(order)),
      times_(std::move(times_s)),
      values_(std::move(values)),
      interpolation_(interpolation) {
  if (order_.empty() || times_.empty() || values_.size() != times_.size() * order_.size()) {
    throw InputError("setpoint_schedule " + this->name() + ".values",
                     std::to_string(values_.size()) + " values for " + std::to_string(times_.size()) +
                         " times x " + std::to_string(order_.size()) + " DOFs",
                     "expected one value per time and DOF (at least one of each)");
  }
  DofSet dofs;
  for (Dof d : order_) {
    if (dofs.contains(d)) throw InputError("setpoint_schedule " + this->name() + ".dofs", to_string(d), "each DOF once");
    dofs.insert(d);
  }
  for (std::size_t k = 0; k < times_.size(); ++k) {
    if (!std::isfinite(times_[k]) || times_[k] < 0.0 || (k > 0 && !(times_[k] > times_[k - 1]))) {
      throw InputError("setpoint_schedule " + this->name() + ".times_s[" + std::to_string(k) + "]",
                       format_number(times_[k]), "expected finite times >= 0 that increase");
    }
  }
  set_dofs(dofs);
}

void SetpointScheduleBehavior::activate(const BehaviorInput&) noexcept { cursor_ = 0; }

void SetpointScheduleBehavior::request(const BehaviorInput& in, BehaviorOutput& out) noexcept {
  const double t = in.state_time_s;
  const std::size_t n = times_.size();
  if (cursor_ >= n || t < times_[cursor_]) cursor_ = 0;  // re-entered without activate(): restart
  while (cursor_ + 1 < n && times_[cursor_ + 1] <= t) ++cursor_;
  const std::size_t m = order_.size();
  const bool between = interpolation_ == Interpolation::linear && cursor_ + 1 < n && t > times_[cursor_];
  const double frac = between ? (t - times_[cursor_]) / (times_[cursor_ + 1] - times_[cursor_]) : 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    const Dof d = order_[j];
    double v = values_[cursor_ * m + j];
    if (between) {
      double diff = values_[(cursor_ + 1) * m + j] - v;
      if (is_angle(d)) diff = wrap_angle(diff);
      v += frac * diff;
    }
    out.setpoint[index(d)] = is_angle(d) ? wrap_angle(v) : v;
    out.dofs.insert(d);
  }
  out.progress = static_cast<int>(cursor_);
  if (t >= times_[n - 1]) {
    out.status = BehaviorStatus::done;
    out.reason = "schedule complete";
  }
}

// --- registry ---------------------------------------------------------------------------------------

namespace {

constexpr double kNoRate = RateLimited::kInfRate;

double rate_param(BehaviorParams& p, double fallback) {
  return p.number_or("rate_max_m_s", fallback, "reference rate limit, m/s", Range::positive);
}

}  // namespace

void register_builtin_behaviors(BehaviorRegistry& r) {
  r.add("timer", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    const double d = p.number("duration_s", "time until done, s", Range::positive);
    p.finish();
    return std::make_shared<TimerBehavior>(name, d);
  }, "done after duration_s");
  r.add("hold_position", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    const bool fixed = p.has("position_m");
    auto pos = p.numbers_or("position_m", {0.0, 0.0, 0.0}, "x, y, z NED in m (default: where it is)");
    if (pos.size() != 3) p.error("position_m", std::to_string(pos.size()) + " numbers", "expected 3 numbers: x, y, z NED in m");
    const bool fixed_yaw = p.has("yaw_rad");
    const double yaw = p.number_or("yaw_rad", 0.0, "heading to hold, rad (default: the current one)");
    p.finish();
    return std::make_shared<HoldPositionBehavior>(name, fixed, Vector3(pos[0], pos[1], pos[2]), yaw, fixed_yaw);
  }, "holds x y z yaw");
  r.add("depth", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    const double z = p.number("depth_m", "target depth, m (NED z, >= 0 below the surface)", Range::non_negative);
    const double rate = rate_param(p, 0.3);
    const double tol = p.number_or("tolerance_m", 0.2, "done within this of depth_m, m", Range::positive);
    p.finish();
    return std::make_shared<DepthBehavior>(name, z, rate, tol);
  }, "z to depth_m, rate-limited");
  r.add("altitude", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    const double a = p.number("altitude_m", "height above the seabed to keep, m", Range::positive);
    const double floor = p.number("min_altitude_m", "safety floor above the seabed, m", Range::non_negative);
    if (floor > a) p.error("min_altitude_m", format_number(floor), "must be <= altitude_m (" + format_number(a) + ")");
    const double rate = rate_param(p, 0.3);
    p.finish();
    return std::make_shared<AltitudeBehavior>(name, a, floor, rate);
  }, "keeps an altitude above the seabed, with a safety floor");
  r.add("periodic_surfacing", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    const double interval = p.number("interval_s", "time between surfacings, s", Range::positive);
    const double duration = p.number("duration_s", "time of each surfacing (ascent included), s", Range::positive);
    const double surface = p.number_or("surface_depth_m", 0.0, "depth of the surfacing, m", Range::non_negative);
    const double u = p.number_or("surge_speed_m_s", 0.0, "surge speed while surfacing, m/s");
    const double rate = rate_param(p, 0.3);
    p.finish();
    return std::make_shared<PeriodicSurfacingBehavior>(name, interval, duration, surface, u, rate);
  }, "surfaces for duration_s every interval_s");
  r.add("sensor_timeout", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    const std::string sensor = p.text("sensor", "name of the watched sensor");
    const double timeout = p.number("timeout_s", "longest silence of the sensor, s", Range::positive);
    const double surface = p.number_or("surface_depth_m", 0.0, "depth to go to, m", Range::non_negative);
    const double rate = rate_param(p, 0.3);
    p.finish();
    return std::make_shared<SensorTimeoutBehavior>(name, sensor, timeout, surface, rate);
  }, "surfaces when a sensor goes silent");
  r.add("teleoperation", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    const auto names = p.words("dofs", "DOFs set from the operator's input");
    const auto limits = p.numbers_or("limits", {}, "|value| bound per DOF, same order as dofs, SI units");
    const double deadman = p.number("deadman_timeout_s", "input older than this stops the vehicle, s", Range::positive);
    DofSet dofs;
    Vector12 lim = Vector12::Constant(kNoRate);
    for (std::size_t i = 0; i < names.size(); ++i) {
      auto d = parse_dof(names[i]);
      if (!d) {
        p.error("dofs", names[i], "not a DOF name (x y z roll pitch yaw u v w p q r or an alias)");
        continue;
      }
      dofs.insert(*d);
      if (i < limits.size()) {
        if (!(limits[i] > 0.0)) p.error("limits", format_number(limits[i]), "must be > 0");
        lim[index(*d)] = limits[i];
      }
    }
    if (!limits.empty() && limits.size() != names.size()) {
      p.error("limits", std::to_string(limits.size()) + " numbers",
              "expected one per DOF (" + std::to_string(names.size()) + ")");
    }
    p.finish();
    return std::make_shared<TeleoperationBehavior>(name, dofs, lim, deadman);
  }, "setpoints from an operator input with limits and a dead-man timeout");
  r.add("setpoint_schedule", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    const auto names = p.words("dofs", "DOFs the schedule sets (the table's columns)");
    std::vector<Dof> order;
    DofSet seen;
    for (const auto& n : names) {
      const auto d = parse_dof(n);
      if (!d) {
        p.error("dofs", n, "not a DOF name (x y z roll pitch yaw u v w p q r or an alias)");
      } else if (seen.contains(*d)) {
        p.error("dofs", n, "each DOF once");
      } else {
        seen.insert(*d);
        order.push_back(*d);
      }
    }
    const auto times = p.numbers_or("times_s", {}, "time of each row, s after entering the state");
    if (times.empty()) p.error("times_s", "[]", "expected at least one time, s");
    for (std::size_t k = 0; k < times.size(); ++k) {
      if (!std::isfinite(times[k]) || times[k] < 0.0 || (k > 0 && !(times[k] > times[k - 1]))) {
        p.error("times_s[" + std::to_string(k) + "]", format_number(times[k]),
                "expected finite times >= 0 that increase (previous " +
                    (k > 0 ? format_number(times[k - 1]) : std::string("none")) + ")");
        break;
      }
    }
    const int columns = names.empty() ? 1 : static_cast<int>(names.size());
    const auto table = p.table("values", columns, 1, "setpoints per row, one column per DOF, SI units / rad");
    if (!times.empty() && !table.empty() && table.size() != times.size()) {
      p.error("values", std::to_string(table.size()) + " rows",
              "expected one row per time (" + std::to_string(times.size()) + ")");
    }
    const std::string interp = p.text_or("interpolation", "hold", "hold (steps) or linear");
    if (interp != "hold" && interp != "linear") p.error("interpolation", interp, "expected hold or linear");
    p.finish();
    std::vector<double> values;
    values.reserve(table.size() * order.size());
    for (const auto& row : table) values.insert(values.end(), row.begin(), row.end());
    return std::make_shared<SetpointScheduleBehavior>(
        name, order, times, values,
        interp == "linear" ? SetpointScheduleBehavior::Interpolation::linear
                           : SetpointScheduleBehavior::Interpolation::hold);
  }, "a timed table of setpoints (excitation manoeuvres: steps, PRBS, multisines)");
  r.add("path_following", [](const std::string& name, BehaviorParams& p) -> std::shared_ptr<Behavior> {
    PathFollowingBehavior::Settings s;
    const bool from_start = p.boolean_or("from_start", true, "first segment from the position on activation");
    for (const auto& row : p.table("waypoints", 3, from_start ? 1 : 2, "waypoints x, y, z NED in m")) {
      s.waypoints.emplace_back(row[0], row[1], row[2]);
    }
    s.from_start = from_start;
    s.surge_speed_m_s = p.number("surge_speed_m_s", "surge speed along the path, m/s", Range::positive);
    s.lookahead_min_m = p.number_or("lookahead_min_m", s.lookahead_min_m, "Δmin, m", Range::positive);
    s.lookahead_max_m = p.number_or("lookahead_max_m", s.lookahead_max_m, "Δmax, m", Range::positive);
    if (s.lookahead_max_m < s.lookahead_min_m) {
      p.error("lookahead_max_m", format_number(s.lookahead_max_m),
              "must be >= lookahead_min_m (" + format_number(s.lookahead_min_m) + ")");
    }
    s.lookahead_gamma_per_m = p.number_or("lookahead_gamma_per_m", s.lookahead_gamma_per_m,
                                          "γ of the adaptive look-ahead, 1/m", Range::non_negative);
    s.integral_gain = p.number_or("integral_gain", s.integral_gain, "σ of integral LOS, 1", Range::non_negative);
    s.integral_heading_band_rad = p.number_or("integral_heading_band_rad", s.integral_heading_band_rad, "integrate only within this heading of the leg, rad", Range::positive);
    s.integral_limit_m = p.number_or("integral_limit_m", s.integral_limit_m, "|σ·y_int| bound, m", Range::positive);
    s.acceptance_radius_m = p.number_or("acceptance_radius_m", s.acceptance_radius_m,
                                        "waypoint reached within this distance (3D), m", Range::positive);
    s.timeout_s = p.number_or("timeout_s", s.timeout_s, "failed after this long, s", Range::positive);
    s.fail_on_overshoot = p.boolean_or("fail_on_overshoot", false, "fail when a waypoint is overshot");
    s.final_acceptance_sigma = p.number_or("final_acceptance_sigma", s.final_acceptance_sigma,
                                           "the last waypoint is reached within acceptance_radius_m minus this many "
                                           "navigation position sigmas (0 = off)", Range::non_negative);
    s.pitch_assist_max_rad = p.number_or("pitch_assist_max_rad", 0.0, "pitch assist bound, rad (0 = off)", Range::non_negative);
    s.yaw_rate_max_rad_s = p.number_or("yaw_rate_max_rad_s", s.yaw_rate_max_rad_s, "heading reference rate limit, rad/s", Range::positive);
    s.depth_rate_max_m_s = p.number_or("depth_rate_max_m_s", s.depth_rate_max_m_s, "depth reference rate limit, m/s", Range::positive);
    s.pitch_rate_max_rad_s = p.number_or("pitch_rate_max_rad_s", s.pitch_rate_max_rad_s, "pitch reference rate limit, rad/s", Range::positive);
    s.surge_accel_max_m_s2 = p.number_or("surge_accel_max_m_s2", s.surge_accel_max_m_s2, "surge reference acceleration limit, m/s²", Range::positive);
    s.yaw_accel_max_rad_s2 = p.number_or("yaw_accel_max_rad_s2", s.yaw_accel_max_rad_s2, "heading reference acceleration limit, rad/s²", Range::positive);
    s.depth_accel_max_m_s2 = p.number_or("depth_accel_max_m_s2", s.depth_accel_max_m_s2, "depth reference acceleration limit, m/s²", Range::positive);
    s.pitch_accel_max_rad_s2 = p.number_or("pitch_accel_max_rad_s2", s.pitch_accel_max_rad_s2, "pitch reference acceleration limit, rad/s²", Range::positive);
    s.reference_bandwidth_rad_s = p.number_or("reference_bandwidth_rad_s", s.reference_bandwidth_rad_s, "ω of the smooth reference filters, rad/s", Range::positive);
    p.finish();
    return std::make_shared<PathFollowingBehavior>(name, s);
  }, "integral line-of-sight over 3D waypoints");
}

const BehaviorRegistry& builtin_registry() {
  static const BehaviorRegistry registry = [] {
    BehaviorRegistry r;
    register_builtin_behaviors(r);
    return r;
  }();
  return registry;
}

}  // namespace mvp
