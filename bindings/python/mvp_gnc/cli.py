"""The ``mvp-gnc`` command line. Each subcommand lives with the module that owns its concern and
registers itself here with ``register(subparsers)``."""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path
from typing import Callable, Sequence

from . import __version__, _core
from ._core import ConfigError, load_vehicle
from .describe import figure, format_vehicle, vehicle_headline, vehicle_summary, verdict


def _check(args: argparse.Namespace) -> int:
    try:
        vehicle = load_vehicle(args.vehicle)
    except ConfigError as err:
        issues = getattr(err, "issues", None) or [str(err)]
        print(f"{args.vehicle}: {len(issues)} error(s)", file=sys.stderr)
        for issue in issues:
            print(f"  {issue}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(vehicle_summary(vehicle), indent=2))
    else:
        print(vehicle_headline(vehicle, args.vehicle))
        print(format_vehicle(vehicle))
    return 0


def _register_check(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("check", help="validate a vehicle YAML and describe it",
                       description="Validate a vehicle file strictly and print a summary: "
                       "thrusters and their poses in the body frame (FRD about the CG), limits, "
                       "the force range each thrust curve can give, control modes and warnings. "
                       "Exits 1 listing every error when the file is invalid.")
    p.add_argument("vehicle", help="vehicle YAML file")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_check)


_STEP_UNITS = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad",
               "u": "m/s", "v": "m/s", "w": "m/s", "p": "rad/s", "q": "rad/s", "r": "rad/s"}


def step_summary_text(summary: dict, duration_s: float) -> str:
    """The human summary of ``mvp-gnc step``: the step, its figures with units and bands, a verdict."""
    unit = _STEP_UNITS[summary["dof"]]
    step = summary["target"] - summary["initial"]
    head = (f"step response of {summary['vehicle']}, {summary['mode']} mode: {summary['dof']} "
            f"{figure(summary['initial'], unit)} -> {figure(summary['target'], unit)} at "
            f"{figure(summary['step_time_s'], 's')}")
    figs = (f"  rise time {figure(summary['rise_time_s'], 's')} (10-90 %), overshoot "
            f"{figure(summary['overshoot_percent'], '%', 2)}, settling time "
            f"{figure(summary['settling_time_s'], 's')} (2 % band: +-{figure(0.02 * abs(step), unit)}),"
            f" steady-state error {figure(summary['steady_state_error'], unit, 2)}, max thrust "
            f"{figure(summary['max_thrust_N'], 'N')}")
    settled = summary["settling_time_s"] == summary["settling_time_s"]  # not NaN
    hint = (f"run longer (--duration, now {duration_s:g} s) or look at step.png: a thruster held at "
            "its limit, or gains too low for this step")
    return "\n".join([head, figs, "  " + verdict(settled, f"settled within the {duration_s:g} s run",
                                                  "did NOT settle in the 2 % band", hint)])


def _step(args: argparse.Namespace) -> int:
    from . import sim
    from .plots import plot_response

    vehicle = load_vehicle(args.vehicle)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    current = [float(c) for c in args.current.split(",")] if args.current else [0.0, 0.0, 0.0]
    res = sim.step_response(vehicle, mode=args.mode, dof=args.dof, step=args.step,
                            duration_s=args.duration, control_rate_Hz=args.control_rate,
                            physics_rate_Hz=args.physics_rate, current_ned_m_s=current)
    mode_dofs = vehicle.mode(args.mode).dofs
    summary = {"vehicle": vehicle.name, "mode": args.mode, "dof": res.dof, "initial": res.initial,
               "target": res.target, "step_time_s": res.step_time_s, **res.metrics}
    if not args.json:
        print(step_summary_text(summary, args.duration))
    title = (f"{vehicle.name}: {args.mode} mode, {res.dof} step "
             f"{figure(args.step, _STEP_UNITS[res.dof])}")
    files = write_outputs(out, [
        ("log.csv", lambda p: res.log.to_csv(p)),
        ("log.parquet", lambda p: res.log.to_parquet(p)),
        ("step.png", lambda p: plot_response(res.log, mode_dofs, p, title=title)),
        ("summary.json", lambda p: p.write_text(json.dumps(summary, indent=2) + "\n")),
    ], progress=not args.json)
    if args.json:
        print(json.dumps({**summary, "files": [str(f) for f in files]}, indent=2))
        return 0
    print("  wrote " + ", ".join(_file_text(f) for f in files))
    print("details:")
    for k, v in summary.items():
        print(f"{k:>20}: {figure(v, digits=4) if isinstance(v, float) else v}")
    return 0


