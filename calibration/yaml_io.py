"""Writing vehicle YAML in place: a thrust-curve block (a stand-alone ``curve.yaml``, or one
thruster's block in a vehicle file), the values of a top-level section (``hydrodynamics``, as
identified from logs) and a control mode's PID gains (as auto-tuned), keeping every other byte of the file (comments and formatting included).

The in-place edit is textual: PyYAML's composer locates the thruster's ``thrust_curve`` key and
value in the text; only that span is replaced, and the result is verified by loading it with
``mvp_gnc.load_vehicle`` before the file is replaced (atomically).
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path
from typing import Iterable, Optional, Sequence, Union

import numpy as np
import yaml

from .. import ThrustCurveSpec, load_vehicle

PathLike = Union[str, Path]


def _num(x: float) -> str:
    """Shortest text that reads back as the same double (YAML float)."""
    if math.isnan(x):
        return ".nan"
    r = repr(float(x))
    return r if ("." in r or "e" in r or "inf" in r) else r + ".0"


def _list(values: Iterable[float]) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _shape_lines(shape, with_voltage: bool) -> list:
    out = []
    if with_voltage:
        out.append(f"voltage_V: {_num(shape.voltage_V)}")
    if shape.coefficients:
        out.append(f"coefficients: {_list(shape.coefficients)}")
    for key, poly, pieces in (("forward", shape.forward, shape.forward_pieces),
                              ("reverse", shape.reverse, shape.reverse_pieces)):
        if not pieces.empty():  # piecewise Bernstein: {knots, bernstein}
            out.append(f"{key}:")
            out.append(f"  knots: {_list(pieces.knots)}")
            out.append("  bernstein:")
            out += [f"    - {_list(b)}" for b in pieces.bernstein]
        elif poly:
            out.append(f"{key}: {_list(poly)}")
    out.append(f"dead_band: {_list([shape.dead_band_min, shape.dead_band_max])}")
    if not with_voltage and not math.isnan(shape.voltage_V):
        out.append(f"voltage_V: {_num(shape.voltage_V)}")
    if not shape.current.empty():  # supply current against command at this voltage (A)
        out.append("current:")
        out.append(f"  command: {_list(shape.current.command)}")
        out.append(f"  current_A: {_list(shape.current.current_A)}")
    return out


def curve_block_lines(spec: ThrustCurveSpec) -> list:
    """The body of a ``thrust_curve`` block (lines without the key, unindented)."""
    lines = [f"command_range: {_list([spec.command_min, spec.command_max])}"]
    if spec.voltage_aware:
        if not math.isnan(spec.nominal_voltage_V):
            lines.append(f"nominal_voltage_V: {_num(spec.nominal_voltage_V)}")
        lines.append("voltage_table:")
        for shape in spec.shapes:
            body = _shape_lines(shape, True)
            lines.append("  - " + body[0])
            lines += ["    " + b for b in body[1:]]
    else:
        lines += _shape_lines(spec.shapes[0], False)
    return lines


def format_curve_block(spec: ThrustCurveSpec, indent: int = 0, key: str = "thrust_curve") -> str:
    """``thrust_curve:`` and its block, the body indented by ``indent + 2`` (no trailing newline)."""
    pad = " " * (indent + 2)
    return f"{key}:\n" + "\n".join(pad + ln for ln in curve_block_lines(spec))


def write_curve_yaml(path: PathLike, spec: ThrustCurveSpec, comments: Sequence[str] = ()) -> None:
    """Writes ``thrust_curve:`` + block to ``path``, with ``# comments`` on top."""
    head = "".join(f"# {c}\n" if c else "#\n" for c in comments)
    Path(path).write_text(head + format_curve_block(spec) + "\n", encoding="utf-8")


