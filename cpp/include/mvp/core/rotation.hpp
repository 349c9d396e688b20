#pragma once
// Rotations after Fossen (Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., §2.2).
// Euler angles Θ = (φ, θ, ψ) = (roll, pitch, yaw), zyx convention:
//   R(Θ) = Rz(ψ) · Ry(θ) · Rx(φ)        rotates body (FRD) vectors into the world (NED) frame;
// this is also URDF's fixed-axis `rpy`. Quaternions are Eigen's (w, x, y, z), unit, with the same
// meaning as R. All angles in radians.

#include "mvp/core/types.hpp"

namespace mvp {

/// R(Θ) = Rz(yaw)·Ry(pitch)·Rx(roll): body → world.
Matrix3 rotation_from_euler(const Vector3& rpy) noexcept;
/// The unit quaternion of R(Θ).
Quaternion quaternion_from_euler(const Vector3& rpy) noexcept;
/// ZYX Euler angles of a rotation matrix: roll, yaw in (−π, π], pitch in [−π/2, π/2]. At gimbal lock
/// (|pitch| = π/2, only roll ± yaw defined) roll is set to 0 and yaw carries the whole rotation.
Vector3 euler_from_rotation(const Matrix3& rotation) noexcept;
/// ZYX Euler angles of a unit quaternion (see euler_from_rotation).
Vector3 euler_from_quaternion(const Quaternion& q) noexcept;

/// Default for the singularity guard of the Euler-rate matrix: |cos θ| is kept ≥ sin(0.5°), i.e.
/// the matrix is that of pitch ±89.5° when the vehicle is closer than 0.5° to ±90°.
constexpr double kMinCosPitch = 0.0087265354983739347;  // sin(0.5°)

/// The Euler-rate matrix T(Θ) of Fossen Eq. 2.41, Θ̇ = T(Θ)·ω with ω = (p, q, r) the body rates:
///   T = [1  sφ·tθ  cφ·tθ;  0  cφ  −sφ;  0  sφ/cθ  cφ/cθ].
/// The paper's J(Θ) in its allocation Eq. 1 is this matrix: it maps body moments to "Euler-axis"
/// moments for the roll / pitch / yaw rows. T is singular at θ = ±π/2 (tθ and 1/cθ unbounded). To
/// keep the output finite, |cos θ| is clamped to `min_cos_pitch` (keeping its sign): the entries are
/// then bounded by 1/min_cos_pitch (≈ 115 with the default). `clamped`, when given, tells whether the
/// guard was active. At 80° pitch (cos θ = 0.17) no clamping occurs and T is exact.
Matrix3 euler_rate_matrix(const Vector3& rpy, double min_cos_pitch = kMinCosPitch,
                          bool* clamped = nullptr) noexcept;

/// E(Θ) with ω_world = E(Θ)·Θ̇ for ZYX Euler angles Θ = (roll, pitch, yaw): the columns are the
/// world-frame axes of the three Euler rotations (Rz Ry x̂, Rz ŷ, ẑ). Not singular-guarded.
Matrix3 euler_rate_to_world(const Vector3& rpy) noexcept;

/// The cross-product matrix [w]×, with [w]× v = w × v.
Matrix3 skew(const Vector3& w) noexcept;
/// The unit quaternion of the rotation vector θ (axis θ/|θ|, angle |θ|, rad); first order near 0.
Quaternion quaternion_exp(const Vector3& theta) noexcept;

/// Angle wrapped to (−π, π].
double wrap_angle(double angle) noexcept;

/// A rigid transform: where a frame is (position, m) and how it is turned (orientation) relative to
/// a parent frame. Maps child coordinates to parent ones: p_parent = position + R·p_child.
struct Pose {
  Vector3 position_m = Vector3::Zero();
  Quaternion orientation = Quaternion::Identity();

  Matrix3 rotation() const noexcept { return orientation.toRotationMatrix(); }
  Vector3 rpy() const noexcept { return euler_from_quaternion(orientation); }
  /// this ∘ child: the pose of `child` (given in this frame) in this pose's parent frame.
  Pose operator*(const Pose& child) const noexcept;
  Pose inverse() const noexcept;
  Vector3 apply(const Vector3& p) const noexcept { return position_m + orientation * p; }
  bool operator==(const Pose& o) const noexcept {
    return position_m == o.position_m && orientation.coeffs() == o.orientation.coeffs();
  }
  bool operator!=(const Pose& o) const noexcept { return !(*this == o); }
  static Pose from_rpy(const Vector3& position_m, const Vector3& rpy) noexcept {
    return Pose{position_m, quaternion_from_euler(rpy)};
  }
};

}  // namespace mvp
