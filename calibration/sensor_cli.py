"""``mvp-gnc calibrate-sensors`` and ``mvp-gnc calibration-mission``: sensor mountings from raw
sensor streams into the vehicle file (calibration/sensors.py), and the run that observes them
(calibration/maneuver.py)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _calibrate(args: argparse.Namespace) -> int:
    from ..analysis.logs import LogError, read_sensor_streams
    from .sensors import CalibrationInputError, calibrate_sensors, plot_report, write_vehicle

    only = tuple(x.strip() for x in args.only.split(",") if x.strip())
    only = tuple("gnss" if x in ("gps", "usbl") else x for x in only)
    try:
        streams = read_sensor_streams(args.logs)
        res = calibrate_sensors(streams, args.vehicle, only, surface_height_m=args.surface_height,
                                loss=args.loss, min_fixes=args.min_fixes, declination_rad=args.declination,
                                year=args.year, earth_rate=not args.no_earth_rate,
                                surface_draft_m=args.surface_draft, surface_draft_std_m=args.surface_draft_std)
    except (LogError, CalibrationInputError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(res.to_json(), indent=2, default=float))
    else:
        print(res.summary_text())
    files = []
    if args.report:
        out = Path(args.report)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").write_text(json.dumps(res.to_json(), indent=2, default=float) + "\n")
        (out / "summary.txt").write_text(res.summary_text() + "\n")
        files += [out / "summary.json", out / "summary.txt"]
        if not args.no_plots:
            files += plot_report(res, out)
    if not args.dry_run:
        target = args.out or args.vehicle
        written = write_vehicle(res, args.vehicle, out=args.out, logs=args.logs)
        if written:
            files.append(Path(target))
            if not args.json:
                mounts = [n for n, u in written.items() if "position_m" in u]
                readings = [f"{n} ({', '.join(u['calibration'])})" for n, u in written.items() if "calibration" in u]
                what = ([f"the mounts of {', '.join(mounts)}"] if mounts else []) + (
                    [f"the calibration of {', '.join(readings)}"] if readings else [])
                print("wrote " + " and ".join(what) + f" into {target}")
        elif not args.json:
            print(f"nothing observed well enough to write: {target} left as it is")
    if files and not args.json:
        print("  files: " + ", ".join(map(str, files)))
    return 0


#: calibration-mission's options: argparse name -> calibration_mission keyword (defaults live there).
_MISSION_OPTIONS = {"still": "still_s", "leg": "leg_m", "radius": "radius_m", "depth": "depth_m", "speed": "speed_m_s",
                    "second_speed": "second_speed_m_s", "spin_turns": "spin_turns", "yoyo_legs": "yoyo_legs",
                    "mag_turns": "mag_turns", "mag_pitch": "mag_pitch_rad"}


def _mission_defaults() -> dict:
    import inspect

    from .maneuver import calibration_mission

    params = inspect.signature(calibration_mission).parameters
    return {k: params[k].default for k in _MISSION_OPTIONS.values()}


def _mission(args: argparse.Namespace) -> int:
    from .maneuver import calibration_mission, path_length_m

    given = {k: getattr(args, a) for a, k in _MISSION_OPTIONS.items() if getattr(args, a) is not None}
    doc = calibration_mission(args.vehicle, args.out, **given)
    o = {k: given.get(k, v) for k, v in _mission_defaults().items()}
    print(f"wrote {args.out}: {path_length_m(doc):.0f} m of path ({o['still_s']:g} s floating at rest, "
          f"{o['spin_turns']} turns in place, "
          f"{o['mag_turns']} at each of +/-{o['mag_pitch_rad']:g} rad pitch at depth, box "
          f"{o['leg_m']:g} m, figure-eight radius {o['radius_m']:g} m, {o['yoyo_legs']} yo-yo legs down to "
          f"{o['depth_m']:g} m, the return, a box, {o['spin_turns']} turns in place), up to "
          f"{doc['simulation']['duration_s']:.0f} s; run it with mvp-gnc sim {args.out} --out RUN --sensors, then "
          f"mvp-gnc calibrate-sensors RUN --vehicle {args.vehicle}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Adds ``calibrate-sensors`` and ``calibration-mission``."""
    from .sensors import DEFAULT_GROUPS

    p = subparsers.add_parser(
        "calibrate-sensors",
        help="DVL mounting, scale and time offset, GNSS lever arm, depth zero, magnetometer iron and mount from logs",
        description="Batch calibration (Ceres) of the DVL's mounting rotation (SO(3)), scale factor, lever arm and "
        "time offset, the GNSS antenna's (USBL transponder's) lever arm and the pressure sensor's zero offset and "
        "scale, and (--only mag) the magnetometer's hard and soft iron (a positive-definite ellipsoid fit), its "
        "mount rotation and heading correction, from raw sensor streams (mvp-gnc sim --sensors; docs/log_format.md) against the GNSS/USBL fixes "
        "and the AHRS attitude. Prints a summary first, estimates with 1-sigma, residuals before/after and an "
        "observability report; writes the observed mounts into the vehicle file in place (or --out) with a comment "
        "saying where they came from. docs/sensor_calibration.md.")
    p.add_argument("logs", nargs="+", help="run directories with sensor_<stream>.csv (or those files)")
    p.add_argument("--vehicle", required=True, help="the vehicle YAML the logs were recorded with")
    p.add_argument("--only", default=",".join(DEFAULT_GROUPS),
                   help="parameter groups: dvl, gnss, depth, imu (the default), mag (the magnetometer: add it, e.g. "
                   "dvl,gnss,depth,mag, or alone), dvl-lever-arm, vertical")
    p.add_argument("--out", help="write the updated vehicle YAML here (default: in place)")
    p.add_argument("--report", metavar="DIR", help="write summary.json, summary.txt, tracks.png, residuals.png here")
    p.add_argument("--dry-run", action="store_true", help="do not write the vehicle file")
    p.add_argument("--no-plots", action="store_true", help="no figures in the report")
    p.add_argument("--surface-height", type=float, default=None,
                   help="sea surface height above the WGS84 ellipsoid, m (for the depth zero when the log has no datum)")
    p.add_argument("--loss", default="huber", choices=["none", "huber", "cauchy", "soft_l1"], help="robust loss (huber)")
    p.add_argument("--min-fixes", type=int, default=20, help="fewest fixes while the DVL has bottom lock (20)")
    p.add_argument("--declination", type=float, default=None,
                   help="magnetic declination, rad, east of true north + (mag: overrides GeographicLib's model; "
                   "needed when its data is not installed and the log does not state its field)")
    p.add_argument("--year", type=float, default=None, help="decimal year for the magnetic model (default: now)")
    p.add_argument("--no-earth-rate", action="store_true",
                   help="imu: do not remove the Earth's rate from the gyro bias (a log of mvp-gnc sim: the simulator "
                   "neglects the Earth's rotation)")
    p.add_argument("--surface-draft", type=float, default=None,
                   help="depth: the pressure port's depth floating at rest, m, measured on the hull (default: the "
                   "vehicle model's hydrostatic draft); the depth zero is read over the first static segment")
    p.add_argument("--surface-draft-std", type=float, default=None,
                   help="1-sigma of the draft, m (0.005 given, 0.01 from the model)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=_calibrate)

    q = subparsers.add_parser(
        "calibration-mission", help="write a sensor calibration run (turns in place, boxes, figure-eight, yo-yo)",
        description="Write a mission (docs/missions.md) that observes the sensors' mountings: turns in place, a box "
        "and a figure-eight at the surface (GNSS), an open yo-yo at depth at alternating speeds, the return and a "
        "box at the surface, turns in place (docs/sensor_calibration.md).")
    q.add_argument("vehicle", help="vehicle YAML")
    q.add_argument("--out", required=True, help="mission YAML to write")
    d = _mission_defaults()
    for flag, key, unit, what in (("--still", "still_s", "s", "floating at rest at the start (IMU biases, depth zero)"),
                                  ("--leg", "leg_m", "m", "box leg"), ("--radius", "radius_m", "m", "figure-eight loop radius"),
                                  ("--depth", "depth_m", "m", "deep end of the yo-yo"),
                                  ("--speed", "speed_m_s", "m/s", "surge speed of the first box and the return"),
                                  ("--second-speed", "second_speed_m_s", "m/s",
                                   "surge speed of the figure-eight, the last box and the yo-yo's slow legs"),
                                  ("--spin-turns", "spin_turns", "", "turns in place at the start and again at the end"),
                                  ("--yoyo-legs", "yoyo_legs", "", "legs of the yo-yo at depth"),
                                  ("--mag-turns", "mag_turns", "",
                                   "turns in place at depth at each of +/- the magnetometer pitch"),
                                  ("--mag-pitch", "mag_pitch_rad", "rad",
                                   "pitch of the magnetometer's turns (its vertical iron terms)")):
        q.add_argument(flag, type=type(d[key]), default=None, help=f"{what}{', ' + unit if unit else ''} ({d[key]:g})")
    q.set_defaults(func=_mission)
