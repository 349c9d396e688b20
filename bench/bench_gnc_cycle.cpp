// The whole GNC cycle, plant excluded: what the vehicle's computer does every control period — the
// EKF's predicts and aiding updates for the sensor samples that arrived since the last cycle
// (gating on), Ekf::state12, Helm::step, Controller::step, Allocator::allocate and
// Controller::feedback — on each example's mission, timed per cycle and reported per cycle type
// (which EKF calls the cycle made) as median and p99, beside the goal (p99 ≤ 10 µs on every cycle
// type at 100 Hz control on the articulated AUV), with the per-stage medians that say where the time
// goes.
//
// How. 1. Record: the mission flies once in mvp::SimulatedLoop::run_mission (the vehicle's loop,
// VehicleLoop, fed by the simulator), which keeps every sensor reading it fed the filter
// (SimulatedLoopSettings::record_readings) with the cycle it belongs to. 2. Replay, timed: a fresh
// VehicleLoop, built and started as the simulated loop built and started its own, is fed the
// recorded readings cycle by cycle (VehicleLoop::fuse, then VehicleLoop::step), without the plant and
// the sensor models; the loop depends on nothing else, so each replay computes exactly the recorded
// run (checked: the commands equal the log's bit for bit). Passes alternate between plain ones (a
// clock read at the start and end of each cycle: the cycle figures, on VehicleLoop itself) and
// instrumented ones (a read between stages: the breakdown, on the loop's stage objects driven in
// VehicleLoop's order, checked against the log the same way). A cycle's time is its median over the
// passes; median and p99 are then taken over the cycles of a type. The simulated loop's logging
// (truth, NEES) is not the vehicle's work and is left out. 3. The allocator line: the allocate()
// calls of an instrumented pass replayed through a fresh allocator back to back (same commands,
// checked) and at a fixed attitude, beside its in-loop figure, with the QP iterations per call.
//
//   bench_gnc_cycle [MISSION.yaml ...] [--passes P] [--duration S] [--control-hz F]
//   bench_gnc_cycle --smoke     both example missions, 20 s, 2 passes (part of the test command)
// Each mission runs twice: at --control-hz (default 100 Hz; physics at the mission's rate) and at
// the mission's own control rate. Without missions: examples/articulated_auv and examples/alpha
// survey.yaml. One `json: {...}` line per run for a harness.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mvp/config/mission.hpp"
#include "mvp/config/mission_yaml.hpp"
#include "mvp/guidance/mission_helm.hpp"
#include "mvp/runtime/simulated_loop.hpp"
#include "mvp/runtime/vehicle_loop.hpp"

#include "bench_stats.hpp"

#ifndef MVP_SOURCE_DIR
#define MVP_SOURCE_DIR "."
#endif

