"""Missions from Python: loading (with KML waypoint import), running them in the closed loop with
the helm, and the survey summary (cross-track / depth errors per segment, thrust spikes at switches).

>>> import mvp_gnc.missions as missions
>>> res = missions.run_mission("examples/articulated_auv/survey.yaml")     # doctest: +SKIP
>>> res.summary["cross_track_rms_m"], res.summary["waypoints_reached"]     # doctest: +SKIP

KML (the format MVP's GUI takes, as Google Earth exports it): ``read_kml`` walks
Document / Folder / Placemark at any nesting, reads each Placemark's LineString (its points in
order) or Point, with ``lon,lat,alt`` coordinates. Altitude maps to depth so: a negative altitude
with an altitudeMode that keeps it (``absolute``, ``relativeToGround``, ``relativeToSeaFloor``) is a
depth of ``-alt`` metres; any other altitude (0, positive, or ``clampToGround`` /
``clampToSeaFloor``, where Google Earth ignores it) means the mission's default depth.
"""

from __future__ import annotations

import dataclasses
import json
import time
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from . import _core
from ._core.guidance import Mission, MissionFaults, PathFollowingBehavior
from ._core.runtime import SimulatedLoop

_KEEPS_ALTITUDE = {"absolute", "relativeToGround", "relativeToSeaFloor"}


@dataclasses.dataclass
class KmlPlacemark:
    """One Placemark: its name, geometry kind (``LineString`` or ``Point``), and points as an
    (n, 3) array of lat_deg, lon_deg, depth_m."""

    name: str
    kind: str
    points: np.ndarray


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def read_kml(path: str | Path, default_depth_m: float) -> list[KmlPlacemark]:
    """The Placemarks of a KML file in document order (see the module doc for altitude → depth).

    Parameters
    ----------
    path : str or Path
        The KML file.
    default_depth_m : float
        Depth (m, ≥ 0) of points without a negative altitude.

    Returns
    -------
    list of KmlPlacemark
        Name, kind (LineString or Point) and points (n, 3) lat_deg, lon_deg, depth_m of each.

    Raises
    ------
    ValueError
        Naming the file and the element, for malformed coordinates.
    """
    if not (np.isfinite(default_depth_m) and default_depth_m >= 0):
        raise ValueError(f"default_depth_m = {default_depth_m}: expected a depth >= 0 in m")
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        raise ValueError(f"{path} = unreadable: expected KML (XML): {err}") from None
    out: list[KmlPlacemark] = []
    for pm in root.iter():
        if _local(pm.tag) != "Placemark":
            continue
        name = next((c.text or "" for c in pm if _local(c.tag) == "name"), "").strip()
        for geom in pm.iter():
            kind = _local(geom.tag)
            if kind not in ("LineString", "Point"):
                continue
            mode = "clampToGround"  # KML's default
            text = ""
            for c in geom:
                if _local(c.tag) == "altitudeMode":
                    mode = (c.text or "").strip()
                elif _local(c.tag) == "coordinates":
                    text = c.text or ""
            rows = []
            for i, token in enumerate(text.split()):
                parts = token.split(",")
                try:
                    values = [float(v) for v in parts]
                except ValueError:
                    values = []
                if len(values) not in (2, 3):
                    raise ValueError(f"{path}: Placemark {name!r} {kind} coordinates[{i}] = {token}: "
                                     "expected lon,lat[,alt]")
                lon, lat = values[0], values[1]
                alt = values[2] if len(values) == 3 else 0.0
                depth = -alt if (alt < 0 and mode in _KEEPS_ALTITUDE) else float(default_depth_m)
                rows.append((lat, lon, depth))
            if not rows:
                raise ValueError(f"{path}: Placemark {name!r} {kind} = no coordinates: expected lon,lat[,alt] tuples")
            out.append(KmlPlacemark(name, kind, np.array(rows, dtype=float)))
    return out


