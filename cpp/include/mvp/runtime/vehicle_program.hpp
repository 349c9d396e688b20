#pragma once
// The program that runs on the vehicle (apps/mvp_vehicle.cpp is its command line): a VehicleLoop
// with the mission's helm, fed by the sensors (a ReadingSource) and the motor board's barometer, its
// commands sent to the motor board (MotorLink over a ByteLink), paced by a Clock, logged off the
// control thread (CycleLogger).
//
// One cycle k at t = k / control_rate:
//   1. the board's bytes are read and parsed (telemetry, depth), the sensors' readings up to t are
//      fused; both are recorded raw (replay);
//   2. the link is judged: lost (no line for link_timeout_s, or a device error) -> the helm goes to
//      its fail state and thrust is held at zero; back up -> the channels are enabled again, thrust
//      stays at zero until the operator asks for a state (resumption needs a person);
//   3. operator requests due are made; VehicleLoop::step(t) gives commands and servo angles;
//   4. they are sent (or zero thrust, and why, is sent instead); the cycle is logged;
//   5. the clock sleeps until the next cycle's start. A cycle that ends after the next one's start
//      is an overrun; cycles whose start has passed entirely are skipped (counted).
// The host watchdog: when no fresh command has been computed for watchdog_cycles periods (a stalled
// loop), watchdog_check() zeroes thrust through the link itself and the log says so. It runs on its
// own thread against the wall clock, or from the lockstep clock's hook in simulated time.
// After construction nothing in the cycle allocates or throws.

#include <atomic>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mvp/config/links.hpp"
#include "mvp/config/mission.hpp"
#include "mvp/runtime/clock.hpp"
#include "mvp/runtime/cycle_log.hpp"
#include "mvp/runtime/motor_link.hpp"
#include "mvp/runtime/operator_channel.hpp"
#include "mvp/runtime/power.hpp"
#include "mvp/runtime/reading_source.hpp"
#include "mvp/runtime/vehicle_loop.hpp"

namespace mvp {

struct ProgramOptions {
  double duration_s = kInf;                 ///< stop after this long (s of the program's clock)
  std::vector<OperatorRequest> requests;    ///< scripted operator requests (time-sorted here)
  bool stop_at_mission_end = true;          ///< stop once VehicleLoop::mission_complete
  /// Injected loop stalls (a fault test of the watchdog): at from_s the loop stops computing for
  /// seconds (it sleeps without sending anything).
  struct Stall {
    double from_s = 0.0;
    double seconds = 0.0;
  };
  std::vector<Stall> stalls;
};

/// Percentiles of a duration, µs.
struct TimingFigures {
  long samples = 0;
  double p50_us = 0.0, p99_us = 0.0, p999_us = 0.0, max_us = 0.0;
};

struct LinkLossEvent {
  double last_line_s = kNaN;   ///< the last well-formed line before the loss
  double detected_s = kNaN;    ///< when the program declared the link lost
  double up_again_s = kNaN;    ///< lines again
  double resumed_s = kNaN;     ///< the operator's request that resumed thrust
};

struct ProgramSummary {
  std::string stop_reason;     ///< "mission complete", "duration", "signal", "replay ended"
  double time_s = 0.0;
  long cycles = 0;
  long skipped_cycles = 0;     ///< whole periods missed (the loop was that late)
  long overruns = 0;           ///< cycles that ended after the next one's start
  TimingFigures late;          ///< start of a cycle after its scheduled time (wall clock)
  TimingFigures period_jitter; ///< |actual period − nominal|
  TimingFigures compute;       ///< poll + fuse + step + send
  double cpu_s = 0.0;          ///< CPU time of the loop's thread over the run
  double link_s = 0.0;         ///< of it, time in the motor link's reads and writes
  std::string final_state;
  mcu::LineCounts link;
  long tx_bytes = 0, tx_failures = 0, reopens = 0;
  std::vector<LinkLossEvent> link_losses;
  std::vector<double> watchdog_trips;  ///< times the host watchdog zeroed thrust
  std::vector<OperatorAnswer> answers;
  std::vector<ThrusterFailure> thruster_failures;
  std::string health_trip;
  long log_rows = 0, log_dropped = 0, raw_dropped = 0;
  long zero_thrust_cycles = 0;  ///< cycles that sent zero thrust instead of the loop's commands
  long operator_commands = 0;   ///< commands taken from the operator channel (or its replay)
};

class VehicleProgram {
 public:
  /// `motor` may be nullptr only for replay; `sensors` may be nullptr (no sensors besides the
  /// board's barometer: navigation cannot start). Throws ConfigError / InputError for a vehicle,
  /// mission or links that do not fit together.
  VehicleProgram(const Mission& mission, const Vehicle& vehicle, const LinksConfig& links, ByteLink* motor,
                 ReadingSource* sensors, Clock& clock, CycleLogger* logger = nullptr);
  ~VehicleProgram();

