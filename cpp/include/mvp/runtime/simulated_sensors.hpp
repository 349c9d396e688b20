#pragma once
// The navigation sensors, simulated behind their own bytes (runtime/sensor_protocols.hpp), so the
// vehicle program's drivers read them as they read the real units:
//   - a Water Linked DVL A50 serving its JSON reports on a loopback TCP port (velocity at the DVL
//     model's rate, velocity_valid false without bottom lock, σ² on the covariance's diagonal;
//     a dead-reckoning report with each);
//   - a GNSS receiver writing GGA, RMC and VTG at the GPS model's rate (no fix underwater:
//     quality 0, status V, as a receiver whose antenna is under water);
//   - a VectorNav AHRS writing $VNYMR at the IMU model's rate: the IMU model's angular rate and
//     specific force, the AHRS model's attitude when the vehicle has one (else the plant's).
// The serial ones are the device side of a pty pair on the wall clock (bytes cross a tty), of a
// socket pair in lockstep (a write is readable at once: deterministic). The simulated board hands
// each physics step's readings to take(); a sensor's outage (the mission's faults) makes it silent.

#include <memory>
#include <string>
#include <tuple>

#include "mvp/config/links.hpp"
#include "mvp/runtime/byte_link.hpp"
#include "mvp/sensors/measurements.hpp"

namespace mvp {

struct SimState;

struct SimulatedSensorCounts {
  long dvl_reports = 0, dvl_invalid = 0, gnss_sentences = 0, gnss_no_fix = 0, ahrs_lines = 0;
  long tx_bytes = 0, tx_failures = 0, dvl_clients = 0;
};

class SimulatedSensorDevices {
 public:
  /// Opens the devices links.yaml asks to simulate (a sensor not configured, or not `simulated`,
  /// is left to the board's readings). `lockstep`: socket pairs instead of ptys;
  /// `seabed_depth_m` for the DVL's altitude. Throws IoError.
  SimulatedSensorDevices(const SensorLinksConfig& config, bool lockstep, double seabed_depth_m);
  ~SimulatedSensorDevices();

  /// The host's ends for the drivers (nullptr: that sensor is not simulated here). The DVL's is a
  /// TCP connection to the simulated A50's port.
  ByteLink* dvl_host() noexcept { return dvl_host_.get(); }
  ByteLink* gnss_host() noexcept { return gnss_host_.get(); }
  ByteLink* ahrs_host() noexcept { return ahrs_host_.get(); }
  int dvl_port() const noexcept { return port_; }

  /// Writes the bytes of the readings this object simulates and clears their flags (the rest
  /// stays for the board's ring). `truth`: the plant's state for what a unit computes itself.
  /// noexcept, no allocation.
  void take(SensorReadings& readings, const SimState& truth) noexcept;
  const SimulatedSensorCounts& counts() const noexcept { return counts_; }

 private:
  void write(ByteLink* device, const char* data, std::size_t n) noexcept;
  void serve_dvl(const char* data, std::size_t n) noexcept;

  SensorLinksConfig config_;
  double seabed_depth_m_;
  std::unique_ptr<FdLink> gnss_host_, gnss_device_, ahrs_host_, ahrs_device_, dvl_host_;
  int listen_fd_ = -1, client_fd_ = -1, port_ = 0;
  bool has_attitude_ = false;
  AttitudeMeasurement attitude_;
  double last_dvl_s_ = kNaN;
  Vector3 start_ = Vector3::Constant(kNaN);
  SimulatedSensorCounts counts_;
  char buf_[2048];
};

}  // namespace mvp
