"""Step-response figures on responses whose figures are known in closed form."""

from __future__ import annotations

import numpy as np
import pytest

from mvp_gnc.analysis.metrics import step_metrics


def second_order(t: np.ndarray, zeta: float, wn: float) -> np.ndarray:
    wd = wn * np.sqrt(1 - zeta**2)
    phi = np.arccos(zeta)
    return 1 - np.exp(-zeta * wn * t) / np.sqrt(1 - zeta**2) * np.sin(wd * t + phi)


def test_underdamped_second_order() -> None:
    zeta, wn = 0.5, 2.0
    t = np.linspace(0.0, 30.0, 300001)
    y = second_order(t, zeta, wn)
    m = step_metrics(t, 3.0 + 2.0 * y, 3.0, 5.0, 0.0)
    # Overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 16.30 %.
    assert m["overshoot_percent"] == pytest.approx(100 * np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), abs=1e-3)
    assert m["steady_state_error"] == pytest.approx(0.0, abs=1e-9)
    # 10-90 % rise and 2 % settling, found by brute force on the analytic curve.
    t10 = t[np.argmax(y >= 0.1)]
    t90 = t[np.argmax(y >= 0.9)]
    assert m["rise_time_s"] == pytest.approx(t90 - t10, abs=2e-4)
    outside = np.nonzero(np.abs(y - 1) > 0.02)[0][-1]
    assert m["settling_time_s"] == pytest.approx(t[outside + 1], abs=2e-4)


def test_first_order_down_step_and_offset() -> None:
    t = np.linspace(0, 20, 20001)
    tau = 2.0
    y = np.where(t < 1.0, 1.0, 1.0 - 0.5 * (1 - np.exp(-(t - 1.0) / tau)))  # 1 -> 0.5 at t = 1
    m = step_metrics(t, y, 1.0, 0.5, 1.0)
    assert m["overshoot_percent"] == 0.0
    assert m["rise_time_s"] == pytest.approx(tau * np.log(9), abs=2e-3)  # ln(0.9/0.1) tau
    assert m["settling_time_s"] == pytest.approx(tau * np.log(50), abs=2e-3)  # within 2 %
    offset = step_metrics(t, y + 0.01, 1.0, 0.5, 1.0)
    assert offset["steady_state_error"] == pytest.approx(0.01, abs=1e-4)


def test_angle_steps_wrap() -> None:
    t = np.linspace(0, 10, 1001)
    target = np.pi - 0.1 + np.pi / 2  # crosses +-pi
    y = np.where(t < 1, np.pi - 0.1, target)
    wrapped = (y + np.pi) % (2 * np.pi) - np.pi
    m = step_metrics(t, wrapped, np.pi - 0.1, target, 1.0, angle=True)
    assert m["steady_state_error"] == pytest.approx(0.0, abs=1e-12)
    assert m["overshoot_percent"] == pytest.approx(0.0, abs=1e-9)


def test_never_settles_is_nan() -> None:
    t = np.linspace(0, 10, 101)
    m = step_metrics(t, np.sin(t), 0.0, 1.0, 0.0)
    assert np.isnan(m["settling_time_s"])
    with pytest.raises(ValueError, match="step = 0"):
        step_metrics(t, t, 1.0, 1.0, 0.0)
