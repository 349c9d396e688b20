"""Sim-to-sim figures of the identification: logs made by the project's simulator flying the
excitation missions of ``mvp-gnc excite`` (closed loop, sensor noise and the EKF on, random setpoint
steps), identified from the estimated state and the
thruster commands, compared with the simulator's own parameters.

``python -m mvp_gnc.tuning.figures [--seeds 10]`` prints, per vehicle and DOF, the worst relative
error over the seeds of the inertia and of the damping force at two speeds, and the time per fit;
``--timing`` the time to identify one DOF from a 10 min log.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from typing import Sequence, Union

import numpy as np

from .. import load_vehicle
from ..analysis.logs import VELOCITY, read_project_log
from .identify import damping_force, identify

#: Per vehicle: the control mode, the excitation missions flown (per mission, the DOFs stepped and
#: their setpoint ranges, SI), the DOF groups identified and the two speeds at which the damping
#: force is compared. BlueROV2's yaw flies a mission of its own: its yaw damping at 0.15 rad/s
#: (0.034 N m) is a quarter of the Munk moment (Y_vdot - X_udot) u v at u v = 0.2 m^2/s^2, so with
#: surge and sway stepped at the same time a 0.4 % error in the fitted surge inertia moves the yaw
#: damping force by 10 % (seed 2 of the one-mission design). Excite weakly damped DOFs alone.
CASES = {
    "alpha": {"mode": "flight", "missions": [{"u": (0.2, 1.6), "yaw": (-1.2, 1.2)}],
              "groups": [["u"], ["r"]], "speeds": {"u": (0.5, 1.2), "r": (0.2, 0.4)}},
    "bluerov2_heavy": {"mode": "velocity",
                       "missions": [{"u": (-0.5, 0.7), "v": (-0.4, 0.4), "w": (-0.3, 0.3)}, {"r": (-0.5, 0.5)}],
                       "groups": [["u"], ["v"], ["w"], ["r"]],
                       "speeds": {"u": (0.2, 0.5), "v": (0.15, 0.3), "w": (0.1, 0.25), "r": (0.15, 0.4)}},
}


def excitation_logs(vehicle_file: Union[str, Path], case: dict, seed: int, duration_s: float = 240.0,
                    hold_s: float = 6.0) -> list:
    """The logs of the case's excitation missions, each written by :mod:`mvp_gnc.tuning.excite`
    (``steps`` of its DOFs within its ranges, levels drawn with ``seed``, held 0.6-1.4 x ``hold_s``
    for ``duration_s`` s) and flown by the simulator as a vehicle flies it: the helm's
    ``setpoint_schedule``, EKF navigation on the vehicle's simulated sensors (mission k seeded
    ``seed + 100 k``). One SimulatedLoop log per mission, in the order of ``case["missions"]``."""
    from .. import missions
    from .excite import write_excitation_mission

    out = []
    with tempfile.TemporaryDirectory() as d:
        for k, ranges in enumerate(case["missions"]):
            path, _ = write_excitation_mission(vehicle_file, list(ranges), Path(d) / f"excite_{k}.yaml",
                                               signal="steps", seed=seed, ranges=ranges, mode=case["mode"],
                                               duration_s=duration_s, hold_s=hold_s)
            out.append(missions.run_mission(path, navigation="ekf", nav_seed=seed + 100 * k).log)
    return out


def excitation_signals(vehicle_file: Union[str, Path], case: dict, seed: int, duration_s: float = 240.0) -> list:
    """:func:`excitation_logs` read as a vehicle's logs (the estimate and the thruster commands,
    through the project's CSV): one Signals per mission, for ``identify``."""
    vehicle = load_vehicle(str(vehicle_file))
    with tempfile.TemporaryDirectory() as d:
        return [read_project_log(log.to_csv(Path(d) / f"log_{k}.csv"), vehicle)
                for k, log in enumerate(excitation_logs(vehicle_file, case, seed, duration_s))]


def truth(vehicle, dof: str) -> dict:
    i = VELOCITY.index(dof)
    rb = [vehicle.body.mass_kg] * 3 + list(np.diag(np.asarray(vehicle.body.inertia_kg_m2)))
    h = vehicle.hydrodynamics
    return {"inertia": rb[i] + float(np.asarray(h.added_mass)[i, i]),
            "linear_damping": float(np.asarray(h.linear_damping)[i, i]),
            "quadratic_damping": float(np.asarray(h.quadratic_damping)[i, i])}


