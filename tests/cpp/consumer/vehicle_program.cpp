// A small vehicle program on the installed vehicle library alone (mvp::core: VehicleLoop and below,
// no simulation headers or library): it loads a mission, builds its helm, and runs the vehicle's
// loop against sensor readings this program makes up for a vehicle held still at a known pose
// (the readings a stationary vehicle's IMU, AHRS, depth sensor and DVL would give). It checks, with
// numbers, that the loop navigates on those readings and that guidance and control act on them:
//   - the EKF's depth converges to the depth the pressure readings say (1.0 m) within 0.1 m;
//   - the mission's first state holds the vehicle awash (z 0.1 m), so with the vehicle reported
//     0.9 m too deep the controller asks for an upward (negative, NED) heave force;
//   - every command is finite and within [-1, 1]; the cycle reports no fallback;
//   - an operator request for an unknown state is refused with a reason, one for the state's
//     declared transition is accepted and applied at the next cycle;
//   - the mission's end condition holds after the helm has sat in the end state long enough.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "mvp/config/mission.hpp"
#include "mvp/config/mission_yaml.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/guidance/mission_helm.hpp"
#include "mvp/runtime/vehicle_loop.hpp"

namespace {

int failures = 0;

void check(bool ok, const char* what, double value) {
  std::printf("%s %s (%.4g)\n", ok ? "ok:  " : "FAIL:", what, value);
  if (!ok) ++failures;
}

const mvp::SensorConfig* first(const mvp::Vehicle& v, mvp::SensorType type) {
  for (const auto& s : v.sensors)
    if (s.type == type) return &s;
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vehicle_program MISSION.yaml\n");
    return 2;
  }
  try {
    const mvp::Mission mission = mvp::load_mission(argv[1]);
    const mvp::Vehicle vehicle = mvp::load_mission_vehicle(mission);
    mvp::VehicleLoopSettings settings;
    settings.control_rate_Hz = mission.simulation.control_rate_Hz;
    settings.navigation = true;
    if (mission.datum) settings.datum = {mission.datum->lat_deg, mission.datum->lon_deg, mission.datum->h_m};
    mvp::VehicleLoop loop(vehicle, settings);
    loop.set_helm(mvp::build_helm(mission, vehicle));

    // The vehicle is held level, heading north, at depth_m.
    const double depth_m = 1.0;
    mvp::Vector12 start = mission.simulation.initial_state;
    loop.reset(start);
    mvp::EkfInitialState init;
    init.position_m = start.head<3>();
    init.orientation = mvp::quaternion_from_euler(start.segment<3>(3));
    init.position_std_m = mvp::Vector3(0.5, 0.5, 1.0);
    loop.initialise_navigation(init);

    const mvp::SensorConfig* imu = first(vehicle, mvp::SensorType::imu);
    const mvp::SensorConfig* ahrs = first(vehicle, mvp::SensorType::ahrs);
    const mvp::SensorConfig* depth = first(vehicle, mvp::SensorType::depth);
    const mvp::SensorConfig* dvl = first(vehicle, mvp::SensorType::dvl);
    if (!imu || !ahrs || !depth || !dvl) {
      std::fprintf(stderr, "the mission's vehicle needs an imu, ahrs, depth and dvl sensor\n");
      return 2;
    }
    mvp::SensorReadings still;
    // At rest the IMU reads f = −g (NED (0, 0, −g)) turned into its own frame; no rotation.
    still.imu.specific_force_m_s2 =
        imu->mount.orientation.conjugate() * mvp::Vector3(0.0, 0.0, -mvp::kGravity);
    still.attitude.rpy_rad = mvp::euler_from_quaternion(ahrs->mount.orientation);  // level body
    still.depth.pressure_Pa = 101325.0 + vehicle.body.water_density_kg_m3 * mvp::kGravity *
                                             (depth_m + depth->mount.position_m.z());
    still.dvl.velocity_m_s = mvp::Vector3::Zero();

    const double dt = loop.period_s();
    const int imu_per_cycle = 5;
    bool finite = true, in_range = true, fallback = false;
    double heave = 0.0;
    int cycles = 0;
    auto fly = [&](double seconds) {
      const int n = static_cast<int>(std::lround(seconds / dt));
      for (int k = 0; k < n; ++k, ++cycles) {
        const double t0 = cycles * dt;
        for (int i = 1; i <= imu_per_cycle; ++i) {  // the IMU's samples of this period
          mvp::SensorReadings r = still;
          r.has_imu = true;
          r.imu.time_s = t0 + i * dt / imu_per_cycle;
          if (i == imu_per_cycle) {  // the aiding sensors once a cycle, on the same clock
            r.has_attitude = r.has_depth = true;
            r.attitude.time_s = r.depth.time_s = r.imu.time_s;
            r.has_dvl = cycles % 2 == 0;
            r.dvl.time_s = r.imu.time_s;
          }
          loop.fuse(r);
        }
        const mvp::CycleOutput& out = loop.step(t0 + dt);
        for (int j = 0; j < out.allocation->commands.size(); ++j) {
          const double c = out.allocation->commands[j];
          finite = finite && std::isfinite(c);
          in_range = in_range && std::abs(c) <= 1.0 + 1e-12;
        }
        fallback = fallback || out.control->status == mvp::Status::fallback ||
                   out.allocation->status == mvp::Status::fallback;
        heave = out.control->tau[mvp::index(mvp::Dof::z)];
      }
    };

    fly(10.0);
    const std::string first_state = loop.helm()->state_name();
    std::printf("helm state %s, EKF depth %.3f m, heave force %.2f N\n", first_state.c_str(),
                loop.ekf()->position().z(), heave);
    check(std::abs(loop.ekf()->position().z() - depth_m) < 0.1, "EKF depth within 0.1 m of the readings'",
          loop.ekf()->position().z());
    check(heave < 0.0, "controller asks for upward heave towards the held depth", heave);
    check(finite && in_range, "commands finite and within [-1, 1]", finite && in_range ? 1.0 : 0.0);
    check(!fallback, "no fallback in control or allocation", fallback ? 1.0 : 0.0);

    const mvp::TransitionResult refused = loop.request("no_such_state");
    check(!refused.accepted && !refused.reason.empty(), "unknown state refused with a reason", 0.0);
    std::printf("  refused: %s\n", refused.reason.c_str());
    const mvp::HelmStateConfig* now = nullptr;
    for (const auto& st : mission.helm.states)
      if (st.name == first_state) now = &st;
    check(now && !now->transitions.empty(), "the mission's first state declares a transition", 0.0);
    if (now && !now->transitions.empty()) {
      const auto& transitions = now->transitions;
      const std::string target = transitions.front();
      const mvp::TransitionResult accepted = loop.request(target);
      fly(dt);
      check(accepted.accepted && loop.helm()->state_name() == target,
            "declared transition accepted and applied at the next cycle", accepted.accepted ? 1.0 : 0.0);
      // The mission ends after 2 s in that state: not yet at entry, yes 2 s later.
      loop.set_mission_end(target, 2.0);
      const double entered = loop.helm()->state_entered_s();
      check(!loop.mission_complete(entered + 1.0), "mission not complete 1 s into the end state", 1.0);
      check(loop.mission_complete(entered + 2.0), "mission complete 2 s into the end state", 2.0);
    }
    std::printf("vehicle program: %d cycles, %d failure(s)\n", cycles, failures);
    return failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
