"""Log readers (mvp_gnc.analysis.logs): the project's own logs, rostopic CSV with a mapping (on the
real Tartan AUV logs and on files the tests write), alignment rules and the bad inputs."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import mvp_gnc
from mvp_gnc.analysis import logs

from conftest import EXAMPLES

TARTAN_MAP = EXAMPLES / "tartan" / "map.yaml"


def _with_changes(spec: dict, changes: dict) -> dict:
    """``spec`` with each ``a__b__c`` key of ``changes`` set at spec[a][b][c]."""
    for path, value in changes.items():
        node = spec
        keys = path.split("__")
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return spec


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
    return _with_changes(spec, changes)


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


# ---- ROS bags (rosbags): the tests write their own with rosbags' writers --------------------------

def _quaternion(roll: float, pitch: float, yaw: float) -> tuple:
    """ZYX Euler angles -> quaternion x, y, z, w (body -> world)."""
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


#: The motion the bags carry (t in s from the bag's start): body velocities, attitude, the wrench.
BAG_T0 = 1_700_000_000


def _bag_motion(t: np.ndarray) -> dict:
    return {"u": 0.3 * np.sin(t), "v": 0.05 * np.cos(0.7 * t), "w": 0.02 * np.sin(1.3 * t),
            "roll": 0.02 * np.sin(0.9 * t), "pitch": 0.03 * np.cos(0.5 * t), "yaw": 0.4 * np.sin(0.25 * t),
            "r": 0.1 * np.cos(0.25 * t), "X": 10 * np.sin(0.8 * t), "N": 2 * np.cos(0.3 * t)}


def _write_bag(path: Path, kind: str, bad: str = "", n: int = 200, stamp_lag_s: float = 0.3) -> Path:
    """A bag of ``kind`` (ros1, sqlite3, mcap) with /nav (nav_msgs/Odometry, 20 Hz, header stamps
    ``stamp_lag_s`` before the record time) and /cmd (geometry_msgs/WrenchStamped, 50 Hz)."""
    pytest.importorskip("rosbags")
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC if kind == "ros1" else Stores.LATEST)
    T = store.types
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    Vec, Point, Quat = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Point"], T["geometry_msgs/msg/Quaternion"]

    def header(t: float) -> Any:
        sec = int(np.floor(t))
        stamp = Time(sec=BAG_T0 + sec, nanosec=int(round((t - sec) * 1e9)))
        return Header(seq=0, stamp=stamp, frame_id="") if kind == "ros1" else Header(stamp=stamp, frame_id="")

    nav, cmd = [], []
    t_nav = np.arange(n) * 0.05
    m = _bag_motion(t_nav)
    for k, t in enumerate(t_nav):
        ts = t - stamp_lag_s
        if bad == "time" and k == 3:
            ts = t_nav[2] - stamp_lag_s
        vy = 0.0 if bad == "constant" else m["v"][k]
        pose = T["geometry_msgs/msg/Pose"](position=Point(x=0.1 * t, y=0.0, z=2.0 + 0.01 * t),
                                             orientation=Quat(*_quaternion(m["roll"][k], m["pitch"][k], m["yaw"][k])))
        twist = T["geometry_msgs/msg/Twist"](linear=Vec(x=m["u"][k], y=vy, z=m["w"][k]),
                                               angular=Vec(x=0.001 * np.sin(t), y=0.001 * np.cos(t), z=m["r"][k]))
        msg = T["nav_msgs/msg/Odometry"](
            header=header(ts), child_frame_id="base",
            pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
            twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)))
        nav.append((int(round((BAG_T0 + t) * 1e9)), msg))
    t_cmd = np.arange(int(n * 0.05 * 50)) * 0.02
    mc = _bag_motion(t_cmd)
    for k, t in enumerate(t_cmd):
        w = T["geometry_msgs/msg/Wrench"](force=Vec(x=mc["X"][k], y=0.5, z=-1.0),
                                            torque=Vec(x=0.0, y=0.1, z=mc["N"][k]))
        cmd.append((int(round((BAG_T0 + t) * 1e9)), T["geometry_msgs/msg/WrenchStamped"](header=header(t), wrench=w)))
    topics = (("/nav", "nav_msgs/msg/Odometry", nav), ("/cmd", "geometry_msgs/msg/WrenchStamped", cmd))
    if kind == "ros1":
        from rosbags.rosbag1 import Writer
        out = path / "dive.bag"
        with Writer(out) as writer:
            for topic, msgtype, msgs in topics:
                conn = writer.add_connection(topic, msgtype, typestore=store)
                for t_ns, msg in msgs:
                    writer.write(conn, t_ns, store.serialize_ros1(msg, msgtype))
        return out
    from rosbags.rosbag2 import StoragePlugin, Writer
    out = path / f"dive_{kind}"
    plugin = StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3
    with Writer(out, version=8, storage_plugin=plugin) as writer:
        for topic, msgtype, msgs in topics:
            conn = writer.add_connection(topic, msgtype, typestore=store)
            for t_ns, msg in msgs:
                writer.write(conn, t_ns, store.serialize_cdr(msg, msgtype))
    return out


def _bag_mapping(**changes) -> dict:
    spec = {
        "format": "rosbag", "rate_Hz": 20,
        "streams": {"nav": {"topic": "/nav", "time": "header.stamp"}, "cmd": {"topic": "/cmd"}},
        "signals": {
            "position": {"stream": "nav", "fields": ["pose.pose.position.x", "pose.pose.position.y",
                                                     "pose.pose.position.z"], "frame": "ned"},
            "attitude": {"stream": "nav", "frame": "quaternion",
                         "fields": [f"pose.pose.orientation.{c}" for c in "xyzw"]},
            "velocity": {"stream": "nav", "frame": "body",
                         "fields": [f"twist.twist.linear.{c}" for c in "xyz"]},
            "rates": {"stream": "nav", "frame": "body", "fields": [f"twist.twist.angular.{c}" for c in "xyz"]},
            "wrench": {"stream": "cmd", "fields": [f"wrench.force.{c}" for c in "xyz"]
                       + [f"wrench.torque.{c}" for c in "xyz"]},
        }}
    return _with_changes(spec, changes)


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap"])
def test_bags_the_test_writes_read_back(tmp_path, kind):
    bag = _write_bag(tmp_path, kind)
    s = logs.read_mapped(bag, logs.load_mapping(_bag_mapping()))
    # The navigation by its header stamps (0.3 s before the record times), the wrench by the record
    # time: the grid spans what both cover, from the wrench's first record (t = 0).
    assert s.dt_s == pytest.approx(0.05)
    t = s.time_s  # s after the common origin = the bag's start (the wrench's first record)
    assert t[-1] == pytest.approx(199 * 0.05 - 0.3, abs=0.051)
    m = _bag_motion(t + 0.3)  # the nav sample stamped at t was recorded at t + 0.3
    inner = slice(2, -2)
    np.testing.assert_allclose(s.velocity[inner, 0], m["u"][inner], atol=2e-3)  # linear interpolation
    np.testing.assert_allclose(s.velocity[inner, 5], m["r"][inner], atol=2e-3)  # body rates as logged
    np.testing.assert_allclose(s.pose[inner, 5], m["yaw"][inner], atol=2e-3)    # quaternion -> yaw
    np.testing.assert_allclose(s.pose[inner, 3], m["roll"][inner], atol=2e-3)
    np.testing.assert_allclose(s.pose[inner, 2], 2.0 + 0.01 * (t[inner] + 0.3), atol=1e-6)
    # The wrench: 50 Hz held between messages, cell means over each 0.05 s grid cell.
    mc = _bag_motion(t)
    np.testing.assert_allclose(s.wrench[inner, 0], mc["X"][inner], atol=0.1)
    np.testing.assert_allclose(s.wrench[inner, 1], 0.5, atol=1e-5)  # epoch times in float s: ~1e-7 s
    assert s.gaps == [] and s.valid.all()
    # The record time instead of the header stamp: the navigation shifts by 0.3 s.
    r = logs.read_mapped(bag, logs.load_mapping(_bag_mapping(streams__nav__time="receipt")))
    np.testing.assert_allclose(r.velocity[inner, 0], _bag_motion(r.time_s)["u"][inner], atol=2e-3)


@pytest.mark.parametrize("kind, bad, change, message", [
    ("mcap", "", {"streams__nav__topic": "/odom"},
     r"streams.nav.topic = /odom: no such topic in the bag \(topics: /cmd, /nav\)"),
    ("ros1", "", {"streams__nav__topic": "/odom"}, r"streams.nav.topic = /odom: no such topic"),
    ("sqlite3", "", {"signals__position__fields": ["pose.pose.position.x", "pose.pose.position.q",
                                                   "pose.pose.position.z"]},
     r"signals.position.fields\[1\] = pose.pose.position.q: no such field in nav_msgs/msg/Odometry"),
    ("ros1", "", {"streams__cmd__time": "header.stam"},
     r"streams.cmd.time = header.stam: no such field in geometry_msgs/msg/WrenchStamped"),
    ("mcap", "time", {}, r"/nav: header.stamp\[3\] = .*: time must increase"),
    ("ros1", "constant", {}, r"signals.velocity.fields\[1\] = twist.twist.linear.y: constant"),
    ("mcap", "", {"signals__attitude__fields": ["pose.pose.orientation.x"]},
     r"signals.attitude.fields = \['pose.pose.orientation.x'\]: expected 4 field names"),
    ("mcap", "", {"streams__cmd": {"file": "cmd{suffix}"}}, r"streams.cmd = .*: expected \{topic: NAME"),
])
def test_bad_bags_name_the_problem(tmp_path, kind, bad, change, message):
    bag = _write_bag(tmp_path, kind, bad=bad)
    with pytest.raises(logs.LogError, match=message):
        logs.read_mapped(bag, logs.load_mapping(_bag_mapping(**change)))


def test_bag_paths_and_formats(tmp_path):
    bag = _write_bag(tmp_path, "mcap")
    # The .mcap file inside the bag folder names the folder.
    inner = next(bag.glob("*.mcap"))
    s = logs.read_mapped(inner, logs.load_mapping(_bag_mapping()))
    assert len(s) > 150
    with pytest.raises(logs.LogError, match=r"file = .*nothing.bag: expected an existing bag"):
        logs.read_mapped(tmp_path / "nothing.bag", logs.load_mapping(_bag_mapping()))
    (tmp_path / "notes.txt").write_text("x")
    with pytest.raises(logs.LogError, match=r"notes.txt: expected a ROS 1 .bag"):
        logs.read_mapped(tmp_path / "notes.txt", logs.load_mapping(_bag_mapping()))
    with pytest.raises(logs.LogError, match=r"mapping.format = ulog: expected one of rostopic_csv, rosbag"):
        logs.load_mapping(_bag_mapping(format="ulog"))


# ---- saturation of a logged commanded wrench ----------------------------------------------------

def test_saturate_wrench_limits_to_what_the_thrusters_give(tmp_path):
    from mvp_gnc.tuning import excite

    v = mvp_gnc.load_vehicle(str(EXAMPLES / "bluerov2_heavy" / "vehicle.yaml"))
    lo, hi = excite.wrench_limits(v, "u")
    n = 40
    t = np.arange(n) * 0.05
    wrench = np.zeros((n, 6))
    wrench[:, 0] = np.linspace(-3 * abs(lo), 3 * hi, n)   # surge: far past both limits at the ends
    wrench[:, 5] = 1.0                                    # a yaw moment the thrusters give easily
    sig = logs.Signals(t, np.zeros((n, 6)), np.zeros((n, 6)), wrench, np.ones(n, bool), "test")
    out = logs.saturate_wrench(sig, v)
    assert out.wrench[0, 0] == pytest.approx(lo, rel=0.02) and out.wrench[-1, 0] == pytest.approx(hi, rel=0.02)
    inside = (wrench[:, 0] > 0.9 * lo) & (wrench[:, 0] < 0.9 * hi)
    assert inside.sum() > 5
    np.testing.assert_allclose(out.wrench[inside], wrench[inside], atol=1e-3)  # feasible: unchanged
    assert np.all(out.wrench[:, 0] >= lo - 1e-6) and np.all(out.wrench[:, 0] <= hi + 1e-6)
    frac = float(np.mean(~inside))
    assert any("% of the samples limited" in n_ for n_ in out.notes)
    assert sig.wrench is wrench and np.all(sig.wrench == wrench)  # the input is left alone
    # Through read_log with a mapping, and refused for a project log (its commands are limited already).
    nav = _write_rostopic(tmp_path)
    m = logs.load_mapping(_mapping())
    s = logs.read_log(nav, v, m, saturate=True)
    assert s.notes[-1].startswith("wrench saturated from the vehicle's thrusters (bluerov2_heavy)")
    with pytest.raises(logs.LogError, match=r"saturate = True: applies to a logged commanded wrench"):
        logs.read_log(tmp_path / "log.csv", v, None, saturate=True)
    assert 0 < frac < 1


def test_identify_cli_refuses_saturate_for_a_project_log(tmp_path):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "mvp_gnc", "identify", str(tmp_path / "log.csv"), "--vehicle",
                           str(EXAMPLES / "alpha" / "vehicle.yaml"), "--saturate"], capture_output=True, text=True)
    assert proc.returncode == 1 and "--saturate: applies to a logged commanded wrench (--map)" in proc.stderr


# ---- control mode --------------------------------------------------------------------------------

def test_mode_signal_in_a_mapping_is_held_between_messages(tmp_path):
    nav = _write_rostopic(tmp_path)
    text = (tmp_path / "nav_1.csv").read_text().splitlines()
    out = [text[0] + ",field.mode"] + [row + ("," + ("auto" if k < 80 else "manual")) for k, row in enumerate(text[1:])]
    (tmp_path / "nav_1.csv").write_text("\n".join(out) + "\n")
    m = logs.load_mapping(_mapping(signals__mode={"stream": "nav", "field": "field.mode"}))
    s = logs.read_mapped(nav, m)
    assert s.mode is not None and len(s.mode) == len(s)
    assert list(s.mode[:80]) == ["auto"] * 80 and set(s.mode[81:]) == {"manual"}
    with pytest.raises(logs.LogError, match=r"mapping.signals.mode = .*: expected \{stream, field\}"):
        logs.load_mapping(_mapping(signals__mode={"stream": "nav", "fields": ["field.mode"]}))
    with pytest.raises(logs.LogError, match=r"signals.mode.field = field.modus: no such column"):
        logs.read_mapped(nav, logs.load_mapping(_mapping(signals__mode={"stream": "nav", "field": "field.modus"})))
    # Numbers as text: 2.0 -> "2".
    assert list(logs.hold_labels(np.array([0.0, 1.5, 3.0]), np.array([0.0, 1.0, 2.0]), np.array([1.0, 2.0, 3.0]))) == ["1", "2", "3"]


def test_mode_topic_in_a_bag(tmp_path):
    pytest.importorskip("rosbags")
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    bag = _write_bag(tmp_path, "mcap")
    # A second bag with the same topics and a /mode topic (std_msgs/String).
    store = get_typestore(Stores.LATEST)
    String = store.types["std_msgs/msg/String"]
    from rosbags.highlevel import AnyReader
    out = tmp_path / "with_mode"
    with AnyReader([bag], default_typestore=store) as reader, Writer(out, version=8, storage_plugin=StoragePlugin.MCAP) as w:
        conns = {c.topic: w.add_connection(c.topic, c.msgtype, typestore=store) for c in reader.connections}
        for conn, t_ns, raw in reader.messages():
            w.write(conns[conn.topic], t_ns, raw)
        mc = w.add_connection("/mode", "std_msgs/msg/String", typestore=store)
        for k, name in enumerate(["stabilize", "velocity", "velocity", "depth_hold"]):
            w.write(mc, int((BAG_T0 + 2.5 * k) * 1e9), store.serialize_cdr(String(data=name), "std_msgs/msg/String"))
    spec = _bag_mapping()
    spec["streams"]["mode"] = {"topic": "/mode"}
    spec["signals"]["mode"] = {"stream": "mode", "field": "data"}
    s = logs.read_mapped(out, logs.load_mapping(spec))
    # The grid starts where every stream has begun (the mode's first message at 0 s).
    assert s.mode[0] == "stabilize" and s.mode[np.argmin(abs(s.time_s - 3.0))] == "velocity"
    assert s.mode[np.argmin(abs(s.time_s - 7.6))] == "depth_hold"


def test_articulated_thrusters_commands_through_the_servo_angles(tmp_path):
    """An articulated vehicle's thruster commands and servo setpoints through the curves, the servo
    speed and the mounting give the allocator's achieved wrench (what wrench='achieved' reads)."""
    v = mvp_gnc.load_vehicle(str(EXAMPLES / "articulated_auv" / "vehicle.yaml"))
    arts = [th for th in v.thrusters if th.articulation is not None]
    assert arts
    for th in arts:  # at servo angle 0 the direction is the thruster's own
        np.testing.assert_allclose(logs.articulated_directions(th, np.zeros(1))[0], th.direction, atol=1e-12)
    # The servo model: toward the setpoint at its speed, clamped into its limits, mid-cycle angles.
    a = arts[0].articulation
    w = a.speed_rad_s
    ang = logs.servo_angles(np.full(5, 10.0), a, 0.05)
    np.testing.assert_allclose(ang, np.minimum(w * 0.05 * (np.arange(5) + 0.5), a.angle_limits_rad.max))
    from mvp_gnc import sim
    events = [sim.Event(0.0, "flight5", {"u": 0.0, "z": 2.0}), sim.Event(2.0, None, {"u": 0.6}),
              sim.Event(10.0, None, {"z": 3.0, "yaw": 0.6}), sim.Event(20.0, None, {"u": 0.2, "yaw": -0.3})]
    log = sim.run(v, 30.0, events=events, mode="flight5", navigation="ekf", nav_seed=2)
    path = log.to_csv(tmp_path / "log.csv")
    cmd = logs.read_project_log(path, v)
    ach = logs.read_project_log(path, v, wrench="achieved")
    for j in range(6):
        scale = np.max(np.abs(ach.wrench[:, j]))
        if scale > 0.5:
            rms = np.sqrt(np.mean((cmd.wrench[:, j] - ach.wrench[:, j]) ** 2))
            assert rms < 0.05 * scale, (logs.VELOCITY[j], rms, scale)
