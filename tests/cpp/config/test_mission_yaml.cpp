// Mission loading: the examples load and build their helms; strictness (every violation reported,
// names named); waypoint lists resolve into path-following parameters; the loop with a helm.
#include <gtest/gtest.h>

#include <cmath>

#include "mvp/config/mission_yaml.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/guidance/behaviors.hpp"
#include "mvp/guidance/mission_helm.hpp"
#include "mvp/runtime/simulated_loop.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

const std::string kExamples = std::string(MVP_SOURCE_DIR) + "/examples/";

TEST(Mission, ExamplesLoadAndBuildTheirHelms) {
  for (const char* name : {"articulated_auv/survey.yaml", "alpha/survey.yaml"}) {
    const Mission m = load_mission(kExamples + name);
    EXPECT_FALSE(m.name.empty());
    EXPECT_NE(m.vehicle_path.find("vehicle.yaml"), std::string::npos);
    const Vehicle v = load_mission_vehicle(m);
    EXPECT_TRUE(std::isinf(v.thrusters[0].slew_N_per_s));  // slew_limits: false
    auto helm = build_helm(m, v);
    EXPECT_EQ(helm->state_name(0), m.helm.initial);
    auto path = std::dynamic_pointer_cast<PathFollowingBehavior>(helm->behavior("lines"));
    ASSERT_TRUE(path);
    EXPECT_EQ(path->settings().waypoints.size(), 5u);
    EXPECT_EQ(path->settings().waypoints[1], waypoints_ned(m)[0][1]);
  }
}

TEST(Mission, StrictLoaderReportsEveryViolation) {
  const std::string yaml = R"(
name: bad
vehicle: ../examples/alpha/vehicle.yaml
colour: red
waypoints:
  a: {frame: polar, points: [[0, 0]]}
behaviors:
  go: {type: path_following, waypoints: nowhere, surge_speed_m_s: 1}
states:
  s1: {mode: flight, behaviors: {go: {priority: 1, on_dne: s1}}, max_duration: 3}
initial: s1
simulation: {duration_s: -1}
)";
  try {
    load_mission_from_string(yaml, "bad.yaml", MVP_SOURCE_DIR "/tests");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string all = e.what();
    for (const char* path : {"colour", "waypoints.a.frame", "waypoints.a.points[0]",
                             "behaviors.go.waypoints", "states.s1.behaviors.go.on_dne",
                             "states.s1.max_duration", "simulation.duration_s"}) {
      EXPECT_NE(all.find(std::string(path) + " = "), std::string::npos) << path << " in\n" << all;
    }
    EXPECT_EQ(e.issues().size(), 7u) << all;
  }
}

TEST(Mission, MountErrorsLoadStrictlyAndReachTheLoopSettings) {
  const std::string head = R"(
name: cal
vehicle: ../examples/alpha/vehicle.yaml
behaviors:
  t: {type: timer, duration_s: 1}
states:
  s1: {mode: flight, behaviors: {t: 1}}
initial: s1
)";
  const Mission m = load_mission_from_string(head + R"(simulation:
  mount_errors:
    dvl: {rpy_deg: [0.5, 1.0, 2.0], scale: 0.01, time_offset_s: 0.15}
    gps: {lever_arm_m: [0.15, 0.0, -0.02]}
    depth: {offset_m: 0.2}
)", "cal.yaml", MVP_SOURCE_DIR "/tests");
  const MountErrors& e = m.simulation.mount_errors;
  EXPECT_NEAR(e.dvl_rpy_rad.z(), 2.0 * kPi / 180.0, 1e-15);
  EXPECT_NEAR(e.dvl_rpy_rad.x(), 0.5 * kPi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(e.dvl_scale, 0.01);
  EXPECT_DOUBLE_EQ(e.dvl_time_offset_s, 0.15);
  EXPECT_DOUBLE_EQ(e.gps_lever_arm_m.z(), -0.02);
  EXPECT_DOUBLE_EQ(e.depth_offset_m, 0.2);
  EXPECT_TRUE(e.any());
  EXPECT_DOUBLE_EQ(simulated_loop_settings(m.simulation).mount_errors.dvl_time_offset_s, 0.15);
  try {
    load_mission_from_string(head + R"(simulation:
  mount_errors:
    dvl: {rpy_deg: [1, 2], scale: 0.9, time_offset_s: 9, roll: 1}
    gps: {lever_arm: [0, 0, 0]}
    compass: {}
)", "cal.yaml", MVP_SOURCE_DIR "/tests");
    FAIL();
  } catch (const ConfigError& err) {
    const std::string all = err.what();
    for (const char* path : {"simulation.mount_errors.dvl.rpy_deg = ", "simulation.mount_errors.dvl.scale = 0.9",
                             "simulation.mount_errors.dvl.time_offset_s = 9", "simulation.mount_errors.dvl.roll",
                             "simulation.mount_errors.gps.lever_arm", "simulation.mount_errors.compass"}) {
      EXPECT_NE(all.find(path), std::string::npos) << path << " in\n" << all;
    }
  }
}

