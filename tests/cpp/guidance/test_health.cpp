// The vehicle-health watchdog: each check trips at its threshold and not before, with its reason;
// the stall timer restarts when the vehicle moves; the corridor judges the estimate with its margin;
// disabled without a fail state.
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

// The corridor: |cross-track| + k·σ beyond the half-width for the dwell time trips; back inside or
// off the line (NaN) restarts the clock; off (inf, the default) it never trips.
TEST(HealthWatchdog, CrossTrackCorridorTripsAfterItsTimeWithTheNavigationMargin) {
  HealthConfig c = config();
  EXPECT_EQ(c.max_cross_track_m, kInf);
  c.max_cross_track_m = 4.0;
  c.cross_track_for_s = 5.0;
  c.cross_track_sigma = 2.0;
  HealthWatchdog w(c);
  HealthInput in;
  in.has_progress = true;
  in.position_std_m = 0.4;
  auto at = [&](double t, double e) {
    in.time_s = t;
    in.state[index(Dof::x)] = t;  // moving along: no stall
    in.cross_track_m = e;
    return w.check(in);
  };
  EXPECT_EQ(at(0.0, 3.1), nullptr);     // 3.1 + 0.8 = 3.9: inside
  EXPECT_EQ(at(1.0, -3.3), nullptr);    // 3.3 + 0.8 = 4.1: outside from 1 s
  EXPECT_EQ(at(5.95, -3.3), nullptr);
  EXPECT_STREQ(at(6.0, -3.3), "cross-track corridor");
  w.reset();
  EXPECT_EQ(at(10.0, 3.5), nullptr);    // outside from 10 s ...
  EXPECT_EQ(at(12.0, kNaN), nullptr);   // ... off the line (a turn): not judged, clock restarts
  EXPECT_EQ(at(13.0, 3.5), nullptr);
  EXPECT_EQ(at(17.95, 3.5), nullptr);
  EXPECT_STREQ(at(18.0, 3.5), "cross-track corridor");
  w.reset();
  in.position_std_m = kNaN;             // a poisoned filter is the navigation check's to report
  EXPECT_STREQ(at(20.0, 3.5), "navigation uncertainty");

  HealthConfig off = config();          // no corridor: 40 m off for a minute is not its business
  HealthWatchdog quiet(off);
  for (double t = 0.0; t < 60.0; t += 1.0) {
    in.time_s = t;
    in.state[index(Dof::x)] = t;
    in.position_std_m = 0.4;
    in.cross_track_m = 40.0;
    ASSERT_EQ(quiet.check(in), nullptr) << t;
  }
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
