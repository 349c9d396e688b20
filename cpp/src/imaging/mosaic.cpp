#include "mvp/imaging/mosaic.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>

#include <ceres/ceres.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/stitching/detail/blenders.hpp>
#include <opencv2/stitching/detail/exposure_compensate.hpp>
#include <opencv2/stitching/detail/seam_finders.hpp>

#include "mvp/core/error.hpp"

namespace mvp {

namespace {

std::string size_text(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + "x" + std::to_string(m.channels());
}

void require(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok) throw InputError("settings." + field, format_number(value), rule);
}

cv::Point2d apply(const cv::Matx33d& h, const cv::Point2d& p) {
  const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
  return {(h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2)) / w, (h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2)) / w};
}

// The 4 corners and the centre of a frame, px.
std::vector<cv::Point2d> frame_points(const cv::Size& s) {
  const double w = s.width, h = s.height;
  return {{0, 0}, {w, 0}, {w, h}, {0, h}, {w / 2, h / 2}};
}

cv::Mat grey_of(const cv::Mat& frame) {
  cv::Mat grey;
  if (frame.channels() == 3) cv::cvtColor(frame, grey, cv::COLOR_RGB2GRAY);
  else grey = frame;
  return grey;
}

// Similarity parameters s = (a, b, tx, ty) about the frame centre c: T(p) = [a -b; b a](p - c) + t.
struct Similarity {
  double s[4];
};

cv::Matx33d matrix_of(const Similarity& p, const cv::Point2d& c) {
  const double a = p.s[0], b = p.s[1];
  return {a, -b, p.s[2] - a * c.x + b * c.y, b, a, p.s[3] - b * c.x - a * c.y, 0, 0, 1};
}

Similarity similarity_of(const cv::Matx33d& m, const cv::Point2d& c) {
  // m assumed a similarity: a = m00, b = m10, t = m(c).
  const cv::Point2d t = apply(m, c);
  return {{m(0, 0), m(1, 0), t.x, t.y}};
}

struct MatchResidual {
  double xi, yi, xj, yj;  // centred frame coordinates
  // The distance on the plane divided by the pair's mean scale (plane px per frame px): in frame
  // pixels, so that shrinking the whole mosaic does not lower the cost (the plane distance alone
  // is smallest with every frame shrunk to a point).
  template <typename T>
  bool operator()(const T* si, const T* sj, T* r) const {
    using std::sqrt;
    const T scale = T(0.5) * (sqrt(si[0] * si[0] + si[1] * si[1]) + sqrt(sj[0] * sj[0] + sj[1] * sj[1]));
    r[0] = ((si[0] * xi - si[1] * yi + si[2]) - (sj[0] * xj - sj[1] * yj + sj[2])) / scale;
    r[1] = ((si[1] * xi + si[0] * yi + si[3]) - (sj[1] * xj + sj[0] * yj + sj[3])) / scale;
    return true;
  }
};

// The navigation prior of one frame: its centre's position, its heading and its scale, each in
// units of its own sigma (the prior as its nearest similarity: centre t, rotation theta, scale).
struct PriorResidual {
  double tx, ty, theta, log_scale;
  double inv_sigma_px, inv_sigma_rad, inv_sigma_scale;
  template <typename T>
  bool operator()(const T* s, T* r) const {
    using std::atan2;
    using std::log;
    r[0] = (s[2] - tx) * inv_sigma_px;
    r[1] = (s[3] - ty) * inv_sigma_px;
    // The heading difference as the angle of the prior's rotation undone, in (-pi, pi].
    const double c = std::cos(theta), sn = std::sin(theta);
    r[2] = atan2(c * s[1] - sn * s[0], c * s[0] + sn * s[1]) * inv_sigma_rad;
    r[3] = (T(0.5) * log(s[0] * s[0] + s[1] * s[1]) - log_scale) * inv_sigma_scale;
    return true;
  }
};

void pair_errors(const std::vector<PairMatch>& pairs, const std::vector<cv::Matx33d>& t,
                 const std::vector<bool>& placed, double& mean, double& rms, int& count) {
  double sum = 0.0, sum2 = 0.0;
  count = 0;
  for (const auto& pm : pairs) {
    if (!placed[pm.i] || !placed[pm.j]) continue;
    for (std::size_t k = 0; k < pm.points_i.size(); ++k) {
      const cv::Point2d d = apply(t[pm.i], pm.points_i[k]) - apply(t[pm.j], pm.points_j[k]);
      const double e = std::hypot(d.x, d.y);
      sum += e;
      sum2 += e * e;
      ++count;
    }
  }
  mean = count ? sum / count : 0.0;
  rms = count ? std::sqrt(sum2 / count) : 0.0;
}

}  // namespace

