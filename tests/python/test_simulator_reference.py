"""The simulator seen from Python, and the numpy reference (tests/oracles/numpy_sim.py): the same model coded
independently in numpy, with the same RK4 and dt, gives the same 20 s trajectories with thrust, servos
and current, to 1e-9 relative."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import mvp_gnc

from conftest import EXAMPLES, REPO

sys.path.insert(0, str(REPO / "tests" / "oracles"))
from numpy_sim import NumpySim  # noqa: E402


def _vehicle(name: str) -> mvp_gnc.Vehicle:
    return mvp_gnc.load_vehicle(EXAMPLES / name / "vehicle.yaml")


def _run_both(vehicle, dt, tc, current, state0, schedule, duration, sample=0.1):
    """Runs the C++ simulator and the numpy reference side by side; schedule: {time: (commands, servos)}."""
    sim = mvp_gnc.Simulator(vehicle, dt=dt, thruster_time_constant=tc, current=current)
    ref = NumpySim(vehicle, dt=dt, thruster_time_constant=tc, current=current)
    sim.reset(state0)
    ref.reset(state0)
    rows_c, rows_r, fractions = [], [], []
    n_samples = int(round(duration / sample))
    for i in range(n_samples):
        t = round(i * sample, 9)
        if t in schedule:
            cmd, servo = schedule[t]
            sim.set_commands(np.asarray(cmd, float), np.asarray(servo, float))
            ref.set_commands(cmd, servo)
        assert sim.step(sample) == mvp_gnc.Status.ok
        ref.step(sample)
        st = sim.state
        fractions.append(sim.submerged_fraction)
        rows_c.append(np.concatenate([st.position_m, st.quaternion_wxyz, st.velocity, st.thruster_forces_N,
                                      st.servo_angles_rad, [sim.energy]]))
        rows_r.append(np.concatenate([ref.x[:3], ref.x[3:7], ref.x[7:], ref.forces, ref.angles, [ref.energy()]]))
    return np.array(fractions), np.array(rows_c), np.array(rows_r)


def _assert_same(cpp: np.ndarray, ref: np.ndarray, rtol: float = 1e-9) -> float:
    # Relative to each column's scale over the run (components passing through 0 included).
    scale = np.maximum(np.abs(ref).max(axis=0), 1e-3)
    err = (np.abs(cpp - ref) / scale).max()
    assert err <= rtol, f"largest relative difference {err:.3e}"
    return float(err)


def test_numpy_reference_articulated_with_thrust_servos_and_current() -> None:
    v = _vehicle("articulated_auv")
    s0 = np.zeros(12)
    s0[2], s0[5], s0[6] = 5.0, 0.3, 0.4
    schedule = {
        0.0: ([0.2, -0.1, 0.5, 0.45], [0.0, 0.0, 0.3, -0.2]),
        5.0: ([-0.3, 0.2, 0.6, 0.2], [0.0, 0.0, -0.6, 0.8]),
        10.0: ([0.0, 0.0, 0.3, 0.3], [0.0, 0.0, 1.7, 1.7]),  # backwards past 90°
        15.0: ([0.4, -0.4, 0.7, 0.1], [0.0, 0.0, 0.0, -0.4]),
    }
    _, c, r = _run_both(v, 0.002, 0.05, (0.25, -0.1, 0.03), s0, schedule, 20.0)
    err = _assert_same(c, r)
    assert np.ptp(c[:, 0]) > 1.0  # it moved
    print(f"articulated_auv: 20 s, largest relative difference {err:.2e}")


def test_numpy_reference_surface_box_and_cylinder() -> None:
    # BlueROV2 (box hull) and ALPHA (cylinder) starting half out of the water: the fraction model.
    for name, n, cmd in (("bluerov2_heavy", 8, [0.2, -0.1, 0.1, 0.3, 0.15, 0.1, -0.05, 0.12]),
                         ("alpha", 4, [0.4, 0.2, 0.1, -0.1])):
        v = _vehicle(name)
        s0 = np.zeros(12)
        s0[2], s0[3], s0[4], s0[8], s0[9] = 0.02, 0.1, -0.05, 0.05, 0.2
        schedule = {0.0: (cmd, [0.0] * n), 8.0: ([-x for x in cmd], [0.0] * n)}
        fractions, c, r = _run_both(v, 0.004, 0.1, (0.1, 0.2, 0.0), s0, schedule, 20.0)
        err = _assert_same(c, r)
        assert 0.0 < fractions.min() < 0.9  # the partly-emerged branch was exercised
        print(f"{name}: 20 s at the surface, largest relative difference {err:.2e}")


def test_state_object_and_dof_state() -> None:
    v = _vehicle("alpha")
    sim = mvp_gnc.Simulator(v, dt=0.001, thruster_time_constant=0.05, current=(0.1, 0.0, 0.0))
    s0 = np.array([1.0, 2.0, 3.0, 0.1, -0.2, 0.3, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0])
    sim.reset(s0)
    np.testing.assert_allclose(sim.dof_state, s0, atol=1e-12)
    st = sim.state
    assert st.position_m.shape == (3,) and st.quaternion_wxyz.shape == (4,) and st.velocity.shape == (6,)
    assert st.thruster_forces_N.shape == (4,) and st.servo_angles_rad.shape == (4,)
    assert st.time_s == 0.0
    assert sim.set_commands(np.array([0.5, 0.0, 0.0, 0.0]), np.zeros(4)) == mvp_gnc.Status.ok
    sim.step(0.05)
    assert sim.time == pytest.approx(0.05)
    target = v.thruster("surge").curve().force(0.5)
    assert sim.state.thruster_forces_N[0] == pytest.approx(target * (1 - np.exp(-1.0)), rel=1e-12)
    assert sim.thrust_wrench_body.shape == (6,)
    # Restart from a saved state.
    saved = sim.state
    sim.step(1.0)
    after = sim.dof_state
    sim.set_state(saved)
    sim.step(1.0)
    np.testing.assert_array_equal(sim.dof_state, after)


def test_shapes_checked_and_failures_by_name() -> None:
    v = _vehicle("bluerov2_heavy")
    sim = mvp_gnc.Simulator(v)
    with pytest.raises(ValueError, match=r"dof_state = shape \(11,\): expected shape \(12,\)"):
        sim.reset(np.zeros(11))
    with pytest.raises(ValueError, match=r"commands = shape \(7,\): expected shape \(8,\)"):
        sim.set_commands(np.zeros(7), np.zeros(8))
    with pytest.raises(ValueError, match="servo_setpoints"):
        sim.set_commands(np.zeros(8), np.zeros(3))
    with pytest.raises(ValueError, match="current"):
        mvp_gnc.Simulator(v, current=(0.0, 1.0))
    with pytest.raises(ValueError, match="settings.dt_s"):
        mvp_gnc.Simulator(v, dt=0.0)
    with pytest.raises(ValueError, match="unknown thruster"):
        sim.set_thruster_failed("nope")
    sim.set_commands(np.full(8, 0.3), np.zeros(8))
    sim.set_thruster_failed("t3_rear_stbd")
    assert sim.thruster_failed(2)
    sim.step(0.5)
    assert sim.state.thruster_forces_N[2] == 0.0 and sim.state.thruster_forces_N[3] > 0.0
    assert sim.step(float("nan")) == mvp_gnc.Status.fallback
    cmd = np.full(8, 0.3)
    cmd[0] = np.nan
    assert sim.set_commands(cmd) == mvp_gnc.Status.fallback
    sim.current = (0.0, 0.3, 0.0)
    np.testing.assert_array_equal(sim.current, [0.0, 0.3, 0.0])
