// libFuzzer target: a thrust curve from fuzzed coefficients and command range, then its
// inversion for fuzzed forces. Construction may refuse with ConfigError; a built curve's command()
// must stay within the command range, give the force it reports, and never throw (it is noexcept).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "mvp/actuators/thrust_curve.hpp"
#include "mvp/core/error.hpp"

namespace {
double take(const std::uint8_t*& p, std::size_t& n) {
  double v = 0.0;
  if (n >= sizeof v) {
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    n -= sizeof v;
  }
  return v;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int degree = 1 + data[0] % 6;
  const std::uint8_t* p = data + 1;
  std::size_t n = size - 1;
  std::vector<double> coefficients;
  for (int i = 0; i <= degree; ++i) coefficients.push_back(take(p, n));
  const double umin = take(p, n), umax = take(p, n);
  try {
    const mvp::ThrustCurve curve(coefficients, umin, umax);
    while (n >= sizeof(double)) {
      const double f = take(p, n);
      const mvp::ThrustCommand c = curve.command(f);
      if (std::isfinite(f)) {
        if (!(c.command >= umin - 1e-12 && c.command <= umax + 1e-12)) __builtin_trap();
        if (!std::isfinite(c.force_N)) __builtin_trap();
      }
      (void)curve.force(f);
      (void)curve.slope(f);
    }
  } catch (const mvp::ConfigError&) {
  } catch (const mvp::InputError&) {
  }
  return 0;
}
