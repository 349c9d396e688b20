#include "mvp/guidance/helm.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "mvp/core/error.hpp"

namespace mvp {

const char* to_string(TransitionCause cause) noexcept {
  switch (cause) {
    case TransitionCause::start: return "start";
    case TransitionCause::behavior: return "behavior";
    case TransitionCause::operator_request: return "operator";
    case TransitionCause::timeout: return "timeout";
    case TransitionCause::watchdog: return "watchdog";
  }
  return "?";
}

Helm::Helm(const Vehicle& vehicle, HelmConfig config,
           std::vector<std::shared_ptr<Behavior>> behaviors)
    : config_(std::move(config)), behaviors_(std::move(behaviors)) {
  std::vector<ConfigIssue> issues;
  auto err = [&](std::string path, std::string value, std::string expected) {
    issues.push_back({std::move(path), std::move(value), std::move(expected)});
  };
  std::map<std::string, int> behavior_index;
  for (std::size_t i = 0; i < behaviors_.size(); ++i) {
    const std::string path = "behaviors[" + std::to_string(i) + "]";
    if (!behaviors_[i]) {
      err(path, "null", "expected a behavior");
      continue;
    }
    if (!behavior_index.emplace(behaviors_[i]->name(), static_cast<int>(i)).second) {
      err(path + ".name", behaviors_[i]->name(), "behavior names must be unique");
    }
  }
  std::map<std::string, int> state_index;
  for (std::size_t s = 0; s < config_.states.size(); ++s) {
    const std::string& name = config_.states[s].name;
    if (name.empty()) err("states[" + std::to_string(s) + "].name", "(empty)", "a state needs a name");
    if (!state_index.emplace(name, static_cast<int>(s)).second) {
      err("states." + name, name, "state names must be unique");
    }
  }
  std::string state_list, mode_list;
  for (const auto& s : config_.states) state_list += (state_list.empty() ? "" : ", ") + s.name;
  for (const auto& m : vehicle.control_modes) mode_list += (mode_list.empty() ? "" : ", ") + m.name;
  auto find_state_named = [&](const std::string& path, const std::string& name) {
    if (name.empty()) return -1;
    auto it = state_index.find(name);
    if (it == state_index.end()) {
      err(path, name, "unknown state (defined: " + state_list + ")");
      return -1;
    }
    return it->second;
  };
  if (config_.states.empty()) err("states", "(empty)", "a helm needs at least one state");
  initial_ = 0;
  if (config_.initial.empty()) {
    err("initial", "(missing)", "required: the initial state (one of: " + state_list + ")");
  } else {
    initial_ = std::max(0, find_state_named("initial", config_.initial));
  }
  if (!config_.health.fail_state.empty())
    fail_state_ = find_state_named("health.fail_state", config_.health.fail_state);

  states_.resize(config_.states.size());
  for (std::size_t s = 0; s < config_.states.size(); ++s) {
    const HelmStateConfig& c = config_.states[s];
    State& st = states_[s];
    const std::string path = "states." + c.name;
    st.mode = -1;
    for (std::size_t m = 0; m < vehicle.control_modes.size(); ++m) {
      if (vehicle.control_modes[m].name == c.mode) st.mode = static_cast<int>(m);
    }
    if (st.mode < 0) {
      err(path + ".mode", c.mode.empty() ? "(missing)" : c.mode,
          "unknown control mode of vehicle " + vehicle.name + " (defined: " + mode_list + ")");
      st.mode = 0;
    } else {
      st.dofs = vehicle.control_modes[static_cast<std::size_t>(st.mode)].dofs;
    }
    for (std::size_t t = 0; t < c.transitions.size(); ++t) {
      const int target = find_state_named(path + ".transitions[" + std::to_string(t) + "]", c.transitions[t]);
      if (target >= 0) st.allowed.push_back(target);
    }
    st.max_duration_s = c.max_duration_s;
    if (!(c.max_duration_s > 0.0) || std::isnan(c.max_duration_s)) {
      err(path + ".max_duration_s", format_number(c.max_duration_s), "must be > 0 (inf = no limit)");
    }
    if (std::isfinite(c.max_duration_s)) {
      if (c.timeout_state.empty()) {
        err(path + ".timeout_state", "(missing)", "required when max_duration_s is finite");
      } else {
        st.timeout_state = find_state_named(path + ".timeout_state", c.timeout_state);
      }
    } else if (!c.timeout_state.empty()) {
      err(path + ".timeout_state", c.timeout_state, "needs a finite max_duration_s");
    }
    for (const auto& [dof, value] : c.hold) {
      const std::string hp = path + ".hold." + to_string(dof);
      if (!st.dofs.contains(dof)) {
        err(hp, format_number(value), "not a DOF of mode " + c.mode + " " + st.dofs.to_string());
      } else if (!std::isfinite(value)) {
        err(hp, format_number(value), "must be finite");
      } else {
        st.hold_dofs.insert(dof);
        st.hold[index(dof)] = value;
      }
    }
    for (std::size_t a = 0; a < c.behaviors.size(); ++a) {
      const HelmAttachment& at = c.behaviors[a];
      const std::string ap = path + ".behaviors." + at.behavior;
      auto it = behavior_index.find(at.behavior);
      if (it == behavior_index.end()) {
        std::string list;
        for (const auto& kv : behavior_index) list += (list.empty() ? "" : ", ") + kv.first;
        err(ap, at.behavior, "unknown behavior (defined: " + list + ")");
        continue;
      }
      for (const Slot& other : st.slots) {
        if (other.behavior == it->second) err(ap, at.behavior, "attached twice to one state");
      }
      Slot slot{it->second, at.priority, find_state_named(ap + ".on_done", at.on_done),
                find_state_named(ap + ".on_failed", at.on_failed)};
      st.slots.push_back(slot);
    }
    // Ties: two behaviors at one priority that both declare a DOF of the mode.
    for (std::size_t i = 0; i < st.slots.size(); ++i) {
      for (std::size_t j = i + 1; j < st.slots.size(); ++j) {
        if (st.slots[i].priority != st.slots[j].priority) continue;
        const Behavior& bi = *behaviors_[static_cast<std::size_t>(st.slots[i].behavior)];
        const Behavior& bj = *behaviors_[static_cast<std::size_t>(st.slots[j].behavior)];
        for (Dof d : kAllDofs) {
          if (st.dofs.contains(d) && bi.dofs().contains(d) && bj.dofs().contains(d)) {
            err(path + ".behaviors." + bj.name() + ".priority", std::to_string(st.slots[j].priority),
                std::string("equal to that of ") + bi.name() + ", which also sets " + to_string(d) +
                    ": priorities on one DOF must differ");
            break;
          }
        }
      }
    }
    std::stable_sort(st.slots.begin(), st.slots.end(),
                     [](const Slot& a, const Slot& b) { return a.priority > b.priority; });
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));

