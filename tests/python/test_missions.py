"""Missions: KML import of a Google-Earth-style file, strict loading, the survey runs with its
numbers (the issue's goals on a short mission), and the `mvp-gnc sim` command."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc
import mvp_gnc.missions as missions
import mvp_gnc.sim
from mvp_gnc.cli import main

from conftest import EXAMPLES, REPO

DATA = REPO / "tests" / "data" / "missions"


def test_kml_google_earth_export_structure_and_depths() -> None:
    marks = missions.read_kml(DATA / "survey_google_earth.kml", default_depth_m=3.0)
    assert [(m.name, m.kind) for m in marks] == [("Survey lines", "LineString"), ("Recovery", "Point"),
                                                 ("Clamped", "Point")]
    line = marks[0].points
    np.testing.assert_allclose(line[:, 0], [41.4906, 41.49087, 41.49087, 41.4906])   # lat
    np.testing.assert_allclose(line[:, 1], [-71.4197, -71.4197, -71.41934, -71.41934])  # lon
    # absolute: a negative altitude is a depth; 0 takes the default depth
    np.testing.assert_allclose(line[:, 2], [2.0, 4.0, 3.0, 3.5])
    assert marks[1].points[0, 2] == 3.0           # altitude 0 → default
    assert marks[2].points[0, 2] == 3.0           # clampToGround ignores -7 → default
    wps = missions.kml_waypoints(DATA / "survey_google_earth.kml", 3.0)
    np.testing.assert_array_equal(wps, line)
    pts = missions.kml_waypoints(DATA / "survey_google_earth.kml", 3.0, placemark="Recovery")
    assert pts.shape == (1, 3)
    with pytest.raises(ValueError, match="placemark = Nowhere"):
        missions.kml_waypoints(DATA / "survey_google_earth.kml", 3.0, placemark="Nowhere")


def test_kml_list_in_a_mission_becomes_local_ned(tmp_path: Path) -> None:
    kml = (DATA / "survey_google_earth.kml").resolve()
    vehicle = (EXAMPLES / "alpha" / "vehicle.yaml").resolve()
    (tmp_path / "m.yaml").write_text(f"""
name: from_kml
vehicle: {vehicle}
datum: {{lat_deg: 41.4906, lon_deg: -71.4197}}
waypoints:
  survey: {{kml: {kml}, default_depth_m: 3.0}}
behaviors:
  lines: {{type: path_following, waypoints: survey, surge_speed_m_s: 1.0}}
states:
  s: {{mode: flight, behaviors: {{lines: 1}}}}
initial: s
""")
    m = missions.load_mission(tmp_path / "m.yaml")
    ned = m.waypoints["survey"]
    # 0.00027° of latitude ≈ 30.0 m north; 0.00036° of longitude at 41.49° ≈ 30.06 m east (WGS84)
    np.testing.assert_allclose(ned[0], [0.0, 0.0, 2.0], atol=1e-6)
    np.testing.assert_allclose(ned[1], [29.99, 0.0, 4.0], atol=0.05)
    np.testing.assert_allclose(ned[2], [29.99, 30.06, 3.0], atol=0.05)


def test_strict_loader_names_every_problem(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("""
name: bad
vehicle: nowhere.yaml
behaviors:
  go: {type: depth, depth_m: 2}
states:
  s: {mode: flight, behaviors: {go: 1}, colour: blue}
initial: t
""")
    m = missions.load_mission  # the state error comes from the loader, the rest from the helm
    with pytest.raises(mvp_gnc.ConfigError, match=r"states.s.colour = blue: unknown key"):
        m(tmp_path / "bad.yaml")


SHORT = """
name: short_survey
vehicle: {vehicle}
waypoints:
  legs:
    frame: ned
    points: [[20, 0, 2], [20, 20, 3], [40, 20, 2.5]]
behaviors:
  lines:
    type: path_following
    waypoints: legs
    surge_speed_m_s: 0.5
    lookahead_min_m: 2.0
    lookahead_max_m: 4.0
    acceptance_radius_m: 3.0
    pitch_assist_max_rad: 0.15
  up: {{type: depth, depth_m: 0.0}}
states:
  survey:
    mode: flight5
    hold: {{roll: 0.0}}
    behaviors: {{lines: {{priority: 10, on_done: surface}}}}
  surface:
    mode: flight5
    hold: {{roll: 0.0, pitch: 0.0, u: 0.0}}
    behaviors: {{up: 10}}
initial: survey
simulation:
  duration_s: 300
  physics_rate_Hz: 200
  initial_state: {{z: 1.0}}
  slew_limits: false
  end_state: surface
  end_after_s: 5
