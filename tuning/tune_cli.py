"""``mvp-gnc tune``: the PID gains of a control mode auto-tuned on the vehicle's model, written into
its YAML, with a report (step responses before/after on the model and its corners, gains, JSON)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from .. import load_vehicle
from ..describe import figure, verdict
from . import autotune as at

_UNITS = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad",
          "u": "m/s", "v": "m/s", "w": "m/s", "p": "rad/s", "q": "rad/s", "r": "rad/s"}


def _tune(args: argparse.Namespace) -> int:
    try:
        return _tune_checked(args)
    except (ValueError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 1


def _worst(ev, dof: str) -> dict:
    """Worst overshoot / settling / sse of ``dof``'s step over the models."""
    runs = [f for f in ev.runs if not f.disturbance and f.dof == dof]
    settle = [f.settling_time_s for f in runs]
    return {"overshoot_percent": max(f.overshoot_percent for f in runs),
            "settling_time_s": float("nan") if any(math.isnan(s) for s in settle) else max(settle),
            "steady_state_error": max(f.steady_state_error for f in runs)}


def _tune_checked(args: argparse.Namespace) -> int:
    vehicle = load_vehicle(args.vehicle)
    spread = (at.spread_from_identification(args.identification, min_spread=args.min_spread)
              if args.identification else None)
    defaults = at.TuningOptions()
    args.dof_evaluations = defaults.dof_evaluations if args.dof_evaluations is None else args.dof_evaluations
    args.max_evaluations = defaults.max_evaluations if args.max_evaluations is None else args.max_evaluations
    args.itae_ratio = defaults.itae_ratio if args.itae_ratio is None else args.itae_ratio
    fields = {"max_evaluations": args.max_evaluations, "dof_evaluations": args.dof_evaluations,
              "threads": args.threads, "itae_ratio": args.itae_ratio,
              "corners": not args.no_corners, "algorithm": getattr(at.TuningAlgorithm, args.algorithm)}
    options = at.make_options(vehicle, args.mode, settle_s=args.settle_s, spread=spread, **fields)
    bar = None
    try:
        from tqdm import tqdm
        n_dofs = len(vehicle.mode(args.mode).dofs) if args.mode in [m.name for m in vehicle.control_modes] else 1
        bar = tqdm(total=n_dofs * (args.dof_evaluations + 2) + args.max_evaluations + 4,
                   desc=f"tune {args.mode}", unit="eval", file=sys.stderr,
                   disable=args.quiet)
    except ImportError:
        pass

    def progress(i: int, f: float, viol: float) -> None:
        if bar is not None:
            bar.update(1)
            bar.set_postfix_str(f"J {f:.4g}, violation {viol:.3g}")

    t = at.tune(vehicle, args.mode, settle_s=args.settle_s, spread=spread, progress=progress,
                **{k: v for k, v in fields.items()})
    if bar is not None:
        bar.close()
    r = t.result
    ev = t.evaluations()
    itae = {k: float(sum(x for x in e.itae_nominal if not math.isnan(x))) for k, e in ev.items()}
    # The short human summary first.
    models = "the model and its 4 corners" if options.corners else "the model"
    print(f"{vehicle.name} / {args.mode} ({', '.join(t.dofs)}): tuned in {figure(r.seconds, 's')}, "
          f"{r.evaluations} closed-loop evaluations ({r.full_evaluations} on every scenario, "
          f"{r.simulations} runs flown, {r.reused} reused; {r.algorithm}, "
          f"start {r.start}, {r.termination})")
    print(f"  bounds on {models}: tuned {'met' if t.tuned_eval.met else 'NOT met'}"
          + "".join(f"; {k} {'met' if e.met else 'not met'}" for k, e in ev.items() if k != "tuned"))
    print("  sum of ITAE (nominal steps): " + ", ".join(f"{k} {figure(v, 's^2')}" for k, v in itae.items()))
    ref = "config" if "config" in itae else "simc"
    better = itae["tuned"] <= itae[ref]
    print("  " + verdict(t.tuned_eval.met and better,
                         f"tuned gains meet the bounds, ITAE {figure(100 * (itae['tuned'] / itae[ref] - 1), '%')} vs {ref}",
                         "tuned gains miss a bound" if not t.tuned_eval.met else f"no better than {ref}",
                         "loosen --settle-s or check the model"))
    ratios = t.itae_ratios()
    print(f"  {'DOF':<6} {'config p/i/d':>24} {'SIMC p/i/d':>24} {'tuned p/i/d':>24}   worst over models: "
          "overshoot, settling, sse" + (", ITAE tuned/config" if ratios else ""))
    for k, d in enumerate(t.dofs):
        def pid(g):
            return "/".join(figure(x, digits=3) for x in g[k])
        w = _worst(t.tuned_eval, d)
        print(f"  {d:<6} {pid(t.config):>24} {pid(t.simc):>24} {pid(t.tuned):>24}   "
              f"{figure(w['overshoot_percent'], '%')}, "
              f"{'never' if math.isnan(w['settling_time_s']) else figure(w['settling_time_s'], 's')}, "
              f"{figure(w['steady_state_error'], _UNITS[d])}"
              + (f", {ratios[d]:.2f}" if d in ratios else ""))
    if not args.no_write:
        target = args.out or args.vehicle
        if args.out:
            Path(args.out).write_bytes(Path(args.vehicle).read_bytes())
        t.write_vehicle(target)
        print(f"wrote the tuned gains of {args.mode} into {target}")
    if args.report:
        from .tune_plot import plot_steps
        out = Path(args.report)
        out.mkdir(parents=True, exist_ok=True)
        at.write_summary(t, out / "summary.json")
        (out / "gains.md").write_text(gains_markdown(t), encoding="utf-8")
        plot_steps(t, out / f"steps_{args.mode}.png")
        print(f"report: {out}/summary.json, gains.md and steps_{args.mode}.png")
    return 0


