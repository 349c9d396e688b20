// Built-in behaviors, each with numbers: integral LOS over many random seeded paths against a
// kinematic vehicle in a current, adaptive look-ahead, switches, overshoot, timeout, depth along
// segments, smooth references, depth / altitude / surfacing / sensor timeout / teleoperation / hold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mvp/core/rotation.hpp"
#include "mvp/guidance/behaviors.hpp"
#include "mvp/guidance/registry.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

BehaviorInput input(const Vector12& x, double t, double t_state, double dt = 0.05) {
  BehaviorInput in;
  in.state = x;
  in.time_s = t;
  in.state_time_s = t_state;
  in.dt_s = dt;
  return in;
}

using Vector2 = Eigen::Vector2d;

/// A kinematic vehicle: heading and depth follow their setpoints with first-order lags, the surge
/// speed is the setpoint, and a current drifts it (what ILOS's integral must cancel).
struct Kinematic {
  Vector12 x = Vector12::Zero();
  Vector2 current{0.0, 0.0};
  void step(const BehaviorOutput& o, double dt) {
    const double yaw = x[index(Dof::yaw)];
    x[index(Dof::yaw)] = wrap_angle(yaw + dt / 1.0 * wrap_angle(o.setpoint[index(Dof::yaw)] - yaw));
    x[index(Dof::z)] += dt / 2.0 * (o.setpoint[index(Dof::z)] - x[index(Dof::z)]);
    const double u = o.setpoint[index(Dof::u)];
    x[index(Dof::u)] = u;
    x[index(Dof::x)] += dt * (u * std::cos(yaw) + current.x());
    x[index(Dof::y)] += dt * (u * std::sin(yaw) + current.y());
  }
};
PathFollowingBehavior::Settings settings(std::vector<Vector3> wps) {
  PathFollowingBehavior::Settings s;
  s.waypoints = std::move(wps);
  s.surge_speed_m_s = 1.0;
  s.yaw_rate_max_rad_s = 0.3;
  s.surge_accel_max_m_s2 = 10.0;
  // The guidance laws themselves, with plain rate limits (SmoothReference is tested on its own).
  s.yaw_accel_max_rad_s2 = s.depth_accel_max_m_s2 = s.pitch_accel_max_rad_s2 =
      std::numeric_limits<double>::infinity();
  return s;
}

