"""The allocator seen from Python: numpy in and out, shapes checked, modes by name."""

from __future__ import annotations

import numpy as np
import pytest

import mvp_gnc

from conftest import EXAMPLES


@pytest.fixture(scope="module")
def alpha() -> mvp_gnc.Vehicle:
    return mvp_gnc.load_vehicle(EXAMPLES / "alpha" / "vehicle.yaml")


def test_matrix_shape_and_dof_order(alpha: mvp_gnc.Vehicle) -> None:
    a = mvp_gnc.Allocator(alpha)
    m = a.allocation_matrix([0.0, 0.0, 0.0])
    assert m.shape == (12, 4)
    # surge column: world x and body u rows are 1
    assert m[mvp_gnc.DOF_NAMES.index("x"), 0] == pytest.approx(1.0)
    assert m[mvp_gnc.DOF_NAMES.index("u"), 0] == pytest.approx(1.0)
    articulated = mvp_gnc.Allocator(mvp_gnc.load_vehicle(EXAMPLES / "articulated_auv" / "vehicle.yaml"))
    assert articulated.allocation_matrix().shape == (12, 6)  # N + 2M = 2 + 2*2


def test_allocate_by_mode_name_meets_a_reachable_wrench(alpha: mvp_gnc.Vehicle) -> None:
    a = mvp_gnc.Allocator(alpha)
    forces = np.array([12.0, 0.0, 8.0, 6.0])
    tau = a.allocation_matrix([0.0, 0.05, 0.0]) @ forces
    r = a.allocate(tau, "flight", [0.0, 0.05, 0.0], 0.1)
    assert r.status == mvp_gnc.Status.ok, r.reason
    assert r.dofs == ["z", "pitch", "yaw", "u"]
    idx = [mvp_gnc.DOF_NAMES.index(d) for d in r.dofs]
    np.testing.assert_allclose(r.wrench_achieved[idx], tau[idx], atol=1e-6)
    assert r.forces_N.shape == (4,) and r.commands.shape == (4,)
    curve = alpha.thruster("surge").curve()
    assert r.commands[0] == pytest.approx(curve.command(r.forces_N[0]).command)


def test_allocate_by_dof_names_and_aliases(alpha: mvp_gnc.Vehicle) -> None:
    a = mvp_gnc.Allocator(alpha)
    tau = np.zeros(12)
    tau[mvp_gnc.DOF_NAMES.index("u")] = 20.0
    r = a.allocate(tau, ["surge"], [0.0, 0.0, 0.0], 0.1)
    assert r.dofs == ["u"]
    assert r.forces_N[0] == pytest.approx(20.0, abs=1e-6)


@pytest.mark.parametrize("kwargs,message", [
    ({"tau_desired": np.zeros(6)}, "tau_desired = shape (6,): expected shape (12,)"),
    ({"attitude": [0.0, 0.0]}, "attitude = shape (2,): expected shape (3,)"),
    ({"dofs": ["altitude"]}, "mode_or_dofs = altitude: expected a DOF"),
    ({"dofs": "hover"}, "mode_or_dofs = hover: expected a control mode of the vehicle (flight, "),
])
def test_bad_arguments_raise_value_error(alpha: mvp_gnc.Vehicle, kwargs: dict, message: str) -> None:
    a = mvp_gnc.Allocator(alpha)
    args = {"tau_desired": np.zeros(12), "dofs": "flight", "attitude": [0.0, 0.0, 0.0], "dt": 0.1}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        a.allocate(**args)


def test_nan_falls_back_to_zero_thrust(alpha: mvp_gnc.Vehicle) -> None:
    a = mvp_gnc.Allocator(alpha)
    tau = np.zeros(12)
    tau[2] = np.nan
    r = a.allocate(tau, "flight")
    assert r.status == mvp_gnc.Status.fallback
    assert np.all(r.forces_N == 0.0) and np.all(r.commands == 0.0)


