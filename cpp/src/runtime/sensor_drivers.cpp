#include "mvp/runtime/sensor_drivers.hpp"

#include "mvp/core/error.hpp"

#include <chrono>
#include <cmath>

namespace mvp {

using sensor_io::ParseError;

SensorDriver::SensorDriver(std::string name, ByteLink* link, const SensorLinkConfig& config)
    : name_(std::move(name)), link_(link), config_(config) {
  queue_ = std::make_unique<SensorReadings[]>(kQueue);
  stale_text_ = name_ + " stale: silent for " + format_number(config_.stale_after_s) + " s";
  back_text_ = name_ + " heard again";
}

void SensorDriver::poll(double now_s) noexcept {
  if (link_) {
    if (!link_->is_open()) {
      if (now_s >= next_reopen_s_) {
        next_reopen_s_ = now_s + config_.reconnect_interval_s;
        if (link_->reopen()) {
          ++counts_.reopens;
          reset_framing();
        }
      }
    }
    while (link_->is_open()) {
      const long r = link_->read_some(buffer_, sizeof(buffer_));
      if (r == 0) break;
      if (r < 0) {
        ++counts_.device_errors;
        link_->close();
        next_reopen_s_ = now_s + config_.reconnect_interval_s;
        break;
      }
      feed(buffer_, static_cast<std::size_t>(r), now_s);
    }
  }
  if (!stale_.load(std::memory_order_relaxed) && now_s - last_usable_s_ > config_.stale_after_s + 1e-9) {
    stale_.store(true, std::memory_order_relaxed);
    ++counts_.stale;
    event_.store(stale_text_.c_str(), std::memory_order_release);
  }
}

void SensorDriver::count(ParseError e) noexcept {
  switch (e) {
    case ParseError::ok: break;
    case ParseError::bad_checksum: ++counts_.bad_checksum; break;
    case ParseError::no_checksum: ++counts_.no_checksum; break;
    case ParseError::malformed:
    case ParseError::too_deep: ++counts_.malformed; break;
    case ParseError::unknown: ++counts_.unknown; break;
    case ParseError::oversize: ++counts_.oversize; break;
    case ParseError::truncated: ++counts_.truncated; break;
  }
}

void SensorDriver::count_lines(const sensor_io::LineStats& now) noexcept {
  counts_.bytes += now.bytes - seen_.bytes;
  counts_.lines += now.lines - seen_.lines;
  counts_.noise_bytes += now.noise_bytes - seen_.noise_bytes;
  seen_ = now;
}

void SensorDriver::alive(double now_s) noexcept {
  last_usable_s_ = now_s;
  if (stale_.exchange(false, std::memory_order_relaxed)) event_.store(back_text_.c_str(), std::memory_order_release);
}

void SensorDriver::emit(const SensorReadings& r) noexcept {
  const std::size_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= kQueue) {
    ++counts_.dropped;
    return;
  }
  queue_[head % kQueue] = r;
  head_.store(head + 1, std::memory_order_release);
  ++counts_.readings;
}

void SensorDriver::set_valid(bool valid) noexcept {
  if (valid_known_ && valid == valid_) return;
  const bool first = !valid_known_;
  valid_known_ = true;
  valid_ = valid;
  if (first && valid) return;  // a sensor that starts valid is not news
  event_.store(valid ? valid_text_.c_str() : invalid_text_.c_str(), std::memory_order_release);
}

bool SensorDriver::front_time(double& time_s) const noexcept {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return false;
  const SensorReadings& r = queue_[tail % kQueue];
  time_s = r.has_imu ? r.imu.time_s : r.has_dvl ? r.dvl.time_s : r.has_gps ? r.gps.time_s
         : r.has_attitude ? r.attitude.time_s : r.depth.time_s;
  return true;
}

bool SensorDriver::pop(SensorReadings& out) noexcept {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return false;
  out = queue_[tail % kQueue];
  tail_.store(tail + 1, std::memory_order_release);
  return true;
}

// ---- DVL A50 ----

DvlA50Driver::DvlA50Driver(ByteLink* link, const DvlDriverConfig& config)
    : SensorDriver("dvl", link, config.link), config_(config) {
  valid_text_ = "dvl bottom lock";
  invalid_text_ = "dvl: no bottom lock (velocity_valid false or status set): not fused";
}

