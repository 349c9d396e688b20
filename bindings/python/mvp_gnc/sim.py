"""Closed-loop simulation from Python: controller + allocator + thrust curves + simulator, run in
C++ (``mvp_gnc.SimulatedLoop``) at a control rate of 10–100 Hz and a physics rate ≥ 200 Hz.

>>> import mvp_gnc, mvp_gnc.sim as sim
>>> v = mvp_gnc.load_vehicle("examples/alpha/vehicle.yaml")              # doctest: +SKIP
>>> res = sim.step_response(v, mode="flight", dof="z", step=1.0)         # doctest: +SKIP
>>> res.metrics["settling_time_s"], res.log.to_dataframe().shape          # doctest: +SKIP

With ``navigation="ekf"`` the controller acts on the EKF's estimate instead of the true state
(``nav_error`` gives its error against the truth).

The log's columns are documented in docs/log_format.md.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ._core.core import DOF_NAMES, Status, parse_dof
from ._core.config import (
    DEFAULT_CONTROL_RATE_HZ,
    DEFAULT_PHYSICS_RATE_HZ,
    DEFAULT_THRUSTER_TIME_CONSTANT_S,
    Vehicle,
)
from ._core.runtime import SimulatedLoop
from .analysis.metrics import step_metrics

_STATUS = {int(s.value): str(s) for s in (Status.ok, Status.saturated, Status.fallback, Status.rejected)}


def _names(names: Sequence[str], codes: np.ndarray) -> np.ndarray:
    """The text column of integer codes: ``names[code]`` (a negative code counts from the end), as
    an object array, looked up in one numpy indexing."""
    return np.asarray(list(names), dtype=object)[np.asarray(codes, dtype=np.intp)]


def _status_names(codes: np.ndarray) -> np.ndarray:
    """Status codes (``Status`` values) as their names."""
    codes = np.asarray(codes, dtype=np.intp)
    unknown = set(np.unique(codes).tolist()) - set(_STATUS)
    if unknown:
        raise ValueError(f"status = {sorted(unknown)[0]}: expected one of {sorted(_STATUS)}")
    table = np.full(max(_STATUS) + 1, None, dtype=object)
    for value, name in _STATUS.items():
        table[value] = name
    return table[codes]


@dataclasses.dataclass
class Event:
    """At ``time_s`` (s from the run's start): switch to ``mode`` (None keeps it) and set the
    setpoints of some DOFs (canonical names or aliases; SI units, rad)."""

    time_s: float
    mode: str | None = None
    setpoint: Mapping[str, float] = dataclasses.field(default_factory=dict)


class SimLog:
    """One row per control cycle (docs/log_format.md): numpy arrays, a DataFrame, CSV, Parquet."""

    def __init__(self, raw: dict[str, np.ndarray], vehicle: Vehicle, helm: Any = None) -> None:
        self.raw = raw
        self.thrusters = [t.name for t in vehicle.thrusters]
        self.modes = [m.name for m in vehicle.control_modes]
        # With a helm: its state names and the owner names by code (docs/log_format.md).
        self.helm_states = list(helm.states) if helm is not None else []
        self.owner_names = list(helm.owner_names) if helm is not None else []
        self.loop: Any = None  # the SimulatedLoop that ran (mvp_gnc.sim.run sets it)

    @property
    def time_s(self) -> np.ndarray:
        return self.raw["time_s"]

    def true(self, dof: str) -> np.ndarray:
        """True state of one DOF over time."""
        return self.raw["state"][:, int(parse_dof(dof))]

    def estimate(self, dof: str) -> np.ndarray:
        """The navigation estimate of one DOF over time (runs with navigation='ekf')."""
        if "nav_state" not in self.raw:
            raise ValueError("estimate = none: the run had no navigation filter (navigation='truth')")
        return self.raw["nav_state"][:, int(parse_dof(dof))]

    def setpoint(self, dof: str) -> np.ndarray:
        return self.raw["setpoint"][:, int(parse_dof(dof))]

    def columns(self) -> dict[str, np.ndarray]:
        """The log as named columns, in the documented order: the C++ result's arrays (views, no
        copies) and the text columns as object arrays looked up from their codes."""
        r = self.raw
        cols: dict[str, Any] = {"time_s": r["time_s"], "mode": _names(self.modes, r["mode"])}
        for group, key in (("true", "state"), ("setpoint", "setpoint"),
                           ("tau_desired", "tau_desired"), ("tau_achieved", "tau_achieved")):
            for i, dof in enumerate(DOF_NAMES):
                cols[f"{group}.{dof}"] = r[key][:, i]
        for group in ("force_N", "command", "servo_rad", "thrust_actual_N"):
            for j, name in enumerate(self.thrusters):
                cols[f"{group}.{name}"] = r[group][:, j]
        if "nav_state" in r:  # navigation in the loop: the estimate the controller used
            for i, dof in enumerate(DOF_NAMES):
                cols[f"est.{dof}"] = r["nav_state"][:, i]
            for i, axis in enumerate(("n", "e", "d")):
                cols[f"nav.std_{axis}_m"] = r["nav_position_std_m"][:, i]
            cols["nav.nees"] = r["nav_position_nees"]
            cols["nav.accepted"] = r["nav_accepted"]
            cols["nav.rejected"] = r["nav_rejected"]
            cols["status.nav"] = _status_names(r["nav_status"])
        cols["status.control"] = _status_names(r["control_status"])
        cols["status.allocation"] = _status_names(r["allocation_status"])
        if self.helm_states and "helm_state" in r:
            codes = np.asarray(r["helm_state"])  # negative: no state (empty text)
            cols["helm.state"] = _names(self.helm_states + [""],
                                        np.where(codes >= 0, codes, len(self.helm_states)))
            cols["helm.progress"] = r["helm_progress"]
            # codes -1 last, -2 hold, -3 not in the mode (empty), then the owners by index
            owners = self.owner_names + ["", "hold", "last"]
            for i, dof in enumerate(DOF_NAMES):
                codes = r["helm_owner"][:, i]
                if np.all(codes == -3):
                    continue
                cols[f"owner.{dof}"] = _names(owners, codes)
        return cols

    def to_dataframe(self) -> "Any":
        """A pandas DataFrame (pandas must be installed)."""
        import pandas as pd
        return pd.DataFrame(self.columns())

    def to_csv(self, path: str | Path) -> Path:
        """Writes the columns as CSV: a header of the names, then one line per control cycle;
        numbers as Python's ``repr(float(x))`` (the shortest text that reads back to the same
        double: integer columns as ``3.0``), text as is, no quoting. Each column is formatted by
        ``map(repr, ...)`` over its values and the lines joined by ``str.join``: no Python code runs
        per row or per value."""
        path = Path(path)
        cols = self.columns()
        text = [map(str, v.tolist()) if v.dtype == object else map(repr, np.asarray(v, dtype=np.float64).tolist())
                for v in cols.values()]
        with path.open("w") as out:
            out.write(",".join(cols) + "\n")
            if len(cols["time_s"]):
                out.write("\n".join(map(",".join, zip(*text))) + "\n")
        return path

    def to_parquet(self, path: str | Path) -> Path | None:
        """Writes Parquet when pyarrow is installed; returns None otherwise."""
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            return None
        cols = self.columns()
        table = pa.table({k: (pa.array(v, type=pa.string()) if v.dtype == object else v)
                          for k, v in cols.items()})
        pq.write_table(table, str(path))
        return Path(path)


def read_log(path: str | Path) -> "Any":
    """Reads a log written by SimLog.to_csv or to_parquet.

    Parameters
    ----------
    path : str or Path
        A ``.csv`` or ``.parquet`` file.

    Returns
    -------
    pandas.DataFrame
        One row per control cycle, the columns of :attr:`SimLog.columns`.
    """
    import pandas as pd
    path = Path(path)
    return pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)


def run(vehicle: Vehicle, duration_s: float, *, events: Sequence[Event] = (),
        initial_state: Sequence[float] | None = None, mode: str | None = None,
        control_rate_Hz: float = DEFAULT_CONTROL_RATE_HZ, physics_rate_Hz: float = DEFAULT_PHYSICS_RATE_HZ,
        current_ned_m_s: Sequence[float] = (0.0, 0.0, 0.0),
        thruster_time_constant_s: float = DEFAULT_THRUSTER_TIME_CONSTANT_S, restoring_feedforward: bool = True,
        navigation: str = "truth", nav_seed: int = 0, seabed_depth_m: float = float("inf"),
        **nav_options: Any) -> SimLog:
    """Runs the closed loop (controller, allocator, thrust curves, 6-DOF plant; in C++) and logs it.

    Parameters
    ----------
    vehicle : Vehicle
        From :func:`mvp_gnc.load_vehicle`; needs at least one control mode.
    duration_s : float
        Simulated time, s.
    events : sequence of Event, optional
        Mode switches and setpoint changes at given times.
    initial_state : array_like, shape (12,), optional
        True state in DOF order (world pose NED m / ZYX Euler rad, body velocities m/s, rad/s);
        default at rest 2 m deep. The setpoints start at it (velocities 0).
    mode : str, optional
        Initial control mode (default the vehicle's first).
    control_rate_Hz, physics_rate_Hz : float
        Loop and plant rates, Hz.
    current_ned_m_s : array_like, shape (3,)
        Water current in the world frame (NED), m/s.
    thruster_time_constant_s : float
        First-order lag of the thrusters, s.
    restoring_feedforward : bool
        Add the known weight/buoyancy wrench g(η) to the PID outputs.
    navigation : {'truth', 'ekf'}
        What the controller sees: the true state, or the EKF's estimate fed by the vehicle's
        simulated sensors seeded by ``nav_seed`` (the log then has ``est.*`` columns).
    nav_seed : int
        Seed of the simulated sensors' noise.
    seabed_depth_m : float
        Depth of a flat seabed, m (inf: none).
    **nav_options
        Passed to ``SimulatedLoop`` (nav_initialisation, imu_preset, dvl_preset, ahrs_preset,
        initial_position_std_m, ..., nav_seafloor_depth_m).

    Returns
    -------
    SimLog
        Per cycle: time, true and estimated state, setpoints, thrusts, commands, statuses.
    """
    modes = [m.name for m in vehicle.control_modes]
    if not modes:
        raise ValueError(f"vehicle {vehicle.name} = no control_modes: expected at least one")

    def mode_index(name: str | None) -> int:
        if name is None:
            return -1
        if name not in modes:
            raise ValueError(f"mode = {name}: unknown control mode (defined: {', '.join(modes)})")
        return modes.index(name)

    state = np.zeros(12) if initial_state is None else np.asarray(initial_state, dtype=float)
    if initial_state is None:
        state[2] = 2.0
    if state.shape != (12,):
        raise ValueError(f"initial_state = shape {state.shape}: expected shape (12,)")
    loop = SimulatedLoop(vehicle, control_rate_Hz, physics_rate_Hz, thruster_time_constant_s,
                      np.asarray(current_ned_m_s, dtype=float), restoring_feedforward,
                      float(seabed_depth_m), navigation=navigation, nav_seed=int(nav_seed),
                      **nav_options)
    loop.reset(state)
    raw_events = [(0.0, mode_index(mode or modes[0]), {})]
    for e in sorted(events, key=lambda e: e.time_s):
        raw_events.append((float(e.time_s), mode_index(e.mode), {str(k): float(v) for k, v in e.setpoint.items()}))
    log = SimLog(loop.run(float(duration_s), raw_events), vehicle)
    log.loop = loop
    return log


@dataclasses.dataclass
class StepResult:
    log: SimLog
    dof: str
    initial: float
    target: float
    step_time_s: float
    metrics: dict[str, float]


def step_response(vehicle: Vehicle, *, mode: str, dof: str, step: float, duration_s: float = 60.0,
                  step_time_s: float = 2.0, initial_state: Sequence[float] | None = None,
                  setpoints: Mapping[str, float] | None = None, **kwargs: Any) -> StepResult:
    """A step response in the closed loop: ``dof`` steps by ``step`` at ``step_time_s``.

    Parameters
    ----------
    vehicle : Vehicle
        From :func:`mvp_gnc.load_vehicle`.
    mode : str
        A control mode of the vehicle that controls ``dof``.
    dof : str
        DOF name or alias (``"z"``, ``"depth"``, ``"u"`` ...).
    step : float
        Size of the step in the DOF's unit (m, rad, m/s, rad/s).
    duration_s, step_time_s : float
        Length of the run and time of the step, s.
    initial_state : array_like, shape (12,), optional
        As for :func:`run` (default at rest 2 m deep).
    setpoints : mapping of str to float, optional
        What the mode's other DOFs hold (default: the initial state, velocities 0).
    **kwargs
        Passed to :func:`run`.

    Returns
    -------
    StepResult
        The log and the figures: rise_time_s, overshoot_percent, settling_time_s,
        steady_state_error, max_thrust_N.
    """
    canonical = str(parse_dof(dof))
    names = {m.name: m for m in vehicle.control_modes}
    if mode not in names:
        raise ValueError(f"mode = {mode}: unknown control mode (defined: {', '.join(names)})")
    if canonical not in names[mode].dofs:
        raise ValueError(f"dof = {dof}: not controlled in mode {mode} (its DOFs: {', '.join(names[mode].dofs)})")
    state = np.zeros(12) if initial_state is None else np.asarray(initial_state, dtype=float)
    if initial_state is None:
        state[2] = 2.0
    i = DOF_NAMES.index(canonical)
    hold = {d: float(state[DOF_NAMES.index(d)]) if DOF_NAMES.index(d) < 6 else 0.0
            for d in names[mode].dofs}
    hold.update({str(parse_dof(k)): float(v) for k, v in (setpoints or {}).items()})
    initial = hold[canonical]
    target = initial + float(step)
    events = [Event(0.0, mode, hold), Event(step_time_s, None, {canonical: target})]
    log = run(vehicle, duration_s, events=events, initial_state=state, mode=mode, **kwargs)
    m = step_metrics(log.time_s, log.raw["state"][:, i], initial, target, step_time_s,
                     angle=canonical in ("roll", "pitch", "yaw"))
    m["max_thrust_N"] = float(np.max(np.abs(log.raw["thrust_actual_N"])))
    return StepResult(log, canonical, initial, target, step_time_s, m)


def nav_error(log: SimLog) -> dict[str, float]:
    """Navigation error against the true state over a run with ``navigation='ekf'``.

    Parameters
    ----------
    log : SimLog
        From :func:`run` with ``navigation='ekf'``.

    Returns
    -------
    dict of str to float
        Horizontal RMS, final and max error (m), depth RMS (m), heading RMS (deg), the mean
        position NEES (3 DOF: about 3 when the covariance is honest) and the update counts; every
        key contains ``nav``.
    """
    r = log.raw
    if "nav_state" not in r:
        raise ValueError("log = without navigation: expected a run with navigation='ekf'")
    e = r["nav_state"] - r["state"]
    h = np.hypot(e[:, 0], e[:, 1])
    yaw = np.angle(np.exp(1j * e[:, 5]))
    return {
        "nav_horizontal_rms_m": float(np.sqrt(np.mean(h ** 2))),
        "nav_horizontal_final_m": float(h[-1]),
        "nav_horizontal_max_m": float(np.max(h)),
        "nav_depth_rms_m": float(np.sqrt(np.mean(e[:, 2] ** 2))),
        "nav_heading_rms_deg": float(np.degrees(np.sqrt(np.mean(yaw ** 2)))),
        "nav_position_nees_mean": float(np.mean(r["nav_position_nees"])),
        "nav_updates_accepted": int(r["nav_accepted"][-1]),
        "nav_updates_rejected": int(r["nav_rejected"][-1]),
    }


def thruster_energy(log: SimLog, vehicle: Vehicle) -> dict[str, Any]:
    """Electrical energy and peak current of the thrusters over a run, from their thrust curves'
    current tables (the bench table's current against command, ``thrust_curve`` ``current``).

    Each thruster draws ``ThrustCurve.current_A(u)`` for the command u the allocator sent it in a
    control cycle (the ESC's input, held for the cycle), at the curve's voltage
    (``ThrustCurve.voltage_V``: the table's voltage, or a voltage table's nominal voltage); the
    vehicle file declares no bus voltage of its own. Power = Σ over thrusters of current × voltage;
    energy = Σ over cycles of power × the cycle's length (the last row: the median cycle).

    Parameters
    ----------
    log : SimLog
        A run's log (its ``command`` columns).
    vehicle : Vehicle
        The vehicle that flew it.

    Returns
    -------
    dict
        ``energy_Wh`` (Wh), ``peak_current_A`` (A, the largest total over thrusters in a cycle),
        ``mean_power_W`` (W) and ``energy_missing``: '' when measured, else why they are NaN (the
        thrusters without a current table, or without a voltage). Never 0 for "no model".
    """
    nan = float("nan")
    curves = [(t.name, t.curve()) for t in vehicle.thrusters]
    no_table = [n for n, c in curves if not c.has_current]
    no_volt = [n for n, c in curves if c.has_current and not np.isfinite(c.voltage_V)]
    if no_table or no_volt:
        why = []
        if no_table:
            why.append("no current table in the thrust curve of " + ", ".join(no_table))
        if no_volt:
            why.append("no voltage_V (the current table's voltage) for " + ", ".join(no_volt))
        return {"energy_Wh": nan, "peak_current_A": nan, "mean_power_W": nan, "energy_missing": "; ".join(why)}
    u = np.asarray(log.raw["command"], dtype=float)
    t = np.asarray(log.raw["time_s"], dtype=float)
    if len(t) == 0:
        return {"energy_Wh": nan, "peak_current_A": nan, "mean_power_W": nan, "energy_missing": "empty log"}
    current = np.zeros(len(t))
    power = np.zeros(len(t))
    for j, (_, c) in enumerate(curves):
        current += np.asarray(c.current_A(u[:, j]), dtype=float)
        power += np.asarray(c.power_W(u[:, j]), dtype=float)
    dt = np.empty(len(t))
    dt[:-1] = np.diff(t)
    dt[-1] = float(np.median(dt[:-1])) if len(t) > 1 else 0.0
    duration = float(np.sum(dt))
    energy_J = float(np.sum(power * dt))
    return {"energy_Wh": energy_J / 3600.0, "peak_current_A": float(np.max(current)),
            "mean_power_W": energy_J / duration if duration > 0 else nan, "energy_missing": ""}


def run_task(task: tuple[str, str, dict[str, Any]]) -> Any:
    """One study run as a task of the campaign engine (:func:`mvp_gnc.campaign.map_runs`):
    ``(what, vehicle file, keyword arguments)`` -> :func:`run` (a SimLog) or
    :func:`step_response` (a StepResult) of the vehicle in that file.

    The task and its result pickle (a Vehicle and a SimulatedLoop do not): the vehicle is loaded
    from its file in the worker, and the log comes back without its loop (``log.loop`` None).

    Parameters
    ----------
    task : tuple of (str, str, dict)
        ``what`` ('run' or 'step_response'), the vehicle YAML's path, the function's keywords (for
        'run' also ``duration_s``).

    Returns
    -------
    SimLog or StepResult
    """
    from ._core.config import load_vehicle

    what, vehicle_file, kwargs = task
    vehicle = load_vehicle(str(vehicle_file))
    if what == "run":
        kw = dict(kwargs)
        log = run(vehicle, kw.pop("duration_s"), **kw)
        log.loop = None
        return log
    if what == "step_response":
        res = step_response(vehicle, **kwargs)
        res.log.loop = None
        return res
    raise ValueError(f"task = {what}: expected run or step_response")
