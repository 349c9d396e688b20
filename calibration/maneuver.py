"""A calibration run for the sensors' mountings, as a mission (docs/missions.md) the simulator and the
vehicle's helm run. What each part observes (docs/sensor_calibration.md, "The calibration run"):

0. floating at rest at the surface for ``still_s`` (a control mode that holds only rates and
   speeds, at 0: the depth is left to the buoyancy, so the hull floats at its hydrostatic draft):
   the IMU's gyro and accelerometer biases (static segments) and the pressure sensor's zero
   against the draft (calibration/imu.py);
1. turns in place at the surface (surge 0, the heading stepped round ``spin_turns`` times): the
   antenna swings about the centre of gravity with no DVL velocity, so the GNSS lever arm is seen
   apart from the DVL time offset (which at speed looks like a lever arm along the track);
   Then turns in place at depth at a nose-up and a nose-down pitch (``mag_pitch_rad``): the
   magnetometer's field sweeps a cone about the vertical in a level turn, so its vertical hard
   and soft iron terms need turns at several pitch angles;
2. a box clockwise and a figure-eight (turns both ways, at the second speed) at the surface:
   yaw and scale (the DVL's displacement against the fixes), the lever arm at speed;
3. an open yo-yo at depth (east from the start, legs between ``depth_m`` and ``yoyo_top_m``, the
   speed alternating from leg to leg), surfacing at its far end: the depth sensor sees the DVL's
   vertical velocity, so the pitch, the depth scale and, from the body velocity's changes while
   pitched, the time offset; the fixes before the dive and after the surfacing tie one long
   dead-reckoned displacement (yaw and scale);
4. the return west at the surface, a last box counter-clockwise at the second speed and a second
   set of turns in place.

For ``mvp-gnc calibrate-sensors``; written by ``mvp-gnc calibration-mission``.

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


#: Heading steps of a turn in place, rad (four per turn).
SPIN_STEP_RAD = math.pi / 2


def calibration_mission(vehicle_path: PathLike, out_path: Optional[PathLike] = None, *, leg_m: float = 80.0,
                        radius_m: float = 12.0, depth_m: float = 8.0, speed_m_s: float = 0.8,
                        second_speed_m_s: float = 0.5, surface_z_m: float = 0.1, wait_s: float = 20.0,
                        still_s: float = 120.0, spin_turns: int = 24, spin_step_s: float = 15.0, yoyo_legs: int = 24,
                        yoyo_leg_m: float = 25.0, yoyo_top_m: Optional[float] = None,
                        fast_speed_m_s: float = 1.0, datum: tuple = (55.7, 12.6, 0.0),
                        mag_turns: int = 1, mag_pitch_rad: float = 0.3, mag_depth_m: float = 3.0) -> dict:
    """The calibration mission as a dict (and written to ``out_path`` as YAML when given).

    Parameters
    ----------
    vehicle_path : path
        The vehicle YAML (written relative to the mission file's folder).
    leg_m, radius_m : float
        Box leg and figure-eight loop radius, m.
    depth_m : float
        The yo-yo's deep end, m (NED z).
    speed_m_s, second_speed_m_s : float
        Surge speeds: the first box and the return at the first, the figure-eight and the last
        box at the second, m/s.
    surface_z_m : float
        Depth held at the surface (awash: the GNSS antenna above the water), m.
    wait_s : float
        Wait at the start for GNSS fixes, s (without the still segment; with it the fixes come in
        while floating).
    still_s : float
        Floating at rest at the start, s (0: none), in the vehicle's first control mode whose
        DOFs are all speeds and rates (u v w p q r), held at 0: the IMU's static segment and
        the depth zero against the floating draft (calibration/imu.py); the turns in place
        follow at once (a hover after it would join the static segment, off the draft).
    spin_turns : int
        Full turns in place at the surface, at the start and again at the end (0: none). Each
        turn (60 s at the default step) adds 300 GNSS fixes at 5 Hz, each carrying the whole
        information of a fix on the antenna's lever arm: with a 1.5 m receiver the default 24
        bring its σ to about 1.1 cm, the 3 cm goal in the worst of 20 seeds
        (docs/sensor_calibration.md).
    spin_step_s : float
        Time held at each 90° heading step of a turn in place, s.
    yoyo_legs, yoyo_leg_m : int, float
        Legs of the yo-yo (0: none; at least 1 for the dive) and the horizontal length of each,
        m; the legs alternate between ``depth_m`` and ``yoyo_top_m`` and their speed between
        ``fast_speed_m_s`` and ``second_speed_m_s``.
    yoyo_top_m : float, optional
        The yo-yo's shallow end, m (default a quarter of ``depth_m``).
    fast_speed_m_s : float
        Surge speed of the yo-yo's fast legs, m/s.
    datum : (lat_deg, lon_deg, h_m)
        The mission's datum (the simulator's GPS datum is its own: 55.7, 12.6, 0).
    mag_turns : int
        Full turns in place at depth at each of +``mag_pitch_rad`` and −``mag_pitch_rad`` (the
        magnetometer's vertical terms; 0: none).
    mag_pitch_rad, mag_depth_m : float
        The pitch held in those turns, rad (0 < it < 0.6), and their depth, m.

    Returns
    -------
    dict
        The mission document.
    """
    top = 0.25 * depth_m if yoyo_top_m is None else yoyo_top_m
    for name, v in (("leg_m", leg_m), ("radius_m", radius_m), ("depth_m", depth_m), ("speed_m_s", speed_m_s),
                    ("second_speed_m_s", second_speed_m_s), ("spin_step_s", spin_step_s),
                    ("yoyo_leg_m", yoyo_leg_m), ("yoyo_top_m", top), ("fast_speed_m_s", fast_speed_m_s)):
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"{name} = {v}: must be > 0 and finite")
    if not (0 < mag_pitch_rad < 0.6 and math.isfinite(mag_pitch_rad)):
        raise ValueError(f"mag_pitch_rad = {mag_pitch_rad}: must be in (0, 0.6) rad")
    if not (still_s >= 0 and math.isfinite(still_s)):
        raise ValueError(f"still_s = {still_s}: must be >= 0 and finite")
    if not (mag_depth_m > 0 and math.isfinite(mag_depth_m)):
        raise ValueError(f"mag_depth_m = {mag_depth_m}: must be > 0 and finite")
    for name, n, least in (("spin_turns", spin_turns, 0), ("yoyo_legs", yoyo_legs, 1), ("mag_turns", mag_turns, 0)):
        if int(n) != n or n < least:
            raise ValueError(f"{name} = {n}: must be a whole number >= {least}")
    if not top < depth_m:
        raise ValueError(f"yoyo_top_m = {top}: must be < depth_m ({depth_m})")
    vehicle = Path(vehicle_path).resolve()
    base = Path(out_path).resolve().parent if out_path is not None else Path.cwd()
    rel = os.path.relpath(vehicle, base)
    follow = {"lookahead_min_m": 3.0, "lookahead_max_m": 6.0, "acceptance_radius_m": 3.0,
              "yaw_rate_max_rad_s": 0.2, "depth_rate_max_m_s": 0.3, "pitch_assist_max_rad": 0.2,
              "timeout_s": 1200.0}
    z0 = float(surface_z_m)
    n_legs = int(yoyo_legs)
    far = float(n_legs * yoyo_leg_m)  # the yo-yo runs east from the start; the return comes back at the surface
    waypoints = {
        "surface_box": {"frame": "ned", "points": _box(leg_m, z0, True)},
        "surface_eight": {"frame": "ned", "points": _eight(radius_m, z0, (0.0, 0.0))},
    }
    behaviors: dict = {"wait_for_fixes": {"type": "timer", "duration_s": float(wait_s)},
                       "spin_step": {"type": "timer", "duration_s": float(spin_step_s)},
                       "box": {"type": "path_following", "waypoints": "surface_box",
                               "surge_speed_m_s": float(speed_m_s), **follow},
                       "eight": {"type": "path_following", "waypoints": "surface_eight",
                                 "surge_speed_m_s": float(second_speed_m_s), **follow}}
    order: list = []  # (state name, state body) in flight order

    def spin(prefix: str, turns: int = int(spin_turns), pitch: float = 0.0, z: float = z0) -> None:
        for k in range(4 * turns):
            yaw = math.remainder(SPIN_STEP_RAD * (k + 1), 2 * math.pi)
            order.append((f"{prefix}_{k}", {"mode": "flight",
                                            "hold": {"pitch": float(pitch), "u": 0.0, "z": float(z), "yaw": round(yaw, 6)},
                                            "behaviors": {"spin_step": {"priority": 1}}}))

    def follow_state(name: str, behavior: str) -> None:
        order.append((name, {"mode": "flight", "behaviors": {behavior: {"priority": 10}}}))

    if still_s > 0:  # the fixes come in meanwhile: no wait after it (a hover would join the static segment)
        mode = _still_mode(vehicle)
        behaviors["still"] = {"type": "timer", "duration_s": float(still_s)}
        del behaviors["wait_for_fixes"]
        order.append(("still", {"mode": mode.name, "hold": {str(d): 0.0 for d in mode.dofs},
                                "behaviors": {"still": {"priority": 1}}}))
    else:
        order.append(("start", {"mode": "flight", "hold": {"pitch": 0.0, "u": 0.0, "z": z0, "yaw": 0.0},
                                "behaviors": {"wait_for_fixes": {"priority": 1}}}))
    spin("spin")
    if int(mag_turns) > 0:  # pitched turns at depth for the magnetometer's vertical terms
        spin("mag_up", int(mag_turns), float(mag_pitch_rad), float(mag_depth_m))
        spin("mag_down", int(mag_turns), -float(mag_pitch_rad), float(mag_depth_m))
    follow_state("surface_box", "box")
    follow_state("figure_eight", "eight")
    # The yo-yo is open (east from the start, surfacing at its far end): the fixes before the dive
    # and after the surfacing bracket one long dead-reckoned displacement, which a closed path
    # at depth would cancel.
    for k in range(n_legs):
        z = float(depth_m if k % 2 == 0 else top) if k < n_legs - 1 else z0
        waypoints[f"yoyo_{k}"] = {"frame": "ned", "points": [[0.0, float((k + 1) * yoyo_leg_m), z]]}
        behaviors[f"yoyo_{k}"] = {"type": "path_following", "waypoints": f"yoyo_{k}", **follow,
                                  "surge_speed_m_s": float(fast_speed_m_s if k % 2 == 0 else second_speed_m_s)}
        follow_state(f"yoyo_{k}", f"yoyo_{k}")
    waypoints["surface_return"] = {"frame": "ned", "points": [[0.0, far, z0], [0.0, 0.0, z0]]}
    behaviors["return"] = {"type": "path_following", "waypoints": "surface_return",
                           "surge_speed_m_s": float(speed_m_s), **follow}
    follow_state("surface_return", "return")
    waypoints["return_box"] = {"frame": "ned", "points": _box(leg_m, z0, False)}
    behaviors["last_box"] = {"type": "path_following", "waypoints": "return_box",
                             "surge_speed_m_s": float(second_speed_m_s), **follow}
    follow_state("last_box", "last_box")
    spin("spin_end")
    behaviors["stop"] = {"type": "timer", "duration_s": 10.0}
    order.append(("finished", {"mode": "flight", "hold": {"pitch": 0.0, "u": 0.0, "z": z0},
                               "behaviors": {"stop": 1}}))
    states: dict = {}
    for (name, body), (nxt, _) in zip(order[:-1], order[1:]):
        body["behaviors"] = {b: dict(e, on_done=nxt, on_failed=nxt) for b, e in body["behaviors"].items()}
        body["transitions"] = [nxt]
        states[name] = body
    states["finished"] = order[-1][1]

    yoyo_s = sum(math.hypot(yoyo_leg_m, depth_m - top) / (fast_speed_m_s if k % 2 == 0 else second_speed_m_s)
                 for k in range(n_legs))
    expected_s = ((still_s if still_s > 0 else wait_s) + 2 * 4 * spin_turns * spin_step_s + 2 * 4 * mag_turns * spin_step_s
                  + 1.3 * (4 * leg_m / speed_m_s + 4 * math.pi * radius_m / second_speed_m_s + yoyo_s
                           + far / speed_m_s + 4 * leg_m / second_speed_m_s + 2 * depth_m / 0.3))
    doc = {
        "name": f"{vehicle.stem}_sensor_calibration",
        "vehicle": rel,
        "datum": {"lat_deg": float(datum[0]), "lon_deg": float(datum[1]), "h_m": float(datum[2])},
        "waypoints": waypoints,
        "behaviors": behaviors,
        "states": states,
        "initial": order[0][0],
        "simulation": {
            "duration_s": float(round(1.2 * expected_s + 60.0)),
            "control_rate_Hz": 20.0, "physics_rate_Hz": 500.0,
            "initial_state": {"z": z0}, "slew_limits": False,
            "end_state": "finished", "end_after_s": 5.0,
        },
    }
    if out_path is not None:
        from ..missions import write_mission
        write_mission(doc, out_path,
                      "Sensor calibration run (mvp-gnc calibration-mission): turns in place, a box and a figure-eight\n"
                      "at the surface (GNSS), an open yo-yo at depth, the return, a box and turns in place at the\n"
                      "surface; fly it with the raw sensor streams logged, then\n"
                      "  mvp-gnc calibrate-sensors RUN_DIR --vehicle VEHICLE.yaml\n"
                      "Simulated mounting errors can be added under simulation.mount_errors (docs/missions.md).")
    return doc


#: The DOFs a mode may hold at 0 to leave the vehicle at rest and its depth to the buoyancy.
_RATE_DOFS = {"u", "v", "w", "p", "q", "r"}


def _still_mode(vehicle_path: Path):
    """The vehicle's first control mode whose DOFs are all speeds and rates (held at 0: no depth
    or attitude setpoint, the hull floats at its draft); ValueError naming the modes when none."""
    from .. import load_vehicle

    v = load_vehicle(str(vehicle_path))
    for mode in v.control_modes:
        if set(map(str, mode.dofs)) <= _RATE_DOFS:
            return mode
    raise ValueError(f"vehicle {v.name}: control_modes = {', '.join(m.name for m in v.control_modes)}: expected one "
                     "whose DOFs are all speeds and rates (u v w p q r) for the still segment; add one, or still_s = 0")


def path_length_m(doc: dict) -> float:
    """Length of the path through the mission's waypoint lists in their order, each joined to the
    end of the one before (path following starts from where the vehicle is: a yo-yo leg is one
    point), m (a check of what the run covers)."""
    total = 0.0
    last = None
    for w in doc["waypoints"].values():
        p = np.asarray(w["points"], dtype=float)
        if last is not None:
            p = np.vstack([last, p])
        total += float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        last = p[-1]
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
    field = readings.pop("magnetic_field", None)
    return res, SensorStreams(readings, tuple(datum), f"simulated calibration run (seed {seed})", field)
