"""The 24-patch colour chart (6 columns x 4 rows, greys on the bottom row): patch location and
colour differences, in air and under water.

Location, without templates and robust to a strong colour cast:

1. Each channel is divided by its 99.5th percentile (so a green cast does not hide the patches) and
   lightly smoothed; pixels whose colour gradient is below the 60th percentile are "flat".
2. Connected flat regions that are square (side ratio 0.7-1.4), solid (>= 80 % of their box) and
   of the typical patch size (0.5-2x the median area) are patch candidates.
3. The lattice pitch is the median nearest-neighbour distance of the candidates, its rotation the
   median angle of the neighbour vectors (mod 90 deg); each candidate gets integer grid indices, and
   an affine map from indices to pixels is fitted to them by least squares (so patches that were
   missed -- dark, glare -- are located by the lattice).
4. Which 6 x 4 window of the lattice is the chart: the one whose bottom row is the grey ramp (its
   L* decreasing from left to right, the most decreasing steps and the largest span).

Patch colours are the median of a square of half the pitch around each centre. The chart is
assumed upright (greys at the bottom, white patch bottom-left), as in the shared images.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .image_metrics import as_unit_rgb, ciede2000, srgb_to_lab

CHART_COLUMNS = 6
CHART_ROWS = 4


@dataclass
class ChartPatches:
    """The located chart."""
    centres_px: np.ndarray  #: (4, 6, 2) patch centres (x, y), px, row 0 at the top
    pitch_px: float         #: centre-to-centre distance, px
    candidates: int         #: flat square regions that fitted the lattice
    rgb: np.ndarray         #: (4, 6, 3) median patch colours, float in [0, 1]

    @property
    def lab(self) -> np.ndarray:
        """(4, 6, 3) CIE L*a*b* of the patch colours."""
        return srgb_to_lab(self.rgb)


def _candidates(unit: np.ndarray) -> np.ndarray:
    flat = unit.reshape(-1, 3)
    scale = np.maximum(np.percentile(flat, 99.5, axis=0), 1e-6)
    g = ndimage.gaussian_filter(unit / scale, sigma=(1, 1, 0))
    grad = np.sqrt((ndimage.sobel(g, 0) ** 2 + ndimage.sobel(g, 1) ** 2).sum(axis=2))
    mask = grad <= np.percentile(grad, 60)  # <=: a synthetic image can be flat almost everywhere
    labels, _ = ndimage.label(mask)
    rows = []
    min_area = max(16, unit.shape[0] * unit.shape[1] // 20000)
    for i, sl in enumerate(ndimage.find_objects(labels)):
        if sl is None:
            continue
        h, w = sl[0].stop - sl[0].start, sl[1].stop - sl[1].start
        area = int((labels[sl] == i + 1).sum())
        if area >= min_area and 0.7 < h / w < 1.4 and area / (h * w) > 0.8:
            rows.append(((sl[1].start + sl[1].stop - 1) / 2, (sl[0].start + sl[0].stop - 1) / 2, area))
    if not rows:
        return np.zeros((0, 3))
    c = np.array(rows, dtype=float)
    med = np.median(c[:, 2])
    return c[(c[:, 2] > 0.5 * med) & (c[:, 2] < 2.0 * med)]


def locate_chart(image: np.ndarray) -> ChartPatches:
    """Locate the 24 patches of a colour chart in an RGB image.

    Parameters
    ----------
    image : numpy.ndarray
        ``(height, width, 3)`` RGB, uint8, uint16 or float in [0, 1].

    Raises
    ------
    ValueError
        Fewer than 6 patch-like regions, or no consistent lattice (the message says which).
    """
    a = np.asarray(image)
    if a.ndim != 3 or a.shape[2] != 3:
        raise ValueError(f"image = shape {a.shape}: expected (height, width, 3) RGB")
    unit = as_unit_rgb(a)
    c = _candidates(unit)
    if len(c) < 6:
        raise ValueError(f"image = {len(c)} patch-like regions: expected at least 6 to fit the "
                         "chart lattice (is a 24-patch chart in view?)")
    xy = c[:, :2]
    d = np.linalg.norm(xy[:, None] - xy[None], axis=2)
    np.fill_diagonal(d, np.inf)
    pitch = float(np.median(d.min(axis=1)))
    near = (d > 0.7 * pitch) & (d < 1.3 * pitch)
    vi, vj = np.nonzero(near)
    vec = xy[vj] - xy[vi]
    angle = float(np.median(np.mod(np.arctan2(vec[:, 1], vec[:, 0]) + np.pi / 4, np.pi / 2) - np.pi / 4))
    rot = np.array([[np.cos(angle), np.sin(angle)], [-np.sin(angle), np.cos(angle)]])
    local = (xy - xy[0]) @ rot.T / pitch
    idx = np.round(local)
    ok = np.all(np.abs(local - idx) < 0.3, axis=1)
    if ok.sum() < 6:
        raise ValueError(f"image = {int(ok.sum())} regions on a lattice: expected at least 6")
    idx, xy = idx[ok], xy[ok]
    idx -= idx.min(axis=0)
    design = np.column_stack([idx, np.ones(len(idx))])
    affine, *_ = np.linalg.lstsq(design, xy, rcond=None)  # (3, 2): [col, row, 1] -> (x, y)
    span = idx.max(axis=0)
    if span[0] > CHART_COLUMNS - 1 or span[1] > CHART_ROWS - 1:
        raise ValueError(f"image = lattice of {int(span[0]) + 1} x {int(span[1]) + 1} regions: "
                         f"expected at most {CHART_COLUMNS} x {CHART_ROWS}")
    half = max(1, int(round(pitch / 4)))
    best = None
    for c0 in range(int(span[0]) - CHART_COLUMNS + 1, 1):
        for r0 in range(int(span[1]) - CHART_ROWS + 1, 1):
            cols, rows = np.meshgrid(np.arange(CHART_COLUMNS) + c0, np.arange(CHART_ROWS) + r0)
            centres = np.stack([cols, rows, np.ones_like(cols)], axis=-1) @ affine
            rgb = _sample(unit, centres, half)
            if rgb is None:
                continue
            L = srgb_to_lab(rgb[-1])[:, 0]
            score = (int(np.sum(np.diff(L) < 0)), float(L[0] - L[-1]))
            if best is None or score > best[0]:
                best = (score, centres, rgb)
    if best is None:
        raise ValueError("image = chart lattice outside the image: expected the whole chart in view")
    return ChartPatches(best[1], pitch, int(ok.sum()), best[2])


def _sample(unit: np.ndarray, centres: np.ndarray, half: int) -> np.ndarray | None:
    h, w = unit.shape[:2]
    out = np.zeros(centres.shape[:2] + (3,))
    for r in range(centres.shape[0]):
        for k in range(centres.shape[1]):
            x, y = (int(round(v)) for v in centres[r, k])
            if x - half < 0 or y - half < 0 or x + half >= w or y + half >= h:
                return None
            out[r, k] = np.median(unit[y - half:y + half + 1, x - half:x + half + 1].reshape(-1, 3), axis=0)
    return out


def sample_patches(image: np.ndarray, chart: ChartPatches) -> np.ndarray:
    """(4, 6, 3) median colours of ``image`` at the patch centres of ``chart`` (float in [0, 1])."""
    rgb = _sample(as_unit_rgb(np.asarray(image)), chart.centres_px, max(1, int(round(chart.pitch_px / 4))))
    if rgb is None:
        raise ValueError("image = smaller than the located chart: expected the image the chart was found in")
    return rgb


def chart_delta_e(reference_rgb: np.ndarray, rgb: np.ndarray) -> np.ndarray:
    """(4, 6) CIEDE2000 between two sets of patch colours (float RGB in [0, 1])."""
    return ciede2000(srgb_to_lab(reference_rgb), srgb_to_lab(rgb))


__all__ = ["CHART_COLUMNS", "CHART_ROWS", "ChartPatches", "chart_delta_e", "locate_chart",
           "sample_patches"]
