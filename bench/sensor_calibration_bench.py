"""The sensor-calibration check with known truth: the calibration mission flown in the simulator
(ALPHA, its presets' white noise; the presets' per-run constant errors off so that the injected ones
are the only ones) with the mounting errors injected into the simulated sensors — DVL yaw 2°, pitch
1°, roll 0.5°, scale +1 %, GNSS lever arm off by 0.15 m (x), depth offset 0.2 m, DVL time offset
0.15 s, the magnetometer's hard iron 30 % of the Earth's field and soft iron 10 % (the spectral norm
of W − I) and its mount off by (0.5, −1, 2)°, the IMU flown mounted off by (0.4, −0.6, 1)° (a copy of
the vehicle file) with the turn-on biases the simulator draws per seed — then ``calibrate_sensors``
(dvl, gnss, depth, imu, mag; the Earth's rate off: the simulator neglects it) on the raw streams,
per seed. Prints, per parameter, the worst error over the seeds against the goal,
and how many seeds have the error within 3σ (and 2σ); then the dead-reckoning drift without GPS (DVL
+ attitude, over the whole run, final horizontal error / distance travelled) with the file's mounts,
the calibrated ones and the true ones; then the magnetometer's heading error against the true
heading: the calibration's own (the calibrated model applied to the noise-free field, the true
tilt) and per sample (the noisy samples, the AHRS's roll and pitch), RMS per seed, worst of the seeds.

    python bench/sensor_calibration_bench.py --seeds 20 [--json out.json] [--gnss-noise H,V] [--spin-turns N]

``--spin-turns N`` flies the calibration mission with N turns in place at each end (default 24):
the GNSS lever arm's σ falls as 1.5 m / √N_eff with every fix of a turn in place
(docs/sensor_calibration.md: the default 24 turns for about 1.1 cm with ALPHA's receiver, 4 for the
shorter run of before, 1.85 cm).

The drift is also printed through the vehicle file ``write_vehicle`` writes (its DVL mount and
``calibration``, observed values only), loaded back.

``--timing`` times the calibration (dvl, gnss, depth, mag; imu too in the first window, which holds
the still segment) of each 30 min window of one seed's log (the time goal: a 30 min log in under
10 s).

``--gnss-noise H,V`` flies the same run with another GNSS receiver (1σ horizontal and vertical
white noise, m; ALPHA's file has 1.5 and 3.0): the GNSS lever arm and the depth offset are read
against the fixes, so their σ scale with the receiver's noise (an RTK receiver: 0.02,0.04).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Optional

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEG = math.pi / 180.0

#: The injected errors (the calibration check of docs/sensor_calibration.md) and the goals: parameter -> (truth, goal on |error|).
INJECTED = {"dvl_rpy_rad": (0.5 * DEG, 1.0 * DEG, 2.0 * DEG), "dvl_scale": 0.01, "dvl_time_offset_s": 0.15,
            "gps_lever_arm_m": (0.15, 0.0, 0.0), "depth_offset_m": 0.2,
            # the magnetometer: hard iron 30 % of the field (direction fixed), soft iron of spectral norm 0.1
            "mag_hard_iron_fraction": 0.30, "mag_hard_iron_direction": (0.6, -0.5, 0.62),
            "mag_soft_iron": ((0.0811, 0.0405, -0.027), (0.0405, -0.0676, 0.0338), (-0.027, 0.0338, 0.0541)),
            "mag_rpy_rad": (0.5 * DEG, -1.0 * DEG, 2.0 * DEG),
            # the IMU's mount: flown with the file's mount followed by this rotation (a copy of the
            # vehicle file), calibrated with the file's
            "imu_rpy_rad": (0.4 * DEG, -0.6 * DEG, 1.0 * DEG)}
#: The goal on the magnetometer's heading error after calibration, RMS, worst over the seeds.
HEADING_GOAL_RAD = 0.5 * DEG


def mag_hard_iron_T() -> np.ndarray:
    from mvp_gnc import _core

    f = _core.simulation.earth_magnetic_field(55.7, 12.6, 0.0, _core.runtime.SIMULATED_MAGNETIC_EPOCH)["total_T"]
    d = np.asarray(INJECTED["mag_hard_iron_direction"], dtype=float)
    return INJECTED["mag_hard_iron_fraction"] * f * d / np.linalg.norm(d)


def truths(vehicle, biases: Optional[dict] = None) -> dict:
    """parameter -> (truth, goal); ``biases``: the IMU's turn-on biases of the seed
    (``imu_truth_biases``; the report's rows without them read the first run's)."""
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
            "depth.scale": (0.0, None), **mag_truths(), **imu_truths(biases)}


def imu_truths(biases: Optional[dict]) -> dict:
    out = {}
    for key, unit in (("gyro_bias", "rad_s"), ("accel_bias", "m_s2")):
        for i, a in enumerate("xyz"):
            out[f"imu.{key}_{a}"] = (float(biases[f"{key}_{unit}"][i]) if biases else float("nan"), None)
    for i, a in enumerate(("roll", "pitch", "yaw")):
        out[f"imu.{a}"] = (INJECTED["imu_rpy_rad"][i], None)
    return out


def with_imu_mount_error(vehicle_path: Path) -> Path:
    """A copy of the vehicle file (a temporary directory) whose IMU mount is the file's followed by
    INJECTED["imu_rpy_rad"]: the vehicle the simulator flies (the calibration gets the file's)."""
    import tempfile

    import yaml

    from mvp_gnc.calibration.sensors import rotation_from_rpy, rpy_from_rotation

    doc = yaml.safe_load(Path(vehicle_path).read_text())
    imu = [e for e in doc.get("sensors", []) if e.get("type") == "imu"][0]
    r = rotation_from_rpy(np.asarray(imu["mount"].get("rpy_rad", [0.0, 0.0, 0.0]), dtype=float))[0]
    imu["mount"]["rpy_rad"] = [float(x) for x in rpy_from_rotation(r @ rotation_from_rpy(INJECTED["imu_rpy_rad"])[0])[0]]
    out = Path(tempfile.mkdtemp(prefix="mvp-cal-bench-")) / Path(vehicle_path).name
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


def mag_truths() -> dict:
    h = mag_hard_iron_T()
    d = np.asarray(INJECTED["mag_soft_iron"], dtype=float)
    out = {f"magnetometer.hard_iron_{a}": (float(h[i]), None) for i, a in enumerate("xyz")}
    for name, (i, j) in zip(("xx", "yy", "zz", "xy", "xz", "yz"), ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))):
        out[f"magnetometer.soft_iron_{name}"] = (float(d[i, j]), None)
    for i, a in enumerate(("roll", "pitch", "yaw")):
        out[f"magnetometer.{a}"] = (INJECTED["mag_rpy_rad"][i], None)
    return out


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


