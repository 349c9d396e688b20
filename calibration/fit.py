"""Fitting front-end: a thrust table (see :mod:`.readers`) -> a monotone, voltage-aware thrust curve.

The numerics are C++ (``mvp_gnc._core.calibration.fit_thrust_curve``, Ceres): Bernstein polynomials
in the command with non-negative increments (monotone by construction), a dead band, separate
forward and reverse branches, a robust loss, the degree by cross-validation, and, for data at
several voltages, a surface F(u, V) whose coefficients are polynomials in V. This module turns the
fit into the vehicle config's ``thrust_curve`` block: each branch in Bernstein form
(``forward: {knots, bernstein}``, forces in N on the branch's command interval, the basis the fit
solves in), ``dead_band``, and a ``voltage_table`` for voltage-aware curves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np
import pandas as pd

from .. import ThrustCurve, ThrustCurveCurrent, ThrustCurveSpec
from .._core import calibration as _cal

ThrustFit = _cal.ThrustFit
ThrustFitOptions = _cal.ThrustFitOptions
RobustLoss = _cal.RobustLoss
ThrustObjective = _cal.ThrustObjective


@dataclass
class ThrustCurveFit:
    """A fitted curve with what it was fitted from.

    ``fit`` is the C++ :class:`ThrustFit` (evaluate it with ``fit.force(u, V)``, N); ``table`` the
    thrust table; ``neutral_us``/``half_range_us`` the PWM mapping (NaN when the data were normalised).
    """

    fit: ThrustFit
    table: pd.DataFrame
    neutral_us: float = math.nan
    half_range_us: float = math.nan
    sources: list = field(default_factory=list)

    @property
    def voltage_aware(self) -> bool:
        return bool(self.fit.voltage_aware)

    @property
    def voltages_V(self) -> list:
        return list(self.fit.voltages_V)

    def force(self, command, voltage_V: float = math.nan):
        """F(u, V) in N from the fitted surface (u normalised; scalar or array)."""
        return self.fit.force(command, voltage_V)

    def dead_band(self, voltage_V: float = math.nan) -> tuple:
        """(min, max) commands of the dead band at V."""
        return tuple(self.fit.dead_band(voltage_V))

    def spec(self, voltages: Optional[Sequence[float]] = None,
             nominal_voltage_V: float = math.nan) -> ThrustCurveSpec:
        """The ``thrust_curve`` block as a ThrustCurveSpec: a voltage table at ``voltages``
        (default :func:`table_voltages`) for voltage-aware fits, else one shape."""
        if voltages is None:
            voltages = table_voltages(self.voltages_V) if self.voltage_aware else []
        return self.fit.spec(list(voltages), nominal_voltage_V)

    def curve(self, voltages: Optional[Sequence[float]] = None,
              nominal_voltage_V: float = math.nan) -> ThrustCurve:
        """The runtime ThrustCurve of :meth:`spec` (validated by the same code as the loader)."""
        return ThrustCurve(self.spec(voltages, nominal_voltage_V))


def table_voltages(voltages: Sequence[float], max_entries: int = 16) -> list:
    """Voltages for the config's voltage table: the data voltages and the midpoints between them
    (the runtime interpolates linearly between entries, the fitted surface is not linear in V), as
    long as that fits in ``max_entries``; else the data voltages, else an even grid."""
    vs = sorted(set(float(v) for v in voltages))
    if len(vs) <= 1:
        return vs
    dense = sorted(set(vs + [0.5 * (a + b) for a, b in zip(vs[:-1], vs[1:])]))
    if len(dense) <= max_entries:
        return dense
    if len(vs) <= max_entries:
        return vs
    return list(np.linspace(vs[0], vs[-1], max_entries))


def make_options(*, degree: Optional[int] = None, degree_voltage: Optional[int] = None,
                 loss: str = "huber", loss_scale: float = 0.01, objective: str = "minimax",
                 dead_band: Optional[Sequence[float]] = None, continuous: bool = False,
                 command_range: Sequence[float] = (-1.0, 1.0), minimax_relative: float = 0.03,
                 max_pieces: int = 3, piece_target: float = 0.008, **extra) -> ThrustFitOptions:
    """ThrustFitOptions from keywords. ``degree`` None: cross-validation; ``dead_band`` None: fitted,
    else ``(min, max)`` commands; ``loss``: none, huber, cauchy, soft_l1; ``objective``: minimax
    or least_squares; ``minimax_relative``: the minimax band's relative part (0.03 here, tighter
    than the C++ default 0.05: on the T200 data it holds the relative error to <= 3.6 % instead of
    <= 5.1 % for <= 0.04 % of full thrust more absolute error); ``max_pieces``: most polynomial
    pieces per branch of a single-voltage fit (3 here, 1 in C++: one polynomial), added greedily
    while the branch's max error exceeds ``piece_target`` (fraction of full thrust; 0.8 % keeps
    the issue's 1 % with margin: on the T200 18 V reverse table one polynomial of degree <= 15
    cannot do better than 0.98 %); ``extra``: any other ThrustFitOptions field."""
    o = ThrustFitOptions()
    o.degree = 0 if degree is None else int(degree)
    o.degree_voltage = -1 if degree_voltage is None else int(degree_voltage)
    try:
        o.loss = getattr(RobustLoss, loss)
    except AttributeError:
        raise ValueError(f"loss = {loss!r}: expected one of none, huber, cauchy, soft_l1") from None
    try:
        o.objective = getattr(ThrustObjective, objective)
    except AttributeError:
        raise ValueError(f"objective = {objective!r}: expected minimax or least_squares") from None
    o.loss_scale = float(loss_scale)
    o.minimax_relative = float(minimax_relative)
    o.max_pieces = int(max_pieces)
    o.piece_target = float(piece_target)
    if dead_band is not None:
        o.fit_dead_band = False
        o.dead_band_min, o.dead_band_max = (float(x) for x in dead_band)
    o.continuous_at_dead_band = bool(continuous)
    o.command_min, o.command_max = (float(x) for x in command_range)
    for k, v in extra.items():
        if not hasattr(o, k):
            raise ValueError(f"{k} = {v!r}: not a ThrustFitOptions field")
        setattr(o, k, v)
    return o


def fit_thrust(table: pd.DataFrame, *, voltage_V: Optional[float] = None,
               options: Optional[ThrustFitOptions] = None, **kwargs) -> ThrustCurveFit:
    """Fits a thrust table (columns ``command``, ``force_N``, ``voltage_V``).

    ``voltage_V`` keeps only the rows at that voltage (when the table has several) or states the
    voltage of a table that has none. Keywords go to :func:`make_options` unless ``options`` is
    given. Raises ValueError naming the problem on bad data.
    """
    t = table
    if len(t) == 0:
        raise ValueError("data = (no rows): expected thrust data")
    volts = t["voltage_V"].to_numpy(dtype=float) if "voltage_V" in t else np.full(len(t), np.nan)
    if voltage_V is not None:
        known = volts[~np.isnan(volts)]
        if known.size == 0:
            t = t.assign(voltage_V=float(voltage_V))
        elif np.any(np.isclose(known, voltage_V)):
            t = t[np.isclose(volts, voltage_V)]
        else:
            raise ValueError(f"voltage_V = {voltage_V:g}: the data have voltages "
                             f"{sorted(set(known.tolist()))} V; expected one of them (or fit the "
                             "surface and take its slice)")
    opts = options if options is not None else make_options(**kwargs)
    v = t["voltage_V"].to_numpy(dtype=float)
    fit = _cal.fit_thrust_curve(t["command"].to_numpy(dtype=float),
                                t["force_N"].to_numpy(dtype=float),
                                None if np.isnan(v).all() else v, opts)
    sources = sorted(set(t["source"])) if "source" in t else []
    return ThrustCurveFit(fit=fit, table=t.reset_index(drop=True), sources=sources)


@dataclass
class ThrustTableFit:
    """The voltage-aware curve the config carries: one per-voltage fit at each data voltage.

    ``entries[i]`` is the fit of the data at ``voltages_V[i]`` alone (its own degree by CV and dead
    band), monotone from the lowest dead-band edge of itself and its neighbours (in Bernstein form
    it holds its edge force below its first knot; a polynomial that would fall there is refitted
    with ``ThrustFitOptions.monotone_from_*``), so that the runtime's linear interpolation between
    neighbouring entries (``ThrustCurve.set_voltage``) is monotone. ``table`` is the whole thrust
    table. Evaluate with :meth:`curve` (the runtime curve of :meth:`spec`).
    """

    entries: list
    voltages_V: list
    table: pd.DataFrame
    sources: list = field(default_factory=list)

    voltage_aware = True

    def spec(self, nominal_voltage_V: float = math.nan) -> ThrustCurveSpec:
        """The ``thrust_curve`` block: a voltage table with one entry per data voltage."""
        spec = ThrustCurveSpec()
        spec.command_min, spec.command_max = self.entries[0].fit.command_range
        shapes = []
        for v, e in zip(self.voltages_V, self.entries):
            sh = e.fit.shape(v)
            sh.voltage_V = float(v)
            shapes.append(sh)
        spec.shapes = shapes
        spec.nominal_voltage_V = float(nominal_voltage_V)
        return spec

    def curve(self, nominal_voltage_V: float = math.nan) -> ThrustCurve:
        return ThrustCurve(self.spec(nominal_voltage_V))

    def force(self, command, voltage_V: float = math.nan):
        """F(u, V) in N as the runtime gives it (the table interpolated linearly at V; NaN V:
        the first entry)."""
        c = self.curve()
        if not math.isnan(voltage_V):
            c.set_voltage(float(voltage_V))
        return c.force(command)

    def degrees(self) -> list:
        """``"fwd/rev"`` Bernstein degree of each entry (a piecewise branch: its pieces' degrees
        joined by ``+``)."""
        return [f"{branch_degrees(e.fit.forward)}/{branch_degrees(e.fit.reverse)}"
                for e in self.entries]


def branch_degrees(branch) -> str:
    """A fitted branch's Bernstein degree, or its pieces' degrees joined by ``+`` (``"15+12"``)."""
    pieces = list(branch.pieces)
    if len(pieces) <= 1:
        return str(branch.degree)
    return "+".join(str(len(p) - 1) for p in pieces)


def fit_thrust_table(table: pd.DataFrame, *, progress: bool = False, **kwargs) -> ThrustTableFit:
    """The config's voltage table from data at several voltages: each voltage fitted alone
    (:func:`fit_thrust`, keywords as there), then refitted with the same degree and dead band but
    certified monotone from the lowest dead-band edge among it and its neighbouring voltages (a
    no-op where the edges agree), so that the runtime's interpolation between entries is monotone.
    ``progress``: a tqdm bar (on stderr) over the voltages (each fit takes seconds to a minute)."""
    volts = sorted(set(table["voltage_V"].dropna().tolist()))
    if len(volts) < 2:
        raise ValueError(f"voltage_V = {volts}: expected data at two or more voltages for a table")
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(volts), desc="fitting", unit="voltage")
    first = []
    for v in volts:
        if bar is not None:
            bar.set_postfix_str(f"{v:g} V")
        first.append(fit_thrust(table, voltage_V=v, **kwargs))
        if bar is not None:
            bar.update()
    if bar is not None:
        bar.close()
    edges = np.array([f.dead_band(v) for f, v in zip(first, volts)])  # (min <= 0, max >= 0)
    entries = []
    for i, (v, f) in enumerate(zip(volts, first)):
        near = slice(max(0, i - 1), i + 2)
        from_fwd = float(np.min(edges[near, 1]))
        from_rev = float(np.min(-edges[near, 0]))
        # The first fit is certified from its own edges; it is kept where its polynomials are in
        # fact monotone (and >= 0) down to the neighbours' edges, else refitted with the certificate
        # extended there.
        sh = f.fit.shape(v)
        if (_branch_rises_on(sh.forward, sh.forward_pieces, edges[i, 1], from_fwd, 1.0) and
                _branch_rises_on(sh.reverse, sh.reverse_pieces, edges[i, 0], -from_rev, -1.0)):
            entries.append(f)
            continue
        opts = make_options(**{**kwargs, "dead_band": tuple(edges[i]),
                               "monotone_from_forward": from_fwd,
                               "monotone_from_reverse": from_rev})
        g = _refit_branches(table, v, f, opts)
        entries.append(g)
    sources = sorted(set(table["source"])) if "source" in table else []
    return ThrustTableFit(entries=entries, voltages_V=volts, table=table.reset_index(drop=True),
                          sources=sources)


def _branch_rises_on(coefficients, pieces, edge: float, start: float, sign: float) -> bool:
    """:func:`_rises_on` for a polynomial branch; a piecewise branch holds its first coefficient
    on the neutral side of its first knot (ThrustCurve), so it is monotone from any start as long
    as that coefficient keeps the branch's sign."""
    if not pieces.empty():
        return bool(sign * pieces.bernstein[0][0] >= 0.0)
    return _rises_on(coefficients, edge, start, sign)


