"""The closed loop in plain numpy: the peer of mvp::SimulatedLoop in bench/run_control_bench.py.

One control cycle, as cpp/include/mvp/runtime/simulated_loop.hpp orders it, built from the numpy pieces
that exist for comparison:

    state = sim.dof_state                                  tests/oracles/numpy_sim.py   (NumpySim, RK4 plant)
    tau   = controller.step(state, dt)                     tests/oracles/numpy_pid.py   (NumpyController)
    alloc = allocator.allocate(tau, rpy, dt)               below: the allocation QP of
                                                           allocator.hpp built with numpy, solved by
                                                           quadprog (run_allocation_bench.quadprog_solve),
                                                           forces → commands by polynomial roots
    controller.feedback(alloc.wrench_achieved); sim.set_commands(commands, angles); log the row
    sim.step(dt)                                           (physics_rate / control_rate RK4 steps)

The allocation step follows allocator.hpp: rows of the controlled DOFs weighted by W (1 for forces,
1/ℓ for moments), H = MsᵀMs + εI (ε = 1e-9 · max diag), f = −Msᵀ W τ*, hard and slew limits as
bounds, for a forward-only articulated thruster the cone rows and the polygon edges spanning it, for
a reversible one the whole polygon; F = √(X² + Y²), Δα = atan2(Y, X) clamped to ±ω δt. Commands come
from the roots of F(u) − f (numpy.roots, a companion matrix: the way MVP inverts its curves), the
root nearest the dead band on the force's side. It is a reference for timing and for agreeing on the
manoeuvre, not bit for bit: quadprog and the C++ active-set solver agree to solver tolerance.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "oracles"))  # the numpy references
from numpy_pid import NumpyController, euler_rate_matrix, rotation_from_euler
from numpy_sim import NumpySim
from run_allocation_bench import quadprog_solve

DOF = ("x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r")
MOMENT_ROWS = np.array([False, False, False, True, True, True, False, False, False, True, True, True])


class NumpyAllocator:
    """The allocation QP of mvp::Allocator (default settings) for one control mode, in numpy."""

    def __init__(self, vehicle, dofs, plant: NumpySim, polygon_sides: int = 32, regularization: float = 1e-9):
        self.sim = plant  # its b0, b1, b2 columns ([d; r × d] at angle 0, Rodrigues terms) are reused
        self.rows = np.array([DOF.index(d) for d in dofs])
        self.n = plant.n
        self.cols = []  # first variable of each thruster
        c = 0
        for k in range(self.n):
            self.cols.append(c)
            c += 2 if plant.articulated[k] else 1
        self.nc = c
        self.lo = np.zeros(self.n)
        self.hi = np.zeros(self.n)
        self.slew = np.full(self.n, math.inf)
        self.reversible = np.zeros(self.n, dtype=bool)
        arm = 0.0
        self.curves = []
        for k, t in enumerate(vehicle.thrusters):
            lim = t.effective_limits_N
            self.lo[k], self.hi[k] = lim.min, lim.max
            self.slew[k] = t.slew_N_per_s
            if t.articulation is not None:
                self.reversible[k] = t.articulation.reversible
                reach = max(abs(lim.min), abs(lim.max))
                self.lo[k] = -reach if self.reversible[k] else 0.0
                self.hi[k] = reach if self.reversible[k] else lim.max
            arm = max(arm, float(np.linalg.norm(np.asarray(t.pose.position_m))))
            self.curves.append(plant.curves[k])
        self.arm = max(arm, 0.1)
        self.weights = np.where(MOMENT_ROWS, 1.0 / self.arm, 1.0)[self.rows]
        self.sides = polygon_sides
        phi = 2.0 * math.pi * (np.arange(polygon_sides) + 0.5) / polygon_sides
        self.poly = np.stack([np.cos(phi), np.sin(phi)], axis=1)
        self.edge = math.cos(math.pi / polygon_sides)
        self.reg = regularization
        self.angles = np.where(plant.articulated, np.clip(0.0, plant.a_min, plant.a_max), 0.0)
        self.prev = np.zeros(self.n)
        self._branches = {}

    def matrix(self, rpy) -> np.ndarray:
        """12 × nc allocation matrix (paper Eqs. 1, 5) at attitude rpy and the current servo angles."""
        s = self.sim
        c, sn = np.cos(self.angles)[:, None], np.sin(self.angles)[:, None]
        d = np.where(s.articulated[:, None], c * s.b0 + sn * s.b1 + (1 - c) * s.b2, s.b0)  # [d; r×d]
        t = -sn * s.b0 + c * s.b1 + sn * s.b2  # d/dα of the above: the Y (turn) column
        body = np.zeros((6, self.nc))
        for k in range(self.n):
            body[:, self.cols[k]] = d[k]
            if s.articulated[k]:
                body[:, self.cols[k] + 1] = t[k]
        rot, tm = rotation_from_euler(rpy), euler_rate_matrix(rpy)
        return np.vstack([rot @ body[:3], tm @ body[3:], body])

    def allocate(self, tau, rpy, dt):
        s = self.sim
        m = self.matrix(rpy)
        ms = self.weights[:, None] * m[self.rows]
        h = ms.T @ ms
        h += self.reg * max(float(h.diagonal().max()), 1e-12) * np.eye(self.nc)
        f = -ms.T @ (self.weights * tau[self.rows])
        lb, ub = np.zeros(self.nc), np.zeros(self.nc)
        a_rows, b_rows = [], []
        for k in range(self.n):
            c = self.cols[k]
            lo, hi = self.lo[k], self.hi[k]
            if math.isfinite(self.slew[k]):
                slo, shi = max(lo, self.prev[k] - self.slew[k] * dt), min(hi, self.prev[k] + self.slew[k] * dt)
                if slo <= shi:
                    lo, hi = slo, shi
            lb[c], ub[c] = lo, hi
            if not s.articulated[k]:
                continue
            reach = self.hi[k]
            swing = min(s.speed[k] * dt, math.pi / 2)
            lb[c + 1], ub[c + 1] = -reach * math.sin(swing), reach * math.sin(swing)
            if self.reversible[k]:
                edges = range(self.sides)
            else:
                up = min(swing, s.a_max[k] - self.angles[k], math.pi / 2)
                down = max(-swing, s.a_min[k] - self.angles[k], -math.pi / 2)
                for row in ((-math.sin(up), math.cos(up)), (math.sin(down), -math.cos(down))):
                    r = np.zeros(self.nc)
                    r[c], r[c + 1] = row
                    a_rows.append(r)
                    b_rows.append(0.0)
                first = math.floor(down * self.sides / (2 * math.pi))
                last = math.floor(up * self.sides / (2 * math.pi))
                edges = [j % self.sides for j in range(first, last + 1)]
            for j in edges:
                r = np.zeros(self.nc)
                r[c], r[c + 1] = self.poly[j]
                a_rows.append(r)
                b_rows.append(reach * self.edge)
        problem = {"H": h, "f": f, "lb": lb, "ub": ub,
                   "A": np.array(a_rows).reshape(len(a_rows), self.nc), "b": np.array(b_rows)}
        x = quadprog_solve(problem)

        forces = np.zeros(self.n)
        for k in range(self.n):
            c = self.cols[k]
            if s.articulated[k]:
                fx, fy = x[c], x[c + 1]
                mag = math.hypot(fx, fy)
                if self.reversible[k]:
                    turn = math.atan(fy / fx) if abs(fx) > 1e-12 else 0.0
                    forces[k] = math.copysign(min(mag, self.hi[k]), fx)
                else:
                    turn = math.atan2(fy, fx) if mag > 1e-12 else 0.0
                    forces[k] = min(mag, self.hi[k])
                swing = s.speed[k] * dt
                turn = min(max(turn, -swing), swing)
                self.angles[k] = min(max(self.angles[k] + turn, s.a_min[k]), s.a_max[k])
            else:
                forces[k] = min(max(x[c], self.lo[k]), self.hi[k])
        commands = np.array([self.command(k, forces[k]) for k in range(self.n)])
        achieved = np.array([self.curves[k].force(commands[k]) for k in range(self.n)])
        self.prev = forces
        wrench = self.matrix(rpy)[:, [self.cols[k] for k in range(self.n)]] @ achieved
        return commands, self.angles.copy(), forces, wrench

    @staticmethod
    def _branch(coeffs, near: float, limit: float):
        """(u_near, u_far, f_near, f_far): the monotone part of a branch next to the dead band, up to
        the first extremum (a root of the derivative) or the command limit, as thrust_curve.hpp."""
        poly = np.polynomial.polynomial
        far = limit
        if near != limit and len(coeffs) > 1:
            crit = np.roots(poly.polyder(coeffs)[::-1]) if len(coeffs) > 2 else np.array([])
            crit = crit[np.abs(crit.imag) < 1e-12].real
            lo, hi = min(near, limit), max(near, limit)
            crit = crit[(crit > lo) & (crit < hi)]
            if crit.size:
                far = float(crit.min() if limit > near else crit.max())
        return near, far, float(poly.polyval(near, coeffs)), float(poly.polyval(far, coeffs))

    def command(self, k: int, force: float) -> float:
        """u with F(u) = force: the real root of the branch polynomial (numpy.roots) inside the
        branch's monotone part; beyond it its end, in the dead band's gap the branch's near edge."""
        if force == 0.0 or not math.isfinite(force):
            return 0.0
        if k not in self._branches:
            cv = self.curves[k]
            self._branches[k] = (self._branch(cv.fwd, cv.db_max, cv.u_max), self._branch(cv.rev, cv.db_min, cv.u_min))
        fwd, rev = self._branches[k]
        cv = self.curves[k]
        if force >= fwd[2] and fwd[1] != fwd[0]:
            branch, coeffs, sign = fwd, cv.fwd, 1.0
        elif force <= rev[2] and rev[1] != rev[0]:
            branch, coeffs, sign = rev, cv.rev, -1.0
        else:
            side = fwd if force > 0.0 else rev
            return side[0] if side[1] != side[0] else 0.0
        if (force - branch[3]) * sign >= 0.0:
            return branch[1]
        shifted = coeffs.copy()
        shifted[0] -= force
        roots = np.roots(shifted[::-1])
        real = roots[np.abs(roots.imag) < 1e-9].real
        lo, hi = min(branch[0], branch[1]), max(branch[0], branch[1])
        inside = real[(real >= lo - 1e-12) & (real <= hi + 1e-12)]
        if not inside.size:
            return branch[0]
        return float(np.clip(inside[np.argmin(np.abs(inside - branch[0]))], lo, hi))


