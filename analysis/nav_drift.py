"""Dead-reckoning drift study: ``mvp-gnc nav-drift``.

The vehicle flies a straight transect and a lawnmower of the same length underwater (no GPS: the
antenna never reaches the surface), steering with the helm's path following on the EKF's estimate;
the EKF fuses the simulated IMU, DVL (bottom lock on a flat seabed), depth and, with the MEMS IMU,
the magnetic AHRS. For each IMU x DVL preset pair and seed the figure is the final horizontal error
of the estimate against the true position divided by the true distance travelled (%), the mean over
the seeds reported per pair and path.

Heading-error budget: an estimate whose heading is off by a constant ψ̃ turns the whole dead-reckoned
track by ψ̃ about its start, so the final error it causes is about sin|ψ̃| x the straight-line
displacement from the start (= the distance on the transect, less on the lawnmower, whose legs
cancel); with ψ̄ the run's mean estimated heading error, that figure divided by the distance
travelled is ``heading_explains_pct``, to set beside ``drift_pct``.

The initial estimate is the true pose with the stated 1σ (after a surface alignment): position
0.5 m, velocity 0.05 m/s, roll/pitch 0.3°, heading ``--align-heading-deg`` for the tactical IMU (a
GPS-aided alignment; the default 0.1° is an assumption) and 1° for the MEMS IMU (its magnetic
AHRS's heading budget, which it keeps fusing).
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

PAIRS: tuple[tuple[str, str], ...] = (("mems", "a50"), ("mems", "dvl_0p2"),
                                      ("tactical", "a50"), ("tactical", "dvl_0p2"))
PATHS = ("transect", "lawnmower")
DEPTH_M = 10.0
SEABED_M = 30.0


def path_points(path: str, distance_m: float, spacing_m: float = 20.0) -> np.ndarray:
    """Waypoints (NED, m) of a straight transect or a lawnmower of total length distance_m,
    starting at the origin heading north: the lawnmower has 5 legs joined by 4 cross legs of
    spacing_m (the legs take the rest of the length)."""
    if path == "transect":
        return np.array([[distance_m, 0.0, DEPTH_M]])
    if path != "lawnmower":
        raise ValueError(f"path = {path}: expected transect or lawnmower")
    legs = 5
    leg = (distance_m - (legs - 1) * spacing_m) / legs
    if leg <= 2 * spacing_m:
        raise ValueError(f"distance_m = {distance_m}: too short for a lawnmower of {legs} legs")
    pts, x, y = [], 0.0, 0.0
    for i in range(legs):
        x = leg if i % 2 == 0 else 0.0
        pts.append([x, y, DEPTH_M])
        if i < legs - 1:
            y += spacing_m
            pts.append([x, y, DEPTH_M])
    return np.array(pts)


def _mission_text(vehicle: Path, points: np.ndarray, speed: float, duration_s: float) -> str:
    pts = ", ".join(f"[{p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}]" for p in points)
    return f"""
name: nav_drift
vehicle: {vehicle.resolve()}
waypoints:
  route: {{frame: ned, points: [{pts}]}}
behaviors:
  lines:
    type: path_following
    waypoints: route
    surge_speed_m_s: {speed}
    lookahead_min_m: 4.0
    lookahead_max_m: 8.0
    acceptance_radius_m: 5.0
    yaw_rate_max_rad_s: 0.3
  stop: {{type: timer, duration_s: 1.0}}
states:
  run:
    mode: flight
    behaviors: {{lines: {{priority: 10, on_done: done, on_failed: done}}}}
  done:
    mode: flight
    hold: {{pitch: 0.0, u: 0.0, z: {DEPTH_M}}}
    behaviors: {{stop: {{priority: 1}}}}
initial: run
simulation:
  duration_s: {duration_s}
  control_rate_Hz: 10.0
  physics_rate_Hz: 200.0
  initial_state: {{z: {DEPTH_M}}}
  seabed_depth_m: {SEABED_M}
  slew_limits: false
  end_state: done
  end_after_s: 0
