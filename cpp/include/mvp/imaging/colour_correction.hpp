#pragma once
// Underwater colour correction by colour balance and multi-scale fusion, after C. O. Ancuti,
// C. Ancuti, C. De Vleeschouwer and P. Bekaert, "Color Balance and Fusion for Underwater Image
// Enhancement", IEEE Trans. Image Processing 27(1), 2018 (written here from the paper's equations).
//
// Images are RGB (channel 0 red), float32 in [0, 1] inside; correct_colour() takes and returns
// 8-bit, 16-bit or float32 images of any size (1×1 included) and keeps the type. Deterministic:
// no randomness, no data-dependent thread split (OpenCV's parallel loops write disjoint pixels).
//
// 1. Channel compensation (paper Eq. 4; blue likewise, for turbid or plankton-rich water), from the
//    green channel, which water attenuates least. With channel means Ī over the image,
//      I_rc(x) = I_r(x) + α_r (Ī_g − Ī_r) (1 − I_r(x)) I_g(x)
//      I_bc(x) = I_b(x) + α_b (Ī_g − Ī_b) (1 − I_b(x)) I_g(x)
//    The (1 − I_r) I_g factor puts the correction where red is weak and green carries information.
// 2. Gray-World white balance in linear light: the water's cast multiplies each channel's linear
//    intensity (von Kries), so the gains are taken there. With lin() the sRGB decoding (IEC
//    61966-2-1) and Ī^lin_c the channel means of lin(I), each channel is scaled
//      I_wb = srgb( lin(I_c) · ḡ / Ī^lin_c ),   ḡ = (Ī^lin_r + Ī^lin_g + Ī^lin_b) / 3,
//    clipped to [0, 1]. A channel with linear mean below kMinChannelMean is left as it is.
//    (Gains on the encoded values instead leave neutral greys tinted and, on the shared colour
//    chart, the mean ΔE00 about 2 higher: 24.0 against 22.1.)
// 2b. Range normalisation (stretch_range, on by default; not a stage of the paper, which has
//    the operator N{} below but applies it only to the unsharp mask): I ← N{I_wb}. Scattered light
//    adds a veil to every channel that Gray-World's gains cannot take away, so the balanced image
//    has raised blacks and dimmed whites (its 1st–99th percentiles span only 0.41–0.59 of the
//    range on the shared LSUI images): without this the result is grey and flat.
// 3. Two inputs from the balanced image I:
//      I₁ = I^γ                                  (gamma-corrected: global contrast)
//      I₂ = (I + N{I − G_σ ∗ I}) / 2             (normalised unsharp masking: edges)
//    G_σ a Gaussian of standard deviation σ px. N{} is the paper's linear normalisation
//    ("histogram stretching"): one shift and one scale for all three channels (so it adds no
//    colour), taking the p-th percentile of all the channel values to 0 and the (100 − p)-th to
//    1, clipped (p = sharpen_clip_percent, or range_clip_percent in 2b; p = 0 is min-max). In 2b,
//    where that would multiply the values by more than kMaxStretchGain (a nearly flat image), the
//    gain is kMaxStretchGain and the room left is shared in proportion to what lay below and above
//    the percentiles, so a constant image comes back as it is. (The detail of the unsharp mask is
//    always stretched fully, as the paper has it; a flat image has none, and N{0} = 0.)
// 4. Weights per input k, from its CIE L*a*b* (D65, sRGB companding) image, L = L*/100:
//      W_L   = |∇² L|                              Laplacian contrast (3×3 kernel)
//      W_S   = ‖Lab_μ − (B₅ ∗ Lab)(x)‖ / 100        saliency (Achanta et al. 2009; B₅ the 5×5
//                                                   binomial blur, Lab_μ the image's mean Lab)
//      W_Sat = sqrt(((R − L)² + (G − L)² + (B − L)²) / 3)   saturation
//      W_k = W_L + W_S + W_Sat;   W̄_k = (W_k + δ) / (Σ_j W_j + K δ)      (K = 2 inputs)
// 5. Multi-scale fusion: R = Σ_l ↑(Σ_k G_l{W̄_k} L_l{I_k}) over a Laplacian pyramid of `levels`
//    levels (OpenCV pyrDown/pyrUp, 5×5 binomial kernel), then clipped to [0, 1]. L_l = G_l − ↑G_{l+1}
//    for l < N − 1 and L_{N−1} = G_{N−1}, so collapse(laplacian_pyramid(I)) = I to rounding.
//
// The paper gives α = 1 and δ = 0.1; it gives no value for γ, σ or the stretch's clipping, and has
// no stage 2b: those defaults are ours (docs/colour_correction.md has the measurements behind them). Bad settings or images throw InputError (`path = value: expected`). Offline tool:
// allocates freely.

