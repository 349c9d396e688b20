// VehicleLoop is the whole of the vehicle's side of the simulated loop: driven by hand from a
// Simulator (the true state in, the commands out) it flies a mission exactly as SimulatedLoop does,
// bit for bit; its cycle and its fusion allocate nothing; operator requests and the mission's end
// behave as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mvp/config/mission_yaml.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/guidance/mission_helm.hpp"
#include "mvp/runtime/simulated_loop.hpp"
#include "mvp/runtime/vehicle_loop.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

const std::string kSource = MVP_SOURCE_DIR;

TEST(VehicleLoop, DrivenByHandFliesTheMissionAsTheSimulatedLoopDoes) {
  const Mission mission = load_mission(kSource + "/examples/articulated_auv/survey.yaml");
  const Vehicle vehicle = load_mission_vehicle(mission);
  SimulatedLoopSettings s = simulated_loop_settings(mission.simulation);
  s.loop.navigation = false;  // on the true state: the hand-driven loop below needs no sensors
  SimulatedLoop reference(vehicle, s);
  reference.reset(mission.simulation.initial_state);
  reference.set_helm(build_helm(mission, vehicle));
  const double duration_s = 60.0;
  const LoopLog& log = reference.run(duration_s, {});

  Simulator plant(vehicle, reference.simulator().settings());
  VehicleLoop loop(vehicle, s.loop);
  plant.reset(mission.simulation.initial_state);
  loop.reset(mission.simulation.initial_state, plant.state().servo_angles_rad);
  loop.set_helm(build_helm(mission, vehicle));
  const double dt = loop.period_s();
  const int nt = static_cast<int>(vehicle.thrusters.size());
  double worst = 0.0;
  ASSERT_GT(log.rows, 1000);
  for (int k = 0; k < log.rows; ++k) {
    const Vector12 truth = plant.dof_state();
    const CycleOutput& out = loop.step(k * dt, truth);
    plant.set_commands(out.allocation->commands, out.allocation->servo_angles_rad);
    for (int i = 0; i < 12; ++i)
      worst = std::max(worst, std::abs(truth[i] - log.state[static_cast<std::size_t>(k) * 12 + static_cast<std::size_t>(i)]));
    for (int j = 0; j < nt; ++j) {
      const std::size_t c = static_cast<std::size_t>(k) * static_cast<std::size_t>(nt) + static_cast<std::size_t>(j);
      worst = std::max(worst, std::abs(out.allocation->commands[j] - log.command[c]));
      worst = std::max(worst, std::abs(out.allocation->servo_angles_rad[j] - log.servo_rad[c]));
    }
    ASSERT_EQ(out.helm->state, log.helm_state[static_cast<std::size_t>(k)]) << "row " << k;
    plant.step(dt);
  }
  EXPECT_EQ(worst, 0.0);
  // The mission got somewhere: the helm left its first state and the vehicle moved.
  EXPECT_GT(reference.helm()->history().size(), 1u);
}

TEST(VehicleLoop, FuseAndStepAllocateNothing) {
  const Mission mission = load_mission(kSource + "/examples/alpha/survey.yaml");
  const Vehicle vehicle = load_mission_vehicle(mission);
  VehicleLoopSettings s;
  s.navigation = true;
  VehicleLoop loop(vehicle, s);
  loop.set_helm(build_helm(mission, vehicle));
  loop.reset(mission.simulation.initial_state);
  EkfInitialState init;
  init.position_m = mission.simulation.initial_state.head<3>();
  loop.initialise_navigation(init);
  SensorReadings r;
  r.has_imu = r.has_depth = true;
  for (const auto& c : vehicle.sensors)  // at rest, level: f = −g turned into the IMU's frame
    if (c.type == SensorType::imu) r.imu.specific_force_m_s2 = c.mount.orientation.conjugate() * Vector3(0.0, 0.0, -kGravity);
  r.depth.pressure_Pa = 101325.0 + 1025.0 * kGravity * 0.1;
  auto cycle = [&](int k) {
    r.imu.time_s = r.depth.time_s = k * loop.period_s();
    loop.fuse(r);
    return loop.step(k * loop.period_s());
  };
  cycle(1);  // the helm starts (its first step) outside the counted region
  long allocations = 0;
  double commands = 0.0;
  {
    test::AllocationCounter counter;
    for (int k = 2; k < 400; ++k) commands += cycle(k).allocation->commands.cwiseAbs().sum();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(commands));
  EXPECT_GT(loop.navigation_counts().accepted, 300);
  EXPECT_EQ(loop.navigation_counts().imu_samples, 399);
}

