#pragma once
// One field list per settings struct: each field declared once, with its name (the YAML key and
// the Python attribute), its member, a doc line (what, unit) and optionally its valid range. The
// generic helpers below (equality, defaults, range checks) and the YAML reader / writer
// (cpp/src/config/strict_yaml.hpp, vehicle_yaml_write.cpp) and the Python binder
// (bindings/cpp/field_binding.hpp) all walk that list, so a field is named and documented in one
// place and its default lives in the struct's member initialiser only (as Drake's Serialize /
// DRAKE_NVP visits the members of a struct).
//
//   struct ReadingCalibration {
//     double scale_factor = 1.0;
//     static constexpr auto fields() {
//       return std::make_tuple(field("scale_factor", &ReadingCalibration::scale_factor,
//                                    "DVL: it reads scale_factor x the true velocity")
//                                  .in(0.5, 1.5));
//     }
//   };
//
// A struct extending another lists the base's fields and its own:
// std::tuple_cat(Base::fields(), std::make_tuple(...)). Setup code only (the range checks build
// strings); nothing here is for the real-time paths.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "mvp/core/error.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// The valid values of a number (each component of a vector): within [min, max] (min excluded when
/// min_open), finite unless `finite` is false (then ±inf pass the bounds they satisfy).
struct FieldRange {
  double min = -kInf;
  double max = kInf;
  bool min_open = false;
  bool finite = true;
  bool given = false;  ///< false: no range declared (nothing is checked)

  bool contains(double v) const noexcept {
    if (std::isnan(v) || (finite && !std::isfinite(v))) return false;
    return (min_open ? v > min : v >= min) && v <= max;
  }
  /// What a message says is expected: `must be finite and in [0.5, 1.5]`, `must be finite and
  /// >= 0`, `must be > 0`.
  std::string expected() const {
    std::string text = finite ? "must be finite and " : "must be ";
    const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
    if (has_min && has_max) {
      text += std::string(min_open ? "in (" : "in [") + format_number(min) + ", " + format_number(max) + "]";
    } else if (has_min) {
      text += std::string(min_open ? "> " : ">= ") + format_number(min);
    } else if (has_max) {
      text += "<= " + format_number(max);
    } else {
      text = "must be finite";
    }
    return text;
  }
};

/// One field of the settings struct S: `name` (YAML key, Python attribute), the member, `doc`
/// (what and unit, for the Python docstring), its range (numbers and 3-vectors), a note the
/// range's messages end with (a unit, `(inf: no limit)`), whether a YAML mapping must give it, and
/// `tags`, a bit mask the struct gives a meaning to (which sensor types take a calibration key).
template <class S, class T>
struct Field {
  using Struct = S;
  using Type = T;
  const char* name;
  T S::*member;
  const char* doc;
  FieldRange range{};
  const char* note = "";
  bool required = false;
  std::uint32_t tags = ~std::uint32_t{0};

  /// Closed range [min, max], finite.
  constexpr Field in(double min, double max, const char* range_note = "") const {
    Field f = *this;
    f.range = {min, max, false, true, true};
    f.note = range_note;
    return f;
  }
  /// At least `min` (more than `min` when `open`), finite unless `finite` is false.
  constexpr Field at_least(double min, bool open = false, bool finite = true,
                           const char* range_note = "") const {
    Field f = *this;
    f.range = {min, kInf, open, finite, true};
    f.note = range_note;
    return f;
  }
  /// A YAML mapping must give it.
  constexpr Field needed() const {
    Field f = *this;
    f.required = true;
    return f;
  }
  /// Only for the cases whose bits `mask` has.
  constexpr Field only(std::uint32_t mask) const {
    Field f = *this;
    f.tags = mask;
    return f;
  }
  /// The message a value out of the range gets: the range's text, then the note.
  std::string expected() const {
    std::string text = range.expected();
    if (note[0] != '\0') text += std::string(" ") + note;
    return text;
  }
};

/// A field of S (the struct and the type come from the member pointer).
template <class S, class T>
constexpr Field<S, T> field(const char* name, T S::*member, const char* doc) {
  return Field<S, T>{name, member, doc};
}

/// Calls fn(field) for every field of S::fields(), in order.
template <class S, class Fn>
void for_each_field(Fn&& fn) {
  std::apply([&](const auto&... f) { (fn(f), ...); }, S::fields());
}

/// Whether every listed field of a equals b's (the struct's operator==).
template <class S>
bool fields_equal(const S& a, const S& b) {
  bool equal = true;
  for_each_field<S>([&](const auto& f) { equal = equal && bool(a.*f.member == b.*f.member); });
  return equal;
}

/// Whether every listed field holds its default (that of a value-initialised S).
template <class S>
bool fields_default(const S& s) {
  return fields_equal(s, S{});
}

/// Whether a value is within a field's range (true for fields without one and non-numbers).
template <class T>
bool in_field_range(const FieldRange& range, const T& value) {
  if (!range.given) return true;
  if constexpr (std::is_same_v<T, double>) {
    return range.contains(value);
  } else if constexpr (std::is_same_v<T, Vector3>) {
    return range.contains(value.x()) && range.contains(value.y()) && range.contains(value.z());
  } else {
    return true;
  }
}

/// A number or 3-vector as messages show it: `1.5`, `[0, 0, 1.5]`.
inline std::string field_value_text(double v) { return format_number(v); }
inline std::string field_value_text(const Vector3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + "]";
}

/// Every field of s out of its declared range, paths `prefix.<name>`.
template <class S>
std::vector<ConfigIssue> field_range_issues(const S& s, const std::string& prefix) {
  std::vector<ConfigIssue> out;
  for_each_field<S>([&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::Type;
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, Vector3>) {
      if (!in_field_range(f.range, s.*f.member))
        out.push_back({prefix + "." + f.name, field_value_text(s.*f.member), f.expected()});
    }
  });
  return out;
}

}  // namespace mvp
