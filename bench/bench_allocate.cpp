// The full Allocator::allocate() per cycle: allocation-matrix rows, problem build (H, f,
// bounds, cone and polygon rows), the QP solve and the thrust-curve inversions, on a vehicle YAML and
// a τ* sequence written by tests/oracles/qp_problems.py. Same batched timing as bench_qp_replay: blocks of B
// consecutive cycles, a block's per-cycle time is its median over the passes / B, median and p99 over
// the blocks. Every pass restarts the allocator (reset(), servos at 0), so every pass is the same run.
//   bench_allocate VEHICLE.yaml TAU.bin [--passes P] [--block B]
//   bench_allocate --smoke       BlueROV2 Heavy, a short synthetic sequence (part of the test command)
// The last line printed is `json: {...}` for the harness.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mvp/allocation/allocator.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "replay_io.hpp"

#ifndef MVP_SOURCE_DIR
#define MVP_SOURCE_DIR "."
#endif

namespace {
using Clock = std::chrono::steady_clock;
}

int main(int argc, char** argv) {
  bool smoke = false;
  std::vector<std::string> files;
  int passes = 31, block = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--smoke") {
      smoke = true;
    } else if (a == "--passes" && i + 1 < argc) {
      passes = std::atoi(argv[++i]);
    } else if (a == "--block" && i + 1 < argc) {
      block = std::atoi(argv[++i]);
    } else if (a[0] != '-') {
      files.push_back(a);
    } else {
      std::fprintf(stderr, "usage: bench_allocate VEHICLE.yaml TAU.bin [--passes P] [--block B] | --smoke\n");
      return 2;
    }
  }
  if (passes < 1 || block < 1 || (!smoke && files.size() != 2)) {
    std::fprintf(stderr, "usage: bench_allocate VEHICLE.yaml TAU.bin [--passes P] [--block B] | --smoke\n");
    return 2;
  }
  bench::TauSequence seq;
  std::string vehicle_path;
  try {
    if (smoke) {
      vehicle_path = std::string(MVP_SOURCE_DIR) + "/examples/bluerov2_heavy/vehicle.yaml";
      seq.dof_mask = 0x3f;  // x y z roll pitch yaw
      seq.dt = 0.05;
      for (int k = 0; k < 200; ++k)
        for (int i = 0; i < 12; ++i) seq.tau.push_back(i < 6 ? 40.0 * std::sin(0.05 * k + i) : 0.0);
      passes = 3;
    } else {
      vehicle_path = files[0];
      seq = bench::read_tau(files[1]);
    }
    const mvp::Vehicle vehicle = mvp::load_vehicle(vehicle_path);
    mvp::Allocator allocator(vehicle);
    mvp::DofSet dofs;
    for (mvp::Dof d : mvp::kAllDofs)
      if ((seq.dof_mask >> mvp::index(d)) & 1u) dofs.insert(d);
    const mvp::Vector3 rpy(seq.rpy[0], seq.rpy[1], seq.rpy[2]);
    const std::size_t cycles = seq.count();
    std::vector<mvp::Vector12> taus(cycles);
    for (std::size_t k = 0; k < cycles; ++k)
      for (int i = 0; i < 12; ++i) taus[k][i] = seq.tau[k * 12 + static_cast<std::size_t>(i)];
    const Eigen::VectorXd zero_angles = Eigen::VectorXd::Zero(allocator.num_thrusters());

    const std::size_t blocks = cycles / static_cast<std::size_t>(block);
    std::vector<std::vector<double>> times(static_cast<std::size_t>(passes),
                                           std::vector<double>(blocks));
    int fallbacks = 0, saturated = 0;
    double sink = 0.0;
    for (int pass = -1; pass < passes; ++pass) {
      allocator.reset();
      allocator.set_servo_angles(zero_angles);
      for (std::size_t k = 0; k < blocks; ++k) {
        const std::size_t first = k * static_cast<std::size_t>(block);
        const auto t0 = Clock::now();
        for (int j = 0; j < block; ++j)
          allocator.allocate(taus[first + static_cast<std::size_t>(j)], dofs, rpy, seq.dt);
        const auto t1 = Clock::now();
        const mvp::AllocationResult& r = allocator.last();
        sink += r.commands[0];
        if (pass == -1) {
          fallbacks += r.status == mvp::Status::fallback;
          saturated += r.status == mvp::Status::saturated;
        }
        if (pass >= 0) times[static_cast<std::size_t>(pass)][k] =
            std::chrono::duration<double, std::nano>(t1 - t0).count();
      }
    }
    const bench::BlockStats st = bench::block_stats(times, block);
    std::printf("mvp Allocator::allocate, %s, %zu cycles, blocks of %d, %d passes\n",
                vehicle.name.c_str(), cycles, block, passes);
    std::printf("  per cycle: median %.3f us  p99 %.3f us  max %.3f us  mean %.3f us\n",
                st.median_us, st.p99_us, st.max_us, st.mean_us);
    std::printf("  fallback at a block end: %d, saturated at a block end: %d (of %zu)\n", fallbacks,
                saturated, blocks);
    std::printf("json: {\"bench\": \"allocate\", \"cycles\": %zu, \"median_us\": %.6f, "
                "\"p99_us\": %.6f, \"max_us\": %.6f, \"mean_us\": %.6f, \"fallbacks\": %d}\n",
                cycles, st.median_us, st.p99_us, st.max_us, st.mean_us, fallbacks);
    return (std::isfinite(sink) && fallbacks == 0) ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_allocate: %s\n", e.what());
    return 2;
  }
}
