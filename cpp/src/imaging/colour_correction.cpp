#include "mvp/imaging/colour_correction.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <tuple>
#include <utility>
#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mvp/core/error.hpp"

namespace mvp {

namespace {

std::string depth_name(int depth) {
  switch (depth) {
    case CV_8U: return "uint8";
    case CV_8S: return "int8";
    case CV_16U: return "uint16";
    case CV_16S: return "int16";
    case CV_32S: return "int32";
    case CV_32F: return "float32";
    case CV_64F: return "float64";
    default: return "depth " + std::to_string(depth);
  }
}

void require_positive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(field, format_number(value), "must be finite and > 0");
}

void require_non_negative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw InputError(field, format_number(value), "must be finite and >= 0");
}

// A percentage clipped at each end of a range: [0, 50).
void require_clip_percent(double value, const char* field) {
  if (!(value >= 0.0 && value < 50.0)) throw InputError(field, format_number(value), "must be in [0, 50)");
}

void check_unit(const cv::Mat& unit, const char* name) {
  if (unit.empty() || unit.type() != CV_32FC3)
    throw InputError(name, unit.empty() ? "empty" : "type " + std::to_string(unit.type()),
                     "expected a non-empty float32 RGB image (CV_32FC3)");
}

// The binomial kernel [1 4 6 4 1] / 16 of the saliency blur (and of OpenCV's pyramids).
const cv::Mat& binomial5() {
  static const cv::Mat k = (cv::Mat_<float>(5, 1) << 1.f / 16, 4.f / 16, 6.f / 16, 4.f / 16, 1.f / 16);
  return k;
}

// Clip to [0, 1] in place, per element of every channel. (cv::min/max with a Scalar are avoided:
// OpenCV takes a 1×1 image for the scalar there and returns a 4×1 double array.) NaN becomes 0.
void clip_unit(cv::Mat& m) {
  cv::threshold(m, m, 1.0, 1.0, cv::THRESH_TRUNC);
  cv::threshold(m, m, 0.0, 0.0, cv::THRESH_TOZERO);
}

// a · m + b, per element (every channel), as float32.
cv::Mat affine(const cv::Mat& m, double a, double b) {
  cv::Mat out;
  m.convertTo(out, CV_32F, a, b);
  return out;
}

// Each channel c scaled by gain[c].
cv::Mat scale_channels(const cv::Mat& m, const cv::Scalar& gain) {
  std::vector<cv::Mat> ch;
  cv::split(m, ch);
  for (int c = 0; c < static_cast<int>(ch.size()); ++c) ch[c] = affine(ch[c], gain[c], 0.0);
  cv::Mat out;
  cv::merge(ch, out);
  return out;
}

cv::Mat to_three_channels(const cv::Mat& one) {
  cv::Mat three;
  cv::merge(std::vector<cv::Mat>{one, one, one}, three);
  return three;
}

}  // namespace

void ColourCorrectionSettings::validate() const {
  require_non_negative(red_alpha, "settings.red_alpha");
  require_non_negative(blue_alpha, "settings.blue_alpha");
  require_positive(gamma, "settings.gamma");
  require_positive(sharpen_sigma_px, "settings.sharpen_sigma_px");
  require_clip_percent(range_clip_percent, "settings.range_clip_percent");
  require_clip_percent(sharpen_clip_percent, "settings.sharpen_clip_percent");
  require_positive(delta, "settings.delta");
  if (levels < 0)
    throw InputError("settings.levels", std::to_string(levels), "must be >= 0 (0: chosen from the size)");
}

void check_rgb_image(const cv::Mat& image, const std::string& name) {
  if (image.empty())
    throw InputError(name, "empty", "expected a non-empty RGB image");
  if (image.channels() != 3)
    throw InputError(name + ".channels", std::to_string(image.channels()), "expected 3 (RGB)");
  const int depth = image.depth();
  if (depth != CV_8U && depth != CV_16U && depth != CV_32F)
    throw InputError(name + ".dtype", depth_name(depth), "expected uint8, uint16 or float32");
}

cv::Mat to_unit_float(const cv::Mat& image) {
  check_rgb_image(image, "image");
  cv::Mat unit;
  switch (image.depth()) {
    case CV_8U: image.convertTo(unit, CV_32F, 1.0 / 255.0); break;
    case CV_16U: image.convertTo(unit, CV_32F, 1.0 / 65535.0); break;
    default:
      // NaN-safe clip: max(NaN, 0) is 0 in OpenCV's comparisons, so NaN never gets through.
      image.copyTo(unit);
      cv::patchNaNs(unit, 0.0);
      clip_unit(unit);
  }
  return unit;
}

