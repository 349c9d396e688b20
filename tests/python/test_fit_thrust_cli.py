"""``mvp-gnc fit-thrust``: help, curve.yaml, in-place vehicle update, plot, errors."""

from __future__ import annotations

import json
import os
import re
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


def t200_block(text: str) -> str:
    """One of the BlueROV2 file's eight identical T200 thrust-curve blocks (force fit, voltage and
    bench current), up to its thruster's limits_N line."""
    start = text.index("    thrust_curve:\n      coefficients: [0.06165")
    return text[start:text.index("    limits_N:", start)]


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
    body = out.read_text().split("thrust_curve:\n", 1)[1]
    new_block = "thrust_curve:\n" + "".join("    " + ln + "\n" for ln in body.splitlines())
    v = tmp_path / "v.yaml"
    v.write_text(src.replace(t200_block(src), "    " + new_block, 1))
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
    line = t200_block(before.decode("utf-8")).encode("utf-8")
    start = before.index(line, before.index(b"name: t5_front_stbd_vert"))
    end = start + len(line)
    tail = before[end:]
    assert after.startswith(before[:start]) and after.endswith(tail)
    assert after[start:len(after) - len(tail)].startswith(b"    thrust_curve:\n      command_range:")
    vehicle = mvp_gnc.load_vehicle(str(v))
    t = vehicle.thruster("t5_front_stbd_vert")
    # Written in Bernstein form (forces in N), not as monomial coefficients.
    shape = t.thrust_curve.shapes[0]
    assert not shape.forward and len(shape.forward_pieces.bernstein) == 1
    assert shape.voltage_V == 16.0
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
    assert "--neutral-us = 1000" in capsys.readouterr().err  # the flag, not the keyword
    assert main(["fit-thrust", str(DATA / "T200_12V.csv"), "--vehicle", str(VEHICLE),
                 "--thruster", "nope", "--out", str(tmp_path / "v.yaml")]) == 1
    assert "thruster = 'nope'" in capsys.readouterr().err
    assert main(["fit-thrust", str(DATA / "T200_12V.csv")]) == 2


T100_HEAD = "pwm_width,thrust_lbs,rpm,thrust_kg,efficiency_out_of_100\n"


def _t100(path):
    """A T100-style table (pwm_width µs, thrust in lbs, no voltage), as in Blue Robotics' older data."""
    pwm = np.arange(1100, 1901, 20)
    u = (pwm - 1500) / 400.0
    lbs = np.where(np.abs(u) < 0.08, 0.0, np.where(u > 0, 5.0 * u ** 2, -4.0 * u ** 2))
    rows = "".join(f"{p},{f:.3f},{int(3000 * abs(x))},{f / 2.2:.4f},50\n" for p, f, x in zip(pwm, lbs, u))
    path.write_text(T100_HEAD + rows)
    return path


def test_folder_with_another_model_skips_it_with_a_note(tmp_path, capsys):
    folder = tmp_path / "thrusters"
    folder.mkdir()
    (folder / "T200_12V.csv").write_bytes((DATA / "T200_12V.csv").read_bytes())
    _t100(folder / "T100_pwm_thrust_conversion.csv")
    out = tmp_path / "curve.yaml"
    assert main(["fit-thrust", str(folder), "--out", str(out), "--no-progress"]) == 0
    cap = capsys.readouterr()
    assert (f"note: {folder / 'T100_pwm_thrust_conversion.csv'}: skipped: another thruster model "
            "(T100) than the other files (T200); no voltage, while the other files have one") in cap.err
    assert "--voltage" in cap.err and "voltage_V" not in cap.err
    lines = cap.out.splitlines()
    assert lines[0] == ("thrust fit of T200_12V.csv: 201 rows, 12 V; 1 file(s) left out (see note)")
    assert re.match(r"  worst error 0\.\d\d % of full thrust \(goal <= 1 %\), monotone yes; force "
                    r"range -\d+\.\d \.\. \d+\.\d N", lines[1]), lines[1]
    assert lines[2] == "  verdict: OK, the curve meets the goal"
    assert "dead_band_err_us" in cap.out and "dead band in µs" in cap.out
    assert yaml.safe_load(out.read_text())["thrust_curve"]["voltage_V"] == 12.0


