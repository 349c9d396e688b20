#pragma once
// The built-in behaviors. Each is registered in builtin_registry() under its type name; the
// parameters (mission YAML keys) are listed with their units. Frames: NED world positions (m),
// ZYX Euler angles (rad), FRD body velocities (m/s). Every request() is noexcept and allocation-free.
//
// Reference smoothing: behaviors that move a setpoint a long way (a new depth, a new heading at a
// waypoint switch) rate-limit it from where the vehicle is, so that the PID sees a ramp instead of
// a step (no thrust spike at switches; see the criterion).

#include <string>
#include <vector>

#include "mvp/guidance/behavior.hpp"
#include "mvp/config/params.hpp"

namespace mvp {

/// `timer`: done after `duration_s` in the state. Sets no DOF.
class TimerBehavior : public Behavior {
 public:
  TimerBehavior(std::string name, double duration_s);
  void activate(const BehaviorInput& in) noexcept override;
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;
  double duration_s() const noexcept { return duration_s_; }

 private:
  double duration_s_;
  double start_s_ = 0.0;
};

/// `hold_position`: holds x y z and yaw where the vehicle was on activation (or at `position_m`
/// [x, y, z] and `yaw_rad` when given). Sets x y z yaw.
class HoldPositionBehavior : public Behavior {
 public:
  HoldPositionBehavior(std::string name, bool fixed, const Vector3& position_m, double yaw_rad,
                       bool fixed_yaw);
  void activate(const BehaviorInput& in) noexcept override;
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;

 private:
  bool fixed_, fixed_yaw_;
  Vector3 position_m_, target_m_;
  double yaw_rad_, target_yaw_ = 0.0;
};

/// A first-order rate limit of a reference: moves toward the goal by at most rate·dt per cycle.
struct RateLimited {
  double value = 0.0;
  double rate = kInfRate;
  bool angle = false;  ///< wrap the difference to (−π, π]
  static constexpr double kInfRate = 1e300;
  double update(double goal, double dt) noexcept;
};

/// A smooth reference (third order): value x, rate v and acceleration a follow a goal g (with an
/// optional goal rate ġ as feed-forward) through the cascade
///   v_goal = ġ + sign(e)·min(rate_max, k₁·|e|, √(accel_max·|e|)),  e = g − x (wrapped when `angle`)
///            (the square root: the speed that half the acceleration bound brakes within |e|)
///   a_goal = clamp(k₂·(v_goal − v), ±accel_max)
///   a     += dt·k₃·(a_goal − a);   v += dt·a;   x += dt·v
/// with k₁ = ω/3, k₂ = ω, k₃ = 3ω: near the goal it is linear with a triple pole at −ω (critically
/// damped, no overshoot), far from it the rate saturates at rate_max, the acceleration at
/// accel_max, and the jerk stays ≤ 2·k₃·accel_max. So x and v are continuous and a is continuous:
/// a step of the goal or of its rate (a segment switch) gives the PID a reference whose increment
/// per cycle changes gradually instead of jumping from 0 to rate_max·dt (the thrust spike a plain
/// rate limit makes through the P term). A constant goal rate is followed without lag.
/// Units: x in the DOF's unit (m, rad), rate_max per s, accel_max per s², ω in rad/s.
struct SmoothReference {
  double value = 0.0, rate = 0.0, accel = 0.0;
  double rate_max = 1.0, accel_max = 1.0, bandwidth_rad_s = 1.0;
  bool angle = false;
  /// Restarts at `x` with rate `v` (clamped to ±rate_max) and no acceleration.
  void reset(double x, double v = 0.0) noexcept;
  /// One step of dt_s toward `goal` moving at `goal_rate`; returns the new value.
  double update(double goal, double goal_rate, double dt_s) noexcept;
};

/// `depth`: z to `depth_m`, rate-limited at `rate_max_m_s` (default 0.3) from the depth on
/// activation; done once within `tolerance_m` (default 0.2) of it. Sets z.
class DepthBehavior : public Behavior {
 public:
  DepthBehavior(std::string name, double depth_m, double rate_max_m_s, double tolerance_m);
  void activate(const BehaviorInput& in) noexcept override;
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;

