// The vehicle-health watchdog: each check trips at its threshold and not before, with its reason;
// the stall timer restarts when the vehicle moves; disabled without a fail state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mvp/guidance/health.hpp"

namespace mvp {
namespace {

HealthConfig config() {
  HealthConfig c;
  c.fail_state = "surface";
  c.max_depth_m = 50.0;
  return c;
}

TEST(HealthWatchdog, AttitudeTripsAfterItsTime) {
  HealthWatchdog w(config());
  HealthInput in;
  in.state[index(Dof::roll)] = 31.0 * kPi / 180.0;
  for (double t = 0.0; t < 1.99; t += 0.05) {
    in.time_s = t;
    ASSERT_EQ(w.check(in), nullptr) << t;
  }
  in.time_s = 2.0;
  ASSERT_NE(w.check(in), nullptr);
  EXPECT_STREQ(w.check(in), "attitude envelope");
  // Back inside resets the timer.
  in.state[index(Dof::roll)] = 0.0;
  in.time_s = 2.1;
  EXPECT_EQ(w.check(in), nullptr);
  in.state[index(Dof::pitch)] = -0.6;
  in.time_s = 2.2;
  EXPECT_EQ(w.check(in), nullptr);
  in.time_s = 4.2;
  EXPECT_STREQ(w.check(in), "attitude envelope");
}

TEST(HealthWatchdog, DepthNavigationThrusterAndStall) {
  HealthWatchdog w(config());
  HealthInput in;
  in.state[index(Dof::z)] = 49.9;
  EXPECT_EQ(w.check(in), nullptr);
  in.state[index(Dof::z)] = 50.1;
  EXPECT_STREQ(w.check(in), "depth envelope");
  in.state[index(Dof::z)] = 3.0;
  in.position_std_m = 5.01;
  EXPECT_STREQ(w.check(in), "navigation uncertainty");
  in.position_std_m = kNaN;
  EXPECT_STREQ(w.check(in), "navigation uncertainty");
  in.position_std_m = 1.0;
  in.thruster_failed = true;
  EXPECT_STREQ(w.check(in), "thruster failure");
  in.thruster_failed = false;

  // Stall: 0.9 m in 60 s while following a path trips; moving 1 m restarts the clock.
  w.reset();
  in.has_progress = true;
  in.time_s = 0.0;
  EXPECT_EQ(w.check(in), nullptr);
  in.state[index(Dof::x)] = 0.9;
  in.time_s = 59.9;
  EXPECT_EQ(w.check(in), nullptr);
  in.state[index(Dof::x)] = 1.05;  // moved 1.05 m from the anchor: progress
  in.time_s = 60.5;
  EXPECT_EQ(w.check(in), nullptr);
  in.time_s = 120.4;
  EXPECT_EQ(w.check(in), nullptr);
  in.time_s = 120.5;
  EXPECT_STREQ(w.check(in), "progress stall");
  // Without a path (no progress reported) standing still is fine.
  in.has_progress = false;
  in.time_s = 500.0;
  EXPECT_EQ(w.check(in), nullptr);
}

TEST(HealthWatchdog, ThrusterCheckCanBeTurnedOffAndIsOffWithoutFailState) {
  HealthConfig c = config();
  c.thruster_failure = false;
  HealthWatchdog w(c);
  HealthInput in;
  in.thruster_failed = true;
  EXPECT_EQ(w.check(in), nullptr);
  EXPECT_TRUE(w.enabled());
  EXPECT_FALSE(HealthWatchdog(HealthConfig{}).enabled());
}

}  // namespace
}  // namespace mvp
