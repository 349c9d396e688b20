"""Fitting front-end: a thrust table (see :mod:`.readers`) -> a monotone, voltage-aware thrust curve.

The numerics are C++ (``mvp_gnc._core.calibration.fit_thrust_curve``, Ceres): Bernstein polynomials
in the command with non-negative increments (monotone by construction), a dead band, separate
forward and reverse branches, a robust loss, the degree by cross-validation, and, for data at
several voltages, a surface F(u, V) whose coefficients are polynomials in V. This module turns the
fit into the vehicle config's ``thrust_curve`` block (monomial ``forward``/``reverse`` in u, low ->
high degree, ``dead_band``, and a ``voltage_table`` for voltage-aware curves).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np
import pandas as pd

from .. import ThrustCurve, ThrustCurveSpec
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
                 command_range: Sequence[float] = (-1.0, 1.0), **extra) -> ThrustFitOptions:
    """ThrustFitOptions from keywords. ``degree`` None: cross-validation; ``dead_band`` None: fitted,
    else ``(min, max)`` commands; ``loss``: none, huber, cauchy, soft_l1; ``objective``: minimax
    or least_squares; ``extra``: any other ThrustFitOptions field."""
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


def polynomial_force(coefficients: Sequence[float], command) -> np.ndarray:
    """Σ cᵢ uⁱ (coefficients low -> high degree), N."""
    return np.polynomial.polynomial.polyval(np.asarray(command, dtype=float), coefficients)


#: MVP's published T200 polynomial (force N of command u in [-1, 1], low -> high degree).
MVP_T200_POLYNOMIAL = (0.06165, 20.32, 9.632, 93.05, -2.856, -74.1)