TEST(Mission, GeodeticWaypointsBecomeLocalNedAboutTheDatum) {
  const std::string yaml = R"(
name: geo
vehicle: ../examples/alpha/vehicle.yaml
datum: {lat_deg: 41.4906, lon_deg: -71.4197}
waypoints:
  g: {frame: geodetic, points: [[41.4906, -71.4197, 2.5], [41.5006, -71.4197, 3], [41.4906, -71.4097, 4]]}
behaviors:
  p: {type: path_following, waypoints: g, surge_speed_m_s: 1}
states:
  s: {mode: flight, behaviors: {p: 1}}
initial: s
)";
  const Mission m = load_mission_from_string(yaml, "geo.yaml", MVP_SOURCE_DIR "/tests");
  const auto lists = waypoints_ned(m);
  const auto& w = lists[0];
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NEAR(w[0].norm() - 2.5, 0.0, 1e-6);
  // 0.01° of latitude at 41.49° N: M·π/180·0.01 with the WGS84 meridian radius M ≈ 6.3630e6 m.
  EXPECT_NEAR(w[1].x(), 1110.63, 0.5);
  EXPECT_NEAR(w[1].y(), 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(w[1].z(), 3.0);  // the depth as given, not the tangent plane's
  // 0.01° of longitude: N·cos φ·π/180·0.01 with N ≈ 6.3877e6 m → ≈ 835.1 m east.
  EXPECT_NEAR(w[2].y(), 835.08, 0.5);
  EXPECT_NEAR(w[2].x(), 0.0, 0.1);
  // The path's behavior gets the converted points.
  auto path = std::dynamic_pointer_cast<PathFollowingBehavior>(build_behaviors(m)[0]);
  ASSERT_TRUE(path);
  EXPECT_EQ(path->settings().waypoints[2], w[2]);
  // Without a datum the mission loads (plain data) and the conversion names what is missing.
  const Mission no_datum = load_mission_from_string(
      yaml.substr(0, yaml.find("datum")) + yaml.substr(yaml.find("waypoints")), "geo.yaml",
      MVP_SOURCE_DIR "/tests");
  try {
    waypoints_ned(no_datum);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("datum = (missing): required: geodetic waypoints (g)"),
              std::string::npos) << e.what();
  }
}

TEST(Mission, BehaviorParametersAreCheckedAgainstTheRegistry) {
  const std::string yaml = R"(
name: params
vehicle: ../examples/alpha/vehicle.yaml
behaviors:
  a: {type: depth, depth_m: 2, colour: blue}
  b: {type: periodic_surfacing, interval_s: 10}
  c: {type: jetpack}
states:
  s: {mode: flight, behaviors: {a: 1}}
initial: s
)";
  const Mission m = load_mission_from_string(yaml, "params.yaml", MVP_SOURCE_DIR "/tests");
  try {
    build_behaviors(m);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string all = e.what();
    EXPECT_NE(all.find("behaviors.a.colour = blue: unknown parameter"), std::string::npos) << all;
    EXPECT_NE(all.find("behaviors.b.duration_s = (missing): required"), std::string::npos) << all;
    EXPECT_NE(all.find("behaviors.c.type = jetpack: unknown behavior type"), std::string::npos) << all;
  }
}

TEST(Mission, SimulatedLoopWithAHelmDivesToTheDepthAndHoldsUnownedDofs) {
  const std::string yaml = R"(
name: dive
vehicle: ../examples/alpha/vehicle.yaml
behaviors:
  dive: {type: depth, depth_m: 4, rate_max_m_s: 0.5, tolerance_m: 0.05}
  wait: {type: timer, duration_s: 5}
states:
  down:
    mode: flight
    hold: {u: 0.0, pitch: 0.0}
    behaviors: {dive: {priority: 2, on_done: stay}}
  stay:
    mode: flight
    behaviors: {wait: {priority: 1, on_done: down}, dive: 2}
initial: down
)";
  const Mission m = load_mission_from_string(yaml, "dive.yaml", MVP_SOURCE_DIR "/tests");
  const Vehicle v = load_mission_vehicle(m);
  auto helm = build_helm(m, v);
  SimulatedLoop loop(v);
  Vector12 x0 = Vector12::Zero();
  x0[index(Dof::z)] = 1.0;
  x0[index(Dof::yaw)] = 0.6;
  loop.reset(x0);
  loop.set_helm(helm);
  loop.run(30.0, {});  // sizes the log; a second run of the same length reuses it
  test::AllocationCounter counter;
  const LoopLog& log = loop.run(30.0, {});
  EXPECT_EQ(counter.count(), 0);
  const int last = log.rows - 1;
  EXPECT_NEAR(log.state[static_cast<std::size_t>(last) * 12 + 2], 4.0, 0.1);
  // yaw: no behavior and no hold → the last setpoint, i.e. the heading at start, not 0.
  EXPECT_NEAR(log.setpoint[static_cast<std::size_t>(last) * 12 + 5], 0.6, 1e-12);
  EXPECT_NEAR(log.state[static_cast<std::size_t>(last) * 12 + 5], 0.6, 0.05);
  EXPECT_GE(helm->history().size(), 3u);  // start, down → stay, stay → down (after 5 s)
  EXPECT_EQ(log.helm_owner[static_cast<std::size_t>(last) * 12 + 5], kOwnerLast);
}

}  // namespace
}  // namespace mvp
