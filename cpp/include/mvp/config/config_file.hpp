#pragma once
// Reading a config file (vehicle, mission) safely: only a regular file (a device, pipe or folder
// could block or never end), at most kMaxConfigFileBytes, so that a path from another file (a
// mission's `vehicle`) can neither hang the loader nor exhaust memory.

#include <cstddef>
#include <string>

namespace mvp {

/// Largest config file read: a vehicle or mission file is a few kB.
constexpr std::size_t kMaxConfigFileBytes = 4u << 20;

/// The bytes of a config file. Throws ConfigError with path `file` (no such file, not a regular
/// file, larger than kMaxConfigFileBytes, unreadable); never echoes the content.
std::string read_config_file(const std::string& path);

}  // namespace mvp