void DvlA50Driver::feed(const char* data, std::size_t n, double now_s) noexcept {
  lines_.feed(data, n, [&](const char* line, std::size_t k) { on_line(line, k, now_s); },
              [&](ParseError e) { count(e); });
  count_lines(lines_.stats());
}

void DvlA50Driver::on_line(const char* line, std::size_t n, double now_s) noexcept {
  const ParseError e = sensor_io::parse_a50(std::string_view(line, n), report_);
  if (e != ParseError::ok) {
    count(e);
    return;
  }
  ++counts_.messages;
  alive(now_s);
  if (report_.type == sensor_io::A50Type::position_local) {
    position_ = report_.position;
    return;
  }
  const sensor_io::A50Velocity& v = report_.velocity;
  Vector3 std_m_s = Vector3::Constant(std::isfinite(v.fom_m_s) ? std::max(v.fom_m_s, config_.min_std_m_s) : config_.min_std_m_s);
  bool in_range = v.velocity_m_s.norm() <= config_.max_speed_m_s && v.fom_m_s >= 0.0 &&
                  !(std::isfinite(v.altitude_m) && v.altitude_m < 0.0);
  if (v.has_covariance) {
    for (int i = 0; i < 3; ++i) {
      const double c = v.covariance(i, i);
      if (!(c >= 0.0)) in_range = false;
      else std_m_s[i] = std::max(std::sqrt(c), config_.min_std_m_s);
    }
  }
  const bool lock = v.velocity_valid && v.status == 0;
  if (lock && !in_range) {
    ++counts_.out_of_range;
    return;
  }
  out_ = SensorReadings{};
  out_.has_dvl = true;
  out_.dvl.time_s = now_s;
  out_.dvl.velocity_m_s = lock ? v.velocity_m_s : Vector3::Zero();
  out_.dvl.std_m_s = std_m_s;
  out_.dvl.bottom_lock = lock;
  if (!lock) {
    ++counts_.invalid;
    out_.dvl_status = Status::rejected;
    out_.dvl_reason = v.status != 0 ? "dvl status bits set" : "no bottom lock";
  }
  set_valid(lock);
  emit(out_);
}

// ---- GNSS NMEA ----

GnssNmeaDriver::GnssNmeaDriver(ByteLink* link, const GnssDriverConfig& config)
    : SensorDriver("gnss", link, config.link), config_(config) {
  valid_text_ = "gnss fix";
  invalid_text_ = "gnss: no fix (GGA quality below min_quality): not fused";
}

void GnssNmeaDriver::feed(const char* data, std::size_t n, double now_s) noexcept {
  lines_.feed(data, n, [&](const char* line, std::size_t k) { on_line(line, k, now_s); },
              [&](ParseError e) { count(e); });
  count_lines(lines_.stats());
}

void GnssNmeaDriver::on_line(const char* line, std::size_t n, double now_s) noexcept {
  const ParseError e = sensor_io::parse_nmea(line, n, sentence_);
  if (e != ParseError::ok) {
    count(e);
    return;
  }
  ++counts_.messages;
  alive(now_s);
  if (sentence_.type != sensor_io::NmeaType::gga) return;  // RMC, VTG: checked and counted
  const sensor_io::GgaData& g = sentence_.gga;
  const bool fix = g.quality >= config_.min_quality && g.has_position && std::isfinite(g.hdop) &&
                   std::isfinite(g.altitude_msl_m);
  set_valid(fix);
  if (!fix) {
    ++counts_.invalid;
    return;
  }
  if (!(g.hdop > 0.0 && g.hdop <= config_.max_hdop) || std::abs(g.altitude_msl_m) > 10000.0) {
    ++counts_.out_of_range;
    return;
  }
  out_ = SensorReadings{};
  out_.has_gps = true;
  out_.gps.time_s = now_s;
  out_.gps.lat_deg = g.lat_deg;
  out_.gps.lon_deg = g.lon_deg;
  out_.gps.alt_m = g.altitude_msl_m + g.geoid_separation_m;
  out_.gps.horizontal_std_m = g.hdop * config_.uere_m;
  out_.gps.vertical_std_m = config_.vertical_factor * out_.gps.horizontal_std_m;
  emit(out_);
}

// ---- VectorNav ----

