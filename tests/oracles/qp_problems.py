"""Allocation QP problem sets for the benchmarks and the oracle tests.

A *case* is a vehicle, a control mode and a fixed desired-wrench sequence τ*(t): one slow sinusoid per
controlled DOF (periods 10-50 s) at the control rate, with amplitudes of 0.6 of what the vehicle can
give in that DOF alone, so the combined demand saturates now and then and the active set moves
(realistic warm starts). Attitude is level (rpy = 0) throughout. The sequence is run through
``Allocator.allocate``; each cycle's QP is recorded with ``Allocator.qp_problem`` called *before*
``allocate``, so the recorded problems are exactly the ones ``allocate`` solves, servo angles and slew
limits evolving as they do in the loop.

Binary problem file (little-endian; written to a build/temp directory, never committed)::

    char[8]  magic  b"MVPQP01\\0"
    uint32   count
    count x {
        int32    n, m
        float64  H[n*n]     row-major (H is symmetric, so column-major reads the same)
        float64  f[n], lb[n], ub[n]      (±inf allowed in lb/ub)
        float64  A[m*n]     row-major: row j of A x <= b is A[j*n : (j+1)*n]
        float64  b[m]
    }

τ* file for bench_allocate (little-endian)::

    char[8]  magic  b"MVPTAU1\\0"
    uint32   count
    uint32   dof mask (bit i = DOF i in x y z roll pitch yaw u v w p q r order)
    float64  dt_s
    float64  rpy[3]
    float64  tau[count*12]   cycle-major
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import mvp_gnc

REPO = Path(__file__).resolve().parents[2]
PROBLEM_MAGIC = b"MVPQP01\0"
TAU_MAGIC = b"MVPTAU1\0"
DOF_NAMES = list(mvp_gnc.DOF_NAMES)
CONTROL_RATE_HZ = 20.0


@dataclass(frozen=True)
class Case:
    name: str       # short label printed by the harness
    vehicle: str    # path relative to the repository root
    mode: str       # control mode of that vehicle


# The five cases of the figures.
CASES = [
    Case("alpha/flight", "examples/alpha/vehicle.yaml", "flight"),
    Case("articulated/flight5", "examples/articulated_auv/vehicle.yaml", "flight5"),
    Case("bluerov2/hold6", "examples/bluerov2_heavy/vehicle.yaml", "hold6"),
    Case("azimuth4+vert2/dp5", "bench/vehicles/azimuth4_vertical2.yaml", "dp5"),
    Case("overactuated16/hold6", "bench/vehicles/overactuated16.yaml", "hold6"),
]


def all_vehicle_modes():
    """(vehicle path, mode) for every example and bench vehicle and every one of its modes."""
    paths = sorted((REPO / "examples").glob("*/vehicle.yaml")) + sorted(
        (REPO / "bench" / "vehicles").glob("*.yaml"))
    out = []
    for p in paths:
        v = mvp_gnc.load_vehicle(str(p))
        for mode in v.control_modes:
            out.append((str(p.relative_to(REPO)), mode.name))
    return out


def mode_dofs(vehicle, mode: str) -> list[str]:
    for m in vehicle.control_modes:
        if m.name == mode:
            return list(m.dofs)
    raise KeyError(f"mode = {mode}: not a control mode of {vehicle.name}")


def _reach(vehicle, dofs: list[str], dof: str, sign: float, dt: float) -> float:
    """What the vehicle can give in one DOF alone (servos given time to turn), N or N·m."""
    alloc = mvp_gnc.Allocator(vehicle)
    i = DOF_NAMES.index(dof)
    tau = np.zeros(12)
    tau[i] = sign * 1e4
    got = 0.0
    for _ in range(int(4.0 / dt)):   # 4 s: a 1 rad/s servo turns past 180 deg
        r = alloc.allocate(tau, dofs, (0.0, 0.0, 0.0), dt)
        got = sign * r.wrench_achieved[i]
    return max(got, 0.0)


def tau_sequence(vehicle, mode: str, cycles: int, dt: float = 1.0 / CONTROL_RATE_HZ) -> np.ndarray:
    """(cycles, 12) desired wrenches: slow sinusoids on the mode's DOFs, zero elsewhere."""
    dofs = mode_dofs(vehicle, mode)
    tau = np.zeros((cycles, 12))
    t = np.arange(cycles) * dt
    for k, d in enumerate(dofs):
        i = DOF_NAMES.index(d)
        amp = 0.6 * min(_reach(vehicle, dofs, d, +1.0, dt), _reach(vehicle, dofs, d, -1.0, dt))
        if amp <= 0.0:  # one-sided DOF (e.g. forward-only surge): a positive sinusoid
            amp = 0.3 * _reach(vehicle, dofs, d, +1.0, dt)
            tau[:, i] = amp * (1.0 + np.sin(2 * math.pi * t / (10.0 + 7.0 * k) + 1.3 * k))
        else:
            tau[:, i] = amp * np.sin(2 * math.pi * t / (10.0 + 7.0 * k) + 1.3 * k)
    return tau


