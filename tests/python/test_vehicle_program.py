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
