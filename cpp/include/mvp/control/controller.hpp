#pragma once
// The vehicle controller: one PID (pid.hpp) per DOF of the active control mode, gains per mode from
// the vehicle YAML. Its output τ* goes to the Allocator (allocator.hpp) for the mode's DOFs only, and
// what the allocator achieved comes back through feedback() for the anti-windup.
//
// Frames. Each DOF's PID works in that DOF's own frame, exactly the rows the allocator takes:
//   x y z            world (NED) position error → world-frame force, N
//   roll pitch yaw   ZYX Euler-angle error, wrapped to (−π, π] → "Euler-axis" moment, N·m (the
//                    allocator maps body moments to these rows through T(Θ))
//   u v w  p q r     body (FRD) velocity error (never wrapped: 6 rad/s is 6 rad/s) → body force,
//                    N, and body moment, N·m
// World and body DOFs may be mixed in one mode (ALPHA's flight: z, u, pitch, yaw).
//
// Derivative on measurement (no kick on a setpoint step), first-order filtered (Tf =
// derivative_filter_s):
//   x y z            from the state's velocities, ṗ = R(Θ)·(u, v, w) (world frame), not from
//                    differentiating positions: no noise amplification, no lag
//   roll pitch yaw   from the state's rates, Θ̇ = T(Θ)·(p, q, r) (rotation.hpp, guarded at ±90°)
//   u v w p q r      filtered finite difference of the measured velocity (the acceleration)
//
// Restoring feed-forward (settings.restoring_feedforward): with W = m·g, B = ρ·V·g, r_b = cb_m
// (about the CG) and k = Rᵀ(Θ)·ẑ the world down axis in the body frame, Fossen's
//   g(η) = [ −(W − B)·k ;  B·(r_b × k) ]   (body force; body moment)
// is the wrench thrusters must give to cancel weight and buoyancy (g(η) sits on the left of
// M ν̇ + C ν + D ν + g(η) = τ, so the restoring wrench itself is −g(η)). It is added to each mode DOF
// in that DOF's frame: body rows u..r get g(η) itself, world force rows R·g_force = (0, 0, B − W),
// Euler rows T(Θ)·g_moment. It is part of the PID's v, so the output limit and the back-calculation
// see it.
//
// Mode switches (set_mode) are bumpless:
//   DOFs that stay keep their integral and filter state; when their gains change the integral
//     absorbs the change of P and D at the last step (Pid::set_gains_bumpless), so the output does
//     not jump — except when the new mode has Ki = 0 for that DOF (its integral is then reset).
//   DOFs that enter start from a reset PID: integral 0 and their first step is a restart (no
//     derivative), so their first output is P (+ feed-forward).
//   DOFs that leave are reset.
//
// Real time: step(), feedback(), set_mode(int), set_setpoint() and reset() are noexcept and allocate
// nothing. Bad input (dt ≤ 0 or non-finite, a non-finite state entry the mode needs, a non-finite
// setpoint on a mode DOF) gives τ = 0, Status::fallback and no state change. dt > max_dt_s is a
// restart (no derivative, no integration) with a finite output.

#include <array>
#include <string>
#include <vector>

#include "mvp/config/vehicle.hpp"
#include "mvp/control/pid.hpp"
#include "mvp/core/dof.hpp"
#include "mvp/core/status.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// The Controller's settings: the PID loop settings every DOF shares (pid.hpp PidLoopSettings, whose
/// validate() checks them) and its own.
struct ControllerSettings : PidLoopSettings {
  /// Add Fossen's g(η) (the wrench cancelling weight and buoyancy) on the mode's DOFs.
  bool restoring_feedforward = false;
  /// On a mode switch, let the integral of a staying DOF absorb its change of gains (no output jump).
  bool bumpless_transfer = true;

  static constexpr auto fields() {
    using S = ControllerSettings;
    return std::tuple_cat(
        PidLoopSettings::fields(),
        std::make_tuple(field("restoring_feedforward", &S::restoring_feedforward,
                              "Add g(eta) (cancels weight and buoyancy) on the mode's DOFs."),
                        field("bumpless_transfer", &S::bumpless_transfer,
                              "On a mode switch the integral absorbs a staying DOF's change of gains.")));
  }
};

