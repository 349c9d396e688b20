"""Closed-loop figures of every example vehicle in every control mode it is actuated for:
each step case of mvp_gnc.analysis.control_figures meets its bounds (settling time, overshoot, steady-state
error) with numbers, the mode's other DOFs are held meanwhile, depth stays within ±5 cm in a 0.2 m/s
current from ahead, astern and the beam, and docs/control_figures.md is the study's output."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from conftest import REPO

from mvp_gnc.analysis import control_figures as cf


@pytest.fixture(autouse=True)
def _in_the_checkout(monkeypatch):
    """The study flies this checkout's example vehicles, wherever the package is installed."""
    monkeypatch.setenv("MVP_GNC_REPO", str(REPO))


def _step_params() -> list:
    out = []
    for case in cf.STEP_CASES:
        marks = [pytest.mark.xfail(reason=case.known_miss, strict=True)] if case.known_miss else []
        out.append(pytest.param(case, id=case.id, marks=marks))
    return out


@pytest.mark.parametrize("case", _step_params())
def test_step_meets_its_figures(case) -> None:
    res = cf.run_step(case)
    m = res.metrics
    assert cf.check_step(case, m) == [], (case.id, m)
    # the step really happened: it reached 90 % (a rise time exists) and the thrusters stayed in limits
    assert math.isfinite(m["rise_time_s"]), m
    limits = max(max(abs(t.limits_N.min), abs(t.limits_N.max)) for t in cf.vehicle(case.vehicle).thrusters)
    assert 0.0 < m["max_thrust_N"] <= limits + 1e-9
    # the mode's other world DOFs are held while this one steps (depth within 5 cm, angles within 3 deg;
    # the articulated AUV's nearly passive roll and its pitch on a rise within 8 deg, yaw within 5)
    held = cf.held_deviation(case, res)
    world = [d for d in cf.vehicle(case.vehicle).mode(case.mode).dofs if d in cf.HELD_BOUNDS and d != case.dof]
    assert bool(held) == bool(world), "a mode holding other world DOFs is checked on them"
    for dof, dev in held.items():
        assert dev <= cf.held_bound(case, dof), (dof, dev)


def test_every_example_mode_has_step_figures() -> None:
    """No example vehicle's mode is left without figures (a new mode must get cases)."""
    import mvp_gnc
    covered = {(c.vehicle, c.mode) for c in cf.STEP_CASES}
    for path in sorted((REPO / "examples").glob("*/vehicle.yaml")):
        v = mvp_gnc.load_vehicle(path)
        for mode in v.control_modes:
            if (path.parent.name, mode.name) in cf.UNCOVERED_MODES:
                continue
            assert (path.parent.name, mode.name) in covered, f"{path.parent.name}/{mode.name} has no step case"


@pytest.mark.parametrize("case", cf.CURRENT_CASES, ids=[c.id for c in cf.CURRENT_CASES])
def test_depth_held_in_a_current(case) -> None:
    m = cf.run_current(case)
    assert m["max_depth_error_m"] <= case.depth_band_m, m
    dofs = cf.vehicle(case.vehicle).mode(case.mode).dofs
    if "yaw" in dofs:
        assert m["max_heading_error_rad"] <= case.heading_band_rad, m
    if "u" in dofs:
        assert m["max_speed_error_m_s"] <= case.speed_band_m_s, m
    # the current is felt: across the beam a mode without y drifts sideways, hold6 stays on station
    if "y" in dofs:
        assert m["drift_m"] < 0.1, m
    elif case.current_ned_m_s[1] != 0.0:
        assert m["drift_m"] > 1.0, m


def test_known_miss_is_what_the_doc_says() -> None:
    """The heel the articulated AUV keeps in hold is the 0.07 N m one loaded stern thruster gives:
    W*BG*sin(phi) = 0.12 m * ~0.58 N -> phi ~ 1.8 deg."""
    case = next(c for c in cf.STEP_CASES if c.id.startswith("articulated_auv/hold/-roll"))
    res = cf.run_step(case)
    forces = res.log.raw["force_N"][-1]
    port, starboard = forces[2], forces[3]
    assert min(port, starboard) < 0.01 < max(port, starboard)
    heel = abs(res.log.true("roll")[-1])
    assert heel == pytest.approx(math.asin(0.12 * max(port, starboard) / 2.16), rel=0.1)


def test_doc_is_generated_from_the_cases() -> None:
    doc = (REPO / "docs" / "control_figures.md").read_text()
    assert cf.BEGIN in doc and cf.END in doc
    for name in dict.fromkeys(c.vehicle for c in cf.STEP_CASES):
        assert cf.gains_table(name) in doc, f"gains of {name} in the doc differ from its YAML: rerun the script"
        png = REPO / "docs" / "figures" / f"{name}_steps.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size < 100_000
    for case in cf.STEP_CASES:
        assert cf.step_command(case) in doc, case.id
    rows = re.findall(r"^\| (?:flight|flight5|hold|hold3|hold6|teleop|velocity) \| [a-z]+ [+-]", doc, flags=re.M)
    assert len(rows) == len(cf.STEP_CASES)
    assert "docs/control_figures.md" in (REPO / "README.md").read_text()


def test_script_runs_one_case(tmp_path) -> None:
    case = cf.STEP_CASES[0]
    assert cf.main(["--case", case.id, "--out", str(tmp_path)]) == 0
    summary = (tmp_path / "summary.json").read_text()
    assert '"settling_time_s"' in summary and (tmp_path / "step.png").exists()
    assert cf.main(["--case", "nope/none/z", "--out", str(tmp_path)]) == 1
