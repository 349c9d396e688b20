#include "mvp/runtime/motor_link.hpp"

#include <algorithm>

#include "mvp/navigation/ekf.hpp"
#include "mvp/sensors/sensor_settings.hpp"

namespace mvp {

const char* to_string(LinkState state) noexcept {
  switch (state) {
    case LinkState::waiting: return "waiting";
    case LinkState::up: return "up";
    case LinkState::lost: return "lost";
  }
  return "?";
}

MotorLink::MotorLink(const Vehicle& vehicle, const MotorLinkConfig& config, ByteLink* link)
    : config_(config), link_(link), thrusters_(static_cast<int>(vehicle.thrusters.size())) {
  if (thrusters_ > mcu::kMaxChannels)
    throw InputError("vehicle.thrusters", std::to_string(thrusters_),
                     "the motor board drives at most " + std::to_string(mcu::kMaxChannels) + " channels");
  thruster_of_channel_.fill(-1);
  for (const ThrusterChannel& c : config_.thrusters) {
    if (c.thruster_index < 0 || c.thruster_index >= thrusters_)
      throw InputError("motor_controller.thrusters", c.thruster, "not a thruster of " + vehicle.name);
    thruster_of_channel_[static_cast<std::size_t>(c.channel)] = c.thruster_index;
  }
  last_command_.fill(0.0);
  last_servo_.fill(0.0);
  telemetry_.current_A.fill(kNaN);
  telemetry_.pwmr_time_s.fill(kNaN);
  const double rho_g = vehicle.body.water_density_kg_m3 * kGravity;
  // The filter turns pressure into depth with the vehicle's density and standard atmosphere; the
  // barometer's own density and surface pressure (links.yaml) are applied here, once, by handing
  // the filter the pressure that gives the barometer's depth under the filter's conversion.
  const EkfSettings filter;  // its gravity and surface pressure (from_vehicle keeps them)
  filter_rho_g_ = vehicle.body.water_density_kg_m3 * filter.gravity_m_s2;
  filter_atmosphere_Pa_ = filter.atmospheric_pressure_Pa;
  baro_rho_g_ = (config_.barometer.water_density_kg_m3 > 0.0 ? config_.barometer.water_density_kg_m3
                                                            : vehicle.body.water_density_kg_m3) * filter.gravity_m_s2;
  for (const SensorConfig& s : vehicle.sensors)
    if (s.type == SensorType::depth) {
      depth_std_Pa_ = std::max(rho_g * depth_settings(s).noise_m, 1.0);
      break;
    }
}

bool MotorLink::write(const char* data, std::size_t n) noexcept {
  // Counted as produced, whether or not the device took them (a replay produces the same bytes).
  tx_bytes_ += static_cast<long>(n);
  if (!link_) return true;  // replay: the commands were sent in the original run
  if (!link_->is_open() || !link_->write_all(data, n)) {
    ++tx_failures_;
    return false;
  }
  return true;
}

bool MotorLink::enable_channels() noexcept {
  std::size_t n = 0;
  for (const ThrusterChannel& c : config_.thrusters)
    n += mcu::write_pwmi(c.channel, mcu::ChannelMode::thruster, tx_ + n, sizeof(tx_) - n);
  for (const ServoChannel& c : config_.servos)
    n += mcu::write_pwmi(c.channel, mcu::ChannelMode::pure, tx_ + n, sizeof(tx_) - n);
  return write(tx_, n);
}

double MotorLink::thruster_signal(int thruster, double command) const noexcept {
  for (const ThrusterChannel& c : config_.thrusters)
    if (c.thruster_index == thruster) {
      const double cmd = std::isfinite(command) ? command : 0.0;
      return std::clamp(c.neutral + c.direction * cmd, -1.0, 1.0);
    }
  return 0.0;
}

double MotorLink::servo_signal(int thruster, double angle_rad) const noexcept {
  for (const ServoChannel& c : config_.servos)
    if (c.thruster_index == thruster) {
      const double a = std::isfinite(angle_rad) ? angle_rad : 0.0;
      return std::clamp(c.neutral + c.direction * a / (2.0 * c.range_rad), 0.0, 1.0);
    }
  return 0.5;
}

bool MotorLink::send(const Eigen::VectorXd& commands, const Eigen::VectorXd& servo_angles_rad) noexcept {
  if (commands.size() != thrusters_) return false;
  std::size_t n = 0;
  for (const ThrusterChannel& c : config_.thrusters) {
    const double cmd = commands[c.thruster_index];
    last_command_[static_cast<std::size_t>(c.thruster_index)] = std::isfinite(cmd) ? cmd : 0.0;
    n += mcu::write_pwmc(c.channel, thruster_signal(c.thruster_index, cmd), tx_ + n, sizeof(tx_) - n);
  }
  for (const ServoChannel& c : config_.servos) {
    double a = last_servo_[static_cast<std::size_t>(c.thruster_index)];
    if (servo_angles_rad.size() == thrusters_ && std::isfinite(servo_angles_rad[c.thruster_index]))
      a = servo_angles_rad[c.thruster_index];
    last_servo_[static_cast<std::size_t>(c.thruster_index)] = a;
    n += mcu::write_pwmc(c.channel, servo_signal(c.thruster_index, a), tx_ + n, sizeof(tx_) - n);
  }
  return write(tx_, n);
}

bool MotorLink::send_zero_thrust() noexcept {
  std::size_t n = 0;
  for (const ThrusterChannel& c : config_.thrusters) {
    last_command_[static_cast<std::size_t>(c.thruster_index)] = 0.0;
    n += mcu::write_pwmc(c.channel, c.neutral, tx_ + n, sizeof(tx_) - n);
  }
  for (const ServoChannel& c : config_.servos)
    n += mcu::write_pwmc(c.channel, servo_signal(c.thruster_index, last_servo_[static_cast<std::size_t>(c.thruster_index)]),
                         tx_ + n, sizeof(tx_) - n);
  return write(tx_, n);
}

void MotorLink::on_message(const mcu::Message& m, double time_s) noexcept {
  last_line_s_ = time_s;
  BoardTelemetry& t = telemetry_;
  switch (m.type) {
    case mcu::MessageType::pwmr: {
      const auto ch = static_cast<std::size_t>(m.channel);
      t.current_A[ch] = m.value[0];
      t.enabled[ch] = m.enabled;
      t.pwmr_time_s[ch] = time_s;
      break;
    }
    case mcu::MessageType::barr:
      t.pressure_mbar = m.value[0];
      t.temperature_C = m.value[1];
      t.board_depth_m = m.value[2];
      t.barr_time_s = time_s;
      barr_new_ = true;
      break;
    case mcu::MessageType::mulr:
      t.voltage_V = m.value[0];
      t.current_A_total = m.value[1];
      t.power_W = m.value[2];
      t.mulr_time_s = time_s;
      break;
    case mcu::MessageType::safr:
      t.relay_closed = m.enabled;
      t.safr_time_s = time_s;
      break;
    case mcu::MessageType::ack: ++t.acks; break;
    case mcu::MessageType::nack: ++t.nacks; break;
    case mcu::MessageType::pwmc:
    case mcu::MessageType::pwmi: break;  // host -> board messages echoed back: ignored
  }
}

void MotorLink::ingest(const char* data, std::size_t n, double time_s) noexcept {
  reader_.feed(data, n, [&](const mcu::Message& m) { on_message(m, time_s); }, [](mcu::LineError) {});
  update_state(time_s);
}

void MotorLink::device_failed(double time_s) noexcept {
  failed_s_ = time_s;
  reader_.reset();
  next_reopen_s_ = time_s + config_.reconnect_interval_s;
}

void MotorLink::poll(double time_s) noexcept {
  rx_size_ = 0;
  failed_in_poll_ = false;
  if (link_) {
    if (!link_->is_open()) {
      if (time_s >= next_reopen_s_) {
        next_reopen_s_ = time_s + config_.reconnect_interval_s;
        if (link_->reopen()) ++reopens_;
      }
    }
    while (link_->is_open() && rx_size_ < kRxBytes) {
      const long r = link_->read_some(rx_ + rx_size_, kRxBytes - rx_size_);
      if (r > 0) {
        rx_size_ += static_cast<std::size_t>(r);
      } else {
        if (r < 0) failed_in_poll_ = true;
        break;
      }
    }
  }
  reader_.feed(rx_, rx_size_, [&](const mcu::Message& m) { on_message(m, time_s); }, [](mcu::LineError) {});
  if (failed_in_poll_) device_failed(time_s);
  update_state(time_s);
}

void MotorLink::update_state(double time_s) noexcept {
  const LinkState before = state_;
  const bool failed_since_line = std::isfinite(failed_s_) && (!std::isfinite(last_line_s_) || failed_s_ >= last_line_s_);
  if (std::isfinite(last_line_s_) && time_s - last_line_s_ <= config_.link_timeout_s && !failed_since_line) {
    state_ = LinkState::up;
  } else if (state_ == LinkState::up || failed_since_line) {
    state_ = LinkState::lost;
  }
  // Latched until clear_changes(): several updates may come before the program looks.
  if (before != LinkState::lost && state_ == LinkState::lost) became_lost_ = true;
  if (before != LinkState::up && state_ == LinkState::up) became_up_ = true;
}

bool MotorLink::take_depth(DepthMeasurement& out) noexcept {
  if (!barr_new_) return false;
  barr_new_ = false;
  const double depth_m = (telemetry_.pressure_mbar * 100.0 - config_.barometer.atmospheric_pressure_Pa) / baro_rho_g_;
  if (!(depth_m >= -kMaxDepthAboveSurface_m && depth_m <= config_.barometer.max_depth_m)) {
    ++depth_out_of_range_;  // garbage from the sensor: never fused
    return false;
  }
  out.time_s = telemetry_.barr_time_s;
  out.pressure_Pa = filter_atmosphere_Pa_ + filter_rho_g_ * depth_m;
  out.std_Pa = depth_std_Pa_;
  return true;
}

bool MotorLink::thrust_estimates(Eigen::VectorXd& forces_N) const noexcept {
  if (!(config_.current_A_per_N15 > 0.0) || forces_N.size() != thrusters_) return false;
  for (const ThrusterChannel& c : config_.thrusters)
    if (!std::isfinite(telemetry_.current_A[static_cast<std::size_t>(c.channel)])) return false;
  for (const ThrusterChannel& c : config_.thrusters) {
    const double i = telemetry_.current_A[static_cast<std::size_t>(c.channel)];
    const auto j = static_cast<std::size_t>(c.thruster_index);
    const double f = std::pow(std::max(0.0, i - config_.idle_current_A) / config_.current_A_per_N15, 2.0 / 3.0);
    forces_N[c.thruster_index] = last_command_[j] < 0.0 ? -f : f;
  }
  return true;
}

}  // namespace mvp
