// Constant-velocity Kalman filter: consistency (NIS and NEES over many seeded runs of
// the filter's own model), convergence, gating with counted rejections, bad input, time order,
// covariance kept symmetric positive definite, no allocation.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "mvp/core/error.hpp"
#include "mvp/navigation/constant_velocity.hpp"
#include "mvp/simulation/random.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

// One run of the filter's own model: truth from the exact discretisation, fixes with noise σ.
struct RunStats {
  double mean_nis = 0.0;
  double mean_nees = 0.0;
  double final_velocity_error = 0.0;
};

RunStats run(std::uint64_t seed, double q, double sigma, int steps, double dt) {
  Random rng(seed);
  ConstantVelocitySettings s;
  s.acceleration_noise_m2_s3 = q;
  s.gating = false;
  ConstantVelocityFilter f(s);
  // Per-axis Q(dt) = q [dt³/3 dt²/2; dt²/2 dt], sampled through its Cholesky factor.
  Eigen::Matrix2d q2;
  q2 << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
  const Eigen::Matrix2d l = Eigen::LLT<Eigen::Matrix2d>(q * q2).matrixL();
  Vector3 p(rng.normal() * 10.0, rng.normal() * 10.0, 0.0), v(rng.normal(), rng.normal(), 0.0);
  const Matrix3 r = sigma * sigma * Matrix3::Identity();
  RunStats out;
  int n_nis = 0, n_nees = 0;
  for (int k = 0; k < steps; ++k) {
    if (k > 0) {
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d w = l * Eigen::Vector2d(rng.normal(), rng.normal());
        p[i] += dt * v[i] + w[0];
        v[i] += w[1];
      }
    }
    const Vector3 z = p + sigma * Vector3(rng.normal(), rng.normal(), rng.normal());
    const ConstantVelocityUpdate u = f.update(k * dt, z, r);
    EXPECT_EQ(u.status, Status::ok);
    if (k >= 20) {  // past the start-up transient of the v = 0 initialisation
      out.mean_nis += u.nis;
      ++n_nis;
      ConstantVelocityFilter::Vector6d e;
      e << f.position() - p, f.velocity() - v;
      out.mean_nees += e.dot(f.covariance().ldlt().solve(e));
      ++n_nees;
    }
  }
  out.mean_nis /= n_nis;
  out.mean_nees /= n_nees;
  out.final_velocity_error = (f.velocity() - v).norm();
  return out;
}

TEST(ConstantVelocityFilter, ConsistentOverManySeededRuns) {
  // 100 runs × 180 fixes: E[NIS] = 3 (3 dof), E[NEES] = 6 (6 states). With 18 000 samples the means'
  // own spread is ≈ √(2·3/18000) = 0.018 and √(2·6/18000) = 0.026 (ignoring correlation): ±0.15 and
  // ±0.3 are wide enough for the time correlation of NEES and still fail for a 10 % mis-scaled P.
  double nis = 0.0, nees = 0.0;
  const int runs = 100;
  for (int s = 0; s < runs; ++s) {
    const RunStats r = run(100 + s, 0.02, 0.5, 200, 0.25);
    nis += r.mean_nis / runs;
    nees += r.mean_nees / runs;
  }
  EXPECT_NEAR(nis, 3.0, 0.15);
  EXPECT_NEAR(nees, 6.0, 0.3);
}

TEST(ConstantVelocityFilter, EstimatesAConstantVelocity) {
  ConstantVelocitySettings s;
  s.acceleration_noise_m2_s3 = 1e-4;  // nearly a constant velocity, which the truth is
  ConstantVelocityFilter f(s);
  Random rng(7);
  const Vector3 v(0.4, -0.3, 0.05);
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.25 * k;
    const Vector3 z = v * t + 0.3 * Vector3(rng.normal(), rng.normal(), rng.normal());
    f.update(t, z, 0.09 * Matrix3::Identity());
  }
  EXPECT_LT((f.velocity() - v).norm(), 0.05);
  EXPECT_LT((f.position() - v * 100.0).norm(), 0.3);
  EXPECT_EQ(f.fused() + f.rejected(), 401);
  EXPECT_LE(f.rejected(), 3);  // a 0.999 gate rejects 0.1 % of good fixes: 0.4 expected here
}

