"""Campaigns: strict files, runs deterministic per (seed, run index) wherever they execute (this
process, a local process pool, a Dask LocalCluster), a worker killed mid-campaign losing nothing, a
raising run recorded, resume, and the report's figures."""

from __future__ import annotations

import math
import os
import signal
from pathlib import Path

import numpy as np
import pytest
import yaml

import mvp_gnc
from mvp_gnc import campaign as cp

ROOT = Path(__file__).resolve().parents[2]
MISSION = ROOT / "examples/articulated_auv/survey.yaml"

# Short runs (60 s of the survey: the GPS wait and the first leg's start), a current and a stern
# thruster failing in a third of the runs at a random time in the dive.
SMALL = {
    "name": "small",
    "mission": str(MISSION),
    "mission_overrides": {"health": {"fail_state": "surface"}},
    "runs": 6,
    "seed": 7,
    "duration_s": 60.0,
    "dispersions": {"current_speed_m_s": {"uniform": [0.1, 0.3]},
                    "current_direction_deg": {"uniform": [0.0, 360.0]},
                    "mass_percent": {"uniform": [-5.0, 5.0]}},
    "faults": {"thrusters": [{"thruster": ["stern_port", "stern_starboard"], "probability": 0.34,
                              "at_s": {"uniform": [35.0, 50.0]}}]},
}
# Columns that depend on where and when a run executed, not on what it computed.
_WALL = ["wall_s"]


def _write(tmp: Path, doc: dict, name: str = "c.yaml") -> Path:
    p = tmp / name
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


def _same(a, b) -> None:
    """Two tables equal bit for bit on every computed column."""
    a = a.drop(columns=_WALL).reset_index(drop=True)
    b = b.drop(columns=_WALL).reset_index(drop=True)
    assert list(a.columns) == list(b.columns)
    assert list(a["run"]) == list(b["run"])
    for c in a.columns:
        for x, y in zip(a[c], b[c]):
            if isinstance(x, float) and math.isnan(x):
                assert isinstance(y, float) and math.isnan(y), (c, x, y)
            elif isinstance(x, (list, np.ndarray)):
                assert np.array_equal(np.asarray(x), np.asarray(y)), c
            else:
                assert x == y, (c, x, y)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("campaign")
    path = _write(tmp, SMALL)
    c = cp.load_campaign(path)
    df = cp.run_campaign(c, tmp / "local", workers=1, progress=False)
    return c, df, tmp


def test_runs_are_deterministic_and_drawn_per_parameter(small):
    c, df, _ = small
    assert len(df) == c.runs and list(df["run"]) == list(range(c.runs))
    assert (df["outcome"] != "error").all(), df["reason"].tolist()
    # The draws are the campaign's: same (seed, index) -> same parameters, in range.
    for i in range(c.runs):
        p = cp.draw(c, i)
        assert p == cp.draw(c, i)
        assert 0.1 <= p["p_current_speed_m_s"] <= 0.3 and -5.0 <= p["p_mass_percent"] <= 5.0
        assert df.loc[i, "p_current_speed_m_s"] == p["p_current_speed_m_s"]
    assert len(set(df["p_sensor_seed"])) == c.runs
    # One stream per parameter: dropping a dispersion leaves the other draws as they were.
    doc = {**SMALL, "dispersions": {k: v for k, v in SMALL["dispersions"].items() if k != "mass_percent"}}
    fewer = cp.load_campaign(_write(small[2], doc, "fewer.yaml"))
    for i in range(c.runs):
        a, b = cp.draw(c, i), cp.draw(fewer, i)
        assert a["p_current_speed_m_s"] == b["p_current_speed_m_s"] and a["p_sensor_seed"] == b["p_sensor_seed"]
        assert a["p_thruster_fault0"] == b["p_thruster_fault0"]
    # A failed stern thruster is detected and the helm goes to its fail state: a safe abort.
    failed = df[df["p_thruster_fault0"] != ""]
    assert len(failed) >= 1
    for _, r in failed.iterrows():
        assert r["outcome"] == "safe_abort", r["reason"]
        assert r["detected_failures"] == r["p_thruster_fault0"]
        # Detected from the telemetry: at least 0.5 s of the thruster asked for >= 1 N and giving
        # nothing, which may come later than the failure when the thruster is idle.
        assert r["p_thruster_fault0_at_s"] + 0.45 <= r["trip_time_s"] < c.duration_s
    # 60 s of a 380 s survey: the others are not completed, and without a fail state that is unsafe.
    rest = df[df["p_thruster_fault0"] == ""]
    assert (rest["outcome"] == "unsafe").all() and rest["reason"].str.startswith("not completed").all()
    # Run alone, a run gives the same row as in the campaign.
    again = cp.run_one(c, 2)
    for k in ("cross_track_rms_m", "nav_horizontal_rms_m", "max_thrust_N", "outcome", "track_x_m"):
        assert again[k] == (df.loc[2, k].tolist() if k == "track_x_m" else df.loc[2, k]), k


