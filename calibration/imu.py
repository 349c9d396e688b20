"""The IMU's calibration from raw streams: gyro and accelerometer biases from static segments, the
IMU's mount rotation relative to the body (through the attitude source), and the pressure sensor's
zero from a segment floating at rest at the surface (a known draft).

>>> from mvp_gnc.analysis import logs
>>> from mvp_gnc import calibration as cal, load_vehicle
>>> streams = logs.read_sensor_streams("run/")                                    # doctest: +SKIP
>>> imu = cal.calibrate_imu(streams, load_vehicle("vehicle.yaml"))                 # doctest: +SKIP
>>> imu["gyro_bias_rad_s"], imu["gyro_bias_std_rad_s"]                             # doctest: +SKIP

What each part sees (docs/sensor_calibration.md, "The IMU"):

- **Static segments** (``static_segments``): windows of 1 s whose gyro and accelerometer spread is
  the sensor's white noise (the IMU's noise figures, 3σ) and whose attitude (the AHRS) changes by
  less than 0.1°, joined into runs of at least ``min_static_s``.
- **Gyro bias** b_g (sensor frame): the segment's mean rate minus the body's own rotation over it
  (the AHRS attitude's linear trend, through the mount) minus the Earth's rate Ω_ie (7.29e-5
  rad/s, (Ω cos φ, 0, −Ω sin φ) in NED at the datum's latitude φ) rotated into the sensor:
  ``earth_rate=False`` for a log of this project's simulator, which neglects the Earth's rotation.
  σ: the white noise over the segment, the trend's, and the in-run (Gauss–Markov) bias's
  stationary σ: the estimate is the bias at the segment, the turn-on bias plus the in-run part.
- **Accelerometer bias** b_a: f_m − b_a = −(R R_m)ᵀ g_n at rest, with the tilt from the AHRS
  (an attitude source independent of this accelerometer) and the mount from the gyro fit below:
  the component along gravity is the accelerometer's alone (its σ the white noise and the in-run
  bias), the horizontal ones carry g times the attitude source's tilt error (its white noise over
  the segment here; its constant tilt errors, if any, go into them undetected) and the mount's σ.
  With the tilt from the accelerometer itself (an AHRS built on it) only the component along
  gravity is observable: the horizontal ones are the tilt. One static attitude cannot tell a
  horizontal bias from a mount tilt; the gyro fit in motion tells the mount.
- **Mount rotation** R_m = R_file R_e (R_e on SO(3), roll, pitch, yaw about the IMU's axes): the
  gyro's rotation over disjoint windows of ``window_s`` (its samples composed, the bias removed)
  against the body's rotation over the same window from the attitude source, R_eᵀ R_fileᵀ φ_body
  = φ_gyro − b T, Gauss–Newton on the rotation vector, jointly with a constant gyro bias; each
  window whitened by the attitude's noise (its Euler angles through the rate matrix) and the
  gyro's. Yaw rates observe the mount's roll and pitch, pitch and roll rates its yaw; its yaw is
  relative to the attitude source's heading, as the DVL's.
- **Depth zero** b: over the first static segment (the calibration run starts floating at rest,
  thrusters off), the pressure sensor's mean reading minus the port's depth at hydrostatic
  equilibrium: the hull's submerged fraction s = W / B₀ (simulation/simulator.hpp's model:
  cylinder or box), its centre of buoyancy at z_b, the port at z_b − (R r_b)_z + (R r_p)_z with
  the attitude from the AHRS; or ``surface_draft_m`` (the port's depth when floating, measured on
  the hull) with its σ. σ: the draft's and the reading's noise over the segment.

Frames: NED world, FRD body, the IMU's readings in its own frame; SI units (rad, rad/s, m/s², m).
"""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

from ..analysis.logs import rotation_from_rpy

#: Standard gravity (core/types.hpp kGravity), the Earth's rotation rate (WGS84), rad/s.
GRAVITY_M_S2 = 9.80665
EARTH_RATE_RAD_S = 7.292115e-5
#: Static detection: the window, the noise multiple and the attitude change allowed per window.
STATIC_WINDOW_S = 1.0
STATIC_NOISE_FACTOR = 3.0
STATIC_ATTITUDE_RAD = math.radians(0.5)
STATIC_SPEED_M_S = 0.03
#: The draft's 1σ when it comes from the vehicle model's hydrostatics (hull, volume, mass: the
#: model's own accuracy, assumed) and the default σ of a measured one, m.
MODEL_DRAFT_STD_M = 0.01
MEASURED_DRAFT_STD_M = 0.005


