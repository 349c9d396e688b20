"""Report figure of an identification: measured vs predicted velocity on the held-back chunks, the
residuals, and the parameter table with 1 sigma and the largest correlations."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Union

import numpy as np

_UNITS = {"u": "m/s", "v": "m/s", "w": "m/s", "p": "rad/s", "q": "rad/s", "r": "rad/s"}


def plot_group(group: Any, path: Union[str, Path], title: str = "", dpi: int = 110) -> Path:
    """One PNG per group of DOFs: for each DOF, measured and predicted (open loop from each
    held-back chunk's start) and the residual; on the right the parameters with sigma."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pieces = group.prediction["validation"] or group.prediction["fit"]
    which = "held-back" if group.prediction["validation"] else "fit (no held-back chunk)"
    k = len(group.dofs)
    fig = plt.figure(figsize=(13, 2.6 * 2 * k + 0.6))
    grid = fig.add_gridspec(2 * k, 3, width_ratios=[3, 3, 2.2])
    r = group.result
    for q, d in enumerate(group.dofs):
        ax = fig.add_subplot(grid[2 * q, :2])
        axr = fig.add_subplot(grid[2 * q + 1, :2], sharex=ax)
        # Chunks side by side on one axis (their own times), a gap between them.
        offset = 0.0
        for c, (t, meas, pred) in enumerate(pieces):
            tt = t - t[0] + offset
            ax.plot(tt, meas[:, q], color="0.25", lw=1.0, label="measured" if c == 0 else None)
            ax.plot(tt, pred[:, q], color="tab:red", lw=1.2, label="model (open loop)" if c == 0 else None)
            axr.plot(tt, pred[:, q] - meas[:, q], color="tab:blue", lw=0.8)
            ax.axvline(offset, color="0.8", lw=0.6)
            offset = tt[-1] + 1.0
        nr = group.nrmse_validation.get(d, group.nrmse_fit.get(d, math.nan))
        ax.set_ylabel(f"{d} ({_UNITS[d]})")
        ax.set_title(f"{d}: {which} chunks, NRMSE {nr:.3f}", fontsize=10)
        ax.legend(loc="upper right", fontsize=8)
        axr.set_ylabel(f"model - measured ({_UNITS[d]})")
        axr.axhline(0, color="0.6", lw=0.6)
        axr.set_xlabel("time within chunks, s (chunks side by side)")
    ax = fig.add_subplot(grid[:, 2])
    ax.axis("off")
    lines = ["parameter        value      1 sigma"]
    for n, v, s in zip(r.names, r.values, r.sigma):
        if math.isnan(s) and not n.startswith("M_"):
            continue
        lines.append(f"{n:<12} {v:>10.4g} {('fixed' if math.isnan(s) else f'{s:.2g}'):>10}")
    corr = np.asarray(r.correlation)
    pairs = []
    for a in range(len(r.names)):
        for b in range(a + 1, len(r.names)):
            if np.isfinite(corr[a, b]):
                pairs.append((abs(corr[a, b]), r.names[a], r.names[b], corr[a, b]))
    pairs.sort(reverse=True)
    lines += ["", "largest correlations"] + [f"{x} / {y}: {c:+.2f}" for _, x, y, c in pairs[:6]]
    if r.not_separable:
        lines += ["", "NOT SEPARABLE:"] + [s.split(":")[0] for s in r.not_separable]
    lines += ["", f"noise sigma: {', '.join(f'{x:.2g}' for x in r.noise_std)}",
              f"RMS residual: {r.rms_normalised:.2f} sigma", f"{r.iterations} iterations"]
    ax.text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=8.5)
    fig.suptitle(title or f"identified {', '.join(group.dofs)}", fontsize=12)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
