"""Log readers (mvp_gnc.analysis.logs): the project's own logs, rostopic CSV with a mapping (on the
real Tartan AUV logs and on files the tests write), alignment rules and the bad inputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import mvp_gnc
from mvp_gnc.analysis import logs

from conftest import EXAMPLES

TARTAN_MAP = EXAMPLES / "tartan" / "map.yaml"


def _tartan(shared_data: Path) -> Path:
    d = shared_data / "logs" / "tartan_auv_sysid"
    if not d.is_dir():
        pytest.skip(f"{d} absent")
    return d


def test_tartan_logs_read_on_one_grid(shared_data):
    d = _tartan(shared_data)
    m = logs.load_mapping(TARTAN_MAP)
    for i in range(8):
        s = logs.read_mapped(d / f"navigation_state_{i}.csv", m)
        assert s.dt_s == pytest.approx(0.05)
        assert 55.0 < s.time_s[-1] < 61.0
        assert s.pose.shape == s.velocity.shape == s.wrench.shape == (len(s), 6)
        assert s.gaps == [] and s.valid.all()  # header stamps and the uniform wrench: no holes
    # Rotation to the body frame keeps the speed: against the raw world-frame velocity at its stamps.
    raw = logs.read_table(d / "navigation_state_0.csv")
    t = raw["field.header.stamp"] * 1e-9
    t -= max(t[0], logs.read_table(d / "wrench_0.csv")["%time"][0] * 1e-9)
    speed_raw = np.hypot(np.hypot(raw["field.velocity.x"], raw["field.velocity.y"]), raw["field.velocity.z"])
    s = logs.read_mapped(d / "navigation_state_0.csv", m)
    speed = np.linalg.norm(s.velocity[:, :3], axis=1)
    assert np.max(np.abs(speed - np.interp(s.time_s, t, speed_raw))) < 0.01  # m/s (interpolation only)
    # The cell means keep the wrench's time average (zero-order hold of the 50 Hz commands).
    w = logs.read_table(d / "wrench_0.csv")
    assert np.mean(s.wrench[:, 2]) == pytest.approx(np.mean(w["field.force.z"]), rel=0.02)


def test_header_stamp_aligns_the_response_better_than_receipt_time(shared_data):
    """The documented choice (docs/log_readers.md): the navigation's header stamp, not %time."""
    d = _tartan(shared_data)
    corr = {}
    for tcol in ("field.header.stamp", "%time"):
        m = logs.load_mapping(TARTAN_MAP)
        m.streams["nav"]["time"] = tcol
        rows = []
        for i in range(8):
            s = logs.read_mapped(d / f"navigation_state_{i}.csv", m)
            rows.append([logs.best_lag(s.time_s, s.wrench[:, j], np.gradient(s.velocity[:, j], s.dt_s), 2.0)
                         for j in (2, 5)])  # heave and yaw: the best-excited DOFs
        corr[tcol] = np.array(rows)
    stamp, receipt = corr["field.header.stamp"], corr["%time"]
    assert stamp[:, 1, 1].mean() > 0.35 and receipt[:, 1, 1].mean() < 0.2  # yaw: r' vs torque N
    assert stamp[:, 0, 1].mean() > receipt[:, 0, 1].mean()                  # heave too
    assert 0.0 <= np.median(stamp[:, 0, 0]) <= 0.3                           # a plausible lag, s


def test_cell_mean_of_a_held_command_on_its_own_grid():
    t = np.arange(10) * 0.1
    y = np.array([0, 1, 1, 3, -2, 0, 5, 5, 5, 1], dtype=float)
    got = logs._cell_mean(t, t, y)
    want = 0.5 * (y + np.concatenate(([y[0]], y[:-1])))
    np.testing.assert_allclose(got[:-1], want[:-1], atol=1e-12)


