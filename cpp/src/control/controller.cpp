#include "mvp/control/controller.hpp"

#include <cmath>

#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"

namespace mvp {

namespace {

constexpr unsigned bit(Dof d) noexcept { return 1u << index(d); }

PidSettings pid_settings(const ControllerSettings& s, Dof dof) {
  PidSettings p;
  static_cast<PidLoopSettings&>(p) = s;
  p.angle = is_angle(dof);
  return p;
}

}  // namespace

Controller::Controller(const Vehicle& vehicle, ControllerSettings settings)
    : settings_(settings), modes_(vehicle.control_modes) {
  validate(settings_);
  if (modes_.empty()) {
    throw ConfigError("control_modes", "(none)", "the controller needs at least one control mode");
  }
  std::vector<ConfigIssue> issues;
  for (const ControlMode& mode : modes_) {
    for (Dof d : mode.dofs.to_vector()) {
      try {
        validate(mode.gain(d), "control_modes." + mode.name + "." + to_string(d));
      } catch (const ConfigError& e) {
        issues.insert(issues.end(), e.issues().begin(), e.issues().end());
      }
    }
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  weight_N_ = vehicle.body.weight_N();
  buoyancy_N_ = vehicle.body.buoyancy_N();
  cb_m_ = vehicle.body.cb_m;
  for (Dof d : kAllDofs) pids_[static_cast<std::size_t>(index(d))] = Pid({}, pid_settings(settings_, d));
  apply_mode(0, true);
}

int Controller::find_mode(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < modes_.size(); ++i) {
    if (modes_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void Controller::set_mode(const std::string& name) {
  const int i = find_mode(name);
  if (i < 0) {
    std::string known;
    for (const auto& m : modes_) known += (known.empty() ? "" : ", ") + m.name;
    throw InputError("mode", name, "unknown control mode (defined: " + known + ")");
  }
  set_mode(i);
}

Status Controller::set_mode(int i) noexcept {
  if (i < 0 || i >= static_cast<int>(modes_.size())) return Status::fallback;
  if (i != mode_index_) apply_mode(i, false);
  return Status::ok;
}

void Controller::apply_mode(int i, bool reset_all) noexcept {
  const ControlMode& next = modes_[static_cast<std::size_t>(i)];
  for (Dof d : kAllDofs) {
    Pid& pid = pids_[static_cast<std::size_t>(index(d))];
    const bool was = dofs_.contains(d) && !reset_all;
    const bool is = next.dofs.contains(d);
    if (is && was) {
      pid.set_gains_bumpless(next.gain(d), settings_.bumpless_transfer);
    } else {
      // Entering or leaving (or not in either): start from zero. Gains were validated at
      // construction; a DOF outside the mode keeps zero gains.
      pid.reset();
      pid.set_gains_bumpless(is ? next.gain(d) : PidGains{}, false);
    }
  }
  mode_index_ = i;
  dofs_ = next.dofs;
  // State entries this mode reads: its own DOFs, the attitude and velocities behind the world-frame
  // derivatives, and the attitude for the feed-forward.
  unsigned need = dofs_.bits();
  const unsigned rpy = bit(Dof::roll) | bit(Dof::pitch) | bit(Dof::yaw);
  if (dofs_.contains(Dof::x) || dofs_.contains(Dof::y) || dofs_.contains(Dof::z))
    need |= rpy | bit(Dof::u) | bit(Dof::v) | bit(Dof::w);
  if (dofs_.contains(Dof::roll) || dofs_.contains(Dof::pitch) || dofs_.contains(Dof::yaw))
    need |= bit(Dof::roll) | bit(Dof::pitch) | bit(Dof::p) | bit(Dof::q) | bit(Dof::r);
  if (settings_.restoring_feedforward) need |= bit(Dof::roll) | bit(Dof::pitch);
  needed_ = static_cast<std::uint16_t>(need);
}

void Controller::set_setpoint(const Vector12& setpoint) noexcept { setpoint_ = setpoint; }

void Controller::reset() noexcept {
  for (Pid& pid : pids_) pid.reset();
  out_ = ControlOutput{};
  out_.dofs = dofs_;
}

const ControlOutput& Controller::fail(const char* reason) noexcept {
  out_.tau.setZero();
  out_.error.setZero();
  out_.unsaturated.setZero();
  out_.integral.setZero();
  out_.feedforward.setZero();
  out_.dofs = dofs_;
  out_.restarted = false;
  out_.status = Status::fallback;
  out_.reason = reason;
  return out_;
}

void Controller::restoring_into(const Vector3& rpy, const Matrix3& rotation,
                                Vector12& out) const noexcept {
  const Vector3 k = rotation.row(2).transpose();  // world ẑ (down) in the body frame
  const Vector3 force = -(weight_N_ - buoyancy_N_) * k;
  const Vector3 moment = buoyancy_N_ * cb_m_.cross(k);
  out.segment<3>(0) = rotation * force;  // = (0, 0, B − W)
  out.segment<3>(3) = euler_rate_matrix(rpy) * moment;
  out.segment<3>(6) = force;
  out.segment<3>(9) = moment;
}

Vector12 Controller::restoring_feedforward(const Vector3& rpy) const noexcept {
  Vector12 out;
  restoring_into(rpy, rotation_from_euler(rpy), out);
  return out;
}

const ControlOutput& Controller::step(const Vector12& state, double dt_s) noexcept {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return fail("dt_s must be finite and > 0");
  for (int i = 0; i < kNumDofs; ++i) {
    if (((needed_ >> i) & 1u) && !std::isfinite(state[i])) return fail("non-finite state");
    if (((dofs_.bits() >> i) & 1u) && !std::isfinite(setpoint_[i]))
      return fail("non-finite setpoint");
  }

  // Measured derivatives of the world DOFs from the state's velocities (see the header).
  const Vector3 rpy = state.segment<3>(3);
  Vector12 rate = Vector12::Zero();
  Vector12 ff = Vector12::Zero();
  constexpr std::uint16_t kWorld = 0x3F;
  const bool need_rotation = (dofs_.bits() & kWorld) != 0 || settings_.restoring_feedforward;
  if (need_rotation) {
    const Matrix3 rotation = rotation_from_euler(rpy);
    if (dofs_.bits() & 0x07) rate.segment<3>(0) = rotation * state.segment<3>(6);
    if (dofs_.bits() & 0x38) rate.segment<3>(3) = euler_rate_matrix(rpy) * state.segment<3>(9);
    if (settings_.restoring_feedforward) restoring_into(rpy, rotation, ff);
  }

  Status status = Status::ok;
  const char* reason = "ok";
  bool restarted = false;
  out_.tau.setZero();
  out_.error.setZero();
  out_.unsaturated.setZero();
  out_.integral.setZero();
  out_.feedforward.setZero();
  for (int i = 0; i < kNumDofs; ++i) {
    if (!((dofs_.bits() >> i) & 1u)) continue;
    Pid& pid = pids_[static_cast<std::size_t>(i)];
    const PidOutput& o = i < 6 ? pid.step_with_rate(setpoint_[i], state[i], rate[i], dt_s, ff[i])
                               : pid.step(setpoint_[i], state[i], dt_s, ff[i]);
    if (o.status == Status::fallback) return fail(o.reason);
    out_.tau[i] = o.output;
    out_.error[i] = o.error;
    out_.unsaturated[i] = o.unsaturated;
    out_.integral[i] = o.i;
    out_.feedforward[i] = o.feedforward;
    restarted = restarted || o.restarted;
    if (o.status != Status::ok && status == Status::ok) reason = o.reason;
    status = worst(status, o.status);
  }
  if (status == Status::ok && restarted) reason = "restart (no derivative, no integration this step)";
  out_.dofs = dofs_;
  out_.restarted = restarted;
  out_.status = status;
  out_.reason = reason;
  return out_;
}

void Controller::feedback(const Vector12& achieved) noexcept {
  if (out_.status == Status::fallback) return;
  bool limited = false;
  for (int i = 0; i < kNumDofs; ++i) {
    if (!((dofs_.bits() >> i) & 1u)) continue;
    Pid& pid = pids_[static_cast<std::size_t>(i)];
    pid.feedback(achieved[i]);
    limited = limited || pid.last().feedback_limited;
  }
  if (limited && out_.status == Status::ok) {
    out_.status = Status::saturated;
    out_.reason = "the allocator did not achieve the wrench";
  }
}

}  // namespace mvp