def record(vehicle_path: str, mode: str, cycles: int, dt: float = 1.0 / CONTROL_RATE_HZ):
    """Runs the τ* sequence through a fresh Allocator; returns (problems, tau, dofs, dt).

    problems: list of dicts H, f, lb, ub, A, b (each cycle's QP, recorded before allocate()).
    """
    vehicle = mvp_gnc.load_vehicle(str(REPO / vehicle_path))
    dofs = mode_dofs(vehicle, mode)
    tau = tau_sequence(vehicle, mode, cycles, dt)
    alloc = mvp_gnc.Allocator(vehicle)
    problems = []
    rpy = (0.0, 0.0, 0.0)
    for k in range(cycles):
        p = alloc.qp_problem(tau[k], dofs, rpy, dt)
        problems.append({key: np.array(val, dtype=float) for key, val in p.items()})
        alloc.allocate(tau[k], dofs, rpy, dt)
    return problems, tau, dofs, dt


def write_problems(path, problems) -> None:
    with open(path, "wb") as out:
        out.write(PROBLEM_MAGIC)
        out.write(struct.pack("<I", len(problems)))
        for p in problems:
            n = p["H"].shape[0]
            m = p["A"].shape[0] if p["A"].size else 0
            out.write(struct.pack("<ii", n, m))
            for key in ("H", "f", "lb", "ub"):
                out.write(np.ascontiguousarray(p[key], dtype="<f8").tobytes())
            out.write(np.ascontiguousarray(p["A"].reshape(m, n), dtype="<f8").tobytes())
            out.write(np.ascontiguousarray(p["b"].reshape(m), dtype="<f8").tobytes())


def read_problems(path):
    data = Path(path).read_bytes()
    if data[:8] != PROBLEM_MAGIC:
        raise ValueError(f"{path}: not a problem file (magic {data[:8]!r})")
    (count,) = struct.unpack_from("<I", data, 8)
    pos = 12
    out = []

    def take(k):
        nonlocal pos
        a = np.frombuffer(data, dtype="<f8", count=k, offset=pos).astype(float)
        pos += 8 * k
        return a

    for _ in range(count):
        n, m = struct.unpack_from("<ii", data, pos)
        pos += 8
        p = {"H": take(n * n).reshape(n, n), "f": take(n), "lb": take(n), "ub": take(n),
             "A": take(m * n).reshape(m, n), "b": take(m)}
        out.append(p)
    return out


def write_tau(path, tau: np.ndarray, dofs: list[str], dt: float, rpy=(0.0, 0.0, 0.0)) -> None:
    mask = 0
    for d in dofs:
        mask |= 1 << DOF_NAMES.index(d)
    with open(path, "wb") as out:
        out.write(TAU_MAGIC)
        out.write(struct.pack("<IId3d", tau.shape[0], mask, dt, *rpy))
        out.write(np.ascontiguousarray(tau, dtype="<f8").tobytes())


def objective(p, x) -> float:
    x = np.asarray(x, dtype=float)
    return float(0.5 * x @ p["H"] @ x + p["f"] @ x)


def violation(p, x) -> float:
    """max(0, lb - x, x - ub, A x - b)."""
    x = np.asarray(x, dtype=float)
    v = max(0.0, float(np.max(p["lb"] - x)), float(np.max(x - p["ub"])))
    if p["A"].shape[0]:
        v = max(v, float(np.max(p["A"] @ x - p["b"])))
    return v
