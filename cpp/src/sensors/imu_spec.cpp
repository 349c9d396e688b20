#include "mvp/sensors/imu_spec.hpp"

#include "mvp/core/error.hpp"
#include "mvp/core/types.hpp"

namespace mvp {
namespace {
constexpr double kDeg = kPi / 180.0;
constexpr double kHour = 3600.0;
constexpr double kMicroG = 1e-6 * kGravity;
}  // namespace

// Sources: docs/navigation_sensors.md. Values marked "assumed" are not on the datasheet.
ImuSpec ImuSpec::preset(const std::string& name) {
  ImuSpec s;
  if (name == "mems") {  // Xsens MTi-630 datasheet
    s.rate_Hz = 200.0;
    s.gyro_noise_rad_s_sqrtHz = 0.007 * kDeg;            // 0.007 °/s/√Hz
    s.gyro_bias_instability_rad_s = 8.0 * kDeg / kHour;  // in-run bias stability 8 °/h
    s.gyro_turn_on_bias_rad_s = 1e-3;                    // assumed, 0.057 °/s: after start-up bias estimation
    s.gyro_bias_time_constant_s = 300.0;                 // assumed
    s.accel_noise_m_s2_sqrtHz = 60.0 * kMicroG;          // 60 µg/√Hz
    s.accel_bias_instability_m_s2 = 10.0 * kMicroG;      // in-run bias stability 10 µg
    s.accel_turn_on_bias_m_s2 = 2e-3 * kGravity;         // assumed, 2 mg
    s.accel_bias_time_constant_s = 300.0;                // assumed
    s.gyro_range_rad_s = 2000.0 * kDeg;                  // ±2000 °/s
    s.accel_range_m_s2 = 10.0 * kGravity;                // ±10 g
    return s;
  }
  if (name == "tactical") {  // Honeywell HG1700-AG58 class
    s.rate_Hz = 100.0;
    s.gyro_noise_rad_s_sqrtHz = 0.125 * kDeg / 60.0;     // ARW 0.125 °/√h
    s.gyro_bias_instability_rad_s = 1.0 * kDeg / kHour;  // bias 1 °/h
    s.gyro_turn_on_bias_rad_s = 1.0 * kDeg / kHour;      // bias repeatability 1 °/h
    s.gyro_bias_time_constant_s = 3600.0;                // assumed
    s.accel_noise_m_s2_sqrtHz = 50.0 * kMicroG;          // assumed, 50 µg/√Hz
    s.accel_bias_instability_m_s2 = 0.1e-3 * kGravity;   // assumed, 0.1 mg
    s.accel_turn_on_bias_m_s2 = 1.0e-3 * kGravity;       // bias 1 mg
    s.accel_bias_time_constant_s = 3600.0;               // assumed
    s.gyro_range_rad_s = 1074.0 * kDeg;                  // ±1074 °/s
    s.accel_range_m_s2 = 50.0 * kGravity;                // ±50 g
    return s;
  }
  throw InputError("imu.preset", name, "expected one of mems, tactical");
}

bool ImuSpec::set(const std::string& n, double v) {
  if (n == "gyro_noise_rad_s_sqrtHz") gyro_noise_rad_s_sqrtHz = v;
  else if (n == "accel_noise_m_s2_sqrtHz") accel_noise_m_s2_sqrtHz = v;
  else if (n == "gyro_bias_instability_rad_s") gyro_bias_instability_rad_s = v;
  else if (n == "accel_bias_instability_m_s2") accel_bias_instability_m_s2 = v;
  else if (n == "gyro_turn_on_bias_rad_s") gyro_turn_on_bias_rad_s = v;
  else if (n == "accel_turn_on_bias_m_s2") accel_turn_on_bias_m_s2 = v;
  else if (n == "gyro_bias_time_constant_s") gyro_bias_time_constant_s = v;
  else if (n == "accel_bias_time_constant_s") accel_bias_time_constant_s = v;
  else return false;
  return true;
}

}  // namespace mvp
