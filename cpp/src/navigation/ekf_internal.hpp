#pragma once
// What the filter (ekf.cpp) and its settings (ekf_settings.cpp) share, private to the navigation
// module: the finite-and-positive test of 1-sigma figures and the text of a 3-vector in error messages.

#include <cmath>
#include <string>

#include "mvp/core/error.hpp"
#include "mvp/core/types.hpp"

namespace mvp::ekf_internal {

inline bool positive_finite(double v) noexcept { return std::isfinite(v) && v > 0.0; }
inline bool positive_finite(const Vector3& v) noexcept { return v.allFinite() && (v.array() > 0.0).all(); }

inline std::string vec_text(const Vector3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

}  // namespace mvp::ekf_internal
