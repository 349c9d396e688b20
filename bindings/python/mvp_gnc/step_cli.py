"""``mvp-gnc step``: a closed-loop step response in simulation (``mvp_gnc.sim.step_response``), its
figures, log and plot."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from . import _core
from ._core.config import load_vehicle
from .cli import file_text, log_outputs, write_outputs
from .describe import figure, verdict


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
    from .analysis.plots import plot_response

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
    files = write_outputs(out, log_outputs(res.log, args.csv) + [
        ("step.png", lambda p: plot_response(res.log, mode_dofs, p, title=title)),
        ("summary.json", lambda p: p.write_text(json.dumps(summary, indent=2) + "\n")),
    ], progress=not args.json)
    if args.json:
        print(json.dumps({**summary, "files": [str(f) for f in files]}, indent=2))
        return 0
    print("  wrote " + ", ".join(file_text(f) for f in files))
    print("details:")
    for k, v in summary.items():
        print(f"{k:>20}: {figure(v, digits=4) if isinstance(v, float) else v}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """The ``mvp-gnc step`` subcommand."""
    p = sub.add_parser("step", help="closed-loop step response in simulation",
                       description="Simulate a step on one DOF in a control mode (controller, "
                       "allocator, thrust curves and the 6-DOF simulator) and write log.parquet "
                       "(docs/log_format.md; log.csv too with --csv, or instead when pyarrow is not "
                       "installed), step.png and summary.json (rise_time_s 10-90 %, "
                       "overshoot_percent, settling_time_s 2 % band, steady_state_error, "
                       "max_thrust_N). Prints a summary with a verdict first, then the details. "
                       "VALUE in SI units: m, rad, m/s.")
    p.add_argument("vehicle", help="vehicle YAML file")
    p.add_argument("--mode", required=True, help="control mode of the vehicle")
    p.add_argument("--dof", required=True, help="DOF to step (canonical name or alias)")
    p.add_argument("--step", required=True, type=float, metavar="VALUE", help="step size (SI, rad)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--duration", type=float, default=60.0, help="simulated seconds (default 60)")
    p.add_argument("--control-rate", type=float, default=_core.config.DEFAULT_CONTROL_RATE_HZ,
                   help="control rate, Hz (default %(default)g)")
    p.add_argument("--physics-rate", type=float, default=_core.config.DEFAULT_PHYSICS_RATE_HZ,
                   help="physics rate, Hz (default %(default)g)")
    p.add_argument("--current", default="", help="ocean current north,east,down in m/s")
    p.add_argument("--csv", action="store_true",
                   help="also write the log as log.csv (default: log.parquet only)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_step)
