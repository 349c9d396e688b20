#pragma once
// Errors of setup and bad input. One message form for all of them (DESIGN.md):
//   `path = value: what was expected`
// e.g. `thrusters[2].limits_N.max = -5: must be > limits_N.min (-10)`.
// Runtime outcomes are never exceptions: they are a Status in the result (status.hpp).

#include <stdexcept>
#include <string>
#include <vector>

namespace mvp {

/// One violation (or warning) found in a configuration or an argument.
struct ConfigIssue {
  std::string path;      ///< where: `thrusters[2].limits_N.max`
  std::string value;     ///< what came, as written (`-5`, `(missing)`)
  std::string expected;  ///< what was expected (`must be > limits_N.min (-10)`)

  /// `path = value: expected`
  std::string to_string() const;
  bool operator==(const ConfigIssue& other) const {
    return path == other.path && value == other.value && expected == other.expected;
  }
};

/// A configuration (YAML file, config struct) that violates the schema. Carries every violation
/// found, not just the first; what() lists them one per line.
class ConfigError : public std::invalid_argument {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  ConfigError(std::string path, std::string value, std::string expected);
  const std::vector<ConfigIssue>& issues() const noexcept { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

/// A bad argument to a setup or offline API call (wrong size, NaN where a number is needed...).
class InputError : public std::invalid_argument {
 public:
  InputError(std::string path, std::string value, std::string expected);
  const ConfigIssue& issue() const noexcept { return issue_; }

 private:
  ConfigIssue issue_;
};

/// A device or file that cannot be opened or used (a serial port, a socket, a log folder): path =
/// what was opened, value = the system's reason, expected = what was needed.
class IoError : public std::runtime_error {
 public:
  IoError(std::string path, std::string value, std::string expected);
  const ConfigIssue& issue() const noexcept { return issue_; }

 private:
  ConfigIssue issue_;
};

/// Shortest text that reads back as the same double (`0.1`, `-36.41`, `1e-09`, `inf`, `nan`).
std::string format_number(double value);
/// A derived number for messages, to 6 significant digits (`-36.4051`).
std::string format_short(double value);

}  // namespace mvp
