// EkfSettings: validation, the IMU presets and specs, and the settings a vehicle description gives
// (the filter itself is in ekf.cpp).
#include "mvp/navigation/ekf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "mvp/core/error.hpp"
#include "mvp/sensors/sensor_settings.hpp"

#include "ekf_internal.hpp"

namespace mvp {
namespace {

using ekf_internal::positive_finite;
using ekf_internal::vec_text;

// A resolved entry's unknown preset as a ConfigError (its path `sensors.<name>.preset`); other
// problems (unknown spec names, ranges) are the sensor models' to report.
template <class Settings>
ResolvedSensor<Settings> known_preset(ResolvedSensor<Settings> r, const SensorConfig& c) {
  const std::string path = "sensors." + c.name + ".preset";
  for (const auto& i : r.issues)
    if (i.path == path) throw ConfigError(i.path, i.value, i.expected);
  return r;
}

}  // namespace

void EkfSettings::validate() const {
  std::vector<ConfigIssue> issues;
  auto positive = [&](const char* name, double v) {
    if (!positive_finite(v)) issues.push_back({std::string("ekf.") + name, format_number(v), "must be > 0"});
  };
  auto non_negative = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v >= 0.0))
      issues.push_back({std::string("ekf.") + name, format_number(v), "must be >= 0"});
  };
  positive("gyro_noise_rad_s_sqrtHz", gyro_noise_rad_s_sqrtHz);
  positive("accel_noise_m_s2_sqrtHz", accel_noise_m_s2_sqrtHz);
  non_negative("gyro_bias_walk_rad_s2_sqrtHz", gyro_bias_walk_rad_s2_sqrtHz);
  non_negative("accel_bias_walk_m_s3_sqrtHz", accel_bias_walk_m_s3_sqrtHz);
  positive("gyro_bias_std_rad_s", gyro_bias_std_rad_s);
  positive("accel_bias_std_m_s2", accel_bias_std_m_s2);
  positive("imu_timeout_s", imu_timeout_s);
  positive("gyro_range_rad_s", gyro_range_rad_s);
  positive("accel_range_m_s2", accel_range_m_s2);
  non_negative("dvl_scale_factor_std", dvl_scale_factor_std);
  non_negative("dvl_scale_factor_walk_1_s_sqrtHz", dvl_scale_factor_walk_1_s_sqrtHz);
  non_negative("heading_bias_std_rad", heading_bias_std_rad);
  non_negative("heading_bias_walk_rad_s_sqrtHz", heading_bias_walk_rad_s_sqrtHz);
  non_negative("depth_bias_std_m", depth_bias_std_m);
  non_negative("depth_bias_walk_m_s_sqrtHz", depth_bias_walk_m_s_sqrtHz);
  positive("gravity_m_s2", gravity_m_s2);
  positive("water_density_kg_m3", water_density_kg_m3);
  non_negative("atmospheric_pressure_Pa", atmospheric_pressure_Pa);
  if (!(gate_probability > 0.0 && gate_probability < 1.0))
    issues.push_back({"ekf.gate_probability", format_number(gate_probability), "must be in (0, 1)"});
  if (history_length < 1)
    issues.push_back({"ekf.history_length", std::to_string(history_length), "must be >= 1"});
  if (measurement_history_length < 1)
    issues.push_back({"ekf.measurement_history_length", std::to_string(measurement_history_length),
                      "must be >= 1"});
  if (datum) {
    const auto& d = *datum;
    if (!(std::isfinite(d.lat_deg) && std::abs(d.lat_deg) <= 90.0))
      issues.push_back({"ekf.datum.lat_deg", format_number(d.lat_deg), "must be in [-90, 90]"});
    if (!(std::isfinite(d.lon_deg) && std::abs(d.lon_deg) <= 180.0))
      issues.push_back({"ekf.datum.lon_deg", format_number(d.lon_deg), "must be in [-180, 180]"});
    if (!std::isfinite(d.h_m)) issues.push_back({"ekf.datum.h_m", format_number(d.h_m), "must be finite"});
  }
  auto check_pose = [&](const std::string& path, const Pose& pose) {
    if (!pose.position_m.allFinite())
      issues.push_back({path + ".position_m", vec_text(pose.position_m), "must be finite"});
    const double n = pose.orientation.norm();
    if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-6)
      issues.push_back({path + ".orientation", format_number(n), "must be a unit quaternion (norm 1)"});
  };
  check_pose("ekf.imu_mount", imu_mount);
  for (auto& issue : imu_calibration.validate("ekf.imu_calibration")) issues.push_back(std::move(issue));
  for (int i = 0; i < kNumNavSensors; ++i) {
    const std::string path = std::string("ekf.sensors.") + to_string(static_cast<NavSensor>(i));
    check_pose(path + ".mount", sensors[static_cast<std::size_t>(i)].mount);
    const double t = sensors[static_cast<std::size_t>(i)].timeout_s;
    if (!positive_finite(t)) issues.push_back({path + ".timeout_s", format_number(t), "must be > 0"});
    for (auto& issue : sensors[static_cast<std::size_t>(i)].calibration.validate(path + ".calibration"))
      issues.push_back(std::move(issue));
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

void EkfSettings::apply_imu_spec(const ImuSpec& spec) {
  gyro_noise_rad_s_sqrtHz = spec.gyro_noise_rad_s_sqrtHz;
  accel_noise_m_s2_sqrtHz = spec.accel_noise_m_s2_sqrtHz;
  if (spec.gyro_bias_time_constant_s > 0.0)
    gyro_bias_walk_rad_s2_sqrtHz =
        spec.gyro_bias_instability_rad_s * std::sqrt(2.0 / spec.gyro_bias_time_constant_s);
  if (spec.accel_bias_time_constant_s > 0.0)
    accel_bias_walk_m_s3_sqrtHz =
        spec.accel_bias_instability_m_s2 * std::sqrt(2.0 / spec.accel_bias_time_constant_s);
  // A unit without a turn-on figure keeps the filter's initial bias σ (it must stay > 0).
  if (spec.gyro_turn_on_bias_rad_s > 0.0) gyro_bias_std_rad_s = spec.gyro_turn_on_bias_rad_s;
  if (spec.accel_turn_on_bias_m_s2 > 0.0) accel_bias_std_m_s2 = spec.accel_turn_on_bias_m_s2;
  if (std::isfinite(spec.gyro_range_rad_s)) gyro_range_rad_s = spec.gyro_range_rad_s;
  if (std::isfinite(spec.accel_range_m_s2)) accel_range_m_s2 = spec.accel_range_m_s2;
}

EkfSettings EkfSettings::from_vehicle(const Vehicle& vehicle) {
  EkfSettings s;
  s.water_density_kg_m3 = vehicle.body.water_density_kg_m3;
  auto aiding = [&](NavSensor slot, const SensorConfig& c) {
    auto& a = s.sensor(slot);
    a.mount = c.mount;
    a.calibration = c.calibration;
    if (c.rate_Hz > 0.0) a.timeout_s = std::max(1.0, 10.0 / c.rate_Hz);
  };
  std::array<bool, kNumSensorTypes> seen{};  // the first sensor of each type is the one the filter fuses
  for (const auto& c : vehicle.sensors) {
    bool& first = seen[static_cast<std::size_t>(c.type)];
    if (first) continue;
    first = true;
    switch (c.type) {
      case SensorType::imu: {
        s.imu_mount = c.mount;
        s.imu_calibration = c.calibration;
        if (c.rate_Hz > 0.0) s.imu_timeout_s = std::max(0.1, 10.0 / c.rate_Hz);
        // The unit the simulator builds from the same entry (sensors/sensor_settings.hpp): its
        // preset, then its specs on top. Without a preset, only the figures the specs give replace
        // the filter's defaults.
        const auto r = known_preset(resolve_imu(c), c);
        const ImuSpec& spec = r.settings;
        const bool noise_g = r.gives("gyro_noise_rad_s_sqrtHz"), noise_a = r.gives("accel_noise_m_s2_sqrtHz");
        const bool walk_g = r.gives("gyro_bias_instability_rad_s"), walk_a = r.gives("accel_bias_instability_m_s2");
        const bool turn_g = r.gives("gyro_turn_on_bias_rad_s"), turn_a = r.gives("accel_turn_on_bias_m_s2");
        EkfSettings from_spec = s;
        from_spec.apply_imu_spec(spec);
        if (noise_g) s.gyro_noise_rad_s_sqrtHz = from_spec.gyro_noise_rad_s_sqrtHz;
        if (noise_a) s.accel_noise_m_s2_sqrtHz = from_spec.accel_noise_m_s2_sqrtHz;
        if (walk_g) s.gyro_bias_walk_rad_s2_sqrtHz = from_spec.gyro_bias_walk_rad_s2_sqrtHz;
        if (walk_a) s.accel_bias_walk_m_s3_sqrtHz = from_spec.accel_bias_walk_m_s3_sqrtHz;
        if (turn_g) s.gyro_bias_std_rad_s = from_spec.gyro_bias_std_rad_s;
        if (turn_a) s.accel_bias_std_m_s2 = from_spec.accel_bias_std_m_s2;
        s.gyro_range_rad_s = from_spec.gyro_range_rad_s;
        s.accel_range_m_s2 = from_spec.accel_range_m_s2;
        break;
      }
      case SensorType::dvl: {
        aiding(NavSensor::dvl, c);
        // The scale factor's 1σ as the simulator reads the same entry (sensors/sensor_settings.hpp):
        // the preset's figure, then the `scale_error` spec on top.
        const auto r = known_preset(resolve_dvl(c), c);
        if (r.gives("scale_error")) s.dvl_scale_factor_std = r.settings.scale_error;
        break;
      }
      case SensorType::depth:
        aiding(NavSensor::depth, c);
        if (const auto r = resolve_depth(c); r.gives("bias_m")) s.depth_bias_std_m = r.settings.bias_m;
        break;
      case SensorType::gps: aiding(NavSensor::gps, c); break;
      case SensorType::ahrs: {
        aiding(NavSensor::attitude, c);
        aiding(NavSensor::heading, c);
        const auto r = known_preset(resolve_ahrs(c), c);
        if (r.gives("heading_bias_rad")) s.heading_bias_std_rad = r.settings.heading_bias_rad;
        break;
      }
      case SensorType::usbl: aiding(NavSensor::position, c); break;
      case SensorType::camera: break;  // not a navigation aid here (the photomosaics use it)
      case SensorType::magnetometer: break;  // the heading comes from the AHRS; the raw field is calibrated offline
    }
  }
  return s;
}

EkfSettings EkfSettings::preset(const std::string& name) {
  EkfSettings s;
  try {
    s.apply_imu_spec(ImuSpec::preset(name));
  } catch (const InputError& e) {
    throw ConfigError("ekf.preset", name, e.issue().expected);
  }
  return s;
}

}  // namespace mvp
