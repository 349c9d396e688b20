"""What a person reads: the summaries the commands print first (rounded, with units, a verdict and a
hint when outside) and the figures they save (title, labels with units, legends, no panel scaled to
noise, no labels running into each other)."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc
from mvp_gnc import missions, sim
from mvp_gnc.cli import build_parser, main
from mvp_gnc.describe import figure
from mvp_gnc.analysis.plots import MIN_SPAN, mission_figures, response_figure

from conftest import EXAMPLES

ALPHA = EXAMPLES / "alpha" / "vehicle.yaml"
UNIT_RE = re.compile(r"\[[^\]]+\]")  # one unit style: "z [m]"
LONG_FLOAT = re.compile(r"\d\.\d{8,}")  # an unrounded figure such as 5.949999999999999


def _subparsers():
    parser = build_parser()
    action = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return action.choices


def test_no_literal_double_percent_in_any_help() -> None:
    subs = _subparsers()
    assert {"check", "step", "sim", "nav-fixes", "nav-consistency"} <= set(subs)
    for name, p in subs.items():
        text = p.format_help()
        assert "%%" not in text, name
    # and the percent signs that are meant are there
    assert "10-90 %" in subs["step"].format_help()


@pytest.mark.parametrize("value, unit, text", [
    (5.949999999999999, "s", "5.95 s"), (0.000123456, "m", "0.000123 m"), (123456.7, "N", "123457 N"),
    (-0.0421, "rad", "-0.0421 rad"), (0.0, "m", "0 m"), (1.33e-15, "m", "1.33e-15 m"), (float("nan"), "s", "n/a"), (2.0, "", "2.00"),
])
def test_figure_rounds_to_significant_digits_with_unit(value, unit, text) -> None:
    assert figure(value, unit) == text


def test_check_prints_the_verdict_first_and_keeps_six_digit_columns_apart(tmp_path, capsys) -> None:
    assert main(["check", str(ALPHA)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"OK: {ALPHA} is a valid vehicle (alpha: 4 thrusters")
    big = tmp_path / "big.yaml"
    text = ALPHA.read_text().replace("limits_N: {min: -30.0, max: 50.0}",
                                     "limits_N: {min: -200000.0, max: 200000.0}")
    text = text.replace("vehicle.yaml", str(ALPHA))
    big.write_text(text)
    assert main(["check", str(big)]) == 0
    out = capsys.readouterr().out
    row = next(ln for ln in out.splitlines() if ln.strip().startswith("surge "))
    # each cell stands apart from the next: two spaces at least after the limits cell
    m = re.search(r"-200000 \.\. 200000\s{2,}(?=-?\d)", row)
    assert m, row
    header = next(ln for ln in out.splitlines() if ln.strip().startswith("name "))
    assert header.index("curve range") == m.end()  # the next column starts under its header


@pytest.fixture(scope="module")
def alpha_step():
    vehicle = mvp_gnc.load_vehicle(str(ALPHA))
    return vehicle, sim.step_response(vehicle, mode="flight", dof="z", step=1.0, duration_s=25.0,
                                      physics_rate_Hz=200.0)


def test_step_cli_summary_first_rounded_with_units_and_verdict(tmp_path, capsys) -> None:
    out = tmp_path / "step"
    assert main(["step", str(ALPHA), "--mode", "flight", "--dof", "z", "--step", "1", "--duration",
                 "25", "--physics-rate", "200", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    assert lines[0].startswith("step response of alpha, flight mode: z 2.00 m -> 3.00 m at 2.00 s")
    assert re.search(r"rise time [\d.]+ s \(10-90 %\), overshoot [\d.]+ %, settling time ([\d.]+ s|n/a) "
                     r"\(2 % band: \+-0.0200 m\)", lines[1]), lines[1]
    assert lines[2].startswith("  verdict: ")
    assert text.index("verdict:") < text.index("wrote") < text.index("details:")
    assert not LONG_FLOAT.search(text), text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["dof"] == "z" and math.isfinite(summary["rise_time_s"])
    assert main(["step", str(ALPHA), "--mode", "flight", "--dof", "z", "--step", "1", "--duration",
                 "25", "--physics-rate", "200", "--out", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["target"] == pytest.approx(3.0) and str(out / "step.png") in doc["files"]


def test_step_verdict_names_the_way_out_when_it_does_not_settle() -> None:
    from mvp_gnc.step_cli import step_summary_text

    s = {"vehicle": "v", "mode": "flight", "dof": "yaw", "initial": 0.0, "target": 1.0,
         "step_time_s": 2.0, "rise_time_s": float("nan"), "overshoot_percent": 0.0,
         "settling_time_s": float("nan"), "steady_state_error": 0.31, "max_thrust_N": 40.0}
    text = step_summary_text(s, 10.0)
    assert "verdict: did NOT settle in the 2 % band -> run longer (--duration, now 10 s)" in text
    assert "settling time n/a" in text and "steady-state error 0.31 rad" in text


def _assert_labelled(fig) -> None:
    assert fig._suptitle is not None and fig._suptitle.get_text().strip()
    axes = [a for a in fig.axes if a.get_visible()]
    for ax in axes:
        assert UNIT_RE.search(ax.get_ylabel()), ax.get_ylabel()
    assert "time [s]" in axes[-1].get_xlabel()


def _draw(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def test_step_figure_labels_units_legends_and_flat_panels_drawn_flat(alpha_step) -> None:
    vehicle, res = alpha_step
    dofs = list(vehicle.mode("flight").dofs)
    fig = response_figure(res.log, dofs, title="alpha: flight mode, z step 1 m")
    _assert_labelled(fig)
    assert fig._suptitle.get_text() == "alpha: flight mode, z step 1 m"
    axes = fig.axes
    assert axes[0].get_legend() is not None  # desired / actual
    thr = axes[len(dofs)]
    assert [t.get_text() for t in thr.get_legend().get_texts()] == list(res.log.thrusters)
    # no two thrusters drawn alike: colour, line style or marker differ
    looks = {(ln.get_color(), ln.get_linestyle(), ln.get_marker()) for ln in thr.get_lines()}
    assert len(looks) == len(res.log.thrusters)
    # roll is held at 0 (flat to numerical noise): its panel spans at least MIN_SPAN, no offset
    _draw(fig)
    for ax, dof in zip(axes, dofs):
        lo, hi = ax.get_ylim()
        unit = UNIT_RE.search(ax.get_ylabel()).group(0)[1:-1]
        assert hi - lo >= MIN_SPAN[unit] - 1e-12, (dof, lo, hi)
        assert ax.yaxis.get_offset_text().get_text() == "", dof
    z = axes[dofs.index("z")]
    assert z.get_ylim()[1] - z.get_ylim()[0] > 0.9  # a real 1 m step keeps its own scale


SHORT = """
name: short_alpha
vehicle: {vehicle}
waypoints:
  legs: {{frame: ned, points: [[12, 0, 2], [12, 6, 2]]}}
