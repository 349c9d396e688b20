"""``mvp-gnc identify``: logs -> the vehicle's identified hydrodynamics in its YAML, with a report
(and ``mvp-gnc tune``, tuning/tune_cli.py, registered with it)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .. import load_vehicle
from ..analysis import logs as _logs
from .identify import SegmentRules, canonical_dofs, identify, write_summary, write_vehicle

#: Groups tried when --dofs is not given (each alone); a group with no excited segment is skipped.
DEFAULT_GROUPS = (("u",), ("v",), ("w",), ("r",))


def _identify(args: argparse.Namespace) -> int:
    try:
        return _identify_checked(args)
    except (ValueError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 1


def _identify_checked(args: argparse.Namespace) -> int:
    vehicle = load_vehicle(args.vehicle)
    mapping = _logs.load_mapping(args.map) if args.map else None
    if args.saturate and mapping is None:
        raise ValueError("--saturate: applies to a logged commanded wrench (--map); a project log's "
                         "thruster commands already give the limited wrench")
    signals = [_logs.read_log(p, vehicle, mapping, saturate=args.saturate,
                              **({} if mapping else {"state": "true" if args.truth else "est",
                                                     "wrench": args.wrench}))
               for p in args.logs]
    for s in signals:
        if s.gaps:
            print(f"{s.source}: {len(s.gaps)} gap(s), longest {max(b - a for a, b in s.gaps):.2f} s "
                  f"(samples inside are not used)")
    rules = SegmentRules(holdout=args.holdout, chunk_s=args.chunk_s, min_segment_s=args.min_segment_s,
                         modes=tuple(args.mode) if args.mode else None)
    options = {"fit_bias": args.bias, "shoot_s": args.shoot_s, "fit_lag": not args.fixed_lag,
               "fit_delay": not args.fixed_delay}
    if args.lag_s is not None:
        options["lag_s"] = args.lag_s
    groups = [canonical_dofs(g.split(",")) for g in args.dofs] if args.dofs else None
    if groups is None:  # each DOF alone, where the logs excite it
        from .identify import select_segments
        groups = [list(g) for g in DEFAULT_GROUPS if any(select_segments(s, g, rules) for s in signals)]
        if not groups:
            raise ValueError("dofs = (auto): no DOF of u v w r is excited in the logs; give --dofs")
    bar = None
    try:
        from tqdm import tqdm
        bar = tqdm(total=len(groups), desc="identify", unit="fit", file=sys.stderr)
    except ImportError:
        pass

    def progress(i: int, n: int, dofs: list) -> None:
        if bar is not None:
            bar.total = n
            bar.set_postfix_str(",".join(dofs))
            if i:
                bar.update(1)

    ident = identify(signals, vehicle, groups, rules=rules, options=options, progress=progress)
    if bar is not None:
        bar.update(1)
        bar.close()
    for g in ident.groups:
        r = g.result
        print(f"[{','.join(g.dofs)}] {r.iterations} iterations, {g.seconds:.1f} s, "
              f"{len(g.fit_segments)} fit / {len(g.validation_segments)} held-back chunks")
        for n, v, s in zip(r.names, r.values, r.sigma):
            if s == s:  # fitted
                print(f"  {n:<10} = {v:11.5g}  +- {s:.2g}")
        print("  held-out NRMSE: " + ", ".join(f"{d} {x:.3f}" for d, x in g.nrmse_validation.items()))
        for x in r.not_separable:
            print(f"  note: {x}")
    if not args.no_write:
        target = args.out or args.vehicle
        if args.out:
            Path(args.out).write_bytes(Path(args.vehicle).read_bytes())
        write_vehicle(ident, target)
        print(f"wrote the identified hydrodynamics into {target}")
    if args.report:
        from .plot import plot_group
        out = Path(args.report)
        out.mkdir(parents=True, exist_ok=True)
        write_summary(ident, out / "summary.json")
        for g in ident.groups:
            plot_group(g, out / f"identify_{'_'.join(g.dofs)}.png",
                       f"{vehicle.name}: identified {', '.join(g.dofs)}")
        print(f"report: {out}/summary.json and identify_*.png")
    return 0


def _excite(args: argparse.Namespace) -> int:
    from .excite import write_excitation_mission
    try:
        ranges = {}
        for r in args.range or []:
            name, _, span = r.partition("=")
            lo, _, hi = span.partition(":")
            try:
                ranges[name.strip()] = (float(lo), float(hi))
            except ValueError:
                raise ValueError(f"--range = {r}: expected DOF=LOW:HIGH (numbers)") from None
        path, ex = write_excitation_mission(
            args.vehicle, [d.strip() for d in args.dofs.split(",")], args.out, signal=args.signal,
            duration_s=args.duration, hold_s=args.hold_s, seed=args.seed, fraction=args.fraction,
            depth_m=args.depth, mode=args.mode, ranges=ranges or None)
    except (ValueError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    print(f"wrote {path}: {ex.signal} of {', '.join(ex.dofs)} in mode {ex.mode}, {len(ex.times_s)} rows, "
          f"{ex.duration_s:g} s; levels " + ", ".join(f"{d} {lo:.3g}..{hi:.3g}" for d, (lo, hi) in ex.levels.items()))
    print(f"fly it: mvp-gnc sim {path} --out DIR; identify: mvp-gnc identify DIR/log.parquet --vehicle "
          f"{args.vehicle} " + " ".join(f"--dofs {d}" for d in ex.identified_dofs()))
    return 0


def _register_excite(subparsers: argparse._SubParsersAction) -> None:
    from .excite import SIGNALS
    p = subparsers.add_parser(
        "excite", help="write an excitation mission (steps, PRBS, multisine) for identification",
        description="Write a mission of setpoint steps, PRBS or multisines of the given DOFs within "
        "the vehicle's limits (fraction of the steady speeds its thrusters give; a heading +-1.2 rad, "
        "a depth +-1 m), flown by a setpoint_schedule behavior, to collect a log for mvp-gnc identify.")
    p.add_argument("vehicle", help="vehicle YAML")
    p.add_argument("--dofs", required=True, help="DOFs to excite, comma-separated (u,yaw)")
    p.add_argument("--out", required=True, help="mission YAML to write")
    p.add_argument("--signal", choices=SIGNALS, default="steps", help="excitation signal (steps)")
    p.add_argument("--duration", type=float, default=240.0, help="excitation length, s (240)")
    p.add_argument("--hold-s", type=float, default=6.0,
                   help="step hold / 2 x PRBS bit / shortest multisine period, s (6)")
    p.add_argument("--seed", type=int, default=0, help="random levels and PRBS start (0)")
    p.add_argument("--fraction", type=float, default=0.7, help="of the steady speeds (0.7)")
    p.add_argument("--depth", type=float, default=3.0, help="depth held, m (3)")
    p.add_argument("--mode", help="control mode (default: the smallest that sets the DOFs)")
    p.add_argument("--range", action="append", metavar="DOF=LOW:HIGH",
                   help="explicit levels of a DOF (checked against the limits); repeatable")
    p.set_defaults(func=_excite)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Adds the ``identify`` and ``excite`` subcommands."""
    _register_excite(subparsers)
    p = subparsers.add_parser(
        "identify", help="identify the vehicle's hydrodynamics from logs into its YAML",
        description="Fit the simulator's model (inertia, linear and quadratic damping per DOF; "
        "thruster lag and input delay) to logged motion and commands with Ceres (output error, "
        "multiple shooting, robust loss), validate on held-back chunks (NRMSE) and write the "
        "identified added mass and damping into the vehicle YAML. Reads the estimated state "
        "(est.*) of the project's logs unless --truth; rostopic CSV logs with --map.")
    p.add_argument("logs", nargs="+", help="log files (project CSV/Parquet, or with --map the first "
                   "stream's CSV of each log)")
    p.add_argument("--vehicle", required=True, help="vehicle YAML: the starting model, updated in place")
    p.add_argument("--map", help="mapping YAML for rostopic CSV logs (docs/log_readers.md)")
    p.add_argument("--out", help="write the updated vehicle here instead of in place")
    p.add_argument("--no-write", action="store_true", help="do not write a vehicle file")
    p.add_argument("--report", help="directory for summary.json and the plots")
    p.add_argument("--dofs", action="append",
                   help="a group of DOFs identified together (e.g. --dofs u --dofs v,r); repeatable; "
                   "default: u, v, w, r each alone where excited")
    p.add_argument("--truth", action="store_true",
                   help="read the simulator's true.* state instead of the estimate (sim logs only)")
    p.add_argument("--wrench", choices=("commands", "achieved"), default="commands",
                   help="project logs: input from the thruster commands through the thrust curves "
                   "(default) or from tau_achieved")
    p.add_argument("--saturate", action="store_true",
                   help="--map logs: limit the logged commanded wrench to what the vehicle file's "
                   "thrusters give (its allocator and force limits); only when the file's thrusters are "
                   "the logged vehicle's")
    p.add_argument("--mode", action="append",
                   help="use only samples in this logged control mode (repeatable); segments always "
                   "split where the logged mode changes")
    p.add_argument("--bias", action="store_true", help="fit a constant wrench bias per DOF")
    p.add_argument("--holdout", type=float, default=0.25, help="fraction of chunks held back (0.25)")
    p.add_argument("--chunk-s", type=float, default=20.0, help="chunk length, s (20)")
    p.add_argument("--min-segment-s", type=float, default=10.0, help="shortest excited run, s (10)")
    p.add_argument("--shoot-s", type=float, default=2.0, help="multiple-shooting interval, s (2)")
    p.add_argument("--lag-s", type=float, help="initial thruster lag, s (0.05)")
    p.add_argument("--fixed-lag", action="store_true", help="hold the lag at --lag-s")
    p.add_argument("--fixed-delay", action="store_true", help="hold the input delay at 0")
    p.set_defaults(func=_identify)