def gains_markdown(t: at.Tuning) -> str:
    """The gains table (config, SIMC, tuned) with the nominal ITAE per DOF, markdown."""
    rows = ["| DOF | config p / i / d | ITAE (s²) | SIMC p / i / d | ITAE (s²) | tuned p / i / d | ITAE (s²) |",
            "|---|---|---|---|---|---|---|"]
    for row in t.table():
        cells = [row["dof"]]
        for k in ("config", "simc", "tuned"):
            g = row[k]
            cells.append(" / ".join(f"{g[x]:.4g}" for x in ("p", "i", "d")))
            x = g.get("itae_s2")
            cells.append("—" if x is None else f"{x:.3g}")
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Adds the ``tune`` subcommand."""
    p = subparsers.add_parser(
        "tune", help="auto-tune a control mode's PID gains on the vehicle's model into its YAML",
        description="Choose the p, i, d of every DOF of a control mode by closed-loop simulation of "
        "the vehicle's model (the project's controller, allocator, thrust curves and simulator): "
        "NLopt minimises ITAE plus effort over one step per DOF and a current disturbance, subject "
        "to the step bounds (overshoot, settling, steady-state error) on the model and on its "
        "robustness corners (inertia and damping +-2 sigma from --identification, else +-20 %). "
        "Compares with SIMC (Skogestad 2003) and the config's gains; writes the gains into the "
        "vehicle YAML in place (or --out), keeping the rest of the file.")
    p.add_argument("--vehicle", required=True, help="vehicle YAML (the identified model), updated in place")
    p.add_argument("--mode", required=True, help="the control mode to tune")
    p.add_argument("--out", help="write the updated vehicle here instead of in place")
    p.add_argument("--no-write", action="store_true", help="do not write a vehicle file")
    p.add_argument("--report", help="directory for summary.json, gains.md and the step plots")
    p.add_argument("--identification", help="summary.json of `mvp-gnc identify --report`: corners "
                   "at 2 sigma of the identified parameters")
    p.add_argument("--settle-s", type=float, default=30.0,
                   help="settling bound of the steps, s (30; BlueROV2's figures use 10)")
    p.add_argument("--min-spread", type=float, default=0.0,
                   help="with --identification: the smallest relative corner spread (0; e.g. 0.2 "
                   "to stay robust to 20 %% damping error whatever sigma says)")
    p.add_argument("--dof-evaluations", type=int,
                   help="stage 1: evaluations per DOF, its gains alone on its step (25)")
    p.add_argument("--max-evaluations", type=int,
                   help="stage 2: evaluations of every gain together on every scenario (30; 0: none)")
    p.add_argument("--threads", type=int, default=2, help="scenario threads (2)")
    p.add_argument("--itae-ratio", type=float,
                   help="per DOF and model: the tuned ITAE at most this times the config gains' "
                   "(1.1; 0: no such constraint)")
    p.add_argument("--algorithm", choices=("cobyla", "auglag_bobyqa"), default="cobyla",
                   help="NLopt algorithm (cobyla: constraints taken directly)")
    p.add_argument("--no-corners", action="store_true", help="tune on the nominal model only")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_tune)
