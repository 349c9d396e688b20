"""The Python face of navigation: geodesy, measurement structs with checked shapes, the EKF (numbers
from a short simulated run), health table, settings from a vehicle, the bench driver smoke run."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import mvp_gnc
from mvp_gnc import navigation as nav
from conftest import REPO

G = 9.80665


def test_local_ned_round_trip_and_known_value() -> None:
    ned = nav.LocalNed(45.0, 10.0, 0.0)
    np.testing.assert_allclose(ned.to_ned(45.0, 10.0, 100.0), [0.0, 0.0, -100.0], atol=1e-8)
    p = ned.to_ned(45.001, 10.002, -20.0)
    assert p[0] == pytest.approx(111.13, abs=0.05)  # 0.001° of latitude at 45°: 111.13 m
    np.testing.assert_allclose(ned.to_geodetic(p), [45.001, 10.002, -20.0], atol=1e-9)
    many = ned.to_ned_array(np.array([[45.0, 10.0, 1.0], [45.001, 10.002, -20.0]]))
    assert many.shape == (2, 3)
    np.testing.assert_allclose(many[1], p)
    with pytest.raises(ValueError, match="datum.lat_deg = 91"):
        nav.LocalNed(91.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"geodetic = shape \(3,\)"):
        ned.to_ned_array(np.zeros(3))


def test_measurement_shapes_are_checked() -> None:
    with pytest.raises(ValueError, match=r"angular_rate_rad_s = shape \(2,\): expected shape \(3,\)"):
        nav.ImuSample(0.0, [1.0, 2.0], [0.0, 0.0, 0.0])
    d = nav.DvlMeasurement(1.0, [0.5, 0.0, 0.0])
    assert d.valid == (True, True, True) and d.bottom_lock
    with pytest.raises(ValueError, match="velocity_m_s"):
        d.velocity_m_s = np.zeros(4)
    with pytest.raises(ValueError, match=r"covariance_m2 = shape \(3,\)"):
        nav.PositionFix(0.0, [0, 0, 0], np.ones(3))
    a = nav.AttitudeMeasurement(0.0, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(a.std_rad, [0.005, 0.005, 0.02])


def test_settings_validation_and_sensor_slots() -> None:
    s = nav.EkfSettings()
    s.gyro_noise_rad_s_sqrtHz = -1.0
    s.sensor("dvl").timeout_s = 0.0
    with pytest.raises(mvp_gnc.ConfigError) as err:
        nav.Ekf(s)
    paths = [i.path for i in err.value.issues]
    assert paths == ["ekf.gyro_noise_rad_s_sqrtHz", "ekf.sensors.dvl.timeout_s"]
    s = nav.EkfSettings()
    s.sensor(nav.NavSensor.gps).mask = (True, True, False)
    assert s.sensor("gps").mask == (True, True, False)
    with pytest.raises(ValueError, match="sensor = sonar"):
        s.sensor("sonar")
    assert s.datum is None
    s.datum = [55.7, 12.5, 0.0]
    np.testing.assert_allclose(s.datum, [55.7, 12.5, 0.0])


def test_presets() -> None:
    t = nav.EkfSettings.preset("tactical")
    assert np.degrees(t.gyro_bias_std_rad_s) * 3600 == pytest.approx(1.0, abs=0.01)
    # One source of truth: the filter's preset is the simulated unit of the same name.
    for name in ("mems", "tactical"):
        e, imu = nav.EkfSettings.preset(name), mvp_gnc.ImuSettings.preset(name)
        assert e.gyro_noise_rad_s_sqrtHz == imu.gyro_noise_rad_s_sqrtHz
        assert e.accel_noise_m_s2_sqrtHz == imu.accel_noise_m_s2_sqrtHz
        assert e.gyro_bias_std_rad_s == imu.gyro_turn_on_bias_rad_s
    assert t.gyro_noise_rad_s_sqrtHz == pytest.approx(np.radians(0.125) / 60.0)  # 3.6e-5
    with pytest.raises(mvp_gnc.ConfigError, match="ekf.preset = navy"):
        nav.EkfSettings.preset("navy")


def test_settings_from_vehicle_take_the_mounts(examples) -> None:
    vehicle = mvp_gnc.load_vehicle(str(examples / "alpha" / "vehicle.yaml"))
    s = nav.EkfSettings.from_vehicle(vehicle)
    mounts = {sensor.type.name: sensor.mount for sensor in vehicle.sensors}
    np.testing.assert_allclose(s.sensor("dvl").mount.position_m, mounts["dvl"].position_m)
    np.testing.assert_allclose(s.sensor("attitude").mount.rotation, mounts["ahrs"].rotation)
    np.testing.assert_allclose(s.imu_mount.position_m, mounts["imu"].position_m)


def _straight_run(ekf: nav.Ekf, seconds: float, speed: float, rng: np.random.Generator) -> np.ndarray:
    """A vehicle moving north at constant speed, level: exact IMU plus noise, DVL at 5 Hz."""
    n = int(round(seconds / 0.01))
    t = ekf.time_s + 0.01 * np.arange(1, n + 1)
    rates = rng.normal(0.0, 1e-4 / np.sqrt(0.01), (n, 3))
    forces = np.tile([0.0, 0.0, -G], (n, 1)) + rng.normal(0.0, 1e-3 / np.sqrt(0.01), (n, 3))
    for k in range(n):
        ekf.predict(nav.ImuSample(t[k], rates[k], forces[k]))
        if k % 20 == 19:
            v = np.array([speed, 0.0, 0.0]) + rng.normal(0.0, 0.01, 3)
            r = ekf.update_dvl(nav.DvlMeasurement(t[k], v, [0.01, 0.01, 0.01]))
            assert r.status == mvp_gnc.Status.ok, r
    return t


def test_ekf_dead_reckons_a_straight_line_within_its_covariance() -> None:
    rng = np.random.default_rng(3)
    ekf = nav.Ekf()
    ekf.initialise(nav.EkfInitialState(velocity_m_s=[1.0, 0.0, 0.0], position_std_m=[0.01] * 3,
                                       attitude_std_rad=[0.001] * 3))
    t = _straight_run(ekf, 20.0, 1.0, rng)
    err = ekf.position - np.array([t[-1], 0.0, 0.0])
    sigma = np.sqrt(np.diag(ekf.covariance)[:3])
    assert np.linalg.norm(err[:2]) < 0.5
    assert np.all(np.abs(err) < 4.0 * sigma), (err, sigma)
    assert ekf.covariance.shape == (18, 18)
    np.testing.assert_array_equal(ekf.covariance, ekf.covariance.T)
    s12 = ekf.state12
    assert s12.shape == (12,) and s12[6] == pytest.approx(1.0, abs=0.02)
    np.testing.assert_allclose(np.linalg.norm(ekf.quaternion_wxyz), 1.0)


def test_rejections_have_reasons_and_show_in_the_health_table() -> None:
    ekf = nav.Ekf()
    assert not ekf.predict(nav.ImuSample(0.01, [0, 0, 0], [0, 0, -G]))  # not initialised
    ekf.initialise(nav.EkfInitialState())
    ekf.predict(nav.ImuSample(0.01, [0, 0, 0], [0, 0, -G]))
    r = ekf.update_dvl(nav.DvlMeasurement(0.01, [np.nan, 0.0, 0.0]))
    assert r.status == mvp_gnc.Status.rejected and r.reason == "measurement has NaN or Inf"
    r = ekf.update_dvl(nav.DvlMeasurement(0.01, [30.0, 0.0, 0.0]))
    assert r.status == mvp_gnc.Status.rejected and "Mahalanobis" in r.reason
    assert r.mahalanobis_sq > r.gate == pytest.approx(ekf.gate(3))
    assert ekf.update_dvl(nav.DvlMeasurement(0.01, [0.0, 0.0, 0.0]))
    table = nav.health_frame(ekf)
    assert list(table.index) == list(nav.SENSORS)
    assert table.loc["dvl", "accepted"] == 1
    assert table.loc["dvl", "rejected_gate"] == 1
    assert table.loc["dvl", "rejected_invalid"] == 1
    assert bool(table.loc["dvl", "healthy"]) and not bool(table.loc["gps", "healthy"])


def test_predict_many_and_late_measurement_replay() -> None:
    ekf = nav.Ekf()
    ekf.initialise(nav.EkfInitialState(position_m=[0.0, 0.0, 5.0]))
    n = 100
    t = 0.01 * np.arange(1, n + 1)
    assert ekf.predict_many(t, np.zeros((n, 3)), np.tile([0.0, 0.0, -G], (n, 1))) == n
    with pytest.raises(ValueError, match=r"specific_force_m_s2 = shape \(3,\)"):
        ekf.predict_many(t, np.zeros((n, 3)), np.zeros(3))
    late = ekf.update_depth(nav.DepthMeasurement(0.5, 101325.0 + 1025 * G * 5.5, 100.0))
    assert late.status == mvp_gnc.Status.ok and late.replayed
    assert ekf.position[2] == pytest.approx(5.5, abs=0.01)
    assert ekf.health("depth").replayed == 1
    assert ekf.replay_horizon_s == pytest.approx(0.0)


def test_initialise_from_gps_and_fuse_gps() -> None:
    ekf = nav.Ekf()
    ekf.initialise_from_gps(nav.GpsFix(0.0, 55.7, 12.5, 0.0, 1.0, 2.0),
                            nav.AttitudeMeasurement(0.0, [0.0, 0.0, 0.5]))
    np.testing.assert_allclose(ekf.rpy, [0.0, 0.0, 0.5], atol=1e-12)
    assert ekf.settings.datum is None
    np.testing.assert_allclose(ekf.datum, [55.7, 12.5, 0.0])
    r = ekf.update_gps(nav.GpsFix(0.0, 55.7 + 5.0 / 111_200.0, 12.5, 0.0, 1.0, 2.0))
    assert r and ekf.position[0] > 2.0
    with pytest.raises(ValueError, match="fix.lat_deg"):
        nav.Ekf().initialise_from_gps(nav.GpsFix(0.0, 95.0, 0.0), nav.AttitudeMeasurement(0.0, [0, 0, 0]))


def test_navigation_bench_smoke() -> None:
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_navigation_bench.py"), "--smoke"],
                         capture_output=True, text=True, timeout=600)  # hang guard only
    assert out.returncode == 0, out.stdout + out.stderr
    for call in ("predict", "update_dvl", "update_depth"):
        assert out.stdout.count(call) >= 3, out.stdout
    assert "filterpy/ours C++" in out.stdout and "dense MatrixXd" in out.stdout


def test_depth_offset_state_is_estimated_against_a_depth_reference() -> None:
    """A depth sensor reading 0.3 m deep with a 0.5 m offset prior: a known-depth start (the surface)
    lets the filter split the reading into depth and offset; the estimate and its std come out of
    the Python face with the (18, 18) covariance's last diagonal entry."""
    s = nav.EkfSettings()
    s.depth_bias_std_m = 0.5
    s.dvl_scale_factor_std = 0.01
    s.heading_bias_std_rad = 0.02
    ekf = nav.Ekf(s)
    ekf.initialise(nav.EkfInitialState(position_std_m=[0.01, 0.01, 0.01]))
    assert ekf.depth_bias_std == pytest.approx(0.5)
    assert ekf.dvl_scale_factor_std == pytest.approx(0.01)
    assert ekf.heading_bias_std == pytest.approx(0.02)
    ekf.predict(nav.ImuSample(0.01, [0, 0, 0], [0, 0, -G]))
    for k in range(20):
        assert ekf.update_depth(nav.DepthMeasurement(0.01, 101325.0 + 1025.0 * G * 0.3, 100.0))
    assert ekf.depth_bias == pytest.approx(0.3, abs=0.02)
    assert ekf.depth_bias_std == pytest.approx(np.sqrt(ekf.covariance[17, 17]))
    assert ekf.depth_bias_std < 0.02
    assert ekf.position[2] == pytest.approx(0.0, abs=0.02)
    assert ekf.dvl_scale_factor == 0.0 and ekf.heading_bias == 0.0
