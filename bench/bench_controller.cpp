// Controller step time: ns per mvp::Controller::step call (the PIDs of the
// active mode with world-frame derivatives and the restoring feed-forward, as the vehicle loop sets it
// up), median over timed blocks, on the states of a real closed-loop run: the depth + heading step
// of bench_closed_loop (100 Hz, 20 s). Also step + feedback (the anti-windup input) per cycle.
// bench/run_control_bench.py times the numpy reference (tests/oracles/numpy_pid.py) on the same states in
// the same run and prints the ratio.
//
//   bench_controller [VEHICLE.yaml ...] [--passes P] [--block B]
//   bench_controller --smoke      the three examples, a few passes (part of the test command)
// One `json: {...}` line per vehicle for the harness.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/runtime/simulated_loop.hpp"

#include "bench_stats.hpp"

#ifndef MVP_SOURCE_DIR
#define MVP_SOURCE_DIR "."
#endif

namespace {

using Clock = std::chrono::steady_clock;
using bench::median;
using bench::percentile;

const char* kUsage =
    "usage: bench_controller [VEHICLE.yaml ...] [--passes P] [--block B] | --smoke\n";

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  int passes = 21, block = 50;
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--smoke") {
      smoke = true;
    } else if (a == "--passes" && i + 1 < argc) {
      passes = std::atoi(argv[++i]);
    } else if (a == "--block" && i + 1 < argc) {
      block = std::atoi(argv[++i]);
    } else if (!a.empty() && a[0] != '-') {
      paths.push_back(a);
    } else {
      std::fprintf(stderr, "%s", kUsage);
      return 2;
    }
  }
  if (smoke) passes = 3;
  if (passes < 1 || block < 1) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  if (paths.empty()) {
    for (const char* name : {"alpha", "articulated_auv", "bluerov2_heavy"})
      paths.push_back(std::string(MVP_SOURCE_DIR) + "/examples/" + name + "/vehicle.yaml");
  }
  const double control_hz = 100.0, duration = smoke ? 2.0 : 20.0, dt = 1.0 / control_hz;
  std::printf("mvp::Controller::step, ns per call (median over blocks of %d calls, %d passes), on the "
              "states of a %.0f s closed-loop depth + heading step at %.0f Hz%s\n",
              block, passes, duration, control_hz, smoke ? "  -- SMOKE RUN" : "");
  bool ok = true;
  try {
    for (const std::string& path : paths) {
      const mvp::Vehicle vehicle = mvp::load_vehicle(path);
      int mode = 0;
      for (std::size_t i = 0; i < vehicle.control_modes.size(); ++i) {
        const mvp::DofSet& d = vehicle.control_modes[i].dofs;
        if (d.contains(mvp::Dof::z) && d.contains(mvp::Dof::yaw)) {
          mode = static_cast<int>(i);
          break;
        }
      }
      const mvp::ControlMode& cm = vehicle.control_modes[static_cast<std::size_t>(mode)];
      mvp::SimulatedLoopSettings settings;
      settings.loop.control_rate_Hz = control_hz;
      mvp::SimulatedLoop loop(vehicle, settings);
      mvp::Vector12 initial = mvp::Vector12::Zero();
      initial[mvp::index(mvp::Dof::z)] = 2.0;
      mvp::LoopEvent hold;
      hold.mode = mode;
      hold.dofs = cm.dofs;
      hold.setpoint = initial;
      if (cm.dofs.contains(mvp::Dof::u)) hold.setpoint[mvp::index(mvp::Dof::u)] = 0.5;
      mvp::Vector12 target = hold.setpoint;
      target[mvp::index(mvp::Dof::z)] = 3.0;
      target[mvp::index(mvp::Dof::yaw)] = mvp::kPi / 2.0;
      mvp::LoopEvent step;
      step.time_s = 1.0;
      step.dofs = {mvp::Dof::z, mvp::Dof::yaw};
      step.setpoint = target;
      loop.reset(initial);
      const mvp::LoopLog& log = loop.run(duration, {hold, step});
      const int rows = log.rows;
      std::vector<mvp::Vector12> states(static_cast<std::size_t>(rows));
      std::vector<mvp::Vector12> achieved(static_cast<std::size_t>(rows));
      for (int k = 0; k < rows; ++k) {
        for (int i = 0; i < 12; ++i) {
          states[static_cast<std::size_t>(k)][i] = log.state[static_cast<std::size_t>(k) * 12 + i];
          achieved[static_cast<std::size_t>(k)][i] =
              log.tau_achieved[static_cast<std::size_t>(k) * 12 + i];
        }
      }
      // A fresh controller replays the run's states with the step's target set throughout (the
      // errors are those of the manoeuvre, large at first, then settling).
      mvp::Controller ctl(vehicle, settings.loop.controller);
      ctl.set_mode(mode);
      const int blocks = rows / block;
      std::vector<double> step_ns, cycle_ns;
      double sink = 0.0;
      for (int pass = -1; pass < passes; ++pass) {
        for (int with_feedback = 0; with_feedback < 2; ++with_feedback) {
          ctl.reset();
          ctl.set_setpoint(target);
          for (int b = 0; b < blocks; ++b) {
            const std::size_t first = static_cast<std::size_t>(b) * static_cast<std::size_t>(block);
            const auto t0 = Clock::now();
            if (with_feedback) {
              for (int j = 0; j < block; ++j) {
                sink += ctl.step(states[first + static_cast<std::size_t>(j)], dt).tau[2];
                ctl.feedback(achieved[first + static_cast<std::size_t>(j)]);
              }
            } else {
              for (int j = 0; j < block; ++j)
                sink += ctl.step(states[first + static_cast<std::size_t>(j)], dt).tau[2];
            }
            const auto t1 = Clock::now();
            if (pass < 0) continue;
            const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / block;
            (with_feedback ? cycle_ns : step_ns).push_back(ns);
          }
        }
      }
      const double med = median(step_ns), p99 = percentile(step_ns, 0.99);
      const double med_fb = median(cycle_ns);
      std::printf("  %-18s mode %-8s (%d DOFs)  step %7.1f ns  p99 %7.1f ns   step + feedback %7.1f ns\n",
                  vehicle.name.c_str(), cm.name.c_str(), cm.dofs.size(), med, p99, med_fb);
      std::printf("json: {\"bench\": \"controller\", \"vehicle\": \"%s\", \"mode\": \"%s\", "
                  "\"dofs\": %d, \"calls\": %d, \"step_ns\": %.3f, \"step_p99_ns\": %.3f, "
                  "\"step_feedback_ns\": %.3f}\n",
                  vehicle.name.c_str(), cm.name.c_str(), cm.dofs.size(), blocks * block, med, p99,
                  med_fb);
      ok = ok && std::isfinite(sink) && std::isfinite(med);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_controller: %s\n", e.what());
    return 2;
  }
  return ok ? 0 : 1;
}
