#pragma once
// The helm's states as a mission declares them (plain data; the helm, guidance/helm.hpp, checks them
// against the vehicle's control modes and the behaviors when it is built). Loaded from a mission's
// `states:` and `initial:` (config/mission_yaml.hpp).

#include <string>
#include <utility>
#include <vector>

#include "mvp/core/types.hpp"
#include "mvp/core/dof.hpp"

namespace mvp {

/// A behavior attached to a state.
struct HelmAttachment {
  std::string behavior;   ///< instance name
  int priority = 0;       ///< higher wins
  std::string on_done;    ///< state to enter when it reports done ("" = stay)
  std::string on_failed;  ///< state to enter when it reports failed ("" = stay)
};

struct HelmStateConfig {
  std::string name;
  std::string mode;                      ///< a control mode of the vehicle
  std::vector<std::string> transitions;  ///< states the operator may switch to from here
  std::vector<HelmAttachment> behaviors;
  double max_duration_s = kInf;          ///< after this long, go to timeout_state (inf = never)
  std::string timeout_state;             ///< required when max_duration_s is finite
  std::vector<std::pair<Dof, double>> hold;  ///< declared hold values of unowned mode DOFs
};

/// The vehicle-health watchdog (guidance/health.hpp), a mission's `health:` block: when a check
/// trips, the helm moves to fail_state with the check's reason. Off unless fail_state is set.
struct HealthConfig {
  std::string fail_state;              ///< state entered when a check trips ("": watchdog off)
  double max_roll_pitch_rad = 30.0 * kPi / 180.0;  ///< attitude envelope: |roll| or |pitch| beyond …
  double attitude_for_s = 2.0;         ///< … for this long, s
  double max_depth_m = kInf;           ///< depth envelope (NED z), m
  double stall_s = 60.0;               ///< progress stall: moved less than stall_distance_m …
  double stall_distance_m = 1.0;       ///< … in stall_s while a behavior reports progress, m
  double max_position_std_m = 5.0;     ///< navigation: horizontal position 1σ bound, m
  /// Cross-track corridor: the estimate's |cross-track error| on a leg's line (PathFollowingBehavior
  /// ::on_line: the part the track figures judge) plus cross_track_sigma × its horizontal position
  /// 1σ beyond this half-width, m (inf: no corridor) …
  double max_cross_track_m = kInf;
  double cross_track_for_s = 5.0;      ///< … for this long, s
  double cross_track_sigma = 0.0;      ///< the margin of the navigation's own uncertainty, in 1σ
  bool thruster_failure = true;        ///< a thruster detected failed trips the watchdog
};

struct HelmConfig {
  std::vector<HelmStateConfig> states;
  std::string initial;  ///< initial state name
  HealthConfig health;
};

}  // namespace mvp
