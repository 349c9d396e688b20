#pragma once
// The vehicle-health watchdog: checks, every control cycle, what the vehicle believes about itself
// against the envelope of a mission's `health:` block (config/helm_config.hpp HealthConfig) and says
// which check tripped, if any. The vehicle loop (runtime/vehicle_loop.hpp) feeds it and moves the
// helm to its fail state (Helm::fail) with that reason. The checks, first tripped first reported:
//   - motor link lost: the host hears nothing from the motor controller (always on);
//   - thruster failure: a thruster was detected failed (when health.thruster_failure);
//   - attitude envelope: |roll| or |pitch| beyond max_roll_pitch_rad for attitude_for_s;
//   - depth envelope: z beyond max_depth_m;
//   - navigation: the horizontal position 1σ (√ of the larger eigenvalue of its 2×2 covariance)
//     beyond max_position_std_m;
//   - cross-track corridor: on a leg's line (the followed path's cross-track error is reported,
//     HelmOutput::cross_track_m), |e| + cross_track_sigma · position_std_m beyond
//     max_cross_track_m for cross_track_for_s — judged on the estimate, as the vehicle sees it;
//   - progress stall: while a behavior reports progress, the vehicle moved less than
//     stall_distance_m (horizontally) in stall_s.
// Real time: check() is noexcept and allocates nothing.

#include "mvp/config/helm_config.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

struct HealthInput {
  double time_s = 0.0;
  Vector12 state = Vector12::Zero();  ///< the navigation state (DOF order)
  double position_std_m = 0.0;        ///< horizontal position 1σ, m (0 without a filter)
  bool has_progress = false;          ///< a behavior reports progress (a path is being followed)
  /// The estimate's cross-track error to the followed leg while on its line, m (NaN: no leg, or
  /// turning onto it / in its last acceptance radius: not judged).
  double cross_track_m = kNaN;
  bool thruster_failed = false;       ///< a thruster is known failed
  bool motor_link_lost = false;       ///< the motor controller's link is lost (no thrust can be commanded)
};

class HealthWatchdog {
 public:
  explicit HealthWatchdog(HealthConfig config = {}) noexcept : config_(std::move(config)) {}
  /// The reason of the first check that trips this cycle (a string literal), nullptr when healthy.
  const char* check(const HealthInput& in) noexcept;
  /// Forgets the timers (attitude, corridor, stall).
  void reset() noexcept;
  const HealthConfig& config() const noexcept { return config_; }
  bool enabled() const noexcept { return !config_.fail_state.empty(); }

 private:
  HealthConfig config_;
  double attitude_since_s_ = kNaN;  ///< when the attitude left the envelope (NaN: inside)
  double corridor_since_s_ = kNaN;  ///< when the vehicle left the corridor (NaN: inside or not judged)
  double anchor_time_s_ = kNaN;     ///< stall: when the vehicle was last at anchor_
  double anchor_x_ = 0.0, anchor_y_ = 0.0;
};

}  // namespace mvp
