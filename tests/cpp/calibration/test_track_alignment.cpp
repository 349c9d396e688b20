// 2-D track-to-track alignment on synthetic tracks with known truth: random rotations, scales,
// translations and time offsets, noisy reference fixes with acoustic-style outliers. The estimates
// come back within their σ (and the σ are honest over many cases); the rotation's sign is the
// documented one; bad input names the field.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mvp/calibration/track_alignment.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/types.hpp"

namespace mvp {
namespace {

constexpr double kDeg = kPi / 180.0;

/// The vehicle's true path in the track's frame: a 600 s lawnmower of 40 m legs at 1 m/s with
/// rounded turns (a figure a survey flies), as a function of time.
Eigen::Vector2d path(double t) {
  const double leg = 40.0, period = 2.0 * leg + kPi * 5.0;  // two legs and two half-circles of r 5 m
  const double k = std::floor(t / period), s = t - k * period;
  const double y0 = 20.0 * k;
  if (s < leg) return {s, y0};
  if (s < leg + kPi * 5.0) {
    const double a = (s - leg) / 5.0;
    return {leg + 5.0 * std::sin(a), y0 + 5.0 - 5.0 * std::cos(a)};
  }
  if (s < 2.0 * leg + kPi * 5.0) return {leg - (s - leg - kPi * 5.0), y0 + 10.0};
  const double a = (s - 2.0 * leg - kPi * 5.0) / 5.0;
  return {-5.0 * std::sin(a), y0 + 15.0 - 5.0 * std::cos(a)};
}

struct Case {
  double theta, scale, delta;
  Eigen::Vector2d trans;
  HorizontalTrack track, ref;
};

/// Track at 5 Hz stamped late by delta (the sample stamped t shows the path at t − delta); fixes
/// every 2 s of s R path + T with noise sigma per axis, `outliers` of them thrown 10–30 m away.
Case make_case(std::mt19937& rng, double sigma, double outlier_share) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), u01(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  Case c;
  c.theta = 180.0 * kDeg * U(rng);
  c.scale = 1.0 + 0.05 * U(rng);
  c.delta = 4.0 * U(rng);
  c.trans = Eigen::Vector2d(100.0 * U(rng), 100.0 * U(rng));
  const int n = 3000;
  c.track.time_s.resize(n);
  c.track.ne_m.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 0.2 * i;
    c.track.time_s[i] = t;
    c.track.ne_m.row(i) = path(t - c.delta).transpose();
  }
  const int m = 280;
  c.ref.time_s.resize(m);
  c.ref.ne_m.resize(m, 2);
  const double cs = std::cos(c.theta), sn = std::sin(c.theta);
  for (int j = 0; j < m; ++j) {
    const double tau = 10.0 + 2.0 * j;
    const Eigen::Vector2d x = path(tau);
    Eigen::Vector2d y(c.scale * (cs * x[0] - sn * x[1]) + c.trans[0],
                      c.scale * (sn * x[0] + cs * x[1]) + c.trans[1]);
    y += sigma * Eigen::Vector2d(N(rng), N(rng));
    if (u01(rng) < outlier_share) y += (10.0 + 20.0 * u01(rng)) * Eigen::Vector2d(U(rng), U(rng)).normalized();
    c.ref.time_s[j] = tau;
    c.ref.ne_m.row(j) = y.transpose();
  }
  return c;
}

TEST(TrackAlignment, RecoversRandomSimilaritiesAndTimeOffsetsWithHonestSigmas) {
  std::mt19937 rng(11);
  int within2 = 0, total = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Case c = make_case(rng, 0.5, 0.08);
    const TrackAlignment a = align_tracks(c.track, c.ref);
    ASSERT_TRUE(a.time_offset_estimated);
    const double errs[4] = {std::remainder(a.rotation_rad - c.theta, 2.0 * kPi) / a.rotation_std_rad,
                            (a.scale - c.scale) / a.scale_std, (a.translation_m[0] - c.trans[0]) / a.translation_std_m[0],
                            (a.time_offset_s - c.delta) / a.time_offset_std_s};
    for (double e : errs) {
      EXPECT_LT(std::abs(e), 4.5) << "trial " << trial;
      within2 += std::abs(e) < 2.0;
      ++total;
    }
    // The figures themselves: 0.5 m fixes every 2 s over ~10 min of survey (σ about 0.06°,
    // 0.11 %, 0.08 m and 0.04 s).
    EXPECT_LT(std::abs(std::remainder(a.rotation_rad - c.theta, 2.0 * kPi)), 0.25 * kDeg) << trial;
    EXPECT_LT(std::abs(a.scale - c.scale), 2.5e-3) << trial;
    EXPECT_LT(std::abs(a.time_offset_s - c.delta), 0.15) << trial;
    EXPECT_LT((a.translation_m - c.trans).norm(), 1.0) << trial;
    EXPECT_NEAR(a.noise_m, 0.5, 0.1) << trial;  // estimated from the residuals (MAD)
    EXPECT_GT(a.outliers, 0);
    EXPECT_LT(a.rms_after_m, 1.0);
  }
  // About 95 % of normal errors lie within 2σ; ask for 85 % of 120.
  EXPECT_GE(within2, 0.85 * total) << within2 << " of " << total;
}

