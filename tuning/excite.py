"""Excitation missions for identification: setpoint steps, PRBS or multisines of chosen DOFs within
the vehicle's limits, written as a mission (one ``setpoint_schedule`` behavior) that the simulator
or the vehicle flies to collect a log that ``mvp-gnc identify`` can use.

>>> from mvp_gnc.tuning import excite
>>> ex = excite.excitation_schedule(vehicle, ["u", "yaw"], signal="prbs", seed=1)   # doctest: +SKIP
>>> excite.write_excitation_mission("vehicle.yaml", ["u", "yaw"], "mission.yaml")   # doctest: +SKIP

Levels (:func:`excitation_levels`): a velocity DOF (u v w p q r) between ``fraction`` of the vehicle's
steady speeds in each direction, the speed at which its damping ``D_l v + D_q |v| v`` balances the
largest body wrench the thrusters give in that DOF alone (the allocator with the thrusters' force
limits; restoring forces aside), angular rates at most RATE_CAP_RAD_S (1 rad/s); a pose DOF about its held value by :data:`POSE_RANGES` (a heading
±1.2 rad, a depth ±1 m, at least 0.5 m deep). Explicit ``ranges`` are checked against the same
limits. Signals (:data:`SIGNALS`), each DOF independent of the others:

- ``steps``: random levels, uniform in each DOF's range, held for 0.6-1.4 x ``hold_s``;
- ``prbs``: a maximal-length pseudo-random binary sequence (7-bit LFSR, period 127 bits) between the
  range's ends, bit time ``hold_s / 2``, each DOF from another point of the sequence;
- ``multisine``: 8 sines per DOF with Schroeder phases on interleaved harmonics of 1/duration (no
  two DOFs share a frequency), periods from ``hold_s`` to duration / 3, scaled onto the range,
  sampled every 0.25 s and interpolated linearly.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Optional, Sequence, Union

import numpy as np

from .. import load_vehicle, parse_dof

PathLike = Union[str, Path]

SIGNALS = ("steps", "prbs", "multisine")
VELOCITY_DOFS = ("u", "v", "w", "p", "q", "r")
#: Half-range of a pose DOF's excitation about its held value (m, rad).
POSE_RANGES = {"x": 2.0, "y": 2.0, "z": 1.0, "roll": 0.2, "pitch": 0.2, "yaw": 1.2}
#: Largest default level of an angular rate (p q r), rad/s: a vehicle with little rotational damping
#: has steady rates far above what a pool run or its navigation should see.
RATE_CAP_RAD_S = 1.0
#: Shallowest depth setpoint an excitation writes, m.
MIN_DEPTH_M = 0.5
#: Time at the start with the mode's hold values before the excitation begins, s.
SETTLE_S = 2.0
#: The velocity DOF a pose DOF's excitation moves (what identification then fits).
RATE_OF = {"x": "u", "y": "v", "z": "w", "roll": "p", "pitch": "q", "yaw": "r"}


@dataclasses.dataclass
class Excitation:
    """A setpoint schedule: ``values`` (n, len(dofs)) at ``times_s`` (n,) s, in control ``mode``,
    with the mode's other DOFs at ``hold``; ``levels`` dof -> (low, high) (SI units, rad)."""

    mode: str
    dofs: list
    times_s: np.ndarray
    values: np.ndarray
    interpolation: str
    hold: dict
    levels: dict
    signal: str
    seed: int
    initial_state: dict

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    def identified_dofs(self) -> list:
        """The velocity DOFs this excitation moves (yaw -> r, z -> w, ...), for ``identify``."""
        return list(dict.fromkeys(RATE_OF.get(d, d) for d in self.dofs))


def _canonical(names: Sequence[str]) -> list:
    out = []
    for n in names:
        try:
            d = str(parse_dof(str(n).strip()))
        except Exception:
            raise ValueError(f"dofs = {n}: not a DOF name (x y z roll pitch yaw u v w p q r or an alias)") from None
        if d in out:
            raise ValueError(f"dofs = {n}: each DOF once")
        out.append(d)
    if not out:
        raise ValueError("dofs = []: expected at least one DOF")
    return out


