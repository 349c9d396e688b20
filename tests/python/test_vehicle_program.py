"""mvp-vehicle, the C++ program that runs on the vehicle, run as a user runs it: in front of the
simulated motor board it flies the articulated AUV's survey within 10 % of ``mvp-gnc sim`` (same
seed); its log survives a SIGKILL but for the last second; SIGTERM stops it cleanly; a replay of
its raw input gives the same log; bad input is a clear error."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from mvp_gnc import missions
from mvp_gnc import vehicle_program as vp

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "examples" / "articulated_auv" / "vehicle.yaml"
SURVEY = ROOT / "examples" / "articulated_auv" / "survey.yaml"


@pytest.fixture(scope="module")
def hil_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("hil")
    summary = vp.run(VEHICLE, SURVEY, log_dir=out, lockstep=True, seed=0)
    return out, summary


def test_the_survey_through_the_board_matches_the_simulated_loop(hil_run):
    out, summary = hil_run
    assert summary["stop_reason"] == "mission complete"
    assert summary["final_state"] == "finished"
    assert summary["link"]["lines"] > 15000 and summary["link"]["bad_checksum"] == 0
    assert summary["log_dropped"] == 0 and summary["log_rows"] == summary["cycles"]
    hil = vp.survey_figures(SURVEY, out)
    sim = missions.run_mission(SURVEY, nav_seed=0).summary
    assert hil["waypoints_reached"] == sim["waypoints_reached"] == 5
    for key in ("cross_track_rms_m", "depth_rms_m"):
        ratio = hil[key] / sim[key]
        print(f"{key}: mvp-vehicle {hil[key]:.4f}, mvp-gnc sim {sim[key]:.4f} (ratio {ratio:.3f})")
        assert abs(ratio - 1.0) <= 0.10, (key, hil[key], sim[key])


def test_a_replay_of_the_raw_input_gives_the_same_log(hil_run, tmp_path):
    out, _ = hil_run
    replay = tmp_path / "replay"
    done = subprocess.run([str(vp.executable()), "--replay", str(out), "--log", str(replay), "--quiet"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    # On simulated time the log waits for its writer: no row is dropped however fast the replay runs.
    assert json.loads((replay / "summary.json").read_text())["log_dropped"] == 0
    a = vp.read_log(out)
    b = vp.read_log(replay)
    assert len(a) == len(b) > 6000
    common = [c for c in a.columns if not c.startswith("true.")]  # the replay has no simulated plant
    assert list(b.columns) == common
    original = (out / "log.csv").read_text().splitlines()
    again = (replay / "log.csv").read_text().splitlines()
    keep = [i for i, c in enumerate(original[0].split(",")) if not c.startswith("true.")]
    for line_a, line_b in zip(original, again):
        cells = line_a.split(",")
        assert ",".join(cells[i] for i in keep) == line_b
    # The replay stops where the original did: the same loop reaches the mission's end on the same input.
    assert json.loads((replay / "summary.json").read_text())["stop_reason"] == "mission complete"


def _wait_rows(log: Path, rows: int, timeout_s: float = 120.0) -> None:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if log.exists() and log.read_text().count("\n") > rows:
            return
        time.sleep(0.1)
    raise AssertionError(f"{log}: fewer than {rows} rows after {timeout_s} s")


def test_a_sigkill_loses_at_most_the_last_second_of_log(tmp_path):
    proc = subprocess.Popen([str(vp.executable()), str(VEHICLE), str(SURVEY), "--log", str(tmp_path), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        _wait_rows(tmp_path / "log.csv", 60)  # 3 s at 20 Hz on the wall clock
        time.sleep(1.0)
        killed_at = time.monotonic()
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    start = json.loads((tmp_path / "run.json").read_text())["start_monotonic_s"]
    elapsed = killed_at - start
    lines = (tmp_path / "log.csv").read_text().splitlines()
    last = lines[-1].split(",")
    if len(last) != len(lines[0].split(",")):  # a row cut short by the kill: the one before counts
        last = lines[-2].split(",")
    lost = elapsed - float(last[0])
    print(f"killed at {elapsed:.2f} s of the run; the log reaches {float(last[0]):.2f} s: {lost:.2f} s lost")
    assert 0.0 <= lost <= 1.0
    assert (tmp_path / "raw.bin").stat().st_size > 1000


def test_sigterm_stops_cleanly_with_a_summary(tmp_path):
    proc = subprocess.Popen([str(vp.executable()), str(VEHICLE), str(SURVEY), "--log", str(tmp_path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _wait_rows(tmp_path / "log.csv", 20)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["stop_reason"] == "signal"
    assert "mvp-vehicle: signal after" in out
    assert summary["cycles"] >= 20 and summary["late"]["samples"] == summary["cycles"]


def test_help_and_bad_input(tmp_path):
    exe = str(vp.executable())
    done = subprocess.run([exe, "--help"], capture_output=True, text=True)
    assert done.returncode == 0 and "--replay LOGDIR" in done.stdout
    done = subprocess.run([exe, str(VEHICLE)], capture_output=True, text=True)
    assert done.returncode == 2 and "expected VEHICLE.yaml MISSION.yaml" in done.stderr
    links = tmp_path / "links.yaml"
    links.write_text("motor_controller: {transport: serial, device: /dev/mvp-none}\nwatchdog_cycles: 0\n")
    done = subprocess.run([exe, str(VEHICLE), str(SURVEY), "--links", str(links)], capture_output=True, text=True)
    assert done.returncode == 1
    assert "watchdog_cycles = 0: expected an integer in [1, 1000]" in done.stderr
    links.write_text("motor_controller: {transport: serial, device: /dev/mvp-none}\n")
    done = subprocess.run([exe, str(VEHICLE), str(SURVEY), "--links", str(links)], capture_output=True, text=True)
    assert done.returncode == 1 and "serial /dev/mvp-none @115200" in done.stderr


# ---- every navigation sensor through its own protocol ------------------------------------------

SENSORS_LINKS = ROOT / "examples" / "articulated_auv" / "links_sensors.yaml"


def _survey_variant(tmp_path: Path, simulation: dict | None = None, health: dict | None = None) -> Path:
    """The articulated AUV's survey with extra simulation keys (faults) and a health block."""
    import yaml

    doc = yaml.safe_load(SURVEY.read_text())
    doc["vehicle"] = str(SURVEY.parent / doc["vehicle"])
    if simulation:
        doc.setdefault("simulation", {}).update(simulation)
    if health is not None:
        doc["health"] = health
    out = tmp_path / "survey_variant.yaml"
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


