"""Readers for thruster bench data: CSV with named columns and the Blue Robotics workbook (xlsx).

Every reader returns a :class:`pandas.DataFrame` in one form, a *thrust table*::

    command    normalised command u (dimensionless; PWM mapped by u = (PWM - neutral) / half_range)
    pwm_us     the PWM pulse width in µs where the data gave PWM (NaN otherwise)
    force_N    static force in N (negative in reverse)
    voltage_V  supply voltage in V (NaN where unknown)
    current_A  supply current in A (NaN where the data have no current column: ``Current (A)``)
    source     file (and sheet) each row came from

Units are read from the column headers (``Force (Kg f)``, ``thrust_lbs``, ``PWM (µs)``...) or named by
the user; a unit named by the user that contradicts the header is an error. Bad input raises
:class:`ThrustDataError` (a ``ValueError``) whose message has the one form ``path = value: expected``.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable, Optional, Sequence, Union

import numpy as np
import pandas as pd

PathLike = Union[str, Path]

#: N per unit of each force unit (kgf and lbf are the standard kilogram- and pound-force).
FORCE_UNITS = {"N": 1.0, "kgf": 9.80665, "gf": 9.80665e-3, "lbf": 4.4482216152605}
_FORCE_ALIASES = {
    "n": "N", "newton": "N", "newtons": "N",
    "kgf": "kgf", "kg f": "kgf", "kg_f": "kgf", "kg": "kgf", "kilogram": "kgf", "kgs": "kgf",
    "gf": "gf", "g f": "gf", "g": "gf", "grams": "gf",
    "lbf": "lbf", "lb f": "lbf", "lb": "lbf", "lbs": "lbf", "pound": "lbf", "pounds": "lbf",
}
#: Command units: PWM pulse width in µs, or the normalised command u in [-1, 1].
COMMAND_UNITS = ("us", "normalized")
_COMMAND_ALIASES = {
    "us": "us", "µs": "us", "μs": "us", "microseconds": "us", "pwm": "us", "usec": "us",
    "normalized": "normalized", "normalised": "normalized", "u": "normalized", "": "normalized",
}

_FORCE_NAMES = ("force", "thrust")
_COMMAND_NAMES = ("pwm", "command", "input", "throttle", "signal", "u")
_VOLTAGE_NAMES = ("voltage", "volt", "v")
_CURRENT_NAMES = ("current", "amps", "amp")
#: A per unit of each current unit a header may name.
CURRENT_UNITS = {"a": 1.0, "amp": 1.0, "amps": 1.0, "ma": 1e-3}


class ThrustDataError(ValueError):
    """Bad thruster bench data: the message names the file, the field, what came and what was expected."""


def _issue(path: str, value: object, expected: str) -> ThrustDataError:
    return ThrustDataError(f"{path} = {value}: {expected}")


def normalize_force_unit(unit: str, path: str = "force_unit") -> str:
    """The canonical name (``N``, ``kgf``, ``gf``, ``lbf``) of a force unit; ThrustDataError if unknown."""
    key = unit.strip().lower().replace("-", " ").replace(".", "")
    key = re.sub(r"\s+", " ", key)
    if key in _FORCE_ALIASES:
        return _FORCE_ALIASES[key]
    raise _issue(path, repr(unit), "expected a force unit: one of N, kgf, gf, lbf")


def normalize_command_unit(unit: str, path: str = "command_unit") -> str:
    """``us`` (PWM µs) or ``normalized`` (u in [-1, 1]); ThrustDataError if unknown."""
    key = unit.strip().lower()
    if key in _COMMAND_ALIASES:
        return _COMMAND_ALIASES[key]
    raise _issue(path, repr(unit), "expected a command unit: us (PWM µs) or normalized (u in [-1, 1])")


def _words(name: str) -> list[str]:
    return re.findall(r"[a-zµμ]+", name.lower())


def _header_unit(name: str) -> Optional[str]:
    """The unit a header names, in parentheses (``Force (Kg f)``) or as a suffix (``thrust_lbs``)."""
    m = re.search(r"[\(\[]\s*([^\)\]]*)\s*[\)\]]", name)
    if m:
        return m.group(1).strip()
    parts = re.split(r"[_\s]+", name.strip())
    return parts[-1] if len(parts) > 1 else None


#: A column named by its header or by its 0-based index.
ColumnKey = Union[str, int]


def _find_column(columns: Sequence[str], names: Iterable[str], given: Optional[ColumnKey], what: str,
                 where: str, required: bool = True, key: str = "column",
                 taken: Sequence[str] = ()) -> Optional[str]:
    if isinstance(given, (int, np.integer)) and not isinstance(given, bool):
        if not 0 <= int(given) < len(columns):
            raise _issue(f"{where}: {key}", int(given),
                         f"expected a column index in 0..{len(columns) - 1} (0-based)")
        return columns[int(given)]
    if given is not None:
        for c in columns:
            if c == given or c.strip() == given.strip():
                return c
        raise _issue(f"{where}: {key} {given!r}", "(missing)",
                     f"expected a {what} column; the columns are {[c.strip() for c in columns]}")
    names = tuple(names)
    hits = [c for c in columns if c not in taken and (any(w in names for w in _words(c)) or
            any(c.strip().lower().startswith(n) for n in names if len(n) > 2))]
    if what == "force":  # 'Force (Kg f)' and 'thrust_kg' both name forces; prefer N, then kgf
        hits = sorted(hits, key=lambda c: {"N": 0, "kgf": 1, "lbf": 2, "gf": 3}.get(
            _safe_force_unit(_header_unit(c)) or "", 4))
    if hits:
        return hits[0]
    if required:
        raise _issue(f"{where}: {what} column", "(missing)",
                     f"expected a column named like {', '.join(repr(n) for n in names[:3])}, or "
                     f"named by {key} (a header or a 0-based index); the columns are "
                     f"{[c.strip() for c in columns]}")
    return None


def _safe_force_unit(unit: Optional[str]) -> Optional[str]:
    if unit is None:
        return None
    try:
        return normalize_force_unit(unit)
    except ThrustDataError:
        return None


def _numbers(values: Sequence[object], column: str, where: str, first_row: int) -> np.ndarray:
    out = np.empty(len(values))
    for i, v in enumerate(values):
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            x = float(v)
        else:
            text = "" if v is None else str(v).strip()
            try:
                x = float(text)
            except ValueError:
                raise _issue(f"{where}: row {first_row + i}, column {column.strip()!r}",
                             repr(text) if text else "(empty)", "expected a number") from None
        if not math.isfinite(x):
            raise _issue(f"{where}: row {first_row + i}, column {column.strip()!r}", x,
                         "expected a finite number")
        out[i] = x
    return out


@dataclass
class CommandMapping:
    """How the vehicle's command relates to the data's: u = (PWM - neutral_us) / half_range_us.

    The data's command is PWM in µs by default; ``unit`` names another (``V`` for a command voltage
    of another maker's table), the two numbers then being in that unit (see :meth:`from_range`).
    """

    neutral_us: float = 1500.0
    half_range_us: float = 400.0
    unit: str = "µs"

    @classmethod
    def from_range(cls, low: float, high: float, unit: str = "") -> "CommandMapping":
        """The mapping that takes the data's command range [low, high] to u in [-1, 1]."""
        low, high = float(low), float(high)
        if not (math.isfinite(low) and math.isfinite(high) and high > low):
            raise _issue("command_range", f"{low:g},{high:g}", "expected LOW,HIGH with HIGH > LOW")
        return cls(0.5 * (low + high), 0.5 * (high - low), unit)

    def to_command(self, pwm_us: np.ndarray) -> np.ndarray:
        """The data's command (PWM µs, or ``unit``) -> normalised command u."""
        return (np.asarray(pwm_us, dtype=float) - self.neutral_us) / self.half_range_us

    def check(self, pwm_us: np.ndarray, where: str) -> None:
        """Checks that the data lie within neutral ± half_range and straddle the neutral."""
        unit = f" {self.unit}" if self.unit else ""
        if not (self.half_range_us > 0 and math.isfinite(self.half_range_us)):
            raise _issue("half_range_us", self.half_range_us, f"expected a half-range > 0{unit}")
        lo, hi = float(np.min(pwm_us)), float(np.max(pwm_us))
        a, b = self.neutral_us - self.half_range_us, self.neutral_us + self.half_range_us
        if lo < a - 1e-9 or hi > b + 1e-9 or not (lo < self.neutral_us < hi):
            if self.unit == "µs":
                raise _issue("neutral_us", f"{self.neutral_us:g}",
                             f"{where}: the PWM data span {lo:g}..{hi:g} µs, which does not match "
                             f"the stated neutral ± half-range ({a:g}..{b:g} µs, data on both sides "
                             "of the neutral): give the ESC's neutral and half-range")
            raise _issue("command_range", f"{a:g},{b:g}",
                         f"{where}: the commands span {lo:g}..{hi:g}{unit}: expected them inside the "
                         "stated range and on both sides of its middle")