TEST(SmoothReference, GoalStepsGiveContinuousRatesWithinTheirBounds) {
  // Random seeded goal steps and goal-rate steps: the per-cycle increment of the reference never
  // jumps (|Δ² x| ≤ accel_max·dt² with margin for the jerk stage), rate and acceleration stay in
  // their bounds, and the reference settles on the goal without overshoot.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-3.0, 3.0), rate(0.05, 0.5), accel(0.01, 0.2), w(0.3, 3.0);
  const double dt = 0.05;
  for (int c = 0; c < 60; ++c) {
    SmoothReference f;
    f.rate_max = rate(rng);
    f.accel_max = accel(rng);
    f.bandwidth_rad_s = w(rng);
    f.reset(0.0);
    const double goal = step(rng);
    double prev = 0.0, prev_inc = 0.0, worst_jump = 0.0, overshoot = 0.0;
    const int n = static_cast<int>((std::abs(goal) / f.rate_max + 2.0 * f.rate_max / f.accel_max +
                                    30.0 / f.bandwidth_rad_s) / dt);
    for (int k = 0; k < n; ++k) {
      const double x = f.update(goal, 0.0, dt);
      const double inc = x - prev;
      worst_jump = std::max(worst_jump, std::abs(inc - prev_inc));
      overshoot = std::max(overshoot, goal > 0 ? x - goal : goal - x);
      EXPECT_LE(std::abs(f.rate), f.rate_max + 1e-12);
      EXPECT_LE(std::abs(f.accel), f.accel_max + 1e-12);
      prev = x;
      prev_inc = inc;
    }
    EXPECT_LE(worst_jump, f.accel_max * dt * dt + 1e-12) << c;
    EXPECT_LE(overshoot, 1e-3 * std::abs(goal) + 1e-9) << c;
    EXPECT_NEAR(f.value, goal, 2e-3 * std::abs(goal) + 1e-6) << c;
  }
  // A plain rate limit (the old RateLimited) jumps by rate·dt in the first cycle: what made the spikes.
  RateLimited plain;
  plain.rate = 0.3;
  EXPECT_NEAR(plain.update(1.0, dt) - 0.0, 0.3 * dt, 1e-15);
  SmoothReference smooth;
  smooth.rate_max = 0.3;
  smooth.accel_max = 0.05;
  smooth.reset(0.0);
  EXPECT_LT(smooth.update(1.0, 0.0, dt), 0.05 * dt * dt + 1e-15);
  // A goal moving at a constant rate (a depth ramp along a leg) is followed without lag.
  SmoothReference ramp;
  ramp.rate_max = 0.3;
  ramp.accel_max = 0.05;
  ramp.reset(2.0, 0.02);
  double g = 2.0;
  for (int k = 0; k < 2000; ++k) ramp.update(g += 0.02 * dt, 0.02, dt);
  EXPECT_NEAR(ramp.value, g, 0.02 * dt + 1e-9);  // within one cycle of the moving goal
  EXPECT_NEAR(ramp.rate, 0.02, 1e-9);
  // Angles wrap: from 3 rad to −3 rad goes the short way, through ±π.
  SmoothReference yaw;
  yaw.angle = true;
  yaw.rate_max = 0.3;
  yaw.accel_max = 0.1;
  yaw.reset(3.0);
  for (int k = 0; k < 2000; ++k) yaw.update(-3.0, 0.0, dt);
  EXPECT_NEAR(yaw.value, -3.0, 1e-6);
}

TEST(PathFollowing, IntegralLosCancelsACurrentOverRandomPaths) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> leg(-100.0, 100.0), depth(1.0, 10.0), cur(-0.15, 0.15);
  for (int seed = 0; seed < 40; ++seed) {
    std::vector<Vector3> wps;
    Vector3 p(0, 0, 2);
    for (int k = 0; k < 4; ++k) {
      Vector3 step(leg(rng), leg(rng), 0.0);
      if (step.head<2>().norm() < 60.0) step.head<2>() *= 60.0 / step.head<2>().norm();
      p += step;
      p.z() = depth(rng);
      wps.push_back(p);
    }
    PathFollowingBehavior path("path", settings(wps));
    Kinematic v;
    v.x[index(Dof::z)] = 2.0;
    v.current = {cur(rng), cur(rng)};
    const double dt = 0.05;
    path.activate(input(v.x, 0.0, 0.0));
    BehaviorOutput o;
    double t = 0.0, worst_tail = 0.0;
    int last_segment = 0;
    double segment_start = 0.0;
    while (t < 4000.0) {
      o = BehaviorOutput{};
      path.request(input(v.x, t, t), o);
      if (o.status != BehaviorStatus::running) break;
      if (o.progress != last_segment) {
        last_segment = o.progress;
        segment_start = t;
      }
      // Converged part of a leg: 60 s after its start (ILOS's integral settles in a few
      // Δ/(σ·u) = 16 s), while still 15 m away from its end.
      const Vector3 end = path.points()[static_cast<std::size_t>(o.progress) + 1];
      if (t - segment_start > 60.0 && (v.x.head<3>() - end).head<2>().norm() > 15.0) {
        worst_tail = std::max(worst_tail, std::abs(path.cross_track_m()));
      }
      v.step(o, dt);
      t += dt;
    }
    ASSERT_EQ(o.status, BehaviorStatus::done) << "seed " << seed << ": " << o.reason;
    EXPECT_EQ(path.waypoints_reached(), 4) << "seed " << seed;
    EXPECT_EQ(path.waypoints_missed(), 0) << "seed " << seed;
    EXPECT_LT(worst_tail, 0.2) << "seed " << seed << " current " << v.current.transpose();
  }
}

