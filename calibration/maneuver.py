"""A calibration run for the sensors' mountings, as a mission (docs/missions.md) the simulator and the
vehicle's helm run: at the surface (GNSS fixes) a box clockwise and a figure-eight (turns both ways,
at a second speed: speed changes and turns observe the DVL time offset and lever arms), a dive along
three sides of a box at depth (dives and climbs observe the DVL pitch and the depth scale; the fixes
before and after it tie a long dead-reckoned stretch: the path at depth is open), and a last box at
the surface, counter-clockwise at the second speed. For
``mvp-gnc calibrate-sensors``; written by ``mvp-gnc calibration-mission``.

Frames: waypoints in local NED metres about the mission's datum (x north, y east, z down).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Optional, Union

import numpy as np

PathLike = Union[str, Path]


def _box(leg_m: float, z: float, clockwise: bool, origin: tuple = (0.0, 0.0)) -> list:
    pts = [(0.0, 0.0), (leg_m, 0.0), (leg_m, leg_m), (0.0, leg_m), (0.0, 0.0)]
    if not clockwise:  # seen from above (north up, east right) clockwise is north, then east
        pts = [(0.0, 0.0), (0.0, leg_m), (leg_m, leg_m), (leg_m, 0.0), (0.0, 0.0)]
    return [[float(origin[0] + x), float(origin[1] + y), float(z)] for x, y in pts]


def _eight(radius_m: float, z: float, centre: tuple, points_per_loop: int = 12) -> list:
    """Two circles through ``centre``: east of it clockwise, then west of it counter-clockwise."""
    cx, cy = centre
    out = []
    for sign in (1.0, -1.0):
        for k in range(0 if sign > 0 else 1, points_per_loop + 1):  # the join point once
            a = 2 * math.pi * k / points_per_loop
            # circle centred at (cx, cy + sign R), from the centre point heading north both times
            x = cx + radius_m * math.sin(a)
            y = cy + sign * radius_m * (1.0 - math.cos(a))
            out.append([round(float(x), 3), round(float(y), 3), float(z)])
    return out


def calibration_mission(vehicle_path: PathLike, out_path: Optional[PathLike] = None, *, leg_m: float = 60.0,
                        radius_m: float = 12.0, depth_m: float = 5.0, speed_m_s: float = 0.8,
                        second_speed_m_s: float = 0.5, surface_z_m: float = 0.1, wait_s: float = 20.0,
                        datum: tuple = (55.7, 12.6, 0.0)) -> dict:
    """The calibration mission as a dict (and written to ``out_path`` as YAML when given).

    Parameters
    ----------
    vehicle_path : path
        The vehicle YAML (written relative to the mission file's folder).
    leg_m, radius_m : float
        Box leg and figure-eight loop radius, m.
    depth_m : float
        Depth of the box at depth, m (NED z of the path).
    speed_m_s, second_speed_m_s : float
        Surge speeds: the boxes at the first, the figure-eight at the second, m/s.
    surface_z_m : float
        Depth held at the surface (awash: the GNSS antenna above the water), m.
    wait_s : float
        Wait at the start for GNSS fixes, s.
    datum : (lat_deg, lon_deg, h_m)
        The mission's datum (the simulator's GPS datum is its own: 55.7, 12.6, 0).

    Returns
    -------
    dict
        The mission document.
    """
    for name, v in (("leg_m", leg_m), ("radius_m", radius_m), ("depth_m", depth_m), ("speed_m_s", speed_m_s),
                    ("second_speed_m_s", second_speed_m_s)):
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"{name} = {v}: must be > 0 and finite")
    vehicle = Path(vehicle_path).resolve()
    base = Path(out_path).resolve().parent if out_path is not None else Path.cwd()
    rel = os.path.relpath(vehicle, base)
    follow = {"lookahead_min_m": 3.0, "lookahead_max_m": 6.0, "acceptance_radius_m": 3.0,
              "yaw_rate_max_rad_s": 0.2, "depth_rate_max_m_s": 0.3, "pitch_assist_max_rad": 0.2,
              "timeout_s": 1200.0}
    legs = 4 * leg_m
    eight_len = 4 * math.pi * radius_m
    dive_len = 3.5 * leg_m
    doc = {
        "name": f"{vehicle.stem}_sensor_calibration",
        "vehicle": rel,
        "datum": {"lat_deg": float(datum[0]), "lon_deg": float(datum[1]), "h_m": float(datum[2])},
        "waypoints": {
            "surface_box": {"frame": "ned", "points": _box(leg_m, surface_z_m, True)},
            "surface_eight": {"frame": "ned", "points": _eight(radius_m, surface_z_m, (0.0, 0.0))},
            # Open at depth (from the start to 1.5 legs east): the fixes before and after the dive
            # bracket a long dead-reckoned displacement, which a closed box would cancel.
            "depth_box": {"frame": "ned", "points": [[0.0, 0.0, float(depth_m)], [float(leg_m), 0.0, float(depth_m)],
                                                     [float(leg_m), 1.5 * leg_m, float(depth_m)],
                                                     [0.0, 1.5 * leg_m, float(depth_m)]]},
            "return_box": {"frame": "ned", "points": _box(leg_m, surface_z_m, False, (0.0, 1.5 * leg_m))},
        },
        "behaviors": {
            "wait_for_fixes": {"type": "timer", "duration_s": float(wait_s)},
            "box": {"type": "path_following", "waypoints": "surface_box", "surge_speed_m_s": float(speed_m_s), **follow},
            "eight": {"type": "path_following", "waypoints": "surface_eight",
                      "surge_speed_m_s": float(second_speed_m_s), **follow},
            "dive_box": {"type": "path_following", "waypoints": "depth_box", "surge_speed_m_s": float(speed_m_s), **follow},
            "last_box": {"type": "path_following", "waypoints": "return_box",
                         "surge_speed_m_s": float(second_speed_m_s), **follow},
            "stop": {"type": "timer", "duration_s": 10.0},
        },
        "states": {
            "start": {"mode": "flight", "hold": {"pitch": 0.0, "u": 0.0, "z": float(surface_z_m), "yaw": 0.0},
                      "behaviors": {"wait_for_fixes": {"priority": 1, "on_done": "surface_box"}},
                      "transitions": ["surface_box"]},
            "surface_box": {"mode": "flight", "behaviors": {"box": {"priority": 10, "on_done": "figure_eight",
                                                                    "on_failed": "figure_eight"}},
                            "transitions": ["figure_eight"]},
            "figure_eight": {"mode": "flight", "behaviors": {"eight": {"priority": 10, "on_done": "depth_box",
                                                                       "on_failed": "depth_box"}},
                             "transitions": ["depth_box"]},
            "depth_box": {"mode": "flight", "behaviors": {"dive_box": {"priority": 10, "on_done": "last_box",
                                                                       "on_failed": "last_box"}},
                          "transitions": ["last_box"]},
            "last_box": {"mode": "flight", "behaviors": {"last_box": {"priority": 10, "on_done": "finished",
                                                                      "on_failed": "finished"}},
                         "transitions": ["finished"]},
            "finished": {"mode": "flight", "hold": {"pitch": 0.0, "u": 0.0, "z": float(surface_z_m)},
                         "behaviors": {"stop": 1}},
        },
        "initial": "start",
        "simulation": {
            "duration_s": float(round(wait_s + 1.6 * (legs / speed_m_s + eight_len / second_speed_m_s
                                                       + dive_len / speed_m_s + legs / second_speed_m_s
                                                       + 2 * depth_m / 0.3) + 60.0)),
            "control_rate_Hz": 20.0, "physics_rate_Hz": 500.0,
            "initial_state": {"z": float(surface_z_m)}, "slew_limits": False,
            "end_state": "finished", "end_after_s": 5.0,
        },
    }
    if out_path is not None:
        from ..missions import write_mission
        write_mission(doc, out_path,
                      "Sensor calibration run (mvp-gnc calibration-mission): boxes and a figure-eight at the surface\n"
                      "(GNSS), a box at depth; fly it with the raw sensor streams logged, then\n"
                      "  mvp-gnc calibrate-sensors RUN_DIR --vehicle VEHICLE.yaml\n"
                      "Simulated mounting errors can be added under simulation.mount_errors (docs/missions.md).")
    return doc


def path_length_m(doc: dict) -> float:
    """Total length of the mission's waypoint lists, m (a check of what the run covers)."""
    total = 0.0
    for w in doc["waypoints"].values():
        p = np.asarray(w["points"], dtype=float)
        total += float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
    return total