def table_from_arrays(command: Sequence[float], force: Sequence[float], *,
                      voltage_V: Union[None, float, Sequence[float]] = None,
                      command_unit: str = "normalized", force_unit: str = "N",
                      mapping: Optional[CommandMapping] = None, source: str = "arrays",
                      command_range: Optional[Sequence[float]] = None,
                      current_A: Optional[Sequence[float]] = None) -> pd.DataFrame:
    """A thrust table from arrays: command (PWM µs or normalised), force (in ``force_unit``),
    optionally the supply current (A, >= 0) at each row.

    ``command_range`` ``(low, high)``: the data's command is in another unit (a command voltage
    −5..+5 V, say), mapped linearly to u in [-1, 1]; ``command_unit`` is then only its label.
    """
    if command_range is not None:
        mapping = CommandMapping.from_range(*command_range, unit=command_unit or "")
        cu = "range"
    else:
        cu = normalize_command_unit(command_unit)
    fu = normalize_force_unit(force_unit)
    c = np.asarray(command, dtype=float).ravel()
    f = np.asarray(force, dtype=float).ravel() * FORCE_UNITS[fu]
    if c.size == 0:
        raise _issue(source, "(no rows)", "expected thrust data")
    if f.size != c.size:
        raise _issue(f"{source}: force", f"{f.size} values", f"expected as many as command ({c.size})")
    if cu == "range":
        mapping.check(c, source)
        u, pwm = mapping.to_command(c), np.full(c.size, np.nan)
    elif cu == "us":
        mapping = mapping or CommandMapping()
        mapping.check(c, source)
        u, pwm = mapping.to_command(c), c
    else:
        if np.any(np.abs(c) > 1.0 + 1e-9):
            bad = c[np.argmax(np.abs(c))]
            raise _issue(f"{source}: command", f"{bad:g}",
                         "expected normalised commands in [-1, 1] (PWM data: command_unit us; "
                         "another range: command_range LOW,HIGH)")
        u, pwm = c, np.full(c.size, np.nan)
    v = np.full(c.size, np.nan) if voltage_V is None else np.broadcast_to(
        np.asarray(voltage_V, dtype=float), c.shape).copy()
    i = np.full(c.size, np.nan)
    if current_A is not None:
        i = np.asarray(current_A, dtype=float).ravel()
        if i.size != c.size:
            raise _issue(f"{source}: current_A", f"{i.size} values",
                         f"expected as many as command ({c.size})")
        bad = ~(np.isfinite(i) & (i >= 0.0))
        if np.any(bad):
            raise _issue(f"{source}: current_A[{int(np.argmax(bad))}]", f"{i[np.argmax(bad)]:g}",
                         "expected a finite supply current >= 0 A")
    return pd.DataFrame({"command": u, "pwm_us": pwm, "force_N": f, "voltage_V": v,
                         "current_A": i, "source": source})


