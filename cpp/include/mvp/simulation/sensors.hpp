#pragma once
// Simulated navigation sensors: IMU, DVL, pressure depth, GPS and AHRS, sampled from the simulator's
// true state. Each model has its own rate (the sample times follow the simulation time), its own
// seeded random stream (deterministic for a seed) and a mounting pose (sensor frame in the body frame,
// about the CG; Pose maps sensor coordinates to body ones, r = mount.position_m, R_m = mount.rotation).
//
// Frames: world NED (non-rotating: the simulator neglects the Earth's rotation, so no gyro sees it),
// body FRD, R = R(q) body → NED, ν = (v, ω) body velocities over the ground, a = v̇ + ω × v the CG's
// acceleration in body axes, ω̇ the angular acceleration, g_n = (0, 0, g) (kGravity).
//
// Noise conventions (all "1σ"). A white-noise density N (unit/√Hz) sampled every Δt = 1/rate gives
// independent samples of standard deviation N/√Δt. A bias is b = b₀ + β(t): b₀ ~ N(0, turn_on²) drawn
// once per axis when the model is built (turn-on bias, "bias repeatability"), β a first-order
// Gauss–Markov process that starts at 0, with stationary std σ_β = bias_instability and correlation
// time τ:   β_{k+1} = e^{−Δt/τ} β_k + σ_β √(1 − e^{−2Δt/τ}) w_k,  w_k ~ N(0, 1).
// For lags Δ ≪ τ it is a random walk: Var[β(t+Δ) − β(t)] ≈ 2 σ_β² Δ/τ (rate random walk density
// σ_β √(2/τ)); for Δ ≫ τ its variance saturates at σ_β² (the bias-instability floor).
// Other "bias" and "scale" figures are likewise 1σ constants drawn per model at construction.
//
// Outputs are the navigation filter's measurement structs (sensors/measurements.hpp), each with
// the 1σ the sensor itself would report (its white noise; biases and scale errors are not in it).
//
// Models (the sensor at r, turned by R_m):
//   IMU    ω_m = R_mᵀ ω + b_g + n_g
//          f_m = R_mᵀ (a + ω̇ × r + ω × (ω × r) − Rᵀ g_n) + b_a + n_a     (specific force; at rest
//          and level f = (0, 0, −g): the accelerometer senses the upward reaction to gravity)
//          The true ω_m, f_m are averaged over the sample interval (trapezoid over every truth the
//          model is shown: call poll() every simulation step), as an integrating IMU reports them.
//   DVL    v_m = (1 + s) R_mᵀ (v + ω × r) + n_v  over the ground, s ~ N(0, scale_error²) per unit,
//          when bottom-locked: altitude h = seafloor_depth_m − (p + R r)_z (flat seafloor) within
//          [min_altitude_m, max_altitude_m] and no random dropout (probability per ping).
//   depth  d = (p + R r)_z + b + n (sensor depth, m, + down), reported as the absolute pressure
//          p_atm + ρ g d (Pa; σ_Pa = ρ g noise_m).
//   GPS    antenna position p + R r (NED about the datum) + n (horizontal, vertical), converted to
//          WGS84 latitude, longitude and height with the datum (sensors/geodesy.hpp), only while
//          the antenna depth (p + R r)_z ≤ max_depth_m (it must be at, or above, the surface).
//   USBL   transponder position p + R r (NED) + n, σ = √(σ₀² + (k ρ)²) with ρ the slant range from the
//          topside transceiver, delivered latency_s after its stamp (UsblModel below).
//   MAG    m = W R_mᵀ Rᵀ B_ned + h + n (T, sensor frame): B_ned the environment's Earth field
//          (sensors/geodesy.hpp earth_magnetic_field), W = I + D the soft iron (D symmetric, each
//          entry ~ N(0, soft_iron²) per run, plus the mount error's), h the hard iron (per axis
//          ~ N(0, hard_iron_T²) per run, plus the mount error's); W must stay positive definite.
//   AHRS   the sensor frame's attitude R R_m, reported as ZYX Euler angles with noise on roll and
//          pitch (attitude_noise_rad) and on yaw (heading_noise_rad) plus a heading bias b_ψ; its
//          reported yaw σ is the whole budget √(heading_noise² + heading_bias²).
//
// Presets (see docs/navigation_sensors.md for each figure's source):
//   IMU  `mems`      Xsens MTi-630 class MEMS AHRS/IMU (datasheet: gyro noise 0.007 °/s/√Hz, in-run
//                    bias stability 8 °/h; accelerometer noise 60 µg/√Hz, in-run bias 10 µg); its
//                    heading comes from a magnetic AHRS (AHRS preset `mems`: 1° heading, 0.2°
//                    roll/pitch, MTi-630 datasheet).
//        `tactical`  Honeywell HG1700-AG58 class tactical IMU (published: gyro bias 1 °/h, angle
//                    random walk 0.125 °/√h, accelerometer bias 1 mg); no magnetic heading: the
//                    navigation holds heading with the gyro after a GPS-aided alignment.
//   DVL  `a50`       Water Linked DVL A50 (datasheet: long-term accuracy ±1.01 %, altitude 0.05–50 m,
//                    2–15 Hz); `dvl_0p2` a 0.2 %-class DVL after the Teledyne RDI Workhorse Navigator
//                    600 kHz (±0.2 % ±0.1 cm/s, altitude 0.7–90 m).
// Figures a datasheet does not give (correlation times, ping noise, dropout rates) are assumptions,
// marked as such in the docs.
//
// Real time: sample() and poll() are noexcept and allocate nothing. Constructors validate the
// settings and throw ConfigError listing every violation (`imu.rate_Hz = 0: must be > 0 and finite`).