class NumpyClosedLoop:
    """Controller → allocator → thrust curves → plant, all numpy, for one control mode."""

    def __init__(self, vehicle, mode: str, control_rate_Hz: float = 100.0, physics_rate_Hz: float = 1000.0,
                 thruster_time_constant_s: float = 0.05):
        steps = max(1.0, round(physics_rate_Hz / control_rate_Hz))
        self.dt = 1.0 / control_rate_Hz
        self.sim = NumpySim(vehicle, dt=1.0 / (control_rate_Hz * steps),
                            thruster_time_constant=thruster_time_constant_s)
        self.controller = NumpyController(vehicle, mode, restoring_feedforward=True)
        dofs = [m for m in vehicle.control_modes if m.name == mode][0].dofs
        self.allocator = NumpyAllocator(vehicle, list(dofs), self.sim)

    def reset(self, state) -> None:
        self.sim.reset(state)
        setpoint = np.asarray(state, dtype=float).copy()
        setpoint[6:] = 0.0
        self.controller.set_setpoint(setpoint)
        self.controller.pid.reset()
        self.allocator.angles = self.sim.angles.copy()
        self.allocator.prev = np.zeros(self.sim.n)

    def run(self, duration_s: float, events) -> dict:
        """events: [(time_s, {dof: value})] sorted by time; returns the log (time, state, tau)."""
        rows = int(math.floor(duration_s / self.dt + 1e-9))
        n = self.sim.n
        log = {"time_s": np.zeros(rows), "state": np.zeros((rows, 12)), "tau_desired": np.zeros((rows, 12)),
               "tau_achieved": np.zeros((rows, 12)), "command": np.zeros((rows, n)),
               "servo_rad": np.zeros((rows, n))}
        setpoint = self.controller.setpoint.copy()
        nxt = 0
        for k in range(rows):
            t = k * self.dt
            while nxt < len(events) and events[nxt][0] <= t + 1e-12:
                for d, v in events[nxt][1].items():
                    setpoint[DOF.index(d)] = v
                self.controller.set_setpoint(setpoint)
                nxt += 1
            state = self.sim.dof_state
            tau = self.controller.step(state, self.dt)
            commands, angles, _, achieved = self.allocator.allocate(tau, state[3:6], self.dt)
            self.controller.feedback(achieved)
            self.sim.set_commands(commands, angles)
            log["time_s"][k] = t
            log["state"][k] = state
            log["tau_desired"][k] = tau
            log["tau_achieved"][k] = achieved
            log["command"][k] = commands
            log["servo_rad"][k] = angles
            self.sim.step(self.dt)
        return log