void MosaicSettings::validate() const {
  require(max_features >= 10, "max_features", max_features, "must be >= 10");
  require(match_ratio > 0.0 && match_ratio <= 1.0, "match_ratio", match_ratio, "must be in (0, 1]");
  require(ransac_threshold_px > 0.0 && std::isfinite(ransac_threshold_px), "ransac_threshold_px",
          ransac_threshold_px, "must be > 0");
  require(min_inliers >= 4, "min_inliers", min_inliers, "must be >= 4");
  require(inlier_fraction >= 0.0 && inlier_fraction < 1.0, "inlier_fraction", inlier_fraction,
          "must be in [0, 1)");
  require(prior_radius_px > 0.0 && std::isfinite(prior_radius_px), "prior_radius_px",
          prior_radius_px, "must be > 0");
  require(prior_sigma_px > 0.0 && std::isfinite(prior_sigma_px), "prior_sigma_px", prior_sigma_px,
          "must be > 0");
  require(prior_heading_sigma_rad > 0.0 && std::isfinite(prior_heading_sigma_rad),
          "prior_heading_sigma_rad", prior_heading_sigma_rad, "must be > 0");
  require(prior_scale_sigma > 0.0 && std::isfinite(prior_scale_sigma), "prior_scale_sigma",
          prior_scale_sigma, "must be > 0");
  require(min_overlap > 0.0 && min_overlap <= 1.0, "min_overlap", min_overlap, "must be in (0, 1]");
  require(huber_px > 0.0 && std::isfinite(huber_px), "huber_px", huber_px, "must be > 0");
  require(max_pair_points >= 4, "max_pair_points", max_pair_points, "must be >= 4");
  require(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  require(canvas_scale > 0.0 && canvas_scale <= 4.0, "canvas_scale", canvas_scale, "must be in (0, 4]");
  require(blend_bands >= 0 && blend_bands <= 10, "blend_bands", blend_bands, "must be in 0 ... 10");
}

void check_frames(const std::vector<cv::Mat>& frames) {
  if (frames.size() < 2)
    throw InputError("frames", std::to_string(frames.size()) + " frame(s)",
                     "expected at least 2 frames");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const cv::Mat& f = frames[k];
    const std::string name = "frames[" + std::to_string(k) + "]";
    if (f.empty()) throw InputError(name, "empty", "expected an image");
    if (f.depth() != CV_8U || (f.channels() != 1 && f.channels() != 3))
      throw InputError(name, "type " + cv::typeToString(f.type()), "expected 8-bit grey or RGB");
    if (f.size() != frames[0].size() || f.channels() != frames[0].channels())
      throw InputError(name, size_text(f),
                       "expected the size of frames[0], " + size_text(frames[0]));
    if (f.cols < 32 || f.rows < 32)
      throw InputError(name, size_text(f), "expected at least 32x32 px");
  }
}

FrameFeatures detect_features(const cv::Mat& frame, const MosaicSettings& settings) {
  cv::Mat grey = grey_of(frame), eq;
  cv::createCLAHE(3.0, cv::Size(8, 8))->apply(grey, eq);
  auto orb = cv::ORB::create(settings.max_features, 1.2f, 8, 19, 0, 2, cv::ORB::HARRIS_SCORE, 31, 5);
  FrameFeatures f;
  orb->detectAndCompute(eq, cv::noArray(), f.keypoints, f.descriptors);
  return f;
}

double footprint_overlap(const cv::Matx33d& a, const cv::Matx33d& b, const cv::Size& frame_size) {
  std::vector<cv::Point2f> qa, qb, inter;
  const auto pts = frame_points(frame_size);
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d pa = apply(a, pts[k]), pb = apply(b, pts[k]);
    qa.emplace_back(static_cast<float>(pa.x), static_cast<float>(pa.y));
    qb.emplace_back(static_cast<float>(pb.x), static_cast<float>(pb.y));
  }
  // Convex hulls so that a mirrored or degenerate placement still gives a proper polygon.
  std::vector<cv::Point2f> ha, hb;
  cv::convexHull(qa, ha);
  cv::convexHull(qb, hb);
  const double area_a = cv::contourArea(ha), area_b = cv::contourArea(hb);
  if (!(area_a > 0.0) || !(area_b > 0.0)) return 0.0;
  const double area = cv::intersectConvexConvex(ha, hb, inter, true);
  return std::clamp(area / std::min(area_a, area_b), 0.0, 1.0);
}

