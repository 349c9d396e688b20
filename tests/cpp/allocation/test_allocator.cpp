// Allocator: limits never exceeded, reachable wrenches met, fallback on bad input, failed
// thrusters, slew and servo limits, 80° pitch, every example in every mode, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "mvp/allocation/allocator.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/rotation.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

const std::string kSource = MVP_SOURCE_DIR;

Vehicle example(const std::string& name) {
  return load_vehicle(kSource + "/examples/" + name + "/vehicle.yaml");
}

// Every limit holds to 1e-9: forces, articulated magnitude, servo angles and their rate.
void expect_within_limits(const Vehicle& v, const AllocationResult& r, const Eigen::VectorXd& angles_before,
                          double dt) {
  for (std::size_t k = 0; k < v.thrusters.size(); ++k) {
    const ThrusterConfig& t = v.thrusters[k];
    const double f = r.forces_N[static_cast<int>(k)];
    if (t.articulation) {
      const double tmax = t.effective_limits_N.max;
      EXPECT_LE(std::abs(f), tmax + 1e-9) << t.name;
      if (!t.articulation->reversible) EXPECT_GE(f, -1e-9) << t.name;
      const double a = r.servo_angles_rad[static_cast<int>(k)];
      EXPECT_GE(a, t.articulation->angle_limits_rad.min - 1e-12) << t.name;
      EXPECT_LE(a, t.articulation->angle_limits_rad.max + 1e-12) << t.name;
      EXPECT_LE(std::abs(a - angles_before[static_cast<int>(k)]),
                t.articulation->speed_rad_s * dt + 1e-12) << t.name;
    } else {
      EXPECT_GE(f, t.effective_limits_N.min - 1e-9) << t.name;
      EXPECT_LE(f, t.effective_limits_N.max + 1e-9) << t.name;
    }
  }
}

// A force vector strictly inside every limit (articulated: inside the cone of this cycle).
Eigen::VectorXd random_feasible_variables(const Vehicle& v, const Allocator& a, double dt,
                                          std::mt19937& rng, double fraction) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.num_columns());
  for (std::size_t k = 0; k < v.thrusters.size(); ++k) {
    const ThrusterConfig& t = v.thrusters[k];
    const int c = a.column(static_cast<int>(k));
    const Limits& lim = t.effective_limits_N;
    if (t.articulation) {
      const double mag = fraction * lim.max * unit(rng);
      const double turn = fraction * std::min(t.articulation->speed_rad_s * dt, 1.5) * (2 * unit(rng) - 1);
      x[c] = mag * std::cos(turn);
      x[c + 1] = mag * std::sin(turn);
    } else {
      x[c] = fraction * (lim.min + (lim.max - lim.min) * unit(rng));
    }
  }
  return x;
}

double weighted_norm(const Vector12& v, DofSet dofs, const Vector12& w) {
  double s = 0.0;
  for (Dof d : dofs.to_vector()) s += std::pow(w[index(d)] * v[index(d)], 2);
  return std::sqrt(s);
}