def drift_through_written_file(res, streams, cal, vehicle_path: Path) -> float:
    """drift() with the DVL mount and reading calibration of the vehicle file write_vehicle makes
    from ``cal`` (a copy of ``vehicle_path``), loaded back."""
    import shutil
    import tempfile

    from mvp_gnc import load_vehicle
    from mvp_gnc.calibration import prepare_inputs, write_vehicle
    from mvp_gnc.calibration.sensors import _sensor

    with tempfile.TemporaryDirectory(prefix="mvp-cal-bench-") as tmp:
        target = Path(tmp) / Path(vehicle_path).name
        shutil.copy(vehicle_path, target)
        write_vehicle(cal, target, logs=[streams.source])
        written = load_vehicle(str(target))
    c = _sensor(written, "dvl").calibration
    return drift(res, prepare_inputs(streams, written, ("dvl",)), scale=c.scale_factor - 1.0,
                 time_offset_s=c.time_offset_s)


def with_gnss_noise(vehicle_path: Path, noise: str) -> Path:
    """A copy of the vehicle file (in a temporary directory: a vehicle file names no other file)
    whose GNSS entries have the given ``H,V`` noise (m)."""
    import tempfile

    import yaml

    try:
        h, v = (float(x) for x in noise.split(","))
    except ValueError:
        raise SystemExit(f"--gnss-noise = {noise!r}: expected H,V in metres, e.g. 0.02,0.04") from None
    doc = yaml.safe_load(vehicle_path.read_text())
    gps = [s for s in doc.get("sensors", []) if s.get("type") == "gps"]
    if not gps:
        raise SystemExit(f"{vehicle_path}: no GNSS (type: gps) in sensors")
    for s in gps:
        s.pop("preset", None)
        s["specs"] = {**s.get("specs", {}), "horizontal_noise_m": h, "vertical_noise_m": v}
    out = Path(tempfile.mkdtemp(prefix="mvp-cal-bench-")) / f"{vehicle_path.stem}_gnss_{h:g}_{v:g}.yaml"
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


