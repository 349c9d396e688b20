"""``mvp-gnc fit-thrust``: manufacturer bench data -> a monotone, voltage-aware thrust curve block."""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import re
import sys
from pathlib import Path
from typing import Optional

import numpy as np

from .fit import (MVP_T200_POLYNOMIAL, branch_degrees, fit_thrust, fit_thrust_table, with_current,
                  polynomial_force)
from .metrics import curve_figures, figures_frame, runtime_usable
from .readers import CommandMapping, read_thrust_data
from .yaml_io import update_vehicle_thruster, write_curve_yaml

#: Above this a supply voltage is a typo (AUV packs are 12-60 V).
MAX_SUPPLY_VOLTAGE_V = 100.0
#: Above this a bench force is a unit mistake (kgf read as gf, say): the largest AUV thrusters
#: give a few hundred N.
MAX_PLAUSIBLE_THRUST_N = 5000.0


#: The library's keyword names and the command-line flags that set them: messages from the
#: readers and the fit speak the former, the command line speaks the latter.
_FLAGS = {"voltage_V": "--voltage", "force_unit": "--force-unit", "command_unit": "--command-unit",
          "command_range": "--command-range", "neutral_us": "--neutral-us",
          "half_range_us": "--half-range-us", "command_column": "--columns",
          "force_column": "--columns", "voltage_column": "--columns"}

#: Worst error a thrust curve should keep, % of the branch's full thrust (what the fit aims under).
GOAL_PCT = 1.0


def _as_flags(message: str) -> str:
    """``message`` with the library's keyword names replaced by the command line's flags."""
    return re.sub(r"\b(" + "|".join(_FLAGS) + r")\b", lambda m: _FLAGS[m.group(1)], message)


def _pair(text: Optional[str], flag: str) -> Optional[tuple]:
    if text is None:
        return None
    try:
        lo, hi = (float(x) for x in text.split(","))
    except ValueError:
        raise ValueError(f"{flag} = {text}: expected LOW,HIGH (two numbers)") from None
    return lo, hi


def _columns(text: Optional[str]) -> dict:
    """``--columns COMMAND,FORCE[,VOLTAGE]`` (headers or 0-based indices) -> reader keywords."""
    if text is None:
        return {}
    parts = [p.strip() for p in text.split(",")]
    if len(parts) not in (2, 3) or not all(parts):
        raise ValueError(f"--columns = {text}: expected COMMAND,FORCE[,VOLTAGE] (headers or "
                         "0-based indices)")
    keys = ("command_column", "force_column", "voltage_column")
    return {k: int(p) if p.isdigit() else p for k, p in zip(keys, parts)}


def _fit_thrust(args: argparse.Namespace) -> int:
    try:
        return _fit_thrust_checked(args)
    except ValueError as err:  # the library's messages, in the command line's words
        print(f"error: {_as_flags(str(err))}", file=sys.stderr)
        return 1


