// Underwater colour correction (mvp/imaging/colour_correction.hpp): each stage on synthetic images
// whose right answer is known.
#ifdef MVP_HAVE_IMAGING
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "mvp/core/error.hpp"
#include "mvp/imaging/colour_correction.hpp"

namespace mvp {
namespace {

// A grey-world scene (random grey-ish reflectances whose channel means are equal) seen through
// water that keeps `t` of each channel (r, g, b): the colour cast the white balance must remove.
cv::Mat cast_scene(int rows, int cols, cv::Vec3f t, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.2f, 0.8f);
  cv::Mat img(rows, cols, CV_32FC3);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const float base = u(rng);
      img.at<cv::Vec3f>(y, x) = cv::Vec3f(base * t[0], base * t[1], base * t[2]);
    }
  return img;
}

// Each channel c of `m` multiplied by t[c].
cv::Mat scale_cast(const cv::Mat& m, cv::Vec3f t) {
  cv::Mat out = m.clone();
  out.forEach<cv::Vec3f>([&](cv::Vec3f& p, const int*) {
    for (int c = 0; c < 3; ++c) p[c] *= t[c];
  });
  return out;
}

cv::Mat affine_of(const cv::Mat& m, double a, double b) {
  cv::Mat out;
  m.convertTo(out, CV_32F, a, b);
  return out;
}

double max_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double hi = 0.0;
  cv::minMaxLoc(d.reshape(1), nullptr, &hi);
  return hi;
}