#include <cstdint>
#include <string>
#include <vector>

#include "mvp/config/mission.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/core/status.hpp"
#include "mvp/core/types.hpp"
#include "mvp/sensors/geodesy.hpp"
#include "mvp/sensors/measurements.hpp"
#include "mvp/sensors/sensor_settings.hpp"
#include "mvp/simulation/random.hpp"

namespace mvp {

class Simulator;

/// The true motion the sensors sample (from the simulator, or built by hand in tests).
struct SensorTruth {
  double time_s = 0.0;
  Vector3 position_m = Vector3::Zero();              ///< CG, NED, m
  Quaternion orientation = Quaternion::Identity();   ///< body → NED
  Vector6 velocity = Vector6::Zero();                ///< ν = (u v w p q r), body, over the ground
  Vector3 linear_acceleration_body = Vector3::Zero();   ///< a = v̇ + ω × v, body, m/s²
  Vector3 angular_acceleration_body = Vector3::Zero();  ///< ω̇, body, rad/s²
};

/// The simulator's state as SensorTruth (noexcept, no allocation).
SensorTruth sensor_truth(const Simulator& sim) noexcept;

/// What the sensors need to know about the world.
struct SensorEnvironment {
  double seafloor_depth_m = 100.0;          ///< flat seafloor depth, NED z, m (> 0)
  double water_density_kg_m3 = 1025.0;      ///< for the pressure reading, kg/m³ (> 0)
  double atmospheric_pressure_Pa = 101325.0;  ///< at the surface, Pa (≥ 0)
  Vector3 usbl_transceiver_ned_m = Vector3::Zero();  ///< topside USBL head, NED, m
  /// The Earth's magnetic field the magnetometer sees, NED, T (default_magnetic_field()).
  Vector3 magnetic_field_ned_T = default_magnetic_field_ned_T();
};

// ---- models ----------------------------------------------------------------------------------

/// Timing shared by the models: samples at t₀, t₀ + 1/rate, … on the simulation clock.
class SensorClock {
 public:
  explicit SensorClock(double rate_Hz, double first_time_s = 0.0) noexcept
      : period_s_(1.0 / rate_Hz), next_s_(first_time_s) {}
  /// A sample is due at time_s (within 1e-9 s).
  bool due(double time_s) const noexcept { return time_s >= next_s_ - 1e-9; }
  double next_time_s() const noexcept { return next_s_; }
  double period_s() const noexcept { return period_s_; }
  /// Marks a sample taken at time_s; the next falls on the grid after it (missed slots skipped).
  void advance(double time_s) noexcept;

