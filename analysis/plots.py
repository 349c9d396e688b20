"""Plots a person would rather look at than read: desired vs actual per DOF, actuator commands.

Each figure is built by a function that returns a :class:`matplotlib.figure.Figure` (shown inline in
a notebook, inspected by the tests) and saved by a ``plot_*`` function. Figures are made without
pyplot, so building one never changes the user's matplotlib backend. Units are written ``[m]``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._core.core import DOF_NAMES

_UNITS = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad",
          "u": "m/s", "v": "m/s", "w": "m/s", "p": "rad/s", "q": "rad/s", "r": "rad/s"}

#: Smallest y span drawn per unit, so that a signal flat to within rounding noise (1e-12) is drawn
#: flat instead of being stretched over the whole panel.
MIN_SPAN = {"m": 0.05, "rad": 0.02, "m/s": 0.02, "rad/s": 0.02, "N": 1.0, "command": 0.05}

#: Line styles and markers cycled over thrusters, so that one thruster's line never hides another's
#: (thrusters mirrored in the layout often carry the same command).
_STYLES = [("-", None), ("--", "o"), ("-.", "s"), (":", "^"), ("-", "v"), ("--", "D"),
           ("-.", "x"), (":", "+")]


def _figure(**kwargs: Any) -> "Any":
    from matplotlib.figure import Figure

    return Figure(**kwargs)


def dof_label(dof: str) -> str:
    """The axis label of a DOF with its unit: ``z [m]``."""
    return f"{dof} [{_UNITS[dof]}]"


def floor_span(ax: "Any", unit: str) -> None:
    """Widens ``ax``'s y limits to at least :data:`MIN_SPAN` of ``unit`` about the data's middle and
    turns off the tick offset, so a flat signal is drawn flat."""
    lo, hi = ax.get_ylim()
    span = MIN_SPAN.get(unit, 0.0)
    if hi - lo < span:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - 0.5 * span, mid + 0.5 * span)
    ax.ticklabel_format(axis="y", useOffset=False, style="plain")


def _thruster_lines(ax: "Any", t: np.ndarray, values: np.ndarray, names: Sequence[str],
                    lw: float = 1.0) -> None:
    """One line per thruster, each with its own colour, style and (sparse) markers."""
    every = max(1, len(t) // 12)
    for j, name in enumerate(names):
        style, marker = _STYLES[j % len(_STYLES)]
        ax.plot(t, values[:, j], linestyle=style, marker=marker, markevery=(j * every // 8 + 1, every),
                ms=4, lw=lw, label=name, color=f"C{j % 10}")


def _servo_lines(ax: "Any", t: np.ndarray, servo_rad: np.ndarray, names: Sequence[str],
                 lw: float = 1.0) -> None:
    """One line per thruster whose servo moves, in that thruster's colour and style (no markers)."""
    for j, name in enumerate(names):
        if np.any(servo_rad[:, j] != 0.0):
            style, _ = _STYLES[j % len(_STYLES)]
            ax.plot(t, servo_rad[:, j], linestyle=style, lw=lw, label=name, color=f"C{j % 10}")