behaviors:
  lines:
    type: path_following
    waypoints: legs
    surge_speed_m_s: 0.5
    lookahead_min_m: 2.0
    lookahead_max_m: 4.0
    acceptance_radius_m: 2.0
  up: {{type: depth, depth_m: 0.0}}
  stop: {{type: timer, duration_s: 2.0}}
states:
  survey:
    mode: flight
    behaviors: {{lines: {{priority: 10, on_done: surface}}}}
  surface:
    mode: flight
    hold: {{pitch: 0.0, u: 0.0}}
    behaviors: {{up: {{priority: 5}}, stop: {{priority: 1, on_done: finished}}}}
  finished:
    mode: flight
    hold: {{pitch: 0.0, u: 0.0, z: 0.0}}
    behaviors: {{stop: 1}}
initial: survey
simulation:
  duration_s: 70
  physics_rate_Hz: 200
  initial_state: {{z: 2.0}}
  slew_limits: false
  end_state: finished
  end_after_s: 1
"""


@pytest.fixture(scope="module")
def short_mission(tmp_path_factory):
    path = tmp_path_factory.mktemp("m") / "short.yaml"
    path.write_text(SHORT.format(vehicle=ALPHA.resolve()))
    return path, missions.run_mission(path, navigation="truth")


def test_mission_figures_titles_units_legend_of_the_shading_and_apart_labels(short_mission) -> None:
    _, res = short_mission
    figs = mission_figures(res)
    assert set(figs) == {"path3d.png", "actuators.png", "states.png"}
    path3d = figs["path3d.png"].axes[0]
    assert path3d.get_title() and "[m]" in path3d.get_xlabel() and "[m]" in path3d.get_zlabel()
    act, states = figs["actuators.png"], figs["states.png"]
    _assert_labelled(act)
    _assert_labelled(states)
    assert "short_alpha" in states._suptitle.get_text()
    legend = [t.get_text() for t in states.axes[-1].get_legend().get_texts()]
    assert "desired" in legend and "actual" in legend and any("helm state" in x for x in legend)
    renderer = _draw(states)
    # every label inside the figure (none clipped on the left), state names apart
    width, height = states.bbox.width, states.bbox.height
    for ax in states.axes:
        box = ax.yaxis.label.get_window_extent(renderer)
        assert box.x0 >= 0 and box.y0 >= 0 and box.y1 <= height, ax.get_ylabel()
    names = [t for t in states.axes[0].texts]
    assert {t.get_text() for t in names} >= {"survey", "surface", "finished"}
    boxes = [t.get_window_extent(renderer) for t in names]
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            assert not boxes[i].overlaps(boxes[j]), (names[i].get_text(), names[j].get_text())
        assert boxes[i].x1 <= width + 1 and boxes[i].y1 <= height + 1
    title = states._suptitle.get_window_extent(renderer)
    assert not any(title.overlaps(b) for b in boxes)
    thr = act.axes[0]
    looks = {(ln.get_color(), ln.get_linestyle(), ln.get_marker()) for ln in thr.get_lines()}
    assert len(looks) == len(res.log.thrusters)


def test_sim_cli_summary_first_and_names_what_it_writes(short_mission, tmp_path, capsys) -> None:
    path, _ = short_mission
    out = tmp_path / "out"
    assert main(["sim", str(path), "--out", str(out), "--nav", "truth", "--csv", "--plots"]) == 0
    captured = capsys.readouterr()
    text = captured.out
    lines = text.splitlines()
    assert re.match(r"mission short_alpha \(alpha\): 2/2 waypoints reached, final state finished at "
                    r"[\d.]+ s", lines[0]), lines[0]
    assert re.search(r"cross-track rms [\d.]+ m \(max [\d.]+ m\), depth rms [\d.]+ m, max thrust "
                     r"[\d.]+ N", lines[1]), lines[1]
    assert lines[2] == "  verdict: every waypoint reached"
    wrote = lines[3]
    for name in ("log.csv", "log.parquet", "summary.json", "path3d.png", "actuators.png", "states.png"):
        assert str(out / name) in wrote
    assert text.index("wrote") < text.index("details:")
    assert not LONG_FLOAT.search(text), text
    assert "simulating" in captured.err
    assert main(["sim", str(path), "--out", str(out), "--nav", "truth", "--csv", "--no-plots", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["waypoints_reached"] == 2 and str(out / "log.csv") in doc["files"]


def test_mission_verdict_hints_when_a_waypoint_is_missed() -> None:
    from mvp_gnc.sim_cli import mission_summary_text

    s = {"mission": "m", "vehicle": "v", "waypoints_reached": 1, "waypoints_total": 3,
         "final_state": "survey", "time_s": 40.0, "cross_track_rms_m": 0.1234567,
         "cross_track_max_m": 0.5, "depth_rms_m": 0.05, "max_thrust_N": 30.0,
         "real_time_factor": 12.345}
    text = mission_summary_text(s)
    assert "verdict: 2 waypoint(s) NOT reached -> run longer (--duration)" in text
    assert "cross-track rms 0.123 m" in text


def test_nav_consistency_outside_says_what_it_means() -> None:
    from mvp_gnc.analysis.nav_consistency import format_summary

    res = {"runs": 5, "nees_samples": 55, "anees": 4.2, "anees_per_dof": 1.4,
           "nees_bounds": [2.4, 3.7], "nees_ok": False, "nis_mean": 1.0, "nis_bounds": [0.95, 1.05],
           "nis_ok": True, "rejected": 3, "nis_dimensions": 1000, "nees_per_run_median": 4.0}
    text = format_summary(res)
    assert "position NEES per DOF 1.40 (ANEES 4.20 over 3 DOF, 95 % band 2.40 .. 3.70) -> ABOVE" in text
    assert "verdict: OUTSIDE a 95 % band -> position errors are larger than the filter's covariance" in text
    assert "--white-sensors" in text
    res.update(anees=3.0, anees_per_dof=1.0, nees_ok=True)
    assert "verdict: consistent: both inside their 95 % bands" in format_summary(res)


def _synthetic_waterlinked(path: Path, seed: int = 3) -> Path:
    """A Water Linked raw-and-filtered CSV of a vehicle moving at constant velocity, raw fixes with
    the stated 0.5 m noise and a vendor track that lags 1 s."""
    import pandas as pd

    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 200.0, 1.0)
    x, y = 0.2 * t, 5.0 * np.sin(t / 40.0)
    raw = pd.DataFrame({"stream": "raw", "header_stamp_s": 1000.0 + t,
                        "x_m": x + rng.normal(0, 0.5, t.size), "y_m": y + rng.normal(0, 0.5, t.size),
                        "z_m": 2.0, "std_m": 0.5})
    ven = pd.DataFrame({"stream": "filtered", "header_stamp_s": 1000.0 + t,
                        "x_m": np.interp(t - 1.0, t, x), "y_m": np.interp(t - 1.0, t, y),
                        "z_m": 2.0, "std_m": 0.3})
    pd.concat([raw, ven]).to_csv(path, index=False)
    return path


def test_nav_fixes_summary_defines_calm_and_gives_a_verdict(tmp_path, capsys) -> None:
    log = _synthetic_waterlinked(tmp_path / "wl.csv")
    png = tmp_path / "tracks.png"
    assert main(["nav-fixes", str(log), "--plot", str(png)]) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    assert re.match(r"acoustic fixes over [\d.]+ s: 200 raw rows, 200 new fixes", lines[0]), lines[0]
    assert "calm stretch = the longest run of fixes without a gate rejection" in text
    verdict_line = next(ln for ln in lines if "verdict:" in ln)
    assert lines.index(verdict_line) < 6 and text.index("verdict:") < text.index("details")
    assert re.search(r"vendor track vs ours: lags by 0\.\d+ s", text), text  # late: it lags the truth
    # the synthetic fixes have their stated noise, the filter's motion model smooths: NIS below
    assert "verdict: NIS OUTSIDE its 95 % interval -> the innovations are smaller than predicted" in text
    assert png.stat().st_size > 10_000


def test_nav_fixes_tracks_figure_labelled(tmp_path) -> None:
    from mvp_gnc.analysis import navigation_data as nd

    table = nd.load_waterlinked(_synthetic_waterlinked(tmp_path / "wl.csv"))
    fig = nd.tracks_figure(table, nd.compare(table))
    assert fig._suptitle is not None and "wl.csv" in fig._suptitle.get_text()
    for ax in fig.axes:
        assert UNIT_RE.search(ax.get_xlabel()) and UNIT_RE.search(ax.get_ylabel())
        assert ax.get_legend() is not None and ax.get_title()


def test_package_help_is_a_short_map_with_detail_one_level_down() -> None:
    doc = mvp_gnc.__doc__
    lines = doc.strip().splitlines()
    assert len(lines) <= 25
    assert "help(mvp_gnc.<name>)" in doc
    for entry in ("load_vehicle", "Allocator", "mode_or_dofs", "step_response", "run_mission",
                  "mvp_gnc.analysis.plots", "mvp_gnc.calibration"):
        assert entry in doc, entry
    params = mvp_gnc.Allocator.allocate.__doc__
    assert "Parameters\n----------" in params and "Returns\n-------" in params
