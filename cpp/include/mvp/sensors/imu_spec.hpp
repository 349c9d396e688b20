#pragma once
// The IMU's datasheet figures, in one place for the simulated IMU (simulation/sensors.hpp
// ImuSettings::preset) and for the navigation filter (EkfSettings::preset, from_vehicle), so that a
// preset means the same unit in both. All figures 1σ; SI units, radians. Sources and the figures a
// datasheet does not give (marked "assumed") are in docs/navigation_sensors.md.
//
// The in-run bias is a first-order Gauss–Markov process (stationary σ_β = bias instability,
// correlation time τ); a filter that models the bias as a random walk uses the short-lag density
// σ_β √(2/τ) (EkfSettings::from_imu_spec).
//
// Presets:
//   `mems`      Xsens MTi-630 class MEMS IMU (datasheet: gyro noise 0.007 °/s/√Hz, in-run bias
//               stability 8 °/h, range ±2000 °/s; accelerometer noise 60 µg/√Hz, in-run bias
//               stability 10 µg, range ±10 g).
//   `tactical`  Honeywell HG1700-AG58 class tactical IMU (published: gyro bias 1 °/h, angle random
//               walk 0.125 °/√h = 3.64e-5 rad/s/√Hz, range ±1074 °/s; accelerometer bias 1 mg,
//               range ±50 g).

#include <limits>
#include <string>

namespace mvp {

struct ImuSpec {
  double rate_Hz = 100.0;                      ///< sample rate, Hz
  double gyro_noise_rad_s_sqrtHz = 0.0;        ///< angle random walk density, rad/s/√Hz
  double accel_noise_m_s2_sqrtHz = 0.0;        ///< velocity random walk density, m/s²/√Hz
  double gyro_bias_instability_rad_s = 0.0;    ///< σ_β of the gyro Gauss–Markov bias, rad/s
  double accel_bias_instability_m_s2 = 0.0;    ///< σ_β of the accelerometer bias, m/s²
  double gyro_turn_on_bias_rad_s = 0.0;        ///< 1σ constant gyro bias per run, rad/s
  double accel_turn_on_bias_m_s2 = 0.0;        ///< 1σ constant accelerometer bias per run, m/s²
  double gyro_bias_time_constant_s = 3600.0;   ///< τ of the gyro bias process, s
  double accel_bias_time_constant_s = 3600.0;  ///< τ of the accelerometer bias process, s
  /// Full-scale range per axis (infinity: not given).
  double gyro_range_rad_s = std::numeric_limits<double>::infinity();  ///< angular rate, rad/s
  double accel_range_m_s2 = std::numeric_limits<double>::infinity();  ///< specific force, m/s²

  /// `mems` or `tactical` (above); throws InputError (`imu.preset`) on another name.
  static ImuSpec preset(const std::string& name);
  /// Sets the field of a vehicle YAML `specs` name (the field names above; rate_Hz is not a spec);
  /// false when the name is not one of them.
  bool set(const std::string& name, double value);
};

}  // namespace mvp
