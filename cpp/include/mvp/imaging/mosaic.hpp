#pragma once
// Photomosaics of downward-looking survey frames, optionally aided by the vehicle's navigation.
//
// Frames (8-bit, grey or RGB, all of one size) are placed on a flat mosaic plane by a similarity
// transform each, T_k: frame pixel -> mosaic-plane pixel (for a downward camera over a flat seafloor
// at a near-constant altitude, a similarity is the frame-to-ground map up to small tilt effects).
//
// 1. Features: ORB keypoints and binary descriptors (OpenCV features2d) on the grey, CLAHE-equalised
//    frame (the equalisation lifts the contrast of low-texture frames so FAST finds corners at all).
// 2. Pairs: with a navigation prior P_k (frame pixel -> mosaic pixel, from the poses, the camera's
//    mounting and intrinsics), every pair whose predicted footprints overlap by at least
//    `min_overlap` (of the smaller footprint) is matched, and a match of keypoint q in frame i is
//    only sought among keypoints of frame j within `prior_radius_px` of P_j^-1 P_i q: the prior seeds
//    and constrains the matching, which is what lets frames of little texture still match. Without
//    a prior, consecutive frames are matched unconstrained, the chain of those pairs gives a first
//    placement, and the pairs that placement shows to overlap are matched (unconstrained) as well,
//    so that loops can close.
// 3. Each pair's matches (Lowe's ratio test, `match_ratio`) are verified by RANSAC (calib3d) for a
//    similarity or a homography (`pair_model`) with `ransac_threshold_px`; a pair with fewer than
//    `min_inliers` inliers, with inliers fewer than `inlier_fraction` of its candidates (the
//    inlier-share test of Brown & Lowe, "Automatic panoramic image stitching using invariant
//    features", IJCV 2007, without their offset of 8, which refuses true low-texture pairs), or,
//    with a prior, whose verified transform moves the frame centre more than `prior_radius_px`
//    from the prediction, is dropped.
// 4. Global adjustment (Ceres, Levenberg-Marquardt): the similarities of all frames minimise
//      sum over inlier pairs  huber(|T_i(p_i) - T_j(p_j)|² / s_ij², huber_px)
//    + sum over frames  |(T_k(c) - P_k(c)) / prior_sigma_px|² + ((θ_k - θ_Pk) / prior_heading_sigma_rad)²
//                       + (ln(s_k / s_Pk) / prior_scale_sigma)²
//    (s_ij the pair's mean scale, so the first sum is in frame pixels and shrinking the mosaic does
//    not lower it; c the frame centre, θ and s a similarity's rotation and scale, P_k taken as its
//    nearest similarity; the second sum only with a prior; without one, the first frame of the
//    largest connected set of frames is held fixed and frames outside that set are left unplaced).
//    Heading and scale have their own sigmas because navigation knows them far better than where
//    the vehicle is: without them a loop of pairs that share a bias closes by bending and
//    shrinking the frames, which explains the pairs better than the true placement does.
// 5. Composite (OpenCV stitching): each frame warped onto the canvas (canvas_scale output px per
//    mosaic px), block gain exposure compensation, seams by dynamic programming on colour and
//    gradient, multi-band blending (`blend_bands` bands; 0: feathering).
//
// Offline tool: allocates freely. Bad input throws InputError (`path = value: expected`).

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mvp {

/// The transform fitted to each pair's matches by RANSAC.
enum class PairModel { similarity, homography };

/// Settings of build_mosaic() and of its stages.
struct MosaicSettings {
  int max_features = 3000;            ///< ORB keypoints per frame, >= 10
  double match_ratio = 0.8;           ///< Lowe's ratio test threshold, in (0, 1]
  double ransac_threshold_px = 3.0;   ///< RANSAC inlier distance, px, > 0
  int min_inliers = 20;               ///< inliers for a pair to count, >= 4
  /// Share of a pair's candidates (the matches RANSAC was given) that must be inliers, in [0, 1).
  /// A false pair on faint texture gathers its few inliers from many chance candidates (14-20 %
  /// on the synthetic sand), a true one keeps a larger share (27-44 % there, more on texture).
  double inlier_fraction = 0.25;
  PairModel pair_model = PairModel::similarity;
  double prior_radius_px = 80.0;      ///< prior-constrained search radius, px, > 0
  double prior_sigma_px = 20.0;       ///< 1-sigma of the navigation prior's position, mosaic px, > 0
  /// 1-sigma of the prior's heading (the frame's rotation on the plane), rad, > 0: an AHRS
  /// heading is good to a degree or two where the position has drifted by metres.
  double prior_heading_sigma_rad = 0.03;
  /// 1-sigma of the prior's scale, relative, > 0: the altitude the DVL measures (2 % at 3 m).
  double prior_scale_sigma = 0.02;
  double min_overlap = 0.15;          ///< footprint overlap of a candidate pair, in (0, 1]
  double huber_px = 2.0;              ///< scale of the adjustment's robust (Huber) loss, px, > 0
  int max_pair_points = 300;          ///< inliers per pair kept for the adjustment, >= 4
  int max_iterations = 200;           ///< Levenberg-Marquardt iterations, >= 1
  double canvas_scale = 1.0;          ///< output px per mosaic-plane px, in (0, 4]
  int blend_bands = 5;                ///< multi-band blending bands, 0 (feather) ... 10
  bool exposure_compensation = true;  ///< block gain compensation before blending
  bool find_seams = true;             ///< dynamic-programming seams before blending

  /// Throws InputError naming the first bad field (`settings.min_inliers = 2: must be >= 4`).
  void validate() const;
};

/// ORB keypoints and descriptors of one frame.
struct FrameFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  ///< CV_8U, one row per keypoint
};