def choose_mode(vehicle: Any, dofs: Sequence[str], mode: Optional[str] = None) -> Any:
    """The control mode that flies ``dofs``: ``mode`` when given (it must hold them all), else the
    vehicle's mode with the fewest DOFs that holds them all. ValueError naming the DOFs if none."""
    modes = list(vehicle.control_modes)
    if mode is not None:
        found = [m for m in modes if m.name == mode]
        if not found:
            raise ValueError(f"mode = {mode}: unknown control mode (defined: {', '.join(m.name for m in modes)})")
        modes = found
    fits = [m for m in modes if set(dofs) <= {str(d) for d in m.dofs}]
    if not fits:
        have = "; ".join(f"{m.name}: {' '.join(str(d) for d in m.dofs)}" for m in modes)
        raise ValueError(f"dofs = {','.join(dofs)}: no control mode {'' if mode is None else mode + ' '}"
                         f"sets them all (modes: {have})")
    return min(fits, key=lambda m: len(m.dofs))


def wrench_limits(vehicle: Any, dof: str) -> tuple:
    """(most negative, most positive) body force or moment the thrusters give in velocity DOF ``dof``
    alone (N, N m): the allocator asked for far more than the thrusters' force limits allow."""
    from .. import Allocator

    i = VELOCITY_DOFS.index(dof)
    out = []
    for sign in (-1.0, 1.0):
        tau = np.zeros(12)
        tau[6 + i] = sign * 1e6
        res = Allocator(vehicle).allocate(tau, list(VELOCITY_DOFS))
        out.append(float(np.asarray(res.wrench_achieved)[6 + i]))
    return out[0], out[1]


def speed_limits(vehicle: Any, dof: str) -> tuple:
    """(most negative, most positive) steady speed of velocity DOF ``dof`` (m/s, rad/s): where the
    diagonal damping D_l v + D_q |v| v balances :func:`wrench_limits` (restoring forces aside)."""
    i = VELOCITY_DOFS.index(dof)
    h = vehicle.hydrodynamics
    dl = float(np.asarray(h.linear_damping)[i, i])
    dq = float(np.asarray(h.quadratic_damping)[i, i])
    out = []
    for tau in wrench_limits(vehicle, dof):
        f = abs(tau)
        if dq > 0:
            v = (-dl + math.sqrt(dl * dl + 4.0 * dq * f)) / (2.0 * dq)
        elif dl > 0:
            v = f / dl
        else:
            v = math.inf
        out.append(math.copysign(v, tau) if f > 0 else 0.0)
    return out[0], out[1]


def excitation_levels(vehicle: Any, dofs: Sequence[str], *, fraction: float = 0.7,
                      hold: Optional[dict] = None, ranges: Optional[dict] = None) -> dict:
    """dof -> (low, high) setpoints within the vehicle's limits (module docstring). ``hold``: the
    pose DOFs' centre values (default 0; z at least MIN_DEPTH_M + its half-range). ``ranges``:
    explicit (low, high) per DOF, checked against the limits (ValueError naming the DOF)."""
    if not 0.0 < fraction <= 1.0:
        raise ValueError(f"fraction = {fraction}: expected 0 < fraction <= 1")
    hold = hold or {}
    out = {}
    for d in dofs:
        if d in VELOCITY_DOFS:
            lo, hi = speed_limits(vehicle, d)
            limit = (fraction * lo, fraction * hi)
            if d in ("p", "q", "r"):
                limit = (max(limit[0], -RATE_CAP_RAD_S), min(limit[1], RATE_CAP_RAD_S))
            if ranges and d in ranges:
                a, b = map(float, ranges[d])
                if not (lo - 1e-9 <= a < b <= hi + 1e-9):
                    raise ValueError(f"ranges.{d} = ({a:g}, {b:g}): expected low < high within the vehicle's "
                                     f"steady speeds ({lo:.3g}, {hi:.3g}) (thruster limits and damping)")
                limit = (a, b)
            if not limit[1] > limit[0]:
                raise ValueError(f"dofs = {d}: the thrusters give no force in it (steady speeds "
                                 f"({lo:.3g}, {hi:.3g})): expected a DOF the vehicle can move in")
            out[d] = limit
        else:
            half = POSE_RANGES[d]
            centre = float(hold.get(d, max(MIN_DEPTH_M + half, 3.0) if d == "z" else 0.0))
            limit = (centre - half, centre + half)
            if ranges and d in ranges:
                limit = tuple(map(float, ranges[d]))
                if not limit[1] > limit[0]:
                    raise ValueError(f"ranges.{d} = {limit}: expected low < high")
            if d == "z" and limit[0] < MIN_DEPTH_M - 1e-9:
                raise ValueError(f"ranges.z = ({limit[0]:g}, {limit[1]:g}): expected depths >= {MIN_DEPTH_M} m")
            out[d] = limit
    return out