 private:
  double depth_m_, tolerance_m_;
  RateLimited ref_;
};

/// `altitude`: keeps `altitude_m` above the seabed (z_d = z + altitude − altitude_m, rate-limited at
/// `rate_max_m_s`, default 0.3). Below the safety floor `min_altitude_m` it commands the floor
/// at once (no rate limit) and reports failed ("below the safety floor"). Without an altitude fix
/// (NaN) it sets nothing. Sets z.
class AltitudeBehavior : public Behavior {
 public:
  AltitudeBehavior(std::string name, double altitude_m, double min_altitude_m, double rate_max_m_s);
  void activate(const BehaviorInput& in) noexcept override;
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;

 private:
  double altitude_m_, min_altitude_m_;
  RateLimited ref_;
};

/// `periodic_surfacing`: every `interval_s` spent in the state, `duration_s` of surfacing: z to
/// `surface_depth_m` (default 0, rate-limited at `rate_max_m_s`, default 0.3) and u to
/// `surge_speed_m_s` (default 0). In between it sets nothing (lower priorities rule). Sets z u.
class PeriodicSurfacingBehavior : public Behavior {
 public:
  PeriodicSurfacingBehavior(std::string name, double interval_s, double duration_s,
                            double surface_depth_m, double surge_speed_m_s, double rate_max_m_s);
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;
  /// True while surfacing (last request).
  bool surfacing() const noexcept { return surfacing_; }
  int surfacings() const noexcept { return count_; }

 private:
  double interval_s_, duration_s_, surface_depth_m_, surge_speed_m_s_;
  RateLimited ref_;
  bool surfacing_ = false;
  int count_ = 0;
};

/// `sensor_timeout`: when `sensor` has delivered nothing for `timeout_s` (counted from activation
/// when it never did), commands z to `surface_depth_m` (default 0, rate `rate_max_m_s`) and u to 0
/// and reports failed ("sensor timeout"). Sets z u.
class SensorTimeoutBehavior : public Behavior {
 public:
  SensorTimeoutBehavior(std::string name, std::string sensor, double timeout_s,
                        double surface_depth_m, double rate_max_m_s);
  void activate(const BehaviorInput& in) noexcept override;
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;
  void on_sensor(std::string_view sensor, double time_s) noexcept override;
  const std::string& sensor() const noexcept { return sensor_; }

 private:
  std::string sensor_;
  double timeout_s_, surface_depth_m_;
  double last_s_ = -1e300;
  bool active_ = false;
  RateLimited ref_;
};

/// `teleoperation`: setpoints of `dofs` from an input API (command()), each clamped to ±`limits`
/// (same order as dofs; SI units); when no input came for `deadman_timeout_s` the velocity DOFs go
/// to 0 and the pose DOFs to where the vehicle is, and it reports failed ("dead-man timeout").
class TeleoperationBehavior : public Behavior {
 public:
  TeleoperationBehavior(std::string name, DofSet dofs, const Vector12& limits,
                        double deadman_timeout_s);
  void activate(const BehaviorInput& in) noexcept override;
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;
  /// Operator input at time_s (values on this behavior's DOFs, DOF order); non-finite entries are
  /// ignored. Returns false (nothing taken) when an entry is not finite.
  bool command(const Vector12& values, double time_s) noexcept;
  const Vector12& limits() const noexcept { return limits_; }

