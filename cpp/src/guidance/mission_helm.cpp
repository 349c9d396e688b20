#include "mvp/guidance/mission_helm.hpp"

#include <optional>
#include <string>
#include <utility>

#include "mvp/core/error.hpp"
#include "mvp/sensors/geodesy.hpp"

namespace mvp {
namespace {

std::string points_text(const Vector3& g) {
  return "[" + format_number(g.x()) + ", " + format_number(g.y()) + ", " + format_number(g.z()) + "]";
}

// The lists in NED; every problem appended to `issues`.
std::vector<std::vector<Vector3>> convert(const Mission& m, std::vector<ConfigIssue>& issues) {
  std::optional<LocalNed> local;
  if (m.datum) {
    try {
      local.emplace(m.datum->lat_deg, m.datum->lon_deg, m.datum->h_m);
    } catch (const InputError& e) {
      issues.push_back({"datum", e.issue().value, e.issue().expected});
    }
  }
  std::vector<std::vector<Vector3>> out;
  out.reserve(m.waypoints.size());
  for (const auto& list : m.waypoints) {
    out.emplace_back();
    if (list.frame == WaypointFrame::ned) {
      out.back() = list.given;
      continue;
    }
    if (!m.datum) {
      issues.push_back({"datum", "(missing)", "required: geodetic waypoints (" + list.name + ") need a datum"});
      continue;
    }
    if (!local) continue;
    const std::string path = "waypoints." + list.name + ".points";
    for (std::size_t i = 0; i < list.given.size(); ++i) {
      const Vector3& g = list.given[i];
      Vector3 ned;
      if (!local->try_to_ned(g.x(), g.y(), m.datum->h_m, ned)) {
        issues.push_back({path + "[" + std::to_string(i) + "]", points_text(g),
                          "expected lat_deg in [-90, 90], lon_deg in [-180, 180]"});
        continue;
      }
      // Depth is measured from the sea surface, not from the datum's tangent plane.
      ned.z() = g.z();
      out.back().push_back(ned);
    }
  }
  return out;
}

}  // namespace

std::vector<std::vector<Vector3>> waypoints_ned(const Mission& mission) {
  std::vector<ConfigIssue> issues;
  auto out = convert(mission, issues);
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return out;
}

std::vector<std::shared_ptr<Behavior>> build_behaviors(const Mission& mission,
                                                       const BehaviorRegistry& registry) {
  std::vector<ConfigIssue> issues;
  const auto lists = convert(mission, issues);
  std::vector<std::shared_ptr<Behavior>> out;
  for (const auto& spec : mission.behaviors) {
    BehaviorParams params = spec.params;  // a fresh copy: its use record starts empty
    auto named = params.values().find("waypoints");
    if (named != params.values().end() && named->second.kind == ParamValue::Kind::text) {
      for (std::size_t k = 0; k < mission.waypoints.size(); ++k) {
        if (mission.waypoints[k].name != named->second.text) continue;
        std::vector<std::vector<double>> table;
        for (const auto& q : lists[k]) table.push_back({q.x(), q.y(), q.z()});
        params.set("waypoints", ParamValue::of(std::move(table)));
        break;
      }
    }
    try {
      out.push_back(registry.create(spec.type, spec.name, params));
    } catch (const ConfigError& e) {
      issues.insert(issues.end(), e.issues().begin(), e.issues().end());
    } catch (const InputError& e) {
      issues.push_back(e.issue());
    }
  }
  if (!issues.empty()) throw ConfigError(std::move(issues));
  return out;
}

std::shared_ptr<Helm> build_helm(const Mission& mission, const Vehicle& vehicle,
                                 const BehaviorRegistry& registry) {
  return std::make_shared<Helm>(vehicle, mission.helm, build_behaviors(mission, registry));
}

}  // namespace mvp