def _thruster_curve_span(text: str, thruster: str, where: str):
    """(start, end, key column) offsets of `thrust_curve: <value>` of that thruster in `text`."""
    root = _compose_root(text, where)
    thrusters = next((v for k, v in root.value if k.value == "thrusters"), None)
    if not isinstance(thrusters, yaml.SequenceNode):
        raise ValueError(f"{where}: thrusters = (missing): expected a list of thrusters")
    names = []
    for item in thrusters.value:
        if not isinstance(item, yaml.MappingNode):
            continue
        entries = {k.value: (k, v) for k, v in item.value}
        name = entries.get("name", (None, None))[1]
        names.append(getattr(name, "value", None))
        if name is None or name.value != thruster:
            continue
        if "thrust_curve" not in entries:
            raise ValueError(f"{where}: thrusters[{len(names) - 1}].thrust_curve = (missing): "
                             "expected the block to replace")
        k, v = entries["thrust_curve"]
        start, end = k.start_mark.index, v.end_mark.index
        # A block value's end mark runs to the next token: step back over trailing blank and
        # comment-only lines, which belong to what follows.
        span = text[start:end]
        lines = span.splitlines(keepends=True)
        while len(lines) > 1 and (not lines[-1].strip() or lines[-1].lstrip().startswith("#")):
            lines.pop()
        body = "".join(lines).rstrip("\r\n")
        # ... and over a trailing comment on the value's last line.
        return start, start + len(body), k.start_mark.column
    raise ValueError(f"{where}: thruster = {thruster!r}: expected one of {names}")


def update_vehicle_thruster(vehicle: PathLike, thruster: str, spec: ThrustCurveSpec,
                            out: Optional[PathLike] = None) -> str:
    """Replaces thruster ``thruster``'s ``thrust_curve`` block in the vehicle YAML by ``spec``,
    keeping the rest of the file byte for byte; writes ``out`` (default: in place) after checking
    that the result loads with ``mvp_gnc.load_vehicle`` and carries that curve. Returns the text."""
    path = Path(vehicle)
    raw = path.read_bytes()
    text = raw.decode("utf-8")
    start, end, col = _thruster_curve_span(text, thruster, str(path))
    # Keep a comment that trails the old value on its last line (flow style `{...}  # note`).
    block = format_curve_block(spec, indent=col)
    if "\r\n" in text:
        block = block.replace("\n", "\r\n")
    new = text[:start] + block + text[end:]

    def check(vehicle_obj) -> None:
        got = next(t for t in vehicle_obj.thrusters if t.name == thruster).thrust_curve
        if not _same_spec(got, spec):
            raise ValueError(f"{path}: thrusters[{thruster}].thrust_curve = (written block): "
                             "expected it to load back as the fitted curve")

    _write_checked(new, Path(out) if out is not None else path, check)
    return new


