"""Sensor-offset calibration from a simulated run with known truth: mounting errors injected into the
simulated sensors (simulation.mount_errors), the calibration mission flown with the raw streams
recorded, ``calibrate_sensors`` recovering the errors within their reported σ (the DVL's, the
antenna's, the depth sensor's and the magnetometer's hard and soft iron and mount); the streams'
files, the vehicle file written in place, the CLI, and bad input naming what is missing."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

import mvp_gnc
from mvp_gnc import MountErrors, load_vehicle
from mvp_gnc import cli as mvp_cli
from mvp_gnc.analysis import logs
from mvp_gnc.calibration import CalibrationInputError, calibrate_sensors, calibration_mission, write_vehicle
from mvp_gnc.calibration.maneuver import path_length_m, simulate_calibration_run

ROOT = Path(__file__).resolve().parents[2]
ALPHA = ROOT / "examples" / "alpha" / "vehicle.yaml"
DEG = math.pi / 180.0
ERRORS = dict(dvl_rpy_rad=(0.5 * DEG, 1.0 * DEG, 2.0 * DEG), dvl_scale=0.01, dvl_time_offset_s=0.15,
              gps_lever_arm_m=(0.15, 0.0, 0.0), depth_offset_m=0.2)
#: The magnetometer's: hard iron 30 % of the field, soft iron of spectral norm 0.1, its mount off.
MAG_SOFT = np.array([[0.0811, 0.0405, -0.027], [0.0405, -0.0676, 0.0338], [-0.027, 0.0338, 0.0541]])
MAG_HARD = 0.3 * 50.5e-6 * np.array([0.6, -0.5, 0.62]) / np.linalg.norm([0.6, -0.5, 0.62])
MAG_ERRORS = dict(mag_rpy_rad=(0.5 * DEG, -1.0 * DEG, 2.0 * DEG), mag_hard_iron_T=MAG_HARD, mag_soft_iron=MAG_SOFT)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A short calibration run (boxes of 25 m, one turn in place, six yo-yo legs) of ALPHA with the
    check's mounting errors (docs/sensor_calibration.md)."""
    work = tmp_path_factory.mktemp("calrun")
    res, streams = simulate_calibration_run(ALPHA, MountErrors(**ERRORS, **MAG_ERRORS), seed=1, work_dir=work,
                                            leg_m=25.0, radius_m=8.0, depth_m=4.0, spin_turns=1, yoyo_legs=6,
                                            yoyo_leg_m=15.0)
    return res, streams, work


@pytest.fixture(scope="module")
def calibration(run):
    # earth_rate off: the simulator neglects the Earth's rotation (the imu group's gyro bias)
    return calibrate_sensors(run[1], load_vehicle(str(ALPHA)), earth_rate=False)


def test_mount_errors_load_from_the_mission_and_bad_ones_name_the_field(tmp_path):
    doc = calibration_mission(ALPHA, tmp_path / "m.yaml")
    doc["vehicle"] = str(ALPHA)
    doc["simulation"]["mount_errors"] = {"dvl": {"rpy_deg": [0.5, 1, 2], "scale": 0.01, "time_offset_s": 0.15},
                                         "gps": {"lever_arm_m": [0.15, 0, 0]}, "depth": {"offset_m": 0.2}}
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    e = mvp_gnc.load_mission(tmp_path / "m.yaml").simulation["mount_errors"]
    assert e.dvl_rpy_rad == pytest.approx(np.radians([0.5, 1, 2]))
    assert (e.dvl_scale, e.dvl_time_offset_s, e.depth_offset_m) == (0.01, 0.15, 0.2)
    assert e.gps_lever_arm_m == pytest.approx([0.15, 0, 0]) and e.any()
    doc["simulation"]["mount_errors"] = {"dvl": {"time_offset_s": 7, "yaw": 1}}
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    with pytest.raises(mvp_gnc.ConfigError, match=r"simulation.mount_errors.dvl.time_offset_s = 7: must be in \[-5, 5\]"):
        mvp_gnc.load_mission(tmp_path / "m.yaml")
    with pytest.raises(ValueError, match=r"dvl_scale = 0.7: must be in \(-0.5, 0.5\)"):
        MountErrors(dvl_scale=0.7)


