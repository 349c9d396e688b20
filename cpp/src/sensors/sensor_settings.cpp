#include "mvp/sensors/sensor_settings.hpp"

#include <cmath>
#include <utility>

namespace mvp {
namespace {

void need(std::vector<ConfigIssue>& issues, const std::string& path, double value, bool ok,
          const std::string& expected) {
  if (!ok) issues.push_back({path, format_number(value), expected});
}
void need_positive(std::vector<ConfigIssue>& out, const std::string& path, double v) {
  need(out, path, v, std::isfinite(v) && v > 0.0, "must be > 0 and finite");
}
void need_nonnegative(std::vector<ConfigIssue>& out, const std::string& path, double v) {
  need(out, path, v, std::isfinite(v) && v >= 0.0, "must be >= 0 and finite");
}
void need_pose(std::vector<ConfigIssue>& out, const std::string& prefix, const Pose& pose) {
  const std::string p = prefix + ".mount";
  if (!pose.position_m.allFinite()) {
    out.push_back({p + ".position_m", "(not finite)", "expected 3 finite numbers, m"});
  }
  const double n = pose.orientation.coeffs().norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-6) {
    out.push_back({p + ".orientation", format_number(n), "must be a unit quaternion (norm 1 within 1e-6)"});
  }
}

std::string prefix_of(const SensorConfig& c) { return "sensors." + c.name; }

void check_type(const SensorConfig& c, SensorType want) {
  if (c.type != want) {
    throw ConfigError(prefix_of(c) + ".type", to_string(c.type),
                      std::string("expected a ") + to_string(want) + " sensor");
  }
}

// The entry's preset through `preset` (ImuSettings::preset...; null for the types without presets),
// then rate, mount and its `specs` by name through `set`; unknown names are issues (the loader checks
// them too, but SensorConfig can be built by hand).
template <class Settings, class Setter>
ResolvedSensor<Settings> resolve(const SensorConfig& c, SensorType type,
                                 Settings (*preset)(const std::string&), Setter set) {
  check_type(c, type);
  ResolvedSensor<Settings> r;
  if (!c.preset.empty()) {
    if (preset == nullptr) {
      r.issues.push_back({prefix_of(c) + ".preset", c.preset,
                          std::string("no presets for a ") + to_string(c.type) + " sensor"});
    } else {
      try {
        r.settings = preset(c.preset);
        r.preset = true;
      } catch (const InputError& e) {
        r.issues.push_back({prefix_of(c) + ".preset", c.preset, e.issue().expected});
      }
    }
  }
  r.settings.rate_Hz = c.rate_Hz;
  r.settings.mount = c.mount;
  for (const auto& [name, value] : c.specs) {
    if (set(r.settings, name, value)) {
      r.specs.push_back(name);
    } else {
      r.issues.push_back({prefix_of(c) + ".specs." + name, format_number(value),
                          "unknown specification for a " + std::string(to_string(c.type)) + " sensor"});
    }
  }
  return r;
}

template <class Settings>
Settings checked(ResolvedSensor<Settings> r, const SensorConfig& c) {
  for (auto& i : r.settings.validate(prefix_of(c))) r.issues.push_back(std::move(i));
  if (!r.issues.empty()) throw ConfigError(std::move(r.issues));
  return std::move(r.settings);
}

}  // namespace

// ---- presets --------------------------------------------------------------------------------------
// Sources: docs/navigation_sensors.md. Values marked "assumed" are not on the datasheet.

ImuSettings ImuSettings::preset(const std::string& name) {
  // The datasheet figures live in sensors/imu_spec.hpp, shared with the EKF's presets.
  ImuSettings s;
  static_cast<ImuSpec&>(s) = ImuSpec::preset(name);
  return s;
}

DvlSettings DvlSettings::preset(const std::string& name) {
  // The datasheet figures live in sensors/aiding_spec.hpp, shared with the EKF's settings.
  DvlSettings s;
  static_cast<DvlSpec&>(s) = DvlSpec::preset(name);
  return s;
}

AhrsSettings AhrsSettings::preset(const std::string& name) {
  AhrsSettings s;
  static_cast<AhrsSpec&>(s) = AhrsSpec::preset(name);
  return s;
}

MagnetometerSettings MagnetometerSettings::preset(const std::string& name) {
  if (name != "mems") throw InputError("magnetometer.preset", name, "expected mems");
  // Assumed (no datasheet figure): a MEMS magnetometer's white noise of 0.1 µT (1 mG) per sample,
  // a per-run stray field of 2 µT per axis and 2 % soft iron from the vehicle's own iron.
  MagnetometerSettings s;
  s.noise_T = 0.1e-6;
  s.hard_iron_T = 2.0e-6;
  s.soft_iron = 0.02;
  return s;
}

// ---- validation ---------------------------------------------------------------------------------