TEST(VehicleLoop, RequestsAndMissionEnd) {
  const Mission mission = load_mission(kSource + "/examples/alpha/survey.yaml");
  const Vehicle vehicle = load_mission_vehicle(mission);
  VehicleLoop loop(vehicle);
  loop.reset(mission.simulation.initial_state);
  const TransitionResult none = loop.request("survey");
  EXPECT_FALSE(none.accepted);
  EXPECT_EQ(none.reason, "no helm");
  EXPECT_FALSE(loop.mission_complete(1e9));  // no helm, no end

  loop.set_helm(build_helm(mission, vehicle));
  EXPECT_THROW(loop.set_mission_end("nowhere", 1.0), InputError);
  EXPECT_THROW(loop.set_mission_end("survey", -1.0), InputError);
  loop.set_mission_end("survey", 5.0);
  loop.step(0.0, mission.simulation.initial_state);
  EXPECT_EQ(loop.helm()->state_name(), "gps_fix");
  EXPECT_FALSE(loop.mission_complete(100.0));  // not in the end state
  EXPECT_TRUE(loop.request("survey").accepted);
  loop.step(0.05, mission.simulation.initial_state);
  EXPECT_EQ(loop.helm()->state_name(), "survey");
  EXPECT_FALSE(loop.mission_complete(0.05 + 4.9));
  EXPECT_TRUE(loop.mission_complete(0.05 + 5.0));

  // An out-of-range mode in an event is ignored (the schedule is checked at setup by check_events).
  LoopEvent bad;
  bad.mode = 99;
  const int mode = loop.controller().mode_index();
  loop.apply(bad);
  EXPECT_EQ(loop.controller().mode_index(), mode);
  EXPECT_THROW(check_events(vehicle, {bad}), InputError);
}

TEST(VehicleLoop, AThrusterStuckAtAnOldCommandIsDeclaredFailedButOneSlewingDownIsNot) {
  const Vehicle vehicle = load_vehicle(kSource + "/examples/alpha/vehicle.yaml");
  VehicleLoop loop(vehicle);  // 20 Hz; fault time 0.5 s, runaway ratio 1.5, min force 1 N
  const VehicleLoopSettings& ls = loop.settings();
  Vector12 state = Vector12::Zero();
  state[index(Dof::z)] = 2.0;
  LoopEvent dive;  // hold 3 m while at 2 m: the heave thrusters push hard
  dive.mode = 0;
  dive.dofs = vehicle.control_modes[0].dofs;
  dive.setpoint = state;
  dive.setpoint[index(Dof::z)] = 3.0;
  LoopEvent there = dive;  // then the vehicle is where it should be: the asks fall
  there.setpoint[index(Dof::z)] = 2.0;
  const double dt = loop.period_s();
  int k = 0;
  // Flies 1 s of the dive with healthy telemetry, then switches to `there`; returns the strongest
  // thruster and its ask then.
  auto dive_then_arrive = [&](int& strongest, double& ask) {
    loop.reset(state);
    loop.apply(dive);
    for (int i = 0; i < 20; ++i, ++k) {
      const CycleOutput& out = loop.step(k * dt, state);
      out.allocation->forces_N.cwiseAbs().maxCoeff(&strongest);
      ask = out.allocation->forces_N[strongest];
      loop.report_thrust(out.allocation->forces_N, (k + 1) * dt);
    }
    loop.apply(there);
  };
  int strongest = -1;
  double big = 0.0;
  dive_then_arrive(strongest, big);
  ASSERT_GE(std::abs(big), 10.0);
  // A healthy but slow thruster slewing down from the big ask over 0.8 s (longer than the fault
  // time: a check without memory of the ask would flag it) is never suspected.
  double smallest_ask = kInf;
  for (int i = 0; i < 40; ++i, ++k) {
    const CycleOutput& out = loop.step(k * dt, state);
    Eigen::VectorXd telemetry = out.allocation->forces_N;
    const double slewing = std::abs(big) * std::max(0.0, 1.0 - (i + 1) * dt / 0.8);
    smallest_ask = std::min(smallest_ask, std::abs(telemetry[strongest]));
    telemetry[strongest] = std::copysign(std::max(std::abs(telemetry[strongest]), slewing), big);
    loop.report_thrust(telemetry, (k + 1) * dt);
  }
  EXPECT_TRUE(loop.thruster_failures().empty());
  // The asks did fall far enough for a stuck thruster to stand out.
  ASSERT_LT(ls.thruster_runaway_ratio * smallest_ask + ls.thruster_fault_min_force_N, std::abs(big));
  // The same thruster stuck at the big ask: the remembered ask decays from |big| with τ = 0.5 s
  // until the thruster gives more than 1.5 times it plus 1 N, at t* = 0.5 ln(1.5 |big| / (|big| − 1))
  // (while the asks stay below it), and 0.5 s later the thruster is declared failed.
  dive_then_arrive(strongest, big);
  const double stuck_from = k * dt;
  double declared = -1.0;
  for (int i = 0; i < 80 && declared < 0.0; ++i, ++k) {
    const CycleOutput& out = loop.step(k * dt, state);
    Eigen::VectorXd telemetry = out.allocation->forces_N;
    telemetry[strongest] = big;
    loop.report_thrust(telemetry, (k + 1) * dt);
    if (!loop.thruster_failures().empty()) declared = (k + 1) * dt;
  }
  ASSERT_EQ(loop.thruster_failures().size(), 1u);
  EXPECT_EQ(loop.thruster_failures()[0].thruster, strongest);
  EXPECT_TRUE(loop.thruster_failures()[0].runaway);
  EXPECT_FALSE(loop.thruster_failures()[0].reported);
  const double t_star = ls.thruster_fault_s *
      std::log(ls.thruster_runaway_ratio * std::abs(big) / (std::abs(big) - ls.thruster_fault_min_force_N));
  EXPECT_GE(declared - stuck_from, t_star + ls.thruster_fault_s - 1e-9);
  EXPECT_LE(declared - stuck_from, t_star + ls.thruster_fault_s + 2 * dt);
  EXPECT_TRUE(loop.allocator().failed(strongest));
  // And a runaway ratio below 1 is refused, naming the field.
  VehicleLoopSettings bad;
  bad.thruster_runaway_ratio = 0.5;
  try {
    VehicleLoop refused(vehicle, bad);
    FAIL() << "accepted a runaway ratio of 0.5";
  } catch (const InputError& e) {
    EXPECT_EQ(e.issue().path, "thruster_runaway_ratio");
  }
}

