// Rotations: Euler ZYX <-> quaternion <-> matrix round trips, the Euler-rate matrix and its guard.
#include <gtest/gtest.h>

#include <random>

#include "mvp/core/dof.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"

namespace mvp {
namespace {

Matrix3 rx(double a) { return Eigen::AngleAxisd(a, Vector3::UnitX()).toRotationMatrix(); }
Matrix3 ry(double a) { return Eigen::AngleAxisd(a, Vector3::UnitY()).toRotationMatrix(); }
Matrix3 rz(double a) { return Eigen::AngleAxisd(a, Vector3::UnitZ()).toRotationMatrix(); }

TEST(Rotation, MatrixIsZyxProductOfElementaryRotations) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int k = 0; k < 1000; ++k) {
    const Vector3 rpy(angle(rng), angle(rng) / 2, angle(rng));
    const Matrix3 expected = rz(rpy.z()) * ry(rpy.y()) * rx(rpy.x());
    EXPECT_LT((rotation_from_euler(rpy) - expected).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((quaternion_from_euler(rpy).toRotationMatrix() - expected).cwiseAbs().maxCoeff(),
              1e-14);
  }
}

TEST(Rotation, EulerRoundTripsThroughMatrixAndQuaternion) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> pitch(-kPi / 2 + 1e-6, kPi / 2 - 1e-6);
  for (int k = 0; k < 5000; ++k) {
    const Vector3 rpy(angle(rng), pitch(rng), angle(rng));
    const Vector3 back = euler_from_rotation(rotation_from_euler(rpy));
    const Vector3 back_q = euler_from_quaternion(quaternion_from_euler(rpy));
    // Near gimbal lock roll and yaw trade off; compare the rotations there, the angles elsewhere.
    if (std::abs(std::cos(rpy.y())) > 1e-3) {
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(wrap_angle(back[i] - rpy[i]), 0.0, 1e-9) << "k=" << k << " i=" << i;
        EXPECT_NEAR(wrap_angle(back_q[i] - rpy[i]), 0.0, 1e-9) << "k=" << k << " i=" << i;
      }
    }
    EXPECT_LT((rotation_from_euler(back) - rotation_from_euler(rpy)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Rotation, GimbalLockPutsEverythingInYaw) {
  for (double sign : {1.0, -1.0}) {
    const Vector3 rpy(0.3, sign * kPi / 2, 0.5);
    const Vector3 back = euler_from_rotation(rotation_from_euler(rpy));
    EXPECT_DOUBLE_EQ(back.x(), 0.0);
    EXPECT_NEAR(back.y(), sign * kPi / 2, 1e-7);
    EXPECT_LT((rotation_from_euler(back) - rotation_from_euler(rpy)).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(Rotation, QuaternionFromEulerMatchesEigenAngleAxisProduct) {
  const Vector3 rpy(0.1, -0.7, 2.9);
  const Quaternion q = Eigen::AngleAxisd(rpy.z(), Vector3::UnitZ()) *
                       Eigen::AngleAxisd(rpy.y(), Vector3::UnitY()) *
                       Eigen::AngleAxisd(rpy.x(), Vector3::UnitX());
  const Quaternion ours = quaternion_from_euler(rpy);
  EXPECT_NEAR(std::abs(q.dot(ours)), 1.0, 1e-15);
}

// Θ̇ = T(Θ) ω: check T against a finite difference of the attitude driven by body rates ω.
TEST(Rotation, SkewIsTheCrossProductAndQuaternionExpIsTheAxisAngle) {
  const Vector3 w(0.3, -1.2, 2.5), v(-0.7, 0.4, 1.1);
  EXPECT_LT((skew(w) * v - w.cross(v)).norm(), 1e-15);
  const Vector3 theta(0.2, -0.5, 0.9);
  const Quaternion q = quaternion_exp(theta);
  const Quaternion ref(Eigen::AngleAxisd(theta.norm(), theta.normalized()));
  EXPECT_LT(q.angularDistance(ref), 1e-14);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  // Below 1e-12 rad the first-order form: still unit, rotation vector ≈ 2·vec.
  const Quaternion small = quaternion_exp(Vector3(1e-13, 0.0, -2e-13));
  EXPECT_NEAR(small.norm(), 1.0, 1e-15);
  EXPECT_NEAR(2.0 * small.z(), -2e-13, 1e-25);
}

TEST(EulerRateToWorld, MapsEulerRatesToWorldAngularVelocity) {
  // ω_world = E Θ̇ and ω_body = T⁻¹ Θ̇, so E = R T⁻¹ away from the singularity.
  const Vector3 rpy(0.3, -0.4, 1.1);
  const Matrix3 e = euler_rate_to_world(rpy);
  EXPECT_LT((e - rotation_from_euler(rpy) * euler_rate_matrix(rpy).inverse()).norm(), 1e-12);
}

TEST(EulerRateMatrix, MatchesKinematicsByFiniteDifference) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> pitch(-1.4, 1.4);  // up to 80°
  std::uniform_real_distribution<double> rate(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const Vector3 rpy(angle(rng), pitch(rng), angle(rng));
    const Vector3 omega(rate(rng), rate(rng), rate(rng));
    const double h = 1e-6;
    // R(t+h) = R(t) · exp([ω]× h): body rates rotate the body frame.
    const Matrix3 r1 = rotation_from_euler(rpy) *
                       Eigen::AngleAxisd(omega.norm() * h, omega.normalized()).toRotationMatrix();
    Vector3 d = euler_from_rotation(r1) - rpy;
    for (int i = 0; i < 3; ++i) d[i] = wrap_angle(d[i]);
    bool clamped = true;
    const Vector3 predicted = euler_rate_matrix(rpy, kMinCosPitch, &clamped) * omega;
    EXPECT_FALSE(clamped);
    EXPECT_LT((d / h - predicted).norm(), 1e-4 * (1.0 + predicted.norm())) << "k=" << k;
  }
}

TEST(EulerRateMatrix, ExactAt80DegreesPitch) {
  const double theta = 80.0 * kPi / 180.0;
  const Vector3 rpy(0.2, theta, -1.0);
  bool clamped = true;
  const Matrix3 t = euler_rate_matrix(rpy, kMinCosPitch, &clamped);
  EXPECT_FALSE(clamped);
  EXPECT_NEAR(t(0, 2), std::cos(0.2) * std::tan(theta), 1e-12);
  EXPECT_NEAR(t(2, 2), std::cos(0.2) / std::cos(theta), 1e-12);
  // T is invertible there: T⁻¹ maps Euler rates back to body rates (Fossen Eq. 2.42).
  EXPECT_GT(std::abs(t.determinant()), 1.0);
  EXPECT_NEAR(t.determinant(), 1.0 / std::cos(theta), 1e-9);
}

TEST(EulerRateMatrix, SingularityIsBoundedAndReported) {
  for (double theta : {kPi / 2, -kPi / 2, kPi / 2 - 1e-9, kPi / 2 + 1e-4}) {
    bool clamped = false;
    const Matrix3 t = euler_rate_matrix(Vector3(0.4, theta, 0.0), kMinCosPitch, &clamped);
    EXPECT_TRUE(clamped) << theta;
    EXPECT_TRUE(t.allFinite());
    EXPECT_LE(t.cwiseAbs().maxCoeff(), 1.0 / kMinCosPitch + 1e-9);
  }
  bool clamped = true;
  euler_rate_matrix(Vector3(0.0, kPi / 2 - 0.01, 0.0), kMinCosPitch, &clamped);  // 89.4°
  EXPECT_FALSE(clamped);
}

TEST(WrapAngle, IntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.1 - 4 * kPi), -0.1, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
}

TEST(Pose, ComposeAndInverse) {
  const Pose a = Pose::from_rpy(Vector3(1, 2, 3), Vector3(0.1, 0.2, 0.3));
  const Pose b = Pose::from_rpy(Vector3(-0.5, 0.4, 0.0), Vector3(-0.3, 0.0, 1.2));
  const Vector3 p(0.3, -0.2, 0.9);
  EXPECT_LT(((a * b).apply(p) - a.apply(b.apply(p))).norm(), 1e-14);
  EXPECT_LT((a.inverse().apply(a.apply(p)) - p).norm(), 1e-14);
}

TEST(Dof, NamesAliasesAndSets) {
  EXPECT_EQ(parse_dof("surge"), Dof::u);
  EXPECT_EQ(parse_dof("sway"), Dof::v);
  EXPECT_EQ(parse_dof("heave"), Dof::w);
  EXPECT_EQ(parse_dof("depth"), Dof::z);
  EXPECT_EQ(parse_dof("heading"), Dof::yaw);
  EXPECT_FALSE(parse_dof("altitude").has_value());
  for (Dof d : kAllDofs) EXPECT_EQ(parse_dof(to_string(d)), d);
  EXPECT_THROW(dof_from_string("bogus", "modes.flight"), InputError);
  const DofSet flight{Dof::yaw, Dof::z, Dof::u, Dof::pitch};
  EXPECT_EQ(flight.size(), 4);
  EXPECT_EQ(flight.to_string(), "{z, pitch, yaw, u}");
  EXPECT_TRUE(is_angle(Dof::pitch));
  EXPECT_FALSE(is_angle(Dof::q));  // rates never wrap
  EXPECT_TRUE(is_world(Dof::z));
  EXPECT_FALSE(is_world(Dof::u));
}

TEST(ErrorMessages, OneFormAndShortestNumbers) {
  const ConfigError e("thrusters[2].limits_N.max", "-5", "must be > limits_N.min (-10)");
  EXPECT_STREQ(e.what(), "thrusters[2].limits_N.max = -5: must be > limits_N.min (-10)");
  EXPECT_EQ(format_number(-40.0), "-40");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(1e-9), "1e-09");
  EXPECT_EQ(format_number(48.48), "48.48");
  EXPECT_EQ(format_short(-36.405058747093314), "-36.4051");
}

}  // namespace
}  // namespace mvp
