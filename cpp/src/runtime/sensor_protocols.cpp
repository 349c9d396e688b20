#include "mvp/runtime/sensor_protocols.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "json_text.hpp"
#include "mvp/runtime/mcu_protocol.hpp"

namespace mvp::sensor_io {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr double kKnot_m_s = 1852.0 / 3600.0;
constexpr int kMaxFields = 24;

struct Field {
  const char* p = nullptr;
  std::size_t n = 0;
  bool empty() const noexcept { return n == 0; }
};

/// The fields of BODY (between '$' and '*'), split at commas. false when there are more than
/// kMaxFields.
bool split(const char* body, std::size_t n, Field* fields, int& count) noexcept {
  count = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= n; ++i) {
    if (i == n || body[i] == ',') {
      if (count == kMaxFields) return false;
      fields[count++] = Field{body + start, i - start};
      start = i + 1;
    }
  }
  return true;
}

/// A decimal number (an optional sign, '+' allowed as VectorNav writes it), finite.
bool read_double(const Field& f, double& out) noexcept {
  const char* p = f.p;
  const char* end = f.p + f.n;
  if (p == end) return false;
  if (*p == '+') {
    ++p;
    if (p == end || *p == '-' || *p == '+') return false;
  }
  const auto r = std::from_chars(p, end, out, std::chars_format::fixed);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

bool read_int(const Field& f, int lo, int hi, int& out) noexcept {
  if (f.empty()) return false;
  const auto r = std::from_chars(f.p, f.p + f.n, out);
  return r.ec == std::errc() && r.ptr == f.p + f.n && out >= lo && out <= hi;
}

/// Checks `$BODY*XX` (mcu::checked_body, the framing the board's lines share) and gives BODY.
ParseError checked_body(const char* line, std::size_t n, const char*& body, std::size_t& body_n) noexcept {
  if (n < 2) return ParseError::malformed;
  switch (mcu::checked_body(line, n, body, body_n)) {
    case mcu::Framing::ok: return ParseError::ok;
    case mcu::Framing::not_a_line: return ParseError::malformed;
    case mcu::Framing::no_checksum: return ParseError::no_checksum;
    case mcu::Framing::bad_checksum: return ParseError::bad_checksum;
  }
  return ParseError::malformed;
}

/// hhmmss[.sss] -> seconds of the day.
bool read_utc(const Field& f, double& out) noexcept {
  if (f.n < 6) return false;
  for (std::size_t i = 0; i < 6; ++i)
    if (f.p[i] < '0' || f.p[i] > '9') return false;
  const int h = (f.p[0] - '0') * 10 + (f.p[1] - '0');
  const int m = (f.p[2] - '0') * 10 + (f.p[3] - '0');
  double s = 0.0;
  if (!read_double(Field{f.p + 4, f.n - 4}, s)) return false;
  if (h > 23 || m > 59 || s < 0.0 || s >= 61.0) return false;
  out = h * 3600.0 + m * 60.0 + s;
  return true;
}

/// (d)ddmm.mmmm with a hemisphere letter -> signed degrees. `degree_digits` 2 (lat) or 3 (lon).
bool read_angle(const Field& value, const Field& hemi, std::size_t degree_digits, char positive, char negative,
                double limit, double& out) noexcept {
  if (value.n < degree_digits + 2 || hemi.n != 1) return false;
  int deg = 0;
  if (!read_int(Field{value.p, degree_digits}, 0, 180, deg)) return false;
  double minutes = 0.0;
  const Field mf{value.p + degree_digits, value.n - degree_digits};
  if (mf.p[0] == '+' || mf.p[0] == '-' || !read_double(mf, minutes) || minutes >= 60.0) return false;
  double v = deg + minutes / 60.0;
  if (hemi.p[0] == negative) v = -v;
  else if (hemi.p[0] != positive) return false;
  if (std::abs(v) > limit) return false;
  out = v;
  return true;
}

bool tag_is(const Field& f, const char* tag) noexcept {
  const std::size_t n = std::strlen(tag);
  return f.n == n && std::memcmp(f.p, tag, n) == 0;
}

// ---- writing ----

struct Out {
  char* p;
  char* end;
  bool ok = true;
  void put(char c) noexcept {
    if (p < end) *p++ = c;
    else ok = false;
  }
  void put(const char* s) noexcept {
    while (*s) put(*s++);
  }
  void number(double v, int decimals, bool plus = false) noexcept {
    if (!std::isfinite(v)) v = 0.0;
    if (plus && v >= 0.0) put('+');
    const auto r = std::to_chars(p, end, v, std::chars_format::fixed, decimals);
    if (r.ec != std::errc()) ok = false;
    else p = r.ptr;
  }
  /// Fixed width with a sign, as VectorNav prints: width digits before the point.
  void vn(double v, int width, int decimals) noexcept {
    if (!std::isfinite(v)) v = 0.0;
    put(v < 0.0 ? '-' : '+');
    const double a = std::abs(v);
    const double lim = std::pow(10.0, width) - std::pow(10.0, -decimals);
    char tmp[48];
    const auto r = std::to_chars(tmp, tmp + sizeof(tmp), std::min(a, lim), std::chars_format::fixed, decimals);
    if (r.ec != std::errc()) {
      ok = false;
      return;
    }
    const auto len = static_cast<int>(r.ptr - tmp);
    for (int pad = width + 1 + decimals - len; pad > 0; --pad) put('0');
    for (const char* q = tmp; q < r.ptr; ++q) put(*q);
  }
  void integer(long v, int min_width = 0) noexcept {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof(tmp), v);
    for (int pad = min_width - static_cast<int>(r.ptr - tmp); pad > 0; --pad) put('0');
    for (const char* q = tmp; q < r.ptr; ++q) put(*q);
  }
};