TEST(VehicleLoop, ThrusterTelemetryDeclaresAFailureAfterItsTimeAndTheAllocatorDropsIt) {
  const Vehicle vehicle = load_vehicle(kSource + "/examples/alpha/vehicle.yaml");
  VehicleLoop loop(vehicle);  // 20 Hz, fault time 0.5 s
  Vector12 state = Vector12::Zero();
  state[index(Dof::z)] = 2.0;
  loop.reset(state);
  LoopEvent hold;  // hold 3 m while at 2 m: the heave thrusters push down
  hold.mode = 0;
  hold.dofs = vehicle.control_modes[0].dofs;
  hold.setpoint = state;
  hold.setpoint[index(Dof::z)] = 3.0;
  loop.apply(hold);
  const double dt = loop.period_s();
  int strongest = -1;
  int k = 0;
  for (; k < 40; ++k) {  // 2 s healthy: the telemetry gives what was asked
    const CycleOutput& out = loop.step(k * dt, state);
    out.allocation->forces_N.cwiseAbs().maxCoeff(&strongest);
    loop.report_thrust(out.allocation->forces_N, (k + 1) * dt);
  }
  ASSERT_TRUE(loop.thruster_failures().empty());
  ASSERT_GE(std::abs(loop.output().allocation->forces_N[strongest]), 1.0);
  // From now on the strongest thruster gives nothing.
  const double failed_at = (k + 1) * dt;
  double declared = -1.0;
  for (; k < 80 && declared < 0.0; ++k) {
    const CycleOutput& out = loop.step(k * dt, state);
    Eigen::VectorXd telemetry = out.allocation->forces_N;
    telemetry[strongest] = 0.0;
    loop.report_thrust(telemetry, (k + 1) * dt);
    if (!loop.thruster_failures().empty()) declared = (k + 1) * dt;
  }
  ASSERT_EQ(loop.thruster_failures().size(), 1u);
  EXPECT_EQ(loop.thruster_failures()[0].thruster, strongest);
  EXPECT_FALSE(loop.thruster_failures()[0].reported);
  EXPECT_NEAR(declared - failed_at, 0.5, dt + 1e-9);  // after the fault time, within a cycle
  EXPECT_TRUE(loop.allocator().failed(strongest));
  const CycleOutput& after = loop.step(k * dt, state);
  EXPECT_EQ(after.allocation->forces_N[strongest], 0.0);
  // A reported failure of another thruster is taken at once; reset forgets both.
  loop.set_thruster_health((strongest + 1) % 4, false, k * dt);
  EXPECT_EQ(loop.thruster_failures().size(), 2u);
  EXPECT_TRUE(loop.thruster_failures()[1].reported);
  loop.reset(state);
  EXPECT_TRUE(loop.thruster_failures().empty());
  EXPECT_FALSE(loop.allocator().failed(strongest));
}

