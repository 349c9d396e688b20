// Thrust-curve inversion: our ThrustCurve::command() beside the approach MVP uses (roots of
// F(u) − f from the polynomial's companion matrix, Eigen's PolynomialSolver, then the real root in
// range), on the same forces in the same run. Prints median ns per call and the ratio.
//   bench_thrust_curve            full run
//   bench_thrust_curve --smoke    a few iterations (part of the test command)
#include <unsupported/Eigen/Polynomials>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "mvp/actuators/thrust_curve.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// MVP's way: companion-matrix roots, then the real root inside the usable command range.
double companion_command(const Eigen::Matrix<double, 6, 1>& c, double force, double lo, double hi) {
  Eigen::Matrix<double, 6, 1> shifted = c;
  shifted[0] -= force;
  Eigen::PolynomialSolver<double, 5> solver;
  solver.compute(shifted);
  double best = 0.0;
  bool found = false;
  for (int i = 0; i < 5; ++i) {
    const auto root = solver.roots()[i];
    if (std::abs(root.imag()) < 1e-9 && root.real() >= lo && root.real() <= hi) {
      best = root.real();
      found = true;
      break;
    }
  }
  return found ? best : 0.0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const bool smoke = argc > 1 && std::strcmp(argv[1], "--smoke") == 0;
  const std::vector<double> t200 = {0.06165, 20.32, 9.632, 93.05, -2.856, -74.1};
  const mvp::ThrustCurve curve(t200);
  Eigen::Matrix<double, 6, 1> c;
  for (int i = 0; i < 6; ++i) c[i] = t200[static_cast<std::size_t>(i)];

  const int n = smoke ? 200 : 20000;
  const int repeats = smoke ? 3 : 31;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> dist(curve.min_force_N(), curve.max_force_N());
  std::vector<double> forces(static_cast<std::size_t>(n));
  for (double& f : forces) f = dist(rng);

  std::vector<double> ours_ns, peer_ns;
  double sink = 0.0, max_diff = 0.0, max_err_ours = 0.0, max_err_peer = 0.0;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    for (double f : forces) sink += curve.command(f).command;
    auto t1 = Clock::now();
    for (double f : forces) {
      sink += companion_command(c, f, curve.min_usable_command(), curve.max_usable_command());
    }
    auto t2 = Clock::now();
    ours_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
    peer_ns.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / n);
  }
  for (double f : forces) {
    const double u = curve.command(f).command;
    const double v = companion_command(c, f, curve.min_usable_command(), curve.max_usable_command());
    max_diff = std::max(max_diff, std::abs(u - v));
    max_err_ours = std::max(max_err_ours, std::abs(curve.force(u) - f));
    max_err_peer = std::max(max_err_peer, std::abs(curve.force(v) - f));
  }
  const double ours = median(ours_ns), peer = median(peer_ns);
  std::printf("thrust-curve inversion, T200 degree-5 fit, %d forces x %d repeats (median)\n", n,
              repeats);
  std::printf("  %-44s %10.1f ns/call   max |F(u)-f| %.2e N\n", "mvp ThrustCurve::command", ours,
              max_err_ours);
  std::printf("  %-44s %10.1f ns/call   max |F(u)-f| %.2e N\n",
              "companion-matrix roots (Eigen, MVP's way)", peer, max_err_peer);
  std::printf("  speed-up (peer / ours): %.1fx   max |u_ours - u_peer| = %.2e\n", peer / ours,
              max_diff);
  return (std::isfinite(sink) && max_err_ours <= 1e-9) ? 0 : 1;
}
