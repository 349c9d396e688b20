"""Plots of a thrust fit: data and fitted curve (per voltage), and the residuals. The figure is a
:class:`matplotlib.figure.Figure` made without pyplot: it needs no display and never changes the
user's backend (a notebook shows it inline)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional, Union

import numpy as np


def plot_fit(fit, path: Union[str, Path], *, title: Optional[str] = None,
             compare: Optional[dict] = None, command_unit: str = "u", mapping=None) -> Path:
    """Saves :func:`fit_figure` to ``path`` (PNG) and returns the path."""
    fig = fit_figure(fit, title=title, compare=compare, command_unit=command_unit, mapping=mapping)
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path


def fit_figure(fit, *, title: Optional[str] = None, compare: Optional[dict] = None,
               command_unit: str = "u", mapping=None):
    """A two-panel :class:`matplotlib.figure.Figure`: force (N) vs command with the data (dots) and
    the fit (lines) at each data voltage, and the residuals (N). ``compare``: extra curves
    ``{label: callable(u) -> N}`` drawn dashed (e.g. MVP's polynomial). The x axis is the
    normalised command u; with ``mapping`` (a :class:`~.readers.CommandMapping`) a second axis on
    top gives the data's own command (PWM µs, or ``command_unit``)."""
    from matplotlib import colormaps
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 7.5), layout="constrained")
    ax, axr = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1.4]})
    table = fit.table
    volts = sorted(set(table["voltage_V"].dropna())) or [float("nan")]
    grid = np.linspace(-1.0, 1.0, 801)
    colors = colormaps["viridis"](np.linspace(0.0, 0.9, len(volts)))
    for v, c in zip(volts, colors):
        t = table if np.isnan(v) else table[table["voltage_V"] == v]
        u, f = t["command"].to_numpy(), t["force_N"].to_numpy()
        label = "data" if np.isnan(v) else f"{v:g} V"
        ax.plot(u, f, ".", ms=3, color=c, alpha=0.6)
        ax.plot(grid, fit.force(grid, v), "-", color=c, lw=1.4, label=label)
        axr.plot(u, fit.force(u, v) - f, ".", ms=3, color=c)
    for label, fn in (compare or {}).items():
        ax.plot(grid, fn(grid), "--", color="crimson", lw=1.2, label=label)
    ax.set_ylabel("force [N]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2, title="data (dots), fit (lines)", title_fontsize=8)
    ax.set_title(title or "thrust fit: data (dots) and monotone fit (lines)")
    if mapping is not None:
        unit = "µs" if command_unit == "us" else command_unit
        top = ax.secondary_xaxis("top", functions=(
            lambda u: mapping.neutral_us + mapping.half_range_us * np.asarray(u),
            lambda c: (np.asarray(c) - mapping.neutral_us) / mapping.half_range_us))
        top.set_xlabel(f"{'PWM' if command_unit == 'us' else 'command'} [{unit}]")
    axr.axhline(0.0, color="k", lw=0.6)
    axr.set_xlabel("command u [-] (normalised)")
    axr.set_ylabel("residual [N]")
    axr.grid(alpha=0.3)
    return fig
