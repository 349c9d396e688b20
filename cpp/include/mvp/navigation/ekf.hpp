#pragma once
// Error-state extended Kalman filter for an AUV, driven by the IMU, with DVL, depth, GPS, AHRS and
// external position (USBL) updates, sensor mounting offsets, masks, gating, health and late-measurement
// replay. Frames (DESIGN.md): world NED, body FRD at the CG, quaternions body → NED.
//
// Nominal state x = (p, v, q, b_g, b_a, s, b_ψ, b_d): CG position p (NED, m), CG velocity v (NED, m/s),
// attitude q (body → NED, R = R(q)), gyro bias b_g (body axes, rad/s), accelerometer bias b_a (body
// axes, m/s²), and three constant errors of the aiding sensors: the DVL scale factor s (0.01 = the DVL
// reads 1 % fast), the heading bias b_ψ of the AHRS / compass (rad) and the depth sensor's offset b_d
// (m). Error state (kNavErrorStates = 18): δx = (δp, δv, δθ, δb_g, δb_a, δs, δb_ψ, δb_d), the
// attitude error LOCAL (body axes): q_true = q ⊗ Exp(δθ),  p_true = p + δp, ... (Solà, "Quaternion
// kinematics for the error-state Kalman filter", 2017, §5 and §7 with local angular errors).
// The sensor errors are random constants with an optional random walk (ṡ = n_s, ḃ_ψ = n_ψ,
// ḃ_d = n_d); an initial 1σ of 0 with no walk holds the state at 0 (its covariance rows stay 0: the
// filter is then the plain 15-state one for that sensor). Observability: s from the DVL against an
// absolute velocity (GPS or USBL positions while moving), b_ψ from the AHRS yaw against a heading the
// filter gets otherwise (GPS track with DVL, gyro), b_d from depth against GPS height; submerged
// with DVL + AHRS + depth alone none of them is observable and each stays at its prior σ.
//
// IMU (mount R_i, r_i in the body frame). Body rate and CG specific force from a sample (ω_m, f_m):
//   ω = R_i ω_m − b_g,   f = R_i f_m − ω × (ω × r_i) − ω̇ × r_i − b_a
// with ω̇ = (ω_k − ω_{k−1}) / dt from consecutive samples (0 for the first after initialise). Both
// lever-arm terms matter on a vehicle that spins up fast (the articulated AUV's servo-driven heading
// steps: ω̇ ~ 1 rad/s² on a 5 cm offset is 5 cm/s², which the DVL then rejects as outliers). The
// difference adds no velocity noise over time: its integral telescopes to (n_k − n_0) × r_i, so Q
// is unchanged; the biases cancel in it, so it has no Jacobian. Kinematics, gravity g_n = (0, 0, g)
// in NED:
//   ṗ = v,   v̇ = R f + g_n,   q̇ = ½ q ⊗ (0, ω),   ḃ_g = n_bg,   ḃ_a = n_ba.
// predict() integrates from the filter time to the sample's time_s (dt) with the sample held over the
// interval: q⁺ = q ⊗ Exp(ω dt), a = R(q ⊗ Exp(ω dt/2)) f + g_n, v⁺ = v + a dt, p⁺ = p + v dt + ½ a dt².
// Error dynamics  δẋ = A δx + G n:
//   δṗ = δv,  δv̇ = −R [f]× δθ − R δb_a − R n_a,  δθ̇ = −[ω]× δθ − δb_g − n_g,  δḃ_g = n_bg,  δḃ_a = n_ba,
//   δṡ = n_s,  δḃ_ψ = n_ψ,  δḃ_d = n_d,
// discretised as Φ = I + A dt (+ the dt² terms of δp in δθ and δb_a, and Φ_θθ = Exp(ω dt)ᵀ), and
// Q_d = diag(0, σ_a² dt I, σ_g² dt I, σ_bg² dt I, σ_ba² dt I, σ_s² dt, σ_ψ² dt, σ_d² dt) from the noise
// densities (settings).
//
// Measurement models (sensor mount (R_m, r) in the body frame; ω the current body rate):
//   DVL        z = (1 + s) R_mᵀ (Rᵀ v + ω × r)                 (sensor frame, m/s; 3 axes, masked)
//   depth      z = p_z + (R r)_z + b_d, from z_meas = (P − P_atm) / (ρ g)                   (m; 1)
//   GPS        z = p + R r, from (lat, lon, alt) → NED about the datum (geodesy.hpp)  (m; n, e, d)
//   position   z = p + R r (USBL; NED or geodetic input, NED covariance)              (m; n, e, d)
//   attitude   z = ZYX Euler angles of R R_m, yaw + b_ψ (rad; roll, pitch, yaw; residual wrapped)
//   heading    z = yaw of R R_m + b_ψ (rad; residual wrapped)
// An AHRS that reports its whole heading budget as the yaw σ (the simulator's does, as a datasheet
// figure is): with heading_std_includes_bias the filter fuses the white part σ_w² = σ² − σ_bψ²
// (floored at (σ/10)²), since b_ψ is already a state of σ_bψ: counted once, not twice.
// Each update: residual r = z − h(x), H = ∂h/∂δx, S = H P Hᵀ + R_z, Mahalanobis d² = rᵀ S⁻¹ r gated
// against the chi-square quantile of the masked dimension (gate_probability), K = P Hᵀ S⁻¹,
// P⁺ = (I − K H) P (I − K H)ᵀ + K R_z Kᵀ, which for this optimal K is P − K S Kᵀ, computed as
// P − W Wᵀ with W = P Hᵀ L⁻ᵀ (S = L Lᵀ, the factorisation the gate used; then symmetrised),
// injection x ⊕ K r and the attitude-reset Jacobian G = I − ½ [δθ]× applied to P.
//
// Time. The filter time is the time of the last IMU sample. A measurement stamped at or after it is
// fused at once (it waits at most one IMU interval). One stamped BEFORE it (late) is, with replay on
// (default), fused at its own time: the filter rewinds to the history snapshot of the IMU interval that
// holds the stamp, fuses it, and replays the stored IMU samples and the later stored measurements to
// the present. Older than the history, or with replay off: rejected with a reason, never fused at the
// wrong time. History sizes are fixed at construction.
//
// Real time: predict(), every update_*() and the accessors are noexcept and allocate nothing; they
// return an UpdateResult (status + static reason). Construction and initialise*() throw
// ConfigError / InputError (core/error.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mvp/config/vehicle.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/core/status.hpp"
#include "mvp/core/types.hpp"
#include "mvp/sensors/geodesy.hpp"
#include "mvp/sensors/imu_spec.hpp"
#include "mvp/sensors/measurements.hpp"

