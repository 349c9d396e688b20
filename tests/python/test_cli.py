"""The mvp-gnc command line: check prints a summary on good files and every error on bad ones."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from mvp_gnc.cli import main

from conftest import EXAMPLES


def run(*args: str) -> subprocess.CompletedProcess[str]:
    # A hang guard only: a busy 2-core machine may take minutes for what an idle one does in seconds.
    return subprocess.run([sys.executable, "-m", "mvp_gnc", *args], capture_output=True, text=True,
                          timeout=900)


def test_help_lists_check() -> None:
    out = run("--help")
    assert out.returncode == 0
    assert "check" in out.stdout
    sub = run("check", "--help")
    assert sub.returncode == 0 and "VEHICLE" not in sub.stderr and "vehicle" in sub.stdout


def test_every_command_is_listed_even_where_its_part_of_the_build_is_off(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """A build without Ceres (or NLopt, OpenCV) still lists identify, excite, tune, fit-thrust ...;
    each says what it needs when run, and a missing Python package is named the same way."""
    from mvp_gnc import _core, cli

    full = set(cli.build_parser()._subparsers._group_actions[0].choices)
    monkeypatch.setattr(_core, "HAVE_TUNING", False)
    monkeypatch.setattr(_core, "HAVE_CALIBRATION", False)
    parser = cli.build_parser()
    assert set(parser._subparsers._group_actions[0].choices) == full
    assert {"identify", "excite", "tune", "fit-thrust", "calibrate-sensors"} <= full
    assert "(unavailable here: needs mvp_gnc built with Ceres" in parser.format_help()
    assert main(["identify", "log.csv", "--vehicle", "v.yaml"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("error: mvp-gnc identify needs mvp_gnc built with Ceres (Debian: libceres-dev)")
    assert main(["fit-thrust", "T200.csv", "--thruster", "bow"]) == 1  # the stand-in takes any arguments
    assert "mvp-gnc fit-thrust needs mvp_gnc built with Ceres" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # --help explains
        main(["tune", "--help"])
    assert "mvp-gnc tune needs mvp_gnc built with Ceres and NLopt" in " ".join(capsys.readouterr().out.split())
    monkeypatch.setattr(cli, "_OPTIONAL", [(("gone",), ".no_such_module", lambda: True, "-")])
    assert main(["gone"]) == 1
    assert "mvp-gnc gone needs the Python package mvp_gnc.no_such_module" in capsys.readouterr().err


def test_no_command_prints_help_and_fails(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    assert "usage: mvp-gnc" in capsys.readouterr().out


def test_check_alpha_describes_it(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(EXAMPLES / "alpha" / "vehicle.yaml")]) == 0
    out = capsys.readouterr().out
    assert "vehicle alpha" in out
    for name in ("surge", "sway_bow", "heave_bow", "heave_stern"):
        assert name in out
    assert "(+1.000, +0.000, +0.000)" in out          # surge pushes +x
    assert "(+0.000, -1.000, +0.000)" in out          # sway_bow pushes -y
    assert "-36.41 (-0.890) .. 48.48 (+0.920)" in out  # the T200 fit's reachable range
    assert "thrusters[2].limits_N.min = -40: beyond what the thrust curve can give" in out
    assert "mode flight {z, pitch, yaw, u}" in out
    assert "OK:" in out and "2 warning(s)" in out


@pytest.mark.parametrize("name", ["articulated_auv", "bluerov2_heavy"])
def test_check_other_examples(name: str) -> None:
    out = run("check", str(EXAMPLES / name / "vehicle.yaml"))
    assert out.returncode == 0, out.stderr
    assert f"vehicle {name}" in out.stdout


def test_check_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "--json", str(EXAMPLES / "articulated_auv" / "vehicle.yaml")]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["num_allocation_columns"] == 6
    art = [t for t in data["thrusters"] if t["kind"] == "articulated"]
    assert len(art) == 2
    for t in art:
        assert t["articulation"]["axis_in_body_frame"] == pytest.approx([0, 1, 0], abs=1e-12)


def test_check_bad_file_lists_every_error_without_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    text = (EXAMPLES / "alpha" / "vehicle.yaml").read_text()
    text = text.replace("mass_kg: 30.8", "mass_kg: -30.8").replace("kind: fixed", "kind: fixd", 1)
    bad.write_text(text + "\nextra_key: 1\n")
    out = run("check", str(bad))
    assert out.returncode == 1
    assert "Traceback" not in out.stderr
    assert "body.mass_kg = -30.8: must be > 0" in out.stderr
    assert "thrusters[0].kind = fixd: expected fixed or articulated" in out.stderr
    assert "extra_key = 1: unknown key" in out.stderr
    assert "3 error(s)" in out.stderr


def test_check_missing_file(tmp_path: Path) -> None:
    out = run("check", str(tmp_path / "missing.yaml"))
    assert out.returncode == 1
    assert "cannot be opened for reading" in out.stderr
    assert "Traceback" not in out.stderr
