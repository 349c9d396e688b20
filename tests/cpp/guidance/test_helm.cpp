// Helm rules: priorities per DOF, ties rejected, unowned DOFs held (never 0), transitions by
// behaviors / operator / timeout with hooks, strict configuration, no allocation per cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/guidance/behaviors.hpp"
#include "mvp/guidance/helm.hpp"
#include "mvp/guidance/registry.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

const Vehicle& auv() {
  static const Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/articulated_auv/vehicle.yaml");
  return v;
}

/// Sets its DOFs to fixed values while `active`; reports `status` after `after_s` in the state.
class Fixed : public Behavior {
 public:
  Fixed(std::string name, DofSet dofs, double value, double after_s = 1e9,
        BehaviorStatus status = BehaviorStatus::done)
      : Behavior("fixed", std::move(name), dofs), value_(value), after_s_(after_s), status_(status) {}
  void activate(const BehaviorInput&) noexcept override { ++activations; }
  void request(const BehaviorInput& in, BehaviorOutput& out) noexcept override {
    ++requests;
    if (active) {
      out.dofs = dofs();
      for (Dof d : kAllDofs) out.setpoint[index(d)] = value_;
    }
    if (in.state_time_s >= after_s_) {
      out.status = status_;
      out.reason = "fixed: finished";
    }
  }
  bool active = true;
  int activations = 0, requests = 0;

 private:
  double value_, after_s_;
  BehaviorStatus status_;
};

BehaviorInput at(double t, const Vector12& state = Vector12::Zero()) {
  BehaviorInput in;
  in.state = state;
  in.time_s = t;
  in.dt_s = 0.05;
  return in;
}

HelmStateConfig state(std::string name, std::string mode, std::vector<HelmAttachment> b) {
  HelmStateConfig s;
  s.name = std::move(name);
  s.mode = std::move(mode);
  s.behaviors = std::move(b);
  return s;
}

TEST(Helm, HighestPriorityOwnsEachDofAndLowerOnesFillIn) {
  auto high = std::make_shared<Fixed>("high", DofSet{Dof::z}, 5.0);
  auto low = std::make_shared<Fixed>("low", DofSet{Dof::z, Dof::u}, 3.0);
  HelmConfig c;
  c.states = {state("run", "flight5", {{"low", 1}, {"high", 10}})};
  c.initial = "run";
  Helm helm(auv(), c, {high, low});
  const HelmOutput& out = helm.step(at(0.0));
  EXPECT_DOUBLE_EQ(out.setpoint[index(Dof::z)], 5.0);
  EXPECT_DOUBLE_EQ(out.setpoint[index(Dof::u)], 3.0);
  EXPECT_EQ(helm.owner_name(Dof::z), "high");
  EXPECT_EQ(helm.owner_name(Dof::u), "low");
  EXPECT_EQ(helm.owner_name(Dof::x), "none");  // not a DOF of flight5
  high->active = false;                        // the winner stops setting z: the next one rules
  helm.step(at(0.05));
  EXPECT_DOUBLE_EQ(helm.output().setpoint[index(Dof::z)], 3.0);
  EXPECT_EQ(helm.owner_name(Dof::z), "low");
}

TEST(Helm, EqualPrioritiesOnOneDofAreAConfigError) {
  auto a = std::make_shared<Fixed>("a", DofSet{Dof::z, Dof::yaw}, 1.0);
  auto b = std::make_shared<Fixed>("b", DofSet{Dof::z}, 2.0);
  auto c2 = std::make_shared<Fixed>("c", DofSet{Dof::u}, 2.0);  // same priority, other DOF: fine
  HelmConfig c;
  c.states = {state("run", "flight5", {{"a", 5}, {"b", 5}, {"c", 5}})};
  c.initial = "run";
  try {
    Helm helm(auv(), c, {a, b, c2});
    FAIL() << "tie accepted";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].path, "states.run.behaviors.b.priority");
    EXPECT_NE(e.issues()[0].expected.find("also sets z"), std::string::npos);
  }
}