std::vector<ConfigIssue> ImuSettings::validate(const std::string& p) const {
  std::vector<ConfigIssue> out;
  need_positive(out, p + ".rate_Hz", rate_Hz);
  need_pose(out, p, mount);
  need_nonnegative(out, p + ".gyro_noise_rad_s_sqrtHz", gyro_noise_rad_s_sqrtHz);
  need_nonnegative(out, p + ".accel_noise_m_s2_sqrtHz", accel_noise_m_s2_sqrtHz);
  need_nonnegative(out, p + ".gyro_bias_instability_rad_s", gyro_bias_instability_rad_s);
  need_nonnegative(out, p + ".accel_bias_instability_m_s2", accel_bias_instability_m_s2);
  need_nonnegative(out, p + ".gyro_turn_on_bias_rad_s", gyro_turn_on_bias_rad_s);
  need_nonnegative(out, p + ".accel_turn_on_bias_m_s2", accel_turn_on_bias_m_s2);
  need_positive(out, p + ".gyro_bias_time_constant_s", gyro_bias_time_constant_s);
  need_positive(out, p + ".accel_bias_time_constant_s", accel_bias_time_constant_s);
  return out;
}

std::vector<ConfigIssue> DvlSettings::validate(const std::string& p) const {
  std::vector<ConfigIssue> out;
  need_positive(out, p + ".rate_Hz", rate_Hz);
  need_pose(out, p, mount);
  need_nonnegative(out, p + ".velocity_noise_m_s", velocity_noise_m_s);
  const double scale_max = sensor_spec_max(SensorType::dvl, "scale_error");
  const double dropout_max = sensor_spec_max(SensorType::dvl, "dropout_probability");
  need(out, p + ".scale_error", scale_error, std::isfinite(scale_error) && scale_error >= 0.0 &&
       scale_error < scale_max, "must be in [0, " + format_number(scale_max) + ")");
  need_nonnegative(out, p + ".min_altitude_m", min_altitude_m);
  if (!(std::isfinite(max_altitude_m) && max_altitude_m > min_altitude_m)) {
    out.push_back({p + ".max_altitude_m", format_number(max_altitude_m),
                   "must be finite and > min_altitude_m (" + format_number(min_altitude_m) + ")"});
  }
  need(out, p + ".dropout_probability", dropout_probability,
       dropout_probability >= 0.0 && dropout_probability < dropout_max,
       "must be in [0, " + format_number(dropout_max) + ")");
  return out;
}

std::vector<ConfigIssue> DepthSettings::validate(const std::string& p) const {
  std::vector<ConfigIssue> out;
  need_positive(out, p + ".rate_Hz", rate_Hz);
  need_pose(out, p, mount);
  need_nonnegative(out, p + ".noise_m", noise_m);
  need_nonnegative(out, p + ".bias_m", bias_m);
  return out;
}

std::vector<ConfigIssue> GpsSettings::validate(const std::string& p) const {
  std::vector<ConfigIssue> out;
  need_positive(out, p + ".rate_Hz", rate_Hz);
  need_pose(out, p, mount);
  need_nonnegative(out, p + ".horizontal_noise_m", horizontal_noise_m);
  need_nonnegative(out, p + ".vertical_noise_m", vertical_noise_m);
  need(out, p + ".max_depth_m", max_depth_m, std::isfinite(max_depth_m), "must be finite, m");
  return out;
}

std::vector<ConfigIssue> AhrsSettings::validate(const std::string& p) const {
  std::vector<ConfigIssue> out;
  need_positive(out, p + ".rate_Hz", rate_Hz);
  need_pose(out, p, mount);
  need_nonnegative(out, p + ".heading_noise_rad", heading_noise_rad);
  need_nonnegative(out, p + ".attitude_noise_rad", attitude_noise_rad);
  need_nonnegative(out, p + ".heading_bias_rad", heading_bias_rad);
  return out;
}

std::vector<ConfigIssue> UsblSettings::validate(const std::string& p) const {
  std::vector<ConfigIssue> out;
  need_positive(out, p + ".rate_Hz", rate_Hz);
  need_pose(out, p, mount);
  need_nonnegative(out, p + ".position_noise_m", position_noise_m);
  need_nonnegative(out, p + ".range_noise_fraction", range_noise_fraction);
  need_nonnegative(out, p + ".latency_s", latency_s);
  if (std::isfinite(latency_s) && std::isfinite(rate_Hz) && rate_Hz > 0.0 && latency_s * rate_Hz > 1000.0) {
    out.push_back({p + ".latency_s", format_number(latency_s),
                   "must be < 1000 fix periods (the queue is sized from it)"});
  }
  return out;
}