TEST(PathFollowing, PlainLosKeepsAnOffsetInACurrentThatIntegralLosRemoves) {
  auto run = [](double sigma) {
    auto s = settings({Vector3(400, 0, 2)});
    s.integral_gain = sigma;
    s.integral_heading_band_rad = 3.2;  // always integrate: the pure ILOS law
    PathFollowingBehavior path("p", s);
    Kinematic v;
    v.x[index(Dof::z)] = 2.0;
    v.current = {0.0, 0.2};  // a cross current to starboard
    path.activate(input(v.x, 0, 0));
    BehaviorOutput o;
    for (double t = 0; t < 250.0; t += 0.05) {
      o = BehaviorOutput{};
      path.request(input(v.x, t, t), o);
      v.step(o, 0.05);
    }
    return path.cross_track_m();
  };
  const double plain = run(0.0), integral = run(0.5);
  // LOS alone: the current c is balanced when u·e/√(Δ² + e²) = c, i.e. e = Δ(e)·tan(asin(c/u)),
  // with the adaptive Δ(e) = 6·exp(−0.5|e|) + 2 (defaults): a fixed point near 1.1 m.
  double e = 1.0;
  for (int i = 0; i < 100; ++i) e = (6.0 * std::exp(-0.5 * e) + 2.0) * std::tan(std::asin(0.2));
  EXPECT_NEAR(plain, e, 0.02);
  EXPECT_GT(plain, 1.0);
  EXPECT_LT(std::abs(integral), 0.05);
}

TEST(PathFollowing, AdaptiveLookaheadDepthAlongTheSegmentAndPitchAssist) {
  auto s = settings({Vector3(100, 0, 2), Vector3(100, 100, 12)});
  s.from_start = false;
  s.depth_rate_max_m_s = 100.0;
  s.pitch_assist_max_rad = 0.3;
  s.pitch_rate_max_rad_s = 100.0;  // the law itself, not its ramp
  s.lookahead_min_m = 2.0;
  s.lookahead_max_m = 10.0;
  s.lookahead_gamma_per_m = 0.5;
  PathFollowingBehavior path("p", s);
  Vector12 x = Vector12::Zero();
  x[index(Dof::x)] = 100.0;
  x[index(Dof::y)] = 50.0;  // half way along the leg, on the line
  x[index(Dof::z)] = 7.0;
  path.activate(input(x, 0, 0));
  BehaviorOutput o;
  path.request(input(x, 0.05, 0.05), o);
  EXPECT_NEAR(path.lookahead_m(), 10.0, 1e-12);  // e = 0: Δmax
  EXPECT_NEAR(o.setpoint[index(Dof::z)], 7.0, 1e-9);  // half way from 2 to 12 m
  // Look-ahead point: 10 m further, depth 8 m → 1 m deeper over 10 m → nose down atan(0.1).
  EXPECT_NEAR(o.setpoint[index(Dof::pitch)], -std::atan(0.1), 1e-9);
  x[index(Dof::x)] = 104.0;  // 4 m to port of the north-going... east-going leg: e = -(4)·sin(90°)
  path.request(input(x, 0.1, 0.1), (o = BehaviorOutput{}));
  EXPECT_NEAR(path.cross_track_m(), -4.0, 1e-9);
  EXPECT_NEAR(path.lookahead_m(), 8.0 * std::exp(-2.0) + 2.0, 1e-9);
}

