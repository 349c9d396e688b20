"""
Underwater colour correction on OpenCV (use mvp_gnc.analysis).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ColourCorrectionSettings', 'MosaicSettings', 'PairModel', 'build_mosaic', 'clahe_lightness', 'collapse_pyramid', 'compensate_channels', 'correct_colour', 'fuse', 'fusion_weight', 'gamma_input', 'gaussian_pyramid', 'gray_world', 'laplacian_pyramid', 'normalize_range', 'normalized_weights', 'pyramid_levels', 'read_image', 'register_pair', 'sharpened_input', 'weight_maps', 'white_balance', 'write_image']
class ColourCorrectionSettings:
    """
    Settings of correct_colour() (Ancuti et al., IEEE TIP 27(1), 2018), with the paper's defaults where
    it gives them (alpha = 1, delta = 0.1); gamma, sharpen_sigma_px, the clip percentages and the range
    normalisation (stretch_range) are not in the paper.
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raises ValueError naming the first bad field.
        """
    @property
    def blue_alpha(self) -> float:
        """
        alpha of the blue compensation, >= 0.
        """
    @blue_alpha.setter
    def blue_alpha(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def compensate_blue(self) -> bool:
        """
        Also compensate blue from green (turbid water).
        """
    @compensate_blue.setter
    def compensate_blue(self, arg0: bool) -> None:
        ...
    @property
    def delta(self) -> float:
        """
        delta of the weight normalisation (paper: 0.1), > 0.
        """
    @delta.setter
    def delta(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gamma(self) -> float:
        """
        Exponent of the first fusion input I**gamma, > 0.
        """
    @gamma.setter
    def gamma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def levels(self) -> int:
        """
        Laplacian-pyramid levels, >= 1; 0: pyramid_levels(rows, cols).
        """
    @levels.setter
    def levels(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def range_clip_percent(self) -> float:
        """
        % of the channel values saturated at each end by the range normalisation, [0, 50) (0: min-max).
        """
    @range_clip_percent.setter
    def range_clip_percent(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def red_alpha(self) -> float:
        """
        alpha of the red compensation from green (paper Eq. 4: 1), >= 0.
        """
    @red_alpha.setter
    def red_alpha(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sharpen_clip_percent(self) -> float:
        """
        % of the channel values saturated at each end by the stretch of the unsharp mask, [0, 50) (0: min-max).
        """
    @sharpen_clip_percent.setter
    def sharpen_clip_percent(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sharpen_sigma_px(self) -> float:
        """
        Standard deviation of the unsharp-masking Gaussian, px, > 0.
        """
    @sharpen_sigma_px.setter
    def sharpen_sigma_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stretch_range(self) -> bool:
        """
        Normalise the balanced image's range with N{} before the two inputs (not in the paper; without it the results keep the water's veil, grey and flat).
        """
    @stretch_range.setter
    def stretch_range(self, arg0: bool) -> None:
        ...
class PairModel:
    """
    Transform fitted by RANSAC to each pair's matches.
    
    Members:
    
      similarity
    
      homography
    """
    __members__: typing.ClassVar[dict[str, PairModel]]
    homography: typing.ClassVar[PairModel]
    similarity: typing.ClassVar[PairModel]
    @typing.overload
    def __eq__(self, other: PairModel) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PairModel) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class MosaicSettings:
    """
    Settings of build_mosaic() (mvp/imaging/mosaic.hpp states the method). Pixel quantities are frame
    pixels; prior_sigma_px is in mosaic-plane pixels.
    """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        Raises ValueError naming the first bad field.
        """
    @property
    def blend_bands(self) -> int:
        """
        Multi-band blending bands, 0 (feather) ... 10.
        """
    @blend_bands.setter
    def blend_bands(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def canvas_scale(self) -> float:
        """
        Output px per mosaic-plane px, (0, 4].
        """
    @canvas_scale.setter
    def canvas_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def exposure_compensation(self) -> bool:
        """
        Block gain compensation before blending.
        """
    @exposure_compensation.setter
    def exposure_compensation(self, arg0: bool) -> None:
        ...
    @property
    def find_seams(self) -> bool:
        """
        Dynamic-programming seams before blending.
        """
    @find_seams.setter
    def find_seams(self, arg0: bool) -> None:
        ...
    @property
    def huber_px(self) -> float:
        """
        Huber loss scale of the adjustment, px, > 0.
        """
    @huber_px.setter
    def huber_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inlier_fraction(self) -> float:
        """
        Share of a pair's candidate matches that must be RANSAC inliers, [0, 1).
        """
    @inlier_fraction.setter
    def inlier_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def match_ratio(self) -> float:
        """
        Lowe's ratio test threshold, (0, 1].
        """
    @match_ratio.setter
    def match_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_features(self) -> int:
        """
        ORB keypoints per frame, >= 10.
        """
    @max_features.setter
    def max_features(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Levenberg-Marquardt iterations, >= 1.
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_pair_points(self) -> int:
        """
        Inliers per pair kept for the adjustment, >= 4.
        """
    @max_pair_points.setter
    def max_pair_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_inliers(self) -> int:
        """
        Inliers for a pair to count, >= 4.
        """
    @min_inliers.setter
    def min_inliers(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_overlap(self) -> float:
        """
        Footprint overlap (fraction of the smaller) of a candidate pair, (0, 1].
        """
    @min_overlap.setter
    def min_overlap(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pair_model(self) -> PairModel:
        """
        PairModel.similarity or .homography.
        """
    @pair_model.setter
    def pair_model(self, arg0: PairModel) -> None:
        ...
    @property
    def prior_heading_sigma_rad(self) -> float:
        """
        1-sigma of the navigation prior's heading (rotation on the plane), rad, > 0.
        """
    @prior_heading_sigma_rad.setter
    def prior_heading_sigma_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def prior_radius_px(self) -> float:
        """
        Search radius around the navigation prior's prediction, px, > 0.
        """
    @prior_radius_px.setter
    def prior_radius_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def prior_scale_sigma(self) -> float:
        """
        1-sigma of the navigation prior's scale (altitude), relative, > 0.
        """
    @prior_scale_sigma.setter
    def prior_scale_sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def prior_sigma_px(self) -> float:
        """
        1-sigma of the navigation prior's position, mosaic px, > 0.
        """
    @prior_sigma_px.setter
    def prior_sigma_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ransac_threshold_px(self) -> float:
        """
        RANSAC inlier distance, px, > 0.
        """
    @ransac_threshold_px.setter
    def ransac_threshold_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
def build_mosaic(frames: typing.Any, priors: typing.Any = None, settings: MosaicSettings = ..., progress: typing.Any = None, compose: bool = True) -> dict:
    """
    Registers, adjusts and (compose=True) blends frames into one mosaic.
    
    frames: list of (height, width) or (height, width, 3) uint8 arrays, all of one shape (at least 2).
    priors: None, or (n, 3, 3) float64: frame pixel -> mosaic-plane pixel, from the navigation.
    progress: None or a callable (stage, done, total). Returns a dict: transforms (n, 3, 3) frame pixel
    -> mosaic-plane pixel, placed (n,) bool, pairs (list of register_pair dicts), attempted_pairs,
    mean_error_px / rms_error_px (inlier distances after adjustment), initial_rms_px, residual_pairs,
    iterations, and with compose: image (H, W, 3) uint8, mask (H, W) uint8, origin (2,) mosaic-plane
    coordinates of the image's top-left corner, scale (output px per mosaic px).
    """
def clahe_lightness(image: numpy.typing.ArrayLike, clip_limit: typing.SupportsFloat | typing.SupportsIndex = 2.0, tiles: typing.SupportsInt | typing.SupportsIndex = 8) -> numpy.typing.NDArray[typing.Any]:
    """
    Baseline: OpenCV's CLAHE on the L* of an 8-bit RGB image (tiles x tiles tiles).
    """
def collapse_pyramid(pyramid: collections.abc.Sequence[typing.Any]) -> numpy.typing.NDArray[typing.Any]:
    """
    Inverse of laplacian_pyramid.
    """
def compensate_channels(image: numpy.typing.ArrayLike, settings: ColourCorrectionSettings = ...) -> numpy.typing.NDArray[typing.Any]:
    """
    Stage 1: I_rc = I_r + alpha (mean_g - mean_r)(1 - I_r) I_g (and blue if asked); float32 out.
    """
def correct_colour(image: numpy.typing.ArrayLike, settings: ColourCorrectionSettings = ...) -> numpy.typing.NDArray[typing.Any]:
    """
    The whole method: compensation, Gray-World, the range normalisation, the two inputs, their weights
    and the multi-scale fusion.
    
    image: (height, width, 3) RGB, uint8, uint16 or float32 in [0, 1]. Returns an array of the same
    shape and dtype. Releases the GIL (threads may correct several images at once).
    """
def fuse(inputs: collections.abc.Sequence[typing.Any], weights: collections.abc.Sequence[typing.Any], levels: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[typing.Any]:
    """
    Multi-scale fusion: sum over levels and inputs of G_l{weight} * L_l{input}, clipped to [0, 1].
    """
def fusion_weight(image: numpy.typing.ArrayLike) -> numpy.typing.NDArray[typing.Any]:
    """
    W_L + W_S + W_Sat of one input, (height, width) float32.
    """
def gamma_input(image: numpy.typing.ArrayLike, gamma: typing.SupportsFloat | typing.SupportsIndex = 1.5) -> numpy.typing.NDArray[typing.Any]:
    """
    First input: I**gamma.
    """
def gaussian_pyramid(image: numpy.typing.ArrayLike, levels: typing.SupportsInt | typing.SupportsIndex) -> list:
    """
    Gaussian pyramid (float32 RGB levels, finest first).
    """
def gray_world(image: numpy.typing.ArrayLike) -> numpy.typing.NDArray[typing.Any]:
    """
    Stage 2: Gray-World in linear light: each channel's sRGB-decoded values scaled by grey mean / channel mean, clipped, encoded again; float32 out.
    """
def laplacian_pyramid(image: numpy.typing.ArrayLike, levels: typing.SupportsInt | typing.SupportsIndex) -> list:
    """
    Laplacian pyramid (float32 levels, finest first; the last is the coarsest Gaussian level).
    """
def normalize_range(image: numpy.typing.ArrayLike, clip_percent: typing.SupportsFloat | typing.SupportsIndex = 1.0, max_gain: typing.SupportsFloat | typing.SupportsIndex = 4.0) -> numpy.typing.NDArray[typing.Any]:
    """
    N{}: one shift and scale for all channels taking the clip_percent-th percentile of all values to 0 and the (100 - clip_percent)-th to 1, gain at most max_gain (the room left shared as it was; a constant image unchanged), clipped; float32 out.
    """
def normalized_weights(weights: collections.abc.Sequence[typing.Any], delta: typing.SupportsFloat | typing.SupportsIndex = 0.1) -> list:
    """
    (W_k + delta) / (sum_j W_j + K delta) for each (height, width) float32 map.
    """
def pyramid_levels(rows: typing.SupportsInt | typing.SupportsIndex, cols: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    Default pyramid depth: 1 + floor(log2(min(rows, cols) / 8)), at least 1.
    """
def read_image(path: str) -> numpy.typing.NDArray[typing.Any]:
    """
    (height, width, 3) RGB uint8 or uint16 (as stored), turned upright by its EXIF orientation.
    """
def register_pair(frame_i: numpy.typing.ArrayLike, frame_j: numpy.typing.ArrayLike, settings: MosaicSettings = ..., prior_ij: numpy.typing.ArrayLike = None) -> typing.Any:
    """
    ORB features of both frames, matched (within settings.prior_radius_px of prior_ij's prediction when
    given) and verified by RANSAC. frame_i, frame_j: (height, width) or (height, width, 3) uint8 of one
    size. prior_ij: (3, 3) frame-j pixel -> frame-i pixel, or None. Returns None when the pair does not
    verify, else a dict: h_ij (3, 3, frame j -> frame i), points_i, points_j ((n, 2) inliers, px),
    inliers, candidates, rms_px, constrained.
    """
def sharpened_input(image: numpy.typing.ArrayLike, sigma_px: typing.SupportsFloat | typing.SupportsIndex = 5.0, clip_percent: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> numpy.typing.NDArray[typing.Any]:
    """
    Second input: (I + N{I - G_sigma * I}) / 2, N the stretch to [0, 1] of all channels at once (normalize_range).
    """
def weight_maps(image: numpy.typing.ArrayLike) -> list:
    """
    [laplacian, saliency, saturation] weight maps of one input, (height, width) float32 each.
    """
def white_balance(image: numpy.typing.ArrayLike, settings: ColourCorrectionSettings = ...) -> numpy.typing.NDArray[typing.Any]:
    """
    Stages 1 and 2; float32 out.
    """
def write_image(path: str, image: numpy.typing.ArrayLike) -> None:
    """
    Writes a (height, width, 3) RGB uint8 or uint16 image.
    """