def _sensor(vehicle: Any, kind: str) -> Any:
    for s in vehicle.sensors:
        if str(s.type).split(".")[-1] == kind:
            return s
    return None


def _skew(v: np.ndarray) -> np.ndarray:
    """(n, 3) -> (n, 3, 3) [v]× (v × u = [v]× u)."""
    v = np.atleast_2d(v)
    s = np.zeros((len(v), 3, 3))
    s[:, 0, 1], s[:, 0, 2] = -v[:, 2], v[:, 1]
    s[:, 1, 0], s[:, 1, 2] = v[:, 2], -v[:, 0]
    s[:, 2, 0], s[:, 2, 1] = -v[:, 1], v[:, 0]
    return s


def _exp(phi: np.ndarray) -> np.ndarray:
    """Rodrigues: (n, 3) rotation vectors -> (n, 3, 3)."""
    phi = np.atleast_2d(phi)
    a = np.linalg.norm(phi, axis=1)
    k = _skew(phi)
    small = a < 1e-9
    s = np.where(small, 1.0, np.sin(a) / np.where(small, 1.0, a))
    c = np.where(small, 0.5, (1 - np.cos(a)) / np.where(small, 1.0, a * a))
    return np.eye(3)[None] + s[:, None, None] * k + c[:, None, None] * (k @ k)