def _rises_on(coefficients, edge: float, start: float, sign: float) -> bool:
    """True if the branch polynomial (monomial in u, low -> high) moves away from 0 monotonically
    (σF rising in |u|) and keeps its sign on the extension from ``start`` to ``edge`` (commands, on
    the branch's side; σ = ``sign``). Exact up to root-finding: no real root of F' inside."""
    lo, hi = sorted((start, edge))
    if hi - lo <= 1e-12:
        return True
    p = np.polynomial.Polynomial(list(coefficients))
    roots = p.deriv().roots()
    real = roots[np.abs(roots.imag) <= 1e-9].real
    if np.any((real > lo) & (real < hi)):
        return False
    mid = 0.5 * (lo + hi)
    return bool(p.deriv()(mid) > 0.0 and sign * p(start) >= 0.0)


def _refit_branches(table, v, first, opts):
    """Refits at voltage v with opts; the forward and reverse degrees of ``first`` kept (the C++ fit
    takes one degree for both branches: fit twice when they differ and keep each side)."""
    nf, nr = first.fit.forward.degree, first.fit.reverse.degree
    opts.degree = nf
    a = fit_thrust(table, voltage_V=v, options=opts)
    if nr == nf:
        return a
    opts.degree = nr
    b = fit_thrust(table, voltage_V=v, options=opts)
    return _CombinedFit(a, b)


