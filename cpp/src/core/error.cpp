#include "mvp/core/error.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace mvp {
namespace {

std::string join_issues(const std::vector<ConfigIssue>& issues) {
  std::string text;
  for (const auto& issue : issues) {
    if (!text.empty()) text += '\n';
    text += issue.to_string();
  }
  return text.empty() ? std::string("invalid configuration") : text;
}

}  // namespace

std::string ConfigIssue::to_string() const { return path + " = " + value + ": " + expected; }

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : std::invalid_argument(join_issues(issues)), issues_(std::move(issues)) {}

ConfigError::ConfigError(std::string path, std::string value, std::string expected)
    : ConfigError(std::vector<ConfigIssue>{
          ConfigIssue{std::move(path), std::move(value), std::move(expected)}}) {}

InputError::InputError(std::string path, std::string value, std::string expected)
    : std::invalid_argument(ConfigIssue{path, value, expected}.to_string()),
      issue_{std::move(path), std::move(value), std::move(expected)} {}

IoError::IoError(std::string path, std::string value, std::string expected)
    : std::runtime_error(ConfigIssue{path, value, expected}.to_string()),
      issue_{std::move(path), std::move(value), std::move(expected)} {}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  // The shortest %g precision that reads back exactly ...
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  // ... written without an exponent where a person would (40, not 4e+01; 0.0001, not 1e-04).
  const double magnitude = std::abs(value);
  if (std::strchr(buffer, 'e') != nullptr && magnitude >= 1e-5 && magnitude < 1e16) {
    char fixed[64];
    for (int decimals = 0; decimals <= 22; ++decimals) {
      std::snprintf(fixed, sizeof fixed, "%.*f", decimals, value);
      if (std::strtod(fixed, nullptr) == value) return fixed;
    }
  }
  return buffer;
}

std::string format_short(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return format_number(std::strtod(buffer, nullptr));
}

}  // namespace mvp
