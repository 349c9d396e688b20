"""The T200 figures of issue #7: ``python -m mvp_gnc.calibration.report [DATA_DIR]`` (or
``mvp-gnc fit-thrust --report DATA_DIR``).

For each T200 voltage (one CSV per voltage, ``T200_{10..20}V.csv``), beside each other:

* ``ours: per-voltage`` — our fit of that voltage's data alone, as the runtime ThrustCurve;
* ``ours: config table`` — the voltage-aware curve written into the config (the surface fitted to all
  voltages, emitted as a voltage table), as the runtime ThrustCurve after ``set_voltage(V)``;
* ``numpy.polyfit`` — unconstrained least squares of the same degree on the same branches and dead band;
* ``MVP polynomial`` — MVP's published T200 fit (no dead band, one polynomial).

Then leave-one-voltage-out: the surface fitted without voltage V, evaluated at V (12–18 V:
interpolation; 10 and 20 V: extrapolation). Figures as in :mod:`.metrics`.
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

from .. import ThrustCurve
from .fit import MVP_T200_POLYNOMIAL, fit_thrust, polynomial_force, table_voltages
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


def per_voltage_figures(table: pd.DataFrame, surface=None) -> pd.DataFrame:
    """The per-voltage rows (see the module docstring)."""
    rows = []
    spec = surface.spec() if surface is not None else None
    for v in sorted(set(table["voltage_V"])):
        t = table[table["voltage_V"] == v]
        u, f = t["command"].to_numpy(), t["force_N"].to_numpy()
        fit = fit_thrust(t)
        curve = fit.curve()
        r = curve_figures(curve.force, u, f, dead_band=curve.dead_band,
                          usable=runtime_usable(curve))
        deg = f"{fit.fit.forward.degree}/{fit.fit.reverse.degree}"
        rows.append(dict(voltage_V=v, model="ours: per-voltage", degree=deg, **r))
        if spec is not None:
            c = ThrustCurve(spec)
            c.set_voltage(v)
            r = curve_figures(c.force, u, f, dead_band=c.dead_band, usable=runtime_usable(c))
            rows.append(dict(voltage_V=v, model="ours: config table",
                             degree=f"{surface.fit.forward.degree}/{surface.fit.reverse.degree}", **r))
        db = curve.dead_band
        model, cf, cr = _polyfit_model(u, f, db, fit.fit.forward.degree, fit.fit.reverse.degree)
        r = curve_figures(model, u, f, dead_band=db)
        r["monotone"] = bool(_poly_monotone_reach(cf, db[1], 1.0) and
                             _poly_monotone_reach(cr, -1.0, db[0]))
        rows.append(dict(voltage_V=v, model="numpy.polyfit", degree=deg, **r))
        mvp = ThrustCurve(list(MVP_T200_POLYNOMIAL))
        r = curve_figures(lambda x: polynomial_force(MVP_T200_POLYNOMIAL, x), u, f,
                          dead_band=(0.0, 0.0), usable=runtime_usable(mvp))
        rows.append(dict(voltage_V=v, model="MVP polynomial", degree="5", **r))
    return figures_frame(rows)


def leave_one_voltage_out(table: pd.DataFrame) -> pd.DataFrame:
    """Surface fitted without each voltage in turn, evaluated there (with its dead band)."""
    volts = sorted(set(table["voltage_V"]))
    rows = []
    for v in volts:
        train = table[table["voltage_V"] != v]
        test = table[table["voltage_V"] == v]
        fit = fit_thrust(train)
        u, f = test["command"].to_numpy(), test["force_N"].to_numpy()
        kind = "extrapolation" if v < min(train["voltage_V"]) or v > max(train["voltage_V"]) \
            else "interpolation"
        r = curve_figures(lambda x: fit.force(x, v), u, f, dead_band=fit.dead_band(v))
        rows.append(dict(voltage_V=v, model=f"LOVO {kind}",
                         degree=f"{fit.fit.forward.degree}/{fit.fit.reverse.degree}", **r))
    return figures_frame(rows)


def t200_report(data_dir: Optional[Path] = None, lovo: bool = True) -> dict:
    """All the figures as DataFrames: ``per_voltage``, ``lovo``; plus the fitted ``surface``."""
    data_dir = Path(data_dir) if data_dir is not None else default_data_dir()
    table = read_thrust_data(t200_files(data_dir))
    surface = fit_thrust(table)
    out = {"table": table, "surface": surface, "per_voltage": per_voltage_figures(table, surface)}
    if lovo:
        out["lovo"] = leave_one_voltage_out(table)
    return out


def format_report(rep: dict) -> str:
    fmt = {c: (lambda x: f"{x:.2f}") for c in
           ("max_fwd_pct", "max_rev_pct", "max_rel_pct", "dead_band_err_us")}
    cols = ["voltage_V", "model", "degree", "max_fwd_pct", "max_rev_pct", "max_rel_pct",
            "dead_band_err_us", "monotone"]
    s = rep["surface"]
    lines = [
        "T200 thrust-curve figures (max errors in % of each branch's full thrust; relative error",
        "where |F| >= 10 % of full thrust; dead band vs the data's, µs; monotone over [-1, 1] and",
        "usable to the ends of the range by the runtime ThrustCurve)",
        f"surface: degree u {s.fit.forward.degree}/{s.fit.reverse.degree} (fwd/rev, by "
        f"{5}-fold CV), degree V {s.fit.forward.degree_voltage}, config table at "
        f"{table_voltages(s.voltages_V)} V",
        "",
        rep["per_voltage"][cols].to_string(index=False, formatters=fmt),
    ]
    if "lovo" in rep:
        lines += ["", "Leave-one-voltage-out (surface fitted without V, evaluated at V):",
                  rep["lovo"][cols].to_string(index=False, formatters=fmt)]
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m mvp_gnc.calibration.report",
                                description="Print the T200 thrust-fit figures.")
    p.add_argument("data_dir", nargs="?", help="folder with T200_{10..20}V.csv")
    p.add_argument("--no-lovo", action="store_true", help="skip leave-one-voltage-out")
    a = p.parse_args(argv)
    print(format_report(t200_report(a.data_dir, lovo=not a.no_lovo)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