/// Frames what lies between out+1 and o.p as `$BODY*XX\r\n`; returns the length or 0.
std::size_t finish_frame(char* out, Out& o) noexcept {
  const auto body_n = static_cast<std::size_t>(o.p - out - 1);
  const std::uint8_t x = mcu::checksum(out + 1, body_n);
  o.put('*');
  o.put(kHex[x >> 4]);
  o.put(kHex[x & 15]);
  o.put('\r');
  o.put('\n');
  return o.ok ? static_cast<std::size_t>(o.p - out) : 0;
}

void put_utc(Out& o, double utc_s) noexcept {
  utc_s = std::fmod(std::max(0.0, utc_s), 86400.0);
  const auto cs = static_cast<long>(std::llround(utc_s * 100.0)) % 8640000;
  o.integer(cs / 360000, 2);
  o.integer((cs / 6000) % 60, 2);
  o.integer((cs / 100) % 60, 2);
  o.put('.');
  o.integer(cs % 100, 2);
}

void put_angle(Out& o, double deg, int degree_digits, char positive, char negative) noexcept {
  const double a = std::abs(deg);
  auto d = static_cast<long>(std::floor(a));
  double minutes = (a - static_cast<double>(d)) * 60.0;
  if (minutes >= 60.0 - 5e-8) {  // 59.99999999 rounds to 60.0000000: carry into the degrees
    minutes = 0.0;
    ++d;
  }
  o.integer(d, degree_digits);
  if (minutes < 10.0) o.put('0');
  o.number(minutes, 7);
  o.put(',');
  o.put(deg < 0.0 ? negative : positive);
}

}  // namespace

const char* to_string(ParseError error) noexcept {
  switch (error) {
    case ParseError::ok: return "ok";
    case ParseError::bad_checksum: return "bad checksum";
    case ParseError::no_checksum: return "no checksum";
    case ParseError::malformed: return "malformed";
    case ParseError::unknown: return "unknown";
    case ParseError::oversize: return "oversize";
    case ParseError::truncated: return "truncated";
    case ParseError::too_deep: return "nested too deep";
  }
  return "?";
}

// ---- NMEA ----

