#include "mvp/core/numerics.hpp"

#include <cmath>
#include <string>

#include "mvp/core/error.hpp"

namespace mvp {
namespace {

// Regularised lower incomplete gamma P(a, x) by its series (x moderate, as for the gates here).
double lower_gamma_p(double a, double x) noexcept {
  if (x <= 0.0) return 0.0;
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (term < sum * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

}  // namespace

double chi_square_quantile(int dof, double probability) {
  if (dof < 1 || dof > 3) throw InputError("dof", std::to_string(dof), "must be 1, 2 or 3");
  if (!(probability > 0.0 && probability < 1.0)) {
    throw InputError("probability", format_number(probability), "must be in (0, 1)");
  }
  // [0, 200] holds every quantile of k ≤ 3 below 1 − 1e-40; 200 halvings reach the last bit.
  double lo = 0.0, hi = 200.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (lower_gamma_p(0.5 * dof, 0.5 * mid) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace mvp
