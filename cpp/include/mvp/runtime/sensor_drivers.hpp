#pragma once
// The navigation sensors' drivers of the vehicle program: each reads its device's bytes over a
// ByteLink, cuts them into lines, parses them (runtime/sensor_protocols.hpp), checks the values,
// stamps every reading on arrival with the program's clock (monotonic on the vehicle) and queues it.
// SensorDrivers merges the drivers' queues in time order behind the ReadingSource interface the
// program's loop reads; the filter applies each sensor's mounting from the vehicle YAML.
//
//   DvlA50Driver     Water Linked DVL A50, JSON over TCP: a velocity report is a DVL measurement
//                    (σ per axis from its covariance); velocity_valid false or a status bit set is
//                    handed on marked "no bottom lock" (the filter counts and does not fuse it);
//                    dead-reckoning reports are counted, not fused (the filter dead-reckons itself).
//   GnssNmeaDriver   NMEA 0183: GGA with a fix of at least min_quality is a GPS fix, σ = HDOP · uere;
//                    no fix is counted (invalid), RMC and VTG are checked and counted.
//   VectorNavDriver  VectorNav ASCII (VNYMR): every line's angular rate and specific force is an IMU
//                    sample (the filter's predict runs at the unit's rate); its attitude is handed on
//                    at attitude_rate_Hz, yaw plus the declination.
// Out-of-range values (a speed, a rate, an HDOP beyond the config's bounds) are refused and counted;
// a driver that hears no well-formed message for stale_after_s is stale (counted; the log says so), and
// its device is reopened every reconnect_interval_s after an error.
//
// Threads: poll() is the producer (the lockstep clock's hook, or start()'s thread every
// millisecond on the wall clock), next() the consumer (the loop): single-producer single-consumer
// rings, nothing thrown. Nothing is allocated after construction, except that the DVL's JSON
// report is parsed into a document (nlohmann::json, bounded by kA50MaxReportBytes): on the vehicle
// that happens on the drivers' thread, never on the loop's (a test holds both).

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "mvp/config/links.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/runtime/byte_link.hpp"
#include "mvp/runtime/clock.hpp"
#include "mvp/runtime/reading_source.hpp"
#include "mvp/runtime/sensor_protocols.hpp"

namespace mvp {

/// What one driver saw (docs/vehicle_program.md: the summary's `sensors.<name>`).
struct SensorCounts {
  long bytes = 0;          ///< bytes read
  long lines = 0;          ///< framed lines
  long messages = 0;       ///< well-formed messages of the types the driver reads
  long readings = 0;       ///< readings handed to the filter (with marked ones)
  long bad_checksum = 0, no_checksum = 0, malformed = 0, oversize = 0, truncated = 0;
  long noise_bytes = 0;    ///< bytes outside any line
  long unknown = 0;        ///< well-formed messages of other types (ignored)
  long invalid = 0;        ///< the sensor says its data is not valid (no fix, no bottom lock, status)
  long out_of_range = 0;   ///< values beyond the plausible bounds (refused)
  long stale = 0;          ///< times the sensor went silent for stale_after_s
  long device_errors = 0, reopens = 0;
  long dropped = 0;        ///< readings lost to a full queue (the loop did not keep up)
  long rejected() const noexcept { return bad_checksum + no_checksum + malformed + oversize + truncated; }
};

class SensorDriver {
 public:
  /// `link` may be nullptr (a replay: nothing is read). `name` names the driver in counts and log.
  SensorDriver(std::string name, ByteLink* link, const SensorLinkConfig& config);
  virtual ~SensorDriver() = default;
  SensorDriver(const SensorDriver&) = delete;
  SensorDriver& operator=(const SensorDriver&) = delete;

  /// Reads what has arrived, stamping it now_s; reopens a failed device when due; judges
  /// staleness. The producer side. noexcept; allocates only in the DVL's JSON parse.
  void poll(double now_s) noexcept;
  /// Parses bytes as if they had arrived at now_s (the pure path poll() uses; tests, fuzzing).
  virtual void feed(const char* data, std::size_t n, double now_s) noexcept = 0;

  /// The oldest queued reading's stamp; false when the queue is empty. The consumer side.
  bool front_time(double& time_s) const noexcept;
  /// Takes the oldest queued reading.
  bool pop(SensorReadings& out) noexcept;

  const std::string& name() const noexcept { return name_; }
  /// Counts; read them from the consumer only once the producer has stopped (or in lockstep).
  const SensorCounts& counts() const noexcept { return counts_; }
  bool stale() const noexcept { return stale_.load(std::memory_order_relaxed); }
  /// A change worth a log entry since the last call ("dvl stale: ...", "gnss fix"), or "".
  const char* take_event() noexcept { return event_.exchange("", std::memory_order_acq_rel); }