TEST(ConstantVelocityFilter, GatesOutliersAndCountsThem) {
  ConstantVelocityFilter f;
  const Matrix3 r = 0.25 * Matrix3::Identity();
  for (int k = 0; k < 40; ++k) f.update(0.25 * k, Vector3::Zero(), r);
  const Vector3 before = f.position();
  const ConstantVelocityUpdate u = f.update(10.0, Vector3(8.0, 0.0, 0.0), r);  // ≈ 15σ away
  EXPECT_EQ(u.status, Status::rejected);
  EXPECT_STREQ(u.reason, "outside the gate");
  EXPECT_GT(u.nis, f.gate_threshold());
  EXPECT_NEAR(f.gate_threshold(), 16.266236, 1e-5);
  EXPECT_EQ((f.position() - before).norm(), 0.0);
  EXPECT_EQ(f.rejected(), 1);
  // A fix within the gate is fused.
  EXPECT_EQ(f.update(10.25, Vector3(0.5, 0.0, 0.0), r).status, Status::ok);
  // Without gating the outlier is fused.
  ConstantVelocitySettings s;
  s.gating = false;
  ConstantVelocityFilter g(s);
  for (int k = 0; k < 40; ++k) g.update(0.25 * k, Vector3::Zero(), r);
  EXPECT_EQ(g.update(10.0, Vector3(8.0, 0.0, 0.0), r).status, Status::ok);
  EXPECT_GT(g.position().x(), 0.5);
}

TEST(ConstantVelocityFilter, RejectsBadInputAndLateFixesCovarianceStaysSpd) {
  ConstantVelocityFilter f;
  const Matrix3 r = Matrix3::Identity();
  EXPECT_EQ(f.update(0.0, Vector3(std::nan(""), 0.0, 0.0), r).status, Status::rejected);
  EXPECT_FALSE(f.initialized());
  Matrix3 bad = Matrix3::Identity();
  bad(2, 2) = -1.0;
  EXPECT_STREQ(f.update(0.0, Vector3::Zero(), bad).reason, "covariance not symmetric positive definite");
  Matrix3 asym = Matrix3::Identity();
  asym(0, 1) = 0.5;
  EXPECT_EQ(f.update(0.0, Vector3::Zero(), asym).status, Status::rejected);
  EXPECT_STREQ(f.update(1.0, Vector3::Zero(), r).reason, "initialised");
  EXPECT_STREQ(f.update(0.5, Vector3::Zero(), r).reason, "stamped before the filter time");
  EXPECT_EQ(f.predict(0.5), Status::fallback);
  EXPECT_EQ(f.rejected(), 4);  // predict() is not a fix
  Random rng(3);
  for (int k = 0; k < 2000; ++k) {
    Matrix3 rk = Matrix3::Identity() * (0.01 + rng.uniform());
    rk(0, 1) = rk(1, 0) = 0.005;
    f.update(1.0 + 0.1 * k, Vector3(rng.normal(), rng.normal(), rng.normal()), rk);
  }
  const ConstantVelocityFilter::Matrix6d p = f.covariance();
  EXPECT_EQ((p - p.transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<ConstantVelocityFilter::Matrix6d>(p).eigenvalues().minCoeff(), 0.0);
}

TEST(ConstantVelocityFilter, BadSettingsThrowNamingEveryField) {
  ConstantVelocitySettings s;
  s.acceleration_noise_m2_s3 = -1.0;
  s.gate_probability = 1.0;
  try {
    ConstantVelocityFilter f(s);
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[0].to_string(), "acceleration_noise_m2_s3 = -1: must be > 0 and finite, m²/s³");
    EXPECT_EQ(e.issues()[1].path, "gate_probability");
  }
}

TEST(ConstantVelocityFilter, UpdateAndPredictAllocateNothing) {
  ConstantVelocityFilter f;
  Random rng(1);
  double sink = 0.0;
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 200; ++k) {
      const ConstantVelocityUpdate u =
          f.update(0.25 * k, Vector3(rng.normal(), rng.normal(), 0.0), 0.3 * Matrix3::Identity());
      sink += u.nis;
      f.predict(0.25 * k + 0.1);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace mvp
