// Closed-loop speed: simulated seconds per wall-clock second of the whole loop
// in C++ — mvp::SimulatedLoop::run: Controller::step → Allocator::allocate → thrust curves →
// Simulator::step (RK4) — at 100 Hz control / 1 kHz physics, logging every control cycle, on one core.
//
// The manoeuvre (the same one bench/run_control_bench.py flies with the numpy reference): the vehicle
// starts at rest 2 m deep; in the first mode that controls both z and yaw it holds its initial pose
// (surge 0.5 m/s where the mode controls u); at t = 1 s it steps depth by +1 m and heading by +90°.
// Each repeat resets the loop and flies the whole manoeuvre; the figure is duration / time, median
// over repeats, with the time taken as this thread's CPU time (one core: on a shared machine the wall
// clock also counts other processes' turns) and, beside it, as wall time. A second, instrumented pass
// re-runs the same cycle by hand (the public pieces ClosedLoop::run calls, in its order) with a
// timer around each stage, to show where the time goes (per-cycle medians).
//
//   bench_closed_loop [VEHICLE.yaml ...] [--duration S] [--repeats R] [--control-hz F] [--physics-hz F]
//   bench_closed_loop --smoke      the three examples, 2 s, 2 repeats (part of the test command)
// Without vehicles: examples/alpha, articulated_auv, bluerov2_heavy. One `json: {...}` line per
// vehicle for the harness.
//
// Then the same manoeuvre with the vehicle's computer whole in the loop (the figure the goal
// ≥ 2000× per CPU second is stated on): navigation on (the EKF fed by the vehicle's simulated
// sensors, the controller on its estimate) and a helm flying it (a two-state mission: hold, then at
// 1 s the step), at the same rates; `json: {"bench": "closed_loop_gnc", ...}` per vehicle.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "mvp/config/mission_yaml.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/guidance/mission_helm.hpp"
#include "mvp/runtime/simulated_loop.hpp"

#include "bench_stats.hpp"

#ifndef MVP_SOURCE_DIR
#define MVP_SOURCE_DIR "."
#endif

namespace {

using Clock = std::chrono::steady_clock;
using bench::median;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// CPU time of this thread, s: what "on one core" means when the machine is shared (the wall clock
// also counts the time other processes hold the core).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Manoeuvre {
  int mode = 0;
  std::string mode_name;
  mvp::Vector12 initial = mvp::Vector12::Zero();
  std::vector<mvp::LoopEvent> events;
};

// First mode with z and yaw (else the first mode); hold, then +1 m depth and +90° heading at 1 s.
Manoeuvre depth_heading_step(const mvp::Vehicle& v) {
  Manoeuvre m;
  for (std::size_t i = 0; i < v.control_modes.size(); ++i) {
    const mvp::DofSet& d = v.control_modes[i].dofs;
    if (d.contains(mvp::Dof::z) && d.contains(mvp::Dof::yaw)) {
      m.mode = static_cast<int>(i);
      break;
    }
  }
  const mvp::ControlMode& mode = v.control_modes[static_cast<std::size_t>(m.mode)];
  m.mode_name = mode.name;
  m.initial[mvp::index(mvp::Dof::z)] = 2.0;
  mvp::LoopEvent hold;
  hold.time_s = 0.0;
  hold.mode = m.mode;
  hold.dofs = mode.dofs;
  hold.setpoint = m.initial;
  if (mode.dofs.contains(mvp::Dof::u)) hold.setpoint[mvp::index(mvp::Dof::u)] = 0.5;
  mvp::LoopEvent step;
  step.time_s = 1.0;
  step.dofs.insert(mvp::Dof::z);
  step.dofs.insert(mvp::Dof::yaw);
  step.setpoint[mvp::index(mvp::Dof::z)] = 3.0;
  step.setpoint[mvp::index(mvp::Dof::yaw)] = mvp::kPi / 2.0;
  m.events = {hold, step};
  return m;
}

// The manoeuvre as a mission for the helm: state `hold` holds the mode's DOFs at the start (u at
// 0.5 m/s where the mode has it) for 1 s (a timer), then state `step` holds z + 1 m and yaw + 90°.
std::string manoeuvre_mission(const std::string& vehicle_path, const mvp::Vehicle& v, const Manoeuvre& m) {
  auto hold = [&](bool stepped) {
    std::string h;
    for (mvp::Dof d : mvp::kAllDofs) {
      if (!v.control_modes[static_cast<std::size_t>(m.mode)].dofs.contains(d)) continue;
      double value = m.events[0].setpoint[mvp::index(d)];
      if (stepped && d == mvp::Dof::z) value = 3.0;
      if (stepped && d == mvp::Dof::yaw) value = mvp::kPi / 2.0;
      h += std::string(h.empty() ? "" : ", ") + mvp::to_string(d) + ": " + std::to_string(value);
    }
    return "{" + h + "}";
  };
  return "name: closed_loop_step\n"
         "vehicle: " + vehicle_path + "\n"
         "behaviors:\n  wait: {type: timer, duration_s: 1.0}\n"
         "states:\n"
         "  hold:\n    mode: " + m.mode_name + "\n    hold: " + hold(false) +
         "\n    behaviors:\n      wait: {priority: 1, on_done: step}\n    transitions: [step]\n"
         "  step:\n    mode: " + m.mode_name + "\n    hold: " + hold(true) + "\n"
         "initial: hold\n";
}