cv::Mat from_unit_float(const cv::Mat& unit, int depth) {
  check_unit(unit, "unit");
  cv::Mat out;
  switch (depth) {
    case CV_8U: unit.convertTo(out, CV_8U, 255.0); break;  // saturate_cast rounds to nearest
    case CV_16U: unit.convertTo(out, CV_16U, 65535.0); break;
    case CV_32F: out = unit.clone(); break;
    default: throw InputError("depth", depth_name(depth), "expected uint8, uint16 or float32");
  }
  return out;
}

cv::Scalar channel_means(const cv::Mat& unit) {
  check_unit(unit, "image");
  return cv::mean(unit);
}

cv::Mat compensate_channels(const cv::Mat& unit, const ColourCorrectionSettings& settings) {
  check_unit(unit, "image");
  settings.validate();
  const cv::Scalar mean = cv::mean(unit);
  std::vector<cv::Mat> ch;
  cv::split(unit, ch);
  const cv::Mat& g = ch[1];
  auto compensate = [&](int c, double alpha) {
    // I_c + α (Ī_g − Ī_c) (1 − I_c) I_g
    const double gain = alpha * (mean[1] - mean[c]);
    cv::Mat term = affine(ch[c], -1.0, 1.0).mul(g, gain);
    cv::add(ch[c], term, ch[c]);
  };
  compensate(0, settings.red_alpha);
  if (settings.compensate_blue) compensate(2, settings.blue_alpha);
  cv::Mat out;
  cv::merge(ch, out);
  clip_unit(out);
  return out;
}

namespace {
void check_float(const cv::Mat& m, const char* name) {
  if (m.empty() || m.depth() != CV_32F)
    throw InputError(name, m.empty() ? "empty" : depth_name(m.depth()), "expected a float32 image");
}

// `curve` everywhere, `line` where x <= knee (x already clipped to [0, 1]); vectorised by OpenCV.
cv::Mat piecewise(const cv::Mat& x, double knee, const cv::Mat& line, const cv::Mat& curve) {
  cv::Mat below;
  cv::compare(x, knee, below, cv::CMP_LE);
  cv::Mat out = curve.clone();
  line.copyTo(out, below);
  return out;
}
}  // namespace

cv::Mat srgb_to_linear(const cv::Mat& unit) {
  check_float(unit, "image");
  cv::Mat x = unit.clone();
  cv::patchNaNs(x, 0.0);
  clip_unit(x);
  cv::Mat curve;
  cv::pow(affine(x, 1.0 / 1.055, 0.055 / 1.055), 2.4, curve);  // ((x + 0.055) / 1.055)^2.4
  return piecewise(x, 0.04045, affine(x, 1.0 / 12.92, 0.0), curve);
}

cv::Mat linear_to_srgb(const cv::Mat& linear) {
  check_float(linear, "image");
  cv::Mat x = linear.clone();
  cv::patchNaNs(x, 0.0);
  clip_unit(x);
  cv::Mat curve;
  cv::pow(x, 1.0 / 2.4, curve);
  return piecewise(x, 0.0031308, affine(x, 12.92, 0.0), affine(curve, 1.055, -0.055));
}

cv::Mat gray_world(const cv::Mat& unit) {
  check_unit(unit, "image");
  const cv::Mat linear = srgb_to_linear(unit);
  const cv::Scalar mean = cv::mean(linear);
  const double grey = (mean[0] + mean[1] + mean[2]) / 3.0;
  cv::Scalar gain;
  for (int c = 0; c < 3; ++c) gain[c] = mean[c] > kMinChannelMean ? grey / mean[c] : 1.0;
  return linear_to_srgb(scale_channels(linear, gain));
}

cv::Mat white_balance(const cv::Mat& unit, const ColourCorrectionSettings& settings) {
  return gray_world(compensate_channels(unit, settings));
}

cv::Mat gamma_input(const cv::Mat& balanced, double gamma) {
  check_unit(balanced, "image");
  require_positive(gamma, "gamma");
  cv::Mat out;
  cv::pow(balanced, gamma, out);
  return out;
}