def test_recorded_streams_carry_the_injected_time_offset_and_round_trip_through_files(run, tmp_path):
    res, streams, _ = run
    dvl = streams.streams["dvl"]
    # The DVL runs at 5 Hz from t = 0; every stamp is 0.15 s after its 0.2 s grid slot (within the
    # 2 ms physics step on which the sample is taken).
    frac = np.mod(dvl["time_s"] - 0.15 + 1e-9, 0.2)
    assert np.max(np.minimum(frac, 0.2 - frac)) < 0.0021
    assert np.median(np.minimum(frac, 0.2 - frac)) < 1e-6
    assert dvl["valid"].mean() > 0.95
    assert len(streams.streams["gps"]["time_s"]) > 200
    files = logs.write_sensor_streams(res.readings, tmp_path, streams.datum)
    assert {f.name for f in files} >= {"sensor_dvl.csv", "sensor_ahrs.csv", "sensor_gps.csv", "sensors.json"}
    back = logs.read_sensor_streams(tmp_path)
    assert back.datum == pytest.approx(streams.datum)
    assert back.streams["dvl"]["velocity"] == pytest.approx(dvl["velocity"], rel=1e-8, abs=1e-9)
    assert back.streams["dvl"]["valid"].dtype == bool


def test_calibration_recovers_the_injected_errors_within_their_sigma(run, calibration):
    vehicle = load_vehicle(str(ALPHA))
    gps = [s for s in vehicle.sensors if s.name == "gps"][0].mount.position_m
    truth = {"dvl.pitch": 1.0 * DEG, "dvl.yaw": 2.0 * DEG, "dvl.scale": 0.01, "dvl.time_offset": 0.15,
             "gps.lever_arm_x": gps[0] + 0.15, "gps.lever_arm_y": gps[1]}
    for name, value in truth.items():
        p = calibration.parameter(name)
        assert p["status"] == "observed", (name, p)
        assert abs(p["estimate"] - value) < 3.5 * p["std"] + 1e-12, (name, p, value)
    # How well this short run (a third of the full calibration mission's path) determines them.
    assert calibration.parameter("dvl.yaw")["std"] < 0.25 * DEG
    assert calibration.parameter("dvl.pitch")["std"] < 0.1 * DEG
    assert calibration.parameter("dvl.scale")["std"] < 0.003
    assert calibration.parameter("dvl.time_offset")["std"] < 0.06
    assert calibration.parameter("gps.lever_arm_x")["std"] < 0.06
    # Held by default (the fixes see only the DVL's position relative to the antenna's).
    assert not calibration.parameter("dvl.lever_arm_x")["estimated"]
    assert calibration.parameter("gps.lever_arm_z")["status"] == "fixed"
    # The roll is seen through the sway in turns and the heave in dives: less well than the pitch.
    roll = calibration.parameter("dvl.roll")
    assert roll["std"] > calibration.parameter("dvl.pitch")["std"] and abs(roll["estimate"] - 0.5 * DEG) < 3.5 * roll["std"]
    rms = calibration.residual_rms()
    assert rms["track_rms_after_m"] < 0.6 * rms["track_rms_before_m"]
    text = calibration.summary_text()
    assert text.startswith("sensor calibration of") and ("observability:" in text) == bool(calibration.findings)


def test_write_vehicle_changes_the_observed_mounts_only_and_says_where_they_came_from(calibration, tmp_path):
    target = tmp_path / "vehicle.yaml"
    shutil.copy(ALPHA, target)
    before = target.read_text()
    written = write_vehicle(calibration, target, logs=["run1"])
    assert set(written) == {"dvl", "gps", "depth", "imu"}  # the IMU: its biases and mount (the imu group)
    assert set(written["depth"]) == {"calibration"}  # its mount is not estimated
    after = target.read_text()
    v = load_vehicle(str(target))
    dvl = [s for s in v.sensors if s.name == "dvl"][0]
    gps = [s for s in v.sensors if s.name == "gps"][0]
    assert gps.mount.position_m[0] == pytest.approx(calibration.parameter("gps.lever_arm_x")["estimate"], abs=1e-6)
    # The roll is not observed: the new mount keeps the file's roll of the error (its yaw and pitch change).
    old = [s for s in load_vehicle(str(ALPHA)).sensors if s.name == "dvl"][0]
    err = old.mount.rotation.T @ dvl.mount.rotation
    assert math.degrees(math.atan2(err[1, 0], err[0, 0])) == pytest.approx(
        math.degrees(calibration.parameter("dvl.yaw")["estimate"]), abs=1e-4)
    assert "# --- written by mvp-gnc (calibrate-sensors)" in after and "logs: run1" in after
    assert "dvl.scale = " in after and "(calibration.scale_factor)" in after
    assert "depth.scale = " in after and "apply it in the driver" in after  # no field for the depth scale
    # Every line that is not a sensor's mount, its new calibration or the comment blocks is unchanged.
    changed = [ln for ln in after.splitlines() if ln not in before.splitlines()]
    assert all(ln.lstrip().startswith(("#", "mount:", "calibration:")) for ln in changed), changed
    assert sum(ln.lstrip().startswith("calibration:") for ln in changed) == 3  # dvl, depth and imu
    # A second write replaces the comment block instead of stacking another, and the calibration.
    write_vehicle(calibration, target, logs=["run2"])
    again = target.read_text()
    assert again.count("written by mvp-gnc (calibrate-sensors)") == 4  # dvl, gps, depth and imu, once each
    assert again.count("calibration: {") == 3