def kml_waypoints(path: str | Path, default_depth_m: float, placemark: str | None = None) -> np.ndarray:
    """Waypoints from a KML file.

    Parameters
    ----------
    path : str or Path
        The KML file.
    default_depth_m : float
        Depth (m, ≥ 0) of points without a negative altitude.
    placemark : str, optional
        The Placemark whose points to take; None: the first LineString, or else every Point in
        document order.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        lat_deg, lon_deg (WGS 84), depth_m.
    """
    marks = read_kml(path, default_depth_m)
    if placemark is not None:
        found = [m for m in marks if m.name == placemark]
        if not found:
            raise ValueError(f"placemark = {placemark}: not in {path} (has: {', '.join(m.name for m in marks)})")
        return np.vstack([m.points for m in found])
    lines = [m for m in marks if m.kind == "LineString"]
    if lines:
        return lines[0].points
    points = [m.points for m in marks if m.kind == "Point"]
    if not points:
        raise ValueError(f"{path} = no LineString or Point Placemark: expected waypoints")
    return np.vstack(points)


def _expand_kml(doc: dict, base: Path) -> dict:
    """Replaces `waypoints.<name>: {kml: FILE, default_depth_m: D, placemark: P}` by geodetic points."""
    lists = doc.get("waypoints")
    if not isinstance(lists, dict):
        return doc
    for name, spec in list(lists.items()):
        if not (isinstance(spec, dict) and "kml" in spec):
            continue
        extra = set(spec) - {"kml", "default_depth_m", "placemark"}
        if extra:
            raise _core.core.ConfigError(f"waypoints.{name}.{sorted(extra)[0]} = {spec[sorted(extra)[0]]}: "
                                    "unknown key (expected one of: kml, default_depth_m, placemark)")
        if "default_depth_m" not in spec:
            raise _core.core.ConfigError(f"waypoints.{name}.default_depth_m = (missing): required with kml: "
                                    "the depth of points without a negative altitude, m")
        pts = kml_waypoints(base / spec["kml"], float(spec["default_depth_m"]), spec.get("placemark"))
        lists[name] = {"frame": "geodetic", "points": pts.tolist()}
    return doc


def load_mission(path: str | Path) -> Mission:
    """Loads a mission YAML strictly (docs/missions.md).

    Parameters
    ----------
    path : str or Path
        The mission file; waypoint lists given as ``{kml: FILE, default_depth_m: D[, placemark:
        NAME]}`` are imported from KML first (FILE relative to the mission's folder).

    Returns
    -------
    Mission
        The vehicle file it names, its behaviors, states and simulation settings.

    Raises
    ------
    ConfigError
        Listing every violation, each as ``path = value: expected``.
    """
    import yaml

    path = Path(path)
    # The C++ loader is the one validator (UTF-8, YAML syntax, aliases, keys); PyYAML only looks for
    # KML imports first, and whatever it cannot read is left for the C++ loader to report.
    text = _core.config.read_config_file(path)
    base = path.resolve().parent
    doc = None
    if b"kml" in text:
        try:
            doc = yaml.safe_load(text.decode("utf-8"))
        except (yaml.YAMLError, UnicodeDecodeError, RecursionError):
            doc = None
    if isinstance(doc, dict) and isinstance(doc.get("waypoints"), dict) and any(
            isinstance(v, dict) and "kml" in v for v in doc["waypoints"].values()):
        text = yaml.safe_dump(_expand_kml(doc, base), sort_keys=False).encode("utf-8")
    return _core.guidance.load_mission_from_string(text, str(path), str(base))


@dataclasses.dataclass
class MissionResult:
    mission: Mission
    vehicle: Any
    helm: Any
    log: Any  # mvp_gnc.sim.SimLog
    wall_time_s: float
    summary: dict[str, Any]
    #: The raw sensor streams (``SimulatedLoop.recorded_readings``) when run with record_readings=True.
    readings: dict[str, Any] | None = None

    def segments(self) -> "Any":
        """The per-leg figures of the summary as a pandas DataFrame (one row per leg)."""
        import pandas as pd
        return pd.DataFrame(self.summary["segments"])


