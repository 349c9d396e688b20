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
    monkeypatch.setattr(cli, "COMMANDS", [(("gone",), ".no_such_module", lambda: True, "-")])
    assert main(["gone"]) == 1
    assert "mvp-gnc gone needs the Python package mvp_gnc.no_such_module" in capsys.readouterr().err


def _commands(parser) -> list[str]:
    return list(parser._subparsers._group_actions[0].choices)


def test_every_command_registers_from_the_module_that_owns_it() -> None:
    """cli.COMMANDS is the one list of commands: each module's register() adds exactly the commands
    listed for it, the parser has those in that order and no other, and cli.py defines none."""
    import argparse
    import importlib

    from mvp_gnc import cli

    listed = [c for commands, *_ in cli.COMMANDS for c in commands]
    assert len(listed) == len(set(listed)) == 16
    assert _commands(cli.build_parser()) == listed
    for commands, module, available, _ in cli.COMMANDS:
        if available is not None and not available():
            continue  # listed as unavailable: test_every_command_is_listed_even_where_...
        sub = argparse.ArgumentParser().add_subparsers()
        importlib.import_module(module, "mvp_gnc").register(sub)
        assert tuple(sub.choices) == commands, module
    assert {m for _, m, *_ in cli.COMMANDS} >= {".describe", ".step_cli", ".sim_cli"}
    for inline in ("_check", "_step", "_sim", "_register_check", "_register_step", "_register_sim"):
        assert not hasattr(cli, inline), inline


def test_help_lists_every_command() -> None:
    from mvp_gnc import cli

    out = run("--help")
    assert out.returncode == 0, out.stderr
    listed = [c for commands, *_ in cli.COMMANDS for c in commands]
    shown = [line.split()[0] for line in out.stdout.splitlines() if line.startswith("    ") and line.split()]
    assert [c for c in shown if c in listed] == listed, out.stdout
    assert "unavailable here" not in out.stdout  # this build has every part and every package


def _without(monkeypatch: pytest.MonkeyPatch, package: str) -> None:
    """As if ``package`` were not installed: importing it, or any module of it, raises
    ModuleNotFoundError (None in sys.modules), also where it was imported before."""
    for name in [n for n in sys.modules if n == package or n.startswith(package + ".")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, package, None)


ALPHA = EXAMPLES / "alpha" / "vehicle.yaml"
CAMPAIGN = EXAMPLES / "campaigns" / "articulated_survey.yaml"

#: (the package missing, the pip name the message gives, a command that needs it, quickly): the
#: optional Python packages the commands import when they need them.
MISSING = [
    ("pandas", "pandas", lambda d: ["nav-fixes", str(d / "fixes.csv")]),
    ("pandas", "pandas", lambda d: ["nav-drift", "--vehicle", str(ALPHA), "--seeds", "1", "--no-progress"]),
    ("scipy", "scipy", lambda d: ["nav-consistency", "--vehicle", str(ALPHA), "--runs", "1", "--no-progress"]),
    ("tqdm", "tqdm", lambda d: ["sim", str(EXAMPLES / "alpha" / "survey.yaml"), "--out", str(d), "--duration",
                                "1", "--nav", "truth", "--no-plots", "--json"]),
    ("matplotlib", "matplotlib", lambda d: ["step", str(ALPHA), "--mode", "flight", "--dof", "z", "--step", "0.5",
                                            "--duration", "3", "--out", str(d), "--json"]),
    ("tqdm", "tqdm", lambda d: ["campaign", str(CAMPAIGN), "--out", str(d / "c"), "--no-progress"]),
    ("dask", "distributed", lambda d: ["campaign", str(CAMPAIGN), "--out", str(d / "c"), "--no-progress",
                                       "--scheduler", "tcp://127.0.0.1:9"]),
]


@pytest.mark.parametrize("package,pip,argv", MISSING, ids=[f"{m[2](Path('.'))[0]}-{m[0]}" for m in MISSING])
def test_a_missing_optional_package_is_named_when_the_command_runs(
        package: str, pip: str, argv, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    args = argv(tmp_path)
    _without(monkeypatch, package)
    assert main(args) == 1
    err = capsys.readouterr().err
    last = err.strip().splitlines()[-1]
    assert last.startswith(f"error: mvp-gnc {args[0]} needs the Python package {package}, which is not "
                           "installed (pip install -r requirements/test.txt, or that package alone"), err
    assert last.endswith(f"alone: pip install {pip})" if pip != package else "alone)"), err
    assert "Traceback" not in err


def test_an_import_error_of_mvp_gnc_itself_is_not_called_a_missing_package(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from mvp_gnc import cli

    def broken(args):
        import mvp_gnc.no_such_module  # noqa: F401

    parser = cli.build_parser()
    monkeypatch.setattr(cli, "build_parser", lambda: parser)
    parser._subparsers._group_actions[0].choices["check"].set_defaults(func=broken)
    with pytest.raises(ModuleNotFoundError, match="mvp_gnc.no_such_module"):
        main(["check", str(ALPHA)])


def test_a_command_module_without_its_package_is_still_listed_and_names_it() -> None:
    """pandas missing: the calibration commands' module cannot be imported at all (it imports pandas
    at the top), nor the tuning ones' (they use calibration); they are listed, marked, and name
    pandas when run. The other commands stay as they are."""
    code = ("import sys\nsys.modules['pandas'] = None\n"
            "from mvp_gnc.cli import build_parser, main\n"
            "print(build_parser().format_help())\n"
            "sys.exit(main(['fit-thrust', 'T200.csv', '--out', 'curve.yaml']))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900)
    assert out.returncode == 1, out.stderr
    help_text = " ".join(out.stdout.split())
    off = ("fit-thrust", "calibrate-sensors", "calibration-mission", "align-tracks", "excite", "identify", "tune")
    for command in off:
        assert f"{command} (unavailable here: needs the Python package pandas, which is not installed" in help_text
    assert "check validate a vehicle YAML" in help_text and help_text.count("unavailable here") == len(off)
    assert out.stderr.startswith("error: mvp-gnc fit-thrust needs the Python package pandas, which is not installed")


def test_import_mvp_gnc_and_analysis_pull_neither_matplotlib_nor_pandas() -> None:
    code = ("import sys, mvp_gnc, mvp_gnc.analysis, mvp_gnc.sim, mvp_gnc.missions\n"
            "print(sorted(m for m in ('matplotlib', 'pandas', 'pyarrow', 'tqdm', 'scipy') if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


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
