#!/usr/bin/env python3
"""Print where each thruster of an example vehicle config sits and which way it pushes.

Usage:
    python examples/tools/check_thruster_directions.py examples/alpha/vehicle.yaml [more.yaml ...]

Plain numpy + PyYAML; it does NOT use the mvp_gnc loader, so it is an independent check of the
numbers written in the examples.  For every thruster it prints, in the body frame (CG origin, FRD
axes: x forward, y starboard, z down):

  * the position r (m),
  * the unit direction d of positive thrust (the pose's +x axis),
  * the torque arm r x d (N*m per N of thrust), i.e. the roll / pitch / yaw moment per newton,

and for articulated thrusters the servo axis in the body frame and the thrust direction at a few
servo angles.  It also prints the 6 x (N + 2M) body-frame allocation matrix (paper Eq. 1 / Eq. 5)
with its rank, the hydrostatic margin, and flags keys that are not in the documented schema.

Conventions (DESIGN.md): rotation from roll/pitch/yaw is R = Rz(yaw) Ry(pitch) Rx(roll); a pose
given in a named frame F is converted with the frame's `body_in_frame` pose (t_bf, R_bf):
    p_body = R_bf^T (p_F - t_bf),   R_body = R_bf^T R_F.
"""
from __future__ import annotations

import sys

import numpy as np
import yaml

G = 9.81

# Documented schema keys (examples/README.md); used only to flag typos, the real loader is stricter.
SCHEMA = {
    "": {"name", "description", "frames", "body", "hydrodynamics", "thrusters", "sensors",
         "control_modes"},
    "frame": {"body_in_frame", "frame_in_body"},
    "pose6": {"position_m", "rpy_rad", "quaternion_wxyz"},
    "pose": {"frame", "position_m", "rpy_rad", "quaternion_wxyz"},
    "body": {"mass_kg", "inertia_kg_m2", "cb_m", "volume_m3", "buoyancy_N", "water_density_kg_m3",
             "hull"},
    "hull": {"shape", "length_m", "diameter_m", "width_m", "height_m"},
    "hydrodynamics": {"added_mass", "linear_damping", "quadratic_damping"},
    "thruster": {"name", "kind", "pose", "thrust_curve", "limits_N", "slew_N_per_s",
                 "articulation"},
    "thrust_curve": {"coefficients", "command_range", "dead_band"},
    "limits": {"min", "max"},
    "articulation": {"axis", "angle_limits_rad", "speed_rad_s", "reversible"},
    "sensor": {"name", "type", "mount", "rate_Hz"},
    "gains": {"p", "i", "d", "integral_limit", "output_limit"},
}
DOFS = ["x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r"]
ALIASES = {"surge": "u", "sway": "v", "heave": "w", "depth": "z", "heading": "yaw"}
SENSOR_TYPES = {"imu", "dvl", "depth", "gps", "ahrs", "usbl"}

problems: list[str] = []


def check_keys(d, kind, path):
    if not isinstance(d, dict):
        problems.append(f"{path} = {d!r}: expected a mapping")
        return
    for k in d:
        if k not in SCHEMA[kind]:
            problems.append(f"{path}.{k}: unknown key (schema '{kind}' allows {sorted(SCHEMA[kind])})")