  requests_.resize(behaviors_.size());
  for (const auto& b : behaviors_) owner_names_.push_back(b->name());
  owner_names_.push_back("hold");
  owner_names_.push_back("last");
  owner_names_.push_back("none");
  history_.reserve(kHistory);
  out_.owner.fill(kOwnerNone);
}

int Helm::find_state(const std::string& name) const noexcept {
  for (std::size_t s = 0; s < config_.states.size(); ++s) {
    if (config_.states[s].name == name) return static_cast<int>(s);
  }
  return -1;
}

int Helm::find_behavior(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < behaviors_.size(); ++i) {
    if (behaviors_[i]->name() == name) return static_cast<int>(i);
  }
  return -1;
}

std::shared_ptr<Behavior> Helm::behavior(const std::string& name) const {
  const int i = find_behavior(name);
  if (i < 0) throw InputError("behavior", name, "no behavior of that name in this helm");
  return behaviors_[static_cast<std::size_t>(i)];
}

const std::string& Helm::owner_code_name(int code) const noexcept {
  const std::size_t n = behaviors_.size();
  if (code >= 0 && static_cast<std::size_t>(code) < n) return owner_names_[static_cast<std::size_t>(code)];
  if (code == kOwnerHold) return owner_names_[n];
  if (code == kOwnerLast) return owner_names_[n + 1];
  return owner_names_[n + 2];
}