TEST(ColourCorrection, SrgbCodingRoundTripsAndHasTheStandardsValues) {
  cv::Mat ramp(1, 256, CV_32FC3);
  for (int i = 0; i < 256; ++i) ramp.at<cv::Vec3f>(0, i) = cv::Vec3f::all(static_cast<float>(i / 255.0));
  EXPECT_LE(max_abs_diff(linear_to_srgb(srgb_to_linear(ramp)), ramp), 2e-6);
  const cv::Mat lin = srgb_to_linear(ramp);
  // IEC 61966-2-1: 0.5 encoded is 0.214041 linear; the linear segment below 0.04045 is x / 12.92.
  EXPECT_NEAR(lin.at<cv::Vec3f>(0, 128)[0], std::pow((128 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
  EXPECT_NEAR(srgb_to_linear(cv::Mat(1, 1, CV_32FC3, cv::Scalar::all(0.5))).at<cv::Vec3f>(0, 0)[1], 0.214041, 1e-6);
  EXPECT_NEAR(lin.at<cv::Vec3f>(0, 10)[2], 10 / 255.0 / 12.92, 1e-8);
}

TEST(ColourCorrection, GrayWorldRemovesAKnownCast) {
  // The water multiplies each channel's linear intensity by t_c: seen through it, a grey-world
  // scene of neutral greys is srgb(t_c · lin(base)). Gray-World in linear light must give every
  // pixel back as a neutral grey (r = g = b), with the three linear means equal.
  const cv::Mat grey = cast_scene(64, 48, {1.0f, 1.0f, 1.0f});
  const cv::Mat img = linear_to_srgb(scale_cast(srgb_to_linear(grey), {0.3f, 0.9f, 0.7f}));
  const cv::Scalar before = channel_means(srgb_to_linear(img));
  EXPECT_NEAR(before[0] / before[1], 0.3 / 0.9, 1e-6);
  const cv::Mat wb = gray_world(img);
  const cv::Scalar after = channel_means(srgb_to_linear(wb));
  const double mean_grey = (before[0] + before[1] + before[2]) / 3.0;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c], mean_grey, 1e-5) << "channel " << c;
  std::vector<cv::Mat> ch;
  cv::split(wb, ch);
  EXPECT_LE(max_abs_diff(ch[0], ch[1]), 2e-6);  // neutral, pixel by pixel
  EXPECT_LE(max_abs_diff(ch[1], ch[2]), 2e-6);
  // Gains on the encoded values instead leave a cast: the pixels are not neutral.
  const cv::Scalar enc = channel_means(img);
  std::vector<cv::Mat> e;
  cv::split(img, e);
  cv::Mat r_enc = e[0] * ((enc[0] + enc[1] + enc[2]) / 3.0 / enc[0]);
  cv::Mat g_enc = e[1] * ((enc[0] + enc[1] + enc[2]) / 3.0 / enc[1]);
  EXPECT_GT(max_abs_diff(r_enc, g_enc), 0.01);
}

TEST(ColourCorrection, NormalizeRangeRemovesAKnownVeilWithOneShiftAndScale) {
  // I = 0.45 J + 0.3 (a veil lifting the blacks, dimming the whites) with J spanning [0, 1]:
  // the min-max normalisation gives J back; one shift and scale for all channels, so a channel
  // that spans less than the others keeps its smaller span.
  cv::Mat j(10, 20, CV_32FC3);
  for (int y = 0; y < j.rows; ++y)
    for (int x = 0; x < j.cols; ++x) {
      const float v = static_cast<float>(x) / (j.cols - 1);
      j.at<cv::Vec3f>(y, x) = cv::Vec3f(v, 0.25f + 0.5f * v, 1.0f - v);
    }
  const cv::Mat veiled = affine_of(j, 0.45, 0.3);
  EXPECT_LE(max_abs_diff(normalize_range(veiled, 0.0), j), 1e-6);
  // A constant image comes back as it is; a nearly flat one is stretched by kMaxStretchGain at
  // most, the room left shared as it was below and above (here 0.4 below, 0.5 above).
  const cv::Mat flat(4, 4, CV_32FC3, cv::Scalar::all(0.3));
  EXPECT_LE(max_abs_diff(normalize_range(flat, 1.0, kMaxStretchGain), flat), 0.0);
  cv::Mat narrow = affine_of(j, 0.1, 0.4);  // [0.4, 0.5]
  const cv::Mat n = normalize_range(narrow, 0.0, kMaxStretchGain);
  double lo = 0, hi = 0;
  cv::minMaxLoc(n.reshape(1), &lo, &hi);
  EXPECT_NEAR(hi - lo, kMaxStretchGain * 0.1, 1e-6);
  EXPECT_NEAR(lo / (1.0 - hi), 0.4 / 0.5, 1e-5);
  EXPECT_THROW(normalize_range(flat, 50.0), InputError);
  EXPECT_THROW(normalize_range(flat, 1.0, 0.0), InputError);
}

TEST(ColourCorrection, RedCompensationFollowsTheEquationPixelByPixel) {
  const cv::Mat img = cast_scene(16, 16, {0.2f, 0.8f, 0.6f});
  ColourCorrectionSettings s;
  s.red_alpha = 0.7;
  const cv::Mat out = compensate_channels(img, s);
  const cv::Scalar m = cv::mean(img);
  for (int y = 0; y < img.rows; y += 3)
    for (int x = 0; x < img.cols; x += 5) {
      const cv::Vec3f p = img.at<cv::Vec3f>(y, x), q = out.at<cv::Vec3f>(y, x);
      const double want = p[0] + 0.7 * (m[1] - m[0]) * (1.0 - p[0]) * p[1];
      EXPECT_NEAR(q[0], want, 1e-6);
      EXPECT_EQ(q[1], p[1]);
      EXPECT_EQ(q[2], p[2]);  // blue untouched unless asked
    }
  s.compensate_blue = true;
  const cv::Mat both = compensate_channels(img, s);
  const cv::Vec3f p = img.at<cv::Vec3f>(2, 3);
  EXPECT_NEAR(both.at<cv::Vec3f>(2, 3)[2], p[2] + 1.0 * (m[1] - m[2]) * (1.0 - p[2]) * p[1], 1e-6);
  // The compensation raises the red mean toward green: the white balance then has less to amplify.
  EXPECT_GT(cv::mean(out)[0], m[0] + 0.05);
}

TEST(ColourCorrection, LaplacianPyramidReconstructsItsInput) {
  for (cv::Size size : {cv::Size(64, 48), cv::Size(37, 23), cv::Size(1, 1), cv::Size(5, 200)}) {
    const cv::Mat img = cast_scene(size.height, size.width, {0.5f, 0.9f, 0.7f}, 3);
    const std::vector<cv::Mat> lap = laplacian_pyramid(img, 6);
    EXPECT_LE(max_abs_diff(collapse_pyramid(lap), img), 1e-6) << size;
    EXPECT_EQ(lap[0].size(), img.size());
  }
  // The coarsest level of a 64×48 image after 4 levels is 8×6, and the detail levels sum to ~0.
  const std::vector<cv::Mat> lap = laplacian_pyramid(cast_scene(48, 64, {1, 1, 1}), 4);
  ASSERT_EQ(lap.size(), 4u);
  EXPECT_EQ(lap.back().size(), cv::Size(8, 6));
  EXPECT_LT(std::abs(cv::mean(lap[0])[0]), 0.01);
}

TEST(ColourCorrection, NormalizedWeightsSumToOne) {
  const cv::Mat img = cast_scene(20, 30, {0.4f, 0.9f, 0.8f});
  const std::vector<cv::Mat> w =
      normalized_weights({fusion_weight(gamma_input(img, 2.0)), fusion_weight(sharpened_input(img, 2.0))}, 0.1);
  cv::Mat sum = w[0] + w[1];
  double lo = 0, hi = 0;
  cv::minMaxLoc(sum, &lo, &hi);
  EXPECT_NEAR(lo, 1.0, 1e-6);
  EXPECT_NEAR(hi, 1.0, 1e-6);
  // δ keeps every weight strictly positive.
  cv::minMaxLoc(w[0], &lo, &hi);
  EXPECT_GT(lo, 0.0);
}

TEST(ColourCorrection, FusingOneImageWithItselfGivesItBack) {
  const cv::Mat img = cast_scene(40, 40, {0.6f, 0.9f, 0.8f});
  const cv::Mat half(img.size(), CV_32F, cv::Scalar(0.5));
  EXPECT_LE(max_abs_diff(fuse({img, img}, {half, half}, 4), img), 1e-5);
}

TEST(ColourCorrection, SharpenedInputStretchesTheDetail) {
  const cv::Mat img = cast_scene(32, 32, {0.5f, 0.9f, 0.7f});
  const cv::Mat s = sharpened_input(img, 2.0);
  // (I + N) / 2 with N in [0, 1]: within [I/2, (I + 1)/2] everywhere.
  cv::Mat lo = img * 0.5, hi = (img + cv::Scalar::all(1.0)) * 0.5;
  cv::Mat below, above;
  cv::compare(s.reshape(1), lo.reshape(1) - 1e-6, below, cv::CMP_LT);
  cv::compare(s.reshape(1), hi.reshape(1) + 1e-6, above, cv::CMP_GT);
  EXPECT_EQ(cv::countNonZero(below), 0);
  EXPECT_EQ(cv::countNonZero(above), 0);
  // N{} stretches all channels at once: the detail spans exactly [0, 1] over the three channels
  // together, while red, whose texture has 0.5 / 0.9 of green's contrast here, spans about that
  // much of it (a per-channel stretch would give it all of [0, 1], and a tint).
  const cv::Mat detail = affine_of(sharpened_input(img, 2.0, 0.0), 2.0, 0.0) - img;
  double dlo = 0, dhi = 0;
  cv::minMaxLoc(detail.reshape(1), &dlo, &dhi);
  EXPECT_NEAR(dlo, 0.0, 1e-6);
  EXPECT_NEAR(dhi, 1.0, 1e-6);
  std::vector<cv::Mat> dch;
  cv::split(detail, dch);
  cv::minMaxLoc(dch[0], &dlo, &dhi);
  EXPECT_NEAR(dhi - dlo, 0.5 / 0.9, 0.02);
  // A constant image has no detail: N = 0, so I₂ = I / 2.
  const cv::Mat flat(8, 8, CV_32FC3, cv::Scalar(0.4, 0.4, 0.4));
  EXPECT_LE(max_abs_diff(sharpened_input(flat, 2.0), flat * 0.5), 1e-7);
}

TEST(ColourCorrection, CorrectColourBalancesACastImageAndKeepsTheType) {
  cv::Mat scene = cast_scene(96, 128, {0.25f, 0.85f, 0.65f});
  cv::Mat u8;
  scene.convertTo(u8, CV_8U, 255.0);
  const cv::Mat out = correct_colour(u8);
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), u8.size());
  const cv::Scalar m = cv::mean(out);
  const double before = cv::mean(u8)[1] / cv::mean(u8)[0];
  EXPECT_GT(before, 3.0);
  EXPECT_LT(std::abs(m[1] / m[0] - 1.0), 0.1);  // green/red within 10 % of 1
  EXPECT_LT(std::abs(m[1] / m[2] - 1.0), 0.1);
  // Deterministic, and 16-bit in gives 16-bit out with the same picture.
  EXPECT_EQ(max_abs_diff(correct_colour(u8), out), 0.0);
  cv::Mat u16;
  scene.convertTo(u16, CV_16U, 65535.0);
  const cv::Mat out16 = correct_colour(u16);
  ASSERT_EQ(out16.type(), CV_16UC3);
  cv::Mat out16_as8;
  out16.convertTo(out16_as8, CV_8U, 1.0 / 257.0);
  EXPECT_LE(max_abs_diff(out16_as8, out), 3.0);
}

