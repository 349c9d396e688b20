// QP solve time alone on a recorded allocation sequence: DenseQpSolver, warm-started,
// solving the problems in their recorded order (each cycle warm-starts from the previous one, as in
// allocate()). Timing is batched: blocks of B consecutive solves are timed together, every pass over
// the sequence times every block once, and a block's per-solve time is its median over the passes
// divided by B; the median and p99 are over the blocks. With --block-us U the block size is chosen
// by time instead, B = U / (the untimed warm-up pass's solve time, median of chunks of 20), so that a block of a
// 0.3 µs solve is as long as one of a 4 µs solve (a block of a few µs is a few clock reads and one
// interrupt from a wrong figure); with --min-seconds S the passes are raised until the timed part
// lasts S (a run of a few ms can sit wholly in another process's burst). DAQP's driver
// (bench/daqp/daqp_replay.c) times the same way with the same options; bench/run_allocation_bench.py
// runs both and prints them side by side.
//   bench_qp_replay PROBLEMS.bin [--passes P] [--block B | --block-us U] [--min-seconds S] [--solutions OUT.txt]
//   bench_qp_replay --smoke      a small synthetic sequence (part of the test command)
// The last line printed is `json: {...}` for the harness. --solutions writes one line per problem:
// status, iterations, then x (%.17g), from a first pass with a fresh solver.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "mvp/allocation/qp_solver.hpp"
#include "replay_io.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// A small sequence like allocation's: H = MᵀM + εI fixed, f from a slowly turning wrench, box
// bounds, and (second half) a few fixed rows, some of which become active.
std::vector<bench::Problem> synthetic(int count) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 8, rows = 6;
  Eigen::MatrixXd M(rows, n);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = g(rng);
  Eigen::MatrixXd H = M.transpose() * M;
  H.diagonal().array() += 1e-6 * H.diagonal().maxCoeff();
  Eigen::MatrixXd A(4, n);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = g(rng);
  std::vector<bench::Problem> out(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    bench::Problem& p = out[static_cast<std::size_t>(k)];
    Eigen::VectorXd tau(rows);
    for (int i = 0; i < rows; ++i) tau[i] = 3.0 * std::sin(0.05 * k + 1.1 * i);
    p.H = H;
    p.f = -M.transpose() * tau;
    p.lb = Eigen::VectorXd::Constant(n, -1.0);
    p.ub = Eigen::VectorXd::Constant(n, 1.0);
    if (k >= count / 2) {
      p.A = A;
      p.b = Eigen::VectorXd::Constant(4, 0.5);
    } else {
      p.A.resize(0, n);
      p.b.resize(0);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  std::string input, solutions_path;
  int passes = 31, block = 10;
  double block_us = 0.0, min_seconds = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--smoke") {
      smoke = true;
    } else if (a == "--passes" && i + 1 < argc) {
      passes = std::atoi(argv[++i]);
    } else if (a == "--block" && i + 1 < argc) {
      block = std::atoi(argv[++i]);
    } else if (a == "--block-us" && i + 1 < argc) {
      block_us = std::atof(argv[++i]);
    } else if (a == "--min-seconds" && i + 1 < argc) {
      min_seconds = std::atof(argv[++i]);
    } else if (a == "--solutions" && i + 1 < argc) {
      solutions_path = argv[++i];
    } else if (input.empty() && a[0] != '-') {
      input = a;
    } else {
      std::fprintf(stderr, "usage: bench_qp_replay PROBLEMS.bin [--passes P] [--block B | --block-us U] "
                           "[--min-seconds S] [--solutions OUT.txt] | --smoke\n");
      return 2;
    }
  }
  if (!smoke && input.empty()) {
    std::fprintf(stderr, "bench_qp_replay: no input file (or --smoke)\n");
    return 2;
  }
  if (passes < 1 || block < 1 || !(block_us >= 0.0) || !(min_seconds >= 0.0)) return 2;
  std::vector<bench::Problem> problems;
  try {
    problems = smoke ? synthetic(200) : bench::read_problems(input);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_qp_replay: %s\n", e.what());
    return 2;
  }
  if (smoke) passes = 3;
  int n_max = 1, m_max = 0;
  for (const auto& p : problems) {
    n_max = std::max(n_max, static_cast<int>(p.H.rows()));
    m_max = std::max(m_max, static_cast<int>(p.A.rows()));
  }
  std::vector<mvp::QpProblemView> views;
  views.reserve(problems.size());
  for (const auto& p : problems) views.push_back({p.H, p.f, p.lb, p.ub, p.A, p.b});

  // Correctness pass, fresh solver.
  int not_optimal = 0, total_iterations = 0, max_iterations = 0;
  double worst_violation = 0.0;
  {
    mvp::DenseQpSolver solver(n_max, m_max);
    std::FILE* out = solutions_path.empty() ? nullptr : std::fopen(solutions_path.c_str(), "w");
    if (!solutions_path.empty() && out == nullptr) {
      std::fprintf(stderr, "bench_qp_replay: cannot write %s\n", solutions_path.c_str());
      return 2;
    }
    for (const auto& v : views) {
      const mvp::QpStatus s = solver.solve(v, true);
      if (s != mvp::QpStatus::optimal) ++not_optimal;
      total_iterations += solver.iterations();
      max_iterations = std::max(max_iterations, solver.iterations());
      worst_violation = std::max(worst_violation, solver.max_violation());
      if (out != nullptr) {
        std::fprintf(out, "%s %d", mvp::to_string(s), solver.iterations());
        for (Eigen::Index i = 0; i < solver.solution().size(); ++i)
          std::fprintf(out, " %.17g", solver.solution()[i]);
        std::fprintf(out, "\n");
      }
    }
    if (out != nullptr) std::fclose(out);
  }

  // Timing: one solver kept across passes; the warm-up pass (the whole sequence, timed as one) is
  // not counted and gives the mean solve time that sizes blocks and passes by time.
  mvp::DenseQpSolver solver(n_max, m_max);
  double sink = 0.0;
  {
    // The warm-up timed in chunks of 20 solves, the per-solve figure their median: a preemption
    // during the warm-up (a few hundred µs in all) must not size the blocks.
    constexpr std::size_t kChunk = 20;
    std::vector<double> chunk_us;
    for (std::size_t first = 0; first < views.size(); first += kChunk) {
      const std::size_t end = std::min(views.size(), first + kChunk);
      const auto t0 = Clock::now();
      for (std::size_t j = first; j < end; ++j) solver.solve(views[j], true);
      const auto t1 = Clock::now();
      if (end - first == kChunk)
        chunk_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / kChunk);
    }
    sink += solver.solution()[0];
    std::sort(chunk_us.begin(), chunk_us.end());
    const double mean_us = chunk_us.empty() ? 0.0 : chunk_us[chunk_us.size() / 2];
    if (block_us > 0.0 && mean_us > 0.0)
      block = std::max(1, std::min(static_cast<int>(std::lround(block_us / mean_us)),
                                   static_cast<int>(std::max<std::size_t>(1, views.size() / 20))));
    if (min_seconds > 0.0 && mean_us > 0.0)
      passes = std::max(passes, static_cast<int>(std::ceil(min_seconds * 1e6 / (mean_us * static_cast<double>(views.size())))));
  }
  const std::size_t blocks = problems.size() / static_cast<std::size_t>(block);
  std::vector<std::vector<double>> times(static_cast<std::size_t>(passes),
                                         std::vector<double>(blocks));
  for (int pass = 0; pass < passes; ++pass) {
    for (std::size_t k = 0; k < blocks; ++k) {
      const std::size_t first = k * static_cast<std::size_t>(block);
      const auto t0 = Clock::now();
      for (int j = 0; j < block; ++j) solver.solve(views[first + static_cast<std::size_t>(j)], true);
      const auto t1 = Clock::now();
      sink += solver.solution()[0];
      times[static_cast<std::size_t>(pass)][k] = std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
  }
  const bench::BlockStats st = bench::block_stats(times, block);
  std::printf("mvp DenseQpSolver (warm), %zu problems (n <= %d, m <= %d), blocks of %d, %d passes\n",
              problems.size(), n_max, m_max, block, passes);
  std::printf("  per solve: median %.3f us  p99 %.3f us  max %.3f us  mean %.3f us\n", st.median_us,
              st.p99_us, st.max_us, st.mean_us);
  std::printf("  not optimal %d, iterations mean %.2f max %d, max violation %.2e\n", not_optimal,
              problems.empty() ? 0.0 : static_cast<double>(total_iterations) / problems.size(),
              max_iterations, worst_violation);
  std::printf("json: {\"solver\": \"mvp\", \"problems\": %zu, \"n\": %d, \"m\": %d, \"block\": %d, "
              "\"passes\": %d, \"median_us\": %.6f, \"p99_us\": %.6f, \"max_us\": %.6f, "
              "\"mean_us\": %.6f, \"not_optimal\": %d, \"max_violation\": %.6e, "
              "\"mean_iterations\": %.4f, \"max_iterations\": %d}\n",
              problems.size(), n_max, m_max, block, passes, st.median_us, st.p99_us, st.max_us,
              st.mean_us, not_optimal, worst_violation,
              problems.empty() ? 0.0 : static_cast<double>(total_iterations) / problems.size(),
              max_iterations);
  return (std::isfinite(sink) && not_optimal == 0 && worst_violation <= 1e-9) ? 0 : 1;
}
