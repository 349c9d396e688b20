"""The Python face of the controller, and the numpy reference (tests/oracles/numpy_pid.py) against C++."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
sys.path.insert(0, str(REPO / "tests" / "oracles"))
from numpy_pid import DOF_NAMES, NumpyController, NumpyPid  # noqa: E402


@pytest.fixture
def alpha():
    """ALPHA with MVP's published gains in every mode (the example carries retuned ones)."""
    text = (EXAMPLES / "alpha" / "vehicle.yaml").read_text()
    mvp = {"flight": {"z": "{p: 10.0, i: 0.1, d: 20.0, integral_limit: 20.0}",
                      "u": "{p: 10.0, i: 5.0, d: 5.0, integral_limit: 30.0}",
                      "yaw": "{p: 15.0, i: 1.0, d: 10.0, integral_limit: 20.0}"},
           "hold3": {"x": "{p: 2.5, i: 1.0, d: 5.0, integral_limit: 10.0}",
                     "y": "{p: 2.5, i: 1.0, d: 5.0, integral_limit: 10.0}",
                     "z": "{p: 10.0, i: 1.0, d: 5.0, integral_limit: 20.0}",
                     "pitch": "{p: 10.0, i: 0.01, d: 5.0, integral_limit: 20.0}",
                     "yaw": "{p: 10.0, i: 0.2, d: 5.0, integral_limit: 20.0}"},
           "teleop": {"u": "{p: 1.0, i: 3.0, d: 5.0, integral_limit: 10.0}",
                      "q": "{p: 2.0, i: 0.5, d: 3.0, integral_limit: 20.0}",
                      "r": "{p: 2.0, i: 0.5, d: 3.0, integral_limit: 20.0}"}}
    lines, mode = [], None
    for line in text.splitlines():
        if line.startswith("  ") and not line.startswith("   "):
            mode = line.strip().split(":")[0]
        key = line.strip().split(":")[0]
        if mode in mvp and line.startswith("    ") and key in mvp[mode]:
            line = f"    {key}: {mvp[mode][key]}"
        lines.append(line)
    vehicle = mvp_gnc.load_vehicle_string("\n".join(lines) + "\n")
    assert vehicle.mode("flight").gains["u"].i == 5.0
    assert vehicle.mode("hold3").gains["x"].i == 1.0 and vehicle.mode("teleop").gains["u"].p == 1.0
    return vehicle


def _close(a, b, tol=1e-12):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.all(np.abs(a - b) <= tol * (1.0 + np.abs(b)))


def _random_dt(rng):
    r = rng.random()
    if r < 0.02:
        return float(rng.choice([0.0, -0.05, math.nan]))  # fallback
    if r < 0.04:
        return 2.5  # > max_dt_s: restart
    return float(rng.uniform(1e-3, 0.2))


