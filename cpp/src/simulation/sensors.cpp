#include "mvp/simulation/sensors.hpp"

#include <algorithm>
#include <cmath>

#include "mvp/navigation/aiding_spec.hpp"
#include "mvp/navigation/imu_spec.hpp"
#include "mvp/simulation/simulator.hpp"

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
void throw_if_any(std::vector<ConfigIssue> issues) {
  if (!issues.empty()) throw ConfigError(std::move(issues));
}

Vector3 normal3(Random& rng) noexcept {
  const double a = rng.normal();
  const double b = rng.normal();
  const double c = rng.normal();
  return {a, b, c};
}

bool finite(const SensorTruth& t) noexcept {
  return std::isfinite(t.time_s) && t.position_m.allFinite() && t.orientation.coeffs().allFinite() &&
         t.velocity.allFinite() && t.linear_acceleration_body.allFinite() &&
         t.angular_acceleration_body.allFinite();
}

// Sensor position in NED: p + R r.
Vector3 sensor_position(const SensorTruth& t, const Pose& mount) noexcept {
  return t.position_m + t.orientation * mount.position_m;
}

// Gauss–Markov step over dt with stationary std sigma and correlation time tau (exact discretisation).
void gauss_markov(Vector3& beta, double dt, double sigma, double tau, Random& rng) noexcept {
  if (sigma <= 0.0 || dt <= 0.0) return;
  const double phi = std::exp(-dt / tau);
  const double q = sigma * std::sqrt(std::max(0.0, 1.0 - phi * phi));
  beta = phi * beta + q * normal3(rng);
}

std::string prefix_of(const SensorConfig& c) { return "sensors." + c.name; }

void check_type(const SensorConfig& c, SensorType want) {
  if (c.type != want) {
    throw ConfigError(prefix_of(c) + ".type", to_string(c.type),
                      std::string("expected a ") + to_string(want) + " sensor");
  }
}

// Applies `specs` by name through a setter; unknown names are errors (the loader checks them too,
// but SensorConfig can be built by hand).
template <class Setter>
void apply_specs(const SensorConfig& c, std::vector<ConfigIssue>& issues, Setter set) {
  for (const auto& [name, value] : c.specs) {
    if (!set(name, value)) {
      issues.push_back({prefix_of(c) + ".specs." + name, format_number(value),
                        "unknown specification for a " + std::string(to_string(c.type)) + " sensor"});
    }
  }
}

}  // namespace

SensorTruth sensor_truth(const Simulator& sim) noexcept {
  SensorTruth t;
  const SimState& s = sim.state();
  t.time_s = s.time_s;
  t.position_m = s.position_m;
  t.orientation = s.orientation;
  t.velocity = s.velocity;
  const Vector6 nu_dot = sim.acceleration();
  t.linear_acceleration_body = sim.linear_acceleration_body();
  t.angular_acceleration_body = nu_dot.tail<3>();
  return t;
}

void SensorClock::advance(double time_s) noexcept {
  next_s_ += period_s_;
  if (next_s_ <= time_s + 1e-9) {
    // Missed slots (the caller stepped past them): resume on the grid after time_s.
    next_s_ += std::ceil((time_s + 1e-9 - next_s_) / period_s_) * period_s_;
    if (next_s_ <= time_s + 1e-9) next_s_ += period_s_;
  }
}

// ---- presets --------------------------------------------------------------------------------------
// Sources: docs/navigation_sensors.md. Values marked "assumed" are not on the datasheet.

ImuSettings ImuSettings::preset(const std::string& name) {
  // The datasheet figures live in navigation/imu_spec.hpp, shared with the EKF's presets.
  ImuSettings s;
  static_cast<ImuSpec&>(s) = ImuSpec::preset(name);
  return s;
}

DvlSettings DvlSettings::preset(const std::string& name) {
  // The datasheet figures live in navigation/aiding_spec.hpp, shared with the EKF's settings.
  DvlSettings s;
  static_cast<DvlSpec&>(s) = DvlSpec::preset(name);
  return s;
}

