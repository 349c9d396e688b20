#pragma once
// The helm: a finite-state machine whose states each select one control mode of the vehicle and
// attach behaviors at priorities. Each control cycle (step):
//   1. a pending operator transition (request_transition) is applied; then a state that has been
//      active for longer than its max_duration_s moves to its timeout_state;
//   2. every behavior attached to the current state is asked (request), highest priority first;
//      for each DOF of the state's control mode, the highest priority behavior that sets it this
//      cycle owns it (ties on a declared DOF in one state are rejected at construction);
//   3. a mode DOF that no behavior sets keeps the state's declared hold value if there is one,
//      else its last setpoint (at start: the measured state) — never an implicit 0;
//   4. the highest priority behavior that reported done (failed) and whose attachment names an
//      on_done (on_failed) state moves the helm there; the new state's behaviors are activated and
//      the entry / exit hooks run; its setpoints apply from the next cycle.
// Owners are reported per DOF (owner(), owner_name()): a behavior index, kOwnerHold, kOwnerLast.
//
// Real time: step() is noexcept and allocates nothing after construction (the transition history
// has a fixed capacity). Setup (the constructor) throws ConfigError listing every violation.

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mvp/config/helm_config.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/guidance/behavior.hpp"

namespace mvp {

enum class TransitionCause : std::uint8_t { start, behavior, operator_request, timeout, watchdog };
const char* to_string(TransitionCause cause) noexcept;

struct HelmTransition {
  double time_s = 0.0;
  int from = -1;  ///< state index (−1 at start)
  int to = -1;
  TransitionCause cause = TransitionCause::start;
  const char* reason = "";  ///< the behavior's reason, "timeout", "operator", the watchdog's check
};

/// Owner codes of HelmOutput::owner besides behavior indices (≥ 0).
constexpr int kOwnerNone = -3;  ///< DOF not in the mode
constexpr int kOwnerHold = -2;  ///< the state's declared hold
constexpr int kOwnerLast = -1;  ///< last setpoint kept

struct HelmOutput {
  Vector12 setpoint = Vector12::Zero();  ///< on `dofs`, DOF order
  DofSet dofs;                           ///< the mode's DOFs
  int mode = 0;                          ///< index into vehicle.control_modes
  int state = 0;                         ///< index into the helm's states
  std::array<int, kNumDofs> owner{};     ///< per DOF: behavior index or kOwner*
  int progress = -1;  ///< progress of the highest priority behavior that reports one
  double cross_track_m = kNaN;  ///< that behavior's cross-track error on its line, m (NaN: none)
  bool transitioned = false;  ///< a transition happened during this step
};

/// Result of an operator request.
struct TransitionResult {
  bool accepted = false;
  std::string reason;  ///< why refused ("" when accepted)
};

class Helm {
 public:
  using Hook = std::function<void(const HelmTransition&)>;

  /// `behaviors`: every instance the states may attach (names unique). Throws ConfigError listing
  /// every violation: unknown modes, states, behaviors; equal priorities on one DOF in a state;
  /// holds on DOFs outside the mode; a finite max_duration_s without a timeout_state...
  Helm(const Vehicle& vehicle, HelmConfig config, std::vector<std::shared_ptr<Behavior>> behaviors);

  /// Enters the initial state at `time_s`; the last setpoints start at `state` (velocities too).
  void start(const Vector12& state, double time_s) noexcept;
  /// One cycle (starts first if start() was not called). `in.state_time_s` is set by the helm.
  const HelmOutput& step(const BehaviorInput& in) noexcept;
  /// Operator request: accepted if `state` is in the current state's transitions (or is the
  /// current state's route target); applied at the start of the next step.
  TransitionResult request_transition(const std::string& state);
  /// The vehicle-health watchdog tripped: move to the fail state (config health.fail_state) at the
  /// start of the next step, overriding a pending operator request, with `reason` (a string that
  /// outlives the helm: a literal) in the history. False without a fail state. noexcept.
  bool fail(const char* reason) noexcept;
  /// Index of the fail state (−1: none).
  int fail_state() const noexcept { return fail_state_; }
  /// Forwards a sensor measurement time to every behavior (sensor-timeout behaviors).
  void sensor_update(const std::string& sensor, double time_s) noexcept;

  void set_entry_hook(const std::string& state, Hook hook);
  void set_exit_hook(const std::string& state, Hook hook);

  const HelmOutput& output() const noexcept { return out_; }
  int state() const noexcept { return state_; }
  /// When the current state was entered (the time_s of the step that entered it), s.
  double state_entered_s() const noexcept { return entered_s_; }
  const std::string& state_name() const noexcept { return config_.states[state_].name; }
  const std::string& state_name(int index) const { return config_.states.at(index).name; }
  int find_state(const std::string& name) const noexcept;
  const HelmConfig& config() const noexcept { return config_; }
  /// Index of the behavior instance of that name (−1 if none).
  int find_behavior(const std::string& name) const noexcept;
  const std::vector<std::shared_ptr<Behavior>>& behaviors() const noexcept { return behaviors_; }
  std::shared_ptr<Behavior> behavior(const std::string& name) const;
  /// The owner code of `dof` in the last output.
  int owner(Dof dof) const noexcept { return out_.owner[index(dof)]; }
  /// A behavior's name, `hold`, `last` or `none`.
  const std::string& owner_name(Dof dof) const noexcept;
  const std::string& owner_code_name(int code) const noexcept;
  /// Status the behavior at that index reported in the last step (running if not asked).
  BehaviorStatus behavior_status(int behavior) const noexcept;
  const char* behavior_reason(int behavior) const noexcept;
  /// Transitions so far (at most kHistory kept; the first ones).
  const std::vector<HelmTransition>& history() const noexcept { return history_; }
  static constexpr std::size_t kHistory = 4096;
  bool started() const noexcept { return started_; }

 private:
  struct Slot {  // an attachment resolved to indices, per state sorted by priority (high first)
    int behavior;
    int priority;
    int on_done;
    int on_failed;
  };
  struct State {
    int mode;
    DofSet dofs;
    std::vector<Slot> slots;
    std::vector<int> allowed;  // operator targets
    int timeout_state = -1;
    double max_duration_s = kInf;
    DofSet hold_dofs;
    Vector12 hold = Vector12::Zero();
    Hook entry, exit;
  };
  void enter(int target, const BehaviorInput& in, TransitionCause cause, const char* reason) noexcept;

  HelmConfig config_;
  std::vector<std::shared_ptr<Behavior>> behaviors_;
  std::vector<State> states_;
  std::vector<BehaviorOutput> requests_;   // per behavior, last cycle
  std::vector<std::string> owner_names_;   // behaviors..., then hold, last, none
  int initial_ = 0;
  int state_ = 0;
  int pending_ = -1;
  int fail_state_ = -1;
  bool fail_pending_ = false;
  const char* fail_reason_ = "";
  bool started_ = false;
  double entered_s_ = 0.0;
  Vector12 last_ = Vector12::Zero();
  HelmOutput out_;
  std::vector<HelmTransition> history_;
};

}  // namespace mvp
