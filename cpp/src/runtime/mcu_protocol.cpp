#include "mvp/runtime/mcu_protocol.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

namespace mvp::mcu {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr int kMaxFields = 6;
/// Largest magnitude a report's number may have (a pressure in mbar, a current in A): beyond it a
/// line is noise that happened to pass the checksum.
constexpr double kMaxMagnitude = 1e7;

struct Field {
  const char* p = nullptr;
  std::size_t n = 0;
};

bool read_double(const Field& f, double& out) noexcept {
  if (f.n == 0) return false;
  const char* end = f.p + f.n;
  const auto r = std::from_chars(f.p, end, out, std::chars_format::fixed);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out) && std::abs(out) <= kMaxMagnitude;
}

bool read_int(const Field& f, int lo, int hi, int& out) noexcept {
  if (f.n == 0) return false;
  const char* end = f.p + f.n;
  const auto r = std::from_chars(f.p, end, out);
  return r.ec == std::errc() && r.ptr == end && out >= lo && out <= hi;
}

int hex_digit(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool tag_is(const Field& f, const char* tag) noexcept {
  const std::size_t n = std::strlen(tag);
  return f.n == n && std::memcmp(f.p, tag, n) == 0;
}

/// Appends a number with `decimals` digits after the point; false when it does not fit.
bool put_number(char*& p, char* end, double v, int decimals) noexcept {
  if (!std::isfinite(v)) v = 0.0;
  v = std::clamp(v, -kMaxMagnitude, kMaxMagnitude);
  const auto r = std::to_chars(p, end, v, std::chars_format::fixed, decimals);
  if (r.ec != std::errc()) return false;
  p = r.ptr;
  return true;
}

bool put_int(char*& p, char* end, int v) noexcept {
  const auto r = std::to_chars(p, end, v);
  if (r.ec != std::errc()) return false;
  p = r.ptr;
  return true;
}

bool put_text(char*& p, char* end, const char* s) noexcept {
  const std::size_t n = std::strlen(s);
  if (static_cast<std::size_t>(end - p) < n) return false;
  std::memcpy(p, s, n);
  p += n;
  return true;
}

/// Builds a body with `build(p, end)` in a stack buffer and frames it.
template <typename Build>
std::size_t framed(char* out, std::size_t cap, Build&& build) noexcept {
  char body[kMaxLineBytes];
  char* p = body;
  if (!build(p, body + sizeof(body))) return 0;
  return frame(body, static_cast<std::size_t>(p - body), out, cap);
}

}  // namespace

double pulse_us(double signal, ChannelMode mode) noexcept {
  if (!std::isfinite(signal)) signal = mode == ChannelMode::thruster ? 0.0 : 0.5;
  if (mode == ChannelMode::thruster) {
    signal = std::clamp(signal, -1.0, 1.0);
    return kPwmNeutral_us + signal * (kPwmMax_us - kPwmNeutral_us);
  }
  signal = std::clamp(signal, 0.0, 1.0);
  return kPwmMin_us + signal * (kPwmMax_us - kPwmMin_us);
}

const char* to_string(MessageType type) noexcept {
  switch (type) {
    case MessageType::pwmc: return "PWMC";
    case MessageType::pwmi: return "PWMI";
    case MessageType::pwmr: return "PWMR";
    case MessageType::barr: return "BARR";
    case MessageType::mulr: return "MULR";
    case MessageType::safr: return "SAFR";
    case MessageType::ack: return "ACK";
    case MessageType::nack: return "NACK";
  }
  return "?";
}

const char* to_string(LineError error) noexcept {
  switch (error) {
    case LineError::ok: return "ok";
    case LineError::bad_checksum: return "bad checksum";
    case LineError::no_checksum: return "no checksum";
    case LineError::malformed: return "malformed";
    case LineError::unknown: return "unknown tag";
    case LineError::oversize: return "oversize";
    case LineError::truncated: return "truncated";
  }
  return "?";
}

std::uint8_t checksum(const char* body, std::size_t n) noexcept {
  std::uint8_t x = 0;
  for (std::size_t i = 0; i < n; ++i) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(body[i]));
  return x;
}