def run_mission(mission: str | Path | Mission, *, duration_s: float | None = None,
                chunk_s: float = 10.0, operator: Sequence[tuple[float, str]] = (),
                navigation: str = "ekf", nav_seed: int = 0, faults: MissionFaults | None = None,
                current_ned_m_s: Sequence[float] | None = None, **nav_options: Any) -> MissionResult:
    """Runs a mission in the simulated loop (``SimulatedLoop.run_mission``: the vehicle's loop in
    C++ against the simulator) with its helm driving mode and setpoints.

    Parameters
    ----------
    mission : str, Path or Mission
        A mission file (loaded with :func:`load_mission`) or a loaded mission.
    duration_s : float, optional
        Longest run, s (default the mission's simulation.duration_s). The run also stops at the
        first ``chunk_s`` boundary at which the helm has been in simulation.end_state for
        end_after_s.
    chunk_s : float
        Granularity of that check, s.
    operator : sequence of (float, str)
        (time_s, state) requests made at those times (s from the start, to the nearest control
        cycle); the summary's ``operator`` lists each with accepted / reason.
    navigation : {'ekf', 'truth'}
        'ekf': the helm and the controller act on the EKF's estimate, fed by the vehicle's
        simulated sensors seeded by ``nav_seed``; 'truth': on the true state.
    nav_seed : int
        Seed of the simulated sensors' noise.
    faults : MissionFaults, optional
        Faults to inject (default the mission's ``simulation.faults``); the summary's ``health``
        says what the vehicle detected (failed thrusters, the watchdog's trip).
    current_ned_m_s : array_like, shape (3,), optional
        Ocean current, NED m/s (default the mission's).
    **nav_options
        As for :func:`mvp_gnc.sim.run`; may also carry the plant's model error
        (``plant_mass_scale``, ``plant_damping_scale``: SimulatedLoop).

    Returns
    -------
    MissionResult
        The mission, vehicle, helm, log (SimLog), wall time and the survey summary (figures against
        the true state; with the EKF also the navigation error, ``nav_*`` keys).
    """
    from .sim import SimLog, nav_error

    if not isinstance(mission, Mission):
        mission = load_mission(mission)
    sim = mission.simulation
    vehicle = mission.vehicle()
    helm = mission.build_helm(vehicle)
    loop = SimulatedLoop(vehicle, sim["control_rate_Hz"], sim["physics_rate_Hz"],
                         sim["thruster_time_constant_s"],
                         sim["current_ned_m_s"] if current_ned_m_s is None else current_ned_m_s, True,
                         sim["seabed_depth_m"], navigation=navigation, nav_seed=int(nav_seed),
                         faults=sim["faults"] if faults is None else faults,
                         mount_errors=nav_options.pop("mount_errors", sim["mount_errors"]), **nav_options)
    loop.reset(sim["initial_state"])
    loop.set_helm(helm)
    total = float(duration_s if duration_s is not None else sim["duration_s"])
    wall = time.perf_counter()
    raw, answers = loop.run_mission(total, [(float(t), str(st)) for t, st in operator], chunk_s=chunk_s,
                                    end_state=sim["end_state"], end_after_s=sim["end_after_s"])
    wall = time.perf_counter() - wall
    log = SimLog(raw, vehicle, helm=helm)
    summary = survey_summary(mission, vehicle, helm, log, wall)
    summary["operator"] = answers
    summary["health"] = loop.health
    # What the run amounts to, against the truth: the helm's own end is not enough (a vehicle lost
    # in its navigation may believe it finished).
    trip = summary["health"]["trip"]
    all_reached = summary["waypoints_reached"] == summary["waypoints_total"]
    summary["outcome"] = (f"failed: {trip}" if trip else
                          "completed" if all_reached and summary["final_state"] == (sim["end_state"] or summary["final_state"])
                          else "incomplete")
    summary["navigation"] = navigation
    if navigation == "ekf":
        summary.update(nav_error(log))
        counts = loop.navigation_counts
        summary["nav_nis_mean"] = float(counts["nis_mean"])
        summary["nav_sensors"] = counts["sensors"]
    readings = None
    if nav_options.get("record_readings"):
        readings = loop.recorded_readings()
        readings["datum"] = loop.datum
        # The Earth's field the simulated magnetometer saw (the model's where installed, else the default).
        readings["magnetic_field"] = _core.simulation.earth_magnetic_field(*loop.datum, _core.runtime.SIMULATED_MAGNETIC_EPOCH)
    return MissionResult(mission, vehicle, helm, log, wall, summary, readings)


def _path_behaviors(helm: Any) -> list[tuple[int, Any]]:
    return [(i, b) for i, b in enumerate(helm.behaviors) if isinstance(b, PathFollowingBehavior)]