TEST(ColourCorrection, EdgeCaseImages) {
  const cv::Mat one(1, 1, CV_8UC3, cv::Scalar(10, 200, 120));
  const cv::Mat out = correct_colour(one);
  EXPECT_EQ(out.size(), cv::Size(1, 1));
  const cv::Mat grey(30, 20, CV_8UC3, cv::Scalar(128, 128, 128));
  const cv::Mat g = correct_colour(grey);
  std::vector<cv::Mat> ch;
  cv::split(g, ch);
  EXPECT_EQ(max_abs_diff(ch[0], ch[1]), 0.0);  // grey stays grey
  EXPECT_EQ(max_abs_diff(ch[1], ch[2]), 0.0);
  const cv::Mat black(8, 8, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_EQ(cv::countNonZero(correct_colour(black).reshape(1)), 0);
}

TEST(ColourCorrection, BadSettingsAndImagesNameTheField) {
  ColourCorrectionSettings s;
  s.gamma = -1.0;
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "settings.gamma = -1: must be finite and > 0");
  }
  s = {};
  s.levels = -2;
  EXPECT_THROW(s.validate(), InputError);
  const cv::Mat two(4, 4, CV_8UC2, cv::Scalar(1, 2));
  try {
    correct_colour(two);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "image.channels = 2: expected 3 (RGB)");
  }
  EXPECT_THROW(correct_colour(cv::Mat()), InputError);
  EXPECT_THROW(correct_colour(cv::Mat(4, 4, CV_64FC3, cv::Scalar(0.5))), InputError);
  EXPECT_THROW(read_image("/nonexistent/image.png"), InputError);
}

TEST(ColourCorrection, PyramidLevelsFromTheSize) {
  EXPECT_EQ(pyramid_levels(1, 1), 1);
  EXPECT_EQ(pyramid_levels(15, 400), 1);
  EXPECT_EQ(pyramid_levels(16, 16), 2);
  EXPECT_EQ(pyramid_levels(720, 1280), 7);  // coarsest 12×20
}

}  // namespace
}  // namespace mvp
#endif
