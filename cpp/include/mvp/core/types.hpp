#pragma once
// Fixed-size Eigen types used across modules, the capacities that size real-time workspaces, and the
// shared constants.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>

namespace mvp {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector12 = Eigen::Matrix<double, 12, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Quaternion = Eigen::Quaterniond;  ///< Eigen's (w, x, y, z)

/// Most thrusters a vehicle may have.
constexpr int kMaxThrusters = 16;
/// Most allocation variables: one per fixed thruster, two per articulated one (paper Eq. 5).
constexpr int kMaxAllocationColumns = 2 * kMaxThrusters;
/// Highest degree of a thrust-curve polynomial.
constexpr int kMaxCurveDegree = 15;
/// Most supply voltages in a voltage-aware thrust curve.
constexpr int kMaxCurveVoltages = 16;

constexpr double kGravity = 9.80665;  ///< standard gravity, m/s²
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace mvp
