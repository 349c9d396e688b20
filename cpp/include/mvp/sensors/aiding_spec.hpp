#pragma once
// Datasheet figures of the aiding sensors' presets, in one place for the simulated sensors
// (simulation/sensors.hpp DvlSettings::preset, AhrsSettings::preset) and for the navigation filter
// (EkfSettings::from_vehicle: the DVL scale factor's and the AHRS heading bias's 1σ), as
// sensors/imu_spec.hpp does for the IMU: a preset means the same unit in both. All figures 1σ; SI
// units, radians. Sources and the figures a datasheet does not give (marked "assumed") are in
// docs/navigation_sensors.md.
//
// Presets:
//   DVL  `a50`      Water Linked DVL A50 (datasheet: long-term accuracy ±1.01 %, altitude 0.05–50 m,
//                   2–15 Hz).
//        `dvl_0p2`  a 0.2 %-class DVL after the Teledyne RDI Workhorse Navigator 600 kHz (±0.2 %
//                   ±0.1 cm/s, altitude 0.7–90 m).
//   AHRS `mems`     Xsens MTi-630 (heading 1° magnetic, roll / pitch 0.2° dynamic).

#include <string>

namespace mvp {

struct DvlSpec {
  double rate_Hz = 8.0;               ///< ping rate, Hz
  double velocity_noise_m_s = 0.0;    ///< per-axis white noise, 1σ, m/s
  double scale_error = 0.0;           ///< 1σ of the constant scale-factor error (0.01 = 1 %)
  double max_altitude_m = 50.0;       ///< bottom lock lost above this altitude, m
  double min_altitude_m = 0.0;        ///< and below this one, m
  double dropout_probability = 0.0;   ///< chance a ping gives nothing

  /// `a50` or `dvl_0p2`; throws InputError (`dvl.preset`) on another name.
  static DvlSpec preset(const std::string& name);
};

struct AhrsSpec {
  double rate_Hz = 50.0;              ///< Hz
  double heading_noise_rad = 0.0;     ///< white noise on yaw, 1σ, rad
  double attitude_noise_rad = 0.0;    ///< white noise on roll and pitch, 1σ, rad
  double heading_bias_rad = 0.0;      ///< 1σ constant heading error per run, rad

  /// `mems`; throws InputError (`ahrs.preset`) on another name.
  static AhrsSpec preset(const std::string& name);
};

}  // namespace mvp
