"""Error figures of a thrust curve against bench data, as pandas DataFrames.

For one voltage's data and a model F(u) (N):

* ``max_fwd_pct`` / ``max_rev_pct``: largest |F_model − F_data| on each branch (u > 0 / u < 0), in %
  of that branch's full thrust (largest |F_data| on the branch);
* ``max_rel_pct``: largest |F_model − F_data| / |F_data| in % where |F_data| ≥ 10 % of the branch's
  full thrust;
* ``dead_band_err_us``: largest distance (µs) between the model's dead-band edges and the data's (the
  midpoint between the last zero-force and the first non-zero sample on each side);
* ``monotone``: F non-decreasing over the whole command range on a 4001-point grid *and* the runtime
  ThrustCurve can use the full range (its monotone branches reach the command range's ends).
"""

from __future__ import annotations

import math
from typing import Callable, Optional, Sequence, Tuple

import numpy as np
import pandas as pd

from .. import ThrustCurve

GRID = np.linspace(-1.0, 1.0, 4001)


def data_dead_band(command: np.ndarray, force: np.ndarray) -> Tuple[float, float]:
    """The data's dead band (commands): midpoints between the last zero-force and the first
    non-zero sample on each side of neutral (0 where the data have no zero band)."""
    u, f = np.asarray(command, float), np.asarray(force, float)
    out = []
    for side in (-1.0, 1.0):
        m = side * u > 0
        a, g = side * u[m], f[m]
        order = np.argsort(a)
        a, g = a[order], g[order]
        nz = np.nonzero(g != 0.0)[0]
        if nz.size == 0 or nz[0] == 0:
            out.append(0.0)
            continue
        out.append(side * 0.5 * (a[nz[0] - 1] + a[nz[0]]))
    return out[0], out[1]


def curve_figures(force: Callable[[np.ndarray], np.ndarray], command: np.ndarray,
                  force_N: np.ndarray, *, dead_band: Optional[Tuple[float, float]] = None,
                  half_range_us: float = 400.0, usable: Optional[Tuple[float, float]] = None
                  ) -> dict:
    """Figures of ``force`` (u -> N) against one voltage's data (see the module docstring).
    ``dead_band`` is the model's (None: read from the model as its zero band around neutral);
    ``usable``: the runtime curve's (min, max) usable commands, for the monotone test."""
    u, f = np.asarray(command, float), np.asarray(force_N, float)
    model = np.asarray(force(u), float)
    err = np.abs(model - f)
    out = {}
    for name, m in (("fwd", u > 0), ("rev", u < 0)):
        full = np.max(np.abs(f[m])) if m.any() else math.nan
        out[f"max_{name}_pct"] = 100.0 * np.max(err[m]) / full if m.any() else math.nan
        out[f"full_{name}_N"] = full
    full_of = np.where(u > 0, out["full_fwd_N"], out["full_rev_N"])
    big = (np.abs(f) >= 0.1 * full_of) & (u != 0)
    out["max_rel_pct"] = 100.0 * float(np.max(err[big] / np.abs(f[big]))) if big.any() else math.nan
    g = np.asarray(force(GRID), float)
    if dead_band is None:  # the model's zero band around neutral, from the grid
        nz = np.nonzero(g != 0.0)[0]
        mid = len(GRID) // 2
        lo = nz[nz < mid]
        hi = nz[nz > mid]
        dead_band = (GRID[lo[-1] + 1] if lo.size else -1.0, GRID[hi[0] - 1] if hi.size else 1.0)
    ddb = data_dead_band(u, f)
    out["dead_band_err_us"] = half_range_us * max(abs(dead_band[0] - ddb[0]),
                                                  abs(dead_band[1] - ddb[1]))
    rising = bool(np.all(np.diff(g) >= -1e-9))
    reach = True if usable is None else (usable[0] <= -1.0 + 1e-3 and usable[1] >= 1.0 - 1e-3)
    out["monotone"] = rising and reach
    return out


def runtime_usable(curve: ThrustCurve) -> Tuple[float, float]:
    """(min, max) usable commands of a runtime ThrustCurve (where its monotone branches end)."""
    return curve.min_usable_command, curve.max_usable_command


def polyfit_curve(command: np.ndarray, force_N: np.ndarray, degree: int) -> np.ndarray:
    """Unconstrained ``numpy.polyfit`` of one polynomial over the whole range; coefficients low ->
    high degree (the baseline the issue compares against)."""
    return np.polynomial.polynomial.polyfit(np.asarray(command, float), np.asarray(force_N, float),
                                            degree)


def figures_frame(rows: Sequence[dict]) -> pd.DataFrame:
    """A DataFrame of figure rows, the usual columns first."""
    cols = ["voltage_V", "model", "degree", "max_fwd_pct", "max_rev_pct", "max_rel_pct",
            "dead_band_err_us", "monotone"]
    df = pd.DataFrame(list(rows))
    return df[[c for c in cols if c in df] + [c for c in df if c not in cols]]