def _table_from_rows(header: Sequence[str], rows: Sequence[Sequence[object]], where: str, *,
                     first_row: int, command_column: Optional[ColumnKey],
                     force_column: Optional[ColumnKey], voltage_column: Optional[ColumnKey],
                     command_unit: Optional[str], force_unit: Optional[str],
                     voltage_V: Optional[float], mapping: Optional[CommandMapping],
                     command_range: Optional[Sequence[float]] = None,
                     headerless: bool = False) -> pd.DataFrame:
    header = [("" if h is None else str(h)) for h in header]
    # Trailing empty cells (spreadsheet exports) are not columns.
    while header and not header[-1].strip():
        header.pop()
    if not header:
        raise _issue(where, "(no header)", "expected a header line naming the columns")
    if not rows:
        raise _issue(where, "(no data rows)", "expected rows of numbers under the header")
    if headerless and (command_column is None or force_column is None):
        raise _issue(f"{where}: header", f"(none: {len(header)} columns of numbers)",
                     "expected the columns named by index: command_column and force_column "
                     "(0-based), with force_unit")
    cc = _find_column(header, _COMMAND_NAMES, command_column, "command (PWM or u)", where,
                      key="command_column")
    fc = _find_column(header, _FORCE_NAMES, force_column, "force", where, key="force_column")
    vc = _find_column(header, _VOLTAGE_NAMES, voltage_column, "voltage", where,
                      required=voltage_column is not None, key="voltage_column", taken=(cc, fc))
    ic = None if headerless else _find_column(header, _CURRENT_NAMES, None, "current", where,
                                              required=False, taken=(cc, fc, vc))
    cols = {c: i for i, c in enumerate(header)}
    for r, row in enumerate(rows):
        if len([x for x in row if x not in (None, "")]) and len(row) < len(header):
            raise _issue(f"{where}: row {first_row + r}", f"{len(row)} cells",
                         f"expected {len(header)} (one per column)")

    def column(c: str) -> np.ndarray:
        return _numbers([row[cols[c]] if cols[c] < len(row) else None for row in rows], c, where,
                        first_row)

    # Units: the header's, unless the user names one; both given must agree.
    hdr_f = None if headerless else _header_unit(fc)
    hdr_force = _safe_force_unit(hdr_f)
    if force_unit is not None:
        fu = normalize_force_unit(force_unit)
        if hdr_force is not None and hdr_force != fu:
            raise _issue("force_unit", fu, f"{where}: the header of column {fc.strip()!r} says "
                         f"{hdr_force}: expected the header's unit (or no force_unit)")
    elif hdr_force is not None:
        fu = hdr_force
    else:
        raise _issue(f"{where}: column {fc.strip()!r}", "(no unit)",
                     "expected the force unit in the header (e.g. 'Force (N)') or given "
                     "(force_unit: N, kgf, gf or lbf)")
    hdr_c = None if headerless else _header_unit(cc)
    hdr_cmd = None
    if hdr_c is not None:
        try:
            hdr_cmd = normalize_command_unit(hdr_c)
        except ThrustDataError:
            hdr_cmd = None
    if hdr_cmd is None and any(w in ("pwm", "width") for w in _words(cc)):
        hdr_cmd = "us"
    if command_range is not None:  # another maker's command (V, %...): the unit is a label
        cu = command_unit if command_unit is not None else (hdr_c or "")
    elif command_unit is not None:
        cu = normalize_command_unit(command_unit)
        if hdr_cmd is not None and hdr_cmd != cu and hdr_c is not None and hdr_c.strip():
            raise _issue("command_unit", cu, f"{where}: the header of column {cc.strip()!r} says "
                         f"{hdr_cmd}: expected the header's unit (or no command_unit)")
    else:
        cu = hdr_cmd or "normalized"
    command = column(cc)
    force = column(fc)
    if vc is not None and voltage_V is None:
        volts = column(vc)
    else:
        volts = np.full(len(rows), np.nan if voltage_V is None else float(voltage_V))
    if np.any(~np.isnan(volts) & ~(volts > 0)):
        raise _issue(f"{where}: column {(vc or 'voltage').strip()!r}", f"{volts.min():g}",
                     "expected supply voltages > 0 V")
    current = None
    if ic is not None:  # the supply current (a power model), in A or mA as the header says
        unit = (_header_unit(ic) or "A").strip().lower()
        if unit not in CURRENT_UNITS:
            raise _issue(f"{where}: column {ic.strip()!r}", unit,
                         "expected a current in A or mA (e.g. 'Current (A)')")
        current = column(ic) * CURRENT_UNITS[unit]
    return table_from_arrays(command, force, voltage_V=volts, command_unit=cu, force_unit=fu,
                             mapping=mapping, source=where, command_range=command_range,
                             current_A=current)