cv::Matx33d nearest_similarity(const cv::Matx33d& h, const cv::Size& frame_size) {
  std::vector<cv::Point2f> src, dst;
  for (const auto& p : frame_points(frame_size)) {
    const cv::Point2d q = apply(h, p);
    src.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
    dst.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  }
  // Closed-form least squares for [a -b tx; b a ty] (Umeyama without the reflection case).
  double mx = 0, my = 0, mu = 0, mv = 0;
  const double n = static_cast<double>(src.size());
  for (std::size_t k = 0; k < src.size(); ++k) {
    mx += src[k].x; my += src[k].y; mu += dst[k].x; mv += dst[k].y;
  }
  mx /= n; my /= n; mu /= n; mv /= n;
  double sxx = 0, sab = 0, sba = 0;
  for (std::size_t k = 0; k < src.size(); ++k) {
    const double x = src[k].x - mx, y = src[k].y - my, u = dst[k].x - mu, v = dst[k].y - mv;
    sxx += x * x + y * y;
    sab += x * u + y * v;
    sba += x * v - y * u;
  }
  const double a = sab / sxx, b = sba / sxx;
  return {a, -b, mu - a * mx + b * my, b, a, mv - b * mx - a * my, 0, 0, 1};
}

bool match_pair(const FrameFeatures& fi, const FrameFeatures& fj, const cv::Size& frame_size,
                const MosaicSettings& settings, const cv::Matx33d* prior_ij, PairMatch& out) {
  out.candidates = 0;
  out.constrained = prior_ij != nullptr;
  out.points_i.clear();
  out.points_j.clear();
  if (fi.keypoints.size() < 2 || fj.keypoints.size() < 2) return false;
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> knn;
  if (prior_ij) {
    // Query: frame i; train: frame j. Only keypoints of j near the prior's prediction.
    const cv::Matx33d h_ji = prior_ij->inv();
    const double r2 = settings.prior_radius_px * settings.prior_radius_px;
    cv::Mat mask(static_cast<int>(fi.keypoints.size()), static_cast<int>(fj.keypoints.size()), CV_8U);
    for (int a = 0; a < mask.rows; ++a) {
      const cv::Point2d pred = apply(h_ji, cv::Point2d(fi.keypoints[a].pt));
      auto* row = mask.ptr<unsigned char>(a);
      for (int b = 0; b < mask.cols; ++b) {
        const double dx = fj.keypoints[b].pt.x - pred.x, dy = fj.keypoints[b].pt.y - pred.y;
        row[b] = dx * dx + dy * dy <= r2 ? 1 : 0;
      }
    }
    matcher.knnMatch(fi.descriptors, fj.descriptors, knn, 2, mask, false);
  } else {
    matcher.knnMatch(fi.descriptors, fj.descriptors, knn, 2);
  }
  std::vector<cv::Point2f> pi, pj;
  for (const auto& m : knn) {
    if (m.empty()) continue;
    if (m.size() >= 2 && !(m[0].distance < settings.match_ratio * m[1].distance)) continue;
    pi.push_back(fi.keypoints[m[0].queryIdx].pt);
    pj.push_back(fj.keypoints[m[0].trainIdx].pt);
  }
  out.candidates = static_cast<int>(pi.size());
  if (out.candidates < settings.min_inliers) return false;
  std::vector<unsigned char> inl;
  cv::Mat model;
  if (settings.pair_model == PairModel::similarity) {
    model = cv::estimateAffinePartial2D(pj, pi, inl, cv::RANSAC, settings.ransac_threshold_px, 4000,
                                        0.999, 10);
    if (model.empty()) return false;
    cv::Matx23d a(model);
    out.h_ij = {a(0, 0), a(0, 1), a(0, 2), a(1, 0), a(1, 1), a(1, 2), 0, 0, 1};
  } else {
    model = cv::findHomography(pj, pi, cv::RANSAC, settings.ransac_threshold_px, inl, 4000, 0.999);
    if (model.empty()) return false;
    out.h_ij = cv::Matx33d(model);
  }
  // Inliers by the refined model (RANSAC's mask is the consensus of its best sample).
  double sum2 = 0.0;
  for (std::size_t k = 0; k < pi.size(); ++k) {
    if (!inl[k]) continue;
    const cv::Point2d d = cv::Point2d(pi[k]) - apply(out.h_ij, cv::Point2d(pj[k]));
    const double e2 = d.dot(d);
    if (e2 > settings.ransac_threshold_px * settings.ransac_threshold_px) continue;
    out.points_i.emplace_back(pi[k]);
    out.points_j.emplace_back(pj[k]);
    sum2 += e2;
  }
  const int n = static_cast<int>(out.points_i.size());
  if (n < settings.min_inliers) return false;
  if (n < settings.inlier_fraction * out.candidates) return false;
  // A degenerate fit (all inliers on a small patch) or a scale far from 1 is not a frame pair.
  const double det = out.h_ij(0, 0) * out.h_ij(1, 1) - out.h_ij(0, 1) * out.h_ij(1, 0);
  if (!(det > 0.25 && det < 4.0)) return false;
  if (prior_ij) {
    const cv::Point2d c(frame_size.width / 2.0, frame_size.height / 2.0);
    const cv::Point2d d = apply(out.h_ij, c) - apply(*prior_ij, c);
    if (std::hypot(d.x, d.y) > settings.prior_radius_px) return false;
  }
  out.rms_px = std::sqrt(sum2 / n);
  return true;
}