TEST(PathFollowing, OvershootTimeoutAndSmoothHeadingAtSwitches) {
  auto s = settings({Vector3(20, 0, 2), Vector3(20, 20, 2)});
  s.acceptance_radius_m = 1.0;
  s.fail_on_overshoot = true;
  PathFollowingBehavior path("p", s);
  Vector12 x = Vector12::Zero();
  path.activate(input(x, 0, 0));
  x[index(Dof::x)] = 21.0;
  x[index(Dof::y)] = -5.0;  // past the end plane of leg 0, 5 m from its end
  BehaviorOutput o;
  path.request(input(x, 1, 1), o);
  EXPECT_EQ(o.status, BehaviorStatus::failed);
  EXPECT_EQ(path.waypoints_missed(), 1);

  s.fail_on_overshoot = false;
  s.timeout_s = 30.0;
  PathFollowingBehavior slow("slow", s);
  x.setZero();
  slow.activate(input(x, 0, 0));
  o = BehaviorOutput{};
  slow.request(input(x, 29.9, 29.9), o);
  EXPECT_EQ(o.status, BehaviorStatus::running);
  slow.request(input(x, 30.1, 30.1), (o = BehaviorOutput{}));
  EXPECT_EQ(o.status, BehaviorStatus::failed);
  EXPECT_STREQ(o.reason, "path timeout");

  // At the 90° corner the heading reference turns at yaw_rate_max_rad_s, not in one step.
  PathFollowingBehavior turn("turn", s);
  x.setZero();
  turn.activate(input(x, 0, 0));
  x[index(Dof::x)] = 19.5;  // inside the acceptance radius of the corner
  x[index(Dof::z)] = 2.0;
  double prev = 0.0, biggest = 0.0;
  for (int k = 0; k < 100; ++k) {
    o = BehaviorOutput{};
    turn.request(input(x, k * 0.05, k * 0.05), o);
    biggest = std::max(biggest, std::abs(wrap_angle(o.setpoint[index(Dof::yaw)] - prev)));
    prev = o.setpoint[index(Dof::yaw)];
  }
  EXPECT_EQ(turn.segment(), 1);
  EXPECT_LE(biggest, 0.3 * 0.05 + 1e-12);
  EXPECT_GT(prev, 1.2);  // it did turn toward the new leg (east, ψ ≈ π/2 − atan(0.5/Δ))
}

// The last waypoint with final_acceptance_sigma: reached only within the radius minus k·σ of the
// estimate (an estimate 3.9 m from it with σ = 0.8 m is not sure to be within 4 m); the turns at
// the others still start at the plain radius; off (0) it is the plain radius everywhere.
TEST(PathFollowing, LastWaypointNeedsTheNavigationMarginOthersTurnAtTheRadius) {
  auto s = settings({Vector3(20, 0, 2), Vector3(20, 20, 2)});
  s.acceptance_radius_m = 4.0;
  s.final_acceptance_sigma = 2.0;
  PathFollowingBehavior path("p", s);
  Vector12 x = Vector12::Zero();
  x[index(Dof::z)] = 2.0;
  path.activate(input(x, 0, 0));
  auto at = [&](double north, double east, double sigma) {
    x[index(Dof::x)] = north;
    x[index(Dof::y)] = east;
    BehaviorInput in = input(x, 1, 1);
    in.position_std_m = sigma;
    BehaviorOutput o;
    path.request(in, o);
    return o;
  };
  at(16.1, 0.0, 0.8);                 // 3.9 m before the corner: the turn starts (plain radius)
  EXPECT_EQ(path.segment(), 1);
  BehaviorOutput o = at(20.0, 16.1, 0.8);   // 3.9 m from the last waypoint, σ 0.8 m: not yet
  EXPECT_EQ(o.status, BehaviorStatus::running);
  EXPECT_EQ(path.waypoints_reached(), 1);
  o = at(20.0, 17.5, 0.8);            // 2.5 m: 2.5 + 1.6 > 4
  EXPECT_EQ(o.status, BehaviorStatus::running);
  o = at(20.0, 17.7, 0.8);            // 2.3 m: 2.3 + 1.6 <= 4
  EXPECT_EQ(o.status, BehaviorStatus::done);
  EXPECT_EQ(path.waypoints_reached(), 2);
  EXPECT_EQ(path.waypoints_missed(), 0);

  s.final_acceptance_sigma = 0.0;     // off: the plain radius, whatever the σ
  PathFollowingBehavior plain("plain", s);
  x.setZero();
  x[index(Dof::z)] = 2.0;
  plain.activate(input(x, 0, 0));
  for (const auto& [north, east] : {std::pair{16.1, 0.0}, std::pair{20.0, 16.1}}) {
    x[index(Dof::x)] = north;
    x[index(Dof::y)] = east;
    BehaviorInput in = input(x, 1, 1);
    in.position_std_m = 0.8;
    plain.request(in, (o = BehaviorOutput{}));
  }
  EXPECT_EQ(o.status, BehaviorStatus::done);
  EXPECT_EQ(plain.waypoints_reached(), 2);
}

