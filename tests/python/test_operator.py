"""The operator channel from Python, as an operator uses it: ``mvp-vehicle`` in front of the simulated
board on the wall clock, ``mvp_gnc.operator`` talking to its socket. Moves without the token are
refused and change nothing; with it the helm obeys; a token file others may read stops the
program before it starts."""
from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from mvp_gnc import operator as op
from mvp_gnc import vehicle_program as vp

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = ROOT / "examples" / "articulated_auv" / "vehicle.yaml"
SURVEY = ROOT / "examples" / "articulated_auv" / "survey.yaml"
TOKEN = "f00dfeedf00dfeedf00dfeedf00dfeed"


def _links(tmp_path: Path, token_mode: int) -> tuple[Path, Path, Path]:
    token = tmp_path / "operator.token"
    token.write_text(TOKEN + "\n")
    token.chmod(token_mode)
    sock = tmp_path / "op.sock"
    links = tmp_path / "links.yaml"
    links.write_text("motor_controller:\n  transport: simulated\n"
                     f"operator:\n  socket: {sock}\n  token_file: {token}\n  start_state: survey\n"
                     "power:\n  backend: simulated\n  ports:\n    - {name: camera, line: 17}\n")
    return links, sock, token


def _wait_for(predicate, what: str, proc: subprocess.Popen, limit_s: float = 120.0):
    # A bound for a hung program only: a passing run needs a fraction of it.
    t0 = time.monotonic()
    while time.monotonic() - t0 < limit_s:
        assert proc.poll() is None, f"mvp-vehicle exited early ({proc.returncode}) waiting for {what}"
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def test_unauthenticated_moves_are_refused_and_authenticated_ones_obeyed(tmp_path):
    links, sock, token = _links(tmp_path, 0o600)
    proc = subprocess.Popen([str(vp.executable()), str(VEHICLE), str(SURVEY), "--links", str(links),
                             "--duration", "300", "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _wait_for(sock.exists, "the operator socket", proc)
        with op.OperatorClient(sock) as anyone, op.OperatorClient(sock, token_file=token) as operator:
            s = _wait_for(lambda: (lambda s: s if s["navigation"] and s["helm"] == "gps_fix" else None)(anyone.state()),
                          "navigation", proc)
            assert s["pose"].shape == (6,) and s["velocity"].shape == (6,)
            assert abs(s["pose"][2] - 0.1) < 0.3  # awash, as the mission starts
            # No token: refused, and the helm stays where the mission has it (its 30 s timer).
            with pytest.raises(op.OperatorError, match="token"):
                anyone.helm("survey")
            with pytest.raises(op.OperatorError, match="token"):
                anyone.power("camera", True)
            with op.OperatorClient(sock) as guesser:
                wrong = guesser.request({"cmd": "abort", "token": "0" * 32}, check=False)
            assert wrong["ok"] is False and "token" in wrong["error"]
            assert anyone.state()["helm"] == "gps_fix"
            # With it: obeyed.
            assert operator.power("camera", True)["ok"] is True
            assert operator.start()["ok"] is True
            s = _wait_for(lambda: (lambda s: s if s["helm"] == "survey" else None)(anyone.state()), "the survey", proc)
            assert s["power"] == {"camera": True}
            assert s["time_s"] < 30.0  # sooner than the mission's own timer would have
            # The vehicle goes: surge builds up towards the survey's 0.5 m/s.
            s = _wait_for(lambda: (lambda s: s if s["velocity"][0] > 0.2 else None)(anyone.state()), "surge", proc)
            assert np.isfinite(s["pose"]).all()
            with pytest.raises(op.OperatorError, match="not an allowed transition"):
                operator.helm("gps_fix")
    finally:
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert "signal after" in out
    assert not sock.exists()  # removed at exit


def test_a_token_file_others_may_read_stops_the_program_before_it_starts(tmp_path):
    links, sock, token = _links(tmp_path, 0o644)
    done = subprocess.run([str(vp.executable()), str(VEHICLE), str(SURVEY), "--links", str(links), "--duration", "1"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 1
    assert str(token) in done.stderr and "mode 0644" in done.stderr and "0600" in done.stderr, done.stderr
    assert not sock.exists()
    with pytest.raises(PermissionError, match="mode 0644"):
        op.read_token(token)


def test_the_command_line_client(tmp_path):
    links, sock, token = _links(tmp_path, 0o600)
    proc = subprocess.Popen([str(vp.executable()), str(VEHICLE), str(SURVEY), "--links", str(links),
                             "--duration", "300", "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _wait_for(sock.exists, "the operator socket", proc)
        assert op.main(["--socket", str(sock), "state"]) == 0
        assert op.main(["--socket", str(sock), "power", "camera", "on"]) == 1  # no token
        assert op.main(["--socket", str(sock), "--token-file", str(token), "power", "camera", "on"]) == 0
        with op.OperatorClient(sock) as c:
            assert c.state()["power"] == {"camera": True}
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=60)
    assert proc.returncode == 0