namespace mvp {

/// Dimension of the error state δx (header comment).
constexpr int kNavErrorStates = 18;
using NavErrorVector = Eigen::Matrix<double, kNavErrorStates, 1>;
using NavErrorMatrix = Eigen::Matrix<double, kNavErrorStates, kNavErrorStates>;
/// A measurement Jacobian ∂h/∂δx of up to 3 rows, and of one row.
using NavJacobian = Eigen::Matrix<double, 3, kNavErrorStates>;
using NavJacobianRow = Eigen::Matrix<double, 1, kNavErrorStates>;

/// First index of each error-state block in δx: 3 each up to accel_bias, then 1 each.
enum class NavBlock : int {
  position = 0,
  velocity = 3,
  attitude = 6,
  gyro_bias = 9,
  accel_bias = 12,
  dvl_scale_factor = 15,
  heading_bias = 16,
  depth_bias = 17,
};
/// Size of a block (3 or 1).
constexpr int block_size(NavBlock b) noexcept { return static_cast<int>(b) < 15 ? 3 : 1; }

/// The aiding sensors, one slot each in the filter.
enum class NavSensor : int { dvl = 0, depth, gps, attitude, heading, position };
constexpr int kNumNavSensors = 6;
const char* to_string(NavSensor sensor) noexcept;

/// Settings of one aiding sensor.
struct NavSensorSettings {
  Pose mount;                                   ///< sensor frame in the body frame (lever arm, m)
  bool enabled = true;                          ///< false: every measurement is rejected
  /// Axes to fuse (robot_localization's mask): DVL x y z (sensor frame); GPS / position n e d;
  /// attitude roll pitch yaw; depth and heading use mask[0].
  std::array<bool, 3> mask{{true, true, true}};
  double timeout_s = 5.0;                       ///< no accepted measurement for longer: unhealthy (> 0)
  /// What a calibration found about the readings (the vehicle file's `calibration:`), undone on
  /// each: every measurement is fused at its stamp minus time_offset_s (a positive offset makes it
  /// late: fused by replay); the DVL's velocity (and its σ) divided by scale_factor; zero_offset_m
  /// subtracted from the depth. Defaults: no correction.
  ReadingCalibration calibration;
};

/// Filter settings. The IMU defaults are those of the `mems` preset (EkfSettings::preset("mems"),
/// the Xsens MTi-630 class unit of sensors/imu_spec.hpp, a test holds them equal).
struct EkfSettings {
  // --- IMU -------------------------------------------------------------------------------------
  Pose imu_mount;                                  ///< IMU frame in the body frame
  /// The IMU's calibration (the vehicle file's `calibration:`): its gyro_bias_rad_s and
  /// accel_bias_m_s2 (sensor frame) are subtracted from every sample before the mount turns it,
  /// as every reading's calibration is undone; the bias states b_g, b_a then hold what is left
  /// (the in-run drift, or a turn-on bias that changed since), their initial σ kept.
  ReadingCalibration imu_calibration;
  double gyro_noise_rad_s_sqrtHz = 1.2217e-4;      ///< angle random walk σ_g, rad/s/√Hz (> 0)
  double accel_noise_m_s2_sqrtHz = 5.8840e-4;      ///< velocity random walk σ_a, m/s²/√Hz (> 0)
  double gyro_bias_walk_rad_s2_sqrtHz = 3.1667e-6; ///< gyro bias random walk σ_bg, rad/s²/√Hz (≥ 0)
  double accel_bias_walk_m_s3_sqrtHz = 8.0071e-6;  ///< accel bias random walk σ_ba, m/s³/√Hz (≥ 0)
  double gyro_bias_std_rad_s = 1.0e-3;             ///< initial 1σ of b_g, rad/s (> 0)
  double accel_bias_std_m_s2 = 1.9613e-2;          ///< initial 1σ of b_a, m/s² (> 0)
  double imu_timeout_s = 0.5;                      ///< IMU silence beyond this: unhealthy, s (> 0)
  /// Full-scale ranges: a sample beyond them is physically impossible for the unit and rejected.
  double gyro_range_rad_s = 34.906585;             ///< per-axis angular rate, rad/s (> 0; 2000 °/s)
  double accel_range_m_s2 = 98.0665;               ///< per-axis specific force, m/s² (> 0; 10 g)
  // --- aiding sensors' constant errors (error states 15, 16, 17) ----------------------------------
  // Defaults 0: a filter told nothing about its DVL, AHRS or depth sensor estimates no such error
  // (the plain 15-state filter). from_vehicle() sets the σ from the vehicle's sensor presets / specs
  // (sensors/aiding_spec.hpp: the a50's 1.01 %, the mems AHRS's 1°, the depth `bias_m`), the same
  // figures the simulator draws its per-run constants from. The walks stay 0 (the simulated errors
  // are constants); a real unit whose scale drifts with water properties may set one.
  double dvl_scale_factor_std = 0.0;               ///< initial 1σ of s, fraction (0.01 = 1 %; ≥ 0)
  double dvl_scale_factor_walk_1_s_sqrtHz = 0.0;   ///< random walk of s, 1/s/√Hz = 1/√s (≥ 0)
  double heading_bias_std_rad = 0.0;               ///< initial 1σ of b_ψ, rad (≥ 0)
  double heading_bias_walk_rad_s_sqrtHz = 0.0;     ///< random walk of b_ψ, rad/s/√Hz (≥ 0)
  double depth_bias_std_m = 0.0;                   ///< initial 1σ of b_d, m (≥ 0)
  double depth_bias_walk_m_s_sqrtHz = 0.0;         ///< random walk of b_d, m/s/√Hz (≥ 0)
  /// The yaw σ an attitude / heading measurement reports is its whole error budget, b_ψ included
  /// (as a datasheet's "heading 1°" is): fuse the white part √(σ² − heading_bias_std_rad²), floored
  /// at σ/10. false: the reported σ is the white noise alone.
  bool heading_std_includes_bias = true;
  double gravity_m_s2 = kGravity;                  ///< g, m/s² (> 0)
  // --- environment -----------------------------------------------------------------------------
  double water_density_kg_m3 = 1025.0;             ///< ρ for pressure → depth, kg/m³ (> 0)
  double atmospheric_pressure_Pa = 101325.0;       ///< surface pressure, Pa (≥ 0)
  /// Datum of the local NED frame for GPS and geodetic fixes; unset: the first GPS fix used by
  /// initialise_from_gps() (geodetic measurements before a datum exists are rejected).
  std::optional<GeodeticPosition> datum;
  // --- gating and time ------------------------------------------------------------------------
  bool gating = true;                              ///< Mahalanobis gate on every update
  double gate_probability = 0.999;                 ///< chi-square quantile of the gate, in (0, 1)
  bool replay = true;                              ///< fuse late measurements by rewind and replay
  int history_length = 400;                        ///< IMU samples kept for replay (≥ 1)
  int measurement_history_length = 200;            ///< measurements kept for replay (≥ 1)
  // --- sensors ---------------------------------------------------------------------------------
  std::array<NavSensorSettings, kNumNavSensors> sensors{};  ///< indexed by NavSensor