namespace {
// The k-th smallest of all the values of a float32 image (every channel) for k = floor(p / 100 · (n − 1))
// at p = percent and at p = 100 − percent: one copy of the values, two partial sorts.
std::pair<double, double> order_statistics(const cv::Mat& m, double percent) {
  std::vector<float> v;
  const cv::Mat flat = m.isContinuous() ? m.reshape(1, 1) : m.clone().reshape(1, 1);
  v.assign(flat.begin<float>(), flat.end<float>());
  auto rank = [&](double p) {
    return static_cast<std::ptrdiff_t>(std::floor(p / 100.0 * static_cast<double>(v.size() - 1)));
  };
  const std::ptrdiff_t lo = rank(percent), hi = rank(100.0 - percent);
  std::nth_element(v.begin(), v.begin() + lo, v.end());
  const double low = v[static_cast<std::size_t>(lo)];
  // Everything after lo is >= v[lo], so the upper rank lies there.
  if (hi > lo) std::nth_element(v.begin() + lo + 1, v.begin() + hi, v.end());
  return {low, v[static_cast<std::size_t>(hi)]};
}
}  // namespace

cv::Mat normalize_range(const cv::Mat& image, double clip_percent, double max_gain) {
  check_float(image, "image");
  require_clip_percent(clip_percent, "clip_percent");
  if (!(max_gain > 0.0)) throw InputError("max_gain", format_number(max_gain), "must be > 0");
  double lo = 0.0, hi = 0.0;
  if (clip_percent > 0.0) {
    std::tie(lo, hi) = order_statistics(image, clip_percent);
  } else {
    cv::minMaxLoc(image.reshape(1), &lo, &hi);
  }
  const double range = hi - lo;
  cv::Mat out;
  if (!(range > 0.0)) {  // constant (to the percentiles): nothing to stretch
    out = image.clone();
  } else if (range * max_gain >= 1.0) {
    out = affine(image, 1.0 / range, -lo / range);
  } else {
    // Gain max_gain; the room 1 − max_gain·range is shared as it was, lo below and 1 − hi above.
    const double offset = range < 1.0 ? lo * (1.0 - max_gain * range) / (1.0 - range) : 0.0;
    out = affine(image, max_gain, offset - max_gain * lo);
  }
  clip_unit(out);
  return out;
}

cv::Mat sharpened_input(const cv::Mat& balanced, double sigma_px, double clip_percent) {
  check_unit(balanced, "image");
  require_positive(sigma_px, "sigma_px");
  require_clip_percent(clip_percent, "clip_percent");
  cv::Mat blurred;
  cv::GaussianBlur(balanced, blurred, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_REFLECT_101);
  cv::Mat diff;
  cv::subtract(balanced, blurred, diff);
  cv::Mat out;
  cv::addWeighted(balanced, 0.5, normalize_range(diff, clip_percent), 0.5, 0.0, out);
  return out;
}

std::vector<cv::Mat> weight_maps(const cv::Mat& input) {
  check_unit(input, "input");
  cv::Mat lab;
  cv::cvtColor(input, lab, cv::COLOR_RGB2Lab);
  std::vector<cv::Mat> lab_ch;
  cv::split(lab, lab_ch);
  const cv::Mat lum = affine(lab_ch[0], 1.0 / 100.0, 0.0);

  cv::Mat laplacian;
  cv::Laplacian(lum, laplacian, CV_32F, 1, 1.0, 0.0, cv::BORDER_REFLECT_101);
  laplacian = cv::abs(laplacian);  // element-wise on one channel: no scalar involved

  cv::Mat blurred;
  cv::sepFilter2D(lab, blurred, CV_32F, binomial5(), binomial5(), cv::Point(-1, -1), 0.0,
                  cv::BORDER_REFLECT_101);
  const cv::Scalar mean_lab = cv::mean(lab);
  std::vector<cv::Mat> blurred_ch;
  cv::split(blurred, blurred_ch);
  cv::Mat sum_dsq = cv::Mat::zeros(lum.size(), CV_32F);
  for (int c = 0; c < 3; ++c) {
    const cv::Mat d = affine(blurred_ch[c], 1.0, -mean_lab[c]);
    cv::accumulateSquare(d, sum_dsq);
  }
  cv::Mat saliency;
  cv::sqrt(sum_dsq, saliency);
  saliency = affine(saliency, 1.0 / 100.0, 0.0);

  std::vector<cv::Mat> rgb;
  cv::split(input, rgb);
  cv::Mat sum_sq = cv::Mat::zeros(lum.size(), CV_32F);
  for (const cv::Mat& c : rgb) {
    cv::Mat d;
    cv::subtract(c, lum, d);
    cv::accumulateSquare(d, sum_sq);
  }
  cv::Mat saturation;
  cv::sqrt(affine(sum_sq, 1.0 / 3.0, 0.0), saturation);
  return {laplacian, saliency, saturation};
}

