"""Log readers: the project's own logs (CSV/Parquet of ``mvp-gnc sim``, docs/log_format.md),
``rostopic echo -p`` CSV files and ROS 1 bags / ROS 2 bags (sqlite3 or MCAP storage, read with
``rosbags``: no ROS install) described by a small mapping YAML, aligned onto one uniform time base.

>>> from mvp_gnc.analysis import logs
>>> sig = logs.read_project_log("log.csv", vehicle)                            # doctest: +SKIP
>>> sig = logs.read_mapped("navigation_state_0.csv", logs.load_mapping("map.yaml"))  # doctest: +SKIP
>>> sig = logs.read_mapped("dive.bag", logs.load_mapping("bag_map.yaml"))       # doctest: +SKIP

Every reader returns :class:`Signals`: on a uniform grid, the pose (x y z NED, m; roll pitch yaw ZYX,
rad), the body velocities (u v w p q r, FRD; m/s, rad/s) and the commanded body wrench (X Y Z K M N;
N, N m), a validity mask and the gaps found. Alignment rules (docs/log_readers.md):

- the grid runs over the time every stream covers, at ``rate_Hz`` (a project log keeps its own
  control period);
- continuous signals (pose, velocity, rates) are interpolated linearly (angles unwrapped first);
- commands are held by their sender until the next one (zero-order hold): a grid sample is the
  command's mean over the grid cell [t - dt/2, t + dt/2), so a model that interpolates the samples
  linearly sees no extra half-cell delay;
- a stream interval longer than ``gap_factor`` times the larger of its median period and the grid
  period is a gap: the grid samples inside it are invalid and the gap is reported.

Bad input (missing file, unknown stream, topic or field, non-monotone time, a constant signal) raises
:class:`LogError` whose message names it, in the form ``where = value: what was expected``.
"""

from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import yaml

PathLike = Union[str, Path]

#: Pose and velocity column names, DOF order (DESIGN.md).
POSE = ("x", "y", "z", "roll", "pitch", "yaw")
VELOCITY = ("u", "v", "w", "p", "q", "r")
#: Below this standard deviation (SI units: m, rad, m/s, rad/s, N, N m) a signal is constant.
CONSTANT_STD = 1e-5
#: A stream interval longer than this many median periods is a gap.
GAP_FACTOR = 3.0


class LogError(ValueError):
    """A log or mapping that cannot be read as asked; the message names the file and field."""


@dataclasses.dataclass
class Signals:
    """Aligned log signals on one uniform time base (N samples, period ``dt_s``).

    time_s: (N,) s from the log's time origin; pose: (N, 6) x y z (NED, m), roll pitch yaw (ZYX,
    rad); velocity: (N, 6) body u v w (m/s) p q r (rad/s); wrench: (N, 6) commanded body wrench
    (N, N m); valid: (N,) False inside gaps; mode: (N,) control-mode names or None; gaps: (start,
    end) s of each gap; source: where it came from; notes: what the reader assumed.
    """

    time_s: np.ndarray
    pose: np.ndarray
    velocity: np.ndarray
    wrench: np.ndarray
    valid: np.ndarray
    source: str
    mode: Optional[np.ndarray] = None
    gaps: list = dataclasses.field(default_factory=list)
    notes: list = dataclasses.field(default_factory=list)

    @property
    def dt_s(self) -> float:
        return float(self.time_s[1] - self.time_s[0])

    def __len__(self) -> int:
        return int(self.time_s.shape[0])

    def check(self, dofs: Sequence[str]) -> None:
        """Raises LogError when a signal identification of ``dofs`` needs is constant."""
        for d in dofs:
            j = VELOCITY.index(d)
            for name, arr in ((f"velocity.{d}", self.velocity[:, j]), (f"wrench.{d}", self.wrench[:, j])):
                x = arr[self.valid]
                if x.size == 0 or float(np.std(x)) < CONSTANT_STD:
                    raise LogError(f"{self.source}: {name} = constant {float(np.mean(x)) if x.size else 'empty'}"
                                   f": expected a signal that varies (std >= {CONSTANT_STD}) to identify {d}")


# ---- tables -----------------------------------------------------------------------------------

def read_table(path: PathLike) -> dict:
    """A CSV (header row) or Parquet file as ``{column: array}``; numeric columns as float64,
    others as object arrays. Raises LogError naming the file when it cannot be read."""
    path = Path(path)
    if not path.is_file():
        raise LogError(f"file = {path}: expected an existing log file")
    if path.suffix == ".parquet":
        try:
            import pyarrow.parquet as pq
        except ImportError:
            raise LogError(f"file = {path}: reading Parquet needs pyarrow (pip install pyarrow)") from None
        table = pq.read_table(str(path))
        out = {}
        for name in table.column_names:
            col = table.column(name).to_numpy(zero_copy_only=False)
            out[name] = col.astype(float) if col.dtype.kind in "biuf" else col.astype(object)
        return out
    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise LogError(f"file = {path}: expected a header row")
    header, body = rows[0], rows[1:]
    out = {}
    for j, name in enumerate(header):
        col = [r[j] if j < len(r) else "" for r in body]
        try:
            out[name] = np.array([float(x) if x != "" else math.nan for x in col], dtype=float)
        except ValueError:
            out[name] = np.array(col, dtype=object)
    return out


def _column(table: Mapping[str, np.ndarray], name: str, where: str) -> np.ndarray:
    if name not in table:
        known = ", ".join(list(table)[:12]) + (", ..." if len(table) > 12 else "")
        raise LogError(f"{where} = {name}: no such column (columns: {known})")
    col = table[name]
    if col.dtype == object:
        raise LogError(f"{where} = {name}: expected a numeric column")
    return col


