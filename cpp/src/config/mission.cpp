#include "mvp/config/mission.hpp"

#include "mvp/config/vehicle_yaml.hpp"

namespace mvp {

const char* to_string(WaypointFrame frame) noexcept {
  return frame == WaypointFrame::ned ? "ned" : "geodetic";
}

const WaypointList* Mission::find_waypoints(const std::string& name) const {
  for (const auto& w : waypoints) {
    if (w.name == name) return &w;
  }
  return nullptr;
}

Vehicle load_mission_vehicle(const Mission& mission) {
  Vehicle v = load_vehicle(mission.vehicle_path);
  if (!mission.simulation.slew_limits) {
    for (auto& t : v.thrusters) t.slew_N_per_s = kInf;
  }
  return v;
}

}  // namespace mvp
