#pragma once
// The sensors' datasheet figures, as typed settings: one struct per sensor type (field names = the
// vehicle YAML's `specs` names, config/vehicle.hpp), each IMU, DVL and AHRS extending its datasheet
// spec (imu_spec.hpp, aiding_spec.hpp), resolved once from a vehicle's `sensors[i]` entry (its
// preset, then its specs on top, its mount and rate). The simulated sensors (simulation/sensors.hpp)
// and the navigation filter's settings (navigation/ekf.hpp, EkfSettings::from_vehicle) both read an
// entry through this resolution, so a preset and a spec mean the same unit in both.
// Setup code: validate() lists every violation (`imu.rate_Hz = 0: must be > 0 and finite`).

#include <string>
#include <vector>

#include "mvp/config/vehicle.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/sensors/aiding_spec.hpp"
#include "mvp/sensors/imu_spec.hpp"

namespace mvp {

/// The unit's figures (sensors/imu_spec.hpp: rate_Hz > 0, the time constants > 0) and its mount.
struct ImuSettings : ImuSpec {
  Pose mount;                                  ///< IMU frame in the body frame (lever arm, rotation)

  /// `mems` or `tactical` (header comment); throws InputError on another name.
  static ImuSettings preset(const std::string& name);
  /// Every violation, paths prefixed with `prefix` (`imu.rate_Hz`).
  std::vector<ConfigIssue> validate(const std::string& prefix = "imu") const;
};

/// The unit's figures (sensors/aiding_spec.hpp: rate_Hz > 0, 0 ≤ min_altitude_m < max_altitude_m,
/// dropout_probability in [0, 1)) and its mount.
struct DvlSettings : DvlSpec {
  Pose mount;                         ///< DVL frame in the body frame

  /// `a50` or `dvl_0p2`; throws InputError on another name.
  static DvlSettings preset(const std::string& name);
  std::vector<ConfigIssue> validate(const std::string& prefix = "dvl") const;
};

struct DepthSettings {
  double rate_Hz = 10.0;   ///< Hz (> 0)
  Pose mount;              ///< pressure port in the body frame (its position matters)
  double noise_m = 0.0;    ///< white noise, 1σ, m
  double bias_m = 0.0;     ///< 1σ constant offset per run, m
  std::vector<ConfigIssue> validate(const std::string& prefix = "depth") const;
};

struct GpsSettings {
  double rate_Hz = 1.0;               ///< Hz (> 0)
  Pose mount;                         ///< antenna in the body frame
  double horizontal_noise_m = 0.0;    ///< per horizontal axis, 1σ, m
  double vertical_noise_m = 0.0;      ///< 1σ, m
  double max_depth_m = 0.0;           ///< fix only while the antenna's NED z ≤ this, m
  std::vector<ConfigIssue> validate(const std::string& prefix = "gps") const;
};

/// The unit's figures (sensors/aiding_spec.hpp: rate_Hz > 0) and its mount.
struct AhrsSettings : AhrsSpec {
  Pose mount;                         ///< AHRS frame in the body frame

  /// `mems` (magnetic heading); throws InputError on another name.
  static AhrsSettings preset(const std::string& name);
  std::vector<ConfigIssue> validate(const std::string& prefix = "ahrs") const;
};

struct UsblSettings {
  double rate_Hz = 0.5;                ///< fix rate, Hz (> 0)
  Pose mount;                          ///< transponder in the body frame
  double position_noise_m = 0.0;       ///< 1σ per NED axis at zero range, m
  double range_noise_fraction = 0.0;   ///< plus this fraction of the slant range (1σ, per axis)
  double latency_s = 0.0;              ///< delivery delay after the fix's stamp, s (≥ 0)
  std::vector<ConfigIssue> validate(const std::string& prefix = "usbl") const;
};

/// A 3-axis magnetometer (T, sensor frame): m = W R_mᵀ Rᵀ B_ned + h + n, with W = I + D the soft
/// iron (D symmetric) and h the hard iron, both of the vehicle's own iron as the sensor sees them;
/// hard_iron_T and soft_iron are the 1σ of a per-run draw (simulation/sensors.hpp), the unit's
/// figures on top of which a calibration estimates W and h.
struct MagnetometerSettings {
  double rate_Hz = 10.0;     ///< Hz (> 0)
  Pose mount;                ///< magnetometer frame in the body frame
  double noise_T = 0.0;      ///< white noise per axis per sample, 1σ, T
  double hard_iron_T = 0.0;  ///< 1σ per axis of the per-run hard iron h, T
  double soft_iron = 0.0;    ///< 1σ of each entry of the symmetric soft-iron deviation D (< 0.2)

  /// `mems` (assumed figures of a MEMS magnetometer: 0.1 µT noise, 2 µT hard iron, 2 % soft
  /// iron); throws InputError on another name.
  static MagnetometerSettings preset(const std::string& name);
  std::vector<ConfigIssue> validate(const std::string& prefix = "magnetometer") const;
};

/// A vehicle `sensors[i]` entry resolved, without range checks: its preset (if any), then its `specs`
/// on top, its mount and rate; which figures the entry gave; and the names it got wrong.
template <class Settings>
struct ResolvedSensor {
  Settings settings;
  bool preset = false;              ///< the entry names a known preset: it gives all the preset's figures
  std::vector<std::string> specs;   ///< the known spec names the entry sets, in order
  std::vector<ConfigIssue> issues;  ///< unknown preset or spec names (paths `sensors.<name>...`)
  /// Whether the entry gives the figure `name` (a spec name), by its preset or its specs.
  bool gives(const std::string& name) const {
    if (preset) return true;
    for (const auto& s : specs)
      if (s == name) return true;
    return false;
  }
};

/// The one resolution of a sensor entry, used by the simulated sensors (the *_settings functions
/// below) and by the navigation filter's settings (EkfSettings::from_vehicle). Throws ConfigError
/// (path `sensors.<name>.type`) when the entry is of another type.
ResolvedSensor<ImuSettings> resolve_imu(const SensorConfig& config);
ResolvedSensor<DvlSettings> resolve_dvl(const SensorConfig& config);
ResolvedSensor<DepthSettings> resolve_depth(const SensorConfig& config);
ResolvedSensor<GpsSettings> resolve_gps(const SensorConfig& config);
ResolvedSensor<AhrsSettings> resolve_ahrs(const SensorConfig& config);
ResolvedSensor<UsblSettings> resolve_usbl(const SensorConfig& config);
ResolvedSensor<MagnetometerSettings> resolve_magnetometer(const SensorConfig& config);

/// Settings from a vehicle's `sensors[i]` entry, resolved as above and range-checked. Throws
/// ConfigError (every violation, paths `sensors.<name>...`) when the type does not match, a name is
/// unknown or a value is out of range.
ImuSettings imu_settings(const SensorConfig& config);
DvlSettings dvl_settings(const SensorConfig& config);
DepthSettings depth_settings(const SensorConfig& config);
GpsSettings gps_settings(const SensorConfig& config);
AhrsSettings ahrs_settings(const SensorConfig& config);
UsblSettings usbl_settings(const SensorConfig& config);
MagnetometerSettings magnetometer_settings(const SensorConfig& config);

}  // namespace mvp