def test_failed_thruster_by_name(alpha: mvp_gnc.Vehicle) -> None:
    a = mvp_gnc.Allocator(alpha)
    a.set_failed("surge")
    tau = np.zeros(12)
    tau[mvp_gnc.DOF_NAMES.index("u")] = 10.0
    r = a.allocate(tau, "flight")
    assert r.forces_N[0] == 0.0
    assert r.status == mvp_gnc.Status.saturated
    assert r.residual[mvp_gnc.DOF_NAMES.index("u")] == pytest.approx(10.0)
    with pytest.raises(ValueError, match="thruster = bogus: unknown thruster"):
        a.set_failed("bogus")


def test_qp_problem_is_what_allocate_solves(alpha: mvp_gnc.Vehicle) -> None:
    a = mvp_gnc.Allocator(alpha)
    tau = np.zeros(12)
    tau[[2, 4, 5, 6]] = [15.0, 2.0, -1.0, 25.0]
    p = a.qp_problem(tau, "flight", [0.0, 0.1, 0.2], 0.1)
    assert p["H"].shape == (4, 4) and p["A"].shape[1] == 4
    x, status = mvp_gnc.DenseQpSolver(4, 1).solve(p["H"], p["f"], p["lb"], p["ub"], p["A"], p["b"])
    assert status == mvp_gnc.QpStatus.optimal
    r = a.allocate(tau, "flight", [0.0, 0.1, 0.2], 0.1)
    np.testing.assert_allclose(r.variables, x, atol=1e-9)


def test_allocate_api_names_defaults_and_reprs(alpha: mvp_gnc.Vehicle) -> None:
    a = mvp_gnc.Allocator(alpha)
    tau = np.zeros(12)
    tau[mvp_gnc.DOF_NAMES.index("u")] = 10.0
    by_name = a.allocate(tau, mode_or_dofs="flight")
    a.reset()
    by_old_keyword = a.allocate(tau, dofs="flight")
    np.testing.assert_array_equal(by_name.forces_N, by_old_keyword.forces_N)
    with pytest.raises(TypeError, match="unexpected keyword argument 'modes'"):
        a.allocate(tau, modes="flight")
    # the default period is the closed loop's (20 Hz), not 0.1 s: the servo rate limits show it
    art = mvp_gnc.Allocator(mvp_gnc.load_vehicle(str(EXAMPLES / "articulated_auv" / "vehicle.yaml")))
    big = np.zeros(12)
    big[mvp_gnc.DOF_NAMES.index("u")] = 30.0
    default = art.qp_problem(big, "flight5")
    at_20_Hz, at_10_Hz = art.qp_problem(big, "flight5", dt=0.05), art.qp_problem(big, "flight5", dt=0.1)
    for key in ("A", "b", "lb", "ub"):
        np.testing.assert_array_equal(default[key], at_20_Hz[key])
    assert not all(np.array_equal(default[k], at_10_Hz[k]) for k in ("A", "b", "lb", "ub"))
    text = repr(by_name)
    assert text.startswith("AllocationResult(status=") and "forces_N=[" in text and "|residual|=" in text
    assert a.num_thrusters == len(alpha.thrusters) == 4
    assert a.failed("surge") is False
    a.set_failed("surge")
    assert a.failed("surge") is True and a.failed(0) is True and a.failed(1) is False
    with pytest.raises(ValueError, match="thruster = bogus: unknown thruster"):
        a.failed("bogus")
    with pytest.raises(ValueError, match=r"thruster = 4: expected a name or an index in 0..3"):
        a.failed(4)
    with pytest.raises(ValueError, match="thruster = 1.5: expected an integer"):
        a.set_failed(1.5)


def test_thruster_direction_is_read_only(alpha: mvp_gnc.Vehicle) -> None:
    d = alpha.thruster("surge").direction
    assert d.shape == (3,) and not d.flags.writeable
    with pytest.raises(ValueError):
        d[0] = 5.0