def survey_summary(mission: Mission, vehicle: Any, helm: Any, log: Any, wall_time_s: float,
                   recover_s: float = 20.0) -> dict[str, Any]:
    """The survey's figures, measured against the true simulated state.

    ``waypoints_reached`` counts the waypoints the true track came within the acceptance radius
    of; ``waypoints_reached_belief`` the ones the path behavior counted (on the navigation
    estimate): they differ when navigation is off.

    Per segment of each path-following behavior: rows where it owns yaw and the segment is active;
    "on the line" = those with along-track position in [25 % of the leg, leg − acceptance radius]
    (the turn onto the leg excluded; PathFollowingBehavior.on_line, the part the health
    watchdog's cross-track corridor judges on the estimate). cross-track error = signed horizontal distance to the leg;
    depth error = z − the leg's depth at the along-track position, on the line and only where the
    path has owned z for ``recover_s`` (a periodic surfacing above it takes z; its dive back is not
    line tracking). Thrust change = the largest per-cycle |Δ allocated force| over thrusters; "at
    switches" = the 3 s after each segment switch, "tracking" = the rows where depth is measured.

    Parameters
    ----------
    mission, vehicle, helm, log
        The run's mission, vehicle, helm and SimLog (as in :class:`MissionResult`).
    wall_time_s : float
        Wall-clock time the run took, s.
    recover_s : float
        Time the path must have owned z before depth error is measured, s.

    Returns
    -------
    dict
        The figures, keys with their units (m, s, N, counts).
    """
    raw = log.raw
    t = raw["time_s"]
    x = raw["state"]
    n = len(t)
    owner_yaw = raw["helm_owner"][:, 5]
    progress = raw["helm_progress"]
    force = raw["force_N"]
    dforce = np.zeros(n)
    if n > 1:
        dforce[1:] = np.max(np.abs(np.diff(force, axis=0)), axis=1)
    segments = []
    online_all = np.zeros(n, dtype=bool)
    switch_rows = np.zeros(n, dtype=bool)
    reached = total = missed = reached_true = 0
    cte_all, dep_all = [], []
    dt = float(np.median(np.diff(t))) if n > 1 else 0.05
    for bi, b in _path_behaviors(helm):
        pts = np.asarray(b.points)
        reached += b.waypoints_reached
        # Against the truth: a waypoint counts when the true track came within the acceptance radius.
        for w in pts[1:]:
            if n and np.min(np.hypot(x[:, 0] - w[0], x[:, 1] - w[1])) <= b.acceptance_radius_m:
                reached_true += 1
        missed += b.waypoints_missed
        total += len(pts) - 1
        mine = owner_yaw == bi
        # depth and thrust on the line also need the path to own z, and to have owned it for
        # `recover_s` (a surfacing behavior above it takes z: its dive back is not line tracking)
        owns_z = raw["helm_owner"][:, 2] == bi
        # the time z was last not the path's, at each row (time increases: a running maximum)
        last_lost = np.maximum.accumulate(np.where(owns_z, -np.inf, t))
        steady = owns_z & (t - last_lost >= recover_s)
        # the 3 s from each row where this path's segment changed (its own rows, in order)
        own = np.flatnonzero(mine)
        starts = own[1:][progress[own[1:]] != progress[own[:-1]]]
        edges = np.zeros(n + 1, dtype=np.int64)
        np.add.at(edges, starts, 1)
        np.add.at(edges, np.minimum(starts + max(int(round(3.0 / dt)), 0), n), -1)
        switch_rows |= np.cumsum(edges[:n]) > 0
        for s in range(len(pts) - 1):
            a, c = pts[s], pts[s + 1]
            rows = mine & (progress == s)
            if not np.any(rows):
                segments.append({"behavior": b.name, "segment": s, "rows": 0})
                continue
            d = c[:2] - a[:2]
            length = float(np.hypot(*d))
            alpha = np.arctan2(d[1], d[0])
            rel = x[rows, :2] - a[:2]
            along = rel[:, 0] * np.cos(alpha) + rel[:, 1] * np.sin(alpha)
            cross = -rel[:, 0] * np.sin(alpha) + rel[:, 1] * np.cos(alpha)
            frac = np.clip(along / length, 0.0, 1.0) if length > 1e-9 else np.ones_like(along)
            zref = a[2] + frac * (c[2] - a[2])
            derr = x[rows, 2] - zref
            # the behavior's own line (PathFollowingBehavior.on_line): what its corridor judges
            on = (along >= PathFollowingBehavior.line_start_fraction * length) & (along <= length - b.acceptance_radius_m)
            idx = np.flatnonzero(rows)
            on_z = on & steady[idx]
            online_all[idx[on_z]] = True
            seg = {"behavior": b.name, "segment": s, "from_ned_m": a.tolist(), "to_ned_m": c.tolist(),
                   "length_m": length, "time_s": float(np.sum(rows) * dt),
                   "cross_track_max_full_m": float(np.max(np.abs(cross)))}
            if np.any(on):
                seg.update(cross_track_rms_m=float(np.sqrt(np.mean(cross[on] ** 2))),
                           cross_track_max_m=float(np.max(np.abs(cross[on]))))
                cte_all.append(cross[on])
            if np.any(on_z):
                seg.update(depth_rms_m=float(np.sqrt(np.mean(derr[on_z] ** 2))),
                           depth_max_m=float(np.max(np.abs(derr[on_z]))))
                dep_all.append(derr[on_z])
            segments.append(seg)
    cte = np.concatenate(cte_all) if cte_all else np.zeros(0)
    dep = np.concatenate(dep_all) if dep_all else np.zeros(0)
    tracking = online_all & ~switch_rows
    servo = raw["servo_rad"]
    artic = [j for j, th in enumerate(vehicle.thrusters) if str(th.kind).endswith("articulated")]
    sim_time = float(t[-1] - t[0] + dt) if n else 0.0
    peak_switch = float(np.max(dforce[switch_rows])) if np.any(switch_rows) else 0.0
    peak_track = float(np.max(dforce[tracking])) if np.any(tracking) else 0.0
    return {
        "mission": mission.name,
        "vehicle": vehicle.name,
        "waypoints_reached": int(reached_true),
        "waypoints_reached_belief": int(reached),
        "waypoints_total": int(total),
        "waypoints_missed": int(missed),
        "cross_track_rms_m": float(np.sqrt(np.mean(cte ** 2))) if cte.size else float("nan"),
        "cross_track_max_m": float(np.max(np.abs(cte))) if cte.size else float("nan"),
        "depth_rms_m": float(np.sqrt(np.mean(dep ** 2))) if dep.size else float("nan"),
        "depth_max_m": float(np.max(np.abs(dep))) if dep.size else float("nan"),
        "segments": segments,
        "time_s": sim_time,
        "final_state": helm.state,
        "transitions": [list(h) for h in helm.history],
        "max_thrust_N": float(np.max(np.abs(raw["thrust_actual_N"]))) if n else 0.0,
        "servo_angle_range_rad": ([float(np.min(servo[:, artic])), float(np.max(servo[:, artic]))]
                                  if artic and n else None),
        "real_time_factor": sim_time / wall_time_s if wall_time_s > 0 else float("inf"),
        "thrust_change_switch_peak_N": peak_switch,
        "thrust_change_tracking_peak_N": peak_track,
        "thrust_change_ratio": peak_switch / peak_track if peak_track > 0 else float("nan"),
        "slew_limits": bool(mission.simulation["slew_limits"]),
    }