def test_local_process_pool_equals_the_run_in_process(small, tmp_path):
    c, df, _ = small
    pooled = cp.run_campaign(c, tmp_path / "pool", workers=2, progress=False)
    _same(df, pooled)


def test_dask_local_cluster_equals_the_local_run_and_a_killed_worker_loses_nothing(small, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    c, df, _ = small
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = cp.run_campaign(c, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
        _same(df, remote)
        # Kill a worker process as soon as the first row comes back, with the other runs in flight.
        with distributed.Client(cluster.scheduler_address) as client:
            pids = list(client.run(os.getpid).values())
        killed = []

        def kill(row):
            if not killed:
                os.kill(pids[0], signal.SIGKILL)
                killed.append(row["run"])

        again = cp.run_campaign(c, tmp_path / "dask_kill", scheduler=cluster.scheduler_address,
                                progress=False, on_row=kill)
    assert killed
    _same(df, again)


def test_a_killed_local_worker_loses_nothing(small, tmp_path):
    import multiprocessing

    c, df, _ = small
    killed = []

    def kill(row):
        if not killed:
            children = multiprocessing.active_children()
            if children:
                os.kill(children[0].pid, signal.SIGKILL)
                killed.append(children[0].pid)

    again = cp.run_campaign(c, tmp_path / "pool_kill", workers=2, progress=False, on_row=kill)
    assert killed
    _same(df, again)


def test_a_raising_run_is_recorded_and_the_campaign_goes_on(tmp_path):
    # A DVL dropout drawn with a negative duration is no window: those runs raise.
    doc = {**SMALL, "runs": 6, "duration_s": 5.0, "dispersions": {},
           "faults": {"sensors": [{"sensor": "dvl", "from_s": 2.0, "duration_s": {"normal": [0.0, 5.0]}}]}}
    c = cp.load_campaign(_write(tmp_path, doc))
    df = cp.run_campaign(c, tmp_path / "out", workers=1, progress=False)
    assert len(df) == 6
    bad = df["p_sensor_fault0_to_s"] <= df["p_sensor_fault0_from_s"]
    assert 0 < bad.sum() < 6, df["p_sensor_fault0_to_s"].tolist()
    assert (df.loc[bad, "outcome"] == "error").all()
    assert df.loc[bad, "reason"].str.contains("to_s").all(), df.loc[bad, "reason"].tolist()
    assert df.loc[bad, "error"].str.contains("Traceback").all()
    assert (df.loc[~bad, "outcome"] != "error").all()
    assert df.loc[~bad, "cross_track_max_m"].isna().all() and df.loc[~bad, "max_thrust_N"].gt(0).all()
    s = cp.summarise(df, c, tmp_path / "out")
    assert s["outcomes"]["error"]["runs"] == int(bad.sum())


def test_a_drawn_motor_link_loss_is_a_safe_abort(tmp_path):
    # Half the runs lose the motor link for 2-4 s somewhere in the dive: the loop declares it lost
    # 0.4 s later and the watchdog sends the helm to its fail state; thrust stays at zero.
    doc = {**SMALL, "runs": 4, "duration_s": 50.0, "dispersions": {}, "faults": {
        "motor_link": [{"probability": 0.5, "at_s": {"uniform": [35.0, 40.0]}, "duration_s": {"uniform": [2.0, 4.0]}}]}}
    c = cp.load_campaign(_write(tmp_path, doc))
    df = cp.run_campaign(c, tmp_path / "out", workers=1, progress=False)
    lost = df["p_motor_link_fault0_at_s"].notna()
    assert 0 < lost.sum() < len(df), df["p_motor_link_fault0_at_s"].tolist()
    for _, r in df[lost].iterrows():
        assert r["outcome"] == "safe_abort" and r["trip"] == "motor link lost", r["reason"]
        assert r["trip_time_s"] == pytest.approx(r["p_motor_link_fault0_at_s"] + 0.4, abs=0.051)
        assert 2.0 <= r["p_motor_link_fault0_to_s"] - r["p_motor_link_fault0_at_s"] <= 4.0
    assert (df.loc[~lost, "trip"] == "").all()
    s = cp.summarise(df, c, tmp_path / "out")
    assert any(line.startswith("p_motor_link_fault0_at_s: drawn in") for line in s["shared"]), s["shared"]


def test_resume_runs_only_what_is_missing(small, tmp_path):
    c, df, _ = small
    out = tmp_path / "resume"
    stop_after = 2

    class Stop(Exception):
        pass

    seen = []

    def stop(row):
        seen.append(row["run"])
        if len(seen) == stop_after:
            raise Stop

    with pytest.raises(Stop):
        cp.run_campaign(c, out, workers=1, progress=False, on_row=stop)
    kept = cp.read_results(out)
    assert list(kept["run"]) == seen[:stop_after]
    with pytest.raises(ValueError, match="pass --resume"):
        cp.run_campaign(c, out, workers=1, progress=False)
    redone = []
    full = cp.run_campaign(c, out, workers=1, progress=False, resume=True, on_row=lambda r: redone.append(r["run"]))
    assert sorted(redone) == [i for i in range(c.runs) if i not in seen[:stop_after]]
    _same(df, full)
    # Another campaign's directory is refused.
    other = cp.load_campaign(_write(tmp_path, {**SMALL, "seed": 8}, "other.yaml"))
    with pytest.raises(ValueError, match="not this file's"):
        cp.run_campaign(other, out, workers=1, progress=False, resume=True)


def test_report_rates_percentiles_worst_runs_and_plots(small):
    c, df, tmp = small
    s, files = cp.report(tmp / "local", c)
    n = len(df)
    for o in ("completed", "safe_abort", "unsafe"):
        k = int((df["outcome"] == o).sum())
        assert s["outcomes"][o]["runs"] == k
        lo, hi = s["outcomes"][o]["wilson95"]
        assert lo <= k / n <= hi
    assert s["percentiles"]["cross_track_rms_m"]["max"] == pytest.approx(df["cross_track_rms_m"].max())
    assert s["worst"] and s["worst"][0]["outcome"] == "unsafe"
    assert f"--run {s['worst'][0]['run']}" in s["worst"][0]["command"]
    assert any(line.startswith("p_thruster_fault0 drawn in") for line in s["shared"])
    names = {f.name for f in files}
    assert {"histograms.png", "figures_vs_parameters.png", "tracks.png", "summary.json", "report.txt"} <= names
    text = (tmp / "local" / "report.txt").read_text()
    assert "95 % Wilson" in text and "worst runs:" in text


def test_energy_is_missing_with_its_reason_on_a_vehicle_without_current_tables(small):
    import dataclasses

    c, df, tmp = small
    ok = df[df["outcome"] != "error"]
    assert len(ok) and ok["energy_Wh"].isna().all() and ok["peak_current_A"].isna().all()
    # The articulated AUV's bow thrusters are T200s with the bench current; its stern ones have none.
    assert ok["energy_missing"].str.endswith("no current table in the thrust curve of stern_port, stern_starboard").all()
    s = cp.summarise(df, dataclasses.replace(c, figures=c.figures + ("energy_Wh", "peak_current_A")), tmp)
    for f in ("energy_Wh", "peak_current_A"):
        assert s["percentiles"][f]["runs"] == 0
        assert s["percentiles"][f]["missing"].startswith("no current table in the thrust curve of stern_port")
    assert "energy_Wh                missing: no current table" in cp.format_summary(s)


def test_wilson_interval():
    lo, hi = cp.wilson(0, 200)
    assert lo == 0.0 and hi == pytest.approx(0.01884, abs=1e-4)   # the "rule of three" neighbourhood
    lo, hi = cp.wilson(10, 20)
    assert lo == pytest.approx(0.2993, abs=1e-3) and hi == pytest.approx(0.7007, abs=1e-3)


def test_cli_runs_one_run_alone_and_the_campaign(small, tmp_path, capsys):
    from mvp_gnc import cli

    c, df, tmp = small
    path = _write(tmp_path, {**SMALL, "runs": 2})
    assert cli.main(["campaign", str(path), "--out", str(tmp_path / "c"), "--workers", "1",
                     "--no-progress", "--no-plots"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("campaign small: 2/2 runs")
    assert cli.main(["campaign", str(path), "--run", "1", "--out", str(tmp_path / "one"), "--no-plots",
                     "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"campaign small, run 1 alone: {df.loc[1, 'outcome']}")
    assert (tmp_path / "one" / "summary.json").exists()


@pytest.mark.parametrize("change, message", [
    ({"runz": 3}, "runz = 3: unknown key"),
    ({"runs": 0}, "runs = 0: expected an integer >= 1"),
    ({"runs": "ten"}, "runs = ten: expected an integer >= 1"),
    ({"seed": -1}, "seed = -1: expected an integer >= 0"),
    ({"navigation": "dr"}, "navigation = dr: expected ekf or truth"),
    ({"mission": "nope.yaml"}, "mission = nope.yaml: expected a mission file"),
    ({"dispersions": {"current_speed": 0.2}}, "dispersions.current_speed = 0.2: unknown key"),
    ({"dispersions": {"current_speed_m_s": {"uniform": [0.5, 0.2]}}},
     r"dispersions.current_speed_m_s.uniform = \[0.5, 0.2\]: expected \[low, high\] with low <= high"),
    ({"dispersions": {"current_speed_m_s": {"beta": [1, 2]}}}, "dispersions.current_speed_m_s.beta"),
    ({"dispersions": {"current_speed_m_s": "fast"}}, "dispersions.current_speed_m_s = fast: expected a finite number"),
    ({"dispersions": {"imu_preset": {"choice": ["mems", "fog"]}}}, "dispersions.imu_preset = fog"),
    ({"dispersions": {"mass_percent": {"uniform": [-120, 0]}}}, "dispersions.mass_percent"),
    ({"faults": {"thrusters": [{"thruster": "stern"}]}}, r"faults.thrusters\[0\].thruster = stern: expected a thruster"),
    ({"faults": {"thrusters": [{"thruster": "sway_bow", "probability": 1.5}]}},
     r"faults.thrusters\[0\].probability = 1.5: expected a number <= 1"),
    ({"faults": {"sensors": [{"sensor": "sonar"}]}}, r"faults.sensors\[0\].sensor = sonar"),
    ({"faults": {"sensors": [{"sensor": "gps", "offset": 1.0}]}}, r"faults.sensors\[0\]"),
    ({"faults": {"pumps": []}}, "faults.pumps = \\[\\]: unknown key"),
    ({"faults": {"motor_link": [{"at": 3}]}}, r"faults.motor_link\[0\].at = 3: unknown key"),
    ({"faults": {"motor_link": [{"probability": -0.1}]}}, r"faults.motor_link\[0\].probability = -0.1"),
    ({"goals": {"cross_track_rms": 1}}, "goals.cross_track_rms = 1: unknown key"),
    ({"figures": ["energy"]}, r"figures\[0\] = energy: expected one of"),
    ({"mission_overrides": {"health": {"fail_state": "nowhere"}}}, "health.fail_state = nowhere"),
])
def test_strict_campaign_file(tmp_path, change, message):
    with pytest.raises(mvp_gnc.ConfigError, match=message):
        cp.load_campaign(_write(tmp_path, {**SMALL, **change}))



SURVEY_CAMPAIGN = ROOT / "examples/campaigns/articulated_survey.yaml"


def _survey_campaign(tmp: Path, corridor: bool, sigma: float | None = None,
                     path: Path = SURVEY_CAMPAIGN) -> "cp.Campaign":
    """A survey campaign as the example file has it, or (corridor=False) with the health block's
    cross-track corridor taken out (the watchdog as it was before the corridor), or with the
    corridor's navigation margin set to ``sigma``."""
    doc = yaml.safe_load(path.read_text())
    doc["mission"] = str((path.parent / doc["mission"]).resolve())
    if not corridor:
        doc["mission_overrides"]["health"] = {"fail_state": "surface"}
    elif sigma is not None:
        doc["mission_overrides"]["health"]["cross_track_sigma"] = sigma
    return cp.load_campaign(_write(tmp, doc, "survey_campaign.yaml"))


def test_run_165_of_the_survey_campaign_truly_reaches_the_last_waypoint(tmp_path):
    # Run 165 of examples/campaigns/articulated_survey.yaml (0.38 m/s towards 46 deg): its estimate
    # came within the 4 m acceptance radius of the last waypoint while 1.8 m off the truth (sigma
    # 0.8 m), so it believed 5/5 reached, stopped there, and truly came no closer than 4.04 m (4/5).
    # With final_acceptance_sigma 2 the vehicle goes on until its estimate is within 4 m - 2 sigma.
    # That is checked without the corridor: with it, this run leaves its line (4.97 m, truth) and
    # aborts in the corridor first (below).
    c = _survey_campaign(tmp_path, corridor=False)
    res = cp.simulate(c, 165)
    s = res.summary
    assert s["waypoints_reached_belief"] == s["waypoints_total"] == 5
    assert s["waypoints_reached"] == 5, s["waypoints_reached"]
    x = res.log.raw["state"]
    closest = float(np.min(np.hypot(x[:, 0] - 90.0, x[:, 1] - 0.0)))
    assert closest < 4.0, closest          # truly inside the radius (3.84 m; before: 4.04 m)
    assert s["final_state"] == "finished" and s["outcome"] == "completed"
    assert cp.classify(s, res.log.raw, c) == ("unsafe", f"completed outside the goals: cross_track_max_m "
                                                        f"{s['cross_track_max_m']:.3g} > 4")
    with_corridor = cp.simulate(cp.load_campaign(SURVEY_CAMPAIGN), 165)
    assert with_corridor.summary["health"]["trip"] == "cross-track corridor"


def test_the_held_out_campaigns_unsafe_run_is_a_navigation_error_beyond_the_margin(tmp_path):
    # Run 108 of examples/campaigns/articulated_survey_heldout_seed7.yaml (0.32 m/s towards 313 deg,
    # no fault), the one unsafe run of that seed with a 2 sigma corridor (docs/campaigns.md): every
    # waypoint reached, but truly 4.16 m off the last leg, while the estimate stayed nearer the line
    # than the corridor's 4 m - 2 sigma: its error across the leg was beyond 2 sigma.
    held_out = ROOT / "examples/campaigns/articulated_survey_heldout_seed7.yaml"
    c = _survey_campaign(tmp_path, corridor=True, sigma=2.0, path=held_out)
    assert c.seed == 7 and c.runs == 200
    res = cp.simulate(c, 108)
    s = res.summary
    assert s["health"]["trip"] is None and s["waypoints_reached"] == 5
    assert cp.classify(s, res.log.raw, c) == ("unsafe", "completed outside the goals: cross_track_max_m 4.16 > 4")
    raw = res.log.raw
    t = raw["time_s"]
    k = int(np.argmin(np.abs(t - 256.7)))          # on the last leg, (60, 0) -> (90, 0): cross-track = east
    true_e, est_e, sigma_e = raw["state"][k, 1], raw["nav_state"][k, 1], raw["nav_position_std_m"][k, 1]
    assert true_e < -4.0 < est_e - 2.0 * sigma_e, (true_e, est_e, sigma_e)
    assert abs(est_e - true_e) > 2.5 * sigma_e

    # The file's 3 sigma margin: the same run aborts in the corridor, before the last leg.
    c3 = cp.load_campaign(held_out)
    res = cp.simulate(c3, 108)
    outcome, reason = cp.classify(res.summary, res.log.raw, c3)
    assert outcome == "safe_abort" and reason.startswith("watchdog: cross-track corridor at "), reason
    assert res.summary["health"]["trip_time_s"] < 240.0      # the last leg starts at ~245 s


def test_the_worst_unsafe_run_of_the_survey_campaign_aborts_in_the_corridor(tmp_path):
    # Run 18 (a 0.49 m/s current towards 50 deg, no fault), the worst of the 18 unsafe runs before the
    # corridor (its worst-run command: mvp-gnc campaign examples/campaigns/articulated_survey.yaml
    # --run 18 --out DIR): every waypoint truly reached, the helm in `finished`, but the current
    # carried it 7.1 m off the second leg's line (truth) while it went on and reported success.
    before = _survey_campaign(tmp_path, corridor=False)
    res = cp.simulate(before, 18)
    s = res.summary
    assert s["outcome"] == "completed" and s["waypoints_reached"] == 5 and s["health"]["trip"] is None
    assert s["cross_track_max_m"] > 7.0, s["cross_track_max_m"]
    assert cp.classify(s, res.log.raw, before)[0] == "unsafe"

    # With the corridor (4 m, the campaign's goal, judged on the estimate + 3 sigma for 2 s): the
    # watchdog sends it to the surface as it leaves its line, with the check's reason in the history.
    after = cp.load_campaign(SURVEY_CAMPAIGN)
    assert after.mission_text != before.mission_text
    res = cp.simulate(after, 18)
    s = res.summary
    outcome, reason = cp.classify(s, res.log.raw, after)
    assert outcome == "safe_abort" and reason.startswith("watchdog: cross-track corridor at "), reason
    trip = s["health"]["trip_time_s"]
    assert 97.0 <= trip <= 101.0, trip      # the line starts 25 % along the leg: 7 m off there already
    watchdog = [h for h in s["transitions"] if h[3] == "watchdog"]
    assert watchdog == [[pytest.approx(trip, abs=0.06), "survey", "surface", "watchdog", "cross-track corridor"]]
    # The trip is judged on the estimate: in the cycle before (the last on the path, the helm then
    # surfaces), its cross-track error + 3 sigma is beyond 4 m.
    raw = res.log.raw
    k = int(np.searchsorted(raw["time_s"], trip - 1e-9)) - 1
    assert raw["helm_progress"][k] == 1   # the second leg, east: the current (towards 50 deg) across it
    helm = res.helm
    path = next(b for b in helm.behaviors if isinstance(b, mvp_gnc.PathFollowingBehavior))
    a, b = np.asarray(path.points)[raw["helm_progress"][k]], np.asarray(path.points)[raw["helm_progress"][k] + 1]
    alpha = math.atan2(b[1] - a[1], b[0] - a[0])
    rel = raw["nav_state"][k, :2] - a[:2]
    e_est = -rel[0] * math.sin(alpha) + rel[1] * math.cos(alpha)
    assert abs(e_est) + 3.0 * float(np.max(raw["nav_position_std_m"][k, :2])) > 4.0, e_est
