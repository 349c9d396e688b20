#include "mvp/guidance/health.hpp"

#include <algorithm>
#include <cmath>

namespace mvp {

void HealthWatchdog::reset() noexcept {
  attitude_since_s_ = kNaN;
  corridor_since_s_ = kNaN;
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

  // NaN cross-track (no leg, or off the line) and a NaN σ (reported above) leave the corridor unjudged.
  const double sigma = std::isfinite(in.position_std_m) ? std::max(0.0, in.position_std_m) : 0.0;
  const bool off_corridor = std::abs(in.cross_track_m) + c.cross_track_sigma * sigma > c.max_cross_track_m;
  if (!off_corridor) {
    corridor_since_s_ = kNaN;
  } else if (std::isnan(corridor_since_s_)) {
    corridor_since_s_ = in.time_s;
  }
  if (off_corridor && in.time_s - corridor_since_s_ >= c.cross_track_for_s) return "cross-track corridor";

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