def _fit_thrust_checked(args: argparse.Namespace) -> int:
    if args.report is not None:
        from .report import format_report, t200_report

        print(format_report(t200_report(Path(args.report), lovo=not args.no_lovo,
                                        surface=not args.no_lovo)))
        return 0
    if not args.data:
        print("error: DATA = (missing): expected one or more data files, a directory or a pattern "
              "(or --report DIR)", file=sys.stderr)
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
    command_range = _pair(args.command_range, "--command-range")
    if command_range is not None:
        mapping = CommandMapping.from_range(*command_range, unit=args.command_unit or "")
    else:
        mapping = CommandMapping(args.neutral_us, args.half_range_us)
    notes = []
    table = read_thrust_data(args.data, command_unit=args.command_unit, force_unit=args.force_unit,
                             mapping=mapping, command_range=command_range,
                             on_skip=lambda msg: notes.append(_as_flags(msg)),
                             **_columns(args.columns))
    for msg in notes:
        print(f"note: {msg}", file=sys.stderr)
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
    progress = not args.no_progress and not args.json
    # The curve block: for data at several voltages a voltage table with one entry per data voltage
    # (each that voltage's own fit); --voltage V: a plain curve at V (a data voltage: its own fit;
    # else the slice of the joint surface F(u, V)).
    if len(volts) > 1 and args.voltage is None:
        fit = fit_thrust_table(table, progress=progress, **fit_kw)
        spec = fit.spec(nominal)
        degrees = fit.degrees()
    else:
        with _spinner(progress, "fitting"):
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
    # The supply current against command (a power model), where the data have a current column.
    spec = with_current(spec, table)
    # The command's own unit, for the dead-band error: PWM µs, the --command-range unit, or u.
    if command_range is not None:
        unit, half = (mapping.unit or "cmd"), mapping.half_range_us
    elif table["pwm_us"].notna().any():
        unit, half = "us", args.half_range_us
    else:
        unit, half = "u", 1.0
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
                          half_range_us=half)
        rows.append(dict(voltage_V=v, model="fit", degree=deg, **r))
    df = figures_frame(rows).rename(columns={"dead_band_err_us": f"dead_band_err_{unit}"})
    curve = ThrustCurve(spec)  # at the nominal voltage again
    src = ", ".join(Path(s.split("[")[0]).name for s in fit.sources)
    if command_range is not None:
        how = (f"command ({unit}) -> u = (command - {mapping.neutral_us:g}) / "
               f"{mapping.half_range_us:g}")
    elif unit == "us":
        how = f"PWM -> u = (PWM - {args.neutral_us:g}) / {args.half_range_us:g}"
    else:
        how = "command: normalised u"
    comments = [f"Thrust curve fitted by mvp-gnc fit-thrust from {src}",
                f"{how}; force in N; monotone Bernstein fit, forward/reverse branches, dead band"]
    if args.vehicle is not None:
        update_vehicle_thruster(args.vehicle, args.thruster, spec, out=args.out)
        written = f"updated thruster {args.thruster!r} in {args.out or args.vehicle}"
    else:
        write_curve_yaml(args.out, spec, comments)
        written = f"wrote {args.out}"
    plotted = None
    if args.plot:
        from .plot import plot_fit

        compare = {}
        if args.compare_mvp:
            compare["MVP T200 polynomial"] = lambda u: polynomial_force(MVP_T200_POLYNOMIAL, u)
        plotted = plot_fit(fit, args.plot, compare=compare, command_unit=unit, mapping=mapping
                           if unit != "u" else None)
    worst = float(np.nanmax(df[["max_fwd_pct", "max_rev_pct"]].to_numpy()))
    monotone = bool(df["monotone"].all())
    ok = worst <= GOAL_PCT and monotone
    if args.json:
        print(json.dumps({"sources": list(fit.sources), "skipped": notes,
                          "rows": int(len(table)), "voltages_V": volts,
                          "force_range_N": [curve.min_force_N, curve.max_force_N],
                          "worst_error_pct": worst, "goal_pct": GOAL_PCT, "monotone": monotone,
                          "ok": ok, "command_unit": unit,
                          "figures": json.loads(df.to_json(orient="records")),
                          "written": args.out or args.vehicle,
                          "plot": None if plotted is None else str(plotted)}, indent=2))
        return 0
    print(_summary(fit.sources, len(table), volts, curve, worst, monotone, ok, len(notes)))
    print(f"  {written}" + (f"; plotted {plotted}" if plotted else ""))
    print("details (per voltage; errors in % of the branch's full thrust, dead band in "
          f"{'µs' if unit == 'us' else unit}):")
    print(df[["voltage_V", "degree", "max_fwd_pct", "max_rev_pct", "max_rel_pct",
              f"dead_band_err_{unit}", "monotone"]].to_string(index=False, float_format="%.2f"))
    return 0