def test_numpy_pid_matches_cpp_pid_over_1000_random_steps():
    rng = np.random.default_rng(7)
    # Six loops covering: angle or not, measured rate or finite difference, limits, a pure I loop,
    # no integrator, back-calculation off.
    cases = [
        dict(p=2.0, i=0.8, d=0.5, integral_limit=3.0, output_limit=4.0, angle=False, rate=False, c=1.0),
        dict(p=1.0, i=0.3, d=0.0, integral_limit=np.inf, output_limit=2.0, angle=True, rate=False, c=1.0),
        dict(p=5.0, i=1.0, d=2.0, integral_limit=10.0, output_limit=6.0, angle=True, rate=True, c=0.5),
        dict(p=0.0, i=2.0, d=0.0, integral_limit=5.0, output_limit=1.5, angle=False, rate=True, c=1.0),
        dict(p=3.0, i=0.0, d=1.0, integral_limit=np.inf, output_limit=np.inf, angle=False, rate=False, c=1.0),
        dict(p=1.5, i=0.7, d=0.2, integral_limit=2.0, output_limit=3.0, angle=False, rate=False, c=0.0),
        # conditional integration (no tracking), with and without an output limit
        dict(p=2.0, i=0.8, d=0.5, integral_limit=3.0, output_limit=4.0, angle=False, rate=True, c=1.0,
             aw="conditional"),
        dict(p=1.0, i=0.3, d=0.1, integral_limit=np.inf, output_limit=np.inf, angle=True, rate=False,
             c=1.0, aw="conditional"),
    ]
    cpp, ref = [], []
    for k in cases:
        aw = k.get("aw", "back_calculation")
        s = mvp_gnc.PidSettings(derivative_filter_s=0.04, back_calculation_gain=k["c"], max_dt_s=1.0,
                                angle=k["angle"], anti_windup=getattr(mvp_gnc.AntiWindup, aw))
        cpp.append(mvp_gnc.Pid(p=k["p"], i=k["i"], d=k["d"], integral_limit=k["integral_limit"],
                               output_limit=k["output_limit"], settings=s))
        ref.append(NumpyPid(k["p"], k["i"], k["d"], k["integral_limit"], k["output_limit"],
                            angle=k["angle"], use_rate=k["rate"], derivative_filter_s=0.04,
                            back_calculation_gain=k["c"], max_dt_s=1.0, anti_windup=aw))
    worst = 0.0
    frozen = integrated = 0  # conditional loops: steps that skipped / did the integration
    sp = np.zeros(len(cases))
    for step in range(1000):
        dt = _random_dt(rng)
        if rng.random() < 0.05:
            sp = rng.uniform(-4, 4, len(cases))
        y = rng.uniform(-4, 4, len(cases))
        rate = rng.normal(0, 1, len(cases))
        ff = rng.normal(0, 0.3, len(cases))
        for j, k in enumerate(cases):
            o = cpp[j].step(sp[j], y[j], dt, ff[j], rate[j] if k["rate"] else None)
            u = ref[j].step(sp[j:j + 1], y[j:j + 1], dt, ff[j:j + 1], rate[j:j + 1])
            assert _close(o.output, u[0]), (step, j, o.output, u[0])
            assert _close(o.unsaturated, ref[j].unsaturated[0]), (step, j)
            assert _close(cpp[j].integral, ref[j].integral[0]), (step, j)
            assert str(o.status) == ref[j].status, (step, j, o.status, ref[j].status)
            worst = max(worst, abs(o.output - u[0]))
            if k.get("aw") and not o.restarted and o.status != mvp_gnc.Status.fallback:
                frozen += int(ref[j].frozen[0])
                integrated += int(not ref[j].frozen[0])
            r = rng.random()
            if r < 0.7:  # the actuators achieve a clipped (sometimes much smaller) value
                a = float(np.clip(o.output, -rng.uniform(0.5, 3), rng.uniform(0.5, 3)))
                cpp[j].feedback(a)
                ref[j].feedback([a])
            # else: no feedback this cycle (the own limited output is used)
    assert worst <= 1e-12
    assert frozen > 100 and integrated > 100, (frozen, integrated)


@pytest.mark.parametrize("mode,restoring", [("flight", True), ("hold3", False), ("teleop", True)])
def test_numpy_controller_matches_cpp_controller(alpha, mode, restoring):
    rng = np.random.default_rng(11)
    settings = mvp_gnc.ControllerSettings(restoring_feedforward=restoring)
    c = mvp_gnc.Controller(alpha, settings)
    c.set_mode(mode)
    ref = NumpyController(alpha, mode, restoring_feedforward=restoring)
    sp = rng.normal(0, 1, 12)
    c.set_setpoint(sp)
    ref.set_setpoint(sp)
    for step in range(1000):
        dt = _random_dt(rng)
        state = rng.normal(0, 0.8, 12)
        o = c.step(state, dt)
        tau = ref.step(state, dt)
        assert _close(o.tau, tau), (step, o.tau - tau)
        if rng.random() < 0.8:
            achieved = o.tau * rng.uniform(0.3, 1.0, 12)
            c.feedback(achieved)
            ref.feedback(achieved)
        if rng.random() < 0.05:
            sp = rng.normal(0, 1, 12)
            c.set_setpoint(sp)
            ref.set_setpoint(sp)


