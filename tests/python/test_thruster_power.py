"""The thrusters' power model: the bench table's current column read, written into the thrust-curve
entry (fit-thrust, the vehicle YAML), interpolated by ThrustCurve.current_A / power_W, and a run's
energy and peak current (sim.thruster_energy, the campaign's figures), missing (NaN with a reason)
where a vehicle has no current table."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest
import yaml

os.environ.setdefault("MPLBACKEND", "Agg")

import mvp_gnc  # noqa: E402
from mvp_gnc import sim  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data" / "thrusters"
BLUEROV = REPO / "examples" / "bluerov2_heavy" / "vehicle.yaml"
needs_cal = pytest.mark.skipif(not mvp_gnc.HAVE_CALIBRATION, reason="mvp_gnc built without Ceres (calibration off)")

# A one-thruster vehicle; its curve block is appended.
HEAD = """name: power
body: {mass_kg: 10, inertia_kg_m2: [1, 1, 1], cb_m: [0, 0, 0], volume_m3: 0.01,
       hull: {shape: cylinder, length_m: 1, diameter_m: 0.2}}
hydrodynamics: {added_mass: [1, 1, 1, 1, 1, 1], linear_damping: [1, 1, 1, 1, 1, 1],
                quadratic_damping: [1, 1, 1, 1, 1, 1]}
thrusters:
  - name: a
    kind: fixed
    pose: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]}
    limits_N: {min: -20, max: 20}
    thrust_curve:
"""
PLAIN = """      coefficients: [0, 25]
      voltage_V: 16
      current: {command: [-1, 0, 0.5, 1], current_A: [24, 0, 6, 24]}
"""


def _vehicle(body: str):
    return mvp_gnc.load_vehicle_string(HEAD + body)


def _log(vehicle, command: np.ndarray, dt: float = 0.05):
    n = command.shape[0]
    return sim.SimLog({"time_s": np.arange(n) * dt, "command": command}, vehicle)


def test_current_is_linear_between_table_rows_and_nan_without_a_table():
    c = _vehicle(PLAIN).thrusters[0].curve()
    assert c.has_current
    np.testing.assert_allclose(c.current_A([0.5, 0.75, 0.25, -0.5, 2.0]), [6.0, 15.0, 3.0, 12.0, 24.0],
                               rtol=0, atol=1e-12)
    assert c.power_W(0.75) == pytest.approx(15.0 * 16.0, abs=1e-12)
    bare = _vehicle("      coefficients: [0, 25]\n").thrusters[0].curve()
    assert not bare.has_current and math.isnan(bare.current_A(0.5)) and math.isnan(bare.power_W(0.5))


def test_a_constant_command_for_T_seconds_gives_current_times_voltage_times_T():
    v = _vehicle(PLAIN)
    T, dt = 120.0, 0.05
    log = _log(v, np.full((int(round(T / dt)), 1), 0.75), dt)
    e = sim.thruster_energy(log, v)
    assert e["energy_missing"] == ""
    assert e["energy_Wh"] == pytest.approx(15.0 * 16.0 * T / 3600.0, rel=1e-12)   # 8.0 Wh
    assert e["peak_current_A"] == pytest.approx(15.0, abs=1e-12)
    assert e["mean_power_W"] == pytest.approx(240.0, rel=1e-12)
    # A step: half the time at 0.5 (6 A), half at 1.0 (24 A): the mean of the two powers.
    cmd = np.r_[np.full(1200, 0.5), np.full(1200, 1.0)][:, None]
    e = sim.thruster_energy(_log(v, cmd, dt), v)
    assert e["energy_Wh"] == pytest.approx((6.0 + 24.0) / 2 * 16.0 * T / 3600.0, rel=1e-12)
    assert e["peak_current_A"] == pytest.approx(24.0, abs=1e-12)


def test_a_voltage_table_is_read_at_its_nominal_voltage():
    body = """      nominal_voltage_V: 14
      voltage_table:
        - {voltage_V: 12, coefficients: [0, 20], current: {command: [-1, 0, 1], current_A: [18, 0, 18]}}
        - {voltage_V: 16, coefficients: [0, 25], current: {command: [-1, 0, 0.5, 1], current_A: [24, 0, 6, 24]}}
