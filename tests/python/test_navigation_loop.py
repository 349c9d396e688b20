"""Navigation in the closed loop: the controller and helm act on the EKF's estimate, the
log carries it, the survey missions complete on it, and the drift / consistency tools give their
figures on reduced runs."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc
from mvp_gnc import missions
from mvp_gnc.analysis import nav_consistency, nav_drift
from mvp_gnc import sim as msim
from mvp_gnc.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def alpha() -> mvp_gnc.Vehicle:
    return mvp_gnc.load_vehicle(str(EXAMPLES / "alpha" / "vehicle.yaml"))


def _fly(vehicle, seed: int, navigation: str = "ekf") -> msim.SimLog:
    initial = np.zeros(12)
    initial[2] = 5.0
    events = [msim.Event(0.0, "flight", {"z": 5.0, "u": 0.5, "yaw": 0.0, "pitch": 0.0}),
              msim.Event(10.0, None, {"yaw": math.pi / 2, "z": 6.0})]
    return msim.run(vehicle, 60.0, events=events, initial_state=initial, mode="flight",
                    physics_rate_Hz=200.0, navigation=navigation, nav_seed=seed, seabed_depth_m=30.0)


def test_controller_flies_on_the_estimate(alpha) -> None:
    log = _fly(alpha, seed=3)
    df = log.to_dataframe()
    est = [f"est.{d}" for d in mvp_gnc.DOF_NAMES]
    assert set(est + ["nav.std_n_m", "nav.nees", "status.nav", "nav.accepted", "nav.rejected"]) <= set(df.columns)
    # The TRUE state reaches the step (depth within 10 cm, heading within 3 deg) ...
    assert abs(log.true("z")[-1] - 6.0) < 0.10
    assert abs(np.angle(np.exp(1j * (log.true("yaw")[-1] - math.pi / 2)))) < math.radians(3.0)
    # ... and the estimate it flew on stays near the truth and inside its covariance.
    e = msim.nav_error(log)
    assert {"nav_horizontal_rms_m", "nav_horizontal_final_m", "nav_depth_rms_m", "nav_heading_rms_deg"} <= set(e)
    # Mostly the initial position error the filter cannot observe without a fix (0.5 m 1-sigma per
    # axis): seeds 0-7 give 0.32-1.23 m, mean 0.79 m (0.76 m before the sensor-error states); this
    # seed 1.06 m (0.995 m before). The NEES below checks it against the covariance.
    assert e["nav_horizontal_rms_m"] < 1.25
    assert e["nav_depth_rms_m"] < 0.05
    assert e["nav_heading_rms_deg"] < 1.5
    assert e["nav_position_nees_mean"] < 16.3   # 99.9 % chi-square(3)
    assert e["nav_updates_accepted"] > 1000
    assert log.estimate("yaw").shape == (len(log.time_s),)
    counts = log.loop.navigation_counts
    assert counts["sensors"]["dvl"]["accepted"] > 200 and counts["sensors"]["attitude"]["accepted"] > 2000
    assert 0.3 < counts["nis_mean"] < 3.0


def test_same_seed_same_run_other_seed_other_noise(alpha) -> None:
    a, b, c = _fly(alpha, 1), _fly(alpha, 1), _fly(alpha, 2)
    np.testing.assert_array_equal(a.raw["nav_state"], b.raw["nav_state"])
    assert not np.array_equal(a.raw["nav_state"], c.raw["nav_state"])
    truth = _fly(alpha, 1, navigation="truth")
    assert "nav_state" not in truth.raw and "est.x" not in truth.columns()
    with pytest.raises(ValueError, match="navigation='truth'"):
        truth.estimate("x")


def test_bad_navigation_settings_name_the_field(alpha) -> None:
    with pytest.raises(ValueError, match="navigation = gyro: expected ekf or truth"):
        msim.run(alpha, 1.0, navigation="gyro")
    with pytest.raises(ValueError, match="nav_initialisation = magic"):
        msim.run(alpha, 1.0, navigation="ekf", nav_initialisation="magic")
    with pytest.raises(mvp_gnc.ConfigError, match="sensors.imu.preset = navy"):
        msim.run(alpha, 1.0, navigation="ekf", imu_preset="navy")
    with pytest.raises(ValueError, match="navigation.initialisation = gps"):   # starts 2 m deep
        msim.run(alpha, 1.0, navigation="ekf", nav_initialisation="gps")
    with pytest.raises(ValueError, match="initial_position_std_m"):
        msim.run(alpha, 1.0, navigation="ekf", initial_position_std_m=[1.0, 2.0])


def test_gps_initialisation_at_the_surface(alpha) -> None:
    log = msim.run(alpha, 5.0, initial_state=np.zeros(12), navigation="ekf", nav_initialisation="gps",
                   seabed_depth_m=30.0)
    e = msim.nav_error(log)
    assert e["nav_horizontal_max_m"] < 3.0     # the fix's own noise, no prior


def _seeded(vehicle: str, seeds: int) -> list[dict]:
    """The example survey of `vehicle` on the EKF (the default), one summary per sensor seed."""
    mission = missions.load_mission(EXAMPLES / vehicle / "survey.yaml")
    return [missions.run_mission(mission, nav_seed=seed).summary for seed in range(seeds)]


def _meets_the_goals(runs: list[dict], waypoints: int) -> None:
    """The issue's goals against the TRUE state, flying on the estimate: every waypoint, depth RMS
    < 0.1 m and the spike criterion (switch peak < 2 × tracking peak) on every seed; cross-track RMS
    < 0.5 m on seed 0 (the README's run) and in the mean over the seeds (single seeds carry the
    navigation's heading error: docs/missions.md)."""
    for r in runs:
        assert r["navigation"] == "ekf" and r["final_state"] == "finished"
        assert r["waypoints_reached"] == r["waypoints_total"] == waypoints
        assert r["depth_rms_m"] < 0.1 and r["thrust_change_ratio"] < 2.0
        assert r["nav_sensors"]["gps"]["accepted"] > 100     # the fixes before the dive were fused
    assert runs[0]["cross_track_rms_m"] < 0.5
    assert np.mean([r["cross_track_rms_m"] for r in runs]) < 0.5


def test_alpha_survey_meets_the_goals_on_the_ekf() -> None:
    """ALPHA's lawnmower (MEMS IMU + AHRS, A50 DVL, GPS awash at the start and at each surfacing):
    seed 0 0.21 m cross-track, 0.024 m depth; 8 seeds mean 0.26 m (worst 0.51 m, the AHRS heading
    bias before the filter has learnt it at a surfacing)."""
    runs = _seeded("alpha", 8)
    _meets_the_goals(runs, 5)
    s = runs[0]
    assert s["nav_horizontal_rms_m"] < 0.5
    assert s["nav_horizontal_final_m"] < 1.0
    assert s["nav_depth_rms_m"] < 0.05
    assert s["nav_heading_rms_deg"] < 1.0


def test_articulated_survey_meets_the_goals_on_the_ekf() -> None:
    """The paper's survey as the README runs it: 30 s of GPS fixes awash, then 5 legs on the
    tactical IMU + A50 DVL (no magnetic heading): seed 0 0.43 m cross-track, 0.036 m depth; 12
    seeds mean 0.44 m (0.22–0.71 m: the initial heading error, 0.57° 1σ, that the gyro keeps
    underwater, about sin(0.57°) × 90 m at the far end)."""
    runs = _seeded("articulated_auv", 12)
    _meets_the_goals(runs, 5)
    assert runs[0]["nav_horizontal_rms_m"] < 0.75


def test_short_articulated_survey_on_the_ekf(tmp_path: Path) -> None:
    """The helm's short survey (tests/python/test_missions.py) on the EKF's estimate: tactical IMU,
    A50 DVL, no AHRS, no GPS underwater; the estimate starts 0.5 m (1σ) off and cannot learn that
    offset, so the cross-track error against the truth is the helm's own plus the navigation's."""
    from test_missions import SHORT
    path = tmp_path / "short.yaml"
    path.write_text(SHORT.format(vehicle=(EXAMPLES / "articulated_auv" / "vehicle.yaml").resolve()))
    s = missions.run_mission(path).summary
    assert s["navigation"] == "ekf"
    assert s["waypoints_reached"] == s["waypoints_total"] == 3
    assert s["final_state"] == "surface"
    assert s["cross_track_rms_m"] < 1.5 and s["depth_rms_m"] < 0.1
    assert s["nav_horizontal_rms_m"] < 1.5 and s["nav_depth_rms_m"] < 0.02
    assert s["nav_heading_rms_deg"] < 1.0
    assert s["nav_position_nees_mean"] < 16.3


def test_sim_cli_nav_flag(tmp_path: Path, capsys) -> None:
    mission = EXAMPLES / "articulated_auv" / "survey.yaml"
    assert main(["sim", str(mission), "--out", str(tmp_path / "t"), "--no-plots", "--duration", "20",
                 "--nav", "truth"]) == 0
    truth = json.loads((tmp_path / "t" / "summary.json").read_text())
    assert truth["navigation"] == "truth" and not any(k.startswith("nav_") for k in truth)
    assert main(["sim", str(mission), "--out", str(tmp_path / "e"), "--no-plots", "--duration", "20"]) == 0
    ekf = json.loads((tmp_path / "e" / "summary.json").read_text())
    assert ekf["navigation"] == "ekf" and ekf["nav_horizontal_rms_m"] < 1.5  # seed 0 starts 1.2 m off
    assert "nav_horizontal_rms_m" in capsys.readouterr().out
    df = msim.read_log(tmp_path / "e" / "log.parquet")
    assert "est.yaw" in df.columns


def test_nav_tools_help(capsys) -> None:
    for cmd in ("nav-drift", "nav-consistency"):
        with pytest.raises(SystemExit):
            main([cmd, "--help"])
        assert "--seeds" in capsys.readouterr().out or cmd == "nav-consistency"


def test_drift_reduced_meets_the_goal() -> None:
    """A reduced drift study (300 m, 2 seeds; the full one: docs/navigation.md): the goal pair
    (tactical + 0.2 % DVL) under 1 % of distance, MEMS + A50 under 5 %."""
    summary, runs = nav_drift.study(EXAMPLES / "alpha" / "vehicle.yaml", seeds=2, distance_m=300.0,
                                    pairs=[("tactical", "dvl_0p2"), ("mems", "a50")],
                                    paths=["transect"], progress=False)
    row = summary.set_index(["imu", "dvl"])
    assert row.loc[("tactical", "dvl_0p2"), "drift_pct"] < 1.0
    assert row.loc[("mems", "a50"), "drift_pct"] < 5.0
    assert summary["reached"].all()
    for r in runs:
        assert r["distance_m"] > 280.0


def test_consistency_reduced() -> None:
    """12 seeded 120 s runs (the figures: 50, docs/navigation.md) with the sensors' constant errors
    zeroed: the time-averaged position NEES and the NIS per dimension (over every innovation, the
    gated ones too) inside their 95 % chi-square bounds."""
    res = nav_consistency.monte_carlo(mvp_gnc.load_vehicle(str(EXAMPLES / "alpha" / "vehicle.yaml")),
                                      runs=12, duration_s=120.0, sensor_constant_errors=False,
                                      progress=False)
    assert res["nees_ok"] and res["nis_ok"], res


@pytest.mark.parametrize("vehicle", ["alpha", "articulated_auv"])
def test_consistency_reduced_with_the_preset_sensors(vehicle: str) -> None:
    """10 seeded 120 s runs with the vehicles' PRESET sensors (A50 1 % scale, MEMS AHRS 1° heading bias
    on ALPHA; tactical IMU without AHRS on the articulated AUV), now filter states: the position
    ANEES and the NIS per dimension inside their 95 % bounds. Before the sensor-error states (and
    the IMU's ω̇ × r term) ALPHA's NIS was 0.72 and the articulated AUV's ANEES 4.3."""
    res = nav_consistency.monte_carlo(mvp_gnc.load_vehicle(str(EXAMPLES / vehicle / "vehicle.yaml")),
                                      runs=10, duration_s=120.0, progress=False)
    assert res["nees_ok"] and res["nis_ok"], res