def response_figure(log: "Any", dofs: Sequence[str], title: str = "") -> "Any":
    """Desired (setpoint) vs actual for each DOF in ``dofs``, then thruster commands and servo
    angles, stacked.

    Parameters
    ----------
    log : mvp_gnc.sim.SimLog
        A logged run (``mvp_gnc.sim.run`` or ``step_response(...).log``).
    dofs : sequence of str
        Canonical DOF names to draw, one panel each.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    raw = log.raw
    t = raw["time_s"]
    has_servo = bool(np.any(raw["servo_rad"] != 0.0))
    n = len(dofs) + 1 + int(has_servo)
    fig = _figure(figsize=(9, 1.9 * n + 0.9), layout="constrained")
    axes = np.atleast_1d(fig.subplots(n, 1, sharex=True))
    for ax, dof in zip(axes, dofs):
        i = DOF_NAMES.index(dof)
        ax.plot(t, raw["setpoint"][:, i], color="tab:blue", lw=1.2, label="desired")
        ax.plot(t, raw["state"][:, i], color="tab:red", lw=1.2, label="actual")
        ax.set_ylabel(dof_label(dof))
        ax.grid(alpha=0.3)
        floor_span(ax, _UNITS[dof])
    axes[0].legend(loc="best", fontsize=8)
    ax = axes[len(dofs)]
    _thruster_lines(ax, t, raw["command"], log.thrusters)
    ax.set_ylabel("command [-1, 1]")
    ax.legend(loc="best", fontsize=7, ncol=min(4, len(log.thrusters)))
    ax.grid(alpha=0.3)
    floor_span(ax, "command")
    if has_servo:
        ax = axes[-1]
        _servo_lines(ax, t, raw["servo_rad"], log.thrusters, lw=1.0)
        ax.set_ylabel("servo [rad]")
        ax.legend(loc="best", fontsize=7)
        ax.grid(alpha=0.3)
        floor_span(ax, "rad")
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title or "step response: desired vs actual, thruster commands")
    return fig


def plot_response(log: "Any", dofs: Sequence[str], path: str | Path, title: str = "") -> Path:
    """Saves :func:`response_figure` to ``path`` (PNG) and returns the path."""
    path = Path(path)
    response_figure(log, dofs, title).savefig(path, dpi=110)
    return path


def _path_figure(result: "Any") -> "Any":
    from .._core.guidance import PathFollowingBehavior

    raw = result.log.raw
    x = raw["state"]
    fig = _figure(figsize=(8, 6.5), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    for b in result.helm.behaviors:
        if isinstance(b, PathFollowingBehavior):
            p = np.asarray(b.points)
            ax.plot(p[:, 1], p[:, 0], p[:, 2], "--o", color="tab:blue", lw=1.2, ms=4,
                    label=f"planned ({b.name})")
    ax.plot(x[:, 1], x[:, 0], x[:, 2], color="tab:red", lw=1.3, label="actual")
    if "nav_state" in raw:  # navigation in the loop: the estimate the helm steered on
        e = raw["nav_state"]
        ax.plot(e[:, 1], e[:, 0], e[:, 2], ":", color="tab:green", lw=1.2, label="estimated (EKF)")
    ax.set_xlabel("east y [m]")
    ax.set_ylabel("north x [m]")
    ax.set_zlabel("depth z [m]")
    ax.invert_zaxis()
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{result.mission.name}: path (NED, depth down)")
    return fig


def _actuators_figure(result: "Any") -> "Any":
    log = result.log
    raw = log.raw
    t = raw["time_s"]
    has_servo = bool(np.any(raw["servo_rad"] != 0.0))
    n = 2 + int(has_servo)
    fig = _figure(figsize=(9, 2.4 * n + 0.8), layout="constrained")
    axes = fig.subplots(n, 1, sharex=True)
    _thruster_lines(axes[0], t, raw["force_N"], log.thrusters, lw=0.9)
    _thruster_lines(axes[1], t, raw["command"], log.thrusters, lw=0.9)
    axes[0].set_ylabel("thrust [N]")
    axes[1].set_ylabel("command [-1, 1]")
    axes[0].legend(fontsize=7, ncol=min(4, len(log.thrusters)))
    floor_span(axes[0], "N")
    floor_span(axes[1], "command")
    if has_servo:
        _servo_lines(axes[2], t, raw["servo_rad"], log.thrusters, lw=0.9)
        axes[2].set_ylabel("servo [rad]")
        axes[2].legend(fontsize=7)
        floor_span(axes[2], "rad")
    for a in axes:
        a.grid(alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"{result.mission.name}: actuator forces and commands")
    return fig


def _states_figure(result: "Any") -> "Any":
    from matplotlib.patches import Patch

    log = result.log
    raw = log.raw
    t = raw["time_s"]
    x = raw["state"]
    owned = [d for i, d in enumerate(DOF_NAMES) if np.any(raw["helm_owner"][:, i] != -3)]
    fig = _figure(figsize=(9, 1.8 * len(owned) + 1.6), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(owned), 1, sharex=True))
    states = raw["helm_state"]
    change = np.flatnonzero(np.diff(states)) + 1
    bounds = np.concatenate([[0], change, [len(t) - 1]])
    for ax, dof in zip(axes, owned):
        i = DOF_NAMES.index(dof)
        active = raw["helm_owner"][:, i] != -3
        sp = np.where(active, raw["setpoint"][:, i], np.nan)
        ax.plot(t, sp, color="tab:blue", lw=1.1, label="desired")
        ax.plot(t, x[:, i], color="tab:red", lw=1.0, label="actual")
        ax.set_ylabel(dof_label(dof))
        ax.grid(alpha=0.3)
        for k in range(len(bounds) - 1):
            if k % 2:
                ax.axvspan(t[bounds[k]], t[bounds[k + 1]], color="0.9", lw=0)
        floor_span(ax, _UNITS[dof])
    # Helm state names above the top panel; a name that would run into the one before is raised
    # (a name is about 0.0075 of the time span wide per character at this size).
    span = float(t[-1] - t[0]) or 1.0
    ends = [-np.inf] * 3  # where the name last written on each level ends
    for k in range(len(bounds) - 1):
        x0 = float(t[bounds[k]])
        name = log.helm_states[states[bounds[k]]]
        level = next((j for j in range(3) if x0 >= ends[j]), 0)
        ends[level] = x0 + 0.0075 * span * (len(name) + 1)
        axes[0].text(x0, 1.03 + 0.16 * level, name, transform=axes[0].get_xaxis_transform(),
                     fontsize=7, va="bottom", clip_on=False)
    handles, labels = axes[-1].get_legend_handles_labels()
    handles.append(Patch(color="0.9", label="helm state (shaded every other one, named on top)"))
    axes[-1].legend(handles=handles, loc="best", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"{result.mission.name}: desired vs actual per DOF the helm set, by helm state")
    return fig


def mission_figures(result: "Any") -> dict[str, Any]:
    """The survey's figures, like the paper's.

    Parameters
    ----------
    result : mvp_gnc.missions.MissionResult
        A run of ``mvp_gnc.missions.run_mission``.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        ``path3d.png`` (the 3D path with the planned lines, depth down), ``actuators.png``
        (thruster forces, commands and servo angles), ``states.png`` (desired vs actual per DOF the
        helm set, helm states shaded and named).
    """
    return {"path3d.png": _path_figure(result), "actuators.png": _actuators_figure(result),
            "states.png": _states_figure(result)}


def plot_mission(result: "Any", out_dir: str | Path) -> list[Path]:
    """Saves :func:`mission_figures` under ``out_dir`` and returns the files."""
    out_dir = Path(out_dir)
    files = []
    for name, fig in mission_figures(result).items():
        files.append(out_dir / name)
        fig.savefig(files[-1], dpi=110)
    return files