class _CombinedFit(ThrustCurveFit):
    """Forward branch of one fit, reverse of another (same data and dead band)."""

    def __init__(self, fwd: ThrustCurveFit, rev: ThrustCurveFit):
        super().__init__(fit=_BranchPair(fwd.fit, rev.fit), table=fwd.table, sources=fwd.sources)


class _BranchPair:
    def __init__(self, fwd, rev):
        self._f, self._r = fwd, rev
        self.forward, self.reverse = fwd.forward, rev.reverse
        self.command_range, self.voltages_V, self.voltage_aware = \
            fwd.command_range, fwd.voltages_V, fwd.voltage_aware

    def force(self, command, voltage_V=math.nan):
        u = np.asarray(command, float)
        return np.where(u > 0, self._f.force(u, voltage_V), self._r.force(u, voltage_V))

    def dead_band(self, voltage_V=math.nan):
        return (self._r.dead_band(voltage_V)[0], self._f.dead_band(voltage_V)[1])

    def shape(self, voltage_V=math.nan):
        s, r = self._f.shape(voltage_V), self._r.shape(voltage_V)
        s.reverse = list(r.reverse)
        s.reverse_pieces = r.reverse_pieces
        s.dead_band_min = r.dead_band_min
        return s


def polynomial_force(coefficients: Sequence[float], command) -> np.ndarray:
    """Σ cᵢ uⁱ (coefficients low -> high degree), N."""
    return np.polynomial.polynomial.polyval(np.asarray(command, dtype=float), coefficients)