#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mvp {

/// Settings of correct_colour(), with the paper's defaults where it gives them.
struct ColourCorrectionSettings {
  double red_alpha = 1.0;        ///< α_r of the red compensation (paper: 1), >= 0
  bool compensate_blue = false;  ///< also compensate blue (turbid water), with blue_alpha
  double blue_alpha = 1.0;       ///< α_b of the blue compensation, >= 0
  double gamma = 1.5;            ///< exponent γ of the first input, > 0 (paper: no value)
  double sharpen_sigma_px = 5.0; ///< σ of the unsharp-masking Gaussian, px, > 0 (paper: no value)
  /// Normalise the balanced image's range with N{} before the two inputs (stage 2b; not in the
  /// paper: without it the results keep the water's veil, grey and flat)
  bool stretch_range = true;
  /// % of the channel values saturated at each end by the range normalisation, in [0, 50)
  double range_clip_percent = 1.0;
  /// % of the channel values saturated at each end by the stretch N{} of the unsharp mask, in [0, 50)
  /// (0: plain min-max; 1: MATLAB's stretchlim default)
  double sharpen_clip_percent = 1.0;
  double delta = 0.1;            ///< δ of the weight normalisation (paper: 0.1), > 0
  int levels = 0;                ///< pyramid levels, >= 1; 0: pyramid_levels(rows, cols)

  /// Throws InputError naming the first bad field (`settings.gamma = -1: must be > 0`).
  void validate() const;
};

/// Channels whose linear mean is below this are not scaled by the white balance (a black channel
/// stays black).
inline constexpr double kMinChannelMean = 1e-6;
/// Largest factor by which the normalisation N{} multiplies values (a nearly flat image is not
/// turned into amplified noise). The shared LSUI images and the chart need 1.2–2.5.
inline constexpr double kMaxStretchGain = 4.0;

/// Image type check shared by every entry point: 3-channel RGB, CV_8U, CV_16U or CV_32F, non-empty.
/// Throws InputError naming `name`.
void check_rgb_image(const cv::Mat& image, const std::string& name);

/// `image` (8-bit, 16-bit or float32 RGB) as float32 RGB in [0, 1] (float input is clipped).
cv::Mat to_unit_float(const cv::Mat& image);
/// float32 RGB in [0, 1] back to `depth` (CV_8U, CV_16U: rounded; CV_32F: as it is).
cv::Mat from_unit_float(const cv::Mat& unit, int depth);

