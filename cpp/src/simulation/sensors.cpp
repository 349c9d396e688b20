#include "mvp/simulation/sensors.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "mvp/simulation/simulator.hpp"

namespace mvp {
namespace {

void need(std::vector<ConfigIssue>& issues, const std::string& path, double value, bool ok,
          const char* expected) {
  if (!ok) issues.push_back({path, format_number(value), expected});
}
void need_positive(std::vector<ConfigIssue>& out, const std::string& path, double v) {
  need(out, path, v, std::isfinite(v) && v > 0.0, "must be > 0 and finite");
}
void need_nonnegative(std::vector<ConfigIssue>& out, const std::string& path, double v) {
  need(out, path, v, std::isfinite(v) && v >= 0.0, "must be >= 0 and finite");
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
                   std::uint64_t seed, double extra_scale, double time_offset_s)
    : settings_(settings),
      environment_(environment),
      rt_(settings.mount.rotation().transpose()),
      rng_(seed),
      clock_((throw_if_any(settings.validate()), settings.rate_Hz)),
      time_offset_s_(time_offset_s) {
  std::vector<ConfigIssue> issues;
  need_positive(issues, "environment.seafloor_depth_m", environment.seafloor_depth_m);
  need(issues, "mount_errors.dvl.time_offset_s", time_offset_s, std::fabs(time_offset_s) <= 5.0,
       "must be in [-5, 5] s");
  need(issues, "mount_errors.dvl.scale", extra_scale, std::fabs(extra_scale) < 0.5, "must be in (-0.5, 0.5)");
  throw_if_any(std::move(issues));
  scale_ = settings_.scale_error * rng_.normal() + extra_scale;
  if (time_offset_s_ > 0.0)
    pending_.resize(static_cast<std::size_t>(std::ceil(time_offset_s_ * settings_.rate_Hz)) + 2);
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
  if (pending_.empty()) {  // no hold-back: stamped now (+ a negative offset)
    if (!clock_.due(t.time_s)) return false;
    status = sample(t, out, reason);
    out.time_s += time_offset_s_;
    return true;
  }
  const int capacity = static_cast<int>(pending_.size());
  if (clock_.due(t.time_s)) {
    Pending p;
    p.status = sample(t, p.measurement, &p.reason);
    p.measurement.time_s = t.time_s + time_offset_s_;
    if (count_ == capacity) {  // full (only if time jumps far ahead): drop the oldest
      head_ = (head_ + 1) % capacity;
      --count_;
    }
    pending_[static_cast<std::size_t>((head_ + count_) % capacity)] = p;
    ++count_;
  }
  if (count_ > 0) {
    const Pending& oldest = pending_[static_cast<std::size_t>(head_)];
    if (t.time_s >= oldest.measurement.time_s - 1e-9) {
      out = oldest.measurement;
      status = oldest.status;
      if (reason) *reason = oldest.reason;
      head_ = (head_ + 1) % capacity;
      --count_;
      return true;
    }
  }
  return false;
}

DepthModel::DepthModel(const DepthSettings& settings, const SensorEnvironment& environment,
                       std::uint64_t seed, double offset_m)
    : settings_(settings),
      environment_(environment),
      rng_(seed),
      clock_((throw_if_any(settings.validate()), settings.rate_Hz)) {
  std::vector<ConfigIssue> issues;
  need_positive(issues, "environment.water_density_kg_m3", environment.water_density_kg_m3);
  need_nonnegative(issues, "environment.atmospheric_pressure_Pa", environment.atmospheric_pressure_Pa);
  need(issues, "mount_errors.depth.offset_m", offset_m, std::isfinite(offset_m), "must be finite");
  throw_if_any(std::move(issues));
  bias_ = settings_.bias_m * rng_.normal() + offset_m;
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

MagnetometerModel::MagnetometerModel(const MagnetometerSettings& settings, const SensorEnvironment& environment,
                                     std::uint64_t seed, const Vector3& extra_hard_iron_T,
                                     const Matrix3& extra_soft_iron)
    : settings_(settings),
      field_ned_T_(environment.magnetic_field_ned_T),
      rng_(seed),
      clock_((throw_if_any(settings.validate()), settings.rate_Hz)) {
  std::vector<ConfigIssue> issues;
  if (!field_ned_T_.allFinite())
    issues.push_back({"environment.magnetic_field_ned_T", "(not finite)", "expected 3 finite numbers, T"});
  if (!extra_hard_iron_T.allFinite())
    issues.push_back({"mount_errors.magnetometer.hard_iron_T", "(not finite)", "expected 3 finite numbers, T"});
  if (!extra_soft_iron.allFinite() || !extra_soft_iron.isApprox(extra_soft_iron.transpose(), 1e-12))
    issues.push_back({"mount_errors.magnetometer.soft_iron", "(not symmetric or not finite)",
                      "expected a finite symmetric deviation"});
  throw_if_any(std::move(issues));
  Matrix3 d = Matrix3::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) d(i, j) = d(j, i) = settings_.soft_iron * rng_.normal();
  soft_ = Matrix3::Identity() + d + extra_soft_iron;
  hard_ = settings_.hard_iron_T * normal3(rng_) + extra_hard_iron_T;
  const double smallest = Eigen::SelfAdjointEigenSolver<Matrix3>(soft_).eigenvalues().minCoeff();
  if (!(smallest >= 0.2))
    throw ConfigError("mount_errors.magnetometer.soft_iron", format_number(smallest),
                      "the soft iron I + D must stay positive definite (smallest eigenvalue >= 0.2)");
  soft_rt_ = soft_ * settings_.mount.rotation().transpose();
}

Status MagnetometerModel::sample(const SensorTruth& t, MagnetometerSample& out) noexcept {
  if (!finite(t)) return Status::fallback;
  clock_.advance(t.time_s);
  const Vector3 body = t.orientation.conjugate() * field_ned_T_;
  out.time_s = t.time_s;
  out.field_T = soft_rt_ * body + hard_ + settings_.noise_T * normal3(rng_);
  out.std_T = std::max(settings_.noise_T, 1e-9);
  return Status::ok;
}

bool MagnetometerModel::poll(const SensorTruth& t, MagnetometerSample& out) noexcept {
  if (!clock_.due(t.time_s)) return false;
  return sample(t, out) == Status::ok;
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
  const MountErrors& errors = settings.mount_errors;
  std::vector<ConfigIssue> issues;
  if (!errors.dvl_rpy_rad.allFinite())
    issues.push_back({"mount_errors.dvl.rpy_deg", "(not finite)", "expected 3 finite angles"});
  if (!errors.mag_rpy_rad.allFinite())
    issues.push_back({"mount_errors.magnetometer.rpy_deg", "(not finite)", "expected 3 finite angles"});
  if (!errors.gps_lever_arm_m.allFinite())
    issues.push_back({"mount_errors.gps.lever_arm_m", "(not finite)", "expected 3 finite numbers, m"});
  for (std::size_t k = 0; k < vehicle.sensors.size(); ++k) {
    const SensorConfig& c = vehicle.sensors[k];
    const std::uint64_t seed = splitmix64(settings.seed + k);
    try {
      switch (c.type) {
        case SensorType::imu:
          if (imu_.empty()) imu_.emplace_back(imu_settings(c), seed);
          break;
        case SensorType::dvl:
          if (dvl_.empty()) {
            DvlSettings d = dvl_settings(c);
            d.mount.orientation = (d.mount.orientation * quaternion_from_euler(errors.dvl_rpy_rad)).normalized();
            dvl_.emplace_back(d, settings.environment, seed, errors.dvl_scale, errors.dvl_time_offset_s);
          }
          break;
        case SensorType::depth:
          if (depth_.empty())
            depth_.emplace_back(depth_settings(c), settings.environment, seed, errors.depth_offset_m);
          break;
        case SensorType::gps:
          if (gps_.empty()) {
            GpsSettings g = gps_settings(c);
            g.mount.position_m += errors.gps_lever_arm_m;
            gps_.emplace_back(g, datum, seed);
          }
          break;
        case SensorType::ahrs:
          if (ahrs_.empty()) ahrs_.emplace_back(ahrs_settings(c), seed);
          break;
        case SensorType::usbl:
          if (usbl_.empty()) usbl_.emplace_back(usbl_settings(c), settings.environment, seed);
          break;
        case SensorType::magnetometer:
          if (mag_.empty()) {
            MagnetometerSettings m = magnetometer_settings(c);
            m.mount.orientation = (m.mount.orientation * quaternion_from_euler(errors.mag_rpy_rad)).normalized();
            mag_.emplace_back(m, settings.environment, seed, errors.mag_hard_iron_T, errors.mag_soft_iron);
          }
          break;
        case SensorType::camera: break;  // images are not simulated in the loop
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
  out.has_magnetometer = !mag_.empty() && mag_.front().poll(t, out.magnetometer);
}

}  // namespace mvp
