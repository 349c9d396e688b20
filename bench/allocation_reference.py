"""What the real-time convex allocator gives up on articulated thrusters: wrench error, convex vs Ipopt.

    python bench/allocation_reference.py            # the figure: 7 manoeuvres x 60 cycles, H = 4 (~1 min)
    python bench/allocation_reference.py --smoke    # 20 cycles, H = 3 (< 15 s)

For the paper's articulated AUV (examples/articulated_auv/vehicle.yaml, mode flight5 = u z roll pitch
yaw, control period 0.1 s, servos 1 rad/s, stern thrusters 0...25 N) and seven manoeuvres of desired
wrenches (mvp_gnc._core.reference.articulated_auv_manoeuvres), three allocators run cycle by cycle
from servo angles 0:

  convex     the real-time Allocator (paper Eqs. 5-8), as configured: forward thrust only, the
             one-step fan |atan(Y/X)| <= w dt, an inscribed 32-gon for |F| <= T_max, no preview;
  ipopt_rev  the Ipopt reference: the non-convex problem with each articulated thruster's signed
             force and servo angle as variables, |a_t - a_t-1| <= w dt over a receding horizon of H
             cycles (it sees the next H demands), REVERSIBLE thrust (-T_max <= F <= T_max);
  ipopt_fwd  the same, forward thrust only (0 <= F <= T_max).

Errors are the weighted wrench error ||W (tau*_S - tau_S)|| per cycle (W: 1 for forces, 1/0.612 m for
moments, the Allocator's), RMS and max over the manoeuvre, in N. Columns:
  ratio       convex_rms / ipopt_rev_rms (inf: only the reference meets the demand; 1: both do)
  lost_%      (convex_rms - ipopt_rev_rms) / demand_rms: what the convex formulation gives up
  reverse_%   (ipopt_fwd_rms - ipopt_rev_rms) / demand_rms: the part due to forward-only thrust
  convexif_%  (convex_rms - ipopt_fwd_rms) / demand_rms: the part due to convexification (fan,
              polygon, no preview, no turning at zero thrust)
The reference's wrench uses ideal actuators (its forces as given); the convex run's goes through the
thrust curves (achieved forces). Both runs, same machine, same process.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import pandas as pd

import mvp_gnc
from mvp_gnc import _core

REPO = Path(__file__).resolve().parents[1]
DEFAULT_VEHICLE = REPO / "examples" / "articulated_auv" / "vehicle.yaml"


def percent(part: float, whole: float) -> float:
    return 100.0 * part / whole if whole > 0 else 0.0


def run(vehicle_path: Path, mode: str, cycles: int, horizon: int, dt: float) -> tuple[pd.DataFrame, list[dict]]:
    if not getattr(_core, "HAVE_REFERENCE", False):
        raise SystemExit("mvp_gnc was built without Ipopt (HAVE_REFERENCE is False): "
                         "apt-get install coinor-libipopt-dev and rebuild")
    ref = _core.reference
    vehicle = mvp_gnc.load_vehicle(vehicle_path)
    settings = ref.ReferenceSettings(horizon=horizon)
    records = ref.compare(vehicle, dofs=mode, dt=dt, cycles=cycles, settings=settings)
    rows = []
    for r in records:
        demand = r["demand_rms"]
        rows.append({
            "manoeuvre": r["manoeuvre"],
            "demand_rms": demand,
            "convex_rms": r["convex_rms"],
            "convex_max": r["convex_max"],
            "ipopt_rev_rms": r["reference_rms"],
            "ipopt_rev_max": r["reference_max"],
            "ipopt_fwd_rms": r["forward_rms"],
            "ipopt_fwd_max": r["forward_max"],
            "ratio": r["ratio_rms"],
            "lost_%": percent(r["convex_rms"] - r["reference_rms"], demand),
            "reverse_%": percent(r["forward_rms"] - r["reference_rms"], demand),
            "convexif_%": percent(r["convex_rms"] - r["forward_rms"], demand),
        })
    scalars = [{k: v for k, v in r.items() if not isinstance(v, dict)} for r in records]
    return pd.DataFrame(rows), scalars


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="20 cycles, H = 3 (< 15 s)")
    parser.add_argument("--vehicle", type=Path, default=DEFAULT_VEHICLE)
    parser.add_argument("--mode", default="flight5", help="control mode (the controlled DOFs)")
    parser.add_argument("--cycles", type=int, default=None, help="cycles per manoeuvre (default 60; smoke 20)")
    parser.add_argument("--horizon", type=int, default=None, help="Ipopt window H (default 4; smoke 3)")
    parser.add_argument("--dt", type=float, default=0.1, help="control period, s")
    parser.add_argument("--json", type=Path, default=None, help="also write the records (scalars) here")
    args = parser.parse_args(argv)
    cycles = args.cycles or (20 if args.smoke else 60)
    horizon = args.horizon or (3 if args.smoke else 4)

    t0 = time.perf_counter()
    table, scalars = run(args.vehicle, args.mode, cycles, horizon, args.dt)
    elapsed = time.perf_counter() - t0

    print(f"vehicle {args.vehicle.relative_to(REPO) if args.vehicle.is_relative_to(REPO) else args.vehicle}, "
          f"mode {args.mode}, {cycles} cycles x {args.dt:g} s per manoeuvre, Ipopt horizon H = {horizon}")
    print("weighted wrench error ||W(tau* - tau)||, N (moments / 0.612 m); ratio = convex / ipopt_rev")
    shown = table.copy()
    for col in shown.columns:
        if col.endswith(("_rms", "_max")):
            shown[col] = shown[col].map(lambda v: f"{v:.4f}")
        elif col.endswith("_%"):
            shown[col] = shown[col].map(lambda v: f"{round(v, 2) + 0.0:.2f}")
    shown["ratio"] = shown["ratio"].map(lambda v: f"{v:.3g}" if math.isfinite(v) else "inf")
    with pd.option_context("display.width", 250, "display.max_columns", None):
        print(shown.to_string(index=False))
    worst_violation = max(max(r["max_rate_violation"], r["max_angle_violation"], r["max_force_violation"])
                          for r in scalars)
    unsolved = sum(r["unsolved_windows"] for r in scalars)
    t_convex = sum(r["convex_time_s"] for r in scalars)
    t_rev = sum(r["reference_time_s"] for r in scalars)
    t_fwd = sum(r["forward_time_s"] for r in scalars)
    print(f"limits: worst violation (rate, angle, force) over all runs = {worst_violation:.2e}; "
          f"Ipopt windows with no converged start: {unsolved}")
    print(f"time: convex {t_convex * 1e3:.1f} ms, ipopt_rev {t_rev:.2f} s, ipopt_fwd {t_fwd:.2f} s "
          f"({len(scalars) * cycles} cycles each); total {elapsed:.1f} s")
    if args.json is not None:
        args.json.write_text(json.dumps(scalars, indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
