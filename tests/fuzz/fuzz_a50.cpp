// libFuzzer target: any bytes from the DVL A50's TCP stream. The JSON assembler and the report
// parser must never crash, throw or read out of bounds (ASan, UBSan); a velocity report it accepts
// is finite and survives a write and a parse again exactly.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mvp/runtime/sensor_protocols.hpp"

using namespace mvp::sensor_io;

namespace {

void check(const A50Report& r) {
  if (r.type != A50Type::velocity) return;
  const A50Velocity& v = r.velocity;
  if (!v.velocity_m_s.allFinite() || !std::isfinite(v.fom_m_s) || !v.covariance.allFinite()) __builtin_trap();
  if (v.status < 0 || v.status > 255 || v.beams_valid > v.beams || v.beams > 8) __builtin_trap();
  char out[4096];
  A50Velocity w = v;
  w.beams = w.beams_valid = 0;
  const std::size_t n = write_a50_velocity(w, out, sizeof(out));
  A50Report back;
  if (n == 0 || parse_a50(std::string_view(out, n), back) != ParseError::ok ||
      back.velocity.velocity_m_s != v.velocity_m_s || back.velocity.velocity_valid != v.velocity_valid)
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* bytes = reinterpret_cast<const char*>(data);
  A50Report r;
  if (parse_a50(std::string_view(bytes, size), r) == ParseError::ok) check(r);
  LineAssembler<kA50MaxReportBytes> lines('{', false);
  lines.feed(bytes, size, [](const char* line, std::size_t n) {
    A50Report x;
    if (parse_a50(std::string_view(line, n), x) == ParseError::ok) check(x);
  }, [](ParseError) {});
  return 0;
}