  NavSensorSettings& sensor(NavSensor s) { return sensors[static_cast<std::size_t>(s)]; }
  const NavSensorSettings& sensor(NavSensor s) const {
    return sensors[static_cast<std::size_t>(s)];
  }
  /// Throws ConfigError listing every violation (`ekf.gyro_noise_rad_s_sqrtHz = -1: must be > 0`).
  void validate() const;
  /// Settings from a vehicle: the mounts of its imu, dvl, depth, gps, ahrs (attitude and heading) and
  /// usbl (position) sensors, and its IMU's figures as the simulator reads the same entry: the
  /// `preset` (sensors/imu_spec.hpp) first, then the `specs` on top (apply_imu_spec); without a
  /// preset only the figures the specs give replace the defaults. Likewise the sensor errors: the
  /// DVL's `scale_error` → dvl_scale_factor_std, the AHRS's `heading_bias_rad` →
  /// heading_bias_std_rad, the depth sensor's `bias_m` → depth_bias_std_m (presets in
  /// sensors/aiding_spec.hpp, then specs). The first sensor of each type counts; sensors the
  /// vehicle lacks keep their defaults. Throws ConfigError (`sensors.<name>.preset`) for an unknown
  /// IMU, DVL or AHRS preset.
  static EkfSettings from_vehicle(const Vehicle& vehicle);
  /// The IMU noise model from a unit's figures: σ_g, σ_a the noise densities; the bias walks from the
  /// Gauss–Markov in-run bias as σ_β √(2/τ); the initial bias σ from the turn-on bias (kept when 0).
  void apply_imu_spec(const ImuSpec& spec);
  /// IMU presets (sensors/imu_spec.hpp, the same units as the simulator's ImuSettings::preset):
  /// `mems` (Xsens MTi-630 class: gyro 1.22e-4 rad/s/√Hz, accel 60 µg/√Hz) and `tactical`
  /// (Honeywell HG1700 class: angle random walk 0.125°/√h = 3.64e-5 rad/s/√Hz, gyro bias 1°/h,
  /// accel bias 1 mg); the rest at defaults. Throws ConfigError otherwise.
  static EkfSettings preset(const std::string& name);
};

/// A known initial state (initialise()).
struct EkfInitialState {
  double time_s = 0.0;
  Vector3 position_m = Vector3::Zero();            ///< CG, NED, m
  Vector3 velocity_m_s = Vector3::Zero();          ///< CG, NED, m/s
  Quaternion orientation = Quaternion::Identity(); ///< body → NED (normalised on use)
  Vector3 gyro_bias_rad_s = Vector3::Zero();
  Vector3 accel_bias_m_s2 = Vector3::Zero();
  double dvl_scale_factor = 0.0;    ///< s (its 1σ: EkfSettings::dvl_scale_factor_std)
  double heading_bias_rad = 0.0;    ///< b_ψ, rad (1σ: heading_bias_std_rad)
  double depth_bias_m = 0.0;        ///< b_d, m (1σ: depth_bias_std_m)
  Vector3 position_std_m = Vector3::Constant(1.0);  ///< 1σ, NED, m (> 0)
  Vector3 velocity_std_m_s = Vector3::Constant(0.1);
  Vector3 attitude_std_rad = Vector3::Constant(0.02);  ///< 1σ of δθ (body axes), rad
};

/// Outcome of one predict or update.
struct UpdateResult {
  Status status = Status::ok;
  const char* reason = "";            ///< static text; empty when ok
  int dimension = 0;                  ///< rows fused (after mask and validity)
  double mahalanobis_sq = 0.0;        ///< rᵀ S⁻¹ r (the NIS); 0 when not computed
  double gate = 0.0;                  ///< the chi-square threshold it was compared with
  bool replayed = false;              ///< a late measurement fused by rewind and replay
};

/// Counters and health of one sensor (updates only; replayed re-fusions are not counted again).
struct SensorHealth {
  long accepted = 0;
  long rejected_gate = 0;       ///< outliers (Mahalanobis gate)
  long rejected_invalid = 0;    ///< NaN/Inf, non-positive std, no bottom lock, nothing valid...
  long rejected_late = 0;       ///< older than the history, or late with replay off
  long rejected_other = 0;      ///< disabled, not initialised, no datum, singular S
  long replayed = 0;            ///< late measurements fused by replay
  double last_accepted_time_s = -kInf;
  double last_nis = 0.0;        ///< Mahalanobis d² of the last accepted update
  bool healthy = false;         ///< accepted within timeout_s of the filter time
};

class Ekf {
 public:
  /// Validates the settings (ConfigError) and sizes every workspace. Not initialised yet.
  explicit Ekf(const EkfSettings& settings = {});

