#pragma once
// Strict YAML loading of missions (schema: docs/missions.md). Unknown and missing keys, wrong
// types and unknown waypoint lists are errors, all reported at once in a ConfigError
// (`path = value: expected`). Geodetic waypoints (against the datum) and the behavior parameters
// (against the registry) are checked when the behaviors are built (guidance/mission_helm.hpp).

#include <string>

#include "mvp/config/mission.hpp"

namespace mvp {

/// Loads a mission file; its `vehicle` path is resolved against the file's folder.
Mission load_mission(const std::string& path);
/// From YAML text; `base_dir` resolves the vehicle path, `source` names it in messages.
Mission load_mission_from_string(const std::string& yaml, const std::string& source = "<string>",
                                 const std::string& base_dir = ".");

}  // namespace mvp
