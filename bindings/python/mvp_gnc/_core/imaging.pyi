"""
Underwater colour correction on OpenCV (use mvp_gnc.analysis).
"""
from __future__ import annotations
import collections.abc
import numpy
import typing
__all__: list[str] = ['ColourCorrectionSettings', 'clahe_lightness', 'collapse_pyramid', 'compensate_channels', 'correct_colour', 'fuse', 'fusion_weight', 'gamma_input', 'gaussian_pyramid', 'gray_world', 'laplacian_pyramid', 'normalized_weights', 'pyramid_levels', 'read_image', 'sharpened_input', 'weight_maps', 'white_balance', 'write_image']
class ColourCorrectionSettings:
    """
    Settings of correct_colour() (Ancuti et al., IEEE TIP 27(1), 2018), with the paper's defaults where
    it gives them (alpha = 1, delta = 0.1); gamma and sharpen_sigma_px are not given in the paper.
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
        % of pixels saturated at each end by the stretch of the unsharp mask, [0, 50) (0: min-max).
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
def clahe_lightness(image: typing.Any, clip_limit: typing.SupportsFloat | typing.SupportsIndex = 2.0, tiles: typing.SupportsInt | typing.SupportsIndex = 8) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    Baseline: OpenCV's CLAHE on the L* of an 8-bit RGB image (tiles x tiles tiles).
    """
def collapse_pyramid(pyramid: collections.abc.Sequence[typing.Any]) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    Inverse of laplacian_pyramid.
    """
def compensate_channels(image: typing.Any, settings: ColourCorrectionSettings = ...) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    Stage 1: I_rc = I_r + alpha (mean_g - mean_r)(1 - I_r) I_g (and blue if asked); float32 out.
    """
def correct_colour(image: typing.Any, settings: ColourCorrectionSettings = ...) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    The whole method: compensation, Gray-World, the two inputs, their weights and the multi-scale fusion.
    
    image: (height, width, 3) RGB, uint8, uint16 or float32 in [0, 1]. Returns an array of the same
    shape and dtype. Releases the GIL (threads may correct several images at once).
    """
def fuse(inputs: collections.abc.Sequence[typing.Any], weights: collections.abc.Sequence[typing.Any], levels: typing.SupportsInt | typing.SupportsIndex) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    Multi-scale fusion: sum over levels and inputs of G_l{weight} * L_l{input}, clipped to [0, 1].
    """
def fusion_weight(image: typing.Any) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    W_L + W_S + W_Sat of one input, (height, width) float32.
    """
def gamma_input(image: typing.Any, gamma: typing.SupportsFloat | typing.SupportsIndex = 1.5) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    First input: I**gamma.
    """
def gaussian_pyramid(image: typing.Any, levels: typing.SupportsInt | typing.SupportsIndex) -> list:
    """
    Gaussian pyramid (float32 RGB levels, finest first).
    """
def gray_world(image: typing.Any) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    Stage 2: each channel scaled by grey mean / channel mean, clipped; float32 out.
    """
def laplacian_pyramid(image: typing.Any, levels: typing.SupportsInt | typing.SupportsIndex) -> list:
    """
    Laplacian pyramid (float32 levels, finest first; the last is the coarsest Gaussian level).
    """
def normalized_weights(weights: collections.abc.Sequence[typing.Any], delta: typing.SupportsFloat | typing.SupportsIndex = 0.1) -> list:
    """
    (W_k + delta) / (sum_j W_j + K delta) for each (height, width) float32 map.
    """
def pyramid_levels(rows: typing.SupportsInt | typing.SupportsIndex, cols: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    Default pyramid depth: 1 + floor(log2(min(rows, cols) / 8)), at least 1.
    """
def read_image(path: str) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    (height, width, 3) RGB uint8 or uint16 (as stored), turned upright by its EXIF orientation.
    """
def sharpened_input(image: typing.Any, sigma_px: typing.SupportsFloat | typing.SupportsIndex = 5.0, clip_percent: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    Second input: (I + N{I - G_sigma * I}) / 2, N the per-channel stretch to [0, 1] between the clip_percent-th and (100 - clip_percent)-th percentiles.
    """
def weight_maps(image: typing.Any) -> list:
    """
    [laplacian, saliency, saturation] weight maps of one input, (height, width) float32 each.
    """
def white_balance(image: typing.Any, settings: ColourCorrectionSettings = ...) -> numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]:
    """
    Stages 1 and 2; float32 out.
    """
def write_image(path: str, image: typing.Any) -> None:
    """
    Writes a (height, width, 3) RGB uint8 or uint16 image.
    """