def test_controller_python_surface(alpha):
    c = mvp_gnc.Controller(alpha)
    assert c.modes == ["flight", "hold3", "teleop"]
    assert c.mode == "flight" and c.dofs == ["z", "pitch", "yaw", "u"]
    c.set_setpoint({"depth": 5.0, "heading": 0.3, "surge": 1.0})  # aliases
    sp = c.setpoint
    assert sp[DOF_NAMES.index("z")] == 5.0 and sp[DOF_NAMES.index("yaw")] == 0.3
    assert sp[DOF_NAMES.index("u")] == 1.0
    c.set_setpoint({"pitch": 0.1})  # a dict changes only its DOFs
    assert c.setpoint[DOF_NAMES.index("z")] == 5.0
    o = c.step(np.zeros(12), 0.1)
    assert isinstance(o.tau, np.ndarray) and o.tau.shape == (12,)
    assert o.status == mvp_gnc.Status.ok and o.dofs == ["z", "pitch", "yaw", "u"]
    assert o.tau[DOF_NAMES.index("z")] == pytest.approx(10.0 * 5.0)
    assert o.tau[DOF_NAMES.index("x")] == 0.0
    c.feedback(o.tau)
    bad = c.step(np.zeros(12), 0.0)
    assert bad.status == mvp_gnc.Status.fallback and not bad.tau.any()
    c.set_mode("hold3")
    assert c.mode_index == 1
    c.set_mode(0)
    assert c.mode == "flight"


def test_controller_errors(alpha):
    c = mvp_gnc.Controller(alpha)
    with pytest.raises(ValueError, match=r"state = shape \(11,\): expected shape \(12,\)"):
        c.step(np.zeros(11), 0.1)
    with pytest.raises(ValueError, match="achieved"):
        c.feedback(np.zeros((12, 1)))
    with pytest.raises(ValueError, match="setpoint"):
        c.set_setpoint(np.zeros(3))
    with pytest.raises(ValueError, match=r"defined: flight, hold3, teleop"):
        c.set_mode("cruise")
    with pytest.raises(ValueError, match="mode index"):
        c.set_mode(9)
    with pytest.raises(ValueError, match="bogus"):
        c.set_setpoint({"bogus": 1.0})
    with pytest.raises(mvp_gnc.ConfigError, match="max_dt_s"):
        mvp_gnc.ControllerSettings(max_dt_s=0.0)


def test_pid_python_surface():
    pid = mvp_gnc.Pid(p=2.0, i=0.5, d=0.0, integral_limit=0.3)
    o = pid.step(1.5, 0.5, 0.1)
    assert o.output == 2.0 and o.restarted and o.status == mvp_gnc.Status.ok
    for _ in range(50):
        pid.step(1.0, 0.0, 0.1)
    assert pid.integral == 0.3
    assert mvp_gnc.Pid(p=10, i=5, d=5).tracking_gain == pytest.approx(1.0)
    wrapped = mvp_gnc.Pid(p=1.0, settings=mvp_gnc.PidSettings(angle=True))
    assert wrapped.step(math.radians(179), math.radians(-179), 0.1).error == pytest.approx(math.radians(-2))


def test_conditional_anti_windup_surface(alpha):
    """AntiWindup.conditional from Python: the integral freezes while the output falls short in the
    error's direction and integrates again once it is achieved (the numbers: tests/cpp/control)."""
    settings = mvp_gnc.PidSettings(anti_windup=mvp_gnc.AntiWindup.conditional)
    assert settings.anti_windup == mvp_gnc.AntiWindup.conditional and str(settings.anti_windup) == "conditional"
    assert str(mvp_gnc.PidSettings().anti_windup) == "back_calculation"
    pid = mvp_gnc.Pid(p=1.0, i=1.0, settings=settings)
    assert pid.tracking_gain == 0.0
    pid.step(1.0, 0.0, 0.1)
    pid.feedback(0.5)  # short of v = 1 while e = +1
    pid.step(1.0, 0.0, 0.1)
    assert pid.integral == 0.0
    pid.feedback(pid.last.output)  # achieved
    pid.step(1.0, 0.0, 0.1)
    assert pid.integral == pytest.approx(0.1, abs=1e-15)
    back = mvp_gnc.Pid(p=1.0, i=1.0)  # the default tracks Kt·dt of the shortfall away instead
    back.step(1.0, 0.0, 0.1)
    back.feedback(0.5)
    back.step(1.0, 0.0, 0.1)
    assert back.integral == pytest.approx(0.1 - 0.1 * 0.5)
    cs = mvp_gnc.ControllerSettings(anti_windup=mvp_gnc.AntiWindup.conditional)
    c = mvp_gnc.Controller(alpha, cs)
    assert c.settings.anti_windup == mvp_gnc.AntiWindup.conditional
    assert c.pid(mvp_gnc.Dof.z).settings.anti_windup == mvp_gnc.AntiWindup.conditional
