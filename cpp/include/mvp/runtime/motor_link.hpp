#pragma once
// The host's side of the motor-controller link (runtime/mcu_protocol.hpp over a ByteLink): turns a
// cycle's thruster commands and servo angles into PWMC lines through the channel map of links.yaml,
// enables the channels (PWMI), and reads the board's reports into telemetry: the ESC currents
// (PWMR, turned into thrust estimates for the loop's thruster-health check), the barometer (BARR,
// an absolute pressure for the EKF's depth update), the power monitor (MULR) and the drop-weight
// relay (SAFR). It also judges the link: lost when no well-formed line came for link_timeout_s, or
// when the device reports an error (then it is reopened every reconnect_interval_s).
//
// Every call after construction is noexcept and allocates nothing. In replay the recorded bytes are
// fed with ingest() instead of being read from the device.

#include <array>
#include <cmath>

#include "mvp/allocation/allocator.hpp"
#include "mvp/config/links.hpp"
#include "mvp/core/types.hpp"
#include "mvp/runtime/byte_link.hpp"
#include "mvp/runtime/mcu_protocol.hpp"
#include "mvp/sensors/measurements.hpp"

namespace mvp {

enum class LinkState : unsigned char {
  waiting,  ///< no line from the board yet
  up,       ///< a well-formed line within link_timeout_s
  lost,     ///< none for link_timeout_s, or the device failed
};
const char* to_string(LinkState state) noexcept;

/// The latest of each report (NaN / false before the first).
struct BoardTelemetry {
  std::array<double, mcu::kMaxChannels> current_A{};
  std::array<bool, mcu::kMaxChannels> enabled{};
  std::array<double, mcu::kMaxChannels> pwmr_time_s{};
  double pressure_mbar = kNaN, temperature_C = kNaN, board_depth_m = kNaN, barr_time_s = kNaN;
  double voltage_V = kNaN, current_A_total = kNaN, power_W = kNaN, mulr_time_s = kNaN;
  bool relay_closed = false;
  double safr_time_s = kNaN;
  long acks = 0, nacks = 0;
};

class MotorLink {
 public:
  /// `link` may be nullptr (replay: bytes come through ingest(), commands go nowhere). The depth
  /// measurement's σ is the vehicle's depth sensor noise (ρ g noise_m).
  MotorLink(const Vehicle& vehicle, const MotorLinkConfig& config, ByteLink* link);

  /// Reads what arrived (up to kRxBytes) and parses it (ingest); reopens a failed device when due.
  /// rx() holds the bytes read by this poll (for the raw log).
  void poll(double time_s) noexcept;
  /// Parses bytes as if read at time_s.
  void ingest(const char* data, std::size_t n, double time_s) noexcept;
  /// Marks the device failed at time_s (a read error: replay records it).
  void device_failed(double time_s) noexcept;
  /// Updates the state at time_s from the time of the last line (poll and ingest call it).
  void update_state(double time_s) noexcept;

  /// PWMI for every mapped channel (thrusters in thruster mode, servos in pure mode).
  bool enable_channels() noexcept;
  /// PWMC for every channel from the allocation's commands and servo angles.
  bool send(const Eigen::VectorXd& commands, const Eigen::VectorXd& servo_angles_rad) noexcept;
  /// PWMC neutral for every thruster; servos at `servo_angles_rad` (empty: the last sent).
  bool send_zero_thrust() noexcept;
  /// The thrust signal a command gives on its channel (direction, neutral, clamped to −1 … 1).
  double thruster_signal(int thruster, double command) const noexcept;
  double servo_signal(int thruster, double angle_rad) const noexcept;

  /// The BARR received since the last call, as a depth measurement (pressure in Pa) stamped time_s:
  /// depth from the barometer's density and surface pressure (links.yaml motor_controller.barometer),
  /// handed on as the pressure the filter's conversion (standard atmosphere, the vehicle's density)
  /// turns into that depth. A depth outside −2 m … max_depth_m is refused and counted.
  bool take_depth(DepthMeasurement& out) noexcept;
  /// BARR readings refused as out of range.
  long depth_out_of_range() const noexcept { return depth_out_of_range_; }
  /// Thrust estimates from the ESC currents (N, signed as the last command), one per thruster;
  /// false when the telemetry is off or a thruster's PWMR has not arrived yet.
  bool thrust_estimates(Eigen::VectorXd& forces_N) const noexcept;

  LinkState state() const noexcept { return state_; }
  /// Whether the state became lost / up since clear_changes() (update_state() latches them).
  bool became_lost() const noexcept { return became_lost_; }
  bool became_up() const noexcept { return became_up_; }
  void clear_changes() noexcept { became_lost_ = became_up_ = false; }
  double last_line_s() const noexcept { return last_line_s_; }
  const mcu::LineCounts& counts() const noexcept { return reader_.counts(); }
  const BoardTelemetry& telemetry() const noexcept { return telemetry_; }
  /// Bytes the link was given to send (those it could not send are also in tx_failures()).
  long tx_bytes() const noexcept { return tx_bytes_; }
  long tx_failures() const noexcept { return tx_failures_; }
  long reopens() const noexcept { return reopens_; }
  const char* rx() const noexcept { return rx_; }
  std::size_t rx_size() const noexcept { return rx_size_; }
  /// The device failed during the last poll (read error).
  bool failed_in_poll() const noexcept { return failed_in_poll_; }
  static constexpr std::size_t kRxBytes = 8192;

 private:
  bool write(const char* data, std::size_t n) noexcept;
  void on_message(const mcu::Message& m, double time_s) noexcept;

  MotorLinkConfig config_;
  ByteLink* link_;
  int thrusters_ = 0;
  std::array<int, mcu::kMaxChannels> thruster_of_channel_{};
  std::array<double, mcu::kMaxChannels> last_command_{};  ///< per thruster
  std::array<double, mcu::kMaxChannels> last_servo_{};    ///< per thruster (rad)
  mcu::LineReader reader_;
  BoardTelemetry telemetry_;
  bool barr_new_ = false;
  double depth_std_Pa_ = 100.0;
  static constexpr double kMaxDepthAboveSurface_m = 2.0;
  double filter_rho_g_ = 1025.0 * kGravity, baro_rho_g_ = 1025.0 * kGravity;
  double filter_atmosphere_Pa_ = 101325.0;
  long depth_out_of_range_ = 0;
  LinkState state_ = LinkState::waiting;
  bool became_lost_ = false, became_up_ = false;
  double last_line_s_ = kNaN;
  double failed_s_ = kNaN;        ///< when the device last failed (NaN: it did not)
  double next_reopen_s_ = 0.0;
  bool failed_in_poll_ = false;
  long tx_bytes_ = 0, tx_failures_ = 0, reopens_ = 0;
  char rx_[kRxBytes];
  std::size_t rx_size_ = 0;
  char tx_[64 * mcu::kMaxChannels];
};

}  // namespace mvp
