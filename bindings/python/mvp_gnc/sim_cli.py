"""``mvp-gnc sim``: a mission run in the closed loop with the helm (``mvp_gnc.missions.run_mission``),
its summary, log and figures; ``--fault`` parsing."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from . import _core
from .cli import file_text, log_outputs, write_outputs
from .describe import figure, verdict


def _sim(args: argparse.Namespace) -> int:
    from . import missions

    operator = []
    for item in args.operator:
        t, sep, state = item.partition(":")
        try:
            operator.append((float(t), state))
        except ValueError:
            sep = ""
        if not sep or not state:
            raise ValueError(f"--operator = {item}: expected TIME_S:STATE")
    faults = None
    if args.fault:
        faults = parse_faults(args.fault, missions.load_mission(args.mission).simulation["faults"])
    nav_options = {}
    if args.imu_preset:
        nav_options["imu_preset"] = args.imu_preset
    if args.dvl_preset:
        nav_options["dvl_preset"] = args.dvl_preset
    if args.sensors:
        if args.nav != "ekf":
            raise ValueError("--sensors = on: the raw sensor streams need --nav ekf (the simulated sensors)")
        nav_options["record_readings"] = True
    if not args.json:
        print(f"simulating {args.mission} (navigation: {args.nav}) ...", file=sys.stderr, flush=True)
    res = missions.run_mission(args.mission, duration_s=args.duration, operator=operator,
                               navigation=args.nav, nav_seed=args.nav_seed, faults=faults,
                               **nav_options)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    s = res.summary
    if not args.json:
        print(mission_summary_text(s))
    steps = log_outputs(res.log, args.csv)
    steps.append(("summary.json", lambda p: missions.write_summary(s, p)))
    if args.sensors:
        from .analysis.logs import write_sensor_streams
        steps.append(("sensor_*.csv", lambda p: write_sensor_streams(res.readings, out, res.readings["datum"],
                                                                            res.readings.get("magnetic_field"))))
    if args.plots:
        from .analysis.plots import plot_mission
        steps.append(("path3d.png, actuators.png, states.png", lambda p: plot_mission(res, out)))
    files = write_outputs(out, steps, progress=not args.json)
    if args.json:
        print(json.dumps({**s, "files": [str(f) for f in files]}, indent=2, default=str))
        return 0
    print("  wrote " + ", ".join(file_text(f) for f in files))
    print("details:")
    for key in ("mission", "vehicle", "waypoints_reached", "waypoints_reached_belief", "waypoints_total", "cross_track_rms_m",
                "cross_track_max_m", "depth_rms_m", "time_s", "max_thrust_N", "servo_angle_range_rad",
                "real_time_factor", "thrust_change_switch_peak_N", "thrust_change_tracking_peak_N",
                "final_state", "navigation", "nav_horizontal_rms_m", "nav_horizontal_final_m",
                "nav_depth_rms_m", "nav_heading_rms_deg", "nav_position_nees_mean", "nav_nis_mean",
                "nav_updates_rejected"):
        if key in s:
            v = s[key]
            text = (figure(v, digits=4) if isinstance(v, float) else
                    "[" + ", ".join(figure(x, digits=4) for x in v) + "]" if isinstance(v, list)
                    else str(v))
            print(f"{key:>30}: {text}")
    for seg in s["segments"]:
        if "cross_track_rms_m" in seg:
            depth = figure(seg["depth_rms_m"], "m") if "depth_rms_m" in seg else "n/a (z not the path's)"
            print(f"  segment {seg['segment']}: length {figure(seg['length_m'], 'm')}, cross-track rms "
                  f"{figure(seg['cross_track_rms_m'], 'm')} (max {figure(seg['cross_track_max_m'], 'm')}),"
                  f" depth rms {depth}")
    for a in s["operator"]:
        print(f"  operator at {a['time_s']:g} s -> {a['state']}: " +
              ("accepted" if a["accepted"] else f"refused ({a['reason']})"))
    return 0


_SENSOR_TYPES = ("imu", "dvl", "depth", "gps", "ahrs", "usbl")


def parse_faults(specs: list[str], base: "_core.guidance.MissionFaults") -> "_core.guidance.MissionFaults":
    """``--fault`` values added to the mission's own faults: ``TARGET@FROM[-TO][+OFFSET]`` where
    TARGET is a thruster's name, a sensor type (imu, dvl, depth, gps, ahrs, usbl) or
    ``motor_link`` (the motor controller's link carries nothing), FROM and TO are s from the start
    (TO omitted: until the end), and OFFSET (sensors only) makes it a corruption instead of an
    outage: ``depth@200-260+0.5``, ``dvl@100+0.1,0,0``, ``motor_link@120-125``."""
    thrusters, sensors, links = list(base.thrusters), list(base.sensors), list(base.motor_link)
    for spec in specs:
        target, at, window = spec.partition("@")
        window, plus, offset = window.partition("+")
        start, dash, end = window.partition("-")
        try:
            t0 = float(start)
            t1 = float(end) if dash else float("inf")
            off = [float(v) for v in offset.split(",")] if plus else None
        except ValueError:
            at = ""
        if not at or not target:
            raise ValueError(f"--fault = {spec}: expected TARGET@FROM[-TO][+OFFSET] (e.g. sway_bow@100, "
                             "dvl@100-160, depth@200-260+0.5)")
        if target == "motor_link" and off is None:
            links.append(_core.guidance.MotorLinkFault(from_s=t0, to_s=t1))
        elif target in _SENSOR_TYPES:
            value = None if off is None else (off[0] if len(off) == 1 else off)
            sensors.append(_core.guidance.SensorFault(target, from_s=t0, to_s=t1, offset=value))
        elif off is not None:
            raise ValueError(f"--fault = {spec}: an offset applies to a sensor ({', '.join(_SENSOR_TYPES)}), "
                             f"not to {'the motor link' if target == 'motor_link' else 'thruster ' + target}")
        else:
            thrusters.append(_core.guidance.ThrusterFault(target, from_s=t0, to_s=t1))
    return _core.guidance.MissionFaults(thrusters=thrusters, sensors=sensors, motor_link=links)


def mission_summary_text(s: dict) -> str:
    """The human summary of ``mvp-gnc sim``: what was reached, the tracking figures with units, and
    a verdict (every waypoint reached, and the helm in its end state)."""
    reached, total = s["waypoints_reached"], s["waypoints_total"]
    lines = [f"mission {s['mission']} ({s['vehicle']}): {reached}/{total} waypoints reached, "
             f"final state {s['final_state']} at {figure(s['time_s'], 's')}"]
    lines.append(f"  cross-track rms {figure(s['cross_track_rms_m'], 'm')} (max "
                 f"{figure(s['cross_track_max_m'], 'm')}), depth rms {figure(s['depth_rms_m'], 'm')}, "
                 f"max thrust {figure(s['max_thrust_N'], 'N')}, "
                 f"{figure(s['real_time_factor'], digits=2)}x real time")
    health = s.get("health") or {}
    for f in health.get("thruster_failures", []):
        why = f" ({f['evidence']})" if f.get("evidence") and f["how"] != "reported" else ""
        lines.append(f"  thruster {f['thruster']} failed ({f['how']} at {figure(f['time_s'], 's')}){why}")
    if health.get("trip"):
        lines.append(f"  health watchdog: {health['trip']} at {figure(health['trip_time_s'], 's')} "
                     f"-> fail state")
    if s.get("waypoints_reached_belief", reached) != reached:
        lines.append(f"  the vehicle believed {s['waypoints_reached_belief']}/{total} reached "
                     "(on its navigation estimate)")
    if "nav_horizontal_rms_m" in s:
        lines.append(f"  navigation (EKF vs truth): horizontal rms {figure(s['nav_horizontal_rms_m'], 'm')}"
                     f" (final {figure(s['nav_horizontal_final_m'], 'm')}), depth rms "
                     f"{figure(s['nav_depth_rms_m'], 'm')}, heading rms "
                     f"{figure(s['nav_heading_rms_deg'], 'deg')}")
    ok = reached == total and not health.get("trip")
    bad = (f"{total - reached} waypoint(s) NOT reached" if reached != total else
           f"ended in the fail state ({health['trip']})")
    lines.append("  " + verdict(ok, "every waypoint reached", bad,
                                "run longer (--duration) or look at states.png and path3d.png (--plots): a "
                                "behavior that timed out, or a mode that cannot hold the path"))
    return "\n".join(lines)


def register(sub: argparse._SubParsersAction) -> None:
    """The ``mvp-gnc sim`` subcommand."""
    p = sub.add_parser("sim", help="simulate a mission (helm + closed loop)",
                       description="Run a mission YAML (docs/missions.md): the helm drives the "
                       "controller, allocator and 6-DOF simulator. Writes log.parquet "
                       "(docs/log_format.md, with helm columns; log.csv too with --csv, or instead "
                       "when pyarrow is not installed), summary.json (waypoints_reached, "
                       "cross_track_rms_m / cross_track_max_m per segment, depth_rms_m, time_s, "
                       "max_thrust_N, servo_angle_range_rad, real_time_factor, thrust change peaks at "
                       "segment switches vs line tracking; with --nav ekf also the navigation error "
                       "against the true state: nav_horizontal_rms_m, nav_horizontal_final_m, "
                       "nav_depth_rms_m, nav_heading_rms_deg, nav_position_nees_mean, nav_nis_mean) "
                       "and, with --plots, path3d.png, actuators.png, states.png. Prints a summary "
                       "with a verdict first, then the details.")
    p.add_argument("mission", help="mission YAML file")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--duration", type=float, default=None, help="simulated seconds (default: the mission's)")
    p.add_argument("--csv", action="store_true",
                   help="also write the log as log.csv (default: log.parquet only)")
    p.add_argument("--plots", action=argparse.BooleanOptionalAction, default=False,
                   help="draw path3d.png, actuators.png, states.png (default: no figures; they "
                   "take longer than the run)")
    p.add_argument("--operator", action="append", default=[], metavar="TIME_S:STATE",
                   help="operator transition request at that time (repeatable); refusals are "
                   "printed with their reason and listed in summary.json")
    p.add_argument("--nav", choices=("ekf", "truth"), default="ekf",
                   help="what the helm and controller act on: the EKF's estimate from the vehicle's "
                   "simulated sensors (default) or the true state")
    p.add_argument("--nav-seed", type=int, default=0, help="seed of the sensors' noise (default 0)")
    p.add_argument("--imu-preset", choices=("mems", "tactical"), default=None,
                   help="override the vehicle's IMU preset")
    p.add_argument("--dvl-preset", choices=("a50", "dvl_0p2"), default=None,
                   help="override the vehicle's DVL preset")
    p.add_argument("--fault", action="append", default=[], metavar="TARGET@FROM[-TO][+OFFSET]",
                   help="inject a fault besides the mission's simulation.faults (repeatable): a thruster "
                   "by name gives no thrust (sway_bow@100), a sensor type drops out (dvl@100-160) or, with "
                   "+OFFSET, is corrupted (depth@200-260+0.5), motor_link loses the motor controller's link "
                   "(motor_link@120-125; docs/missions.md)")
    p.add_argument("--sensors", action="store_true",
                   help="also write the raw sensor streams (sensor_imu.csv, sensor_dvl.csv, ..., "
                   "sensors.json; docs/log_format.md): the input of mvp-gnc calibrate-sensors")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_sim)
