"""Readable summaries of a vehicle (what ``mvp-gnc check`` prints)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._core import ThrusterKind, Vehicle


def _vec(v: Any, digits: int = 3) -> str:
    a = np.asarray(v, dtype=float)
    a = np.where(np.abs(a) < 0.5 * 10.0**-digits, 0.0, a)  # no "-0.000" from rounding noise
    return "(" + ", ".join(f"{x:+.{digits}f}" for x in a) + ")"


def _num(x: float) -> str:
    return "inf" if np.isinf(x) else f"{x:g}"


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
    w = max([14] + [len(t["name"]) + 2 for t in s["thrusters"]])
    header = (f"    {'name':<{w}}{'kind':<12}{'position_m':<27}{'direction':<27}"
              f"{'limits_N':<16}{'curve range N (at u)':<34}{'effective N'}")
    lines.append(header)
    for t in s["thrusters"]:
        lo, hi = t["curve_force_range_N"]
        ulo, uhi = t["curve_usable_command"]
        curve = f"{lo:.2f} ({ulo:+.3f}) .. {hi:.2f} ({uhi:+.3f})"
        lim = f"{_num(t['limits_N'][0])} .. {_num(t['limits_N'][1])}"
        eff = f"{t['effective_limits_N'][0]:.2f} .. {t['effective_limits_N'][1]:.2f}"
        lines.append(f"    {t['name']:<{w}}{t['kind']:<12}{_vec(t['position_m']):<27}"
                     f"{_vec(t['direction']):<27}{lim:<16}{curve:<34}{eff}")
        if t["dead_band"] != [0.0, 0.0]:
            lines.append(f"      dead band: commands {t['dead_band'][0]:+.4f} .. {t['dead_band'][1]:+.4f}")
        if "articulation" in t:
            a = t["articulation"]
            lines.append(
                f"      servo axis {_vec(a['axis_in_body_frame'])} (body), angles "
                f"{a['angle_limits_rad'][0]:+.3f} .. {a['angle_limits_rad'][1]:+.3f} rad, "
                f"{a['speed_rad_s']:g} rad/s, {'reversible' if a['reversible'] else 'forward thrust only'}"
            )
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