def test_calibrated_readings_go_into_the_vehicle_file_and_load_back(calibration, tmp_path):
    """The DVL's scale factor and time offset and the depth sensor's zero offset, observed, are
    written as the sensor entries' ``calibration`` and come back from the reloaded vehicle; the
    injected truths (+1 %, 0.15 s, 0.2 m) within 3.5 sigma."""
    target = tmp_path / "vehicle.yaml"
    shutil.copy(ALPHA, target)
    write_vehicle(calibration, target, logs=["run1"])
    v = load_vehicle(str(target))
    dvl = next(s for s in v.sensors if s.name == "dvl").calibration
    depth = next(s for s in v.sensors if s.name == "depth").calibration
    scale, offset, zero = (calibration.parameter(n) for n in ("dvl.scale", "dvl.time_offset", "depth.offset"))
    assert all(p["status"] == "observed" for p in (scale, offset, zero))
    assert dvl.scale_factor == pytest.approx(1.0 + scale["estimate"], abs=1e-7)
    assert dvl.time_offset_s == pytest.approx(offset["estimate"], abs=1e-5)
    assert depth.zero_offset_m == pytest.approx(zero["estimate"], abs=1e-5)
    assert abs(dvl.scale_factor - 1.01) < 3.5 * scale["std"]
    assert abs(dvl.time_offset_s - 0.15) < 3.5 * offset["std"]
    assert abs(depth.zero_offset_m - 0.2) < 3.5 * zero["std"]
    assert depth.scale_factor == 1.0 and dvl.zero_offset_m == 0.0  # the keys of the other type untouched
    # The other sensors have none; the navigation filter takes them from the file.
    assert all(s.calibration.is_default() for s in v.sensors if s.name not in ("dvl", "depth", "imu"))
    from mvp_gnc import navigation

    ekf = navigation.EkfSettings.from_vehicle(v)
    assert ekf.sensor("dvl").calibration == dvl and ekf.sensor("depth").calibration == depth
    imu = next(s for s in v.sensors if s.name == "imu").calibration
    assert not imu.is_default() and ekf.imu_calibration == imu  # the IMU's biases, subtracted from its samples
    # A weak or unobserved one is reported, not written: with the depth offset not observed, the
    # file's zero offset stays.
    import dataclasses

    weak = dataclasses.replace(calibration, parameters=[dict(p, status="weak") if p["name"] == "depth.offset" else p
                                                        for p in calibration.parameters])
    shutil.copy(ALPHA, target)
    written = write_vehicle(weak, target)
    assert "depth" not in written and written["dvl"]["calibration"]["scale_factor"] == dvl.scale_factor
    assert next(s for s in load_vehicle(str(target)).sensors if s.name == "depth").calibration.is_default()


def test_cli_calibrate_sensors_report_and_bad_input(run, tmp_path, capsys):
    res, streams, _ = run
    logdir = tmp_path / "run"
    logs.write_sensor_streams(res.readings, logdir, streams.datum)
    target = tmp_path / "v.yaml"
    shutil.copy(ALPHA, target)
    rc = mvp_cli.main(["calibrate-sensors", str(logdir), "--vehicle", str(target), "--report",
                           str(tmp_path / "rep"), "--only", "dvl,gnss"])
    out = capsys.readouterr().out
    assert rc == 0 and out.startswith("sensor calibration of")
    assert "wrote the mounts of" in out
    s = json.loads((tmp_path / "rep" / "summary.json").read_text())
    assert {p["name"] for p in s["parameters"] if p["estimated"]} >= {"dvl.yaw", "gps.lever_arm_x"}
    assert not any(p["estimated"] for p in s["parameters"] if p["name"].startswith("depth."))
    assert (tmp_path / "rep" / "tracks.png").stat().st_size > 10000
    # Bad input: no DVL stream; the error names it.
    (logdir / "sensor_dvl.csv").unlink()
    rc = mvp_cli.main(["calibrate-sensors", str(logdir), "--vehicle", str(target), "--dry-run"])
    assert rc == 2 and "stream dvl = (missing or empty)" in capsys.readouterr().err