def write_summary(summary: dict[str, Any], path: str | Path) -> Path:
    path = Path(path)
    path.write_text(json.dumps(summary, indent=2) + "\n")
    return path


# ---- writing missions ---------------------------------------------------------------------------

def schedule_mission(vehicle_file: str | Path, mode: str, dofs: Sequence[str], times_s: Sequence[float],
                     values: Any, *, hold: dict[str, float] | None = None, interpolation: str = "hold",
                     initial_state: dict[str, float] | None = None, name: str = "schedule",
                     end_hold: dict[str, float] | None = None, settle_after_s: float = 5.0,
                     mission_dir: str | Path | None = None) -> dict[str, Any]:
    """A mission document (a dict, as the YAML holds it) that flies one ``setpoint_schedule`` in a
    control mode and then holds still: the manoeuvre of an identification or calibration run.

    Parameters
    ----------
    vehicle_file : str or Path
        The vehicle YAML; written relative to ``mission_dir`` (where the mission will be saved).
    mode : str
        Control mode of the vehicle that flies the schedule.
    dofs : sequence of str
        The schedule's DOFs (columns of ``values``), DOFs of ``mode``.
    times_s : sequence of float, shape (n,)
        Time of each row, s after the schedule starts (increasing, the first >= 0).
    values : array_like, shape (n, len(dofs))
        Setpoints per row (SI units, rad; pose DOFs NED / ZYX Euler, velocities FRD).
    hold : dict, optional
        Values of the mode's other DOFs (``{"z": 3.0, "pitch": 0.0}``), held throughout.
    interpolation : {'hold', 'linear'}
        Between rows: steps, or straight lines.
    initial_state : dict, optional
        Simulator start (DOF names, SI units), e.g. ``{"z": 3.0}``.
    name : str
        The mission's name.
    end_hold : dict, optional
        Setpoints after the schedule (default: the velocity DOFs to 0, the rest as ``hold``).
    settle_after_s : float
        Time held at the end before the run stops, s.
    mission_dir : str or Path, optional
        Folder the mission is written to (default: the vehicle file's).

    Returns
    -------
    dict
        The mission; :func:`write_mission` saves it and loads it back to check it.
    """
    times = [float(t) for t in times_s]
    table = np.asarray(values, dtype=float)
    if table.shape != (len(times), len(dofs)):
        raise ValueError(f"values = shape {table.shape}: expected ({len(times)}, {len(dofs)}) (one row "
                         "per time, one column per DOF)")
    if not np.all(np.isfinite(table)):
        raise ValueError("values = (not finite): expected finite setpoints")
    vehicle_file = Path(vehicle_file).resolve()
    base = Path(mission_dir).resolve() if mission_dir is not None else vehicle_file.parent
    try:
        vehicle_ref = str(vehicle_file.relative_to(base))
    except ValueError:
        import os
        vehicle_ref = os.path.relpath(vehicle_file, base)
    hold = dict(hold or {})
    after = dict(end_hold) if end_hold is not None else {
        **hold, **{d: 0.0 for d in dofs if str(_core.core.parse_dof(d)) in ("u", "v", "w", "p", "q", "r")}}
    rows = [[float(f"{x:.6g}") for x in row] for row in table]
    states = {
        "excite": {"mode": mode, "behaviors": {"schedule": {"priority": 10, "on_done": "settle"}}},
        "settle": {"mode": mode, "hold": after, "behaviors": {"settle_timer": {"priority": 1, "on_done": "finished"}}},
        "finished": {"mode": mode, "hold": after},
    }
    if hold:
        states["excite"]["hold"] = hold
    return {
        "name": name,
        "vehicle": vehicle_ref,
        "behaviors": {
            "schedule": {"type": "setpoint_schedule", "dofs": [str(d) for d in dofs],
                         "times_s": [float(f"{t:.6g}") for t in times], "values": rows,
                         "interpolation": interpolation},
            "settle_timer": {"type": "timer", "duration_s": float(settle_after_s)},
        },
        "states": states,
        "initial": "excite",
        "simulation": {"duration_s": float(f"{times[-1] + settle_after_s + 1.0:.6g}"),
                       "initial_state": dict(initial_state or {}), "end_state": "finished", "end_after_s": 0.0},
    }


