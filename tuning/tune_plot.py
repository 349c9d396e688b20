"""Report figure of a tuning: the step responses of every DOF of the mode before (the config's gains)
and after (the tuned ones), each on the model and its four robustness corners, with the bounds."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Union

import numpy as np

from . import autotune as at

_ANGLES = ("roll", "pitch", "yaw")
_COLOURS = ("k", "tab:red", "tab:blue", "tab:purple", "tab:green")


def step_runs(t: at.Tuning, which: str, corner: int) -> list:
    """(step, time after the step (s), response / step) of every step, gains ``which`` on ``corner``,
    flown by mvp_gnc.sim at its defaults (1 kHz physics)."""
    import mvp_gnc.sim as sim
    v = at.gains_vehicle(t, which, corner)
    out = []
    for s in t.result.steps:
        duration = (s.duration_s or 1.4 * s.settle_s + 2.0) + 1.0
        res = sim.step_response(v, mode=t.mode, dof=s.dof, step=s.step, duration_s=duration,
                                step_time_s=1.0, control_rate_Hz=t.options.control_rate_Hz,
                                thruster_time_constant_s=t.options.thruster_time_constant_s)
        y = res.log.true(s.dof)
        if s.dof in _ANGLES:
            y = res.target + np.angle(np.exp(1j * (y - res.target)))
        out.append((s, res.log.time_s - 1.0, (y - res.initial) / (res.target - res.initial), res.metrics))
    return out


def plot_steps(t: at.Tuning, path: Union[str, Path], dpi: int = 90) -> Path:
    """One column per stepped DOF; rows: the config's gains (if any), SIMC's, the tuned ones. Each
    panel: the nominal model (black) and the corners (colours), the ±2 % band (gray), the overshoot
    bound (dashed) and the settling bound (vertical dashed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [w for w in ("config", "simc", "tuned") if w in t.evaluations()]
    steps = t.result.steps
    n = len(steps)
    corners = range(len(at.CORNERS)) if t.options.corners else range(1)
    fig, axes = plt.subplots(len(rows), n, figsize=(2.9 * n + 0.6, 2.5 * len(rows) + 0.7), squeeze=False,
                             sharex="col", sharey="row")
    for i, which in enumerate(rows):
        ev = t.evaluations()[which]
        for c in corners:
            for j, (s, tt, y, _) in enumerate(step_runs(t, which, c)):
                ax = axes[i][j]
                ax.plot(tt, y, color=_COLOURS[c], lw=1.4 if c == 0 else 0.8,
                        label=at.CORNERS[c] if (i, j) == (0, 0) else None)
        for j, s in enumerate(steps):
            ax = axes[i][j]
            ax.axhspan(0.98, 1.02, color="0.85", zorder=0)
            ax.axhline(1.0 + s.overshoot_percent / 100.0, color="0.5", lw=0.7, ls="--")
            ax.axvline(s.settle_s, color="0.5", lw=0.7, ls="--")
            ax.set_xlim(-0.5, 1.4 * s.settle_s + 2.0)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
            if i == 0:
                unit = "°" if s.dof in _ANGLES else ""
                size = np.degrees(s.step) if s.dof in _ANGLES else s.step
                ax.set_title(f"{s.dof} {size:+.3g}{unit}", fontsize=9)
            if i == len(rows) - 1:
                ax.set_xlabel("time after the step (s)", fontsize=8)
        itae = float(np.nansum(ev.itae_nominal))
        axes[i][0].set_ylabel(f"{which}\nΣITAE {itae:.3g} s²\n{'met' if ev.met else 'NOT met'}", fontsize=8)
    axes[0][0].legend(fontsize=6.5, loc="lower right")
    fig.suptitle(f"{t.vehicle.name} / {t.mode}: response / step on the model and its corners "
                 f"(gray band ±2 %; dashed: overshoot and settling bounds)", fontsize=9)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
