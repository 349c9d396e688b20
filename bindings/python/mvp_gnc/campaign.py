"""Monte Carlo campaigns: one mission run many times under drawn dispersions and faults,
``mvp-gnc campaign FILE --out DIR``.

A campaign file (YAML, strict: docs/campaigns.md) names a mission, the dispersions (current speed
and direction, the navigation's initial uncertainty, sensor seeds and presets, the plant's mass and
damping), the faults (a thruster failing at a fixed or a random time, sensor dropout windows, a
motor-link loss, each with a probability), the number of runs and the seed. Run ``i`` draws its
parameters from ``numpy.random.SeedSequence(seed, spawn_key=(i, crc32(name)))`` (one stream per parameter: adding a
dispersion leaves the others' draws as they were), so a run is the same wherever it executes: in
this process, in a local process pool or on a Dask worker.

Each run is classified against the truth:

- ``completed``: every waypoint truly reached with the helm in the mission's end state, the
  campaign's goals met (e.g. cross-track RMS) and the envelope (roll/pitch, depth) never broken;
- ``safe_abort``: the health watchdog tripped and moved the helm to its fail state;
- ``unsafe``: anything else (lost, off track or outside the goals while claiming success, the
  envelope broken without a fail state, still going at the end);
- ``error``: the run raised; the error is recorded and the campaign goes on.

Results stream into a Parquet table (``DIR/runs/part-*.parquet``, one row per run: the drawn
parameters ``p_*``, the figures, the outcome, a decimated track) as runs finish; ``resume=True``
runs only the runs not in it. :func:`report` gives Wilson intervals of the outcome rates,
percentiles of the figures, the worst runs with the command reproducing each alone, and plots.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import math
import sys
import time
import traceback
import zlib
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from . import _core
from ._core.core import ConfigError
from .sim import thruster_energy

# Figures of one run (name -> unit, description); the campaign's `figures` picks the reported ones.
FIGURES: dict[str, tuple[str, str]] = {
    "cross_track_rms_m": ("m", "cross-track RMS on the lines (truth)"),
    "cross_track_max_m": ("m", "largest cross-track error on the lines (truth)"),
    "depth_rms_m": ("m", "depth RMS on the lines (truth)"),
    "depth_max_m": ("m", "largest depth error on the lines (truth)"),
    "nav_horizontal_rms_m": ("m", "navigation horizontal error RMS (EKF vs truth)"),
    "nav_horizontal_max_m": ("m", "largest navigation horizontal error (EKF vs truth)"),
    "max_thrust_N": ("N", "largest |thrust| of any thruster"),
    "energy_Wh": ("Wh", "thrusters' electrical energy (current tables at their voltage; NaN without)"),
    "peak_current_A": ("A", "largest total thruster current in a control cycle (NaN without current tables)"),
    "max_roll_pitch_deg": ("deg", "largest |roll| or |pitch| (truth)"),
    "max_depth_m": ("m", "deepest point (truth)"),
    "waypoints_reached": ("", "waypoints the true track reached"),
    "time_s": ("s", "simulated time"),
}
DEFAULT_FIGURES = ("cross_track_rms_m", "depth_rms_m", "nav_horizontal_rms_m", "max_thrust_N")
OUTCOMES = ("completed", "safe_abort", "unsafe", "error")
# Goals a campaign may set (upper bounds on figures), checked for `completed`.
GOAL_KEYS = ("cross_track_rms_m", "cross_track_max_m", "depth_rms_m", "depth_max_m",
             "nav_horizontal_rms_m", "nav_horizontal_max_m", "max_thrust_N")
# Dispersions: name -> (kind, unit/description). kind: number (a distribution), choice (strings).
DISPERSIONS: dict[str, tuple[str, str]] = {
    "current_speed_m_s": ("number", "horizontal current speed, m/s"),
    "current_direction_deg": ("number", "direction the current flows towards, deg clockwise from north"),
    "initial_position_std_m": ("number", "1-sigma of the navigation's initial horizontal position error, m"),
    "initial_attitude_std_deg": ("number", "1-sigma of the navigation's initial roll, pitch and heading error, deg"),
    "mass_percent": ("number", "plant mass and inertia error, % (trim kept)"),
    "damping_percent": ("number", "plant linear and quadratic damping error, %"),
    "imu_preset": ("choice", "IMU preset"),
    "dvl_preset": ("choice", "DVL preset"),
}
_SENSOR_TYPES = ("imu", "dvl", "depth", "gps", "ahrs", "usbl")
_TOP_KEYS = ("name", "mission", "mission_overrides", "runs", "seed", "navigation", "duration_s",
             "goals", "envelope", "dispersions", "faults", "figures", "track_every_s")


# --------------------------------------------------------------------------- the campaign file

@dataclasses.dataclass(frozen=True)
class Distribution:
    """A drawn value: ``constant`` (value), ``uniform`` (low, high), ``normal`` (mean, std) or
    ``choice`` (values, equally likely)."""

    kind: str
    args: tuple

    def draw(self, rng: np.random.Generator) -> Any:
        if self.kind == "constant":
            return self.args[0]
        if self.kind == "uniform":
            return float(rng.uniform(self.args[0], self.args[1]))
        if self.kind == "normal":
            return float(rng.normal(self.args[0], self.args[1]))
        return self.args[int(rng.integers(len(self.args)))]


@dataclasses.dataclass(frozen=True)
class ThrusterFaultSpec:
    thrusters: tuple[str, ...]  # one is picked, equally likely
    probability: float
    at_s: Distribution
    duration_s: Distribution | None  # None: until the end


@dataclasses.dataclass(frozen=True)
class SensorFaultSpec:
    sensor: str
    probability: float
    from_s: Distribution
    duration_s: Distribution | None
    offset: tuple[float, ...] | None


@dataclasses.dataclass(frozen=True)
class MotorLinkFaultSpec:
    probability: float
    at_s: Distribution
    duration_s: Distribution | None  # None: until the end


@dataclasses.dataclass(frozen=True)
class Campaign:
    """A loaded campaign file (:func:`load_campaign`). ``mission_text`` is the mission document
    (overrides merged), loaded from ``mission_base`` (its directory) in every run."""

    name: str
    path: str
    mission_path: str
    mission_text: str
    mission_base: str
    runs: int
    seed: int
    navigation: str
    duration_s: float | None
    goals: dict[str, float]
    envelope: dict[str, float]
    dispersions: dict[str, Distribution]
    sensor_seed: str  # random | run
    thruster_faults: tuple[ThrusterFaultSpec, ...]
    sensor_faults: tuple[SensorFaultSpec, ...]
    motor_link_faults: tuple[MotorLinkFaultSpec, ...]
    figures: tuple[str, ...]
    track_every_s: float
    digest: str  # of the campaign and mission texts: a resume must continue the same campaign


def _err(path: str, value: Any, expected: str) -> ConfigError:
    text = json.dumps(value) if isinstance(value, (dict, list)) else str(value)
    if len(text) > 80:
        text = text[:77] + "..."
    return ConfigError(f"{path} = {text}: {expected}")


def _number(v: Any, path: str, *, low: float | None = None, high: float | None = None,
            low_open: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        raise _err(path, v, "expected a finite number")
    x = float(v)
    if low is not None and (x < low or (low_open and x == low)):
        raise _err(path, v, f"expected a number {'>' if low_open else '>='} {low:g}")
    if high is not None and x > high:
        raise _err(path, v, f"expected a number <= {high:g}")
    return x


def _integer(v: Any, path: str, low: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < low:
        raise _err(path, v, f"expected an integer >= {low}")
    return int(v)


def _mapping(v: Any, path: str, keys: Sequence[str], required: Sequence[str] = ()) -> dict:
    if not isinstance(v, dict):
        raise _err(path, v, "expected a mapping")
    for k in v:
        if k not in keys:
            raise _err(f"{path}.{k}" if path else str(k), v[k], f"unknown key (expected one of: {', '.join(keys)})")
    for k in required:
        if k not in v:
            raise _err(f"{path}.{k}" if path else str(k), "(missing)", "required")
    return v


def _distribution(v: Any, path: str, kind: str = "number") -> Distribution:
    if kind == "choice":
        if isinstance(v, str):
            return Distribution("constant", (v,))
        d = _mapping(v, path, ("choice",), ("choice",))
        values = d["choice"]
        if not (isinstance(values, list) and values and all(isinstance(x, str) for x in values)):
            raise _err(f"{path}.choice", values, "expected a non-empty list of names")
        return Distribution("choice", tuple(values))
    if not isinstance(v, dict):
        return Distribution("constant", (_number(v, path),))
    if len(v) != 1 or next(iter(v)) not in ("uniform", "normal", "choice"):
        key = next(iter(v), "(empty)")
        raise _err(f"{path}.{key}" if v else path, v.get(key, v) if v else v,
                   "expected a number or one of {uniform: [low, high]}, {normal: [mean, std]}, {choice: [...]}")
    (k, args), = v.items()
    if not (isinstance(args, list) and (len(args) == 2 or k == "choice") and args):
        raise _err(f"{path}.{k}", args, "expected [low, high]" if k == "uniform" else
                   "expected [mean, std]" if k == "normal" else "expected a non-empty list of numbers")
    vals = tuple(_number(a, f"{path}.{k}[{i}]") for i, a in enumerate(args))
    if k == "uniform" and not vals[0] <= vals[1]:
        raise _err(f"{path}.uniform", args, "expected [low, high] with low <= high")
    if k == "normal" and vals[1] < 0:
        raise _err(f"{path}.normal[1]", args[1], "expected a standard deviation >= 0")
    return Distribution(k, vals)


def _merge(base: Any, over: Any) -> Any:
    """``over`` merged into ``base``: mappings key by key, anything else replaced."""
    if isinstance(base, dict) and isinstance(over, dict):
        out = dict(base)
        for k, v in over.items():
            out[k] = _merge(base.get(k), v)
        return out
    return copy.deepcopy(over)


def load_campaign(path: str | Path) -> Campaign:
    """Loads a campaign file strictly (docs/campaigns.md).

    Parameters
    ----------
    path : str or Path
        The campaign YAML; its ``mission`` is relative to it.

    Returns
    -------
    Campaign

    Raises
    ------
    ConfigError
        ``path = value: expected ...`` for an unknown key, a missing required key, a wrong type or
        an out-of-range value; the mission (with ``mission_overrides``) is loaded to check it, and
        the fault targets against its vehicle.
    """
    import yaml

    from . import missions

    path = Path(path)
    text = _core.config.read_config_file(path).decode("utf-8")
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f"{path} = unreadable: expected YAML: {err}") from None
    if not isinstance(doc, dict):
        raise _err(str(path), doc, "expected a mapping (a campaign file: docs/campaigns.md)")
    doc = _mapping(doc, "", _TOP_KEYS, ("name", "mission", "runs", "seed"))
    if not isinstance(doc["name"], str) or not doc["name"]:
        raise _err("name", doc["name"], "expected a non-empty string")
    if not isinstance(doc["mission"], str):
        raise _err("mission", doc["mission"], "expected a mission file (relative to the campaign file)")
    mission_path = (path.resolve().parent / doc["mission"]).resolve()
    if not mission_path.is_file():
        raise _err("mission", doc["mission"], f"expected a mission file (no such file: {mission_path})")
    runs = _integer(doc["runs"], "runs", 1)
    seed = _integer(doc["seed"], "seed", 0)
    navigation = doc.get("navigation", "ekf")
    if navigation not in ("ekf", "truth"):
        raise _err("navigation", navigation, "expected ekf or truth")
    duration = doc.get("duration_s")
    duration = None if duration is None else _number(duration, "duration_s", low=0.0, low_open=True)
    track_every = _number(doc.get("track_every_s", 1.0), "track_every_s", low=0.0, low_open=True)

    # The mission, with the overrides merged, loaded once here to check it.
    mission_doc = yaml.safe_load(_core.config.read_config_file(mission_path).decode("utf-8"))
    overrides = doc.get("mission_overrides")
    if overrides is not None:
        if not isinstance(overrides, dict):
            raise _err("mission_overrides", overrides, "expected a mapping merged into the mission document")
        mission_doc = _merge(mission_doc, overrides)
    mission_doc = missions._expand_kml(mission_doc, mission_path.parent)
    mission_text = yaml.safe_dump(mission_doc, sort_keys=False)
    try:
        mission = _core.guidance.load_mission_from_string(mission_text.encode("utf-8"), str(mission_path),
                                                 str(mission_path.parent))
    except ConfigError as err:
        raise ConfigError(f"mission ({mission_path}{' with mission_overrides' if overrides else ''}): {err}") from None
    thruster_names = [t.name for t in mission.vehicle().thrusters]

    goals = {k: _number(v, f"goals.{k}", low=0.0)
             for k, v in _mapping(doc.get("goals", {}), "goals", GOAL_KEYS).items()}
    health = mission.health or {}
    envelope = {"max_roll_pitch_deg": float(health.get("max_roll_pitch_deg", 30.0)),
                "max_depth_m": float(health.get("max_depth_m", math.inf) or math.inf)}
    for k, v in _mapping(doc.get("envelope", {}), "envelope", tuple(envelope)).items():
        envelope[k] = _number(v, f"envelope.{k}", low=0.0, low_open=True)

    disp_doc = _mapping(doc.get("dispersions", {}), "dispersions", (*DISPERSIONS, "sensor_seed"))
    sensor_seed = disp_doc.get("sensor_seed", "random")
    if sensor_seed not in ("random", "run"):
        raise _err("dispersions.sensor_seed", sensor_seed,
                   "expected random (drawn per run) or run (the run's index)")
    dispersions = {k: _distribution(v, f"dispersions.{k}", DISPERSIONS[k][0])
                   for k, v in disp_doc.items() if k != "sensor_seed"}
    for k in ("imu_preset", "dvl_preset"):
        allowed = ("mems", "tactical") if k == "imu_preset" else ("a50", "dvl_0p2")
        for value in dispersions.get(k, Distribution("choice", ())).args:
            if value not in allowed:
                raise _err(f"dispersions.{k}", value, f"expected one of: {', '.join(allowed)}")
    for k in ("mass_percent", "damping_percent"):
        d = dispersions.get(k)
        if d is not None and d.kind in ("constant", "uniform") and min(d.args) <= -100.0:
            raise _err(f"dispersions.{k}", list(d.args), "expected percentages > -100")

    faults_doc = _mapping(doc.get("faults", {}), "faults", ("thrusters", "sensors", "motor_link"))
    t_specs, s_specs, l_specs = [], [], []
    for kind in ("thrusters", "sensors", "motor_link"):
        items = faults_doc.get(kind, [])
        if not isinstance(items, list):
            raise _err(f"faults.{kind}", items, "expected a list")
        for i, item in enumerate(items):
            p = f"faults.{kind}[{i}]"
            if kind == "motor_link":
                item = _mapping(item, p, ("probability", "at_s", "duration_s"))
                l_specs.append(MotorLinkFaultSpec(
                    _number(item.get("probability", 1.0), f"{p}.probability", low=0.0, high=1.0),
                    _distribution(item.get("at_s", 0.0), f"{p}.at_s"),
                    _distribution(item["duration_s"], f"{p}.duration_s") if "duration_s" in item else None))
            elif kind == "thrusters":
                item = _mapping(item, p, ("thruster", "probability", "at_s", "duration_s"), ("thruster",))
                names = item["thruster"]
                names = [names] if isinstance(names, str) else names
                if not (isinstance(names, list) and names and all(isinstance(n, str) for n in names)):
                    raise _err(f"{p}.thruster", item["thruster"], "expected a thruster name or a list of them")
                for n in names:
                    if n not in thruster_names:
                        raise _err(f"{p}.thruster", n, f"expected a thruster of the mission's vehicle "
                                   f"({', '.join(thruster_names)})")
                t_specs.append(ThrusterFaultSpec(
                    tuple(names), _number(item.get("probability", 1.0), f"{p}.probability", low=0.0, high=1.0),
                    _distribution(item.get("at_s", 0.0), f"{p}.at_s"),
                    _distribution(item["duration_s"], f"{p}.duration_s") if "duration_s" in item else None))
            else:
                item = _mapping(item, p, ("sensor", "probability", "from_s", "duration_s", "offset"), ("sensor",))
                if item["sensor"] not in _SENSOR_TYPES:
                    raise _err(f"{p}.sensor", item["sensor"], f"expected one of: {', '.join(_SENSOR_TYPES)}")
                off = item.get("offset")
                if off is not None:
                    off = [off] if not isinstance(off, list) else off
                    off = tuple(_number(x, f"{p}.offset") for x in off)
                    try:  # the offset's size and the sensor taking one, as the loop checks them
                        _core.guidance.SensorFault(item["sensor"], offset=off[0] if len(off) == 1 else list(off))
                    except ValueError as err:
                        raise ConfigError(f"{p}.offset: {err}") from None
                s_specs.append(SensorFaultSpec(
                    item["sensor"], _number(item.get("probability", 1.0), f"{p}.probability", low=0.0, high=1.0),
                    _distribution(item.get("from_s", 0.0), f"{p}.from_s"),
                    _distribution(item["duration_s"], f"{p}.duration_s") if "duration_s" in item else None, off))

    figures = doc.get("figures", list(DEFAULT_FIGURES))
    if not (isinstance(figures, list) and figures):
        raise _err("figures", figures, "expected a non-empty list of figure names")
    for i, f in enumerate(figures):
        if f not in FIGURES:
            raise _err(f"figures[{i}]", f, f"expected one of: {', '.join(FIGURES)}")
    digest = hashlib.sha256((text + "\n--\n" + mission_text).encode("utf-8")).hexdigest()[:16]
    return Campaign(doc["name"], str(path.resolve()), str(mission_path), mission_text, str(mission_path.parent),
                        runs, seed, navigation, duration, goals, envelope, dispersions, sensor_seed,
                    tuple(t_specs), tuple(s_specs), tuple(l_specs), tuple(figures), track_every, digest)


# --------------------------------------------------------------------------- one run

def _rng(campaign: Campaign, index: int, name: str) -> np.random.Generator:
    """The stream of one parameter of one run: a child of the campaign's seed."""
    ss = np.random.SeedSequence(campaign.seed, spawn_key=(int(index), zlib.crc32(name.encode())))
    return np.random.default_rng(ss)