def timing(seed: int, vehicle_path: Path, window_s: float = 1800.0, mission: Optional[dict] = None) -> str:
    """The wall time of ``calibrate_sensors`` (dvl, gnss, depth, mag) on each whole window of
    window_s of one seed's calibration log (the streams cut to the window)."""
    import os

    from mvp_gnc import _core, load_vehicle
    from mvp_gnc.analysis.logs import SensorStreams
    from mvp_gnc.calibration import calibrate_sensors
    from mvp_gnc.calibration.maneuver import simulate_calibration_run

    _, streams = simulate_calibration_run(vehicle_path, injected_errors(), seed=seed, **(mission or {}))
    vehicle = load_vehicle(str(vehicle_path))
    end = max(float(d["time_s"][-1]) for d in streams.streams.values() if len(d["time_s"]))
    lines = [f"calibration time per {window_s / 60:.0f} min window (seed {seed}, dvl+gnss+depth+mag; "
             f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs at the start):"]
    a = 0.0
    while a + window_s <= end:
        cut = {k: {kk: vv[(d["time_s"] >= a) & (d["time_s"] < a + window_s)] for kk, vv in d.items()}
               for k, d in streams.streams.items()}
        w = SensorStreams(cut, streams.datum, f"{streams.source} [{a:.0f}, {a + window_s:.0f}) s", streams.magnetic_field)
        # the imu group where the window holds the still segment (the run's start)
        groups = ("dvl", "gnss", "depth", "mag") + (("imu",) if a == 0.0 else ())
        t0 = time.perf_counter()
        calibrate_sensors(w, vehicle, groups, year=_core.runtime.SIMULATED_MAGNETIC_EPOCH, earth_rate=False)
        lines.append(f"  [{a:.0f}, {a + window_s:.0f}) s, {'+'.join(groups)}: {time.perf_counter() - t0:.2f} s "
                     "(goal < 10 s)")
        a += window_s
    return "\n".join(lines)


def injected_errors():
    """The injected errors as a ``mvp_gnc.MountErrors``."""
    from mvp_gnc import MountErrors

    return MountErrors(dvl_rpy_rad=INJECTED["dvl_rpy_rad"], dvl_scale=INJECTED["dvl_scale"],
                       dvl_time_offset_s=INJECTED["dvl_time_offset_s"], gps_lever_arm_m=INJECTED["gps_lever_arm_m"],
                       depth_offset_m=INJECTED["depth_offset_m"], mag_rpy_rad=INJECTED["mag_rpy_rad"],
                       mag_hard_iron_T=mag_hard_iron_T(), mag_soft_iron=np.asarray(INJECTED["mag_soft_iron"]))