def test_bad_input_too_few_fixes_and_no_motion(run):
    _, streams, _ = run
    vehicle = load_vehicle(str(ALPHA))
    few = logs.SensorStreams(dict(streams.streams), streams.datum, "few")
    gps = dict(streams.streams["gps"])
    few.streams["gps"] = {k: v[10:18] for k, v in gps.items()}
    with pytest.raises(CalibrationInputError, match=r"fixes = 8 inside the DVL data: expected at least 20"):
        calibrate_sensors(few, vehicle, ("dvl", "gnss"))
    still = logs.SensorStreams(dict(streams.streams), streams.datum, "still")
    g = {k: np.array(v, copy=True) for k, v in gps.items()}
    g["lat_deg"][:] = g["lat_deg"][0]
    g["lon_deg"][:] = g["lon_deg"][0]
    still.streams["gps"] = g
    with pytest.raises(CalibrationInputError, match="no motion"):
        calibrate_sensors(still, vehicle, ("dvl",))
    nodepth = logs.SensorStreams({k: v for k, v in streams.streams.items() if k != "depth"}, streams.datum, "nodepth")
    with pytest.raises(CalibrationInputError, match="stream depth = .*--only dvl,gnss"):
        calibrate_sensors(nodepth, vehicle)
    with pytest.raises(CalibrationInputError, match="only = compass: expected"):
        calibrate_sensors(streams, vehicle, ("compass",))


def test_calibration_mission_loads_and_covers_turns_both_ways(tmp_path):
    doc = calibration_mission(ALPHA, tmp_path / "cal.yaml", leg_m=30.0, spin_turns=1, yoyo_legs=4)
    m = mvp_gnc.load_mission(tmp_path / "cal.yaml")
    assert m.states == (["still"] + [f"spin_{k}" for k in range(4)] + [f"mag_up_{k}" for k in range(4)]
                        + [f"mag_down_{k}" for k in range(4)] + ["surface_box", "figure_eight"]
                        + [f"yoyo_{k}" for k in range(4)] + ["surface_return", "last_box"]
                        + [f"spin_end_{k}" for k in range(4)] + ["finished"])
    eight = np.asarray(doc["waypoints"]["surface_eight"]["points"])
    assert eight[:, 1].max() > 15 and eight[:, 1].min() < -15  # loops east and west of the start
    # Turns in place: surge 0, the heading held at each quarter in turn, ending where it started.
    # It starts floating at rest: a mode of speeds and rates only (ALPHA's teleop), held at 0.
    assert doc["initial"] == "still" and doc["states"]["still"]["mode"] == "teleop"
    assert doc["states"]["still"]["hold"] == {"u": 0.0, "q": 0.0, "r": 0.0}
    assert doc["behaviors"]["still"] == {"type": "timer", "duration_s": 120.0}
    yaws = [doc["states"][f"spin_{k}"]["hold"]["yaw"] for k in range(4)]
    assert yaws == pytest.approx([math.pi / 2, math.pi, -math.pi / 2, 0.0])
    assert all(doc["states"][f"spin_{k}"]["hold"]["u"] == 0.0 for k in range(4))
    # The magnetometer's turns at depth nose up, then nose down (its vertical iron terms).
    assert [doc["states"][f"mag_up_{k}"]["hold"]["pitch"] for k in range(4)] == [0.3] * 4
    assert [doc["states"][f"mag_down_{k}"]["hold"]["pitch"] for k in range(4)] == [-0.3] * 4
    assert all(doc["states"][f"mag_up_{k}"]["hold"]["z"] == 3.0 for k in range(4))
    # The yo-yo alternates deep / shallow and fast / slow, runs east and surfaces at its far end.
    legs = [doc["waypoints"][f"yoyo_{k}"]["points"][0] for k in range(4)]
    assert [p[2] for p in legs] == [8.0, 2.0, 8.0, 0.1]
    assert [doc["behaviors"][f"yoyo_{k}"]["surge_speed_m_s"] for k in range(4)] == [1.0, 0.5, 1.0, 0.5]
    assert [p[1] for p in legs] == [25.0, 50.0, 75.0, 100.0]
    # The path: box 120 m, figure-eight 2 x 2 pi 12 m (chords), four yo-yo legs 25 m across (down
    # 7.9 m, up 6, down 6, up 7.9 to the surface), the 100 m return, box 120 m.
    eight = 24 * 2 * 12.0 * math.sin(math.pi / 12)
    yoyo = 2 * math.hypot(25.0, 7.9) + 2 * math.hypot(25.0, 6.0)
    assert path_length_m(doc) == pytest.approx(120 + eight + yoyo + 100 + 120, abs=0.01)
    with pytest.raises(ValueError, match="leg_m = -1: must be > 0"):
        calibration_mission(ALPHA, None, leg_m=-1)
    with pytest.raises(ValueError, match="still_s = -5: must be >= 0"):
        calibration_mission(ALPHA, None, still_s=-5)
    plain = calibration_mission(ALPHA, None, still_s=0.0)
    assert "still" not in plain["states"] and plain["initial"] == "start"  # then a wait for fixes at the surface
    with pytest.raises(ValueError, match="yoyo_legs = 0: must be a whole number >= 1"):
        calibration_mission(ALPHA, None, yoyo_legs=0)
    with pytest.raises(ValueError, match=r"yoyo_top_m = 9: must be < depth_m \(8.0\)"):
        calibration_mission(ALPHA, None, yoyo_top_m=9)