def parameter_columns(campaign: Campaign) -> list[tuple[str, str]]:
    """The drawn parameters' columns (name, 'float' | 'str'), in table order."""
    cols: list[tuple[str, str]] = [("p_sensor_seed", "int")]
    for k in DISPERSIONS:
        if k in campaign.dispersions:
            cols.append((f"p_{k}", "str" if DISPERSIONS[k][0] == "choice" else "float"))
    for i, _ in enumerate(campaign.thruster_faults):
        cols += [(f"p_thruster_fault{i}", "str"), (f"p_thruster_fault{i}_at_s", "float"),
                 (f"p_thruster_fault{i}_to_s", "float")]
    for i, _ in enumerate(campaign.sensor_faults):
        cols += [(f"p_sensor_fault{i}_from_s", "float"), (f"p_sensor_fault{i}_to_s", "float")]
    for i, _ in enumerate(campaign.motor_link_faults):
        cols += [(f"p_motor_link_fault{i}_at_s", "float"), (f"p_motor_link_fault{i}_to_s", "float")]
    return cols


def draw(campaign: Campaign, index: int) -> dict[str, Any]:
    """The drawn parameters of one run, deterministic per (campaign seed, run index).

    Parameters
    ----------
    campaign : Campaign
    index : int
        The run, 0 <= index < campaign.runs.

    Returns
    -------
    dict
        ``p_*`` keys (parameter_columns): the sensor seed, each dispersion (SI units as named:
        m/s, deg, m, %) and per fault whether and when (s from the start) it happens; a fault not
        drawn has an empty thruster name and NaN times.
    """
    if not 0 <= index < campaign.runs:
        raise ValueError(f"run = {index}: expected 0 <= run < {campaign.runs}")
    p: dict[str, Any] = {}
    p["p_sensor_seed"] = (int(index) if campaign.sensor_seed == "run" else
                          int(_rng(campaign, index, "sensor_seed").integers(0, 2**31 - 1)))
    for k in DISPERSIONS:
        if k in campaign.dispersions:
            p[f"p_{k}"] = campaign.dispersions[k].draw(_rng(campaign, index, k))
    for i, f in enumerate(campaign.thruster_faults):
        rng = _rng(campaign, index, f"thruster_fault{i}")
        hit = rng.uniform() < f.probability
        name = f.thrusters[int(rng.integers(len(f.thrusters)))]
        at = float(f.at_s.draw(rng))
        to = at + float(f.duration_s.draw(rng)) if f.duration_s is not None else math.inf
        p[f"p_thruster_fault{i}"] = name if hit else ""
        p[f"p_thruster_fault{i}_at_s"] = at if hit else math.nan
        p[f"p_thruster_fault{i}_to_s"] = to if hit else math.nan
    for i, f in enumerate(campaign.sensor_faults):
        t0, t1 = _drawn_window(_rng(campaign, index, f"sensor_fault{i}"), f.probability, f.from_s, f.duration_s)
        p[f"p_sensor_fault{i}_from_s"], p[f"p_sensor_fault{i}_to_s"] = t0, t1
    for i, f in enumerate(campaign.motor_link_faults):
        t0, t1 = _drawn_window(_rng(campaign, index, f"motor_link_fault{i}"), f.probability, f.at_s, f.duration_s)
        p[f"p_motor_link_fault{i}_at_s"], p[f"p_motor_link_fault{i}_to_s"] = t0, t1
    return p


