#!/usr/bin/env python3
"""Closed-loop and controller figures, C++ beside the numpy reference, in one run.

1. Simulated seconds per second of plant + controller + allocator at 100 Hz control / 1 kHz
   physics (RK4), logging every control cycle, one core (per CPU second of the running thread, and
   per wall-clock second beside it):
   - ours:  mvp::SimulatedLoop::run, the whole loop in C++ (build/py/bench/bench_closed_loop);
   - peer:  the same loop in numpy (bench/numpy_loop.py: tests/oracles/numpy_sim.py plant, numpy_pid.py controller,
            the allocation QP built with numpy and solved by quadprog, curve inversion by numpy.roots).
   The manoeuvre: at rest 2 m deep, hold (surge 0.5 m/s where the mode has u), at 1 s step depth
   +1 m and heading +90 deg, in the first mode of each example vehicle that controls z and yaw.
   The numpy loop flies a shorter run (--numpy-duration) of the same manoeuvre; both figures are
   simulated time over wall time, so the ratio is like for like. As a check that it is the same
   loop, the numpy run's depth and heading are compared with the C++ loop's over the same seconds.
2. Controller step time, ns per call (median): mvp::Controller::step (bench_controller) beside
   NumpyController.step (numpy_pid.py) on the states of the same closed-loop run.

    python bench/run_control_bench.py            full run (about a minute)
    python bench/run_control_bench.py --smoke    tiny run (tests/python/test_bench_smoke.py)
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests" / "oracles"))  # the numpy references
REPO = HERE.parent

import mvp_gnc  # noqa: E402
from numpy_loop import NumpyClosedLoop  # noqa: E402
from numpy_pid import NumpyController  # noqa: E402

VEHICLES = ("alpha", "articulated_auv", "bluerov2_heavy")
GOAL = 2000.0


def run_json(cmd: list[str]) -> list[dict]:
    out = subprocess.run(cmd, check=False, capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({out.returncode}):\n{out.stdout}\n{out.stderr}")
    return [json.loads(l[len("json: "):]) for l in out.stdout.splitlines() if l.startswith("json: ")]


def manoeuvre(vehicle):
    """(mode name, initial state, hold setpoints, step setpoints): as bench_closed_loop.cpp."""
    mode = next((m for m in vehicle.control_modes if "z" in m.dofs and "yaw" in m.dofs),
                vehicle.control_modes[0])
    initial = np.zeros(12)
    initial[2] = 2.0
    hold = {d: (0.5 if d == "u" else float(initial[mvp_gnc.DOF_NAMES.index(d)])) for d in mode.dofs}
    return mode.name, initial, hold, {"z": 3.0, "yaw": math.pi / 2}


def cpp_loop(vehicle, duration: float, control_hz: float = 100.0):
    """The C++ loop's log of the same manoeuvre, through the Python binding (for the agreement check
    and the controller states)."""
    name, initial, hold, step = manoeuvre(vehicle)
    modes = [m.name for m in vehicle.control_modes]
    loop = mvp_gnc.SimulatedLoop(vehicle, control_rate_Hz=control_hz, physics_rate_Hz=1000.0)
    loop.reset(initial)
    return loop.run(duration, [(0.0, modes.index(name), hold), (1.0, -1, step)])


def numpy_loop(vehicle, duration: float, repeats: int):
    name, initial, hold, step = manoeuvre(vehicle)
    factors, cpu, log = [], [], None
    for _ in range(repeats):
        loop = NumpyClosedLoop(vehicle, name, control_rate_Hz=100.0, physics_rate_Hz=1000.0)
        loop.reset(initial)
        c0, t0 = time.thread_time(), time.perf_counter()
        log = loop.run(duration, [(0.0, hold), (1.0, step)])
        t1, c1 = time.perf_counter(), time.thread_time()
        factors.append(duration / (t1 - t0))
        cpu.append(duration / (c1 - c0))
    return float(np.median(cpu)), float(np.median(factors)), log


def numpy_controller_ns(vehicle, states: np.ndarray, passes: int, block: int) -> float:
    name, _, hold, step = manoeuvre(vehicle)
    target = np.zeros(12)
    for d, v in {**hold, **step}.items():
        target[mvp_gnc.DOF_NAMES.index(d)] = v
    ctl = NumpyController(vehicle, name, restoring_feedforward=True)
    dt = 0.01
    times = []
    for p in range(passes + 1):
        ctl.pid.reset()
        ctl.set_setpoint(target)
        for b in range(len(states) // block):
            chunk = states[b * block:(b + 1) * block]
            t0 = time.perf_counter()
            for s in chunk:
                ctl.step(s, dt)
            t1 = time.perf_counter()
            if p > 0:
                times.append(1e9 * (t1 - t0) / block)
    return float(np.median(times))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--smoke", action="store_true", help="tiny run (< 30 s)")
    ap.add_argument("--build-dir", default=str(REPO / "build" / "py"),
                    help="CMake build dir holding bench/bench_closed_loop (default build/py)")
    ap.add_argument("--duration", type=float, default=None, help="C++ simulated seconds (default 60)")
    ap.add_argument("--numpy-duration", type=float, default=None,
                    help="numpy simulated seconds (default 4; smoke 1.5)")
    ap.add_argument("--repeats", type=int, default=None, help="C++ repeats (default 7; numpy 3)")
    args = ap.parse_args(argv)
    duration = args.duration or (2.0 if args.smoke else 60.0)
    np_duration = args.numpy_duration or (1.5 if args.smoke else 4.0)
    repeats = args.repeats or (2 if args.smoke else 7)
    np_repeats = 1 if args.smoke else 3
    bench_dir = Path(args.build_dir) / "bench"
    exes = {name: bench_dir / name for name in ("bench_closed_loop", "bench_controller")}
    for exe in exes.values():
        if not exe.exists():
            print(f"{exe}: not built (pip install . -C build-dir=build/py -C "
                  "cmake.define.MVP_BUILD_TESTS=ON builds the benches)", file=sys.stderr)
            return 2
    paths = [str(REPO / "examples" / v / "vehicle.yaml") for v in VEHICLES]
    print("Closed-loop and controller benchmark" + (" -- SMOKE RUN, figures not meaningful" if args.smoke else ""))
    print(f"  100 Hz control / 1 kHz physics (RK4), log every cycle, one thread; manoeuvre: hold 2 m, at 1 s "
          f"+1 m depth and +90 deg heading\n  C++: {duration:.0f} s simulated, median of {repeats}; "
          f"numpy: {np_duration:g} s simulated, median of {np_repeats}; numpy {np.__version__}")

    loop_all = run_json([str(exes["bench_closed_loop"]), *paths, "--duration", str(duration),
                         "--repeats", str(repeats)])
    loop_rows = [r for r in loop_all if r["bench"] == "closed_loop"]
    gnc_rows = [r for r in loop_all if r["bench"] == "closed_loop_gnc"]
    ctl_rows = run_json([str(exes["bench_controller"]), *paths] + (["--smoke"] if args.smoke else []))

    table = []
    goal_met = True
    for v, path, lr, gr, cr in zip(VEHICLES, paths, loop_rows, gnc_rows, ctl_rows):
        vehicle = mvp_gnc.load_vehicle(path)
        np_cpu, np_factor, np_log = numpy_loop(vehicle, np_duration, np_repeats)
        ref = cpp_loop(vehicle, np_duration)
        n = min(len(ref["time_s"]), len(np_log["time_s"]))
        dz = float(np.max(np.abs(ref["state"][:n, 2] - np_log["state"][:n, 2])))
        dyaw = float(np.max(np.abs(np.remainder(ref["state"][:n, 5] - np_log["state"][:n, 5] + math.pi,
                                                2 * math.pi) - math.pi)))
        states = cpp_loop(vehicle, 2.0 if args.smoke else 20.0)["state"]
        np_ns = numpy_controller_ns(vehicle, states, 1 if args.smoke else 3, 50)
        goal_met = goal_met and gr["realtime_factor_cpu"] >= GOAL
        table.append(dict(vehicle=v, mode=lr["mode"], ours=lr["realtime_factor_cpu"], peer=np_cpu,
                          gnc=gr["realtime_factor_cpu"], gnc_wall=gr["realtime_factor"],
                          ours_wall=lr["realtime_factor"], peer_wall=np_factor,
                          ctl=lr["controller_us"], alloc=lr["allocator_us"], plant=lr["plant_us"],
                          rk4=lr["rk4_step_us"], z_err=lr["z_error_m"], yaw_err=lr["yaw_error_rad"],
                          dz=dz, dyaw=dyaw, step_ns=cr["step_ns"], step_fb_ns=cr["step_feedback_ns"],
                          np_ns=np_ns, dofs=cr["dofs"]))

    print()
    print("1. Real-time factor: simulated seconds per second of one core (the thread's CPU time) and per")
    print("   wall-clock second (also counts other processes' turns on a shared machine); median;")
    print("   ratio = ours / numpy, per CPU second (controller, allocator, plant: the loop numpy also runs);")
    print("   + EKF + helm: the same manoeuvre with navigation on (the EKF on the simulated sensors) and a")
    print("   helm flying it, the figure the goal is stated on (CPU)")
    print(f"  {'vehicle':16} {'mode':8} {'mvp C++ cpu':>11} {'numpy cpu':>10} {'ratio':>7}   "
          f"{'mvp C++ wall':>12} {'numpy wall':>10}   {'+ EKF + helm cpu':>16} {'wall':>7}   goal {GOAL:.0f}x")
    for r in table:
        print(f"  {r['vehicle']:16} {r['mode']:8} {r['ours']:10.0f}x {r['peer']:9.2f}x {r['ours'] / r['peer']:6.0f}x   "
              f"{r['ours_wall']:11.0f}x {r['peer_wall']:9.2f}x   {r['gnc']:15.0f}x {r['gnc_wall']:6.0f}x   "
              f"{'yes' if r['gnc'] >= GOAL else 'NO'}")
    print()
    print("   C++ loop, where the time goes (per 10 ms control cycle, instrumented pass), and the manoeuvre")
    print(f"  {'vehicle':16} {'controller':>10} {'allocator':>10} {'plant':>8} {'RK4 step':>9}   "
          f"{'|z err| end':>11} {'|yaw err| end':>13}   {'max |dz| numpy':>14} {'max |dyaw|':>10}")
    for r in table:
        print(f"  {r['vehicle']:16} {r['ctl']:8.3f}us {r['alloc']:8.3f}us {r['plant']:6.3f}us {r['rk4']:7.3f}us   "
              f"{r['z_err']:9.4f} m {math.degrees(r['yaw_err']):9.3f} deg   "
              f"{r['dz']:12.2e} m {math.degrees(r['dyaw']):6.1e} deg")
    print(f"   |err| end: after {duration:.0f} s; max |dz|, |dyaw|: numpy loop vs C++ loop over the numpy run's "
          f"{np_duration:g} s (same manoeuvre; quadprog vs our QP solver differ at solver tolerance)")
    print()
    print("2. Controller step, ns per call (median over blocks of 50), same states; ratio = numpy / ours")
    print(f"  {'vehicle':16} {'mode':8} {'DOFs':>4} {'mvp C++':>9} {'+feedback':>10} {'numpy':>10} {'ratio':>7}")
    for r in table:
        print(f"  {r['vehicle']:16} {r['mode']:8} {r['dofs']:>4} {r['step_ns']:7.1f}ns {r['step_fb_ns']:8.1f}ns "
              f"{r['np_ns']:8.0f}ns {r['np_ns'] / r['step_ns']:6.0f}x")
    print()
    met = sum(r["gnc"] >= GOAL for r in table)
    print(f"summary: real-time goal {GOAL:.0f}x per CPU second with the EKF and the helm in the loop met on "
          f"{met}/{len(table)} vehicles"
          + ("" if goal_met else " (MISSED on the others)"))
    print("json: " + json.dumps(table))
    return 0


if __name__ == "__main__":
    sys.exit(main())
