"""Model identification from logs (mvp_gnc.tuning): recovery of the simulator's parameters from
closed-loop logs of the project's simulator (sensor noise and EKF on, read from the estimate and the
commands), the vehicle YAML update, the CLI and report, the Tartan real logs, bad input."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc

if not getattr(mvp_gnc._core, "HAVE_TUNING", False):
    pytest.skip("mvp_gnc built without Ceres (tuning off)", allow_module_level=True)

from mvp_gnc import tuning
from mvp_gnc.analysis import logs
from mvp_gnc.calibration import update_vehicle_section
from mvp_gnc.tuning import figures

from conftest import EXAMPLES


def _log_csvs(tmp_path: Path, name: str, seed: int, duration_s: float = 240.0) -> tuple:
    """(true vehicle, [CSV per excitation mission of figures.CASES[name]])."""
    vfile = EXAMPLES / name / "vehicle.yaml"
    paths = [log.to_csv(tmp_path / f"{name}_{seed}_{k}.csv")
             for k, log in enumerate(figures.excitation_logs(vfile, figures.CASES[name], seed, duration_s))]
    return mvp_gnc.load_vehicle(str(vfile)), paths


def _perturbed(tmp_path: Path, name: str, factors: dict) -> Path:
    """A copy of the example vehicle with some diagonal hydrodynamic terms scaled (a bad start)."""
    src = EXAMPLES / name / "vehicle.yaml"
    dst = tmp_path / f"{name}_start.yaml"
    dst.write_bytes(src.read_bytes())
    v = mvp_gnc.load_vehicle(str(src))
    h = v.hydrodynamics
    values = {}
    for key in ("added_mass", "linear_damping", "quadratic_damping"):
        m = np.array(getattr(h, key), dtype=float)
        for (k, i), f in factors.items():
            if k == key:
                m[i, i] *= f
        values[key] = list(np.diag(m))
    update_vehicle_section(dst, "hydrodynamics", values, ["test start: scaled terms"])
    return dst


@pytest.mark.parametrize("name, groups, factors", [
    ("alpha", [["u"], ["r"]], {("added_mass", 0): 5.0, ("quadratic_damping", 0): 2.0,
                               ("added_mass", 5): 0.5, ("quadratic_damping", 5): 0.5}),
    ("bluerov2_heavy", [["u"], ["v"], ["w"], ["r"]],
     {("added_mass", 0): 2.0, ("quadratic_damping", 1): 0.5, ("linear_damping", 2): 0.3,
      ("added_mass", 5): 1.8}),
])
def test_recovers_the_simulators_parameters_from_noisy_closed_loop_logs(tmp_path, name, groups, factors):
    truth_vehicle, paths = _log_csvs(tmp_path, name, seed=1)
    start = mvp_gnc.load_vehicle(str(_perturbed(tmp_path, name, factors)))
    sigs = [logs.read_project_log(p, truth_vehicle) for p in paths]  # est.* and command.*: what a vehicle logs
    ident = tuning.identify(sigs, start, groups)
    case = figures.CASES[name]
    for g in ident.groups:
        m = g.result.model
        for k, dof in enumerate(g.dofs):
            t = figures.truth(truth_vehicle, dof)
            assert m.inertia[k] == pytest.approx(t["inertia"], rel=0.05), (dof, g.result.termination)
            for speed in case["speeds"][dof]:
                want = tuning.damping_force(t["linear_damping"], t["quadratic_damping"], speed)
                got = tuning.damping_force(m.linear_damping[k], m.quadratic_damping[k], speed)
                assert got == pytest.approx(want, rel=0.05), (dof, speed)
            assert g.nrmse_validation[dof] < 0.3, dof  # open-loop prediction on held-back chunks
            assert m.lag_s == pytest.approx(0.05, abs=0.03)
        names = list(g.result.names)
        assert g.result.covariance_ok
        for n in (f"M_{g.dofs[0]}", f"Dl_{g.dofs[0]}", f"Dq_{g.dofs[0]}"):
            assert math.isfinite(g.result.sigma[names.index(n)]) and g.result.sigma[names.index(n)] > 0
        assert g.validation_segments and g.fit_segments  # held back, never seen by the fit


def test_bluerov_zero_linear_terms_are_reported_with_sigma(tmp_path):
    """BlueROV2's published linear sway and yaw damping are 0: a relative error means nothing there;
    the fit gives them within a few sigma of 0 and the correlation with the quadratic term."""
    v, paths = _log_csvs(tmp_path, "bluerov2_heavy", seed=2)
    ident = tuning.identify([logs.read_project_log(p, v) for p in paths], v, [["v"], ["r"]])
    for g in ident.groups:
        names = list(g.result.names)
        d = g.dofs[0]
        dl, s = g.result.values[names.index(f"Dl_{d}")], g.result.sigma[names.index(f"Dl_{d}")]
        dq = g.result.values[names.index(f"Dq_{d}")]
        assert abs(dl) <= max(4 * s, 0.03 * dq), (d, dl, s)
        corr = np.asarray(g.result.correlation)[names.index(f"Dl_{d}"), names.index(f"Dq_{d}")]
        assert -1.0 <= corr < 0.0  # a larger linear term trades against a smaller quadratic one


def test_cli_writes_the_vehicle_and_the_report(tmp_path):
    _, (path,) = _log_csvs(tmp_path, "alpha", seed=4, duration_s=160.0)
    start = _perturbed(tmp_path, "alpha", {("added_mass", 0): 4.0})
    before = start.read_text()
    report = tmp_path / "report"
    proc = subprocess.run([sys.executable, "-m", "mvp_gnc", "identify", str(path), "--vehicle", str(start),
                           "--dofs", "u", "--report", str(report)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "held-out NRMSE: u" in proc.stdout
    text = start.read_text()
    # In place: every line outside hydrodynamics' values and the comment block is unchanged.
    assert "identified by `mvp-gnc identify`" in text and "held-out NRMSE" in text
    assert text.count("# --- written by mvp-gnc (hydrodynamics)") == 1  # the test start's block replaced
    kept = [ln for ln in before.splitlines() if not ln.startswith("#") and "added_mass:" not in ln
            and "damping:" not in ln]
    assert all(ln in text.splitlines() for ln in kept)
    v = mvp_gnc.load_vehicle(str(start))
    truth = figures.truth(mvp_gnc.load_vehicle(str(EXAMPLES / "alpha" / "vehicle.yaml")), "u")
    assert v.body.mass_kg + np.asarray(v.hydrodynamics.added_mass)[0, 0] == pytest.approx(truth["inertia"], rel=0.05)
    summary = json.loads((report / "summary.json").read_text())
    g = summary["groups"][0]
    assert g["dofs"] == ["u"] and g["parameters"]["M_u"]["sigma"] > 0
    assert 0 <= g["nrmse_validation"]["u"] < 0.3
    assert len(g["correlation"]["matrix"]) == len(g["correlation"]["names"])
    assert (report / "identify_u.png").stat().st_size > 20_000


def test_identifies_one_dof_from_ten_minutes_quickly(tmp_path):
    """The figure: one DOF from 10 min of log; the fit's own time is reported (no wall-clock limit
    asserted on a shared machine; the number is in docs/identification.md)."""
    v, (path,) = _log_csvs(tmp_path, "alpha", seed=5, duration_s=600.0)
    ident = tuning.identify([logs.read_project_log(path, v)], v, [["u"]])
    g = ident.groups[0]
    assert g.seconds > 0
    assert sum(e - b for b, e in g.fit_segments) * ident.dt_s > 300  # most of the 10 min fitted


def test_tartan_logs_identify_and_report(shared_data, tmp_path):
    d = shared_data / "logs" / "tartan_auv_sysid"
    if not d.is_dir():
        pytest.skip(f"{d} absent")
    m = logs.load_mapping(EXAMPLES / "tartan" / "map.yaml")
    v = mvp_gnc.load_vehicle(str(EXAMPLES / "tartan" / "vehicle.yaml"))
    sig = [logs.read_mapped(d / f"navigation_state_{i}.csv", m) for i in range(8)]
    rules = tuning.SegmentRules(min_segment_s=8.0, chunk_s=15.0)
    ident = tuning.identify(sig, v, [["w"]], rules=rules, options={"fit_bias": True})
    g = ident.groups[0]
    assert g.validation_segments
    assert 0.0 < g.nrmse_validation["w"] < 1.5  # reported; the real-data figure is in the docs
    assert g.result.model.inertia[0] > v.body.mass_kg * 0.5


def test_bad_input_names_the_field(tmp_path):
    v = mvp_gnc.load_vehicle(str(EXAMPLES / "alpha" / "vehicle.yaml"))
    from mvp_gnc import sim
    log = sim.run(v, 20.0, mode="flight", navigation="ekf",
                  events=[sim.Event(0.0, "flight", {"u": 0.0, "z": 2.0}), sim.Event(3.0, None, {"u": 0.5})])
    sig = logs.read_project_log(log.to_csv(tmp_path / "log.csv"), v)
    with pytest.raises(ValueError, match=r"dofs = yaw: expected a velocity DOF"):
        tuning.identify([sig], v, [["yaw"]])
    import dataclasses
    dead = dataclasses.replace(sig, wrench=sig.wrench.copy())
    dead.wrench[:, 1] = 0.0  # a wrench row that never changes
    with pytest.raises(logs.LogError, match=r"wrench.v = constant 0.0: expected a signal that varies"):
        tuning.identify([dead], v, [["v"]])
    with pytest.raises(ValueError, match=r"options.shoot = 1: unknown option"):
        tuning.identify([sig], v, [["u"]], options={"shoot": 1})
    with pytest.raises(logs.LogError, match=r"dofs = u: no excited segment"):
        tuning.identify([sig], v, [["u"]], rules=tuning.SegmentRules(min_segment_s=60.0))
    proc = subprocess.run([sys.executable, "-m", "mvp_gnc", "identify", str(tmp_path / "none.csv"),
                           "--vehicle", str(EXAMPLES / "alpha" / "vehicle.yaml")], capture_output=True, text=True)
    assert proc.returncode == 1 and "file = " in proc.stderr and "expected an existing log file" in proc.stderr


def test_segments_split_where_the_logged_mode_changes(tmp_path):
    v, paths = _log_csvs(tmp_path, "bluerov2_heavy", seed=6, duration_s=120.0)
    sig = logs.read_project_log(paths[0], v)  # the surge, sway and heave mission
    assert sig.mode is not None and set(sig.mode) >= {"velocity"}
    rules = tuning.SegmentRules()
    base = tuning.select_segments(sig, ["u"], rules)
    # A precondition: a run long enough to rename 10 s in its middle with the pads on both sides.
    assert base and max(e - b for b, e in base) * sig.dt_s > 30
    # The same log with the mode renamed for 10 s in the middle of the longest run.
    import dataclasses
    b, e = max(base, key=lambda r: r[1] - r[0])
    mid = (b + e) // 2
    mode = np.array(sig.mode, dtype=object)
    mode[mid:mid + 200] = "hold"
    marked = dataclasses.replace(sig, mode=mode)
    segs = tuning.select_segments(marked, ["u"], rules)
    pad = int(round(rules.pad_s / sig.dt_s))
    assert len(segs) > len(base)
    for s0, s1 in segs:  # no segment crosses a change, none starts within pad_s after one
        assert len(set(mode[s0:s1])) == 1
        assert not any(c <= s0 < c + pad for c in (mid, mid + 200))
    only = tuning.select_segments(marked, ["u"], dataclasses.replace(rules, modes=("velocity",)))
    assert all(set(mode[s0:s1]) == {"velocity"} for s0, s1 in only)
    hold = tuning.select_segments(marked, ["u"], dataclasses.replace(rules, modes=("hold",), min_segment_s=5.0))
    assert hold and all(set(mode[s0:s1]) == {"hold"} for s0, s1 in hold)
    # Given segments are split too.
    ident_segments = [[(b * sig.dt_s, e * sig.dt_s)]]
    ident = tuning.identify([marked], v, [["u"]], segments=ident_segments)
    chunks = ident.groups[0].fit_segments + ident.groups[0].validation_segments
    assert all(len(set(mode[c0:c1])) == 1 for c0, c1 in chunks)
    no_mode = dataclasses.replace(sig, mode=None)
    with pytest.raises(logs.LogError, match=r"mode = \(not logged\): rules.modes = \['velocity'\]"):
        tuning.select_segments(no_mode, ["u"], dataclasses.replace(rules, modes=("velocity",)))


def test_articulated_vehicle_identified_from_its_thruster_commands(tmp_path):
    """The articulated AUV's excitation mission flown, read from its commands and servo setpoints
    (not tau_achieved): surge inertia and damping force within 5 % of the simulator's."""
    from mvp_gnc import missions
    from mvp_gnc.tuning import excite

    vfile = EXAMPLES / "articulated_auv" / "vehicle.yaml"
    path, ex = excite.write_excitation_mission(vfile, ["u"], tmp_path / "excite.yaml", signal="steps",
                                               duration_s=200.0, seed=3, mode="flight5")
    log = missions.run_mission(path, navigation="ekf", nav_seed=3).log
    v = mvp_gnc.load_vehicle(str(vfile))
    sig = logs.read_project_log(log.to_csv(tmp_path / "log.csv"), v)
    assert "wrench from commands" in sig.notes
    m = tuning.identify([sig], v, [["u"]]).groups[0].result.model
    want = figures.truth(v, "u")
    assert m.inertia[0] == pytest.approx(want["inertia"], rel=0.05)
    lo, hi = ex.levels["u"]
    for s in (0.5 * hi, 0.9 * hi):
        assert tuning.damping_force(m.linear_damping[0], m.quadratic_damping[0], s) == pytest.approx(
            tuning.damping_force(want["linear_damping"], want["quadratic_damping"], s), rel=0.05), s