def _write_rostopic(dirpath: Path, n: int = 200, bad: str = "") -> Path:
    t = 1_700_000_000_000_000_000 + (np.arange(n) * 50_000_000)
    if bad == "time":
        t[3] = t[2]
    rng = np.random.default_rng(1)
    v = 0.3 * np.sin(np.arange(n) / 10.0) + 0.001 * rng.standard_normal(n)
    nav = ["%time,field.header.stamp,field.position.x,field.position.y,field.position.z,"
           "field.velocity.x,field.velocity.y,field.velocity.z,field.orientation.x,field.orientation.y,"
           "field.orientation.z"]
    for k in range(n):
        yaw = 0.1 * np.sin(k / 20.0)
        vy = 0.0 if bad == "constant" else 0.01 * np.cos(k / 7.0)
        nav.append(f"{t[k]},{t[k]},{k * 0.01},{0.0},{1.0 + 0.001 * k},{v[k]},{vy},{0.002 * np.sin(k)},"
                   f"{0.01 * np.sin(k / 3)},{0.02 * np.cos(k / 5)},{yaw}")
    (dirpath / "nav_1.csv").write_text("\n".join(nav) + "\n")
    w = ["%time,field.force.x,field.force.y,field.force.z,field.torque.x,field.torque.y,field.torque.z"]
    for k in range(n):
        w.append(f"{t[k]},{np.sin(k / 10.0)},{np.cos(k / 9.0)},{0.5 * np.sin(k / 4)},{0.1 * np.sin(k)},"
                 f"{0.2 * np.cos(k / 2)},{np.sin(k / 6)}")
    (dirpath / "cmd_1.csv").write_text("\n".join(w) + "\n")
    return dirpath / "nav_1.csv"


def _mapping(**changes):
    spec = {
        "format": "rostopic_csv", "rate_Hz": 20,
        "streams": {"nav": {"file": "nav{suffix}", "time": "field.header.stamp"},
                    "cmd": {"file": "cmd{suffix}", "time": "%time"}},
        "signals": {
            "position": {"stream": "nav", "fields": ["field.position.x", "field.position.y", "field.position.z"]},
            "attitude": {"stream": "nav", "fields": ["field.orientation.x", "field.orientation.y",
                                                     "field.orientation.z"], "frame": "euler_zyx"},
            "velocity": {"stream": "nav", "fields": ["field.velocity.x", "field.velocity.y",
                                                     "field.velocity.z"], "frame": "body"},
            "rates": {"derive": "attitude"},
            "wrench": {"stream": "cmd", "fields": ["field.force.x", "field.force.y", "field.force.z",
                                                   "field.torque.x", "field.torque.y", "field.torque.z"]},
        }}
    for path, value in changes.items():
        node = spec
        keys = path.split("__")
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return spec


def test_rostopic_files_the_test_writes(tmp_path):
    nav = _write_rostopic(tmp_path)
    s = logs.read_mapped(nav, logs.load_mapping(_mapping()))
    assert len(s) == 200 and s.dt_s == pytest.approx(0.05)  # 0 .. 9.95 s
    # Body velocity as logged; yaw rate from the attitude: r = cos(roll) cos(pitch) yaw' - sin(roll) pitch'
    k = 50
    assert s.velocity[k, 0] == pytest.approx(0.3 * np.sin(k / 10.0), abs=0.005)
    yaw_rate = 0.1 * np.cos(k / 20.0) / 20.0 / 0.05
    assert s.velocity[k, 5] == pytest.approx(yaw_rate, rel=0.3)
    assert "body rates differentiated from the attitude (central differences)" in s.notes


@pytest.mark.parametrize("change, message", [
    ({"signals__velocity__fields": ["field.velocity.x", "field.velocity.q", "field.velocity.z"]},
     "signals.velocity.fields[1] = field.velocity.q: no such column"),
    ({"signals__wrench__stream": "thrusters"}, "signals.wrench.stream = 'thrusters': unknown stream"),
    ({"signals__depth": {"stream": "nav", "fields": ["a"]}}, "mapping.signals.depth = "),
    ({"rate_Hz": 0}, "mapping.rate_Hz = 0.0: must be > 0"),
    ({"colour": 1}, "mapping.colour = 1: unknown key"),
    ({"signals__velocity__frame": "ned"}, "signals.velocity.frame = ned: expected one of world, body"),
])
def test_bad_mapping_names_the_field(tmp_path, change, message):
    nav = _write_rostopic(tmp_path)
    with pytest.raises(logs.LogError) as err:
        logs.read_mapped(nav, logs.load_mapping(_mapping(**change)))
    assert message in str(err.value)