  /// Start from a known state. Throws InputError naming the field for NaN or a non-positive std.
  void initialise(const EkfInitialState& initial);
  /// Start at the surface from a GPS fix and an AHRS attitude (their mounts from the settings), at
  /// rest (velocity 1σ velocity_std_m_s). The attitude covariance is the AHRS's Euler-angle σ turned
  /// into δθ (body axes); its yaw error is the heading bias's (−b_ψ) plus the white part, so δθ and
  /// δb_ψ start correlated. Sets the datum to the fix when none is set. Throws InputError for
  /// invalid fixes.
  void initialise_from_gps(const GpsFix& fix, const AttitudeMeasurement& attitude,
                           double velocity_std_m_s = 0.2);
  bool initialised() const noexcept { return initialised_; }

  // ---- real time ------------------------------------------------------------------------------
  UpdateResult predict(const ImuSample& imu) noexcept;
  UpdateResult update_dvl(const DvlMeasurement& m) noexcept;
  UpdateResult update_depth(const DepthMeasurement& m) noexcept;
  UpdateResult update_gps(const GpsFix& m) noexcept;
  UpdateResult update_attitude(const AttitudeMeasurement& m) noexcept;
  UpdateResult update_heading(const HeadingMeasurement& m) noexcept;
  UpdateResult update_position(const PositionFix& m) noexcept;