def write_mission(doc: dict[str, Any], path: str | Path, comment: str = "") -> Path:
    """Writes a mission document as YAML and loads it back with the strict loader.

    Parameters
    ----------
    doc : dict
        The mission (:func:`schedule_mission`, or any document of the schema in docs/missions.md).
    path : str or Path
        The YAML file to write (replaced); the document's ``vehicle`` is relative to its folder.
    comment : str
        Lines written as a ``#`` header.

    Returns
    -------
    Path
        ``path``, after :func:`load_mission` read it back and its behaviors and helm were built
        (ConfigError naming what is wrong, behavior parameters included).
    """
    import yaml

    path = Path(path)

    class _Flow(yaml.SafeDumper):  # one row of a table per line
        pass

    def _list(dumper: yaml.SafeDumper, data: list) -> Any:
        flow = all(not isinstance(x, (list, dict)) for x in data)
        return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)

    _Flow.add_representer(list, _list)
    head = "".join(f"# {line}\n" if line else "#\n" for line in comment.splitlines())
    path.write_text(head + yaml.dump(doc, Dumper=_Flow, sort_keys=False, width=100), encoding="utf-8")
    mission = load_mission(path)
    mission.build_helm(mission.vehicle())  # the behaviors' parameters, checked by their registry
    return path
