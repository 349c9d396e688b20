"""Figures of the PID auto-tuner (docs/tuning.md): model mismatch, time per mode, evaluations per second.

For ALPHA's flight mode and BlueROV2 Heavy's hold6 and velocity modes:
  1. a closed-loop excitation log of the TRUE simulator (EKF navigation, sensor noise on; the case of
     mvp_gnc.tuning.figures), identified from the estimated state and the thruster commands (part 1);
  2. the mode tuned on that identified model, corners at 2 sigma of the identification (20 % where
     sigma is unknown), timed (wall, 2 threads);
  3. the tuned gains and the config's flown on the TRUE simulator (1 kHz physics) and on it with all
     damping -20 % and +20 %: bounds met? sum of ITAE over the mode's DOFs, and the worst DOF's ratio;
  4. closed-loop evaluations per second: the tuner's (C++, 2 threads, wall; and 1 thread, cpu) beside
     bench/numpy_loop.py's loop of the same model (controller, QP allocator, thrust curves, RK4 plant
     in numpy) flying the same scenarios (its time per simulated second, measured on a 3 s piece).

    python bench/run_tuning_bench.py                 # every mode (~3-5 min on 2 busy cores)
    python bench/run_tuning_bench.py --cases alpha/flight --smoke   # tiny budgets
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import mvp_gnc  # noqa: E402
from mvp_gnc import tuning  # noqa: E402
from mvp_gnc.tuning import autotune as at  # noqa: E402
from mvp_gnc.tuning.figures import CASES, excitation_signals  # noqa: E402

#: (vehicle, mode, settling bound s): docs/control_figures.md.
MODES = (("alpha", "flight", 30.0), ("bluerov2_heavy", "hold6", 10.0), ("bluerov2_heavy", "velocity", 10.0))


def identified_vehicle(name: str, seed: int, duration_s: float, workdir: Path):
    """(identified vehicle, identification summary) from a TRUE-simulator excitation log."""
    path = ROOT / "examples" / name / "vehicle.yaml"
    true = mvp_gnc.load_vehicle(str(path))
    case = CASES[name]
    ident = tuning.identify(excitation_signals(path, case, seed, duration_s), true, case["groups"])
    target = workdir / f"{name}_identified.yaml"
    target.write_bytes(path.read_bytes())
    tuning.write_vehicle(ident, target)
    return mvp_gnc.load_vehicle(str(target)), ident.summary()


def scaled_damping(vehicle, factor: float):
    """The vehicle with the linear and quadratic damping of all six velocity DOFs times ``factor``
    (a robustness corner with the inertia spread 0)."""
    if factor == 1.0:
        return vehicle
    o = at.make_options(vehicle, vehicle.control_modes[0].name)
    o.spread_inertia = np.zeros(6)
    o.spread_linear_damping = np.full(6, abs(factor - 1.0))
    o.spread_quadratic_damping = np.full(6, abs(factor - 1.0))
    corner = 2 if factor > 1.0 else 1  # D+ / D- (M unchanged)
    return at.corner_vehicle(vehicle, vehicle.control_modes[0].name, o, corner, list("uvwpqr"))


def fly(vehicle, mode: str, settle_s: float, gains: np.ndarray, limits_from=None):
    """The objective's runs (steps + current) of ``gains`` on ``vehicle`` alone (no corners), at the
    simulator's 1 kHz physics: (met, sum of ITAE s^2, ITAE per DOF)."""
    o = at.make_options(vehicle, mode, settle_s=settle_s, corners=False, physics_rate_Hz=1000.0)
    base = vehicle if limits_from is None else at._tn.with_mode(vehicle, limits_from)
    e = at.evaluate_gains(base, o, gains)
    return e, float(np.nansum(e.itae_nominal)), list(e.itae_nominal)


def numpy_seconds_per_sim_second(vehicle, mode: str, options) -> float:
    """bench/numpy_loop.py's loop of the same model at the tuner's rates: wall s per simulated s."""
    from numpy_loop import NumpyClosedLoop
    loop = NumpyClosedLoop(vehicle, mode, control_rate_Hz=options.control_rate_Hz,
                           physics_rate_Hz=options.physics_rate_Hz,
                           thruster_time_constant_s=options.thruster_time_constant_s)
    state = np.zeros(12)
    state[2] = 2.0
    loop.reset(state)
    s = options.steps[0]
    i = "x y z roll pitch yaw u v w p q r".split().index(s.dof)
    target = (state[i] if i < 6 else 0.0) + s.step
    t0 = time.perf_counter()
    loop.run(3.0, [(options.step_time_s, {s.dof: float(target)})])
    return (time.perf_counter() - t0) / 3.0


def scenario_seconds(options) -> float:
    """Simulated seconds of one evaluation (every step and the current, on every model)."""
    steps = sum(options.step_time_s + (s.duration_s or 1.4 * s.settle_s + 2.0) for s in options.steps)
    models = 5 if options.corners else 1
    return models * (steps + options.current_duration_s)