ParseError parse_nmea(const char* line, std::size_t n, NmeaSentence& out) noexcept {
  const char* body = nullptr;
  std::size_t body_n = 0;
  if (const ParseError e = checked_body(line, n, body, body_n); e != ParseError::ok) return e;
  Field f[kMaxFields];
  int count = 0;
  if (!split(body, body_n, f, count)) return ParseError::malformed;
  if (f[0].n != 5) return ParseError::unknown;
  const Field type{f[0].p + 2, 3};
  out.talker[0] = f[0].p[0];
  out.talker[1] = f[0].p[1];
  out.talker[2] = 0;
  if (tag_is(type, "GGA")) {
    if (count < 15) return ParseError::malformed;
    GgaData g;
    if (!f[1].empty() && !read_utc(f[1], g.utc_s)) return ParseError::malformed;
    if (!read_int(f[6], 0, 9, g.quality)) return ParseError::malformed;
    if (!f[7].empty() && !read_int(f[7], 0, 99, g.satellites)) return ParseError::malformed;
    if (!f[8].empty() && (!read_double(f[8], g.hdop) || g.hdop < 0.0)) return ParseError::malformed;
    const bool has_lat = !f[2].empty() || !f[3].empty();
    const bool has_lon = !f[4].empty() || !f[5].empty();
    if (has_lat != has_lon) return ParseError::malformed;
    if (has_lat) {
      if (!read_angle(f[2], f[3], 2, 'N', 'S', 90.0, g.lat_deg)) return ParseError::malformed;
      if (!read_angle(f[4], f[5], 3, 'E', 'W', 180.0, g.lon_deg)) return ParseError::malformed;
      g.has_position = true;
    }
    if (!f[9].empty()) {
      if (!read_double(f[9], g.altitude_msl_m) || !tag_is(f[10], "M")) return ParseError::malformed;
    }
    if (!f[11].empty()) {
      if (!read_double(f[11], g.geoid_separation_m) || !tag_is(f[12], "M")) return ParseError::malformed;
    }
    out.type = NmeaType::gga;
    out.gga = g;
    return ParseError::ok;
  }
  if (tag_is(type, "RMC")) {
    if (count < 12) return ParseError::malformed;
    RmcData r;
    if (!f[1].empty() && !read_utc(f[1], r.utc_s)) return ParseError::malformed;
    if (tag_is(f[2], "A")) r.valid = true;
    else if (!tag_is(f[2], "V")) return ParseError::malformed;
    const bool has_lat = !f[3].empty() || !f[4].empty();
    const bool has_lon = !f[5].empty() || !f[6].empty();
    if (has_lat != has_lon) return ParseError::malformed;
    if (has_lat) {
      if (!read_angle(f[3], f[4], 2, 'N', 'S', 90.0, r.lat_deg)) return ParseError::malformed;
      if (!read_angle(f[5], f[6], 3, 'E', 'W', 180.0, r.lon_deg)) return ParseError::malformed;
      r.has_position = true;
    }
    double knots = 0.0;
    if (!f[7].empty()) {
      if (!read_double(f[7], knots) || knots < 0.0) return ParseError::malformed;
      r.speed_m_s = knots * kKnot_m_s;
    }
    if (!f[8].empty() && (!read_double(f[8], r.course_deg) || r.course_deg < 0.0 || r.course_deg > 360.0))
      return ParseError::malformed;
    out.type = NmeaType::rmc;
    out.rmc = r;
    return ParseError::ok;
  }
  if (tag_is(type, "VTG")) {
    if (count < 9) return ParseError::malformed;
    VtgData v;
    if (!f[1].empty() && (!read_double(f[1], v.course_true_deg) || v.course_true_deg < 0.0 || v.course_true_deg > 360.0))
      return ParseError::malformed;
    double knots = 0.0;
    if (!f[5].empty()) {
      if (!read_double(f[5], knots) || knots < 0.0) return ParseError::malformed;
      v.speed_m_s = knots * kKnot_m_s;
    } else if (!f[7].empty()) {
      double kmh = 0.0;
      if (!read_double(f[7], kmh) || kmh < 0.0) return ParseError::malformed;
      v.speed_m_s = kmh / 3.6;
    }
    if (count >= 10) {
      if (f[9].n > 1) return ParseError::malformed;
      v.mode = f[9].n == 1 ? f[9].p[0] : 0;
    }
    out.type = NmeaType::vtg;
    out.vtg = v;
    return ParseError::ok;
  }
  return ParseError::unknown;
}

