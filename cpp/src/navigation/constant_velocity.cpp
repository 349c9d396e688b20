#include "mvp/navigation/constant_velocity.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "mvp/core/error.hpp"
#include "mvp/core/numerics.hpp"

namespace mvp {
ConstantVelocityFilter::ConstantVelocityFilter(const ConstantVelocitySettings& s) : settings_(s) {
  std::vector<ConfigIssue> issues;
  if (!(std::isfinite(s.acceleration_noise_m2_s3) && s.acceleration_noise_m2_s3 > 0.0)) {
    issues.push_back({"acceleration_noise_m2_s3", format_number(s.acceleration_noise_m2_s3),
                      "must be > 0 and finite, m²/s³"});
  }
  if (!(std::isfinite(s.initial_velocity_std_m_s) && s.initial_velocity_std_m_s > 0.0)) {
    issues.push_back({"initial_velocity_std_m_s", format_number(s.initial_velocity_std_m_s),
                      "must be > 0 and finite, m/s"});
  }
  if (!(s.gate_probability > 0.0 && s.gate_probability < 1.0)) {
    issues.push_back({"gate_probability", format_number(s.gate_probability), "must be in (0, 1)"});
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  gate_ = chi_square_quantile(3, s.gate_probability);
}

void ConstantVelocityFilter::reset() noexcept {
  initialized_ = false;
  time_s_ = 0.0;
  x_.setZero();
  p_.setZero();
  fused_ = rejected_ = 0;
}

Status ConstantVelocityFilter::predict(double t) noexcept {
  if (!std::isfinite(t)) return Status::fallback;
  if (!initialized_) return Status::ok;
  const double dt = t - time_s_;
  if (dt < 0.0) return Status::fallback;
  if (dt == 0.0) return Status::ok;
  const double q = settings_.acceleration_noise_m2_s3;
  x_.head<3>() += dt * x_.tail<3>();
  // P ← F P Fᵀ + Q, with F = [I dt I; 0 I] written out blockwise.
  const Matrix3 ppp = p_.topLeftCorner<3, 3>();
  const Matrix3 ppv = p_.topRightCorner<3, 3>();
  const Matrix3 pvv = p_.bottomRightCorner<3, 3>();
  const Matrix3 i3 = Matrix3::Identity();
  const Matrix3 new_pv = ppv + dt * pvv + (q * dt * dt / 2.0) * i3;
  p_.topLeftCorner<3, 3>() = ppp + dt * (ppv + ppv.transpose()) + dt * dt * pvv +
                             (q * dt * dt * dt / 3.0) * i3;
  p_.topRightCorner<3, 3>() = new_pv;
  p_.bottomLeftCorner<3, 3>() = new_pv.transpose();
  p_.bottomRightCorner<3, 3>() = pvv + (q * dt) * i3;
  time_s_ = t;
  return Status::ok;
}

ConstantVelocityUpdate ConstantVelocityFilter::update(double t, const Vector3& z,
                                                      const Matrix3& r) noexcept {
  ConstantVelocityUpdate out;
  auto reject = [&](const char* why) {
    out.status = Status::rejected;
    out.reason = why;
    ++rejected_;
    return out;
  };
  if (!std::isfinite(t) || !z.allFinite() || !r.allFinite()) return reject("not finite");
  const Matrix3 r_sym = 0.5 * (r + r.transpose());
  Eigen::LLT<Matrix3> r_llt(r_sym);
  if (r_llt.info() != Eigen::Success || (r - r.transpose()).cwiseAbs().maxCoeff() >
                                            1e-9 * r.cwiseAbs().maxCoeff()) {
    return reject("covariance not symmetric positive definite");
  }
  if (!initialized_) {
    x_.head<3>() = z;
    x_.tail<3>().setZero();
    p_.setZero();
    p_.topLeftCorner<3, 3>() = r_sym;
    const double sv = settings_.initial_velocity_std_m_s;
    p_.bottomRightCorner<3, 3>() = (sv * sv) * Matrix3::Identity();
    time_s_ = t;
    initialized_ = true;
    ++fused_;
    out.reason = "initialised";
    return out;
  }
  if (t < time_s_) return reject("stamped before the filter time");
  predict(t);

  out.innovation_m = z - x_.head<3>();
  out.innovation_covariance_m2 = p_.topLeftCorner<3, 3>() + r_sym;
  Eigen::LLT<Matrix3> s_llt(out.innovation_covariance_m2);
  if (s_llt.info() != Eigen::Success) return reject("innovation covariance not positive definite");
  out.nis = out.innovation_m.dot(s_llt.solve(out.innovation_m));
  if (settings_.gating && out.nis > gate_) return reject("outside the gate");

  // K = P Hᵀ S⁻¹ (6×3), H = [I 0].
  const Eigen::Matrix<double, 6, 3> pht = p_.leftCols<3>();
  const Eigen::Matrix<double, 6, 3> k = s_llt.solve(pht.transpose()).transpose();
  x_ += k * out.innovation_m;
  Matrix6d ikh = Matrix6d::Identity();
  ikh.leftCols<3>() -= k;
  p_ = ikh * p_ * ikh.transpose() + k * r_sym * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  ++fused_;
  out.reason = "fused";
  return out;
}

}  // namespace mvp
