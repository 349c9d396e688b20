#include "mvp/runtime/simulated_sensors.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/runtime/sensor_protocols.hpp"
#include "mvp/simulation/simulator.hpp"

namespace mvp {
namespace {

constexpr double kRad2Deg = 180.0 / kPi;
constexpr double kGaussNorth = 0.2, kGaussDown = 0.4;  ///< an Earth field for the magnetometer fields

}  // namespace

SimulatedSensorDevices::SimulatedSensorDevices(const SensorLinksConfig& config, bool lockstep, double seabed_depth_m)
    : config_(config), seabed_depth_m_(seabed_depth_m) {
  auto pair = [&](std::unique_ptr<FdLink>& host, std::unique_ptr<FdLink>& device) {
    std::tie(host, device) = lockstep ? socket_link_pair() : pty_link_pair();
  };
  if (config.gnss.link.enabled && config.gnss.link.transport == LinkTransport::simulated) pair(gnss_host_, gnss_device_);
  if (config.ahrs.link.enabled && config.ahrs.link.transport == LinkTransport::simulated) pair(ahrs_host_, ahrs_device_);
  if (config.dvl.link.enabled && config.dvl.link.transport == LinkTransport::simulated) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // loopback only
    a.sin_port = 0;                              // a free port
    socklen_t len = sizeof(a);
    if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
        ::listen(listen_fd_, 4) != 0 || ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
      const std::string why = std::strerror(errno);
      if (listen_fd_ >= 0) ::close(listen_fd_);
      throw IoError("127.0.0.1", why, "a loopback TCP port for the simulated DVL");
    }
    port_ = ntohs(a.sin_port);
    dvl_host_ = open_tcp("127.0.0.1", port_);  // the driver's connection, as to the A50's port 16171
    serve_dvl(nullptr, 0);                     // accept it now
  }
}

SimulatedSensorDevices::~SimulatedSensorDevices() {
  if (client_fd_ >= 0) ::close(client_fd_);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void SimulatedSensorDevices::write(ByteLink* device, const char* data, std::size_t n) noexcept {
  if (!device || n == 0) return;
  if (device->write_all(data, n)) counts_.tx_bytes += static_cast<long>(n);
  else ++counts_.tx_failures;
}

void SimulatedSensorDevices::serve_dvl(const char* data, std::size_t n) noexcept {
  if (listen_fd_ < 0) return;
  if (client_fd_ < 0) {  // the driver (re)connects: the A50 serves one client here
    client_fd_ = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (client_fd_ < 0) return;
    const int one = 1;
    ::setsockopt(client_fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    ++counts_.dvl_clients;
  }
  std::size_t sent = 0;
  while (sent < n) {
    const ssize_t w = ::send(client_fd_, data + sent, n - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      ++counts_.tx_failures;
      if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {  // the client went away
        ::close(client_fd_);
        client_fd_ = -1;
      }
      return;
    }
    sent += static_cast<std::size_t>(w);
  }
  counts_.tx_bytes += static_cast<long>(n);
}

void SimulatedSensorDevices::take(SensorReadings& r, const SimState& truth) noexcept {
  const Vector3 true_rpy = euler_from_quaternion(truth.orientation);
  if (r.has_attitude) {
    attitude_ = r.attitude;
    has_attitude_ = true;
  }
  if (ahrs_device_) {
    if (r.has_imu) {
      const Vector3 rpy = has_attitude_ ? attitude_.rpy_rad : true_rpy;
      const Vector3 ypr_deg(wrap_angle(rpy.z()) * kRad2Deg, rpy.y() * kRad2Deg, wrap_angle(rpy.x()) * kRad2Deg);
      // The Earth's field in the sensor frame (a fixed dip), for the unit's magnetic fields.
      const Matrix3 R = rotation_from_euler(rpy);
      const Vector3 mag = R.transpose() * Vector3(kGaussNorth, 0.0, kGaussDown);
      const std::size_t n =
          sensor_io::write_vnymr(ypr_deg, mag, r.imu.specific_force_m_s2, r.imu.angular_rate_rad_s, buf_, sizeof(buf_));
      write(ahrs_device_.get(), buf_, n);
      ++counts_.ahrs_lines;
    }
    r.has_imu = false;
    r.has_attitude = false;
  }
  if (gnss_device_) {
    if (r.has_gps) {
      const double utc = std::fmod(r.gps.time_s, 86400.0);
      const bool fix = r.gps_status == Status::ok;
      const double hdop = r.gps.horizontal_std_m / config_.gnss.uere_m;
      const Vector3 v = truth.orientation * truth.velocity.head<3>();
      const double speed = std::hypot(v.x(), v.y());
      const double course = std::atan2(v.y(), v.x()) * kRad2Deg;
      std::size_t n = sensor_io::write_gga(utc, r.gps.lat_deg, r.gps.lon_deg, 1, 10, hdop, r.gps.alt_m, 0.0, fix,
                                           buf_, sizeof(buf_));
      n += sensor_io::write_rmc(utc, fix, r.gps.lat_deg, r.gps.lon_deg, speed, course, buf_ + n, sizeof(buf_) - n);
      n += sensor_io::write_vtg(course, speed, fix, buf_ + n, sizeof(buf_) - n);
      write(gnss_device_.get(), buf_, n);
      counts_.gnss_sentences += 3;
      if (!fix) ++counts_.gnss_no_fix;
    }
    r.has_gps = false;
  }
  if (listen_fd_ >= 0) {
    if (r.has_dvl) {
      sensor_io::A50Velocity v;
      const bool lock = r.dvl.bottom_lock && r.dvl_status == Status::ok;
      v.time_ms = std::isfinite(last_dvl_s_) ? (r.dvl.time_s - last_dvl_s_) * 1e3 : 0.0;
      last_dvl_s_ = r.dvl.time_s;
      v.velocity_m_s = lock ? r.dvl.velocity_m_s : Vector3::Zero();
      v.has_covariance = true;
      v.covariance = r.dvl.std_m_s.cwiseProduct(r.dvl.std_m_s).asDiagonal();
      v.fom_m_s = r.dvl.std_m_s.maxCoeff();
      v.altitude_m = lock ? std::max(0.0, seabed_depth_m_ - truth.position_m.z()) : -1.0;
      v.velocity_valid = lock;
      v.beams = 4;
      v.beams_valid = lock ? 4 : 0;
      std::size_t n = sensor_io::write_a50_velocity(v, buf_, sizeof(buf_));
      // The unit's own dead reckoning (here: the plant's path from the first report).
      if (!std::isfinite(start_.x())) start_ = truth.position_m;
      sensor_io::A50Position p;
      p.ts_s = r.dvl.time_s;
      p.position_m = truth.position_m - start_;
      p.std_m = 0.01 * r.dvl.time_s;
      p.rpy_deg = true_rpy * kRad2Deg;
      n += sensor_io::write_a50_position(p, buf_ + n, sizeof(buf_) - n);
      serve_dvl(buf_, n);
      ++counts_.dvl_reports;
      if (!lock) ++counts_.dvl_invalid;
    }
    r.has_dvl = false;
  }
}

}  // namespace mvp
