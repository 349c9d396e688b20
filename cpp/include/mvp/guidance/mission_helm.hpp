#pragma once
// From a loaded mission (config/mission.hpp, plain data) to its helm: the waypoint lists in local NED
// metres about the mission's datum, the behavior instances from the registry, the helm on a vehicle.
// Setup code: every function throws one ConfigError listing every violation it finds.

#include <memory>
#include <vector>

#include "mvp/config/mission.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/guidance/helm.hpp"
#include "mvp/guidance/registry.hpp"

namespace mvp {

/// Every waypoint list of `mission`, in list order, in local NED metres about its datum: ned lists
/// as given; geodetic ones (lat_deg, lon_deg, depth_m) converted with sensors/geodesy.hpp's LocalNed
/// (x north, y east; z = depth_m, measured from the sea surface, not the tangent plane). Throws a
/// ConfigError naming a bad datum, a geodetic list without a datum, or a point out of range.
std::vector<std::vector<Vector3>> waypoints_ned(const Mission& mission);

/// Builds every behavior of the mission with `registry`; a `waypoints` parameter naming a list of the
/// mission gets that list's local NED points (rows x, y, z). Throws one ConfigError listing the
/// violations of all of them (waypoint conversion included).
std::vector<std::shared_ptr<Behavior>> build_behaviors(
    const Mission& mission, const BehaviorRegistry& registry = default_registry());
/// The mission's helm on `vehicle` (behaviors from `registry`).
std::shared_ptr<Helm> build_helm(const Mission& mission, const Vehicle& vehicle,
                                 const BehaviorRegistry& registry = default_registry());

}  // namespace mvp
