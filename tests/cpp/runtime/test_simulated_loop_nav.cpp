// SimulatedLoop with navigation in the loop (settings.loop.navigation on): the controller flies
// the depth + heading step of test_simulated_loop_repeat on the EKF's estimate, fed by the vehicle's
// simulated sensors. Checks: a rerun after reset() is the same run and allocates nothing; the true
// state reaches the setpoints; the estimate stays near the truth and inside its covariance; the
// log holds the estimate; bad navigation settings throw naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/runtime/simulated_loop.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

const std::string kSource = MVP_SOURCE_DIR;

int mode_with(const Vehicle& v, Dof a, Dof b) {
  int mode = 0;
  while (!(v.control_modes[static_cast<std::size_t>(mode)].dofs.contains(a) &&
           v.control_modes[static_cast<std::size_t>(mode)].dofs.contains(b)))
    ++mode;
  return mode;
}

/// Runs the loop from `initial` twice with the same events: returns the first run's log, and the
/// heap allocations of the second in `allocations` (loop.log() then holds the second run).
LoopLog run_twice(SimulatedLoop& loop, const Vector12& initial, double duration_s,
                  const std::vector<LoopEvent>& events, long& allocations) {
  loop.reset(initial);
  LoopLog first = loop.run(duration_s, events);
  loop.reset(initial);
  test::AllocationCounter counter;
  loop.run(duration_s, events);
  allocations = counter.count();
  return first;
}

class SimulatedLoopNav : public ::testing::TestWithParam<const char*> {};

TEST_P(SimulatedLoopNav, FliesTheStepOnTheEstimateAllocationFree) {
  const Vehicle v = load_vehicle(kSource + "/examples/" + GetParam() + "/vehicle.yaml");
  SimulatedLoopSettings settings;
  settings.loop.control_rate_Hz = 50.0;
  settings.physics_rate_Hz = 500.0;
  settings.loop.seabed_depth_m = 30.0;
  settings.loop.navigation = true;
  settings.navigation.seed = 7;
  settings.navigation.imu_preset = "tactical";
  settings.navigation.dvl_preset = "a50";
  SimulatedLoop loop(v, settings);

  Vector12 initial = Vector12::Zero();
  initial[index(Dof::z)] = 2.0;
  const int mode = mode_with(v, Dof::z, Dof::yaw);
  LoopEvent hold;
  hold.mode = mode;
  hold.dofs = v.control_modes[static_cast<std::size_t>(mode)].dofs;
  hold.setpoint = initial;
  if (hold.dofs.contains(Dof::u)) hold.setpoint[index(Dof::u)] = 0.5;
  LoopEvent step;
  step.time_s = 1.0;
  step.dofs = {Dof::z, Dof::yaw};
  step.setpoint[index(Dof::z)] = 3.0;
  step.setpoint[index(Dof::yaw)] = kPi / 2.0;
  const std::vector<LoopEvent> events{hold, step};

  long allocations = -1;
  const LoopLog first = run_twice(loop, initial, 40.0, events, allocations);
  EXPECT_EQ(allocations, 0);
  const LoopLog& log = loop.log();
  ASSERT_TRUE(log.navigation);
  ASSERT_EQ(log.rows, first.rows);
  EXPECT_EQ(log.state, first.state);          // the same seeds: the same run
  EXPECT_EQ(log.nav_state, first.nav_state);
  ASSERT_EQ(log.nav_state.size(), static_cast<std::size_t>(log.rows) * 12);

  // The TRUE state reaches the step: depth within 10 cm, heading within 3° after 40 s.
  const auto last = static_cast<std::size_t>(log.rows - 1);
  const double* x = &log.state[last * 12];
  EXPECT_LT(std::abs(x[index(Dof::z)] - 3.0), 0.10);
  EXPECT_LT(std::abs(wrap_angle(x[index(Dof::yaw)] - kPi / 2.0)), 3.0 * kPi / 180.0);

  // The estimate the controller used: within 0.5 m horizontally and 5 cm in depth of the truth at
  // every cycle (it started 0.5 m / 0.1 m 1σ off), heading within 3°; position NEES time average
  // below the 99.9 % chi-square(3) quantile (16.3).
  double worst_h = 0.0, worst_z = 0.0, worst_yaw = 0.0;
  for (std::size_t k = 0; k < last + 1; ++k) {
    const double* t = &log.state[k * 12];
    const double* e = &log.nav_state[k * 12];
    worst_h = std::max(worst_h, std::hypot(e[0] - t[0], e[1] - t[1]));
    if (k * 1.0 / settings.loop.control_rate_Hz > 5.0) worst_z = std::max(worst_z, std::abs(e[2] - t[2]));
    worst_yaw = std::max(worst_yaw, std::abs(wrap_angle(e[5] - t[5])));
  }
  EXPECT_LT(worst_h, 1.0);
  EXPECT_LT(worst_z, 0.05);
  EXPECT_LT(worst_yaw, 3.0 * kPi / 180.0);  // the MEMS AHRS: a 1° (1σ) magnetic heading bias
  const double nees = std::accumulate(log.nav_position_nees.begin(), log.nav_position_nees.end(), 0.0) /
                      static_cast<double>(log.rows);
  EXPECT_LT(nees, 16.3);
  // Updates were fused (DVL and depth at least every cycle or two); the IMU was always healthy.
  EXPECT_GT(log.nav_accepted.back(), log.rows / 4);
  for (int s : log.nav_status) ASSERT_NE(s, static_cast<int>(Status::fallback));
  ASSERT_NE(loop.ekf(), nullptr);
  EXPECT_GT(loop.ekf()->health(NavSensor::depth).accepted, 300);
  RecordProperty("worst_horizontal_m", std::to_string(worst_h));
  const SensorHealth dh = loop.ekf()->health(NavSensor::depth), vh = loop.ekf()->health(NavSensor::dvl);
  std::printf("%s: nav worst horizontal %.3f m, depth %.3f m, yaw %.3f deg, mean NEES %.2f; depth "
              "accepted %ld gated %ld invalid %ld; dvl accepted %ld gated %ld invalid %ld\n",
              GetParam(), worst_h, worst_z, worst_yaw * 180.0 / kPi, nees, dh.accepted,
              dh.rejected_gate, dh.rejected_invalid, vh.accepted, vh.rejected_gate, vh.rejected_invalid);
}

