"""Driving ``mvp-vehicle`` (the C++ program that runs on the vehicle) from Python: find it, run it
(on hardware or in front of the simulated motor board), and read what it logged.

>>> from mvp_gnc import vehicle_program as vp
>>> s = vp.run("examples/articulated_auv/vehicle.yaml", "examples/articulated_auv/survey.yaml",
...            log_dir="/tmp/hil", lockstep=True)                                    # doctest: +SKIP
>>> s["stop_reason"], s["link"]["lines"]                                             # doctest: +SKIP
('mission complete', 19803)

The log is the project's log format (docs/log_format.md) plus the program's columns
(docs/vehicle_program.md); ``read_log`` returns it as a pandas DataFrame and ``survey_figures``
measures the survey on it exactly as ``mvp-gnc sim`` does (against the simulated plant's true
state, so only for runs in front of the simulated board).
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Sequence

import numpy as np

from .sim import DOF_NAMES

__all__ = ["executable", "run", "read_log", "survey_figures"]


def executable() -> Path:
    """The ``mvp-vehicle`` executable: beside this Python (``pip install .`` puts it in the
    environment's ``bin``), else on PATH. Raises FileNotFoundError saying how to get it."""
    here = Path(sys.executable).parent / "mvp-vehicle"
    if here.is_file() and os.access(here, os.X_OK):
        return here
    found = shutil.which("mvp-vehicle")
    if found:
        return Path(found)
    raise FileNotFoundError("mvp-vehicle = (not found): expected beside the Python interpreter "
                            f"({here}) or on PATH; `pip install .` installs it")


def run(vehicle: str | Path, mission: str | Path, *, log_dir: str | Path, links: str | Path | None = None,
        lockstep: bool = False, duration_s: float | None = None,
        requests: Sequence[tuple[float, str]] = (), stalls: Sequence[tuple[float, float]] = (),
        seed: int = 0, timeout_s: float = 3600.0) -> dict[str, Any]:
    """Runs ``mvp-vehicle VEHICLE MISSION`` and returns its ``summary.json`` as a dict.

    links: a links.yaml (docs/vehicle_program.md); without it the simulated motor board on the
    wall clock, or with ``lockstep=True`` on simulated time (as fast as the machine runs).
    requests: operator requests (time_s, state); stalls: injected loop stalls (time_s, seconds).
    Raises RuntimeError with the program's message when it fails."""
    log_dir = Path(log_dir)
    log_dir.mkdir(parents=True, exist_ok=True)
    args = [str(executable()), str(vehicle), str(mission), "--log", str(log_dir), "--seed", str(int(seed)),
            "--quiet"]
    tmp = None
    if links is None and lockstep:
        tmp = tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False)
        tmp.write("motor_controller: {transport: simulated}\nclock: lockstep\n")
        tmp.close()
        links = tmp.name
    if links is not None:
        args += ["--links", str(links)]
    if duration_s is not None:
        args += ["--duration", repr(float(duration_s))]
    for t, state in requests:
        args += ["--request", f"{float(t)!r}:{state}"]
    for t, s in stalls:
        args += ["--stall", f"{float(t)!r}:{float(s)!r}"]
    try:
        done = subprocess.run(args, capture_output=True, text=True, timeout=timeout_s)
    finally:
        if tmp is not None:
            os.unlink(tmp.name)
    if done.returncode != 0:
        raise RuntimeError(f"mvp-vehicle exited with {done.returncode}: {done.stderr.strip()}")
    return json.loads((log_dir / "summary.json").read_text())


def read_log(log_dir: str | Path) -> "Any":
    """The program's log (log.csv, then the rotated log.1.csv, log.2.csv, …) as one pandas
    DataFrame; texts stay texts (an empty owner is "", not NaN)."""
    import pandas as pd

    log_dir = Path(log_dir)
    files = [log_dir / "log.csv"]
    k = 1
    while (log_dir / f"log.{k}.csv").exists():
        files.append(log_dir / f"log.{k}.csv")
        k += 1
    if not files[0].exists():
        raise FileNotFoundError(f"log = {files[0]}: no log.csv (was mvp-vehicle run with --log?)")
    return pd.concat([pd.read_csv(f, keep_default_na=False, na_values=["nan"]) for f in files], ignore_index=True)


def survey_figures(mission: Any, log_dir: str | Path) -> dict[str, Any]:
    """The survey's figures (``mvp_gnc.missions.survey_summary``: cross-track and depth RMS per
    leg, waypoints reached, …) measured on a program's log against the simulated plant's true state
    (its ``true.*`` columns: runs in front of the simulated board). ``mission``: a path or a
    loaded Mission. The thrusters' actual forces are not in the program's log: the allocated forces
    stand in for them (max_thrust_N)."""
    from . import missions

    if not isinstance(mission, missions.Mission):
        mission = missions.load_mission(mission)
    vehicle = mission.vehicle()
    helm = mission.build_helm(vehicle)
    df = read_log(log_dir)
    if "true.x" not in df.columns:
        raise ValueError(f"log = {log_dir}: no true.* columns (the run was not in front of the simulated board)")
    names = [b.name for b in helm.behaviors]
    special = {"last": -1, "hold": -2, "": -3}

    def code(owner: str) -> int:
        return names.index(owner) if owner in names else special[owner]

    thrusters = [t.name for t in vehicle.thrusters]
    raw = {"time_s": df["time_s"].to_numpy(float),
           "state": df[[f"true.{d}" for d in DOF_NAMES]].to_numpy(float),
           "helm_owner": np.stack([df[f"owner.{d}"].astype(str).map(code).to_numpy() for d in DOF_NAMES], axis=1),
           "helm_progress": df["helm.progress"].to_numpy(int),
           "force_N": df[[f"force_N.{n}" for n in thrusters]].to_numpy(float),
           "servo_rad": df[[f"servo_rad.{n}" for n in thrusters]].to_numpy(float)}
    raw["thrust_actual_N"] = raw["force_N"]
    return missions.survey_summary(mission, vehicle, helm, SimpleNamespace(raw=raw), wall_time_s=0.0)