def simulate_calibration_run(vehicle_path: PathLike, mount_errors: object = None, seed: int = 0,
                             work_dir: Optional[PathLike] = None, sensor_constant_errors: bool = False,
                             **mission_options: float) -> tuple:
    """Flies :func:`calibration_mission` in the simulator (navigation on, the vehicle's simulated
    sensors with ``mount_errors``: a ``mvp_gnc.MountErrors``) and returns ``(MissionResult,
    SensorStreams)``: the run and its raw sensor streams. sensor_constant_errors=False zeroes the
    presets' per-run constant errors (DVL scale, AHRS heading bias, depth bias) so that the injected
    errors are the only constant ones (an AHRS heading bias turns the DVL's track exactly as a DVL
    yaw error does: the calibration finds the DVL's yaw relative to the attitude source)."""
    import tempfile

    from .. import MountErrors, missions
    from ..analysis.logs import SensorStreams

    tmp = Path(work_dir) if work_dir is not None else Path(tempfile.mkdtemp(prefix="mvp-cal-"))
    tmp.mkdir(parents=True, exist_ok=True)
    path = tmp / "calibration_mission.yaml"
    calibration_mission(vehicle_path, path, **mission_options)
    res = missions.run_mission(path, nav_seed=int(seed), record_readings=True,
                               sensor_constant_errors=sensor_constant_errors,
                               mount_errors=mount_errors if mount_errors is not None else MountErrors())
    readings = dict(res.readings)
    datum = readings.pop("datum")
    return res, SensorStreams(readings, tuple(datum), f"simulated calibration run (seed {seed})")