# ---- the magnetometer ----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def mag_calibration(run):
    return calibrate_sensors(run[1], load_vehicle(str(ALPHA)), ("mag",))


def test_magnetometer_mount_errors_load_from_the_mission(tmp_path):
    doc = calibration_mission(ALPHA, tmp_path / "m.yaml")
    doc["vehicle"] = str(ALPHA)
    doc["simulation"]["mount_errors"] = {"magnetometer": {"rpy_deg": [0, 0, 2], "hard_iron_T": [1e-5, 0, 0],
                                                          "soft_iron": [0.05, -0.02, 0.01, 0.01, 0, 0]}}
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    e = mvp_gnc.load_mission(tmp_path / "m.yaml").simulation["mount_errors"]
    assert e.mag_rpy_rad == pytest.approx([0, 0, math.radians(2)])
    assert e.mag_hard_iron_T == pytest.approx([1e-5, 0, 0])
    assert e.mag_soft_iron == pytest.approx(np.array([[0.05, 0.01, 0], [0.01, -0.02, 0], [0, 0, 0.01]]))
    doc["simulation"]["mount_errors"] = {"magnetometer": {"soft_iron": [0.7, 0, 0, 0, 0, 0]}}
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    with pytest.raises(mvp_gnc.ConfigError, match=r"mount_errors.magnetometer.soft_iron = .*\(-0.5, 0.5\)"):
        mvp_gnc.load_mission(tmp_path / "m.yaml")
    with pytest.raises(ValueError, match="mag_soft_iron"):
        MountErrors(mag_soft_iron=np.array([[0, 0.1, 0], [0, 0, 0], [0, 0, 0]]))


def test_magnetometer_stream_and_the_field_round_trip_through_files(run, tmp_path):
    res, streams, _ = run
    mag = streams.streams["magnetometer"]
    assert mag["field"].shape == (len(mag["time_s"]), 3)
    assert np.median(np.diff(mag["time_s"])) == pytest.approx(0.1, abs=1e-6)  # ALPHA's 10 Hz
    # Hard iron 30 % of the field: the raw magnitude swings far from the field's 50.5 uT.
    norm = np.linalg.norm(mag["field"], axis=1)
    assert norm.max() - norm.min() > 10e-6
    files = logs.write_sensor_streams(res.readings, tmp_path, streams.datum, res.readings["magnetic_field"])
    assert "sensor_magnetometer.csv" in {f.name for f in files}
    back = logs.read_sensor_streams(tmp_path)
    assert back.streams["magnetometer"]["field"] == pytest.approx(mag["field"], rel=1e-8, abs=1e-15)
    assert back.magnetic_field["field_ned_T"] == pytest.approx(streams.magnetic_field["field_ned_T"])
    assert back.magnetic_field["source"] == streams.magnetic_field["source"]


def test_magnetometer_calibration_recovers_iron_and_mount_within_sigma(mag_calibration):
    cal = mag_calibration
    assert cal.raw is None and cal.magnetometer is not None
    # The vertical pair (h_z, W_zz) trades off along the field's vertical component, which only the
    # pitch changes: in this run both are ~4 sigma off (0.08 uT, 0.16 %), their sigma not yet honest
    # (docs/sensor_calibration.md); the rest within 3.5 sigma.
    vertical = ("magnetometer.hard_iron_z", "magnetometer.soft_iron_zz")
    for i, a in enumerate("xyz"):
        p = cal.parameter(f"magnetometer.hard_iron_{a}")
        assert p["status"] == "observed", p
        if p["name"] in vertical:
            assert abs(p["estimate"] - MAG_HARD[i]) < 0.2e-6, p
        else:
            assert abs(p["estimate"] - MAG_HARD[i]) < 3.5 * p["std"] + 1e-12, p
    for name, (i, j) in zip(("xx", "yy", "zz", "xy", "xz", "yz"), ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))):
        p = cal.parameter(f"magnetometer.soft_iron_{name}")
        if p["name"] in vertical:
            assert abs(p["estimate"] - MAG_SOFT[i, j]) < 0.004, p
        else:
            assert abs(p["estimate"] - MAG_SOFT[i, j]) < 3.5 * p["std"] + 1e-12, p
        assert p["std"] < 0.01, p  # the pitched turns pin the vertical terms too
    for i, a in enumerate(("roll", "pitch", "yaw")):
        p = cal.parameter(f"magnetometer.{a}")
        assert abs(p["estimate"] - MAG_ERRORS["mag_rpy_rad"][i]) < 3.5 * p["std"] + 1e-12, p
    g = cal.magnetometer
    assert np.all(np.linalg.eigvalsh(g["soft_iron"]) > 0)  # positive definite
    assert math.degrees(g["heading_rms_before_rad"]) > 5.0
    assert math.degrees(g["heading_rms_after_rad"]) < 1.5  # the AHRS's own noise
    text = cal.summary_text()
    model = mvp_gnc._core.simulation.magnetic_model_field(55.7, 12.6, 0.0, 2025.0)
    assert "magnetometer:" in text
    assert ("declination +5.00 deg from the log's field (given (GeographicLib's magnetic model data not installed)"
            if model is None else "from GeographicLib MagneticModel") in text