namespace {

using Clock = std::chrono::steady_clock;
using bench::median;
using bench::percentile;

double us(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// The loop's settings for a mission, as mvp_gnc.run_mission makes them (navigation on the EKF, its
// default initialisation from the truth, seed 0).
mvp::SimulatedLoopSettings loop_settings(const mvp::Mission& mission, double control_hz) {
  const mvp::MissionSimulation& sim = mission.simulation;
  mvp::SimulatedLoopSettings s;
  s.loop.control_rate_Hz = control_hz;
  s.physics_rate_Hz = sim.physics_rate_Hz;
  s.thruster_time_constant_s = sim.thruster_time_constant_s;
  s.current_ned_m_s = sim.current_ned_m_s;
  s.loop.seabed_depth_m = sim.seabed_depth_m;
  s.loop.navigation = true;
  s.record_readings = true;
  return s;
}

// Which EKF calls a cycle made (bit per update kind) and how many predicts.
enum Update : unsigned { kDvl = 1, kDepth = 2, kGps = 4, kAttitude = 8, kPosition = 16 };

std::string cycle_type(int predicts, unsigned updates) {
  std::string s = std::to_string(predicts) + (predicts == 1 ? " predict" : " predicts");
  if (updates & kDvl) s += " + DVL";
  if (updates & kDepth) s += " + depth";
  if (updates & kGps) s += " + GPS";
  if (updates & kAttitude) s += " + AHRS";
  if (updates & kPosition) s += " + USBL";
  return s;
}

// The vehicle loop's stage objects, built the way VehicleLoop builds them and driven in its order
// (the instrumented passes time each stage).
struct Gnc {
  mvp::Controller controller;
  mvp::Allocator allocator;
  mvp::Ekf ekf;
  std::shared_ptr<mvp::Helm> helm;
  mvp::Vector12 setpoint = mvp::Vector12::Zero();
  mvp::BehaviorInput guidance;

  Gnc(const mvp::Vehicle& vehicle, const mvp::Mission& mission, const mvp::SimulatedLoopSettings& s,
      const mvp::EkfSettings& es)
      : controller(vehicle, s.loop.controller), allocator(vehicle, s.loop.allocator), ekf(es),
        helm(mvp::build_helm(mission, vehicle)) {}

  // VehicleLoop::reset: servos where the plant's are, setpoint = the state, velocities held at 0.
  void reset(const mvp::Vector12& initial, const Eigen::VectorXd& servo_angles) {
    controller.reset();
    allocator.reset();
    allocator.set_servo_angles(servo_angles);
    setpoint = initial;
    for (int i = 6; i < 12; ++i) setpoint[i] = 0.0;
    controller.set_setpoint(setpoint);
  }

  // The EKF calls of one poll, in VehicleLoop::fuse's order: the predict, then the updates
  // (returns their bits).
  void predict(const mvp::SensorReadings& r) noexcept {
    if (r.has_imu) ekf.predict(r.imu);
  }
  unsigned update(const mvp::SensorReadings& r) noexcept {
    unsigned kinds = 0;
    if (r.has_dvl) { ekf.update_dvl(r.dvl); kinds |= kDvl; }
    if (r.has_depth) { ekf.update_depth(r.depth); kinds |= kDepth; }
    if (r.has_gps && r.gps_status == mvp::Status::ok) { ekf.update_gps(r.gps); kinds |= kGps; }
    if (r.has_attitude) { ekf.update_attitude(r.attitude); kinds |= kAttitude; }
    if (r.has_position) { ekf.update_position(r.position); kinds |= kPosition; }
    return kinds;
  }
  unsigned fuse(const mvp::SensorReadings& r) noexcept {
    predict(r);
    return update(r);
  }

  // Guidance and control of one cycle on the estimate (VehicleLoop::step, steps 2–4).
  const mvp::AllocationResult& helm_step(const mvp::Vector12& state, double time_s, double dt,
                                         double seabed) noexcept {
    guidance.state = state;
    guidance.time_s = time_s;
    guidance.dt_s = dt;
    // As VehicleLoop::step (a behavior's final acceptance can depend on it).
    const double position_std_m = mvp::horizontal_position_std_m(ekf);
    guidance.position_std_m = std::isfinite(position_std_m) ? position_std_m : 0.0;
    guidance.altitude_m = std::isfinite(seabed) ? seabed - state[mvp::index(mvp::Dof::z)]
                                                : std::numeric_limits<double>::quiet_NaN();
    const mvp::HelmOutput& h = helm->step(guidance);
    if (h.mode != controller.mode_index()) controller.set_mode(h.mode);
    for (mvp::Dof d : mvp::kAllDofs)
      if (h.dofs.contains(d)) setpoint[mvp::index(d)] = h.setpoint[mvp::index(d)];
    controller.set_setpoint(setpoint);
    return allocator.last();
  }
};

// One delivered poll of the record, and where each cycle's polls start.
struct Record {
  std::vector<mvp::SensorReadings> polls;
  std::vector<std::size_t> first_poll;  // cycles + 1 entries: cycle k fuses [first[k], first[k + 1])
  std::vector<double> commands;         // cycles × thrusters, the allocator's commands
  std::vector<double> thrust_N;         // cycles × thrusters, the thrusters' telemetry the loop was given
  std::vector<mvp::ThrusterFailure> failures;  // what the loop declared failed from that telemetry
  std::vector<double> time_s;           // cycles, the cycle's time
  std::vector<int> predicts;
  std::vector<unsigned> updates;
  mvp::EkfInitialState init;
  Eigen::VectorXd servo0;
  int cycles = 0;
};

// The EKF calls a poll makes (VehicleLoop::fuse: GPS only with a fix).
unsigned update_kinds(const mvp::SensorReadings& r) {
  return (r.has_dvl ? kDvl : 0u) | (r.has_depth ? kDepth : 0u) |
         (r.has_gps && r.gps_status == mvp::Status::ok ? kGps : 0u) | (r.has_attitude ? kAttitude : 0u) |
         (r.has_position ? kPosition : 0u);
}

// 1. The mission flown in the simulated loop, every fused reading kept.
Record record(const mvp::Vehicle& vehicle, const mvp::Mission& mission, mvp::SimulatedLoop& loop,
              double duration_s) {
  loop.set_helm(mvp::build_helm(mission, vehicle));
  loop.reset(mission.simulation.initial_state);
  loop.vehicle_loop().set_mission_end(mission.simulation.end_state, mission.simulation.end_after_s);
  Record rec;
  rec.servo0 = loop.simulator().state().servo_angles_rad;
  rec.init = loop.navigation_start();
  const mvp::LoopLog& log = loop.run_mission(duration_s);
  rec.cycles = log.rows;
  rec.commands = log.command;
  rec.thrust_N = log.thrust_actual_N;  // the forces VehicleLoop::report_thrust got before each step
  rec.failures = loop.vehicle_loop().thruster_failures();
  rec.time_s = log.time_s;
  rec.polls = loop.recorded_readings();
  const std::vector<int>& cycle_of = loop.recorded_cycles();
  std::size_t i = 0;
  for (int k = 0; k <= rec.cycles; ++k) {
    rec.first_poll.push_back(i);
    int predicts = 0;
    unsigned updates = 0;
    for (; i < cycle_of.size() && cycle_of[i] == k; ++i) {
      predicts += rec.polls[i].has_imu ? 1 : 0;
      updates |= update_kinds(rec.polls[i]);
    }
    if (k < rec.cycles) {
      rec.predicts.push_back(predicts);
      rec.updates.push_back(updates);
    }
  }
  return rec;
}

constexpr int kStages = 5;  // EKF predicts, EKF updates + state12, helm, controller, allocator
const char* kStageNames[kStages] = {"EKF predict", "EKF updates", "helm", "controller", "allocator"};

// One cycle's call of Allocator::allocate, as the loop made it.
struct AllocateCall {
  mvp::Vector12 tau;
  mvp::DofSet dofs;
  mvp::Vector3 rpy;
  int qp_iterations = 0;
  Eigen::VectorXd commands;  // what it returned
};

struct Timings {
  std::vector<std::vector<double>> cycle;                 // [pass][cycle], µs
  std::vector<std::vector<std::array<double, kStages>>> stage;  // [pass][cycle][stage], µs
  std::vector<AllocateCall> allocate_calls;               // [cycle], from the first instrumented pass
  bool identical = true;
  // The first cycle whose commands differ from the log's (−1: none), VehicleLoop's passes and the
  // stage objects' apart.
  long first_diff_loop = -1, first_diff_stages = -1;
};

// 2. The recorded readings through a fresh VehicleLoop (plain passes) or fresh stage objects
// (instrumented passes), timed.
Timings replay(const mvp::Vehicle& vehicle, const mvp::Mission& mission, const mvp::SimulatedLoop& loop,
               const Record& rec, int passes) {
  const mvp::SimulatedLoopSettings& s = loop.settings();
  mvp::EkfSettings es = mvp::EkfSettings::from_vehicle(loop.sensor_vehicle());
  es.datum = s.loop.datum;
  const double dt = 1.0 / s.loop.control_rate_Hz;
  const int nt = static_cast<int>(vehicle.thrusters.size());
  const auto cycles = static_cast<std::size_t>(rec.cycles);
  Timings t;
  Eigen::VectorXd forces(nt);
  auto telemetry = [&](std::size_t k) -> const Eigen::VectorXd& {
    for (int j = 0; j < nt; ++j) forces[j] = rec.thrust_N[k * static_cast<std::size_t>(nt) + static_cast<std::size_t>(j)];
    return forces;
  };
  auto same_commands = [&](const mvp::AllocationResult& al, std::size_t k) {
    bool same = true;
    for (int j = 0; j < nt; ++j)
      same = same && al.commands[j] == rec.commands[k * static_cast<std::size_t>(nt) + static_cast<std::size_t>(j)];
    return same;
  };
  for (int pass = -1; pass < 2 * passes; ++pass) {  // -1: warm-up
    Gnc gnc(vehicle, mission, s, es);
    gnc.reset(mission.simulation.initial_state, rec.servo0);
    gnc.ekf.initialise(rec.init);
    mvp::VehicleLoop vl(loop.sensor_vehicle(), s.loop);
    vl.set_helm(mvp::build_helm(mission, vehicle));
    vl.reset(mission.simulation.initial_state, rec.servo0);
    vl.initialise_navigation(rec.init);
    const bool instrumented = pass >= 0 && pass % 2 == 1;
    std::vector<double> cyc(cycles);
    std::vector<std::array<double, kStages>> st(instrumented ? cycles : 0);
    std::size_t next = 0;
    for (std::size_t k = 0; k < cycles; ++k) {
      const std::size_t end = rec.first_poll[k + 1];
      if (instrumented) {
        // The thrusters the loop declared failed from their telemetry, at the cycle it did.
        for (const mvp::ThrusterFailure& f : rec.failures)
          if (f.time_s == rec.time_s[k]) gnc.allocator.set_failed(f.thruster, true);
      }
      const auto a = Clock::now();
      Clock::time_point b = a, c, d, e, f;
      if (instrumented) {
        // predicts and updates timed apart: one read around each call group
        double predict_us = 0.0, update_us = 0.0;
        for (; next < end; ++next) {
          const mvp::SensorReadings& r = rec.polls[next];
          const auto p0 = Clock::now();
          gnc.predict(r);
          const auto p1 = Clock::now();
          gnc.update(r);
          const auto p2 = Clock::now();
          predict_us += us(p0, p1);
          update_us += us(p1, p2);
        }
        const auto s0 = Clock::now();
        const mvp::Vector12 state = gnc.ekf.state12();
        c = Clock::now();
        gnc.helm_step(state, rec.time_s[k], dt, s.loop.seabed_depth_m);
        d = Clock::now();
        const mvp::ControlOutput& out = gnc.controller.step(state, dt);
        e = Clock::now();
        const mvp::AllocationResult& al = gnc.allocator.allocate(out.tau, out.dofs, state.segment<3>(3), dt);
        f = Clock::now();
        if (pass == 1) t.allocate_calls.push_back({out.tau, out.dofs, state.segment<3>(3), al.qp_iterations, al.commands});
        gnc.controller.feedback(al.wrench_achieved);
        const auto g = Clock::now();
        st[k] = {predict_us, update_us + us(s0, c), us(c, d), us(d, e) + us(f, g), us(e, f)};
        cyc[k] = us(a, g);
        if (!same_commands(al, k) && t.first_diff_stages < 0) t.first_diff_stages = static_cast<long>(k);
        continue;
      }
      for (; next < end; ++next) vl.fuse(rec.polls[next]);
      // The thrusters' telemetry, as the simulated loop reports it before each step (failure
      // detection: VehicleLoop::report_thrust).
      vl.report_thrust(telemetry(k), rec.time_s[k]);
      const mvp::AllocationResult& al = *vl.step(rec.time_s[k]).allocation;
      const auto z = Clock::now();
      cyc[k] = us(a, z);
      if (!same_commands(al, k) && t.first_diff_loop < 0) t.first_diff_loop = static_cast<long>(k);
    }
    t.identical = t.first_diff_loop < 0 && t.first_diff_stages < 0;
    if (pass < 0) continue;
    if (instrumented) t.stage.push_back(std::move(st));
    else t.cycle.push_back(std::move(cyc));
  }
  return t;
}

// The allocator alone: the loop's allocate() calls replayed back to back through a fresh allocator
// (started as the loop's), each timed; a cycle's time is its median over the passes. With
// `fixed_attitude` every call takes the first cycle's attitude instead (as bench_allocate's
// sequences do): the QP's H (world-frame rows) then changes only with the servo angles.
struct AllocatorAlone {
  std::vector<double> per_cycle_us;
  double mean_iterations = 0.0;
  bool identical = true;  // the commands equal the loop's call's (not checked at a fixed attitude)
};

AllocatorAlone allocator_alone(const mvp::Vehicle& vehicle, const mvp::SimulatedLoopSettings& s,
                               const Record& rec, const std::vector<AllocateCall>& calls, int passes,
                               bool fixed_attitude) {
  const double dt = 1.0 / s.loop.control_rate_Hz;
  std::vector<std::vector<double>> times(calls.size());
  AllocatorAlone a;
  long iterations = 0;
  for (int pass = -1; pass < passes; ++pass) {
    mvp::Allocator allocator(vehicle, s.loop.allocator);
    allocator.reset();
    allocator.set_servo_angles(rec.servo0);
    for (std::size_t k = 0; k < calls.size(); ++k) {
      const AllocateCall& c = calls[k];
      const mvp::Vector3& rpy = fixed_attitude ? calls[0].rpy : c.rpy;
      const auto t0 = Clock::now();
      const mvp::AllocationResult& al = allocator.allocate(c.tau, c.dofs, rpy, dt);
      const auto t1 = Clock::now();
      if (pass < 0) continue;
      times[k].push_back(us(t0, t1));
      if (pass == 0) iterations += al.qp_iterations;
      if (!fixed_attitude) a.identical = a.identical && al.commands == c.commands;
    }
  }
  for (const auto& v : times) a.per_cycle_us.push_back(median(v));
  a.mean_iterations = calls.empty() ? 0.0 : static_cast<double>(iterations) / static_cast<double>(calls.size());
  return a;
}

struct Row {
  std::string type;
  std::size_t count = 0;
  double median_us = 0.0, p99_us = 0.0, max_us = 0.0;
  std::array<double, kStages> stage{};
};

const char* kUsage =
    "usage: bench_gnc_cycle [MISSION.yaml ...] [--passes P] [--duration S] [--control-hz F] | --smoke\n";

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  int passes = 5;
  double duration = -1.0, control_hz = 100.0;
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
    if (a == "--smoke") smoke = true;
    else if (a == "--passes") passes = static_cast<int>(value());
    else if (a == "--duration") duration = value();
    else if (a == "--control-hz") control_hz = value();
    else if (!a.empty() && a[0] != '-') paths.push_back(a);
    else {
      std::fprintf(stderr, "%s", kUsage);
      return 2;
    }
  }
  if (smoke) {
    passes = 2;
    duration = 20.0;
  }
  if (passes < 1 || !(control_hz > 0.0)) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  if (paths.empty()) {
    for (const char* name : {"articulated_auv", "alpha"})
      paths.push_back(std::string(MVP_SOURCE_DIR) + "/examples/" + name + "/survey.yaml");
  }
  std::printf("GNC cycle, plant excluded: EKF (predicts + the cycle's updates, gating on) + helm + "
              "controller + allocator%s\n", smoke ? "  -- SMOKE RUN, figures not meaningful" : "");
  std::printf("  per cycle type (the EKF calls the cycle made); a cycle's time is its median over %d "
              "passes, median / p99 / max over the cycles of the type; µs\n", passes);
  const double goal_us = 10.0;
  bool ok = true;
  try {
    for (const std::string& path : paths) {
      const mvp::Mission mission = mvp::load_mission(path);
      const mvp::Vehicle vehicle = mvp::load_mission_vehicle(mission);
      std::vector<double> rates{control_hz};
      if (mission.simulation.control_rate_Hz != control_hz) rates.push_back(mission.simulation.control_rate_Hz);
      for (const double hz : rates) {
        const mvp::SimulatedLoopSettings s = loop_settings(mission, hz);
        mvp::SimulatedLoop loop(vehicle, s);
        const double dur = duration > 0.0 ? duration : mission.simulation.duration_s;
        const Record rec = record(vehicle, mission, loop, dur);
        const Timings t = replay(vehicle, mission, loop, rec, passes);
        const bool same = t.identical;
        ok = ok && same;

        // Per cycle: median over passes; group by type.
        std::map<std::string, std::vector<std::size_t>> groups;
        std::vector<std::string> order;
        for (std::size_t k = 0; k < static_cast<std::size_t>(rec.cycles); ++k) {
          const std::string type = cycle_type(rec.predicts[k], rec.updates[k]);
          if (!groups.count(type)) order.push_back(type);
          groups[type].push_back(k);
        }
        std::sort(order.begin(), order.end(), [&](const std::string& a, const std::string& b) {
          return groups[a].size() > groups[b].size();
        });
        std::vector<double> per_cycle(static_cast<std::size_t>(rec.cycles));
        std::vector<std::array<double, kStages>> per_stage(static_cast<std::size_t>(rec.cycles));
        for (std::size_t k = 0; k < per_cycle.size(); ++k) {
          std::vector<double> v;
          for (const auto& p : t.cycle) v.push_back(p[k]);
          per_cycle[k] = median(v);
          for (int j = 0; j < kStages; ++j) {
            std::vector<double> w;
            for (const auto& p : t.stage) w.push_back(p[k][static_cast<std::size_t>(j)]);
            per_stage[k][static_cast<std::size_t>(j)] = median(w);
          }
        }
        auto summarise = [&](const std::string& type, const std::vector<std::size_t>& ks) {
          Row r;
          r.type = type;
          r.count = ks.size();
          std::vector<double> v;
          for (std::size_t k : ks) v.push_back(per_cycle[k]);
          r.median_us = median(v);
          r.p99_us = percentile(v, 0.99);
          r.max_us = *std::max_element(v.begin(), v.end());
          for (int j = 0; j < kStages; ++j) {
            std::vector<double> w;
            for (std::size_t k : ks) w.push_back(per_stage[k][static_cast<std::size_t>(j)]);
            r.stage[static_cast<std::size_t>(j)] = median(w);
          }
          return r;
        };
        std::vector<Row> table;
        for (const std::string& type : order) table.push_back(summarise(type, groups[type]));
        std::vector<std::size_t> all(per_cycle.size());
        for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
        const Row total = summarise("all cycles", all);

        const bool goal_case = vehicle.name.find("rticulated") != std::string::npos && hz == 100.0;
        double worst_p99 = 0.0;
        for (const Row& r : table) worst_p99 = std::max(worst_p99, r.p99_us);
        std::printf("\n%s (%s), %.0f Hz control, physics %.0f Hz, %d cycles (%.0f s)%s\n",
                    mission.name.c_str(), vehicle.name.c_str(), hz, mission.simulation.physics_rate_Hz,
                    rec.cycles, rec.cycles / hz, hz == mission.simulation.control_rate_Hz ? ", the mission's own rates" : "");
        std::printf("  replays (VehicleLoop; the stage objects) = the simulated loop's commands, bit for bit: %s\n",
                    t.identical ? "yes" : "NO");
        if (!t.identical) {
          auto at = [&](long k) {
            return k < 0 ? std::string("same throughout")
                         : "first differs at cycle " + std::to_string(k) + " (t = " +
                               std::to_string(rec.time_s[static_cast<std::size_t>(k)]) + " s)";
          };
          std::printf("    VehicleLoop: %s; stage objects: %s\n", at(t.first_diff_loop).c_str(),
                      at(t.first_diff_stages).c_str());
        }
        std::printf("  thruster failures the loop declared from the telemetry: %zu", rec.failures.size());
        for (const mvp::ThrusterFailure& f : rec.failures)
          std::printf(" [%s at %.2f s%s]", vehicle.thrusters[static_cast<std::size_t>(f.thruster)].name.c_str(),
                      f.time_s, f.runaway ? ", runaway" : "");
        std::printf("\n");
        std::printf("  %-34s %6s %8s %8s %8s  |", "cycle type", "cycles", "median", "p99", "max");
        for (const char* n : kStageNames) std::printf(" %11s", n);
        std::printf("   %s\n", goal_case ? "goal p99 <= 10" : "");
        auto print_row = [&](const Row& r, bool with_goal) {
          std::printf("  %-34s %6zu %8.2f %8.2f %8.2f  |", r.type.c_str(), r.count, r.median_us, r.p99_us,
                      r.max_us);
          for (double v : r.stage) std::printf(" %11.2f", v);
          if (with_goal) std::printf("   %s", r.p99_us <= goal_us ? "yes" : "NO");
          std::printf("\n");
        };
        for (const Row& r : table) print_row(r, goal_case);
        print_row(total, false);
        {
          // Where the allocator's time in the loop comes from (the same calls, alone and at a fixed attitude).
          std::vector<double> in_loop(per_stage.size());
          double loop_iterations = 0.0;
          for (std::size_t k = 0; k < per_stage.size(); ++k) in_loop[k] = per_stage[k][kStages - 1];
          for (const AllocateCall& c : t.allocate_calls) loop_iterations += c.qp_iterations;
          loop_iterations /= std::max<std::size_t>(1, t.allocate_calls.size());
          const AllocatorAlone alone = allocator_alone(vehicle, s, rec, t.allocate_calls, passes, false);
          const AllocatorAlone fixed = allocator_alone(vehicle, s, rec, t.allocate_calls, passes, true);
          ok = ok && alone.identical;
          std::printf("  allocate(), median / p99 us (QP iterations per call): in the loop %.2f / %.2f (%.2f); "
                      "alone, back to back on the loop's inputs %.2f / %.2f (%.2f; same commands: %s); "
                      "alone at a fixed attitude %.2f / %.2f (%.2f)\n",
                      median(in_loop), percentile(in_loop, 0.99), loop_iterations, median(alone.per_cycle_us),
                      percentile(alone.per_cycle_us, 0.99), alone.mean_iterations, alone.identical ? "yes" : "NO",
                      median(fixed.per_cycle_us), percentile(fixed.per_cycle_us, 0.99), fixed.mean_iterations);
        }
        if (goal_case) {
          std::printf("  goal (p99 <= %.0f us on every cycle type at 100 Hz, articulated AUV): %s "
                      "(worst p99 %.2f us)\n", goal_us, worst_p99 <= goal_us ? "MET" : "MISSED", worst_p99);
        }
        std::printf("json: {\"bench\": \"gnc_cycle\", \"mission\": \"%s\", \"control_hz\": %.1f, "
                    "\"cycles\": %d, \"median_us\": %.4f, \"p99_us\": %.4f, \"worst_type_p99_us\": %.4f, "
                    "\"identical\": %s, \"types\": [",
                    mission.name.c_str(), hz, rec.cycles, total.median_us, total.p99_us, worst_p99,
                    same ? "true" : "false");
        for (std::size_t i = 0; i < table.size(); ++i) {
          const Row& r = table[i];
          std::printf("%s{\"type\": \"%s\", \"cycles\": %zu, \"median_us\": %.4f, \"p99_us\": %.4f, "
                      "\"stages_us\": [%.4f, %.4f, %.4f, %.4f, %.4f]}", i ? ", " : "", r.type.c_str(),
                      r.count, r.median_us, r.p99_us, r.stage[0], r.stage[1], r.stage[2], r.stage[3],
                      r.stage[4]);
        }
        std::printf("]}\n");
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_gnc_cycle: %s\n", e.what());
    return 2;
  }
  std::printf("\n  stages: EKF predict = Ekf::predict of the cycle's IMU samples; EKF updates = the aiding\n"
              "  updates + Ekf::state12; controller = step + feedback; the instrumented passes' clock reads\n"
              "  (about 2 per EKF call + 6) are in their stage figures, not in the cycle figures\n");
  return ok ? 0 : 1;
}