 private:
  double period_s_;
  double next_s_;
};

class ImuModel {
 public:
  ImuModel(const ImuSettings& settings, std::uint64_t seed);
  /// Shows the model the truth at truth.time_s (adds to the interval average); no sample.
  /// `fallback` (nothing recorded) when the truth is not finite or time runs backwards.
  Status observe(const SensorTruth& truth) noexcept;
  /// observe(), then a sample stamped truth.time_s: the mean of the true rate and specific force
  /// over the interval since the previous sample (the instantaneous value for the first sample),
  /// plus biases and noise; the bias processes advance by the interval. `fallback` (out untouched)
  /// when observe() fails.
  Status sample(const SensorTruth& truth, ImuSample& out) noexcept;
  /// observe(); then sample() if one is due at truth.time_s. Returns whether `out` was written.
  bool poll(const SensorTruth& truth, ImuSample& out) noexcept;
  const SensorClock& clock() const noexcept { return clock_; }
  const ImuSettings& settings() const noexcept { return settings_; }
  /// Current true biases (b₀ + β), sensor frame: what a filter should estimate.
  Vector3 gyro_bias() const noexcept { return gyro_b0_ + gyro_beta_; }
  Vector3 accel_bias() const noexcept { return accel_b0_ + accel_beta_; }

 private:
  ImuSettings settings_;
  Matrix3 rt_;  // R_mᵀ
  Random rng_;
  SensorClock clock_;
  Vector3 gyro_b0_, accel_b0_;
  Vector3 gyro_beta_ = Vector3::Zero(), accel_beta_ = Vector3::Zero();
  // Interval average: ∫ ω_m dt and ∫ f_m dt since the last sample, the last observed values.
  Vector3 int_w_ = Vector3::Zero(), int_f_ = Vector3::Zero();
  Vector3 last_w_ = Vector3::Zero(), last_f_ = Vector3::Zero();
  double last_observed_s_ = 0.0;
  double last_sample_s_ = 0.0;
  bool observed_ = false;
  bool sampled_ = false;
};

class DvlModel {
 public:
  /// extra_scale: added to the drawn scale-factor error s (a known mounting/scale error, simulation
  /// only). time_offset_s: poll() stamps each velocity this much after the truth it measures
  /// (> 0: held back and delivered at its stamp, as a DVL stamped on receipt; < 0: stamped early);
  /// sample() ignores it. Throws ConfigError for |time_offset_s| > 5 s or a non-finite value.
  DvlModel(const DvlSettings& settings, const SensorEnvironment& environment, std::uint64_t seed,
           double extra_scale = 0.0, double time_offset_s = 0.0);
  /// `ok`: a bottom-track velocity (std_m_s = the ping noise, at least 1 mm/s); `rejected` with
  /// velocity 0 and bottom_lock = false when the altitude is out of [min, max], or with every axis
  /// invalid after a dropout; `fallback` when the truth is not finite (out untouched). `reason`
  /// (may be null) receives a static string.
  Status sample(const SensorTruth& truth, DvlMeasurement& out,
                const char** reason = nullptr) noexcept;
  /// sample() if due; returns whether a sample was due (then `status` tells whether it is valid).
  /// With a time offset, returns whether a sample was delivered (stamped truth time + offset).
  bool poll(const SensorTruth& truth, DvlMeasurement& out, Status& status,
            const char** reason = nullptr) noexcept;
  double time_offset_s() const noexcept { return time_offset_s_; }
  /// The DVL's true height above the seafloor at the last sample, m.
  double altitude_m() const noexcept { return altitude_m_; }
  const SensorClock& clock() const noexcept { return clock_; }
  const DvlSettings& settings() const noexcept { return settings_; }
  const SensorEnvironment& environment() const noexcept { return environment_; }
  /// The unit's scale-factor error s (drawn at construction).
  double scale_factor_error() const noexcept { return scale_; }

