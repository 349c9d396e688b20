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
  Eigen::VectorXd depth_window_sigma_m;  ///< each window's modelled 1σ, m
  /// The reduced χ² of each group of residuals at the solution: fixes, depth windows, depth zeros
  /// (each ≈ 1 when its noise model is right; NaN for an empty group).
  double chi2_fixes = 0.0, chi2_windows = 0.0, chi2_zeros = 0.0;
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

// ---- the magnetometer ------------------------------------------------------------------------------
//
// A 3-axis magnetometer reads m = W R_mᵀ Rᵀ B_ned + h + n (sensor frame, T): W the soft iron
// (symmetric positive definite: the vehicle's soft iron as the sensor sees it), h the hard iron,
// R_m = R_f R_e its true mount (the file's followed by the error R_e), R the attitude, B_ned the
// Earth's field. Two stages:
//   1. the ellipsoid: c = M (m − h) lies on the sphere |c| = F (the field's intensity), with
//      M = W⁻¹ = L Lᵀ, L lower triangular with exp() on its diagonal, so M is positive definite by
//      construction; residual (|M (m_k − h)| − F) / (σ_n |Mᵀ ĉ_k|) per sample (the sensor's noise
//      carried through M, so the fit is not drawn to a small M), a robust loss. It needs the
//      field in several directions of the sensor frame: a level turn sweeps only a cone about the
//      vertical, so W's vertical row and h_z need turns at several pitch (or roll) angles. Weak
//      priors (h about 0 with 2F per axis, M about F/rms|m − h₀| · I with 0.3 per entry of L) keep
//      an unobserved term regular, with σ ≈ its prior's.
//      Its start is the attitude-aided linear least squares m_k = G R_kᵀ B + h (convex), W the
//      symmetric positive-definite polar factor of G: an ellipsoid fit alone, started from the
//      mean or an algebraic quadric, can settle in a wrong minimum when the samples cover a cap of
//      the sphere only (the field 19.5° off the vertical at I = 70.5°).
//   2. the rotation to the body (through the attitude source, its own mount applied), jointly with
//      the ellipsoid's h and L: m_k against W R_eᵀ R_fᵀ R_kᵀ B(D, I) + h with the declination D
//      given (GeographicLib's model or the user's) and the inclination I estimated; each residual
//      in the sensor's frame, whitened by the magnetometer's noise plus the attitude's (roll/pitch
//      and heading 1σ) mapped through the field at the current estimate (with a fixed mapping
//      the attitude's noise would bias the fit like a noisy regressor). The attitude pins what the
//      ellipsoid alone cannot; what a level turn leaves (h_z against W_zz, the horizontal hard
//      iron against the mount's tilt) shows as σ and correlation. The reported σ are this fit's.
// The heading correction: the magnetometer's tilt-compensated heading (roll and pitch from the
// attitude source) ψ_m = atan2(−b_y, b_x) + D of b = Ry(θ) Rx(φ) R_m c, before (the file's mount,
// no iron correction) and after, against the attitude source's heading.
// Covariances: ceres::Covariance of each stage, scaled by its reduced χ² when above 1.

/// A magnetometer's raw samples, in its own frame.
struct MagnetometerTrack {
  Eigen::VectorXd time_s;   ///< (n) strictly increasing, s
  Eigen::MatrixXd field_T;  ///< (n, 3) sensor frame, T
  double noise_T = 1e-7;    ///< 1σ per axis, T (> 0)
  Pose mount;               ///< the vehicle file's mount (body frame)
};

struct MagnetometerCalibrationOptions {
  double field_T = 50e-6;         ///< the Earth's field intensity F (the sphere's radius), T (> 0)
  double declination_rad = 0.0;   ///< D, east of true north positive
  double inclination_rad = 1.2;   ///< I: the start and the prior's centre, rad
  double prior_inclination_rad = 0.1;  ///< 1σ of the inclination's prior (wide when I is not known)
  bool rotation = true;           ///< stage 2 (the mount rotation against the attitude)
  RobustLoss loss = RobustLoss::huber;
  double loss_scale = 3.0;        ///< in σ of each residual
  double prior_rotation_rad = 0.17;  ///< per axis (~10°)
  int min_samples = 100;          ///< fewer magnetometer samples inside the attitude data: InputError
};

struct MagnetometerCalibrationResult {
  Vector3 hard_iron_T = Vector3::Zero();           ///< h, sensor frame, T
  Matrix3 soft_iron = Matrix3::Identity();         ///< W (symmetric positive definite)
  Matrix3 correction = Matrix3::Identity();        ///< M = W⁻¹: c = M (m − h)
  Quaternion mount_orientation = Quaternion::Identity();  ///< R_f R_e: the new mount
  Vector3 mount_error_rpy_rad = Vector3::Zero();
  double inclination_rad = 0.0;
  /// magnetometer.hard_iron_{x,y,z} (T), magnetometer.soft_iron_{xx,yy,zz,xy,xz,yz} (W − I; the
  /// prior σ given is about that of the prior on L), magnetometer.roll, .pitch, .yaw (R_e),
  /// magnetometer.inclination (rad): estimates with σ and prior σ.
  std::vector<CalibrationParameter> parameters;
  Eigen::MatrixXd correlation;
  Eigen::VectorXd time_s;                  ///< the samples used (inside the attitude data), s
  Eigen::MatrixXd raw_T, calibrated_T;     ///< (n, 3) m and M (m − h), sensor frame, T
  /// Tilt-compensated heading (declination applied) before and after, and the attitude's, rad.
  Eigen::VectorXd heading_before_rad, heading_after_rad, heading_reference_rad;
  double radius_rms_before_T = 0.0, radius_rms_after_T = 0.0;  ///< RMS of |m − h| − F: h = 0, M = I vs calibrated
  double variance_factor_ellipsoid = 1.0, variance_factor_rotation = 1.0;
  bool converged = false;
  std::string message;
};

/// The two-stage magnetometer calibration above. Throws InputError for shapes, times, a noise not
/// > 0, F not > 0, or fewer than min_samples samples inside the attitude data.
MagnetometerCalibrationResult calibrate_magnetometer(const AttitudeTrack& attitude, const MagnetometerTrack& mag,
                                                     const MagnetometerCalibrationOptions& options = {});

}  // namespace mvp