def one_seed(seed: int, vehicle_path: Path, mission: Optional[dict] = None) -> dict:
    from mvp_gnc import load_vehicle
    from mvp_gnc.calibration import calibrate_sensors, prepare_inputs
    from mvp_gnc.calibration.maneuver import simulate_calibration_run

    from mvp_gnc.calibration.imu import imu_truth_biases

    errors = injected_errors()
    vehicle = load_vehicle(str(vehicle_path))
    flown = with_imu_mount_error(vehicle_path)
    t0 = time.perf_counter()
    res, streams = simulate_calibration_run(flown, errors, seed=seed, **(mission or {}))
    t_sim = time.perf_counter() - t0
    t0 = time.perf_counter()
    from mvp_gnc import _core

    # The magnetic model (where installed) at the simulator's epoch, so that both see one field.
    # earth_rate off: the simulator neglects the Earth's rotation.
    cal = calibrate_sensors(streams, vehicle, ("dvl", "gnss", "depth", "imu", "mag"), year=_core.runtime.SIMULATED_MAGNETIC_EPOCH,
                            earth_rate=False)
    t_cal = time.perf_counter() - t0
    biases = imu_truth_biases(load_vehicle(str(flown)), seed)
    truth = truths(vehicle, biases)
    out = {"seed": seed, "mission": dict(mission or {}), "sim_s": t_sim, "calibrate_s": t_cal, "log_s": float(res.log.raw["time_s"][-1]),
           "params": {}, "residuals": cal.residual_rms(),
           "imu_truth": {k: np.asarray(v).tolist() for k, v in biases.items()},
           "depth_gnss": {k: cal.parameter("depth.offset").get(k) for k in ("gnss_estimate", "gnss_std")}}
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
    # The same through the vehicle file calibrate-sensors writes (observed values only: a weak one
    # keeps the file's): its DVL mount and its `calibration` (scale factor, time offset), reloaded.
    out["drift_written_pct"] = drift_through_written_file(res, streams, cal, vehicle_path)
    out.update(heading_errors(res, streams, cal, vehicle))
    return out


def heading_errors(res, streams, cal, vehicle) -> dict:
    """The magnetometer's heading error against the true heading, RMS (rad): the calibration's own
    (the noise-free field of the true mount, iron and attitude, corrected with the estimates and
    levelled with the true roll and pitch) before and after, and per sample (the recorded samples
    levelled with the AHRS's roll and pitch, as the vehicle would) after."""
    from mvp_gnc.calibration import heading_from_magnetometer
    from mvp_gnc.calibration.sensors import _sensor, rotation_from_rpy, rpy_from_rotation

    g = cal.magnetometer
    t = np.asarray(g["time_s"])
    raw = res.log.raw
    rpy_true = np.column_stack([np.interp(t, raw["time_s"], np.unwrap(raw["state"][:, 3 + j])) for j in range(3)])
    r_true = rotation_from_rpy(rpy_true)
    s_mag = _sensor(vehicle, "magnetometer")
    r_mount = s_mag.mount.rotation @ rotation_from_rpy(INJECTED["mag_rpy_rad"])[0]
    w = np.eye(3) + np.asarray(INJECTED["mag_soft_iron"])
    b_ned = np.asarray(streams.magnetic_field["field_ned_T"])
    clean = np.einsum("ij,njk,k->ni", w @ r_mount.T, np.transpose(r_true, (0, 2, 1)), b_ned) + mag_hard_iron_T()
    d = g["reference"]["declination_rad"]
    wrap = lambda a: (a + np.pi) % (2 * np.pi) - np.pi  # noqa: E731
    rms = lambda a: float(np.sqrt(np.mean(wrap(a) ** 2)))  # noqa: E731
    after = heading_from_magnetometer(clean, rpy_true, g["correction"], g["hard_iron_T"], g["mount_rpy_rad"], d)
    before = heading_from_magnetometer(clean, rpy_true, np.eye(3), np.zeros(3), s_mag.mount.rpy, d)
    ahrs_rpy = np.column_stack([np.interp(t, streams.streams["ahrs"]["time_s"],
                                          np.unwrap(streams.streams["ahrs"]["rpy"][:, j])) for j in range(3)])
    s_ahrs = _sensor(vehicle, "ahrs")
    body = rpy_from_rotation(rotation_from_rpy(ahrs_rpy) @ s_ahrs.mount.rotation.T)
    noisy = heading_from_magnetometer(g["raw_T"], body, g["correction"], g["hard_iron_T"], g["mount_rpy_rad"], d)
    return {"heading_calibration_before_rad": rms(before - rpy_true[:, 2]),
            "heading_calibration_after_rad": rms(after - rpy_true[:, 2]),
            "heading_sample_after_rad": rms(noisy - rpy_true[:, 2])}


