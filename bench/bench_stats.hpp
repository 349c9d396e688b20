#pragma once
// Order statistics shared by the timing benches (bench_closed_loop, bench_controller,
// bench_navigation). Benchmark support only: takes copies, allocates freely.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace bench {

/// Median of v (mean of the two middle values when v has an even size); v must not be empty.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The q-quantile of v (q in [0, 1]) as the ⌊q·n⌋-th smallest value, clamped to the largest.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                           std::floor(q * static_cast<double>(v.size()))));
  return v[i];
}

}  // namespace bench