Framing checked_body(const char* line, std::size_t n, const char*& body, std::size_t& body_n) noexcept {
  if (n < 1 || line[0] != '$') return Framing::not_a_line;
  const void* star = n > 1 ? std::memchr(line + 1, '*', n - 1) : nullptr;
  if (!star) return Framing::no_checksum;
  const auto s = static_cast<std::size_t>(static_cast<const char*>(star) - line);
  if (n - s != 3) return Framing::bad_checksum;
  const int hi = hex_digit(line[s + 1]), lo = hex_digit(line[s + 2]);
  if (hi < 0 || lo < 0 || checksum(line + 1, s - 1) != static_cast<std::uint8_t>(hi * 16 + lo))
    return Framing::bad_checksum;
  body = line + 1;
  body_n = s - 1;
  return Framing::ok;
}

std::size_t frame(const char* body, std::size_t n, char* out, std::size_t cap) noexcept {
  const std::size_t line = n + 4;  // '$' body '*' XX
  if (line > kMaxLineBytes || line + 2 > cap) return 0;
  out[0] = '$';
  std::memcpy(out + 1, body, n);
  const std::uint8_t x = checksum(body, n);
  out[n + 1] = '*';
  out[n + 2] = kHex[x >> 4];
  out[n + 3] = kHex[x & 0xF];
  out[n + 4] = '\r';
  out[n + 5] = '\n';
  return line + 2;
}

std::size_t write_pwmc(int channel, double signal, char* out, std::size_t cap) noexcept {
  if (channel < 0 || channel >= kMaxChannels) return 0;
  return framed(out, cap, [&](char*& p, char* end) {
    return put_text(p, end, "PWMC,") && put_int(p, end, channel) && put_text(p, end, ",") &&
           put_number(p, end, std::clamp(std::isfinite(signal) ? signal : 0.0, -1.0, 1.0), 3);
  });
}

std::size_t write_pwmi(int channel, ChannelMode mode, char* out, std::size_t cap) noexcept {
  if (channel < 0 || channel >= kMaxChannels) return 0;
  return framed(out, cap, [&](char*& p, char* end) {
    return put_text(p, end, "PWMI,") && put_int(p, end, channel) && put_text(p, end, ",") &&
           put_int(p, end, static_cast<int>(mode));
  });
}

std::size_t write_pwmr(int channel, double current_A, ChannelMode mode, bool enabled, char* out,
                       std::size_t cap) noexcept {
  if (channel < 0 || channel >= kMaxChannels) return 0;
  return framed(out, cap, [&](char*& p, char* end) {
    return put_text(p, end, "PWMR,") && put_int(p, end, channel) && put_text(p, end, ",") &&
           put_number(p, end, current_A, 3) && put_text(p, end, ",") &&
           put_int(p, end, static_cast<int>(mode)) && put_text(p, end, enabled ? ",1" : ",0");
  });
}

std::size_t write_barr(double pressure_mbar, double temperature_C, double depth_m, char* out,
                       std::size_t cap) noexcept {
  return framed(out, cap, [&](char*& p, char* end) {
    return put_text(p, end, "BARR,") && put_number(p, end, pressure_mbar, 5) && put_text(p, end, ",") &&
           put_number(p, end, temperature_C, 5) && put_text(p, end, ",") && put_number(p, end, depth_m, 5);
  });
}

std::size_t write_mulr(double voltage_V, double current_A, double power_W, char* out,
                       std::size_t cap) noexcept {
  return framed(out, cap, [&](char*& p, char* end) {
    return put_text(p, end, "MULR,") && put_number(p, end, voltage_V, 5) && put_text(p, end, ",") &&
           put_number(p, end, current_A, 2) && put_text(p, end, ",") && put_number(p, end, power_W, 1);
  });
}

std::size_t write_safr(bool closed, char* out, std::size_t cap) noexcept {
  return framed(out, cap, [&](char*& p, char* end) { return put_text(p, end, closed ? "SAFR,1" : "SAFR,0"); });
}

std::size_t write_ack(bool ack, const char* what, char* out, std::size_t cap) noexcept {
  return framed(out, cap, [&](char*& p, char* end) {
    if (!put_text(p, end, ack ? "ACK" : "NACK")) return false;
    if (!what || !*what) return true;
    char tag[8] = {0};
    std::strncpy(tag, what, 7);
    return put_text(p, end, ",") && put_text(p, end, tag);
  });
}