// The cross-track error the behavior reports for the health watchdog's corridor: only on the leg's
// line, along-track in [25 % of the leg, leg − acceptance radius] (the turn onto it and the
// approach to its end excluded), NaN elsewhere and once finished.
TEST(PathFollowing, ReportsCrossTrackOnlyOnTheLine) {
  auto s = settings({Vector3(40, 0, 2), Vector3(40, 40, 2)});
  s.acceptance_radius_m = 4.0;
  PathFollowingBehavior path("p", s);
  Vector12 x = Vector12::Zero();
  x[index(Dof::z)] = 2.0;
  path.activate(input(x, 0, 0));
  auto at = [&](double north, double east) {
    x[index(Dof::x)] = north;
    x[index(Dof::y)] = east;
    BehaviorOutput o;
    path.request(input(x, 1, 1), o);
    return o;
  };
  EXPECT_TRUE(std::isnan(at(9.9, 3.0).cross_track_m));    // 24.75 % along: still the turn onto it
  EXPECT_FALSE(path.on_line());
  EXPECT_NEAR(path.cross_track_m(), 3.0, 1e-12);          // the behavior's own e is still there
  EXPECT_NEAR(at(10.0, 3.0).cross_track_m, 3.0, 1e-12);   // 25 %: on the line, 3 m to starboard
  EXPECT_TRUE(path.on_line());
  EXPECT_NEAR(at(35.9, -4.5).cross_track_m, -4.5, 1e-12); // 4.1 m before the end: on the line
  EXPECT_TRUE(std::isnan(at(36.5, -4.5).cross_track_m));  // within the last acceptance radius
  // The next leg (east, 40 m): its own line, cross-track positive to its starboard (south).
  BehaviorOutput o = at(38.0, 0.0);  // within 4 m of the corner: switched
  EXPECT_EQ(path.segment(), 1);
  EXPECT_TRUE(std::isnan(o.cross_track_m));  // 0 m along the new leg
  EXPECT_NEAR(at(35.0, 20.0).cross_track_m, 5.0, 1e-12);
  at(40.0, 39.0);                              // the last waypoint: done
  EXPECT_TRUE(std::isnan(at(40.0, 20.0).cross_track_m));
  EXPECT_FALSE(path.on_line());
}