std::size_t write_gga(double utc_s, double lat_deg, double lon_deg, int quality, int satellites, double hdop,
                      double altitude_msl_m, double geoid_separation_m, bool fix, char* out, std::size_t cap) noexcept {
  if (cap < 8) return 0;
  Out o{out, out + cap};
  o.put("$GPGGA,");
  put_utc(o, utc_s);
  o.put(',');
  if (fix) {
    put_angle(o, lat_deg, 2, 'N', 'S');
    o.put(',');
    put_angle(o, lon_deg, 3, 'E', 'W');
    o.put(',');
    o.integer(std::clamp(quality, 0, 9));
    o.put(',');
    o.integer(std::clamp(satellites, 0, 99), 2);
    o.put(',');
    o.number(std::clamp(hdop, 0.0, 99.9), 2);
    o.put(',');
    o.number(altitude_msl_m, 3);
    o.put(",M,");
    o.number(geoid_separation_m, 3);
    o.put(",M,,");
  } else {
    o.put(",,,,0,00,,,M,,M,,");
  }
  return finish_frame(out, o);
}

std::size_t write_rmc(double utc_s, bool valid, double lat_deg, double lon_deg, double speed_m_s, double course_deg,
                      char* out, std::size_t cap) noexcept {
  if (cap < 8) return 0;
  Out o{out, out + cap};
  o.put("$GPRMC,");
  put_utc(o, utc_s);
  o.put(valid ? ",A," : ",V,");
  if (valid) {
    put_angle(o, lat_deg, 2, 'N', 'S');
    o.put(',');
    put_angle(o, lon_deg, 3, 'E', 'W');
    o.put(',');
    o.number(std::max(0.0, speed_m_s) / kKnot_m_s, 3);
    o.put(',');
    o.number(std::fmod(std::fmod(course_deg, 360.0) + 360.0, 360.0), 2);
    o.put(",,,,A");
  } else {
    o.put(",,,,,,,,,N");
  }
  return finish_frame(out, o);
}

std::size_t write_vtg(double course_true_deg, double speed_m_s, bool valid, char* out, std::size_t cap) noexcept {
  if (cap < 8) return 0;
  Out o{out, out + cap};
  o.put("$GPVTG,");
  if (valid) {
    o.number(std::fmod(std::fmod(course_true_deg, 360.0) + 360.0, 360.0), 2);
    o.put(",T,,M,");
    o.number(std::max(0.0, speed_m_s) / kKnot_m_s, 3);
    o.put(",N,");
    o.number(std::max(0.0, speed_m_s) * 3.6, 3);
    o.put(",K,A");
  } else {
    o.put(",T,,M,,N,,K,N");
  }
  return finish_frame(out, o);
}

// ---- VectorNav ----

ParseError parse_vectornav(const char* line, std::size_t n, VnSample& out) noexcept {
  const char* body = nullptr;
  std::size_t body_n = 0;
  if (const ParseError e = checked_body(line, n, body, body_n); e != ParseError::ok) return e;
  Field f[kMaxFields];
  int count = 0;
  if (!split(body, body_n, f, count)) return ParseError::malformed;
  auto numbers = [&](int first, int k, double* v) noexcept {
    for (int i = 0; i < k; ++i)
      if (!read_double(f[first + i], v[i])) return false;
    return true;
  };
  double v[12];
  VnSample s;
  if (tag_is(f[0], "VNYMR")) {
    if (count != 13 || !numbers(1, 12, v)) return ParseError::malformed;
    s.type = VnType::ymr;
    s.has_attitude = s.has_imu = true;
    s.ypr_deg = Vector3(v[0], v[1], v[2]);
    s.mag_gauss = Vector3(v[3], v[4], v[5]);
    s.accel_m_s2 = Vector3(v[6], v[7], v[8]);
    s.gyro_rad_s = Vector3(v[9], v[10], v[11]);
  } else if (tag_is(f[0], "VNYPR")) {
    if (count != 4 || !numbers(1, 3, v)) return ParseError::malformed;
    s.type = VnType::ypr;
    s.has_attitude = true;
    s.ypr_deg = Vector3(v[0], v[1], v[2]);
  } else if (tag_is(f[0], "VNIMU")) {
    if (count != 12 || !numbers(1, 11, v)) return ParseError::malformed;
    s.type = VnType::imu;
    s.has_imu = true;
    s.mag_gauss = Vector3(v[0], v[1], v[2]);
    s.accel_m_s2 = Vector3(v[3], v[4], v[5]);
    s.gyro_rad_s = Vector3(v[6], v[7], v[8]);
  } else {
    return ParseError::unknown;
  }
  if (s.has_attitude && (std::abs(s.ypr_deg.x()) > 360.0 || std::abs(s.ypr_deg.y()) > 90.0 ||
                         std::abs(s.ypr_deg.z()) > 180.0))
    return ParseError::malformed;
  out = s;
  return ParseError::ok;
}

