#pragma once
// MVP's motor-controller board, simulated: the project's simulator behind the board's byte protocol
// (runtime/mcu_protocol.hpp), on the device side of a ByteLink (a pty pair or a socket pair), so
// that the vehicle program talks to it exactly as to the real board.
//
// What it does, at the plant's physics rate:
//   - parses the host's lines (checksums checked; rejected lines counted, NACKed when well framed);
//     PWMI enables a channel in thruster or pure mode, PWMC sets its target signal;
//   - the board's slew limiter: every 4 ms the output follows the target when it moves by at most
//     0.02 (5 /s), else steps 0.01 towards it (2.5 /s); the PWM frame (50 Hz) latches the output;
//   - a channel without a PWMC for 3 s goes to 0; a disabled channel gives no thrust (its servo holds);
//   - the latched signals drive the simulated thrusters (command = direction · (signal − neutral))
//     and servos (angle = direction · (signal − neutral) · 2 · range_rad), through links.yaml's map;
//   - reports from the simulated state: PWMR per enabled channel every 150 ms (ESC current from the
//     thruster's actual force, I = idle + k |F|^1.5), BARR every 200 ms (the vehicle's depth sensor
//     model's absolute pressure, mbar; garbage inside a depth_garbage fault window), MULR every
//     100 ms (a 16 V battery), SAFR every 1 s.
// The vehicle's other sensors (IMU, DVL, GPS, AHRS, USBL) are sampled after every physics step, as
// in SimulatedLoop, and handed out through the ReadingSource interface the real drivers implement,
// or, for those simulated behind their bytes (set_sensor_devices), written to their devices.
// Faults (links.yaml motor_controller.faults): link loss windows, board resets (channels off, 1 s
// boot silence), stuck channels, corrupt bytes; the mission's plant and sensor faults too.
//
// Lockstep: advance_to(t) runs everything up to t on the caller's thread (the LockstepClock's hook).
// Real time: start() runs it on its own thread against the monotonic clock; next() and truth() are
// then safe to call from the program's thread (a lock-free ring, a mutex-guarded snapshot).

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "mvp/config/links.hpp"
#include "mvp/runtime/byte_link.hpp"
#include "mvp/runtime/mcu_protocol.hpp"
#include "mvp/runtime/reading_source.hpp"
#include "mvp/runtime/simulated_loop.hpp"
#include "mvp/runtime/simulated_sensors.hpp"

namespace mvp {

struct SimulatedBoardCounts {
  long lines = 0;          ///< well-formed host lines
  long rejected = 0;       ///< host lines dropped (LineReader)
  long pwmc = 0, pwmi = 0;
  long ignored = 0;        ///< PWMC for a disabled channel, or anything while the link is down
  long resets = 0;
  long corrupt_sent = 0;   ///< corrupt chunks injected
  long tx_bytes = 0;
};

class SimulatedBoard final : public ReadingSource {
 public:
  /// `plant`: the loop settings of the mission (physics rate, thruster lag, current, navigation
  /// seed and start, the mission's faults); `wiring`: the board's channel map and its faults.
  SimulatedBoard(const Vehicle& vehicle, const SimulatedLoopSettings& plant, const MotorLinkConfig& wiring,
                 ByteLink& device);
  ~SimulatedBoard() override;

  /// Puts the plant at `state` (time 0), the channels off, the sensors fresh; draws the filter's
  /// start (navigation_start) as SimulatedLoop does for the same seed.
  void reset(const Vector12& state);
  /// Runs the board and the plant up to time_s. noexcept, no allocation.
  void advance_to(double time_s) noexcept;
  /// Runs advance_to(monotonic time since now) on a thread every millisecond until stop().
  void start();
  void stop() noexcept;

  /// The navigation sensors simulated behind their own bytes: each physics step's readings go to
  /// them first (they write what they simulate); the rest stays in this board's readings. Before
  /// reset().
  void set_sensor_devices(SimulatedSensorDevices* devices) noexcept { devices_ = devices; }

  bool next(double up_to_s, SensorReadings& out) noexcept override;
  bool navigation_start(EkfInitialState& out) override;
  bool truth(Vector12& out) noexcept override;

  const Simulator& simulator() const noexcept { return simulator_; }
  const SimulatedBoardCounts& counts() const noexcept { return counts_; }
  /// The signal the PWM frame latched on a channel (what the ESC or servo sees).
  double pulse_signal(int channel) const noexcept { return pulse_[static_cast<std::size_t>(channel)]; }
  bool channel_enabled(int channel) const noexcept { return enabled_[static_cast<std::size_t>(channel)]; }
  double time_s() const noexcept { return simulator_.state().time_s; }

 private:
  void on_line(const mcu::Message& m, double t) noexcept;
  void physics_step(double t) noexcept;
  void send_reports(double t) noexcept;
  void inject_corrupt(double t) noexcept;
  void send(const char* data, std::size_t n) noexcept;
  bool link_down(double t) const noexcept;
  void apply_pulses() noexcept;

  Vehicle vehicle_;
  SimulatedLoopSettings plant_;
  MotorLinkConfig wiring_;
  ByteLink& device_;
  Vehicle sensor_vehicle_;
  Simulator simulator_;
  FaultInjector faults_;
  std::optional<SensorSuite> sensors_;
  SimulatedSensorDevices* devices_ = nullptr;
  SensorReadings readings_;
  EkfInitialState nav_start_;
  double dt_ = 0.001;
  mcu::LineReader reader_;
  SimulatedBoardCounts counts_;
  // per channel
  std::array<bool, mcu::kMaxChannels> enabled_{};
  std::array<mcu::ChannelMode, mcu::kMaxChannels> mode_{};
  std::array<double, mcu::kMaxChannels> target_{}, output_{}, pulse_{}, last_command_s_{};
  std::array<bool, mcu::kMaxChannels> stuck_{};
  std::array<int, mcu::kMaxChannels> thruster_of_{}, servo_of_{};  ///< wiring index per channel (−1)
  Eigen::VectorXd commands_, servo_angles_;
  double next_slew_s_ = 0.0, next_frame_s_ = 0.0, next_pwmr_s_ = 0.0, next_barr_s_ = 0.0;
  double next_mulr_s_ = 0.0, next_safr_s_ = 0.0, next_corrupt_s_ = 0.0;
  int corrupt_kind_ = 0;
  int garbage_kind_ = 0;
  double boot_until_s_ = -1.0;
  std::size_t next_reset_ = 0;
  double last_pressure_Pa_ = kNaN;
  char rx_[4096];
  char tx_[1024];
  // readings ring (single producer: the board; single consumer: the program)
  static constexpr std::size_t kReadings = 8192;
  std::unique_ptr<SensorReadings[]> ring_;
  std::atomic<std::size_t> ring_head_{0}, ring_tail_{0};
  long readings_dropped_ = 0;
  std::mutex truth_mutex_;
  Vector12 truth_ = Vector12::Zero();
  std::thread thread_;
  std::atomic<bool> running_{false};
};

}  // namespace mvp
