#include "mvp/config/mission.hpp"

#include <cmath>

#include "mvp/core/error.hpp"

#include "mvp/config/vehicle_yaml.hpp"

namespace mvp {

const char* to_string(WaypointFrame frame) noexcept {
  return frame == WaypointFrame::ned ? "ned" : "geodetic";
}

const char* to_string(SensorFaultKind kind) noexcept {
  return kind == SensorFaultKind::outage ? "outage" : "offset";
}

bool sensor_fault_offset_allowed(SensorType type) noexcept {
  return type == SensorType::depth || type == SensorType::dvl || type == SensorType::ahrs ||
         type == SensorType::usbl;
}

void check_fault_window(const std::string& path, double from_s, double to_s) {
  if (!(from_s >= 0.0 && std::isfinite(from_s)))
    throw InputError(path + ".from_s", format_number(from_s), "must be >= 0 and finite: start of the fault, s");
  if (!(to_s > from_s))
    throw InputError(path + ".to_s", format_number(to_s),
                     "must be > from_s (" + format_number(from_s) + "): end of the fault, s");
}

const WaypointList* Mission::find_waypoints(const std::string& list) const {
  for (const auto& w : waypoints) {
    if (w.name == list) return &w;
  }
  return nullptr;
}

Vehicle simulated_mission_vehicle(Vehicle vehicle, const Mission& mission) {
  if (!mission.simulation.slew_limits) {
    for (auto& t : vehicle.thrusters) t.slew_N_per_s = kInf;
  }
  return vehicle;
}

Vehicle load_mission_vehicle(const Mission& mission) {
  return simulated_mission_vehicle(load_vehicle(mission.vehicle_path), mission);
}

}  // namespace mvp