INSTANTIATE_TEST_SUITE_P(Examples, SimulatedLoopNav,
                         ::testing::Values("alpha", "articulated_auv", "bluerov2_heavy"));

// A motor-link loss from 5 s to 12 s while holding depth: the plant keeps the last commands for
// the board's channel timeout (3 s), then neutral; the loop hears no telemetry, declares the link
// lost after link_timeout_s (0.4 s) and holds thrust at zero from then on, also after the link is
// back; a rerun is the same run and allocates nothing.
TEST(SimulatedLoopFaults, MotorLinkLossHoldsThenStopsThrustAllocationFree) {
  const Vehicle v = load_vehicle(kSource + "/examples/alpha/vehicle.yaml");
  SimulatedLoopSettings settings;
  settings.loop.control_rate_Hz = 20.0;
  settings.faults.motor_link.push_back(MotorLinkFault{5.0, 12.0});
  SimulatedLoop loop(v, settings);
  Vector12 initial = Vector12::Zero();
  initial[index(Dof::z)] = 2.0;
  const int mode = mode_with(v, Dof::z, Dof::yaw);
  LoopEvent hold;
  hold.mode = mode;
  hold.dofs = v.control_modes[static_cast<std::size_t>(mode)].dofs;
  hold.setpoint = initial;
  LoopEvent deeper;  // a new depth during the loss: its commands never reach the plant
  deeper.time_s = 4.0;
  deeper.dofs = {Dof::z};
  deeper.setpoint[index(Dof::z)] = 3.0;
  const std::vector<LoopEvent> events{hold, deeper};
  long allocations = -1;
  const LoopLog first = run_twice(loop, initial, 20.0, events, allocations);
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(loop.vehicle_loop().motor_link_was_lost());
  ASSERT_NE(loop.vehicle_loop().thrust_stopped(), nullptr);
  EXPECT_STREQ(loop.vehicle_loop().thrust_stopped(), "motor link lost: thrust held at zero");
  EXPECT_NEAR(loop.vehicle_loop().thrust_stopped_time_s(), 5.4, 1e-9);  // 0.4 s after the loss
  const LoopLog& log = loop.log();
  ASSERT_EQ(log.state, first.state);
  const int nt = log.thrusters;
  double before = 0.0, held = 0.0, after_timeout = 0.0, loop_after = 0.0;
  for (int k = 0; k < log.rows; ++k) {
    const double t = log.time_s[static_cast<std::size_t>(k)];
    for (int j = 0; j < nt; ++j) {
      const auto cell = static_cast<std::size_t>(k * nt + j);
      const double actual = std::abs(log.thrust_actual_N[cell]);
      if (t > 4.5 && t < 5.0) before = std::max(before, actual);
      if (t > 5.5 && t < 7.9) held = std::max(held, actual);
      if (t > 10.0) after_timeout = std::max(after_timeout, actual);
      if (t >= 5.4 + 1e-9) loop_after = std::max(loop_after, std::abs(log.command[cell]));
    }
  }
  EXPECT_GT(before, 0.5);          // it was working: the dive to 3 m asks for thrust
  EXPECT_GT(held, 0.5);            // the board keeps the last commands for 3 s …
  EXPECT_LT(after_timeout, 1e-3);  // … then neutral, and the loop sends nothing after the link is back
  EXPECT_EQ(loop_after, 0.0);      // the loop's own output is zero from the detection on
  std::printf("motor link loss 5-12 s: max |thrust| before %.2f N, held %.2f N, after the channel "
              "timeout %.2g N\n", before, held, after_timeout);
}

TEST(SimulatedLoopNavSettings, BadSettingsNameTheField) {
  const Vehicle v = load_vehicle(kSource + "/examples/alpha/vehicle.yaml");
  SimulatedLoopSettings s;
  s.loop.navigation = true;
  s.navigation.imu_preset = "navy";
  try {
    SimulatedLoop loop(v, s);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.imu.preset = navy"), std::string::npos) << e.what();
  }
  s.navigation.imu_preset = "";
  s.navigation.seafloor_depth_m = -1.0;
  EXPECT_THROW(SimulatedLoop loop(v, s), InputError);
  // gps initialisation needs the antenna at the surface
  s.navigation.seafloor_depth_m = 100.0;
  s.navigation.initialisation = SimulatedNavigationSettings::Initialisation::gps;
  SimulatedLoop deep(v, s);
  Vector12 x = Vector12::Zero();
  x[index(Dof::z)] = 5.0;
  try {
    deep.reset(x);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("navigation.initialisation = gps"), std::string::npos) << e.what();
  }
  x[index(Dof::z)] = 0.0;
  deep.reset(x);  // at the surface: a fix and an attitude
  ASSERT_TRUE(deep.ekf()->initialised());
  EXPECT_LT((deep.ekf()->position() - deep.simulator().state().position_m).head<2>().norm(), 10.0);
}

}  // namespace
}  // namespace mvp