"""


def fly(vehicle: str | Path, path: str, imu: str, dvl: str, seed: int, *, distance_m: float = 1000.0,
        speed_m_s: float = 1.0, align_heading_deg: float = 0.1) -> dict[str, Any]:
    """One run: the final horizontal error (m), the distance travelled (m, true), their ratio (%),
    the mean estimated heading error (deg) and the part of the error it explains, and the error vs
    distance curve (``curve``: distance_m, error_m arrays)."""
    from .. import missions

    vehicle = Path(vehicle)
    points = path_points(path, distance_m)
    duration = 1.6 * distance_m / speed_m_s + 60.0
    heading_std = math.radians(align_heading_deg if imu == "tactical" else 1.0)
    with tempfile.TemporaryDirectory() as tmp:
        mpath = Path(tmp) / "nav_drift.yaml"
        mpath.write_text(_mission_text(vehicle, points, speed_m_s, duration))
        res = missions.run_mission(
            mpath, navigation="ekf", nav_seed=seed, imu_preset=imu, dvl_preset=dvl,
            ahrs_preset="mems" if imu == "mems" else "none",
            initial_position_std_m=(0.5, 0.5, 0.1), initial_velocity_std_m_s=(0.05, 0.05, 0.05),
            initial_attitude_std_rad=(math.radians(0.3), math.radians(0.3), heading_std),
            chunk_s=200.0)
    raw = res.log.raw
    truth, est = raw["state"], raw["nav_state"]
    step = np.hypot(np.diff(truth[:, 0]), np.diff(truth[:, 1]))
    travelled = np.concatenate([[0.0], np.cumsum(step)])
    err = np.hypot(est[:, 0] - truth[:, 0], est[:, 1] - truth[:, 1])
    yaw_err = np.angle(np.exp(1j * (est[:, 5] - truth[:, 5])))
    mean_yaw = float(np.mean(yaw_err))
    dist = float(travelled[-1])
    final = float(err[-1])
    displacement = float(np.hypot(*(truth[-1, :2] - truth[0, :2])))
    return {
        "path": path, "imu": imu, "dvl": dvl, "seed": seed,
        "distance_m": dist, "final_error_m": final,
        "drift_pct": 100.0 * final / dist if dist > 0 else float("nan"),
        "heading_error_mean_deg": math.degrees(mean_yaw),
        "heading_explains_pct": (100.0 * abs(math.sin(mean_yaw)) * displacement / dist
                                 if dist > 0 else float("nan")),
        # The vehicle flew its whole path on its own navigation (the drift is then what it measures).
        "reached": bool(res.summary["waypoints_reached_belief"] == res.summary["waypoints_total"]),
        "curve": (travelled, err),
    }


def _fly_job(job: tuple[tuple, dict[str, Any]]) -> dict[str, Any]:
    return fly(*job[0], **job[1])


def study(vehicle: str | Path, *, seeds: int = 20, distance_m: float = 1000.0,
          pairs: Iterable[tuple[str, str]] = PAIRS, paths: Sequence[str] = PATHS,
          speed_m_s: float = 1.0, align_heading_deg: float = 0.1, progress: bool = True,
          workers: int | None = 1, scheduler: str | None = None) -> tuple["Any", list[dict[str, Any]]]:
    """Every (path, pair, seed) run; returns (per-pair summary DataFrame, the runs).

    The runs go through the campaign engine (:func:`mvp_gnc.campaign.map_runs`): ``workers``
    local processes (1: in this process; None: one per core) or the Dask cluster at
    ``scheduler``; each run is a function of its (path, pair, seed), so the figures are the same
    wherever they ran.
    """
    import pandas as pd

    from ..campaign import map_runs

    kw = dict(distance_m=distance_m, speed_m_s=speed_m_s, align_heading_deg=align_heading_deg)
    jobs = [((vehicle, p, imu, dvl, s), kw) for p in paths for (imu, dvl) in pairs for s in range(seeds)]
    runs = map_runs(_fly_job, jobs, workers=workers, scheduler=scheduler, progress=progress, desc="nav-drift")
    df = pd.DataFrame([{k: v for k, v in r.items() if k != "curve"} for r in runs])
    summary = (df.groupby(["path", "imu", "dvl"], sort=False)
               .agg(runs=("seed", "size"), distance_m=("distance_m", "mean"),
                    final_error_m=("final_error_m", "mean"), drift_pct=("drift_pct", "mean"),
                    drift_pct_max=("drift_pct", "max"),
                    heading_explains_pct=("heading_explains_pct", "mean"),
                    reached=("reached", "all"))
               .reset_index())
    return summary, runs


def plot(runs: list[dict[str, Any]], path: str | Path) -> Path:
    """Saves :func:`drift_figure` to ``path`` (PNG) and returns the path."""
    drift_figure(runs).savefig(path, dpi=110)
    return Path(path)


def drift_figure(runs: list[dict[str, Any]]):
    """Error vs distance, one panel per path, one colour per preset pair (every seed drawn thin).

    Parameters
    ----------
    runs : list of dict
        Runs of :func:`fly` (the second result of :func:`study`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    paths = sorted({r["path"] for r in runs}, key=PATHS.index)
    fig = Figure(figsize=(6 * len(paths), 4.5), layout="constrained")
    axes = fig.subplots(1, len(paths), squeeze=False)
    colours = dict(zip(PAIRS, ("tab:red", "tab:orange", "tab:blue", "tab:green")))
    for ax, p in zip(axes[0], paths):
        seen = set()
        for r in runs:
            if r["path"] != p:
                continue
            key = (r["imu"], r["dvl"])
            d, e = r["curve"]
            ax.plot(d, e, color=colours.get(key, "k"), lw=0.7, alpha=0.6,
                    label=None if key in seen else f"{key[0]} + {key[1]}")
            seen.add(key)
        top = max(float(r["curve"][0][-1]) for r in runs if r["path"] == p)
        ax.plot([0, top], [0, 0.01 * top], "k--", lw=1, label="1 % of distance")
        ax.set_title(f"{p}: horizontal error of the estimate, no GPS")
        ax.set_xlabel("distance travelled [m]")
        ax.set_ylabel("horizontal error [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return fig


def _run(args: argparse.Namespace) -> int:
    pairs = PAIRS
    if args.imu or args.dvl:
        pairs = tuple(p for p in PAIRS if (not args.imu or p[0] == args.imu) and (not args.dvl or p[1] == args.dvl))
    paths = (args.path,) if args.path else PATHS
    vehicle = Path(args.vehicle)
    if not vehicle.is_file():
        raise ValueError(f"--vehicle = {vehicle}: no such file")
    summary, runs = study(vehicle, seeds=args.seeds, distance_m=args.distance, pairs=pairs, paths=paths,
                          speed_m_s=args.speed, align_heading_deg=args.align_heading_deg,
                          progress=not args.no_progress, workers=args.workers, scheduler=args.scheduler)
    import pandas as pd

    from ..describe import figure, verdict
    print(f"dead-reckoning drift without GPS: final horizontal error / distance travelled, mean of "
          f"{args.seeds} seeded run(s) over {figure(args.distance, 'm')}")
    goal = summary[(summary["imu"] == "tactical") & (summary["dvl"] == "dvl_0p2")]
    for _, row in summary.iterrows():
        marked = " (goal < 1 %)" if (row["imu"], row["dvl"]) == ("tactical", "dvl_0p2") else ""
        print(f"  {row['path']:<10} {row['imu']} + {row['dvl']}: drift {figure(row['drift_pct'], '%')}"
              f"{marked} (final error {figure(row['final_error_m'], 'm')})")
    met = bool(len(goal)) and bool((goal["drift_pct"] < 1.0).all())
    if len(goal):
        print("  " + verdict(met, "goal met: the tactical IMU with the 0.2 % DVL drifts < 1 % of the distance",
                             "goal NOT met (tactical + dvl_0p2 >= 1 %)",
                             "compare drift with heading_explains in the details: a heading error "
                             "explains most drift (--align-heading-deg)"))
    print("details (drift and heading_explains in %, distances in m):")
    with pd.option_context("display.width", 160, "display.max_columns", 20):
        print(summary.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    if args.csv:
        summary.to_csv(args.csv, index=False)
    if args.plot:
        print(f"wrote {plot(runs, args.plot)}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """The ``mvp-gnc nav-drift`` subcommand."""
    p = sub.add_parser("nav-drift", help="dead-reckoning drift (DVL + IMU, no GPS) per preset pair",
                       description="Fly a straight transect and a lawnmower underwater without GPS "
                       "(DVL + IMU + depth, plus the magnetic AHRS with the MEMS IMU) on the EKF's "
                       "estimate, SEEDS seeded runs for each IMU (mems, tactical) x DVL (a50, dvl_0p2) "
                       "preset pair; print the mean final horizontal error / distance travelled (%) "
                       "and the part the mean heading error explains (sin x distance); plot error "
                       "vs distance.")
    p.add_argument("--vehicle", default="examples/alpha/vehicle.yaml", help="vehicle YAML (default ALPHA)")
    p.add_argument("--seeds", type=int, default=20, help="seeded runs per pair and path (default 20)")
    p.add_argument("--distance", type=float, default=1000.0, help="path length, m (default 1000)")
    p.add_argument("--speed", type=float, default=1.0, help="surge speed, m/s (default 1.0)")
    p.add_argument("--path", choices=PATHS, default=None, help="only this path")
    p.add_argument("--imu", choices=("mems", "tactical"), default=None, help="only this IMU")
    p.add_argument("--dvl", choices=("a50", "dvl_0p2"), default=None, help="only this DVL")
    p.add_argument("--align-heading-deg", type=float, default=0.1,
                   help="1σ heading after the tactical IMU's GPS-aided alignment, deg (default 0.1)")
    p.add_argument("--plot", default="", help="write the error-vs-distance figure to this PNG")
    p.add_argument("--csv", default="", help="write the summary table to this CSV")
    from ..campaign import add_engine_arguments

    add_engine_arguments(p)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_run)