def _time(table: Mapping[str, np.ndarray], name: str, scale: float, where: str) -> np.ndarray:
    t = _column(table, name, where) * scale
    if not np.all(np.isfinite(t)):
        k = int(np.argmin(np.isfinite(t)))
        raise LogError(f"{where}: {name}[{k}] = {t[k]}: expected a finite time")
    d = np.diff(t)
    if np.any(d <= 0):
        k = int(np.argmax(d <= 0)) + 1
        raise LogError(f"{where}: {name}[{k}] = {t[k]!r}: time must increase (previous {t[k - 1]!r})")
    return t


# ---- resampling -------------------------------------------------------------------------------

def _interp(t_grid: np.ndarray, t: np.ndarray, y: np.ndarray, angle: bool = False) -> np.ndarray:
    if angle:
        out = np.interp(t_grid, t, np.unwrap(y))
        return (out + np.pi) % (2 * np.pi) - np.pi
    return np.interp(t_grid, t, y)


def _cell_mean(t_grid: np.ndarray, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Mean over [t_k - dt/2, t_k + dt/2) of the zero-order hold of (t, y) (held before t[0] too)."""
    dt = t_grid[1] - t_grid[0]
    # Cumulative integral of the held signal at the sample times, then at any time by linearity.
    seg = np.diff(t) * y[:-1]
    cum = np.concatenate(([0.0], np.cumsum(seg)))

    def integral(s: np.ndarray) -> np.ndarray:
        k = np.clip(np.searchsorted(t, s, side="right") - 1, 0, len(t) - 1)
        return cum[k] + (s - t[k]) * y[k]

    return (integral(t_grid + dt / 2) - integral(t_grid - dt / 2)) / dt


def _gaps(t: np.ndarray, factor: float, grid_dt: float = 0.0) -> list:
    """Intervals longer than factor x max(the stream's median period, the grid period)."""
    d = np.diff(t)
    if d.size == 0:
        return []
    limit = factor * max(float(np.median(d)), grid_dt)
    return [(float(t[k]), float(t[k + 1])) for k in np.nonzero(d > limit)[0]]


def _euler_rates_to_body(rpy: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """ω = T(η)⁻¹ η̇ (Fossen's ZYX Euler-rate map inverted), rows of (roll, pitch, yaw)."""
    phi, theta = rpy[:, 0], rpy[:, 1]
    dphi, dtheta, dpsi = rates.T
    p = dphi - np.sin(theta) * dpsi
    q = np.cos(phi) * dtheta + np.sin(phi) * np.cos(theta) * dpsi
    r = -np.sin(phi) * dtheta + np.cos(phi) * np.cos(theta) * dpsi
    return np.column_stack([p, q, r])


def rotation_from_rpy(rpy: np.ndarray) -> np.ndarray:
    """(n, 3) ZYX roll, pitch, yaw (rad) -> (n, 3, 3) rotation matrices R = Rz Ry Rx (body -> NED)."""
    rpy = np.atleast_2d(np.asarray(rpy, dtype=float))
    cf, sf = np.cos(rpy[:, 0]), np.sin(rpy[:, 0])
    ct, st = np.cos(rpy[:, 1]), np.sin(rpy[:, 1])
    cp, sp = np.cos(rpy[:, 2]), np.sin(rpy[:, 2])
    r = np.empty((len(rpy), 3, 3))
    r[:, 0, 0] = cp * ct
    r[:, 0, 1] = cp * st * sf - sp * cf
    r[:, 0, 2] = cp * st * cf + sp * sf
    r[:, 1, 0] = sp * ct
    r[:, 1, 1] = sp * st * sf + cp * cf
    r[:, 1, 2] = sp * st * cf - cp * sf
    r[:, 2, 0] = -st
    r[:, 2, 1] = ct * sf
    r[:, 2, 2] = ct * cf
    return r


def _world_to_body(rpy: np.ndarray, v_world: np.ndarray) -> np.ndarray:
    """v_b = R(η)ᵀ v_n with R the ZYX rotation body → NED."""
    return np.einsum("nji,nj->ni", rotation_from_rpy(rpy), v_world)


# ---- the project's own logs -------------------------------------------------------------------

def read_project_log(path: PathLike, vehicle: Any, *, state: str = "est", wrench: str = "commands") -> Signals:
    """A log written by ``mvp-gnc sim`` / ``SimLog.to_csv`` / ``to_parquet`` (docs/log_format.md).

    state: ``"est"`` (what a real vehicle logs: the navigation estimate, the default) or ``"true"``
    (the simulator's truth; only when told). wrench: ``"commands"`` (the logged thruster commands
    through each thruster's thrust curve and the thruster geometry; an articulated thruster's
    direction from its logged servo setpoint through the servo's speed, :func:`servo_angles`) or
    ``"achieved"`` (the ``tau_achieved`` body rows). The commands are held over each control cycle
    (module docstring: cell means). vehicle: the ``mvp_gnc.Vehicle`` that flew the log.
    """
    from .. import ThrustCurve

    where = str(path)
    if state not in ("est", "true"):
        raise LogError(f"state = {state}: expected 'est' or 'true'")
    if wrench not in ("commands", "achieved"):
        raise LogError(f"wrench = {wrench}: expected 'commands' or 'achieved'")
    table = read_table(path)
    t = _time(table, "time_s", 1.0, where)
    if len(t) < 4:
        raise LogError(f"{where}: time_s = {len(t)} rows: expected at least 4")
    if f"{state}.u" not in table:
        hint = " (the run had no navigation: use mvp-gnc sim --nav ekf, or state='true')" if state == "est" else ""
        raise LogError(f"{where}: {state}.u = (missing): expected the {state}.* columns{hint}")
    pose = np.column_stack([_column(table, f"{state}.{d}", where) for d in POSE])
    vel = np.column_stack([_column(table, f"{state}.{d}", where) for d in VELOCITY])
    if wrench == "achieved":
        tau = np.column_stack([_column(table, f"tau_achieved.{d}", where) for d in VELOCITY])
    else:
        tau = np.zeros((len(t), 6))
        period = float(np.median(np.diff(t)))
        for th in vehicle.thrusters:
            u = _column(table, f"command.{th.name}", where)
            force = np.asarray(ThrustCurve(th.thrust_curve).force(u), dtype=float)
            r = np.asarray(th.pose.position_m, dtype=float)
            if th.articulation is None:
                d = np.broadcast_to(np.asarray(th.direction, dtype=float), (len(t), 3))
            else:
                angles = servo_angles(_column(table, f"servo_rad.{th.name}", where), th.articulation, period)
                d = articulated_directions(th, angles)
            tau += force[:, None] * np.column_stack([d, np.cross(r, d)])
    dt = float(np.median(np.diff(t)))
    grid = t[0] + dt * np.arange(len(t))
    if np.max(np.abs(grid - t)) > 1e-6 * max(1.0, dt):  # not uniform: resample
        grid = np.arange(t[0], t[-1] + 1e-9, dt)
        pose = np.column_stack([_interp(grid, t, pose[:, j], angle=j >= 3) for j in range(6)])
        vel = np.column_stack([np.interp(grid, t, vel[:, j]) for j in range(6)])
    tau = np.column_stack([_cell_mean(grid, t, tau[:, j]) for j in range(6)])
    gaps = _gaps(t, GAP_FACTOR)
    mode = hold_labels(grid, t, table["mode"]) if "mode" in table else None
    notes = [f"state from {state}.* columns", f"wrench from {wrench}"]
    return Signals(grid - t[0], pose, vel, tau, _valid(grid, gaps), where, mode, gaps, notes)


def hold_labels(grid: np.ndarray, t: np.ndarray, labels: np.ndarray) -> np.ndarray:
    """(N,) object array: at each grid time the last label logged at or before it (the first one
    before the first message); numbers as their text (``3.0`` -> ``"3"``)."""
    labels = np.asarray(labels)
    if labels.dtype != object:
        labels = np.array([f"{x:g}" for x in labels.astype(float)], dtype=object)
    k = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(t) - 1)
    return labels[k].astype(object)


def servo_angles(setpoints_rad: np.ndarray, articulation: Any, period_s: float, start_rad: float = 0.0) -> np.ndarray:
    """The servo's angle at the middle of each control cycle (rad) from the logged setpoints (held
    over each cycle, clamped into the angle limits): it moves toward them at its speed, from
    ``start_rad`` (the simulator starts its servos at 0), as the simulator's servo model does."""
    lim = articulation.angle_limits_rad
    lo, hi = float(lim.min), float(lim.max)
    speed = float(articulation.speed_rad_s)
    step = speed * period_s if math.isfinite(speed) and speed > 0 else math.inf
    a = min(max(float(start_rad), lo), hi)
    out = np.empty(len(setpoints_rad))
    for k, s in enumerate(np.clip(np.asarray(setpoints_rad, dtype=float), lo, hi)):
        out[k] = a + min(max(s - a, -step / 2), step / 2)
        a += min(max(s - a, -step), step)
    return out


def articulated_directions(thruster: Any, angles_rad: np.ndarray) -> np.ndarray:
    """(n, 3) body-frame thrust directions of an articulated thruster at servo angles α (rad):
    d = R_base Rot(a, α) x̂ (Rodrigues; a the servo axis in the base frame, R_base the mounting)."""
    a = np.asarray(thruster.articulation.axis, dtype=float).reshape(3)
    x = np.array([1.0, 0.0, 0.0])
    c, s = np.cos(angles_rad)[:, None], np.sin(angles_rad)[:, None]
    v = x * c + np.cross(a, x) * s + a * float(a @ x) * (1.0 - c)
    return v @ np.asarray(thruster.pose.rotation, dtype=float).T


def _valid(grid: np.ndarray, gaps: Sequence) -> np.ndarray:
    ok = np.ones(len(grid), dtype=bool)
    for a, b in gaps:
        ok &= ~((grid > a) & (grid < b))
    return ok


# ---- mapped logs: rostopic echo -p CSV and ROS bags -------------------------------------------

_SIGNALS = {"position": 3, "attitude": 3, "velocity": 3, "rates": 3, "wrench": 6}
_FRAMES = {"position": ("ned",), "attitude": ("euler_zyx", "quaternion"), "velocity": ("world", "body"),
           "rates": ("body", "euler"), "wrench": ("body",)}
#: Fields of a signal in a given frame when that is not _SIGNALS' count (a quaternion x, y, z, w).
_FRAME_FIELDS = {("attitude", "quaternion"): 4}
_TOP_KEYS = {"format", "time", "time_unit", "rate_Hz", "gap_factor", "streams", "signals"}
#: The optional control-mode signal of a mapping: {stream, field} (text or a number per message).
MODE = "mode"
_TIME_UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
#: Mapping formats and the keys of one stream in each (docs/log_readers.md).
_FORMATS = {"rostopic_csv": ("file", {"file", "time", "retime"}),
            "rosbag": ("topic", {"topic", "time", "retime"})}
#: A bag stream's time: the bag's record (receipt) time unless a message field is named.
RECEIPT = "receipt"


@dataclasses.dataclass
class Mapping_:
    """A parsed mapping YAML (load_mapping)."""

    streams: dict          # name -> {"file": pattern | "topic": name, "time": column, "retime"}
    signals: dict          # name -> {"stream", "fields", "frame"} or {"derive": "attitude"}
    time_unit: float = 1e-9
    rate_Hz: float = 20.0
    gap_factor: float = GAP_FACTOR
    source: str = "<mapping>"
    format: str = "rostopic_csv"


def load_mapping(spec: Union[PathLike, Mapping[str, Any]]) -> Mapping_:
    """Reads and checks a mapping (YAML file or dict), strictly: unknown keys are errors.

    Keys: ``format``: ``rostopic_csv`` (default) or ``rosbag`` (ROS 1 ``.bag``, ROS 2 bag folder,
    ``.db3`` or ``.mcap``); ``time_unit`` of numeric time columns or fields (ns, us, ms, s; default
    ns); ``rate_Hz`` of the grid (default 20); ``gap_factor`` (default 3); ``streams``: name ->
    ``{file: PATTERN, time: COLUMN[, retime: uniform]}`` (rostopic_csv) or ``{topic: NAME[, time:
    FIELD][, retime: uniform]}`` (rosbag; time: ``receipt``, the bag's record time, by default, or a
    message field such as ``header.stamp``). ``retime: uniform``: the sender publishes at a fixed
    rate but the times are receipts that come in bursts; they are replaced by a uniform spacing over
    the same span, which assumes no message was lost. PATTERN with ``{suffix}``: the part of the
    given file's name after the first stream's prefix, so ``navigation_state{suffix}`` and
    ``wrench{suffix}`` pair ``navigation_state_3.csv`` with ``wrench_3.csv``. ``signals``: position,
    attitude, velocity, wrench (required) and rates, each ``{stream, fields: [...], frame}`` (frames:
    position ned; attitude euler_zyx or quaternion (fields x, y, z, w); velocity world or body; rates
    body or euler; wrench body), or rates ``{derive: attitude}`` (differentiated). Bag fields are
    dotted message paths (``pose.pose.position.x``, ``data[3]``).
    """
    where = "mapping"
    if not isinstance(spec, Mapping):
        where = str(spec)
        try:
            spec = yaml.safe_load(Path(spec).read_text(encoding="utf-8"))
        except OSError as err:
            raise LogError(f"mapping = {where}: cannot read ({err.strerror})") from None
    if not isinstance(spec, Mapping):
        raise LogError(f"{where} = {type(spec).__name__}: expected a mapping")
    unknown = set(spec) - _TOP_KEYS
    if unknown:
        raise LogError(f"{where}.{sorted(unknown)[0]} = {spec[sorted(unknown)[0]]!r}: unknown key "
                       f"(expected {', '.join(sorted(_TOP_KEYS))})")
    fmt = spec.get("format", "rostopic_csv")
    if fmt not in _FORMATS:
        raise LogError(f"{where}.format = {fmt}: expected one of {', '.join(_FORMATS)}")
    unit = spec.get("time_unit", "ns")
    if unit not in _TIME_UNITS:
        raise LogError(f"{where}.time_unit = {unit}: expected one of {', '.join(_TIME_UNITS)}")
    rate = float(spec.get("rate_Hz", 20.0))
    if not rate > 0:
        raise LogError(f"{where}.rate_Hz = {rate}: must be > 0")
    streams = spec.get("streams")
    key, allowed = _FORMATS[fmt]
    if not isinstance(streams, Mapping) or not streams:
        raise LogError(f"{where}.streams = {streams!r}: expected name: {{{key}, time}} entries")
    parsed_streams = {}
    for name, s in streams.items():
        if not isinstance(s, Mapping) or set(s) - allowed or key not in s:
            what = "PATTERN, time: COLUMN" if fmt == "rostopic_csv" else "NAME[, time: FIELD]"
            raise LogError(f"{where}.streams.{name} = {s!r}: expected {{{key}: {what}"
                           "[, retime: uniform]}")
        retime = s.get("retime", "none")
        if retime not in ("none", "uniform"):
            raise LogError(f"{where}.streams.{name}.retime = {retime}: expected none or uniform")
        default_time = "%time" if fmt == "rostopic_csv" else RECEIPT
        parsed_streams[str(name)] = {key: str(s[key]), "time": str(s.get("time", default_time)),
                                     "retime": retime}
    signals = spec.get("signals")
    if not isinstance(signals, Mapping):
        raise LogError(f"{where}.signals = {signals!r}: expected the signal entries")
    parsed = {}
    for name, s in signals.items():
        path = f"{where}.signals.{name}"
        if name not in _SIGNALS and name != MODE:
            raise LogError(f"{path} = {s!r}: unknown signal (expected {', '.join(_SIGNALS)}, {MODE})")
        if not isinstance(s, Mapping):
            raise LogError(f"{path} = {s!r}: expected {{stream, fields, frame}}")
        if name == MODE:
            if set(s) != {"stream", "field"} or not isinstance(s.get("field"), str):
                raise LogError(f"{path} = {dict(s)!r}: expected {{stream, field}} (one field: the mode)")
            if s["stream"] not in parsed_streams:
                raise LogError(f"{path}.stream = {s['stream']!r}: unknown stream "
                               f"(streams: {', '.join(parsed_streams)})")
            parsed[name] = {"stream": s["stream"], "fields": [s["field"]], "frame": "label"}
            continue
        if name == "rates" and "derive" in s:
            if s["derive"] != "attitude" or set(s) != {"derive"}:
                raise LogError(f"{path}.derive = {s.get('derive')!r}: expected 'attitude' (alone)")
            parsed[name] = {"derive": "attitude"}
            continue
        extra = set(s) - {"stream", "fields", "frame"}
        if extra:
            raise LogError(f"{path}.{sorted(extra)[0]} = {s[sorted(extra)[0]]!r}: unknown key")
        if s.get("stream") not in parsed_streams:
            raise LogError(f"{path}.stream = {s.get('stream')!r}: unknown stream "
                           f"(streams: {', '.join(parsed_streams)})")
        frame = s.get("frame", _FRAMES[name][0])
        if frame not in _FRAMES[name]:
            raise LogError(f"{path}.frame = {frame}: expected one of {', '.join(_FRAMES[name])}")
        count = _FRAME_FIELDS.get((name, frame), _SIGNALS[name])
        fields = s.get("fields")
        if not isinstance(fields, Sequence) or isinstance(fields, str) or len(fields) != count:
            raise LogError(f"{path}.fields = {fields!r}: expected {count} field names")
        parsed[name] = {"stream": s["stream"], "fields": [str(f) for f in fields], "frame": frame}
    for name in ("position", "attitude", "velocity", "wrench"):
        if name not in parsed:
            raise LogError(f"{where}.signals.{name} = (missing): required")
    if "rates" not in parsed:
        parsed["rates"] = {"derive": "attitude"}
    return Mapping_(parsed_streams, parsed, _TIME_UNITS[unit], rate,
                    float(spec.get("gap_factor", GAP_FACTOR)), where, fmt)


def stream_files(path: PathLike, mapping: Mapping_) -> dict:
    """The file of each stream for a log given by its first stream's file (mapping ``{suffix}``)."""
    path = Path(path)
    first = next(iter(mapping.streams.values()))["file"]
    prefix, _, rest = first.partition("{suffix}")
    name = path.name
    if not name.startswith(prefix) or (rest and not name.endswith(rest)):
        raise LogError(f"file = {path}: expected a name matching the first stream's pattern {first!r}")
    suffix = name[len(prefix):len(name) - len(rest) if rest else None]
    return {s: path.parent / spec["file"].format(suffix=suffix) for s, spec in mapping.streams.items()}


def _csv_streams(path: PathLike, mapping: Mapping_) -> tuple:
    """({stream: table}, {stream: times s}, {stream: label}) of a rostopic CSV log."""
    files = stream_files(path, mapping)
    tables, times = {}, {}
    for s, f in files.items():
        tables[s] = read_table(f)
        times[s] = _time(tables[s], mapping.streams[s]["time"], mapping.time_unit, str(f))
    return tables, times, {s: str(f) for s, f in files.items()}


# ---- ROS bags (rosbags) -------------------------------------------------------------------------

def _bag_paths(path: Path) -> Path:
    """What rosbags opens for ``path``: a ROS 1 .bag file, or a ROS 2 bag folder (its .db3 / .mcap
    file names the folder when metadata.yaml sits beside it; a lone .mcap is read as it is)."""
    if path.is_dir():
        if not (path / "metadata.yaml").is_file():
            raise LogError(f"file = {path}: expected a ROS 2 bag folder (with metadata.yaml)")
        return path
    if not path.is_file():
        raise LogError(f"file = {path}: expected an existing bag (.bag, .mcap, .db3 or a ROS 2 bag folder)")
    if path.suffix in (".db3", ".mcap") and (path.parent / "metadata.yaml").is_file():
        return path.parent
    if path.suffix not in (".bag", ".mcap"):
        raise LogError(f"file = {path}: expected a ROS 1 .bag, a ROS 2 bag folder or an .mcap file")
    return path


def _field(msg: Any, field: str, where: str, msgtype: str) -> Any:
    """The value at a dotted path (``pose.pose.position.x``, ``data[2]``) of a message."""
    value = msg
    for part in field.split("."):
        name, _, index = part.partition("[")
        try:
            if name:
                value = getattr(value, name)
            if index:
                value = value[int(index.rstrip("]"))]
        except (AttributeError, IndexError, ValueError, TypeError):
            known = ", ".join(f for f in getattr(value, "__dataclass_fields__", {}) if not f.startswith("__"))
            raise LogError(f"{where} = {field}: no such field in {msgtype} at {part!r}"
                           + (f" (fields there: {known})" if known else "")) from None
    return value


def _stamp(value: Any, scale: float) -> float:
    """A time field as s: a ROS Time (sec, nanosec) or a number in the mapping's time unit."""
    if hasattr(value, "sec") and hasattr(value, "nanosec"):
        return float(value.sec) + 1e-9 * float(value.nanosec)
    return float(value) * scale


def _bag_streams(path: PathLike, mapping: Mapping_) -> tuple:
    """({stream: table}, {stream: times s}, {stream: label}) of a ROS 1 / ROS 2 bag, reading only
    the mapped topics and fields (table columns named by field path)."""
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise LogError(f"file = {path}: reading ROS bags needs rosbags (pip install rosbags)") from None
    path = Path(path)
    bag = _bag_paths(path)
    needed: dict = {s: {} for s in mapping.streams}  # stream -> {field: where the mapping names it}
    for name, spec in mapping.signals.items():
        for k, f in enumerate(spec.get("fields", ())):
            needed[spec["stream"]].setdefault(f, f"{mapping.source}.signals.{name}.fields[{k}]")
    tables, times, labels = {}, {}, {}
    try:
        reader_cm = AnyReader([bag], default_typestore=get_typestore(Stores.LATEST))
        with reader_cm as reader:
            topics = {c.topic: c for c in reader.connections}
            for s, spec in mapping.streams.items():
                topic = spec["topic"]
                labels[s] = f"{path}: {topic}"
                if topic not in topics:
                    raise LogError(f"{path}: {mapping.source}.streams.{s}.topic = {topic}: no such topic "
                                   f"in the bag (topics: {', '.join(sorted(topics)) or 'none'})")
                conns = [c for c in reader.connections if c.topic == topic]
                msgtype = conns[0].msgtype
                cols: dict = {f: [] for f in needed[s]}
                stamps = []
                for conn, t_ns, raw in reader.messages(connections=conns):
                    msg = reader.deserialize(raw, conn.msgtype)
                    if spec["time"] == RECEIPT:
                        stamps.append(t_ns * 1e-9)
                    else:
                        stamps.append(_stamp(_field(msg, spec["time"], f"{labels[s]}: {mapping.source}."
                                                    f"streams.{s}.time", msgtype), mapping.time_unit))
                    for f, field_where in needed[s].items():
                        v = _field(msg, f, f"{labels[s]}: {field_where}", msgtype)
                        if field_where.startswith(f"{mapping.source}.signals.{MODE}."):
                            cols[f].append(str(v))
                            continue
                        try:
                            cols[f].append(float(v))
                        except (TypeError, ValueError):
                            raise LogError(f"{labels[s]}: {field_where} = {f}: expected a number in "
                                           f"{msgtype} (got {type(v).__name__})") from None
                if not stamps:
                    raise LogError(f"{labels[s]}: {mapping.source}.streams.{s}.topic = {topic}: no messages")
                time_col = "receipt" if spec["time"] == RECEIPT else spec["time"]
                table = {f: np.asarray(c, dtype=object if c and isinstance(c[0], str) else float)
                         for f, c in cols.items()}
                table[time_col] = np.asarray(stamps, dtype=float)
                tables[s] = table
                times[s] = _time(table, time_col, 1.0, labels[s])
    except LogError:
        raise
    except Exception as err:  # rosbags' own errors: a corrupt or unsupported bag
        raise LogError(f"file = {path}: cannot read the bag ({type(err).__name__}: {err})") from None
    return tables, times, labels


def _quaternion_to_euler(q: np.ndarray) -> np.ndarray:
    """(n, 4) unit quaternions x, y, z, w (body -> world) -> (n, 3) ZYX roll, pitch, yaw, rad."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.column_stack([roll, pitch, yaw])


def read_mapped(path: PathLike, mapping: Mapping_) -> Signals:
    """A mapped log as Signals, per ``mapping``: a ``rostopic echo -p`` CSV log (one file per topic,
    named by its first stream's file) or a ROS bag (``format: rosbag``)."""
    if mapping.format == "rosbag":
        tables, times, labels = _bag_streams(path, mapping)
    else:
        tables, times, labels = _csv_streams(path, mapping)
    for s in times:
        if mapping.streams[s]["retime"] == "uniform":  # a fixed-rate sender, received in bursts
            times[s] = np.linspace(times[s][0], times[s][-1], len(times[s]))
    origin = max(t[0] for t in times.values())
    end = min(t[-1] for t in times.values())
    if not end - origin > 4.0 / mapping.rate_Hz:
        raise LogError(f"{path}: streams = {', '.join(times)}: expected overlapping times "
                       f"(common span {end - origin:.3g} s)")
    dt = 1.0 / mapping.rate_Hz
    grid = origin + dt * np.arange(int(math.floor((end - origin) / dt + 1e-9)) + 1)
    gaps = sorted(g for t in times.values() for g in _gaps(t, mapping.gap_factor, dt))

    def fields(name: str) -> tuple:
        spec = mapping.signals[name]
        s = spec["stream"]
        cols = []
        for k, f in enumerate(spec["fields"]):
            col = _column(tables[s], f, f"{labels[s]}: {mapping.source}.signals.{name}.fields[{k}]")
            ok = np.isfinite(col)
            # A measured velocity or rate that never changes is a dead or empty field (the
            # identification checks the wrench rows it uses itself: an unused row may be 0).
            if name in ("velocity", "rates") and (not np.any(ok) or float(np.std(col[ok])) < CONSTANT_STD):
                raise LogError(f"{labels[s]}: {mapping.source}.signals.{name}.fields[{k}] = {f}: constant "
                               f"(std < {CONSTANT_STD}): expected a measured signal")
            cols.append(col)
        return times[s], np.column_stack(cols), spec["frame"]

    t, pos, _ = fields("position")
    position = np.column_stack([np.interp(grid, t, pos[:, j]) for j in range(3)])
    t, att, frame = fields("attitude")
    if frame == "quaternion":
        att = _quaternion_to_euler(att)
    attitude = np.column_stack([_interp(grid, t, att[:, j], angle=True) for j in range(3)])
    t, vel, frame = fields("velocity")
    velocity = np.column_stack([np.interp(grid, t, vel[:, j]) for j in range(3)])
    notes = []
    if frame == "world":
        velocity = _world_to_body(attitude, velocity)
        notes.append("velocity rotated from the world (NED) frame to the body frame")
    if "derive" in mapping.signals["rates"]:
        unwrapped = np.unwrap(attitude, axis=0)
        rates = _euler_rates_to_body(attitude, np.gradient(unwrapped, dt, axis=0))
        notes.append("body rates differentiated from the attitude (central differences)")
    else:
        t, w, frame = fields("rates")
        rates = np.column_stack([np.interp(grid, t, w[:, j]) for j in range(3)])
        if frame == "euler":
            rates = _euler_rates_to_body(attitude, rates)
    t, tau, _ = fields("wrench")
    wrench = np.column_stack([_cell_mean(grid, t, tau[:, j]) for j in range(6)])
    notes.append("wrench: commanded, held between messages (cell means)")
    pose = np.column_stack([position, attitude])
    mode = None
    if MODE in mapping.signals:
        spec = mapping.signals[MODE]
        s = spec["stream"]
        f = spec["fields"][0]
        if f not in tables[s]:
            _column(tables[s], f, f"{labels[s]}: {mapping.source}.signals.{MODE}.field")
        mode = hold_labels(grid, times[s], tables[s][f])
        notes.append("mode: the last logged mode at each sample (held between messages)")
    return Signals(grid - origin, pose, np.column_stack([velocity, rates]), wrench,
                   _valid(grid, gaps), str(path), mode, [(a - origin, b - origin) for a, b in gaps], notes)


def saturate_wrench(sig: Signals, vehicle: Any) -> Signals:
    """``sig`` with its commanded body wrench limited to what the vehicle's thrusters give: each
    sample allocated by the vehicle's allocator (body DOFs u..r, the thrusters' force limits, slew
    limits at the log's period) and replaced by the wrench achieved. A wrench the thrusters can
    give comes back unchanged. The note says how many samples were limited.

    sig: Signals (wrench (N, 6) body X Y Z K M N, N and N m); vehicle: the mvp_gnc.Vehicle whose
    thruster layout and limits are the logged vehicle's. Returns a new Signals."""
    from .. import Allocator

    alloc = Allocator(vehicle)
    tau = np.zeros(12)
    out = np.empty_like(sig.wrench)
    for k in range(len(sig)):
        tau[6:] = sig.wrench[k]
        out[k] = np.asarray(alloc.allocate(tau, list(VELOCITY), dt=sig.dt_s).wrench_achieved)[6:]
    scale = np.maximum(np.max(np.abs(sig.wrench), axis=0), 1e-9)
    limited = np.any(np.abs(out - sig.wrench) > 1e-3 * scale, axis=1)
    notes = list(sig.notes) + [f"wrench saturated from the vehicle's thrusters ({vehicle.name}): "
                               f"{100.0 * float(np.mean(limited)):.1f} % of the samples limited"]
    return dataclasses.replace(sig, wrench=out, notes=notes)


def read_log(path: PathLike, vehicle: Any, mapping: Optional[Mapping_] = None, *, saturate: bool = False,
             **kwargs: Any) -> Signals:
    """read_mapped when a mapping is given (then ``saturate``: :func:`saturate_wrench` with
    ``vehicle``), else read_project_log (kwargs: state, wrench; its commands already pass through
    the thrust curves' limits)."""
    if mapping is not None:
        sig = read_mapped(path, mapping)
        return saturate_wrench(sig, vehicle) if saturate else sig
    if saturate:
        raise LogError(f"{path}: saturate = True: applies to a logged commanded wrench (a mapped log); "
                       "a project log's thruster commands already give the limited wrench")
    return read_project_log(path, vehicle, **kwargs)


def best_lag(time_s: np.ndarray, x: np.ndarray, y: np.ndarray, max_lag_s: float) -> tuple:
    """(lag_s, correlation): the shift of y behind x (y(t) ~ x(t - lag)) that maximises their
    normalised cross-correlation, over |lag| <= max_lag_s, on a uniform time base."""
    dt = float(time_s[1] - time_s[0])
    x = (x - x.mean()) / (x.std() or 1.0)
    y = (y - y.mean()) / (y.std() or 1.0)
    n = len(x)
    best = (0.0, -np.inf)
    for k in range(-int(max_lag_s / dt), int(max_lag_s / dt) + 1):
        if k >= 0:
            c = float(np.dot(x[:n - k], y[k:]) / (n - k))
        else:
            c = float(np.dot(x[-k:], y[:n + k]) / (n + k))
        if c > best[1]:
            best = (k * dt, c)
    return best


# ---- raw sensor streams -----------------------------------------------------------------------

#: The raw sensor streams and their columns (docs/log_format.md, "Raw sensor streams"): each
#: sensor's own samples at its own stamps (s), in its own frame, as the vehicle's drivers deliver them.
SENSOR_STREAMS = {
    "imu": ("time_s", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"),
    "dvl": ("time_s", "vx", "vy", "vz", "valid", "std_x", "std_y", "std_z"),
    "depth": ("time_s", "pressure_Pa", "std_Pa"),
    "gps": ("time_s", "lat_deg", "lon_deg", "alt_m", "horizontal_std_m", "vertical_std_m"),
    "ahrs": ("time_s", "roll", "pitch", "yaw", "std_roll", "std_pitch", "std_yaw"),
    "usbl": ("time_s", "north", "east", "down", "std_m"),
    "magnetometer": ("time_s", "mx_T", "my_T", "mz_T", "std_T"),
}
#: Where a stream's array columns go in the CSV (stream key -> CSV columns).
_STREAM_ARRAYS = {
    "imu": {"gyro": ("gyro_x", "gyro_y", "gyro_z"), "accel": ("accel_x", "accel_y", "accel_z")},
    "dvl": {"velocity": ("vx", "vy", "vz"), "std": ("std_x", "std_y", "std_z")},
    "ahrs": {"rpy": ("roll", "pitch", "yaw"), "std": ("std_roll", "std_pitch", "std_yaw")},
    "usbl": {"position": ("north", "east", "down")},
    "magnetometer": {"field": ("mx_T", "my_T", "mz_T")},
}


@dataclasses.dataclass
class SensorStreams:
    """Raw sensor streams of one run: ``streams[name][column]`` numpy arrays (names of
    :data:`SENSOR_STREAMS`; array columns as ``SimulatedLoop.recorded_readings`` gives them:
    imu gyro/accel (n, 3), dvl velocity/std (n, 3) and valid (n,) bool, ahrs rpy/std (n, 3), usbl
    position (n, 3), magnetometer field (n, 3) T in its frame). datum: (lat_deg, lon_deg, h_m) the
    geodetic origin of the NED frame and the sea surface's ellipsoid height (None when the log does
    not say); source: the files read; magnetic_field: the Earth's field the log says the
    magnetometer saw (a simulated run's: field_ned_T, declination_rad, inclination_rad, total_T,
    source), None when it does not say."""

    streams: dict
    datum: Optional[tuple] = None
    source: str = ""
    magnetic_field: Optional[dict] = None

    def has(self, name: str) -> bool:
        s = self.streams.get(name)
        return s is not None and len(s["time_s"]) > 0

    def require(self, name: str, why: str) -> dict:
        """The stream ``name``, or LogError naming it and why it is needed."""
        if not self.has(name):
            have = ", ".join(k for k in self.streams if self.has(k)) or "none"
            raise LogError(f"{self.source}: stream {name} = (missing or empty): needed for {why} "
                           f"(streams with samples: {have})")
        return self.streams[name]


def write_sensor_streams(readings: Mapping[str, Mapping[str, np.ndarray]], out_dir: PathLike,
                         datum: Optional[Sequence[float]] = None,
                         magnetic_field: Optional[Mapping] = None) -> list:
    """Writes ``SimulatedLoop.recorded_readings()`` (or the same layout) as ``sensor_<stream>.csv``
    files (one per stream with samples) and ``sensors.json`` (the datum: lat_deg, lon_deg, h_m; and
    the Earth's magnetic field the magnetometer saw, when given: ``readings["magnetic_field"]`` of
    a simulated run) under ``out_dir``; returns the paths written."""
    import json

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for name, columns in SENSOR_STREAMS.items():
        s = readings.get(name)
        if s is None or len(s["time_s"]) == 0:
            continue
        cols = {}
        for key, value in s.items():
            arr = np.asarray(value)
            if key in _STREAM_ARRAYS.get(name, {}):
                for j, c in enumerate(_STREAM_ARRAYS[name][key]):
                    cols[c] = arr[:, j]
            else:
                cols[key] = arr.astype(float)
        path = out / f"sensor_{name}.csv"
        data = np.column_stack([cols[c] for c in columns])
        np.savetxt(path, data, delimiter=",", header=",".join(columns), comments="", fmt="%.10g")
        files.append(path)
    meta = out / "sensors.json"
    doc = {"datum": list(map(float, datum)) if datum is not None else None, "streams": [p.name for p in files]}
    if magnetic_field is not None:
        doc["magnetic_field"] = {k: (np.asarray(v, dtype=float).tolist() if k == "field_ned_T" else
                                     v if k == "source" else float(v)) for k, v in magnetic_field.items()}
    meta.write_text(json.dumps(doc, indent=2) + "\n")
    files.append(meta)
    return files


def read_sensor_streams(paths: Union[PathLike, Sequence[PathLike]]) -> SensorStreams:
    """Reads raw sensor streams: directories holding ``sensor_<stream>.csv`` (and ``sensors.json``),
    or those files themselves; several runs are joined in the order given (their times must not
    overlap). Raises LogError naming the file and column that is missing or malformed."""
    import json

    if isinstance(paths, (str, Path)):
        paths = [paths]
    files: dict = {name: [] for name in SENSOR_STREAMS}
    datum = None
    field = None
    sources = []
    for p in map(Path, paths):
        if p.is_dir():
            found = [p / f"sensor_{n}.csv" for n in SENSOR_STREAMS if (p / f"sensor_{n}.csv").is_file()]
            if not found:
                raise LogError(f"logs = {p}: expected sensor_<stream>.csv files (mvp-gnc sim --sensors) "
                               f"for streams {', '.join(SENSOR_STREAMS)}")
            if (p / "sensors.json").is_file():
                meta = json.loads((p / "sensors.json").read_text())
                datum = tuple(meta["datum"]) if meta.get("datum") else datum
                field = meta.get("magnetic_field") or field
        elif p.name == "sensors.json" and p.is_file():
            meta = json.loads(p.read_text())
            datum = tuple(meta["datum"]) if meta.get("datum") else datum
            field = meta.get("magnetic_field") or field
            continue
        else:
            found = [p]
        for f in found:
            stem = f.stem
            name = stem[len("sensor_"):] if stem.startswith("sensor_") else ""
            if name not in SENSOR_STREAMS:
                raise LogError(f"logs = {f}: expected a file named sensor_<stream>.csv with stream one of "
                               f"{', '.join(SENSOR_STREAMS)}")
            files[name].append(f)
            sources.append(str(f))
    streams = {}
    for name, fs in files.items():
        parts = []
        for f in fs:
            table = read_table(f)
            where = str(f)
            part = {"time_s": _time(table, "time_s", 1.0, where)}
            for c in SENSOR_STREAMS[name][1:]:
                part[c] = _column(table, c, where)
            parts.append(part)
        if not parts:
            continue
        joined = {c: np.concatenate([q[c] for q in parts]) for c in parts[0]}
        if np.any(np.diff(joined["time_s"]) <= 0):
            raise LogError(f"{', '.join(map(str, fs))}: time_s = (overlapping runs): expected runs in time "
                           "order that do not overlap")
        s = {"time_s": joined["time_s"]}
        for key, cols in _STREAM_ARRAYS.get(name, {}).items():
            s[key] = np.column_stack([joined[c] for c in cols])
        for c in SENSOR_STREAMS[name][1:]:
            if not any(c in cols for cols in _STREAM_ARRAYS.get(name, {}).values()):
                s[c] = joined[c]
        if name == "dvl":
            s["valid"] = s["valid"] > 0.5
        streams[name] = s
    if not streams:
        raise LogError(f"logs = {', '.join(map(str, paths))}: no sensor streams found")
    if field is not None:
        field = dict(field, field_ned_T=np.asarray(field["field_ned_T"], dtype=float))
    return SensorStreams(streams, datum, ", ".join(sources), field)
