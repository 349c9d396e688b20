// PID auto-tuning objective (mvp/tuning/autotune.hpp): bad input, the corners, SIMC and the figures
// of the closed loop against the control_figures bounds.
#ifdef MVP_HAVE_AUTOTUNE
#include <gtest/gtest.h>

#include <functional>

#include <cmath>
#include <string>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/error.hpp"
#include "mvp/tuning/autotune.hpp"

namespace mvp {
namespace {

Vehicle example(const std::string& name) {
  return load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/" + name + "/vehicle.yaml");
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(Autotune, UnknownModeAndStepOutsideTheModeAreInputErrors) {
  const Vehicle v = example("bluerov2_heavy");
  TuningOptions o;
  o.mode = "flight";
  const std::string m = message_of([&] { TuningObjective obj(v, o); });
  EXPECT_NE(m.find("mode = flight: expected a control mode of vehicle"), std::string::npos) << m;
  EXPECT_NE(m.find("hold6, velocity"), std::string::npos) << m;
  o.mode = "velocity";
  TuningStep s;
  s.dof = Dof::x;
  o.steps = {s};
  const std::string m2 = message_of([&] { TuningObjective obj(v, o); });
  EXPECT_NE(m2.find("steps[0].dof = x: expected a DOF of mode velocity"), std::string::npos) << m2;
  o.steps.clear();
  o.threads = 0;
  EXPECT_NE(message_of([&] { TuningObjective obj(v, o); }).find("threads = 0"), std::string::npos);
}

TEST(Autotune, CornersMoveInertiaAndDampingOfTheModeDofsOnly) {
  const Vehicle v = example("bluerov2_heavy");
  ModelSpread s;
  DofSet dofs{Dof::u, Dof::r};
  const Vehicle c1 = corner_vehicle(v, dofs, s, 1);  // M+ D-
  const double m_u = v.body.mass_kg + v.hydrodynamics.added_mass(0, 0);
  EXPECT_NEAR(c1.body.mass_kg + c1.hydrodynamics.added_mass(0, 0), 1.2 * m_u, 1e-9 * m_u);
  EXPECT_NEAR(c1.hydrodynamics.quadratic_damping(0, 0), 0.8 * v.hydrodynamics.quadratic_damping(0, 0), 1e-12);
  EXPECT_NEAR(c1.hydrodynamics.linear_damping(5, 5), 0.8 * v.hydrodynamics.linear_damping(5, 5), 1e-12);
  EXPECT_EQ(c1.hydrodynamics.added_mass(1, 1), v.hydrodynamics.added_mass(1, 1));  // v untouched
  const Vehicle c2 = corner_vehicle(v, dofs, s, 2);  // M- D+
  EXPECT_NEAR(c2.body.mass_kg + c2.hydrodynamics.added_mass(0, 0), 0.8 * m_u, 1e-9 * m_u);
  EXPECT_NEAR(c2.hydrodynamics.quadratic_damping(0, 0), 1.2 * v.hydrodynamics.quadratic_damping(0, 0), 1e-12);
}

TEST(Autotune, SimcGainsArePositiveAndKeepTheKickWithinHalfTheReach) {
  const Vehicle v = example("bluerov2_heavy");
  const auto steps = default_tuning_steps(v, "hold6", 10.0);
  ASSERT_EQ(steps.size(), 6u);
  const ControlMode g = simc_gains(v, "hold6", steps);
  const Vector12 reach = available_wrench(v, "hold6");
  for (const auto& s : steps) {
    const PidGains& k = g.gain(s.dof);
    EXPECT_GT(k.p, 0.0) << to_string(s.dof);
    EXPECT_GT(k.i, 0.0) << to_string(s.dof);
    EXPECT_GT(k.d, 0.0) << to_string(s.dof);
    EXPECT_LE(k.p * std::abs(s.step), 0.5 * reach[index(s.dof)] * (1 + 1e-9)) << to_string(s.dof);
  }
  // A velocity mode gets PI on its velocity DOFs.
  const ControlMode gv = simc_gains(v, "velocity", default_tuning_steps(v, "velocity", 10.0));
  EXPECT_GT(gv.gain(Dof::u).p, 0.0);
  EXPECT_EQ(gv.gain(Dof::u).d, 0.0);
}

TEST(Autotune, TheConfigGainsOfBlueRovVelocityMeetTheirBoundsOnTheModel) {
  // docs/control_figures.md: BlueROV2's velocity steps settle in <= 10 s with no overshoot.
  const Vehicle v = example("bluerov2_heavy");
  TuningOptions o;
  o.mode = "velocity";
  o.settle_s = 10.0;
  o.corners = false;
  TuningObjective obj(v, o);
  const TuningEvaluation e = obj.evaluate(*v.find_mode("velocity"));
  ASSERT_EQ(e.runs.size(), 7u);  // 6 steps + the current
  for (const auto& f : e.runs) {
    if (f.disturbance) continue;
    EXPECT_TRUE(f.met) << f.name << ": overshoot " << f.overshoot_percent << " %, settling "
                       << f.settling_time_s << " s, sse " << f.steady_state_error;
    EXPECT_GT(f.itae, 0.0);
  }
  EXPECT_EQ(e.constraints.size(), 3 * 6 + 1 + 6);  // per step 3 bounds, held, per step the ITAE ratio
  EXPECT_LE(e.constraints.maxCoeff(), 0.0);
  for (int r = 0; r < 6; ++r) EXPECT_EQ(e.constraints[19 + r], -1.0);  // no reference yet
  // Gains cut to a tenth: the steps are slower, ITAE grows and a settling bound is missed.
  ControlMode weak = *v.find_mode("velocity");
  for (Dof d : weak.dofs.to_vector()) {
    auto& g = weak.gains[static_cast<std::size_t>(index(d))];
    g.p *= 0.1;
    g.i *= 0.01;
  }
  const TuningEvaluation w = obj.evaluate(weak);
  EXPECT_FALSE(w.met);
  EXPECT_GT(w.max_violation, 0.0);
  EXPECT_GT(w.objective, e.objective);
}

TEST(Autotune, TheItaeConstraintHoldsEveryStepToTheReferenceAndEachRunIsFlownOnce) {
  const Vehicle v = example("bluerov2_heavy");
  TuningOptions o;
  o.mode = "velocity";
  o.settle_s = 10.0;
  o.corners = false;
  TuningObjective obj(v, o);
  const ControlMode& config = *v.find_mode("velocity");
  const TuningEvaluation e = obj.evaluate(config);
  EXPECT_EQ(obj.runs_flown(), 7);
  obj.set_reference(e);
  // Judged against itself: ITAE / (1.1 · ITAE) − 1 on every step, the runs taken from the memo.
  const TuningEvaluation same = obj.evaluate(config);
  EXPECT_EQ(obj.runs_flown(), 7);
  EXPECT_EQ(obj.runs_reused(), 7);
  for (int r = 0; r < 6; ++r) EXPECT_NEAR(same.constraints[19 + r], 1.0 / 1.1 - 1.0, 1e-12) << r;
  EXPECT_EQ(same.objective, e.objective);
  EXPECT_LE(same.max_violation, 0.0);
  // Surge's p and i halved: its step is slower, only its ratio is violated (within the bounds still).
  ControlMode slow = config;
  auto& gu = slow.gains[static_cast<std::size_t>(index(Dof::u))];
  gu.p *= 0.5;
  gu.i *= 0.5;
  const TuningEvaluation s = obj.evaluate(slow);
  EXPECT_EQ(obj.runs_flown(), 14);
  const int u = 2;  // steps in the mode's order: roll pitch u v w r
  const double ratio = s.runs[static_cast<std::size_t>(u)].itae / e.runs[static_cast<std::size_t>(u)].itae;
  EXPECT_GT(ratio, 1.3);
  EXPECT_NEAR(s.constraints[19 + u], ratio / 1.1 - 1.0, 1e-12);
  EXPECT_GT(s.max_violation, 0.0);
  // With itae_ratio 0 there is no such constraint.
  o.itae_ratio = 0.0;
  TuningObjective off(v, o);
  off.set_reference(e);
  EXPECT_EQ(off.evaluate(slow).constraints[19 + u], -1.0);
  o.itae_ratio = -1.0;
  EXPECT_NE(message_of([&] { TuningObjective bad(v, o); }).find("itae_ratio = -1: must be >= 0"), std::string::npos);
}

}  // namespace
}  // namespace mvp
#endif
