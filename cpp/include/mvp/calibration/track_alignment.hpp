#pragma once
// 2-D track-to-track alignment: the rotation, scale, translation and time offset that carry one
// horizontal track (a dead-reckoned one, say) onto a reference track (USBL or GNSS fixes), for
// logs where only tracks exist. Robust to acoustic outliers, with the 1σ of every estimate.
//
// Model (north, east, m; times s): the track sample stamped t shows the vehicle at the true time
// t − δ (δ: the track's stamp minus the reference's clock, > 0 when the track is stamped late or
// lags), and a reference fix at τ_j is
//     p_ref,j = s R(θ) p_track(τ_j + δ) + T + noise,   R(θ) = [cos θ  −sin θ; sin θ  cos θ],
// with p_track linear between the track's samples, θ the rotation from the track's frame to the
// reference's, positive clockwise seen from above (about NED +z: north turns toward east), s the
// scale and T = (north, east) the translation. Without times, row k of the track pairs with row k
// of the reference and δ is not estimated.
//
// How: for δ on a grid over ±max_time_offset_s, the closed-form similarity (complex least squares,
// iteratively reweighted with Cauchy weights) and the median residual; the best δ starts a Ceres
// refinement of (θ, s, T, δ) with a robust loss on each fix's whitened residual, the fix noise σ
// given or taken from the residuals (MAD); the covariance is ceres::Covariance scaled up by the
// inliers' reduced χ² when that exceeds 1. Fixes beyond outlier_sigmas σ after the fit are
// outliers (reported, and down-weighted by the loss rather than dropped).
//
// Offline tool: allocates freely; bad input throws InputError naming the field.

#include <string>

#include <Eigen/Core>

#include "mvp/calibration/thrust_fit.hpp"  // RobustLoss

namespace mvp {

/// Horizontal positions in one frame, optionally timed.
struct HorizontalTrack {
  Eigen::VectorXd time_s;  ///< (n) strictly increasing, s; empty: untimed (paired by row)
  Eigen::MatrixXd ne_m;    ///< (n, 2) north, east, m
};

struct TrackAlignmentOptions {
  bool estimate_time_offset = true;  ///< with timed tracks only
  double max_time_offset_s = 10.0;   ///< |δ| searched and bounded, s (> 0)
  /// A fix is used where the track has samples on both sides of τ + δ at most this far apart, s.
  double max_track_gap_s = 5.0;
  RobustLoss loss = RobustLoss::cauchy;
  double loss_scale = 2.0;           ///< of the robust loss, in units of σ
  double noise_m = 0.0;              ///< 1σ of a fix per axis, m; 0: estimated (MAD of the residuals)
  double outlier_sigmas = 4.0;       ///< residual norm beyond this × σ after the fit: an outlier
  int min_pairs = 10;                ///< fewest fixes overlapping the track
};

struct TrackAlignment {
  double rotation_rad = 0.0;         ///< θ, track frame -> reference frame, clockwise from above
  double scale = 1.0;                ///< s
  Eigen::Vector2d translation_m = Eigen::Vector2d::Zero();  ///< T (north, east), m
  double time_offset_s = 0.0;        ///< δ (0 when not estimated)
  bool time_offset_estimated = false;
  double rotation_std_rad = 0.0, scale_std = 0.0, time_offset_std_s = 0.0;
  Eigen::Vector2d translation_std_m = Eigen::Vector2d::Zero();
  /// Correlations of (θ, s, T_n, T_e, δ) (δ's row and column 0 when not estimated).
  Eigen::Matrix<double, 5, 5> correlation = Eigen::Matrix<double, 5, 5>::Identity();
  double noise_m = 0.0;              ///< the fix σ used, m (given or estimated)
  double chi2_scale = 1.0;           ///< the factor applied to the covariance (≥ 1)
  int pairs = 0;                     ///< fixes used (overlapping the track)
  int outliers = 0;                  ///< of those, beyond outlier_sigmas σ
  /// Residual RMS over the pairs, m, with the identity (θ = 0, s = 1, T = 0, δ = 0) and, over
  /// the inliers, with the estimate; and the estimate's median residual over all pairs.
  double rms_before_m = 0.0, rms_after_m = 0.0, median_after_m = 0.0;
  Eigen::VectorXd residual_m;        ///< (reference rows) |residual| after, m; NaN where unused
  Eigen::VectorXi outlier;           ///< (reference rows) 1 for an outlier, 0 otherwise (and unused)
  int iterations = 0;
  std::string termination;           ///< Ceres' report line
};

/// Aligns `track` onto `reference` (model above). InputError naming the field for shapes, NaN,
/// times not increasing, too few overlapping fixes or bad options.
TrackAlignment align_tracks(const HorizontalTrack& track, const HorizontalTrack& reference,
                            const TrackAlignmentOptions& options = {});

/// `track` carried into the reference's frame by `a`: s R(θ) p + T at each row (its own times;
/// the time offset only relabels them: the aligned sample stamped t is the vehicle at t − δ).
Eigen::MatrixXd apply_alignment(const TrackAlignment& a, const Eigen::MatrixXd& ne_m);

}  // namespace mvp
