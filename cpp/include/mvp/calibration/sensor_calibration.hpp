#pragma once
// Sensor-offset calibration from logs: the DVL's mounting rotation, scale factor, lever arm and
// time offset, the position reference's lever arm (a GNSS antenna at the surface, a USBL
// transponder) and the pressure sensor's zero offset and scale, by batch nonlinear least squares
// (Ceres) against a position reference and the attitude source, after Kinsey & Whitcomb ("In situ
// alignment calibration of attitude and Doppler sensors for precision underwater vehicle
// navigation", IEEE JOE 2007): dead-reckon the vehicle with the DVL and the attitude, and choose
// the mounting that makes the dead-reckoned track agree with the reference fixes.
//
// Frames and conventions: NED world, FRD body; R(t) = body → NED from the attitude source (its own
// mounting already applied), ω(t) body rate (rad/s). The DVL's file mount (R_f, r_d) gives the true
// mount R_m = R_f · R_e with R_e the mounting error (a unit quaternion on a Ceres
// EigenQuaternionManifold, identity at the start; its roll, pitch, yaw are reported about the DVL's
// own axes). The DVL reads v_d(t_s) = (1 + s) R_mᵀ (Rᵀ v + ω × r_d) of the true time t = t_s − δ
// (stamp minus truth: the time offset δ > 0 when stamped late). So the CG moves by
//   ṗ(t) = R(t) [ R_m v_d(t + δ) / (1 + s) − ω(t) × r_d ],
// and a fix of the reference point at lever arm r_a is p(t_j) + R(t_j) r_a. Within a segment of
// continuous DVL data (gaps ≤ max_dvl_gap_s) the start position p₀ (north, east) is a nuisance
// parameter, and so is the dead-reckoning error's random walk b(t) (linear between knots, steps
// with the prior the DVL's and the heading's noise give; options knot_spacing_s); across segments
// nothing is shared but the calibration.
//
// Residuals (each whitened by its 1σ; a robust loss on each):
//   fix j (horizontal north, east):  p₀ + P(t_j) + (R_j r_a)_{NE} + b(t_j) − p_ref,j
//   depth window [t_a, t_b] (disjoint windows of depth samples):
//        d_b − d_a − (1 + k) [ΔP_z + (R_b r_p − R_a r_p)_z]
//        (σ² = 2σ_d² + (σ_v² + (|v| σ_att)²) Δt_dvl (t_b − t_a): the sensor noise and the
//        dead-reckoning noise over the window);
//   depth zero at a reference fix with a height (GNSS): d(t_j) − [(1 + k) z_p,j + b] with
//        z_p,j = z_ref,j + (R_j (r_p − r_a))_z the pressure port's depth from the antenna height
//        (z_ref = −(h − h_surface), the sea surface's ellipsoid height given);
//   weak priors on every estimated parameter (centred on the file's value): they keep a parameter
//        the log does not observe regular, so it comes out with σ ≈ its prior σ, not invented.
// The integral P(t) is linear in vec(R_m), r_d and (to first order) in δ − δ₀ about a
// linearisation point δ₀; the solve is repeated with δ₀ = the last estimate until δ settles, so the
// result is exact at convergence. The covariance is ceres::Covariance (the nuisance p₀ are
// marginalised), scaled up by the reduced χ² when that exceeds 1.
//
// Offline tool: allocates freely; bad input throws InputError naming what is missing.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvp/calibration/thrust_fit.hpp"  // RobustLoss
#include "mvp/core/rotation.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// The attitude source, in the body frame (its mounting applied), with the body rate.
struct AttitudeTrack {
  Eigen::VectorXd time_s;     ///< (n) strictly increasing, s
  Eigen::MatrixXd rpy_rad;    ///< (n, 3) body roll, pitch, yaw (ZYX), rad
  Eigen::MatrixXd rate_rad_s; ///< (n, 3) body angular rate p, q, r at those times, rad/s
  double roll_pitch_noise_rad = 0.0035;  ///< 1σ of roll and pitch per sample, rad
  double heading_noise_rad = 0.0035;     ///< 1σ of the heading per sample, rad
};

/// The DVL's valid bottom-track velocities, in its own frame, stamped as logged.
struct DvlTrack {
  Eigen::VectorXd time_s;        ///< (n) strictly increasing stamps, s
  Eigen::MatrixXd velocity_m_s;  ///< (n, 3) DVL frame, m/s
  double noise_m_s = 0.01;       ///< 1σ per axis, m/s (> 0)
  Pose mount;                    ///< the vehicle file's mount (body frame)
};

/// Position fixes of a point on the vehicle (a GNSS antenna, a USBL transponder).
struct PositionFixes {
  std::string name = "gps";
  Eigen::VectorXd time_s;           ///< (n) s
  Eigen::MatrixXd position_ned_m;   ///< (n, 3) NED m about the datum (z: only with height_std_m)
  Eigen::VectorXd horizontal_std_m; ///< (n) 1σ of north and of east, m (> 0)
  /// (n) 1σ of the height (z), m; empty or non-finite: no height (a USBL fix's depth is not used).
  Eigen::VectorXd height_std_m;
  Vector3 lever_arm_m = Vector3::Zero();  ///< the vehicle file's position of the point, body, m
};

/// The pressure sensor's depth, converted from pressure with the assumed density and atmosphere.
struct DepthTrack {
  Eigen::VectorXd time_s;   ///< (n) strictly increasing, s
  Eigen::VectorXd depth_m;  ///< (n) m, + down
  double noise_m = 0.01;    ///< 1σ per sample, m (> 0)
  Vector3 lever_arm_m = Vector3::Zero();  ///< the pressure port, body, m
};

