#include "mvp/guidance/health.hpp"

#include <cmath>

namespace mvp {

void HealthWatchdog::reset() noexcept {
  attitude_since_s_ = kNaN;
  anchor_time_s_ = kNaN;
}

const char* HealthWatchdog::check(const HealthInput& in) noexcept {
  const HealthConfig& c = config_;
  if (in.motor_link_lost) return "motor link lost";
  if (in.thruster_failed && c.thruster_failure) return "thruster failure";

  const bool outside = std::abs(in.state[index(Dof::roll)]) > c.max_roll_pitch_rad ||
                       std::abs(in.state[index(Dof::pitch)]) > c.max_roll_pitch_rad;
  if (!outside) {
    attitude_since_s_ = kNaN;
  } else if (std::isnan(attitude_since_s_)) {
    attitude_since_s_ = in.time_s;
  }
  if (outside && in.time_s - attitude_since_s_ >= c.attitude_for_s) return "attitude envelope";

  if (in.state[index(Dof::z)] > c.max_depth_m) return "depth envelope";
  if (in.position_std_m > c.max_position_std_m || std::isnan(in.position_std_m))
    return "navigation uncertainty";

  const double x = in.state[index(Dof::x)], y = in.state[index(Dof::y)];
  if (!in.has_progress || std::isnan(anchor_time_s_) ||
      std::hypot(x - anchor_x_, y - anchor_y_) >= c.stall_distance_m) {
    anchor_time_s_ = in.time_s;
    anchor_x_ = x;
    anchor_y_ = y;
  } else if (in.time_s - anchor_time_s_ >= c.stall_s) {
    return "progress stall";
  }
  return nullptr;
}

}  // namespace mvp
