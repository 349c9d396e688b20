"""A numpy reference of mvp-gnc's PID and Controller: the same discretisation, written as arrays.

The peer of ``mvp_gnc.Pid`` / ``mvp_gnc.Controller`` for the controller bench (step time per call)
and the oracle of tests/python/test_controller.py (agreement to 1e-12 over random steps). It follows
cpp/include/mvp/control/pid.hpp term for term, in the same floating-point order:

    restart  = first step (or after reset) or dt > max_dt_s: no integration, filtered rate 0
    I_k      = clip(I + Ki*e_prev*dt + min(Kt*dt, 1)*(a_prev - v_prev), ±integral_limit)  (Ki > 0)
    rate_f   = (Tf*rate_f + dt*rate) / (Tf + dt)             (rate measured)
             = (Tf*rate_f + (y - y_prev)) / (Tf + dt)        (finite difference; wrapped on angles)
    e        = sp - y  (wrapped on angles)
    v        = Kp*e + I - Kd*rate_f + ff,   u = clip(v, ±output_limit)
    Kt       = c / sqrt(Kd/Ki) (Kd > 0), c*Ki/Kp (Kd = 0), inf (Kp = Kd = 0), 0 (Ki = 0 or c = 0)
    conditional anti-windup: no tracking term, and Ki*e_prev*dt is skipped where the last output
             fell short (|v_prev - a_prev| > 1e-6*(1 + |v_prev|)) and e_prev*(v_prev - a_prev) > 0

``NumpyController`` adds what the C++ Controller does around the PIDs for one control mode: world
DOFs (x..yaw) take their derivative from the state's velocities (R(Θ)·(u, v, w) and T(Θ)·(p, q, r)),
body DOFs (u..r) a filtered finite difference, and the optional restoring feed-forward g(η). Mode
switching is not modelled (one mode per instance). Needs numpy only (the vehicle may be an
``mvp_gnc.Vehicle`` or plain arrays).
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

DOF_NAMES = ("x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r")
ANGLE = np.array([False, False, False, True, True, True] + [False] * 6)
GRAVITY = 9.80665
MIN_COS_PITCH = 0.0087265354983739347  # rotation.hpp kMinCosPitch


def wrap_angle(a):
    """(−π, π], as mvp::wrap_angle (IEEE remainder, then −π moved to +π)."""
    a = np.asarray(a, dtype=float)
    w = np.array([math.remainder(float(x), 2.0 * math.pi) for x in a.ravel()]).reshape(a.shape)
    return np.where(w <= -math.pi, w + 2.0 * math.pi, w)


def rotation_from_euler(rpy) -> np.ndarray:
    """R = Rz(yaw)·Ry(pitch)·Rx(roll), body → world."""
    cr, sr = math.cos(rpy[0]), math.sin(rpy[0])
    cp, sp = math.cos(rpy[1]), math.sin(rpy[1])
    cy, sy = math.cos(rpy[2]), math.sin(rpy[2])
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def euler_rate_matrix(rpy, min_cos_pitch: float = MIN_COS_PITCH) -> np.ndarray:
    """T(Θ) of Fossen Eq. 2.41 with the ±90° guard of rotation.hpp."""
    cr, sr = math.cos(rpy[0]), math.sin(rpy[0])
    cp, sp = math.cos(rpy[1]), math.sin(rpy[1])
    guard = max(min_cos_pitch, 1e-12)
    if abs(cp) < guard:
        cp = math.copysign(guard, 1.0 if cp == 0.0 else cp)
    tp = sp / cp
    return np.array([[1.0, sr * tp, cr * tp], [0.0, cr, -sr], [0.0, sr / cp, cr / cp]])


def tracking_gains(p, i, d, back_calculation_gain: float) -> np.ndarray:
    """Kt per loop (1/s), as Pid::tracking_gain()."""
    p, i, d = (np.asarray(x, dtype=float) for x in (p, i, d))
    with np.errstate(divide="ignore", invalid="ignore"):
        tt = np.where(d > 0.0, np.sqrt(d / np.where(i > 0, i, 1.0)), p / np.where(i > 0, i, 1.0))
        kt = np.where(tt > 0.0, back_calculation_gain / np.where(tt > 0, tt, 1.0), np.inf)
    return np.where((i > 0.0) & (back_calculation_gain > 0.0), kt, 0.0)


class NumpyPid:
    """n independent PID loops (arrays of gains), the discretisation of mvp::Pid.

    ``step(setpoint, measurement, dt, feedforward=None, rate=None)``: ``rate`` (n,) gives the
    measured derivative of the loops flagged in ``use_rate``; the others use a filtered finite
    difference. Returns the limited output u (n,); ``unsaturated``, ``error``, ``integral``,
    ``rate_filtered`` and ``status`` ("ok", "saturated", "fallback") describe the last step.
    """

    def __init__(self, p, i, d, integral_limit=np.inf, output_limit=np.inf, *, angle=False,
                 use_rate=False, derivative_filter_s: float = 0.05,
                 back_calculation_gain: float = 1.0, max_dt_s: float = 1.0,
                 anti_windup: str = "back_calculation"):
        self.p = np.atleast_1d(np.asarray(p, dtype=float))
        n = self.p.size
        self.i = np.broadcast_to(np.asarray(i, dtype=float), (n,)).copy()
        self.d = np.broadcast_to(np.asarray(d, dtype=float), (n,)).copy()
        self.integral_limit = np.broadcast_to(np.asarray(integral_limit, dtype=float), (n,)).copy()
        self.output_limit = np.broadcast_to(np.asarray(output_limit, dtype=float), (n,)).copy()
        self.angle = np.broadcast_to(np.asarray(angle, dtype=bool), (n,)).copy()
        self.use_rate = np.broadcast_to(np.asarray(use_rate, dtype=bool), (n,)).copy()
        self.tf = float(derivative_filter_s)
        self.max_dt_s = float(max_dt_s)
        if anti_windup not in ("back_calculation", "conditional"):
            raise ValueError(f"anti_windup = {anti_windup}: expected back_calculation or conditional")
        self.conditional = anti_windup == "conditional"
        self.kt = tracking_gains(self.p, self.i, self.d, 0.0 if self.conditional else back_calculation_gain)
        self.reset()

    def reset(self) -> None:
        n = self.p.size
        self.integral = np.zeros(n)
        self.rate_filtered = np.zeros(n)
        self.last_measurement = np.zeros(n)
        self.last_error = np.zeros(n)
        self.last_unsaturated = np.zeros(n)
        self.achieved = np.zeros(n)
        self.primed = False
        self.output_valid = False
        self.output = np.zeros(n)
        self.unsaturated = np.zeros(n)
        self.error = np.zeros(n)
        self.status = "not run"

    def _fail(self) -> np.ndarray:
        n = self.p.size
        self.output = np.zeros(n)
        self.unsaturated = np.zeros(n)
        self.error = np.zeros(n)
        self.status = "fallback"
        self.output_valid = False
        return self.output

    def step(self, setpoint, measurement, dt: float, feedforward=None, rate=None) -> np.ndarray:
        sp = np.asarray(setpoint, dtype=float)
        y = np.asarray(measurement, dtype=float)
        ff = np.zeros_like(y) if feedforward is None else np.asarray(feedforward, dtype=float)
        rt = np.zeros_like(y) if rate is None else np.asarray(rate, dtype=float)
        if not (math.isfinite(dt) and dt > 0.0):
            return self._fail()
        if not (np.isfinite(sp).all() and np.isfinite(y).all() and np.isfinite(ff).all()
                and np.isfinite(rt[self.use_rate]).all()):
            return self._fail()
        restart = (not self.primed) or dt > self.max_dt_s
        integral = self.integral.copy()
        self.frozen = np.zeros(y.shape, dtype=bool)  # conditional: integration skipped this step
        filtered = np.zeros_like(y)
        if not restart:
            track = np.minimum(self.kt * dt, 1.0)
            on = self.i > 0.0
            if self.conditional:
                shortfall = self.last_unsaturated - self.achieved
                limited = np.abs(shortfall) > 1e-6 * (1.0 + np.abs(self.last_unsaturated))
                freeze = limited & (self.last_error * shortfall > 0.0)
                self.frozen = freeze
                grown = np.where(freeze, integral, integral + self.i * self.last_error * dt)
            else:
                grown = integral + (self.i * self.last_error * dt
                                    + track * (self.achieved - self.last_unsaturated))
            integral = np.where(on, np.clip(grown, -self.integral_limit, self.integral_limit),
                                integral)
            dy = y - self.last_measurement
            dy = np.where(self.angle, wrap_angle(dy), dy)
            filtered = np.where(self.use_rate, (self.tf * self.rate_filtered + dt * rt) / (self.tf + dt),
                                (self.tf * self.rate_filtered + dy) / (self.tf + dt))
        error = np.where(self.angle, wrap_angle(sp - y), sp - y)
        v = self.p * error + integral + (-self.d * filtered) + ff
        if not (np.isfinite(v).all() and np.isfinite(integral).all()):
            return self._fail()
        u = np.clip(v, -self.output_limit, self.output_limit)
        self.integral = integral
        self.rate_filtered = filtered
        self.last_measurement = y.copy()
        self.last_error = error
        self.last_unsaturated = v
        self.achieved = u.copy()
        self.primed = True
        self.output_valid = True
        self.output, self.unsaturated, self.error = u, v, error
        self.restarted = restart
        self.status = "saturated" if (u != v).any() else "ok"
        return u

    def feedback(self, achieved) -> None:
        a = np.asarray(achieved, dtype=float)
        if not self.output_valid:
            return
        ok = np.isfinite(a)
        self.achieved = np.where(ok, a, self.achieved)
        if (ok & (np.abs(a - self.output) > 1e-6 * (1.0 + np.abs(self.output)))).any():
            if self.status == "ok":
                self.status = "saturated"


class NumpyController:
    """The Controller of one control mode in numpy: ``step(state12, dt)`` → tau (12,).

    ``vehicle``: an ``mvp_gnc.Vehicle`` (gains, mass, volume, density, cb_m read from it); or pass
    ``dofs`` (names) and ``gains`` (sequence of (p, i, d, integral_limit, output_limit)) and the
    body numbers directly.
    """

    def __init__(self, vehicle=None, mode: str | None = None, *, dofs: Sequence[str] | None = None,
                 gains=None, weight_N: float = 0.0, buoyancy_N: float = 0.0, cb_m=(0.0, 0.0, 0.0),
                 derivative_filter_s: float = 0.05, back_calculation_gain: float = 1.0,
                 max_dt_s: float = 1.0, restoring_feedforward: bool = False):
        if vehicle is not None:
            m = vehicle.mode(mode) if mode is not None else vehicle.control_modes[0]
            dofs = list(m.dofs)
            g = m.gains
            gains = [(g[n].p, g[n].i, g[n].d, g[n].integral_limit, g[n].output_limit) for n in dofs]
            body = vehicle.body
            weight_N = body.mass_kg * GRAVITY
            buoyancy_N = body.volume_m3 * body.water_density_kg_m3 * GRAVITY
            cb_m = np.asarray(body.cb_m, dtype=float)
        self.idx = np.array([DOF_NAMES.index(n) for n in dofs], dtype=int)
        gains = np.asarray(gains, dtype=float).reshape(len(self.idx), 5)
        self.pid = NumpyPid(gains[:, 0], gains[:, 1], gains[:, 2], gains[:, 3], gains[:, 4],
                            angle=ANGLE[self.idx], use_rate=self.idx < 6,
                            derivative_filter_s=derivative_filter_s,
                            back_calculation_gain=back_calculation_gain, max_dt_s=max_dt_s)
        self.weight_N, self.buoyancy_N = float(weight_N), float(buoyancy_N)
        self.cb_m = np.asarray(cb_m, dtype=float)
        self.restoring = bool(restoring_feedforward)
        self.setpoint = np.zeros(12)
        self.tau = np.zeros(12)

    def set_setpoint(self, setpoint) -> None:
        self.setpoint = np.asarray(setpoint, dtype=float).copy()

    def restoring_feedforward(self, rpy, rotation=None) -> np.ndarray:
        """g(η) on every row (12,), as Controller::restoring_feedforward."""
        rot = rotation_from_euler(rpy) if rotation is None else rotation
        k = rot[2, :]
        force = -(self.weight_N - self.buoyancy_N) * k
        moment = self.buoyancy_N * np.cross(self.cb_m, k)
        return np.concatenate([rot @ force, euler_rate_matrix(rpy) @ moment, force, moment])

    def step(self, state, dt: float) -> np.ndarray:
        state = np.asarray(state, dtype=float)
        rpy = state[3:6]
        rate = np.zeros(12)
        ff = np.zeros(12)
        if (self.idx < 6).any() or self.restoring:
            rot = rotation_from_euler(rpy)
            rate[0:3] = rot @ state[6:9]
            rate[3:6] = euler_rate_matrix(rpy) @ state[9:12]
            if self.restoring:
                ff = self.restoring_feedforward(rpy, rot)
        u = self.pid.step(self.setpoint[self.idx], state[self.idx], dt, ff[self.idx], rate[self.idx])
        self.tau = np.zeros(12)
        self.tau[self.idx] = u
        return self.tau

    def feedback(self, achieved) -> None:
        self.pid.feedback(np.asarray(achieved, dtype=float)[self.idx])