cv::Mat fusion_weight(const cv::Mat& input) {
  const std::vector<cv::Mat> w = weight_maps(input);
  return w[0] + w[1] + w[2];
}

std::vector<cv::Mat> normalized_weights(const std::vector<cv::Mat>& weights, double delta) {
  if (weights.empty()) throw InputError("weights", "[]", "expected at least one weight map");
  require_positive(delta, "delta");
  cv::Mat total = cv::Mat::zeros(weights[0].size(), CV_32F);
  for (size_t k = 0; k < weights.size(); ++k) {
    const cv::Mat& w = weights[k];
    if (w.type() != CV_32FC1 || w.size() != weights[0].size())
      throw InputError("weights[" + std::to_string(k) + "]", "type " + std::to_string(w.type()),
                       "expected float32 one-channel maps of one size");
    cv::add(total, w, total);
  }
  const cv::Mat denom = affine(total, 1.0, static_cast<double>(weights.size()) * delta);
  std::vector<cv::Mat> out;
  for (const cv::Mat& w : weights) {
    cv::Mat n;
    cv::divide(affine(w, 1.0, delta), denom, n);
    out.push_back(n);
  }
  return out;
}

int pyramid_levels(int rows, int cols) {
  const int side = std::min(rows, cols);
  if (side < 16) return 1;
  return 1 + static_cast<int>(std::floor(std::log2(side / 8.0)));
}

namespace {
// Most levels that still halve the image: beyond this pyrDown keeps returning 1 px.
int max_levels(const cv::Mat& image) {
  const int side = std::max(1, std::min(image.rows, image.cols));
  return 1 + static_cast<int>(std::floor(std::log2(static_cast<double>(side))));
}

void check_levels(int levels) {
  if (levels < 1) throw InputError("levels", std::to_string(levels), "must be >= 1");
}
}  // namespace

std::vector<cv::Mat> gaussian_pyramid(const cv::Mat& image, int levels) {
  check_levels(levels);
  if (image.empty()) throw InputError("image", "empty", "expected a non-empty image");
  levels = std::min(levels, max_levels(image));
  std::vector<cv::Mat> pyr{image};
  for (int l = 1; l < levels; ++l) {
    cv::Mat down;
    cv::pyrDown(pyr.back(), down, cv::Size(), cv::BORDER_REFLECT_101);
    pyr.push_back(down);
  }
  return pyr;
}

std::vector<cv::Mat> laplacian_pyramid(const cv::Mat& image, int levels) {
  std::vector<cv::Mat> pyr = gaussian_pyramid(image, levels);
  for (size_t l = 0; l + 1 < pyr.size(); ++l) {
    cv::Mat up;
    cv::pyrUp(pyr[l + 1], up, pyr[l].size(), cv::BORDER_REFLECT_101);
    cv::Mat detail;  // a new buffer: pyr[0] shares the caller's image
    cv::subtract(pyr[l], up, detail);
    pyr[l] = detail;
  }
  return pyr;
}

cv::Mat collapse_pyramid(const std::vector<cv::Mat>& pyramid) {
  if (pyramid.empty()) throw InputError("pyramid", "[]", "expected at least one level");
  cv::Mat image = pyramid.back().clone();
  for (size_t l = pyramid.size() - 1; l-- > 0;) {
    cv::Mat up;
    cv::pyrUp(image, up, pyramid[l].size(), cv::BORDER_REFLECT_101);
    cv::Mat finer;
    cv::add(pyramid[l], up, finer);
    image = finer;
  }
  return image;
}