@pytest.fixture(scope="module")
def sensors_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("hil_sensors")
    summary = vp.run(VEHICLE, SURVEY, log_dir=out, links=SENSORS_LINKS, seed=0)
    return out, summary


def test_the_survey_with_every_sensor_through_its_protocol_matches_the_simulated_loop(sensors_run):
    out, summary = sensors_run
    assert summary["stop_reason"] == "mission complete" and summary["final_state"] == "finished"
    sensors = summary["sensors"]
    duration = summary["time_s"]
    # The IMU's 100 Hz over VectorNav lines (the filter's predict), the DVL's 5 Hz as A50 JSON over
    # TCP, the GNSS's 5 Hz GGA/RMC/VTG: every line well formed, none refused.
    assert sensors["ahrs"]["readings"] >= 99 * duration
    assert sensors["dvl"]["readings"] >= 4.9 * duration
    assert sensors["gnss"]["messages"] >= 3 * 4.9 * duration
    for name in ("ahrs", "dvl", "gnss"):
        s = sensors[name]
        assert s["bad_checksum"] + s["malformed"] + s["oversize"] + s["truncated"] + s["dropped"] == 0, (name, s)
        assert s["out_of_range"] == 0 and s["device_errors"] == 0, (name, s)
    # Underwater the receiver has no fix: counted, never fused; the fixes at the surface are.
    assert sensors["gnss"]["invalid"] > 0 and sensors["gnss"]["readings"] > 0
    hil = vp.survey_figures(SURVEY, out)
    sim = missions.run_mission(SURVEY, nav_seed=0).summary
    assert hil["waypoints_reached"] == sim["waypoints_reached"] == 5
    for key in ("cross_track_rms_m", "depth_rms_m"):
        ratio = hil[key] / sim[key]
        print(f"every sensor through its protocol: {key}: mvp-vehicle {hil[key]:.4f}, mvp-gnc sim {sim[key]:.4f} "
              f"(ratio {ratio:.3f})")
        assert abs(ratio - 1.0) <= 0.10, (key, hil[key], sim[key])