MosaicAdjustment adjust_mosaic(int num_frames, const cv::Size& frame_size,
                               const std::vector<PairMatch>& pairs,
                               const std::vector<cv::Matx33d>& initial,
                               const std::vector<cv::Matx33d>& priors,
                               const MosaicSettings& settings) {
  settings.validate();
  if (num_frames < 1) throw InputError("num_frames", std::to_string(num_frames), "expected >= 1");
  if (static_cast<int>(initial.size()) != num_frames)
    throw InputError("initial", std::to_string(initial.size()) + " transforms",
                     "expected one per frame (" + std::to_string(num_frames) + ")");
  const bool with_prior = !priors.empty();
  if (with_prior && static_cast<int>(priors.size()) != num_frames)
    throw InputError("priors", std::to_string(priors.size()) + " transforms",
                     "expected none or one per frame (" + std::to_string(num_frames) + ")");
  for (const auto& pm : pairs) {
    if (pm.i < 0 || pm.j < 0 || pm.i >= num_frames || pm.j >= num_frames || pm.i == pm.j)
      throw InputError("pairs", "(" + std::to_string(pm.i) + ", " + std::to_string(pm.j) + ")",
                       "expected two different frame indices below " + std::to_string(num_frames));
    if (pm.points_i.size() != pm.points_j.size())
      throw InputError("pairs.points_j", std::to_string(pm.points_j.size()) + " points",
                       "expected as many as points_i (" + std::to_string(pm.points_i.size()) + ")");
  }

  // Which frames take part: all with a prior; else the largest connected set of frames.
  std::vector<bool> placed(num_frames, with_prior);
  int root = -1;
  if (!with_prior) {
    std::vector<std::vector<int>> adj(num_frames);
    for (const auto& pm : pairs) {
      adj[pm.i].push_back(pm.j);
      adj[pm.j].push_back(pm.i);
    }
    std::vector<int> comp(num_frames, -1);
    int best = -1, best_size = 0;
    for (int s = 0; s < num_frames; ++s) {
      if (comp[s] >= 0) continue;
      int size = 0;
      std::queue<int> q;
      q.push(s);
      comp[s] = s;
      while (!q.empty()) {
        const int u = q.front();
        q.pop();
        ++size;
        for (int v : adj[u]) {
          if (comp[v] < 0) {
            comp[v] = s;
            q.push(v);
          }
        }
      }
      if (size > best_size) {
        best_size = size;
        best = s;
      }
    }
    root = best;
    for (int k = 0; k < num_frames; ++k) placed[k] = comp[k] == root && best_size > 1;
    if (best_size == 1) placed[root] = true;
  }

  const cv::Point2d c(frame_size.width / 2.0, frame_size.height / 2.0);
  std::vector<Similarity> params(num_frames);
  for (int k = 0; k < num_frames; ++k)
    params[k] = similarity_of(nearest_similarity(initial[k], frame_size), c);

  MosaicAdjustment out;
  out.placed = placed;
  out.transforms.resize(num_frames);
  for (int k = 0; k < num_frames; ++k) out.transforms[k] = matrix_of(params[k], c);
  int count = 0;
  double mean0 = 0.0;
  pair_errors(pairs, out.transforms, placed, mean0, out.initial_rms_px, count);

  ceres::Problem problem;
  for (const auto& pm : pairs) {
    if (!placed[pm.i] || !placed[pm.j]) continue;
    const std::size_t n = pm.points_i.size();
    const std::size_t step = std::max<std::size_t>(1, n / settings.max_pair_points +
                                                          (n % settings.max_pair_points ? 1 : 0));
    for (std::size_t k = 0; k < n; k += step) {
      auto* cost = new ceres::AutoDiffCostFunction<MatchResidual, 2, 4, 4>(new MatchResidual{
          pm.points_i[k].x - c.x, pm.points_i[k].y - c.y, pm.points_j[k].x - c.x,
          pm.points_j[k].y - c.y});
      problem.AddResidualBlock(cost, new ceres::HuberLoss(settings.huber_px), params[pm.i].s,
                               params[pm.j].s);
      ++out.residual_pairs;
    }
  }
  if (with_prior) {
    for (int k = 0; k < num_frames; ++k) {
      const Similarity p = similarity_of(nearest_similarity(priors[k], frame_size), c);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PriorResidual, 4, 4>(new PriorResidual{
              p.s[2], p.s[3], std::atan2(p.s[1], p.s[0]), std::log(std::hypot(p.s[0], p.s[1])),
              1.0 / settings.prior_sigma_px, 1.0 / settings.prior_heading_sigma_rad,
              1.0 / settings.prior_scale_sigma}),
          nullptr, params[k].s);
    }
  } else if (root >= 0 && problem.HasParameterBlock(params[root].s)) {
    problem.SetParameterBlockConstant(params[root].s);
  }
  if (problem.NumResidualBlocks() > 0) {
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.max_num_iterations = settings.max_iterations;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out.iterations = static_cast<int>(summary.iterations.size());
  }
  for (int k = 0; k < num_frames; ++k) out.transforms[k] = matrix_of(params[k], c);
  pair_errors(pairs, out.transforms, placed, out.mean_error_px, out.rms_error_px, count);
  return out;
}