"""
    v = _vehicle(body)
    e = sim.thruster_energy(_log(v, np.full((72000, 1), 0.5)), v)   # 3600 s at u = 0.5
    # 14 V: halfway between the entries' currents (9 A and 6 A), times 14 V, for an hour.
    assert e["energy_Wh"] == pytest.approx(0.5 * (9.0 + 6.0) * 14.0, rel=1e-12)


def test_no_current_table_is_missing_with_a_reason_never_zero():
    v = mvp_gnc.load_vehicle(str(REPO / "examples" / "articulated_auv" / "vehicle.yaml"))
    log = _log(v, np.full((100, len(v.thrusters)), 0.3))
    e = sim.thruster_energy(log, v)
    assert math.isnan(e["energy_Wh"]) and math.isnan(e["peak_current_A"])
    assert "no current table" in e["energy_missing"] and "stern_port" in e["energy_missing"]
    # A current table without a voltage: the current is known, the energy is not.
    v2 = _vehicle("      coefficients: [0, 25]\n      current: {command: [-1, 1], current_A: [24, 24]}\n")
    e2 = sim.thruster_energy(_log(v2, np.full((10, 1), 0.3)), v2)
    assert math.isnan(e2["energy_Wh"]) and "no voltage_V" in e2["energy_missing"]


def test_bad_current_tables_are_config_errors_naming_the_field():
    bad = PLAIN.replace("current_A: [24, 0, 6, 24]", "current_A: [24, 0, -6, 24]")
    with pytest.raises(mvp_gnc.ConfigError, match=r"thrusters\[0\]\.thrust_curve\.current\.current_A\[2\] = -6: "
                       "a finite current >= 0 A"):
        _vehicle(bad)
    bad = PLAIN.replace("command: [-1, 0, 0.5, 1]", "command: [-1, 0.5, 0, 1]")
    with pytest.raises(mvp_gnc.ConfigError, match=r"current\.command\[2\] = 0: finite commands, strictly increasing"):
        _vehicle(bad)
    with pytest.raises(mvp_gnc.ConfigError, match=r"current\.current_A = 3 values: as many as command \(4\)"):
        _vehicle(PLAIN.replace("current_A: [24, 0, 6, 24]", "current_A: [24, 0, 6]"))


def test_example_t200_thrusters_carry_the_bench_current():
    v = mvp_gnc.load_vehicle(str(BLUEROV))
    for t in v.thrusters:
        c = t.curve()
        assert c.has_current and c.voltage_V == pytest.approx(14.8)
        # Full forward at 14.8 V lies between the bench's 14 V and 16 V currents (20.7 A, 24.0 A).
        assert 20.7 < c.current_A(1.0) < 24.0
        # Stopped: the bench's 0 A, within the thinned table's 0.05 A.
        assert 0.0 <= c.current_A(0.0) <= 0.05


# ---- the bench tables' current column ----------------------------------------------------------

@needs_cal
def test_the_t200_current_column_is_read_in_amperes():
    from mvp_gnc import calibration as cal

    t = cal.read_thrust_csv(DATA / "T200_12V.csv")
    row = t[t["pwm_us"] == 1100].iloc[0]
    assert row["current_A"] == pytest.approx(17.0316666666667)
    assert (t.loc[t["force_N"] == 0.0, "current_A"] == 0.0).all()


@needs_cal
def test_milliamperes_are_converted_and_bad_currents_rejected(tmp_path):
    from mvp_gnc import calibration as cal

    p = tmp_path / "ma.csv"
    p.write_text("PWM (us),Force (N),Current (mA)\n1100,-10,12000\n1500,0,0\n1900,12,11000\n")
    assert list(cal.read_thrust_csv(p)["current_A"]) == [12.0, 0.0, 11.0]
    p.write_text("PWM (us),Force (N),Current (A)\n1100,-10,12\n1500,0,-1\n1900,12,11\n")
    with pytest.raises(cal.ThrustDataError, match=r"current_A\[1\] = -1: expected a finite supply current >= 0 A"):
        cal.read_thrust_csv(p)
    p.write_text("PWM (us),Force (N),Current (kW)\n1100,-10,12\n1500,0,0\n1900,12,11\n")
    with pytest.raises(cal.ThrustDataError, match=r"column 'Current \(kW\)' = kw: expected a current in A or mA"):
        cal.read_thrust_csv(p)
    p.write_text("PWM (us),Force (N)\n1100,-10\n1500,0\n1900,12\n")
    assert cal.read_thrust_csv(p)["current_A"].isna().all()
    assert cal.current_table(cal.read_thrust_csv(p)) is None


@needs_cal
def test_current_table_keeps_the_bench_rows_within_its_tolerance():
    from mvp_gnc import calibration as cal

    t = cal.read_thrust_data([DATA / "T200_12V.csv", DATA / "T200_16V.csv"])
    for v in (12.0, 16.0):
        c = cal.current_table(t, v)
        rows = t[t["voltage_V"] == v]
        u = np.asarray(c.command)
        assert u[0] == -1.0 and u[-1] == 1.0 and len(u) < len(rows)
        err = np.interp(rows["command"], u, c.current_A) - rows["current_A"]
        assert np.max(np.abs(err)) <= cal.CURRENT_TOLERANCE_A + 1e-12
    # Between the data voltages: linear in V at each command.
    c14 = cal.current_table(t, 14.0, tolerance_A=0.0)
    full12, full16 = (t[(t["voltage_V"] == v) & (t["pwm_us"] == 1900)]["current_A"].iloc[0] for v in (12.0, 16.0))
    assert np.interp(1.0, c14.command, c14.current_A) == pytest.approx(0.5 * (full12 + full16), rel=1e-12)


@needs_cal
def test_fit_thrust_writes_the_current_into_the_curve_entry(tmp_path, capsys):
    from mvp_gnc.cli import main

    out = tmp_path / "curve.yaml"
    assert main(["fit-thrust", str(DATA / "T200_12V.csv"), str(DATA / "T200_16V.csv"), "--out", str(out),
                 "--no-progress"]) == 0
    capsys.readouterr()
    block = yaml.safe_load(out.read_text())["thrust_curve"]
    entries = block["voltage_table"]
    assert [e["voltage_V"] for e in entries] == [12.0, 16.0]
    for e in entries:
        assert set(e["current"]) == {"command", "current_A"}
    # The block loads in a vehicle and gives the bench current of the 1900 µs row at full forward.
    v = _vehicle("".join("      " + ln + "\n" for ln in out.read_text().split("thrust_curve:\n", 1)[1]
                         .splitlines() if ln.strip() and not ln.lstrip().startswith("#")))
    c = v.thrusters[0].curve()
    from mvp_gnc import calibration as cal

    bench = cal.read_thrust_csv(DATA / "T200_12V.csv")
    assert c.voltage_V == 12.0
    assert c.current_A(1.0) == pytest.approx(bench[bench["pwm_us"] == 1900]["current_A"].iloc[0], abs=1e-12)
    # In-place update of a vehicle's thruster writes it too, and the rest of the file is kept.
    target = tmp_path / "v.yaml"
    target.write_text(BLUEROV.read_text())
    assert main(["fit-thrust", str(DATA / "T200_16V.csv"), "--vehicle", str(target), "--thruster",
                 "t1_front_stbd", "--no-progress"]) == 0
    capsys.readouterr()
    c = mvp_gnc.load_vehicle(str(target)).thrusters[0].curve()
    assert c.voltage_V == 16.0 and c.has_current
    bench16 = cal.read_thrust_csv(DATA / "T200_16V.csv")
    assert c.current_A(-1.0) == pytest.approx(bench16[bench16["pwm_us"] == 1100]["current_A"].iloc[0], abs=1e-12)


def test_a_closed_loop_run_of_the_bluerov2_has_its_energy():
    v = mvp_gnc.load_vehicle(str(BLUEROV))
    log = sim.run(v, 20.0, mode="hold6", events=[sim.Event(0.0, "hold6", {"z": 3.0})])
    e = sim.thruster_energy(log, v)
    assert e["energy_missing"] == ""
    u = log.raw["command"]
    curves = [t.curve() for t in v.thrusters]
    total = sum(np.asarray(c.current_A(u[:, j])) for j, c in enumerate(curves))
    assert e["peak_current_A"] == pytest.approx(float(np.max(total)), rel=1e-12)
    assert 0.0 < e["peak_current_A"] <= 8 * 22.143
    dt = float(log.time_s[1] - log.time_s[0])
    assert e["energy_Wh"] == pytest.approx(float(np.sum(total)) * 14.8 * dt / 3600.0, rel=1e-9)
    assert e["energy_Wh"] > 0.0