std::size_t write_vnymr(const Vector3& ypr_deg, const Vector3& mag_gauss, const Vector3& accel_m_s2,
                        const Vector3& gyro_rad_s, char* out, std::size_t cap) noexcept {
  if (cap < 8) return 0;
  Out o{out, out + cap};
  o.put("$VNYMR");
  for (int i = 0; i < 3; ++i) { o.put(','); o.vn(ypr_deg[i], 3, 3); }
  for (int i = 0; i < 3; ++i) { o.put(','); o.vn(mag_gauss[i], 2, 4); }
  for (int i = 0; i < 3; ++i) { o.put(','); o.vn(accel_m_s2[i], 2, 3); }
  for (int i = 0; i < 3; ++i) { o.put(','); o.vn(gyro_rad_s[i], 1, 6); }
  return finish_frame(out, o);
}

// ---- A50 ----

namespace {

bool get_int(const nlohmann::json& j, const char* key, int lo, int hi, int& out) noexcept {
  long long v = 0;
  if (!json_text::get(j, key, lo, hi, v)) return false;
  out = static_cast<int>(v);
  return true;
}

}  // namespace

ParseError parse_a50(std::string_view line, A50Report& out) noexcept {
  json_text::Limits limits;
  limits.max_bytes = kA50MaxReportBytes;
  limits.max_depth = kA50MaxDepth;
  nlohmann::json j;
  switch (json_text::parse(line, limits, j)) {
    case json_text::Outcome::ok: break;
    case json_text::Outcome::too_large: return ParseError::oversize;
    case json_text::Outcome::too_deep: return ParseError::too_deep;
    default: return ParseError::malformed;
  }
  if (!j.is_object()) return ParseError::malformed;
  std::string_view type;
  if (!json_text::get(j, "type", type)) return ParseError::malformed;
  if (type == "velocity") {
    A50Velocity v;
    double x = 0, y = 0, z = 0;
    if (!json_text::get(j, "vx", x) || !json_text::get(j, "vy", y) || !json_text::get(j, "vz", z) ||
        !json_text::get(j, "fom", v.fom_m_s) || !json_text::get(j, "velocity_valid", v.velocity_valid) ||
        !get_int(j, "status", 0, 255, v.status))
      return ParseError::malformed;
    v.velocity_m_s = Vector3(x, y, z);
    if (j.contains("time") && !json_text::get(j, "time", v.time_ms)) return ParseError::malformed;
    if (j.contains("altitude") && !json_text::get(j, "altitude", v.altitude_m)) return ParseError::malformed;
    if (j.contains("time_of_validity") && !json_text::get(j, "time_of_validity", v.time_of_validity_us))
      return ParseError::malformed;
    const auto cov = j.find("covariance");
    if (cov != j.end()) {
      if (!cov->is_array() || cov->size() != 3) return ParseError::malformed;
      for (std::size_t r = 0; r < 3; ++r) {
        const nlohmann::json& row = (*cov)[r];
        if (!row.is_array() || row.size() != 3) return ParseError::malformed;
        for (std::size_t c = 0; c < 3; ++c) {
          const nlohmann::json& e = row[c];
          if (!e.is_number()) return ParseError::malformed;
          const double d = e.get<double>();
          if (!std::isfinite(d)) return ParseError::malformed;
          v.covariance(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = d;
        }
      }
      v.has_covariance = true;
    }
    const auto tr = j.find("transducers");
    if (tr != j.end()) {
      if (!tr->is_array() || tr->size() > 8) return ParseError::malformed;
      for (const nlohmann::json& t : *tr) {
        bool valid = false;
        if (!json_text::get(t, "beam_valid", valid)) return ParseError::malformed;
        ++v.beams;
        if (valid) ++v.beams_valid;
      }
    }
    out.type = A50Type::velocity;
    out.velocity = v;
    return ParseError::ok;
  }
  if (type == "position_local") {
    A50Position p;
    double x = 0, y = 0, z = 0, r = 0, pi = 0, ya = 0;
    if (!json_text::get(j, "ts", p.ts_s) || !json_text::get(j, "x", x) || !json_text::get(j, "y", y) ||
        !json_text::get(j, "z", z) || !json_text::get(j, "std", p.std_m) || !json_text::get(j, "roll", r) ||
        !json_text::get(j, "pitch", pi) || !json_text::get(j, "yaw", ya) || !get_int(j, "status", 0, 255, p.status))
      return ParseError::malformed;
    p.position_m = Vector3(x, y, z);
    p.rpy_deg = Vector3(r, pi, ya);
    out.type = A50Type::position_local;
    out.position = p;
    return ParseError::ok;
  }
  return ParseError::unknown;
}

namespace {

void put_json_number(Out& o, double v) noexcept {
  if (!std::isfinite(v)) {
    o.put('0');
    return;
  }
  const auto r = std::to_chars(o.p, o.end, v);  // shortest round-trip form
  if (r.ec != std::errc()) o.ok = false;
  else o.p = r.ptr;
}

void put_member(Out& o, const char* key, double v, bool comma = true) noexcept {
  o.put('"');
  o.put(key);
  o.put("\": ");
  put_json_number(o, v);
  if (comma) o.put(", ");
}

}  // namespace

std::size_t write_a50_velocity(const A50Velocity& v, char* out, std::size_t cap) noexcept {
  Out o{out, out + cap};
  o.put('{');
  put_member(o, "time", v.time_ms);
  put_member(o, "vx", v.velocity_m_s.x());
  put_member(o, "vy", v.velocity_m_s.y());
  put_member(o, "vz", v.velocity_m_s.z());
  put_member(o, "fom", v.fom_m_s);
  o.put("\"covariance\": [");
  for (int r = 0; r < 3; ++r) {
    o.put(r ? ", [" : "[");
    for (int c = 0; c < 3; ++c) {
      if (c) o.put(", ");
      put_json_number(o, v.covariance(r, c));
    }
    o.put(']');
  }
  o.put("], ");
  put_member(o, "altitude", v.altitude_m);
  o.put("\"transducers\": [");
  const int beams = std::clamp(v.beams, 0, 4);
  for (int b = 0; b < beams; ++b) {
    o.put(b ? ", {\"id\": " : "{\"id\": ");
    o.integer(b);
    o.put(", \"velocity\": 0.0, \"distance\": ");
    put_json_number(o, v.velocity_valid ? v.altitude_m / 0.8660254037844386 : -1.0);  // 30° beams (cos 30°)
    o.put(", \"rssi\": -30.0, \"nsd\": -90.0, \"beam_valid\": ");
    o.put(b < v.beams_valid ? "true}" : "false}");
  }
  o.put("], \"velocity_valid\": ");
  o.put(v.velocity_valid ? "true" : "false");
  o.put(", \"status\": ");
  o.integer(std::clamp(v.status, 0, 255));
  o.put(", \"format\": \"json_v3.1\", \"type\": \"velocity\"");
  if (std::isfinite(v.time_of_validity_us)) {
    o.put(", ");
    put_member(o, "time_of_validity", std::floor(v.time_of_validity_us), false);
  }
  o.put("}\n");
  return o.ok ? static_cast<std::size_t>(o.p - out) : 0;
}

std::size_t write_a50_position(const A50Position& p, char* out, std::size_t cap) noexcept {
  Out o{out, out + cap};
  o.put('{');
  put_member(o, "ts", p.ts_s);
  put_member(o, "x", p.position_m.x());
  put_member(o, "y", p.position_m.y());
  put_member(o, "z", p.position_m.z());
  put_member(o, "std", p.std_m);
  put_member(o, "roll", p.rpy_deg.x());
  put_member(o, "pitch", p.rpy_deg.y());
  put_member(o, "yaw", p.rpy_deg.z());
  o.put("\"type\": \"position_local\", \"status\": ");
  o.integer(std::clamp(p.status, 0, 255));
  o.put(", \"format\": \"json_v3.1\"}\n");
  return o.ok ? static_cast<std::size_t>(o.p - out) : 0;
}

}  // namespace mvp::sensor_io
