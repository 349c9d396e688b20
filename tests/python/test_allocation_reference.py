"""The Ipopt reference for articulated allocation (mvp_gnc._core.reference) from Python: shapes checked,
dict outputs, and the smoke run of bench/allocation_reference.py with its numbers asserted."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import EXAMPLES, REPO

import mvp_gnc
from mvp_gnc import _core

pytestmark = pytest.mark.skipif(not getattr(_core, "HAVE_REFERENCE", False),
                                reason="built without Ipopt")


@pytest.fixture(scope="module")
def vehicle():
    return mvp_gnc.load_vehicle(EXAMPLES / "articulated_auv" / "vehicle.yaml")


def test_run_returns_arrays_and_meets_a_reachable_demand(vehicle) -> None:
    ref = _core.reference.ArticulatedReference(vehicle, _core.reference.ReferenceSettings(horizon=3))
    tau = np.zeros((6, 12))
    tau[:, 6] = 30.0  # u: both stern thrusters at 15 N
    out = ref.run(tau, "flight5", dt=0.1)
    assert out["forces_N"].shape == (6, 4)
    assert out["servo_angles_rad"].shape == (6, 4)
    assert out["wrench_achieved"].shape == (6, 12)
    assert out["weighted_error"].shape == (6,)
    assert out["max_error"] < 1e-6
    np.testing.assert_allclose(out["forces_N"][:, 2:], 15.0, atol=1e-4)
    assert out["windows"] == 6 and out["unsolved_windows"] == 0
    assert ref.force_limits(2) == (-25.0, 25.0)  # reversible by default
    assert _core.reference.ArticulatedReference(
        vehicle, _core.reference.ReferenceSettings(thrust="forward_only")).force_limits(2) == (0.0, 25.0)


def test_shapes_and_settings_are_checked(vehicle) -> None:
    ref = _core.reference.ArticulatedReference(vehicle)
    with pytest.raises(ValueError, match=r"wrenches = shape \(5, 11\)"):
        ref.run(np.zeros((5, 11)), "flight5")
    with pytest.raises(ValueError, match="attitudes"):
        ref.run(np.zeros((5, 12)), "flight5", attitudes=np.zeros((4, 3)))
    with pytest.raises(ValueError, match="initial_angles_rad"):
        ref.run(np.zeros((5, 12)), "flight5", initial_angles_rad=np.zeros(3))
    with pytest.raises(ValueError, match="dt_s"):
        ref.run(np.zeros((5, 12)), "flight5", dt=0.0)
    with pytest.raises(ValueError, match="settings.horizon"):
        _core.reference.ArticulatedReference(vehicle, _core.reference.ReferenceSettings(horizon=0))
    with pytest.raises(ValueError, match="thrust = backwards"):
        _core.reference.ReferenceSettings(thrust="backwards")


def test_solve_window_and_convex_run_agree_on_conventions(vehicle) -> None:
    ref = _core.reference.ArticulatedReference(vehicle)
    tau = np.zeros((3, 12))
    tau[:, 6] = 10.0
    tau[:, 2] = 5.0  # z, world frame
    plan = ref.solve_window(tau, ["u", "z", "roll", "pitch", "yaw"], angles_rad=np.zeros(4))
    assert plan["forces_N"].shape == (3, 4) and plan["solved"]
    rate = np.abs(np.diff(np.vstack([np.zeros(4), plan["servo_angles_rad"]]), axis=0))
    assert rate.max() <= 0.1 + 1e-6
    convex = _core.reference.run_convex(vehicle, tau, "flight5", dt=0.1)
    assert convex["windows"] == 0 and convex["forces_N"].shape == (3, 4)
    assert convex["max_rate_violation"] <= 1e-9


def test_manoeuvres_and_compare_records(vehicle) -> None:
    ms = _core.reference.articulated_auv_manoeuvres(cycles=10, dt=0.1)
    assert [m["name"] for m in ms] == ["steady_surge", "heave_step", "pitch_up", "roll_step",
                                       "yaw_reversal", "combined_sine", "surge_reversal"]
    assert all(m["wrenches"].shape == (10, 12) for m in ms)
    recs = _core.reference.compare(vehicle, "flight5", manoeuvres=[ms[0], ms[-1]],
                                   settings=_core.reference.ReferenceSettings(horizon=2))
    assert [r["manoeuvre"] for r in recs] == ["steady_surge", "surge_reversal"]
    assert recs[0]["ratio_rms"] == 1.0  # both exact
    assert recs[1]["reference_rms"] < 1e-6 < recs[1]["convex_rms"]  # backing up needs reverse thrust
    assert math.isinf(recs[1]["ratio_rms"])


def test_bench_smoke_numbers(tmp_path) -> None:
    out_json = tmp_path / "records.json"
    out = subprocess.run([sys.executable, str(REPO / "bench" / "allocation_reference.py"), "--smoke",
                          "--json", str(out_json)], capture_output=True, text=True, timeout=600)  # hang guard only
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    for name in ("steady_surge", "heave_step", "pitch_up", "roll_step", "yaw_reversal", "combined_sine",
                 "surge_reversal", "lost_%", "reverse_%", "convexif_%"):
        assert name in text, text
    recs = json.loads(out_json.read_text())
    assert len(recs) == 7
    by = {r["manoeuvre"]: r for r in recs}
    for r in recs:
        slack = 1e-6 * (1.0 + r["demand_rms"])
        assert r["reference_rms"] <= r["convex_rms"] + slack, r
        assert r["forward_rms"] <= r["convex_rms"] + slack, r
        assert r["reference_rms"] <= r["forward_rms"] + slack, r
        assert r["max_rate_violation"] <= 1e-6 and r["max_force_violation"] <= 1e-6, r
        assert r["max_angle_violation"] <= 1e-6, r
        assert r["unsolved_windows"] == 0, r
    # Nothing to give up on a reachable steady demand; everything on backing up without reverse thrust.
    assert by["steady_surge"]["convex_max"] < 1e-6 and by["steady_surge"]["reference_max"] < 1e-6
    assert by["surge_reversal"]["reference_rms"] < 1e-6
    assert by["surge_reversal"]["forward_rms"] > 0.5 * by["surge_reversal"]["convex_rms"]
    # Preview with a rate-limited servo: the forward-only reference beats the one-step fan on a step.
    assert by["pitch_up"]["forward_rms"] < 0.5 * by["pitch_up"]["convex_rms"]
