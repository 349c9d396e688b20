#include "mvp/runtime/simulated_board.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "mvp/runtime/clock.hpp"

namespace mvp {
namespace {

constexpr double kBootSilence_s = 1.0;   ///< a reset board says nothing for this long
constexpr double kBatteryVoltage = 16.0; ///< 4S lithium pack, nominal
constexpr double kBatteryResistance_ohm = 0.05;
constexpr double kElectronicsCurrent_A = 0.5;
constexpr double kServoCurrent_A = 0.1;
constexpr double kAtmosphere_Pa = 101325.0;

bool in_window(double t, double from, double to) noexcept { return t >= from - 1e-9 && t < to - 1e-9; }

}  // namespace

SimulatedBoard::SimulatedBoard(const Vehicle& vehicle, const SimulatedLoopSettings& plant,
                               const MotorLinkConfig& wiring, ByteLink& device)
    : vehicle_(vehicle),
      plant_(plant),
      wiring_(wiring),
      device_(device),
      sensor_vehicle_(simulated_sensor_vehicle(vehicle, plant)),
      simulator_(simulated_plant_vehicle(vehicle, plant), simulated_plant_settings(plant)),
      faults_(vehicle, plant.faults, plant.loop.navigation ? &sensor_vehicle_ : nullptr) {
  dt_ = simulated_plant_settings(plant).dt_s;
  thruster_of_.fill(-1);
  servo_of_.fill(-1);
  for (std::size_t i = 0; i < wiring_.thrusters.size(); ++i)
    thruster_of_[static_cast<std::size_t>(wiring_.thrusters[i].channel)] = static_cast<int>(i);
  for (std::size_t i = 0; i < wiring_.servos.size(); ++i)
    servo_of_[static_cast<std::size_t>(wiring_.servos[i].channel)] = static_cast<int>(i);
  const auto n = static_cast<Eigen::Index>(vehicle.thrusters.size());
  commands_ = Eigen::VectorXd::Zero(n);
  servo_angles_ = Eigen::VectorXd::Constant(n, kNaN);
  ring_ = std::make_unique<SensorReadings[]>(kReadings);
  sensors_.emplace(sensor_vehicle_, simulated_sensor_settings(vehicle_, plant_));
}

SimulatedBoard::~SimulatedBoard() { stop(); }

void SimulatedBoard::reset(const Vector12& state) {
  stop();
  simulator_.reset(state);
  faults_.apply_thrusters(simulator_);
  sensors_.reset();
  sensors_.emplace(sensor_vehicle_, simulated_sensor_settings(vehicle_, plant_));
  enabled_.fill(false);
  mode_.fill(mcu::ChannelMode::thruster);
  target_.fill(0.0);
  output_.fill(0.0);
  pulse_.fill(0.0);
  last_command_s_.fill(0.0);
  stuck_.fill(false);
  commands_.setZero();
  servo_angles_.setConstant(kNaN);
  simulator_.set_commands(commands_, servo_angles_);
  next_slew_s_ = next_frame_s_ = next_pwmr_s_ = next_barr_s_ = next_mulr_s_ = next_safr_s_ = 0.0;
  next_corrupt_s_ = 0.0;
  corrupt_kind_ = 0;
  garbage_kind_ = 0;
  boot_until_s_ = -1.0;
  next_reset_ = 0;
  reader_.reset(true);
  counts_ = SimulatedBoardCounts{};
  ring_head_.store(0);
  ring_tail_.store(0);
  nav_start_ = draw_navigation_start(simulator_.state(), plant_.navigation);
  truth_ = simulator_.dof_state();
  // The first poll at time 0, as SimulatedLoop fuses right after starting the filter.
  sensors_->poll(simulator_, readings_);
  faults_.apply_sensors(0.0, readings_);
  if (devices_) devices_->take(readings_, simulator_.state());
  if (readings_.has_depth) last_pressure_Pa_ = readings_.depth.pressure_Pa;
  readings_.has_depth = false;  // depth goes through the board's barometer (BARR)
  if (readings_.any()) {
    ring_[0] = readings_;
    ring_head_.store(1);
  }
}

bool SimulatedBoard::navigation_start(EkfInitialState& out) {
  if (plant_.navigation.initialisation != SimulatedNavigationSettings::Initialisation::truth) return false;
  out = nav_start_;
  return true;
}

bool SimulatedBoard::truth(Vector12& out) noexcept {
  std::lock_guard<std::mutex> lock(truth_mutex_);
  out = truth_;
  return true;
}

bool SimulatedBoard::next(double up_to_s, SensorReadings& out) noexcept {
  const std::size_t tail = ring_tail_.load(std::memory_order_relaxed);
  if (tail == ring_head_.load(std::memory_order_acquire)) return false;
  const SensorReadings& r = ring_[tail % kReadings];
  const double t = r.has_imu ? r.imu.time_s : r.has_dvl ? r.dvl.time_s : r.has_gps ? r.gps.time_s
                 : r.has_attitude ? r.attitude.time_s : r.position.time_s;
  if (t > up_to_s + 1e-9) return false;
  out = r;
  ring_tail_.store(tail + 1, std::memory_order_release);
  return true;
}

bool SimulatedBoard::link_down(double t) const noexcept {
  if (t < boot_until_s_) return true;
  for (const auto& w : wiring_.faults.link_loss)
    if (in_window(t, w.from_s, w.to_s)) return true;
  return false;
}

void SimulatedBoard::send(const char* data, std::size_t n) noexcept {
  if (n == 0 || link_down(simulator_.state().time_s)) return;
  if (device_.write_all(data, n)) counts_.tx_bytes += static_cast<long>(n);
}

void SimulatedBoard::on_line(const mcu::Message& m, double t) noexcept {
  const auto ch = static_cast<std::size_t>(m.channel);
  std::size_t n = 0;
  switch (m.type) {
    case mcu::MessageType::pwmi:
      ++counts_.pwmi;
      enabled_[ch] = true;
      mode_[ch] = m.mode;
      last_command_s_[ch] = t;
      n = mcu::write_ack(true, "PWMI", tx_, sizeof(tx_));
      break;
    case mcu::MessageType::pwmc:
      ++counts_.pwmc;
      if (!enabled_[ch]) {
        ++counts_.ignored;
        n = mcu::write_ack(false, "PWMC", tx_, sizeof(tx_));
        break;
      }
      target_[ch] = mode_[ch] == mcu::ChannelMode::pure ? std::clamp(m.value[0], 0.0, 1.0) : m.value[0];
      last_command_s_[ch] = t;
      break;
    default:
      ++counts_.ignored;  // reports are the board's to send
      break;
  }
  send(tx_, n);
}

void SimulatedBoard::apply_pulses() noexcept {
  commands_.setZero();
  servo_angles_.setConstant(kNaN);  // a servo without a live channel holds
  for (int ch = 0; ch < mcu::kMaxChannels; ++ch) {
    const auto c = static_cast<std::size_t>(ch);
    if (!enabled_[c]) continue;
    if (thruster_of_[c] >= 0 && mode_[c] == mcu::ChannelMode::thruster) {
      const ThrusterChannel& w = wiring_.thrusters[static_cast<std::size_t>(thruster_of_[c])];
      commands_[w.thruster_index] = w.direction * (pulse_[c] - w.neutral);
    } else if (servo_of_[c] >= 0 && mode_[c] == mcu::ChannelMode::pure) {
      const ServoChannel& w = wiring_.servos[static_cast<std::size_t>(servo_of_[c])];
      servo_angles_[w.thruster_index] = w.direction * (pulse_[c] - w.neutral) * 2.0 * w.range_rad;
    }
  }
  simulator_.set_commands(commands_, servo_angles_);
}

void SimulatedBoard::send_reports(double t) noexcept {
  const SimState& s = simulator_.state();
  double total = kElectronicsCurrent_A;
  auto esc_current = [&](int thruster) {
    const double f = std::abs(s.thruster_forces_N[thruster]);
    return wiring_.idle_current_A + wiring_.current_A_per_N15 * std::pow(f, 1.5);
  };
  for (const ThrusterChannel& w : wiring_.thrusters)
    if (enabled_[static_cast<std::size_t>(w.channel)]) total += esc_current(w.thruster_index);
  if (t >= next_pwmr_s_ - 1e-9) {
    next_pwmr_s_ = t + mcu::kPwmrPeriod_s;
    std::size_t n = 0;
    for (int ch = 0; ch < mcu::kMaxChannels; ++ch) {
      const auto c = static_cast<std::size_t>(ch);
      if (!enabled_[c]) continue;
      double current = kServoCurrent_A;
      if (thruster_of_[c] >= 0) current = esc_current(wiring_.thrusters[static_cast<std::size_t>(thruster_of_[c])].thruster_index);
      n += mcu::write_pwmr(ch, current, mode_[c], true, tx_ + n, sizeof(tx_) - n);
    }
    send(tx_, n);
  }
  if (t >= next_barr_s_ - 1e-9) {
    next_barr_s_ = t + mcu::kBarrPeriod_s;
    const double rho_g = vehicle_.body.water_density_kg_m3 * kGravity;
    double p = std::isfinite(last_pressure_Pa_) ? last_pressure_Pa_ : kAtmosphere_Pa + rho_g * std::max(0.0, s.position_m.z());
    for (const auto& w : wiring_.faults.depth_garbage) {
      if (!in_window(t, w.from_s, w.to_s)) continue;
      // Garbage in turn: a negative pressure, 10 km of water, a 50 m jump.
      switch (garbage_kind_++ % 3) {
        case 0: p = -5000.0; break;
        case 1: p = kAtmosphere_Pa + rho_g * 10000.0; break;
        default: p += rho_g * 50.0; break;
      }
      break;
    }
    send(tx_, mcu::write_barr(p / 100.0, 10.0, (p - kAtmosphere_Pa) / rho_g, tx_, sizeof(tx_)));
  }
  if (t >= next_mulr_s_ - 1e-9) {
    next_mulr_s_ = t + mcu::kMulrPeriod_s;
    const double v = kBatteryVoltage - kBatteryResistance_ohm * total;
    send(tx_, mcu::write_mulr(v, total, v * total, tx_, sizeof(tx_)));
  }
  if (t >= next_safr_s_ - 1e-9) {
    next_safr_s_ = t + mcu::kSafrPeriod_s;
    send(tx_, mcu::write_safr(true, tx_, sizeof(tx_)));
  }
}

void SimulatedBoard::inject_corrupt(double t) noexcept {
  for (const auto& c : wiring_.faults.corrupt) {
    if (!in_window(t, c.from_s, c.to_s) || t < next_corrupt_s_ - 1e-9) continue;
    next_corrupt_s_ = t + c.every_s;
    std::size_t n = 0;
    switch (corrupt_kind_++ % 4) {
      case 0: {  // a report whose checksum is wrong
        n = mcu::write_barr(1013.25, 10.0, 0.0, tx_, sizeof(tx_));
        if (n > 4) tx_[n - 3] = tx_[n - 3] == '0' ? '1' : '0';
        break;
      }
      case 1: {  // a line cut short by the next one
        static const char part[] = "$MULR,16.0";
        std::copy(part, part + sizeof(part) - 1, tx_);
        n = sizeof(part) - 1;
        break;
      }
      case 2: {  // binary noise (a deterministic pattern, every byte value in turn)
        for (std::size_t i = 0; i < 64; ++i) tx_[i] = static_cast<char>((i * 37 + static_cast<std::size_t>(counts_.corrupt_sent)) & 0xff);
        n = 64;
        break;
      }
      default: {  // an oversize line
        tx_[0] = '$';
        for (std::size_t i = 1; i < 300; ++i) tx_[i] = 'A';
        tx_[300] = '\r';
        tx_[301] = '\n';
        n = 302;
        break;
      }
    }
    ++counts_.corrupt_sent;
    send(tx_, n);
  }
}

void SimulatedBoard::physics_step(double t) noexcept {
  while (next_reset_ < wiring_.faults.board_resets.size() && t >= wiring_.faults.board_resets[next_reset_] - 1e-9) {
    ++next_reset_;
    ++counts_.resets;
    enabled_.fill(false);
    target_.fill(0.0);
    output_.fill(0.0);
    pulse_.fill(0.0);
    boot_until_s_ = t + kBootSilence_s;
    reader_.reset();
    apply_pulses();
  }
  for (const auto& s : wiring_.faults.stuck_channels) {
    const auto c = static_cast<std::size_t>(s.channel);
    if (stuck_[c] || t < s.from_s - 1e-9) continue;
    stuck_[c] = true;
    if (std::isfinite(s.signal)) output_[c] = s.signal;
  }
  if (t >= next_slew_s_ - 1e-9) {
    next_slew_s_ += mcu::kSlewInterval_s;
    const double follow = mcu::kSlewThreshold_per_s * mcu::kSlewInterval_s;
    for (std::size_t c = 0; c < static_cast<std::size_t>(mcu::kMaxChannels); ++c) {
      if (!enabled_[c] || stuck_[c]) continue;
      if (t - last_command_s_[c] > mcu::kChannelTimeout_s) target_[c] = 0.0;
      const double d = target_[c] - output_[c];
      output_[c] = std::abs(d) <= follow ? target_[c] : output_[c] + std::copysign(mcu::kSlewStep, d);
    }
  }
  if (t >= next_frame_s_ - 1e-9) {
    next_frame_s_ += 1.0 / mcu::kPwmFrameRate_Hz;
    pulse_ = output_;
    apply_pulses();
  }
  send_reports(t);
  inject_corrupt(t);
  faults_.apply_thrusters(simulator_);
  simulator_.step(dt_);
  sensors_->poll(simulator_, readings_);
  const double now = simulator_.state().time_s;
  faults_.apply_sensors(now, readings_);
  if (devices_) devices_->take(readings_, simulator_.state());
  if (readings_.has_depth) last_pressure_Pa_ = readings_.depth.pressure_Pa;
  readings_.has_depth = false;
  if (readings_.any()) {
    const std::size_t head = ring_head_.load(std::memory_order_relaxed);
    if (head - ring_tail_.load(std::memory_order_acquire) < kReadings) {
      ring_[head % kReadings] = readings_;
      ring_head_.store(head + 1, std::memory_order_release);
    } else {
      ++readings_dropped_;
    }
  }
}

void SimulatedBoard::advance_to(double time_s) noexcept {
  // What the host wrote since the last call arrives first.
  for (;;) {
    const long r = device_.read_some(rx_, sizeof(rx_));
    if (r <= 0) break;
    const double t = simulator_.state().time_s;
    if (link_down(t)) {
      ++counts_.ignored;
      continue;
    }
    reader_.feed(rx_, static_cast<std::size_t>(r), [&](const mcu::Message& m) {
      ++counts_.lines;
      on_line(m, t);
    }, [&](mcu::LineError) { ++counts_.rejected; });
  }
  while (simulator_.state().time_s < time_s - 0.5 * dt_) physics_step(simulator_.state().time_s);
  std::lock_guard<std::mutex> lock(truth_mutex_);
  truth_ = simulator_.dof_state();
}

void SimulatedBoard::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    run_at_normal_priority();  // the stand-in for a separate computer: never ahead of the loop
    const double t0 = monotonic_s();
    while (running_.load()) {
      advance_to(monotonic_s() - t0);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
}

void SimulatedBoard::stop() noexcept {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

}  // namespace mvp