def read_thrust_csv(path: PathLike, *, command_column: Optional[ColumnKey] = None,
                    force_column: Optional[ColumnKey] = None,
                    voltage_column: Optional[ColumnKey] = None,
                    command_unit: Optional[str] = None, force_unit: Optional[str] = None,
                    voltage_V: Optional[float] = None,
                    mapping: Optional[CommandMapping] = None,
                    command_range: Optional[Sequence[float]] = None) -> pd.DataFrame:
    """Reads a CSV of bench data, with a header row naming the columns or without one.

    The command column is found by name (``PWM (µs)``, ``pwm_width``, ``command``, ``u``) and the force
    column too (``Force (Kg f)``, ``thrust_lbs``, ``force_N``...), unless named (by header or by
    0-based index); the voltage column (``Voltage (V)``) is optional. A table without a header
    (its first line is numbers) needs ``command_column`` and ``force_column`` as indices and
    ``force_unit``. ``voltage_V`` gives (or overrides) the voltage of every row. PWM is mapped to u
    with ``mapping`` (default: neutral 1500 µs, half-range 400 µs); ``command_range`` ``(low,
    high)`` maps a command in another unit (``command_unit`` its label, e.g. ``V``) to u in [-1, 1].
    """
    p = Path(path)
    where = str(p)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        text = p.read_text(encoding="latin-1")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise _issue(where, "(empty file)", "expected a header line and rows of numbers")
    reader = list(csv.reader(lines))
    headerless = _all_numbers(reader[0])
    if headerless:  # the columns are known by index only
        header, body, first = [str(i) for i in range(len(reader[0]))], reader, 1
    else:
        header, body, first = reader[0], reader[1:], 2
    # Row numbers in messages count the file's lines (1 = the header).
    body = [[c for c in row] for row in body]
    for row in body:
        while row and row[-1].strip() == "" and len(row) > len(header):
            row.pop()
    return _table_from_rows(header, body, where, first_row=first, command_column=command_column,
                            force_column=force_column, voltage_column=voltage_column,
                            command_unit=command_unit, force_unit=force_unit, voltage_V=voltage_V,
                            mapping=mapping, command_range=command_range, headerless=headerless)