  double time_s() const noexcept { return time_s_; }
  const Vector3& position() const noexcept { return x_.p; }
  const Vector3& velocity() const noexcept { return x_.v; }
  const Quaternion& orientation() const noexcept { return x_.q; }
  Vector3 rpy() const noexcept { return euler_from_quaternion(x_.q); }
  const Vector3& gyro_bias() const noexcept { return x_.bg; }
  const Vector3& accel_bias() const noexcept { return x_.ba; }
  /// The aiding sensors' constant errors (header comment) and their 1σ (√ of the diagonal of P).
  double dvl_scale_factor() const noexcept { return x_.s; }
  double dvl_scale_factor_std() const noexcept { return std_of(NavBlock::dvl_scale_factor); }
  double heading_bias() const noexcept { return x_.bpsi; }
  double heading_bias_std() const noexcept { return std_of(NavBlock::heading_bias); }
  double depth_bias() const noexcept { return x_.bd; }
  double depth_bias_std() const noexcept { return std_of(NavBlock::depth_bias); }
  /// Bias-corrected body rate of the last IMU sample, rad/s.
  const Vector3& angular_rate() const noexcept { return omega_; }
  /// The kNavErrorStates² error-state covariance (block order NavBlock).
  const NavErrorMatrix& covariance() const noexcept { return x_.P; }
  /// The controller's 12-vector: x y z roll pitch yaw (NED, rad) and u v w p q r (body, m/s, rad/s).
  Vector12 state12() const noexcept;
  /// Health and counters of a sensor, against the current filter time.
  SensorHealth health(NavSensor sensor) const noexcept;
  /// The IMU's health: a sample within imu_timeout_s of now_s (the caller's clock).
  bool imu_healthy(double now_s) const noexcept;
  /// Earliest stamp a late measurement may carry to be replayed (the history's reach).
  double replay_horizon_s() const noexcept;
  /// Chi-square gate for a measurement dimension 1..3 (0 outside).
  double gate(int dimension) const noexcept {
    return dimension >= 1 && dimension <= 3 ? gates_[static_cast<std::size_t>(dimension)] : 0.0;
  }
  const EkfSettings& settings() const noexcept { return settings_; }
  const std::optional<LocalNed>& local_ned() const noexcept { return ned_; }