const std::string& Helm::owner_name(Dof dof) const noexcept { return owner_code_name(owner(dof)); }

BehaviorStatus Helm::behavior_status(int b) const noexcept {
  if (b < 0 || static_cast<std::size_t>(b) >= requests_.size()) return BehaviorStatus::running;
  return requests_[static_cast<std::size_t>(b)].status;
}

const char* Helm::behavior_reason(int b) const noexcept {
  if (b < 0 || static_cast<std::size_t>(b) >= requests_.size()) return "";
  return requests_[static_cast<std::size_t>(b)].reason;
}

void Helm::set_entry_hook(const std::string& state, Hook hook) {
  const int s = find_state(state);
  if (s < 0) throw InputError("state", state, "no state of that name in this helm");
  states_[static_cast<std::size_t>(s)].entry = std::move(hook);
}

void Helm::set_exit_hook(const std::string& state, Hook hook) {
  const int s = find_state(state);
  if (s < 0) throw InputError("state", state, "no state of that name in this helm");
  states_[static_cast<std::size_t>(s)].exit = std::move(hook);
}

TransitionResult Helm::request_transition(const std::string& target) {
  const int t = find_state(target);
  if (t < 0) {
    std::string list;
    for (const auto& s : config_.states) list += (list.empty() ? "" : ", ") + s.name;
    return {false, "state = " + target + ": unknown state (defined: " + list + ")"};
  }
  if (!started_) return {false, "state = " + target + ": the helm has not started"};
  const State& st = states_[static_cast<std::size_t>(state_)];
  bool allowed = std::find(st.allowed.begin(), st.allowed.end(), t) != st.allowed.end();
  for (const Slot& s : st.slots) allowed = allowed || s.on_done == t || s.on_failed == t;
  allowed = allowed || st.timeout_state == t;
  if (!allowed) {
    std::string list;
    for (int a : st.allowed) list += (list.empty() ? "" : ", ") + config_.states[static_cast<std::size_t>(a)].name;
    return {false, "state = " + target + ": not an allowed transition from " + state_name() +
                       " (allowed: " + (list.empty() ? "none" : list) + ")"};
  }
  pending_ = t;
  return {true, ""};
}

bool Helm::fail(const char* reason) noexcept {
  if (fail_state_ < 0) return false;
  if (!fail_pending_ && state_ != fail_state_) {
    fail_pending_ = true;
    fail_reason_ = reason;
  }
  return true;
}

void Helm::sensor_update(const std::string& sensor, double time_s) noexcept {
  for (auto& b : behaviors_) b->on_sensor(sensor, time_s);
}

void Helm::enter(int target, const BehaviorInput& in, TransitionCause cause,
                 const char* reason) noexcept {
  HelmTransition tr{in.time_s, started_ ? state_ : -1, target, cause, reason};
  if (started_) {
    const State& old = states_[static_cast<std::size_t>(state_)];
    if (old.exit) old.exit(tr);
  }
  state_ = target;
  entered_s_ = in.time_s;
  started_ = true;
  State& st = states_[static_cast<std::size_t>(state_)];
  BehaviorInput act = in;
  act.state_time_s = 0.0;
  act.last_setpoint = last_;
  act.has_last_setpoint = true;
  for (const Slot& s : st.slots) {
    behaviors_[static_cast<std::size_t>(s.behavior)]->activate(act);
    requests_[static_cast<std::size_t>(s.behavior)] = BehaviorOutput{};
  }
  if (history_.size() < kHistory) history_.push_back(tr);
  out_.transitioned = true;
  if (st.entry) st.entry(tr);
}