 private:
  DvlSettings settings_;
  SensorEnvironment environment_;
  Matrix3 rt_;
  Random rng_;
  SensorClock clock_;
  double scale_ = 0.0;
  double altitude_m_ = 0.0;
  double time_offset_s_ = 0.0;
  struct Pending {
    DvlMeasurement measurement;
    Status status = Status::ok;
    const char* reason = "";
  };
  std::vector<Pending> pending_;  // ring buffer of held-back pings (time offset > 0), sized at construction
  int head_ = 0, count_ = 0;
};

class DepthModel {
 public:
  /// offset_m: a known zero offset added to the drawn bias (simulation of a mis-zeroed sensor).
  DepthModel(const DepthSettings& settings, const SensorEnvironment& environment,
             std::uint64_t seed, double offset_m = 0.0);
  /// The absolute pressure at the port (std_Pa = ρ g noise_m, at least 1 Pa).
  Status sample(const SensorTruth& truth, DepthMeasurement& out) noexcept;
  bool poll(const SensorTruth& truth, DepthMeasurement& out) noexcept;
  const SensorClock& clock() const noexcept { return clock_; }
  const DepthSettings& settings() const noexcept { return settings_; }
  double bias_m() const noexcept { return bias_; }

 private:
  DepthSettings settings_;
  SensorEnvironment environment_;
  Random rng_;
  SensorClock clock_;
  double bias_ = 0.0;
};

class GpsModel {
 public:
  /// `datum`: the geodetic origin of the simulator's NED frame.
  GpsModel(const GpsSettings& settings, const LocalNed& datum, std::uint64_t seed);
  /// `ok` at the surface (std = the settings' noise, at least 1 cm); `rejected` ("no fix: antenna
  /// below max_depth_m") underwater, out untouched but its time; `fallback` for a non-finite truth.
  Status sample(const SensorTruth& truth, GpsFix& out, const char** reason = nullptr) noexcept;
  bool poll(const SensorTruth& truth, GpsFix& out, Status& status,
            const char** reason = nullptr) noexcept;
  const SensorClock& clock() const noexcept { return clock_; }
  const GpsSettings& settings() const noexcept { return settings_; }
  const LocalNed& datum() const noexcept { return datum_; }

 private:
  GpsSettings settings_;
  LocalNed datum_;
  Random rng_;
  SensorClock clock_;
};

class AhrsModel {
 public:
  AhrsModel(const AhrsSettings& settings, std::uint64_t seed);
  Status sample(const SensorTruth& truth, AttitudeMeasurement& out) noexcept;
  bool poll(const SensorTruth& truth, AttitudeMeasurement& out) noexcept;
  const SensorClock& clock() const noexcept { return clock_; }
  const AhrsSettings& settings() const noexcept { return settings_; }
  double heading_bias_rad() const noexcept { return heading_bias_; }

 private:
  AhrsSettings settings_;
  Random rng_;
  SensorClock clock_;
  double heading_bias_ = 0.0;
};

class MagnetometerModel {
 public:
  /// extra_hard_iron_T, extra_soft_iron: added to the drawn hard iron and soft-iron deviation (a
  /// known error, simulation only). Throws ConfigError for non-finite extras, a non-symmetric
  /// soft iron, or W = I + D not positive definite (smallest eigenvalue below 0.2).
  MagnetometerModel(const MagnetometerSettings& settings, const SensorEnvironment& environment,
                    std::uint64_t seed, const Vector3& extra_hard_iron_T = Vector3::Zero(),
                    const Matrix3& extra_soft_iron = Matrix3::Zero());
  Status sample(const SensorTruth& truth, MagnetometerSample& out) noexcept;
  bool poll(const SensorTruth& truth, MagnetometerSample& out) noexcept;
  const SensorClock& clock() const noexcept { return clock_; }
  const MagnetometerSettings& settings() const noexcept { return settings_; }
  /// The true soft iron W (I + D) and hard iron h (sensor frame, T) of this unit.
  const Matrix3& soft_iron() const noexcept { return soft_; }
  const Vector3& hard_iron_T() const noexcept { return hard_; }