/// One verified pair: h_ij maps frame-j pixels into frame-i pixels.
struct PairMatch {
  int i = 0;
  int j = 0;
  cv::Matx33d h_ij = cv::Matx33d::eye();
  std::vector<cv::Point2d> points_i;  ///< inlier correspondences, frame-i pixels
  std::vector<cv::Point2d> points_j;  ///< ... and the same points in frame j
  int candidates = 0;                 ///< matches that passed the ratio test (RANSAC's input)
  double rms_px = 0.0;                ///< RMS of |p_i - h_ij p_j| over the inliers, px
  bool constrained = false;           ///< matched with the prior's search radius
};

/// The placement of every frame after the global adjustment.
struct MosaicAdjustment {
  std::vector<cv::Matx33d> transforms;  ///< frame pixel -> mosaic-plane pixel (similarities)
  std::vector<bool> placed;             ///< false: the frame is in no registered set (no prior)
  double mean_error_px = 0.0;  ///< mean |T_i(p_i) - T_j(p_j)| over all inliers after adjustment
  double rms_error_px = 0.0;   ///< RMS of the same
  double initial_rms_px = 0.0; ///< RMS of the same at the initial placement
  int residual_pairs = 0;      ///< correspondences in the adjustment
  int iterations = 0;
};

/// A composite image and where it lies on the mosaic plane.
struct MosaicImage {
  cv::Mat image;    ///< CV_8UC3 (channel order as the frames'), 0 outside the frames
  cv::Mat mask;     ///< CV_8U, 255 where a frame covers the canvas
  cv::Point2d origin;  ///< mosaic-plane coordinates of output pixel (0, 0)'s top-left corner
  double scale = 1.0;  ///< output px per mosaic-plane px
};

/// Everything build_mosaic() found.
struct MosaicResult {
  MosaicAdjustment adjustment;
  std::vector<PairMatch> pairs;  ///< the verified pairs
  int attempted_pairs = 0;       ///< pairs matched (verified or not)
  MosaicImage composite;
};

/// Progress: stage name ("features", "pairs", "adjustment", "composite"), done, total.
using MosaicProgress = std::function<void(const std::string& stage, int done, int total)>;

/// Frame checks shared by every entry point: at least 2 frames, each CV_8UC1 or CV_8UC3, all of
/// the size and channel count of frames[0]. Throws InputError naming `frames[k]`.
void check_frames(const std::vector<cv::Mat>& frames);

/// ORB features of one 8-bit grey or RGB frame.
FrameFeatures detect_features(const cv::Mat& frame, const MosaicSettings& settings);

/// Matches two frames' features and verifies the matches by RANSAC. `prior_ij` (frame j -> frame
/// i pixels), if given, constrains the matching (see the header comment). Returns false (and
/// leaves `out` with the candidates count) when the pair does not verify.
bool match_pair(const FrameFeatures& fi, const FrameFeatures& fj, const cv::Size& frame_size,
                const MosaicSettings& settings, const cv::Matx33d* prior_ij, PairMatch& out);

/// Overlap of two frames of `frame_size` placed by `a` and `b` (frame -> plane), as a fraction of
/// the smaller footprint, in [0, 1].
double footprint_overlap(const cv::Matx33d& a, const cv::Matx33d& b, const cv::Size& frame_size);

/// Similarity closest (least squares on the 4 corners and the centre) to a frame -> plane map.
cv::Matx33d nearest_similarity(const cv::Matx33d& h, const cv::Size& frame_size);

/// Global adjustment of `num_frames` frames from verified pairs (see the header comment).
/// `initial` (num_frames transforms) is the starting point; `priors` (num_frames, or empty for none)
/// the navigation prior. Frames in no pair and without a prior stay unplaced.
MosaicAdjustment adjust_mosaic(int num_frames, const cv::Size& frame_size,
                               const std::vector<PairMatch>& pairs,
                               const std::vector<cv::Matx33d>& initial,
                               const std::vector<cv::Matx33d>& priors,
                               const MosaicSettings& settings);

/// Warps, compensates, seams and blends the placed frames. Throws InputError when the canvas would
/// exceed kMaxMosaicPixels.
MosaicImage compose_mosaic(const std::vector<cv::Mat>& frames,
                           const std::vector<cv::Matx33d>& transforms,
                           const std::vector<bool>& placed, const MosaicSettings& settings);

/// Largest composite canvas, px (about 16k x 16k).
inline constexpr double kMaxMosaicPixels = 2.7e8;

/// The whole pipeline. `priors`: empty (no navigation) or one frame -> mosaic-plane transform per
/// frame. Throws InputError for bad frames or priors, and when no pair of frames overlaps.
MosaicResult build_mosaic(const std::vector<cv::Mat>& frames,
                          const std::vector<cv::Matx33d>& priors,
                          const MosaicSettings& settings = {},
                          const MosaicProgress& progress = {}, bool compose = true);

}  // namespace mvp