def report(runs: list, vehicle) -> str:
    truth = truths(vehicle)
    n = len(runs)
    unit = {"rad": (1 / DEG, "deg")}
    options = ", ".join(f"{k}={v}" for k, v in runs[0].get("mission", {}).items()) or "defaults"
    lines = [f"sensor calibration, {n} seeds (ALPHA, calibration mission ({options}), injected: DVL roll/pitch/yaw 0.5/1/2 deg, "
             "scale +1 %, GNSS lever arm +0.15 m x, depth offset 0.2 m, DVL time offset 0.15 s; magnetometer hard "
             "iron 30 % of the field, soft iron 10 %, mount 0.5/-1/2 deg; IMU mount 0.4/-0.6/1 deg; the IMU's "
             "turn-on biases as the simulator draws them per seed)",
             f"  log {np.mean([r['log_s'] for r in runs]):.0f} s per run; calibration {np.mean([r['calibrate_s'] for r in runs]):.2f} s "
             f"mean, {max(r['calibrate_s'] for r in runs):.2f} s worst",
             f"  {'parameter':<17} {'worst |error|':>14} {'goal':>9} {'mean sigma':>11} {'<=3 sigma':>10} {'<=2 sigma':>10}  verdict"]
    for name, (_, goal) in truth.items():
        errs = np.array([r["params"][name]["error"] for r in runs if name in r["params"]])
        sig = np.array([r["params"][name]["std"] for r in runs if name in r["params"]])
        if errs.size == 0 or not np.any(sig > 0):  # held at the file's value (not estimated)
            lines.append(f"  {name:<17} {'held at the file value (not estimated by default)':>50}")
            continue
        if name.split(".")[-1] in ("roll", "pitch", "yaw"):
            f, u = 1 / DEG, "deg"
        elif ".gyro_bias_" in name:
            f, u = 3600 / DEG, "deg/h"
        elif ".accel_bias_" in name:
            f, u = 1000 / 9.80665, "mg"
        elif ".hard_iron_" in name:
            f, u = 1e6, "uT"
        elif ".soft_iron_" in name:
            f, u = 100.0, "%"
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
    lines += imu_lines(runs, vehicle)
    d = {k: np.array([r[k] for r in runs]) for k in ("drift_file_pct", "drift_calibrated_pct", "drift_true_pct")}
    lines.append("  dead-reckoning drift without GPS (DVL + attitude over the whole calibration run, the same run the "
                 "mounts were calibrated on; final horizontal error / distance travelled), mean (worst):")
    lines.append(f"    file mounts {np.mean(d['drift_file_pct']):.3f} % ({np.max(d['drift_file_pct']):.3f}), calibrated "
                 f"{np.mean(d['drift_calibrated_pct']):.3f} % ({np.max(d['drift_calibrated_pct']):.3f}), true mounts "
                 f"{np.mean(d['drift_true_pct']):.3f} % ({np.max(d['drift_true_pct']):.3f})")
    ratio = (np.mean(d["drift_calibrated_pct"]) - np.mean(d["drift_true_pct"])) / np.mean(d["drift_true_pct"])
    lines.append(f"    calibrated vs true mounts: {100 * ratio:+.0f} % (goal: within 10 %)")
    if all("drift_written_pct" in r for r in runs):
        w = np.array([r["drift_written_pct"] for r in runs])
        lines.append(f"    through the written vehicle file (its DVL mount and calibration: observed values only): "
                     f"{np.mean(w):.3f} % ({np.max(w):.3f}), "
                     f"{100 * (np.mean(w) - np.mean(d['drift_true_pct'])) / np.mean(d['drift_true_pct']):+.0f} % vs true")
    if all("heading_calibration_after_rad" in r for r in runs):
        h = {k: np.degrees([r[k] for r in runs]) for k in ("heading_calibration_before_rad", "heading_calibration_after_rad",
                                                            "heading_sample_after_rad")}
        worst = float(np.max(h["heading_calibration_after_rad"]))
        lines.append("  magnetometer heading error vs the true heading, RMS over each run, mean (worst of the seeds):")
        lines.append(f"    calibration's own (noise-free field, true tilt): uncalibrated {np.mean(h['heading_calibration_before_rad']):.2f} deg "
                     f"({np.max(h['heading_calibration_before_rad']):.2f}), calibrated {np.mean(h['heading_calibration_after_rad']):.3f} deg "
                     f"({worst:.3f}): goal < {np.degrees(HEADING_GOAL_RAD):.1f} deg worst: "
                     + ("goal met" if worst < np.degrees(HEADING_GOAL_RAD) else "OVER goal"))
        lines.append(f"    per sample (the noisy samples levelled with the AHRS's roll and pitch), calibrated "
                     f"{np.mean(h['heading_sample_after_rad']):.2f} deg ({np.max(h['heading_sample_after_rad']):.2f}): "
                     "the sensors' white noise, which a filter averages")
    return "\n".join(lines)