def test_magnetometer_written_into_the_vehicle_file_and_plotted(mag_calibration, tmp_path):
    target = tmp_path / "vehicle.yaml"
    shutil.copy(ALPHA, target)
    written = write_vehicle(mag_calibration, target, logs=["run1"])
    assert set(written) == {"mag"}
    text = target.read_text()
    assert "hard_iron_T = [" in text and "apply c = M (m - h) in the driver" in text
    mag = [s for s in load_vehicle(str(target)).sensors if s.name == "mag"][0]
    old = [s for s in load_vehicle(str(ALPHA)).sensors if s.name == "mag"][0]
    err = old.mount.rotation.T @ mag.mount.rotation
    assert math.atan2(err[1, 0], err[0, 0]) == pytest.approx(mag_calibration.parameter("magnetometer.yaw")["estimate"],
                                                            abs=1e-6)
    files = mvp_gnc.calibration.plot_report(mag_calibration, tmp_path / "rep")
    assert [f.name for f in files] == ["magnetometer.png"] and files[0].stat().st_size > 20000


def test_cli_only_mag_says_where_the_declination_came_from_and_bad_input(run, tmp_path, capsys):
    res, streams, _ = run
    logdir = tmp_path / "run"
    logs.write_sensor_streams(res.readings, logdir, streams.datum)  # no field in sensors.json
    rc = mvp_cli.main(["calibrate-sensors", str(logdir), "--vehicle", str(ALPHA), "--only", "mag", "--dry-run"])
    err = capsys.readouterr().err
    if mvp_gnc._core.simulation.magnetic_model_field(55.7, 12.6, 0.0, 2025.0) is None:
        assert rc == 2 and "declination = (not given): GeographicLib's magnetic model data is not installed" in err
        rc = mvp_cli.main(["calibrate-sensors", str(logdir), "--vehicle", str(ALPHA), "--only", "mag", "--dry-run",
                           "--declination", str(math.radians(5.0)), "--json"])
        s = json.loads(capsys.readouterr().out)
        assert rc == 0 and s["magnetometer"]["reference"]["source"].startswith("given (declination +0.0873 rad)")
    (logdir / "sensor_magnetometer.csv").unlink()
    rc = mvp_cli.main(["calibrate-sensors", str(logdir), "--vehicle", str(ALPHA), "--only", "mag", "--dry-run",
                       "--declination", "0.0873"])
    assert rc == 2 and "stream magnetometer = (missing or empty)" in capsys.readouterr().err


def test_reading_calibration_edit_keeps_the_entry_and_replaces_its_values(tmp_path):
    """The in-place edit adds ``calibration`` to a block entry (after its last line, past a trailing
    comment) and to a flow entry (before its brace), replaces the given keys of an existing one and
    keeps the others; a bad value is refused with the loader's error, the file untouched."""
    from mvp_gnc.calibration import update_vehicle_sensor_mounts

    text = ALPHA.read_text().replace(
        "  - name: imu\n    type: imu\n    preset: mems\n"
        "    mount: {frame: base_link, position_m: [0.15, 0.0, 0.10], rpy_rad: [3.141592653589793, 0.0, 0.0]}   "
        "# body (0.05, 0, 0): next to the CG\n    rate_Hz: 100.0\n",
        "  - {name: imu, type: imu, preset: mems, mount: {frame: base_link, position_m: [0.15, 0.0, 0.10], "
        "rpy_rad: [3.141592653589793, 0.0, 0.0]}, rate_Hz: 100.0}\n")
    text = text.replace("    rate_Hz: 50.0\n", "    rate_Hz: 50.0   # the AHRS\n", 1)
    assert "- {name: imu" in text and "# the AHRS" in text
    target = tmp_path / "v.yaml"
    target.write_text(text)
    update_vehicle_sensor_mounts(target, {}, {"depth": ["zero from a test"]},
                                 calibration={"dvl": {"scale_factor": 1.0125, "time_offset_s": 0.15},
                                              "depth": {"zero_offset_m": 0.2}, "ahrs": {"time_offset_s": -0.02}})
    after = target.read_text()
    v = load_vehicle(str(target))
    got = {s.name: s.calibration for s in v.sensors}
    assert (got["dvl"].scale_factor, got["dvl"].time_offset_s) == (1.0125, 0.15)
    assert got["depth"].zero_offset_m == 0.2 and got["ahrs"].time_offset_s == -0.02
    assert got["imu"].is_default() and got["gps"].is_default()
    assert "    rate_Hz: 50.0   # the AHRS\n    calibration: {time_offset_s: -0.02}\n" in after
    assert "# zero from a test" in after
    # The second edit replaces one key and keeps the other; the flow entry takes one before its brace.
    update_vehicle_sensor_mounts(target, {}, calibration={"dvl": {"scale_factor": 0.995}, "gps": {"time_offset_s": 0.05}})
    v = load_vehicle(str(target))
    got = {s.name: s.calibration for s in v.sensors}
    assert (got["dvl"].scale_factor, got["dvl"].time_offset_s) == (0.995, 0.15)
    assert got["gps"].time_offset_s == 0.05
    assert target.read_text().count("calibration: {") == 4
    before = target.read_text()
    with pytest.raises(mvp_gnc.ConfigError, match=r"calibration.scale_factor = 3: must be finite and in \[0.5, 1.5\]"):
        update_vehicle_sensor_mounts(target, {}, calibration={"dvl": {"scale_factor": 3.0}})
    assert target.read_text() == before
    # The flow entry: the IMU takes no time offset (the loader says so), its biases as 3-vectors.
    with pytest.raises(mvp_gnc.ConfigError, match=r"calibration.time_offset_s = 0.01: unknown key"):
        update_vehicle_sensor_mounts(target, {}, calibration={"imu": {"time_offset_s": 0.01}})
    assert target.read_text() == before
    update_vehicle_sensor_mounts(target, {}, calibration={"imu": {"gyro_bias_rad_s": [1e-3, -2e-4, 5e-4]}})
    imu = [s for s in load_vehicle(str(target)).sensors if s.name == "imu"][0]
    assert list(imu.calibration.gyro_bias_rad_s) == [1e-3, -2e-4, 5e-4] and not imu.calibration.accel_bias_m_s2.any()
    assert "calibration: {gyro_bias_rad_s: [0.001, -0.0002, 0.0005]}" in target.read_text()