def rot_rpy(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def rot_quat(wxyz):
    w, x, y, z = np.asarray(wxyz, float) / np.linalg.norm(wxyz)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rot_axis(axis, angle):
    a = np.asarray(axis, float)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def pose_to_tr(p, path):
    t = np.asarray(p.get("position_m", [0.0, 0.0, 0.0]), float)
    if "rpy_rad" in p and "quaternion_wxyz" in p:
        problems.append(f"{path}: give rpy_rad OR quaternion_wxyz, not both")
    if "quaternion_wxyz" in p:
        r = rot_quat(p["quaternion_wxyz"])
    else:
        r = rot_rpy(p.get("rpy_rad", [0.0, 0.0, 0.0]))
    return t, r


def load_frames(cfg):
    frames = {"body": (np.zeros(3), np.eye(3))}
    for name, f in (cfg.get("frames") or {}).items():
        check_keys(f, "frame", f"frames.{name}")
        if "body_in_frame" in f:
            check_keys(f["body_in_frame"], "pose6", f"frames.{name}.body_in_frame")
            frames[name] = pose_to_tr(f["body_in_frame"], f"frames.{name}.body_in_frame")
        elif "frame_in_body" in f:
            check_keys(f["frame_in_body"], "pose6", f"frames.{name}.frame_in_body")
            t_fb, r_fb = pose_to_tr(f["frame_in_body"], f"frames.{name}.frame_in_body")
            frames[name] = (-r_fb.T @ t_fb, r_fb.T)   # invert: body pose in the frame
        else:
            problems.append(f"frames.{name}: needs body_in_frame or frame_in_body")
    return frames


def to_body(pose, frames, path):
    check_keys(pose, "pose", path)
    fname = pose.get("frame", "body")
    if fname not in frames:
        problems.append(f"{path}.frame = {fname}: not a defined frame ({sorted(frames)})")
        fname = "body"
    t_bf, r_bf = frames[fname]
    p_f, r_f = pose_to_tr(pose, path)
    return r_bf.T @ (p_f - t_bf), r_bf.T @ r_f, fname


def axis_name(v):
    names = ["+x fwd", "+y stbd", "+z down", "-x aft", "-y port", "-z up"]
    i = int(np.argmax(np.abs(v)))
    if abs(abs(v[i]) - 1.0) < 1e-9:
        return names[i + (3 if v[i] < 0 else 0)]
    return "oblique"


def fmt(v, w=8, p=4):
    return "[" + ", ".join(f"{x:{w}.{p}f}" for x in np.where(np.abs(v) < 5e-13, 0.0, v)) + "]"


def curve_range(th):
    tc = th.get("thrust_curve", {})
    c = tc.get("coefficients", [])
    lo, hi = tc.get("command_range", [-1.0, 1.0])
    u = np.linspace(lo, hi, 40001)
    f = np.polynomial.polynomial.polyval(u, c)
    return f.min(), u[f.argmin()], f.max(), u[f.argmax()]


def check(path):
    problems.clear()
    cfg = yaml.safe_load(open(path))
    check_keys(cfg, "", "(top)")
    print(f"=== {path}: vehicle '{cfg.get('name')}'")
    frames = load_frames(cfg)

    body = cfg.get("body", {})
    check_keys(body, "body", "body")
    if "hull" in body:
        check_keys(body["hull"], "hull", "body.hull")
    m = body.get("mass_kg", float("nan"))
    rho = body.get("water_density_kg_m3", 1025.0)
    if ("volume_m3" in body) == ("buoyancy_N" in body):
        problems.append("body: give exactly one of volume_m3 / buoyancy_N")
    b = body["buoyancy_N"] if "buoyancy_N" in body else rho * body.get("volume_m3", 0.0) * G
    w = m * G
    cb = np.asarray(body.get("cb_m", [0, 0, 0]), float)
    print(f"  mass {m} kg, W = {w:.2f} N, B = {b:.2f} N, B - W = {b - w:+.2f} N "
          f"({100 * (b - w) / w:+.2f} % of W), CB rel. CG = {cb.tolist()} m "
          f"(BG = {-cb[2]:.3f} m above CG)")
    check_keys(cfg.get("hydrodynamics", {}), "hydrodynamics", "hydrodynamics")

    cols, names = [], []
    print("  thrusters (body frame FRD, origin CG):")
    for i, th in enumerate(cfg.get("thrusters", [])):
        tp = f"thrusters[{i}]"
        check_keys(th, "thruster", tp)
        check_keys(th.get("thrust_curve", {}), "thrust_curve", tp + ".thrust_curve")
        check_keys(th.get("limits_N", {}), "limits", tp + ".limits_N")
        r, rb, fname = to_body(th["pose"], frames, tp + ".pose")
        d = rb[:, 0]
        arm = np.cross(r, d)
        fmin, umin, fmax, umax = curve_range(th)
        lim = th.get("limits_N", {})
        print(f"  - {th['name']:<18} {th.get('kind'):<11} (pose frame: {fname})")
        print(f"      position r   = {fmt(r)} m")
        print(f"      direction d  = {fmt(d)}  ({axis_name(d)})")
        print(f"      torque r x d = {fmt(arm)} N*m/N  (roll, pitch, yaw)")
        print(f"      limits {lim.get('min')} .. {lim.get('max')} N; curve reaches "
              f"{fmin:.2f} N (u={umin:+.3f}) .. {fmax:.2f} N (u={umax:+.3f})")
        if lim.get("max", 0) > fmax + 1e-9 or lim.get("min", 0) < fmin - 1e-9:
            print("      NOTE: a force limit lies beyond what the thrust curve can give "
                  "(the loader warns about this)")
        if th.get("kind") == "articulated":
            art = th.get("articulation", {})
            check_keys(art, "articulation", tp + ".articulation")
            a = np.asarray(art.get("axis", [0, 0, 1]), float)
            if abs(np.linalg.norm(a) - 1) > 1e-9 or abs(a[0]) > 1e-9:
                problems.append(f"{tp}.articulation.axis = {a.tolist()}: must be unit and "
                                "perpendicular to the thruster's +x")
            a_b = rb @ a
            tang = rb @ np.cross(a, [1.0, 0.0, 0.0])   # direction the thrust swings for +angle
            lims = art.get("angle_limits_rad", {})
            print(f"      servo axis (body) = {fmt(a_b)} ({axis_name(a_b)}); +angle swings "
                  f"thrust toward {fmt(tang)} ({axis_name(tang)})")
            for ang in sorted({lims.get("min", 0.0), -np.pi / 2, 0.0, np.pi / 2,
                               lims.get("max", 0.0)}):
                da = rb @ rot_axis(a, ang)[:, 0]
                print(f"        angle {ang:+.4f} rad: d = {fmt(da)}, r x d = {fmt(np.cross(r, da))}")
            cols += [np.r_[d, arm], np.r_[tang, np.cross(r, tang)]]
            names += [th["name"] + ".X", th["name"] + ".Y"]
        else:
            cols.append(np.r_[d, arm])
            names.append(th["name"])
    if cols:
        B = np.array(cols).T
        print("  body-frame allocation matrix at angle 0 (rows X Y Z K M N; columns: "
              + ", ".join(names) + ")")
        for lab, row in zip(["X", "Y", "Z", "K", "M", "N"], B):
            print(f"     {lab} " + " ".join(f"{x:8.4f}" for x in np.where(np.abs(row) < 5e-13, 0, row)))
        print(f"  rank = {np.linalg.matrix_rank(B, tol=1e-9)} of 6")

    print("  sensors:")
    for i, s in enumerate(cfg.get("sensors", [])):
        sp = f"sensors[{i}]"
        check_keys(s, "sensor", sp)
        if s.get("type") not in SENSOR_TYPES:
            problems.append(f"{sp}.type = {s.get('type')}: expected one of {sorted(SENSOR_TYPES)}")
        r, rb, fname = to_body(s["mount"], frames, sp + ".mount")
        print(f"  - {s['name']:<10} {s['type']:<6} r = {fmt(r)} m, sensor x = {axis_name(rb[:, 0])}, "
              f"z = {axis_name(rb[:, 2])}, {s.get('rate_Hz')} Hz (mount frame: {fname})")

    for mode, gains in (cfg.get("control_modes") or {}).items():
        for dof, g in gains.items():
            if ALIASES.get(dof, dof) not in DOFS:
                problems.append(f"control_modes.{mode}.{dof}: not a DOF name")
            check_keys(g, "gains", f"control_modes.{mode}.{dof}")
        print(f"  control mode {mode}: {', '.join(gains)}")

    if problems:
        print("  PROBLEMS:")
        for p in problems:
            print("   ", p)
    else:
        print("  schema keys: ok")
    return not problems


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    ok = all([check(p) for p in sys.argv[1:]])
    sys.exit(0 if ok else 1)