TEST(Behaviors, DepthAltitudeSurfacingSensorTimeoutTeleopHoldTimer) {
  Vector12 x = Vector12::Zero();
  x[index(Dof::z)] = 1.0;
  // depth: ramps at 0.5 m/s from 1 m toward 6 m, done only once there.
  DepthBehavior depth("d", 6.0, 0.5, 0.2);
  depth.activate(input(x, 0, 0));
  BehaviorOutput o;
  for (int k = 0; k < 40; ++k) depth.request(input(x, k * 0.05, k * 0.05), (o = BehaviorOutput{}));
  EXPECT_NEAR(o.setpoint[index(Dof::z)], 1.0 + 0.5 * 2.0, 1e-9);
  EXPECT_EQ(o.status, BehaviorStatus::running);
  x[index(Dof::z)] = 5.9;
  depth.request(input(x, 2, 2), (o = BehaviorOutput{}));
  EXPECT_EQ(o.status, BehaviorStatus::done);

  // altitude: seabed at 20 m (z 5, altitude 15): target 20 − 4 = 16 m; below the floor → failed.
  AltitudeBehavior alt("a", 4.0, 2.0, 1000.0);
  x[index(Dof::z)] = 5.0;
  alt.activate(input(x, 0, 0));
  BehaviorInput in = input(x, 0, 0);
  in.altitude_m = 15.0;
  alt.request(in, (o = BehaviorOutput{}));
  EXPECT_NEAR(o.setpoint[index(Dof::z)], 16.0, 1e-9);
  in.altitude_m = 1.5;  // seabed at 6.5 m
  alt.request(in, (o = BehaviorOutput{}));
  EXPECT_EQ(o.status, BehaviorStatus::failed);
  EXPECT_NEAR(o.setpoint[index(Dof::z)], 4.5, 1e-9);
  in.altitude_m = std::nan("");
  alt.request(in, (o = BehaviorOutput{}));
  EXPECT_TRUE(o.dofs.empty());

  // periodic surfacing 20 s / 4 s: owns z u in [20, 24), [44, 48) s of the state.
  PeriodicSurfacingBehavior surf("s", 20.0, 4.0, 0.0, 0.0, 0.3);
  int owned = 0;
  for (int k = 0; k < 1000; ++k) {
    surf.request(input(x, k * 0.05, k * 0.05), (o = BehaviorOutput{}));
    owned += o.dofs.contains(Dof::z);
  }
  EXPECT_NEAR(owned, 2 * 80, 1);
  EXPECT_EQ(surf.surfacings(), 2);

  // sensor timeout: silent DVL for > 3 s → surface, failed; updates keep it quiet.
  SensorTimeoutBehavior watch("w", "dvl", 3.0, 0.0, 0.3);
  watch.activate(input(x, 0, 0));
  watch.on_sensor("dvl", 2.0);
  watch.on_sensor("gps", 10.0);  // another sensor does not count
  watch.request(input(x, 4.9, 4.9), (o = BehaviorOutput{}));
  EXPECT_EQ(o.status, BehaviorStatus::running);
  watch.request(input(x, 5.1, 5.1), (o = BehaviorOutput{}));
  EXPECT_EQ(o.status, BehaviorStatus::failed);
  EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::u)], 0.0);

  // teleoperation: clamped input; dead-man after 0.5 s without input.
  Vector12 lim = Vector12::Constant(1e300);
  lim[index(Dof::u)] = 1.0;
  lim[index(Dof::r)] = 0.2;
  TeleoperationBehavior tele("t", DofSet{Dof::u, Dof::r}, lim, 0.5);
  tele.activate(input(x, 0, 0));
  Vector12 joy = Vector12::Zero();
  joy[index(Dof::u)] = 3.0;
  joy[index(Dof::r)] = -0.1;
  EXPECT_TRUE(tele.command(joy, 1.0));
  tele.request(input(x, 1.2, 1.2), (o = BehaviorOutput{}));
  EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::u)], 1.0);
  EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::r)], -0.1);
  tele.request(input(x, 1.6, 1.6), (o = BehaviorOutput{}));
  EXPECT_EQ(o.status, BehaviorStatus::failed);
  EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::u)], 0.0);
  joy[index(Dof::u)] = std::nan("");
  EXPECT_FALSE(tele.command(joy, 2.0));

  // hold position and timer.
  x << 3, 4, 5, 0, 0, 0.7, 0, 0, 0, 0, 0, 0;
  HoldPositionBehavior hold("h", false, Vector3::Zero(), 0.0, false);
  hold.activate(input(x, 0, 0));
  x[index(Dof::x)] = 10.0;
  hold.request(input(x, 1, 1), (o = BehaviorOutput{}));
  EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::x)], 3.0);
  EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::yaw)], 0.7);
  TimerBehavior timer("t", 2.0);
  timer.activate(input(x, 10, 0));
  timer.request(input(x, 11.9, 1.9), (o = BehaviorOutput{}));
  EXPECT_EQ(o.status, BehaviorStatus::running);
  timer.request(input(x, 12.0, 2.0), (o = BehaviorOutput{}));
  EXPECT_EQ(o.status, BehaviorStatus::done);
}