TEST(Helm, UnownedDofsKeepTheirHoldOrLastSetpointNeverZero) {
  auto depth = std::make_shared<Fixed>("depth", DofSet{Dof::z}, 4.0);
  auto steer = std::make_shared<Fixed>("steer", DofSet{Dof::yaw, Dof::u}, 0.3, 1.0);
  HelmConfig c;
  HelmStateConfig s1 = state("steer", "flight5", {{"steer", 1, "coast"}, {"depth", 2}});
  HelmStateConfig s2 = state("coast", "flight5", {{"depth", 2}});
  s2.hold = {{Dof::roll, 0.05}};
  c.states = {s1, s2};
  c.initial = "steer";
  Helm helm(auv(), c, {depth, steer});
  Vector12 x = Vector12::Zero();
  x[index(Dof::z)] = 2.0;
  x[index(Dof::roll)] = 0.2;
  x[index(Dof::yaw)] = 1.2;
  helm.start(x, 0.0);
  helm.step(at(0.0, x));
  EXPECT_DOUBLE_EQ(helm.output().setpoint[index(Dof::roll)], 0.2);  // last = the state at start
  EXPECT_EQ(helm.owner_name(Dof::roll), "last");
  EXPECT_DOUBLE_EQ(helm.output().setpoint[index(Dof::yaw)], 0.3);
  for (double t = 0.05; t < 1.2; t += 0.05) helm.step(at(t, x));
  ASSERT_EQ(helm.state_name(), "coast");
  helm.step(at(1.25, x));
  // yaw and u: nobody owns them in `coast`: the last setpoints (0.3), not 0 and not the state.
  EXPECT_DOUBLE_EQ(helm.output().setpoint[index(Dof::yaw)], 0.3);
  EXPECT_DOUBLE_EQ(helm.output().setpoint[index(Dof::u)], 0.3);
  EXPECT_EQ(helm.owner_name(Dof::yaw), "last");
  EXPECT_DOUBLE_EQ(helm.output().setpoint[index(Dof::roll)], 0.05);  // declared hold
  EXPECT_EQ(helm.owner_name(Dof::roll), "hold");
  EXPECT_DOUBLE_EQ(helm.output().setpoint[index(Dof::z)], 4.0);
}

