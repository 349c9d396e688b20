"""PID auto-tuning (mvp_gnc.tuning.tune, `mvp-gnc tune`): tuned gains meet the control_figures bounds
on the model and its corners, from the config's gains and from scratch; the YAML is updated in place
keeping the rest of the file; the report; bad input gives a ValueError naming the field. Budgets are
small (a few dozen evaluations) so that each test takes seconds."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc

if not getattr(getattr(mvp_gnc._core, "tuning", None), "HAVE_AUTOTUNE", False):
    pytest.skip("mvp_gnc built without NLopt (auto-tuning off)", allow_module_level=True)

from mvp_gnc import tuning
from mvp_gnc.cli import main
from mvp_gnc.tuning import autotune as at

from conftest import EXAMPLES

BLUEROV = EXAMPLES / "bluerov2_heavy" / "vehicle.yaml"


@pytest.fixture(scope="module")
def bluerov():
    return mvp_gnc.load_vehicle(str(BLUEROV))


@pytest.fixture(scope="module")
def tuned_velocity(bluerov):
    return tuning.tune(bluerov, "velocity", settle_s=10.0, dof_evaluations=8, max_evaluations=10)


def _itae(ev) -> float:
    return float(np.nansum(ev.itae_nominal))


def test_tuned_gains_meet_the_bounds_on_the_model_and_its_corners(tuned_velocity) -> None:
    t = tuned_velocity
    assert t.dofs == ["roll", "pitch", "u", "v", "w", "r"]
    ev = t.tuned_eval  # the rounded gains as written
    assert ev.met, [(f.name, f.overshoot_percent, f.settling_time_s) for f in ev.runs if not f.met]
    assert len(ev.runs) == 5 * 7  # 6 steps + the current, on the model and 4 corners
    for f in ev.runs:
        if not f.disturbance:
            assert f.overshoot_percent <= 10.0 and f.settling_time_s <= 10.0, f.name
    # The search only keeps a point better than its start (the config's gains here, which meet the
    # bounds too): the objective does not grow, and the ITAE sum drops.
    assert t.result.start == "config"
    assert t.tuned_eval.objective <= t.result.initial_eval.objective * 1.001
    assert _itae(t.tuned_eval) < _itae(t.result.initial_eval)
    # No DOF worse than 1.1x the config's ITAE on any model (the constraint; the written gains are
    # rounded to 4 digits, hence the hair of slack).
    ratios = t.itae_ratios()
    assert list(ratios) == t.dofs and max(ratios.values()) <= 1.1 * 1.001, ratios
    # Each (gains, model, run) flown once: the stages' starts and the judgements are reused.
    assert t.result.reused >= 2 * 35
    # Stage 1: per DOF (2 starts + <= 8) on its step and the current, 5 models; stage 2 on all 35 runs.
    assert t.result.evaluations >= 6 * 3 and t.result.full_evaluations >= 4
    assert t.result.simulations > 35 * t.result.full_evaluations
    # Every gain searched stays within its bounds (scale 1e-3 .. 10 of the config or SIMC).
    assert np.all(t.tuned >= 0) and np.all(t.tuned <= 10.0 * np.maximum(t.config, t.simc) + 1e-9)


def test_simc_is_the_comparison_and_is_judged_too(tuned_velocity) -> None:
    t = tuned_velocity
    simc = t.simc
    assert simc.shape == (6, 3)
    k = t.dofs.index("u")
    assert simc[k, 0] > 0 and simc[k, 1] > 0 and simc[k, 2] == 0.0  # PI on a velocity DOF
    assert len(t.result.simc_eval.runs) == 35
    rows = t.table()
    assert [r["dof"] for r in rows] == t.dofs
    assert rows[k]["tuned"]["itae_s2"] > 0


def test_write_vehicle_changes_only_the_modes_gains(tuned_velocity, tmp_path: Path) -> None:
    t = tuned_velocity
    path = tmp_path / "v.yaml"
    path.write_bytes(BLUEROV.read_bytes())
    before = BLUEROV.read_text().splitlines()
    t.write_vehicle(path)
    after = path.read_text().splitlines()
    v = mvp_gnc.load_vehicle(str(path))
    for k, d in enumerate(t.dofs):
        g = v.mode("velocity").gains[d]
        assert (g.p, g.i, g.d) == tuple(t.tuned[k])
        assert g.integral_limit == mvp_gnc.load_vehicle(str(BLUEROV)).mode("velocity").gains[d].integral_limit
    assert v.mode("hold6").gains["x"].p == 100.0  # the other mode untouched
    # Outside the velocity block and its comment block, every line is as it was.
    start = before.index(next(l for l in before if l.startswith("  velocity:")))
    ours = [l for l in after if not l.lstrip().startswith("#")]
    theirs = [l for l in before if not l.lstrip().startswith("#")]
    assert len(ours) == len(theirs)
    changed = [i for i, (a, b) in enumerate(zip(theirs, ours)) if a != b]
    first = theirs.index(before[start])
    assert changed and all(first < i <= first + 6 for i in changed)
    assert any("auto-tuned by `mvp-gnc tune`" in l for l in after)


def _from_scratch(tmp_path: Path) -> Path:
    """BlueROV2 Heavy with every gain of every mode removed (p 0: the loader needs p)."""
    text = BLUEROV.read_text()
    text = re.sub(r"\{p: [^}]*\}", "{p: 0.0}", text)
    path = tmp_path / "scratch.yaml"
    path.write_text(text)
    return path


def test_written_gains_keep_more_digits_only_when_rounding_loses_a_bound() -> None:
    gains = np.array([[1.23456789, 0.0123456789, 98.7654321], [2.5, 0.0, 0.125]])

    class Evaluation:
        def __init__(self, met: bool) -> None:
            self.met = met

    # A bound met by a hair: within 1e-5 relative of the search's gains, nothing coarser.
    def by_a_hair(g):
        return Evaluation(bool(np.allclose(g, gains, rtol=1e-5, atol=0.0)))

    written, evaluation = at.written_gains(gains, True, by_a_hair)
    assert evaluation.met and written[0, 0] == 1.23457 and written[0, 2] == 98.7654  # 6 digits
    written, evaluation = at.written_gains(gains, True, lambda g: Evaluation(True))
    assert evaluation.met and written[0, 0] == 1.235 and written[0, 1] == 0.01235  # 4 digits
    # Unrounded gains that miss anyway are written with 4 digits, judged as they are.
    written, evaluation = at.written_gains(gains, False, lambda g: Evaluation(False))
    assert not evaluation.met and written[0, 0] == 1.235
    # Nothing but the exact gains meets: all 17 digits.
    written, evaluation = at.written_gains(gains, True, lambda g: Evaluation(bool(np.array_equal(g, gains))))
    assert evaluation.met and np.array_equal(written, gains)


def test_from_scratch_tuning_meets_the_bounds(tmp_path: Path) -> None:
    path = _from_scratch(tmp_path)
    v = mvp_gnc.load_vehicle(str(path))
    assert not np.any(at.gains_array(v.mode("velocity")))
    t = tuning.tune(v, "velocity", settle_s=10.0, dof_evaluations=25, max_evaluations=0)
    assert t.result.start == "simc"
    assert t.tuned_eval.met, [(f.name, f.overshoot_percent, f.settling_time_s, f.steady_state_error)
                              for f in t.tuned_eval.runs if not f.met]
    assert "config" not in t.evaluations()
    t.write_vehicle(path)
    w = mvp_gnc.load_vehicle(str(path)).mode("velocity").gains
    assert w["u"].p > 0 and np.isfinite(w["u"].integral_limit)  # from scratch: a limit is written


def test_cli_tune_writes_gains_and_the_report(tmp_path: Path, capsys) -> None:
    out = tmp_path / "tuned.yaml"
    rc = main(["tune", "--vehicle", str(BLUEROV), "--mode", "velocity", "--settle-s", "10",
               "--dof-evaluations", "2", "--max-evaluations", "2", "--no-corners", "--out", str(out), "--report", str(tmp_path / "r"),
               "--quiet"])
    text = capsys.readouterr().out
    assert rc == 0
    first = text.splitlines()[0]
    assert first.startswith("bluerov2_heavy / velocity (roll, pitch, u, v, w, r): tuned in")
    assert "verdict:" in text and "sum of ITAE" in text
    assert BLUEROV.read_bytes() != out.read_bytes()
    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert s["mode"] == "velocity" and s["evaluations"] >= 3 and s["figures"]["tuned"]["met"] in (True, False)
    assert set(s["figures"]) == {"config", "simc", "tuned"}
    assert s["itae_ratio_bound"] == 1.1 and set(s["itae_ratio_worst"]) == {"roll", "pitch", "u", "v", "w", "r"}
    assert (tmp_path / "r" / "steps_velocity.png").stat().st_size > 10_000
    assert "| u |" in (tmp_path / "r" / "gains.md").read_text()


def test_unknown_mode_and_vehicle_without_the_mode_are_clear_errors(bluerov, capsys) -> None:
    with pytest.raises(ValueError, match=r"mode = flight: expected a control mode of vehicle "
                                         r"bluerov2_heavy \(defined: hold6, velocity\)"):
        tuning.tune(bluerov, "flight")
    tartan = mvp_gnc.load_vehicle(str(EXAMPLES / "tartan" / "vehicle.yaml"))
    with pytest.raises(ValueError, match=r"mode = hold6: expected a control mode of vehicle .*\(defined: none\)"):
        tuning.tune(tartan, "hold6")
    assert main(["tune", "--vehicle", str(BLUEROV), "--mode", "nope", "--no-write", "--quiet"]) == 1
    assert "error: mode = nope: expected a control mode" in capsys.readouterr().err
    o = at.make_options(bluerov, "velocity")
    with pytest.raises(ValueError, match=r"gains = shape \(2, 3\): expected shape \(6, 3\)"):
        at.evaluate_gains(bluerov, o, np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"steps\[0\].dof = x: expected a DOF of mode velocity"):
        tuning.tune(bluerov, "velocity", steps=[at.TuningStep("x", 1.0)])
    with pytest.raises(ValueError, match=r"options.nonsense = 1: unknown TuningOptions field"):
        at.make_options(bluerov, "velocity", nonsense=1)


def test_spread_from_identification_uses_two_sigma_where_known() -> None:
    summary = {"groups": [{"parameters": {"M_u": {"value": 20.0, "sigma": 0.5},
                                          "Dl_u": {"value": 0.0, "sigma": 0.1},
                                          "Dq_u": {"value": 40.0, "sigma": None}}}]}
    s = tuning.spread_from_identification(summary)
    assert s["inertia"][0] == pytest.approx(0.05)
    assert s["linear_damping"][0] == 0.2 and s["quadratic_damping"][0] == 0.2  # 0 value / no sigma
    assert s["inertia"][1] == 0.2 and s["known"] == ["M_u"]