def _file_text(path: Path) -> str:
    size = path.stat().st_size
    return f"{path} ({figure(size / 1e6, 'MB')})" if size >= 1e5 else f"{path}"


def write_outputs(out: Path, steps: list, progress: bool = True) -> list[Path]:
    """Runs ``(name, write(path))`` for each output file under ``out``, with a tqdm line on stderr
    naming the file being written (the CSV of a long run takes seconds); returns the files written
    (a writer that returns None, e.g. Parquet without pyarrow, wrote nothing)."""
    from tqdm import tqdm

    files = []
    with tqdm(steps, desc="writing", unit="file", disable=not progress, leave=False,
              file=sys.stderr) as bar:
        for name, write in bar:
            bar.set_postfix_str(str(out / name))
            result = write(out / name)
            if isinstance(result, list):
                files += [Path(r) for r in result]
            elif result is not None and (out / name).exists():
                files.append(out / name)
    return files


def _register_step(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("step", help="closed-loop step response in simulation",
                       description="Simulate a step on one DOF in a control mode (controller, "
                       "allocator, thrust curves and the 6-DOF simulator) and write log.csv (and "
                       "log.parquet), step.png and summary.json (rise_time_s 10-90 %, "
                       "overshoot_percent, settling_time_s 2 % band, steady_state_error, "
                       "max_thrust_N). Prints a summary with a verdict first, then the details. "
                       "VALUE in SI units: m, rad, m/s.")
    p.add_argument("vehicle", help="vehicle YAML file")
    p.add_argument("--mode", required=True, help="control mode of the vehicle")
    p.add_argument("--dof", required=True, help="DOF to step (canonical name or alias)")
    p.add_argument("--step", required=True, type=float, metavar="VALUE", help="step size (SI, rad)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--duration", type=float, default=60.0, help="simulated seconds (default 60)")
    p.add_argument("--control-rate", type=float, default=_core.DEFAULT_CONTROL_RATE_HZ,
                   help="control rate, Hz (default %(default)g)")
    p.add_argument("--physics-rate", type=float, default=_core.DEFAULT_PHYSICS_RATE_HZ,
                   help="physics rate, Hz (default %(default)g)")
    p.add_argument("--current", default="", help="ocean current north,east,down in m/s")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_step)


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
    # The log as Parquet (pyarrow), as CSV too on request or when pyarrow is missing.
    steps = [("log.parquet", lambda p: res.log.to_parquet(p))]
    if args.csv or not _have_pyarrow():
        steps.append(("log.csv", lambda p: res.log.to_csv(p)))
    steps.append(("summary.json", lambda p: missions.write_summary(s, p)))
    if args.sensors:
        from .analysis.logs import write_sensor_streams
        steps.append(("sensor_*.csv", lambda p: write_sensor_streams(res.readings, out, res.readings["datum"],
                                                                            res.readings.get("magnetic_field"))))
    if args.plots:
        from .plots import plot_mission
        steps.append(("path3d.png, actuators.png, states.png", lambda p: plot_mission(res, out)))
    files = write_outputs(out, steps, progress=not args.json)
    if args.json:
        print(json.dumps({**s, "files": [str(f) for f in files]}, indent=2, default=str))
        return 0
    print("  wrote " + ", ".join(_file_text(f) for f in files))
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


def _have_pyarrow() -> bool:
    import importlib.util
    return importlib.util.find_spec("pyarrow") is not None


_SENSOR_TYPES = ("imu", "dvl", "depth", "gps", "ahrs", "usbl")


def parse_faults(specs: list[str], base: "_core.MissionFaults") -> "_core.MissionFaults":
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
            links.append(_core.MotorLinkFault(from_s=t0, to_s=t1))
        elif target in _SENSOR_TYPES:
            value = None if off is None else (off[0] if len(off) == 1 else off)
            sensors.append(_core.SensorFault(target, from_s=t0, to_s=t1, offset=value))
        elif off is not None:
            raise ValueError(f"--fault = {spec}: an offset applies to a sensor ({', '.join(_SENSOR_TYPES)}), "
                             f"not to {'the motor link' if target == 'motor_link' else 'thruster ' + target}")
        else:
            thrusters.append(_core.ThrusterFault(target, from_s=t0, to_s=t1))
    return _core.MissionFaults(thrusters=thrusters, sensors=sensors, motor_link=links)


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