def _log(r: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotations -> (n, 3) rotation vectors (angles below π)."""
    r = np.asarray(r).reshape(-1, 3, 3)
    c = np.clip((np.trace(r, axis1=1, axis2=2) - 1) / 2, -1.0, 1.0)
    a = np.arccos(c)
    v = np.column_stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]])
    small = a < 1e-7
    f = np.where(small, 0.5, a / (2 * np.sin(np.where(small, 1.0, a))))
    return f[:, None] * v


def _compose(r: np.ndarray) -> np.ndarray:
    """The product r[0] @ r[1] @ ... of (n, 3, 3), by pairwise (batched) reduction."""
    while len(r) > 1:
        if len(r) % 2:
            r = np.concatenate([r, np.eye(3)[None]])
        r = r[0::2] @ r[1::2]
    return r[0]


def _euler_rate_matrix(rpy: np.ndarray) -> np.ndarray:
    """(n, 3) ZYX angles -> (n, 3, 3) E with ω_body = E (φ̇, θ̇, ψ̇)."""
    rpy = np.atleast_2d(rpy)
    sf, cf = np.sin(rpy[:, 0]), np.cos(rpy[:, 0])
    st, ct = np.sin(rpy[:, 1]), np.cos(rpy[:, 1])
    e = np.zeros((len(rpy), 3, 3))
    e[:, 0, 0], e[:, 0, 2] = 1.0, -st
    e[:, 1, 1], e[:, 1, 2] = cf, sf * ct
    e[:, 2, 1], e[:, 2, 2] = -sf, cf * ct
    return e


def _spec(s_imu: Any) -> Any:
    from .. import _core

    return _core.simulation.imu_settings(s_imu)


def static_segments(imu: dict, t_att: np.ndarray, rpy_att: np.ndarray, spec: Any, min_static_s: float = 30.0,
                    window_s: float = STATIC_WINDOW_S, dvl: Optional[dict] = None) -> list:
    """``[(t_start, t_end), ...]`` (s) where the vehicle is at rest: consecutive windows of
    ``window_s`` whose per-axis gyro and accelerometer standard deviations are within
    STATIC_NOISE_FACTOR of the sensor's white noise (σ = N √rate from the IMU's noise densities)
    and whose mean specific force is g within 0.05 m/s², joined into runs of at least
    ``min_static_s`` over which the attitude's window means (the AHRS) drift by less than
    STATIC_ATTITUDE_RAD per 30 s (a slow drift is removed as the trend's rate later). An IMU
    cannot tell rest from a steady straight leg: with a ``dvl`` stream, a window with valid pings
    must also have its mean speed below STATIC_SPEED_M_S (a window without is judged by the IMU)."""
    t = np.asarray(imu["time_s"], dtype=float)
    if len(t) < 3:
        return []
    rate = 1.0 / float(np.median(np.diff(t)))
    sg = max(float(spec.gyro_noise_rad_s_sqrtHz) * math.sqrt(rate), 1e-5)
    sa = max(float(spec.accel_noise_m_s2_sqrtHz) * math.sqrt(rate), 1e-4)
    edges = np.arange(t[0], t[-1] + 1e-9, window_s)
    t_dvl = v_dvl = None
    if dvl is not None and len(dvl["time_s"]):
        valid = np.asarray(dvl["valid"], dtype=bool)
        t_dvl, v_dvl = np.asarray(dvl["time_s"], dtype=float)[valid], np.asarray(dvl["velocity"], dtype=float)[valid]
    idx = np.searchsorted(t, edges)
    ok = []
    unwrapped = np.column_stack([np.unwrap(rpy_att[:, j]) for j in range(3)])
    for k in range(len(edges) - 1):
        a, b = idx[k], idx[k + 1]
        if b - a < 5:
            ok.append(False)
            continue
        g = np.asarray(imu["gyro"][a:b])
        f = np.asarray(imu["accel"][a:b])
        quiet = (np.all(g.std(axis=0) < STATIC_NOISE_FACTOR * sg) and np.all(f.std(axis=0) < STATIC_NOISE_FACTOR * sa)
                 and abs(np.linalg.norm(f.mean(axis=0)) - GRAVITY_M_S2) < 0.05)
        if quiet and v_dvl is not None:
            da, db = np.searchsorted(t_dvl, [edges[k], edges[k + 1]])
            if db > da:
                quiet = float(np.linalg.norm(v_dvl[da:db].mean(axis=0))) < STATIC_SPEED_M_S
        ok.append(bool(quiet))
    # A slow rotation hides in the gyro's noise over one window: the attitude's mean over each
    # window must stay within STATIC_ATTITUDE_RAD of the segment's first window (its noise over a
    # window's samples is well below it), else the segment is cut there.
    ia_all = np.searchsorted(t_att, edges)
    means = [unwrapped[ia_all[k]:max(ia_all[k + 1], ia_all[k] + 1)].mean(axis=0) if ia_all[k] < len(t_att) else None
             for k in range(len(edges) - 1)]
    out = []
    k = 0
    while k < len(ok):
        if not ok[k]:
            k += 1
            continue
        j = k
        while (j < len(ok) and ok[j] and means[j] is not None and means[k] is not None
               and np.all(np.abs(means[j] - means[k]) < STATIC_ATTITUDE_RAD * max(1.0, (j - k) / 30.0))):
            j += 1
        if edges[j] - edges[k] >= min_static_s:
            out.append((float(edges[k]), float(edges[j])))
        k = j
    return out


def _trend(t: np.ndarray, y: np.ndarray) -> tuple:
    """Least-squares slope of each column of y (n, m) against t, and its σ per unit noise σ."""
    tc = t - t.mean()
    sxx = float(np.sum(tc * tc))
    return (tc @ (y - y.mean(axis=0))) / sxx, 1.0 / math.sqrt(sxx)


def mount_from_rates(imu: dict, t_att: np.ndarray, rpy_att: np.ndarray, r_file: np.ndarray, spec: Any,
                     attitude_noise_rad: float, heading_noise_rad: float, window_s: float = 2.0,
                     gyro_bias_rad_s: Optional[np.ndarray] = None, min_rotation_rad: float = 0.02,
                     iterations: int = 4) -> dict:
    """The IMU's mount rotation error R_e (the true mount is R_file R_e) and a constant gyro bias b
    from the gyro's rotation over disjoint windows against the body's (from the attitude source):
    log(Π exp((ω_k − b̂) Δt)) = R_eᵀ R_fileᵀ φ_body + (b − b̂) T, Gauss–Newton, each window
    whitened by 2 E Σ_euler Eᵀ (the attitude's noise at both ends, E the Euler-rate matrix) and the
    gyro's white noise over T. Windows turning less than ``min_rotation_rad`` are left out (they
    carry the bias only). Returns rpy_error_rad (3,), its covariance (3, 3), gyro_bias_rad_s,
    windows used, variance_factor (reduced χ², the covariance scaled by it when above 1)."""
    t = np.asarray(imu["time_s"], dtype=float)
    w = np.asarray(imu["gyro"], dtype=float)
    b0 = np.zeros(3) if gyro_bias_rad_s is None else np.asarray(gyro_bias_rad_s, dtype=float)
    r_att = rotation_from_rpy(rpy_att)
    # Window ends on the attitude samples: [i, i + m], the next from i + m + 1 (disjoint ends).
    dt_att = float(np.median(np.diff(t_att)))
    m = max(1, int(round(window_s / dt_att)))
    starts = np.arange(0, len(t_att) - m - 1, m + 1)
    ends = starts + m
    ta, tb = t_att[starts], t_att[ends]
    keep = (ta >= t[0]) & (tb <= t[-1])
    starts, ends, ta, tb = starts[keep], ends[keep], ta[keep], tb[keep]
    phi_b = _log(np.einsum("nji,njk->nik", r_att[starts], r_att[ends]))  # body frame at the start
    # The gyro's rotation over each window: its samples composed. A sample stamped t_k is the
    # mean rate over (t_{k-1}, t_k] (an integrating IMU): the samples from the first stamped after
    # ta to the first stamped at or after tb, the two ends cut at ta and tb.
    phi_g = np.full((len(ta), 3), np.nan)
    ia_all = np.searchsorted(t, ta, side="right")
    ib_all = np.searchsorted(t, tb, side="left")
    ok = (ia_all >= 1) & (ib_all < len(t)) & (ib_all - ia_all >= 2)
    if np.any(ok):
        # All windows at once: each one's steps padded with zero rotations (identities) to the
        # longest, then composed by batched pairwise reduction (the same products, vectorised).
        idx = np.flatnonzero(ok)
        length = int(np.max(ib_all[idx] - ia_all[idx])) + 1
        k = ia_all[idx, None] + np.arange(length)[None, :]          # sample indices (n, L)
        last = ib_all[idx, None]
        k = np.minimum(k, len(t) - 1)
        lo = np.where(np.arange(length)[None, :] == 0, ta[idx, None], t[np.maximum(k - 1, 0)])
        hi = np.where(k >= last, tb[idx, None], t[k])
        dt_k = np.where(k <= last, hi - lo, 0.0)
        dt_k = np.where(np.arange(length)[None, :] > (last - ia_all[idx, None]), 0.0, dt_k)
        steps = (w[k] - b0) * dt_k[..., None]                       # (n, L, 3)
        r = _exp(steps.reshape(-1, 3)).reshape(len(idx), length, 3, 3)
        while r.shape[1] > 1:
            if r.shape[1] % 2:
                r = np.concatenate([r, np.broadcast_to(np.eye(3), (len(idx), 1, 3, 3))], axis=1)
            r = r[:, 0::2] @ r[:, 1::2]
        phi_g[idx] = _log(r[:, 0])
    good = np.isfinite(phi_g).all(axis=1) & (np.linalg.norm(phi_b, axis=1) > min_rotation_rad)
    phi_b, phi_g, ta, tb = phi_b[good], phi_g[good], ta[good], tb[good]
    starts, ends = starts[good], ends[good]
    T = tb - ta
    if len(T) < 10:
        return {"rpy_error_rad": np.zeros(3), "covariance": np.diag([np.inf] * 3), "gyro_bias_rad_s": b0,
                "windows": int(len(T)), "variance_factor": float("nan")}
    mid = 0.5 * (np.column_stack([np.unwrap(rpy_att[:, j]) for j in range(3)])[starts]
                 + np.column_stack([np.unwrap(rpy_att[:, j]) for j in range(3)])[ends])
    e = _euler_rate_matrix(mid)
    s_euler = np.diag([attitude_noise_rad ** 2, attitude_noise_rad ** 2, heading_noise_rad ** 2])
    cov_b = 2.0 * e @ s_euler @ np.transpose(e, (0, 2, 1))
    sg = float(spec.gyro_noise_rad_s_sqrtHz)
    cov_g = (sg * sg) * T[:, None, None] * np.eye(3)[None]
    r_e = np.eye(3)
    db = np.zeros(3)
    for _ in range(iterations):
        rf = r_file @ r_e
        u = np.einsum("ji,nj->ni", rf, phi_b)              # R_fᵀ φ_body: the window in the IMU's axes
        y = phi_g - u - db[None] * T[:, None]
        cov = np.einsum("ji,njk,kl->nil", rf, cov_b, rf) + cov_g
        winv = np.linalg.inv(cov)
        # y = [u]× δ + δb T   (R_eᵀ ≈ I − [δ]×: −δ × u = u × δ)
        a = np.concatenate([_skew(u), T[:, None, None] * np.eye(3)[None]], axis=2)  # (n, 3, 6)
        h = np.einsum("nji,njk,nkl->il", a, winv, a)
        g = np.einsum("nji,njk,nk->i", a, winv, y)
        x = np.linalg.solve(h, g)
        r_e = r_e @ _exp(x[:3][None])[0]
        db = db + x[3:]
    rf = r_file @ r_e
    u = np.einsum("ji,nj->ni", rf, phi_b)
    res = phi_g - u - db[None] * T[:, None]
    cov = np.einsum("ji,njk,kl->nil", rf, cov_b, rf) + cov_g
    winv = np.linalg.inv(cov)
    chi2 = float(np.einsum("ni,nij,nj->", res, winv, res))
    vf = chi2 / max(3 * len(T) - 6, 1)
    a = np.concatenate([_skew(u), T[:, None, None] * np.eye(3)[None]], axis=2)
    p = np.linalg.inv(np.einsum("nji,njk,nkl->il", a, winv, a)) * max(vf, 1.0)
    from .sensors import rpy_from_rotation

    return {"rpy_error_rad": rpy_from_rotation(r_e[None])[0], "covariance": p[:3, :3],
            "gyro_bias_rad_s": b0 + db, "gyro_bias_covariance": p[3:, 3:], "windows": int(len(T)),
            "variance_factor": vf}


def floating_port_depth(vehicle: Any, port_body_m: np.ndarray, r_body: np.ndarray) -> np.ndarray:
    """The pressure port's depth (m, + down) of the vehicle floating at rest, hydrostatic equilibrium
    of the simulator's surface model (simulation/simulator.hpp): W = B₀ s(z_b), z_b the depth of the
    centre of buoyancy, s the submerged fraction of the hull (cylinder or box) at the waterline z = 0;
    the port at z_b − (R r_b)_z + (R r_p)_z for each attitude R (n, 3, 3). Raises ValueError when the
    vehicle does not float (W ≥ B₀: it sinks) or has no hull height."""
    body = vehicle.body
    weight = float(body.mass_kg) * GRAVITY_M_S2
    buoy = float(body.water_density_kg_m3) * GRAVITY_M_S2 * float(body.volume_m3)
    hull = body.hull
    shape = str(hull.shape).split(".")[-1]
    h = float(hull.diameter_m if shape == "cylinder" else hull.height_m)
    if not (buoy > weight and h > 0):
        raise ValueError(f"vehicle {vehicle.name}: body = weight {weight:.1f} N, buoyancy {buoy:.1f} N, hull height "
                         f"{h:g} m: expected a floating vehicle (buoyancy above weight) with a hull height to compute "
                         "its draft; give the draft (--surface-draft)")
    s = weight / buoy
    if shape == "cylinder":  # ½ + (asin σ + σ √(1 − σ²)) / π = s, σ = 2 z_b / h: bisection (monotone)
        lo, hi = -1.0, 1.0
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            if 0.5 + (math.asin(mid) + mid * math.sqrt(1 - mid * mid)) / math.pi < s:
                lo = mid
            else:
                hi = mid
        z_b = 0.5 * (lo + hi) * h / 2
    else:
        z_b = (s - 0.5) * h
    r_b = np.asarray(body.cb_m, dtype=float)
    r_p = np.asarray(port_body_m, dtype=float)
    return z_b - r_body[:, 2, :] @ r_b + r_body[:, 2, :] @ r_p


def calibrate_imu(streams: Any, vehicle: Any, *, earth_rate: bool = True, min_static_s: float = 30.0,
                  window_s: float = 2.0, depth: bool = True, surface_draft_m: Optional[float] = None,
                  surface_draft_std_m: Optional[float] = None) -> dict:
    """The IMU's biases (static segments), its mount rotation (gyro against the attitude source)
    and, with ``depth``, the pressure sensor's zero offset from the first static segment floating
    at the surface (module docstring for the models).

    Parameters
    ----------
    streams : mvp_gnc.analysis.logs.SensorStreams
        imu (gyro rad/s, accel m/s², its frame) and ahrs streams; depth for the depth zero.
    vehicle : mvp_gnc.Vehicle
        Its imu, ahrs (and depth) entries: mounts and noise figures; body and hull for the draft.
    earth_rate : bool
        Remove the Earth's rate (at the log's datum latitude) from the gyro bias; False for a log
        of this project's simulator (it neglects the Earth's rotation).
    min_static_s : float
        Shortest static segment used, s.
    window_s : float
        The mount fit's window, s.
    depth : bool
        Estimate the depth zero from the first static segment (needs a depth stream and entry).
    surface_draft_m, surface_draft_std_m : float, optional
        The pressure port's depth when floating at rest (measured on the hull), m, and its 1σ
        (default MEASURED_DRAFT_STD_M); without it the draft comes from the vehicle model's
        hydrostatics (σ MODEL_DRAFT_STD_M).

    Returns
    -------
    dict
        segments [(t0, t1)] s; gyro_bias_rad_s (3,), gyro_bias_std_rad_s (3,); accel_bias_m_s2
        (3,), accel_bias_std_m_s2 (3,) (sensor frame, at the static segments); mount: the dict
        of :func:`mount_from_rates`, mount_rpy_rad (3,) the IMU's new mount; depth_zero_m,
        depth_zero_std_m, draft_m, draft_source (when ``depth``); notes: what was and was not
        removed or observed.

    Raises
    ------
    ValueError
        No imu/ahrs stream or entry, or no static segment (the message names what is missing).
    """
    from .sensors import _body_attitude, rpy_from_rotation

    imu = streams.streams.get("imu")
    ahrs = streams.streams.get("ahrs")
    s_imu, s_ahrs = _sensor(vehicle, "imu"), _sensor(vehicle, "ahrs")
    if imu is None or len(imu["time_s"]) < 100 or ahrs is None or len(ahrs["time_s"]) < 10:
        raise ValueError(f"{streams.source}: streams imu and ahrs = (missing or short): needed for the IMU's biases "
                         "and mount (static segments; the attitude source)")
    if s_imu is None or s_ahrs is None:
        raise ValueError(f"vehicle {vehicle.name}: sensors.{'imu' if s_imu is None else 'ahrs'} = (missing): "
                         "expected an entry with its mount")
    spec = _spec(s_imu)
    from .. import _core

    a_spec = _core.simulation.ahrs_settings(s_ahrs)
    att_noise = max(float(a_spec.attitude_noise_rad), 1e-4)
    head_noise = max(float(a_spec.heading_noise_rad), 1e-4)
    t_att, rpy, r_body = _body_attitude(ahrs, s_ahrs)
    t = np.asarray(imu["time_s"], dtype=float)
    gyro = np.asarray(imu["gyro"], dtype=float)
    accel = np.asarray(imu["accel"], dtype=float)
    segments = static_segments(imu, t_att, rpy, spec, min_static_s, dvl=streams.streams.get("dvl"))
    if not segments:
        raise ValueError(f"{streams.source}: static segments = none of {min_static_s:g} s or more: expected the vehicle "
                         "at rest (on deck, floating with thrusters off, on the seabed) for the IMU's biases; the "
                         "calibration run starts with one (mvp-gnc calibration-mission --still)")
    notes = []
    r_file = s_imu.mount.rotation
    # The mount from the rates over the whole log (the static segments' gyro mean as the start bias).
    in_static = np.zeros(len(t), dtype=bool)
    for a, b in segments:
        in_static |= (t >= a) & (t < b)
    mount = mount_from_rates(imu, t_att, rpy, r_file, spec, att_noise, head_noise, window_s,
                             gyro_bias_rad_s=gyro[in_static].mean(axis=0))
    observed_mount = bool(np.all(np.isfinite(np.diag(mount["covariance"]))))
    r_e = rotation_from_rpy(mount["rpy_error_rad"])[0] if observed_mount else np.eye(3)
    p_mount = mount["covariance"] if observed_mount else np.diag([math.radians(10.0) ** 2] * 3)
    r_true = r_file @ r_e
    # Per segment: the biases and their covariance; then their inverse-variance mean.
    n_total = int(in_static.sum())
    lat = streams.datum[0] if streams.datum is not None else None
    if earth_rate and lat is None:
        notes.append("the Earth's rate is not removed from the gyro bias: the log has no datum (latitude)")
    elif earth_rate:
        notes.append(f"the Earth's rate at latitude {lat:.3f} deg removed from the gyro bias")
    else:
        notes.append("the Earth's rate not removed from the gyro bias (earth_rate off: a simulated log)")
    wn_g = float(spec.gyro_noise_rad_s_sqrtHz)
    wn_a = float(spec.accel_noise_m_s2_sqrtHz)
    gm_g = float(spec.gyro_bias_instability_rad_s)
    gm_a = float(spec.accel_bias_instability_m_s2)
    bg_list, pg_list, ba_list, pa_list, jm_list = [], [], [], [], []
    for a, b in segments:
        m = (t >= a) & (t < b)
        ma = (t_att >= a) & (t_att < b)
        dur = b - a
        rpy_seg = np.column_stack([np.unwrap(rpy[ma, j]) for j in range(3)])
        slope, s_slope = _trend(t_att[ma], rpy_seg)
        r_mean = rotation_from_rpy(rpy_seg.mean(axis=0)[None])[0]
        e = _euler_rate_matrix(rpy_seg.mean(axis=0)[None])[0]
        w_body = e @ slope
        p_wbody = e @ np.diag(np.array([att_noise, att_noise, head_noise]) ** 2 * s_slope ** 2) @ e.T
        bg = gyro[m].mean(axis=0) - r_true.T @ w_body
        if earth_rate and lat is not None:
            phi = math.radians(lat)
            w_ie = EARTH_RATE_RAD_S * np.array([math.cos(phi), 0.0, -math.sin(phi)])
            bg = bg - r_true.T @ r_mean.T @ w_ie
        pg = r_true.T @ p_wbody @ r_true + np.eye(3) * wn_g ** 2 / dur
        # accelerometer: b_a = f̄ + R_mᵀ R̄ᵀ g_n
        g_n = np.array([0.0, 0.0, GRAVITY_M_S2])
        g_s = r_true.T @ r_mean.T @ g_n
        ba = accel[m].mean(axis=0) + g_s
        # the tilt's noise: the mean attitude's σ (white over the segment's samples) as a rotation
        n_att = max(int(ma.sum()), 1)
        p_tilt = np.diag([att_noise ** 2, att_noise ** 2, head_noise ** 2]) / n_att
        j_tilt = _skew(g_s[None])[0] @ r_true.T       # δ(R̄ᵀ g) ≈ [R̄ᵀg]× δθ_body (body rotation error)
        j_mount = _skew(g_s[None])[0]                 # δ(R_eᵀ x) ≈ [x]× δ
        pa = j_tilt @ p_tilt @ j_tilt.T + np.eye(3) * wn_a ** 2 / dur
        bg_list.append(bg), pg_list.append(pg), ba_list.append(ba), pa_list.append(pa), jm_list.append(j_mount)

    def combine(xs, ps, js=None):
        """Inverse-variance mean of the segments' independent parts; its weights W_k carry the
        parts common to every segment (the mount's error through J_k) as (Σ W_k J_k) P (…)ᵀ."""
        info = sum(np.linalg.inv(p) for p in ps)
        cov = np.linalg.inv(info)
        weights = [cov @ np.linalg.inv(p) for p in ps]
        common = np.zeros((3, 3))
        if js is not None:
            j = sum(w @ jk for w, jk in zip(weights, js))
            common = j @ p_mount @ j.T
        return sum(w @ x for w, x in zip(weights, xs)), cov + common

    # The in-run (Gauss–Markov) bias is common to the segments too: its stationary σ added whole.
    bg, pg = combine(bg_list, pg_list)
    pg = pg + np.eye(3) * gm_g ** 2
    ba, pa = combine(ba_list, pa_list, jm_list)
    pa = pa + np.eye(3) * gm_a ** 2
    out = {"segments": segments, "static_samples": n_total,
           "segment_gyro_bias_rad_s": np.array(bg_list), "segment_accel_bias_m_s2": np.array(ba_list),
           "gyro_bias_rad_s": bg, "gyro_bias_std_rad_s": np.sqrt(np.diag(pg)),
           "accel_bias_m_s2": ba, "accel_bias_std_m_s2": np.sqrt(np.diag(pa)), "accel_bias_covariance": pa,
           "mount": mount, "mount_observed": observed_mount,
           "mount_rpy_rad": rpy_from_rotation(r_true[None])[0], "notes": notes}
    if not observed_mount:
        notes.append("the IMU's mount: too little rotation in the log (fewer than 10 turning windows): kept, and the "
                     "accelerometer's horizontal bias carries a 10 deg mount prior")
    if depth:
        out.update(_depth_zero(streams, vehicle, segments[0], t_att, r_body, surface_draft_m, surface_draft_std_m))
    return out


def _depth_zero(streams: Any, vehicle: Any, segment: tuple, t_att: np.ndarray, r_body: np.ndarray,
                draft_m: Optional[float], draft_std_m: Optional[float]) -> dict:
    """The pressure sensor's zero over ``segment`` (floating at rest): mean reading − the port's
    draft (given, or the vehicle model's hydrostatic equilibrium)."""
    from .sensors import ATMOSPHERE_PA

    d = streams.streams.get("depth")
    s_depth = _sensor(vehicle, "depth")
    if d is None or s_depth is None or len(d["time_s"]) < 10:
        return {}
    from .. import _core

    a, b = segment
    m = (np.asarray(d["time_s"]) >= a) & (np.asarray(d["time_s"]) < b)
    if m.sum() < 10:
        return {}
    rho_g = float(vehicle.body.water_density_kg_m3) * GRAVITY_M_S2
    reading = (np.asarray(d["pressure_Pa"], dtype=float)[m] - ATMOSPHERE_PA) / rho_g
    noise = max(float(_core.simulation.depth_settings(s_depth).noise_m), 1e-3)
    if draft_m is not None:
        draft = float(draft_m)
        sd = MEASURED_DRAFT_STD_M if draft_std_m is None else float(draft_std_m)
        source = f"given ({draft:.3f} m)"
    else:
        ma = (t_att >= a) & (t_att < b)
        try:
            draft = float(np.mean(floating_port_depth(vehicle, s_depth.mount.position_m, r_body[ma])))
        except ValueError:
            return {}
        sd = MODEL_DRAFT_STD_M if draft_std_m is None else float(draft_std_m)
        source = f"the vehicle model's hydrostatic equilibrium ({draft:.4f} m)"
    return {"depth_zero_m": float(reading.mean() - draft),
            "depth_zero_std_m": float(math.sqrt(noise ** 2 / m.sum() + sd ** 2)),
            "draft_m": draft, "draft_std_m": sd, "draft_source": source, "depth_segment": (a, b)}


def imu_truth_biases(vehicle: Any, nav_seed: int) -> dict:
    """The turn-on biases the simulator draws for the vehicle's IMU with navigation seed
    ``nav_seed`` (SensorSuite: the model's seed is splitmix64(seed + k), k the IMU's index in the
    sensor list; simulation/sensors.cpp): ``{"gyro_bias_rad_s", "accel_bias_m_s2"}`` (3,) each,
    sensor frame (the in-run Gauss–Markov part starts at 0)."""
    from .. import _core

    k = next(i for i, s in enumerate(vehicle.sensors) if str(s.type).split(".")[-1] == "imu")
    mask = (1 << 64) - 1
    z = (int(nav_seed) + k + 0x9E3779B97F4A7C15) & mask
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
    z = z ^ (z >> 31)
    model = _core.simulation.ImuModel(_core.simulation.imu_settings(vehicle.sensors[k]), z)
    return {"gyro_bias_rad_s": np.asarray(model.gyro_bias), "accel_bias_m_s2": np.asarray(model.accel_bias)}


__all__ = ["calibrate_imu", "floating_port_depth", "imu_truth_biases", "mount_from_rates", "static_segments",
           "EARTH_RATE_RAD_S", "GRAVITY_M_S2"]
