"""A plain-numpy implementation of mvp_gnc's simulator model, written for comparison.

The same equations as cpp/include/mvp/simulation/simulator.hpp (Fossen 2011), coded independently
with numpy only (no call into the C++ core: the vehicle's numbers are read from an ``mvp_gnc.Vehicle``
and copied into plain arrays; the thrust curves are re-evaluated with numpy):

    ṗ = R v,  q̇ = ½ q ⊗ (0, ω)
    M ν̇ = τ − C_RB(ν)ν − C_A(ν_r)ν_r − D_l ν_r − D_q(|ν_r|∘ν_r) + g_r(η) + M_A ν̇_c,
    ν_r = ν − [Rᵀ V_c; 0],  ν̇_c = [−ω × Rᵀ V_c; 0],  M = M_RB + sym(M_A)
    C_RB(ν)ν = [m ω×v; ω×Iω],  C_A(ν_r)ν_r = [ω_r×a₁; v_r×a₁ + ω_r×a₂],  (a₁; a₂) = M_A ν_r
    g_r = [W Rᵀe₃ − B Rᵀe₃; r_b × (−B Rᵀe₃)],  B = ρgV s(z_b),  z_b = z + (R r_b)_z
    s: box (z_b + h/2)/h, cylinder ½ + (asin σ + σ√(1−σ²))/π, σ = 2 z_b/h, clamped to [0, 1]

Thruster forces lag the thrust-curve force exactly (F* + (F − F*) e^{−s/T}), servos move at their rate
limit towards their clamped setpoints, both evaluated at the RK4 stage times; classical RK4 with the
quaternion renormalised after each step; step(T) = ⌊T/dt⌋ steps plus a shortened last one.

Used by tests/python/test_simulator_reference.py (trajectories equal to ~1e-12) and by the closed-loop
bench as the "numpy reference" peer.
"""

from __future__ import annotations

import math

import numpy as np


def _rotation(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (w, x, y, z), normalised first."""
    w, x, y, z = q / np.sqrt(q @ q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """(w, x, y, z) of Rz(yaw)·Ry(pitch)·Rx(roll)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ]
    )


def rpy_from_quaternion(q: np.ndarray) -> np.ndarray:
    r = _rotation(q)
    return np.array(
        [math.atan2(r[2, 1], r[2, 2]), -math.asin(max(-1.0, min(1.0, r[2, 0]))), math.atan2(r[1, 0], r[0, 0])]
    )


class _Curve:
    """F(u) of a plain thrust curve: forward / reverse polynomials, dead band, command clamp."""

    def __init__(self, spec) -> None:
        if len(spec.shapes) != 1:
            raise ValueError("numpy reference: voltage-aware thrust curves are not supported")
        shape = spec.shapes[0]
        coeffs = list(shape.coefficients)
        self.fwd = np.array(coeffs if coeffs else list(shape.forward), dtype=float)
        self.rev = np.array(coeffs if coeffs else list(shape.reverse), dtype=float)
        self.db_min, self.db_max = shape.dead_band_min, shape.dead_band_max
        self.u_min, self.u_max = spec.command_min, spec.command_max

    def force(self, u: float) -> float:
        if not math.isfinite(u):
            return 0.0
        u = min(max(u, self.u_min), self.u_max)
        if u > self.db_max:
            return float(np.polynomial.polynomial.polyval(u, self.fwd))
        if u < self.db_min:
            return float(np.polynomial.polynomial.polyval(u, self.rev))
        return 0.0