def _register_sim(sub: argparse._SubParsersAction) -> None:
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


#: Commands that need an optional part of the build: (commands, the module that registers them,
#: whether this build has that part, what it needs). Without it the commands are still listed and
#: each says what is missing when it runs, so none goes silently missing from ``mvp-gnc --help``.
_OPTIONAL: list[tuple[tuple[str, ...], str, Callable[[], bool], str]] = [
    (("fit-thrust", "calibrate-sensors", "calibration-mission", "align-tracks"), ".calibration.cli",
     lambda: bool(getattr(_core, "HAVE_CALIBRATION", False)), "Ceres (Debian: libceres-dev)"),
    (("identify", "excite"), ".tuning.cli",
     lambda: bool(getattr(_core, "HAVE_TUNING", False)), "Ceres (Debian: libceres-dev)"),
    (("tune",), ".tuning.tune_cli",
     lambda: bool(getattr(_core, "HAVE_TUNING", False)) and bool(getattr(_core.tuning, "HAVE_AUTOTUNE", False)),
     "Ceres and NLopt (Debian: libceres-dev, libnlopt-cxx-dev)"),
    (("color-correct",), ".analysis.colour_cli",
     lambda: bool(getattr(_core, "HAVE_IMAGING", False)), "OpenCV (Debian: libopencv-imgproc-dev and friends)"),
    (("mosaic",), ".analysis.mosaic_cli",
     lambda: bool(getattr(_core, "HAVE_IMAGING", False)) and hasattr(_core.imaging, "build_mosaic"),
     "OpenCV and Ceres (Debian: libopencv-stitching-dev, libceres-dev)"),
]


def _unavailable(command: str, why: str) -> Callable[[argparse._SubParsersAction], None]:
    """A stand-in for ``command`` when this installation cannot run it: listed in ``--help``, and
    when run an error saying ``why`` (exit 1)."""

    def run(args: argparse.Namespace) -> int:
        print(f"error: mvp-gnc {command} {why}", file=sys.stderr)
        return 1

    def register(sub: argparse._SubParsersAction) -> None:
        p = sub.add_parser(command, help=f"(unavailable here: {why.split(';')[0]})",
                           description=f"mvp-gnc {command} {why}")
        p.add_argument("args", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
        p.set_defaults(func=run)
    return register


def _registrars() -> list[Callable[[argparse._SubParsersAction], None]]:
    import importlib

    from . import campaign, nav_consistency, nav_drift, navigation_data
    registrars: list[Callable[[argparse._SubParsersAction], None]] = [
        _register_check, _register_step, _register_sim, navigation_data.register, nav_drift.register,
        nav_consistency.register, campaign.register]
    for commands, module, available, needs in _OPTIONAL:
        why = None
        if not available():
            why = (f"needs mvp_gnc built with {needs}; this build has it off (bash scripts/setup.sh "
                   "installs the Debian packages and rebuilds)")
        else:
            try:
                registrars.append(importlib.import_module(module, __package__).register)
            except ImportError as err:  # a Python package that the commands' module imports
                why = (f"needs the Python package {err.name or err}, which is not installed "
                       "(pip install -r requirements/test.txt, or that package alone)")
        if why:
            registrars += [_unavailable(c, why) for c in commands]
    return registrars


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mvp-gnc",
        description="mvp-gnc: guidance, navigation and control for AUVs. SI units, radians, "
        "NED world frame, FRD body frame.")
    parser.add_argument("--version", action="version", version=f"mvp-gnc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for register in _registrars():
        register(sub)
    return parser


_NEGATIVE_LIST = re.compile(r"^-\d[\d.eE+-]*(,[-+]?[\d.eE+-]+)+$")


def _attach_negative_lists(argv: Sequence[str]) -> list[str]:
    """``--flag -5,5`` -> ``--flag=-5,5``: argparse takes a value that starts with '-' for an option
    unless it is one plain negative number; comma lists (--command-range, --current) need this."""
    out: list[str] = []
    for a in argv:
        if out and out[-1].startswith("--") and "=" not in out[-1] and _NEGATIVE_LIST.match(a):
            out[-1] = f"{out[-1]}={a}"
        else:
            out.append(a)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(_attach_negative_lists(sys.argv[1:] if argv is None else list(argv)))
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except ConfigError as err:  # a bad file met by any subcommand: the message, never a traceback
        print(f"error: {err}", file=sys.stderr)
        return 1
    except (ValueError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
