#pragma once
// What the calibration fits share (private to the calibration library): the Ceres loss of a
// RobustLoss and the input checks of timed samples.

#include <cmath>
#include <memory>
#include <string>

#include <ceres/ceres.h>
#include <Eigen/Core>

#include "mvp/calibration/thrust_fit.hpp"  // RobustLoss
#include "mvp/core/error.hpp"

namespace mvp::fit_support {

/// The Ceres loss of `loss` at `scale` (nullptr: plain least squares).
inline std::unique_ptr<ceres::LossFunction> make_loss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::huber: return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::cauchy: return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::soft_l1: return std::make_unique<ceres::SoftLOneLoss>(scale);
    case RobustLoss::none: break;
  }
  return nullptr;
}

/// InputError naming `path[i]` unless the times are finite and strictly increasing.
inline void need_increasing(const Eigen::VectorXd& t, const std::string& path) {
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]))
      throw InputError(path + "[" + std::to_string(i) + "]", format_number(t[i]), "expected finite times, s");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw InputError(path + "[" + std::to_string(i) + "]", format_number(t[i]),
                       "expected strictly increasing times (previous " + format_number(t[i - 1]) + " s)");
  }
}

/// InputError naming `path` unless the shape is (expected, expected_cols).
inline void need_rows(Eigen::Index rows, Eigen::Index expected, Eigen::Index cols, Eigen::Index expected_cols,
                      const std::string& path) {
  if (rows != expected || cols != expected_cols)
    throw InputError(path, "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")",
                     "expected shape (" + std::to_string(expected) + ", " + std::to_string(expected_cols) + ")");
}

}  // namespace mvp::fit_support