 private:
  MagnetometerSettings settings_;
  Vector3 field_ned_T_;
  Matrix3 soft_rt_;  // W R_mᵀ
  Random rng_;
  SensorClock clock_;
  Matrix3 soft_ = Matrix3::Identity();
  Vector3 hard_ = Vector3::Zero();
};

/// USBL position fixes of the transponder (p + R r), NED, isotropic noise
/// σ = √(position_noise_m² + (range_noise_fraction · slant range)²) per axis (the range from the
/// topside transceiver), stamped when taken and DELIVERED latency_s later (as a topside computes and
/// sends them): poll() returns a fix whose stamp lies before the current time, which is what the
/// EKF's late-measurement replay is for. Fixes wait in a queue sized at construction.
class UsblModel {
 public:
  UsblModel(const UsblSettings& settings, const SensorEnvironment& environment, std::uint64_t seed);
  /// Takes a fix if one is due at truth.time_s and queues it; then delivers the oldest queued fix
  /// whose delivery time has come. Returns whether `out` was written (covariance σ² I, frame ned).
  bool poll(const SensorTruth& truth, PositionFix& out) noexcept;
  const SensorClock& clock() const noexcept { return clock_; }
  const UsblSettings& settings() const noexcept { return settings_; }
  /// Fixes taken but not yet delivered; fixes dropped because the queue was full.
  int pending() const noexcept { return count_; }
  long dropped() const noexcept { return dropped_; }

 private:
  UsblSettings settings_;
  SensorEnvironment environment_;
  Random rng_;
  SensorClock clock_;
  std::vector<PositionFix> queue_;  // ring buffer, capacity fixed at construction
  int head_ = 0, count_ = 0;
  long dropped_ = 0;
};

// ---- the vehicle's sensors together ---------------------------------------------------------------

struct SensorSuiteSettings {
  SensorEnvironment environment;
  GeodeticPosition datum{55.7, 12.6, 0.0};  ///< WGS84 origin of the simulator's NED frame
  std::uint64_t seed = 0;                   ///< each sensor draws from its own stream of this seed
  /// The true mountings' departure from the vehicle file's (config/mission.hpp MountErrors): the
  /// DVL rotation, scale and time offset, the GPS antenna lever arm, the depth zero offset, the
  /// magnetometer's rotation, hard and soft iron.
  MountErrors mount_errors{};
};

/// The first imu, dvl, depth, gps, ahrs, usbl and magnetometer sensor of a vehicle (as EkfSettings::from_vehicle takes
/// them), each built from its `preset` and `specs` (imu_settings(), ...), sampled together from the
/// simulator. Sensors the vehicle lacks are absent (has_x stays false). Sensor k of the vehicle
/// list draws from the stream splitmix64(seed + k), so adding a sensor does not change the others.
class SensorSuite {
 public:
  /// Throws ConfigError (every violation) for bad sensor specs, InputError for a bad datum.
  SensorSuite(const Vehicle& vehicle, const SensorSuiteSettings& settings = {});
  /// Samples every sensor that is due at the simulator's time (call every simulation step so that
  /// the IMU averages over its interval). noexcept, no allocation.
  void poll(const Simulator& simulator, SensorReadings& out) noexcept;
  void poll(const SensorTruth& truth, SensorReadings& out) noexcept;

  const ImuModel* imu() const noexcept { return imu_.empty() ? nullptr : &imu_.front(); }
  const DvlModel* dvl() const noexcept { return dvl_.empty() ? nullptr : &dvl_.front(); }
  const DepthModel* depth() const noexcept { return depth_.empty() ? nullptr : &depth_.front(); }
  const GpsModel* gps() const noexcept { return gps_.empty() ? nullptr : &gps_.front(); }
  const AhrsModel* ahrs() const noexcept { return ahrs_.empty() ? nullptr : &ahrs_.front(); }
  const UsblModel* usbl() const noexcept { return usbl_.empty() ? nullptr : &usbl_.front(); }
  const MagnetometerModel* magnetometer() const noexcept { return mag_.empty() ? nullptr : &mag_.front(); }

 private:
  // Zero or one of each (vectors only to hold types without default constructors).
  std::vector<ImuModel> imu_;
  std::vector<DvlModel> dvl_;
  std::vector<DepthModel> depth_;
  std::vector<GpsModel> gps_;
  std::vector<AhrsModel> ahrs_;
  std::vector<UsblModel> usbl_;
  std::vector<MagnetometerModel> mag_;
};

/// The yaw of an attitude measurement as a heading measurement (for a filter fusing heading only).
HeadingMeasurement heading_of(const AttitudeMeasurement& attitude) noexcept;

}  // namespace mvp
