#pragma once
// The vehicle program's log, written off the control thread. The loop pushes one fixed-size
// CycleRecord per cycle and its raw input (the bytes from the motor board, the sensor readings, the
// operator's requests) into two lock-free single-producer/single-consumer rings; a background
// thread drains them every 50 ms into
//   log.csv (then log.1.csv, log.2.csv, … past log_rotate_bytes): the project's log format
//     (docs/log_format.md) plus the program's columns (docs/vehicle_program.md), one row per cycle;
//   timing.csv: per cycle, how late it started and how long it computed (not in log.csv, so a replay's
//     log can equal the original's byte for byte);
//   raw.bin: the raw input, for `mvp-vehicle --replay` (format in docs/vehicle_program.md).
// Every write goes to the kernel at once (write(2)), so a process killed with SIGKILL loses only what
// the rings held: at most the last 50 ms plus one drain. fdatasync every second bounds what a power
// cut loses. A full ring drops the record and counts it; the loop never waits for the disk.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mvp/config/vehicle.hpp"
#include "mvp/core/types.hpp"
#include "mvp/navigation/ekf.hpp"
#include "mvp/sensors/measurements.hpp"

namespace mvp {

constexpr int kMaxLoggedThrusters = 16;

/// One control cycle as logged. Texts are string literals (or empty), so the record copies cheaply.
struct CycleRecord {
  double time_s = 0.0;
  int mode = 0;
  int helm_state = -1;     ///< −1: no helm
  int helm_progress = -1;
  std::array<int, 12> owner{};  ///< owner code per DOF (Helm::owner_code_name; −3: none)
  std::uint8_t nav_status = 0, control_status = 0, allocation_status = 0;
  const char* link_state = "";
  const char* command_source = "";  ///< "loop" (computed this cycle), "zero: …" (thrust held at zero, why)
  const char* event = "";           ///< a log entry this cycle ("motor link lost", …), "" none
  bool navigation = false;
  bool has_truth = false;
  Vector12 state = Vector12::Zero();     ///< what guidance and control acted on (the estimate)
  Vector12 truth = Vector12::Zero();     ///< the simulated plant's true state (simulated board)
  Vector12 setpoint = Vector12::Zero();
  Vector12 tau_desired = Vector12::Zero();
  Vector12 tau_achieved = Vector12::Zero();
  std::array<double, kMaxLoggedThrusters> force_N{}, command{}, servo_rad{}, signal{};
  std::array<double, 3> nav_std_m{};
  long nav_accepted = 0, nav_rejected = 0;
  long link_rx_bytes = 0, link_tx_bytes = 0, link_lines = 0, link_rejected = 0;
  double pressure_mbar = kNaN, voltage_V = kNaN, current_A = kNaN;
  // timing.csv only
  double late_us = 0.0;     ///< start of the cycle after its scheduled time, µs
  double compute_us = 0.0;  ///< poll + fuse + step + send, µs
};

/// What raw.bin records, in order of the loop's calls: each record is
/// u8 kind, u32 cycle, u32 length, `length` bytes.
enum class RawKind : std::uint8_t {
  cycle = 1,          ///< f64 time_s: a cycle starts
  motor_rx = 2,       ///< the bytes read from the motor board this cycle
  readings = 3,       ///< one SensorReadings (encode_readings)
  request = 4,        ///< an operator request: the state's name
  device_failed = 5,  ///< the motor device reported an error (read failed)
  stall = 6,          ///< f64 seconds: the loop was stalled (an injected fault) this cycle
  navigation_start = 7,  ///< the filter's start (encode_navigation_start)
  operator_command = 8,  ///< an operator channel's command but a helm request (OperatorCommand's bytes)
  sensor_event = 9,   ///< a sensor driver's log entry (its text: "dvl stale: ...")
};

/// SensorReadings as bytes (host byte order; the reasons are not kept). Returns the length.
std::size_t encode_readings(const SensorReadings& r, char* out, std::size_t cap) noexcept;
bool decode_readings(const char* data, std::size_t n, SensorReadings& out) noexcept;
constexpr std::size_t kMaxEncodedReadings = 512;
/// An EkfInitialState as bytes (29 f64); decode checks the length.
std::size_t encode_navigation_start(const EkfInitialState& s, char* out, std::size_t cap) noexcept;
bool decode_navigation_start(const char* data, std::size_t n, EkfInitialState& out) noexcept;

/// A raw.bin record read back.
struct RawRecord {
  RawKind kind = RawKind::cycle;
  std::uint32_t cycle = 0;
  std::string data;
};
/// Reads a raw.bin (setup call: throws IoError for a missing or damaged file; a record cut short at
/// the end, as a killed process leaves it, is dropped).
std::vector<RawRecord> read_raw_log(const std::string& path);

/// Names of the log's columns for this vehicle (the header of log.csv), in order.
std::vector<std::string> cycle_log_columns(const Vehicle& vehicle, bool navigation, bool truth);

class CycleLogger {
 public:
  /// Creates `dir` (and parents), writes the headers and starts the writer thread. `modes` and
  /// `helm_states` name the indices in the records; `owner_names` the owner codes ≥ 0.
  /// Throws IoError when the folder or files cannot be created.
  CycleLogger(const std::string& dir, const Vehicle& vehicle, std::vector<std::string> helm_states,
              std::vector<std::string> owner_names, bool navigation, bool truth, double rotate_bytes);
  ~CycleLogger();
  CycleLogger(const CycleLogger&) = delete;
  CycleLogger& operator=(const CycleLogger&) = delete;