AhrsSettings AhrsSettings::preset(const std::string& name) {
  AhrsSettings s;
  static_cast<AhrsSpec&>(s) = AhrsSpec::preset(name);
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

// ---- from the vehicle config ---------------------------------------------------------------------

ImuSettings imu_settings(const SensorConfig& c) {
  check_type(c, SensorType::imu);
  std::vector<ConfigIssue> issues;
  ImuSettings s;
  if (!c.preset.empty()) {
    try {
      s = ImuSettings::preset(c.preset);
    } catch (const InputError& e) {
      issues.push_back({prefix_of(c) + ".preset", c.preset, e.issue().expected});
    }
  }
  s.rate_Hz = c.rate_Hz;
  s.mount = c.mount;
  apply_specs(c, issues, [&s](const std::string& n, double v) { return s.set(n, v); });
  for (auto& i : s.validate(prefix_of(c))) issues.push_back(std::move(i));
  throw_if_any(std::move(issues));
  return s;
}

DvlSettings dvl_settings(const SensorConfig& c) {
  check_type(c, SensorType::dvl);
  std::vector<ConfigIssue> issues;
  DvlSettings s;
  if (!c.preset.empty()) {
    try {
      s = DvlSettings::preset(c.preset);
    } catch (const InputError& e) {
      issues.push_back({prefix_of(c) + ".preset", c.preset, e.issue().expected});
    }
  }
  s.rate_Hz = c.rate_Hz;
  s.mount = c.mount;
  apply_specs(c, issues, [&s](const std::string& n, double v) {
    if (n == "velocity_noise_m_s") s.velocity_noise_m_s = v;
    else if (n == "scale_error") s.scale_error = v;
    else if (n == "max_altitude_m") s.max_altitude_m = v;
    else if (n == "min_altitude_m") s.min_altitude_m = v;
    else if (n == "dropout_probability") s.dropout_probability = v;
    else return false;
    return true;
  });
  for (auto& i : s.validate(prefix_of(c))) issues.push_back(std::move(i));
  throw_if_any(std::move(issues));
  return s;
}

namespace {
void no_preset(const SensorConfig& c, std::vector<ConfigIssue>& issues) {
  if (!c.preset.empty()) {
    issues.push_back({prefix_of(c) + ".preset", c.preset,
                      std::string("no presets for a ") + to_string(c.type) + " sensor"});
  }
}
}  // namespace

DepthSettings depth_settings(const SensorConfig& c) {
  check_type(c, SensorType::depth);
  std::vector<ConfigIssue> issues;
  no_preset(c, issues);
  DepthSettings s;
  s.rate_Hz = c.rate_Hz;
  s.mount = c.mount;
  apply_specs(c, issues, [&s](const std::string& n, double v) {
    if (n == "noise_m") s.noise_m = v;
    else if (n == "bias_m") s.bias_m = v;
    else return false;
    return true;
  });
  for (auto& i : s.validate(prefix_of(c))) issues.push_back(std::move(i));
  throw_if_any(std::move(issues));
  return s;
}

GpsSettings gps_settings(const SensorConfig& c) {
  check_type(c, SensorType::gps);
  std::vector<ConfigIssue> issues;
  no_preset(c, issues);
  GpsSettings s;
  s.rate_Hz = c.rate_Hz;
  s.mount = c.mount;
  apply_specs(c, issues, [&s](const std::string& n, double v) {
    if (n == "horizontal_noise_m") s.horizontal_noise_m = v;
    else if (n == "vertical_noise_m") s.vertical_noise_m = v;
    else if (n == "max_depth_m") s.max_depth_m = v;
    else return false;
    return true;
  });
  for (auto& i : s.validate(prefix_of(c))) issues.push_back(std::move(i));
  throw_if_any(std::move(issues));
  return s;
}

AhrsSettings ahrs_settings(const SensorConfig& c) {
  check_type(c, SensorType::ahrs);
  std::vector<ConfigIssue> issues;
  AhrsSettings s;
  if (!c.preset.empty()) {
    try {
      s = AhrsSettings::preset(c.preset);
    } catch (const InputError& e) {
      issues.push_back({prefix_of(c) + ".preset", c.preset, e.issue().expected});
    }
  }
  s.rate_Hz = c.rate_Hz;
  s.mount = c.mount;
  apply_specs(c, issues, [&s](const std::string& n, double v) {
    if (n == "heading_noise_rad") s.heading_noise_rad = v;
    else if (n == "attitude_noise_rad") s.attitude_noise_rad = v;
    else if (n == "heading_bias_rad") s.heading_bias_rad = v;
    else return false;
    return true;
  });
  for (auto& i : s.validate(prefix_of(c))) issues.push_back(std::move(i));
  throw_if_any(std::move(issues));
  return s;
}

UsblSettings usbl_settings(const SensorConfig& c) {
  check_type(c, SensorType::usbl);
  std::vector<ConfigIssue> issues;
  no_preset(c, issues);
  UsblSettings s;
  s.rate_Hz = c.rate_Hz;
  s.mount = c.mount;
  apply_specs(c, issues, [&s](const std::string& n, double v) {
    if (n == "position_noise_m") s.position_noise_m = v;
    else if (n == "range_noise_fraction") s.range_noise_fraction = v;
    else if (n == "latency_s") s.latency_s = v;
    else return false;
    return true;
  });
  for (auto& i : s.validate(prefix_of(c))) issues.push_back(std::move(i));
  throw_if_any(std::move(issues));
  return s;
}

// ---- models -------------------------------------------------------------------------------------

ImuModel::ImuModel(const ImuSettings& settings, std::uint64_t seed)
    : settings_(settings),
      rt_(settings.mount.rotation().transpose()),
      rng_(seed),
      clock_((throw_if_any(settings.validate()), settings.rate_Hz)) {
  gyro_b0_ = settings_.gyro_turn_on_bias_rad_s * normal3(rng_);
  accel_b0_ = settings_.accel_turn_on_bias_m_s2 * normal3(rng_);
}

Status ImuModel::observe(const SensorTruth& t) noexcept {
  if (!finite(t) || (observed_ && t.time_s < last_observed_s_)) return Status::fallback;
  const Vector3 w = t.velocity.tail<3>();
  const Vector3& r = settings_.mount.position_m;
  const Vector3 gravity_body = t.orientation.conjugate() * Vector3(0.0, 0.0, kGravity);
  const Vector3 accel_at_sensor =
      t.linear_acceleration_body + t.angular_acceleration_body.cross(r) + w.cross(w.cross(r));
  const Vector3 w_m = rt_ * w;
  const Vector3 f_m = rt_ * (accel_at_sensor - gravity_body);
  if (observed_ && sampled_) {  // trapezoid since the last observation
    const double h = t.time_s - last_observed_s_;
    int_w_ += 0.5 * h * (last_w_ + w_m);
    int_f_ += 0.5 * h * (last_f_ + f_m);
  }
  last_w_ = w_m;
  last_f_ = f_m;
  last_observed_s_ = t.time_s;
  observed_ = true;
  return Status::ok;
}

Status ImuModel::sample(const SensorTruth& t, ImuSample& out) noexcept {
  if (observed_ && t.time_s == last_observed_s_ && finite(t)) {
    // already observed at this time (poll): do not count it twice
  } else if (observe(t) != Status::ok) {
    return Status::fallback;
  }
  const double interval = sampled_ ? t.time_s - last_sample_s_ : 0.0;
  gauss_markov(gyro_beta_, interval, settings_.gyro_bias_instability_rad_s,
               settings_.gyro_bias_time_constant_s, rng_);
  gauss_markov(accel_beta_, interval, settings_.accel_bias_instability_m_s2,
               settings_.accel_bias_time_constant_s, rng_);
  const Vector3 w_mean = interval > 0.0 ? Vector3(int_w_ / interval) : last_w_;
  const Vector3 f_mean = interval > 0.0 ? Vector3(int_f_ / interval) : last_f_;
  int_w_.setZero();
  int_f_.setZero();
  sampled_ = true;
  last_sample_s_ = t.time_s;
  clock_.advance(t.time_s);
  // White noise of density N averaged over the nominal period: σ = N / √Δt.
  const double root_rate = std::sqrt(settings_.rate_Hz);
  out.time_s = t.time_s;
  out.angular_rate_rad_s =
      w_mean + gyro_bias() + settings_.gyro_noise_rad_s_sqrtHz * root_rate * normal3(rng_);
  out.specific_force_m_s2 =
      f_mean + accel_bias() + settings_.accel_noise_m_s2_sqrtHz * root_rate * normal3(rng_);
  return Status::ok;
}

bool ImuModel::poll(const SensorTruth& t, ImuSample& out) noexcept {
  if (observe(t) != Status::ok) return false;
  if (!clock_.due(t.time_s)) return false;
  return sample(t, out) == Status::ok;
}

DvlModel::DvlModel(const DvlSettings& settings, const SensorEnvironment& environment,
                   std::uint64_t seed)
    : settings_(settings),
      environment_(environment),
      rt_(settings.mount.rotation().transpose()),
      rng_(seed),
      clock_((throw_if_any(settings.validate()), settings.rate_Hz)) {
  std::vector<ConfigIssue> issues;
  need_positive(issues, "environment.seafloor_depth_m", environment.seafloor_depth_m);
  throw_if_any(std::move(issues));
  scale_ = settings_.scale_error * rng_.normal();
}

Status DvlModel::sample(const SensorTruth& t, DvlMeasurement& out, const char** reason) noexcept {
  const char* why = "bottom lock";
  Status status = Status::ok;
  if (!finite(t)) {
    if (reason) *reason = "truth not finite";
    return Status::fallback;
  }
  clock_.advance(t.time_s);
  const Vector3& r = settings_.mount.position_m;
  out.time_s = t.time_s;
  altitude_m_ = environment_.seafloor_depth_m - sensor_position(t, settings_.mount).z();
  // Draw every ping's numbers whether or not it is valid, so that lock changes do not shift the
  // random stream of later pings.
  const Vector3 noise = settings_.velocity_noise_m_s * normal3(rng_);
  const bool dropped = rng_.uniform() < settings_.dropout_probability;
  out.bottom_lock = true;
  out.valid = {{true, true, true}};
  out.std_m_s = Vector3::Constant(std::max(settings_.velocity_noise_m_s, 1e-3));
  if (altitude_m_ > settings_.max_altitude_m) {
    why = "no bottom lock: altitude above max_altitude_m";
    status = Status::rejected;
    out.bottom_lock = false;
  } else if (altitude_m_ < settings_.min_altitude_m) {
    why = "no bottom lock: altitude below min_altitude_m";
    status = Status::rejected;
    out.bottom_lock = false;
  } else if (dropped) {
    why = "dropout";
    status = Status::rejected;
    out.valid = {{false, false, false}};
  }
  if (status == Status::ok) {
    const Vector3 v_sensor = t.velocity.head<3>() + t.velocity.tail<3>().cross(r);
    out.velocity_m_s = (1.0 + scale_) * (rt_ * v_sensor) + noise;
  } else {
    out.velocity_m_s.setZero();
  }
  if (reason) *reason = why;
  return status;
}

bool DvlModel::poll(const SensorTruth& t, DvlMeasurement& out, Status& status,
                    const char** reason) noexcept {
  if (!clock_.due(t.time_s)) return false;
  status = sample(t, out, reason);
  return true;
}

DepthModel::DepthModel(const DepthSettings& settings, const SensorEnvironment& environment,
                       std::uint64_t seed)
    : settings_(settings),
      environment_(environment),
      rng_(seed),
      clock_((throw_if_any(settings.validate()), settings.rate_Hz)) {
  std::vector<ConfigIssue> issues;
  need_positive(issues, "environment.water_density_kg_m3", environment.water_density_kg_m3);
  need_nonnegative(issues, "environment.atmospheric_pressure_Pa", environment.atmospheric_pressure_Pa);
  throw_if_any(std::move(issues));
  bias_ = settings_.bias_m * rng_.normal();
}

Status DepthModel::sample(const SensorTruth& t, DepthMeasurement& out) noexcept {
  if (!finite(t)) return Status::fallback;
  clock_.advance(t.time_s);
  const double rho_g = environment_.water_density_kg_m3 * kGravity;
  const double depth =
      sensor_position(t, settings_.mount).z() + bias_ + settings_.noise_m * rng_.normal();
  out.time_s = t.time_s;
  out.pressure_Pa = environment_.atmospheric_pressure_Pa + rho_g * depth;
  out.std_Pa = std::max(rho_g * settings_.noise_m, 1.0);
  return Status::ok;
}

bool DepthModel::poll(const SensorTruth& t, DepthMeasurement& out) noexcept {
  if (!clock_.due(t.time_s)) return false;
  return sample(t, out) == Status::ok;
}

GpsModel::GpsModel(const GpsSettings& settings, const LocalNed& datum, std::uint64_t seed)
    : settings_(settings),
      datum_(datum),
      rng_(seed),
      clock_((throw_if_any(settings.validate()), settings.rate_Hz)) {}

Status GpsModel::sample(const SensorTruth& t, GpsFix& out, const char** reason) noexcept {
  if (!finite(t)) {
    if (reason) *reason = "truth not finite";
    return Status::fallback;
  }
  clock_.advance(t.time_s);
  const Vector3 antenna = sensor_position(t, settings_.mount);
  const Vector3 n = normal3(rng_);
  out.time_s = t.time_s;
  if (antenna.z() > settings_.max_depth_m) {
    if (reason) *reason = "no fix: antenna below max_depth_m";
    return Status::rejected;
  }
  const Vector3 measured = antenna + Vector3(settings_.horizontal_noise_m * n.x(),
                                             settings_.horizontal_noise_m * n.y(),
                                             settings_.vertical_noise_m * n.z());
  GeodeticPosition g;
  if (!datum_.try_to_geodetic(measured, g)) {
    if (reason) *reason = "position outside the geodetic range";
    return Status::fallback;
  }
  out.lat_deg = g.lat_deg;
  out.lon_deg = g.lon_deg;
  out.alt_m = g.h_m;
  out.horizontal_std_m = std::max(settings_.horizontal_noise_m, 0.01);
  out.vertical_std_m = std::max(settings_.vertical_noise_m, 0.01);
  if (reason) *reason = "fix";
  return Status::ok;
}

bool GpsModel::poll(const SensorTruth& t, GpsFix& out, Status& status,
                    const char** reason) noexcept {
  if (!clock_.due(t.time_s)) return false;
  status = sample(t, out, reason);
  return true;
}

AhrsModel::AhrsModel(const AhrsSettings& settings, std::uint64_t seed)
    : settings_(settings), rng_(seed), clock_((throw_if_any(settings.validate()), settings.rate_Hz)) {
  heading_bias_ = settings_.heading_bias_rad * rng_.normal();
}

Status AhrsModel::sample(const SensorTruth& t, AttitudeMeasurement& out) noexcept {
  if (!finite(t)) return Status::fallback;
  clock_.advance(t.time_s);
  const Vector3 rpy = euler_from_quaternion(t.orientation * settings_.mount.orientation);
  const Vector3 n = normal3(rng_);
  out.time_s = t.time_s;
  out.rpy_rad.x() = wrap_angle(rpy.x() + settings_.attitude_noise_rad * n.x());
  out.rpy_rad.y() = rpy.y() + settings_.attitude_noise_rad * n.y();
  out.rpy_rad.z() = wrap_angle(rpy.z() + heading_bias_ + settings_.heading_noise_rad * n.z());
  const double a = std::max(settings_.attitude_noise_rad, 1e-4);
  out.std_rad = Vector3(a, a, std::max(std::hypot(settings_.heading_noise_rad,
                                                  settings_.heading_bias_rad), 1e-4));
  return Status::ok;
}

bool AhrsModel::poll(const SensorTruth& t, AttitudeMeasurement& out) noexcept {
  if (!clock_.due(t.time_s)) return false;
  return sample(t, out) == Status::ok;
}

UsblModel::UsblModel(const UsblSettings& settings, const SensorEnvironment& environment,
                     std::uint64_t seed)
    : settings_(settings),
      environment_(environment),
      rng_(seed),
      clock_((throw_if_any(settings.validate()), settings.rate_Hz)) {
  if (!environment.usbl_transceiver_ned_m.allFinite()) {
    throw ConfigError("environment.usbl_transceiver_ned_m", "(not finite)", "expected 3 finite numbers, m");
  }
  queue_.resize(static_cast<std::size_t>(std::ceil(settings_.latency_s * settings_.rate_Hz)) + 2);
}

bool UsblModel::poll(const SensorTruth& t, PositionFix& out) noexcept {
  if (!finite(t)) return false;
  const int capacity = static_cast<int>(queue_.size());
  if (clock_.due(t.time_s)) {
    clock_.advance(t.time_s);
    const Vector3 pos = sensor_position(t, settings_.mount);
    const double range = (pos - environment_.usbl_transceiver_ned_m).norm();
    const double sigma = std::hypot(settings_.position_noise_m, settings_.range_noise_fraction * range);
    const double reported = std::max(sigma, 0.01);
    PositionFix fix;
    fix.time_s = t.time_s;
    fix.position = pos + sigma * normal3(rng_);
    fix.frame = PositionFrame::ned;
    fix.covariance_m2 = reported * reported * Matrix3::Identity();
    if (count_ == capacity) {  // full (only if time jumps far ahead): drop the oldest
      head_ = (head_ + 1) % capacity;
      --count_;
      ++dropped_;
    }
    queue_[static_cast<std::size_t>((head_ + count_) % capacity)] = fix;
    ++count_;
  }
  if (count_ > 0) {
    const PositionFix& oldest = queue_[static_cast<std::size_t>(head_)];
    if (t.time_s >= oldest.time_s + settings_.latency_s - 1e-9) {
      out = oldest;
      head_ = (head_ + 1) % capacity;
      --count_;
      return true;
    }
  }
  return false;
}

HeadingMeasurement heading_of(const AttitudeMeasurement& a) noexcept {
  HeadingMeasurement h;
  h.time_s = a.time_s;
  h.heading_rad = a.rpy_rad.z();
  h.std_rad = a.std_rad.z();
  return h;
}

SensorSuite::SensorSuite(const Vehicle& vehicle, const SensorSuiteSettings& settings) {
  const LocalNed datum(settings.datum);
  std::vector<ConfigIssue> issues;
  for (std::size_t k = 0; k < vehicle.sensors.size(); ++k) {
    const SensorConfig& c = vehicle.sensors[k];
    const std::uint64_t seed = splitmix64(settings.seed + k);
    try {
      switch (c.type) {
        case SensorType::imu:
          if (imu_.empty()) imu_.emplace_back(imu_settings(c), seed);
          break;
        case SensorType::dvl:
          if (dvl_.empty()) dvl_.emplace_back(dvl_settings(c), settings.environment, seed);
          break;
        case SensorType::depth:
          if (depth_.empty()) depth_.emplace_back(depth_settings(c), settings.environment, seed);
          break;
        case SensorType::gps:
          if (gps_.empty()) gps_.emplace_back(gps_settings(c), datum, seed);
          break;
        case SensorType::ahrs:
          if (ahrs_.empty()) ahrs_.emplace_back(ahrs_settings(c), seed);
          break;
        case SensorType::usbl:
          if (usbl_.empty()) usbl_.emplace_back(usbl_settings(c), settings.environment, seed);
          break;
      }
    } catch (const ConfigError& e) {
      for (const ConfigIssue& i : e.issues()) issues.push_back(i);
    }
  }
  throw_if_any(std::move(issues));
}

void SensorSuite::poll(const Simulator& simulator, SensorReadings& out) noexcept {
  poll(sensor_truth(simulator), out);
}

void SensorSuite::poll(const SensorTruth& t, SensorReadings& out) noexcept {
  out.has_imu = !imu_.empty() && imu_.front().poll(t, out.imu);
  out.has_dvl = !dvl_.empty() && dvl_.front().poll(t, out.dvl, out.dvl_status, &out.dvl_reason);
  out.has_depth = !depth_.empty() && depth_.front().poll(t, out.depth);
  out.has_gps = !gps_.empty() && gps_.front().poll(t, out.gps, out.gps_status, &out.gps_reason);
  out.has_attitude = !ahrs_.empty() && ahrs_.front().poll(t, out.attitude);
  out.has_position = !usbl_.empty() && usbl_.front().poll(t, out.position);
}

}  // namespace mvp