struct SensorCalibrationOptions {
  bool dvl_rotation = true, dvl_scale = true, dvl_time_offset = true;
  /// The fixes see only the DVL's position relative to the reference point (∫ R (ω × r_d) dt =
  /// R r_d + const, as the antenna's R r_a): estimating both lever arms leaves their sum to the
  /// priors. Off: r_d is held at the file's value (measure it on the drawing), r_a is estimated.
  bool dvl_lever_arm = false;
  bool reference_lever_arm = true;
  /// The vertical components of the lever arms: on a level vehicle the antenna's height cannot be
  /// told from the depth zero, nor the DVL's from anything; off: held at the file's values.
  bool vertical_lever_arms = false;
  bool depth_offset = true, depth_scale = true;
  RobustLoss loss = RobustLoss::huber;
  double loss_scale = 3.0;          ///< in σ of each residual
  double max_time_offset_s = 1.0;   ///< bound on |δ|, s
  double max_scale = 0.2;           ///< bound on |s| and |k|
  double max_dvl_gap_s = 2.0;       ///< a longer gap in the DVL data ends a segment, s
  /// Length of each depth window, s: what the pitch and the depth scale do to a window grows with
  /// its length, the noise of its two depth samples does not, until the dead reckoning's own noise
  /// (q T) takes over (near 10 s for a 1 cm sensor and a 0.01 m/s DVL at 5 Hz).
  double depth_window_s = 10.0;
  double min_fixes = 20;            ///< fewer fixes (in all): InputError
  int time_offset_iterations = 4;   ///< re-linearisations about the last δ
  /// Knots of the dead-reckoning error's random walk (north, east) every this many seconds of
  /// each segment (≤ 0: none): the DVL's and the heading's white noise integrate into a walk of
  /// variance q t, q = (σ_v² + (v σ_ψ)²) Δt_dvl (v the median DVL speed), which the fixes would
  /// otherwise read as a mounting error, with σ too small. walk_scale multiplies its 1σ.
  double knot_spacing_s = 10.0;
  double walk_scale = 1.0;
  /// The sea surface's height in the reference's height datum (GNSS: above the ellipsoid, as the
  /// fixes' z is −(h − datum h)): z_ref = 0 at the surface. The depth zero needs it.
  double surface_z_m = 0.0;
  // Weak priors (1σ) on each estimated parameter, about the file's value:
  double prior_rotation_rad = 0.17;   ///< per axis (~10°)
  double prior_scale = 0.05;
  double prior_lever_arm_m = 0.5;     ///< per axis
  double prior_time_offset_s = 0.5;
  double prior_depth_offset_m = 1.0;
  double prior_depth_scale = 0.05;
};

/// One calibrated quantity (a scalar: vectors are given per axis).
struct CalibrationParameter {
  std::string name;      ///< e.g. dvl.roll, dvl.scale, gps.lever_arm_x, depth.offset
  std::string unit;      ///< rad, 1, m, s
  double nominal = 0.0;  ///< the vehicle file's value (0 for errors)
  double estimate = 0.0;
  double std = 0.0;      ///< posterior 1σ (0: held fixed)
  double prior_std = 0.0;
  bool estimated = false;
};

struct SensorCalibrationResult {
  std::vector<CalibrationParameter> parameters;  ///< in a fixed order (header comment)
  Eigen::MatrixXd correlation;   ///< between the parameters (identity rows for fixed ones)
  Quaternion dvl_mount_orientation = Quaternion::Identity();  ///< R_f · R_e: the new DVL mount
  Vector3 dvl_error_rpy_rad = Vector3::Zero();
  double dvl_scale = 0.0, dvl_time_offset_s = 0.0;
  Vector3 dvl_lever_arm_m = Vector3::Zero();
  std::vector<Vector3> reference_lever_arm_m;  ///< per PositionFixes, in the order given
  double depth_offset_m = 0.0, depth_scale = 0.0;
  double variance_factor = 1.0;  ///< reduced χ² of the fit (the covariance is scaled by max(1, it))
  // Per fix (all references, in order): time, reference (north, east), the dead-reckoned point
  // before (file mountings) and after (NaN for a fix outside the DVL data once shifted by the
  // estimated time offset), and the segment.
  Eigen::VectorXd fix_time_s;
  Eigen::MatrixXd fix_reference_ne, fix_before_ne, fix_after_ne;
  Eigen::VectorXi fix_segment;
  Eigen::VectorXi fix_source;    ///< which PositionFixes
  // Per depth window: its end time, the residual before and after (m).
  Eigen::VectorXd depth_window_time_s, depth_window_before_m, depth_window_after_m;
  Eigen::VectorXd depth_zero_time_s, depth_zero_before_m, depth_zero_after_m;
  int segments = 0;
  int iterations = 0;
  bool converged = false;
  std::string message;
};

/// The batch calibration above. Throws InputError naming what is missing or malformed: arrays of
/// mismatched shapes, times not increasing, fewer than min_fixes fixes inside the DVL data, no
/// motion (the fixes span < 5 m), no depth data when a depth parameter is asked for.
SensorCalibrationResult calibrate_sensors(const AttitudeTrack& attitude, const DvlTrack& dvl,
                                          const std::vector<PositionFixes>& references,
                                          const DepthTrack* depth,
                                          const SensorCalibrationOptions& options = {});

}  // namespace mvp
