// libFuzzer target: any bytes from a GNSS receiver's serial line. The assembler and the NMEA parser
// must never crash or read out of bounds; what they accept must be in range, and survive a write
// and a parse again (GGA, RMC); the same bytes split in two deliver the same sentences.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mvp/runtime/sensor_protocols.hpp"

using namespace mvp::sensor_io;

namespace {

void check(const NmeaSentence& s) {
  char out[160];
  NmeaSentence back;
  if (s.type == NmeaType::gga) {
    const GgaData& g = s.gga;
    if (g.has_position && !(std::abs(g.lat_deg) <= 90.0 && std::abs(g.lon_deg) <= 180.0)) __builtin_trap();
    if (g.quality < 0 || g.quality > 9 || g.satellites < 0 || g.satellites > 99) __builtin_trap();
    if (!g.has_position || !std::isfinite(g.altitude_msl_m) || std::abs(g.altitude_msl_m) > 1e6) return;
    const std::size_t n = write_gga(std::isfinite(g.utc_s) ? g.utc_s : 0.0, g.lat_deg, g.lon_deg, g.quality,
                                    g.satellites, std::isfinite(g.hdop) ? g.hdop : 1.0, g.altitude_msl_m,
                                    g.geoid_separation_m, true, out, sizeof(out));
    if (n == 0) return;  // a huge separation may not fit: nothing written, which is allowed
    if (parse_nmea(out, n - 2, back) != ParseError::ok || std::abs(back.gga.lat_deg - g.lat_deg) > 1e-6 ||
        std::abs(back.gga.lon_deg - g.lon_deg) > 1e-6)
      __builtin_trap();
  } else if (s.type == NmeaType::rmc && s.rmc.has_position && s.rmc.valid) {
    const std::size_t n = write_rmc(0.0, true, s.rmc.lat_deg, s.rmc.lon_deg, 0.0, 0.0, out, sizeof(out));
    if (n == 0 || parse_nmea(out, n - 2, back) != ParseError::ok || std::abs(back.rmc.lat_deg - s.rmc.lat_deg) > 1e-6)
      __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* bytes = reinterpret_cast<const char*>(data);
  NmeaSentence s;
  if (parse_nmea(bytes, size, s) == ParseError::ok) check(s);
  std::vector<int> whole, split;
  LineAssembler<128> a('$', true), b('$', true);
  auto on = [&](std::vector<int>& got) {
    return [&](const char* line, std::size_t n) {
      NmeaSentence x;
      const ParseError e = parse_nmea(line, n, x);
      if (e == ParseError::ok) check(x);
      got.push_back(static_cast<int>(e) * 8 + static_cast<int>(x.type));
    };
  };
  a.feed(bytes, size, on(whole), [](ParseError) {});
  const std::size_t cut = size / 2;
  b.feed(bytes, cut, on(split), [](ParseError) {});
  b.feed(bytes + cut, size - cut, on(split), [](ParseError) {});
  if (whole != split || a.stats().bytes != static_cast<long>(size)) __builtin_trap();
  return 0;
}
