// Photomosaics (mvp/imaging/mosaic.hpp): pair registration against a known homography, the global
// adjustment closing a loop, and the bad inputs.
#ifdef MVP_HAVE_MOSAIC
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "mvp/core/error.hpp"
#include "mvp/imaging/mosaic.hpp"

namespace mvp {
namespace {

// A well-textured grey scene: smoothed uniform noise (features at every scale ORB looks at).
cv::Mat texture(int rows, int cols, unsigned seed) {
  cv::Mat noise(rows, cols, CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat fine, coarse, out;
  cv::GaussianBlur(noise, fine, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(noise, coarse, cv::Size(0, 0), 6.0);
  cv::normalize(fine, fine, 0, 1, cv::NORM_MINMAX);
  cv::normalize(coarse, coarse, 0, 1, cv::NORM_MINMAX);
  cv::Mat mix = 0.5 * fine + 0.5 * coarse;
  mix.convertTo(out, CV_8U, 255.0);
  return out;
}

// The frame seen through `g` (scene pixel -> frame pixel).
cv::Mat render(const cv::Mat& scene, const cv::Matx33d& g, cv::Size size) {
  cv::Mat out;
  cv::warpPerspective(scene, out, g, size, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

cv::Point2d apply(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

// Largest distance between two maps over a grid of frame points.
double max_map_difference(const cv::Matx33d& a, const cv::Matx33d& b, cv::Size size) {
  double worst = 0.0;
  for (int y = 0; y <= size.height; y += size.height / 8)
    for (int x = 0; x <= size.width; x += size.width / 8) {
      const cv::Point2d d = apply(a, {double(x), double(y)}) - apply(b, {double(x), double(y)});
      worst = std::max(worst, std::hypot(d.x, d.y));
    }
  return worst;
}

cv::Matx33d similarity(double scale, double angle, double tx, double ty) {
  const double c = scale * std::cos(angle), s = scale * std::sin(angle);
  return {c, -s, tx, s, c, ty, 0, 0, 1};
}

const cv::Size kFrame(320, 240);

TEST(Mosaic, PairRegistrationRecoversAKnownHomography) {
  const cv::Mat scene = texture(600, 600, 3);
  const cv::Matx33d gi = similarity(1.0, 0.0, -100, -120);
  // Frame j: shifted by ~35 % of the frame, rotated 8 degrees, slightly scaled and tilted.
  cv::Matx33d gj = similarity(1.05, 0.14, -210, -150);
  gj(2, 0) = 2e-5;
  gj(2, 1) = -1.5e-5;
  const cv::Mat fi = render(scene, gi, kFrame), fj = render(scene, gj, kFrame);
  const cv::Matx33d truth = gi * gj.inv();  // frame j -> frame i

  MosaicSettings s;
  s.pair_model = PairModel::homography;
  PairMatch pm;
  ASSERT_TRUE(match_pair(detect_features(fi, s), detect_features(fj, s), kFrame, s, nullptr, pm));
  EXPECT_GT(pm.points_i.size(), 100u);
  EXPECT_LT(pm.rms_px, 1.0);
  // Over the whole frame grid, the corners outside the 65 % overlap extrapolated too: the two
  // perspective terms fitted on the overlap move those corners most (1.81 px measured).
  EXPECT_LT(max_map_difference(pm.h_ij, truth, kFrame), 2.0);

  // A similarity model on a similarity pair: same bound.
  const cv::Matx33d gs = similarity(0.97, -0.1, -190, -60);
  const cv::Mat fs = render(scene, gs, kFrame);
  s.pair_model = PairModel::similarity;
  ASSERT_TRUE(match_pair(detect_features(fi, s), detect_features(fs, s), kFrame, s, nullptr, pm));
  EXPECT_LT(max_map_difference(pm.h_ij, gi * gs.inv(), kFrame), 0.5);
}

TEST(Mosaic, APriorConstrainsTheMatching) {
  const cv::Mat scene = texture(600, 600, 5);
  const cv::Matx33d gi = similarity(1.0, 0.0, -100, -100), gj = similarity(1.0, 0.05, -220, -130);
  const cv::Mat fi = render(scene, gi, kFrame), fj = render(scene, gj, kFrame);
  const cv::Matx33d truth = gi * gj.inv();
  MosaicSettings s;
  s.prior_radius_px = 30.0;
  const FrameFeatures a = detect_features(fi, s), b = detect_features(fj, s);
  // A prior 12 px off: inside the radius, the match is found and is the true one.
  const cv::Matx33d near = cv::Matx33d(1, 0, 12, 0, 1, 0, 0, 0, 1) * truth;
  PairMatch pm;
  ASSERT_TRUE(match_pair(a, b, kFrame, s, &near, pm));
  EXPECT_TRUE(pm.constrained);
  EXPECT_LT(max_map_difference(pm.h_ij, truth, kFrame), 0.5);
  // A prior 120 px off: no true partner is within the radius, so the pair does not verify.
  const cv::Matx33d far = cv::Matx33d(1, 0, 120, 0, 1, 0, 0, 0, 1) * truth;
  EXPECT_FALSE(match_pair(a, b, kFrame, s, &far, pm));
}

// A ring of frames whose consecutive pairs each carry the same small bias (drift, as a chain of
// registrations accumulates it); one pair closes the ring between the last and the first frame.
struct Ring {
  std::vector<cv::Matx33d> truth;
  std::vector<PairMatch> pairs;
  std::vector<cv::Matx33d> chained;
};

Ring make_ring(int n, cv::Point2d bias, bool close) {
  Ring r;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    r.truth.push_back(similarity(1.0, 0.0, 250.0 * std::cos(a), 250.0 * std::sin(a)));
  }
  auto add = [&](int i, int j, cv::Point2d b) {
    PairMatch pm;
    pm.i = i;
    pm.j = j;
    const cv::Matx33d h = r.truth[i].inv() * r.truth[j];  // j -> i
    for (int k = 0; k < 60; ++k) {
      const cv::Point2d pj(u(rng) * kFrame.width, u(rng) * kFrame.height);
      const cv::Point2d pi = apply(h, pj) + b + cv::Point2d(noise(rng), noise(rng));
      pm.points_i.push_back(pi);
      pm.points_j.push_back(pj);
    }
    pm.h_ij = cv::Matx33d(1, 0, h(0, 2) + b.x, 0, 1, h(1, 2) + b.y, 0, 0, 1);
    r.pairs.push_back(pm);
  };
  for (int k = 0; k + 1 < n; ++k) add(k, k + 1, bias);
  if (close) add(n - 1, 0, {0.0, 0.0});
  r.chained.push_back(r.truth[0]);
  for (int k = 1; k < n; ++k) r.chained.push_back(r.chained[k - 1] * r.pairs[k - 1].h_ij);
  return r;
}

// The largest RMS over the pairs of |T_i(p_i) - T_j(p_j)|, px.
double worst_pair_rms(const std::vector<PairMatch>& pairs, const std::vector<cv::Matx33d>& t) {
  double worst = 0.0;
  for (const auto& pm : pairs) {
    double sum2 = 0.0;
    for (std::size_t k = 0; k < pm.points_i.size(); ++k) {
      const cv::Point2d d = apply(t[pm.i], pm.points_i[k]) - apply(t[pm.j], pm.points_j[k]);
      sum2 += d.dot(d);
    }
    worst = std::max(worst, std::sqrt(sum2 / static_cast<double>(pm.points_i.size())));
  }
  return worst;
}

double worst_error(const std::vector<cv::Matx33d>& t, const std::vector<cv::Matx33d>& truth) {
  double worst = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) worst = std::max(worst, max_map_difference(t[k], truth[k], kFrame));
  return worst;
}

// Two frames' features with `candidates` one-to-one matches (equal random descriptors), of which
// the first `inliers` agree with a shift of (40, -25) px and the rest are scattered at random.
std::pair<FrameFeatures, FrameFeatures> matched_features(int candidates, int inliers, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(20.0f, 300.0f), y(20.0f, 220.0f);
  std::uniform_int_distribution<int> byte(0, 255);
  FrameFeatures fi, fj;
  fi.descriptors.create(candidates, 32, CV_8U);
  for (int k = 0; k < candidates; ++k) {
    for (int b = 0; b < 32; ++b) fi.descriptors.at<unsigned char>(k, b) = static_cast<unsigned char>(byte(rng));
    const cv::Point2f p(x(rng), y(rng));
    fi.keypoints.emplace_back(p, 31.0f);
    fj.keypoints.emplace_back(k < inliers ? p - cv::Point2f(40.0f, -25.0f) : cv::Point2f(x(rng), y(rng)), 31.0f);
  }
  fj.descriptors = fi.descriptors.clone();
  return {fi, fj};
}

TEST(Mosaic, APairNeedsAShareOfItsCandidatesAsInliers) {
  // 22 consistent matches among 100 pass min_inliers (20) but are too small a share: the signature
  // of a false pair on faint texture, whose few inliers are chance agreements among many candidates.
  MosaicSettings s;
  PairMatch pm;
  auto [fi, fj] = matched_features(100, 22, 3);
  EXPECT_FALSE(match_pair(fi, fj, kFrame, s, nullptr, pm));
  EXPECT_EQ(pm.candidates, 100);
  s.inlier_fraction = 0.0;  // the share test off: the same pair verifies
  ASSERT_TRUE(match_pair(fi, fj, kFrame, s, nullptr, pm));
  EXPECT_NEAR(pm.h_ij(0, 2), 40.0, 0.5);
  EXPECT_NEAR(pm.h_ij(1, 2), -25.0, 0.5);
  // 40 of 100 is a true pair's share.
  s = MosaicSettings{};
  auto [gi, gj] = matched_features(100, 40, 4);
  ASSERT_TRUE(match_pair(gi, gj, kFrame, s, nullptr, pm));
  EXPECT_GE(static_cast<int>(pm.points_i.size()), 40);
  s.inlier_fraction = 1.0;
  EXPECT_THROW(s.validate(), InputError);
}

TEST(Mosaic, AdjustmentClosesALoop) {
  const int n = 12;
  const cv::Point2d bias(1.5, -1.0);  // px per consecutive pair
  const Ring ring = make_ring(n, bias, true);
  const double chained = worst_error(ring.chained, ring.truth);
  EXPECT_GT(chained, 15.0);  // 11 pairs x 1.8 px
  MosaicSettings s;
  const MosaicAdjustment adj = adjust_mosaic(n, kFrame, ring.pairs, ring.chained, {}, s);
  for (bool p : adj.placed) EXPECT_TRUE(p);
  // The loop closes: chained, the closing pair is off by the whole drift (19.8 px RMS); adjusted,
  // every pair fits to under 1 px, the closing one included.
  EXPECT_GT(worst_pair_rms(ring.pairs, ring.chained), 15.0);
  EXPECT_LT(worst_pair_rms(ring.pairs, adj.transforms), 1.0);
  // It reaches the least-squares optimum, which is not the truth: a bias that every pair shares
  // cannot be seen in the pairs, and a ring of similarities absorbs it by bending (rotation and
  // scale drifting by 0.02 rad and 2 % around it), which fits them better than the true placement
  // (RMS 0.82 px against 1.9). So half the drift remains against the truth (10.0 px) where a
  // translation-only model would leave 11/12 of one pair's bias.
  EXPECT_LT(adj.rms_error_px, 0.6 * worst_pair_rms(ring.pairs, ring.truth));
  const double adjusted = worst_error(adj.transforms, ring.truth);
  EXPECT_LT(adjusted, chained / 1.9) << "chained " << chained << " px, adjusted " << adjusted << " px";
  EXPECT_LT(adj.rms_error_px, adj.initial_rms_px);

  // Without the closing pair nothing tells the drift apart: the adjustment keeps it.
  const Ring open = make_ring(n, bias, false);
  const MosaicAdjustment adj_open = adjust_mosaic(n, kFrame, open.pairs, open.chained, {}, s);
  EXPECT_GT(worst_error(adj_open.transforms, open.truth), 0.8 * chained);
}

TEST(Mosaic, ThePriorAnchorsFramesWithoutPairs) {
  const int n = 6;
  const Ring ring = make_ring(n, {0.0, 0.0}, true);
  std::vector<PairMatch> some(ring.pairs.begin(), ring.pairs.begin() + 2);  // frames 0-2 linked
  std::vector<cv::Matx33d> priors;
  for (const auto& t : ring.truth) priors.push_back(cv::Matx33d(1, 0, 5, 0, 1, -3, 0, 0, 1) * t);
  MosaicSettings s;
  s.prior_sigma_px = 10.0;
  const MosaicAdjustment adj = adjust_mosaic(n, kFrame, some, priors, priors, s);
  for (bool p : adj.placed) EXPECT_TRUE(p);
  // Frames 3-5 have no pair: they sit where the prior puts them (6 px off the truth).
  EXPECT_LT(max_map_difference(adj.transforms[4], priors[4], kFrame), 1e-3);
  // Without a prior they are not placed at all.
  const MosaicAdjustment none = adjust_mosaic(n, kFrame, some, priors, {}, s);
  EXPECT_TRUE(none.placed[0] && none.placed[1] && none.placed[2]);
  EXPECT_FALSE(none.placed[3] || none.placed[4] || none.placed[5]);
}

TEST(Mosaic, BuildsAStripWithoutNavigation) {
  const cv::Mat scene = texture(400, 900, 9);
  std::vector<cv::Mat> frames;
  std::vector<cv::Matx33d> truth;  // frame -> scene
  for (int k = 0; k < 5; ++k) {
    const cv::Matx33d g = similarity(1.0, 0.02 * k, -60.0 - 120.0 * k, -70.0 - 5.0 * k);
    frames.push_back(render(scene, g, kFrame));
    truth.push_back(g.inv());
  }
  MosaicSettings s;
  const MosaicResult r = build_mosaic(frames, {}, s);
  for (bool p : r.adjustment.placed) EXPECT_TRUE(p);
  EXPECT_GE(r.pairs.size(), 4u);
  EXPECT_LT(r.adjustment.rms_error_px, 1.0);  // ORB keypoints' own scatter (0.94 px measured)
  // Frame 0 is the gauge: the others are placed in its pixels, truth in frame 0's pixels below.
  for (int k = 0; k < 5; ++k)
    EXPECT_LT(max_map_difference(r.adjustment.transforms[k], truth[0].inv() * truth[k], kFrame), 1.5)
        << "frame " << k;
  ASSERT_FALSE(r.composite.image.empty());
  EXPECT_EQ(r.composite.image.type(), CV_8UC3);
  // The canvas spans the frames' true corners (frame 4 is turned 0.08 rad, so the strip is wider
  // than 320 + 4 x 120 px).
  double x0 = 1e9, x1 = -1e9;
  for (int k = 0; k < 5; ++k)
    for (const cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(320, 0), cv::Point2d(0, 240), cv::Point2d(320, 240)}) {
      const cv::Point2d q = apply(truth[0].inv() * truth[k], p);
      x0 = std::min(x0, q.x);
      x1 = std::max(x1, q.x);
    }
  EXPECT_NEAR(r.composite.image.cols, x1 - x0, 10);  // 830 px against 823.6: the canvas rounds out
  EXPECT_GT(cv::countNonZero(r.composite.mask), 0.9 * (320 + 4 * 120) * 240);
}

TEST(Mosaic, BadInputsNameTheField) {
  MosaicSettings s;
  const cv::Mat a = texture(240, 320, 1);
  auto message = [&](const std::vector<cv::Mat>& frames) {
    try {
      build_mosaic(frames, {}, s, {}, false);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({a}), "frames = 1 frame(s): expected at least 2 frames");
  EXPECT_EQ(message({a, texture(200, 320, 2)}),
            "frames[1] = 320x200x1: expected the size of frames[0], 320x240x1");
  cv::Mat rgb;
  cv::cvtColor(a, rgb, cv::COLOR_GRAY2RGB);
  EXPECT_EQ(message({a, rgb}), "frames[1] = 320x240x3: expected the size of frames[0], 320x240x1");
  EXPECT_EQ(message({a, cv::Mat(240, 320, CV_16U, cv::Scalar(1))}).rfind("frames[1] = type CV_16UC1", 0), 0u);
  // Two unrelated scenes: no pair verifies.
  EXPECT_EQ(message({a, texture(240, 320, 77)}).rfind("frames = no overlapping pair among 2 frames", 0), 0u);
  // Priors: one per frame, and footprints that overlap.
  try {
    build_mosaic({a, a}, {cv::Matx33d::eye()}, s, {}, false);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "priors = 1 transforms: expected none or one per frame (2)");
  }
  try {
    build_mosaic({a, a}, {cv::Matx33d::eye(), cv::Matx33d(1, 0, 1000, 0, 1, 0, 0, 0, 1)}, s, {}, false);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("priors = no two footprints overlapping", 0), 0u) << e.what();
  }
  s.min_inliers = 2;
  try {
    s.validate();
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "settings.min_inliers = 2: must be >= 4");
  }
}

}  // namespace
}  // namespace mvp
#endif  // MVP_HAVE_MOSAIC