TEST(Helm, TransitionsByBehaviorOperatorAndTimeoutWithHooks) {
  auto work = std::make_shared<Fixed>("work", DofSet{Dof::z}, 3.0, 2.0, BehaviorStatus::failed);
  auto idle = std::make_shared<Fixed>("idle", DofSet{Dof::z}, 0.0);
  HelmConfig c;
  HelmStateConfig a = state("work", "flight5", {{"work", 1, "", "abort"}});
  a.transitions = {"hold"};
  HelmStateConfig h = state("hold", "hold", {{"idle", 1}});
  h.max_duration_s = 1.0;
  h.timeout_state = "work";
  HelmStateConfig ab = state("abort", "flight5", {{"idle", 1}});
  c.states = {a, h, ab};
  c.initial = "work";
  Helm helm(auv(), c, {work, idle});
  int entered_hold = 0, left_work = 0;
  helm.set_entry_hook("hold", [&](const HelmTransition& t) {
    ++entered_hold;
    EXPECT_EQ(t.cause, TransitionCause::operator_request);
  });
  helm.set_exit_hook("work", [&](const HelmTransition&) { ++left_work; });
  helm.step(at(0.0));
  EXPECT_EQ(helm.output().mode, 0);  // flight5
  // Operator: abort is not in work's transitions but is its on_failed route: allowed; a state
  // that is neither is refused with the reason.
  TransitionResult refused = helm.request_transition("nowhere");
  EXPECT_FALSE(refused.accepted);
  EXPECT_NE(refused.reason.find("unknown state"), std::string::npos);
  TransitionResult ok = helm.request_transition("hold");
  EXPECT_TRUE(ok.accepted) << ok.reason;
  EXPECT_EQ(helm.state_name(), "work");  // applied at the next step
  helm.step(at(0.05));
  EXPECT_EQ(helm.state_name(), "hold");
  EXPECT_EQ(helm.output().mode, 1);  // the hold mode
  EXPECT_EQ(entered_hold, 1);
  EXPECT_EQ(left_work, 1);
  TransitionResult back = helm.request_transition("abort");
  EXPECT_FALSE(back.accepted);
  EXPECT_NE(back.reason.find("not an allowed transition from hold"), std::string::npos);
  // Timeout after 1 s in hold → work (entered at 0.05: leaves at the step with t >= 1.05).
  helm.step(at(1.0));
  EXPECT_EQ(helm.state_name(), "hold");
  helm.step(at(1.05));
  EXPECT_EQ(helm.state_name(), "work");
  EXPECT_EQ(helm.history().back().cause, TransitionCause::timeout);
  EXPECT_EQ(work->activations, 2);
  // The behavior fails 2 s after entering work (t = 3.05) → abort.
  double t = 1.05;
  while (helm.state_name() == "work" && t < 5.0) helm.step(at(t += 0.05));
  EXPECT_EQ(helm.state_name(), "abort");
  EXPECT_NEAR(t, 3.05, 0.051);  // the first step 2 s after entering (clock sums round)
  EXPECT_EQ(helm.history().back().cause, TransitionCause::behavior);
  EXPECT_STREQ(helm.history().back().reason, "fixed: finished");
  EXPECT_EQ(helm.history().size(), 4u);  // start, operator, timeout, behavior
}

TEST(Helm, ConfigReportsEveryViolation) {
  auto a = std::make_shared<Fixed>("a", DofSet{Dof::z}, 1.0);
  HelmConfig c;
  HelmStateConfig s = state("run", "cruise", {{"a", 1, "nowhere"}, {"ghost", 2}});
  s.max_duration_s = 10.0;
  s.hold = {{Dof::x, 1.0}};
  s.transitions = {"elsewhere"};
  c.states = {s};
  c.initial = "start";
  try {
    Helm helm(auv(), c, {a});
    FAIL();
  } catch (const ConfigError& e) {
    std::string all = e.what();
    EXPECT_GE(e.issues().size(), 6u) << all;
    for (const char* path : {"initial", "states.run.mode", "states.run.transitions[0]",
                             "states.run.timeout_state", "states.run.behaviors.a.on_done",
                             "states.run.behaviors.ghost"}) {
      EXPECT_NE(all.find(path), std::string::npos) << path << " in\n" << all;
    }
  }
}

TEST(Helm, SeveralInstancesOfOneTypeAndRealTimeStepAllocatesNothing) {
  const BehaviorRegistry& reg = builtin_registry();
  BehaviorParams p1("behaviors.short"), p2("behaviors.long");
  p1.set("interval_s", ParamValue::of(10.0)).set("duration_s", ParamValue::of(2.0));
  p2.set("interval_s", ParamValue::of(30.0)).set("duration_s", ParamValue::of(5.0));
  auto s1 = reg.create("periodic_surfacing", "short", p1);
  auto s2 = reg.create("periodic_surfacing", "long", p2);
  BehaviorParams pp("behaviors.path");
  pp.set("waypoints", ParamValue::of(std::vector<std::vector<double>>{{20, 0, 3}, {20, 20, 4}}))
      .set("surge_speed_m_s", ParamValue::of(1.0));
  auto path = reg.create("path_following", "path", pp);
  HelmConfig c;
  HelmStateConfig a = state("a", "flight5", {{"short", 10}, {"path", 1}});
  HelmStateConfig b = state("b", "flight5", {{"long", 10}, {"path", 1}});
  a.transitions = {"b"};
  c.states = {a, b};
  c.initial = "a";
  Helm helm(auv(), c, {s1, s2, path});
  Vector12 x = Vector12::Zero();
  x[index(Dof::z)] = 3.0;
  helm.start(x, 0.0);
  int surfacing_a = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 600; ++k) {
      const HelmOutput& o = helm.step(at(k * 0.05, x));
      surfacing_a += o.owner[index(Dof::z)] == 0;
    }
    EXPECT_EQ(counter.count(), 0);
  }
  // 30 s: surfacing in [10, 12) and [22, 24) → 80 cycles at 20 Hz.
  EXPECT_NEAR(surfacing_a, 80, 1);
  ASSERT_TRUE(helm.request_transition("b").accepted);
  int surfacing_b = 0;
  for (int k = 600; k < 1400; ++k) surfacing_b += helm.step(at(k * 0.05, x)).owner[index(Dof::z)] == 1;
  EXPECT_NEAR(surfacing_b, 5 * 20, 1);  // [30, 35) s after entering b (at 30 s)
}

