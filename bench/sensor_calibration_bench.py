"""The sensor-calibration check with known truth: the calibration mission flown in the simulator
(ALPHA, its presets' white noise; the presets' per-run constant errors off so that the injected ones
are the only ones) with the mounting errors injected into the simulated sensors — DVL yaw 2°, pitch
1°, roll 0.5°, scale +1 %, GNSS lever arm off by 0.15 m (x), depth offset 0.2 m, DVL time offset
0.15 s — then ``calibrate_sensors`` on the raw streams, per seed. Prints, per parameter, the worst
error over the seeds against the goal, and how many seeds have the error within 3σ (and 2σ); then the
dead-reckoning drift without GPS (DVL + attitude, over the whole run, final horizontal error / distance
travelled) with the file's mounts, the calibrated ones and the true ones.

    python bench/sensor_calibration_bench.py --seeds 20 [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEG = math.pi / 180.0

#: The injected errors (the calibration check of docs/sensor_calibration.md) and the goals: parameter -> (truth, goal on |error|).
INJECTED = {"dvl_rpy_rad": (0.5 * DEG, 1.0 * DEG, 2.0 * DEG), "dvl_scale": 0.01, "dvl_time_offset_s": 0.15,
            "gps_lever_arm_m": (0.15, 0.0, 0.0), "depth_offset_m": 0.2}


def truths(vehicle) -> dict:
    from mvp_gnc.calibration.sensors import _sensor

    gps = _sensor(vehicle, "gps").mount.position_m
    dvl = _sensor(vehicle, "dvl").mount.position_m
    r, p, y = INJECTED["dvl_rpy_rad"]
    arm = INJECTED["gps_lever_arm_m"]
    return {"dvl.roll": (r, None), "dvl.pitch": (p, 0.2 * DEG), "dvl.yaw": (y, 0.1 * DEG),
            "dvl.scale": (INJECTED["dvl_scale"], 0.001), "dvl.time_offset": (INJECTED["dvl_time_offset_s"], 0.02),
            "dvl.lever_arm_x": (dvl[0], None), "dvl.lever_arm_y": (dvl[1], None), "dvl.lever_arm_z": (dvl[2], None),
            "gps.lever_arm_x": (gps[0] + arm[0], 0.03), "gps.lever_arm_y": (gps[1] + arm[1], 0.03),
            "gps.lever_arm_z": (gps[2] + arm[2], None), "depth.offset": (INJECTED["depth_offset_m"], 0.02),
            "depth.scale": (0.0, None)}


def drift(res, inputs: dict, **mounting) -> float:
    """Final horizontal DR error / distance travelled, %, of DVL + attitude dead reckoning."""
    from mvp_gnc.calibration import dead_reckon

    t, p = dead_reckon(inputs, **mounting)
    raw = res.log.raw
    tt, x, y = raw["time_s"], raw["state"][:, 0], raw["state"][:, 1]
    start = np.array([np.interp(t[0], tt, x), np.interp(t[0], tt, y)])
    end = np.array([np.interp(t[-1], tt, x), np.interp(t[-1], tt, y)])
    step = np.hypot(np.diff(x), np.diff(y))
    keep = (tt[1:] >= t[0]) & (tt[1:] <= t[-1])
    travelled = float(np.sum(step[keep]))
    err = np.hypot(*(start + p[-1, :2] - end))
    return 100.0 * float(err) / travelled


def one_seed(seed: int, vehicle_path: Path) -> dict:
    from mvp_gnc import MountErrors, load_vehicle
    from mvp_gnc.calibration import calibrate_sensors, prepare_inputs
    from mvp_gnc.calibration.maneuver import simulate_calibration_run

    errors = MountErrors(dvl_rpy_rad=INJECTED["dvl_rpy_rad"], dvl_scale=INJECTED["dvl_scale"],
                         dvl_time_offset_s=INJECTED["dvl_time_offset_s"], gps_lever_arm_m=INJECTED["gps_lever_arm_m"],
                         depth_offset_m=INJECTED["depth_offset_m"])
    vehicle = load_vehicle(str(vehicle_path))
    t0 = time.perf_counter()
    res, streams = simulate_calibration_run(vehicle_path, errors, seed=seed)
    t_sim = time.perf_counter() - t0
    t0 = time.perf_counter()
    cal = calibrate_sensors(streams, vehicle)
    t_cal = time.perf_counter() - t0
    truth = truths(vehicle)
    out = {"seed": seed, "sim_s": t_sim, "calibrate_s": t_cal, "log_s": float(res.log.raw["time_s"][-1]),
           "params": {}, "residuals": cal.residual_rms()}
    for p in cal.parameters:
        if p["name"] in truth:
            out["params"][p["name"]] = {"estimate": p["estimate"], "std": p["std"], "error": p["estimate"] - truth[p["name"]][0],
                                        "status": p["status"]}
    inputs = prepare_inputs(streams, vehicle, ("dvl",))
    est = {p["name"]: p["estimate"] for p in cal.parameters}
    s_dvl = [s for s in vehicle.sensors if str(s.type).endswith("dvl")][0]
    out["drift_file_pct"] = drift(res, inputs)
    out["drift_calibrated_pct"] = drift(res, inputs, rpy_error_rad=(est["dvl.roll"], est["dvl.pitch"], est["dvl.yaw"]),
                                        scale=est["dvl.scale"], time_offset_s=est["dvl.time_offset"],
                                        lever_arm_m=(est["dvl.lever_arm_x"], est["dvl.lever_arm_y"], est["dvl.lever_arm_z"]))
    out["drift_true_pct"] = drift(res, inputs, rpy_error_rad=INJECTED["dvl_rpy_rad"], scale=INJECTED["dvl_scale"],
                                  time_offset_s=INJECTED["dvl_time_offset_s"], lever_arm_m=tuple(s_dvl.mount.position_m))
    return out


def report(runs: list, vehicle) -> str:
    truth = truths(vehicle)
    n = len(runs)
    unit = {"rad": (1 / DEG, "deg")}
    lines = [f"sensor calibration, {n} seeds (ALPHA, calibration mission, injected: DVL roll/pitch/yaw 0.5/1/2 deg, "
             "scale +1 %, GNSS lever arm +0.15 m x, depth offset 0.2 m, DVL time offset 0.15 s)",
             f"  log {np.mean([r['log_s'] for r in runs]):.0f} s per run; calibration {np.mean([r['calibrate_s'] for r in runs]):.2f} s "
             f"mean, {max(r['calibrate_s'] for r in runs):.2f} s worst",
             f"  {'parameter':<17} {'worst |error|':>14} {'goal':>9} {'mean sigma':>11} {'<=3 sigma':>10} {'<=2 sigma':>10}  verdict"]
    for name, (_, goal) in truth.items():
        errs = np.array([r["params"][name]["error"] for r in runs if name in r["params"]])
        sig = np.array([r["params"][name]["std"] for r in runs if name in r["params"]])
        if errs.size == 0 or not np.any(sig > 0):  # held at the file's value (not estimated)
            lines.append(f"  {name:<17} {'held at the file value (not estimated by default)':>50}")
            continue
        if name.startswith("dvl.") and name[4:] in ("roll", "pitch", "yaw"):
            f, u = 1 / DEG, "deg"
        elif name.endswith("scale"):
            f, u = 100.0, "%"
        elif name.endswith("time_offset"):
            f, u = 1000.0, "ms"
        else:
            f, u = 100.0, "cm"
        worst = float(np.max(np.abs(errs)))
        in3 = int(np.sum(np.abs(errs) <= 3 * sig))
        in2 = int(np.sum(np.abs(errs) <= 2 * sig))
        verdict = ("goal met" if goal is not None and worst <= goal else
                   "OVER goal" if goal is not None else "(no goal: within 2 sigma in %d/%d)" % (in2, n))
        lines.append(f"  {name:<17} {f * worst:>10.3g} {u:<3} {(f * goal if goal else float('nan')):>9.3g} "
                     f"{f * float(np.mean(sig)):>11.3g} {in3:>7}/{n:<2} {in2:>7}/{n:<2}  {verdict}")
    d = {k: np.array([r[k] for r in runs]) for k in ("drift_file_pct", "drift_calibrated_pct", "drift_true_pct")}
    lines.append("  dead-reckoning drift without GPS (DVL + attitude over the whole calibration run, the same run the "
                 "mounts were calibrated on; final horizontal error / distance travelled), mean (worst):")
    lines.append(f"    file mounts {np.mean(d['drift_file_pct']):.3f} % ({np.max(d['drift_file_pct']):.3f}), calibrated "
                 f"{np.mean(d['drift_calibrated_pct']):.3f} % ({np.max(d['drift_calibrated_pct']):.3f}), true mounts "
                 f"{np.mean(d['drift_true_pct']):.3f} % ({np.max(d['drift_true_pct']):.3f})")
    ratio = (np.mean(d["drift_calibrated_pct"]) - np.mean(d["drift_true_pct"])) / np.mean(d["drift_true_pct"])
    lines.append(f"    calibrated vs true mounts: {100 * ratio:+.0f} % (goal: within 10 %)")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--vehicle", default=str(ROOT / "examples/alpha/vehicle.yaml"))
    ap.add_argument("--json", help="write the per-seed results here")
    ap.add_argument("--from-json", help="print the report of results written by --json (no runs)")
    args = ap.parse_args(argv)
    from mvp_gnc import load_vehicle

    if args.from_json:
        print(report(json.loads(Path(args.from_json).read_text()), load_vehicle(args.vehicle)))
        return 0

    runs = []
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        runs.append(one_seed(seed, Path(args.vehicle)))
        r = runs[-1]
        print(f"seed {seed}: yaw err {r['params']['dvl.yaw']['error'] / DEG:+.3f} deg, time err "
              f"{1000 * r['params']['dvl.time_offset']['error']:+.1f} ms, sim {r['sim_s']:.0f} s, "
              f"cal {r['calibrate_s']:.2f} s", file=sys.stderr, flush=True)
        if args.json:
            Path(args.json).write_text(json.dumps(runs, indent=1))
    print(report(runs, load_vehicle(args.vehicle)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