class NumpySim:
    """The simulator model in numpy. Same call pattern as mvp_gnc.Simulator."""

    def __init__(self, vehicle, dt: float = 0.001, thruster_time_constant: float = 0.05, current=(0.0, 0.0, 0.0)):
        body, hydro = vehicle.body, vehicle.hydrodynamics
        g = 9.80665
        self.dt = float(dt)
        self.tc = float(thruster_time_constant)
        self.current = np.asarray(current, dtype=float).copy()
        self.m = body.mass_kg
        self.inertia = np.array(body.inertia_kg_m2, dtype=float)
        ma = np.array(hydro.added_mass, dtype=float)
        self.ma = 0.5 * (ma + ma.T)
        m_rb = np.zeros((6, 6))
        m_rb[:3, :3] = self.m * np.eye(3)
        m_rb[3:, 3:] = self.inertia
        self.M = m_rb + self.ma
        self.M_inv = np.linalg.inv(self.M)
        self.d_lin = np.array(hydro.linear_damping, dtype=float)
        self.d_quad = np.array(hydro.quadratic_damping, dtype=float)
        self.cb = np.array(body.cb_m, dtype=float)
        self.weight = self.m * g
        self.buoyancy = body.volume_m3 * body.water_density_kg_m3 * g
        hull = body.hull
        self.box = str(hull.shape).endswith("box")
        self.half_height = 0.5 * (hull.height_m if self.box else hull.diameter_m)

        self.n = len(vehicle.thrusters)
        self.curves = []
        self.b0 = np.zeros((self.n, 6))
        self.b1 = np.zeros((self.n, 6))
        self.b2 = np.zeros((self.n, 6))
        self.articulated = np.zeros(self.n, dtype=bool)
        self.a_min = np.zeros(self.n)
        self.a_max = np.zeros(self.n)
        self.speed = np.zeros(self.n)
        ex = np.array([1.0, 0.0, 0.0])
        for k, t in enumerate(vehicle.thrusters):
            self.curves.append(_Curve(t.thrust_curve))
            rb = np.array(t.pose.rotation, dtype=float)
            r = np.array(t.pose.position_m, dtype=float)

            def column(d: np.ndarray) -> np.ndarray:
                return np.concatenate([d, np.cross(r, d)])

            self.b0[k] = column(rb @ ex)
            if t.articulation is not None:
                a = np.array(t.articulation.axis, dtype=float)
                a = a / np.linalg.norm(a)
                self.articulated[k] = True
                self.b1[k] = column(rb @ np.cross(a, ex))
                self.b2[k] = column(rb @ (a * a[0]))
                self.a_min[k], self.a_max[k] = t.articulation.angle_limits_rad.min, t.articulation.angle_limits_rad.max
                self.speed[k] = t.articulation.speed_rad_s
        self.reset(np.zeros(12))

    # --- state -----------------------------------------------------------------------------------
    def reset(self, dof_state) -> None:
        s = np.asarray(dof_state, dtype=float)
        self.time = 0.0
        self.x = np.concatenate([s[:3], quaternion_from_rpy(*s[3:6]), s[6:]])
        self.forces = np.zeros(self.n)
        self.target = np.zeros(self.n)
        self.angles = np.where(self.articulated, np.clip(0.0, self.a_min, self.a_max), 0.0)
        self.setpoints = self.angles.copy()

    def set_commands(self, commands, servo_setpoints) -> None:
        for k in range(self.n):
            self.target[k] = self.curves[k].force(float(commands[k]))
            if self.tc == 0.0:
                self.forces[k] = self.target[k]
            if self.articulated[k]:
                a = float(servo_setpoints[k])
                self.setpoints[k] = min(max(a, self.a_min[k]), self.a_max[k]) if math.isfinite(a) else self.angles[k]

    @property
    def dof_state(self) -> np.ndarray:
        return np.concatenate([self.x[:3], rpy_from_quaternion(self.x[3:7]), self.x[7:]])

    @property
    def quaternion_wxyz(self) -> np.ndarray:
        return self.x[3:7].copy()

    # --- model -----------------------------------------------------------------------------------
    def fraction(self, z_b: float) -> float:
        r = self.half_height
        if z_b >= r:
            return 1.0
        if z_b <= -r:
            return 0.0
        if self.box:
            return (z_b + r) / (2 * r)
        s = z_b / r
        return 0.5 + (math.asin(s) + s * math.sqrt(1 - s * s)) / math.pi

    def energy(self) -> float:
        r = self.half_height
        rot = _rotation(self.x[3:7])
        z = self.x[2]
        z_b = z + rot[2] @ self.cb
        if z_b >= r:
            phi = z_b
        elif z_b <= -r:
            phi = 0.0
        elif self.box:
            phi = (z_b + r) ** 2 / (4 * r)
        else:
            s = z_b / r
            c = math.sqrt(1 - s * s)
            phi = r * (0.5 * s + (s * math.asin(s) + c - c**3 / 3) / math.pi)
        nu = self.x[7:]
        return 0.5 * nu @ self.M @ nu - self.weight * z + self.buoyancy * phi

    def wrench(self, forces: np.ndarray, angles: np.ndarray) -> np.ndarray:
        c = np.cos(angles)[:, None]
        s = np.sin(angles)[:, None]
        cols = np.where(self.articulated[:, None], c * self.b0 + s * self.b1 + (1 - c) * self.b2, self.b0)
        return forces @ cols

    def derivative(self, x: np.ndarray, tau: np.ndarray) -> np.ndarray:
        q = x[3:7]
        rot = _rotation(q)
        v, w = x[7:10], x[10:13]
        vc = rot.T @ self.current
        nu_r = x[7:].copy()
        nu_r[:3] -= vc
        vr, wr = nu_r[:3], nu_r[3:]

        down = rot[2]  # Rᵀ e₃
        z_b = x[2] + down @ self.cb
        fb = -self.buoyancy * self.fraction(z_b) * down
        rhs = tau.copy()
        rhs[:3] += self.weight * down + fb
        rhs[3:] += np.cross(self.cb, fb)
        rhs[:3] -= self.m * np.cross(w, v)
        rhs[3:] -= np.cross(w, self.inertia @ w)
        a = self.ma @ nu_r
        rhs[:3] -= np.cross(wr, a[:3])
        rhs[3:] -= np.cross(vr, a[:3]) + np.cross(wr, a[3:])
        rhs -= self.d_lin @ nu_r + self.d_quad @ (np.abs(nu_r) * nu_r)
        nuc_dot = np.concatenate([-np.cross(w, vc), np.zeros(3)])
        rhs += self.ma @ nuc_dot

        dx = np.empty(13)
        dx[:3] = rot @ v
        dx[3] = -0.5 * (q[1:] @ w)
        dx[4:7] = 0.5 * (q[0] * w + np.cross(q[1:], w))
        dx[7:] = self.M_inv @ rhs
        return dx

    def _actuators_at(self, s: float):
        lag = math.exp(-s / self.tc) if self.tc > 0 else (1.0 if s == 0.0 else 0.0)
        forces = self.target + (self.forces - self.target) * lag
        angles = np.where(
            self.articulated, self.angles + np.clip(self.setpoints - self.angles, -self.speed * s, self.speed * s), 0.0
        )
        return forces, angles

    def _rk4(self, h: float) -> None:
        f0, a0 = self._actuators_at(0.0)
        fh, ah = self._actuators_at(0.5 * h)
        f1, a1 = self._actuators_at(h)
        tau0, tau_h, tau1 = self.wrench(f0, a0), self.wrench(fh, ah), self.wrench(f1, a1)
        x = self.x
        k1 = self.derivative(x, tau0)
        k2 = self.derivative(x + 0.5 * h * k1, tau_h)
        k3 = self.derivative(x + 0.5 * h * k2, tau_h)
        k4 = self.derivative(x + h * k3, tau1)
        x = x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        x[3:7] /= np.sqrt(x[3:7] @ x[3:7])
        self.x = x
        self.forces, self.angles = f1, a1

    def step(self, duration: float) -> None:
        t0 = self.time
        steps = math.floor(duration / self.dt + 1e-9)
        rem = duration - steps * self.dt
        if abs(rem) <= 1e-9 * self.dt:
            rem = 0.0
        for _ in range(steps):
            self._rk4(self.dt)
        if rem > 0.0:
            self._rk4(rem)
        self.time = t0 + duration
