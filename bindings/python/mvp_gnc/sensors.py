"""Simulated navigation sensors from Python: record the simulator's true motion, then sample it with
the C++ sensor models (``ImuModel``, ``DvlModel``, ``DepthModel``, ``GpsModel``, ``AhrsModel``) into
pandas DataFrames. The models' equations, noise conventions and presets are in
cpp/include/mvp/simulation/sensors.hpp and docs/navigation_sensors.md.

>>> import mvp_gnc, mvp_gnc.sensors as sensors
>>> sim = mvp_gnc.Simulator(mvp_gnc.load_vehicle("examples/alpha/vehicle.yaml"))   # doctest: +SKIP
>>> truth = sensors.record_truth(sim, duration_s=10.0, step_s=0.005)              # doctest: +SKIP
>>> imu = sensors.sample(mvp_gnc.ImuModel(mvp_gnc.ImuSettings.preset("mems"), seed=1), truth)  # doctest: +SKIP

Frames: world NED, body FRD about the CG; each sensor's readings are in its own frame (its mount).
Units: SI, radians.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from ._core.simulation import sensor_truth

TRUTH_KEYS = ("time_s", "position_m", "quaternion_wxyz", "velocity", "linear_acceleration_body",
              "angular_acceleration_body")


def record_truth(simulator: Any, duration_s: float, step_s: float = 0.005,
                 on_step: Callable[[Any, float], None] | None = None) -> dict[str, np.ndarray]:
    """Step ``simulator`` for ``duration_s`` in steps of ``step_s`` (s) and record its true motion
    at every step (the current state first): a dict of arrays, N rows, with the keys the models'
    ``run`` takes (time_s (N,), position_m (N, 3) NED, quaternion_wxyz (N, 4), velocity (N, 6) body,
    linear_acceleration_body (N, 3), angular_acceleration_body (N, 3)). ``on_step(simulator, t)``,
    if given, runs before each step (e.g. to set thruster commands). Pick ``step_s`` no longer than
    the fastest sensor's period (an IMU at 200 Hz: 0.005 s)."""
    if not (step_s > 0.0 and np.isfinite(step_s)):
        raise ValueError(f"step_s = {step_s}: must be > 0 and finite")
    if not (duration_s >= 0.0 and np.isfinite(duration_s)):
        raise ValueError(f"duration_s = {duration_s}: must be >= 0 and finite")
    n = int(round(duration_s / step_s)) + 1
    rows: dict[str, list] = {k: [] for k in TRUTH_KEYS}
    for k in range(n):
        t = sensor_truth(simulator)
        for key in TRUTH_KEYS:
            rows[key].append(t[key])
        if k + 1 < n:
            if on_step is not None:
                on_step(simulator, t["time_s"])
            simulator.step(step_s)
    return {k: np.asarray(v, dtype=float) for k, v in rows.items()}


def sample(model: Any, truth: dict[str, np.ndarray]):
    """Run ``model`` over ``truth`` and return its samples as a pandas DataFrame, vectors split into
    ``_x, _y, _z`` (or ``_roll, _pitch, _yaw``) columns, one row per sample."""
    import pandas as pd

    out = model.run(truth)
    cols: dict[str, Any] = {}
    for key, value in out.items():
        if isinstance(value, (float, int)):
            continue
        arr = np.asarray(value)
        if arr.ndim == 2:
            names = ("roll", "pitch", "yaw") if key.startswith("rpy") else ("x", "y", "z")
            for i, axis in enumerate(names):
                cols[f"{key}_{axis}"] = arr[:, i]
        else:
            cols[key] = arr if key != "reason" else list(value)
    return pd.DataFrame(cols)