TEST(TrackAlignment, RotationIsClockwiseFromAboveAndUntimedRowsPair) {
  // Untimed: row k with row k. The reference is the track turned +90°: north becomes east.
  HorizontalTrack track, ref;
  const int n = 40;
  track.ne_m.resize(n, 2);
  ref.ne_m.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d x = path(5.0 * i);
    track.ne_m.row(i) = x.transpose();
    ref.ne_m.row(i) << -x[1] * 2.0 + 3.0, x[0] * 2.0 - 1.0;  // s = 2, θ = +90°, T = (3, -1)
  }
  TrackAlignmentOptions o;
  o.noise_m = 0.01;
  const TrackAlignment a = align_tracks(track, ref, o);
  EXPECT_FALSE(a.time_offset_estimated);
  EXPECT_NEAR(a.rotation_rad, 90.0 * kDeg, 1e-9);
  EXPECT_NEAR(a.scale, 2.0, 1e-9);
  EXPECT_NEAR(a.translation_m[0], 3.0, 1e-8);
  EXPECT_NEAR(a.translation_m[1], -1.0, 1e-8);
  EXPECT_EQ(a.outliers, 0);
  const Eigen::MatrixXd aligned = apply_alignment(a, track.ne_m);
  EXPECT_LT((aligned - ref.ne_m).cwiseAbs().maxCoeff(), 1e-8);
  // North (1, 0) turns to east (0, 1): clockwise seen from above in NED.
  TrackAlignment turn;
  turn.rotation_rad = 90.0 * kDeg;
  const Eigen::MatrixXd e = apply_alignment(turn, Eigen::MatrixXd((Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished()));
  EXPECT_NEAR(e(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(e(0, 1), 1.0, 1e-12);
}

TEST(TrackAlignment, BadInputNamesTheField) {
  std::mt19937 rng(3);
  const Case good = make_case(rng, 0.5, 0.0);
  auto message = [](const HorizontalTrack& t, const HorizontalTrack& r, const TrackAlignmentOptions& o = {}) {
    try {
      align_tracks(t, r, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  Case c = good;
  c.ref.ne_m(3, 1) = std::nan("");
  EXPECT_NE(message(c.track, c.ref).find("reference.ne_m[3]"), std::string::npos);
  c = good;
  c.track.time_s[10] = c.track.time_s[9];
  EXPECT_NE(message(c.track, c.ref).find("track.time_s[10]"), std::string::npos);
  c = good;
  c.ref.time_s.array() += 1e5;  // another clock: nothing overlaps
  EXPECT_NE(message(c.track, c.ref).find("fixes overlapping the track"), std::string::npos);
  c = good;
  c.ref.time_s.resize(0);
  EXPECT_NE(message(c.track, c.ref).find("reference.time_s"), std::string::npos);
  c = good;
  c.track.ne_m.rowwise() = Eigen::RowVector2d(1.0, 2.0);  // a track that never moves
  EXPECT_NE(message(c.track, c.ref).find("expected a track that moves"), std::string::npos);
  TrackAlignmentOptions o;
  o.max_time_offset_s = -1.0;
  EXPECT_NE(message(good.track, good.ref, o).find("max_time_offset_s"), std::string::npos);
  HorizontalTrack a, b;
  a.ne_m.resize(5, 2);
  a.ne_m.setRandom();
  b.ne_m.resize(6, 2);
  b.ne_m.setRandom();
  EXPECT_NE(message(a, b).find("rows pair by index"), std::string::npos);
}

}  // namespace
}  // namespace mvp