def _lfsr7(start: int, count: int) -> np.ndarray:
    """``count`` bits of the maximal-length 7-bit LFSR x^7 + x^6 + 1 from state ``start`` (1-127)."""
    state = start & 0x7F or 1
    bits = np.empty(count, dtype=int)
    for k in range(count):
        bits[k] = state & 1
        fb = ((state >> 6) ^ (state >> 5)) & 1
        state = ((state << 1) | fb) & 0x7F
    return bits


def excitation_schedule(vehicle: Any, dofs: Sequence[str], *, signal: str = "steps",
                        duration_s: float = 240.0, hold_s: float = 6.0, seed: int = 0,
                        fraction: float = 0.7, depth_m: float = 3.0, mode: Optional[str] = None,
                        ranges: Optional[dict] = None) -> Excitation:
    """The excitation of ``dofs`` (names or aliases: ``["u", "yaw"]``) for ``vehicle``.

    signal: one of :data:`SIGNALS`; duration_s: its length, s (after SETTLE_S at the hold values);
    hold_s: step hold / twice the PRBS bit time / the shortest multisine period, s; seed: random
    levels and the PRBS start; fraction: of the steady speeds (velocity DOFs); depth_m: the depth held
    (and the centre of a depth excitation), m; mode: the control mode (default: :func:`choose_mode`);
    ranges: explicit (low, high) per DOF (checked against the limits).
    """
    dofs = _canonical(dofs)
    if ranges:
        ranges = {_canonical([k])[0]: v for k, v in ranges.items()}
        extra = set(ranges) - set(dofs)
        if extra:
            raise ValueError(f"ranges.{sorted(extra)[0]} = {ranges[sorted(extra)[0]]}: not a DOF excited "
                             f"(dofs: {', '.join(dofs)})")
    if signal not in SIGNALS:
        raise ValueError(f"signal = {signal}: expected one of {', '.join(SIGNALS)}")
    if not duration_s > 2 * hold_s > 0:
        raise ValueError(f"duration_s = {duration_s:g}: expected > 2 x hold_s ({hold_s:g} s) > 0")
    m = choose_mode(vehicle, dofs, mode)
    if depth_m < MIN_DEPTH_M:
        raise ValueError(f"depth_m = {depth_m:g}: expected >= {MIN_DEPTH_M} m")
    hold = {}
    for d in (str(x) for x in m.dofs):
        if d not in dofs:
            hold[d] = float(depth_m) if d == "z" else 0.0
    levels = excitation_levels(vehicle, dofs, fraction=fraction, hold={"z": depth_m}, ranges=ranges)
    rng = np.random.default_rng(seed)
    # The settle row: at rest (velocities 0), the pose DOFs at their held values within their range.
    start = [0.0 if d in VELOCITY_DOFS else
             min(max(float(depth_m) if d == "z" else 0.0, levels[d][0]), levels[d][1]) for d in dofs]
    times, rows, interp = [0.0], [start], "hold"
    end = SETTLE_S + duration_s
    if signal == "steps":
        t = SETTLE_S
        while t < end:
            times.append(t)
            rows.append([float(rng.uniform(*levels[d])) for d in dofs])
            t += float(rng.uniform(0.6, 1.4) * hold_s)
    elif signal == "prbs":
        bit = hold_s / 2.0
        n = int(math.ceil(duration_s / bit))
        starts = rng.permutation(np.arange(1, 128))[:len(dofs)]
        bits = np.column_stack([_lfsr7(int(s), n) for s in starts])
        for k in range(n):
            times.append(SETTLE_S + k * bit)
            rows.append([levels[d][int(bits[k, j])] for j, d in enumerate(dofs)])
    else:  # multisine
        interp = "linear"
        sample = 0.25
        f0 = 1.0 / duration_s
        k_lo = 3  # the longest period: duration / 3
        k_hi = max(k_lo + len(dofs) * 8, int(duration_s / hold_s))
        harmonics = np.arange(k_lo, k_hi + 1)
        tt = np.arange(0.0, duration_s - 1e-9, sample)
        cols = []
        for j, d in enumerate(dofs):
            ks = harmonics[j::len(dofs)]
            ks = ks[np.linspace(0, len(ks) - 1, min(8, len(ks))).round().astype(int)]
            phases = -np.pi * np.arange(1, len(ks) + 1) * np.arange(len(ks)) / len(ks)  # Schroeder
            x = sum(np.sin(2 * np.pi * k * f0 * tt + p) for k, p in zip(ks, phases))
            x = (x - x.min()) / (x.max() - x.min())
            lo, hi = levels[d]
            cols.append(lo + (hi - lo) * x)
        times += list(SETTLE_S + tt)
        rows += [list(r) for r in np.column_stack(cols)]
    times.append(end)
    rows.append(list(rows[-1]))
    initial = {"z": float(depth_m)}
    return Excitation(m.name, dofs, np.asarray(times), np.asarray(rows, dtype=float), interp, hold,
                      levels, signal, int(seed), initial)