def test_bad_logs_name_the_problem(tmp_path):
    nav = _write_rostopic(tmp_path, bad="time")
    with pytest.raises(logs.LogError, match=r"field.header.stamp\[3\] = .*: time must increase"):
        logs.read_mapped(nav, logs.load_mapping(_mapping()))
    nav = _write_rostopic(tmp_path, bad="constant")
    with pytest.raises(logs.LogError, match=r"signals.velocity.fields\[1\] = field.velocity.y: constant"):
        logs.read_mapped(nav, logs.load_mapping(_mapping()))
    with pytest.raises(logs.LogError, match=r"file = .*missing_1.csv: expected an existing log file"):
        logs.read_mapped(tmp_path / "nav_1.csv", logs.load_mapping(_mapping(streams__cmd__file="missing{suffix}")))
    with pytest.raises(logs.LogError, match=r"file = .*other.csv: expected a name matching"):
        logs.read_mapped(tmp_path / "other.csv", logs.load_mapping(_mapping()))


@pytest.fixture(scope="module")
def alpha_log(tmp_path_factory):
    v = mvp_gnc.load_vehicle(str(EXAMPLES / "alpha" / "vehicle.yaml"))
    from mvp_gnc import sim
    events = [sim.Event(0.0, "flight", {"u": 0.0, "z": 2.0}), sim.Event(2.0, None, {"u": 0.8}),
              sim.Event(8.0, None, {"u": 0.3})]
    log = sim.run(v, 14.0, events=events, mode="flight", navigation="ekf", nav_seed=3)
    d = tmp_path_factory.mktemp("alpha")
    return v, log, log.to_csv(d / "log.csv"), log.to_parquet(d / "log.parquet")


def test_project_log_reads_the_estimate_and_the_commands(alpha_log):
    v, log, csv_path, parquet_path = alpha_log
    s = logs.read_project_log(csv_path, v)
    n = len(log.time_s)
    assert len(s) == n and s.dt_s == pytest.approx(0.05)
    np.testing.assert_allclose(s.velocity[:, 0], log.raw["nav_state"][:, 6])  # est.u, not true.u
    assert np.max(np.abs(s.velocity[:, 0] - log.raw["state"][:, 6])) > 0  # the estimate differs
    # Commands through the curves = the allocator's achieved wrench (same forces), as cell means.
    achieved = logs.read_project_log(csv_path, v, wrench="achieved")
    assert np.max(np.abs(s.wrench[:, 0] - achieved.wrench[:, 0])) < 0.01 * np.max(np.abs(achieved.wrench[:, 0]))
    if parquet_path is not None:
        p = logs.read_project_log(parquet_path, v)
        np.testing.assert_allclose(p.wrench, s.wrench, atol=1e-9)
    truth = logs.read_project_log(csv_path, v, state="true")
    np.testing.assert_allclose(truth.velocity[:, 0], log.raw["state"][:, 6])


def test_project_log_without_navigation_says_so(tmp_path):
    v = mvp_gnc.load_vehicle(str(EXAMPLES / "alpha" / "vehicle.yaml"))
    from mvp_gnc import sim
    log = sim.run(v, 2.0, mode="flight")
    path = log.to_csv(tmp_path / "log.csv")
    with pytest.raises(logs.LogError, match=r"est.u = \(missing\).*--nav ekf"):
        logs.read_project_log(path, v)
    with pytest.raises(logs.LogError, match=r"state = estimate: expected 'est' or 'true'"):
        logs.read_project_log(path, v, state="estimate")
