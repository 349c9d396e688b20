"""Readable summaries of a vehicle, and the ``mvp-gnc check`` command that prints them."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

import numpy as np

from ._core.core import ConfigError
from ._core.config import ThrusterKind, Vehicle, load_vehicle


def _vec(v: Any, digits: int = 3) -> str:
    a = np.asarray(v, dtype=float)
    a = np.where(np.abs(a) < 0.5 * 10.0**-digits, 0.0, a)  # no "-0.000" from rounding noise
    return "(" + ", ".join(f"{x:+.{digits}f}" for x in a) + ")"


def _num(x: float) -> str:
    return "inf" if np.isinf(x) else f"{x:g}"


def figure(value: float, unit: str = "", digits: int = 3) -> str:
    """``value`` rounded to ``digits`` significant digits, in plain notation, with its unit
    (``figure(5.949999999999999, "s")`` -> ``"5.95 s"``); ``nan`` -> ``"n/a"``.

    Parameters
    ----------
    value : float
        The figure.
    unit : str
        Its unit (``m``, ``s``, ``%``...), appended after a space; empty: none.
    digits : int
        Significant digits (default 3).

    Returns
    -------
    str
    """
    x = float(value)
    if math.isnan(x):
        return "n/a"
    if math.isinf(x):
        text = "inf" if x > 0 else "-inf"
    elif x == 0.0:
        text = "0"
    elif abs(x) < 1e-4:  # numerical noise or a tiny figure: no run of zeros
        text = f"{x:.{digits}g}"
    else:
        decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(x)))))
        text = f"{round(x, decimals):.{decimals}f}"
        if text.lstrip("-").strip("0.") == "":  # rounded to zero
            text = "0"
    if not unit:
        return text
    return f"{text} {unit}"


def verdict(ok: bool, good: str, bad: str, hint: str = "") -> str:
    """The one-line verdict of a summary: ``verdict: <good>``, or ``verdict: <BAD>: <hint>``."""
    if ok:
        return f"verdict: {good}"
    return f"verdict: {bad}" + (f" -> {hint}" if hint else "")


def vehicle_summary(vehicle: Vehicle) -> dict[str, Any]:
    """A JSON-ready summary: body, thrusters (body frame FRD about the CG), modes, warnings."""
    body = vehicle.body
    thrusters = []
    for t in vehicle.thrusters:
        curve = t.curve()
        entry: dict[str, Any] = {
            "name": t.name,
            "kind": str(t.kind).split(".")[-1],
            "position_m": [float(x) for x in t.pose.position_m],
            "direction": [float(x) for x in t.direction],
            "limits_N": list(t.limits_N),
            "effective_limits_N": list(t.effective_limits_N),
            "curve_force_range_N": [curve.min_force_N, curve.max_force_N],
            "curve_usable_command": [curve.min_usable_command, curve.max_usable_command],
            "dead_band": list(curve.dead_band),
            "voltage_aware": curve.voltage_aware,
        }
        if t.articulation is not None:
            a = t.articulation
            entry["articulation"] = {
                "axis_in_base_frame": [float(x) for x in a.axis],
                "axis_in_body_frame": [float(x) for x in t.pose.rotation @ np.asarray(a.axis)],
                "angle_limits_rad": list(a.angle_limits_rad),
                "speed_rad_s": a.speed_rad_s,
                "reversible": a.reversible,
            }
        thrusters.append(entry)
    return {
        "name": vehicle.name,
        "description": vehicle.description,
        "body": {
            "mass_kg": body.mass_kg,
            "weight_N": body.weight_N,
            "buoyancy_N": body.buoyancy_N,
            "buoyancy_margin_percent": 100.0 * (body.buoyancy_N - body.weight_N) / body.weight_N,
            "cb_m": [float(x) for x in body.cb_m],
            "inertia_diagonal_kg_m2": [float(x) for x in np.diag(body.inertia_kg_m2)],
        },
        "thrusters": thrusters,
        "num_allocation_columns": vehicle.num_allocation_columns,
        "sensors": [
            {"name": s.name, "type": str(s.type).split(".")[-1], "rate_Hz": s.rate_Hz,
             "position_m": [float(x) for x in s.mount.position_m]}
            for s in vehicle.sensors
        ],
        "control_modes": {
            m.name: {dof: {"p": g.p, "i": g.i, "d": g.d, "integral_limit": g.integral_limit,
                           "output_limit": g.output_limit} for dof, g in m.gains.items()}
            for m in vehicle.control_modes
        },
        "warnings": [str(w) for w in vehicle.warnings],
    }


def vehicle_headline(vehicle: Vehicle, path: str) -> str:
    """The first line ``mvp-gnc check`` prints: valid, what it holds, how many warnings."""
    n_art = sum(1 for t in vehicle.thrusters if t.kind == ThrusterKind.articulated)
    kinds = f"{len(vehicle.thrusters)} thrusters" + (f" ({n_art} articulated)" if n_art else "")
    n = len(vehicle.warnings)
    return (f"OK: {path} is a valid vehicle ({vehicle.name}: {kinds}, "
            f"{len(vehicle.control_modes)} control modes, {len(vehicle.sensors)} sensors)" +
            (f"; {n} warning(s), listed at the end" if n else "; no warnings"))


def _table(rows: list[list[str]], indent: str = "    ") -> list[str]:
    """Rows of cells as aligned text: each column as wide as its widest cell, two spaces apart."""
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return [indent + "  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]


def format_vehicle(vehicle: Vehicle) -> str:
    """The summary as text for a person."""
    s = vehicle_summary(vehicle)
    b = s["body"]
    lines = [f"vehicle {s['name']}" + (f": {s['description']}" if s["description"] else "")]
    lines.append(
        f"  body: mass {b['mass_kg']:.2f} kg, weight {b['weight_N']:.1f} N, buoyancy "
        f"{b['buoyancy_N']:.1f} N ({b['buoyancy_margin_percent']:+.2f} % of weight), "
        f"CB {_vec(b['cb_m'])} m from the CG"
    )
    lines.append(f"  inertia (diagonal) {_vec(b['inertia_diagonal_kg_m2'], 4)} kg m^2")
    n_art = sum(1 for t in vehicle.thrusters if t.kind == ThrusterKind.articulated)
    lines.append(
        f"  thrusters: {len(vehicle.thrusters)} ({len(vehicle.thrusters) - n_art} fixed, {n_art} "
        f"articulated; {s['num_allocation_columns']} allocation columns), poses in the body frame "
        "(FRD, origin at the CG)"
    )
    rows = [["name", "kind", "position_m", "direction", "limits_N", "curve range N (at u)",
             "effective N"]]
    extra: dict[int, list[str]] = {}
    for t in s["thrusters"]:
        lo, hi = t["curve_force_range_N"]
        ulo, uhi = t["curve_usable_command"]
        rows.append([t["name"], t["kind"], _vec(t["position_m"]), _vec(t["direction"]),
                     f"{_num(t['limits_N'][0])} .. {_num(t['limits_N'][1])}",
                     f"{lo:.2f} ({ulo:+.3f}) .. {hi:.2f} ({uhi:+.3f})",
                     f"{t['effective_limits_N'][0]:.2f} .. {t['effective_limits_N'][1]:.2f}"])
        notes = []
        if t["dead_band"] != [0.0, 0.0]:
            notes.append(f"      dead band: commands {t['dead_band'][0]:+.4f} .. {t['dead_band'][1]:+.4f}")
        if "articulation" in t:
            a = t["articulation"]
            notes.append(
                f"      servo axis {_vec(a['axis_in_body_frame'])} (body), angles "
                f"{a['angle_limits_rad'][0]:+.3f} .. {a['angle_limits_rad'][1]:+.3f} rad, "
                f"{a['speed_rad_s']:g} rad/s, {'reversible' if a['reversible'] else 'forward thrust only'}"
            )
        extra[len(rows) - 1] = notes
    for i, line in enumerate(_table(rows)):
        lines.append(line)
        lines.extend(extra.get(i, []))
    if s["sensors"]:
        lines.append("  sensors: " + ", ".join(
            f"{x['name']} ({x['type']}, {x['rate_Hz']:g} Hz at {_vec(x['position_m'])} m)"
            for x in s["sensors"]))
    for name, dofs in s["control_modes"].items():
        parts = []
        for dof, g in dofs.items():
            text = f"{dof} p={g['p']:g} i={g['i']:g} d={g['d']:g}"
            if np.isfinite(g["integral_limit"]):
                text += f" ilim={g['integral_limit']:g}"
            if np.isfinite(g["output_limit"]):
                text += f" olim={g['output_limit']:g}"
            parts.append(text)
        lines.append(f"  mode {name} {{{', '.join(dofs)}}}: " + "; ".join(parts))
    if s["warnings"]:
        lines.append(f"  warnings ({len(s['warnings'])}):")
        lines.extend(f"    {w}" for w in s["warnings"])
    return "\n".join(lines)


def _check(args: argparse.Namespace) -> int:
    try:
        vehicle = load_vehicle(args.vehicle)
    except ConfigError as err:
        issues = getattr(err, "issues", None) or [str(err)]
        print(f"{args.vehicle}: {len(issues)} error(s)", file=sys.stderr)
        for issue in issues:
            print(f"  {issue}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(vehicle_summary(vehicle), indent=2))
    else:
        print(vehicle_headline(vehicle, args.vehicle))
        print(format_vehicle(vehicle))
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """The ``mvp-gnc check`` subcommand."""
    p = sub.add_parser("check", help="validate a vehicle YAML and describe it",
                       description="Validate a vehicle file strictly and print a summary: "
                       "thrusters and their poses in the body frame (FRD about the CG), limits, "
                       "the force range each thrust curve can give, control modes and warnings. "
                       "Exits 1 listing every error when the file is invalid.")
    p.add_argument("vehicle", help="vehicle YAML file")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_check)
