"""Identification of the vehicle's model from logs: segments, the Ceres fit (C++), held-out
validation and the vehicle YAML update.

The model is the simulator's own (mvp/tuning/identification.hpp): per identified DOF i the total
inertia M_ii = m_RB + m_A (kg, kg m^2), the linear and quadratic damping D_l,ii, D_q,ii (positive
magnitudes) and optionally a constant bias b_i; shared by the DOFs fitted together, the thrusters'
first-order lag T and the input delay d (s).

Segments (rules): a sample is *excited* for a group of DOFs when, over a window of ``window_s``
centred on it, every DOF's commanded wrench has a standard deviation of at least
``min_input_fraction`` of its largest |value| in the log and its velocity one of at least 5x its
noise level; excited runs of at least ``min_segment_s`` (gaps excluded, ``pad_s`` kept clear of a
log's start and of gaps for the input delay) are cut into chunks of ``chunk_s``; every k-th chunk
(k = round(1 / holdout)) is held back for validation and never seen by the fit (with fewer than k
chunks the last one; with a single chunk its last ``holdout`` fraction). Where the log has a control
mode (``Signals.mode``), segments (automatic or given) end where it changes and start again
``pad_s`` after (the switch's transient), and ``modes`` keeps only the samples in those modes.

NRMSE per DOF on the held-back chunks: RMS(predicted - measured) / std(measured), the prediction an
open-loop simulation of the identified model over each chunk from its measured initial velocity
(0: perfect; 1: no better than the chunk's mean).
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import json
import math
from pathlib import Path
from typing import Any, Iterable, Optional, Sequence, Union

import numpy as np

from .. import load_vehicle, parse_dof
from .._core import tuning as _tn
from ..analysis.logs import VELOCITY, LogError, Signals
from ..calibration.yaml_io import update_vehicle_section

PathLike = Union[str, Path]

IdentificationData = _tn.IdentificationData
IdentificationOptions = _tn.IdentificationOptions
IdentifiedModel = _tn.IdentifiedModel
identify_model = _tn.identify_model
simulate_model = _tn.simulate_model
apply_model = _tn.apply_model
model_acceleration = _tn.model_acceleration


@dataclasses.dataclass
class SegmentRules:
    """Automatic segment selection (module docstring); times in s."""

    window_s: float = 10.0
    min_input_fraction: float = 0.05
    min_segment_s: float = 10.0
    chunk_s: float = 20.0
    holdout: float = 0.25
    pad_s: float = 1.0
    modes: Optional[tuple] = None  # control modes whose samples are used (None: all)


@dataclasses.dataclass
class GroupFit:
    """One group of DOFs identified together."""

    dofs: list
    result: Any                # the C++ IdentificationResult
    fit_segments: list         # [(begin, end)] in the concatenated samples
    validation_segments: list
    nrmse_validation: dict     # dof -> NRMSE on the held-back chunks
    nrmse_fit: dict            # dof -> NRMSE of the open-loop prediction on the fit chunks
    prediction: dict           # "validation"/"fit" -> list of (t, measured (n, k), predicted (n, k))
    seconds: float = 0.0

    def parameters(self) -> dict:
        """name -> {value, sigma} of every fitted parameter."""
        r = self.result
        return {n: {"value": float(v), "sigma": float(s)}
                for n, v, s in zip(r.names, r.values, r.sigma) if not math.isnan(s) or n.startswith("M_")}


@dataclasses.dataclass
class Identification:
    """What identify() found for every group, with what it read."""

    vehicle: Any
    groups: list
    sources: list
    dt_s: float
    notes: list = dataclasses.field(default_factory=list)

    def model_values(self) -> dict:
        """dof -> {inertia, added_mass, linear_damping, quadratic_damping, bias} (SI)."""
        out = {}
        body = self.vehicle.body
        rb = [body.mass_kg] * 3 + list(np.diag(np.asarray(body.inertia_kg_m2)))
        for g in self.groups:
            m = g.result.model
            for k, d in enumerate(m.dofs):
                i = VELOCITY.index(d)
                out[d] = {"inertia": float(m.inertia[k]), "added_mass": float(m.inertia[k] - rb[i]),
                          "linear_damping": float(m.linear_damping[k]),
                          "quadratic_damping": float(m.quadratic_damping[k]), "bias": float(m.bias[k]),
                          "lag_s": float(m.lag_s), "delay_s": float(m.delay_s)}
        return out

    def summary(self) -> dict:
        """A JSON-ready summary: parameters with sigma and correlations, NRMSE, what was read."""
        groups = []
        for g in self.groups:
            r = g.result
            groups.append({
                "dofs": g.dofs,
                "parameters": {n: {"value": float(v), "sigma": None if math.isnan(s) else float(s)}
                               for n, v, s in zip(r.names, r.values, r.sigma)},
                "correlation": {"names": list(r.names),
                                "matrix": [[None if math.isnan(x) else round(float(x), 4) for x in row]
                                           for row in np.asarray(r.correlation)]},
                "not_separable": list(r.not_separable),
                "nrmse_validation": g.nrmse_validation, "nrmse_fit": g.nrmse_fit,
                "fit_segments_s": [[b * self.dt_s, e * self.dt_s] for b, e in g.fit_segments],
                "validation_segments_s": [[b * self.dt_s, e * self.dt_s] for b, e in g.validation_segments],
                "noise_std": [float(x) for x in r.noise_std],
                "rms_normalised": float(r.rms_normalised), "iterations": int(r.iterations),
                "termination": r.termination, "seconds": round(g.seconds, 3)})
        return {"vehicle": self.vehicle.name, "logs": self.sources, "dt_s": self.dt_s,
                "model": self.model_values(), "groups": groups, "notes": self.notes}


def _noise(v: np.ndarray) -> float:
    d2 = v[2:] - 2 * v[1:-1] + v[:-2]
    return float(np.sqrt(np.mean(d2 ** 2) / 6.0)) if d2.size else 0.0


def _rolling_std(x: np.ndarray, n: int) -> np.ndarray:
    n = max(2, n)
    kernel = np.ones(n) / n
    m = np.convolve(x, kernel, mode="same")
    m2 = np.convolve(x * x, kernel, mode="same")
    return np.sqrt(np.maximum(0.0, m2 - m * m))


def _runs(mask: np.ndarray) -> list:
    out, start = [], None
    for i, ok in enumerate(np.append(mask, False)):
        if ok and start is None:
            start = i
        elif not ok and start is not None:
            out.append((start, i))
            start = None
    return out


def mode_mask(sig: Signals, rules: SegmentRules) -> np.ndarray:
    """(N,) bool: samples usable for their mode: in ``rules.modes`` (when given) and not within
    ``pad_s`` after a change of the logged mode, and the first sample of a mode is never joined to
    the last of the one before (segments split there). All True for a log without a mode."""
    n = len(sig)
    ok = np.ones(n, dtype=bool)
    if sig.mode is None:
        if rules.modes:
            raise LogError(f"{sig.source}: mode = (not logged): rules.modes = {list(rules.modes)} needs a "
                           "logged control mode (a project log's mode column, a mapping's mode signal)")
        return ok
    mode = np.asarray(sig.mode, dtype=object)
    if rules.modes:
        ok &= np.isin(mode, list(rules.modes))
    pad = max(1, int(math.ceil(rules.pad_s / sig.dt_s)))
    for c in np.nonzero(mode[1:] != mode[:-1])[0] + 1:
        ok[c:c + pad] = False
    return ok


def select_segments(sig: Signals, dofs: Sequence[str], rules: SegmentRules) -> list:
    """Excited runs of ``sig`` for ``dofs`` (module docstring), as [begin, end) sample ranges."""
    n = len(sig)
    dt = sig.dt_s
    win = int(round(rules.window_s / dt))
    mask = sig.valid.copy()
    for d in dofs:
        j = VELOCITY.index(d)
        tau, vel = sig.wrench[:, j], sig.velocity[:, j]
        scale = float(np.max(np.abs(tau[sig.valid]))) if np.any(sig.valid) else 0.0
        mask &= _rolling_std(tau, win) >= rules.min_input_fraction * scale
        mask &= _rolling_std(vel, win) >= 5.0 * _noise(vel[sig.valid])
    # Clear of a log's start and of gaps (the delay looks back).
    pad = int(math.ceil(rules.pad_s / dt))
    invalid = np.nonzero(~sig.valid)[0]
    blocked = np.zeros(n, dtype=bool)
    blocked[:pad] = True
    for k in invalid:
        blocked[k:k + pad + 1] = True
    mask &= ~blocked & mode_mask(sig, rules)
    return [(b, e) for b, e in _runs(mask) if (e - b) * dt >= rules.min_segment_s]


def split_chunks(segments: Sequence, dt: float, rules: SegmentRules) -> tuple:
    """(fit, validation) chunks of ``chunk_s``; every k-th chunk held back (k = round(1/holdout))."""
    size = max(4, int(round(rules.chunk_s / dt)))
    chunks = []
    for b, e in segments:
        count = max(1, int(round((e - b) / size)))
        edges = np.linspace(b, e, count + 1).round().astype(int)
        chunks += [(int(edges[i]), int(edges[i + 1])) for i in range(count)]
    if rules.holdout <= 0:
        return chunks, []
    k = max(2, int(round(1.0 / rules.holdout)))
    fit = [c for i, c in enumerate(chunks) if i % k != k - 1]
    val = [c for i, c in enumerate(chunks) if i % k == k - 1]
    if not val and len(chunks) > 1:  # fewer than k chunks: hold back the last one
        fit, val = chunks[:-1], chunks[-1:]
    if not val and len(chunks) == 1:  # one chunk: hold back its last part
        b, e = chunks[0]
        cut = int(round(e - (e - b) * rules.holdout))
        fit, val = [(b, cut)], [(cut, e)]
    return fit, val


def _concat(signals: Sequence[Signals]) -> tuple:
    dts = [s.dt_s for s in signals]
    if max(dts) - min(dts) > 1e-6 * max(dts):
        raise LogError(f"logs = periods {sorted(set(round(d, 6) for d in dts))} s: expected one sample "
                       "period (give every log the same rate_Hz)")
    data = IdentificationData()
    data.dt_s = float(np.mean(dts))
    data.pose = np.vstack([s.pose for s in signals])
    data.velocity = np.vstack([s.velocity for s in signals])
    data.wrench = np.vstack([s.wrench for s in signals])
    offsets = np.cumsum([0] + [len(s) for s in signals])
    return data, offsets


def _nrmse(meas: np.ndarray, pred: np.ndarray) -> float:
    sd = float(np.std(meas))
    return float(np.sqrt(np.mean((pred - meas) ** 2)) / sd) if sd > 0 else math.inf


def _predict(vehicle, data, model, chunks, dofs) -> tuple:
    idx = [VELOCITY.index(d) for d in dofs]
    pieces, meas_all, pred_all = [], [], []
    for b, e in chunks:
        pred = np.asarray(simulate_model(vehicle, data, model, int(b), int(e)))
        meas = np.asarray(data.velocity)[b:e][:, idx]
        pieces.append((np.arange(b, e) * data.dt_s, meas, pred))
        meas_all.append(meas)
        pred_all.append(pred)
    if not pieces:
        return {}, []
    meas, pred = np.vstack(meas_all), np.vstack(pred_all)
    return {d: _nrmse(meas[:, k], pred[:, k]) for k, d in enumerate(dofs)}, pieces


def canonical_dofs(names: Iterable[str]) -> list:
    """Velocity DOF names (aliases accepted) in canonical form; ValueError naming a bad one."""
    out = []
    for n in names:
        d = str(parse_dof(str(n).strip()))
        if d not in VELOCITY:
            raise ValueError(f"dofs = {n}: expected a velocity DOF (u v w p q r, or surge sway heave)")
        out.append(d)
    return out


def identify(signals: Sequence[Signals], vehicle: Any, groups: Sequence[Sequence[str]], *,
             rules: Optional[SegmentRules] = None, options: Optional[dict] = None,
             segments: Optional[Sequence[Sequence]] = None, progress: Any = None,
             passes: Optional[int] = None) -> Identification:
    """Identifies each group of DOFs (e.g. ``[["u"], ["v", "r"], ["w"]]``) from the logs.

    signals: logs read by mvp_gnc.analysis.logs (one sample period). vehicle: the starting model and
    the known rigid body, thrusters and restoring forces. options: IdentificationOptions fields
    (fit_bias, fit_lag, shoot_s, ...). segments: per log, [(start_s, end_s)] to use instead of the
    automatic selection (then the chunks and hold-out rules still apply). progress: a callable
    ``progress(step, total, dofs)`` (e.g. a tqdm update). Groups are fitted in turn, each on the
    vehicle as updated by the ones before (their terms enter its Coriolis and damping); ``passes``
    (default 2 with several groups, else 1) repeats that sweep. GroupFit.seconds sums its fits.
    """
    import time

    if not signals:
        raise ValueError("logs = []: expected at least one log")
    rules = rules or SegmentRules()
    data, offsets = _concat(signals)
    prepared = []
    for group in groups:
        dofs = canonical_dofs(group)
        opts = IdentificationOptions()
        opts.dofs = dofs
        for key, value in (options or {}).items():
            if not hasattr(opts, key):
                raise ValueError(f"options.{key} = {value!r}: unknown option")
            setattr(opts, key, value)
        for s in signals:
            s.check(dofs)
        segs = []
        for li, s in enumerate(signals):
            if segments is not None:
                usable = mode_mask(s, rules)
                local = []
                for a, b in segments[li]:
                    b0, e0 = int(round(a / s.dt_s)), min(len(s), int(round(b / s.dt_s)))
                    inside = np.zeros(len(s), dtype=bool)
                    inside[b0:e0] = True
                    local += _runs(inside & usable)
            else:
                local = select_segments(s, dofs, rules)
            segs += [(b + int(offsets[li]), e + int(offsets[li])) for b, e in local]
        if not segs:
            raise LogError(f"dofs = {','.join(dofs)}: no excited segment in the logs (rules: input std >= "
                           f"{rules.min_input_fraction:g} x its max over {rules.window_s:g} s windows, runs "
                           f">= {rules.min_segment_s:g} s): excite these DOFs (mvp-gnc sim with steps) or give "
                           "segments")
        prepared.append((dofs, split_chunks(segs, data.dt_s, rules), opts))
    # Groups in turn, each on the vehicle as the groups before it left it (their Coriolis and
    # damping terms enter the others'); with several groups a second pass uses every group's values.
    current = vehicle
    passes = passes if passes is not None else (2 if len(prepared) > 1 else 1)
    results = [None] * len(prepared)
    seconds = [0.0] * len(prepared)
    for p in range(passes):
        for gi, (dofs, (fit, _), opts) in enumerate(prepared):
            if progress is not None:
                progress(p * len(prepared) + gi, passes * len(prepared), dofs)
            data.segments = [tuple(c) for c in fit]
            t0 = time.perf_counter()
            results[gi] = identify_model(current, data, opts)
            seconds[gi] += time.perf_counter() - t0
            current = apply_model(current, results[gi].model)
    fits = []
    for gi, (dofs, (fit, val), _) in enumerate(prepared):
        res = results[gi]
        nv, pv = _predict(current, data, res.model, val, dofs)
        nf, pf = _predict(current, data, res.model, fit, dofs)
        fits.append(GroupFit(dofs, res, fit, val, nv, nf, {"validation": pv, "fit": pf}, seconds[gi]))
    notes = sorted({n for s in signals for n in s.notes})
    return Identification(vehicle, fits, [s.source for s in signals], data.dt_s, notes)


def damping_force(linear: float, quadratic: float, speed: float) -> float:
    """D_l v + D_q |v| v at ``speed`` (N or N m)."""
    return linear * speed + quadratic * abs(speed) * speed


def write_vehicle(ident: Identification, vehicle_path: PathLike, out: Optional[PathLike] = None) -> str:
    """Writes the identified added mass and damping of every identified DOF into the vehicle YAML's
    ``hydrodynamics`` (in place, or to ``out``), with a comment block naming the logs, the date and
    the fit figures. Returns the new text."""
    vehicle = load_vehicle(str(vehicle_path))
    h = vehicle.hydrodynamics
    mats = {k: np.array(getattr(h, k), dtype=float) for k in ("added_mass", "linear_damping", "quadratic_damping")}
    values = ident.model_values()
    for d, v in values.items():  # 6 significant digits: far below the fit's own uncertainty
        i = VELOCITY.index(d)
        for key in ("added_mass", "linear_damping", "quadratic_damping"):
            v[key] = float(f"{v[key]:.6g}")
            mats[key][i, i] = v[key]

    def as_written(m: np.ndarray) -> list:
        return list(np.diag(m)) if np.count_nonzero(m - np.diag(np.diag(m))) == 0 else [list(r) for r in m]

    now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = [f"added_mass, linear_damping and quadratic_damping of {', '.join(values)} identified by "
             f"`mvp-gnc identify` on {now}", "from " + ", ".join(Path(s).name for s in ident.sources) + ":"]
    for g in ident.groups:
        r = g.result
        for n, v, s in zip(r.names, r.values, r.sigma):
            if not math.isnan(s):
                lines.append(f"  {n} = {v:.5g} +- {s:.2g}")
        lines.append("  held-out NRMSE: " + ", ".join(f"{d} {x:.3f}" for d, x in g.nrmse_validation.items()))
        lines += [f"  {x}" for x in r.not_separable]
    lines.append("(thruster lag and delay are simulator/link settings, not vehicle-file fields)")

    def check(v) -> None:
        got = np.array(v.hydrodynamics.added_mass)
        for d, val in values.items():
            i = VELOCITY.index(d)
            if abs(got[i, i] - val["added_mass"]) > 1e-9 * max(1.0, abs(val["added_mass"])):
                raise ValueError(f"{vehicle_path}: hydrodynamics.added_mass[{i}] = {got[i, i]}: expected "
                                 f"the identified {val['added_mass']}")

    return update_vehicle_section(vehicle_path, "hydrodynamics",
                                  {k: as_written(m) for k, m in mats.items()}, lines, out, check)


def write_summary(ident: Identification, path: PathLike) -> Path:
    path = Path(path)
    path.write_text(json.dumps(ident.summary(), indent=2), encoding="utf-8")
    return path