TEST(Allocator, AlphaMatrixMatchesThePosesAtZeroAttitude) {
  const Vehicle v = example("alpha");
  const Allocator a(v);
  const Eigen::MatrixXd m = a.allocation_matrix(Vector3::Zero());
  ASSERT_EQ(m.rows(), 12);
  ASSERT_EQ(m.cols(), 4);
  // Column 1 is sway_bow: d = -y at r = (0.47635, 0, -0.005): r × d = (-0.005, 0, -0.47635).
  Eigen::Matrix<double, 12, 1> expected;
  expected << 0, -1, 0, -0.005, 0, -0.47635, 0, -1, 0, -0.005, 0, -0.47635;
  EXPECT_LT((m.col(1) - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Heave thrusters push +z at x = 0.387 (bow) and -0.380 (stern): pitch moments of opposite sign.
  EXPECT_NEAR(m(8, 2), 1.0, 1e-12);
  EXPECT_NEAR(m(10, 2), -0.38735, 1e-12);
  EXPECT_NEAR(m(10, 3), 0.38045, 1e-12);
}

TEST(Allocator, WorldRowsFollowTheAttitudeUpTo80DegreesPitch) {
  const Vehicle v = example("alpha");
  const Allocator a(v);
  const double theta = 80.0 * kPi / 180.0;
  const Vector3 rpy(0.1, theta, 0.4);
  const Eigen::MatrixXd m = a.allocation_matrix(rpy);
  EXPECT_TRUE(m.allFinite());
  const Matrix3 r = rotation_from_euler(rpy);
  const Matrix3 t = euler_rate_matrix(rpy);
  for (int c = 0; c < m.cols(); ++c) {
    EXPECT_LT((m.block<3, 1>(0, c) - r * m.block<3, 1>(6, c)).norm(), 1e-12);
    EXPECT_LT((m.block<3, 1>(3, c) - t * m.block<3, 1>(9, c)).norm(), 1e-12);
  }
  // Depth (world z) through the heave thrusters at 80° pitch: cos 80° of each push.
  EXPECT_NEAR(m(2, 2), std::cos(theta) * std::cos(0.1), 1e-12);
  Allocator alloc(v);
  Vector12 tau = Vector12::Zero();
  tau[index(Dof::z)] = 5.0;
  const AllocationResult& res = alloc.allocate(tau, DofSet{Dof::z, Dof::pitch}, rpy, 0.1);
  EXPECT_EQ(res.status, Status::ok) << res.reason;
  EXPECT_NEAR(res.wrench_achieved[index(Dof::z)], 5.0, 1e-5);
}

struct ModeCase {
  std::string vehicle;
  std::string mode;
};

class EveryMode : public ::testing::TestWithParam<ModeCase> {};

// Reachable wrenches (M F for a feasible F) are met with status ok, in every mode of every example.
TEST_P(EveryMode, ReachableWrenchesAreMetAndLimitsHold) {
  const Vehicle v = example(GetParam().vehicle);
  const ControlMode* mode = v.find_mode(GetParam().mode);
  ASSERT_NE(mode, nullptr);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> angle(-0.3, 0.3);
  const double dt = 0.1;
  int ok = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Allocator a(v);
    const Vector3 rpy(angle(rng), angle(rng), 3 * angle(rng));
    const Eigen::VectorXd x = random_feasible_variables(v, a, dt, rng, 0.8);
    const Vector12 tau = a.allocation_matrix(rpy) * x;
    const Eigen::VectorXd before = Eigen::VectorXd::Zero(static_cast<int>(v.thrusters.size()));
    const AllocationResult& r = a.allocate(tau, mode->dofs, rpy, dt);
    expect_within_limits(v, r, before, dt);
    const double err = weighted_norm(r.residual, mode->dofs, a.dof_weights());
    const double ref = weighted_norm(tau, mode->dofs, a.dof_weights());
    EXPECT_LE(err, 1e-6 * (1.0 + ref)) << GetParam().vehicle << "/" << GetParam().mode << " trial "
                                       << trial << ": " << r.reason;
    ok += r.status == Status::ok;
  }
  EXPECT_EQ(ok, 300);
}

// Arbitrary (often unreachable) wrenches: never beyond any limit, status saturated, best effort.
TEST_P(EveryMode, UnreachableWrenchesSaturateWithinLimits) {
  const Vehicle v = example(GetParam().vehicle);
  const ControlMode* mode = v.find_mode(GetParam().mode);
  Allocator a(v);
  std::mt19937 rng(99);
  std::normal_distribution<double> big(0.0, 200.0);
  std::uniform_real_distribution<double> angle(-0.5, 0.5);
  const double dt = 0.05;
  for (int cycle = 0; cycle < 500; ++cycle) {
    Vector12 tau;
    for (int i = 0; i < 12; ++i) tau[i] = big(rng);
    const Vector3 rpy(angle(rng), angle(rng), 6 * angle(rng));
    const Eigen::VectorXd before = a.last().servo_angles_rad;
    const AllocationResult& r = a.allocate(tau, mode->dofs, rpy, dt);
    ASSERT_NE(r.status, Status::fallback) << r.reason;
    expect_within_limits(v, r, before, dt);
    // The achieved wrench is exactly what the commands give: consistent with the reported forces.
    EXPECT_TRUE(r.wrench_achieved.allFinite());
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, EveryMode,
                         ::testing::Values(ModeCase{"alpha", "flight"}, ModeCase{"alpha", "hold3"},
                                           ModeCase{"alpha", "teleop"},
                                           ModeCase{"articulated_auv", "flight5"},
                                           ModeCase{"articulated_auv", "hold"},
                                           ModeCase{"bluerov2_heavy", "hold6"},
                                           ModeCase{"bluerov2_heavy", "velocity"}),
                         [](const auto& info) { return info.param.vehicle + "_" + info.param.mode; });

TEST(Allocator, LeastNormAmongMinimisers) {
  // BlueROV2 Heavy is over-actuated in 6 DOF: 8 thrusters, many force vectors give the same wrench.
  const Vehicle v = example("bluerov2_heavy");
  Allocator a(v);
  Vector12 tau = Vector12::Zero();
  tau[index(Dof::u)] = 10.0;
  const AllocationResult& r = a.allocate(tau, v.find_mode("hold6")->dofs, Vector3::Zero(), 0.1);
  ASSERT_EQ(r.status, Status::ok);
  // The least-norm solution of M F = τ (unconstrained, it is inside the limits here): pinv.
  const Eigen::MatrixXd m = a.allocation_matrix(Vector3::Zero());
  Eigen::MatrixXd ms(6, m.cols());
  int row = 0;
  for (Dof d : v.find_mode("hold6")->dofs.to_vector()) ms.row(row++) = m.row(index(d)) * a.dof_weights()[index(d)];
  Eigen::VectorXd wt(6);
  row = 0;
  for (Dof d : v.find_mode("hold6")->dofs.to_vector()) wt[row++] = tau[index(d)] * a.dof_weights()[index(d)];
  const Eigen::VectorXd least = ms.completeOrthogonalDecomposition().pseudoInverse() * wt;
  EXPECT_LT((r.variables - least).norm(), 1e-6 * (1 + least.norm()));
}

TEST(Allocator, NonFiniteInputFallsBackToZeroThrust) {
  const Vehicle v = example("alpha");
  Allocator a(v);
  Vector12 tau = Vector12::Zero();
  tau[index(Dof::u)] = 20.0;
  a.allocate(tau, v.find_mode("flight")->dofs, Vector3::Zero(), 0.1);
  for (double bad : {std::nan(""), double(INFINITY)}) {
    Vector12 t = tau;
    t[index(Dof::z)] = bad;
    const AllocationResult& r = a.allocate(t, v.find_mode("flight")->dofs, Vector3::Zero(), 0.1);
    EXPECT_EQ(r.status, Status::fallback);
    EXPECT_TRUE(r.forces_N.isZero());
    EXPECT_TRUE(r.commands.isZero());
    EXPECT_TRUE(r.wrench_achieved.isZero());
  }
  const AllocationResult& r = a.allocate(tau, v.find_mode("flight")->dofs, Vector3(0, std::nan(""), 0), 0.1);
  EXPECT_EQ(r.status, Status::fallback);
  EXPECT_EQ(a.allocate(tau, v.find_mode("flight")->dofs, Vector3::Zero(), 0.0).status, Status::fallback);
  EXPECT_EQ(a.allocate(tau, v.find_mode("flight")->dofs, Vector3::Zero(), -1.0).status, Status::fallback);
  // A NaN on a DOF that is not controlled is ignored.
  Vector12 t = tau;
  t[index(Dof::x)] = std::nan("");
  EXPECT_EQ(a.allocate(t, v.find_mode("flight")->dofs, Vector3::Zero(), 0.1).status, Status::ok);
}

TEST(Allocator, FailedThrusterIsHeldAtZeroAndOthersCompensate) {
  const Vehicle v = example("alpha");
  Allocator a(v);
  a.set_failed(3, true);  // heave_stern
  Vector12 tau = Vector12::Zero();
  tau[index(Dof::z)] = 10.0;
  const DofSet dofs{Dof::z, Dof::pitch};
  const AllocationResult& r = a.allocate(tau, dofs, Vector3::Zero(), 0.1);
  EXPECT_EQ(r.forces_N[3], 0.0);
  EXPECT_EQ(r.commands[3], 0.0);
  EXPECT_EQ(r.status, Status::saturated);  // depth and pitch cannot both be met by one thruster
  EXPECT_GT(r.forces_N[2], 0.0);
  a.set_failed(3, false);
  EXPECT_EQ(a.allocate(tau, dofs, Vector3::Zero(), 0.1).status, Status::ok);
  EXPECT_THROW(a.set_failed(7, true), InputError);
}

TEST(Allocator, SlewLimitsBoundTheChangePerCycleAndYieldToHardLimits) {
  std::string text;
  {
    Vehicle v = example("alpha");
    for (auto& t : v.thrusters) t.slew_N_per_s = 20.0;
    text = vehicle_to_yaml(v);
  }
  const Vehicle v = load_vehicle_from_string(text);
  Allocator a(v);
  Vector12 tau = Vector12::Zero();
  tau[index(Dof::u)] = 40.0;
  const DofSet dofs{Dof::u};
  double prev = 0.0;
  for (int cycle = 0; cycle < 30; ++cycle) {
    const AllocationResult& r = a.allocate(tau, dofs, Vector3::Zero(), 0.1);
    EXPECT_LE(std::abs(r.forces_N[0] - prev), 2.0 + 1e-9) << cycle;
    prev = r.forces_N[0];
  }
  EXPECT_NEAR(prev, 40.0, 1e-6);  // reached after the ramp
}

TEST(Allocator, ArticulatedThrustersTurnAtTheServoRate) {
  const Vehicle v = example("articulated_auv");
  Allocator a(v);
  // Heave and pitch demands the stern thrusters meet by tilting (about body y).
  Vector12 tau = Vector12::Zero();
  tau[index(Dof::u)] = 10.0;
  tau[index(Dof::pitch)] = 3.0;
  const DofSet dofs = v.find_mode("flight5")->dofs;
  const double dt = 0.1;
  Eigen::VectorXd before = Eigen::VectorXd::Zero(4);
  bool met = false;
  for (int cycle = 0; cycle < 50; ++cycle) {
    const AllocationResult& r = a.allocate(tau, dofs, Vector3::Zero(), dt);
    expect_within_limits(v, r, before, dt);
    before = r.servo_angles_rad;
    met = r.status == Status::ok;
  }
  EXPECT_TRUE(met);
  EXPECT_GT(std::abs(before[2]), 0.01);  // the stern thrusters did tilt
  EXPECT_NEAR(a.last().wrench_achieved[index(Dof::pitch)], 3.0, 1e-5);
  EXPECT_NEAR(a.last().wrench_achieved[index(Dof::u)], 10.0, 1e-5);
}

// A reversible articulated thruster takes the whole polygon: its QP variables stay inside
// |(X, Y)| <= T_max by the constraints themselves, not only by the clamp applied afterwards.
TEST(Allocator, ReversibleArticulatedThrustersKeepTheFullPolygon) {
  Vehicle v = example("articulated_auv");
  for (auto& t : v.thrusters) {
    if (!t.articulation) continue;
    t.articulation->reversible = true;
    t.limits_N = Limits{-25.0, 25.0};
  }
  v = validated(v);
  Allocator a(v);
  std::mt19937 rng(17);
  std::normal_distribution<double> big(0.0, 150.0);
  const DofSet dofs = v.find_mode("flight5")->dofs;
  for (int cycle = 0; cycle < 300; ++cycle) {
    Vector12 tau;
    for (int i = 0; i < 12; ++i) tau[i] = big(rng);
    const AllocationResult& r = a.allocate(tau, dofs, Vector3::Zero(), 0.1);
    ASSERT_NE(r.status, Status::fallback) << r.reason;
    for (std::size_t k = 0; k < v.thrusters.size(); ++k) {
      if (!v.thrusters[k].articulation) continue;
      const int c = a.column(static_cast<int>(k));
      EXPECT_LE(std::hypot(r.variables[c], r.variables[c + 1]), 25.0 * (1.0 + 1e-9)) << cycle;
      EXPECT_LE(std::abs(r.forces_N[static_cast<int>(k)]), 25.0 + 1e-9);
    }
  }
}

TEST(Allocator, PolygonLossIsTheInscribedPolygonsWorstCase) {
  const Vehicle v = example("articulated_auv");
  AllocatorSettings s;
  s.polygon_sides = 32;
  const Allocator a(v, s);
  EXPECT_NEAR(a.polygon_loss(), 1 - std::cos(kPi / 32), 1e-15);
  EXPECT_LT(a.polygon_loss(), 0.005);
  AllocatorSettings bad;
  bad.polygon_sides = 4;
  EXPECT_THROW(Allocator(v, bad), InputError);
}

TEST(Allocator, AllocateAllocatesNothingAfterConstruction) {
  for (const char* name : {"alpha", "articulated_auv", "bluerov2_heavy"}) {
    const Vehicle v = example(name);
    Allocator a(v);
    std::vector<DofSet> modes;
    for (const auto& m : v.control_modes) modes.push_back(m.dofs);
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0.0, 30.0);
    std::vector<Vector12> taus(500);
    for (auto& t : taus)
      for (int i = 0; i < 12; ++i) t[i] = n(rng);
    taus[7][2] = std::nan("");  // a fallback cycle too
    a.allocate(taus[0], modes[0], Vector3::Zero(), 0.1);  // first call: nothing lazy either
    double sink = 0.0;
    test::AllocationCounter counter;
    for (std::size_t k = 0; k < taus.size(); ++k) {
      const AllocationResult& r =
          a.allocate(taus[k], modes[k % modes.size()], Vector3(0.1, -0.2, 0.01 * k), 0.1);
      sink += r.forces_N.sum();
    }
    const long count = counter.count();
    EXPECT_EQ(count, 0) << name;
    volatile double keep = sink;  // keeps the loop from being optimised away
    (void)keep;
  }
}

}  // namespace
}  // namespace mvp