#: MVP's published T200 polynomial (force N of command u in [-1, 1], low -> high degree).
MVP_T200_POLYNOMIAL = (0.06165, 20.32, 9.632, 93.05, -2.856, -74.1)


#: Largest error (A) the written current table may have against the bench rows it replaces.
CURRENT_TOLERANCE_A = 0.05


def _simplify(u: np.ndarray, i: np.ndarray, tolerance_A: float) -> tuple:
    """The fewest rows (greedy, the ends kept) whose linear interpolation is within
    ``tolerance_A`` of every dropped row."""
    keep, a, n = [0], 0, len(u)
    while a < n - 1:
        b = a + 1
        while b + 1 < n:
            seg = slice(a + 1, b + 1)
            chord = i[a] + (i[b + 1] - i[a]) * (u[seg] - u[a]) / (u[b + 1] - u[a])
            if np.max(np.abs(chord - i[seg])) > tolerance_A:
                break
            b += 1
        keep.append(b)
        a = b
    return u[keep], i[keep]


def current_table(table: pd.DataFrame, voltage_V: float = math.nan,
                  tolerance_A: float = CURRENT_TOLERANCE_A) -> Optional[ThrustCurveCurrent]:
    """The supply current against command at one voltage, for a thrust-curve shape's ``current``.

    Parameters
    ----------
    table : pandas.DataFrame
        A thrust table (:mod:`.readers`) with its ``current_A`` column (A).
    voltage_V : float
        The shape's voltage, V: a data voltage takes its rows; between data voltages the current
        is interpolated linearly in V at each command (beyond them: the nearest voltage's); NaN
        takes the data's only voltage (or the data without one).
    tolerance_A : float
        Rows are dropped where linear interpolation between the kept ones is within this of
        them, A (the 201-row T200 tables keep a few tens).

    Returns
    -------
    ThrustCurveCurrent or None
        Commands (normalised, increasing; repeated commands averaged) and currents (A); None when
        the table has no current column or no current at that voltage.
    """
    if "current_A" not in table or not table["current_A"].notna().any():
        return None
    t = table[table["current_A"].notna()]
    volts = sorted(set(t["voltage_V"].dropna().tolist()))

    def at(v: float) -> pd.Series:
        rows = t if math.isnan(v) else t[t["voltage_V"] == v]
        return rows.groupby("command")["current_A"].mean().sort_index()

    if not volts:
        series = at(math.nan)
    elif math.isnan(voltage_V):
        if len(volts) > 1:
            raise ValueError(f"voltage_V = nan: expected the shape's voltage (the data have currents "
                             f"at {volts} V)")
        series = at(volts[0])
    else:
        v = min(max(float(voltage_V), volts[0]), volts[-1])
        hit = [w for w in volts if math.isclose(w, v)]
        if hit:
            series = at(hit[0])
        else:
            k = int(np.searchsorted(volts, v))
            lo, hi = at(volts[k - 1]), at(volts[k])
            grid = np.union1d(lo.index.to_numpy(), hi.index.to_numpy())
            w = (v - volts[k - 1]) / (volts[k] - volts[k - 1])
            series = pd.Series((1 - w) * np.interp(grid, lo.index, lo.to_numpy())
                               + w * np.interp(grid, hi.index, hi.to_numpy()), index=grid)
    if len(series) < 2:
        return None
    u, i = _simplify(series.index.to_numpy(dtype=float), series.to_numpy(dtype=float), tolerance_A)
    return ThrustCurveCurrent([float(x) for x in u], [float(x) for x in i])


def with_current(spec: ThrustCurveSpec, table: pd.DataFrame,
                 tolerance_A: float = CURRENT_TOLERANCE_A) -> ThrustCurveSpec:
    """``spec`` with each shape's ``current`` table from the thrust table's current column
    (:func:`current_table` at the shape's voltage); ``spec`` unchanged when the data have none.

    Parameters
    ----------
    spec : ThrustCurveSpec
        A fitted curve block.
    table : pandas.DataFrame
        The thrust table it was fitted from.
    tolerance_A : float
        As for :func:`current_table`, A.

    Returns
    -------
    ThrustCurveSpec
    """
    shapes = list(spec.shapes)
    tables = [current_table(table, sh.voltage_V, tolerance_A) for sh in shapes]
    if any(c is None for c in tables):
        return spec
    for sh, c in zip(shapes, tables):
        sh.current = c
    spec.shapes = shapes
    return spec