"""


@pytest.fixture(scope="module")
def short_survey(tmp_path_factory) -> missions.MissionResult:
    path = tmp_path_factory.mktemp("m") / "short.yaml"
    path.write_text(SHORT.format(vehicle=(EXAMPLES / "articulated_auv" / "vehicle.yaml").resolve()))
    # The guidance figures on the true state; tests/python/test_navigation_loop.py flies the same
    # survey on the EKF's estimate (the default).
    return missions.run_mission(path, navigation="truth")


def test_short_articulated_survey_meets_the_goals(short_survey: missions.MissionResult) -> None:
    s = short_survey.summary
    assert s["waypoints_reached"] == s["waypoints_total"] == 3
    assert s["final_state"] == "surface"
    assert s["cross_track_rms_m"] < 0.5
    assert s["depth_rms_m"] < 0.1
    for seg in s["segments"]:
        assert seg["cross_track_rms_m"] < 0.5 and seg["depth_rms_m"] < 0.1, seg
    legs = short_survey.segments()
    assert list(legs["segment"]) == [0, 1, 2] and (legs["length_m"] > 19.9).all()
    assert 0 < s["thrust_change_switch_peak_N"] < 2.0 * s["thrust_change_tracking_peak_N"]
    assert s["max_thrust_N"] <= 35.0 + 1e-9           # within the vehicle's limits
    lo, hi = s["servo_angle_range_rad"]
    assert -2.356 - 1e-9 <= lo < hi <= 2.356 + 1e-9
    assert s["real_time_factor"] > 1.0


def test_survey_log_has_helm_columns(short_survey: missions.MissionResult) -> None:
    df = short_survey.log.to_dataframe()
    assert {"helm.state", "helm.progress", "owner.yaw", "owner.roll"} <= set(df.columns)
    assert set(df["helm.state"]) == {"survey", "surface"}
    on_survey = df["helm.state"] == "survey"
    assert set(df.loc[on_survey, "owner.yaw"]) == {"lines"}
    assert set(df["owner.roll"]) == {"hold"}
    assert sorted(set(df.loc[on_survey, "helm.progress"])) == [0, 1, 2]
    # unowned z in the surface state? `up` owns it: never the implicit 0 of MVP
    assert set(df.loc[~on_survey, "owner.z"]) == {"up"}


def test_sim_cli_writes_log_summary_and_plots(tmp_path: Path) -> None:
    path = tmp_path / "short.yaml"
    path.write_text(SHORT.format(vehicle=(EXAMPLES / "articulated_auv" / "vehicle.yaml").resolve())
                    .replace("duration_s: 300", "duration_s: 40"))
    assert main(["sim", str(path), "--out", str(tmp_path / "out"), "--csv", "--plots"]) == 0
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    for key in ("waypoints_reached", "cross_track_rms_m", "cross_track_max_m", "depth_rms_m", "time_s",
                "max_thrust_N", "servo_angle_range_rad", "real_time_factor",
                "thrust_change_switch_peak_N", "thrust_change_tracking_peak_N", "segments"):
        assert key in summary
    assert summary["time_s"] == pytest.approx(40.0)
    for name in ("log.csv", "path3d.png", "actuators.png", "states.png"):
        assert (tmp_path / "out" / name).stat().st_size > 1000
    df = mvp_gnc.sim.read_log(tmp_path / "out" / "log.csv")
    assert "owner.yaw" in df.columns and len(df) == 800
    # The Parquet log holds the same table as the CSV (the CSV's numbers read back exactly).
    pq = mvp_gnc.sim.read_log(tmp_path / "out" / "log.parquet")
    assert list(pq.columns) == list(df.columns)
    np.testing.assert_array_equal(pq["true.x"].to_numpy(), df["true.x"].to_numpy())
    assert list(pq["owner.yaw"].fillna("")) == list(df["owner.yaw"].fillna(""))


def test_sim_cli_defaults_write_parquet_and_summary_only(tmp_path: Path, capsys) -> None:
    """Without --csv and --plots the command writes log.parquet and summary.json, nothing else,
    and says so; --no-plots (the default spelled out) is accepted."""
    path = tmp_path / "short.yaml"
    path.write_text(SHORT.format(vehicle=(EXAMPLES / "articulated_auv" / "vehicle.yaml").resolve())
                    .replace("duration_s: 300", "duration_s: 10"))
    out = tmp_path / "out"
    assert main(["sim", str(path), "--out", str(out), "--nav", "truth"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["log.parquet", "summary.json"]
    wrote = [line for line in capsys.readouterr().out.splitlines() if line.startswith("  wrote ")]
    assert len(wrote) == 1 and re.fullmatch(rf"  wrote {re.escape(str(out / 'log.parquet'))}( \([\d.]+ MB\))?, "
                                            rf"{re.escape(str(out / 'summary.json'))}", wrote[0]), wrote
    assert len(mvp_gnc.sim.read_log(out / "log.parquet")) == 200  # 10 s at 20 Hz
    again = tmp_path / "again"
    assert main(["sim", str(path), "--out", str(again), "--nav", "truth", "--no-plots"]) == 0
    assert sorted(p.name for p in again.iterdir()) == ["log.parquet", "summary.json"]


def _old_csv_lines(log: "mvp_gnc.sim.SimLog") -> list[str]:
    """The log's CSV built value by value from the C++ result (the reference the vectorised
    writer must equal): numbers as repr(float(x)), text columns from their codes."""
    from mvp_gnc.sim import _STATUS
    r = log.raw
    special = {-1: "last", -2: "hold", -3: ""}
    cols = log.columns()
    lines = [",".join(cols)]
    for k in range(len(r["time_s"])):
        row = []
        for name, col in cols.items():
            if name == "mode":
                row.append(log.modes[r["mode"][k]])
            elif name.startswith("status."):
                key = {"status.nav": "nav_status", "status.control": "control_status",
                       "status.allocation": "allocation_status"}[name]
                row.append(_STATUS[int(r[key][k])])
            elif name == "helm.state":
                row.append(log.helm_states[r["helm_state"][k]] if r["helm_state"][k] >= 0 else "")
            elif name.startswith("owner."):
                c = int(r["helm_owner"][k, mvp_gnc.DOF_NAMES.index(name[len("owner."):])])
                row.append(log.owner_names[c] if c >= 0 else special[c])
            else:
                row.append(repr(float(col[k])))
        lines.append(",".join(row))
    return lines


def test_log_csv_equals_the_value_by_value_reference(short_survey, tmp_path: Path) -> None:
    """The CSV writer formats whole columns at once: the file is byte for byte the one built value
    by value (every column kind: numbers, integer counters, modes, statuses, helm states, owners
    by name and the declared hold)."""
    cols = short_survey.log.columns()  # the whole survey on the truth: both states, every owner kind
    assert set(cols["helm.state"]) == {"survey", "surface"}
    assert set(np.concatenate([v for k, v in cols.items() if k.startswith("owner.")])) >= {"lines", "up", "hold"}
    path = tmp_path / "short.yaml"  # and its start on the EKF: the navigation columns
    path.write_text(SHORT.format(vehicle=(EXAMPLES / "articulated_auv" / "vehicle.yaml").resolve())
                    .replace("duration_s: 300", "duration_s: 20"))
    ekf = missions.run_mission(path, navigation="ekf").log
    assert {"est.x", "nav.accepted", "nav.nees", "status.nav", "helm.progress"} <= set(ekf.columns())
    for k, log in enumerate((short_survey.log, ekf)):
        got = log.to_csv(tmp_path / f"log{k}.csv").read_text().splitlines()
        want = _old_csv_lines(log)
        assert len(got) == len(want) == len(log.time_s) + 1
        assert got == want


def test_sim_cli_help_and_bad_mission(tmp_path: Path, capsys) -> None:
    with pytest.raises(SystemExit):
        main(["sim", "--help"])
    assert "summary.json" in capsys.readouterr().out
    (tmp_path / "x.yaml").write_text("name: x\n")
    assert main(["sim", str(tmp_path / "x.yaml"), "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "vehicle = (missing)" in err and "states = (missing)" in err


def test_sim_cli_operator_transitions(tmp_path: Path, capsys) -> None:
    path = tmp_path / "short.yaml"
    text = SHORT.format(vehicle=(EXAMPLES / "articulated_auv" / "vehicle.yaml").resolve())
    text = text.replace("    behaviors: {{lines: {{priority: 10, on_done: surface}}}}".format(),
                        "    behaviors: {lines: {priority: 10, on_done: surface}}\n    transitions: [surface]")
    path.write_text(text.replace("duration_s: 300", "duration_s: 20"))
    out = tmp_path / "out"
    assert main(["sim", str(path), "--out", str(out), "--no-plots",
                 "--operator", "5:nowhere", "--operator", "10:surface"]) == 0
    printed = capsys.readouterr().out
    assert "operator at 5 s -> nowhere: refused (state = nowhere: unknown state" in printed
    summary = json.loads((out / "summary.json").read_text())
    assert [a["accepted"] for a in summary["operator"]] == [False, True]
    t, a, b, cause = summary["transitions"][1][:4]
    assert (t, a, b, cause) == (pytest.approx(10.0), "survey", "surface", "operator")
    assert main(["sim", str(path), "--out", str(out), "--operator", "soon"]) == 1