 private:
  Vector12 limits_, input_ = Vector12::Zero();
  double deadman_timeout_s_;
  double last_input_s_ = -1e300;
  bool has_input_ = false;
};

/// `path_following`: integral line-of-sight guidance over 3D waypoints (Børhaug, Pavlov & Pettersen
/// 2008; Fossen's Handbook §12.4). On segment p_k → p_{k+1} with path angle α_k = atan2(Δy, Δx),
/// along-track s and cross-track e (positive to starboard of the path):
///   Δ(e)   = (Δmax − Δmin)·exp(−γ·|e|) + Δmin                          (adaptive look-ahead, m)
///   ψ_d    = α_k − atan((e + σ·y_int) / Δ)
///   y_int += dt · Δ·e / (Δ² + (e + σ·y_int)²)  while |ψ − α_k| < band    (dt-scaled integral)
///   z_d    = z_k + clamp(s / L_k, 0, 1)·(z_{k+1} − z_k)                  (depth along the segment)
///   θ_d    = clamp(−atan((z_d(s + Δ) − z) / Δ), ±pitch_assist_max_rad)   (pitch assist; 0 = off)
/// The segment switches when the vehicle is within `acceptance_radius_m` (3D) of p_{k+1} (reached)
/// or has passed the plane through p_{k+1} normal to the segment (overshoot: missed, and failed
/// when `fail_on_overshoot`). Done after the last waypoint; failed after `timeout_s` in the state.
/// The last waypoint, where no turn follows to bring the vehicle closer, counts as reached only
/// when the estimate is within acceptance_radius_m − final_acceptance_sigma · position_std_m of it
/// (BehaviorInput::position_std_m): the vehicle goes on along the leg until it is that sure, or
/// passes the end plane (missed). 0 (the default) keeps the plain radius.
/// ψ_d, z_d and θ_d pass through SmoothReference filters (bandwidth `reference_bandwidth_rad_s`;
/// rates ≤ `yaw_rate_max_rad_s`, `depth_rate_max_m_s`, `pitch_rate_max_rad_s`; accelerations ≤
/// `yaw_accel_max_rad_s2`, `depth_accel_max_m_s2`, `pitch_accel_max_rad_s2`), z_d with the leg's
/// depth rate ż_d = slope·ṡ as feed-forward (no lag along a ramp), and u_d is
/// acceleration-limited (`surge_accel_max_m_s2`): references and their rates are continuous at
/// segment switches (no thrust spike) and at hand-overs (a filter starts from the helm's last
/// setpoint and its rate when another behavior owned the DOF).
/// Parameters: waypoints [[x, y, z], ...] (NED, m), surge_speed_m_s, lookahead_min_m,
/// lookahead_max_m, lookahead_gamma_per_m, integral_gain (σ, 1), acceptance_radius_m, timeout_s,
/// from_start (first segment from the position on activation; default true), pitch_assist_max_rad.
/// Sets u z pitch yaw; progress = the active segment; cross_track_m = e while on the leg's line:
/// along-track s in [kLineStartFraction · L_k, L_k − acceptance_radius_m] (the turn onto the leg
/// and the approach to its end, where the next turn starts, excluded), the same part of the leg
/// the track figures (cross-track RMS and max) are measured on.
class PathFollowingBehavior : public Behavior {
 public:
  /// The line of a leg starts this fraction of its length along it (the turn onto it excluded).
  static constexpr double kLineStartFraction = 0.25;
  struct Settings {
    std::vector<Vector3> waypoints;  ///< NED, m
    double surge_speed_m_s = 1.0;
    double lookahead_min_m = 2.0;
    double lookahead_max_m = 8.0;
    double lookahead_gamma_per_m = 0.5;
    double integral_gain = 0.5;
    double integral_limit_m = 5.0;  ///< |σ·y_int| bound, m
    /// integrate only while the heading is within this of the leg, rad (no windup in turns)
    double integral_heading_band_rad = 0.35;
    double acceptance_radius_m = 2.0;
    double timeout_s = std::numeric_limits<double>::infinity();
    bool from_start = true;
    bool fail_on_overshoot = false;
    /// The last waypoint is reached within acceptance_radius_m − this × the position 1σ, m/m.
    double final_acceptance_sigma = 0.0;
    double pitch_assist_max_rad = 0.0;
    double yaw_rate_max_rad_s = 0.15;
    double depth_rate_max_m_s = 0.3;
    double surge_accel_max_m_s2 = 0.1;
    double pitch_rate_max_rad_s = 0.05;
    double yaw_accel_max_rad_s2 = 0.05;    ///< heading reference acceleration bound, rad/s²
    double depth_accel_max_m_s2 = 0.05;    ///< depth reference acceleration bound, m/s²
    double pitch_accel_max_rad_s2 = 0.02;  ///< pitch reference acceleration bound, rad/s²
    double reference_bandwidth_rad_s = 1.0;  ///< ω of the reference filters, rad/s
  };
  PathFollowingBehavior(std::string name, Settings settings);
  void activate(const BehaviorInput& in) noexcept override;
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;