def _all_numbers(cells: Sequence[str]) -> bool:
    cells = [c for c in cells if c.strip()]
    try:
        [float(c) for c in cells]
    except ValueError:
        return False
    return bool(cells)


def _sheet_voltage(name: str) -> Optional[float]:
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*V\s*", name, flags=re.IGNORECASE)
    return float(m.group(1)) if m else None


def read_thrust_xlsx(path: PathLike, *, sheets: Optional[Sequence[str]] = None,
                     command_unit: Optional[str] = None, force_unit: Optional[str] = None,
                     mapping: Optional[CommandMapping] = None) -> pd.DataFrame:
    """Reads a workbook with one sheet per supply voltage (the Blue Robotics T200 workbook: sheets
    ``10 V`` .. ``20 V``, columns as in the CSVs). Sheets whose name is not a voltage (``READ ME
    FIRST``) are skipped unless named in ``sheets``; the voltage comes from the ``Voltage (V)``
    column, else from the sheet name."""
    try:
        import openpyxl
    except ImportError as err:  # pragma: no cover - a declared dependency
        raise ImportError("reading xlsx needs openpyxl (pip install openpyxl)") from err
    import warnings

    p = Path(path)
    if p.stat().st_size == 0:
        raise _issue(str(p), "(empty file)", "expected an xlsx workbook")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # openpyxl: "DrawingML support is incomplete"
        try:
            wb = openpyxl.load_workbook(p, read_only=True, data_only=True)
        except Exception as err:
            raise _issue(str(p), "(unreadable)", f"expected an xlsx workbook ({err})") from None
    tables = []
    names = list(sheets) if sheets is not None else [s for s in wb.sheetnames
                                                      if _sheet_voltage(s) is not None]
    if not names:
        raise _issue(str(p), f"sheets {wb.sheetnames}", "expected sheets named by voltage ('12 V')")
    for name in names:
        if name not in wb.sheetnames:
            raise _issue(f"{p}: sheet {name!r}", "(missing)", f"expected one of {wb.sheetnames}")
        rows = [r for r in wb[name].iter_rows(values_only=True)
                if any(c is not None and str(c).strip() for c in r)]
        where = f"{p}[{name}]"
        if not rows:
            raise _issue(where, "(empty sheet)", "expected a header row and rows of numbers")
        header, body = list(rows[0]), [list(r) for r in rows[1:]]
        width = len([h for h in header if h is not None and str(h).strip()])
        body = [r[:width] for r in body]
        vs = _sheet_voltage(name)
        t = _table_from_rows(header[:width], body, where, first_row=2, command_column=None,
                             force_column=None, voltage_column=None, command_unit=command_unit,
                             force_unit=force_unit, voltage_V=None, mapping=mapping)
        if t["voltage_V"].isna().all() and vs is not None:
            t["voltage_V"] = vs
        tables.append(t)
    wb.close()
    return pd.concat(tables, ignore_index=True)


class ThrustDataWarning(UserWarning):
    """A data file left out of a fit (another thruster model, or no voltage where the others have one)."""