  /// Measurement prediction h(x) and Jacobian H (3 × kNavErrorStates; rows beyond the model's
  /// dimension zero) of each model at the current state, for tests and tools (ω = angular_rate()).
  void dvl_model(Vector3& h, NavJacobian& H) const noexcept;
  void depth_model(double& h, NavJacobianRow& H) const noexcept;
  void position_model(const Pose& mount, Vector3& h, NavJacobian& H) const noexcept;
  /// ZYX Euler angles of the frame mounted at `mount` (the attitude or the heading sensor's), the
  /// heading bias added to the yaw.
  void attitude_model(const Pose& mount, Vector3& h, NavJacobian& H) const noexcept;
  /// The nominal state ⊕ δx (for numeric-Jacobian tests): the filter itself is unchanged.
  Ekf perturbed(const NavErrorVector& dx) const;

 private:
  struct Nominal {
    Vector3 p = Vector3::Zero();
    Vector3 v = Vector3::Zero();
    Quaternion q = Quaternion::Identity();
    Vector3 bg = Vector3::Zero();
    Vector3 ba = Vector3::Zero();
    double s = 0.0, bpsi = 0.0, bd = 0.0;
    NavErrorMatrix P = NavErrorMatrix::Identity();
    bool finite() const noexcept {
      return p.allFinite() && v.allFinite() && q.coeffs().allFinite() && bg.allFinite() &&
             ba.allFinite() && std::isfinite(s + bpsi + bd) && P.allFinite();
    }
  };
  /// One IMU sample with the state right after it was applied (before any measurement stamped
  /// at or after its time was fused): the restart points of replay.
  struct ImuEntry {
    ImuSample sample;
    Nominal after;
    Vector3 omega = Vector3::Zero();
    bool have_rate = false;
  };
  enum class Kind : unsigned char { dvl, depth, gps, attitude, heading, position };
  /// A measurement kept for replay (every kind in its own field: plain copies, no allocation).
  struct StoredMeasurement {
    Kind kind = Kind::dvl;
    double time_s = 0.0;
    std::uint64_t id = 0;
    DvlMeasurement dvl;
    DepthMeasurement depth;
    GpsFix gps;
    AttitudeMeasurement attitude;
    HeadingMeasurement heading;
    PositionFix position;
  };