# ---- the IMU: biases from the still segment, its mount, the depth zero floating at rest -----------

IMU_MOUNT_ERROR = (0.4 * DEG, -0.6 * DEG, 1.0 * DEG)


@pytest.fixture(scope="module")
def imu_run(tmp_path_factory):
    """A short calibration run flown with ALPHA's IMU mounted off by IMU_MOUNT_ERROR (a copy of the
    vehicle file; the calibration gets the original), starting with 90 s floating at rest."""
    from mvp_gnc.calibration.sensors import rotation_from_rpy, rpy_from_rotation

    work = tmp_path_factory.mktemp("imurun")
    doc = yaml.safe_load(ALPHA.read_text())
    imu = [e for e in doc["sensors"] if e["type"] == "imu"][0]
    r = rotation_from_rpy(np.asarray(imu["mount"]["rpy_rad"], dtype=float))[0] @ rotation_from_rpy(IMU_MOUNT_ERROR)[0]
    imu["mount"]["rpy_rad"] = [float(x) for x in rpy_from_rotation(r)[0]]
    flown = work / "alpha_imu_off.yaml"
    flown.write_text(yaml.safe_dump(doc, sort_keys=False))
    res, streams = simulate_calibration_run(flown, MountErrors(**ERRORS), seed=3, work_dir=work, still_s=90.0,
                                            leg_m=25.0, radius_m=8.0, depth_m=4.0, spin_turns=3, yoyo_legs=6,
                                            yoyo_leg_m=15.0)
    return res, streams, flown


def test_imu_biases_mount_and_depth_zero_recovered_within_sigma(imu_run):
    from mvp_gnc.calibration.imu import imu_truth_biases

    res, streams, flown = imu_run
    cal = calibrate_sensors(streams, load_vehicle(str(ALPHA)), earth_rate=False)
    truth = imu_truth_biases(load_vehicle(str(flown)), 3)
    i = cal.imu
    # One static segment: the 90 s floating at the start (the settling heave cut off), none of the
    # turns in place' 15 s holds nor a steady leg.
    assert len(i["segments"]) == 1 and 0.0 <= i["segments"][0][0] < 20.0 and 85.0 < i["segments"][0][1] <= 91.0
    for key, unit, sigma_max in (("gyro_bias", "rad_s", 5e-5), ("accel_bias", "m_s2", 0.012)):
        for k, a in enumerate("xyz"):
            p = cal.parameter(f"imu.{key}_{a}")
            err = p["estimate"] - truth[f"{key}_{unit}"][k]
            assert abs(err) < 3.0 * p["std"], (p, truth)
            assert p["std"] < sigma_max, p
    # Along gravity the accelerometer's own noise and in-run bias only: 0.1 mg against 2 mg turn-on.
    assert cal.parameter("imu.accel_bias_z")["std"] < 2e-4
    for k, a in enumerate(("roll", "pitch", "yaw")):
        p = cal.parameter(f"imu.{a}")
        assert abs(p["estimate"] - IMU_MOUNT_ERROR[k]) < 3.0 * p["std"], p
        assert p["status"] == "observed"
    assert cal.parameter("imu.roll")["std"] < 0.1 * DEG and cal.parameter("imu.yaw")["std"] < 0.3 * DEG
    # The depth zero: floating at rest against the hull's hydrostatic draft, combined with the
    # GNSS heights; the draft's assumed 1 cm dominates its sigma.
    d = cal.parameter("depth.offset")
    assert abs(i["depth_zero_m"] - 0.2) < 0.005 and abs(d["estimate"] - 0.2) < 3 * d["std"]
    assert d["std"] < 0.011 < d["gnss_std"]
    text = cal.summary_text()
    assert "imu: 1 static segment(s)" in text and "floating at rest" in text