  /// Logs every cycle and the raw input (nullptr: no log). Before run(). On simulated time the
  /// logger waits for its writer rather than drop a row (CycleLogger::set_wait_when_full).
  void set_logger(CycleLogger* logger) noexcept {
    logger_ = logger;
    if (logger_) logger_->set_wait_when_full(clock_.simulated());
  }
  /// Takes the operator channel's commands at step 3 of each cycle, answers them and publishes the
  /// loop's state to it (nullptr: none). Before run().
  void set_operator_channel(OperatorChannel* channel) noexcept { operator_ = channel; }
  /// The payload ports the operator's `power` commands switch (nullptr: none). Before run().
  void set_power(PowerSwitch* power) noexcept { power_ = power; }
  /// The vocabulary the operator channel checks messages against: this mission's helm states,
  /// the vehicle's control modes, the power ports.
  OperatorVocabulary operator_vocabulary() const;

  /// Replays a raw.bin (read_raw_log) instead of reading the motor link and the sensors. The
  /// clock must be a LockstepClock.
  void set_replay(const std::vector<RawRecord>* records);

  /// Runs until the mission's end, the duration, stop(), or the end of the replay. Setup work
  /// (sizing) happens before the first cycle.
  ProgramSummary run(const ProgramOptions& options);
  /// Asks run() to stop at the next cycle (async-signal-safe: sets an atomic flag).
  void stop() noexcept { stop_.store(true); }

  /// The host watchdog's check at `now_s` (see above). Thread-safe against the loop.
  void watchdog_check(double now_s) noexcept;
  /// Starts the wall-clock watchdog thread (checks every period / 4); run() does it for a wall clock.
  void start_watchdog_thread();

  VehicleLoop& loop() noexcept { return loop_; }
  const MotorLink& motor() const noexcept { return motor_; }
  double period_s() const noexcept { return loop_.period_s(); }
  const std::shared_ptr<Helm>& helm() const noexcept { return helm_; }
  /// The helm's state names and owner names (the log's texts).
  std::vector<std::string> helm_state_names() const;
  std::vector<std::string> owner_names() const;

 private:
  struct Histogram;
  void cycle(std::uint32_t k, double t, const ProgramOptions& options, std::size_t& next_request,
             std::size_t& next_record, ProgramSummary& summary) noexcept;
  void fuse_reading(const SensorReadings& r, std::uint32_t k) noexcept;
  bool start_navigation_if_ready(const SensorReadings& r) noexcept;
  TransitionResult make_request(const std::string& state, double t, std::uint32_t k, ProgramSummary& summary) noexcept;
  void operator_command(const OperatorCommand& c, double t, std::uint32_t k, ProgramSummary& summary) noexcept;
  void publish_status(const CycleOutput& out, const char* source, double t) noexcept;

  Mission mission_;
  Vehicle vehicle_;
  LinksConfig links_;
  ReadingSource* sensors_;
  Clock& clock_;
  CycleLogger* logger_;
  std::shared_ptr<Helm> helm_;
  VehicleLoop loop_;
  MotorLink motor_;
  std::mutex link_mutex_;  ///< the loop's and the watchdog's writes to the motor link
  const std::vector<RawRecord>* replay_ = nullptr;
  std::atomic<bool> stop_{false};
  std::atomic<double> last_fresh_s_{0.0};
  std::atomic<bool> watchdog_tripped_{false};
  std::atomic<long> watchdog_trips_{0};
  std::atomic<double> watchdog_trip_s_{kNaN};
  std::atomic<bool> watchdog_run_{false};
  std::thread watchdog_thread_;
  bool awaiting_operator_ = false;  ///< the link came back: zero thrust until a request
  bool link_was_lost_ = false;
  bool nav_started_ = false;
  SensorReadings reading_;
  SensorReadings depth_reading_;
  Eigen::VectorXd thrust_estimate_;
  CycleRecord record_;
  char encoded_[kMaxEncodedReadings];
  std::vector<LinkLossEvent> losses_;   ///< capacity reserved
  std::vector<double> trips_;
  std::vector<OperatorAnswer> answers_;
  std::vector<std::size_t> request_order_;
  double previous_start_s_ = kNaN;
  const char* pending_event_ = "";
  double link_s_ = 0.0;
  OperatorChannel* operator_ = nullptr;
  PowerSwitch* power_ = nullptr;
  std::string request_name_;  ///< an operator's helm request (capacity reserved)
  OperatorStatus status_;
  long operator_commands_ = 0;
  std::unique_ptr<Histogram> late_, period_, compute_;
};

}  // namespace mvp