TEST(Helm, ChangesOfOwnerAreContinuousForRateLimitedBehaviors) {
  // A periodic surfacing above a depth behavior: each hand-over of z (both ways) starts the new
  // owner's ramp from the last commanded depth, so no cycle moves z faster than the ramp.
  auto surf = std::make_shared<PeriodicSurfacingBehavior>("surf", 5.0, 5.0, 0.0, 0.0, 0.5);
  auto deep = std::make_shared<DepthBehavior>("deep", 5.0, 0.5, 0.1);
  HelmConfig c;
  c.states = {state("s", "flight5", {{"surf", 10}, {"deep", 1}})};
  c.initial = "s";
  Helm helm(auv(), c, {surf, deep});
  Vector12 x = Vector12::Zero();
  x[index(Dof::z)] = 5.0;
  helm.start(x, 0.0);
  double prev = 5.0, biggest = 0.0, shallowest = 5.0;
  int handovers = 0, last_owner = -9;
  for (int k = 0; k < 600; ++k) {
    const HelmOutput& o = helm.step(at(k * 0.05, x));
    const double z = o.setpoint[index(Dof::z)];
    biggest = std::max(biggest, std::abs(z - prev));
    shallowest = std::min(shallowest, z);
    handovers += (o.owner[index(Dof::z)] != last_owner) && k > 0;
    last_owner = o.owner[index(Dof::z)];
    prev = z;
  }
  EXPECT_GE(handovers, 5);
  EXPECT_LE(biggest, 0.5 * 0.05 + 1e-12);
  EXPECT_NEAR(shallowest, 5.0 - 0.5 * 5.0, 0.03);  // 5 s of surfacing at 0.5 m/s from 5 m
}

TEST(Registry, NamesUnknownMissingAndBadParameters) {
  const BehaviorRegistry& reg = builtin_registry();
  BehaviorParams p("behaviors.dive");
  p.set("depth", ParamValue::of(5.0)).set("rate_max_m_s", ParamValue::of(-1.0));
  try {
    reg.create("depth", "dive", p);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string all = e.what();
    EXPECT_EQ(e.issues().size(), 3u) << all;
    EXPECT_NE(all.find("behaviors.dive.depth_m = (missing): required"), std::string::npos) << all;
    EXPECT_NE(all.find("behaviors.dive.rate_max_m_s = -1: expected a number > 0"), std::string::npos) << all;
    EXPECT_NE(all.find("behaviors.dive.depth = 5: unknown parameter"), std::string::npos) << all;
  }
  BehaviorParams q("behaviors.x");
  try {
    reg.create("warp_drive", "x", q);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("behaviors.x.type = warp_drive: unknown behavior type"),
              std::string::npos);
  }
  for (const char* t : {"altitude", "depth", "hold_position", "path_following", "periodic_surfacing",
                        "sensor_timeout", "setpoint_schedule", "teleoperation", "timer"}) {
    EXPECT_TRUE(reg.contains(t)) << t;
  }
}

}  // namespace
}  // namespace mvp
