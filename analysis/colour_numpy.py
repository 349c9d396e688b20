"""The colour correction of :mod:`mvp_gnc.analysis.colour` written again in plain numpy/scipy.

A straightforward, readable second implementation of the same equations (float64, scipy.ndimage
filters with the same kernels and mirrored borders as the OpenCV calls of the C++ core). It serves
two purposes: an oracle for the tests (stage by stage) and the peer of the speed figure
(``python -m mvp_gnc.analysis.colour_study``). Known differences from the C++ core, all small: the
C++ core works in float32 (its percentiles of float32 values too), OpenCV's L*a*b* conversion uses a D65 white of (0.950456, 1, 1.088754)
and a tabulated sRGB curve, and OpenCV's pyrUp treats the last row and column differently from the
zero-insertion upsampling here. The tests bound the resulting difference of the whole method.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

#: 1-D binomial kernel [1 4 6 4 1] / 16 (saliency blur and pyramids).
BINOMIAL5 = np.array([1.0, 4.0, 6.0, 4.0, 1.0]) / 16.0
LAPLACIAN3 = np.array([[0.0, 1.0, 0.0], [1.0, -4.0, 1.0], [0.0, 1.0, 0.0]])
#: OpenCV's D65 white for its L*a*b* conversion.
OPENCV_D65 = np.array([0.950456, 1.0, 1.088754])
XYZ_FROM_RGB = np.array([[0.412453, 0.357580, 0.180423],
                         [0.212671, 0.715160, 0.072169],
                         [0.019334, 0.119193, 0.950227]])


def to_unit(image: np.ndarray) -> np.ndarray:
    if image.dtype == np.uint8:
        return image.astype(np.float64) / 255.0
    if image.dtype == np.uint16:
        return image.astype(np.float64) / 65535.0
    return np.clip(image.astype(np.float64), 0.0, 1.0)


def compensate(img: np.ndarray, red_alpha: float = 1.0, blue_alpha: float | None = None) -> np.ndarray:
    m = img.reshape(-1, 3).mean(axis=0)
    out = img.copy()
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    out[..., 0] = r + red_alpha * (m[1] - m[0]) * (1.0 - r) * g
    if blue_alpha is not None:
        out[..., 2] = b + blue_alpha * (m[1] - m[2]) * (1.0 - b) * g
    return np.clip(out, 0.0, 1.0)


#: Largest gain of the range normalisation (the C++ core's kMaxStretchGain).
MAX_STRETCH_GAIN = 4.0


def srgb_to_linear(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return np.where(x <= 0.04045, x / 12.92, ((x + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1.0 / 2.4) - 0.055)


def gray_world(img: np.ndarray) -> np.ndarray:
    lin = srgb_to_linear(img)
    m = lin.reshape(-1, 3).mean(axis=0)
    gain = np.where(m > 1e-6, m.mean() / np.where(m > 1e-6, m, 1.0), 1.0)
    return linear_to_srgb(lin * gain)


def _order_statistic(x: np.ndarray, percent: float) -> float:
    k = int(np.floor(percent / 100.0 * (x.size - 1)))
    return float(np.partition(x.ravel(), k)[k])


def normalize_range(x: np.ndarray, clip_percent: float, max_gain: float = np.inf) -> np.ndarray:
    """N{}: one shift and scale for every value of ``x`` (all channels), clipped to [0, 1]."""
    if clip_percent > 0:
        lo, hi = _order_statistic(x, clip_percent), _order_statistic(x, 100 - clip_percent)
    else:
        lo, hi = float(x.min()), float(x.max())
    r = hi - lo
    if not r > 0:
        return np.clip(x, 0.0, 1.0)
    if r * max_gain >= 1.0:
        return np.clip((x - lo) / r, 0.0, 1.0)
    offset = lo * (1.0 - max_gain * r) / (1.0 - r) if r < 1.0 else 0.0
    return np.clip(offset + max_gain * (x - lo), 0.0, 1.0)


def sharpened(img: np.ndarray, sigma_px: float, clip_percent: float) -> np.ndarray:
    blurred = ndimage.gaussian_filter(img, sigma=(sigma_px, sigma_px, 0), mode="mirror", truncate=4.0)
    return (img + normalize_range(img - blurred, clip_percent)) / 2.0


def rgb_to_lab(img: np.ndarray) -> np.ndarray:
    lin = np.where(img > 0.04045, ((img + 0.055) / 1.055) ** 2.4, img / 12.92)
    xyz = lin @ XYZ_FROM_RGB.T / OPENCV_D65
    f = np.where(xyz > 0.008856, np.cbrt(xyz), 7.787 * xyz + 16.0 / 116.0)
    L = np.where(xyz[..., 1] > 0.008856, 116.0 * f[..., 1] - 16.0, 903.3 * xyz[..., 1])
    return np.stack([L, 500.0 * (f[..., 0] - f[..., 1]), 200.0 * (f[..., 1] - f[..., 2])], axis=-1)


def blur5(x: np.ndarray) -> np.ndarray:
    y = ndimage.convolve1d(x, BINOMIAL5, axis=0, mode="mirror")
    return ndimage.convolve1d(y, BINOMIAL5, axis=1, mode="mirror")


def weights(img: np.ndarray) -> np.ndarray:
    lab = rgb_to_lab(img)
    lum = lab[..., 0] / 100.0
    w_lap = np.abs(ndimage.convolve(lum, LAPLACIAN3, mode="mirror"))
    blurred = blur5(lab)
    w_sal = np.sqrt(np.sum((blurred - lab.reshape(-1, 3).mean(axis=0)) ** 2, axis=-1)) / 100.0
    w_sat = np.sqrt(np.mean((img - lum[..., None]) ** 2, axis=-1))
    return w_lap + w_sal + w_sat


def pyr_down(x: np.ndarray) -> np.ndarray:
    return blur5(x)[::2, ::2]


def pyr_up(x: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    up = np.zeros(shape + x.shape[2:])
    up[::2, ::2] = x[:(shape[0] + 1) // 2, :(shape[1] + 1) // 2]
    return 4.0 * blur5(up)


def levels_for(rows: int, cols: int) -> int:
    side = min(rows, cols)
    return 1 if side < 16 else 1 + int(np.floor(np.log2(side / 8.0)))


def laplacian_pyramid(x: np.ndarray, levels: int) -> list[np.ndarray]:
    g = [x]
    for _ in range(1, min(levels, 1 + int(np.floor(np.log2(max(1, min(x.shape[:2]))))))):
        g.append(pyr_down(g[-1]))
    return [g[i] - pyr_up(g[i + 1], g[i].shape[:2]) for i in range(len(g) - 1)] + [g[-1]]


def gaussian_pyramid(x: np.ndarray, levels: int) -> list[np.ndarray]:
    g = [x]
    for _ in range(1, min(levels, 1 + int(np.floor(np.log2(max(1, min(x.shape[:2]))))))):
        g.append(pyr_down(g[-1]))
    return g


def collapse(pyr: list[np.ndarray]) -> np.ndarray:
    img = pyr[-1]
    for lap in reversed(pyr[:-1]):
        img = lap + pyr_up(img, lap.shape[:2])
    return img


def correct_colour(image: np.ndarray, settings=None) -> np.ndarray:
    """The whole method with a ColourCorrectionSettings (default: its defaults); returns the
    input's dtype."""
    from .._core.imaging import ColourCorrectionSettings

    s = ColourCorrectionSettings() if settings is None else settings
    unit = to_unit(image)
    balanced = gray_world(compensate(unit, s.red_alpha, s.blue_alpha if s.compensate_blue else None))
    if s.stretch_range:
        balanced = normalize_range(balanced, s.range_clip_percent, MAX_STRETCH_GAIN)
    inputs = [balanced ** s.gamma, sharpened(balanced, s.sharpen_sigma_px, s.sharpen_clip_percent)]
    w = [weights(i) for i in inputs]
    total = w[0] + w[1] + 2 * s.delta
    w = [(wk + s.delta) / total for wk in w]
    n = s.levels or levels_for(*unit.shape[:2])
    fused = None
    for inp, wk in zip(inputs, w):
        lap = laplacian_pyramid(inp, n)
        gw = gaussian_pyramid(wk, n)
        terms = [l * g[..., None] for l, g in zip(lap, gw)]
        fused = terms if fused is None else [f + t for f, t in zip(fused, terms)]
    out = np.clip(collapse(fused), 0.0, 1.0)
    if image.dtype == np.uint8:
        return np.round(out * 255.0).astype(np.uint8)
    if image.dtype == np.uint16:
        return np.round(out * 65535.0).astype(np.uint16)
    return out.astype(np.float32)