def _summary(sources, rows: int, volts, curve, worst: float, monotone: bool, ok: bool,
             skipped: int) -> str:
    names = [Path(s.split("[")[0]).name for s in sources]
    files = names[0] if len(names) == 1 else f"{len(names)} files ({names[0]} .. {names[-1]})"
    at = (f", {volts[0]:g}..{volts[-1]:g} V" if len(volts) > 1 else
          f", {volts[0]:g} V" if volts else ", voltage not stated")
    lines = [f"thrust fit of {files}: {rows} rows{at}" +
             (f"; {skipped} file(s) left out (see note)" if skipped else "")]
    lines.append(f"  worst error {worst:.2f} % of full thrust (goal <= {GOAL_PCT:g} %), "
                 f"monotone {'yes' if monotone else 'NO'}; force range {curve.min_force_N:.1f} .. "
                 f"{curve.max_force_N:.1f} N" + (f" at {curve.voltage_V:g} V"
                                                 if curve.voltage_aware else ""))
    if ok:
        lines.append("  verdict: OK, the curve meets the goal")
    else:
        hint = ("try --max-pieces 4 or a fixed --degree, and look at the residuals (--plot) for "
                "outliers" if worst > GOAL_PCT else
                "the curve does not rise over the whole command range: check the data's sign "
                "(reverse thrust negative) and --command-range")
        lines.append(f"  verdict: OUTSIDE the goal: {hint}")
    return "\n".join(lines)


@contextlib.contextmanager
def _spinner(enabled: bool, what: str):
    """A tqdm progress line with elapsed time while a single fit runs (its length is unknown)."""
    if not enabled:
        yield
        return
    import threading

    from tqdm import tqdm

    done = threading.Event()
    bar = tqdm(desc=what, bar_format="{desc}: {elapsed} elapsed", file=sys.stderr)

    def tick() -> None:
        while not done.wait(1.0):
            bar.refresh()

    thread = threading.Thread(target=tick, daemon=True)
    thread.start()
    try:
        yield
    finally:
        done.set()
        thread.join()
        bar.close()


def register(subparsers: argparse._SubParsersAction) -> None:
    """Adds ``fit-thrust``, then ``calibrate-sensors``, ``calibration-mission`` and ``align-tracks``."""
    p = subparsers.add_parser(
        "fit-thrust", help="fit a thrust curve from bench data (CSV/xlsx) into the vehicle config",
        description="Fit a monotone thrust curve F(u) (N of the normalised command u in [-1, 1]) "
        "from manufacturer bench data, with a dead band, separate forward/reverse branches, a "
        "robust loss and the degree by cross-validation; data at several voltages give a "
        "voltage-aware curve (a voltage_table). Writes a thrust_curve block the vehicle YAML takes "
        "as is, or updates one thruster of a vehicle file in place. Prints the error figures.")
    p.add_argument("data", nargs="*",
                   help="CSV or xlsx files, a directory (its CSVs) or a quoted pattern "
                   "('DIR/T200_*.csv'); files of another thruster model or without a voltage among "
                   "ones with one are left out, with a note")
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
    p.add_argument("--command-unit",
                   help="us or normalized (default: from the header); with --command-range, the "
                   "label of the data's command unit (e.g. V)")
    p.add_argument("--command-range", metavar="LOW,HIGH",
                   help="the data's command range, mapped to u in [-1, 1] (another maker's "
                   "table, e.g. -5,5 for a command voltage of -5..+5 V)")
    p.add_argument("--columns", metavar="COMMAND,FORCE[,VOLTAGE]",
                   help="the columns to read, by header or 0-based index (needed for a table "
                   "without a header, e.g. 0,1)")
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
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.add_argument("--no-progress", action="store_true", help="no progress output")
    p.set_defaults(func=_fit_thrust)
    from . import sensor_cli, tracks
    sensor_cli.register(subparsers)
    tracks.register(subparsers)
