// The Ipopt reference for articulated allocation (mvp/reference/articulated_reference.hpp): a known
// answer (one reversible thruster that must turn 90° at its servo rate), limits held exactly, and the
// reference never worse than the real-time convex Allocator on the articulated AUV's manoeuvres.
#include "mvp/reference/articulated_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/error.hpp"

namespace mvp {
namespace {

const std::string kSource = MVP_SOURCE_DIR;

Vehicle articulated_auv() { return load_vehicle(kSource + "/examples/articulated_auv/vehicle.yaml"); }

// One articulated thruster of the articulated AUV alone, on the body x axis, turning about body y
// (thrust (cos α, 0, −sin α)), servo 1 rad/s, travel ±π, T_max = 25 N.
Vehicle lone_thruster(bool reversible) {
  const Vehicle auv = articulated_auv();
  Vehicle v;
  v.name = "lone";
  ThrusterConfig t = auv.thrusters.at(2);
  t.pose.position_m = Vector3(-0.6, 0.0, 0.0);
  t.articulation->reversible = reversible;
  t.articulation->angle_limits_rad = Limits{-kPi, kPi};
  v.thrusters.push_back(t);
  return v;
}

DofSet flight5(const Vehicle& v) { return v.find_mode("flight5")->dofs; }

TEST(ArticulatedReference, LoneReversibleThrusterTurnsNinetyDegreesAtItsServoRate) {
  // τ* = 10 N along body w, nothing along u: reachable only at α = ∓π/2 (F = ±10 N). At 1 rad/s and
  // δt = 0.1 s the servo gets there in ceil((π/2) / 0.1) = 16 cycles; until then the best error at
  // angle α is 10 |cos α|, so turning at full rate is optimal in every cycle of every window.
  const Vehicle v = lone_thruster(true);
  const DofSet dofs{Dof::u, Dof::w};
  const int cycles = 24;
  Eigen::MatrixXd tau = Eigen::MatrixXd::Zero(cycles, kNumDofs);
  tau.col(index(Dof::w)).setConstant(10.0);
  const Eigen::MatrixXd attitude = Eigen::MatrixXd::Zero(1, 3);
  ReferenceSettings s;
  s.horizon = 4;
  ArticulatedReference ref(v, s);
  const AllocationRun run = ref.run(tau, dofs, attitude, 0.1);
  const int predicted = static_cast<int>(std::ceil((kPi / 2) / 0.1));  // 16
  ASSERT_EQ(predicted, 16);
  for (int t = 0; t < cycles; ++t) {
    const double angle = std::min(0.1 * (t + 1), kPi / 2);
    EXPECT_NEAR(run.weighted_error[t], 10.0 * std::abs(std::cos(angle)), 1e-6) << "cycle " << t;
    EXPECT_NEAR(std::abs(run.servo_angles_rad(t, 0)), angle, 1e-6) << "cycle " << t;
  }
  EXPECT_GT(run.weighted_error[predicted - 2], 1e-3);  // not yet there one cycle early
  EXPECT_LT(run.weighted_error[predicted - 1], 1e-6);  // reached within the predicted cycles
  EXPECT_LE(run.max_rate_violation, 1e-6);
  EXPECT_LE(run.max_force_violation, 1e-6);
  EXPECT_EQ(run.unsolved_windows, 0);

  // The convex Allocator with the same (reversible) thruster: its reversible relaxation cannot
  // start turning from X = 0, so it is never better.
  const AllocationRun convex = run_convex(v, tau, dofs, attitude, 0.1);
  EXPECT_GE(convex.rms_error, run.rms_error - 1e-9);
}

TEST(ArticulatedReference, OneWindowMatchesTheFullRateTurn) {
  const Vehicle v = lone_thruster(false);
  const DofSet dofs{Dof::u, Dof::w};
  Eigen::MatrixXd tau = Eigen::MatrixXd::Zero(5, kNumDofs);
  tau.col(index(Dof::w)).setConstant(10.0);
  ArticulatedReference ref(v, ReferenceSettings{3, ReferenceThrust::forward_only});
  const ReferencePlan plan =
      ref.solve_window(tau, dofs, Eigen::MatrixXd::Zero(1, 3), 0.1, Eigen::VectorXd::Zero(1));
  ASSERT_EQ(plan.forces_N.rows(), 5);
  for (int t = 0; t < 5; ++t) {
    // Forward thrust only: the thruster must tilt down (α < 0), at full rate.
    EXPECT_NEAR(plan.servo_angles_rad(t, 0), -0.1 * (t + 1), 1e-6);
    EXPECT_NEAR(plan.weighted_error[t], 10.0 * std::cos(0.1 * (t + 1)), 1e-6);
    EXPECT_GE(plan.forces_N(t, 0), -1e-9);
  }
  EXPECT_TRUE(plan.solved);
}

TEST(ArticulatedReference, NeverWorseThanTheConvexAllocatorAndWithinLimits) {
  const Vehicle v = articulated_auv();
  const double dt = 0.1;
  ReferenceSettings s;
  s.horizon = 3;
  const std::vector<ComparisonRow> rows =
      compare_articulated(v, flight5(v), articulated_auv_manoeuvres(20, dt), dt, s);
  ASSERT_EQ(rows.size(), 7u);
  for (const ComparisonRow& r : rows) {
    SCOPED_TRACE(r.manoeuvre);
    const double slack = 1e-6 * (1.0 + r.demand_rms);
    EXPECT_LE(r.reference.rms_error, r.convex.rms_error + slack);
    EXPECT_LE(r.reference_forward.rms_error, r.convex.rms_error + slack);
    EXPECT_LE(r.reference.rms_error, r.reference_forward.rms_error + slack);
    for (const AllocationRun* run : {&r.convex, &r.reference, &r.reference_forward}) {
      EXPECT_LE(run->max_rate_violation, 1e-6);
      EXPECT_LE(run->max_angle_violation, 1e-6);
      EXPECT_LE(run->max_force_violation, 1e-6);
    }
    EXPECT_EQ(r.reference.unsolved_windows, 0);
    EXPECT_EQ(r.reference_forward.unsolved_windows, 0);
    // Forward-only reference: F ≥ 0 on the articulated thrusters (columns 2, 3).
    EXPECT_GE(r.reference_forward.forces_N.rightCols(2).minCoeff(), -1e-9);
  }
  // Backing up needs reverse thrust: only the reversible reference gets it.
  const ComparisonRow& back = rows.back();
  ASSERT_EQ(back.manoeuvre, "surge_reversal");
  EXPECT_LT(back.reference.rms_error, 0.5 * back.convex.rms_error);
}

TEST(ArticulatedReference, SetupAndInputErrorsThrow) {
  const Vehicle v = articulated_auv();
  ReferenceSettings bad;
  bad.horizon = 0;
  EXPECT_THROW(ArticulatedReference(v, bad), InputError);
  EXPECT_THROW(ArticulatedReference(Vehicle{}), InputError);
  ArticulatedReference ref(v);
  const DofSet dofs = flight5(v);
  EXPECT_THROW(ref.run(Eigen::MatrixXd::Zero(3, 11), dofs, Eigen::MatrixXd::Zero(1, 3), 0.1), InputError);
  EXPECT_THROW(ref.run(Eigen::MatrixXd::Zero(3, 12), dofs, Eigen::MatrixXd::Zero(2, 3), 0.1), InputError);
  EXPECT_THROW(ref.run(Eigen::MatrixXd::Zero(3, 12), dofs, Eigen::MatrixXd::Zero(1, 3), 0.0), InputError);
  EXPECT_THROW(ref.run(Eigen::MatrixXd::Zero(3, 12), DofSet{}, Eigen::MatrixXd::Zero(1, 3), 0.1), InputError);
  EXPECT_THROW(ref.run(Eigen::MatrixXd::Zero(3, 12), dofs, Eigen::MatrixXd::Zero(1, 3), 0.1,
                       Eigen::VectorXd::Zero(3)),
               InputError);
  Eigen::MatrixXd nan_tau = Eigen::MatrixXd::Zero(3, 12);
  nan_tau(1, index(Dof::u)) = std::nan("");
  EXPECT_THROW(ref.run(nan_tau, dofs, Eigen::MatrixXd::Zero(1, 3), 0.1), InputError);
  EXPECT_THROW(articulated_auv_manoeuvres(1), InputError);
  EXPECT_THROW(reference_thrust_from_string("backwards"), InputError);
  EXPECT_EQ(reference_thrust_from_string("forward_only"), ReferenceThrust::forward_only);
}

}  // namespace
}  // namespace mvp