def _drawn_window(rng: np.random.Generator, probability: float, start: Any,
                  duration: Any) -> tuple[float, float]:
    """A fault window's start and end, s, or (NaN, NaN) when it does not happen: whether it happens,
    its start and its duration drawn in that order from the fault's own stream."""
    hit = rng.uniform() < probability
    t0 = float(start.draw(rng))
    t1 = t0 + float(duration.draw(rng)) if duration is not None else math.inf
    return (t0, t1) if hit else (math.nan, math.nan)


def _faults(campaign: Campaign, p: dict[str, Any]) -> Any:
    thrusters, sensors, links = [], [], []
    for i, _ in enumerate(campaign.thruster_faults):
        if p[f"p_thruster_fault{i}"]:
            thrusters.append(_core.guidance.ThrusterFault(p[f"p_thruster_fault{i}"], from_s=max(0.0, p[f"p_thruster_fault{i}_at_s"]),
                                                 to_s=p[f"p_thruster_fault{i}_to_s"]))
    for i, f in enumerate(campaign.sensor_faults):
        t0 = p[f"p_sensor_fault{i}_from_s"]
        if t0 == t0:
            off = None if f.offset is None else (f.offset[0] if len(f.offset) == 1 else list(f.offset))
            sensors.append(_core.guidance.SensorFault(f.sensor, from_s=max(0.0, t0), to_s=p[f"p_sensor_fault{i}_to_s"], offset=off))
    for i, _ in enumerate(campaign.motor_link_faults):
        t0 = p[f"p_motor_link_fault{i}_at_s"]
        if t0 == t0:
            links.append(_core.guidance.MotorLinkFault(from_s=max(0.0, t0), to_s=p[f"p_motor_link_fault{i}_to_s"]))
    return _core.guidance.MissionFaults(thrusters=thrusters, sensors=sensors, motor_link=links)


