#pragma once
// A guidance behavior: a plugin that, each control cycle, proposes setpoints for the DOFs it
// declares (world pose x y z roll pitch yaw in NED / ZYX Euler, body velocities u v w p q r in FRD;
// SI units, rad). The helm (helm.hpp) attaches behaviors to its states at priorities and, per DOF,
// takes the proposal of the highest priority behavior that sets it this cycle.
//
// Real time: activate(), request() and on_sensor() are called every cycle or at state entry; they
// are noexcept and must not allocate (size everything in the constructor). A behavior reports its
// outcome in BehaviorOutput::status: running, done (its goal is met: the helm may follow the
// state's on_done route) or failed (with a static reason: the helm may follow on_failed).

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "mvp/core/dof.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

enum class BehaviorStatus : std::uint8_t { running, done, failed };
const char* to_string(BehaviorStatus status) noexcept;

/// What a behavior sees each cycle.
struct BehaviorInput {
  /// Navigation state x y z roll pitch yaw u v w p q r (NED / ZYX Euler / FRD body velocities).
  Vector12 state = Vector12::Zero();
  double time_s = 0.0;        ///< mission clock, s
  double dt_s = 0.05;         ///< control period, s
  double state_time_s = 0.0;  ///< time since the helm entered its current state, s (set by the helm)
  /// Height above the seabed, m (NaN: unknown, no altimeter fix).
  double altitude_m = std::numeric_limits<double>::quiet_NaN();
  /// Horizontal position 1σ of the navigation estimate, m (√ of the larger eigenvalue of its 2×2
  /// covariance; 0: unknown or exact, e.g. flying on the truth).
  double position_std_m = 0.0;
  /// The helm's setpoints of the previous cycle (DOF order), whoever set them: a behavior that
  /// rate-limits a reference starts its ramp there, so a change of owner is continuous. Valid when
  /// has_last_setpoint (the helm sets it; a behavior driven directly sees false).
  Vector12 last_setpoint = Vector12::Zero();
  bool has_last_setpoint = false;
};

/// What a behavior proposes for one cycle.
struct BehaviorOutput {
  Vector12 setpoint = Vector12::Zero();  ///< values on `dofs`, DOF order
  DofSet dofs;                           ///< DOFs set this cycle (a subset of Behavior::dofs())
  BehaviorStatus status = BehaviorStatus::running;
  const char* reason = "";  ///< why done / failed (static text)
  int progress = -1;        ///< a behavior-defined progress index (path following: the segment)
  /// Path following: the cross-track error to the active leg, m (positive to starboard of it), while
  /// on the leg's line (PathFollowingBehavior::on_line); NaN otherwise. The health watchdog's
  /// corridor judges it.
  double cross_track_m = std::numeric_limits<double>::quiet_NaN();
};

class Behavior {
 public:
  /// `type`: the registry name (`path_following`); `name`: the instance name of the mission;
  /// `dofs`: every DOF it may set (the helm checks priority ties on these).
  Behavior(std::string type, std::string name, DofSet dofs);
  virtual ~Behavior();
  Behavior(const Behavior&) = delete;
  Behavior& operator=(const Behavior&) = delete;

  const std::string& type() const noexcept { return type_; }
  const std::string& name() const noexcept { return name_; }
  DofSet dofs() const noexcept { return dofs_; }

  /// Called when the helm enters a state this behavior is attached to (reset timers, capture the
  /// current position...). `in.state_time_s` is 0.
  virtual void activate(const BehaviorInput& in) noexcept;
  /// One cycle: fill `out` (it arrives reset: no DOFs, running).
  virtual void request(const BehaviorInput& in, BehaviorOutput& out) noexcept = 0;
  /// A sensor of that name delivered a measurement at time_s (for sensor-timeout behaviors).
  virtual void on_sensor(std::string_view sensor, double time_s) noexcept;

 protected:
  void set_dofs(DofSet dofs) noexcept { dofs_ = dofs; }

 private:
  std::string type_;
  std::string name_;
  DofSet dofs_;
};

}  // namespace mvp
