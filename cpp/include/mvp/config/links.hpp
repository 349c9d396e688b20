#pragma once
// The vehicle program's hardware links (links.yaml, docs/vehicle_program.md): which transport
// reaches the motor-controller board, which board channel drives which thruster and servo (with
// direction and neutral), the loop's clock and watchdogs, real-time options, and, for the
// simulated board, the hardware faults it injects. Loaded strictly (every violation listed, as
// `path = value: expected`), against the vehicle so that thruster names are checked.

#include <string>
#include <vector>

#include "mvp/config/vehicle.hpp"

namespace mvp {

/// The motor-controller board's channels (0 … 15) and serial rate (docs/mcu_protocol.md).
constexpr int kMotorBoardChannels = 16;
constexpr int kMotorBoardBaud = 115200;

/// A thruster's ESC on a board channel (thruster mode: signal −1 … 1).
struct ThrusterChannel {
  std::string thruster;  ///< the vehicle's thruster name
  int thruster_index = -1;
  int channel = 0;
  double direction = 1.0;  ///< +1 or −1: the sign from command to signal (a reversed propeller)
  double neutral = 0.0;    ///< the signal at zero thrust (an ESC's dead-band centre), −0.2 … 0.2
};

/// An articulated thruster's servo on a board channel (pure mode: signal 0 … 1).
/// signal = neutral + direction · angle / (2 · range_rad), so ±range_rad spans the full 0 … 1.
struct ServoChannel {
  std::string thruster;
  int thruster_index = -1;
  int channel = 0;
  double direction = 1.0;
  double neutral = 0.5;    ///< the signal at servo angle 0
  double range_rad = 2.356;  ///< the angle at signal neutral ± 0.5 (full travel), rad
};

enum class LinkTransport : unsigned char { serial, tcp, simulated };
const char* to_string(LinkTransport transport) noexcept;

/// Faults the simulated board injects (transport simulated only): times are s from the start.
struct SimulatedBoardFaults {
  struct Window {
    double from_s = 0.0;
    double to_s = 0.0;
  };
  std::vector<Window> link_loss;     ///< the cable pulled: nothing crosses either way
  std::vector<double> board_resets;  ///< the board restarts: channels off, 1 s silent, then reports
  struct Stuck {
    int channel = 0;
    double from_s = 0.0;  ///< the channel's output freezes then …
    double signal = kNaN;  ///< … at this signal (an ESC latched on a wrong command); NaN: where it was
  };
  std::vector<Stuck> stuck_channels;
  /// Corrupt bytes in the board's output: every `every_s` inside the window one of each kind in
  /// turn (a bad checksum, a truncated line, binary noise, an oversize line).
  struct Corrupt {
    double from_s = 0.0;
    double to_s = 0.0;
    double every_s = 0.5;
  };
  std::vector<Corrupt> corrupt;
  /// BARR reports whose numbers are garbage inside these windows (a negative pressure, one of
  /// 10 km of water, a jump of 50 m in turn): the host must refuse them.
  std::vector<Window> depth_garbage;
};

/// The board's barometer (BARR) as a depth sensor: the pressure becomes depth with this water
/// density and surface pressure, and a pressure outside the plausible range is refused (counted).
struct BarometerConfig {
  double water_density_kg_m3 = 0.0;         ///< 0: the vehicle's body.water_density_kg_m3
  double atmospheric_pressure_Pa = 101325.0;  ///< the pressure the sensor reads at the surface, Pa
  double max_depth_m = 300.0;               ///< deeper than this (or above the surface by 2 m): refused
};

struct MotorLinkConfig {
  LinkTransport transport = LinkTransport::simulated;
  std::string device;   ///< serial
  int baud = 115200;    ///< serial
  std::string host;     ///< tcp
  int port = 0;         ///< tcp
  std::vector<ThrusterChannel> thrusters;  ///< one per vehicle thruster
  std::vector<ServoChannel> servos;        ///< one per articulated thruster
  /// No well-formed line from the board for this long: the link is lost, s. The board reports every
  /// 100 ms (MULR), so 0.4 s is four missed reports, and a loss is declared within 0.5 s of the
  /// cable being pulled at control rates down to 10 Hz.
  double link_timeout_s = 0.4;
  /// How often a lost serial or TCP link is reopened, s.
  double reconnect_interval_s = 1.0;
  /// ESC current per thrust for the thrusters' telemetry: |F| ≈ ((I − idle) / per_N15)^(2/3)
  /// from PWMR's current (a propeller's power goes as thrust^1.5); 0 turns the telemetry off.
  double current_A_per_N15 = 0.065;
  double idle_current_A = 0.1;
  BarometerConfig barometer;
  SimulatedBoardFaults faults;  ///< transport simulated only
};

/// The operator's local control channel (runtime/operator_channel.hpp): JSON lines over a Unix
/// socket or a TCP port bound to the loopback address. Off unless a socket or a port is given.
struct OperatorChannelConfig {
  std::string socket;      ///< Unix socket path ("": none)
  int tcp_port = 0;        ///< TCP port on 127.0.0.1 (0: none)
  /// The file holding the token commands that move the vehicle need: mode 0600 or stricter
  /// (refused at start if group or others may read it). Required when the channel is on.
  std::string token_file;
  int max_message_bytes = 1024;  ///< a longer line drops its client
  int max_clients = 4;           ///< further connections are told so and closed
  double rate_per_s = 20.0;      ///< messages per second per client (token bucket) ...
  int burst = 20;                ///< ... of this depth: a client beyond it is dropped
  int max_errors = 3;            ///< malformed or refused messages before a client is dropped
  double teleop_max_s = 2.0;     ///< the longest a teleop command holds without a new one, s
  std::string start_state;       ///< the helm state `start` asks for ("": no start command)
  std::string stop_state;        ///< the helm state `stop` asks for ("": no stop command)
  bool enabled() const noexcept { return !socket.empty() || tcp_port > 0; }
};

/// A payload port switched by a GPIO line (MVP's board drives its ports with MOSFETs).
struct PowerPortConfig {
  std::string name;
  int line = 0;             ///< the line's offset on the GPIO chip
  bool active_low = false;  ///< the port is on when the line is low
  bool initial_on = false;  ///< its state when the program starts
};

/// The power manager (runtime/power.hpp): `gpio` (a Linux GPIO character device), `simulated`,
/// or `none`.
struct PowerConfig {
  std::string backend = "none";
  std::string chip = "/dev/gpiochip0";  ///< gpio: the character device
  std::vector<PowerPortConfig> ports;
};

/// How a navigation sensor is reached (links.yaml sensors.dvl / gnss / ahrs). `simulated`: the
/// simulator's counterpart speaking the same bytes (the motor board must be simulated too).
struct SensorLinkConfig {
  bool enabled = false;       ///< the entry is in links.yaml
  LinkTransport transport = LinkTransport::simulated;
  std::string device;         ///< serial
  int baud = 115200;          ///< serial
  std::string host;           ///< tcp
  int port = 0;               ///< tcp
  double stale_after_s = 1.0;  ///< no accepted reading for this long: the sensor is stale (counted, logged)
  double reconnect_interval_s = 1.0;  ///< how often a failed device is reopened, s
};

/// Water Linked DVL A50, JSON over TCP (docs/sensor_protocols.md).
struct DvlDriverConfig {
  SensorLinkConfig link{false, LinkTransport::tcp, "", 115200, "192.168.194.95", 16171, 1.0, 1.0};
  double max_speed_m_s = 5.0;     ///< a faster velocity is out of range (refused)
  double min_std_m_s = 0.002;     ///< floor of the σ taken from the report's covariance, m/s
};

/// A GNSS receiver's NMEA 0183 over serial: GGA gives the fix, σ = HDOP · uere_m.
struct GnssDriverConfig {
  SensorLinkConfig link{false, LinkTransport::serial, "", 9600, "", 0, 2.0, 1.0};
  double uere_m = 2.0;            ///< user-equivalent range error, 1σ, m: horizontal σ = HDOP · uere
  double vertical_factor = 2.0;   ///< vertical σ = this · horizontal σ (GGA has no VDOP)
  int min_quality = 1;            ///< GGA fix quality below this: no fix (not fused)
  double max_hdop = 10.0;         ///< a larger HDOP: out of range (refused)
};

/// An AHRS / IMU speaking VectorNav's ASCII output (VNYMR; VNYPR, VNIMU also read): its angular
/// rate and specific force are the IMU samples that drive the filter's predict; its attitude is
/// forwarded at attitude_rate_Hz.
struct AhrsDriverConfig {
  SensorLinkConfig link{false, LinkTransport::serial, "", 115200, "", 0, 0.1, 1.0};
  double declination_deg = 0.0;   ///< added to the unit's (magnetic) yaw for true north
  /// Attitude readings forwarded per second (0: the vehicle's ahrs sensor's rate; a vehicle
  /// without an ahrs sensor uses the unit's rates and acceleration only).
  double attitude_rate_Hz = 0.0;
  Vector3 attitude_std_rad = Vector3(0.0035, 0.0035, 0.035);  ///< roll, pitch, yaw 1σ, rad
  double max_rate_rad_s = 35.0;   ///< faster: out of range (a VN-100's gyro spans ±2000 °/s)
  double max_accel_m_s2 = 160.0;  ///< larger: out of range (±16 g)
};

struct SensorLinksConfig {
  DvlDriverConfig dvl;
  GnssDriverConfig gnss;
  AhrsDriverConfig ahrs;
  bool any() const noexcept { return dvl.link.enabled || gnss.link.enabled || ahrs.link.enabled; }
};

struct LinksConfig {
  std::string source;
  MotorLinkConfig motor;
  SensorLinksConfig sensors;  ///< the navigation sensors' drivers (none: the simulated board's readings)
  /// Control rate, Hz (0: the mission's simulation.control_rate_Hz).
  double control_rate_Hz = 0.0;
  /// "wall" (the monotonic clock, on the vehicle) or "lockstep" (simulated time; transport simulated).
  std::string clock = "wall";
  /// Cycles without a freshly computed command before the host watchdog zeroes thrust.
  int watchdog_cycles = 3;
  /// Ask for SCHED_FIFO at this priority (1 … 99) and mlockall; 0: do not ask.
  int realtime_priority = 0;
  /// Start a new log file once the current one holds this many bytes.
  double log_rotate_bytes = 64.0 * 1024 * 1024;
  OperatorChannelConfig operator_channel;  ///< YAML key `operator`
  PowerConfig power;
};

/// Every thruster on channels 0 … N−1 in the vehicle's order, servos on the next channels;
/// transport simulated, wall clock.
LinksConfig default_links(const Vehicle& vehicle);
/// Throws ConfigError listing every violation.
LinksConfig load_links(const std::string& path, const Vehicle& vehicle);
LinksConfig load_links_from_string(const std::string& yaml, const Vehicle& vehicle,
                                   const std::string& source = "<string>");

}  // namespace mvp