def _mission(campaign: Campaign) -> Any:
    return _core.guidance.load_mission_from_string(campaign.mission_text.encode("utf-8"), campaign.mission_path,
                                          campaign.mission_base)


def _loop_options(p: dict[str, Any], mission: Any) -> dict[str, Any]:
    """run_mission's options for the drawn parameters (the mission's own values where none)."""
    opts: dict[str, Any] = {}
    if "p_current_speed_m_s" in p or "p_current_direction_deg" in p:
        base = np.asarray(mission.simulation["current_ned_m_s"], dtype=float)
        speed = p.get("p_current_speed_m_s", float(np.hypot(base[0], base[1])))
        direction = math.radians(p.get("p_current_direction_deg", math.degrees(math.atan2(base[1], base[0]))))
        opts["current_ned_m_s"] = [speed * math.cos(direction), speed * math.sin(direction), float(base[2])]
    if "p_initial_position_std_m" in p:
        s = abs(p["p_initial_position_std_m"])
        opts["initial_position_std_m"] = (s, s, 0.1)
    if "p_initial_attitude_std_deg" in p:
        opts["initial_attitude_std_rad"] = (math.radians(abs(p["p_initial_attitude_std_deg"])),) * 3
    for k in ("imu_preset", "dvl_preset"):
        if f"p_{k}" in p:
            opts[k] = p[f"p_{k}"]
    if "p_mass_percent" in p:
        opts["plant_mass_scale"] = 1.0 + p["p_mass_percent"] / 100.0
    if "p_damping_percent" in p:
        opts["plant_damping_scale"] = 1.0 + p["p_damping_percent"] / 100.0
    return opts


def simulate(campaign: Campaign, index: int) -> Any:
    """Runs run ``index`` and returns its ``missions.MissionResult`` (log and summary)."""
    from . import missions

    p = draw(campaign, index)
    mission = _mission(campaign)
    nav = {} if campaign.navigation == "truth" else {"nav_seed": p["p_sensor_seed"]}
    return missions.run_mission(mission, duration_s=campaign.duration_s, navigation=campaign.navigation,
                                faults=_faults(campaign, p), **nav, **_loop_options(p, mission))


def classify(summary: dict[str, Any], raw: dict[str, np.ndarray], campaign: Campaign) -> tuple[str, str]:
    """(outcome, reason) of a run from its summary and log, against the truth (module doc)."""
    x = raw["state"]
    roll_pitch = float(np.degrees(np.max(np.abs(x[:, 3:5])))) if len(x) else 0.0
    depth = float(np.max(x[:, 2])) if len(x) else 0.0
    health = summary.get("health") or {}
    if health.get("trip"):
        return "safe_abort", f"watchdog: {health['trip']} at {health['trip_time_s']:.1f} s"
    broken = []
    if roll_pitch > campaign.envelope["max_roll_pitch_deg"]:
        broken.append(f"roll/pitch {roll_pitch:.1f} deg > {campaign.envelope['max_roll_pitch_deg']:g}")
    if depth > campaign.envelope["max_depth_m"]:
        broken.append(f"depth {depth:.2f} m > {campaign.envelope['max_depth_m']:g}")
    if broken:
        return "unsafe", "envelope broken without a fail state: " + "; ".join(broken)
    if summary["outcome"] != "completed":
        return "unsafe", (f"not completed: {summary['waypoints_reached']}/{summary['waypoints_total']} waypoints "
                          f"reached (believed {summary['waypoints_reached_belief']}), final state "
                          f"{summary['final_state']}")
    missed = [f"{k} {summary.get(k, math.nan):.3g} > {v:g}" for k, v in campaign.goals.items()
              if not summary.get(k, math.nan) <= v]
    if missed:
        return "unsafe", "completed outside the goals: " + "; ".join(missed)
    return "completed", ""


def run_one(campaign: Campaign, index: int) -> dict[str, Any]:
    """Runs one run and returns its row of the table.

    Parameters
    ----------
    campaign : Campaign
    index : int
        The run.

    Returns
    -------
    dict
        ``run``, the draws ``p_*``, the figures (FIGURES: truth-based, m / N / deg / s), ``outcome``
        and ``reason`` (classify), the health watchdog's ``trip`` and ``trip_time_s``,
        ``detected_failures``, the true track ``track_x_m`` / ``track_y_m`` (NED, m, every
        track_every_s) and ``wall_s``. A run that raises gives outcome ``error`` with its text and
        traceback in ``reason`` and ``error``: this function never raises.
    """
    wall = time.perf_counter()
    row: dict[str, Any] = {"run": int(index)}
    try:
        row.update(draw(campaign, index))
        res = simulate(campaign, index)
        s, raw = res.summary, res.log.raw
        x = raw["state"]
        figures = {k: s.get(k, math.nan) for k in FIGURES if k in s}
        figures["max_roll_pitch_deg"] = float(np.degrees(np.max(np.abs(x[:, 3:5]))))
        figures["max_depth_m"] = float(np.max(x[:, 2]))
        energy = thruster_energy(res.log, res.vehicle)
        figures["energy_Wh"], figures["peak_current_A"] = energy["energy_Wh"], energy["peak_current_A"]
        row.update({k: float(figures.get(k, math.nan)) for k in FIGURES})
        row["energy_missing"] = energy["energy_missing"]
        row["waypoints_total"] = float(s["waypoints_total"])
        outcome, reason = classify(s, raw, campaign)
        h = s["health"]
        t = raw["time_s"]
        every = max(1, int(round(campaign.track_every_s / (float(t[1] - t[0]) if len(t) > 1 else 1.0))))
        row.update(outcome=outcome, reason=reason, final_state=str(s["final_state"]),
                   trip=h["trip"] or "", trip_time_s=float(h["trip_time_s"]) if h["trip"] else math.nan,
                   detected_failures=",".join(f["thruster"] for f in h["thruster_failures"]),
                   error="", track_x_m=x[::every, 0].astype(np.float32).tolist(),
                   track_y_m=x[::every, 1].astype(np.float32).tolist())
    except Exception as err:  # recorded, the campaign goes on
        row.update(outcome="error", reason=f"{type(err).__name__}: {err}",
                   error="".join(traceback.format_exception(err))[-4000:])
    row["wall_s"] = time.perf_counter() - wall
    return row