const char* kUsage =
    "usage: bench_closed_loop [VEHICLE.yaml ...] [--duration S] [--repeats R] [--control-hz F] "
    "[--physics-hz F] | --smoke\n";

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  double duration = 60.0, control_hz = 100.0, physics_hz = 1000.0;
  int repeats = 7;
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> double {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s", kUsage);
        std::exit(2);
      }
      return std::atof(argv[++i]);
    };
    if (a == "--smoke") {
      smoke = true;
    } else if (a == "--duration") {
      duration = value();
    } else if (a == "--repeats") {
      repeats = static_cast<int>(value());
    } else if (a == "--control-hz") {
      control_hz = value();
    } else if (a == "--physics-hz") {
      physics_hz = value();
    } else if (!a.empty() && a[0] != '-') {
      paths.push_back(a);
    } else {
      std::fprintf(stderr, "%s", kUsage);
      return 2;
    }
  }
  if (smoke) {
    duration = 2.0;
    repeats = 2;
  }
  if (!(duration > 1.0) || repeats < 1) {
    std::fprintf(stderr, "bench_closed_loop: need --duration > 1 s and --repeats >= 1\n");
    return 2;
  }
  if (paths.empty()) {
    for (const char* name : {"alpha", "articulated_auv", "bluerov2_heavy"})
      paths.push_back(std::string(MVP_SOURCE_DIR) + "/examples/" + name + "/vehicle.yaml");
  }

  std::printf("closed loop in C++ (mvp::SimulatedLoop::run), %.0f Hz control / %.0f Hz physics (RK4), "
              "log every cycle, one thread\n", control_hz, physics_hz);
  std::printf("  manoeuvre: hold 2 m depth, at 1 s step +1 m depth and +90 deg heading; %.0f s "
              "simulated, median of %d repeats%s\n", duration, repeats,
              smoke ? "  -- SMOKE RUN, figures not meaningful" : "");
  bool ok = true;
  try {
    for (const std::string& path : paths) {
      const mvp::Vehicle vehicle = mvp::load_vehicle(path);
      const Manoeuvre man = depth_heading_step(vehicle);
      mvp::SimulatedLoopSettings settings;
      settings.loop.control_rate_Hz = control_hz;
      settings.physics_rate_Hz = physics_hz;
      mvp::SimulatedLoop loop(vehicle, settings);

      std::vector<double> factor, factor_cpu;
      const mvp::LoopLog* log = nullptr;
      for (int r = -1; r < repeats; ++r) {  // r = -1: warm-up (sizes the log, fills caches)
        loop.reset(man.initial);
        const double c0 = thread_cpu_s();
        const auto t0 = Clock::now();
        log = &loop.run(duration, man.events);
        const auto t1 = Clock::now();
        const double c1 = thread_cpu_s();
        if (r >= 0) {
          factor.push_back(duration / seconds(t0, t1));
          factor_cpu.push_back(duration / (c1 - c0));
        }
      }
      const int rows = log->rows;
      const double* last = &log->state[static_cast<std::size_t>(rows - 1) * 12];
      const double z_err = std::abs(last[mvp::index(mvp::Dof::z)] - 3.0);
      const double yaw_err = std::abs(std::remainder(last[mvp::index(mvp::Dof::yaw)] - mvp::kPi / 2.0,
                                                     2.0 * mvp::kPi));
      int fallbacks = 0;
      for (int k = 0; k < rows; ++k) {
        fallbacks += log->allocation_status[static_cast<std::size_t>(k)] ==
                     static_cast<int>(mvp::Status::fallback);
      }

      // Instrumented pass: the same cycle by hand, a timer around each stage.
      mvp::Simulator& sim = loop.simulator();
      mvp::Controller& ctl = loop.controller();
      mvp::Allocator& alloc = loop.allocator();
      loop.reset(man.initial);
      ctl.set_mode(man.mode);
      mvp::Vector12 sp = man.events[0].setpoint;
      ctl.set_setpoint(sp);
      const double dt = 1.0 / control_hz;
      std::vector<double> t_ctl, t_alloc, t_plant;  // per cycle, us
      t_ctl.reserve(static_cast<std::size_t>(rows));
      t_alloc.reserve(static_cast<std::size_t>(rows));
      t_plant.reserve(static_cast<std::size_t>(rows));
      for (int k = 0; k < rows; ++k) {
        if (k == static_cast<int>(std::lround(man.events[1].time_s / dt))) {
          sp[mvp::index(mvp::Dof::z)] = 3.0;
          sp[mvp::index(mvp::Dof::yaw)] = mvp::kPi / 2.0;
          ctl.set_setpoint(sp);
        }
        const auto a = Clock::now();
        const mvp::Vector12 state = sim.dof_state();
        const mvp::ControlOutput& out = ctl.step(state, dt);
        const auto b = Clock::now();
        const mvp::AllocationResult& res = alloc.allocate(out.tau, out.dofs, state.segment<3>(3), dt);
        const auto c = Clock::now();
        ctl.feedback(res.wrench_achieved);
        sim.set_commands(res.commands, res.servo_angles_rad);
        sim.step(dt);
        const auto d = Clock::now();
        t_ctl.push_back(1e6 * seconds(a, b));
        t_alloc.push_back(1e6 * seconds(b, c));
        t_plant.push_back(1e6 * seconds(c, d));
      }
      // Medians per stage: a cycle the scheduler interrupts does not move them.
      const double ctl_us = median(t_ctl), alloc_us = median(t_alloc), plant_us = median(t_plant);
      const double steps = std::max(1.0, std::round(physics_hz / control_hz));

      const double med = median(factor), med_cpu = median(factor_cpu);
      const double best = *std::max_element(factor.begin(), factor.end());
      std::printf("  %-18s mode %-8s %7.0fx real time per CPU second of this thread, %7.0fx per wall "
                  "second (best %.0fx)\n",
                  vehicle.name.c_str(), man.mode_name.c_str(), med_cpu, med, best);
      std::printf("  %-18s per control cycle (median): controller %.3f us, allocator %.3f us, plant "
                  "%.3f us (%.0f RK4 steps, %.3f us each); final |z err| %.3f m, |yaw err| %.2f deg, "
                  "allocation fallbacks %d\n",
                  "", ctl_us, alloc_us, plant_us, steps, plant_us / steps, z_err,
                  yaw_err * 180.0 / mvp::kPi, fallbacks);
      std::printf("json: {\"bench\": \"closed_loop\", \"vehicle\": \"%s\", \"mode\": \"%s\", "
                  "\"duration_s\": %.6f, \"repeats\": %d, \"realtime_factor_cpu\": %.3f, "
                  "\"realtime_factor\": %.3f, \"realtime_factor_best\": %.3f, "
                  "\"controller_us\": %.6f, \"allocator_us\": %.6f, \"plant_us\": %.6f, "
                  "\"rk4_step_us\": %.6f, \"z_error_m\": %.6g, \"yaw_error_rad\": %.6g, "
                  "\"fallbacks\": %d}\n",
                  vehicle.name.c_str(), man.mode_name.c_str(), duration, repeats, med_cpu, med, best,
                  ctl_us, alloc_us, plant_us, plant_us / steps, z_err, yaw_err, fallbacks);
      ok = ok && std::isfinite(med_cpu) && fallbacks == 0 && std::isfinite(z_err);

      // The vehicle's computer whole: EKF on the simulated sensors and the helm.
      const mvp::Mission mission = mvp::load_mission_from_string(manoeuvre_mission(path, vehicle, man), path);
      mvp::SimulatedLoopSettings gnc_settings = settings;
      gnc_settings.loop.navigation = true;
      mvp::SimulatedLoop gnc_loop(vehicle, gnc_settings);
      gnc_loop.set_helm(mvp::build_helm(mission, vehicle));
      std::vector<double> gnc_factor, gnc_factor_cpu;
      const mvp::LoopLog* gnc_log = nullptr;
      for (int r = -1; r < repeats; ++r) {
        gnc_loop.reset(man.initial);
        const double c0 = thread_cpu_s();
        const auto t0 = Clock::now();
        gnc_log = &gnc_loop.run(duration, {});
        const auto t1 = Clock::now();
        const double c1 = thread_cpu_s();
        if (r >= 0) {
          gnc_factor.push_back(duration / seconds(t0, t1));
          gnc_factor_cpu.push_back(duration / (c1 - c0));
        }
      }
      const double* gnc_last = &gnc_log->state[static_cast<std::size_t>(gnc_log->rows - 1) * 12];
      const double gnc_z_err = std::abs(gnc_last[mvp::index(mvp::Dof::z)] - 3.0);
      const double gnc_cpu = median(gnc_factor_cpu), gnc_wall = median(gnc_factor);
      const double goal = 2000.0;
      std::printf("  %-18s with the EKF (simulated sensors) and the helm: %7.0fx real time per CPU "
                  "second, %7.0fx per wall second; goal >= %.0fx per CPU second: %s (final |z err| %.3f m)\n",
                  "", gnc_cpu, gnc_wall, goal, gnc_cpu >= goal ? "MET" : "MISSED", gnc_z_err);
      std::printf("json: {\"bench\": \"closed_loop_gnc\", \"vehicle\": \"%s\", \"mode\": \"%s\", "
                  "\"duration_s\": %.6f, \"repeats\": %d, \"realtime_factor_cpu\": %.3f, "
                  "\"realtime_factor\": %.3f, \"goal\": %.1f, \"z_error_m\": %.6g}\n",
                  vehicle.name.c_str(), man.mode_name.c_str(), duration, repeats, gnc_cpu, gnc_wall, goal,
                  gnc_z_err);
      ok = ok && std::isfinite(gnc_cpu) && std::isfinite(gnc_z_err);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_closed_loop: %s\n", e.what());
    return 2;
  }
  return ok ? 0 : 1;
}
