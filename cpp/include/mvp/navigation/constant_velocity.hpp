#pragma once
// A constant-velocity Kalman filter for position fixes (e.g. acoustic USBL / Water Linked U-GPS
// positions): the small filter to smooth and gate a stream of fixes when nothing else is known.
//
// State x = (p, v) ∈ R⁶, position and velocity in the fixes' frame (NED or any local Cartesian
// frame), m and m/s. Motion: white-noise acceleration of spectral density q per axis (m²/s³;
// Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to Tracking and Navigation", §6.2.2):
//     F(Δ) = [I  ΔI; 0  I],   Q(Δ) = q [Δ³/3 I  Δ²/2 I;  Δ²/2 I  Δ I].
// Measurement: z = p + n, n ~ N(0, R) with R the fix's own 3×3 covariance.
// Update: innovation y = z − p̂, S = P_pp + R, NIS = yᵀ S⁻¹ y (χ² with 3 degrees of freedom when the
// filter is consistent: E[NIS] = 3); a fix with NIS above the χ²₃ quantile of gate_probability is
// rejected (gating on by default). K = P Hᵀ S⁻¹ and the Joseph form
//     P⁺ = (I − K H) P (I − K H)ᵀ + K R Kᵀ
// keep P symmetric positive definite. The first fix initialises p = z, v = 0, P = diag(R, σ_v² I).
//
// Fixes must come in time order: one stamped before the filter's time is rejected (this filter keeps
// no history to replay). Real time: update() and predict() are noexcept and allocate nothing.

#include <cstdint>

#include "mvp/core/status.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

struct ConstantVelocitySettings {
  double acceleration_noise_m2_s3 = 0.05;  ///< q, white-acceleration spectral density per axis (> 0)
  double initial_velocity_std_m_s = 1.0;   ///< σ_v of the first velocity, m/s (> 0)
  bool gating = true;                      ///< reject fixes outside the χ² gate
  double gate_probability = 0.999;         ///< the gate's χ²₃ probability, in (0, 1)
};

/// Outcome of one fix.
struct ConstantVelocityUpdate {
  Status status = Status::ok;        ///< ok (fused) or rejected
  const char* reason = "";           ///< static text: "fused", "initialised", "outside the gate", ...
  double nis = 0.0;                  ///< yᵀ S⁻¹ y (0 when not computed)
  Vector3 innovation_m = Vector3::Zero();      ///< y = z − p̂ (prediction at the fix time), m
  Matrix3 innovation_covariance_m2 = Matrix3::Zero();  ///< S, m²
};

class ConstantVelocityFilter {
 public:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;

  /// Throws ConfigError naming every bad field (`acceleration_noise_m2_s3 = -1: must be > 0 ...`).
  explicit ConstantVelocityFilter(const ConstantVelocitySettings& settings = {});

  /// Forgets everything: the next fix initialises.
  void reset() noexcept;
  /// Fuses a fix of `position_m` with covariance `covariance_m2` (symmetric positive definite)
  /// taken at `time_s`. Rejected (state unchanged but predicted to time_s when the time is valid):
  /// non-finite values, a covariance that is not positive definite, a stamp before the filter's
  /// time, an NIS above the gate.
  ConstantVelocityUpdate update(double time_s, const Vector3& position_m,
                                const Matrix3& covariance_m2) noexcept;
  /// Predicts to a later time (no-op before the first fix). `fallback` for a non-finite time or one
  /// before the filter's time (state unchanged).
  Status predict(double time_s) noexcept;

  bool initialized() const noexcept { return initialized_; }
  double time_s() const noexcept { return time_s_; }
  Vector3 position() const noexcept { return x_.head<3>(); }
  Vector3 velocity() const noexcept { return x_.tail<3>(); }
  const Vector6d& state() const noexcept { return x_; }
  const Matrix6d& covariance() const noexcept { return p_; }
  double gate_threshold() const noexcept { return gate_; }
  const ConstantVelocitySettings& settings() const noexcept { return settings_; }
  std::int64_t fused() const noexcept { return fused_; }
  std::int64_t rejected() const noexcept { return rejected_; }

 private:
  ConstantVelocitySettings settings_;
  double gate_ = 0.0;
  bool initialized_ = false;
  double time_s_ = 0.0;
  Vector6d x_ = Vector6d::Zero();
  Matrix6d p_ = Matrix6d::Zero();
  std::int64_t fused_ = 0, rejected_ = 0;
};

}  // namespace mvp
