"""Plots a person would rather look at than read: desired vs actual per DOF, actuator commands."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from ._core import DOF_NAMES

_UNITS = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad",
          "u": "m/s", "v": "m/s", "w": "m/s", "p": "rad/s", "q": "rad/s", "r": "rad/s"}


def plot_response(log: "object", dofs: Sequence[str], path: str | Path, title: str = "") -> Path:
    """Desired (setpoint) vs actual for each DOF in ``dofs``, then thruster commands and servo
    angles, stacked; saved to ``path`` (PNG)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    raw = log.raw  # type: ignore[attr-defined]
    t = raw["time_s"]
    has_servo = bool(np.any(raw["servo_rad"] != 0.0))
    n = len(dofs) + 1 + int(has_servo)
    fig, axes = plt.subplots(n, 1, figsize=(9, 1.9 * n + 0.6), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, dof in zip(axes, dofs):
        i = DOF_NAMES.index(dof)
        ax.plot(t, raw["setpoint"][:, i], color="tab:blue", lw=1.2, label="desired")
        ax.plot(t, raw["state"][:, i], color="tab:red", lw=1.2, label="actual")
        ax.set_ylabel(f"{dof} [{_UNITS[dof]}]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    ax = axes[len(dofs)]
    for j, name in enumerate(log.thrusters):  # type: ignore[attr-defined]
        ax.plot(t, raw["command"][:, j], lw=1.0, label=name)
    ax.set_ylabel("command [-1, 1]")
    ax.legend(loc="best", fontsize=7, ncol=min(4, len(log.thrusters)))  # type: ignore[attr-defined]
    ax.grid(alpha=0.3)
    if has_servo:
        ax = axes[-1]
        for j, name in enumerate(log.thrusters):  # type: ignore[attr-defined]
            if np.any(raw["servo_rad"][:, j] != 0.0):
                ax.plot(t, raw["servo_rad"][:, j], lw=1.0, label=name)
        ax.set_ylabel("servo [rad]")
        ax.legend(loc="best", fontsize=7)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
