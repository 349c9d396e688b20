"""PID auto-tuning of a control mode on the vehicle's (identified) model: the C++ objective and NLopt
(mvp/tuning/autotune.hpp), the comparison with SIMC and the config's gains, the vehicle YAML update.

Gains are arrays of shape (n_dofs, 3): p, i, d per DOF of the mode in DOF order (x y z roll pitch yaw
u v w p q r), in the PID's units (N/m, N/(m s), N s/m for positions; N/(m/s) ... for velocities;
N m/rad ... for angles). Figures: ITAE in s^2 (the error normalised by the step), overshoot in % of
the step, settling time in s (2 % band), steady-state error in the DOF's unit (m, rad, m/s, rad/s).
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import json
import math
from pathlib import Path
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np

from .. import load_vehicle
from .._core import tuning as _tn
from ..calibration.yaml_io import update_mode_gains

PathLike = Union[str, Path]

HAVE_AUTOTUNE: bool = bool(getattr(_tn, "HAVE_AUTOTUNE", False))
VELOCITY = ("u", "v", "w", "p", "q", "r")
#: Relative half-width of the robustness corners where the identification gives no sigma.
DEFAULT_SPREAD = 0.2
CORNERS = ("nominal", "M+D-", "M-D+", "M+D+", "M-D-")

if HAVE_AUTOTUNE:
    TuningStep = _tn.TuningStep
    TuningOptions = _tn.TuningOptions
    TuningAlgorithm = _tn.TuningAlgorithm
    default_tuning_steps = _tn.default_tuning_steps
    available_wrench = _tn.available_wrench
    gains_array = _tn.gains_array
    with_gains = _tn.with_gains
    evaluate_gains = _tn.evaluate_gains
    corner_vehicle = _tn.corner_vehicle


def _require() -> None:
    if not HAVE_AUTOTUNE:
        raise ImportError("mvp_gnc was built without NLopt: PID auto-tuning is unavailable "
                          "(apt-get install libnlopt-cxx-dev, then rebuild)")


def spread_from_identification(summary: Union[Mapping[str, Any], PathLike], k_sigma: float = 2.0,
                               default: float = DEFAULT_SPREAD, cap: float = 0.9,
                               min_spread: float = 0.0) -> dict:
    """Relative half-widths of the robustness corners from an identification summary.

    Parameters
    ----------
    summary : dict or path
        ``summary.json`` of ``mvp-gnc identify --report`` (or ``Identification.summary()``).
    k_sigma : float
        Corners at ``k_sigma`` standard deviations (default 2).
    default : float
        Relative spread where sigma is unknown or the value is 0 (default 0.2 = 20 %).
    cap : float
        Largest relative spread (keeps the corner's inertia and damping positive).
    min_spread : float
        Smallest relative spread (default 0: the identification's 2 sigma, however small; sim-to-sim
        fits give ~1 %, which leaves no margin for a model error the data did not show).

    Returns
    -------
    dict
        ``inertia``, ``linear_damping``, ``quadratic_damping``: arrays of shape (6,) over u v w p q r,
        dimensionless; and ``known``: the parameter names whose sigma was used.
    """
    if not isinstance(summary, Mapping):
        summary = json.loads(Path(summary).read_text(encoding="utf-8"))
    out = {k: np.full(6, float(default)) for k in ("inertia", "linear_damping", "quadratic_damping")}
    known = []
    prefix = {"M": "inertia", "Dl": "linear_damping", "Dq": "quadratic_damping"}
    for g in summary.get("groups", []):
        for name, p in g.get("parameters", {}).items():
            head, _, dof = name.partition("_")
            if head not in prefix or dof not in VELOCITY:
                continue
            value, sigma = p.get("value"), p.get("sigma")
            if sigma is None or value is None or not value > 0 or not math.isfinite(sigma):
                continue
            out[prefix[head]][VELOCITY.index(dof)] = min(cap, max(min_spread, k_sigma * sigma / value))
            known.append(name)
    out["known"] = known
    return out


def make_options(vehicle: Any, mode: str, *, settle_s: float = 30.0,
                 steps: Optional[Sequence[Any]] = None, spread: Optional[Mapping[str, Any]] = None,
                 **fields: Any) -> Any:
    """TuningOptions for ``mode``: the default steps with settling bound ``settle_s`` (s) unless
    ``steps`` is given; ``spread`` as ``spread_from_identification`` returns (default 20 % on every
    parameter); other ``fields`` set TuningOptions attributes (threads, max_evaluations, ...)."""
    _require()
    o = TuningOptions()
    o.mode = mode
    o.settle_s = float(settle_s)
    o.steps = list(steps) if steps is not None else default_tuning_steps(vehicle, mode, float(settle_s))
    if spread is not None:
        o.spread_inertia = np.asarray(spread["inertia"], dtype=float)
        o.spread_linear_damping = np.asarray(spread["linear_damping"], dtype=float)
        o.spread_quadratic_damping = np.asarray(spread["quadratic_damping"], dtype=float)
    for k, v in fields.items():
        if not hasattr(o, k):
            raise ValueError(f"options.{k} = {v!r}: unknown TuningOptions field")
        setattr(o, k, v)
    return o


#: Significant digits the written gains are tried with, fewest first (17: a double exactly).
WRITTEN_DIGITS = (4, 6, 17)


def round_gains(gains: np.ndarray, digits: int = 4) -> np.ndarray:
    """Gains rounded to ``digits`` significant digits (what the vehicle file gets)."""
    g = np.asarray(gains, dtype=float)
    return np.array([[float(f"{x:.{digits}g}") for x in row] for row in g]).reshape(g.shape)


def written_gains(gains: np.ndarray, unrounded_met: bool,
                  evaluate: Callable[[np.ndarray], Any]) -> tuple[np.ndarray, Any]:
    """The gains as the vehicle file gets them, and their evaluation.

    Parameters
    ----------
    gains
        (n_dofs, 3) p, i, d as the search left them.
    unrounded_met
        Whether those met every bound.
    evaluate
        Evaluation of a (n_dofs, 3) gain array (``.met``: every bound met).

    Returns
    -------
    tuple
        The gains rounded to the fewest of ``WRITTEN_DIGITS`` significant digits that still meet
        what the unrounded gains met (a bound met by a hair can be lost to rounding), and their
        evaluation.
    """
    for digits in WRITTEN_DIGITS:
        rounded = round_gains(gains, digits)
        evaluation = evaluate(rounded)
        if evaluation.met or not unrounded_met:
            break
    return rounded, evaluation


@dataclasses.dataclass
class Tuning:
    """The outcome of ``tune``: the C++ TuningResult, the gains as written (rounded) and their
    evaluation, with the config's and SIMC's for comparison."""

    vehicle: Any
    mode: str
    options: Any
    result: Any
    tuned: np.ndarray        # (n_dofs, 3), rounded
    tuned_eval: Any          # TuningEvaluation of ``tuned``
    integral_limits: dict    # DOF -> the integral limit the tuned gains were judged with

    @property
    def dofs(self) -> list:
        return list(self.result.dofs)

    @property
    def config(self) -> np.ndarray:
        return gains_array(self.result.initial)

    @property
    def simc(self) -> np.ndarray:
        return gains_array(self.result.simc)

    def evaluations(self) -> dict:
        """``config`` (absent when the file had no gains), ``simc`` and ``tuned`` evaluations."""
        out = {"simc": self.result.simc_eval, "tuned": self.tuned_eval}
        if np.any(self.config):
            out = {"config": self.result.initial_eval, **out}
        return out

    def itae_ratios(self, which: str = "tuned", against: str = "config") -> dict:
        """Per stepped DOF: the largest ratio over the models (nominal and corners) of ``which``'s
        step ITAE to ``against``'s (``tune`` keeps tuned / config <= ``options.itae_ratio`` on every
        model); empty when ``against`` was not evaluated (no config gains)."""
        ev = self.evaluations()
        if which not in ev or against not in ev:
            return {}
        ref = {f.name: f.itae for f in ev[against].runs if not f.disturbance}
        out: dict = {}
        for f in ev[which].runs:
            r = ref.get(f.name)
            if f.disturbance or r is None or not r > 0:
                continue
            out[f.dof] = max(out.get(f.dof, 0.0), f.itae / r)
        return {d: out[d] for d in self.dofs if d in out}

    def table(self) -> list:
        """Per DOF: the config's, SIMC's and the tuned p, i, d and the nominal step's ITAE (s^2)."""
        ev = self.evaluations()
        rows = []
        for k, d in enumerate(self.dofs):
            row = {"dof": d}
            for name, g in (("config", self.config), ("simc", self.simc), ("tuned", self.tuned)):
                row[name] = {"p": float(g[k, 0]), "i": float(g[k, 1]), "d": float(g[k, 2])}
                if name in ev:
                    x = ev[name].itae_nominal[k]
                    row[name]["itae_s2"] = None if math.isnan(x) else float(x)
            rows.append(row)
        return rows

    def summary(self) -> dict:
        """JSON-ready: settings, the three gain sets, their figures per run, the verdict."""
        r = self.result

        def figures(e: Any) -> dict:
            return {"objective": float(e.objective), "met": bool(e.met),
                    "max_violation": float(e.max_violation),
                    "itae_sum_s2": float(np.nansum(e.itae_nominal)),
                    "runs": [{"name": f.name, "corner": CORNERS[f.corner], "met": bool(f.met),
                              "itae_s2": f.itae, "overshoot_percent": f.overshoot_percent,
                              "settling_time_s": None if math.isnan(f.settling_time_s) else f.settling_time_s,
                              "steady_state_error": f.steady_state_error, "effort_s": f.effort_s,
                              "max_held_deviation": f.max_held_deviation, "max_thrust_N": f.max_thrust_N}
                             for f in e.runs]}

        return {
            "vehicle": self.vehicle.name, "mode": self.mode, "dofs": self.dofs,
            "algorithm": r.algorithm, "termination": r.termination, "start": r.start,
            "evaluations": r.evaluations, "full_evaluations": r.full_evaluations,
            "simulations": r.simulations, "reused": r.reused, "seconds": round(r.seconds, 3),
            "steps": [{"dof": s.dof, "step": s.step, "settle_s": s.settle_s,
                       "overshoot_percent": s.overshoot_percent, "sse": s.sse} for s in r.steps],
            "spread": {"inertia": list(self.options.spread_inertia),
                       "linear_damping": list(self.options.spread_linear_damping),
                       "quadratic_damping": list(self.options.spread_quadratic_damping)},
            "current_ned_m_s": list(self.options.current_ned_m_s),
            "gains": self.table(),
            "figures": {k: figures(e) for k, e in self.evaluations().items()},
            "itae_ratio_bound": float(self.options.itae_ratio),
            "itae_ratio_worst": self.itae_ratios(),
            "history": list(r.history),
        }

    def write_vehicle(self, vehicle_path: PathLike, out: Optional[PathLike] = None) -> str:
        """Writes the tuned p, i, d (and an integral limit set from scratch) of the mode into the
        vehicle YAML (in place, or to ``out``) with a comment block; the rest of the file is kept.
        Returns the new text."""
        text = Path(vehicle_path).read_text(encoding="utf-8")
        import yaml
        written = yaml.safe_load(text)["control_modes"][self.mode]
        from .. import parse_dof
        keys = {str(parse_dof(k)): k for k in written}
        gains = {}
        for k, d in enumerate(self.dofs):
            g = {"p": self.tuned[k, 0], "i": self.tuned[k, 1], "d": self.tuned[k, 2]}
            lim = self.integral_limits.get(d)
            if lim is not None and math.isfinite(lim) and "integral_limit" not in written[keys[d]]:
                g["integral_limit"] = float(f"{lim:.4g}")
            gains[keys[d]] = g
        ev = self.evaluations()
        now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        lines = [f"gains of {self.mode} auto-tuned by `mvp-gnc tune` on {now} ({self.result.algorithm}, "
                 f"{self.result.evaluations} closed-loop evaluations)",
                 f"on the model in this file and its corners ({', '.join(CORNERS[1:])}); sum of ITAE "
                 + ", ".join(f"{k} {np.nansum(e.itae_nominal):.3g} s^2" for k, e in ev.items()),
                 "bounds " + ("met" if self.tuned_eval.met else "NOT met") + " on every model; before: "
                 + ", ".join(f"{d} {{p: {self.config[k, 0]:g}, i: {self.config[k, 1]:g}, d: {self.config[k, 2]:g}}}"
                             for k, d in enumerate(self.dofs))]
        tuned = {d: tuple(self.tuned[k]) for k, d in enumerate(self.dofs)}

        def check(v: Any) -> None:
            m = v.mode(self.mode)
            for d, (p, i, dd) in tuned.items():
                g = m.gains[d]
                if (g.p, g.i, g.d) != (p, i, dd):
                    raise ValueError(f"{vehicle_path}: control_modes.{self.mode}.{d} = "
                                     f"{{p: {g.p}, i: {g.i}, d: {g.d}}}: expected the tuned {p, i, dd}")

        return update_mode_gains(vehicle_path, self.mode, gains, lines, out, check)


