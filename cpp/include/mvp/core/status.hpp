#pragma once
// The one set of runtime statuses shared by every module (DESIGN.md). A result carries a Status and
// a reason (a static string: no allocation on the real-time path).

#include <cstdint>

namespace mvp {

enum class Status : std::uint8_t {
  ok,         ///< as requested
  saturated,  ///< the best within the limits, not what was requested
  fallback,   ///< no usable solution or bad input: a safe output (e.g. zero thrust)
  rejected,   ///< a measurement that was not used
};

const char* to_string(Status status) noexcept;

/// The worse of two statuses (ok < saturated < fallback < rejected).
constexpr Status worst(Status a, Status b) noexcept {
  return static_cast<std::uint8_t>(a) > static_cast<std::uint8_t>(b) ? a : b;
}

}  // namespace mvp