def _write_checked(text: str, target: Path, check) -> None:
    """Writes ``text`` to ``target`` atomically after ``check(load_vehicle(text))`` passes."""
    fd, tmp = tempfile.mkstemp(prefix=".mvp-gnc-", suffix=".yaml", dir=str(target.parent))
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
        check(load_vehicle(tmp))
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _compose_root(text: str, where: str):
    try:
        root = yaml.compose(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        at = f"line {mark.line + 1}" if mark is not None else "(unreadable)"
        raise ValueError(f"{where} = {at}: expected valid YAML ({getattr(err, 'problem', err)})") from None
    if not isinstance(root, yaml.MappingNode):
        raise ValueError(f"{where} = (not a mapping): expected a vehicle YAML")
    return root


#: First line of the comment block ``update_vehicle_section`` writes above the section it changed.
MARK = "# --- written by mvp-gnc"


def update_vehicle_section(vehicle: PathLike, section: str, values: dict, comments: Sequence[str] = (),
                           out: Optional[PathLike] = None, check=None) -> str:
    """Replaces the values of keys of a top-level mapping ``section`` of a vehicle YAML (e.g.
    ``hydrodynamics``: ``{"added_mass": [...], ...}``, each a list or a list of lists written in flow
    style), keeping every other byte of the file; a comment block (``comments``, below a
    ``# --- written by mvp-gnc`` line, replacing an earlier such block) goes just above the section
    key. Writes ``out`` (default: in place) after the result loads with ``mvp_gnc.load_vehicle``
    and passes ``check(vehicle)``. Returns the text."""
    path = Path(vehicle)
    text = path.read_bytes().decode("utf-8")
    root = _compose_root(text, str(path))
    node = next(((k, v) for k, v in root.value if k.value == section), None)
    if node is None or not isinstance(node[1], yaml.MappingNode):
        raise ValueError(f"{path}: {section} = (missing): expected a mapping to update")
    spans = []
    entries = {k.value: (k, v) for k, v in node[1].value}
    for key, value in values.items():
        if key not in entries:
            raise ValueError(f"{path}: {section}.{key} = (missing): expected the key to replace")
        k, v = entries[key]
        body = text[v.start_mark.index:v.end_mark.index]
        lines = body.splitlines(keepends=True)  # a block value's end runs to the next token
        while len(lines) > 1 and (not lines[-1].strip() or lines[-1].lstrip().startswith("#")):
            lines.pop()
        end = v.start_mark.index + len("".join(lines).rstrip("\r\n"))
        if value and isinstance(value[0], (list, tuple)):
            flow = "[" + ", ".join(_list(row) for row in value) + "]"
        else:
            flow = _list(value)
        spans.append((v.start_mark.index, end, flow))
    new = text
    for start, end, flow in sorted(spans, reverse=True):
        new = new[:start] + flow + new[end:]
    new = _with_comment_block(new, node[0].start_mark.index, section, comments,
                              "\r\n" if "\r\n" in text else "\n")
    _write_checked(new, Path(out) if out is not None else path, check or (lambda v: None))
    return new


def _with_comment_block(text: str, key_start: int, label: str, comments: Sequence[str], nl: str) -> str:
    """``text`` with a ``# --- written by mvp-gnc (label)`` comment block just above the line of the key
    at ``key_start`` (at the key's indentation), replacing an earlier such block there."""
    line_start = text.rfind("\n", 0, key_start) + 1
    indent = " " * (key_start - line_start)
    before = text[:line_start].splitlines(keepends=True)
    old_block = 0
    for i in range(len(before) - 1, -1, -1):
        line = before[i].lstrip()
        if line.startswith(MARK):
            old_block = len(before) - i
            break
        if not line.startswith("#"):
            break
    if old_block:
        before = before[:len(before) - old_block]
    block = "".join(f"{indent}# {c}{nl}" if c else f"{indent}#{nl}" for c in comments)
    if comments:
        block = f"{indent}{MARK} ({label}){nl}" + block
    return "".join(before) + block + text[line_start:]


def update_mode_gains(vehicle: PathLike, mode: str, gains: dict, comments: Sequence[str] = (),
                      out: Optional[PathLike] = None, check=None) -> str:
    """Replaces the PID entries of control mode ``mode`` of a vehicle YAML: ``gains`` maps a DOF key
    as written in the file (``z``, ``yaw``, ...) to ``{"p": .., "i": .., "d": .., ...}``; each DOF's
    value is rewritten as one flow mapping that keeps its other keys (``integral_limit``,
    ``output_limit``) and their order, every other byte of the file kept. A comment block (as
    ``update_vehicle_section``'s) goes just above the mode's key. Writes ``out`` (default: in place)
    after the result loads with ``mvp_gnc.load_vehicle`` and passes ``check(vehicle)``. Returns the
    text."""
    path = Path(vehicle)
    text = path.read_bytes().decode("utf-8")
    root = _compose_root(text, str(path))
    modes = next((v for k, v in root.value if k.value == "control_modes"), None)
    if not isinstance(modes, yaml.MappingNode):
        raise ValueError(f"{path}: control_modes = (missing): expected a mapping of control modes")
    entry = next(((k, v) for k, v in modes.value if k.value == mode), None)
    if entry is None or not isinstance(entry[1], yaml.MappingNode):
        names = [k.value for k, _ in modes.value]
        raise ValueError(f"{path}: control_modes.{mode} = (missing): expected one of {names}")
    dofs = {k.value: v for k, v in entry[1].value}
    spans = []
    for dof, values in gains.items():
        if dof not in dofs or not isinstance(dofs[dof], yaml.MappingNode):
            raise ValueError(f"{path}: control_modes.{mode}.{dof} = (missing): expected the DOF's gains "
                             f"(written: {list(dofs)})")
        v = dofs[dof]
        items = [(k.value, text[val.start_mark.index:val.end_mark.index].strip()) for k, val in v.value]
        keys = [k for k, _ in items]
        for key, x in values.items():
            if key in keys:
                items[keys.index(key)] = (key, _num(float(x)))
            else:
                items.append((key, _num(float(x))))
        body = text[v.start_mark.index:v.end_mark.index]
        lines = body.splitlines(keepends=True)
        while len(lines) > 1 and (not lines[-1].strip() or lines[-1].lstrip().startswith("#")):
            lines.pop()
        end = v.start_mark.index + len("".join(lines).rstrip("\r\n"))
        spans.append((v.start_mark.index, end, "{" + ", ".join(f"{k}: {x}" for k, x in items) + "}"))
    new = text
    for start, end, flow in sorted(spans, reverse=True):
        new = new[:start] + flow + new[end:]
    new = _with_comment_block(new, entry[0].start_mark.index, f"control_modes.{mode}", comments,
                              "\r\n" if "\r\n" in text else "\n")
    _write_checked(new, Path(out) if out is not None else path, check or (lambda v: None))
    return new


def _same_spec(a: ThrustCurveSpec, b: ThrustCurveSpec) -> bool:
    def eq(x, y):
        return x == y or (math.isnan(x) and math.isnan(y))

    if not (a.command_min == b.command_min and a.command_max == b.command_max
            and eq(a.nominal_voltage_V, b.nominal_voltage_V) and len(a.shapes) == len(b.shapes)):
        return False
    for s, t in zip(a.shapes, b.shapes):
        if not (list(s.forward) == list(t.forward) and list(s.reverse) == list(t.reverse)
                and s.forward_pieces == t.forward_pieces and s.reverse_pieces == t.reverse_pieces
                and list(s.coefficients) == list(t.coefficients)
                and s.dead_band_min == t.dead_band_min and s.dead_band_max == t.dead_band_max
                and eq(s.voltage_V, t.voltage_V) and s.current == t.current):
            return False
    return True


def _calibration_edit(text: str, path: Path, name: str, item, entries: dict, values: dict):
    """(start, end, replacement) that sets the keys ``values`` of sensor ``name``'s ``calibration``
    mapping (a flow mapping, created after the entry's last key when absent; keys the entry had
    and ``values`` does not name are kept)."""
    items = {}
    if "calibration" in entries:
        k, v = entries["calibration"]
        if not isinstance(v, yaml.MappingNode):
            raise ValueError(f"{path}: sensors.{name}.calibration = (not a mapping): expected the mapping to update")
        items = {kk.value: text[vv.start_mark.index:vv.end_mark.index].strip() for kk, vv in v.value}
    for key, x in values.items():  # a number, or a list of them (the IMU's bias 3-vectors)
        items[key] = ("[" + ", ".join(_num(float(xi)) for xi in x) + "]") if np.ndim(x) else _num(float(x))
    flow = "{" + ", ".join(f"{k}: {x}" for k, x in items.items()) + "}"
    if "calibration" in entries:
        v = entries["calibration"][1]
        body = text[v.start_mark.index:v.end_mark.index]
        lines = body.splitlines(keepends=True)  # a block value's end runs to the next token
        while len(lines) > 1 and (not lines[-1].strip() or lines[-1].lstrip().startswith("#")):
            lines.pop()
        return v.start_mark.index, v.start_mark.index + len("".join(lines).rstrip("\r\n")), flow
    if item.flow_style:  # `- {name: dvl, ...}`: before the closing brace
        close = item.end_mark.index - 1
        return close, close, f", calibration: {flow}"
    # A block entry: a new line after the line of its last value (past a comment trailing it).
    last_k, last_v = item.value[-1]
    body = text[last_v.start_mark.index:last_v.end_mark.index]
    lines = body.splitlines(keepends=True)
    while len(lines) > 1 and (not lines[-1].strip() or lines[-1].lstrip().startswith("#")):
        lines.pop()
    end = last_v.start_mark.index + len("".join(lines).rstrip("\r\n"))
    eol = text.find("\n", end)
    eol = len(text) if eol < 0 else eol
    if eol > 0 and text[eol - 1] == "\r":
        eol -= 1
    nl = "\r\n" if "\r\n" in text else "\n"
    pad = " " * item.value[0][0].start_mark.column
    return eol, eol, f"{nl}{pad}calibration: {flow}"


def update_vehicle_sensor_mounts(vehicle: PathLike, mounts: dict, comments: Optional[dict] = None,
                                 out: Optional[PathLike] = None, calibration: Optional[dict] = None) -> str:
    """Replaces the mount of sensors of a vehicle YAML: ``mounts = {sensor name: {"position_m": (3,),
    "rpy_rad": (3,)}}`` (body frame, m and ZYX rad; a mount given as ``quaternion_wxyz`` is written
    as one), keeping every other byte of the file; ``calibration = {sensor name: {"scale_factor":
    x, "time_offset_s": s, "zero_offset_m": m}}`` (any of them) sets those keys of the sensor's
    ``calibration`` mapping (docs/vehicle_config.md), created when absent. ``comments = {sensor
    name: [lines]}`` go in a block (below a ``# --- written by mvp-gnc`` line, replacing an earlier
    such block) just above that sensor's list entry. Writes ``out`` (default: in place) after the
    result loads with ``mvp_gnc.load_vehicle`` with those mounts and calibration values. Returns
    the text."""

    calibration = dict(calibration or {})

    path = Path(vehicle)
    text = path.read_bytes().decode("utf-8")
    nl = "\r\n" if "\r\n" in text else "\n"
    root = _compose_root(text, str(path))
    sensors = next((v for k, v in root.value if k.value == "sensors"), None)
    if not isinstance(sensors, yaml.SequenceNode):
        raise ValueError(f"{path}: sensors = (missing): expected a list of sensors")
    spans = []  # (start, end, replacement)
    inserts = []  # (line start offset, lines to put above, how many earlier block lines to drop)
    names = []
    for item in sensors.value:
        if not isinstance(item, yaml.MappingNode):
            continue
        entries = {k.value: (k, v) for k, v in item.value}
        name = getattr(entries.get("name", (None, None))[1], "value", None)
        names.append(name)
        if name in calibration:
            spans.append(_calibration_edit(text, path, name, item, entries, calibration[name]))
        if name not in mounts:
            if comments and comments.get(name) and name in calibration:
                inserts.append(_comment_insert(text, item, comments[name], nl))
            continue
        if "mount" not in entries or not isinstance(entries["mount"][1], yaml.MappingNode):
            raise ValueError(f"{path}: sensors.{name}.mount = (missing): expected a mount mapping to replace")
        mount = {k.value: v for k, v in entries["mount"][1].value}
        # The mount may be given in another frame than the body (``frame: base_link``): the frame's
        # pose follows from the file's values and the loaded (body) mount, and the new body mount
        # is written back in that frame.
        from .sensors import rotation_from_rpy, rpy_from_rotation
        raw = yaml.safe_load(text[entries["mount"][1].start_mark.index:entries["mount"][1].end_mark.index])
        loaded = next(s for s in load_vehicle(str(path)).sensors if s.name == name).mount
        p_raw = np.asarray(raw.get("position_m", [0.0, 0.0, 0.0]), dtype=float)
        if "rpy_rad" in raw:
            r_raw = rotation_from_rpy(np.asarray(raw["rpy_rad"], dtype=float))[0]
        elif "quaternion_wxyz" in raw:
            w, x, y, z = np.asarray(raw["quaternion_wxyz"], dtype=float)
            r_raw = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                              [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                              [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        else:
            r_raw = np.eye(3)
        r_frame = np.asarray(loaded.rotation) @ r_raw.T
        t_frame = np.asarray(loaded.position_m) - r_frame @ p_raw
        body_pos = np.asarray(mounts[name]["position_m"], dtype=float)
        body_rot = rotation_from_rpy(np.asarray(mounts[name]["rpy_rad"], dtype=float))[0]
        pos = r_frame.T @ (body_pos - t_frame)
        rpy = rpy_from_rotation(r_frame.T @ body_rot)[0]
        if "position_m" not in mount:
            raise ValueError(f"{path}: sensors.{name}.mount.position_m = (missing): expected the lever arm to replace")
        v = mount["position_m"]
        spans.append((v.start_mark.index, v.end_mark.index, _list(np.round(pos, 6))))
        if "rpy_rad" in mount:
            v = mount["rpy_rad"]
            spans.append((v.start_mark.index, v.end_mark.index, _list(np.round(rpy, 8))))
        elif "quaternion_wxyz" in mount:
            r = rotation_from_rpy(rpy)[0]
            w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
            if w > 1e-6:
                q = [w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w)]
            else:  # a half turn: from the largest diagonal term
                i = int(np.argmax(np.diag(r)))
                j, k = (i + 1) % 3, (i + 2) % 3
                s = math.sqrt(max(0.0, 1.0 + r[i, i] - r[j, j] - r[k, k])) * 2.0
                q = [0.0] * 4
                q[0] = (r[k, j] - r[j, k]) / s
                q[1 + i] = s / 4.0
                q[1 + j] = (r[j, i] + r[i, j]) / s
                q[1 + k] = (r[k, i] + r[i, k]) / s
            v = mount["quaternion_wxyz"]
            spans.append((v.start_mark.index, v.end_mark.index, _list(np.round(q, 10))))
        else:
            raise ValueError(f"{path}: sensors.{name}.mount.rpy_rad = (missing): expected rpy_rad or quaternion_wxyz")
        if comments and comments.get(name):
            inserts.append(_comment_insert(text, item, comments[name], nl))
    missing = [n for n in list(mounts) + list(calibration) if n not in names]
    if missing:
        raise ValueError(f"{path}: sensors = {missing}: expected sensors of the file ({names})")
    edits = [(s, e, rep) for s, e, rep in spans] + [(ls - drop, ls, block) for ls, block, drop in inserts]
    new = text
    for start, end, rep in sorted(edits, key=lambda x: (x[0], x[1]), reverse=True):
        new = new[:start] + rep + new[end:]

    def check(vehicle_obj) -> None:
        for s in vehicle_obj.sensors:
            if s.name in mounts:
                want = np.asarray(mounts[s.name]["position_m"], dtype=float)
                if not np.allclose(s.mount.position_m, want, atol=1e-5):
                    raise ValueError(f"{path}: sensors.{s.name}.mount = (written): expected it to load back "
                                     "as the calibrated mount")
            for key, x in calibration.get(s.name, {}).items():
                if not np.array_equal(np.asarray(getattr(s.calibration, key), dtype=float), np.asarray(x, dtype=float)):
                    raise ValueError(f"{path}: sensors.{s.name}.calibration.{key} = {getattr(s.calibration, key)}: "
                                     f"expected it to load back as the calibrated {float(x)!r}")

    _write_checked(new, Path(out) if out is not None else path, check)
    return new


def _comment_insert(text: str, item, comments: Sequence[str], nl: str):
    """(line start, comment block, length of an earlier block there to drop) for a
    ``# --- written by mvp-gnc (calibrate-sensors)`` block above a sensor's list entry."""
    start = item.start_mark.index
    line_start = text.rfind("\n", 0, start) + 1
    pad = " " * (len(text[line_start:start]) - len(text[line_start:start].lstrip(" ")))
    before = text[:line_start].splitlines(keepends=True)
    drop = 0
    for i in range(len(before) - 1, -1, -1):
        stripped = before[i].lstrip(" ")
        if stripped.startswith(MARK):
            drop = len(before) - i
            break
        if not stripped.startswith("#"):
            break
    block = f"{pad}{MARK} (calibrate-sensors){nl}" + "".join(f"{pad}# {c}{nl}" for c in comments)
    return line_start, block, sum(len(b) for b in before[len(before) - drop:]) if drop else 0