VectorNavDriver::VectorNavDriver(ByteLink* link, const AhrsDriverConfig& config, double attitude_rate_Hz)
    : SensorDriver("ahrs", link, config.link), config_(config) {
  attitude_period_s_ = attitude_rate_Hz > 0.0 ? 1.0 / attitude_rate_Hz : 0.0;
  valid_text_ = "ahrs readings in range";
  invalid_text_ = "ahrs: readings out of range: not fused";
}

void VectorNavDriver::feed(const char* data, std::size_t n, double now_s) noexcept {
  lines_.feed(data, n, [&](const char* line, std::size_t k) { on_line(line, k, now_s); },
              [&](ParseError e) { count(e); });
  count_lines(lines_.stats());
}

void VectorNavDriver::on_line(const char* line, std::size_t n, double now_s) noexcept {
  const ParseError e = sensor_io::parse_vectornav(line, n, sample_);
  if (e != ParseError::ok) {
    count(e);
    return;
  }
  ++counts_.messages;
  alive(now_s);
  out_ = SensorReadings{};
  if (sample_.has_imu) {
    if (!(sample_.gyro_rad_s.cwiseAbs().maxCoeff() <= config_.max_rate_rad_s &&
          sample_.accel_m_s2.cwiseAbs().maxCoeff() <= config_.max_accel_m_s2)) {
      ++counts_.out_of_range;
      set_valid(false);
      return;
    }
    out_.has_imu = true;
    out_.imu.time_s = now_s;
    out_.imu.angular_rate_rad_s = sample_.gyro_rad_s;
    out_.imu.specific_force_m_s2 = sample_.accel_m_s2;
  }
  if (sample_.has_attitude && attitude_period_s_ > 0.0 && now_s >= next_attitude_s_ - 5e-4) {
    next_attitude_s_ = std::max(next_attitude_s_ + attitude_period_s_, now_s);
    constexpr double kDeg = kPi / 180.0;
    out_.has_attitude = true;
    out_.attitude.time_s = now_s;
    out_.attitude.rpy_rad = Vector3(sample_.ypr_deg.z() * kDeg, sample_.ypr_deg.y() * kDeg,
                                    (sample_.ypr_deg.x() + config_.declination_deg) * kDeg);
    out_.attitude.std_rad = config_.attitude_std_rad;
  }
  if (!out_.any()) return;
  set_valid(true);
  emit(out_);
}

// ---- the merge ----

SensorDrivers::SensorDrivers(const Vehicle& vehicle, const SensorLinksConfig& config, ByteLink* dvl, ByteLink* gnss,
                             ByteLink* ahrs) {
  if (dvl) {
    dvl_ = std::make_unique<DvlA50Driver>(dvl, config.dvl);
    all_[count_++] = dvl_.get();
  }
  if (gnss) {
    gnss_ = std::make_unique<GnssNmeaDriver>(gnss, config.gnss);
    all_[count_++] = gnss_.get();
  }
  if (ahrs) {
    double rate = config.ahrs.attitude_rate_Hz;
    if (rate <= 0.0)
      for (const SensorConfig& s : vehicle.sensors)
        if (s.type == SensorType::ahrs) {
          rate = s.rate_Hz;
          break;
        }
    ahrs_ = std::make_unique<VectorNavDriver>(ahrs, config.ahrs, rate);
    all_[count_++] = ahrs_.get();
  }
}

SensorDrivers::~SensorDrivers() { stop(); }

void SensorDrivers::poll(double now_s) noexcept {
  for (int i = 0; i < count_; ++i) all_[i]->poll(now_s);
}

void SensorDrivers::start(Clock& clock) {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this, &clock] {
    while (running_.load()) {
      poll(clock.now_s());
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
}

void SensorDrivers::stop() noexcept {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

bool SensorDrivers::next(double up_to_s, SensorReadings& out) noexcept {
  int best = -1;
  double best_t = kInf;
  for (int i = 0; i < count_; ++i) {
    double t = 0.0;
    if (all_[i]->front_time(t) && t < best_t) {
      best_t = t;
      best = i;
    }
  }
  if (best < 0 || best_t > up_to_s + 1e-9) return false;
  return all_[best]->pop(out);
}

const char* SensorDrivers::take_event() noexcept {
  for (int i = 0; i < count_; ++i)
    if (const char* e = all_[i]->take_event(); *e) return e;
  return plant_ ? plant_->take_event() : "";
}

}  // namespace mvp