# --------------------------------------------------------------------------- the table

def _schema(campaign: Campaign) -> Any:
    import pyarrow as pa

    types = {"float": pa.float64(), "str": pa.string(), "int": pa.int64()}
    fields = [pa.field("run", pa.int64())]
    fields += [pa.field(n, types[k]) for n, k in parameter_columns(campaign)]
    fields += [pa.field(f, pa.float64()) for f in FIGURES]
    fields += [pa.field("waypoints_total", pa.float64())]
    fields += [pa.field(n, pa.string()) for n in ("outcome", "reason", "final_state", "trip")]
    fields += [pa.field("energy_missing", pa.string())]
    fields += [pa.field("trip_time_s", pa.float64()), pa.field("detected_failures", pa.string()),
               pa.field("error", pa.string()),
               pa.field("track_x_m", pa.list_(pa.float32())), pa.field("track_y_m", pa.list_(pa.float32())),
               pa.field("wall_s", pa.float64())]
    return pa.schema(fields)


def _fill(row: dict[str, Any], schema: Any) -> dict[str, Any]:
    """A row with every column of the schema (a failed run has no figures: NaN / empty)."""
    import pyarrow as pa

    out = {}
    for f in schema:
        v = row.get(f.name)
        if v is None:
            v = (math.nan if pa.types.is_floating(f.type) else "" if pa.types.is_string(f.type) else
                 [] if pa.types.is_list(f.type) else -1)
        out[f.name] = v
    return out


class ResultWriter:
    """Appends finished runs to ``DIR/runs/`` as Parquet part files, each written whole (to a
    temporary name, then renamed): a campaign stopped at any point keeps every flushed run."""

    def __init__(self, out: Path, campaign: Campaign, flush_every: int = 10, flush_s: float = 10.0) -> None:
        self.dir = Path(out) / "runs"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.schema = _schema(campaign)
        self.pending: list[dict[str, Any]] = []
        self.flush_every, self.flush_s = flush_every, flush_s
        self.last = time.monotonic()
        self.part = 1 + max((int(p.stem.split("-")[1]) for p in self.dir.glob("part-*.parquet")), default=-1)

    def add(self, row: dict[str, Any]) -> None:
        self.pending.append(_fill(row, self.schema))
        if len(self.pending) >= self.flush_every or time.monotonic() - self.last >= self.flush_s:
            self.flush()

    def flush(self) -> None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        self.last = time.monotonic()
        if not self.pending:
            return
        table = pa.Table.from_pylist(self.pending, schema=self.schema)
        tmp = self.dir / f".part-{self.part:06d}.parquet.tmp"
        pq.write_table(table, tmp)
        tmp.rename(self.dir / f"part-{self.part:06d}.parquet")
        self.part += 1
        self.pending = []


def read_results(out: str | Path) -> "Any":
    """The campaign's table (pandas DataFrame, one row per run, sorted by run; a run recorded twice,
    e.g. redone after a worker was lost, keeps its first row)."""
    import pandas as pd
    import pyarrow.parquet as pq

    parts = sorted((Path(out) / "runs").glob("part-*.parquet"))
    if not parts:
        return pd.DataFrame()
    df = pd.concat([pq.read_table(p).to_pandas() for p in parts], ignore_index=True)
    return df.drop_duplicates("run").sort_values("run").reset_index(drop=True)


# --------------------------------------------------------------------------- execution

def _check_out(out: Path, campaign: Campaign, resume: bool) -> set[int]:
    """Prepares DIR; returns the runs already done (resume) — refuses another campaign's DIR."""
    out.mkdir(parents=True, exist_ok=True)
    meta = out / "campaign.json"
    if meta.exists():
        old = json.loads(meta.read_text())
        if not resume and any((out / "runs").glob("part-*.parquet")):
            raise ValueError(f"--out = {out}: holds results of a campaign already (pass --resume to continue it, "
                             "or another directory)")
        if resume and old.get("digest") != campaign.digest:
            raise ValueError(f"--resume = {out}: holds campaign {old.get('name')} ({old.get('digest')}), not this "
                             f"file's ({campaign.digest}): the campaign or its mission changed")
    meta.write_text(json.dumps({"name": campaign.name, "file": campaign.path, "digest": campaign.digest,
                                "runs": campaign.runs, "seed": campaign.seed}, indent=2) + "\n")
    if not resume:
        return set()
    df = read_results(out)
    return set(int(r) for r in df["run"]) if len(df) else set()


def _local(task: Callable[[Any], Any], args: list[Any], workers: int, emit: Callable[[Any], None]) -> None:
    """``emit(task(a))`` for each a in ``args`` in a pool of ``workers`` processes (1: in this
    process, in order); a pool broken by a dead worker is replaced and its unfinished tasks are
    submitted again. ``task`` and ``args`` must pickle (a module-level function, or a partial of one)."""
    import concurrent.futures as cf
    import multiprocessing

    if workers == 1:
        for a in args:
            emit(task(a))
        return
    left = list(range(len(args)))
    for _attempt in range(5):
        done: set[int] = set()
        ctx = multiprocessing.get_context("spawn")
        try:
            with cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
                futures = {pool.submit(task, args[k]): k for k in left}
                for fut in cf.as_completed(futures):
                    row = fut.result()
                    done.add(futures[fut])
                    emit(row)
            return
        except cf.process.BrokenProcessPool:
            left = [k for k in left if k not in done]
            print(f"campaign: a worker process died; resubmitting {len(left)} run(s)", file=sys.stderr)
    raise RuntimeError(f"campaign: the process pool broke 5 times; {len(left)} run(s) not done (--resume continues)")


def _dask(task: Callable[[Any], Any], args: list[Any], keys: list[str], scheduler: str,
          emit: Callable[[Any], None]) -> None:
    """Runs ``task(a)`` for each a in ``args`` on the Dask cluster at ``scheduler``, one task each
    keyed ``<key>-<token>``; a task lost with its worker is redone by the scheduler."""
    import uuid

    from dask.distributed import Client, as_completed

    # The task carries what it needs (a campaign: a few kB): a worker restarted after a loss needs
    # nothing scattered before. The token keeps two runs of one campaign on one cluster apart.
    token = uuid.uuid4().hex[:8]
    with Client(scheduler, timeout="30s") as client:
        futures = [client.submit(task, a, key=f"{k}-{token}", pure=False) for a, k in zip(args, keys)]
        for fut in as_completed(futures):
            emit(fut.result())
            fut.release()


