// libFuzzer target: any bytes from an AHRS's serial line (VectorNav ASCII). The parser must never
// crash or read out of bounds; what it accepts is finite, its angles in range, and a VNYMR it
// accepts survives a write and a parse again to the format's printed resolution.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "mvp/runtime/sensor_protocols.hpp"

using namespace mvp::sensor_io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* bytes = reinterpret_cast<const char*>(data);
  LineAssembler<192> lines('$', true);
  lines.feed(bytes, size, [](const char* line, std::size_t n) {
    VnSample s;
    if (parse_vectornav(line, n, s) != ParseError::ok) return;
    if (!s.ypr_deg.allFinite() || !s.accel_m_s2.allFinite() || !s.gyro_rad_s.allFinite() || !s.mag_gauss.allFinite())
      __builtin_trap();
    if (s.has_attitude && (std::abs(s.ypr_deg.x()) > 360 || std::abs(s.ypr_deg.y()) > 90 || std::abs(s.ypr_deg.z()) > 180))
      __builtin_trap();
    if (s.type != VnType::ymr || s.accel_m_s2.cwiseAbs().maxCoeff() >= 99 || s.mag_gauss.cwiseAbs().maxCoeff() >= 99 ||
        s.gyro_rad_s.cwiseAbs().maxCoeff() >= 9 || std::abs(s.ypr_deg.x()) >= 999)
      return;  // beyond the printed width the writer saturates
    char out[200];
    const std::size_t k = write_vnymr(s.ypr_deg, s.mag_gauss, s.accel_m_s2, s.gyro_rad_s, out, sizeof(out));
    VnSample back;
    if (k == 0 || parse_vectornav(out, k - 2, back) != ParseError::ok ||
        (back.gyro_rad_s - s.gyro_rad_s).cwiseAbs().maxCoeff() > 1e-6 + 1e-12 ||
        (back.accel_m_s2 - s.accel_m_s2).cwiseAbs().maxCoeff() > 1e-3 + 1e-12)
      __builtin_trap();
  }, [](ParseError) {});
  VnSample s;
  (void)parse_vectornav(bytes, size, s);
  return 0;
}