LineError parse_line(const char* line, std::size_t n, Message& out) noexcept {
  if (n < 1 || line[0] != '$') return LineError::malformed;
  if (n > kMaxLineBytes) return LineError::oversize;
  const char* body = nullptr;
  std::size_t body_n = 0;
  switch (checked_body(line, n, body, body_n)) {
    case Framing::ok: break;
    case Framing::not_a_line: return LineError::malformed;
    case Framing::no_checksum: return LineError::no_checksum;
    case Framing::bad_checksum: return LineError::bad_checksum;
  }
  const char* star = body + body_n;
  Field f[kMaxFields];
  int count = 0;
  const char* start = body;
  for (const char* p = body; p <= star; ++p) {
    if (p == star || *p == ',') {
      if (count == kMaxFields) return LineError::malformed;
      f[count++] = Field{start, static_cast<std::size_t>(p - start)};
      start = p + 1;
    } else if (static_cast<unsigned char>(*p) < 0x20 || static_cast<unsigned char>(*p) > 0x7E) {
      return LineError::malformed;  // printable ASCII only
    }
  }
  Message m;
  int a = 0, b = 0;
  const Field& tag = f[0];
  if (tag_is(tag, "PWMC")) {
    m.type = MessageType::pwmc;
    if (count != 3 || !read_int(f[1], 0, kMaxChannels - 1, m.channel) || !read_double(f[2], m.value[0]) ||
        m.value[0] < -1.0 || m.value[0] > 1.0)
      return LineError::malformed;
  } else if (tag_is(tag, "PWMI")) {
    m.type = MessageType::pwmi;
    if (count != 3 || !read_int(f[1], 0, kMaxChannels - 1, m.channel) || !read_int(f[2], 0, 1, a))
      return LineError::malformed;
    m.mode = static_cast<ChannelMode>(a);
  } else if (tag_is(tag, "PWMR")) {
    m.type = MessageType::pwmr;
    if (count != 5 || !read_int(f[1], 0, kMaxChannels - 1, m.channel) || !read_double(f[2], m.value[0]) ||
        !read_int(f[3], 0, 1, a) || !read_int(f[4], 0, 1, b))
      return LineError::malformed;
    m.mode = static_cast<ChannelMode>(a);
    m.enabled = b == 1;
  } else if (tag_is(tag, "BARR") || tag_is(tag, "MULR")) {
    m.type = tag_is(tag, "BARR") ? MessageType::barr : MessageType::mulr;
    if (count != 4 || !read_double(f[1], m.value[0]) || !read_double(f[2], m.value[1]) ||
        !read_double(f[3], m.value[2]))
      return LineError::malformed;
  } else if (tag_is(tag, "SAFR")) {
    m.type = MessageType::safr;
    if (count != 2 || !read_int(f[1], 0, 1, a)) return LineError::malformed;
    m.enabled = a == 1;
  } else if (tag_is(tag, "ACK") || tag_is(tag, "NACK")) {
    m.type = tag_is(tag, "ACK") ? MessageType::ack : MessageType::nack;
    if (count > 2 || (count == 2 && f[1].n > 7)) return LineError::malformed;
    if (count == 2) std::memcpy(m.text, f[1].p, f[1].n);
  } else {
    return LineError::unknown;
  }
  out = m;
  return LineError::ok;
}

void LineReader::reset(bool counts) noexcept {
  in_line_ = false;
  overflow_ = false;
  len_ = 0;
  if (counts) counts_ = LineCounts{};
}

void LineReader::count(LineError e) noexcept {
  switch (e) {
    case LineError::bad_checksum: ++counts_.bad_checksum; break;
    case LineError::no_checksum: ++counts_.no_checksum; break;
    case LineError::malformed: ++counts_.malformed; break;
    case LineError::unknown: ++counts_.unknown; break;
    case LineError::oversize: ++counts_.oversize; break;
    case LineError::truncated: ++counts_.truncated; break;
    case LineError::ok: break;
  }
}

}  // namespace mvp::mcu