def _model_tag(path: Path) -> Optional[str]:
    """The thruster model a file name starts with (``T200`` of ``T200_12V.csv``), if any."""
    m = re.match(r"([A-Za-z]+\d+)(?=[_\-\s.]|$)", path.stem)
    return m.group(1).upper() if m else None


def expand_data_paths(paths: Union[PathLike, Sequence[PathLike]]) -> list:
    """``(file, named)`` for each data file: a directory stands for its ``*.csv``, a pattern with
    ``*``, ``?`` or ``[`` for the files it matches (sorted); ``named`` is False for those found so."""
    import glob as _glob

    if isinstance(paths, (str, Path)):
        paths = [paths]
    files: list = []
    for p in paths:
        text, path = str(p), Path(p)
        if path.is_dir():
            found = sorted(path.glob("*.csv"))
            if not found:
                raise _issue(text, "(no .csv files)", "expected a directory of CSV tables")
            files += [(f, False) for f in found]
        elif not path.exists() and any(ch in text for ch in "*?["):
            found = sorted(Path(f) for f in _glob.glob(text) if Path(f).is_file())
            if not found:
                raise _issue(text, "(no match)", "expected a pattern matching data files")
            files += [(f, False) for f in found]
        elif not path.exists():
            raise _issue(text, "(missing)", "expected a data file (.csv or .xlsx), a directory or "
                         "a pattern such as 'DIR/T200_*.csv'")
        else:
            files.append((path, True))
    return files


def read_thrust_data(paths: Union[PathLike, Sequence[PathLike]], *,
                     on_skip: Optional[Callable[[str], None]] = None, **kwargs) -> pd.DataFrame:
    """Reads one or several files (``.csv`` or ``.xlsx``; a directory means its ``*.csv``; a pattern
    such as ``DIR/T200_*.csv`` the files it matches) into one thrust table. Keyword arguments go to
    :func:`read_thrust_csv` / :func:`read_thrust_xlsx`.

    Files found in a directory or by a pattern that do not belong with the others are left out, each
    with a message to ``on_skip`` (default: a :class:`ThrustDataWarning`): a file whose name starts
    with another thruster model than most (``T100_...`` among ``T200_...``), and a file without a
    voltage when the others have one. Files named one by one are never left out: a mix of files with
    and without a voltage is an error naming them.
    """
    files = expand_data_paths(paths)
    tables = []
    xlsx_keys = {"command_unit", "force_unit", "mapping", "sheets"}
    for f, _ in files:
        if f.suffix.lower() in (".xlsx", ".xlsm"):
            tables.append(read_thrust_xlsx(f, **{k: v for k, v in kwargs.items() if k in xlsx_keys}))
        else:
            tables.append(read_thrust_csv(f, **{k: v for k, v in kwargs.items() if k != "sheets"}))
    has_v = [bool(t["voltage_V"].notna().all()) for t in tables]
    tags = [_model_tag(f) for f, _ in files]
    # The model most files are of (those with a voltage, when some have one); none on a tie.
    pool = [g for g, v in zip(tags, has_v) if g and (v or not any(has_v))]
    counts = sorted(((pool.count(g), g) for g in set(pool)), reverse=True)
    common = counts[0][1] if counts and (len(counts) == 1 or counts[0][0] > counts[1][0]) else None
    keep, skipped = [], []
    for (f, named), t, v, g in zip(files, tables, has_v, tags):
        why = []
        if not named and g and common and g != common:
            why.append(f"another thruster model ({g}) than the other files ({common})")
        if not named and not v and any(has_v):
            why.append("no voltage, while the other files have one")
        if why:
            skipped.append(f"{f}: skipped: {'; '.join(why)} (to fit it, name it alone, with its "
                           "voltage_V if it has none)")
        else:
            keep.append((f, t, v))
    if not keep:
        raise _issue(", ".join(str(f) for f, _ in files), "(every file left out)",
                     "expected tables of one thruster: " + "; ".join(skipped))
    report = on_skip if on_skip is not None else (
        lambda msg: __import__("warnings").warn(msg, ThrustDataWarning, stacklevel=3))
    for msg in skipped:
        report(msg)
    if any(v for _, _, v in keep) and not all(v for _, _, v in keep):
        without = [str(f) for f, _, v in keep if not v]
        raise _issue("voltage_V", "(missing)", f"{without}: expected every file's voltage when some "
                     "files have one (a voltage column; or fit the files without one alone, stating "
                     "voltage_V)")
    return pd.concat([t for _, t, _ in keep], ignore_index=True)