 protected:
  void count(sensor_io::ParseError e) noexcept;
  void count_lines(const sensor_io::LineStats& now) noexcept;
  /// A well-formed message arrived: the staleness clock restarts.
  void alive(double now_s) noexcept;
  /// A reading (or a marked one) is queued.
  void emit(const SensorReadings& r) noexcept;
  /// Validity as the sensor reports it: a change is logged (`valid_text`, `invalid_text`).
  void set_valid(bool valid) noexcept;
  /// The line assembler's view of the driver is reset after a reconnection.
  virtual void reset_framing() noexcept = 0;

  SensorCounts counts_;
  std::string valid_text_, invalid_text_;

 private:
  static constexpr std::size_t kQueue = 1024;
  std::string name_;
  ByteLink* link_;
  SensorLinkConfig config_;
  std::unique_ptr<SensorReadings[]> queue_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  double last_usable_s_ = 0.0;
  double next_reopen_s_ = 0.0;
  bool valid_ = true;
  bool valid_known_ = false;
  std::atomic<bool> stale_{false};
  std::atomic<const char*> event_{""};
  std::string stale_text_, back_text_;
  sensor_io::LineStats seen_{};
  char buffer_[4096];
};

class DvlA50Driver final : public SensorDriver {
 public:
  DvlA50Driver(ByteLink* link, const DvlDriverConfig& config);
  void feed(const char* data, std::size_t n, double now_s) noexcept override;
  /// The last dead-reckoning report (for the log; not fused).
  const sensor_io::A50Position& last_position() const noexcept { return position_; }

 private:
  void reset_framing() noexcept override { lines_.reset(); }
  void on_line(const char* line, std::size_t n, double now_s) noexcept;
  DvlDriverConfig config_;
  sensor_io::LineAssembler<sensor_io::kA50MaxReportBytes> lines_{'{', false};
  sensor_io::A50Report report_;
  sensor_io::A50Position position_;
  SensorReadings out_;
};

class GnssNmeaDriver final : public SensorDriver {
 public:
  GnssNmeaDriver(ByteLink* link, const GnssDriverConfig& config);
  void feed(const char* data, std::size_t n, double now_s) noexcept override;

 private:
  void reset_framing() noexcept override { lines_.reset(); }
  void on_line(const char* line, std::size_t n, double now_s) noexcept;
  GnssDriverConfig config_;
  sensor_io::LineAssembler<128> lines_{'$', true};
  sensor_io::NmeaSentence sentence_;
  SensorReadings out_;
};

class VectorNavDriver final : public SensorDriver {
 public:
  /// `attitude_rate_Hz` resolved (the config's, or the vehicle's ahrs sensor's; 0: none).
  VectorNavDriver(ByteLink* link, const AhrsDriverConfig& config, double attitude_rate_Hz);
  void feed(const char* data, std::size_t n, double now_s) noexcept override;

 private:
  void reset_framing() noexcept override { lines_.reset(); }
  void on_line(const char* line, std::size_t n, double now_s) noexcept;
  AhrsDriverConfig config_;
  double attitude_period_s_ = 0.0;
  double next_attitude_s_ = 0.0;
  sensor_io::LineAssembler<192> lines_{'$', true};
  sensor_io::VnSample sample_;
  SensorReadings out_;
};

/// The drivers links.yaml configures, merged in time order. A plant (the simulated board, on a
/// simulated run) may stand behind them for the filter's start and the log's truth.
class SensorDrivers final : public ReadingSource {
 public:
  /// One driver per non-null link. `vehicle` gives the AHRS attitude rate when the config leaves
  /// it 0.
  SensorDrivers(const Vehicle& vehicle, const SensorLinksConfig& config, ByteLink* dvl, ByteLink* gnss,
                ByteLink* ahrs);
  ~SensorDrivers() override;

  /// Every driver's poll at now_s (the producer).
  void poll(double now_s) noexcept;
  /// Polls on a thread every millisecond against `clock` until stop() (the wall clock).
  void start(Clock& clock);
  void stop() noexcept;

  bool next(double up_to_s, SensorReadings& out) noexcept override;
  const char* take_event() noexcept override;
  bool navigation_start(EkfInitialState& out) override { return plant_ && plant_->navigation_start(out); }
  bool truth(Vector12& out) noexcept override { return plant_ && plant_->truth(out); }
  /// The plant behind the simulated sensors (nullptr: none).
  void set_plant(ReadingSource* plant) noexcept { plant_ = plant; }

  SensorDriver* dvl() noexcept { return dvl_.get(); }
  SensorDriver* gnss() noexcept { return gnss_.get(); }
  SensorDriver* ahrs() noexcept { return ahrs_.get(); }
  /// The drivers present, for the summary.
  int size() const noexcept { return count_; }
  SensorDriver* driver(int i) noexcept { return all_[i]; }

 private:
  std::unique_ptr<DvlA50Driver> dvl_;
  std::unique_ptr<GnssNmeaDriver> gnss_;
  std::unique_ptr<VectorNavDriver> ahrs_;
  SensorDriver* all_[3] = {nullptr, nullptr, nullptr};
  int count_ = 0;
  ReadingSource* plant_ = nullptr;
  std::thread thread_;
  std::atomic<bool> running_{false};
};

}  // namespace mvp