def _pct(x) -> str:
    return "/".join(f"{100 * v:.0f}" for v in x) + " %"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", default=",".join(f"{v}/{m}" for v, m, _ in MODES))
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--log-s", type=float, default=240.0, help="excitation log length, s")
    p.add_argument("--dof-evaluations", type=int, default=25)
    p.add_argument("--max-evaluations", type=int, default=30)
    p.add_argument("--min-spread", type=float, default=0.2,
                   help="smallest corner spread (2 sigma of the identification is ~1 %% on sim logs)")
    p.add_argument("--smoke", action="store_true", help="tiny budgets (a test of the script)")
    a = p.parse_args(argv)
    if a.smoke:
        a.log_s, a.max_evaluations, a.dof_evaluations = 120.0, 2, 2
    wanted = a.cases.split(",")
    models = {}
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for name, mode, settle in MODES:
            if f"{name}/{mode}" not in wanted:
                continue
            true = mvp_gnc.load_vehicle(str(ROOT / "examples" / name / "vehicle.yaml"))
            if name not in models:
                t0 = time.perf_counter()
                models[name] = identified_vehicle(name, a.seed, a.log_s, Path(d))
                print(f"{name}: identified from a {a.log_s:.0f} s TRUE-simulator log in "
                      f"{time.perf_counter() - t0:.1f} s")
            model, summary = models[name]
            spread = at.spread_from_identification(summary, min_spread=a.min_spread)
            t = tuning.tune(model, mode, settle_s=settle, spread=spread, max_evaluations=a.max_evaluations,
                            dof_evaluations=a.dof_evaluations)
            r = t.result
            config = at.gains_array(true.mode(mode))
            print(f"\n{name} / {mode} ({', '.join(t.dofs)}), settle <= {settle:g} s: tuned on the identified model "
                  f"in {r.seconds:.1f} s wall ({r.evaluations} evaluations, {r.full_evaluations} of them on "
                  f"every scenario; {r.simulations} runs flown, {r.reused} reused; {r.algorithm}, start {r.start}, "
                  f"{r.termination}); corners from sigma: "
                  f"{', '.join(spread['known']) or 'none'}")
            print(f"  corners: inertia {_pct(spread['inertia'])}, damping {_pct(spread['linear_damping'])} (u v w p q r)")
            print(f"  on the identified model + corners: tuned {'met' if t.tuned_eval.met else 'NOT met'}, "
                  f"config {'met' if r.initial_eval.met else 'NOT met'}, SIMC {'met' if r.simc_eval.met else 'NOT met'}"
                  f" (unrounded tuned gains {'met' if r.tuned_eval.met else 'NOT met'})")
            for f in t.tuned_eval.runs:
                if not f.met:
                    print(f"      tuned (rounded) missed on the model: {f.name}: overshoot {f.overshoot_percent:.2f} %, "
                          f"settling {f.settling_time_s:.2f} s, sse {f.steady_state_error:.3g}, held {f.max_held_deviation:.3f}")
            for label, factor in (("TRUE", 1.0), ("TRUE, damping -20 %", 0.8), ("TRUE, damping +20 %", 1.2)):
                v = scaled_damping(true, factor)
                et, st, pt = fly(v, mode, settle, t.tuned, limits_from=r.tuned)
                ec, sc, pc = fly(v, mode, settle, config)
                es, ss, _ = fly(v, mode, settle, t.simc, limits_from=r.tuned)
                ratios = {d: x / y for d, x, y in zip(t.dofs, pt, pc) if y > 0 and not math.isnan(x)}
                wd = max(ratios, key=ratios.get) if ratios else "-"
                worst = ratios.get(wd, float("nan"))
                print(f"  {label:<20} bounds met: tuned {'yes' if et.met else 'NO'}, config {'yes' if ec.met else 'NO'}, "
                      f"SIMC {'yes' if es.met else 'NO'}; sum ITAE tuned {st:.3g} s^2 vs config {sc:.3g} "
                      f"({100 * (st / sc - 1):+.0f} %), SIMC {ss:.3g}; worst DOF tuned/config {wd} {worst:.2f}")
                print("      ITAE tuned/config per DOF: " + ", ".join(f"{d} {x:.2f}" for d, x in ratios.items()))
                for who, e in (("tuned", et), ("config", ec)):
                    for f in e.runs:
                        if not f.met:
                            print(f"      {who} missed: {f.name}: overshoot {f.overshoot_percent:.1f} %, settling "
                                  f"{f.settling_time_s:.2f} s, sse {f.steady_state_error:.3g}, held {f.max_held_deviation:.2f}")
            sim_s = scenario_seconds(t.options)
            # 1 thread, cpu time: one evaluation of the tuned gains.
            o1 = at.make_options(model, mode, settle_s=settle, spread=spread, threads=1)
            c0 = time.thread_time()
            at.evaluate_gains(at._tn.with_mode(model, r.tuned), o1, t.tuned)
            cpu1 = time.thread_time() - c0
            npy = numpy_seconds_per_sim_second(model, mode, t.options)
            wall_rate = r.simulations / len(t.tuned_eval.runs) / r.seconds  # in full evaluations
            print(f"  evaluations/s: C++ {wall_rate:.2f} (2 threads, wall), {1 / cpu1:.2f} (1 thread, cpu; "
                  f"{sim_s:.0f} simulated s per evaluation, {sim_s / cpu1:.0f}x real time); numpy loop "
                  f"{1 / (npy * sim_s):.4f} (1 thread, {1 / npy:.1f}x real time): ratio {npy * sim_s / cpu1:.0f}x")
            rows.append((name, mode, r.seconds))
    print("\ntuning time per mode: " + ", ".join(f"{n}/{m} {s:.1f} s" for n, m, s in rows)
          + " (goal < 60 s on 2 cores)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