  /// Queues a record; false (counted in dropped()) when the ring is full. noexcept, no allocation.
  bool push(const CycleRecord& record) noexcept;
  /// Queues a raw record; false (counted) when it does not fit. noexcept, no allocation.
  bool raw(RawKind kind, std::uint32_t cycle, const void* data, std::size_t n) noexcept;
  /// true: push() and raw() wait for room instead of dropping (a run on simulated time, where no
  /// cycle can be late; the vehicle program sets it for the lockstep clock). Default false.
  void set_wait_when_full(bool wait) noexcept { wait_when_full_ = wait; }
  /// Drains both rings, writes and syncs, stops the thread. Idempotent.
  void close() noexcept;

  long dropped() const noexcept { return dropped_.load(); }
  long raw_dropped() const noexcept { return raw_dropped_.load(); }
  long rows_written() const noexcept { return rows_.load(); }
  int files() const noexcept { return files_.load(); }
  const std::string& dir() const noexcept { return dir_; }

  static constexpr std::size_t kRecords = 4096;          ///< ring capacity, cycles
  static constexpr std::size_t kRawBytes = 16u << 20;    ///< raw ring capacity, bytes

 private:
  void run() noexcept;
  void drain() noexcept;
  void open_log_file();
  void write_row(const CycleRecord& r);
  void write_fd(int fd, const std::string& text) noexcept;
  void write_bytes(int fd, const char* data, std::size_t n) noexcept;

  std::string dir_;
  std::vector<std::string> modes_, helm_states_, owner_names_, thrusters_;
  bool navigation_ = false, truth_ = false;
  double rotate_bytes_ = 0.0;
  std::unique_ptr<CycleRecord[]> records_;
  std::atomic<std::size_t> head_{0}, tail_{0};  ///< records: producer writes head, consumer tail
  std::unique_ptr<char[]> raw_;
  std::atomic<std::size_t> raw_head_{0}, raw_tail_{0};
  std::atomic<long> dropped_{0}, raw_dropped_{0}, rows_{0};
  std::atomic<int> files_{0};
  std::atomic<bool> stop_{false};
  int log_fd_ = -1, timing_fd_ = -1, raw_fd_ = -1;
  double log_bytes_ = 0.0;
  std::string header_, line_, timing_line_;
  std::thread thread_;
  bool closed_ = false;
  bool wait_when_full_ = false;
};

}  // namespace mvp
