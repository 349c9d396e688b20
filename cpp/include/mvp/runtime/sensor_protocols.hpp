#pragma once
// The byte formats of the navigation sensors the vehicle program reads (docs/sensor_protocols.md is
// their table): NMEA 0183 from a GNSS receiver (GGA, RMC, VTG), VectorNav's ASCII output from an
// AHRS / IMU (VNYMR, VNYPR, VNIMU), and the Water Linked DVL A50's JSON reports over TCP (velocity,
// dead reckoning). Each parser is a pure function of one line's bytes: it never throws, never reads
// outside the bytes it is given, and refuses what is not well formed or not finite (a status says
// why). The text parsers allocate nothing; the A50's goes through the vehicle core's one JSON parser
// (json_text), whose document allocates (a DVL reports at 2-15 Hz).
//
// The writers produce the same bytes (the simulated sensors speak them; the tests round-trip).
// A line assembler cuts a byte stream into lines in a fixed buffer.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mvp/core/types.hpp"

namespace mvp::sensor_io {

/// Why a line was not used.
enum class ParseError : std::uint8_t {
  ok,
  bad_checksum,  ///< the checksum does not match or is not two hex digits
  no_checksum,   ///< no '*XX' where the format requires one
  malformed,     ///< a known message with wrong fields (count, not numbers, not finite, bad flags)
  unknown,       ///< a well-formed message of a type this parser does not use
  oversize,      ///< longer than the assembler's buffer before its line end
  truncated,     ///< a new line began before this one ended
  too_deep,      ///< JSON nested beyond the limit
};
const char* to_string(ParseError error) noexcept;

// ---- NMEA 0183 (GNSS) -----------------------------------------------------------------------

enum class NmeaType : std::uint8_t { gga, rmc, vtg };

/// GGA: the fix. Empty position fields (no fix) leave has_position false.
struct GgaData {
  double utc_s = kNaN;           ///< seconds of the UTC day
  bool has_position = false;
  double lat_deg = kNaN, lon_deg = kNaN;
  int quality = 0;               ///< 0 none, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 estimated, ...
  int satellites = 0;
  double hdop = kNaN;            ///< horizontal dilution of precision (NaN: empty)
  double altitude_msl_m = kNaN;  ///< antenna height above mean sea level, m
  double geoid_separation_m = 0.0;  ///< ellipsoid − MSL, m (0 when empty)
};

/// RMC: the recommended minimum (status A valid, V warning).
struct RmcData {
  double utc_s = kNaN;
  bool valid = false;
  bool has_position = false;
  double lat_deg = kNaN, lon_deg = kNaN;
  double speed_m_s = kNaN;       ///< over ground
  double course_deg = kNaN;      ///< over ground, true
};

/// VTG: track and speed over ground.
struct VtgData {
  double course_true_deg = kNaN;
  double speed_m_s = kNaN;
  char mode = 0;                 ///< NMEA 2.3 mode (A autonomous, D differential, N not valid, ...), 0 absent
};

struct NmeaSentence {
  NmeaType type = NmeaType::gga;
  char talker[3] = {0, 0, 0};    ///< GP, GN, GL, GA, GB, ...
  GgaData gga;
  RmcData rmc;
  VtgData vtg;
};

/// Parses one sentence from '$' to the checksum's last digit (no line end). The checksum is
/// required. Sentences other than GGA, RMC, VTG are `unknown`.
ParseError parse_nmea(const char* line, std::size_t n, NmeaSentence& out) noexcept;

/// Writers: the framed sentence with CR LF, or 0 when it does not fit in cap. `fix` false writes
/// the empty fields of a receiver without a fix (quality 0, RMC status V).
std::size_t write_gga(double utc_s, double lat_deg, double lon_deg, int quality, int satellites, double hdop,
                      double altitude_msl_m, double geoid_separation_m, bool fix, char* out, std::size_t cap) noexcept;
std::size_t write_rmc(double utc_s, bool valid, double lat_deg, double lon_deg, double speed_m_s, double course_deg,
                      char* out, std::size_t cap) noexcept;
std::size_t write_vtg(double course_true_deg, double speed_m_s, bool valid, char* out, std::size_t cap) noexcept;

// ---- VectorNav ASCII (AHRS / IMU) -----------------------------------------------------------

enum class VnType : std::uint8_t { ymr, ypr, imu };

/// What one VectorNav line carries. VNYMR: yaw pitch roll, magnetic, acceleration, angular rate;
/// VNYPR: yaw pitch roll; VNIMU: magnetic, acceleration, angular rate, temperature, pressure.
/// Frames: the sensor's own (x forward, y right, z down); acceleration is the specific force
/// (−g on z at rest, level), the attitude is ZYX yaw-pitch-roll of the sensor in the local
/// north-east-down frame, the yaw magnetic unless the unit applies declination.
struct VnSample {
  VnType type = VnType::ymr;
  bool has_attitude = false, has_imu = false;
  Vector3 ypr_deg = Vector3::Zero();       ///< yaw, pitch, roll, degrees
  Vector3 mag_gauss = Vector3::Zero();
  Vector3 accel_m_s2 = Vector3::Zero();
  Vector3 gyro_rad_s = Vector3::Zero();
};

/// Parses one line from '$' to the 8-bit checksum's last digit. The checksum is required (the
/// unit's CRC-16 mode, four hex digits, is refused: configure the 8-bit checksum, the default).
ParseError parse_vectornav(const char* line, std::size_t n, VnSample& out) noexcept;

/// $VNYMR in the unit's fixed-width format. 0 when it does not fit.
std::size_t write_vnymr(const Vector3& ypr_deg, const Vector3& mag_gauss, const Vector3& accel_m_s2,
                        const Vector3& gyro_rad_s, char* out, std::size_t cap) noexcept;

// ---- Water Linked DVL A50, JSON over TCP ----------------------------------------------------

constexpr std::size_t kA50MaxReportBytes = 4096;  ///< a velocity report is under 1.5 kB
constexpr int kA50MaxDepth = 4;                   ///< report -> transducers -> entry (covariance: 3)

enum class A50Type : std::uint8_t { velocity, position_local };

/// A velocity-and-transducer report (`"type": "velocity"`).
struct A50Velocity {
  double time_ms = kNaN;            ///< since the last velocity report, ms
  Vector3 velocity_m_s = Vector3::Zero();  ///< vx, vy, vz in the DVL's frame
  double fom_m_s = kNaN;            ///< figure of merit, m/s
  bool has_covariance = false;
  Matrix3 covariance = Matrix3::Zero();    ///< (m/s)²
  double altitude_m = kNaN;
  bool velocity_valid = false;      ///< bottom lock: velocities and altitude valid
  int status = 0;                   ///< bit 0: high temperature
  int beams = 0, beams_valid = 0;   ///< transducers listed, and of them beam_valid
  double time_of_validity_us = kNaN;  ///< Unix µs (optional)
};

/// A dead-reckoning report (`"type": "position_local"`).
struct A50Position {
  double ts_s = kNaN;               ///< Unix s
  Vector3 position_m = Vector3::Zero();  ///< x, y, z (z down) from the start of the run
  double std_m = kNaN;
  Vector3 rpy_deg = Vector3::Zero();
  int status = 0;
};

struct A50Report {
  A50Type type = A50Type::velocity;
  A50Velocity velocity;
  A50Position position;
};

/// Parses one report (one line of the TCP stream). Responses to commands and other types are
/// `unknown`; a velocity report without vx/vy/vz/fom/velocity_valid/status, or with a non-finite
/// number, a covariance that is not 3×3 numbers, is `malformed`.
ParseError parse_a50(std::string_view line, A50Report& out) noexcept;

/// One report as the A50 sends it, with a line feed; 0 when it does not fit.
std::size_t write_a50_velocity(const A50Velocity& v, char* out, std::size_t cap) noexcept;
std::size_t write_a50_position(const A50Position& p, char* out, std::size_t cap) noexcept;

// ---- cutting a byte stream into lines --------------------------------------------------------

/// Counts of a LineAssembler.
struct LineStats {
  long bytes = 0;        ///< every byte fed
  long lines = 0;        ///< complete lines handed on
  long oversize = 0;     ///< lines longer than the buffer (dropped)
  long truncated = 0;    ///< lines cut short by a new start byte (dropped)
  long noise_bytes = 0;  ///< bytes outside any line
};

/// Lines from a byte stream in a fixed buffer of Cap bytes: a line starts at `start` ('$' for NMEA
/// and VectorNav, '{' for the A50's JSON) and ends at CR or LF (the end bytes not included). With
/// `restart_on_start` a start byte inside a line begins a new one (text formats); JSON contains
/// '{' inside a line, so it ends only at the line end.
template <std::size_t Cap>
class LineAssembler {
 public:
  LineAssembler(char start, bool restart_on_start) noexcept : start_(start), restart_(restart_on_start) {}
  /// Calls on_line(const char* line, std::size_t n) for each complete line and
  /// on_error(ParseError) for each dropped one.
  template <typename OnLine, typename OnError>
  void feed(const char* data, std::size_t n, OnLine&& on_line, OnError&& on_error) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = data[i];
      ++stats_.bytes;
      if (!in_line_) {
        if (c == start_) {
          in_line_ = true;
          overflow_ = false;
          len_ = 0;
          buf_[len_++] = c;
        } else if (c != '\r' && c != '\n') {
          ++stats_.noise_bytes;
        }
      } else if (c == '\r' || c == '\n') {
        in_line_ = false;
        if (overflow_) {
          ++stats_.oversize;
          on_error(ParseError::oversize);
        } else {
          ++stats_.lines;
          on_line(static_cast<const char*>(buf_), len_);
        }
      } else if (restart_ && c == start_) {
        ++stats_.truncated;
        on_error(ParseError::truncated);
        overflow_ = false;
        len_ = 0;
        buf_[len_++] = c;
      } else if (len_ < Cap) {
        buf_[len_++] = c;
      } else {
        overflow_ = true;
      }
    }
  }
  /// Forgets a partial line (after a reconnection).
  void reset() noexcept { in_line_ = false; overflow_ = false; len_ = 0; }
  const LineStats& stats() const noexcept { return stats_; }

 private:
  char buf_[Cap] = {};
  std::size_t len_ = 0;
  bool in_line_ = false, overflow_ = false;
  char start_;
  bool restart_;
  LineStats stats_;
};

}  // namespace mvp::sensor_io