struct ControlOutput {
  /// Desired wrench on the mode's DOFs (0 elsewhere), DOF order: world rows in the world frame
  /// (N / Euler-axis N·m), body rows in the body frame (N / N·m). The allocator's τ*.
  Vector12 tau = Vector12::Zero();
  Vector12 error = Vector12::Zero();        ///< setpoint − state on the mode's DOFs (angles wrapped)
  Vector12 unsaturated = Vector12::Zero();  ///< P + I + D + feed-forward before the output limit
  Vector12 integral = Vector12::Zero();     ///< the integral terms I (output units)
  Vector12 feedforward = Vector12::Zero();  ///< the restoring feed-forward (0 when off)
  DofSet dofs;                              ///< the active mode's DOFs
  bool restarted = false;                   ///< some DOF restarted this step (first step, huge dt)
  /// ok; saturated when an output limit or the allocator's feedback limited it; fallback on bad
  /// input (tau = 0, state kept).
  Status status = Status::fallback;
  const char* reason = "not run";
};

class Controller {
 public:
  /// Starts in the vehicle's first control mode. Throws ConfigError on bad settings or gains, or
  /// when the vehicle has no control mode.
  explicit Controller(const Vehicle& vehicle, ControllerSettings settings = {});

  /// Setup-time switch by name; throws InputError naming the defined modes if unknown.
  void set_mode(const std::string& name);
  /// Real-time switch (index into vehicle.control_modes); fallback (mode unchanged) if out of
  /// range. Bumpless; resets the PIDs of DOFs that leave the mode.
  Status set_mode(int index) noexcept;
  int mode_index() const noexcept { return mode_index_; }
  const ControlMode& mode() const noexcept { return modes_[static_cast<std::size_t>(mode_index_)]; }
  const std::vector<ControlMode>& modes() const noexcept { return modes_; }
  /// Index of the mode of that name, −1 if none.
  int find_mode(const std::string& name) const noexcept;

  /// Setpoint in DOF order (world pose, body velocities); only the mode's DOFs are used. Keeps the
  /// integrals.
  void set_setpoint(const Vector12& setpoint) noexcept;
  const Vector12& setpoint() const noexcept { return setpoint_; }

  /// One cycle: state = x y z roll pitch yaw u v w p q r (world pose NED / ZYX Euler + body
  /// velocities FRD), dt_s from the caller's clock. Returns a reference to the internal output.
  const ControlOutput& step(const Vector12& state, double dt_s) noexcept;
  /// Anti-windup: the wrench the allocator actually achieved for the last step's tau (12, DOF
  /// order; AllocationResult::wrench_achieved). Only the mode's DOFs are read; non-finite entries
  /// are ignored. Marks the last output saturated when the allocator fell short.
  void feedback(const Vector12& achieved) noexcept;
  /// Every PID's integral and filter to zero (the next step is a restart). Keeps mode and setpoint.
  void reset() noexcept;

  const ControlOutput& last() const noexcept { return out_; }
  const Pid& pid(Dof dof) const noexcept { return pids_[static_cast<std::size_t>(index(dof))]; }
  const ControllerSettings& settings() const noexcept { return settings_; }
  /// The feed-forward g(η) projected on every DOF's row (12, DOF order) at attitude rpy.
  Vector12 restoring_feedforward(const Vector3& rpy) const noexcept;

 private:
  void restoring_into(const Vector3& rpy, const Matrix3& rotation, Vector12& out) const noexcept;
  void apply_mode(int index, bool reset_all) noexcept;
  const ControlOutput& fail(const char* reason) noexcept;

  ControllerSettings settings_;
  std::vector<ControlMode> modes_;
  double weight_N_ = 0.0, buoyancy_N_ = 0.0;
  Vector3 cb_m_ = Vector3::Zero();

  int mode_index_ = 0;
  DofSet dofs_;
  std::uint16_t needed_ = 0;  // state entries the mode reads (bit per DOF index)
  Vector12 setpoint_ = Vector12::Zero();
  std::array<Pid, kNumDofs> pids_;
  ControlOutput out_;
};

}  // namespace mvp