cv::Mat fuse(const std::vector<cv::Mat>& inputs, const std::vector<cv::Mat>& weights, int levels) {
  if (inputs.empty() || inputs.size() != weights.size())
    throw InputError("weights", std::to_string(weights.size()) + " maps",
                     "expected one per input (" + std::to_string(inputs.size()) + ")");
  check_levels(levels);
  std::vector<cv::Mat> fused;
  for (size_t k = 0; k < inputs.size(); ++k) {
    check_unit(inputs[k], "inputs");
    if (weights[k].type() != CV_32FC1 || weights[k].size() != inputs[k].size())
      throw InputError("weights[" + std::to_string(k) + "]", "type " + std::to_string(weights[k].type()),
                       "expected a float32 one-channel map of the input's size");
    const std::vector<cv::Mat> lap = laplacian_pyramid(inputs[k], levels);
    const std::vector<cv::Mat> gw = gaussian_pyramid(weights[k], levels);
    if (fused.empty())
      for (const cv::Mat& l : lap) fused.push_back(cv::Mat::zeros(l.size(), CV_32FC3));
    for (size_t l = 0; l < lap.size(); ++l) {
      cv::Mat term;
      cv::multiply(lap[l], to_three_channels(gw[l]), term);
      cv::add(fused[l], term, fused[l]);
    }
  }
  cv::Mat out = collapse_pyramid(fused);
  clip_unit(out);
  return out;
}

cv::Mat correct_colour(const cv::Mat& image, const ColourCorrectionSettings& settings) {
  settings.validate();
  check_rgb_image(image, "image");
  const cv::Mat unit = to_unit_float(image);
  const cv::Mat balanced = settings.stretch_range
                               ? normalize_range(white_balance(unit, settings), settings.range_clip_percent,
                                                 kMaxStretchGain)
                               : white_balance(unit, settings);
  const std::vector<cv::Mat> inputs{gamma_input(balanced, settings.gamma),
                                    sharpened_input(balanced, settings.sharpen_sigma_px,
                                                    settings.sharpen_clip_percent)};
  const std::vector<cv::Mat> weights =
      normalized_weights({fusion_weight(inputs[0]), fusion_weight(inputs[1])}, settings.delta);
  const int levels = settings.levels > 0 ? settings.levels : pyramid_levels(image.rows, image.cols);
  return from_unit_float(fuse(inputs, weights, levels), image.depth());
}

cv::Mat clahe_lightness(const cv::Mat& rgb8, double clip_limit, int tiles) {
  check_rgb_image(rgb8, "image");
  if (rgb8.depth() != CV_8U) throw InputError("image.dtype", depth_name(rgb8.depth()), "expected uint8");
  require_positive(clip_limit, "clip_limit");
  if (tiles < 1) throw InputError("tiles", std::to_string(tiles), "must be >= 1");
  cv::Mat lab;
  cv::cvtColor(rgb8, lab, cv::COLOR_RGB2Lab);
  std::vector<cv::Mat> ch;
  cv::split(lab, ch);
  cv::Ptr<cv::CLAHE> clahe = cv::createCLAHE(clip_limit, cv::Size(tiles, tiles));
  clahe->apply(ch[0], ch[0]);
  cv::merge(ch, lab);
  cv::Mat out;
  cv::cvtColor(lab, out, cv::COLOR_Lab2RGB);
  return out;
}

namespace {
constexpr const char* kDecodable =
    "expected an image file OpenCV can decode (PNG, JPEG, TIFF...) of at most 2^30 pixels";
}  // namespace

cv::Mat read_image(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, "(missing)", "expected an image file");
  if (!S_ISREG(st.st_mode)) throw InputError(path, "(not a regular file)", "expected an image file");
  if (!std::ifstream(path, std::ios::binary).good())
    throw InputError(path, "(unreadable)", "expected a readable image file");
  cv::Mat bgr;
  try {
    bgr = cv::imread(path, cv::IMREAD_COLOR | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception& e) {  // OpenCV's size guard, or a decoder's assertion
    throw InputError(path, "(not decodable)", std::string(kDecodable) + " (OpenCV: " + e.err + ")");
  }
  if (bgr.empty()) throw InputError(path, "(not decodable)", kDecodable);
  if (bgr.depth() != CV_8U && bgr.depth() != CV_16U && bgr.depth() != CV_32F) {
    cv::Mat converted;
    bgr.convertTo(converted, CV_32F);
    bgr = converted;
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

void write_image(const std::string& path, const cv::Mat& image) {
  check_rgb_image(image, "image");
  if (image.depth() == CV_32F)
    throw InputError("image.dtype", "float32", "expected uint8 or uint16 (convert first)");
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  bool ok = false;
  try {
    ok = cv::imwrite(path, bgr);
  } catch (const cv::Exception& e) {
    throw InputError(path, "(not written)", std::string("expected a writable image path: ") + e.what());
  }
  if (!ok) throw InputError(path, "(not written)", "expected a writable path with an image extension");
}

}  // namespace mvp
