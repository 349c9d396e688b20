"""Plots of a thrust fit: data and fitted curve (per voltage), and the residuals. Agg-safe: the
figure is drawn off-screen and saved; nothing needs a display."""

from __future__ import annotations

from pathlib import Path
from typing import Optional, Union

import numpy as np


def plot_fit(fit, path: Union[str, Path], *, title: Optional[str] = None,
             compare: Optional[dict] = None) -> Path:
    """Saves a two-panel figure to ``path``: force (N) vs command with the data (dots) and the fit
    (lines) at each data voltage, and the residuals (N). ``compare``: extra curves
    ``{label: callable(u) -> N}`` drawn dashed (e.g. MVP's polynomial)."""
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
        matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 7.5), constrained_layout=True)
    ax, axr = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1.4]})
    table = fit.table
    volts = sorted(set(table["voltage_V"].dropna())) or [float("nan")]
    grid = np.linspace(-1.0, 1.0, 801)
    colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.9, len(volts)))
    for v, c in zip(volts, colors):
        t = table if np.isnan(v) else table[table["voltage_V"] == v]
        u, f = t["command"].to_numpy(), t["force_N"].to_numpy()
        label = "data" if np.isnan(v) else f"{v:g} V"
        ax.plot(u, f, ".", ms=3, color=c, alpha=0.6)
        ax.plot(grid, fit.force(grid, v), "-", color=c, lw=1.4, label=label)
        axr.plot(u, fit.force(u, v) - f, ".", ms=3, color=c)
    for label, fn in (compare or {}).items():
        ax.plot(grid, fn(grid), "--", color="crimson", lw=1.2, label=label)
    ax.set_ylabel("force (N)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    ax.set_title(title or "thrust fit: data (dots) and monotone fit (lines)")
    axr.axhline(0.0, color="k", lw=0.6)
    axr.set_xlabel("command u (normalised)")
    axr.set_ylabel("residual (N)")
    axr.grid(alpha=0.3)
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