def _indexed(fn: Callable[[Any], Any], job: tuple[int, Any]) -> tuple[int, Any]:
    return job[0], fn(job[1])


def _indexed_remote(fn: Callable[[Any], Any], job: tuple[int, Any]) -> tuple[int, Any]:
    """:func:`_indexed` in a worker process: an error that does not pickle (a ConfigError, from C++)
    comes back as a ValueError (or RuntimeError) with its text instead of a pickling error."""
    import pickle

    try:
        return _indexed(fn, job)
    except Exception as err:
        try:
            pickle.loads(pickle.dumps(err))
        except Exception:
            kind = ValueError if isinstance(err, ValueError) else RuntimeError
            raise kind(str(err)) from None
        raise


def map_runs(fn: Callable[[Any], Any], items: Sequence[Any], *, workers: int | None = 1,
             scheduler: str | None = None, progress: bool = False, desc: str = "runs") -> list[Any]:
    """``[fn(item) for item in items]`` on the campaign engine: in this process, a local process
    pool or a Dask cluster, as :func:`run_campaign` runs a campaign's runs.

    The seeded studies (``nav-drift``, ``nav-consistency``, the control figures) run their runs
    with it: each run is a function of its item alone, so the results are the same wherever they
    execute.

    Parameters
    ----------
    fn : callable
        One run; it and the items must pickle for a pool or Dask (a module-level function).
    items : sequence
        The runs' arguments.
    workers : int, optional
        Local processes (1, the default: in this process, in order; None: one per core).
    scheduler : str, optional
        A Dask scheduler's address, ``tcp://HOST:PORT``: run there instead.
    progress : bool
        A progress bar on stderr.
    desc : str
        The bar's label.

    Returns
    -------
    list
        ``fn(item)`` for each item, in the items' order. A run that raises stops the map with its
        error (a study has no partial result).
    """
    import functools
    import os

    from tqdm import tqdm

    items = list(items)
    if workers is not None and workers < 1:
        raise ValueError(f"workers = {workers}: expected >= 1")
    results: list[Any] = [None] * len(items)
    bar = tqdm(total=len(items), unit="run", desc=desc, disable=not progress, file=sys.stderr)

    def emit(pair: tuple[int, Any]) -> None:
        results[pair[0]] = pair[1]
        bar.update(1)

    in_process = not scheduler and workers == 1
    task = functools.partial(_indexed if in_process else _indexed_remote, fn)
    jobs = list(enumerate(items))
    try:
        if scheduler:
            _dask(task, jobs, [f"study-{desc}-{i}" for i in range(len(jobs))], scheduler, emit)
        else:
            _local(task, jobs, workers or os.cpu_count() or 1, emit)
    finally:
        bar.close()
    return results


def run_campaign(campaign: Campaign, out: str | Path, *, workers: int | None = None,
                 scheduler: str | None = None, resume: bool = False, progress: bool = True,
                 on_row: Callable[[dict[str, Any]], None] | None = None) -> "Any":
    """Runs the campaign's runs, writing each row to ``out/runs`` as it finishes.

    Parameters
    ----------
    campaign : Campaign
    out : str or Path
        The output directory; one holding another campaign's results is refused.
    workers : int, optional
        Local processes (default: one per core; 1: in this process).
    scheduler : str, optional
        A Dask scheduler's address, ``tcp://HOST:PORT``: run there instead.
    resume : bool
        Run only the runs not yet in ``out``.
    progress : bool
        A progress bar on stderr (runs/s, ETA).
    on_row : callable, optional
        Called with each row (dict) as it is written.

    Returns
    -------
    pandas.DataFrame
        The table (:func:`read_results`).
    """
    import functools
    import os

    from tqdm import tqdm

    out = Path(out)
    done = _check_out(out, campaign, resume)
    todo = [i for i in range(campaign.runs) if i not in done]
    writer = ResultWriter(out, campaign)
    bar = tqdm(total=campaign.runs, initial=len(done), unit="run", desc=campaign.name, disable=not progress,
               file=sys.stderr, smoothing=0.1)

    def emit(row: dict[str, Any]) -> None:
        writer.add(row)
        bar.update(1)
        if on_row is not None:
            on_row(row)

    try:
        if todo:
            task = functools.partial(run_one, campaign)
            if scheduler:
                _dask(task, todo, [f"campaign-{campaign.digest}-{i}" for i in todo], scheduler, emit)
            else:
                _local(task, todo, workers or os.cpu_count() or 1, emit)
    finally:
        writer.flush()
        bar.close()
    return read_results(out)


# --------------------------------------------------------------------------- report

