"""The benchmark harnesses run end to end, tiny: bench/run_allocation_bench.py (the C++ replay
benches from the build tree, the DAQP peer the set-up built into build/bench-peers, OSQP and
quadprog) and bench/run_control_bench.py (the C++ closed loop and controller beside the numpy
reference), bench/run_tuning_bench.py (identification, tuning and the TRUE-simulator check of one
mode, tiny budgets). Nothing here builds or downloads a peer; the timeouts are only a guard against a hung
run (generous: a busy 2-core machine must never hit them), never a speed check."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from conftest import REPO

# A stuck run becomes a failure rather than a hung suite; far above any real run's time.
SAFETY_TIMEOUT_S = 600


def test_allocation_bench_smoke() -> None:
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_allocation_bench.py"), "--smoke"],
                         capture_output=True, text=True, timeout=SAFETY_TIMEOUT_S)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    for case in ("alpha/flight", "articulated/flight5", "bluerov2/hold6", "azimuth4+vert2/dp5",
                 "overactuated16/hold6"):
        assert text.count(case) >= 4, f"{case} missing from:\n{text}"
    assert "DAQP/ours" in text and "Full Allocator::allocate()" in text
    assert "1 - cos(pi/32) = 0.00482" in text
    assert "summary: oracle agreement OK" in text, text
    # The summary reports each goal as the table does: as many cases met as rows saying "yes".
    table = text[text.index("Ratios (peer / ours"):text.index("Full Allocator::allocate()")]
    cases = ("alpha/flight", "articulated/flight5", "bluerov2/hold6", "azimuth4+vert2/dp5",
             "overactuated16/hold6")
    rows = [line.split() for line in table.splitlines() if line.split()[:1] and line.split()[0] in cases]
    assert len(rows) == 5, table
    summary = [l for l in text.splitlines() if l.startswith("summary: ")][-1]
    for col, label in ((-3, "faster"), (-2, "within 1.2x in every run"), (-1, "p99 below")):
        met = sum(r[col] == "yes" for r in rows)
        assert f"{label} {met}/5 cases" in summary, (label, met, summary)
    # quadprog's timed region is solve_qp alone, and the note says so.
    assert "quadprog.solve_qp(G, a, C, b) alone" in text


def test_allocation_bench_names_the_setup_step_without_its_peer(tmp_path) -> None:
    """Without the prebuilt DAQP peer the bench stops at once, naming the set-up step; it builds
    and downloads nothing."""
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_allocation_bench.py"), "--smoke",
                          "--peers-dir", str(tmp_path / "none"), "--work-dir", str(tmp_path / "work")],
                         capture_output=True, text=True, timeout=SAFETY_TIMEOUT_S)
    assert out.returncode == 2, out.stdout + out.stderr
    assert "DAQP replay peer is not built" in out.stderr and "bash scripts/setup.sh" in out.stderr, out.stderr
    assert not (tmp_path / "none").exists() and not (tmp_path / "work").exists()


def test_control_bench_smoke() -> None:
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_control_bench.py"), "--smoke"],
                         capture_output=True, text=True, timeout=SAFETY_TIMEOUT_S)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    assert "Real-time factor" in text and "Controller step, ns per call" in text, text
    rows = json.loads([l for l in text.splitlines() if l.startswith("json: ")][-1][len("json: "):])
    assert [r["vehicle"] for r in rows] == ["alpha", "articulated_auv", "bluerov2_heavy"]
    for r in rows:
        # The numpy loop is the same loop: it flies the same manoeuvre as the C++ one (to the QP
        # solvers' tolerance), and every figure is a positive number.
        assert r["dz"] < 1e-3 and r["dyaw"] < 1e-2, r
        # ... and the loop with the EKF and the helm (the goal's figure) has its own.
        for key in ("ours", "peer", "ours_wall", "peer_wall", "gnc", "gnc_wall", "step_ns", "np_ns", "plant",
                    "alloc"):
            assert r[key] > 0.0, (key, r)


def test_campaign_bench_smoke() -> None:
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_campaign_bench.py"), "--smoke"],
                         capture_output=True, text=True, timeout=SAFETY_TIMEOUT_S)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    assert "local, 1 process" in text and "local pool, 2 processes" in text, text
    # Every other setting computed the same table as the one process did.
    assert text.count("table equal bit for bit") == text.count("runs/s,"), text
    assert "estimate, 10 000 runs on 64 cores" in text, text


def test_tuning_bench_smoke() -> None:
    import mvp_gnc
    if not getattr(getattr(mvp_gnc._core, "tuning", None), "HAVE_AUTOTUNE", False):
        pytest.skip("mvp_gnc built without NLopt (auto-tuning off)")
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_tuning_bench.py"), "--smoke",
                          "--cases", "alpha/flight"],
                         capture_output=True, text=True, timeout=SAFETY_TIMEOUT_S)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    assert "alpha / flight (z, pitch, yaw, u)" in text, text
    for label in ("TRUE ", "TRUE, damping -20 %", "TRUE, damping +20 %"):
        assert label in text, text
    assert "evaluations/s: C++" in text and "numpy loop" in text and "tuning time per mode" in text, text


def test_sensor_parser_bench_smoke() -> None:
    # Every line of the same bytes parses on both sides: the C++ parsers and pynmea2 / json.
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_sensor_parser_bench.py"), "--seconds", "0.01"],
                         capture_output=True, text=True, timeout=SAFETY_TIMEOUT_S)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    assert "nmea (mvp parse_nmea)" in text and "(60000 lines, 60000 parsed" in text, text
    assert "a50 (mvp parse_a50" in text and "(5000 lines, 5000 parsed" in text, text
    assert "nmea (pynmea2 1.19.0" in text and "(60000 lines, 60000 parsed)" in text, text
    assert "a50 (Python json.loads" in text and "(5000 lines, 5000 parsed)" in text, text


def test_sim_command_bench_smoke() -> None:
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_sim_command_bench.py"), "--smoke"],
                         capture_output=True, text=True, timeout=SAFETY_TIMEOUT_S)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    for label in ("mvp-gnc --help (start-up)", "mvp-gnc sim (whole command, defaults)", "less the start-up",
                  "the loop (summary.json", "--csv (log.csv too)", "--plots (+ figures)",
                  "where one run's time goes", "write log.parquet", "write log.csv"):
        assert label in text, (label, text)
    doc = json.loads([l for l in text.splitlines() if l.startswith("json: ")][-1][len("json: "):])
    # The defaults write the Parquet log and the summary, nothing else; every figure is positive and
    # the goal line says what the ratio says.
    assert doc["files"] == ["log.parquet", "summary.json"], doc
    assert doc["help_s"] > 0 and doc["sim_s"] > 0 and doc["loop_s"] > 0, doc
    assert doc["met"] == (doc["ratio"] <= doc["goal"] == 2.0), doc
    assert f"goal <= 2x: {'YES' if doc['met'] else 'NO'}" in text, text
    # One repetition is a harness check, and the goal line says it is not a measurement.
    assert "fewer than 3 repetitions: not a measurement of the goal" in text, text
