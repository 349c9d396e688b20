"""Navigation consistency over seeded Monte Carlo runs of the closed loop: ``mvp-gnc nav-consistency``.

Each run flies ALPHA (or ``--vehicle``) on the EKF's estimate with the vehicle's simulated sensors
(own seed per run): at depth, surging, with a depth step and a 90° heading step, no GPS. Figures
(Bar-Shalom, Li, Kirubarajan, *Estimation with Applications to Tracking and Navigation*, §5.4):

- position NEES ε = (p̂ − p)ᵀ P⁻¹ (p̂ − p) (3 DOF), sampled every ``sample_s`` after the first
  sample (samples far apart in time are close to independent); its average over N runs and K
  times, ANEES, lies in [χ²₀.₀₂₅(3NK), χ²₀.₉₇₅(3NK)] / (NK) with 95 % probability when the
  covariance is honest;
- NIS: Σ rᵀS⁻¹r over every aiding innovation of every run (the ones the 99.9 % gate rejected
  too: leaving them out would cut the chi-square tail and lower the mean by ~1 %) divided by the
  sum of their dimensions D, with the bounds χ²(D) / D at 2.5 % and 97.5 %.

The presets' per-run constant errors, the DVL scale error (A50: 1 %), the MEMS AHRS's 1° heading
bias and a depth offset, are states of the filter (EkfSettings from the same presets);
``--white-sensors`` sets them to zero in the sensors and so in the filter.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np


def _one_job(job: tuple) -> dict[str, Any]:
    """One run in a worker: the vehicle comes as its canonical YAML (a Vehicle does not pickle)."""
    from .._core.config import load_vehicle_string

    text, *rest = job
    return _one(load_vehicle_string(text), *rest)


def _one(vehicle: Any, seed: int, duration_s: float, sample_s: float, presets: dict[str, Any]) -> dict[str, Any]:
    from ..sim import Event, run

    modes = [m.name for m in vehicle.control_modes]
    mode = "flight" if "flight" in modes else modes[0]
    initial = np.zeros(12)
    initial[2] = 5.0
    events = [Event(0.0, mode, {"z": 5.0, "yaw": 0.0, "u": 0.5, "pitch": 0.0}),
              Event(20.0, None, {"z": 6.0}),
              Event(40.0, None, {"yaw": math.pi / 2})]
    log = run(vehicle, duration_s, events=events, initial_state=initial, mode=mode,
              control_rate_Hz=20.0, physics_rate_Hz=200.0, navigation="ekf", nav_seed=seed,
              seabed_depth_m=30.0, **presets)
    loop = log.loop
    t = log.time_s - log.time_s[0]
    every = max(1, int(round(sample_s * 20.0)))
    picks = np.arange(every, len(t), every)
    counts = loop.navigation_counts
    return {"seed": seed, "nees": log.raw["nav_position_nees"][picks],
            "nis_sum": float(counts["nis_sum"]), "nis_dimensions": int(counts["nis_dimensions"]),
            "rejected": int(counts["rejected"])}


def monte_carlo(vehicle: Any, *, runs: int = 50, duration_s: float = 120.0, sample_s: float = 10.0,
                imu_preset: str = "", dvl_preset: str = "", sensor_constant_errors: bool = True,
                progress: bool = True, workers: int | None = 1, scheduler: str | None = None) -> dict[str, Any]:
    """The runs and the figures: anees with its 95 % bounds, nis_mean with its bounds, and whether
    each lies inside (``nees_ok``, ``nis_ok``). sensor_constant_errors=False zeroes the sensors'
    constant errors (DVL scale error, AHRS heading bias, depth bias), and so the filter's states of them.
    The runs (seed 0 .. runs - 1) go through the campaign engine (:func:`mvp_gnc.campaign.map_runs`):
    ``workers`` local processes (1: in this process; None: one per core) or the Dask cluster at
    ``scheduler``, with the same figures wherever they ran."""
    from scipy.stats import chi2

    from ..campaign import map_runs

    presets: dict[str, Any] = {k: v for k, v in (("imu_preset", imu_preset), ("dvl_preset", dvl_preset)) if v}
    presets["sensor_constant_errors"] = bool(sensor_constant_errors)
    if workers == 1 and not scheduler:  # in this process: the Vehicle as given
        out = map_runs(lambda s: _one(vehicle, s, duration_s, sample_s, presets), range(runs),
                       progress=progress, desc="nav-consistency")
    else:
        text = vehicle.to_yaml()
        out = map_runs(_one_job, [(text, s, duration_s, sample_s, presets) for s in range(runs)],
                       workers=workers, scheduler=scheduler, progress=progress, desc="nav-consistency")
    nees = np.concatenate([o["nees"] for o in out])
    nk = nees.size
    anees = float(np.mean(nees))
    nees_lo, nees_hi = chi2.ppf(0.025, 3 * nk) / nk, chi2.ppf(0.975, 3 * nk) / nk
    d = sum(o["nis_dimensions"] for o in out)
    nis = sum(o["nis_sum"] for o in out) / d
    nis_lo, nis_hi = chi2.ppf(0.025, d) / d, chi2.ppf(0.975, d) / d
    # per-run time averages, for a reader who wants the spread
    per_run = [float(np.mean(o["nees"])) for o in out]
    return {"runs": runs, "nees_samples": int(nk), "anees": anees, "anees_per_dof": anees / 3.0,
            "nees_bounds": [float(nees_lo), float(nees_hi)], "nees_ok": bool(nees_lo <= anees <= nees_hi),
            "nees_per_run_median": float(np.median(per_run)),
            "nis_dimensions": int(d), "nis_mean": float(nis), "nis_bounds": [float(nis_lo), float(nis_hi)],
            "nis_ok": bool(nis_lo <= nis <= nis_hi),
            "rejected": int(sum(o["rejected"] for o in out))}


def _run(args: argparse.Namespace) -> int:
    import json

    from .._core.config import load_vehicle

    path = Path(args.vehicle)
    if not path.is_file():
        raise ValueError(f"--vehicle = {path}: no such file")
    res = monte_carlo(load_vehicle(str(path)), runs=args.runs, duration_s=args.duration,
                      sample_s=args.sample, imu_preset=args.imu_preset or "",
                      dvl_preset=args.dvl_preset or "", sensor_constant_errors=not args.white_sensors,
                      progress=not args.no_progress, workers=args.workers, scheduler=args.scheduler)
    if args.json:
        print(json.dumps(res, indent=2))
        return 0
    print(format_summary(res))
    return 0


def _side(value: float, bounds: list[float]) -> str:
    return "inside" if bounds[0] <= value <= bounds[1] else (
        "ABOVE" if value > bounds[1] else "BELOW")


def format_summary(res: dict[str, Any]) -> str:
    """What ``mvp-gnc nav-consistency`` prints: ANEES and NIS with their 95 % bounds, a verdict and,
    when a figure is outside its bounds, what it means and what to try."""
    from ..describe import figure, verdict

    nees, nis = _side(res["anees"], res["nees_bounds"]), _side(res["nis_mean"], res["nis_bounds"])
    lo, hi = res["nees_bounds"]
    nlo, nhi = res["nis_bounds"]
    lines = [f"EKF consistency over {res['runs']} seeded closed-loop runs "
             f"(1 = a covariance that matches the errors):",
             f"  position NEES per DOF {figure(res['anees_per_dof'])} (ANEES {figure(res['anees'])} "
             f"over 3 DOF, 95 % band {figure(lo)} .. {figure(hi)}) -> {nees}",
             f"  NIS per dimension {figure(res['nis_mean'], digits=4)} (95 % band {figure(nlo, digits=4)}"
             f" .. {figure(nhi, digits=4)}) -> {nis}"]
    hints = []
    if nees == "ABOVE":
        hints.append("position errors are larger than the filter's covariance says (over-confident): "
                     "an error the filter does not model (try --white-sensors to see whether the "
                     "sensors' constant errors are the cause), or process noise too low")
    elif nees == "BELOW":
        hints.append("the covariance is larger than the errors (conservative): the process or "
                     "sensor noise in the filter is set above the simulated one")
    if nis == "ABOVE":
        hints.append("innovations larger than predicted: measurement noise or process noise set "
                     "too low for these sensors")
    elif nis == "BELOW":
        hints.append("innovations smaller than predicted: the sensors' noise in the filter is set "
                     "higher than the simulated one")
    lines.append("  " + verdict(not hints, "consistent: both inside their 95 % bands",
                                "OUTSIDE a 95 % band", "; ".join(hints)))
    lines.append(f"  rejected updates (all runs, incl. no bottom lock and gated): {res['rejected']}")
    return "\n".join(lines)


def register(sub: argparse._SubParsersAction) -> None:
    """The ``mvp-gnc nav-consistency`` subcommand."""
    p = sub.add_parser("nav-consistency", help="NEES / NIS of the EKF over seeded closed-loop runs",
                       description="Seeded Monte Carlo runs of the closed loop on the EKF's estimate "
                       "with the vehicle's simulated sensors: prints the time-averaged position NEES "
                       "and the NIS per dimension with their 95 % chi-square bounds.")
    p.add_argument("--vehicle", default="examples/alpha/vehicle.yaml", help="vehicle YAML (default ALPHA)")
    p.add_argument("--runs", type=int, default=50, help="seeded runs (default 50)")
    p.add_argument("--duration", type=float, default=120.0, help="seconds per run (default 120)")
    p.add_argument("--sample", type=float, default=10.0, help="NEES sample spacing, s (default 10)")
    p.add_argument("--imu-preset", choices=("mems", "tactical"), default=None, help="override the IMU preset")
    p.add_argument("--dvl-preset", choices=("a50", "dvl_0p2"), default=None, help="override the DVL preset")
    p.add_argument("--white-sensors", action="store_true",
                   help="zero the sensors' constant errors (DVL scale error, AHRS heading bias, depth "
                   "bias), in the sensors and so in the filter's states")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    from ..campaign import add_engine_arguments

    add_engine_arguments(p)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_run)
