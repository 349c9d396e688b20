"""Step-response figures: rise time (10–90 %), overshoot (%), settling time (2 % band), steady-state
error and max thrust, computed from a logged response."""

from __future__ import annotations

from typing import Any

import numpy as np


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2.0 * np.pi) - np.pi


def step_metrics(time_s: np.ndarray, response: np.ndarray, initial: float, target: float,
                 step_time_s: float, *, angle: bool = False, band: float = 0.02,
                 steady_window_s: float | None = None) -> dict[str, float]:
    """Figures of a step from ``initial`` to ``target`` applied at ``step_time_s``.

    time_s, response: (n,) arrays (response in the DOF's unit: m, rad, m/s). For an angle DOF the
    response is unwrapped relative to the target. Returns a dict with ``rise_time_s`` (10 % to 90 %
    of the step, NaN if 90 % is never reached), ``overshoot_percent`` (beyond the target in the
    step's direction, % of the step), ``settling_time_s`` (from the step until the response stays
    within ``band`` × |step| of the target; NaN if it never settles), ``steady_state_error``
    (mean |target − response| over the last ``steady_window_s``, default the last 10 % of the run,
    in the DOF's unit).
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(response, dtype=float)
    if t.shape != y.shape or t.ndim != 1:
        raise ValueError(f"time_s, response = shapes {t.shape}, {y.shape}: expected equal (n,)")
    step = target - initial
    if step == 0.0:
        raise ValueError("step = 0: target must differ from initial")
    if angle:
        y = target + _wrap(y - target)
    after = t >= step_time_s
    ta, ya = t[after], y[after]
    progress = (ya - initial) / step  # 0 at the start, 1 at the target
    def first_time(level: float) -> float:
        idx = np.nonzero(progress >= level)[0]
        return float(ta[idx[0]]) if idx.size else float("nan")
    t10, t90 = first_time(0.1), first_time(0.9)
    overshoot = max(0.0, float(np.max(progress)) - 1.0) * 100.0
    err = np.abs(ya - target)
    outside = np.nonzero(err > band * abs(step))[0]
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == err.size - 1:
        settling = float("nan")
    else:
        settling = float(ta[outside[-1] + 1] - step_time_s)
    window = steady_window_s if steady_window_s is not None else 0.1 * (t[-1] - t[0])
    steady = t >= t[-1] - window
    return {
        "rise_time_s": t90 - t10,
        "overshoot_percent": overshoot,
        "settling_time_s": settling,
        "steady_state_error": float(np.mean(np.abs(target - y[steady]))),
    }