def sim_to_sim(name: str, seeds: Sequence[int], examples: Path, duration_s: float = 240.0) -> list:
    """Rows (seed, dof, inertia error, damping errors at the two speeds, sigmas, seconds)."""
    vehicle_file = examples / name / "vehicle.yaml"
    vehicle = load_vehicle(str(vehicle_file))
    case = CASES[name]
    rows = []
    for seed in seeds:
        ident = identify(excitation_signals(vehicle_file, case, seed, duration_s), vehicle, case["groups"])
        for g in ident.groups:
            m = g.result.model
            for k, dof in enumerate(g.dofs):
                t = truth(vehicle, dof)
                errs = [abs(m.inertia[k] - t["inertia"]) / t["inertia"]]
                for s in case["speeds"][dof]:
                    want = damping_force(t["linear_damping"], t["quadratic_damping"], s)
                    got = damping_force(m.linear_damping[k], m.quadratic_damping[k], s)
                    errs.append(abs(got - want) / abs(want))
                names = list(g.result.names)
                sig_l = float(g.result.sigma[names.index(f"Dl_{dof}")])
                corr = float(np.asarray(g.result.correlation)[names.index(f"Dl_{dof}"), names.index(f"Dq_{dof}")])
                rows.append({"seed": seed, "dof": dof, "inertia_err": errs[0], "damping_err": errs[1:],
                             "Dl": float(m.linear_damping[k]), "Dl_sigma": sig_l, "Dl_Dq_corr": corr,
                             "nrmse": g.nrmse_validation.get(dof), "seconds": g.seconds})
    return rows


def timing(examples: Path, duration_s: float = 600.0) -> None:
    """Prints the time of one DOF's fit (one sweep) from a ``duration_s`` log of each vehicle."""
    for name, dof in (("alpha", "u"), ("bluerov2_heavy", "w")):
        vehicle_file = examples / name / "vehicle.yaml"
        sig = excitation_signals(vehicle_file, CASES[name], 7, duration_s)[0]  # the mission that steps dof
        g = identify([sig], load_vehicle(str(vehicle_file)), [[dof]], passes=1).groups[0]
        fitted = sum(e - b for b, e in g.fit_segments) * sig.dt_s
        print(f"{name} {dof}: {g.seconds:.2f} s to fit {fitted:.0f} s of a {duration_s:.0f} s log "
              f"({g.result.iterations} iterations), held-out NRMSE {g.nrmse_validation[dof]:.4f}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--timing", action="store_true", help="only the time of one DOF from a 10 min log")
    p.add_argument("--vehicles", default="alpha,bluerov2_heavy")
    p.add_argument("--duration", type=float, default=240.0)
    p.add_argument("--examples", default=str(Path(__file__).resolve().parents[3] / "examples"))
    a = p.parse_args(argv)
    examples = Path(a.examples)
    if not (examples / "alpha").is_dir():
        examples = Path.cwd() / "examples"
    if a.timing:
        timing(examples)
        return 0
    for name in a.vehicles.split(","):
        t0 = time.perf_counter()
        rows = sim_to_sim(name, range(a.seeds), examples, a.duration)
        print(f"{name}: {a.seeds} seeds, {len(CASES[name]['missions'])} excitation mission(s) of {a.duration:.0f} s "
              f"each ({time.perf_counter() - t0:.0f} s)")
        v = load_vehicle(str(examples / name / "vehicle.yaml"))
        for dof in dict.fromkeys(r["dof"] for r in rows):
            rr = [r for r in rows if r["dof"] == dof]
            t = truth(v, dof)
            sp = CASES[name]["speeds"][dof]
            print(f"  {dof}: worst |err| inertia {100 * max(r['inertia_err'] for r in rr):.2f} %, damping force "
                  f"at {sp[0]:g} {100 * max(r['damping_err'][0] for r in rr):.2f} %, at {sp[1]:g} "
                  f"{100 * max(r['damping_err'][1] for r in rr):.2f} %; Dl true {t['linear_damping']:g}, "
                  f"fitted {np.mean([r['Dl'] for r in rr]):.3g} +- {np.mean([r['Dl_sigma'] for r in rr]):.2g} "
                  f"(corr Dl/Dq {np.mean([r['Dl_Dq_corr'] for r in rr]):+.2f}); held-out NRMSE "
                  f"{np.mean([r['nrmse'] for r in rr if r['nrmse'] is not None]):.3f}; fit "
                  f"{max(r['seconds'] for r in rr):.2f} s max")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
