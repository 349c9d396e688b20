// Photomosaic speed: frames per second of our registration + global adjustment (mvp::build_mosaic
// without compositing, no navigation prior) beside OpenCV's cv::Stitcher in SCANS mode
// (estimateTransform: its feature matching and bundle adjustment) on the same frames, in the same
// run; then both full pipelines (with compositing). Medians over --repeats runs, alternating.
//
//   bench_mosaic [--frames DIR] [--repeats N] [--smoke]
//
// --frames: a folder of PNG frames (sorted by name; e.g. the synthetic survey frames that
// `python -m mvp_gnc.analysis.mosaic_synthetic --out DIR` writes); default: 50 frames of a
// procedural texture on a 5-line lawnmower (320 x 240 px, 60 % overlap along, 33 % across).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/stitching.hpp>

#include "bench_stats.hpp"
#include "mvp/imaging/mosaic.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<cv::Mat> lawnmower_frames(int lines, int per_line, cv::Size frame) {
  const int step_along = frame.width * 2 / 5, step_across = frame.height * 2 / 3;
  const cv::Size scene_size(frame.width + step_along * (per_line - 1) + 80,
                            frame.height + step_across * (lines - 1) + 80);
  cv::Mat noise(scene_size, CV_32F), fine, coarse, scene;
  cv::RNG rng(4);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, fine, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(noise, coarse, cv::Size(0, 0), 6.0);
  cv::normalize(fine, fine, 0, 1, cv::NORM_MINMAX);
  cv::normalize(coarse, coarse, 0, 1, cv::NORM_MINMAX);
  cv::Mat mix = 0.5 * fine + 0.5 * coarse;
  mix.convertTo(scene, CV_8U, 255.0);
  cv::cvtColor(scene, scene, cv::COLOR_GRAY2RGB);
  std::vector<cv::Mat> frames;
  for (int l = 0; l < lines; ++l) {
    for (int k = 0; k < per_line; ++k) {
      const int along = (l % 2 == 0) ? k : per_line - 1 - k;
      const double angle = 0.03 * std::sin(0.7 * (l * per_line + k));
      const cv::Point2f centre(40.0f + frame.width / 2.0f + along * step_along,
                               40.0f + frame.height / 2.0f + l * step_across);
      cv::Mat rot = cv::getRotationMatrix2D(centre, angle * 180.0 / CV_PI, 1.0);
      rot.at<double>(0, 2) += frame.width / 2.0 - centre.x;
      rot.at<double>(1, 2) += frame.height / 2.0 - centre.y;
      cv::Mat f;
      cv::warpAffine(scene, f, rot, frame, cv::INTER_LINEAR, cv::BORDER_REFLECT);
      frames.push_back(f);
    }
  }
  return frames;
}

std::vector<cv::Mat> read_frames(const std::string& dir, int limit) {
  std::vector<cv::String> names;
  cv::glob(dir + "/*.png", names, false);
  std::sort(names.begin(), names.end());
  std::vector<cv::Mat> frames;
  for (const auto& n : names) {
    if (static_cast<int>(frames.size()) >= limit) break;
    cv::Mat bgr = cv::imread(n, cv::IMREAD_COLOR);
    if (bgr.empty()) continue;
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    frames.push_back(rgb);
  }
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  int repeats = 3;
  std::string dir;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--smoke")) smoke = true;
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) dir = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_mosaic [--frames DIR] [--repeats N] [--smoke]\n");
      return 2;
    }
  }
  std::vector<cv::Mat> frames = dir.empty() ? (smoke ? lawnmower_frames(2, 3, {160, 120})
                                                     : lawnmower_frames(5, 10, {320, 240}))
                                            : read_frames(dir, 50);
  if (frames.size() < 2) {
    std::fprintf(stderr, "bench_mosaic: %zu frames: expected at least 2\n", frames.size());
    return 2;
  }
  if (smoke) repeats = 1;
  const int n = static_cast<int>(frames.size());
  std::printf("bench_mosaic: %d frames of %dx%d px%s, %d repeat(s), medians\n", n, frames[0].cols,
              frames[0].rows, dir.empty() ? " (procedural lawnmower)" : (" from " + dir).c_str(), repeats);

  std::vector<double> ours_reg, ours_full, cv_reg, cv_full;
  int placed = 0;
  double inlier_px = 0.0;
  int cv_status_reg = 0, cv_status_full = 0;
  cv::Size cv_pano;
  mvp::MosaicSettings settings;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    const mvp::MosaicResult m = mvp::build_mosaic(frames, {}, settings, {}, false);
    ours_reg.push_back(seconds_since(t0));
    placed = static_cast<int>(std::count(m.adjustment.placed.begin(), m.adjustment.placed.end(), true));
    inlier_px = m.adjustment.mean_error_px;

    t0 = std::chrono::steady_clock::now();
    const mvp::MosaicResult full = mvp::build_mosaic(frames, {}, settings, {}, true);
    ours_full.push_back(seconds_since(t0));

    // OpenCV's stitcher takes BGR; the conversion is outside the timing.
    std::vector<cv::Mat> bgr(frames.size());
    for (std::size_t k = 0; k < frames.size(); ++k) cv::cvtColor(frames[k], bgr[k], cv::COLOR_RGB2BGR);
    cv::Ptr<cv::Stitcher> st = cv::Stitcher::create(cv::Stitcher::SCANS);
    t0 = std::chrono::steady_clock::now();
    cv_status_reg = static_cast<int>(st->estimateTransform(bgr));
    cv_reg.push_back(seconds_since(t0));

    cv::Ptr<cv::Stitcher> st2 = cv::Stitcher::create(cv::Stitcher::SCANS);
    cv::Mat pano;
    t0 = std::chrono::steady_clock::now();
    cv_status_full = static_cast<int>(st2->stitch(bgr, pano));
    cv_full.push_back(seconds_since(t0));
    cv_pano = pano.size();
  }
  const double a = bench::median(ours_reg), b = bench::median(cv_reg);
  const double c = bench::median(ours_full), d = bench::median(cv_full);
  std::printf("%-44s %10s %10s\n", "", "s", "frames/s");
  std::printf("%-44s %10.3f %10.2f   (%d/%d placed, inlier error %.2f px)\n",
              "ours: registration + adjustment", a, n / a, placed, n, inlier_px);
  std::printf("%-44s %10.3f %10.2f   (status %d: 0 is OK)\n",
              "cv::Stitcher SCANS: estimateTransform", b, n / b, cv_status_reg);
  std::printf("%-44s %10.3f %10.2f\n", "ours: full (with compositing)", c, n / c);
  std::printf("%-44s %10.3f %10.2f   (status %d, %dx%d px)\n", "cv::Stitcher SCANS: stitch", d, n / d,
              cv_status_full, cv_pano.width, cv_pano.height);
  std::printf("ratio (ours / cv::Stitcher, frames/s): registration %.2f, full %.2f\n", b / a, d / c);
  return placed >= 2 ? 0 : 1;
}
