#include "mvp/sensors/aiding_spec.hpp"

#include "mvp/core/error.hpp"
#include "mvp/core/types.hpp"

namespace mvp {
namespace {
constexpr double kDeg = kPi / 180.0;
}  // namespace

// Sources: docs/navigation_sensors.md. Values marked "assumed" are not on the datasheet.
DvlSpec DvlSpec::preset(const std::string& name) {
  DvlSpec s;
  if (name == "a50") {  // Water Linked DVL A50 datasheet
    s.rate_Hz = 8.0;               // 2–15 Hz (altitude dependent); 8 Hz typical
    s.scale_error = 0.0101;        // long-term accuracy ±1.01 %
    s.velocity_noise_m_s = 0.01;   // assumed single-ping noise
    s.min_altitude_m = 0.05;
    s.max_altitude_m = 50.0;
    s.dropout_probability = 0.02;  // assumed
    return s;
  }
  if (name == "dvl_0p2") {  // Teledyne RDI Workhorse Navigator 600 kHz class
    s.rate_Hz = 5.0;
    s.scale_error = 0.002;         // ±0.2 % (±0.1 cm/s)
    s.velocity_noise_m_s = 0.003;  // assumed single-ping noise
    s.min_altitude_m = 0.7;
    s.max_altitude_m = 90.0;
    s.dropout_probability = 0.01;  // assumed
    return s;
  }
  throw InputError("dvl.preset", name, "expected one of a50, dvl_0p2");
}

AhrsSpec AhrsSpec::preset(const std::string& name) {
  AhrsSpec s;
  if (name == "mems") {  // Xsens MTi-630: heading 1° (magnetic), roll/pitch 0.2° (dynamic)
    s.rate_Hz = 50.0;
    s.heading_bias_rad = 1.0 * kDeg;   // the slow (magnetic) part of the 1° budget
    s.heading_noise_rad = 0.2 * kDeg;  // assumed split of the budget: fast part
    s.attitude_noise_rad = 0.2 * kDeg;
    return s;
  }
  throw InputError("ahrs.preset", name, "expected mems");
}

}  // namespace mvp
