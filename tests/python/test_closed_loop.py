"""Closed loop (controller + allocator + thrust curves + simulator): ALPHA's flight-mode figures
(docs/control_figures.md) with numbers, the log, and the step CLI."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc
import mvp_gnc.sim as sim
from mvp_gnc.cli import main

from conftest import EXAMPLES


@pytest.fixture(scope="module")
def alpha() -> mvp_gnc.Vehicle:
    return mvp_gnc.load_vehicle(EXAMPLES / "alpha" / "vehicle.yaml")


# dof, step, settling bound s, overshoot bound %, steady-state error bound (m, rad, m/s)
ALPHA_FLIGHT = [
    ("z", 1.0, 30.0, 10.0, 0.01),
    ("yaw", math.pi / 2, 30.0, 10.0, math.radians(0.5)),
    ("u", 0.5, 20.0, 100.0, 0.01),
]


@pytest.mark.parametrize("dof,step,settle,overshoot,sse", ALPHA_FLIGHT, ids=[c[0] for c in ALPHA_FLIGHT])
def test_alpha_flight_steps_meet_the_figures(alpha, dof, step, settle, overshoot, sse) -> None:
    res = sim.step_response(alpha, mode="flight", dof=dof, step=step, duration_s=60.0)
    m = res.metrics
    assert m["settling_time_s"] <= settle, m
    assert m["overshoot_percent"] <= overshoot, m
    assert m["steady_state_error"] <= sse, m
    assert m["max_thrust_N"] <= 50.0 + 1e-9  # ALPHA's largest limit
    # the other DOFs of the mode are held: depth within 5 cm during a heading or surge step
    if dof != "z":
        assert np.max(np.abs(res.log.true("z") - 2.0)) < 0.05


@pytest.mark.parametrize("current", [(0.2, 0.0, 0.0), (0.0, 0.2, 0.0)], ids=["ahead", "beam"])
def test_alpha_holds_depth_in_a_current(alpha, current) -> None:
    log = sim.run(alpha, 90.0, mode="flight", current_ned_m_s=current)
    z = log.true("z")
    assert np.max(np.abs(z - 2.0)) <= 0.05
    if current[1] != 0.0:  # from the beam: flight mode does not hold y, so the vehicle drifts
        assert log.true("y")[-1] > 1.0
    else:  # from ahead: u = 0 over ground is held, so the surge thruster works against the drag
        assert np.mean(np.abs(log.raw["force_N"][-200:, 0])) > 0.1
        assert abs(log.true("x")[-1]) < 0.5


def test_without_feedforward_buoyancy_leaves_an_offset(alpha) -> None:
    """ALPHA is 2.5 N buoyant: without the restoring feed-forward only the small integral works on it."""
    res = sim.step_response(alpha, mode="flight", dof="z", step=1.0, duration_s=60.0,
                            restoring_feedforward=False)
    assert res.metrics["steady_state_error"] > 0.02


def test_log_columns_and_files(alpha, tmp_path: Path) -> None:
    log = sim.run(alpha, 5.0, mode="flight", control_rate_Hz=20.0)
    df = log.to_dataframe()
    assert len(df) == 100
    for col in ("time_s", "mode", "true.z", "setpoint.yaw", "tau_desired.u", "tau_achieved.w",
                "force_N.surge", "command.heave_bow", "servo_rad.sway_bow",
                "thrust_actual_N.heave_stern", "status.control", "status.allocation"):
        assert col in df.columns
    assert set(df["mode"]) == {"flight"}
    np.testing.assert_allclose(np.diff(df["time_s"]), 0.05)
    csv = log.to_csv(tmp_path / "log.csv")
    back = sim.read_log(csv)
    np.testing.assert_allclose(back["true.z"], df["true.z"], rtol=0, atol=0)
    pq = log.to_parquet(tmp_path / "log.parquet")
    assert pq is not None
    np.testing.assert_array_equal(sim.read_log(pq)["command.surge"], df["command.surge"])


def test_bad_arguments(alpha) -> None:
    with pytest.raises(ValueError, match="mode = cruise: unknown control mode"):
        sim.run(alpha, 1.0, mode="cruise")
    with pytest.raises(ValueError, match="dof = sway: not controlled in mode flight"):
        sim.step_response(alpha, mode="flight", dof="sway", step=0.1)
    with pytest.raises(ValueError, match="physics_rate_Hz = 5: must be >= control_rate_Hz"):
        sim.run(alpha, 1.0, control_rate_Hz=20.0, physics_rate_Hz=5.0)


def test_step_cli_writes_log_plot_and_summary(tmp_path: Path, capsys) -> None:
    out = tmp_path / "step"
    rc = main(["step", str(EXAMPLES / "alpha" / "vehicle.yaml"), "--mode", "flight", "--dof", "depth",
               "--step", "1.0", "--out", str(out), "--duration", "40"])
    assert rc == 0
    summary = json.loads((out / "summary.json").read_text())
    for key in ("rise_time_s", "overshoot_percent", "settling_time_s", "steady_state_error", "max_thrust_N"):
        assert key in summary
    assert summary["dof"] == "z" and summary["settling_time_s"] <= 30.0
    # Parquet by default, as mvp-gnc sim writes it; no CSV without --csv.
    assert (out / "log.parquet").stat().st_size > 0 and not (out / "log.csv").exists()
    assert (out / "step.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "settling_time_s" in capsys.readouterr().out
    parquet = sim.read_log(out / "log.parquet")
    rows = round(40 * mvp_gnc._core.config.DEFAULT_CONTROL_RATE_HZ)  # one row per control cycle
    assert len(parquet) == rows and parquet["true.z"].iloc[-1] == pytest.approx(3.0, abs=0.05)


def test_step_cli_writes_the_csv_too_on_csv(tmp_path: Path, capsys) -> None:
    out = tmp_path / "step"
    rc = main(["step", str(EXAMPLES / "alpha" / "vehicle.yaml"), "--mode", "flight", "--dof", "depth",
               "--step", "1.0", "--out", str(out), "--duration", "5", "--csv", "--json"])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["files"][:2] == [str(out / "log.parquet"), str(out / "log.csv")]
    parquet, csv = sim.read_log(out / "log.parquet"), sim.read_log(out / "log.csv")
    rows = round(5 * mvp_gnc._core.config.DEFAULT_CONTROL_RATE_HZ)
    assert list(csv.columns) == list(parquet.columns) and len(csv) == len(parquet) == rows
    # The CSV writes each double as the shortest text that reads back to it: the same numbers.
    numeric = [c for c in parquet.columns if parquet[c].dtype.kind == "f"]
    assert numeric and np.array_equal(csv[numeric].to_numpy(), parquet[numeric].to_numpy(), equal_nan=True)


def test_plant_model_error_changes_the_plant_only():
    v = mvp_gnc.load_vehicle(str(EXAMPLES / "alpha" / "vehicle.yaml"))
    events = [sim.Event(0.0, "flight", {"z": 2.0, "u": 0.5, "yaw": 0.0, "pitch": 0.0})]
    x0 = np.zeros(12)
    x0[2] = 2.0

    def run(**kw):
        return sim.run(v, 20.0, events=events, initial_state=x0, mode="flight", control_rate_Hz=10.0,
                       physics_rate_Hz=200.0, **kw).raw

    nominal = run()
    same = run(plant_mass_scale=1.0, plant_damping_scale=1.0)
    assert np.array_equal(nominal["state"], same["state"])
    # Twice the damping: the same controller needs more thrust for the speed it holds.
    draggy = run(plant_damping_scale=2.0)
    late = nominal["time_s"] >= 15.0
    assert np.abs(draggy["force_N"][late]).sum() > 1.2 * np.abs(nominal["force_N"][late]).sum()
    heavy = run(plant_mass_scale=1.1)   # trim kept: the depth holds as nominal
    assert abs(heavy["state"][-1, 2] - nominal["state"][-1, 2]) < 0.05
    assert not np.array_equal(heavy["state"], nominal["state"])
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="plant_mass_scale = "):
            run(plant_mass_scale=bad)
    with pytest.raises(ValueError, match="plant_damping_scale = 0: must be > 0"):
        run(plant_damping_scale=0.0)