  const Settings& settings() const noexcept { return s_; }
  /// Index of the active segment (0: start → waypoints[0] when from_start).
  int segment() const noexcept { return segment_; }
  int segments() const noexcept { return static_cast<int>(points_.size()) - 1; }
  int waypoints_reached() const noexcept { return reached_; }
  int waypoints_missed() const noexcept { return missed_; }
  double cross_track_m() const noexcept { return e_; }
  double along_track_m() const noexcept { return along_; }
  double lookahead_m() const noexcept { return delta_; }
  /// On the active leg's line (see the class comment), as of the last request; false once finished.
  bool on_line() const noexcept {
    return !finished_ && along_ >= kLineStartFraction * length_ && along_ <= length_ - s_.acceptance_radius_m;
  }
  /// Segment end points in use (the start position first when from_start).
  const std::vector<Vector3>& points() const noexcept { return points_; }

 private:
  void geometry(const Vector3& p) noexcept;
  Settings s_;
  std::vector<Vector3> points_;  // sized at construction: waypoints (+ start)
  int segment_ = 0, reached_ = 0, missed_ = 0;
  double e_ = 0.0, along_ = 0.0, length_ = 0.0, alpha_ = 0.0, delta_ = 0.0, y_int_ = 0.0;
  bool finished_ = false;
  /// Continues `f` from the helm's last setpoint when another owner moved it since our output.
  void follow_owner(SmoothReference& f, double& mine, double& seen, double last, double dt) noexcept;
  RateLimited surge_ref_;
  SmoothReference yaw_ref_, depth_ref_, pitch_ref_;
  // Our last outputs and the last setpoints seen (yaw, z, pitch): hand-over detection.
  double yaw_out_ = 0.0, depth_out_ = 0.0, pitch_out_ = 0.0;
  double yaw_seen_ = 0.0, depth_seen_ = 0.0, pitch_seen_ = 0.0;
  bool have_out_ = false;
  double yaw_goal_prev_ = 0.0;  // last LOS heading goal (its rate is the filter's feed-forward)
  bool have_goal_ = false;
};

/// `setpoint_schedule`: a timed table of setpoints for `dofs` (an excitation manoeuvre for system
/// identification: steps, PRBS, multisines; `mvp-gnc excite` writes them). Row k holds the
/// setpoints of every DOF (SI units, rad; pose DOFs NED / ZYX Euler, velocities FRD) from
/// `times_s[k]` (s since the state was entered; increasing, the first >= 0). `interpolation`: `hold`
/// (each row until the next: steps) or `linear` (angles along the shorter way). Before the first
/// time the first row is set; from the last time on, the last row, and the status is done
/// ("schedule complete"). Parameters: dofs (names), times_s [t0, t1, ...], values [[v, ...], ...]
/// (one row per time, one column per DOF), interpolation (hold). Sets its dofs.
class SetpointScheduleBehavior : public Behavior {
 public:
  enum class Interpolation : std::uint8_t { hold, linear };
  /// `order`: the table's columns (DOFs, no repeats); `values`: times.size() rows × order.size()
  /// columns, row-major. Throws InputError when the shapes disagree or a time is out of order.
  SetpointScheduleBehavior(std::string name, std::vector<Dof> order, std::vector<double> times_s,
                           std::vector<double> values, Interpolation interpolation);
  void activate(const BehaviorInput& in) noexcept override;
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override;

  std::size_t rows() const noexcept { return times_.size(); }
  /// Time of the last row (when it is done), s after entering the state.
  double duration_s() const noexcept { return times_.back(); }
  Interpolation interpolation() const noexcept { return interpolation_; }

 private:
  std::vector<Dof> order_;
  std::vector<double> times_, values_;  // sized at construction
  Interpolation interpolation_;
  std::size_t cursor_ = 0;  // the row in force at the last request
};

/// Builds the built-in behaviors by type (used by builtin_registry()).
void register_builtin_behaviors(class BehaviorRegistry& registry);

}  // namespace mvp