TEST(SetpointSchedule, HoldsStepsInterpolatesTheShorterWayAndIsDoneAtTheEnd) {
  using S = SetpointScheduleBehavior;
  Vector12 x = Vector12::Zero();
  // Steps of u and yaw: row k from times[k]; before 1 s the first row; from 6 s done on the last.
  S steps("s", {Dof::u, Dof::yaw}, {1.0, 3.0, 6.0}, {0.5, 0.1, 1.2, -0.4, 0.0, 3.0}, S::Interpolation::hold);
  steps.activate(input(x, 100, 0));
  BehaviorOutput o;
  const double want_u[] = {0.5, 0.5, 0.5, 1.2, 1.2, 0.0, 0.0};
  const double want_yaw[] = {0.1, 0.1, 0.1, -0.4, -0.4, 3.0, 3.0};
  const double at_s[] = {0.0, 1.0, 2.99, 3.0, 5.99, 6.0, 9.0};
  for (int k = 0; k < 7; ++k) {
    steps.request(input(x, 100 + at_s[k], at_s[k]), (o = BehaviorOutput{}));
    EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::u)], want_u[k]) << at_s[k];
    EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::yaw)], want_yaw[k]) << at_s[k];
    EXPECT_TRUE(o.dofs.contains(Dof::u) && o.dofs.contains(Dof::yaw) && o.dofs.size() == 2);
    EXPECT_EQ(o.status, at_s[k] >= 6.0 ? BehaviorStatus::done : BehaviorStatus::running) << at_s[k];
  }
  EXPECT_STREQ(o.reason, "schedule complete");
  // Re-entering the state restarts it.
  steps.activate(input(x, 200, 0));
  steps.request(input(x, 200, 0), (o = BehaviorOutput{}));
  EXPECT_DOUBLE_EQ(o.setpoint[index(Dof::u)], 0.5);
  EXPECT_EQ(o.status, BehaviorStatus::running);

  // Linear: halfway between rows; the heading from 3.0 to -3.0 rad goes through ±π (0.28 rad), not 0.
  S ramp("r", {Dof::z, Dof::yaw}, {0.0, 2.0, 4.0}, {1.0, 3.0, 3.0, -3.0, 2.0, -3.0}, S::Interpolation::linear);
  ramp.activate(input(x, 0, 0));
  const double pi = std::acos(-1.0), gap = 2 * pi - 6.0;  // 3 -> -3 rad the shorter way: 0.283 rad
  ramp.request(input(x, 0.5, 0.5), (o = BehaviorOutput{}));
  EXPECT_NEAR(o.setpoint[index(Dof::z)], 1.5, 1e-12);
  EXPECT_NEAR(o.setpoint[index(Dof::yaw)], 3.0 + 0.25 * gap, 1e-12);
  ramp.request(input(x, 1.5, 1.5), (o = BehaviorOutput{}));
  EXPECT_NEAR(std::abs(o.setpoint[index(Dof::yaw)]), pi - 0.25 * gap, 1e-12);
  EXPECT_LT(o.setpoint[index(Dof::yaw)], 0.0);  // past ±π
  ramp.request(input(x, 3.0, 3.0), (o = BehaviorOutput{}));
  EXPECT_NEAR(o.setpoint[index(Dof::z)], 2.5, 1e-12);
  EXPECT_NEAR(o.setpoint[index(Dof::yaw)], -3.0, 1e-12);
  EXPECT_EQ(o.status, BehaviorStatus::running);

  EXPECT_THROW(S("bad", {Dof::u}, {0.0, 0.0}, {1.0, 2.0}, S::Interpolation::hold), InputError);
  EXPECT_THROW(S("bad", {Dof::u}, {0.0, 1.0}, {1.0}, S::Interpolation::hold), InputError);
}