MosaicImage compose_mosaic(const std::vector<cv::Mat>& frames,
                           const std::vector<cv::Matx33d>& transforms,
                           const std::vector<bool>& placed, const MosaicSettings& settings) {
  settings.validate();
  check_frames(frames);
  if (transforms.size() != frames.size() || placed.size() != frames.size())
    throw InputError("transforms", std::to_string(transforms.size()) + " transforms",
                     "expected one per frame (" + std::to_string(frames.size()) + ")");
  const cv::Size fs = frames[0].size();
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  int n_placed = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (!placed[k]) continue;
    ++n_placed;
    for (const auto& p : frame_points(fs)) {
      const cv::Point2d q = apply(transforms[k], p);
      x0 = std::min(x0, q.x); y0 = std::min(y0, q.y);
      x1 = std::max(x1, q.x); y1 = std::max(y1, q.y);
    }
  }
  if (n_placed == 0) throw InputError("placed", "no frame", "expected at least one placed frame");
  const double s = settings.canvas_scale;
  const double width = std::ceil((x1 - x0) * s), height = std::ceil((y1 - y0) * s);
  if (!(width * height <= kMaxMosaicPixels) || !std::isfinite(width * height))
    throw InputError("transforms", format_number(width) + "x" + format_number(height) + " px canvas",
                     "expected at most " + format_number(kMaxMosaicPixels) + " px (frames placed far apart?)");
  // A margin of kPad px on every side: rounding never puts a warped frame outside the canvas.
  constexpr int kPad = 2;
  MosaicImage out;
  out.origin = {x0 - kPad / s, y0 - kPad / s};
  out.scale = s;
  const cv::Matx33d to_canvas(s, 0, kPad - s * x0, 0, s, kPad - s * y0, 0, 0, 1);

  std::vector<cv::Point> corners;
  std::vector<cv::UMat> images, masks;
  std::vector<cv::Mat> warped_masks;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (!placed[k]) continue;
    const cv::Matx33d h = to_canvas * transforms[k];
    double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
    for (const auto& p : frame_points(fs)) {
      const cv::Point2d q = apply(h, p);
      u0 = std::min(u0, q.x); v0 = std::min(v0, q.y);
      u1 = std::max(u1, q.x); v1 = std::max(v1, q.y);
    }
    const cv::Point tl(static_cast<int>(std::floor(u0)), static_cast<int>(std::floor(v0)));
    const cv::Size sz(static_cast<int>(std::ceil(u1)) - tl.x + 1, static_cast<int>(std::ceil(v1)) - tl.y + 1);
    const cv::Matx33d local = cv::Matx33d(1, 0, -tl.x, 0, 1, -tl.y, 0, 0, 1) * h;
    cv::Mat rgb, warped, mask;
    if (frames[k].channels() == 1) cv::cvtColor(frames[k], rgb, cv::COLOR_GRAY2RGB);
    else rgb = frames[k];
    cv::warpPerspective(rgb, warped, local, sz, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    // The frame's own border pixels are dropped (interpolation against the outside).
    cv::Mat ones(fs, CV_8U, cv::Scalar(255));
    cv::rectangle(ones, cv::Rect(0, 0, fs.width, fs.height), cv::Scalar(0), 2);
    cv::warpPerspective(ones, mask, local, sz, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
    corners.push_back(tl);
    images.push_back(warped.getUMat(cv::ACCESS_READ).clone());
    masks.push_back(mask.getUMat(cv::ACCESS_READ).clone());
  }
  if (settings.exposure_compensation && images.size() > 1) {
    auto comp = cv::detail::ExposureCompensator::createDefault(cv::detail::ExposureCompensator::GAIN_BLOCKS);
    comp->feed(corners, images, masks);
    for (std::size_t k = 0; k < images.size(); ++k) comp->apply(static_cast<int>(k), corners[k], images[k], masks[k]);
  }
  if (settings.find_seams && images.size() > 1) {
    std::vector<cv::UMat> images_f(images.size());
    for (std::size_t k = 0; k < images.size(); ++k) images[k].convertTo(images_f[k], CV_32F);
    cv::detail::DpSeamFinder seams(cv::detail::DpSeamFinder::COLOR_GRAD);
    seams.find(images_f, corners, masks);
  }
  cv::Ptr<cv::detail::Blender> blender;
  if (settings.blend_bands > 0) {
    blender = cv::makePtr<cv::detail::MultiBandBlender>(false, settings.blend_bands);
  } else {
    blender = cv::makePtr<cv::detail::FeatherBlender>(0.02f);
  }
  blender->prepare(cv::Rect(0, 0, static_cast<int>(width) + 2 * kPad + 2, static_cast<int>(height) + 2 * kPad + 2));
  for (std::size_t k = 0; k < images.size(); ++k) {
    cv::Mat img16;
    images[k].getMat(cv::ACCESS_READ).convertTo(img16, CV_16S);
    blender->feed(img16, masks[k].getMat(cv::ACCESS_READ), corners[k]);
  }
  cv::Mat result, result_mask;
  blender->blend(result, result_mask);
  result.convertTo(out.image, CV_8U);
  out.image.setTo(cv::Scalar::all(0), result_mask == 0);
  out.mask = result_mask;
  return out;
}