def test_a_replay_of_a_run_with_sensor_drivers_gives_the_same_log(sensors_run, tmp_path):
    out, _ = sensors_run
    replay = tmp_path / "replay"
    done = subprocess.run([str(vp.executable()), "--replay", str(out), "--log", str(replay), "--quiet"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    original = (out / "log.csv").read_text().splitlines()
    again = (replay / "log.csv").read_text().splitlines()
    keep = [i for i, c in enumerate(original[0].split(",")) if not c.startswith("true.")]
    assert len(original) == len(again) > 6000
    for line_a, line_b in zip(original, again):
        cells = line_a.split(",")
        assert ",".join(cells[i] for i in keep) == line_b


def test_a_dvl_outage_through_the_a50_link_is_met_as_in_simulation(tmp_path):
    # 60 s without the DVL mid-survey: the A50 falls silent, the driver declares it stale (counted,
    # logged), the filter dead-reckons on the IMU and the helm's navigation check acts as in
    # `mvp-gnc sim` on the same mission and seed.
    mission = _survey_variant(tmp_path, {"faults": {"sensors": [{"sensor": "dvl", "from_s": 100.0, "to_s": 160.0}]}},
                              {"fail_state": "surface"})
    out = tmp_path / "log"
    summary = vp.run(VEHICLE, mission, log_dir=out, links=SENSORS_LINKS, seed=0)
    sim = missions.run_mission(mission, nav_seed=0).summary
    dvl = summary["sensors"]["dvl"]
    assert dvl["stale"] == 1, dvl
    log = vp.read_log(out)
    events = log[log["event"].astype(str).str.len() > 0]
    stale = events[events["event"].str.startswith("dvl stale")]
    back = events[events["event"] == "dvl heard again"]
    assert len(stale) == 1 and len(back) == 1
    t_stale, t_back = float(stale["time_s"].iloc[0]), float(back["time_s"].iloc[0])
    print(f"DVL outage 100-160 s through the A50 link: stale at {t_stale:.2f} s, heard again at {t_back:.2f} s; "
          f"final state {summary['final_state']} (sim {sim['final_state']}); helm watchdog "
          f"'{summary['health_trip']}' (sim {sim['health']['trip']})")
    # The last report at 99.8 s (5 Hz), stale 1 s later, logged at the next 20 Hz cycle; the first
    # report after the outage at 160 s.
    assert 100.8 <= t_stale <= 100.9 and 160.0 <= t_back <= 160.1
    assert summary["final_state"] == sim["final_state"]
    assert (summary["health_trip"] or None) == sim["health"]["trip"]
    hil = vp.survey_figures(mission, out)
    ratio = hil["cross_track_rms_m"] / sim["cross_track_rms_m"]
    print(f"  cross-track rms: mvp-vehicle {hil['cross_track_rms_m']:.4f}, sim {sim['cross_track_rms_m']:.4f} "
          f"(ratio {ratio:.3f})")
    assert abs(ratio - 1.0) <= 0.15


def test_depth_garbage_from_the_board_is_refused_and_counted(tmp_path):
    links = tmp_path / "links.yaml"
    links.write_text(SENSORS_LINKS.read_text().replace(
        "  # faults:\n  #   depth_garbage: [{from_s: 100, to_s: 110}]",
        "  faults:\n    depth_garbage: [{from_s: 100, to_s: 110}]"))
    out = tmp_path / "log"
    summary = vp.run(VEHICLE, SURVEY, log_dir=out, links=links, seed=0)
    assert summary["stop_reason"] == "mission complete" and summary["final_state"] == "finished"
    refused = summary["sensors"]["barometer"]["out_of_range"]
    # 10 s of BARR at 5 Hz, a third of them plausible (the 50 m jump: the filter's gate refuses it).
    print(f"depth garbage 100-110 s: {refused} BARR refused as out of range; nav rejected "
          f"{int(vp.read_log(out)['nav.rejected'].max())}")
    assert 30 <= refused <= 40
    hil = vp.survey_figures(SURVEY, out)
    assert hil["depth_rms_m"] <= 0.05 and hil["waypoints_reached"] == 5
