// The vehicle program in front of the simulated motor board, on the lockstep clock, every byte
// through a socket pair: the articulated AUV's survey flown nominally and with the link's faults
// (loss, board reset, corrupt lines, a stuck channel) and a stalled loop, each with its numbers;
// the cycle allocates nothing; a replay of the raw input gives the same log.
#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "mvp/config/links.hpp"
#include "mvp/config/mission_yaml.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/error.hpp"
#include "mvp/guidance/mission_helm.hpp"
#include "mvp/runtime/byte_link.hpp"
#include "mvp/runtime/clock.hpp"
#include "mvp/runtime/cycle_log.hpp"
#include "mvp/runtime/mcu_protocol.hpp"
#include "mvp/runtime/motor_link.hpp"
#include "mvp/runtime/simulated_board.hpp"
#include "mvp/runtime/vehicle_program.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

const std::string kSource = MVP_SOURCE_DIR;
const std::string kDir = kSource + "/examples/articulated_auv";

/// The survey with a fail state (surface) from which the operator may resume the survey.
Mission survey_mission() {
  std::ifstream in(kDir + "/survey.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string surface = "  surface:\n    mode: flight5\n    hold: {roll: 0.0, pitch: 0.0, u: 0.0}\n";
  const auto at = yaml.find(surface);
  if (at == std::string::npos) throw std::runtime_error("survey.yaml changed: update survey_mission()");
  yaml.insert(at + surface.size(), "    transitions: [survey]\n");
  yaml += "\nhealth:\n  fail_state: surface\n";
  return load_mission_from_string(yaml, "survey+health", kDir);
}

struct Hil {
  Mission mission = survey_mission();
  Vehicle vehicle = simulated_mission_vehicle(load_vehicle(kDir + "/vehicle.yaml"), mission);
  LinksConfig links;
  std::unique_ptr<FdLink> host, device;
  std::unique_ptr<SimulatedBoard> board;
  LockstepClock clock;
  std::unique_ptr<VehicleProgram> program;
  // The true track: the waypoints' closest approach.
  std::vector<Vector3> track;

  explicit Hil(const std::string& links_yaml = "") {
    links = load_links_from_string("motor_controller:\n  transport: simulated\n" + links_yaml + "clock: lockstep\n",
                                   vehicle, "links");
    std::tie(host, device) = socket_link_pair();
    SimulatedLoopSettings plant = simulated_loop_settings(mission.simulation);
    board = std::make_unique<SimulatedBoard>(vehicle, plant, links.motor, *device);
    board->reset(mission.simulation.initial_state);
    clock.set_advance([this](double t) {
      board->advance_to(t);
      const Vector12 x = board->simulator().dof_state();
      track.emplace_back(x[0], x[1], x[2]);
    });
    program = std::make_unique<VehicleProgram>(mission, vehicle, links, host.get(), board.get(), clock);
  }
  ProgramSummary run(ProgramOptions options = {}) {
    options.duration_s = std::min(options.duration_s, mission.simulation.duration_s);
    return program->run(options);
  }
  /// Waypoints the true track came within their acceptance radius (4 m) of.
  int waypoints_reached() const {
    int reached = 0;
    const std::vector<std::vector<Vector3>> lists = waypoints_ned(mission);
    for (const Vector3& w : lists.front()) {
      double best = kInf;
      for (const Vector3& p : track) best = std::min(best, std::hypot(p.x() - w.x(), p.y() - w.y()));
      if (best <= 4.0) ++reached;
    }
    return reached;
  }
  static constexpr int kWaypoints = 5;
};

TEST(VehicleProgram, FliesTheSurveyThroughTheSimulatedBoard) {
  Hil hil;
  const ProgramSummary s = hil.run();
  EXPECT_EQ(s.stop_reason, "mission complete");
  EXPECT_EQ(s.final_state, "finished");
  EXPECT_EQ(hil.waypoints_reached(), Hil::kWaypoints);
  EXPECT_EQ(s.link.rejected(), 0);
  EXPECT_EQ(s.link.noise_bytes, 0);
  EXPECT_TRUE(s.link_losses.empty());
  EXPECT_TRUE(s.watchdog_trips.empty());
  EXPECT_TRUE(s.thruster_failures.empty());  // the ESC telemetry agrees with what was asked
  EXPECT_LE(s.zero_thrust_cycles, 1);  // the first cycle, before the board's first line
  // Every cycle's commands went over the wire: PWMC for 4 thrusters and 2 servos each cycle.
  EXPECT_GT(s.tx_bytes, s.cycles * 6 * 17);
  EXPECT_GT(hil.board->counts().pwmc, s.cycles * 6 - 12);
  EXPECT_EQ(hil.board->counts().rejected, 0);
  // The reports arrived at their rates: PWMR every 150 ms per channel, BARR 200 ms, MULR 100 ms.
  const double t = s.time_s;
  EXPECT_NEAR(static_cast<double>(s.link.lines), t * (6 / 0.15 + 1 / 0.2 + 1 / 0.1 + 1.0) + 6, 0.02 * t * 56);
}

TEST(VehicleProgram, TheCycleAllocatesNothing) {
  Hil hil;
  long at_100 = -1, at_2000 = -1;
  int cycle = 0;
  hil.clock.set_advance([&](double t) {
    hil.board->advance_to(t);
    ++cycle;
    if (cycle == 100) at_100 = test::total_allocations();
    if (cycle == 2000) at_2000 = test::total_allocations();
  });
  ProgramOptions o;
  o.duration_s = 110.0;
  hil.run(o);
  ASSERT_GE(at_100, 0);
  ASSERT_GE(at_2000, 0);
  EXPECT_EQ(at_2000 - at_100, 0) << "allocations in cycles 100 … 2000";
}

TEST(VehicleProgram, ALostLinkIsDetectedWithinHalfASecondAndResumesOnlyOnTheOperator) {
  Hil hil("  faults:\n    link_loss: [{from_s: 100.0, to_s: 103.0}]\n");
  ProgramOptions o;
  o.requests = {{108.0, "survey"}};
  const ProgramSummary s = hil.run(o);
  ASSERT_EQ(s.link_losses.size(), 1u);
  const LinkLossEvent& e = s.link_losses[0];
  EXPECT_LE(e.detected_s - e.last_line_s, 0.4 + hil.program->period_s() + 1e-9);
  EXPECT_LE(e.detected_s - 100.0, 0.5);  // within 0.5 s of the cable being pulled
  EXPECT_GT(e.detected_s, 100.0);
  EXPECT_NEAR(e.up_again_s, 103.0, 0.2);
  EXPECT_NEAR(e.resumed_s, 108.0, 1e-9);
  // Thrust was held at zero from the detection to the operator's request: ~8 s of cycles.
  EXPECT_NEAR(static_cast<double>(s.zero_thrust_cycles), (108.0 - e.detected_s) / 0.05 + 1, 2.0);
  // The helm went to its fail state at the loss, and the operator's survey request was accepted.
  bool failed = false;
  for (const auto& h : hil.program->helm()->history())
    if (h.to == hil.program->helm()->find_state("surface") && h.time_s < 101.0 && h.time_s > 100.0) failed = true;
  EXPECT_TRUE(failed);
  ASSERT_EQ(s.answers.size(), 1u);
  EXPECT_TRUE(s.answers[0].accepted) << s.answers[0].reason;
  EXPECT_EQ(s.stop_reason, "mission complete");
  EXPECT_EQ(hil.waypoints_reached(), Hil::kWaypoints);
}

TEST(VehicleProgram, ABoardResetIsALossAndTheChannelsAreEnabledAgain) {
  Hil hil("  faults:\n    board_resets: [150.0]\n");
  ProgramOptions o;
  o.requests = {{155.0, "survey"}};
  const ProgramSummary s = hil.run(o);
  ASSERT_EQ(s.link_losses.size(), 1u);
  EXPECT_LE(s.link_losses[0].detected_s - 150.0, 0.5);
  EXPECT_NEAR(s.link_losses[0].up_again_s, 151.0, 0.2);  // 1 s of boot silence
  EXPECT_EQ(hil.board->counts().resets, 1);
  EXPECT_GE(hil.board->counts().pwmi, 12);  // 6 channels at start, 6 again after the reset
  EXPECT_EQ(s.stop_reason, "mission complete");
  EXPECT_EQ(hil.waypoints_reached(), Hil::kWaypoints);
}

TEST(VehicleProgram, CorruptLinesAreRejectedAndCountedWithoutHarm) {
  Hil hil("  faults:\n    corrupt: [{from_s: 50.0, to_s: 90.0, every_s: 0.5}]\n");
  const ProgramSummary s = hil.run();
  const long chunks = hil.board->counts().corrupt_sent;
  EXPECT_NEAR(static_cast<double>(chunks), 80.0, 1.0);
  EXPECT_GE(s.link.bad_checksum, chunks / 4 - 1);
  EXPECT_GE(s.link.truncated, chunks / 4 - 1);
  EXPECT_GE(s.link.oversize, chunks / 4 - 1);
  EXPECT_GE(s.link.noise_bytes, 10 * (chunks / 4 - 1));
  EXPECT_TRUE(s.link_losses.empty());
  EXPECT_EQ(s.stop_reason, "mission complete");
  EXPECT_EQ(hil.waypoints_reached(), Hil::kWaypoints);
}

TEST(VehicleProgram, AChannelFrozenAtItsValueNeitherCrashesNorStallsTheLoop) {
  // stern_port's ESC (channel 2 in the default map) freezes at 120 s mid-survey, at the under 2 N
  // it gives while cruising: too little to tell from its current, and too little to matter.
  Hil hil("  faults:\n    stuck_channels: [{channel: 2, from_s: 120.0}]\n");
  const ProgramSummary s = hil.run();
  EXPECT_TRUE(s.stop_reason == "mission complete" || s.final_state == "surface") << s.stop_reason;
  EXPECT_EQ(s.skipped_cycles, 0);
  EXPECT_GT(s.cycles, static_cast<long>(120.0 / 0.05));
  EXPECT_EQ(s.link.rejected(), 0);
}

TEST(VehicleProgram, AnEscLatchedOnAWrongCommandIsDeclaredFailedFromItsCurrent) {
  // stern_port's ESC sticks at signal 0.3 (about 40 % of its thrust) at 120 s while it is asked for
  // under 2 N: its reported current gives it away within the fault time and a report or two.
  Hil hil("  faults:\n    stuck_channels: [{channel: 2, from_s: 120.0, signal: 0.3}]\n");
  const ProgramSummary s = hil.run();
  EXPECT_EQ(s.skipped_cycles, 0);
  EXPECT_EQ(s.link.rejected(), 0);
  ASSERT_EQ(s.thruster_failures.size(), 1u);
  EXPECT_EQ(s.thruster_failures[0].thruster, 2);
  EXPECT_FALSE(s.thruster_failures[0].reported);
  EXPECT_TRUE(s.thruster_failures[0].runaway);
  EXPECT_GT(s.thruster_failures[0].time_s, 120.5);
  EXPECT_LT(s.thruster_failures[0].time_s, 121.0);
}

TEST(VehicleProgram, TheHostWatchdogZeroesThrustWhenTheLoopStalls) {
  Hil hil;
  ProgramOptions o;
  o.duration_s = 110.0;
  o.stalls = {{100.0, 2.0}};
  double signal_after = kNaN;
  hil.clock.set_advance([&](double t) {
    hil.board->advance_to(t);
    if (std::abs(t - 101.5) < 1e-6) {
      signal_after = 0.0;
      for (int ch = 0; ch < 4; ++ch) signal_after = std::max(signal_after, std::abs(hil.board->pulse_signal(ch)));
    }
  });
  const ProgramSummary s = hil.run(o);
  ASSERT_EQ(s.watchdog_trips.size(), 1u);
  // The last fresh command at 99.95 s; 3 periods later (0.15 s) the watchdog acts.
  EXPECT_NEAR(s.watchdog_trips[0], 99.95 + 0.2, 1e-6);
  EXPECT_EQ(signal_after, 0.0);  // the board's outputs had slewed to neutral well before 101.5 s
}

TEST(VehicleProgram, AReplayOfTheRawInputGivesTheSameLog) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mvp_replay_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Hil hil("  faults:\n    corrupt: [{from_s: 20.0, to_s: 30.0, every_s: 0.5}]\n");
  {
    CycleLogger log((dir / "run").string(), hil.vehicle, hil.program->helm_state_names(), hil.program->owner_names(),
                    true, false, 64e6);
    hil.program->set_logger(&log);
    ProgramOptions o;
    o.duration_s = 60.0;
    o.requests = {{5.0, "survey"}};
    hil.run(o);
  }
  const std::vector<RawRecord> records = read_raw_log((dir / "run" / "raw.bin").string());
  ASSERT_GT(records.size(), 1000u);
  auto replay = [&](const std::string& name) {
    LockstepClock clock;
    VehicleProgram program(hil.mission, hil.vehicle, hil.links, nullptr, nullptr, clock);
    CycleLogger log((dir / name).string(), hil.vehicle, program.helm_state_names(), program.owner_names(), true, false, 64e6);
    program.set_logger(&log);
    program.set_replay(&records);
    return program.run(ProgramOptions{});
  };
  const ProgramSummary a = replay("replay1");
  const ProgramSummary b = replay("replay2");
  auto text = [&](const std::string& name) {
    std::ifstream in(dir / name / "log.csv");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string original = text("run");
  ASSERT_GT(original.size(), 100000u);
  // The first line that differs, with its header, so a failure says which column.
  auto first_difference = [&](const std::string& other) -> std::string {
    std::istringstream a(original), b(other);
    std::string la, lb, header;
    for (int n = 0; std::getline(a, la); ++n) {
      if (n == 0) header = la;
      if (!std::getline(b, lb)) return "replay ends at line " + std::to_string(n);
      if (la != lb) return "line " + std::to_string(n) + "\n" + header + "\n" + la + "\n" + lb;
    }
    return std::getline(b, lb) ? "replay is longer" : "";
  };
  EXPECT_EQ(first_difference(text("replay1")), "");
  EXPECT_EQ(first_difference(text("replay2")), "");
  EXPECT_EQ(a.link.bad_checksum, b.link.bad_checksum);
  EXPECT_GT(a.link.bad_checksum, 0);
  fs::remove_all(dir);
}

TEST(MotorLink, ADeviceErrorIsALossAtOnceAndTheDeviceIsReopenedLater) {
  const Vehicle v = load_vehicle(kDir + "/vehicle.yaml");
  LinksConfig links = default_links(v);
  int opens = 0;
  // A device that can be reopened (a serial port that comes back): each open gives a fresh pair.
  std::unique_ptr<FdLink> peer;
  FdLink reopenable([&]() -> int {
    auto [h, d] = socket_link_pair();
    peer = std::move(d);
    ++opens;
    return ::dup(h->fd());
  }, "test device");
  MotorLink motor(v, links.motor, &reopenable);
  char out[96];
  const std::size_t n = mcu::write_mulr(16.0, 1.0, 16.0, out, sizeof(out));
  ASSERT_TRUE(peer->write_all(out, n));
  motor.poll(0.0);
  EXPECT_EQ(motor.state(), LinkState::up);
  peer.reset();  // the board's USB cable pulled: the host reads end-of-file
  motor.poll(0.05);
  EXPECT_TRUE(motor.failed_in_poll());
  EXPECT_EQ(motor.state(), LinkState::lost);  // at once, not after the timeout
  EXPECT_TRUE(motor.became_lost());
  EXPECT_FALSE(motor.send_zero_thrust());     // nothing can go out
  EXPECT_GT(motor.tx_failures(), 0);
  motor.poll(0.5);                             // before reconnect_interval_s: no retry
  EXPECT_EQ(opens, 1);
  motor.poll(1.1);                             // after it: reopened
  EXPECT_EQ(opens, 2);
  EXPECT_EQ(motor.reopens(), 1);
  ASSERT_TRUE(peer->write_all(out, n));
  motor.poll(1.15);
  EXPECT_EQ(motor.state(), LinkState::up);
  EXPECT_TRUE(motor.became_up());
}

TEST(Links, TheLoaderIsStrictAndNamesTheField) {
  const Vehicle v = load_vehicle(kDir + "/vehicle.yaml");
  auto error = [&](const std::string& yaml) -> std::string {
    try {
      load_links_from_string(yaml, v, "links");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error("motor_controller: {transport: usb}\n").find("motor_controller.transport = usb"), std::string::npos);
  EXPECT_NE(error("motor_controller: {transport: serial}\n").find("motor_controller.device = (missing)"), std::string::npos);
  EXPECT_NE(error("clock: lockstep\nmotor_controller: {transport: tcp, host: h, port: 5}\n").find("clock = lockstep"), std::string::npos);
  EXPECT_NE(error("colck: wall\n").find("colck"), std::string::npos);
  const std::string map = "motor_controller:\n  transport: simulated\n  thrusters:\n"
                          "    - {thruster: heave_bow, channel: 0}\n    - {thruster: sway_bow, channel: 0}\n";
  const std::string e = error(map);
  EXPECT_NE(e.find("channel already used"), std::string::npos) << e;
  EXPECT_NE(e.find("stern_port mapped 0 times"), std::string::npos) << e;
  EXPECT_NE(error("motor_controller:\n  transport: simulated\n  thrusters:\n    - {thruster: nope, channel: 1}\n")
                .find("thrusters[0].thruster = nope"), std::string::npos);
  EXPECT_NE(error("motor_controller:\n  transport: serial\n  device: /dev/x\n  faults: {board_resets: [1]}\n")
                .find("faults are injected by the simulated board only"), std::string::npos);
  EXPECT_NE(error("watchdog_cycles: 1e308\n").find("watchdog_cycles = 1e+308"), std::string::npos);
  const std::string stuck = error("motor_controller:\n  faults: {stuck_channels: [{channel: 2, from_s: 1, signal: 1.5}]}\n");
  EXPECT_NE(stuck.find("stuck_channels[0].signal = 1.5: must be in [-1, 1]"), std::string::npos) << stuck;
  // The example files load.
  EXPECT_EQ(load_links(kDir + "/links.yaml", v).motor.thrusters[3].direction, -1.0);
  EXPECT_EQ(load_links(kDir + "/links_simulated.yaml", v).clock, "lockstep");
  // The default map: thrusters on 0 … 3 in the vehicle's order, the two servos on 4 and 5.
  const LinksConfig d = default_links(v);
  ASSERT_EQ(d.motor.thrusters.size(), 4u);
  ASSERT_EQ(d.motor.servos.size(), 2u);
  EXPECT_EQ(d.motor.servos[0].channel, 4);
  EXPECT_EQ(d.motor.servos[1].thruster, "stern_starboard");
}

TEST(Links, ASerialDeviceThatIsNotThereIsAnIoErrorNamingIt) {
  try {
    open_serial("/dev/mvp-no-such-device", 115200);
    FAIL() << "opened a device that does not exist";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("serial /dev/mvp-no-such-device @115200"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_serial("/dev/null", 12345), InputError);
}

/// The policy of the calling thread (SCHED_OTHER, SCHED_FIFO, ...).
int thread_policy() {
  int policy = -1;
  sched_param p{};
  ::pthread_getschedparam(::pthread_self(), &policy, &p);
  return policy;
}

TEST(Clock, AHelperThreadOfARealTimeLoopDropsToNormalPriority) {
  // A thread made SCHED_FIFO (as mvp-vehicle --realtime makes its loop) starts a helper, which
  // inherits the policy until run_at_normal_priority() drops it.
  int inherited = -1, after = -1;
  bool permitted = true;
  std::thread loop([&] {
    sched_param p{};
    p.sched_priority = 1;
    if (::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &p) != 0) {
      permitted = false;
      return;
    }
    std::thread helper([&] {
      inherited = thread_policy();
      EXPECT_TRUE(run_at_normal_priority());
      after = thread_policy();
    });
    helper.join();
  });
  loop.join();
  if (!permitted) GTEST_SKIP() << "SCHED_FIFO not permitted here (needs CAP_SYS_NICE or an rtprio limit)";
  EXPECT_EQ(inherited, SCHED_FIFO);
  EXPECT_EQ(after, SCHED_OTHER);
}

}  // namespace
}  // namespace mvp