def tune(vehicle: Any, mode: str, *, settle_s: float = 30.0, steps: Optional[Sequence[Any]] = None,
         spread: Optional[Mapping[str, Any]] = None,
         progress: Optional[Callable[[int, float, float], None]] = None, **fields: Any) -> Tuning:
    """Tunes the p, i, d of ``mode`` on ``vehicle``'s model (the C++ tune_mode with NLopt).

    Parameters
    ----------
    vehicle : mvp_gnc.Vehicle
        The model (e.g. the vehicle file after ``mvp-gnc identify``) with the mode to tune; gains
        all 0 = from scratch (SIMC is then the start).
    mode : str
        The control mode; ValueError naming the defined modes if the vehicle has none of that name.
    settle_s : float
        Settling bound of the default steps, s (docs/control_figures.md: 30 s ALPHA, 10 s BlueROV2).
    steps : list of TuningStep, optional
        Steps and bounds instead of the defaults (one per DOF of the mode).
    spread : dict, optional
        Robustness corners (``spread_from_identification``); default 20 % on every parameter.
    progress : callable, optional
        ``progress(evaluation, objective, max_violation)`` after each closed-loop evaluation.
    **fields
        TuningOptions fields (threads, max_evaluations, algorithm, corners, current_ned_m_s, ...).

    Returns
    -------
    Tuning
        Gains as written (rounded to 4 significant digits, or 6 or all 17 when rounding would lose
        a bound the unrounded gains meet) and their evaluation, the config's and SIMC's for
        comparison.
    """
    options = make_options(vehicle, mode, settle_s=settle_s, steps=steps, spread=spread, **fields)
    result = _tn.tune_mode(vehicle, options, progress)
    limits = {d: g.integral_limit for d, g in result.tuned.gains.items()}
    # Judge the gains as written: rounded, with the integral limits the search used (from scratch,
    # an unbounded limit became the DOF's available wrench). Four significant digits unless that
    # loses a bound the search met by a hair; then six, then all of them.
    model = _tn.with_mode(vehicle, result.tuned)
    tuned, tuned_eval = written_gains(gains_array(result.tuned), result.tuned_eval.met,
                                      lambda g: evaluate_gains(model, options, g))
    return Tuning(vehicle, mode, options, result, tuned, tuned_eval, limits)


def gains_vehicle(tuning: Tuning, which: str = "tuned", corner: int = 0) -> Any:
    """The vehicle (nominal or a corner) with the mode's gains of ``which`` (config, simc, tuned)."""
    g = {"config": tuning.config, "simc": tuning.simc, "tuned": tuning.tuned}[which]
    v = tuning.vehicle if which == "config" else _tn.with_mode(tuning.vehicle, tuning.result.tuned)
    if corner:
        v = corner_vehicle(v, tuning.mode, tuning.options, corner)
    return with_gains(v, tuning.mode, g)


def write_summary(tuning: Tuning, path: PathLike) -> Path:
    path = Path(path)
    path.write_text(json.dumps(tuning.summary(), indent=2), encoding="utf-8")
    return path
