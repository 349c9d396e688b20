"""The T200 thrust-curve fit figures: ``python -m mvp_gnc.calibration.report [DATA_DIR]`` (or
``mvp-gnc fit-thrust --report DATA_DIR``).

For each T200 voltage (one CSV per voltage, ``T200_{10..20}V.csv``), beside each other:

* ``config table`` — THE curve written into the vehicle config (:func:`.fit.fit_thrust_table`: one
  per-voltage fit per data voltage, a branch piecewise where one polynomial misses 0.8 % of full
  thrust; degree ``a+b``: its pieces), evaluated as the runtime ThrustCurve after ``set_voltage(V)``;
* ``one polynomial`` — the same fit with ``max_pieces=1`` (what the config carried before pieces),
  for the branches that got pieces;
* ``surface slice`` — the joint surface F(u, V) (Bernstein in u × quadratic in V, all voltages
  fitted together) at V; used for the leave-one-voltage-out figures, not written to the config;
* ``numpy.polyfit`` — unconstrained least squares of the config entry's degree on the same branches
  and dead band;
* ``MVP polynomial`` — MVP's published T200 fit (no dead band, one polynomial).

Lower bounds beside them, per branch: ``iso`` — the least max error of ANY monotone function (L∞
isotonic regression: half the largest drop of the data against the command order); ``poly15`` —
the least max error of ANY polynomial of degree ≤ 15 (kMaxCurveDegree; monotone or not), an LP over
the samples with |u| ≥ 0.25 (beyond every dead band), so valid whatever dead band a curve has.

Then leave-one-voltage-out: the surface fitted without voltage V (degree in u fixed to the full
surface's, dead band and V-degree fitted), evaluated at V (12–18 V: interpolation; 10 and 20 V:
extrapolation); and for 12–18 V the config table without V, i.e. the runtime's linear interpolation
between the entries at V ± 2 V (twice the table's real spacing). Figures as in :mod:`.metrics`.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from pathlib import Path
from typing import Optional

import numpy as np
import pandas as pd

from .. import ThrustCurve, ThrustCurveSpec
from .fit import MVP_T200_POLYNOMIAL, fit_thrust, fit_thrust_table, polynomial_force
from .metrics import curve_figures, figures_frame, runtime_usable
from .readers import read_thrust_data

HALF_RANGE_US = 400.0


def default_data_dir() -> Path:
    """``$MVP_SHARED_DATA_DIR/thrusters`` or ``<repo>/../shared/data/thrusters``."""
    base = os.environ.get("MVP_SHARED_DATA_DIR")
    if base:
        return Path(base) / "thrusters"
    return Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "thrusters"


def t200_files(data_dir: Path) -> list:
    files = sorted(Path(data_dir).glob("T200_*V.csv"),
                   key=lambda p: float(re.findall(r"(\d+)V", p.name)[0]))
    if not files:
        raise FileNotFoundError(f"{data_dir} = (no T200_*V.csv): expected the T200 CSVs")
    return files


def _polyfit_model(u, f, db, degree_fwd, degree_rev):
    """Unconstrained per-branch numpy.polyfit outside the dead band db, zero inside."""
    cf = np.polyfit(u[u > db[1]], f[u > db[1]], degree_fwd)
    cr = np.polyfit(u[u < db[0]], f[u < db[0]], degree_rev)

    def model(x):
        x = np.asarray(x, float)
        return np.where(x > db[1], np.polyval(cf, x), np.where(x < db[0], np.polyval(cr, x), 0.0))

    return model, cf, cr


def _poly_monotone_reach(coeffs_high_first, lo, hi) -> bool:
    x = np.linspace(lo, hi, 2001)
    return bool(np.all(np.diff(np.polyval(coeffs_high_first, x)) >= -1e-9))


def _entry_curve(table_fit, v) -> ThrustCurve:
    c = table_fit.curve()
    c.set_voltage(v)
    return c


def per_voltage_figures(table: pd.DataFrame, table_fit=None, surface=None) -> pd.DataFrame:
    """The per-voltage rows (see the module docstring); ``table_fit`` default: fitted here."""
    if table_fit is None:
        table_fit = fit_thrust_table(table)
    rows = []
    for v, entry, deg in zip(table_fit.voltages_V, table_fit.entries, table_fit.degrees()):
        t = table[table["voltage_V"] == v]
        u, f = t["command"].to_numpy(), t["force_N"].to_numpy()
        c = _entry_curve(table_fit, v)
        r = curve_figures(c.force, u, f, dead_band=c.dead_band, usable=runtime_usable(c))
        rows.append(dict(voltage_V=v, model="config table", degree=deg, **r))
        if surface is not None:
            sc = ThrustCurve(surface.spec([v]))
            r = curve_figures(sc.force, u, f, dead_band=sc.dead_band, usable=runtime_usable(sc))
            rows.append(dict(voltage_V=v, model="surface slice",
                             degree=f"{surface.fit.forward.degree}/{surface.fit.reverse.degree}",
                             **r))
        if len(entry.fit.forward.pieces) > 1 or len(entry.fit.reverse.pieces) > 1:
            onefit = fit_thrust(table, voltage_V=v, max_pieces=1)
            one = onefit.curve()
            r = curve_figures(one.force, u, f, dead_band=one.dead_band, usable=runtime_usable(one))
            rows.append(dict(voltage_V=v, model="one polynomial",
                             degree=f"{onefit.fit.forward.degree}/{onefit.fit.reverse.degree}", **r))
        db = c.dead_band
        nf, nr = entry.fit.forward.degree, entry.fit.reverse.degree
        model, cf, cr = _polyfit_model(u, f, db, nf, nr)
        r = curve_figures(model, u, f, dead_band=db)
        r["monotone"] = bool(_poly_monotone_reach(cf, db[1], 1.0) and
                             _poly_monotone_reach(cr, -1.0, db[0]))
        rows.append(dict(voltage_V=v, model="numpy.polyfit", degree=f"{nf}/{nr}", **r))
        mvp = ThrustCurve(list(MVP_T200_POLYNOMIAL))
        r = curve_figures(lambda x: polynomial_force(MVP_T200_POLYNOMIAL, x), u, f,
                          dead_band=(0.0, 0.0), usable=runtime_usable(mvp))
        rows.append(dict(voltage_V=v, model="MVP polynomial", degree="5", **r))
    return figures_frame(rows)


def isotonic_bound_pct(command, force_N) -> dict:
    """Per branch, the least max error (% of the branch's full thrust) of any non-decreasing
    function of the command: half the largest drop f_i - f_j over u_i < u_j (exact L∞ isotonic
    regression)."""
    u, f = np.asarray(command, float), np.asarray(force_N, float)
    out = {}
    for name, m in (("fwd", u > 0), ("rev", u < 0)):
        o = np.argsort(u[m])
        g = f[m][o]
        drop = float(np.max(np.maximum.accumulate(g) - g))
        out[name] = 100.0 * 0.5 * drop / np.max(np.abs(g))
    return out


def polynomial_bound_pct(command, force_N, degree: int = 15, far: float = 0.25) -> dict:
    """Per branch, the least max error (% of full thrust) of any polynomial of ``degree`` in u over
    the samples with |u| >= ``far`` (a subset of every curve's fitted points, so a lower bound for
    any dead band): the Chebyshev fit as an LP (scipy HiGHS). NaN without scipy."""
    try:
        from scipy.optimize import linprog
    except ImportError:  # pragma: no cover - scipy comes with the test requirements (osqp)
        return {"fwd": math.nan, "rev": math.nan}
    u, f = np.asarray(command, float), np.asarray(force_N, float)
    out = {}
    for name, side in (("fwd", 1.0), ("rev", -1.0)):
        full = np.max(np.abs(f[side * u > 0]))
        m = side * u >= far
        x = (2.0 * side * u[m] - (1.0 + far)) / (1.0 - far)  # |u| in [far, 1] -> [-1, 1]
        V = np.polynomial.chebyshev.chebvander(x, degree)
        one = np.ones((m.sum(), 1))
        A = np.vstack([np.hstack([V, -one]), np.hstack([-V, -one])])
        b = np.concatenate([f[m], -f[m]])
        cost = np.zeros(degree + 2)
        cost[-1] = 1.0
        r = linprog(cost, A_ub=A, b_ub=b, bounds=[(None, None)] * (degree + 1) + [(0, None)],
                    method="highs")
        out[name] = 100.0 * r.x[-1] / full if r.success else math.nan
    return out


def bounds_frame(table: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for v in sorted(set(table["voltage_V"])):
        t = table[table["voltage_V"] == v]
        u, f = t["command"].to_numpy(), t["force_N"].to_numpy()
        iso, poly = isotonic_bound_pct(u, f), polynomial_bound_pct(u, f)
        rows.append(dict(voltage_V=v, iso_fwd_pct=iso["fwd"], iso_rev_pct=iso["rev"],
                         poly15_fwd_pct=poly["fwd"], poly15_rev_pct=poly["rev"]))
    return pd.DataFrame(rows)


def leave_one_voltage_out(table: pd.DataFrame, surface=None, table_fit=None,
                          workers: int = 2) -> pd.DataFrame:
    """Surface fitted without each voltage in turn, evaluated there (with its dead band); and the
    config table without each interior voltage (interpolation between its neighbours' entries).
    ``surface``: the full surface, whose u-degree the held-out fits reuse (no CV: 3× faster)."""
    from concurrent.futures import ThreadPoolExecutor

    volts = sorted(set(table["voltage_V"]))
    kw = {} if surface is None else {"degree": max(surface.fit.forward.degree,
                                                   surface.fit.reverse.degree)}

    def one(v):  # the C++ fit releases the GIL: threads run the held-out fits in parallel
        return fit_thrust(table[table["voltage_V"] != v], **kw)

    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        fits = list(ex.map(one, volts))
    rows = []
    for v, fit in zip(volts, fits):
        train = table[table["voltage_V"] != v]
        test = table[table["voltage_V"] == v]
        u, f = test["command"].to_numpy(), test["force_N"].to_numpy()
        kind = "extrapolation" if v < min(train["voltage_V"]) or v > max(train["voltage_V"]) \
            else "interpolation"
        r = curve_figures(lambda x: fit.force(x, v), u, f, dead_band=fit.dead_band(v))
        rows.append(dict(voltage_V=v, model=f"surface LOVO {kind}",
                         degree=f"{fit.fit.forward.degree}/{fit.fit.reverse.degree}", **r))
    if table_fit is not None:
        tv = table_fit.voltages_V
        for i in range(1, len(tv) - 1):
            v = tv[i]
            spec = ThrustCurveSpec()
            spec.command_min, spec.command_max = table_fit.spec().command_min, \
                table_fit.spec().command_max
            spec.shapes = [s for s in table_fit.spec().shapes if s.voltage_V != v]
            c = ThrustCurve(spec)
            c.set_voltage(v)
            test = table[table["voltage_V"] == v]
            r = curve_figures(c.force, test["command"].to_numpy(), test["force_N"].to_numpy(),
                              dead_band=c.dead_band, usable=runtime_usable(c))
            rows.append(dict(voltage_V=v, model="table LOVO interpolation",
                             degree=f"{table_fit.degrees()[i - 1]} | {table_fit.degrees()[i + 1]}",
                             **r))
    return figures_frame(rows)


def t200_report(data_dir: Optional[Path] = None, lovo: bool = True, surface: bool = True) -> dict:
    """All the figures as DataFrames: ``per_voltage``, ``bounds``, ``lovo``; plus the config
    ``table_fit``, the joint ``surface`` and ``timing`` (s per stage)."""
    import time

    data_dir = Path(data_dir) if data_dir is not None else default_data_dir()
    table = read_thrust_data(t200_files(data_dir))
    timing = {}
    t0 = time.perf_counter()
    table_fit = fit_thrust_table(table)
    timing["config table (6 per-voltage fits)"] = time.perf_counter() - t0
    out = {"table": table, "table_fit": table_fit, "surface": None, "timing": timing}
    if surface or lovo:
        t0 = time.perf_counter()
        out["surface"] = fit_thrust(table)
        timing["joint surface (CV over degrees)"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    out["per_voltage"] = per_voltage_figures(table, table_fit, out["surface"])
    out["bounds"] = bounds_frame(table)
    timing["figures, polyfit, bounds"] = time.perf_counter() - t0
    if lovo:
        t0 = time.perf_counter()
        out["lovo"] = leave_one_voltage_out(table, out["surface"], table_fit)
        timing["leave-one-voltage-out (6 surfaces, 2 threads)"] = time.perf_counter() - t0
    return out


def format_report(rep: dict) -> str:
    fmt = {c: (lambda x: f"{x:.2f}") for c in
           ("max_fwd_pct", "max_rev_pct", "max_rel_pct", "dead_band_err_us")}
    cols = ["voltage_V", "model", "degree", "max_fwd_pct", "max_rev_pct", "max_rel_pct",
            "dead_band_err_us", "monotone"]
    tf, s = rep["table_fit"], rep["surface"]
    lines = [
        "T200 thrust-curve figures (max errors in % of each branch's full thrust; relative error",
        "where |F| >= 10 % of full thrust; dead band vs the data's, µs; monotone over [-1, 1] and",
        "usable to the ends of the range by the runtime ThrustCurve)",
        "config table = the curve fit-thrust writes: voltage_table entries at "
        f"{[float(v) for v in tf.voltages_V]} V, each the fit of that voltage's data (degree u fwd/rev "
        "by 5-fold CV), read back through ThrustCurve.set_voltage(V)",
    ]
    if s is not None:
        lines.append(f"surface slice = joint surface, degree u {s.fit.forward.degree}/"
                     f"{s.fit.reverse.degree} (CV), degree V {s.fit.forward.degree_voltage}: "
                     "for LOVO only, not written to the config")
    lines += ["", rep["per_voltage"][cols].to_string(index=False, formatters=fmt)]
    if "bounds" in rep:
        lines += ["", "Lower bounds on the max error (% of full thrust) of ANY monotone function "
                  "(iso) and of ANY", "polynomial of degree <= 15 (poly15, LP over |u| >= 0.25):",
                  rep["bounds"].to_string(index=False, float_format=lambda x: f"{x:.3f}")]
    if "lovo" in rep:
        lines += ["", "Leave-one-voltage-out (fitted without V, evaluated at V; table LOVO: the "
                  "runtime's", "linear interpolation between the entries at V - 2 and V + 2 V):",
                  rep["lovo"][cols].to_string(index=False, formatters=fmt)]
    if rep.get("timing"):
        lines += ["", "time: " + "; ".join(f"{k} {v:.1f} s" for k, v in rep["timing"].items())]
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m mvp_gnc.calibration.report",
                                description="Print the T200 thrust-fit figures.")
    p.add_argument("data_dir", nargs="?", help="folder with T200_{10..20}V.csv")
    p.add_argument("--no-lovo", action="store_true", help="skip leave-one-voltage-out")
    a = p.parse_args(argv)
    print(format_report(t200_report(a.data_dir, lovo=not a.no_lovo, surface=not a.no_lovo)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
