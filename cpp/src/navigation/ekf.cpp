#include "mvp/navigation/ekf.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <string>

#include "mvp/core/error.hpp"
#include "mvp/core/numerics.hpp"

#include "ekf_internal.hpp"

namespace mvp {
namespace {

using ekf_internal::positive_finite;
using ekf_internal::vec_text;

constexpr int kN = kNavErrorStates;

constexpr int kP = static_cast<int>(NavBlock::position), kV = static_cast<int>(NavBlock::velocity),
              kTh = static_cast<int>(NavBlock::attitude), kBg = static_cast<int>(NavBlock::gyro_bias),
              kBa = static_cast<int>(NavBlock::accel_bias),
              kS = static_cast<int>(NavBlock::dvl_scale_factor),
              kHb = static_cast<int>(NavBlock::heading_bias), kDb = static_cast<int>(NavBlock::depth_bias);
static_assert(kDb + 1 == kN, "NavBlock and kNavErrorStates disagree");

// Reasons (static: compared by address to sort rejections into the counters).
constexpr const char* kNotInitialised = "filter not initialised";
constexpr const char* kDisabled = "sensor disabled in the settings";
constexpr const char* kNotFinite = "measurement has NaN or Inf";
constexpr const char* kBadStd = "standard deviation must be finite and > 0";
constexpr const char* kBadCov = "covariance is not symmetric positive definite";
constexpr const char* kNoLock = "no bottom lock";
constexpr const char* kNoAxis = "no axis left to fuse (mask and validity)";
constexpr const char* kGated = "outlier: Mahalanobis distance beyond the chi-square gate";
constexpr const char* kSingular = "innovation covariance not positive definite";
constexpr const char* kNoDatum = "geodetic measurement but no datum set";
constexpr const char* kBadGeodetic = "latitude / longitude out of range";
constexpr const char* kTooOld = "late measurement older than the replay history";
constexpr const char* kLateNoReplay = "late measurement (stamped before the filter time), replay off";
constexpr const char* kImuNotFinite = "IMU sample has NaN or Inf";
constexpr const char* kImuNotAfter = "IMU sample not after the filter time";
constexpr const char* kImuBeyondRange = "IMU sample beyond the unit's full-scale range";
constexpr const char* kStateNotFinite = "state or covariance would become NaN or Inf: sample dropped";

// The maths of one correction on the M rows idx[0..M) of a 3-row model, on fixed-size blocks (no
// heap, no general matrix-product kernel): S = H P Hᵀ + R, the NIS rᵀ S⁻¹ r into `out` (its gate
// already set), and when it passes the gate (or gating is off) the error dx = K r and the Joseph-form
// covariance P_new. Returns the rejection reason, or nullptr.
template <int M>
const char* kalman_step(const NavErrorMatrix& P, const int* idx, const Vector3& residual,
                        const NavJacobian& H, const Matrix3& Rz, bool gating, UpdateResult& out,
                        NavErrorVector& dx, NavErrorMatrix& P_new) noexcept {
  using VecM = Eigen::Matrix<double, M, 1>;
  using MatM = Eigen::Matrix<double, M, M>;
  using MatMxN = Eigen::Matrix<double, M, kN>;
  using MatNxM = Eigen::Matrix<double, kN, M>;
  VecM r;
  MatMxN Hs;
  MatM Rs;
  for (int a = 0; a < M; ++a) {
    r(a) = residual(idx[a]);
    Hs.row(a) = H.row(idx[a]);
    for (int b = 0; b < M; ++b) Rs(a, b) = Rz(idx[a], idx[b]);
  }
  if (!r.allFinite() || !Hs.allFinite()) return kNotFinite;
  // An aiding model touches few states (DVL 10 of the 18 columns, GPS 6, depth 5, attitude 4):
  // P Hᵀ and H P Hᵀ summed over H's non-zero columns only, each a column of P (contiguous).
  int cols[kN];
  int nc = 0;
  for (int j = 0; j < kN; ++j)
    if ((Hs.col(j).array() != 0.0).any()) cols[nc++] = j;
  MatNxM PHt = MatNxM::Zero();
  for (int c = 0; c < nc; ++c) PHt.noalias() += P.col(cols[c]) * Hs.col(cols[c]).transpose();
  MatM S = MatM::Zero();
  for (int c = 0; c < nc; ++c) S.noalias() += Hs.col(cols[c]) * PHt.row(cols[c]);
  S += Rs;
  // S = L Lᵀ; the one factorisation gives the gate's NIS and the update.
  const Eigen::LLT<MatM> llt(S);
  if (llt.info() != Eigen::Success) return kSingular;
  const VecM u = llt.matrixL().solve(r);  // L⁻¹ r
  out.mahalanobis_sq = u.squaredNorm();   // rᵀ S⁻¹ r
  if (gating && !(out.mahalanobis_sq <= out.gate)) return kGated;
  // W = P Hᵀ L⁻ᵀ (N × M): the error dx = K r = W L⁻¹ r, and with the optimal gain the Joseph form
  // (I − K H) P (I − K H)ᵀ + K R Kᵀ equals P − K S Kᵀ = P − W Wᵀ: one symmetric rank-M update
  // (half the flops of the expanded Joseph form's rank-2M one), with P − W Wᵀ ⪯ P by construction.
  // The caller symmetrises.
  MatNxM W = PHt;
  llt.matrixL().solveInPlace(W.transpose());
  dx.noalias() = W * u;
  P_new = P;
  P_new.noalias() -= W.lazyProduct(W.transpose());
  return nullptr;
}

}  // namespace

const char* to_string(NavSensor sensor) noexcept {
  switch (sensor) {
    case NavSensor::dvl: return "dvl";
    case NavSensor::depth: return "depth";
    case NavSensor::gps: return "gps";
    case NavSensor::attitude: return "attitude";
    case NavSensor::heading: return "heading";
    case NavSensor::position: return "position";
  }
  return "unknown";
}

// ---- construction and initialisation ------------------------------------------------------------

Ekf::Ekf(const EkfSettings& settings) : settings_(settings) {
  settings_.validate();
  if (settings_.datum) ned_.emplace(*settings_.datum);
  for (int m = 1; m <= 3; ++m)
    gates_[static_cast<std::size_t>(m)] = chi_square_quantile(m, settings_.gate_probability);
  const double sg = settings_.gyro_noise_rad_s_sqrtHz, sa = settings_.accel_noise_m_s2_sqrtHz;
  const double sbg = settings_.gyro_bias_walk_rad_s2_sqrtHz, sba = settings_.accel_bias_walk_m_s3_sqrtHz;
  Qc_.block<3, 3>(kV, kV) = Matrix3::Identity() * sa * sa;
  Qc_.block<3, 3>(kTh, kTh) = Matrix3::Identity() * sg * sg;
  Qc_.block<3, 3>(kBg, kBg) = Matrix3::Identity() * sbg * sbg;
  Qc_.block<3, 3>(kBa, kBa) = Matrix3::Identity() * sba * sba;
  Qc_(kS, kS) = settings_.dvl_scale_factor_walk_1_s_sqrtHz * settings_.dvl_scale_factor_walk_1_s_sqrtHz;
  Qc_(kHb, kHb) = settings_.heading_bias_walk_rad_s_sqrtHz * settings_.heading_bias_walk_rad_s_sqrtHz;
  Qc_(kDb, kDb) = settings_.depth_bias_walk_m_s_sqrtHz * settings_.depth_bias_walk_m_s_sqrtHz;
  imu_history_.resize(static_cast<std::size_t>(settings_.history_length));
  meas_history_.resize(static_cast<std::size_t>(settings_.measurement_history_length));
}

void Ekf::initialise(const EkfInitialState& init) {
  auto finite = [](const char* path, const Vector3& v) {
    if (!v.allFinite()) throw InputError(path, vec_text(v), "must be finite");
  };
  auto positive = [](const char* path, const Vector3& v) {
    if (!positive_finite(v)) throw InputError(path, vec_text(v), "every 1-sigma must be finite and > 0");
  };
  if (!std::isfinite(init.time_s)) throw InputError("initial.time_s", format_number(init.time_s), "must be finite");
  finite("initial.position_m", init.position_m);
  finite("initial.velocity_m_s", init.velocity_m_s);
  finite("initial.gyro_bias_rad_s", init.gyro_bias_rad_s);
  finite("initial.accel_bias_m_s2", init.accel_bias_m_s2);
  auto finite1 = [](const char* path, double v) {
    if (!std::isfinite(v)) throw InputError(path, format_number(v), "must be finite");
  };
  finite1("initial.dvl_scale_factor", init.dvl_scale_factor);
  finite1("initial.heading_bias_rad", init.heading_bias_rad);
  finite1("initial.depth_bias_m", init.depth_bias_m);
  const double qn = init.orientation.norm();
  if (!std::isfinite(qn) || qn < 1e-9)
    throw InputError("initial.orientation", format_number(qn), "must be a non-zero finite quaternion");
  positive("initial.position_std_m", init.position_std_m);
  positive("initial.velocity_std_m_s", init.velocity_std_m_s);
  positive("initial.attitude_std_rad", init.attitude_std_rad);

  x_.p = init.position_m;
  x_.v = init.velocity_m_s;
  x_.q = init.orientation.normalized();
  x_.bg = init.gyro_bias_rad_s;
  x_.ba = init.accel_bias_m_s2;
  x_.s = init.dvl_scale_factor;
  x_.bpsi = init.heading_bias_rad;
  x_.bd = init.depth_bias_m;
  NavErrorVector d;
  d << init.position_std_m, init.velocity_std_m_s, init.attitude_std_rad,
      Vector3::Constant(settings_.gyro_bias_std_rad_s), Vector3::Constant(settings_.accel_bias_std_m_s2),
      settings_.dvl_scale_factor_std, settings_.heading_bias_std_rad, settings_.depth_bias_std_m;
  x_.P = d.array().square().matrix().asDiagonal();
  time_s_ = init.time_s;
  omega_.setZero();
  have_rate_ = false;
  health_ = {};
  imu_head_ = imu_count_ = 0;
  meas_head_ = meas_count_ = 0;
  dropped_time_s_ = -kInf;
  initialised_ = true;
  ImuSample start;
  start.time_s = time_s_;
  push_imu_entry(start);
}

void Ekf::initialise_from_gps(const GpsFix& fix, const AttitudeMeasurement& attitude,
                              double velocity_std_m_s) {
  if (!(std::isfinite(fix.lat_deg) && std::abs(fix.lat_deg) <= 90.0))
    throw InputError("fix.lat_deg", format_number(fix.lat_deg), "must be a latitude in [-90, 90]");
  if (!(std::isfinite(fix.lon_deg) && std::abs(fix.lon_deg) <= 180.0))
    throw InputError("fix.lon_deg", format_number(fix.lon_deg), "must be a longitude in [-180, 180]");
  if (!std::isfinite(fix.alt_m)) throw InputError("fix.alt_m", format_number(fix.alt_m), "must be finite");
  if (!positive_finite(fix.horizontal_std_m))
    throw InputError("fix.horizontal_std_m", format_number(fix.horizontal_std_m), "must be > 0");
  if (!positive_finite(fix.vertical_std_m))
    throw InputError("fix.vertical_std_m", format_number(fix.vertical_std_m), "must be > 0");
  if (!attitude.rpy_rad.allFinite())
    throw InputError("attitude.rpy_rad", vec_text(attitude.rpy_rad), "must be finite");
  if (!positive_finite(attitude.std_rad))
    throw InputError("attitude.std_rad", vec_text(attitude.std_rad), "must be finite and > 0");
  if (!positive_finite(velocity_std_m_s))
    throw InputError("velocity_std_m_s", format_number(velocity_std_m_s), "must be > 0");
  if (!ned_) ned_.emplace(fix.lat_deg, fix.lon_deg, fix.alt_m);
  const Pose& ahrs = settings_.sensor(NavSensor::attitude).mount;
  const Matrix3 R = rotation_from_euler(attitude.rpy_rad) * ahrs.rotation().transpose();
  EkfInitialState init;
  init.time_s = std::max(fix.time_s, attitude.time_s);
  init.orientation = Quaternion(R);
  init.position_m =
      ned_->to_ned(fix.lat_deg, fix.lon_deg, fix.alt_m) - R * settings_.sensor(NavSensor::gps).mount.position_m;
  init.position_std_m = Vector3(fix.horizontal_std_m, fix.horizontal_std_m, fix.vertical_std_m);
  init.velocity_std_m_s = Vector3::Constant(velocity_std_m_s);
  init.attitude_std_rad = attitude.std_rad;
  initialise(init);
  // The AHRS's Euler-angle errors dΘ = Θ_true − Θ_meas = −(n + b_ψ ẑ) as δθ: the sensor frame turns
  // by φ = E(Θ) dΘ in the world, δθ = Rᵀ φ (attitude_model). Yaw: white part plus the bias, and the
  // bias error δb_ψ = b_ψ − 0 is minus the bias part of the yaw error: Cov(δθ, δb_ψ) = −J ẑ σ_bψ².
  const double sb2 = settings_.heading_bias_std_rad * settings_.heading_bias_std_rad;
  const Vector3 var(attitude.std_rad.x() * attitude.std_rad.x(), attitude.std_rad.y() * attitude.std_rad.y(),
                    yaw_variance(attitude.std_rad.z()) + sb2);
  const Matrix3 J = R.transpose() * euler_rate_to_world(attitude.rpy_rad);
  x_.P.block<3, 3>(kTh, kTh) = J * var.asDiagonal() * J.transpose();
  const Vector3 cross = -J.col(2) * sb2;
  x_.P.block<3, 1>(kTh, kHb) = cross;
  x_.P.block<1, 3>(kHb, kTh) = cross.transpose();
  imu_entry(imu_count_ - 1).after = x_;  // the replay start holds the same covariance
}

double Ekf::yaw_variance(double reported_std_rad) const noexcept {
  const double r2 = reported_std_rad * reported_std_rad;
  if (!settings_.heading_std_includes_bias) return r2;
  const double b = settings_.heading_bias_std_rad;
  return std::max(r2 - b * b, 0.01 * r2);
}

// ---- prediction -----------------------------------------------------------------------------------

bool Ekf::propagate(const ImuSample& imu) noexcept {
  const double dt = imu.time_s - time_s_;
  const Pose& mount = settings_.imu_mount;
  const Matrix3 Ri = mount.rotation();
  const ReadingCalibration& cal = settings_.imu_calibration;
  const Vector3 w = Ri * (imu.angular_rate_rad_s - cal.gyro_bias_rad_s) - x_.bg;
  // ω̇ by difference of the bias-corrected rates (the bias cancels), then both lever-arm terms.
  const Vector3 w_dot = have_rate_ ? Vector3((w - omega_) / dt) : Vector3::Zero();
  const Vector3& r_i = mount.position_m;
  const Vector3 f = Ri * (imu.specific_force_m_s2 - cal.accel_bias_m_s2) - w.cross(w.cross(r_i)) - w_dot.cross(r_i) - x_.ba;
  const Matrix3 R = x_.q.toRotationMatrix();
  const Vector3 g(0.0, 0.0, settings_.gravity_m_s2);
  const Quaternion dq = quaternion_exp(w * dt);
  const Matrix3 R_half = (x_.q * quaternion_exp(0.5 * dt * w)).toRotationMatrix();
  const Vector3 a = R_half * f + g;
  const Vector3 p_new = x_.p + x_.v * dt + 0.5 * a * dt * dt;
  const Vector3 v_new = x_.v + a * dt;
  const Quaternion q_new = (x_.q * dq).normalized();

  // P ← Φ P Φᵀ + Q dt. Φ = I except in the rows of the kinematic states a = (position, velocity,
  // attitude), each a sum of a few 3 × 3 blocks; the other rows b (biases, sensor errors) are
  // those of I. So with A = P Φ_aᵀ (N × 9: P's columns through Φ_a's blocks):
  //   P'_aa = Φ_a A (= Aᵀ Φ_aᵀ restricted to a's rows, P symmetric), P'_ba = A_b, P'_ab = A_bᵀ,
  //   P'_bb = P_bb:
  // 27 of the N × N entries' worth of 3 × 3 block products on N rows, then on 9, and only P'_aa to
  // symmetrise. Column blocks of the column-major P are contiguous (they vectorise), and the small
  // block products are lazy (the general product kernel costs more than the flops at these sizes).
  constexpr int kA = 9;  // position, velocity, attitude: the rows Φ changes
  static_assert(kP == 0 && kV == 3 && kTh == 6 && kBg == kA, "the kinematic states lead the error state");
  const Matrix3 Rf = R * skew(f);
  const Matrix3 phi_p_th_t = (-0.5 * dt * dt * Rf).transpose(), phi_p_ba_t = (-0.5 * dt * dt * R).transpose();
  const Matrix3 phi_v_th_t = (-dt * Rf).transpose(), phi_v_ba_t = (-dt * R).transpose();
  const Matrix3 phi_th_th_t = dq.toRotationMatrix();  // (Φ_θθ = dR(ω dt)ᵀ)ᵀ
  // out = M Φ_aᵀ for the rows of M (M: rows × N, out: rows × 9).
  auto apply_phi_a_t = [&](const auto& M, auto& out) {
    out.template middleCols<3>(kP) = M.template middleCols<3>(kP) + dt * M.template middleCols<3>(kV);
    out.template middleCols<3>(kP).noalias() += M.template middleCols<3>(kTh).lazyProduct(phi_p_th_t);
    out.template middleCols<3>(kP).noalias() += M.template middleCols<3>(kBa).lazyProduct(phi_p_ba_t);
    out.template middleCols<3>(kV) = M.template middleCols<3>(kV);
    out.template middleCols<3>(kV).noalias() += M.template middleCols<3>(kTh).lazyProduct(phi_v_th_t);
    out.template middleCols<3>(kV).noalias() += M.template middleCols<3>(kBa).lazyProduct(phi_v_ba_t);
    out.template middleCols<3>(kTh) = -dt * M.template middleCols<3>(kBg);
    out.template middleCols<3>(kTh).noalias() += M.template middleCols<3>(kTh).lazyProduct(phi_th_th_t);
  };
  Eigen::Matrix<double, kN, kA> A;
  apply_phi_a_t(x_.P, A);
  const Eigen::Matrix<double, kA, kN> At = A.transpose();
  Eigen::Matrix<double, kA, kA> Paa;
  apply_phi_a_t(At, Paa);
  Paa.diagonal().noalias() += Qc_.diagonal().head<kA>() * dt;  // Q is diagonal (constructor)
  const Eigen::Matrix<double, kN - kA, 1> diag_bb =
      x_.P.diagonal().tail<kN - kA>() + Qc_.diagonal().tail<kN - kA>() * dt;
  // Within range a sample cannot overflow, but a long gap or a state already near the limits could:
  // keep the last finite state rather than let NaN or Inf spread to every later estimate.
  if (!(p_new.allFinite() && v_new.allFinite() && q_new.coeffs().allFinite() && A.allFinite() &&
        Paa.allFinite() && diag_bb.allFinite()))
    return false;
  x_.p = p_new;
  x_.v = v_new;
  x_.q = q_new;
  x_.P.topLeftCorner<kA, kA>() = 0.5 * (Paa + Paa.transpose());
  x_.P.bottomLeftCorner<kN - kA, kA>() = A.bottomRows<kN - kA>();
  x_.P.topRightCorner<kA, kN - kA>() = At.rightCols<kN - kA>();
  x_.P.diagonal().tail<kN - kA>() = diag_bb;
  omega_ = w;
  have_rate_ = true;
  time_s_ = imu.time_s;
  return true;
}

void Ekf::push_imu_entry(const ImuSample& sample) noexcept {
  const int cap = static_cast<int>(imu_history_.size());
  if (imu_count_ == cap) {
    imu_head_ = (imu_head_ + 1) % cap;
    --imu_count_;
  }
  ImuEntry& e = imu_entry(imu_count_);
  ++imu_count_;
  e.sample = sample;
  e.after = x_;
  e.omega = omega_;
  e.have_rate = have_rate_;
}

UpdateResult Ekf::predict(const ImuSample& imu) noexcept {
  UpdateResult r;
  if (!initialised_) return {Status::rejected, kNotInitialised};
  if (!std::isfinite(imu.time_s) || !imu.angular_rate_rad_s.allFinite() ||
      !imu.specific_force_m_s2.allFinite())
    return {Status::rejected, kImuNotFinite};
  if (!(imu.time_s > time_s_)) return {Status::rejected, kImuNotAfter};
  if (!(imu.angular_rate_rad_s.cwiseAbs().maxCoeff() <= settings_.gyro_range_rad_s) ||
      !(imu.specific_force_m_s2.cwiseAbs().maxCoeff() <= settings_.accel_range_m_s2))
    return {Status::rejected, kImuBeyondRange};
  if (!propagate(imu)) return {Status::rejected, kStateNotFinite};  // the filter as it was
  push_imu_entry(imu);
  return r;
}

// ---- the common correction ------------------------------------------------------------------------

UpdateResult Ekf::correct(const Vector3& residual, const NavJacobian& H, const Matrix3& Rz,
                          const std::array<bool, 3>& use) noexcept {
  int idx[3];
  int m = 0;
  for (int i = 0; i < 3; ++i)
    if (use[static_cast<std::size_t>(i)]) idx[m++] = i;
  if (m == 0) return {Status::rejected, kNoAxis};
  NavErrorVector dx;
  NavErrorMatrix P;
  UpdateResult out;
  out.dimension = m;
  out.gate = gates_[static_cast<std::size_t>(m)];
  const char* rejected = nullptr;
  switch (m) {
    case 1: rejected = kalman_step<1>(x_.P, idx, residual, H, Rz, settings_.gating, out, dx, P); break;
    case 2: rejected = kalman_step<2>(x_.P, idx, residual, H, Rz, settings_.gating, out, dx, P); break;
    default: rejected = kalman_step<3>(x_.P, idx, residual, H, Rz, settings_.gating, out, dx, P); break;
  }
  if (rejected == kGated) {
    out.status = Status::rejected;
    out.reason = kGated;
    return out;
  }
  if (rejected) return {Status::rejected, rejected};  // not fused: no dimension, no NIS
  if (!dx.allFinite() || !P.allFinite()) {
    out.status = Status::rejected;
    out.reason = kStateNotFinite;
    return out;
  }
  // Inject the error and reset it (the attitude-reset Jacobian G = I − ½[δθ]×, which touches only
  // the attitude rows and columns: P ← G P Gᵀ).
  const Vector3 dth = dx.segment<3>(kTh);
  x_.p += dx.segment<3>(kP);
  x_.v += dx.segment<3>(kV);
  x_.q = (x_.q * quaternion_exp(dth)).normalized();
  x_.bg += dx.segment<3>(kBg);
  x_.ba += dx.segment<3>(kBa);
  x_.s += dx(kS);
  x_.bpsi += dx(kHb);
  x_.bd += dx(kDb);
  const Matrix3 G = Matrix3::Identity() - 0.5 * skew(dth);
  const Eigen::Matrix<double, 3, kN> rows = G * P.middleRows<3>(kTh);
  P.middleRows<3>(kTh) = rows;
  const Eigen::Matrix<double, kN, 3> cols = P.middleCols<3>(kTh) * G.transpose();
  P.middleCols<3>(kTh) = cols;
  x_.P = 0.5 * (P + P.transpose());
  return out;
}

// ---- measurement models -----------------------------------------------------------------------------

void Ekf::dvl_model(Vector3& h, NavJacobian& H) const noexcept {
  const Pose& mount = settings_.sensor(NavSensor::dvl).mount;
  const Matrix3 Rm_t = mount.rotation().transpose();
  const Matrix3 R = x_.q.toRotationMatrix();
  const Vector3 v_body = R.transpose() * x_.v;
  const Vector3& r = mount.position_m;
  const Vector3 h0 = Rm_t * (v_body + omega_.cross(r));  // the DVL's true velocity, sensor frame
  const double k = 1.0 + x_.s;
  h = k * h0;
  H.setZero();
  H.block<3, 3>(0, kV) = k * Rm_t * R.transpose();
  H.block<3, 3>(0, kTh) = k * Rm_t * skew(v_body);
  H.block<3, 3>(0, kBg) = k * Rm_t * skew(r);
  H.col(kS) = h0;
}

void Ekf::depth_model(double& h, NavJacobianRow& H) const noexcept {
  const Vector3& r = settings_.sensor(NavSensor::depth).mount.position_m;
  const Matrix3 R = x_.q.toRotationMatrix();
  h = x_.p.z() + R.row(2).dot(r) + x_.bd;
  H.setZero();
  H(0, kP + 2) = 1.0;
  H.block<1, 3>(0, kTh) = -R.row(2) * skew(r);
  H(0, kDb) = 1.0;
}

void Ekf::position_model(const Pose& mount, Vector3& h, NavJacobian& H) const noexcept {
  const Matrix3 R = x_.q.toRotationMatrix();
  h = x_.p + R * mount.position_m;
  H.setZero();
  H.block<3, 3>(0, kP).setIdentity();
  H.block<3, 3>(0, kTh) = -R * skew(mount.position_m);
}

void Ekf::attitude_model(const Pose& mount, Vector3& h, NavJacobian& H) const noexcept {
  const Matrix3 R = x_.q.toRotationMatrix();
  const Matrix3 M = R * mount.rotation();
  h = euler_from_rotation(M);
  H.setZero();
  // M_true = R Exp(δθ) R_m = Exp(R δθ) M: a world-frame turn φ = R δθ, and dΘ = E(Θ)⁻¹ φ.
  H.block<3, 3>(0, kTh) = euler_rate_to_world(h).inverse() * R;
  h.z() = wrap_angle(h.z() + x_.bpsi);
  H(2, kHb) = 1.0;
}

Ekf Ekf::perturbed(const NavErrorVector& dx) const {
  Ekf e(*this);
  e.x_.p += dx.segment<3>(kP);
  e.x_.v += dx.segment<3>(kV);
  e.x_.q = (e.x_.q * quaternion_exp(dx.segment<3>(kTh))).normalized();
  e.x_.bg += dx.segment<3>(kBg);
  e.omega_ -= dx.segment<3>(kBg);  // ω = ω_m − b_g
  e.x_.ba += dx.segment<3>(kBa);
  e.x_.s += dx(kS);
  e.x_.bpsi += dx(kHb);
  e.x_.bd += dx(kDb);
  return e;
}

// ---- fusion of each kind (state-dependent part) --------------------------------------------------

UpdateResult Ekf::fuse_dvl(const DvlMeasurement& m) noexcept {
  Vector3 h;
  NavJacobian H;
  dvl_model(h, H);
  const auto& dvl = settings_.sensor(NavSensor::dvl);
  std::array<bool, 3> use{};
  for (std::size_t i = 0; i < 3; ++i) use[i] = dvl.mask[i] && m.valid[i];
  // The calibrated scale undone: the unit reads scale_factor × its true velocity, noise included.
  const double k = 1.0 / dvl.calibration.scale_factor;
  const Matrix3 Rz = (k * m.std_m_s).array().square().matrix().asDiagonal();
  return correct(k * m.velocity_m_s - h, H, Rz, use);
}

UpdateResult Ekf::fuse_depth(const DepthMeasurement& m) noexcept {
  double h;
  NavJacobianRow H1;
  depth_model(h, H1);
  const double rho_g = settings_.water_density_kg_m3 * settings_.gravity_m_s2;
  const double z = (m.pressure_Pa - settings_.atmospheric_pressure_Pa) / rho_g -
                   settings_.sensor(NavSensor::depth).calibration.zero_offset_m;
  const double sd = m.std_Pa / rho_g;
  NavJacobian H = NavJacobian::Zero();
  H.row(0) = H1;
  Matrix3 Rz = Matrix3::Identity();
  Rz(0, 0) = sd * sd;
  return correct(Vector3(z - h, 0.0, 0.0), H, Rz,
                 {{settings_.sensor(NavSensor::depth).mask[0], false, false}});
}

UpdateResult Ekf::fuse_position_ned(const Pose& mount, const Vector3& z, const Matrix3& cov,
                                    const std::array<bool, 3>& mask) noexcept {
  Vector3 h;
  NavJacobian H;
  position_model(mount, h, H);
  return correct(z - h, H, cov, mask);
}

UpdateResult Ekf::fuse_gps(const GpsFix& m) noexcept {
  if (!ned_) return {Status::rejected, kNoDatum};
  Vector3 z;
  if (!ned_->try_to_ned(m.lat_deg, m.lon_deg, m.alt_m, z)) return {Status::rejected, kBadGeodetic};
  const double hs = m.horizontal_std_m * m.horizontal_std_m, vs = m.vertical_std_m * m.vertical_std_m;
  const Matrix3 cov = Vector3(hs, hs, vs).asDiagonal();
  const auto& s = settings_.sensor(NavSensor::gps);
  return fuse_position_ned(s.mount, z, cov, s.mask);
}

UpdateResult Ekf::fuse_position(const PositionFix& m) noexcept {
  Vector3 z = m.position;
  if (m.frame == PositionFrame::geodetic) {
    if (!ned_) return {Status::rejected, kNoDatum};
    if (!ned_->try_to_ned(m.position.x(), m.position.y(), m.position.z(), z))
      return {Status::rejected, kBadGeodetic};
  }
  const auto& s = settings_.sensor(NavSensor::position);
  return fuse_position_ned(s.mount, z, m.covariance_m2, s.mask);
}

UpdateResult Ekf::fuse_attitude(const AttitudeMeasurement& m, bool heading_only) noexcept {
  Vector3 h;
  NavJacobian H;
  attitude_model(settings_.sensor(heading_only ? NavSensor::heading : NavSensor::attitude).mount, h, H);
  Vector3 r;
  for (int i = 0; i < 3; ++i) r(i) = wrap_angle(m.rpy_rad(i) - h(i));
  Matrix3 Rz = m.std_rad.array().square().matrix().asDiagonal();
  Rz(2, 2) = yaw_variance(m.std_rad.z());  // the heading bias is a state: not counted twice
  std::array<bool, 3> use = settings_.sensor(NavSensor::attitude).mask;
  if (heading_only) use = {{false, false, settings_.sensor(NavSensor::heading).mask[0]}};
  return correct(r, H, Rz, use);
}

UpdateResult Ekf::dispatch(const StoredMeasurement& m) noexcept {
  switch (m.kind) {
    case Kind::dvl: return fuse_dvl(m.dvl);
    case Kind::depth: return fuse_depth(m.depth);
    case Kind::gps: return fuse_gps(m.gps);
    case Kind::attitude: return fuse_attitude(m.attitude, false);
    case Kind::heading: {
      AttitudeMeasurement a;
      a.rpy_rad = Vector3(0.0, 0.0, m.heading.heading_rad);
      a.std_rad = Vector3(1.0, 1.0, m.heading.std_rad);
      return fuse_attitude(a, true);
    }
    case Kind::position: return fuse_position(m.position);
  }
  return {Status::rejected, kNotFinite};
}

// ---- time: in order, late, replay ----------------------------------------------------------------

void Ekf::store(const StoredMeasurement& m) noexcept {
  const int cap = static_cast<int>(meas_history_.size());
  if (meas_count_ == cap) {
    dropped_time_s_ = std::max(dropped_time_s_, meas_entry(0).time_s);
    meas_head_ = (meas_head_ + 1) % cap;
    --meas_count_;
  }
  int i = meas_count_++;
  // Keep the ring sorted by stamp (insertion from the back: in-order arrivals cost nothing).
  while (i > 0 && meas_entry(i - 1).time_s > m.time_s) {
    meas_entry(i) = meas_entry(i - 1);
    --i;
  }
  meas_entry(i) = m;
}

double Ekf::replay_horizon_s() const noexcept {
  if (!settings_.replay || imu_count_ == 0) return time_s_;
  const auto& oldest =
      imu_history_[static_cast<std::size_t>(imu_head_)];
  return std::max(oldest.sample.time_s, std::nextafter(dropped_time_s_, kInf));
}

UpdateResult Ekf::replay_from(const StoredMeasurement& m) noexcept {
  // The restart point: the newest IMU entry at or before the stamp, newer than any dropped
  // measurement (every measurement stamped after it must still be in the ring).
  int k = imu_count_ - 1;
  while (k >= 0 && imu_entry(k).sample.time_s > m.time_s) --k;
  if (k < 0 || !(imu_entry(k).sample.time_s > dropped_time_s_)) return {Status::rejected, kTooOld};
  // Storing into a full ring drops its oldest measurement; if the replay needs that one (stamped at
  // or after the restart), keep the ring and fuse the late measurement without storing it: later
  // replays may then not restart at or before its stamp.
  const bool full = meas_count_ == static_cast<int>(meas_history_.size());
  const bool stored = !(full && meas_entry(0).time_s >= imu_entry(k).sample.time_s);
  if (stored) {
    store(m);
  } else {
    dropped_time_s_ = std::max(dropped_time_s_, m.time_s);
  }
  const ImuEntry& start = imu_entry(k);
  x_ = start.after;
  time_s_ = start.sample.time_s;
  omega_ = start.omega;
  have_rate_ = start.have_rate;
  int j = 0;
  while (j < meas_count_ && meas_entry(j).time_s < time_s_) ++j;
  UpdateResult result{Status::rejected, kTooOld};
  bool pending = !stored;
  replaying_ = true;
  for (int i = k; i < imu_count_; ++i) {
    if (i > k) {
      ImuEntry& e = imu_entry(i);
      propagate(e.sample);  // a sample that would go non-finite leaves the state as it was, as in predict
      e.after = x_;
      e.omega = omega_;
      e.have_rate = have_rate_;
    }
    const double next = i + 1 < imu_count_ ? imu_entry(i + 1).sample.time_s : kInf;
    for (; j < meas_count_ && meas_entry(j).time_s < next; ++j) {
      const StoredMeasurement& s = meas_entry(j);
      if (pending && s.time_s > m.time_s) {
        result = dispatch(m);
        pending = false;
      }
      const UpdateResult r = dispatch(s);
      if (stored && s.id == m.id) result = r;
    }
    if (pending && m.time_s < next) {
      result = dispatch(m);
      pending = false;
    }
  }
  replaying_ = false;
  result.replayed = true;
  return result;
}

UpdateResult Ekf::handle(StoredMeasurement& m) noexcept {
  if (!initialised_) return {Status::rejected, kNotInitialised};
  m.id = next_id_++;
  if (m.time_s < time_s_) {
    if (!settings_.replay) return {Status::rejected, kLateNoReplay};
    return replay_from(m);
  }
  if (settings_.replay) store(m);
  return dispatch(m);
}

UpdateResult Ekf::record(NavSensor sensor, const UpdateResult& r, double time_s) noexcept {
  SensorHealth& h = health_[static_cast<std::size_t>(sensor)];
  if (r.status == Status::ok) {
    ++h.accepted;
    if (r.replayed) ++h.replayed;
    h.last_accepted_time_s = std::max(h.last_accepted_time_s, time_s);
    h.last_nis = r.mahalanobis_sq;
  } else if (r.reason == kGated) {
    ++h.rejected_gate;
  } else if (r.reason == kNotFinite || r.reason == kBadStd || r.reason == kBadCov ||
             r.reason == kNoLock || r.reason == kNoAxis || r.reason == kBadGeodetic) {
    ++h.rejected_invalid;
  } else if (r.reason == kTooOld || r.reason == kLateNoReplay) {
    ++h.rejected_late;
  } else {
    ++h.rejected_other;
  }
  return r;
}

SensorHealth Ekf::health(NavSensor sensor) const noexcept {
  SensorHealth h = health_[static_cast<std::size_t>(sensor)];
  h.healthy = initialised_ && settings_.sensor(sensor).enabled &&
              h.last_accepted_time_s >= time_s_ - settings_.sensor(sensor).timeout_s;
  return h;
}

bool Ekf::imu_healthy(double now_s) const noexcept {
  return initialised_ && now_s - time_s_ <= settings_.imu_timeout_s;
}

Vector12 Ekf::state12() const noexcept {
  Vector12 s;
  s.segment<3>(0) = x_.p;
  s.segment<3>(3) = euler_from_quaternion(x_.q);
  s.segment<3>(6) = x_.q.conjugate() * x_.v;
  s.segment<3>(9) = omega_;
  return s;
}

// ---- public updates: input checks, then time handling ---------------------------------------------

UpdateResult Ekf::update_dvl(const DvlMeasurement& m) noexcept {
  const NavSensor id = NavSensor::dvl;
  if (!settings_.sensor(id).enabled) return record(id, {Status::rejected, kDisabled}, m.time_s);
  if (!std::isfinite(m.time_s) || !m.velocity_m_s.allFinite())
    return record(id, {Status::rejected, kNotFinite}, m.time_s);
  if (!positive_finite(m.std_m_s)) return record(id, {Status::rejected, kBadStd}, m.time_s);
  if (!m.bottom_lock) return record(id, {Status::rejected, kNoLock}, m.time_s);
  return submit(id, Kind::dvl, &StoredMeasurement::dvl, m);
}

UpdateResult Ekf::update_depth(const DepthMeasurement& m) noexcept {
  const NavSensor id = NavSensor::depth;
  if (!settings_.sensor(id).enabled) return record(id, {Status::rejected, kDisabled}, m.time_s);
  if (!std::isfinite(m.time_s) || !std::isfinite(m.pressure_Pa))
    return record(id, {Status::rejected, kNotFinite}, m.time_s);
  if (!positive_finite(m.std_Pa)) return record(id, {Status::rejected, kBadStd}, m.time_s);
  return submit(id, Kind::depth, &StoredMeasurement::depth, m);
}

UpdateResult Ekf::update_gps(const GpsFix& m) noexcept {
  const NavSensor id = NavSensor::gps;
  if (!settings_.sensor(id).enabled) return record(id, {Status::rejected, kDisabled}, m.time_s);
  if (!std::isfinite(m.time_s) || !std::isfinite(m.lat_deg) || !std::isfinite(m.lon_deg) ||
      !std::isfinite(m.alt_m))
    return record(id, {Status::rejected, kNotFinite}, m.time_s);
  if (!positive_finite(m.horizontal_std_m) || !positive_finite(m.vertical_std_m))
    return record(id, {Status::rejected, kBadStd}, m.time_s);
  if (std::abs(m.lat_deg) > 90.0 || std::abs(m.lon_deg) > 180.0)
    return record(id, {Status::rejected, kBadGeodetic}, m.time_s);
  return submit(id, Kind::gps, &StoredMeasurement::gps, m);
}

UpdateResult Ekf::update_attitude(const AttitudeMeasurement& m) noexcept {
  const NavSensor id = NavSensor::attitude;
  if (!settings_.sensor(id).enabled) return record(id, {Status::rejected, kDisabled}, m.time_s);
  if (!std::isfinite(m.time_s) || !m.rpy_rad.allFinite())
    return record(id, {Status::rejected, kNotFinite}, m.time_s);
  if (!positive_finite(m.std_rad)) return record(id, {Status::rejected, kBadStd}, m.time_s);
  return submit(id, Kind::attitude, &StoredMeasurement::attitude, m);
}

UpdateResult Ekf::update_heading(const HeadingMeasurement& m) noexcept {
  const NavSensor id = NavSensor::heading;
  if (!settings_.sensor(id).enabled) return record(id, {Status::rejected, kDisabled}, m.time_s);
  if (!std::isfinite(m.time_s) || !std::isfinite(m.heading_rad))
    return record(id, {Status::rejected, kNotFinite}, m.time_s);
  if (!positive_finite(m.std_rad)) return record(id, {Status::rejected, kBadStd}, m.time_s);
  return submit(id, Kind::heading, &StoredMeasurement::heading, m);
}

UpdateResult Ekf::update_position(const PositionFix& m) noexcept {
  const NavSensor id = NavSensor::position;
  if (!settings_.sensor(id).enabled) return record(id, {Status::rejected, kDisabled}, m.time_s);
  if (!std::isfinite(m.time_s) || !m.position.allFinite() || !m.covariance_m2.allFinite())
    return record(id, {Status::rejected, kNotFinite}, m.time_s);
  const Matrix3& c = m.covariance_m2;
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + c.cwiseAbs().maxCoeff()) ||
      Eigen::LLT<Matrix3>(c).info() != Eigen::Success)
    return record(id, {Status::rejected, kBadCov}, m.time_s);
  if (m.frame == PositionFrame::geodetic &&
      (std::abs(m.position.x()) > 90.0 || std::abs(m.position.y()) > 180.0))
    return record(id, {Status::rejected, kBadGeodetic}, m.time_s);
  return submit(id, Kind::position, &StoredMeasurement::position, m);
}

}  // namespace mvp
