"""``mvp-gnc fit-thrust``: help, curve.yaml, in-place vehicle update, plot, errors."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import yaml

os.environ.setdefault("MPLBACKEND", "Agg")

import mvp_gnc  # noqa: E402

if not mvp_gnc.HAVE_CALIBRATION:  # pragma: no cover
    pytest.skip("mvp_gnc built without Ceres (calibration off)", allow_module_level=True)

from mvp_gnc.cli import main  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data" / "thrusters"
VEHICLE = REPO / "examples" / "bluerov2_heavy" / "vehicle.yaml"


def test_help(capsys):
    with pytest.raises(SystemExit) as e:
        main(["fit-thrust", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for flag in ("--out", "--vehicle", "--thruster", "--voltage", "--plot", "--report"):
        assert flag in out


def test_writes_curve_yaml_and_plot(tmp_path, capsys):
    out, png = tmp_path / "curve.yaml", tmp_path / "fit.png"
    assert main(["fit-thrust", str(DATA / "T200_12V.csv"), "--out", str(out),
                 "--plot", str(png), "--compare-mvp"]) == 0
    text = capsys.readouterr().out
    assert "max_fwd_pct" in text and "wrote" in text
    doc = yaml.safe_load(out.read_text())
    block = doc["thrust_curve"]
    assert block["command_range"] == [-1.0, 1.0]
    assert set(block) >= {"forward", "reverse", "dead_band", "voltage_V"}
    assert block["voltage_V"] == 12.0
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    # The block as is, under a thruster of a vehicle file, loads.
    src = VEHICLE.read_text()
    old = "thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}"
    body = out.read_text().split("thrust_curve:\n", 1)[1]
    new_block = "thrust_curve:\n" + "".join("    " + ln + "\n" for ln in body.splitlines())
    v = tmp_path / "v.yaml"
    v.write_text(src.replace("    " + old + "\n", "    " + new_block, 1))
    curve = mvp_gnc.load_vehicle(str(v)).thrusters[0].curve()
    u = np.linspace(-1, 1, 1001)
    assert np.all(np.diff(curve.force(u)) >= 0)
    assert curve.max_usable_command == pytest.approx(1.0, abs=1e-3)


def test_voltage_table_from_two_files(tmp_path, capsys):
    out = tmp_path / "curve.yaml"
    assert main(["fit-thrust", str(DATA / "T200_12V.csv"), str(DATA / "T200_16V.csv"),
                 "--out", str(out), "--nominal-voltage", "14.8"]) == 0
    block = yaml.safe_load(out.read_text())["thrust_curve"]
    assert [e["voltage_V"] for e in block["voltage_table"]] == [12.0, 16.0]
    assert block["nominal_voltage_V"] == 14.8
    text = capsys.readouterr().out
    assert "12.00" in text and "16.00" in text and "wrote" in text


def test_in_place_update_keeps_rest_byte_identical(tmp_path, capsys):
    v = tmp_path / "vehicle.yaml"
    v.write_bytes(VEHICLE.read_bytes())
    before = v.read_bytes()
    assert main(["fit-thrust", str(DATA / "T200_16V.csv"), "--vehicle", str(v),
                 "--thruster", "t5_front_stbd_vert"]) == 0
    after = v.read_bytes()
    line = b"    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}\n"
    start = before.index(line, before.index(b"name: t5_front_stbd_vert"))
    end = start + len(line)
    tail = before[end:]
    assert after.startswith(before[:start]) and after.endswith(tail)
    assert after[start:len(after) - len(tail)].startswith(b"    thrust_curve:\n      command_range:")
    vehicle = mvp_gnc.load_vehicle(str(v))
    t = vehicle.thruster("t5_front_stbd_vert")
    assert t.thrust_curve.shapes[0].forward and t.thrust_curve.shapes[0].voltage_V == 16.0
    # Twice: the block-style value is found and replaced again, rest still identical.
    assert main(["fit-thrust", str(DATA / "T200_12V.csv"), "--vehicle", str(v),
                 "--thruster", "t5_front_stbd_vert"]) == 0
    again = v.read_bytes()
    assert again.startswith(before[:start]) and again.endswith(tail)
    assert mvp_gnc.load_vehicle(str(v)).thruster("t5_front_stbd_vert").thrust_curve.shapes[0] \
        .voltage_V == 12.0


def test_errors_are_messages_not_tracebacks(tmp_path, capsys):
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    assert main(["fit-thrust", str(empty), "--out", str(tmp_path / "c.yaml")]) == 1
    assert "empty file" in capsys.readouterr().err
    assert main(["fit-thrust", str(DATA / "T200_12V.csv"), "--out", str(tmp_path / "c.yaml"),
                 "--neutral-us", "1000"]) == 1
    assert "neutral_us = 1000" in capsys.readouterr().err
    assert main(["fit-thrust", str(DATA / "T200_12V.csv"), "--vehicle", str(VEHICLE),
                 "--thruster", "nope", "--out", str(tmp_path / "v.yaml")]) == 1
    assert "thruster = 'nope'" in capsys.readouterr().err
    assert main(["fit-thrust", str(DATA / "T200_12V.csv")]) == 2


@pytest.mark.parametrize("flag,value", [("--voltage", "nan"), ("--voltage", "1000"),
                                        ("--voltage", "-12"), ("--nominal-voltage", "inf")])
def test_implausible_voltages_are_one_line_errors(tmp_path, capsys, flag, value):
    rc = main(["fit-thrust", str(DATA / "T200_12V.csv"), "--out", str(tmp_path / "c.yaml"),
               flag, value])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith(f"error: {flag} = ") and "expected a supply voltage in (0, 100] V" in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "c.yaml").exists()


def test_broken_vehicle_yaml_is_an_error_before_any_fit(tmp_path, capsys):
    for body in ("name: [unclosed\n", "zz: &r [1, *r]\n", "thrusters: !!python/object:x 1\n"):
        broken = tmp_path / "v.yaml"
        broken.write_text(VEHICLE.read_text() + body)
        rc = main(["fit-thrust", str(DATA / "T200_12V.csv"), "--vehicle", str(broken),
                   "--thruster", "t1_front_stbd"])
        err = capsys.readouterr().err
        assert rc == 1, body
        assert err.startswith("error: "), err
        assert any(k in err for k in (str(broken), "zz", "thrusters")), err
        assert "Traceback" not in err


def test_forces_beyond_any_thruster_warn_of_the_unit(tmp_path, capsys):
    lines = (DATA / "T200_12V.csv").read_text().splitlines()
    scaled = [lines[0]]
    for line in lines[1:]:
        cells = line.split(",")
        cells[5] = str(float(cells[5]) * 1000.0)  # a kgf column in gf-sized numbers
        scaled.append(",".join(cells))
    bad = tmp_path / "x1000.csv"
    bad.write_text("\n".join(scaled) + "\n")
    main(["fit-thrust", str(bad), "--out", str(tmp_path / "c.yaml")])
    err = capsys.readouterr().err
    assert "warning: force_N = " in err and "check the force unit" in err
    main(["fit-thrust", str(DATA / "T200_12V.csv"), "--out", str(tmp_path / "c.yaml")])
    assert "warning: force_N" not in capsys.readouterr().err
