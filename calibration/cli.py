"""``mvp-gnc fit-thrust``: manufacturer bench data -> a monotone, voltage-aware thrust curve block."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from .fit import (MVP_T200_POLYNOMIAL, branch_degrees, fit_thrust, fit_thrust_table,
                  polynomial_force)
from .metrics import curve_figures, figures_frame, runtime_usable
from .readers import CommandMapping, read_thrust_data
from .yaml_io import update_vehicle_thruster, write_curve_yaml

#: Above this a supply voltage is a typo (AUV packs are 12-60 V).
MAX_SUPPLY_VOLTAGE_V = 100.0
#: Above this a bench force is a unit mistake (kgf read as gf, say): the largest AUV thrusters
#: give a few hundred N.
MAX_PLAUSIBLE_THRUST_N = 5000.0


def _fit_thrust(args: argparse.Namespace) -> int:
    if args.report is not None:
        from .report import format_report, t200_report

        print(format_report(t200_report(Path(args.report), lovo=not args.no_lovo,
                                        surface=not args.no_lovo)))
        return 0
    if not args.data:
        print("error: DATA = (missing): expected one or more data files (or --report DIR)",
              file=sys.stderr)
        return 2
    if args.vehicle is None and args.out is None:
        print("error: --out = (missing): expected --out curve.yaml, or --vehicle V.yaml "
              "--thruster NAME", file=sys.stderr)
        return 2
    if (args.vehicle is None) != (args.thruster is None):
        print("error: --vehicle/--thruster: expected both or neither", file=sys.stderr)
        return 2
    for flag, v in (("--voltage", args.voltage), ("--nominal-voltage", args.nominal_voltage)):
        if v is not None and not (math.isfinite(v) and 0.0 < v <= MAX_SUPPLY_VOLTAGE_V):
            print(f"error: {flag} = {v:g}: expected a supply voltage in (0, "
                  f"{MAX_SUPPLY_VOLTAGE_V:g}] V", file=sys.stderr)
            return 2
    if args.vehicle is not None:
        from .. import load_vehicle

        load_vehicle(args.vehicle)  # a broken file fails here, as a ConfigError, before any fit
    mapping = CommandMapping(args.neutral_us, args.half_range_us)
    table = read_thrust_data(args.data, command_unit=args.command_unit,
                             force_unit=args.force_unit, mapping=mapping)
    peak = float(table["force_N"].abs().max()) if len(table) else 0.0
    if peak > MAX_PLAUSIBLE_THRUST_N:
        print(f"warning: force_N = {peak:.0f} N at most: beyond any AUV thruster "
              f"(<= {MAX_PLAUSIBLE_THRUST_N:g} N); check the force unit (--force-unit)",
              file=sys.stderr)
    has_v = bool(table["voltage_V"].notna().any())
    volts = sorted(set(table["voltage_V"].dropna().tolist()))
    fit_kw = dict(degree=args.degree, loss=args.loss, objective=args.objective,
                  max_pieces=args.max_pieces)
    nominal = math.nan if args.nominal_voltage is None else args.nominal_voltage
    # The curve block: for data at several voltages a voltage table with one entry per data voltage
    # (each that voltage's own fit); --voltage V: a plain curve at V (a data voltage: its own fit;
    # else the slice of the joint surface F(u, V)).
    if len(volts) > 1 and args.voltage is None:
        fit = fit_thrust_table(table, **fit_kw)
        spec = fit.spec(nominal)
        degrees = fit.degrees()
    else:
        if len(volts) > 1 and any(math.isclose(args.voltage, v) for v in volts):
            fit = fit_thrust(table, voltage_V=args.voltage, **fit_kw)
        else:
            fit = fit_thrust(table, voltage_V=None if has_v else args.voltage,
                             degree_voltage=args.degree_voltage, **fit_kw)
        if fit.voltage_aware:
            spec = fit.spec([args.voltage])
        else:
            spec = fit.spec([])
            if args.voltage is not None:
                spec.shapes[0].voltage_V = float(args.voltage)
        degrees = [f"{branch_degrees(fit.fit.forward)}/{branch_degrees(fit.fit.reverse)}"] * \
            max(1, len(volts))
    # Error figures, per data voltage, of the curve as the runtime will use it.
    from .. import ThrustCurve

    curve = ThrustCurve(spec)
    rows = []
    for v, deg in zip(volts or [math.nan], degrees):
        t = table if math.isnan(v) else table[table["voltage_V"] == v]
        if curve.voltage_aware:
            curve.set_voltage(v)
        elif not math.isnan(v) and args.voltage is not None and not math.isclose(v, args.voltage):
            continue
        r = curve_figures(curve.force, t["command"].to_numpy(), t["force_N"].to_numpy(),
                          dead_band=curve.dead_band, usable=runtime_usable(curve),
                          half_range_us=args.half_range_us)
        rows.append(dict(voltage_V=v, model="fit", degree=deg, **r))
    df = figures_frame(rows)
    print(df[["voltage_V", "degree", "max_fwd_pct", "max_rev_pct", "max_rel_pct",
              "dead_band_err_us", "monotone"]].to_string(index=False, float_format="%.2f"))
    curve = ThrustCurve(spec)  # at the nominal voltage again
    print(f"force range {curve.min_force_N:.2f} .. {curve.max_force_N:.2f} N"
          + (f" at {curve.voltage_V:g} V" if curve.voltage_aware else ""))
    src = ", ".join(Path(s.split("[")[0]).name for s in fit.sources)
    comments = [f"Thrust curve fitted by mvp-gnc fit-thrust from {src}",
                f"PWM -> u = (PWM - {args.neutral_us:g}) / {args.half_range_us:g}; force in N;"
                " monotone Bernstein fit, forward/reverse branches, dead band"]
    if args.vehicle is not None:
        update_vehicle_thruster(args.vehicle, args.thruster, spec, out=args.out)
        print(f"updated thruster {args.thruster!r} in {args.out or args.vehicle}")
    else:
        write_curve_yaml(args.out, spec, comments)
        print(f"wrote {args.out}")
    if args.plot:
        from .plot import plot_fit

        compare = {}
        if args.compare_mvp:
            compare["MVP T200 polynomial"] = lambda u: polynomial_force(MVP_T200_POLYNOMIAL, u)
        plot_fit(fit, args.plot, compare=compare)
        print(f"plotted {args.plot}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Adds the ``fit-thrust`` subcommand."""
    p = subparsers.add_parser(
        "fit-thrust", help="fit a thrust curve from bench data (CSV/xlsx) into the vehicle config",
        description="Fit a monotone thrust curve F(u) (N of the normalised command u in [-1, 1]) "
        "from manufacturer bench data, with a dead band, separate forward/reverse branches, a "
        "robust loss and the degree by cross-validation; data at several voltages give a "
        "voltage-aware curve (a voltage_table). Writes a thrust_curve block the vehicle YAML takes "
        "as is, or updates one thruster of a vehicle file in place. Prints the error figures.")
    p.add_argument("data", nargs="*", help="CSV or xlsx files (a directory: its CSVs)")
    p.add_argument("--out", help="write the thrust_curve block here (YAML)")
    p.add_argument("--vehicle", help="vehicle YAML whose thruster to update in place")
    p.add_argument("--thruster", help="name of the thruster to update (with --vehicle)")
    p.add_argument("--voltage", type=float,
                   help="V: write a plain curve at this voltage (the surface's slice), or state the "
                   "voltage of data that have none")
    p.add_argument("--nominal-voltage", type=float, help="V used until the battery reports one")
    p.add_argument("--plot", help="save a plot of data, fit and residuals (PNG)")
    p.add_argument("--compare-mvp", action="store_true",
                   help="draw MVP's published T200 polynomial on the plot")
    p.add_argument("--neutral-us", type=float, default=1500.0, help="PWM neutral, µs (1500)")
    p.add_argument("--half-range-us", type=float, default=400.0,
                   help="PWM half-range, µs: u = (PWM - neutral) / half-range (400)")
    p.add_argument("--command-unit", help="us or normalized (default: from the header)")
    p.add_argument("--force-unit", help="N, kgf, gf or lbf (default: from the header)")
    p.add_argument("--degree", type=int, help="Bernstein degree per branch (default: by CV)")
    p.add_argument("--max-pieces", type=int, default=3,
                   help="most polynomial pieces per branch of a single-voltage fit (1: one "
                        "polynomial; pieces are added only where one misses 0.8 %% of full thrust)")
    p.add_argument("--degree-voltage", type=int,
                   help="with --voltage between data voltages: degree of the surface in V (default 2)")
    p.add_argument("--loss", default="huber", choices=["none", "huber", "cauchy", "soft_l1"],
                   help="robust loss (huber)")
    p.add_argument("--objective", default="minimax", choices=["minimax", "least_squares"],
                   help="final fit: worst error within tolerance bands (minimax) or least squares")
    p.add_argument("--report", metavar="DATA_DIR",
                   help="print the T200 figures for the T200_*V.csv in DATA_DIR and exit")
    p.add_argument("--no-lovo", action="store_true", help="with --report: skip leave-one-out")
    p.set_defaults(func=_fit_thrust)