/// ALPHA's survey, its health block's fail state `surface` and the rest of the block as `health`
/// sets it.
Mission alpha_survey(void (*health)(HealthConfig&)) {
  Mission mission = load_mission(kSource + "/examples/alpha/survey.yaml");
  mission.helm.health.fail_state = "surface";
  if (health) health(mission.helm.health);
  return mission;
}

/// That mission's helm in a VehicleLoop reset to the mission's start.
struct AlphaSurveyLoop {
  explicit AlphaSurveyLoop(void (*health)(HealthConfig&) = nullptr)
      : mission(alpha_survey(health)),
        vehicle(load_mission_vehicle(mission)),
        loop(vehicle),
        state(mission.simulation.initial_state) {
    loop.set_helm(build_helm(mission, vehicle));
    loop.reset(state);
  }
  Mission mission;
  const Vehicle vehicle;
  VehicleLoop loop;
  Vector12 state;
};

TEST(VehicleLoop, WatchdogMovesTheHelmToItsFailStateOnceAllocationFree) {
  AlphaSurveyLoop survey;
  VehicleLoop& loop = survey.loop;
  Vector12& state = survey.state;
  const double dt = loop.period_s();
  loop.step(0.0, state);  // the helm starts
  ASSERT_EQ(loop.helm()->state_name(), "gps_fix");
  state[index(Dof::roll)] = 40.0 * kPi / 180.0;  // beyond the default 30° envelope
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 1; k <= 60; ++k) loop.step(k * dt, state);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(loop.helm()->state_name(), "surface");
  ASSERT_NE(loop.health_trip(), nullptr);
  EXPECT_STREQ(loop.health_trip(), "attitude envelope");
  EXPECT_NEAR(loop.health_trip_time_s(), 1.0 * dt + 2.0, dt + 1e-9);  // 2 s after it left the envelope
  const HelmTransition& last = loop.helm()->history().back();
  EXPECT_EQ(last.cause, TransitionCause::watchdog);
  EXPECT_STREQ(last.reason, "attitude envelope");
}

// The corridor judges the cross-track error the path behavior computes on the state the loop is
// given (the estimate on a vehicle): 5 m off the first leg of ALPHA's lawnmower for 5 s, with a
// 4 m corridor, sends the helm to its fail state with the check's reason, allocation-free.
TEST(VehicleLoop, CrossTrackCorridorTripsOnTheLoopsStateAllocationFree) {
  AlphaSurveyLoop survey([](HealthConfig& h) {
    h.max_cross_track_m = 4.0;
    h.cross_track_for_s = 5.0;
  });
  VehicleLoop& loop = survey.loop;
  Vector12& state = survey.state;
  const double dt = loop.period_s();
  loop.step(0.0, state);  // the helm starts in gps_fix
  ASSERT_TRUE(loop.request("survey").accepted);
  loop.step(dt, state);   // enters survey: the first leg runs from here (0, 0) north to (40, 0)
  ASSERT_EQ(loop.helm()->state_name(), "survey");
  state[index(Dof::y)] = 5.0;  // 5 m east of the leg (starboard), moving north at 0.5 m/s
  long allocations = 0;
  double tripped_at = kNaN;
  {
    test::AllocationCounter counter;
    for (int k = 2; k <= 2 + static_cast<int>(7.0 / dt); ++k) {
      state[index(Dof::x)] = 20.0 + 0.5 * k * dt;
      loop.step(k * dt, state);
      if (std::isnan(tripped_at) && loop.health_trip()) tripped_at = k * dt;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  ASSERT_NE(loop.health_trip(), nullptr);
  EXPECT_STREQ(loop.health_trip(), "cross-track corridor");
  // Cycle 2 is the first with the vehicle on the line (the watchdog reads the helm's last output):
  // off the corridor from cycle 3, tripped 5 s later.
  EXPECT_NEAR(tripped_at, 3.0 * dt + 5.0, dt + 1e-9);
  EXPECT_NEAR(loop.health_trip_time_s(), tripped_at, 1e-12);
  EXPECT_EQ(loop.helm()->state_name(), "surface");
  EXPECT_EQ(loop.helm()->history().back().cause, TransitionCause::watchdog);
  EXPECT_STREQ(loop.helm()->history().back().reason, "cross-track corridor");
}

}  // namespace
}  // namespace mvp