void Helm::start(const Vector12& state, double time_s) noexcept {
  last_ = state;
  started_ = false;
  pending_ = -1;
  fail_pending_ = false;
  history_.clear();
  BehaviorInput in;
  in.state = state;
  in.time_s = time_s;
  enter(initial_, in, TransitionCause::start, "start");
}

const HelmOutput& Helm::step(const BehaviorInput& input) noexcept {
  out_.transitioned = false;
  if (!started_) start(input.state, input.time_s);
  if (fail_pending_) {
    fail_pending_ = false;
    pending_ = -1;  // the watchdog overrides an operator request
    if (state_ != fail_state_) enter(fail_state_, input, TransitionCause::watchdog, fail_reason_);
  } else if (pending_ >= 0) {
    const int t = pending_;
    pending_ = -1;
    enter(t, input, TransitionCause::operator_request, "operator");
  }
  {
    const State& st = states_[static_cast<std::size_t>(state_)];
    if (st.timeout_state >= 0 && input.time_s - entered_s_ >= st.max_duration_s) {
      enter(st.timeout_state, input, TransitionCause::timeout, "timeout");
    }
  }
  const State& st = states_[static_cast<std::size_t>(state_)];
  BehaviorInput in = input;
  in.state_time_s = input.time_s - entered_s_;
  in.last_setpoint = last_;
  in.has_last_setpoint = true;

  out_.state = state_;
  out_.mode = st.mode;
  out_.dofs = st.dofs;
  out_.progress = -1;
  out_.cross_track_m = kNaN;
  out_.owner.fill(kOwnerNone);
  DofSet owned;
  for (const Slot& s : st.slots) {
    Behavior& b = *behaviors_[static_cast<std::size_t>(s.behavior)];
    BehaviorOutput& r = requests_[static_cast<std::size_t>(s.behavior)];
    r = BehaviorOutput{};
    b.request(in, r);
    if (out_.progress < 0 && r.progress >= 0) {
      out_.progress = r.progress;
      out_.cross_track_m = r.cross_track_m;
    }
    for (Dof d : kAllDofs) {
      if (!r.dofs.contains(d) || !b.dofs().contains(d) || !st.dofs.contains(d) || owned.contains(d)) continue;
      const double v = r.setpoint[index(d)];
      if (!std::isfinite(v)) continue;  // a non-finite proposal is not a setpoint
      owned.insert(d);
      out_.setpoint[index(d)] = v;
      out_.owner[static_cast<std::size_t>(index(d))] = s.behavior;
    }
  }
  for (Dof d : kAllDofs) {
    if (!st.dofs.contains(d) || owned.contains(d)) continue;
    const auto i = static_cast<std::size_t>(index(d));
    if (st.hold_dofs.contains(d)) {
      out_.setpoint[index(d)] = st.hold[index(d)];
      out_.owner[i] = kOwnerHold;
    } else {
      out_.setpoint[index(d)] = last_[index(d)];
      out_.owner[i] = kOwnerLast;
    }
  }
  for (Dof d : kAllDofs) {
    if (st.dofs.contains(d)) last_[index(d)] = out_.setpoint[index(d)];
  }
  // Routes: the highest priority behavior that finished and names a next state.
  for (const Slot& s : st.slots) {
    const BehaviorOutput& r = requests_[static_cast<std::size_t>(s.behavior)];
    const int target = r.status == BehaviorStatus::done     ? s.on_done
                       : r.status == BehaviorStatus::failed ? s.on_failed
                                                            : -1;
    if (target >= 0) {
      enter(target, in, TransitionCause::behavior, r.reason);
      break;
    }
  }
  return out_;
}

}  // namespace mvp