/// Channel means (r, g, b) of a float32 RGB image, computed in double.
cv::Scalar channel_means(const cv::Mat& unit);
/// Stage 1: red (and, with compensate_blue, blue) compensation from green (float32 RGB in [0, 1]).
cv::Mat compensate_channels(const cv::Mat& unit, const ColourCorrectionSettings& settings);
/// sRGB decoding (IEC 61966-2-1) of float32 values in [0, 1]: encoded → linear light.
cv::Mat srgb_to_linear(const cv::Mat& unit);
/// sRGB encoding of float32 linear values, clipped to [0, 1] first: linear light → encoded.
cv::Mat linear_to_srgb(const cv::Mat& linear);
/// Stage 2: Gray-World white balance in linear light, clipped to [0, 1].
cv::Mat gray_world(const cv::Mat& unit);
/// Stages 1 and 2.
cv::Mat white_balance(const cv::Mat& unit, const ColourCorrectionSettings& settings);
/// The linear normalisation N{} (header comment, stage 3) of a float32 image of any channel count:
/// one shift and scale for all channels, the clip_percent-th percentile of all values to 0 and the
/// (100 − clip_percent)-th to 1, clipped to [0, 1]. With a gain above max_gain needed, the gain is
/// max_gain and the room left is shared as it was (for values in [0, 1]); a constant image is
/// returned as it is, clipped. Throws InputError for clip_percent outside [0, 50), max_gain <= 0.
cv::Mat normalize_range(const cv::Mat& image, double clip_percent,
                        double max_gain = std::numeric_limits<double>::infinity());
/// Stage 3, first input: I^γ.
cv::Mat gamma_input(const cv::Mat& balanced, double gamma);
/// Stage 3, second input: (I + N{I − G_σ ∗ I}) / 2.
cv::Mat sharpened_input(const cv::Mat& balanced, double sigma_px, double clip_percent = 1.0);
/// Stage 4: the weight W_L + W_S + W_Sat of one input (float32, one channel, >= 0).
cv::Mat fusion_weight(const cv::Mat& input);
/// The three weight maps of one input, in the order Laplacian, saliency, saturation.
std::vector<cv::Mat> weight_maps(const cv::Mat& input);
/// Stage 4: W̄_k = (W_k + δ) / (Σ_j W_j + K δ); the result sums to 1 at every pixel.
std::vector<cv::Mat> normalized_weights(const std::vector<cv::Mat>& weights, double delta);

/// Default number of pyramid levels: 1 + floor(log2(min(rows, cols) / 8)) (coarsest level at
/// least 8 px across), at least 1.
int pyramid_levels(int rows, int cols);
/// Gaussian pyramid G_0 = image, G_{l+1} = pyrDown(G_l): `levels` images.
std::vector<cv::Mat> gaussian_pyramid(const cv::Mat& image, int levels);
/// Laplacian pyramid (see the header comment): `levels` images, the last the coarsest Gaussian.
std::vector<cv::Mat> laplacian_pyramid(const cv::Mat& image, int levels);
/// Inverse of laplacian_pyramid: G_l = L_l + pyrUp(G_{l+1}) from the top.
cv::Mat collapse_pyramid(const std::vector<cv::Mat>& pyramid);
/// Stage 5: multi-scale fusion of inputs (float32 RGB) with normalised weights (float32, one
/// channel), clipped to [0, 1].
cv::Mat fuse(const std::vector<cv::Mat>& inputs, const std::vector<cv::Mat>& weights, int levels);

/// The whole method on an 8-bit, 16-bit or float32 RGB image; the result has the input's type.
cv::Mat correct_colour(const cv::Mat& image, const ColourCorrectionSettings& settings = {});

/// Baseline for comparisons (not part of the method): CLAHE (contrast-limited adaptive histogram
/// equalisation, OpenCV's) of the L* channel of an 8-bit RGB image in L*a*b*, `tiles` × `tiles`
/// tiles, clip limit `clip_limit` (OpenCV's units: multiples of the mean histogram bin).
cv::Mat clahe_lightness(const cv::Mat& rgb8, double clip_limit = 2.0, int tiles = 8);

/// Reads an image file as RGB (8- or 16-bit as stored; grey and RGBA become RGB), turned upright by
/// its EXIF orientation. Throws InputError for a missing, unreadable or too large file (OpenCV's
/// decoders refuse more than 2^30 pixels).
cv::Mat read_image(const std::string& path);
/// Writes an 8- or 16-bit RGB image (PNG, JPEG, TIFF... by the extension). Throws InputError.
void write_image(const std::string& path, const cv::Mat& image);

}  // namespace mvp
