#pragma once
// The byte protocol of MVP's motor-controller board (an RP2040 driving the thrusters' ESCs and the
// servos, with a barometer, a power monitor and the drop-weight relay on board). docs/mcu_protocol.md
// is the one table of its messages; the constants below are that table's numbers.
//
// Framing: `$<BODY>*<XX>` and a line end (CR LF or LF), XX = the XOR of BODY's bytes as two upper-case
// hex digits. BODY is `TAG,field,...` in ASCII. Host -> board: PWMC (a channel's signal), PWMI (enable
// a channel in a mode). Board -> host: PWMR (a channel's current and state), BARR (barometer), MULR
// (power monitor), SAFR (drop-weight relay), ACK / NACK.
//
// Parsing is what faces the wire: LineReader assembles lines from any byte stream in a fixed buffer
// and hands each well-formed message to a callback; everything else (a bad or missing checksum, a
// line cut short by the next '$', a line longer than kMaxLineBytes, bytes outside a line, unknown
// tags, wrong field counts, numbers that do not parse or are not finite) is counted and dropped.
// No call here allocates or throws: they run every control cycle.

#include <cstddef>
#include <cstdint>

#include "mvp/config/links.hpp"

namespace mvp::mcu {

// ---- the protocol's numbers (docs/mcu_protocol.md) ----
constexpr std::size_t kMaxLineBytes = 80;  ///< '$' to the checksum's last digit; longer is oversize
constexpr int kMaxChannels = kMotorBoardChannels;  ///< channels 0 … 15
constexpr double kPwmMin_us = 1100.0;      ///< signal −1 (thruster mode) or 0 (pure mode)
constexpr double kPwmMax_us = 1900.0;      ///< signal +1 (both modes)
constexpr double kPwmNeutral_us = 1500.0;  ///< signal 0 in thruster mode
constexpr double kPwmFrameRate_Hz = 50.0;  ///< the board's PWM frame rate
constexpr double kSlewStep = 0.01;         ///< output step of the board's slew limiter (signal units)
constexpr double kSlewInterval_s = 0.004;  ///< … every 4 ms: at most 2.5 signal units per second
constexpr double kSlewThreshold_per_s = 5.0;  ///< slew limiting applies to changes faster than this
constexpr double kChannelTimeout_s = 3.0;  ///< a channel without a PWMC for this long goes to 0
constexpr double kPwmrPeriod_s = 0.15;     ///< PWMR per enabled channel
constexpr double kBarrPeriod_s = 0.2;
constexpr double kMulrPeriod_s = 0.1;
constexpr double kSafrPeriod_s = 1.0;
constexpr int kBaud = kMotorBoardBaud;

/// PWMI's mode: thruster (signal −1 … 1 -> 1100 … 1900 µs) or pure (0 … 1 -> 1100 … 1900 µs).
enum class ChannelMode : std::uint8_t { thruster = 0, pure = 1 };

/// The pulse width of a signal in a mode, µs (the signal clamped to the mode's range).
double pulse_us(double signal, ChannelMode mode) noexcept;

enum class MessageType : std::uint8_t { pwmc, pwmi, pwmr, barr, mulr, safr, ack, nack };
const char* to_string(MessageType type) noexcept;

/// One parsed message. Fields by type:
///   pwmc: channel, value[0] = signal;          pwmi: channel, mode;
///   pwmr: channel, value[0] = current A, mode, enabled;
///   barr: value = pressure mbar, temperature °C, depth m (the board's own; the host derives depth
///         from the pressure);
///   mulr: value = voltage V, current A, power W;  safr: enabled = relay closed (1) or open (0);
///   ack / nack: text = what the board acknowledges (a tag, up to 7 characters).
struct Message {
  MessageType type = MessageType::ack;
  int channel = -1;
  ChannelMode mode = ChannelMode::thruster;
  bool enabled = false;
  double value[3] = {0.0, 0.0, 0.0};
  char text[8] = {0};
};

/// Why a line was dropped.
enum class LineError : std::uint8_t {
  ok,
  bad_checksum,   ///< the checksum does not match, or is not two hex digits
  no_checksum,    ///< no '*' before the line end
  malformed,      ///< a known tag with wrong fields (count, not numbers, not finite, out of range)
  unknown,        ///< an unknown tag
  oversize,       ///< longer than kMaxLineBytes before its line end
  truncated,      ///< a '$' arrived before the line's end: the line was cut short
};
const char* to_string(LineError error) noexcept;

/// Counts of what a LineReader saw.
struct LineCounts {
  long bytes = 0;       ///< every byte fed
  long lines = 0;       ///< well-formed messages delivered
  long bad_checksum = 0, no_checksum = 0, malformed = 0, unknown = 0, oversize = 0, truncated = 0;
  long noise_bytes = 0; ///< bytes outside any line (before a '$')
  long rejected() const noexcept {
    return bad_checksum + no_checksum + malformed + unknown + oversize + truncated;
  }
};

/// XOR of the bytes: NMEA 0183's checksum, which the board's lines, the GNSS's sentences and
/// VectorNav's 8-bit checksum all use (runtime/sensor_protocols.cpp reads them with it too).
std::uint8_t checksum(const char* body, std::size_t n) noexcept;

/// What checked_body() found of a line's `$BODY*XX` framing.
enum class Framing : std::uint8_t {
  ok,
  not_a_line,    ///< no leading '$'
  no_checksum,   ///< no '*' after the '$'
  bad_checksum,  ///< the first '*' is not followed by exactly two hex digits ending the line, or XX
                 ///< is not BODY's checksum
};

/// Checks the framing of `line` (n bytes from the '$' to the checksum's last digit, without the
/// line end) and on ok gives BODY, the bytes between '$' and the first '*'. '*' is the delimiter
/// NMEA 0183 reserves, so a second '*' (inside BODY) fails as a bad checksum. The one framing check
/// of the board's lines, the GNSS's sentences and VectorNav's.
Framing checked_body(const char* line, std::size_t n, const char*& body, std::size_t& body_n) noexcept;

/// Frames BODY as `$BODY*XX\r\n` into out; returns the length, or 0 when it does not fit in `cap`
/// or the frame would exceed kMaxLineBytes.
std::size_t frame(const char* body, std::size_t n, char* out, std::size_t cap) noexcept;

// ---- writers (the host's commands, the board's reports); each returns the framed length or 0 ----
std::size_t write_pwmc(int channel, double signal, char* out, std::size_t cap) noexcept;
std::size_t write_pwmi(int channel, ChannelMode mode, char* out, std::size_t cap) noexcept;
std::size_t write_pwmr(int channel, double current_A, ChannelMode mode, bool enabled, char* out,
                       std::size_t cap) noexcept;
std::size_t write_barr(double pressure_mbar, double temperature_C, double depth_m, char* out,
                       std::size_t cap) noexcept;
std::size_t write_mulr(double voltage_V, double current_A, double power_W, char* out,
                       std::size_t cap) noexcept;
std::size_t write_safr(bool closed, char* out, std::size_t cap) noexcept;
std::size_t write_ack(bool ack, const char* what, char* out, std::size_t cap) noexcept;

/// Parses one line from '$' to the checksum (no line end).
LineError parse_line(const char* line, std::size_t n, Message& out) noexcept;

/// Assembles lines from a byte stream. feed() calls on_message(const Message&) for each
/// well-formed message and on_error(LineError) for each dropped line.
class LineReader {
 public:
  template <typename OnMessage, typename OnError>
  void feed(const char* data, std::size_t n, OnMessage&& on_message, OnError&& on_error) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = data[i];
      ++counts_.bytes;
      if (c == '$') {
        if (in_line_) drop(LineError::truncated, on_error);
        in_line_ = true;
        overflow_ = false;
        len_ = 0;
        buf_[len_++] = c;
      } else if (!in_line_) {
        if (c != '\r' && c != '\n') ++counts_.noise_bytes;
      } else if (c == '\r' || c == '\n') {
        in_line_ = false;
        if (overflow_) {
          drop(LineError::oversize, on_error);
          continue;
        }
        Message m;
        const LineError e = parse_line(buf_, len_, m);
        if (e == LineError::ok) {
          ++counts_.lines;
          on_message(m);
        } else {
          drop(e, on_error);
        }
      } else if (len_ < kMaxLineBytes) {
        buf_[len_++] = c;
      } else {
        overflow_ = true;
      }
    }
  }
  const LineCounts& counts() const noexcept { return counts_; }
  /// Forgets a partial line (after a reconnection) and, with `counts`, the counts.
  void reset(bool counts = false) noexcept;

 private:
  template <typename OnError>
  void drop(LineError e, OnError& on_error) noexcept {
    count(e);
    on_error(e);
  }
  void count(LineError e) noexcept;
  char buf_[kMaxLineBytes + 1] = {0};
  std::size_t len_ = 0;
  bool in_line_ = false;
  bool overflow_ = false;
  LineCounts counts_;
};

}  // namespace mvp::mcu
