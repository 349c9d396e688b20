"""Underwater colour correction by colour balance and multi-scale fusion.

After C. O. Ancuti, C. Ancuti, C. De Vleeschouwer and P. Bekaert, "Color Balance and Fusion for
Underwater Image Enhancement", IEEE Trans. Image Processing 27(1), 379-393, 2018. The numerics are
C++ on OpenCV (``mvp/imaging/colour_correction.hpp``, which states every equation); this module is
their numpy face. Images are ``(height, width, 3)`` RGB arrays (channel 0 red), ``uint8``,
``uint16`` or ``float32`` in [0, 1]; results keep the input's shape and dtype.

Stages (each callable alone, float32 out):

1. :func:`compensate_channels` -- red (and optionally blue) compensated from green, paper Eq. 4,
   ``I_rc = I_r + alpha (mean_g - mean_r) (1 - I_r) I_g`` with alpha = 1.
2. :func:`gray_world` -- each channel scaled by the grey mean over its own mean, in linear light
   (sRGB decoded, scaled, encoded again: the water's cast multiplies linear intensities).
2b. :func:`normalize_range` (``stretch_range``, on by default; not in the paper) -- the paper's
   linear normalisation N{} (one shift and scale for all channels, 1 % of the values clipped at
   each end) applied to the balanced image, which removes the veil of scattered light that
   Gray-World's gains leave (raised blacks, dimmed whites: a grey, flat result).
3. :func:`gamma_input` (``I ** gamma``) and :func:`sharpened_input` (normalised unsharp masking
   ``(I + N{I - G * I}) / 2``).
4. :func:`weight_maps` (Laplacian contrast, saliency, saturation) and :func:`normalized_weights`
   (``(W_k + delta) / (sum W + K delta)``, delta = 0.1).
5. :func:`fuse` -- multi-scale Laplacian-pyramid fusion (:func:`laplacian_pyramid`,
   :func:`gaussian_pyramid`, :func:`collapse_pyramid`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import numpy as np

from .._core import imaging as _im
from ._settings import fields_of, with_overrides

ColourCorrectionSettings = _im.ColourCorrectionSettings
compensate_channels = _im.compensate_channels
gray_world = _im.gray_world
white_balance = _im.white_balance
normalize_range = _im.normalize_range
gamma_input = _im.gamma_input
sharpened_input = _im.sharpened_input
weight_maps = _im.weight_maps
fusion_weight = _im.fusion_weight
normalized_weights = _im.normalized_weights
pyramid_levels = _im.pyramid_levels
gaussian_pyramid = _im.gaussian_pyramid
laplacian_pyramid = _im.laplacian_pyramid
collapse_pyramid = _im.collapse_pyramid
fuse = _im.fuse

#: Field names of ColourCorrectionSettings, in the C++ struct's order (the one list the CLI and
#: make_settings() read).
SETTINGS_FIELDS = fields_of(ColourCorrectionSettings)

#: Image file extensions the batch tools pick up in a folder (what OpenCV's imgcodecs decodes).
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".webp", ".ppm", ".pgm")


def make_settings(settings: Optional[ColourCorrectionSettings] = None,
                  **overrides: Any) -> ColourCorrectionSettings:
    """Settings with ``overrides`` applied by name, validated.

    Parameters
    ----------
    settings : ColourCorrectionSettings, optional
        Starting point (default: the paper's defaults).
    **overrides
        Any of :data:`SETTINGS_FIELDS`; ``None`` values are ignored.

    Raises
    ------
    ValueError
        An unknown field, or a value out of range (the message names the field).
    """
    return with_overrides(ColourCorrectionSettings() if settings is None else settings, SETTINGS_FIELDS,
                          overrides)


def correct_colour(image: np.ndarray, settings: Optional[ColourCorrectionSettings] = None,
                   **overrides: Any) -> np.ndarray:
    """Colour-correct one underwater image (the whole method, in C++).

    Parameters
    ----------
    image : numpy.ndarray
        ``(height, width, 3)`` RGB, ``uint8``, ``uint16`` or ``float32`` in [0, 1]; any size from
        1 x 1.
    settings : ColourCorrectionSettings, optional
        Defaults: the paper's (alpha = 1, delta = 0.1) and ours where the paper gives no value
        (gamma, sharpen_sigma_px, the clip percentages, the range normalisation stretch_range,
        levels from the size); see
        ``ColourCorrectionSettings()``.
    **overrides
        Settings fields by name (``red_alpha=0.5``, ``compensate_blue=True``...).

    Returns
    -------
    numpy.ndarray
        The corrected image, same shape and dtype. Deterministic.

    Raises
    ------
    ValueError
        A wrong shape or dtype (named ``image``) or a bad setting (named ``settings.<field>``).
    """
    return _im.correct_colour(image, make_settings(settings, **overrides))


def read_image(path: str | Path) -> np.ndarray:
    """Read an image file as ``(height, width, 3)`` RGB, ``uint8`` or ``uint16`` as stored.

    Grey and RGBA files become RGB; JPEG/TIFF EXIF orientation is applied, so the array is upright
    as a viewer shows it. Raises ValueError naming the path for a missing, unreadable, undecodable
    or too large (over 2^30 px) file.
    """
    return _im.read_image(str(path))


def write_image(path: str | Path, image: np.ndarray) -> None:
    """Write a ``(height, width, 3)`` RGB ``uint8`` or ``uint16`` image; format from the suffix."""
    _im.write_image(str(path), image)


def correct_file(source: str | Path, target: str | Path,
                 settings: Optional[ColourCorrectionSettings] = None) -> tuple[int, int]:
    """Read ``source``, correct it, write ``target`` (same bit depth). Returns (height, width)."""
    image = read_image(source)
    write_image(target, _im.correct_colour(image, make_settings(settings)))
    return int(image.shape[0]), int(image.shape[1])


def collect_images(inputs: list[str | Path]) -> list[Path]:
    """Image files named by ``inputs`` (files, or folders searched one level for
    :data:`IMAGE_SUFFIXES`), sorted within each folder, duplicates dropped.

    Raises
    ------
    ValueError
        An input that does not exist, or a folder with no image in it (the message names it).
    """
    out: list[Path] = []
    for raw in inputs:
        p = Path(raw)
        if p.is_dir():
            found = sorted(q for q in p.iterdir()
                           if q.is_file() and q.suffix.lower() in IMAGE_SUFFIXES)
            if not found:
                raise ValueError(f"{p} = (folder): no image file in it (expected one of "
                                 f"{' '.join(IMAGE_SUFFIXES)})")
            out.extend(found)
        elif p.exists():
            out.append(p)
        else:
            raise ValueError(f"{p} = (missing): expected an image file or a folder")
    seen: set[Path] = set()
    unique = []
    for p in out:
        key = p.resolve()
        if key not in seen:
            seen.add(key)
            unique.append(p)
    return unique


__all__ = [
    "ColourCorrectionSettings", "IMAGE_SUFFIXES", "SETTINGS_FIELDS", "collapse_pyramid",
    "collect_images", "compensate_channels", "correct_colour", "correct_file", "fuse",
    "fusion_weight", "gamma_input", "gaussian_pyramid", "gray_world", "laplacian_pyramid",
    "make_settings", "normalize_range", "normalized_weights", "pyramid_levels", "read_image",
    "sharpened_input", "weight_maps", "white_balance", "write_image",
]