def imu_lines(runs: list, vehicle) -> list:
    """The IMU's biases against its turn-on σ (worst error of the seeds / σ_turn-on per sensor) and
    the depth zero from the GNSS heights alone (what the floating segment replaced)."""
    from mvp_gnc import _core
    from mvp_gnc.calibration.sensors import _sensor

    if not all("imu_truth" in r for r in runs):
        return []
    spec = _core.simulation.imu_settings(_sensor(vehicle, "imu"))
    out = []
    for key, sig, f, u in (("gyro_bias", spec.gyro_turn_on_bias_rad_s, 3600 / DEG, "deg/h"),
                           ("accel_bias", spec.accel_turn_on_bias_m_s2, 1000 / 9.80665, "mg")):
        errs = np.array([[r["params"][f"imu.{key}_{a}"]["error"] for a in "xyz"] for r in runs])
        worst = float(np.max(np.abs(errs)))
        out.append(f"  imu {key.replace('_', ' ')}: worst |error| {f * worst:.3g} {u} of all axes and seeds against the "
                   f"turn-on sigma {f * sig:.3g} {u}: {100 * worst / sig:.1f} % of it")
    g = [r["depth_gnss"] for r in runs if r.get("depth_gnss", {}).get("gnss_estimate") is not None]
    if g:
        e = np.array([x["gnss_estimate"] - INJECTED["depth_offset_m"] for x in g])
        out.append(f"  depth offset from the GNSS heights alone (before the floating segment): worst |error| "
                   f"{100 * np.max(np.abs(e)):.2f} cm, mean sigma {100 * np.mean([x['gnss_std'] for x in g]):.2f} cm")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--vehicle", default=str(ROOT / "examples/alpha/vehicle.yaml"))
    ap.add_argument("--json", help="write the per-seed results here")
    ap.add_argument("--from-json", help="print the report of results written by --json (no runs)")
    ap.add_argument("--timing", action="store_true",
                    help="time the calibration of each 30 min window of one seed's log (--first-seed), no figures")
    ap.add_argument("--gnss-noise", metavar="H,V",
                    help="the GNSS receiver's 1σ horizontal,vertical noise, m (default: the vehicle file's)")
    ap.add_argument("--spin-turns", type=int,
                    help="turns in place at the start and at the end of the calibration mission (default: "
                         "calibration_mission's, 24; the GNSS lever arm's information grows with them)")
    args = ap.parse_args(argv)
    mission = {} if args.spin_turns is None else {"spin_turns": args.spin_turns}
    if args.gnss_noise:
        args.vehicle = str(with_gnss_noise(Path(args.vehicle), args.gnss_noise))
    from mvp_gnc import load_vehicle

    if args.timing:
        print(timing(args.first_seed, Path(args.vehicle), mission=mission))
        return 0
    if args.from_json:
        print(report(json.loads(Path(args.from_json).read_text()), load_vehicle(args.vehicle)))
        return 0

    runs = []
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        runs.append(one_seed(seed, Path(args.vehicle), mission))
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
