#include "mvp/core/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace mvp {

Matrix3 skew(const Vector3& w) noexcept {
  Matrix3 m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

Quaternion quaternion_exp(const Vector3& theta) noexcept {
  const double angle = theta.norm();
  if (angle < 1e-12) {
    Quaternion q(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z());
    return q.normalized();
  }
  const Vector3 axis = theta / angle;
  const double s = std::sin(0.5 * angle);
  return Quaternion(std::cos(0.5 * angle), axis.x() * s, axis.y() * s, axis.z() * s);
}

Matrix3 euler_rate_to_world(const Vector3& rpy) noexcept {
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  Matrix3 e;
  e.col(0) << cy * cp, sy * cp, -sp;  // Rz Ry x̂
  e.col(1) << -sy, cy, 0.0;          // Rz ŷ
  e.col(2) << 0.0, 0.0, 1.0;         // ẑ
  return e;
}

Matrix3 rotation_from_euler(const Vector3& rpy) noexcept {
  const double cr = std::cos(rpy.x()), sr = std::sin(rpy.x());
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Matrix3 r;
  r << cy * cp, -sy * cr + cy * sp * sr, sy * sr + cy * cr * sp,  //
      sy * cp, cy * cr + sr * sp * sy, -cy * sr + sp * sy * cr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

Quaternion quaternion_from_euler(const Vector3& rpy) noexcept {
  const double hr = 0.5 * rpy.x(), hp = 0.5 * rpy.y(), hy = 0.5 * rpy.z();
  const double cr = std::cos(hr), sr = std::sin(hr);
  const double cp = std::cos(hp), sp = std::sin(hp);
  const double cy = std::cos(hy), sy = std::sin(hy);
  return Quaternion(cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr,
                    cy * sp * cr + sy * cp * sr, sy * cp * cr - cy * sp * sr);
}

Vector3 euler_from_rotation(const Matrix3& r) noexcept {
  const double sp = std::clamp(-r(2, 0), -1.0, 1.0);
  const double pitch = std::asin(sp);
  // Near gimbal lock the roll/yaw split is undefined; atan2 of the tiny r(2,1), r(2,2) would be
  // noise, so roll is set to 0 and yaw takes the whole rotation about the (vertical) axis.
  if (std::abs(sp) > 1.0 - 1e-12) {
    const double yaw = std::atan2(-r(0, 1), r(1, 1));
    return Vector3(0.0, sp > 0 ? kPi / 2 : -kPi / 2, yaw);
  }
  return Vector3(std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0)));
}

Vector3 euler_from_quaternion(const Quaternion& q) noexcept {
  return euler_from_rotation(q.normalized().toRotationMatrix());
}

Matrix3 euler_rate_matrix(const Vector3& rpy, double min_cos_pitch, bool* clamped) noexcept {
  const double cr = std::cos(rpy.x()), sr = std::sin(rpy.x());
  double cp = std::cos(rpy.y());
  const double sp = std::sin(rpy.y());
  const double guard = std::max(min_cos_pitch, 1e-12);
  const bool clamp = std::abs(cp) < guard;
  if (clamp) cp = std::copysign(guard, cp == 0.0 ? 1.0 : cp);
  if (clamped != nullptr) *clamped = clamp;
  const double tp = sp / cp;
  Matrix3 t;
  t << 1.0, sr * tp, cr * tp,  //
      0.0, cr, -sr,            //
      0.0, sr / cp, cr / cp;
  return t;
}

double wrap_angle(double angle) noexcept {
  if (!std::isfinite(angle)) return angle;
  double a = std::remainder(angle, 2.0 * kPi);  // in [−π, π]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Pose Pose::operator*(const Pose& child) const noexcept {
  return Pose{position_m + orientation * child.position_m, orientation * child.orientation};
}

Pose Pose::inverse() const noexcept {
  const Quaternion inv = orientation.conjugate();
  return Pose{-(inv * position_m), inv};
}

}  // namespace mvp
