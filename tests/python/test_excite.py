"""Excitation missions (mvp_gnc.tuning.excite, ``mvp-gnc excite``): the levels within the vehicle's
limits, the three signals, the written mission and its setpoint_schedule behavior flown by the
simulator, and a short flown mission identified within the 5 % figures."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import yaml

import mvp_gnc
from mvp_gnc import missions
from mvp_gnc.tuning import excite

from conftest import EXAMPLES

ALPHA = EXAMPLES / "alpha" / "vehicle.yaml"
BLUEROV = EXAMPLES / "bluerov2_heavy" / "vehicle.yaml"


def test_levels_are_the_steady_speeds_the_thrusters_give():
    v = mvp_gnc.load_vehicle(str(ALPHA))
    lo, hi = excite.wrench_limits(v, "u")
    # ALPHA's one surge thruster, limits -30 .. 50 N along the body x axis.
    assert lo == pytest.approx(-30.0, rel=0.02) and hi == pytest.approx(50.0, rel=0.02)
    s_lo, s_hi = excite.speed_limits(v, "u")
    h = v.hydrodynamics
    dl, dq = np.asarray(h.linear_damping)[0, 0], np.asarray(h.quadratic_damping)[0, 0]
    assert dl * s_hi + dq * s_hi * abs(s_hi) == pytest.approx(hi, rel=1e-9)  # damping balances thrust
    assert dl * s_lo + dq * s_lo * abs(s_lo) == pytest.approx(lo, rel=1e-9)
    levels = excite.excitation_levels(v, ["u", "yaw", "z"], fraction=0.5, hold={"z": 3.0})
    assert levels["u"] == pytest.approx((0.5 * s_lo, 0.5 * s_hi))
    assert levels["yaw"] == (-1.2, 1.2) and levels["z"] == (2.0, 4.0)
    with pytest.raises(ValueError, match=r"ranges.u = \(0.2, 9\): expected low < high within the vehicle's "
                                         r"steady speeds"):
        excite.excitation_levels(v, ["u"], ranges={"u": (0.2, 9.0)})
    with pytest.raises(ValueError, match=r"ranges.z = \(0.1, 2\): expected depths >= 0.5 m"):
        excite.excitation_levels(v, ["z"], ranges={"z": (0.1, 2.0)})


@pytest.mark.parametrize("signal", excite.SIGNALS)
def test_signals_stay_within_the_levels_and_cover_them(signal):
    v = mvp_gnc.load_vehicle(str(BLUEROV))
    ex = excite.excitation_schedule(v, ["u", "heave", "r"], signal=signal, duration_s=120.0, seed=3)
    assert ex.dofs == ["u", "w", "r"] and ex.mode == "velocity"
    assert ex.identified_dofs() == ["u", "w", "r"]
    assert np.all(np.diff(ex.times_s) > 0) and ex.times_s[0] == 0.0
    assert ex.duration_s == pytest.approx(excite.SETTLE_S + 120.0)
    assert np.all(ex.values[0] == 0.0)  # at rest while it settles
    body = ex.values[1:]
    for j, d in enumerate(ex.dofs):
        lo, hi = ex.levels[d]
        assert lo < 0 < hi
        assert np.all(body[:, j] >= lo - 1e-9) and np.all(body[:, j] <= hi + 1e-9), d
        assert np.ptp(body[:, j]) > 0.6 * (hi - lo), d  # the range is used
    if signal == "prbs":
        for j, d in enumerate(ex.dofs):  # binary at the ends, the DOFs not in step with each other
            assert set(np.round(body[:, j], 9)) == set(np.round(ex.levels[d], 9))
        assert abs(np.corrcoef(body[:, 0], body[:, 1])[0, 1]) < 0.3
    if signal == "steps":
        holds = np.diff(ex.times_s[1:-1])
        assert holds.min() >= 0.6 * 6.0 - 1e-9 and holds.max() <= 1.4 * 6.0 + 1e-9
    if signal == "multisine":
        assert ex.interpolation == "linear"
        assert abs(np.corrcoef(body[:, 0], body[:, 2])[0, 1]) < 0.3  # no shared frequency


def test_cli_writes_a_mission_that_loads(tmp_path):
    out = tmp_path / "mission.yaml"
    proc = subprocess.run([sys.executable, "-m", "mvp_gnc", "excite", str(ALPHA), "--dofs", "u,yaw",
                           "--out", str(out), "--signal", "prbs", "--duration", "60"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "--dofs u --dofs r" in proc.stdout
    m = missions.load_mission(out)  # the strict loader: the behavior's parameters checked
    doc = yaml.safe_load(out.read_text())
    b = doc["behaviors"]["schedule"]
    assert b["type"] == "setpoint_schedule" and b["dofs"] == ["u", "yaw"]
    assert len(b["times_s"]) == len(b["values"]) and all(len(r) == 2 for r in b["values"])
    assert doc["states"]["excite"]["mode"] == "flight" and doc["states"]["excite"]["hold"] == {"z": 3.0, "pitch": 0.0}
    assert (out.parent / doc["vehicle"]).resolve() == ALPHA.resolve()
    assert m.simulation["duration_s"] == pytest.approx(b["times_s"][-1] + 6.0)
    assert out.read_text().startswith("# Excitation mission for identification: prbs of u, yaw")
    # Bad input names it.
    for args, message in ((["--dofs", "u,roll_rate"], "dofs = roll_rate: not a DOF name"),
                          (["--dofs", "u,p"], "dofs = u,p: no control mode sets them all"),
                          (["--dofs", "u", "--range", "u=0.2:9"], "ranges.u = (0.2, 9): expected low < high"),
                          (["--dofs", "u", "--signal", "chirp"], "invalid choice: 'chirp'")):
        proc = subprocess.run([sys.executable, "-m", "mvp_gnc", "excite", str(ALPHA), "--out", str(out), *args],
                              capture_output=True, text=True)
        assert proc.returncode != 0 and message in proc.stderr, (args, proc.stderr)


def test_a_bad_schedule_is_refused_at_mission_load(tmp_path):
    doc, _ = excite.excitation_mission(ALPHA, ["u"], duration_s=30.0, mission_dir=tmp_path)
    doc["behaviors"]["schedule"]["times_s"][3] = doc["behaviors"]["schedule"]["times_s"][2]
    doc["behaviors"]["schedule"]["values"].pop()
    with pytest.raises(mvp_gnc.ConfigError) as err:
        missions.write_mission(doc, tmp_path / "bad.yaml")
    text = str(err.value)
    assert "behaviors.schedule.times_s[3] = " in text and "expected finite times >= 0 that increase" in text
    assert "behaviors.schedule.values = " in text and "expected one row per time" in text


def test_a_short_flown_excitation_is_identified_within_five_percent(tmp_path):
    """The written mission flown by the simulator (helm, EKF on noisy sensors), its log read as a
    vehicle's (estimate and thruster commands) and identified: inertia and damping force within 5 %."""
    from mvp_gnc import tuning
    from mvp_gnc.analysis import logs
    from mvp_gnc.tuning import figures

    if not getattr(mvp_gnc._core, "HAVE_TUNING", False):
        pytest.skip("mvp_gnc built without Ceres (tuning off)")
    path, ex = excite.write_excitation_mission(BLUEROV, ["u", "w"], tmp_path / "excite.yaml",
                                               signal="prbs", duration_s=120.0, seed=4)
    res = missions.run_mission(path, navigation="ekf", nav_seed=4)
    log = res.log
    # The helm's schedule set the setpoints: at mid-bit times they are the schedule's values.
    cols = log.columns()
    t = np.asarray(cols["time_s"])
    owner = np.asarray(cols["owner.u"])
    assert (owner[(t > 1) & (t < ex.duration_s - 1)] == "schedule").all()
    assert (owner[t > ex.duration_s + 1] == "hold").all()  # then the settle state's hold
    sp = np.asarray(cols["setpoint.u"], dtype=float)
    for k in range(2, 12):  # mid-bit: the schedule's row
        assert sp[np.argmin(abs(t - ex.times_s[k] - 1.0))] == pytest.approx(ex.values[k, 0], rel=1e-5)  # 6 digits
    v = mvp_gnc.load_vehicle(str(BLUEROV))
    sig = logs.read_project_log(log.to_csv(tmp_path / "log.csv"), v)
    ident = tuning.identify([sig], v, [[d] for d in ex.identified_dofs()])
    speeds = figures.CASES["bluerov2_heavy"]["speeds"]
    for g in ident.groups:
        m = g.result.model
        d = g.dofs[0]
        want = figures.truth(v, d)
        assert m.inertia[0] == pytest.approx(want["inertia"], rel=0.05), d
        for s in speeds[d]:
            assert tuning.damping_force(m.linear_damping[0], m.quadratic_damping[0], s) == pytest.approx(
                tuning.damping_force(want["linear_damping"], want["quadratic_damping"], s), rel=0.05), (d, s)