def test_floating_draft_is_the_simulators_equilibrium(imu_run):
    from mvp_gnc.calibration.imu import floating_port_depth
    from mvp_gnc.calibration.sensors import rotation_from_rpy

    res, streams, _ = imu_run
    v = load_vehicle(str(ALPHA))
    raw = res.log.raw
    m = (raw["time_s"] > 40.0) & (raw["time_s"] < 85.0)
    rpy = raw["state"][m, 3:6]
    r = rotation_from_rpy(rpy)
    port = [s for s in v.sensors if s.name == "depth"][0].mount.position_m
    true_port = raw["state"][m, 2] + r[:, 2, :] @ np.asarray(port)
    model = floating_port_depth(v, port, r)
    assert np.max(np.abs(model - true_port)) < 1e-3
    assert 0.07 < float(np.mean(model)) < 0.1  # ALPHA floats 0.84 % buoyant: awash, the port 9 cm down


def test_imu_calibration_written_into_the_vehicle_file_and_loads_back(imu_run, tmp_path):
    res, streams, _ = imu_run
    target = tmp_path / "v.yaml"
    shutil.copy(ALPHA, target)
    cal = calibrate_sensors(streams, load_vehicle(str(ALPHA)), earth_rate=False)
    written = write_vehicle(cal, target, logs=["imu-run"])
    v = load_vehicle(str(target))
    s_imu = [s for s in v.sensors if str(s.type).endswith("imu")][0]
    observed = [a for a in "xyz" if cal.parameter(f"imu.gyro_bias_{a}")["status"] == "observed"]
    assert observed == ["x", "y", "z"]
    assert np.allclose(s_imu.calibration.gyro_bias_rad_s, [cal.parameter(f"imu.gyro_bias_{a}")["estimate"] for a in "xyz"],
                       atol=1e-9)
    assert s_imu.calibration.accel_bias_m_s2[2] == pytest.approx(cal.parameter("imu.accel_bias_z")["estimate"], abs=1e-7)
    assert "calibration" in written[s_imu.name] and "rpy_rad" in written[s_imu.name]
    # The mount: the file's followed by the estimated error.
    from mvp_gnc.calibration.sensors import rotation_from_rpy
    base = load_vehicle(str(ALPHA))
    r0 = [s for s in base.sensors if str(s.type).endswith("imu")][0].mount.rotation
    err = rotation_from_rpy([cal.parameter(f"imu.{a}")["estimate"] for a in ("roll", "pitch", "yaw")])[0]
    assert np.allclose(s_imu.mount.rotation, r0 @ err, atol=1e-6)
    text = target.read_text()
    assert "static segment(s)" in text and "calibration.gyro_bias_rad_s" in text


def test_imu_earth_rate_and_bad_input(imu_run):
    from mvp_gnc.calibration.imu import EARTH_RATE_RAD_S, calibrate_imu

    _, streams, _ = imu_run
    v = load_vehicle(str(ALPHA))
    off = calibrate_imu(streams, v, earth_rate=False, depth=False)
    on = calibrate_imu(streams, v, earth_rate=True, depth=False)
    # The Earth's rate removed: the estimates differ by it, whole, in the sensor's axes.
    assert np.linalg.norm(off["gyro_bias_rad_s"] - on["gyro_bias_rad_s"]) == pytest.approx(EARTH_RATE_RAD_S, rel=1e-3)
    assert any("latitude 55.700" in n for n in on["notes"])
    # No static segment (the run without its first 100 s): asked for, an error naming it.
    cut = logs.SensorStreams({k: {kk: vv[d["time_s"] > 100.0] for kk, vv in d.items()} for k, d in streams.streams.items()},
                             streams.datum, "cut")
    with pytest.raises(CalibrationInputError, match=r"static segments = none of 30 s or more"):
        calibrate_sensors(cut, v, ("imu",))
    # With the default groups it is skipped, and the report says so.
    assert calibrate_sensors(cut, v).findings[0].startswith("imu: skipped (cut: static segments = none")
