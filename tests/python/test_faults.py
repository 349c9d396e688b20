"""Faults injected from the mission file and survived in the loop: a thruster failure is detected
from the thrusters' telemetry and the allocator stops using it, the health watchdog moves the helm
to its fail state, and the summary reports both what the vehicle believed and the truth."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import mvp_gnc
from mvp_gnc import missions

ROOT = Path(__file__).resolve().parents[2]


def _variant(tmp_path: Path, example: str, simulation: dict, health: dict | None) -> Path:
    """The example survey with extra simulation keys (faults) and a health block, as a file."""
    src = ROOT / "examples" / example / "survey.yaml"
    doc = yaml.safe_load(src.read_text())
    doc["vehicle"] = str(src.parent / doc["vehicle"])
    doc.setdefault("simulation", {}).update(simulation)
    if health is not None:
        doc["health"] = health
    out = tmp_path / f"{example}_faults.yaml"
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


def test_faults_load_and_bad_faults_name_the_field(tmp_path):
    path = _variant(tmp_path, "alpha", {"faults": {
        "thrusters": [{"thruster": "heave_bow", "from_s": 10, "to_s": 20}],
        "sensors": [{"sensor": "dvl", "from_s": 5}, {"sensor": "depth", "from_s": 1, "to_s": 2, "offset": 0.5}]}},
        {"fail_state": "surface"})
    m = missions.load_mission(path)
    f = m.simulation["faults"]
    assert [t.thruster for t in f.thrusters] == ["heave_bow"] and f.thrusters[0].to_s == 20
    assert [(s.sensor, s.kind) for s in f.sensors] == [("dvl", "outage"), ("depth", "offset")]
    assert f.sensors[0].to_s == float("inf") and f.sensors[1].offset[0] == 0.5
    assert m.health["fail_state"] == "surface" and m.health["max_roll_pitch_deg"] == pytest.approx(30.0)

    bad = {
        "faults: {thrusters: [{thruster: x, from_s: 5, to_s: 5}]}": "simulation.faults.thrusters[0].to_s = 5",
        "faults: {sensors: [{sensor: sonar}]}": "simulation.faults.sensors[0].sensor = sonar",
        "faults: {sensors: [{sensor: gps, offset: 1}]}": "simulation.faults.sensors[0].offset = gps",
        "faults: {pumps: []}": "simulation.faults.pumps",
    }
    base = (ROOT / "examples/alpha/survey.yaml").read_text().replace("vehicle: vehicle.yaml",
                                                                   f"vehicle: {ROOT}/examples/alpha/vehicle.yaml")
    for text, message in bad.items():
        p = tmp_path / "bad.yaml"
        p.write_text(base.replace("simulation:\n", "simulation:\n  " + text + "\n", 1))
        with pytest.raises(mvp_gnc.ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
            missions.load_mission(p)
    p = tmp_path / "bad_health.yaml"
    p.write_text(base + "\nhealth: {fail_state: nowhere}\n")
    with pytest.raises(mvp_gnc.ConfigError, match="health.fail_state = nowhere"):
        missions.load_mission(p)
    # The cross-track corridor: off (inf) unless given; its numbers checked with the field named.
    assert m.health["max_cross_track_m"] == float("inf") and m.health["cross_track_for_s"] == 5.0
    assert m.health["cross_track_sigma"] == 0.0
    p.write_text(base + "\nhealth: {fail_state: surface, max_cross_track_m: 3.5, cross_track_for_s: 2, "
                 "cross_track_sigma: 1.5}\n")
    h = missions.load_mission(p).health
    assert (h["max_cross_track_m"], h["cross_track_for_s"], h["cross_track_sigma"]) == (3.5, 2.0, 1.5)
    for text, message in {"max_cross_track_m: 0": "health.max_cross_track_m = 0: must be > 0",
                          "cross_track_for_s: -1": "health.cross_track_for_s = -1: must be > 0",
                          "cross_track_sigma: -0.5": "health.cross_track_sigma = -0.5: must be >= 0"}.items():
        p.write_text(base + f"\nhealth: {{fail_state: surface, {text}}}\n")
        with pytest.raises(mvp_gnc.ConfigError, match=message):
            missions.load_mission(p)
    # A thruster the vehicle does not have is caught when the loop is built.
    path = _variant(tmp_path, "alpha", {"faults": {"thrusters": [{"thruster": "nope"}]}}, None)
    with pytest.raises(ValueError, match=r"simulation.faults.thrusters\[0\].thruster = nope"):
        missions.run_mission(path, duration_s=1.0)


@pytest.fixture(scope="module")
def sway_bow_failure(tmp_path_factory):
    path = _variant(tmp_path_factory.mktemp("sway"), "articulated_auv",
                    {"faults": {"thrusters": [{"thruster": "sway_bow", "from_s": 100.0}]}},
                    {"fail_state": "surface"})
    return missions.run_mission(path)


def test_sway_bow_failure_is_detected_and_the_helm_reaches_its_fail_state(sway_bow_failure):
    res = sway_bow_failure
    s = res.summary
    failures = s["health"]["thruster_failures"]
    assert [f["thruster"] for f in failures] == ["sway_bow"]
    assert failures[0]["how"] == "detected" and failures[0]["evidence"] == "gives far less than asked"
    detected = failures[0]["time_s"]
    assert 100.0 < detected <= 102.0, detected                 # within 2 s of the failure
    assert s["health"]["trip"] == "thruster failure"
    assert s["health"]["trip_time_s"] == pytest.approx(detected, abs=0.06)
    # The helm went to its fail state, with the watchdog as the cause, and never went on surveying.
    watchdog = [h for h in s["transitions"] if h[3] == "watchdog"]
    assert len(watchdog) == 1 and watchdog[0][2] == "surface" and watchdog[0][4] == "thruster failure"
    assert watchdog[0][0] <= detected + 0.06
    raw = res.log.raw
    roll = np.degrees(np.abs(raw["state"][:, 3]))
    assert roll.max() <= 45.0, roll.max()
    # After the failure the allocator gives the failed thruster nothing.
    j = [t.name for t in res.vehicle.thrusters].index("sway_bow")
    assert np.all(raw["force_N"][raw["time_s"] >= detected + 0.05, j] == 0.0)
    # Three thrusters cannot hold this vehicle's roll (its roll and yaw moments come from the stern
    # pair's differential on a 0.12 m arm): the loop says so, stops all thrust, and the vehicle's
    # buoyancy brings it up with its hydrostatic righting moment.
    stopped = s["health"]["thrust_stopped"]
    if stopped is not None:
        assert "thrust stopped" in stopped
        later = raw["time_s"] > s["health"]["thrust_stopped_time_s"] + 0.05
        assert np.all(raw["command"][later] == 0.0)
        assert raw["state"][-1, 2] < 0.3  # floated up: awash at the end
    print(f"sway_bow: failed 100 s, detected {detected:.2f} s, fail state at {watchdog[0][0]:.2f} s, "
          f"thrust stopped: {stopped} at {s['health']['thrust_stopped_time_s']} s, max |roll| "
          f"{roll.max():.1f} deg, final state {s['final_state']}, final depth {raw['state'][-1, 2]:.2f} m")


def test_dvl_outage_never_ends_finished_while_off_track(tmp_path):
    path = _variant(tmp_path, "alpha", {"faults": {"sensors": [{"sensor": "dvl", "from_s": 100.0, "to_s": 160.0}]}},
                    {"fail_state": "surface"})
    res = missions.run_mission(path)
    s = res.summary
    raw = res.log.raw
    error = np.hypot(*(raw["nav_state"][:, :2] - raw["state"][:, :2]).T)
    print(f"DVL outage 100-160 s: final state {s['final_state']}, trip {s['health']['trip']}, waypoints "
          f"{s['waypoints_reached']}/{s['waypoints_total']} (belief {s['waypoints_reached_belief']}), "
          f"cross-track rms {s['cross_track_rms_m']:.3f} m, nav error max {error.max():.2f} m")
    if s["health"]["trip"] is None:
        # Completed within the mission's goals: every waypoint truly reached, on the line.
        assert s["waypoints_reached"] == s["waypoints_total"]
        assert s["cross_track_rms_m"] <= 0.5
        assert error.max() <= 4.0  # never further off than the acceptance radius
    else:
        watchdog = [h for h in s["transitions"] if h[3] == "watchdog"]
        assert watchdog and watchdog[0][2] == "surface"
        assert watchdog[0][0] >= 100.0  # not before the outage
    # Both views are reported; "completed" only with every waypoint truly reached.
    assert "waypoints_reached_belief" in s and "nav_horizontal_final_m" in s
    assert s["outcome"] != "completed" or s["waypoints_reached"] == s["waypoints_total"]


def test_without_its_dvl_alpha_ends_in_the_fail_state_not_completed(tmp_path):
    # The whole survey without a DVL: the estimate drifts (tens of metres) while the path behavior
    # counts its waypoints on it. The navigation check trips on the growing position 1-sigma.
    path = _variant(tmp_path, "alpha", {"faults": {"sensors": [{"sensor": "dvl"}]}}, {"fail_state": "surface"})
    s = missions.run_mission(path).summary
    print(f"no DVL: outcome {s['outcome']}, trip at {s['health']['trip_time_s']:.1f} s, waypoints "
          f"{s['waypoints_reached']}/{s['waypoints_total']} (belief {s['waypoints_reached_belief']}), "
          f"final nav error {s['nav_horizontal_final_m']:.1f} m")
    assert s["health"]["trip"] == "navigation uncertainty"
    assert s["outcome"] == "failed: navigation uncertainty"
    # The same mission without a health block is the case that misled: it believes it is done.
    path = _variant(tmp_path, "alpha", {"faults": {"sensors": [{"sensor": "dvl"}]}}, None)
    s = missions.run_mission(path).summary
    print(f"no DVL, no watchdog: outcome {s['outcome']}, waypoints {s['waypoints_reached']}/"
          f"{s['waypoints_total']} (belief {s['waypoints_reached_belief']}), final nav error "
          f"{s['nav_horizontal_final_m']:.1f} m")
    assert s["waypoints_reached_belief"] > s["waypoints_reached"]
    assert s["outcome"] != "completed"


def test_faults_from_python_override_the_mission(tmp_path):
    path = ROOT / "examples/alpha/survey.yaml"
    faults = mvp_gnc.MissionFaults(thrusters=[mvp_gnc.ThrusterFault("heave_bow", from_s=35.0, to_s=36.0)])
    res = missions.run_mission(path, duration_s=45.0, faults=faults)
    # A one-second failure is long enough to be detected (0.5 s) and the run carries on without a
    # health block (no fail state): the thruster stays out of the allocation.
    s = res.summary
    assert [f["thruster"] for f in s["health"]["thruster_failures"]] == ["heave_bow"]
    assert 35.0 < s["health"]["thruster_failures"][0]["time_s"] <= 36.0
    assert s["health"]["trip"] is None
    with pytest.raises(ValueError, match="ThrusterFault.to_s = 1: must be > from_s"):
        mvp_gnc.ThrusterFault("heave_bow", from_s=2.0, to_s=1.0)
    with pytest.raises(ValueError, match="offset = gps"):
        mvp_gnc.SensorFault("gps", offset=1.0)


def test_cli_fault_option(tmp_path, capsys):
    from mvp_gnc import cli, sim_cli

    mission = str(ROOT / "examples/alpha/survey.yaml")
    assert cli.main(["sim", mission, "--out", str(tmp_path), "--no-plots", "--duration", "45",
                     "--fault", "heave_bow@35-36", "--fault", "depth@40-45+0.5"]) == 0
    text = capsys.readouterr().out
    assert "thruster heave_bow failed (detected at 35." in text
    s = (tmp_path / "summary.json").read_text()
    assert '"thruster": "heave_bow"' in s
    for bad, message in (("heave_bow", "expected TARGET@FROM"), ("dvl@x", "expected TARGET@FROM"),
                         ("heave_bow@1+2", "an offset applies to a sensor"),
                         ("nope@1", r"simulation.faults.thrusters\[0\].thruster = nope")):
        with pytest.raises(ValueError, match=message):
            sim_cli.parse_faults([bad], mvp_gnc.MissionFaults()) if "nope" not in bad else \
                missions.run_mission(mission, duration_s=1.0, faults=sim_cli.parse_faults([bad], mvp_gnc.MissionFaults()))


def test_motor_link_loss_sends_the_helm_to_its_fail_state_and_holds_thrust_at_zero(tmp_path):
    # The articulated survey loses its motor controller's link at 100 s for 5 s: the board keeps the
    # last commands for 3 s, then neutral; the loop hears no telemetry for 0.4 s, trips the watchdog
    # ("motor link lost": the helm to surface) and holds thrust at zero, also once the link is back.
    path = _variant(tmp_path, "articulated_auv", {"faults": {"motor_link": [{"from_s": 100.0, "to_s": 105.0}]}},
                    {"fail_state": "surface"})
    m = missions.load_mission(path)
    links = m.simulation["faults"].motor_link
    assert [(f.from_s, f.to_s) for f in links] == [(100.0, 105.0)]
    res = missions.run_mission(m)
    s = res.summary
    assert s["health"]["trip"] == "motor link lost"
    assert s["health"]["trip_time_s"] == pytest.approx(100.4, abs=1e-6)
    assert s["health"]["thrust_stopped"] == "motor link lost: thrust held at zero"
    watchdog = [h for h in s["transitions"] if h[3] == "watchdog"]
    assert len(watchdog) == 1 and watchdog[0][2] == "surface" and watchdog[0][4] == "motor link lost"
    assert s["outcome"] == "failed: motor link lost" and s["health"]["thruster_failures"] == []
    raw = res.log.raw
    t = raw["time_s"]
    assert np.all(raw["command"][t >= 100.4 - 1e-9] == 0.0)
    actual = np.abs(raw["thrust_actual_N"])
    assert actual[(t > 100.5) & (t < 102.9)].max() > 0.1      # the board holds the last commands
    assert actual[t > 105.0].max() < 1e-3                     # then neutral, and nothing after
    # The mission file's window is checked like the others'.
    bad = tmp_path / "bad.yaml"
    bad.write_text(path.read_text().replace("to_s: 105.0", "to_s: 99.0"))
    with pytest.raises(mvp_gnc.ConfigError, match=r"simulation.faults.motor_link\[0\].to_s = 99"):
        missions.load_mission(bad)
    with pytest.raises(ValueError, match="MotorLinkFault.to_s = 1: must be > from_s"):
        mvp_gnc.MotorLinkFault(from_s=2.0, to_s=1.0)
