"""Image quality and colour-difference metrics for underwater images (numpy).

- :func:`srgb_to_lab` -- sRGB (IEC 61966-2-1) to CIE L*a*b*, D65 white, 2-degree observer, with the
  constants scikit-image's ``rgb2lab`` uses (L* in [0, 100]).
- :func:`ciede2000` -- the CIEDE2000 colour difference, written from Sharma, Wu & Dalal, "The
  CIEDE2000 color-difference formula: implementation notes, supplementary test data, and
  mathematical observations", Color Res. Appl. 30(1), 2005 (their 34 test pairs are a test here).
- :func:`uciqe` -- Yang & Sowmya, "An Underwater Color Image Quality Evaluation Metric", IEEE TIP
  24(12), 2015: ``0.4680 sigma_c + 0.2745 con_l + 0.2576 mu_s``.
- :func:`uiqm` -- Panetta, Gao & Agaian, "Human-Visual-System-Inspired Underwater Image Quality
  Measures", IEEE J. Ocean. Eng. 41(3), 2016: ``0.0282 UICM + 0.2953 UISM + 3.5753 UIConM``.

Conventions (published implementations differ in colour space and normalisation):

UCIQE
    CIELab in CIE units (L* 0-100, a*, b* unscaled) from sRGB as above, as scikit-image gives it;
    sigma_c the population standard deviation of the chroma C = sqrt(a*^2 + b*^2); con_l the mean
    of the brightest 1 % of L* minus the mean of the darkest 1 % (the paper's "difference between the
    bottom 1 % and the top 1 %"); mu_s the mean of C / L* (0 where L* or C is 0). The widely copied
    Python implementation (Amruth-sagar/Shallow-water-Image-Enhancement
    ``src/evaluation/uciqe_metric.py``) agrees on sigma_c and mu_s; its con_l averages every n-th
    value of the sorted L* (n = 1 % of the pixels) instead of the top and bottom n, which the tests
    show term by term.
UIQM
    RGB on a 0-255 scale; UICM with the asymmetric alpha-trimmed mean (alpha_L = alpha_R = 0.1) and
    the variance about it; UISM from the Sobel magnitude (scipy.ndimage.sobel, scaled to 255 by its
    maximum) times the channel, EME over 10 x 10 blocks with natural logarithms and weight
    2 / (k1 k2), lambda = (0.299, 0.587, 0.114); UIConM the logAMEE over 10 x 10 blocks of all three
    channels, -1/(k1 k2) sum (max - min)/(max + min) log((max - min)/(max + min)), with ordinary
    arithmetic in place of the PLIP operators. This follows FUnIE-GAN's ``Evaluation/uqim_utils.py``
    (xahidbuffon/FUnIE-GAN), except its blue weight 0.144, where the paper has 0.114.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy import ndimage

#: Linear sRGB -> XYZ (D65), the matrix scikit-image uses.
XYZ_FROM_RGB = np.array([[0.412453, 0.357580, 0.180423],
                         [0.212671, 0.715160, 0.072169],
                         [0.019334, 0.119193, 0.950227]])
#: D65 reference white (2-degree observer), X Y Z.
D65_WHITE = np.array([0.95047, 1.0, 1.08883])

UCIQE_WEIGHTS = (0.4680, 0.2745, 0.2576)
UIQM_WEIGHTS = (0.0282, 0.2953, 3.5753)
UISM_LAMBDAS = (0.299, 0.587, 0.114)
UIQM_BLOCK_PX = 10


def as_unit_rgb(image: np.ndarray, name: str = "image") -> np.ndarray:
    """``(..., 3)`` RGB as float64 in [0, 1]: uint8 / 255, uint16 / 65535, floats as they are.

    Raises ValueError naming ``name`` for a wrong shape or dtype.
    """
    a = np.asarray(image)
    if a.ndim < 1 or a.shape[-1] != 3 or a.size == 0:
        raise ValueError(f"{name} = shape {a.shape}: expected (..., 3) RGB")
    if a.dtype == np.uint8:
        return a.astype(np.float64) / 255.0
    if a.dtype == np.uint16:
        return a.astype(np.float64) / 65535.0
    if np.issubdtype(a.dtype, np.floating):
        return a.astype(np.float64)
    raise ValueError(f"{name} = dtype {a.dtype}: expected uint8, uint16 or float in [0, 1]")


def srgb_to_lab(image: np.ndarray) -> np.ndarray:
    """CIE L*a*b* (D65, 2-degree) of sRGB colours.

    Parameters
    ----------
    image : numpy.ndarray
        ``(..., 3)`` sRGB, uint8, uint16 or float in [0, 1].

    Returns
    -------
    numpy.ndarray
        ``(..., 3)`` float64: L* in [0, 100], a*, b*.
    """
    rgb = as_unit_rgb(image)
    lin = np.where(rgb > 0.04045, ((rgb + 0.055) / 1.055) ** 2.4, rgb / 12.92)
    xyz = lin @ XYZ_FROM_RGB.T / D65_WHITE
    f = np.where(xyz > 0.008856, np.cbrt(xyz), 7.787 * xyz + 16.0 / 116.0)
    L = 116.0 * f[..., 1] - 16.0
    a = 500.0 * (f[..., 0] - f[..., 1])
    b = 200.0 * (f[..., 1] - f[..., 2])
    return np.stack([L, a, b], axis=-1)


def ciede2000(lab1: np.ndarray, lab2: np.ndarray, k_L: float = 1.0, k_C: float = 1.0,
              k_H: float = 1.0) -> np.ndarray:
    """CIEDE2000 colour difference Delta E_00 between two sets of L*a*b* colours.

    Parameters
    ----------
    lab1, lab2 : numpy.ndarray
        ``(..., 3)`` L*a*b* colours, broadcast against each other.
    k_L, k_C, k_H : float
        Parametric weights (1 for the reference conditions).

    Returns
    -------
    numpy.ndarray
        Delta E_00, shape of the broadcast without the last axis (a float for single colours).
    """
    p, q = np.asarray(lab1, dtype=np.float64), np.asarray(lab2, dtype=np.float64)
    for name, v in (("lab1", p), ("lab2", q)):
        if v.ndim < 1 or v.shape[-1] != 3:
            raise ValueError(f"{name} = shape {v.shape}: expected (..., 3) L*a*b*")
    L1, a1, b1 = p[..., 0], p[..., 1], p[..., 2]
    L2, a2, b2 = q[..., 0], q[..., 1], q[..., 2]
    c_bar = (np.hypot(a1, b1) + np.hypot(a2, b2)) / 2.0
    c7 = c_bar ** 7
    g = 0.5 * (1.0 - np.sqrt(c7 / (c7 + 25.0 ** 7)))
    a1p, a2p = (1.0 + g) * a1, (1.0 + g) * a2
    c1p, c2p = np.hypot(a1p, b1), np.hypot(a2p, b2)
    h1p = np.degrees(np.arctan2(b1, a1p)) % 360.0
    h2p = np.degrees(np.arctan2(b2, a2p)) % 360.0
    h1p = np.where((a1p == 0) & (b1 == 0), 0.0, h1p)
    h2p = np.where((a2p == 0) & (b2 == 0), 0.0, h2p)

    dLp = L2 - L1
    dCp = c2p - c1p
    dh = h2p - h1p
    chroma_zero = (c1p * c2p) == 0
    dhp = np.where(chroma_zero, 0.0,
                   np.where(np.abs(dh) <= 180.0, dh, np.where(dh > 180.0, dh - 360.0, dh + 360.0)))
    dHp = 2.0 * np.sqrt(c1p * c2p) * np.sin(np.radians(dhp) / 2.0)

    Lp_bar = (L1 + L2) / 2.0
    Cp_bar = (c1p + c2p) / 2.0
    hsum = h1p + h2p
    hp_bar = np.where(chroma_zero, hsum,
                      np.where(np.abs(h1p - h2p) <= 180.0, hsum / 2.0,
                               np.where(hsum < 360.0, (hsum + 360.0) / 2.0, (hsum - 360.0) / 2.0)))
    T = (1.0 - 0.17 * np.cos(np.radians(hp_bar - 30.0)) + 0.24 * np.cos(np.radians(2.0 * hp_bar))
         + 0.32 * np.cos(np.radians(3.0 * hp_bar + 6.0)) - 0.20 * np.cos(np.radians(4.0 * hp_bar - 63.0)))
    d_theta = 30.0 * np.exp(-(((hp_bar - 275.0) / 25.0) ** 2))
    cp7 = Cp_bar ** 7
    R_C = 2.0 * np.sqrt(cp7 / (cp7 + 25.0 ** 7))
    S_L = 1.0 + 0.015 * (Lp_bar - 50.0) ** 2 / np.sqrt(20.0 + (Lp_bar - 50.0) ** 2)
    S_C = 1.0 + 0.045 * Cp_bar
    S_H = 1.0 + 0.015 * Cp_bar * T
    R_T = -np.sin(np.radians(2.0 * d_theta)) * R_C
    tl, tc, th = dLp / (k_L * S_L), dCp / (k_C * S_C), dHp / (k_H * S_H)
    return np.sqrt(tl ** 2 + tc ** 2 + th ** 2 + R_T * tc * th)


class UciqeTerms(NamedTuple):
    """The three terms of UCIQE and their weighted sum."""
    sigma_c: float  #: standard deviation of the chroma, CIELab units
    con_l: float    #: luminance contrast (top 1 % mean - bottom 1 % mean of L*), 0-100
    mu_s: float     #: mean saturation C / L*
    uciqe: float    #: 0.4680 sigma_c + 0.2745 con_l + 0.2576 mu_s


def _check_image(image: np.ndarray, name: str = "image", min_px: int = 1) -> np.ndarray:
    a = np.asarray(image)
    if a.ndim != 3 or a.shape[2] != 3 or a.shape[0] < min_px or a.shape[1] < min_px:
        raise ValueError(f"{name} = shape {a.shape}: expected (height, width, 3) RGB with height, "
                         f"width >= {min_px}")
    return a


def uciqe_terms(image: np.ndarray) -> UciqeTerms:
    """UCIQE (Yang & Sowmya 2015) of an RGB image, term by term (conventions: module docstring).

    Parameters
    ----------
    image : numpy.ndarray
        ``(height, width, 3)`` sRGB, uint8, uint16 or float in [0, 1].
    """
    lab = srgb_to_lab(_check_image(image)).reshape(-1, 3)
    L = lab[:, 0]
    chroma = np.hypot(lab[:, 1], lab[:, 2])
    sigma_c = float(np.sqrt(np.mean((chroma - chroma.mean()) ** 2)))
    n = max(1, int(round(0.01 * L.size)))
    s = np.sort(L)
    con_l = float(s[-n:].mean() - s[:n].mean())
    with np.errstate(divide="ignore", invalid="ignore"):
        sat = np.where((L > 0) & (chroma > 0), chroma / L, 0.0)
    mu_s = float(sat.mean())
    c1, c2, c3 = UCIQE_WEIGHTS
    return UciqeTerms(sigma_c, con_l, mu_s, c1 * sigma_c + c2 * con_l + c3 * mu_s)


def uciqe(image: np.ndarray) -> float:
    """UCIQE of an RGB image (higher: more chroma spread, contrast and saturation)."""
    return uciqe_terms(image).uciqe


def _trimmed_mean(x: np.ndarray, alpha_l: float = 0.1, alpha_r: float = 0.1) -> float:
    s = np.sort(x)
    lo, hi = math.ceil(alpha_l * s.size), math.floor(alpha_r * s.size)
    kept = s[lo:s.size - hi]
    return float(kept.mean()) if kept.size else float(s.mean())


def uicm(rgb255: np.ndarray) -> float:
    """Colourfulness UICM of a (height, width, 3) RGB image on a 0-255 scale."""
    R, G, B = (rgb255[..., c].ravel() for c in range(3))
    rg, yb = R - G, (R + G) / 2.0 - B
    mu_rg, mu_yb = _trimmed_mean(rg), _trimmed_mean(yb)
    var_rg, var_yb = np.mean((rg - mu_rg) ** 2), np.mean((yb - mu_yb) ** 2)
    return -0.0268 * math.hypot(mu_rg, mu_yb) + 0.1586 * math.sqrt(var_rg + var_yb)


def _blocks(x: np.ndarray, size: int) -> np.ndarray:
    """(k2, k1, size, size[, ...]) blocks of the top-left k2*size x k1*size crop."""
    k2, k1 = x.shape[0] // size, x.shape[1] // size
    x = x[:k2 * size, :k1 * size]
    return x.reshape(k2, size, k1, size, *x.shape[2:]).swapaxes(1, 2)


def eme(x: np.ndarray, size: int = UIQM_BLOCK_PX) -> float:
    """EME of a one-channel map over size x size blocks: 2/(k1 k2) sum log(max / min)."""
    b = _blocks(x, size)
    k2, k1 = b.shape[:2]
    flat = b.reshape(k2, k1, -1)
    mx, mn = flat.max(axis=2), flat.min(axis=2)
    ok = (mn > 0) & (mx > 0)
    return 2.0 / (k1 * k2) * float(np.sum(np.log(mx[ok] / mn[ok])))


def sobel_magnitude(channel: np.ndarray) -> np.ndarray:
    """|Sobel gradient| of one channel, scaled so that its maximum is 255 (0 for a flat channel)."""
    mag = np.hypot(ndimage.sobel(channel, 0), ndimage.sobel(channel, 1))
    top = mag.max()
    return mag * (255.0 / top) if top > 0 else mag


def uism_channel_emes(rgb255: np.ndarray) -> tuple[float, float, float]:
    """EME of the Sobel edge map (|Sobel| x channel) of R, G and B."""
    return tuple(eme(sobel_magnitude(rgb255[..., c]) * rgb255[..., c]) for c in range(3))


def uism(rgb255: np.ndarray) -> float:
    """Sharpness UISM: sum of lambda_c EME(edge map of channel c)."""
    return float(sum(l * e for l, e in zip(UISM_LAMBDAS, uism_channel_emes(rgb255))))


def uiconm(rgb255: np.ndarray, size: int = UIQM_BLOCK_PX) -> float:
    """Contrast UIConM: logAMEE over size x size blocks of all three channels."""
    b = _blocks(rgb255, size)
    k2, k1 = b.shape[:2]
    flat = b.reshape(k2, k1, -1)
    mx, mn = flat.max(axis=2), flat.min(axis=2)
    top, bot = mx - mn, mx + mn
    ok = (top != 0) & (bot != 0) & np.isfinite(top) & np.isfinite(bot)
    r = top[ok] / bot[ok]
    return -1.0 / (k1 * k2) * float(np.sum(r * np.log(r)))


class UiqmTerms(NamedTuple):
    """The three terms of UIQM and their weighted sum."""
    uicm: float
    uism: float
    uiconm: float
    uiqm: float  #: 0.0282 UICM + 0.2953 UISM + 3.5753 UIConM


def uiqm_terms(image: np.ndarray) -> UiqmTerms:
    """UIQM (Panetta et al. 2016) of an RGB image, term by term (conventions: module docstring).

    Parameters
    ----------
    image : numpy.ndarray
        ``(height, width, 3)`` sRGB, uint8, uint16 or float in [0, 1]; at least 10 x 10 px (one
        block).
    """
    a = _check_image(image, min_px=UIQM_BLOCK_PX)
    x = as_unit_rgb(a) * 255.0
    terms = uicm(x), uism(x), uiconm(x)
    return UiqmTerms(*terms, float(sum(w * t for w, t in zip(UIQM_WEIGHTS, terms))))


def uiqm(image: np.ndarray) -> float:
    """UIQM of an RGB image (higher: more colourful, sharper, more contrast)."""
    return uiqm_terms(image).uiqm


__all__ = ["D65_WHITE", "UCIQE_WEIGHTS", "UIQM_WEIGHTS", "UISM_LAMBDAS", "UciqeTerms",
           "UiqmTerms", "XYZ_FROM_RGB", "as_unit_rgb", "ciede2000", "eme", "sobel_magnitude",
           "srgb_to_lab", "uciqe", "uciqe_terms", "uicm", "uiconm", "uiqm", "uiqm_terms", "uism",
           "uism_channel_emes"]
