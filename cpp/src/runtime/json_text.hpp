#pragma once
// The one JSON parser of the vehicle program's byte inputs (a DVL's reports, the operator
// channel): nlohmann::json from Debian (nlohmann-json3-dev: header-only, so nothing to link on the
// vehicle, and its parser keeps its own stack, so nesting cannot overflow ours) behind a size and
// a nesting limit checked before parsing, and never an exception out.
//
// A private header of the vehicle core: the drivers' public headers hand out their own structs,
// never a JSON value.

#include <cstddef>
#include <string_view>

#include <nlohmann/json.hpp>

namespace mvp::json_text {

/// What one input may be. Checked on the bytes before any parsing, so an oversized or deeply
/// nested input costs one pass over it and no allocation.
struct Limits {
  std::size_t max_bytes = 16384;  ///< a DVL report is under 1 kB
  int max_depth = 8;              ///< nesting of objects and arrays
};

enum class Outcome { ok, empty, too_large, too_deep, malformed, no_memory };
const char* to_string(Outcome outcome) noexcept;

/// Nesting depth of objects and arrays, brackets inside strings not counted; stops counting at
/// `stop_at` (returns it). Linear, no allocation.
int nesting_depth(std::string_view text, int stop_at) noexcept;

/// Parses one JSON text (surrounding whitespace and a trailing newline allowed) into out. On any
/// outcome but ok, out is null.
Outcome parse(std::string_view text, const Limits& limits, nlohmann::json& out) noexcept;

/// Typed member access of an object: false when the member is missing or has the wrong type;
/// a number must be finite (a parsed 1e400 is infinite and is refused).
bool get(const nlohmann::json& object, const char* key, double& out) noexcept;
bool get(const nlohmann::json& object, const char* key, bool& out) noexcept;
bool get(const nlohmann::json& object, const char* key, std::string_view& out) noexcept;
/// An integer in [lo, hi] (a JSON number with no fractional part).
bool get(const nlohmann::json& object, const char* key, long long lo, long long hi, long long& out) noexcept;

}  // namespace mvp::json_text