def test_glob_and_named_mix_without_voltage_names_the_flag(tmp_path, capsys):
    folder = tmp_path / "d"
    folder.mkdir()
    for name in ("T200_12V.csv", "T200_16V.csv"):
        (folder / name).write_bytes((DATA / name).read_bytes())
    t100 = _t100(folder / "T100_table.csv")
    out = tmp_path / "c.yaml"
    assert main(["fit-thrust", str(folder / "T200_1[2]V.csv"), "--out", str(out), "--no-progress"]) == 0
    assert "thrust fit of T200_12V.csv: 201 rows, 12 V" in capsys.readouterr().out
    # named one by one, a file without a voltage among ones with one is an error naming it
    assert main(["fit-thrust", str(folder / "T200_12V.csv"), str(t100), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert str(t100) in err and "--voltage" in err and "voltage_V" not in err
    assert main(["fit-thrust", str(folder / "nothing_*.csv"), "--out", str(out)]) == 1
    assert "(no match)" in capsys.readouterr().err
    # the T100 alone, with its voltage stated, fits (its own model)
    assert main(["fit-thrust", str(t100), "--voltage", "12", "--out", str(out), "--no-progress"]) == 0
    assert capsys.readouterr().out.startswith("thrust fit of T100_table.csv: 41 rows, voltage not stated")


def _volt_table(path, header=""):
    """Another maker's table: command voltage -5..+5 V against thrust in N, no header."""
    c = np.linspace(-5.0, 5.0, 101)
    u = c / 5.0
    f = np.where(np.abs(u) < 0.06, 0.0, np.where(u > 0, 30.0 * u * np.abs(u) + 2 * u,
                                                 24.0 * u * np.abs(u) + 2 * u))
    path.write_text(header + "".join(f"{a:.2f},{b:.4f}\n" for a, b in zip(c, f)))
    return path


def test_headerless_table_with_columns_range_and_unit(tmp_path, capsys):
    data = _volt_table(tmp_path / "maker.csv")
    out = tmp_path / "c.yaml"
    assert main(["fit-thrust", str(data), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "--columns" in err and "--force-unit" in err and "command_column" not in err
    assert main(["fit-thrust", str(data), "--out", str(out), "--columns", "0,1", "--force-unit", "N"]) == 1
    assert "--command-range" in capsys.readouterr().err  # -5..5 is not in [-1, 1]
    assert main(["fit-thrust", str(data), "--out", str(out), "--columns", "0,1", "--command-range",
                 "-5,5", "--command-unit", "V", "--force-unit", "N", "--no-progress",
                 "--plot", str(tmp_path / "fit.png")]) == 0
    text = capsys.readouterr().out
    assert text.startswith("thrust fit of maker.csv: 101 rows, voltage not stated")
    assert "dead band in V" in text and "dead_band_err_V" in text and "dead_band_err_us" not in text
    row = text.splitlines()[-1].split()
    assert float(row[-2]) < 0.1  # the dead band within 0.1 V of the data's
    assert "command (V) -> u = (command - 0) / 5" in out.read_text()
    # by header name too, with a header
    named = _volt_table(tmp_path / "named.csv", header="volts,newtons\n")
    assert main(["fit-thrust", str(named), "--out", str(out), "--columns", "volts,newtons",
                 "--command-range", "-5,5", "--force-unit", "N", "--no-progress", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["ok"] and doc["worst_error_pct"] < 1.0 and doc["command_unit"] == "cmd"


def test_fit_figure_labels_units_and_data_axis(tmp_path):
    from mvp_gnc import calibration as cal
    from mvp_gnc.calibration.plot import fit_figure

    table = cal.read_thrust_data(_volt_table(tmp_path / "m.csv"), command_column=0, force_column=1,
                                 force_unit="N", command_range=(-5, 5), command_unit="V")
    fit = cal.fit_thrust(table, degree=4)
    fig = fit_figure(fit, mapping=cal.CommandMapping.from_range(-5, 5, "V"), command_unit="V")
    ax, axr = fig.axes[:2]
    assert ax.get_title() and ax.get_ylabel() == "force [N]" and axr.get_ylabel() == "residual [N]"
    assert axr.get_xlabel().startswith("command u [-]")
    assert ax.get_legend() is not None
    top = [a for a in ax.child_axes]
    assert top and top[0].get_xlabel() == "command [V]"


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
