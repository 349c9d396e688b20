#pragma once
// Strict YAML loading and saving of vehicles. Unknown keys, missing required keys, wrong types and
// out-of-range values are errors, all reported at once in a ConfigError (`path = value: expected`);
// suspicious but legal values become Vehicle::warnings in the same form. docs/vehicle_config.md
// documents the schema.

#include <string>

#include "mvp/config/vehicle.hpp"

namespace mvp {

/// Loads and validates a vehicle file. Throws ConfigError (every violation) or, when the file cannot
/// be read, ConfigError with path `file`.
Vehicle load_vehicle(const std::string& path);
/// Loads a vehicle from YAML text; `source` names it in messages.
Vehicle load_vehicle_from_string(const std::string& yaml, const std::string& source = "<string>");
/// The vehicle as YAML in canonical form: every pose in the body frame (as a quaternion, exact to the
/// bit, with the rpy in a comment), every optional field written. Loading it gives the same vehicle.
std::string vehicle_to_yaml(const Vehicle& vehicle);
/// Writes vehicle_to_yaml() to a file; throws ConfigError with path `file` when it cannot.
void save_vehicle(const Vehicle& vehicle, const std::string& path);
/// Re-runs the loader's validation on a vehicle built in code (recomputing effective limits and
/// warnings); throws ConfigError.
Vehicle validated(const Vehicle& vehicle);

}  // namespace mvp