  /// The common tail of the public updates, after their input checks: m goes into its field of a
  /// StoredMeasurement, through handle() (in order, late with replay, or rejected) and is recorded.
  template <class M>
  UpdateResult submit(NavSensor sensor, Kind kind, M StoredMeasurement::*field, const M& m) noexcept {
    StoredMeasurement s;
    s.kind = kind;
    s.time_s = m.time_s - settings_.sensor(sensor).calibration.time_offset_s;  // the true time
    s.*field = m;
    return record(sensor, handle(s), s.time_s);
  }
  UpdateResult dispatch(const StoredMeasurement& m) noexcept;
  UpdateResult handle(StoredMeasurement& m) noexcept;
  UpdateResult fuse_dvl(const DvlMeasurement& m) noexcept;
  UpdateResult fuse_depth(const DepthMeasurement& m) noexcept;
  UpdateResult fuse_gps(const GpsFix& m) noexcept;
  UpdateResult fuse_attitude(const AttitudeMeasurement& m, bool heading_only) noexcept;
  UpdateResult fuse_position(const PositionFix& m) noexcept;
  UpdateResult fuse_position_ned(const Pose& mount, const Vector3& z, const Matrix3& cov,
                                 const std::array<bool, 3>& mask) noexcept;
  /// 1σ of a one-state block (√ of its diagonal entry of P).
  double std_of(NavBlock b) const noexcept {
    const int i = static_cast<int>(b);
    return std::sqrt(std::max(0.0, x_.P(i, i)));
  }
  /// The yaw variance to fuse for a reported yaw σ (heading_std_includes_bias).
  double yaw_variance(double reported_std_rad) const noexcept;
  /// The common update over the selected rows of a 3-row model.
  UpdateResult correct(const Vector3& residual, const NavJacobian& H,
                       const Matrix3& R, const std::array<bool, 3>& use) noexcept;
  /// One IMU step of the nominal state and P. Returns false, the filter untouched, when the state
  /// or the covariance would become non-finite.
  bool propagate(const ImuSample& imu) noexcept;
  void store(const StoredMeasurement& m) noexcept;
  UpdateResult replay_from(const StoredMeasurement& m) noexcept;
  UpdateResult record(NavSensor sensor, const UpdateResult& r, double time_s) noexcept;
  void push_imu_entry(const ImuSample& sample) noexcept;
  ImuEntry& imu_entry(int i) noexcept {
    return imu_history_[static_cast<std::size_t>((imu_head_ + i) % static_cast<int>(imu_history_.size()))];
  }
  StoredMeasurement& meas_entry(int i) noexcept {
    return meas_history_[static_cast<std::size_t>((meas_head_ + i) % static_cast<int>(meas_history_.size()))];
  }

  EkfSettings settings_;
  std::array<double, 4> gates_{};
  std::optional<LocalNed> ned_;
  bool initialised_ = false;
  bool replaying_ = false;
  Nominal x_;
  double time_s_ = 0.0;
  Vector3 omega_ = Vector3::Zero();
  bool have_rate_ = false;  ///< omega_ is a sample's rate (for ω̇ by difference), not the start's 0
  NavErrorMatrix Qc_ = NavErrorMatrix::Zero();  ///< noise densities squared, per block (dt applied in predict)
  std::array<SensorHealth, kNumNavSensors> health_{};
  // Ring buffers (capacity fixed in the constructor).
  std::vector<ImuEntry> imu_history_;
  int imu_head_ = 0;   ///< index of the oldest entry
  int imu_count_ = 0;
  std::vector<StoredMeasurement> meas_history_;  ///< sorted by time within the ring
  int meas_head_ = 0;
  int meas_count_ = 0;
  double dropped_time_s_ = -kInf;  ///< stamp of the newest measurement dropped from the ring
  std::uint64_t next_id_ = 1;
};

}  // namespace mvp