std::vector<ConfigIssue> MagnetometerSettings::validate(const std::string& p) const {
  std::vector<ConfigIssue> out;
  need_positive(out, p + ".rate_Hz", rate_Hz);
  need_pose(out, p, mount);
  need_nonnegative(out, p + ".noise_T", noise_T);
  need(out, p + ".hard_iron_T", hard_iron_T, std::isfinite(hard_iron_T) && hard_iron_T >= 0.0 && hard_iron_T < 1e-3,
       "must be in [0, 1e-3) T (the Earth's field is ~5e-5 T)");
  need(out, p + ".soft_iron", soft_iron, std::isfinite(soft_iron) && soft_iron >= 0.0 && soft_iron < 0.2,
       "must be in [0, 0.2): 1-sigma of each soft-iron entry");
  return out;
}

// ---- from the vehicle config ---------------------------------------------------------------------

ResolvedSensor<ImuSettings> resolve_imu(const SensorConfig& c) {
  return resolve<ImuSettings>(c, SensorType::imu, &ImuSettings::preset,
                              [](ImuSettings& s, const std::string& n, double v) { return s.set(n, v); });
}

ResolvedSensor<DvlSettings> resolve_dvl(const SensorConfig& c) {
  return resolve<DvlSettings>(c, SensorType::dvl, &DvlSettings::preset,
                              [](DvlSettings& s, const std::string& n, double v) {
    if (n == "velocity_noise_m_s") s.velocity_noise_m_s = v;
    else if (n == "scale_error") s.scale_error = v;
    else if (n == "max_altitude_m") s.max_altitude_m = v;
    else if (n == "min_altitude_m") s.min_altitude_m = v;
    else if (n == "dropout_probability") s.dropout_probability = v;
    else return false;
    return true;
  });
}

ResolvedSensor<DepthSettings> resolve_depth(const SensorConfig& c) {
  return resolve<DepthSettings>(c, SensorType::depth, nullptr,
                                  [](DepthSettings& s, const std::string& n, double v) {
    if (n == "noise_m") s.noise_m = v;
    else if (n == "bias_m") s.bias_m = v;
    else return false;
    return true;
  });
}

ResolvedSensor<GpsSettings> resolve_gps(const SensorConfig& c) {
  return resolve<GpsSettings>(c, SensorType::gps, nullptr,
                                [](GpsSettings& s, const std::string& n, double v) {
    if (n == "horizontal_noise_m") s.horizontal_noise_m = v;
    else if (n == "vertical_noise_m") s.vertical_noise_m = v;
    else if (n == "max_depth_m") s.max_depth_m = v;
    else return false;
    return true;
  });
}

ResolvedSensor<AhrsSettings> resolve_ahrs(const SensorConfig& c) {
  return resolve<AhrsSettings>(c, SensorType::ahrs, &AhrsSettings::preset,
                               [](AhrsSettings& s, const std::string& n, double v) {
    if (n == "heading_noise_rad") s.heading_noise_rad = v;
    else if (n == "attitude_noise_rad") s.attitude_noise_rad = v;
    else if (n == "heading_bias_rad") s.heading_bias_rad = v;
    else return false;
    return true;
  });
}

ResolvedSensor<UsblSettings> resolve_usbl(const SensorConfig& c) {
  return resolve<UsblSettings>(c, SensorType::usbl, nullptr,
                                 [](UsblSettings& s, const std::string& n, double v) {
    if (n == "position_noise_m") s.position_noise_m = v;
    else if (n == "range_noise_fraction") s.range_noise_fraction = v;
    else if (n == "latency_s") s.latency_s = v;
    else return false;
    return true;
  });
}

ResolvedSensor<MagnetometerSettings> resolve_magnetometer(const SensorConfig& c) {
  return resolve<MagnetometerSettings>(c, SensorType::magnetometer, &MagnetometerSettings::preset,
                                       [](MagnetometerSettings& s, const std::string& n, double v) {
    if (n == "noise_T") s.noise_T = v;
    else if (n == "hard_iron_T") s.hard_iron_T = v;
    else if (n == "soft_iron") s.soft_iron = v;
    else return false;
    return true;
  });
}

ImuSettings imu_settings(const SensorConfig& c) { return checked(resolve_imu(c), c); }
DvlSettings dvl_settings(const SensorConfig& c) { return checked(resolve_dvl(c), c); }
DepthSettings depth_settings(const SensorConfig& c) { return checked(resolve_depth(c), c); }
GpsSettings gps_settings(const SensorConfig& c) { return checked(resolve_gps(c), c); }
AhrsSettings ahrs_settings(const SensorConfig& c) { return checked(resolve_ahrs(c), c); }
UsblSettings usbl_settings(const SensorConfig& c) { return checked(resolve_usbl(c), c); }
MagnetometerSettings magnetometer_settings(const SensorConfig& c) { return checked(resolve_magnetometer(c), c); }

}  // namespace mvp