def excitation_mission(vehicle_file: PathLike, dofs: Sequence[str], *, mission_dir: Optional[PathLike] = None,
                       **kwargs: Any) -> tuple:
    """(mission document, Excitation) for the vehicle file: :func:`excitation_schedule` (kwargs) as a
    ``setpoint_schedule`` mission (mvp_gnc.missions.schedule_mission)."""
    from ..missions import schedule_mission

    vehicle = load_vehicle(str(vehicle_file))
    ex = excitation_schedule(vehicle, dofs, **kwargs)
    doc = schedule_mission(vehicle_file, ex.mode, ex.dofs, ex.times_s, ex.values, hold=ex.hold,
                           interpolation=ex.interpolation, initial_state=ex.initial_state,
                           name=f"excite_{vehicle.name}_{'_'.join(ex.dofs)}", mission_dir=mission_dir)
    return doc, ex


def write_excitation_mission(vehicle_file: PathLike, dofs: Sequence[str], out: PathLike, **kwargs: Any) -> tuple:
    """Writes the excitation mission to ``out`` (checked by loading it back); returns (path,
    Excitation). kwargs: as :func:`excitation_schedule`."""
    from ..missions import write_mission

    out = Path(out)
    doc, ex = excitation_mission(vehicle_file, dofs, mission_dir=out.resolve().parent, **kwargs)
    lines = [f"Excitation mission for identification: {ex.signal} of {', '.join(ex.dofs)} in mode {ex.mode},",
             f"{ex.duration_s - SETTLE_S:g} s after {SETTLE_S:g} s at the hold values (seed {ex.seed}).",
             "Levels (SI units, rad): " + ", ".join(f"{d} {lo:.3g} .. {hi:.3g}" for d, (lo, hi) in ex.levels.items()),
             "Written by mvp-gnc excite; identify the log with mvp-gnc identify LOG --vehicle V.yaml "
             + " ".join(f"--dofs {d}" for d in ex.identified_dofs()) + ".",
             "Schema: docs/missions.md (setpoint_schedule), docs/identification.md (excitation)."]
    return write_mission(doc, out, "\n".join(lines)), ex