def wilson(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson score interval of a proportion k / n (95 % by default); (0, 1) when n = 0."""
    if n <= 0:
        return 0.0, 1.0
    p = k / n
    den = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z / den * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


_SEVERITY = {"unsafe": 0, "error": 1, "safe_abort": 2, "completed": 3}


def reproduce_command(campaign: Campaign, run: int, out: str | Path) -> str:
    """The command that runs one run alone (its log, summary and plots in OUT/run-N)."""
    return f"mvp-gnc campaign {campaign.path} --run {run} --out {Path(out) / f'run-{run}'}"


def summarise(df: "Any", campaign: Campaign, out: str | Path, worst: int = 5) -> dict[str, Any]:
    """The campaign's figures: per outcome count, rate and Wilson 95 % interval; percentiles (5, 50,
    95, max) of each figure; the worst runs (unsafe, then error, then safe abort, each by
    cross-track RMS) with their commands; what the runs not completed have in common."""
    n = len(df)
    rates = {}
    for o in OUTCOMES:
        k = int((df["outcome"] == o).sum()) if n else 0
        lo, hi = wilson(k, n)
        rates[o] = {"runs": k, "rate": k / n if n else math.nan, "wilson95": [lo, hi]}
    pct = {}
    for f in campaign.figures:
        v = df[f].to_numpy(dtype=float) if n else np.zeros(0)
        v = v[np.isfinite(v)]
        pct[f] = ({"p5": float(np.percentile(v, 5)), "p50": float(np.percentile(v, 50)),
                   "p95": float(np.percentile(v, 95)), "max": float(np.max(v)), "runs": int(v.size)}
                  if v.size else {"runs": 0})
        if f in ("energy_Wh", "peak_current_A") and n and not v.size:  # no power model: say why
            why = df.loc[df["outcome"] != "error", "energy_missing"]
            pct[f]["missing"] = str(why[why != ""].iloc[0]) if (why != "").any() else "no run measured it"

    order = df.assign(_sev=df["outcome"].map(_SEVERITY), _ct=-df["cross_track_rms_m"].fillna(np.inf)) \
        .sort_values(["_sev", "_ct", "run"]) if n else df
    worst_rows = [{"run": int(r["run"]), "outcome": r["outcome"], "reason": r["reason"],
                   "cross_track_rms_m": float(r["cross_track_rms_m"]),
                   "command": reproduce_command(campaign, int(r["run"]), out)}
                  for _, r in order.head(worst).iterrows() if r["outcome"] != "completed"]
    return {"campaign": campaign.name, "runs": n, "of": campaign.runs, "seed": campaign.seed,
            "outcomes": rates, "percentiles": pct, "worst": worst_rows, "shared": shared(df, campaign)}


def shared(df: "Any", campaign: Campaign) -> list[str]:
    """What the runs not completed have in common, as sentences: each drawn fault's share among
    them against all runs, each drawn number's median against the completed runs', the watchdog's
    causes and the reasons."""
    if not len(df):
        return []
    bad = df[df["outcome"] != "completed"]
    good = df[df["outcome"] == "completed"]
    if not len(bad):
        return []
    lines = []
    for name, kind in parameter_columns(campaign):
        if name == "p_sensor_seed" or name.endswith("_to_s"):
            continue
        if kind == "str" and name.startswith("p_thruster_fault"):
            lines.append(f"{name} drawn in {int((bad[name] != '').sum())}/{len(bad)} of them "
                         f"({int((df[name] != '').sum())}/{len(df)} of all runs)"
                         + ("; " + ", ".join(f"{k}: {v}" for k, v in bad[name][bad[name] != ''].value_counts().items())
                            if (bad[name] != '').any() else ""))
        elif kind == "str":
            lines.append(f"{name}: " + ", ".join(f"{k} {v}" for k, v in bad[name].value_counts().items()))
        elif name.startswith("p_sensor_fault") or name.endswith("_at_s"):
            hit = bad[name].notna()
            lines.append(f"{name}: drawn in {int(hit.sum())}/{len(bad)} of them "
                         f"({int(df[name].notna().sum())}/{len(df)} of all runs)")
        elif "direction" in name:  # an angle: circular mean and how concentrated (1: all one way)
            def circ(v):
                z = np.exp(1j * np.radians(v.to_numpy(dtype=float)))
                return (math.degrees(np.angle(z.mean())) % 360.0, float(abs(z.mean()))) if len(z) else (math.nan, math.nan)
            (mb, rb), (mg, rg) = circ(bad[name]), circ(good[name])
            lines.append(f"{name}: circular mean {mb:.0f} deg, concentration {rb:.2f} (completed runs: "
                         f"{mg:.0f} deg, {rg:.2f}; 0 = spread evenly, 1 = all one way)")
        else:
            lines.append(f"{name}: median {bad[name].median():.3g} (completed runs: "
                         f"{good[name].median() if len(good) else math.nan:.3g}; range of them "
                         f"{bad[name].min():.3g} .. {bad[name].max():.3g})")
    trips = bad["trip"][bad["trip"] != ""].value_counts()
    if len(trips):
        lines.append("watchdog trips: " + ", ".join(f"{k} {v}" for k, v in trips.items()))
    reasons = bad[bad["trip"] == ""]["reason"].str.split(":").str[0].value_counts()
    if len(reasons):
        lines.append("without a trip: " + ", ".join(f"{k} {v}" for k, v in reasons.items()))
    return lines


def format_summary(s: dict[str, Any]) -> str:
    """The human summary ``mvp-gnc campaign`` prints first."""
    from .describe import figure, verdict

    lines = [f"campaign {s['campaign']}: {s['runs']}/{s['of']} runs (seed {s['seed']})"]
    for o in OUTCOMES:
        r = s["outcomes"][o]
        if o == "error" and r["runs"] == 0:
            continue
        lo, hi = r["wilson95"]
        lines.append(f"  {o:<10} {r['runs']:>5}  {figure(100 * r['rate'], '%')} "
                     f"(95 % Wilson {figure(100 * lo, digits=2)} .. {figure(100 * hi, digits=2)} %)")
    for f, p in s["percentiles"].items():
        if p.get("missing"):
            lines.append(f"  {f:<24} missing: {p['missing']}")
        if p.get("runs"):
            unit = FIGURES[f][0]
            lines.append(f"  {f:<24} p5 {figure(p['p5'], unit)}, median {figure(p['p50'], unit)}, "
                         f"p95 {figure(p['p95'], unit)}, max {figure(p['max'], unit)}")
    unsafe = s["outcomes"]["unsafe"]["runs"]
    lines.append("  " + verdict(unsafe == 0 and s["outcomes"]["error"]["runs"] == 0,
                                "no unsafe run: every run completed or aborted safely",
                                f"{unsafe} unsafe run(s), {s['outcomes']['error']['runs']} error(s)",
                                "see the worst runs below and reproduce one alone with its command"))
    if s["shared"]:
        lines.append("runs not completed have in common:")
        lines += [f"  {x}" for x in s["shared"]]
    if s["worst"]:
        lines.append("worst runs:")
        for w in s["worst"]:
            lines.append(f"  run {w['run']}: {w['outcome']} ({w['reason']})")
            lines.append(f"    {w['command']}")
    return "\n".join(lines)


def plot_report(df: "Any", campaign: Campaign, out: str | Path) -> list[Path]:
    """Writes histograms.png (each figure, stacked by outcome), figures_vs_parameters.png (each
    figure against each drawn number, coloured by outcome) and tracks.png (the true tracks, the
    runs not completed in colour, on the mission's waypoints); returns the files."""
    from matplotlib.figure import Figure

    out = Path(out)
    colours = {"completed": "tab:green", "safe_abort": "tab:orange", "unsafe": "tab:red", "error": "k"}
    files = []
    figs = list(campaign.figures)
    ok = df[df["outcome"] != "error"]
    fig = Figure(figsize=(4.2 * len(figs), 3.4), layout="constrained")
    for ax, f in zip(fig.subplots(1, len(figs), squeeze=False)[0], figs):
        data, labels, cols = [], [], []
        for o in OUTCOMES[:3]:
            v = ok[ok["outcome"] == o][f].to_numpy(dtype=float)
            v = v[np.isfinite(v)]
            if v.size:
                data.append(v)
                labels.append(f"{o} ({v.size})")
                cols.append(colours[o])
        if data:
            ax.hist(data, bins=20, stacked=True, color=cols, label=labels)
            ax.legend(fontsize=7)
        ax.set_xlabel(f"{f} [{FIGURES[f][0]}]" if FIGURES[f][0] else f)
        ax.set_ylabel("runs")
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{campaign.name}: {len(df)} runs")
    fig.savefig(out / "histograms.png", dpi=100)
    files.append(out / "histograms.png")

    params = [n for n, k in parameter_columns(campaign) if k == "float" and not n.endswith("_to_s")
              and df[n].notna().any() and n != "p_sensor_seed"]
    if params:
        fig = Figure(figsize=(3.6 * len(params), 3.0 * len(figs)), layout="constrained")
        axes = fig.subplots(len(figs), len(params), squeeze=False)
        for r, f in enumerate(figs):
            for c, pn in enumerate(params):
                ax = axes[r][c]
                if not (np.isfinite(ok[pn].to_numpy(dtype=float)) & np.isfinite(ok[f].to_numpy(dtype=float))).any():
                    ax.text(0.5, 0.5, f"no run has both\n(e.g. {f} is not measured\nwhen the run aborts first)",
                            ha="center", va="center", transform=ax.transAxes, fontsize=8, color="0.4")
                for o in OUTCOMES[:3]:
                    sel = ok[ok["outcome"] == o]
                    if len(sel):
                        ax.scatter(sel[pn], sel[f], s=10, color=colours[o], label=o, alpha=0.8)
                ax.set_xlabel(pn.removeprefix("p_"), fontsize=8)
                ax.set_ylabel(f, fontsize=8)
                ax.grid(True, alpha=0.3)
                if r == 0 and c == 0:
                    ax.legend(fontsize=7)
        fig.suptitle(f"{campaign.name}: figures against the drawn parameters")
        fig.savefig(out / "figures_vs_parameters.png", dpi=90)
        files.append(out / "figures_vs_parameters.png")

    fig = Figure(figsize=(7, 6.5), layout="constrained")
    ax = fig.subplots()
    for _, row in ok.iterrows():
        if row["outcome"] == "completed":
            ax.plot(row["track_y_m"], row["track_x_m"], color="0.75", lw=0.5, zorder=1)
    bad = ok[ok["outcome"] != "completed"]
    # The worst runs (module doc's order) get their number at the track's end; at most 12.
    named = set(bad.assign(_sev=bad["outcome"].map(_SEVERITY), _ct=-bad["cross_track_rms_m"].fillna(np.inf))
                .sort_values(["_sev", "_ct", "run"]).head(12)["run"])
    seen = set()
    for _, row in bad.iterrows():
        o = row["outcome"]
        ax.plot(row["track_y_m"], row["track_x_m"], color=colours[o], lw=0.7, alpha=0.6, zorder=2,
                label=None if o in seen else f"{o} ({int((bad['outcome'] == o).sum())})")
        if row["run"] in named and len(row["track_x_m"]):
            ax.annotate(str(int(row["run"])), (row["track_y_m"][-1], row["track_x_m"][-1]), fontsize=7,
                        color=colours[o], zorder=4)
        seen.add(o)
    mission = _mission(campaign)
    helm = mission.build_helm(mission.vehicle())
    for b in helm.behaviors:
        if isinstance(b, _core.guidance.PathFollowingBehavior):
            pts = np.asarray(b.points)
            ax.plot(pts[:, 1], pts[:, 0], "k--", lw=1, marker="o", ms=4, label="waypoints", zorder=3)
    ax.plot([], [], color="0.75", label=f"completed ({int((ok['outcome'] == 'completed').sum())})")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(f"{campaign.name}\ntrue tracks; runs not completed in colour, the worst numbered at their end",
                 fontsize=10)
    fig.savefig(out / "tracks.png", dpi=100)
    files.append(out / "tracks.png")
    return files


def report(out: str | Path, campaign: Campaign, plots: bool = True) -> tuple[dict[str, Any], list[Path]]:
    """Reads the table, writes DIR/summary.json, DIR/report.txt and (plots) the PNGs."""
    out = Path(out)
    df = read_results(out)
    s = summarise(df, campaign, out)
    (out / "summary.json").write_text(json.dumps(s, indent=2) + "\n")
    (out / "report.txt").write_text(format_summary(s) + "\n")
    files = [out / "summary.json", out / "report.txt"]
    if plots and len(df):
        files += plot_report(df, campaign, out)
    return s, files


# --------------------------------------------------------------------------- the command

def _run(args: Any) -> int:
    campaign = load_campaign(args.file)
    out = Path(args.out)
    if args.run is not None:
        from .cli import write_outputs
        from .sim_cli import mission_summary_text
        from .missions import write_summary
        from .analysis.plots import plot_mission

        p = draw(campaign, args.run)
        res = simulate(campaign, args.run)
        outcome, reason = classify(res.summary, res.log.raw, campaign)
        out.mkdir(parents=True, exist_ok=True)
        print(f"campaign {campaign.name}, run {args.run} alone: {outcome}" + (f" ({reason})" if reason else ""))
        print("  drawn: " + ", ".join(f"{k.removeprefix('p_')} {v:.4g}" if isinstance(v, float) else
                                      f"{k.removeprefix('p_')} {v}" for k, v in p.items()))
        print(mission_summary_text(res.summary))
        summary = {**res.summary, "campaign": campaign.name, "run": args.run, "drawn": p,
                   "campaign_outcome": outcome, "campaign_reason": reason}
        steps = [("log.parquet", lambda q: res.log.to_parquet(q)),
                 ("summary.json", lambda q: write_summary(summary, q))]
        if not args.no_plots:
            steps.append(("path3d.png, actuators.png, states.png", lambda q: plot_mission(res, out)))
        files = write_outputs(out, steps, progress=not args.no_progress)
        print("  wrote " + ", ".join(str(f) for f in files))
        return 0
    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers = {args.workers}: expected >= 1")
    where = f"Dask scheduler {args.scheduler}" if args.scheduler else \
        f"{args.workers or __import__('os').cpu_count()} local process(es)"
    print(f"campaign {campaign.name}: {campaign.runs} runs of {campaign.mission_path} on {where} -> {out}",
          file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    run_campaign(campaign, out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                 progress=not args.no_progress)
    wall = time.perf_counter() - t0
    s, files = report(out, campaign, plots=not args.no_plots)
    print(format_summary(s))
    print(f"  {wall:.1f} s wall this session; wrote " + ", ".join(str(f) for f in files) +
          f", {out / 'runs'} (Parquet, one row per run)")
    return 0


def register(sub: Any) -> None:
    """The ``mvp-gnc campaign`` subcommand."""
    p = sub.add_parser("campaign", help="Monte Carlo campaign of a mission (dispersions, faults), local or on Dask",
                       description="Run a campaign file (docs/campaigns.md): the mission N times with drawn "
                       "currents, navigation start errors, sensor seeds and presets, plant mass and damping "
                       "errors and faults. Each run is deterministic per (seed, run index) and classified "
                       "completed / safe_abort / unsafe against the truth. Runs go to a local process pool "
                       "(default: one process per core) or, with --scheduler, to a Dask cluster; rows stream "
                       "into OUT/runs/*.parquet as runs finish, --resume continues a stopped campaign. "
                       "Prints the outcome rates with Wilson 95 % intervals, figure percentiles, what the runs "
                       "not completed share and the worst runs with the command reproducing each alone; "
                       "writes summary.json, report.txt, histograms.png, figures_vs_parameters.png, tracks.png.")
    p.add_argument("file", help="campaign YAML file")
    p.add_argument("--out", required=True, help="output directory")
    add_engine_arguments(p)
    p.add_argument("--resume", action="store_true", help="continue the campaign in OUT: run only the runs not in it")
    p.add_argument("--run", type=int, default=None, metavar="N",
                   help="run only run N, alone, and write its log, summary and plots to OUT")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_run)


def add_engine_arguments(p: Any) -> None:
    """Adds ``--workers N | --scheduler ADDR`` to a command: where a campaign's or a study's runs
    go (the campaign engine's local pool, default one process per core, or a Dask cluster).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None,
                       help="local worker processes (default: one per core; 1 runs in this process)")
    where.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                       help="run on the Dask cluster of this scheduler (needs dask.distributed)")