MosaicResult build_mosaic(const std::vector<cv::Mat>& frames, const std::vector<cv::Matx33d>& priors,
                          const MosaicSettings& settings, const MosaicProgress& progress,
                          bool compose) {
  settings.validate();
  check_frames(frames);
  const int n = static_cast<int>(frames.size());
  const bool with_prior = !priors.empty();
  if (with_prior && static_cast<int>(priors.size()) != n)
    throw InputError("priors", std::to_string(priors.size()) + " transforms",
                     "expected none or one per frame (" + std::to_string(n) + ")");
  for (std::size_t k = 0; k < priors.size(); ++k) {
    const cv::Matx33d& p = priors[k];
    bool finite = true;
    for (int e = 0; e < 9; ++e) finite = finite && std::isfinite(p.val[e]);
    const double det = p(0, 0) * p(1, 1) - p(0, 1) * p(1, 0);
    if (!finite || !(std::abs(det) > 1e-12))
      throw InputError("priors[" + std::to_string(k) + "]", finite ? "a singular transform" : "a non-finite entry",
                       "expected a finite, invertible frame -> mosaic transform");
  }
  const cv::Size fs = frames[0].size();
  auto report = [&](const char* stage, int done, int total) {
    if (progress) progress(stage, done, total);
  };

  std::vector<FrameFeatures> features(n);
  for (int k = 0; k < n; ++k) {
    features[k] = detect_features(frames[k], settings);
    report("features", k + 1, n);
  }

  MosaicResult result;
  std::vector<std::pair<int, int>> candidates;
  std::vector<cv::Matx33d> initial(n, cv::Matx33d::eye());
  auto match = [&](int i, int j, const cv::Matx33d* prior) {
    PairMatch pm;
    pm.i = i;
    pm.j = j;
    ++result.attempted_pairs;
    if (match_pair(features[i], features[j], fs, settings, prior, pm)) result.pairs.push_back(std::move(pm));
  };
  if (with_prior) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (footprint_overlap(priors[i], priors[j], fs) >= settings.min_overlap) candidates.emplace_back(i, j);
    if (candidates.empty())
      throw InputError("priors", "no two footprints overlapping by " + format_number(settings.min_overlap),
                       "expected frames that overlap (a survey with overlap between frames)");
    int done = 0;
    for (const auto& [i, j] : candidates) {
      const cv::Matx33d prior_ij = priors[i].inv() * priors[j];
      match(i, j, &prior_ij);
      report("pairs", ++done, static_cast<int>(candidates.size()));
    }
    initial = priors;
  } else {
    // Consecutive pairs first, then the pairs their chained placement shows to overlap.
    for (int k = 0; k + 1 < n; ++k) {
      match(k, k + 1, nullptr);
      report("pairs", k + 1, n - 1);
    }
    std::vector<bool> known(n, false);
    known[0] = true;
    for (const auto& pm : result.pairs) {
      // Chain: T_{k+1} = T_k h_{k,k+1}; a break restarts the chain where it is (its own set).
      if (pm.j == pm.i + 1) {
        initial[pm.j] = initial[pm.i] * pm.h_ij;
        known[pm.j] = true;
      }
    }
    for (int k = 1; k < n; ++k) {
      if (!known[k]) initial[k] = cv::Matx33d(1, 0, fs.width * 1.5 * k, 0, 1, 0, 0, 0, 1) * initial[k];
    }
    int done = 0;
    std::vector<std::pair<int, int>> extra;
    for (int i = 0; i < n; ++i)
      for (int j = i + 2; j < n; ++j)
        if (footprint_overlap(initial[i], initial[j], fs) >= settings.min_overlap) extra.emplace_back(i, j);
    for (const auto& [i, j] : extra) {
      match(i, j, nullptr);
      report("pairs", ++done, static_cast<int>(extra.size()));
    }
    if (result.pairs.empty())
      throw InputError("frames", "no overlapping pair among " + std::to_string(n) + " frames",
                       "expected frames that overlap (at least " + std::to_string(settings.min_inliers) +
                           " verified matches between some pair)");
    // The chained placement of the non-consecutive ones is still the BFS of the pair graph.
    std::vector<std::vector<const PairMatch*>> adj(n);
    for (const auto& pm : result.pairs) {
      adj[pm.i].push_back(&pm);
      adj[pm.j].push_back(&pm);
    }
    std::vector<bool> seen(n, false);
    for (int s = 0; s < n; ++s) {
      if (seen[s]) continue;
      seen[s] = true;
      std::queue<int> q;
      q.push(s);
      while (!q.empty()) {
        const int u = q.front();
        q.pop();
        for (const PairMatch* pm : adj[u]) {
          const int v = pm->i == u ? pm->j : pm->i;
          if (seen[v]) continue;
          seen[v] = true;
          initial[v] = pm->i == u ? initial[u] * pm->h_ij : initial[u] * pm->h_ij.inv();
          q.push(v);
        }
      }
    }
  }
  report("adjustment", 0, 1);
  result.adjustment = adjust_mosaic(n, fs, result.pairs, initial, priors, settings);
  report("adjustment", 1, 1);
  if (compose) {
    report("composite", 0, 1);
    result.composite = compose_mosaic(frames, result.adjustment.transforms, result.adjustment.placed, settings);
    report("composite", 1, 1);
  }
  return result;
}

}  // namespace mvp