TEST(SetpointSchedule, RegistryChecksTheTableAtLoad) {
  const BehaviorRegistry& reg = builtin_registry();
  BehaviorParams good("behaviors.excite");
  good.set("dofs", ParamValue::of(std::vector<std::string>{"surge", "yaw"}))
      .set("times_s", ParamValue::of(std::vector<double>{0.0, 5.0}))
      .set("values", ParamValue::of(std::vector<std::vector<double>>{{0.5, 0.0}, {1.0, 1.0}}))
      .set("interpolation", ParamValue::of(std::string("linear")));
  auto b = reg.create("setpoint_schedule", "excite", good);
  EXPECT_EQ(b->dofs(), (DofSet{Dof::u, Dof::yaw}));
  auto& s = dynamic_cast<SetpointScheduleBehavior&>(*b);
  EXPECT_EQ(s.rows(), 2u);
  EXPECT_DOUBLE_EQ(s.duration_s(), 5.0);
  EXPECT_EQ(s.interpolation(), SetpointScheduleBehavior::Interpolation::linear);

  BehaviorParams bad("behaviors.excite");
  bad.set("dofs", ParamValue::of(std::vector<std::string>{"u", "warp"}))
      .set("times_s", ParamValue::of(std::vector<double>{0.0, 5.0, 4.0}))
      .set("values", ParamValue::of(std::vector<std::vector<double>>{{0.5, 0.0}, {1.0, 1.0}}))
      .set("interpolation", ParamValue::of(std::string("cubic")));
  try {
    reg.create("setpoint_schedule", "excite", bad);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string all = e.what();
    EXPECT_NE(all.find("behaviors.excite.dofs = warp: not a DOF name"), std::string::npos) << all;
    EXPECT_NE(all.find("behaviors.excite.times_s[2] = 4: expected finite times >= 0 that increase (previous 5)"),
              std::string::npos) << all;
    EXPECT_NE(all.find("behaviors.excite.values = 2 rows: expected one row per time (3)"), std::string::npos) << all;
    EXPECT_NE(all.find("behaviors.excite.interpolation = cubic: expected hold or linear"), std::string::npos) << all;
  }
}

TEST(Behaviors, RequestsAllocateNothing) {
  PathFollowingBehavior path("p", settings({Vector3(30, 0, 2), Vector3(30, 30, 3)}));
  DepthBehavior depth("d", 6.0, 0.5, 0.2);
  PeriodicSurfacingBehavior surf("s", 20.0, 4.0, 0.0, 0.0, 0.3);
  std::vector<double> times, values;
  for (int k = 0; k < 50; ++k) {
    times.push_back(2.0 * k);
    values.push_back(0.1 * k);
    values.push_back(std::sin(k));
  }
  SetpointScheduleBehavior steps("e", {Dof::u, Dof::yaw}, times, values,
                                 SetpointScheduleBehavior::Interpolation::hold);
  SetpointScheduleBehavior ramps("f", {Dof::u, Dof::yaw}, times, values,
                                 SetpointScheduleBehavior::Interpolation::linear);
  steps.activate(input(Vector12::Zero(), 0, 0));
  ramps.activate(input(Vector12::Zero(), 0, 0));
  Kinematic v;
  path.activate(input(v.x, 0, 0));
  depth.activate(input(v.x, 0, 0));
  BehaviorOutput o;
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    const BehaviorInput in = input(v.x, k * 0.05, k * 0.05);
    o = BehaviorOutput{};
    depth.request(in, o);
    surf.request(in, o);
    steps.request(in, o);
    ramps.request(in, o);
    o = BehaviorOutput{};
    path.request(in, o);
    v.step(o, 0.05);
  }
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace mvp
