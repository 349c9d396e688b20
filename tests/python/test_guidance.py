"""Guidance from Python: Python behaviors (trampoline) owned by the C++ helm, registered by name and
used from mission YAML, driving the vehicle; operator transitions, owners, teleoperation."""

from __future__ import annotations

import gc
import math
import weakref

import numpy as np
import pytest

import mvp_gnc
import mvp_gnc.missions as missions

from conftest import EXAMPLES

ALPHA = (EXAMPLES / "alpha" / "vehicle.yaml").as_posix()


class Heading(mvp_gnc.Behavior):
    """Turns to a heading at a surge speed (the test's own plugin)."""

    def __init__(self, name: str, yaw_rad: float, speed_m_s: float) -> None:
        super().__init__("heading", name, ["yaw", "u"])
        self.yaw_rad = yaw_rad
        self.speed_m_s = speed_m_s
        self.calls = 0

    def request(self, inp, out):  # noqa: D401 - the behavior API
        self.calls += 1
        out.set("yaw", self.yaw_rad)
        out.set("u", self.speed_m_s)
        if inp.state_time_s > 1e9:
            out.status = mvp_gnc.BehaviorStatus.done


def _register() -> None:
    if "heading" not in mvp_gnc.behavior_types():
        mvp_gnc.register_behavior(
            "heading",
            lambda name, p: Heading(name, p.number("yaw_rad", "heading, rad"),
                                    p.number("speed_m_s", "surge speed, m/s")),
            "a Python test behavior")


MISSION = f"""
name: python_plugin
vehicle: {ALPHA}
behaviors:
  east: {{type: heading, yaw_rad: 1.5707963267948966, speed_m_s: 0.8}}
  deep: {{type: depth, depth_m: 3.0}}
states:
  go:
    mode: flight
    hold: {{pitch: 0.0}}
    behaviors: {{east: 5, deep: 6}}
    transitions: [stop]
  stop:
    mode: flight
    hold: {{u: 0.0, pitch: 0.0}}
    behaviors: {{deep: 6}}
initial: go
simulation: {{duration_s: 40, physics_rate_Hz: 200, initial_state: {{z: 1.0}}}}
"""


def test_python_behavior_drives_the_vehicle_and_survives_its_python_reference() -> None:
    _register()
    mission = mvp_gnc.load_mission_from_string(MISSION, "plugin.yaml", str(EXAMPLES))
    vehicle = mission.vehicle()
    helm = mission.build_helm(vehicle)
    beh = helm.behavior("east")
    assert isinstance(beh, Heading) and beh.type == "heading" and beh.dofs == ["yaw", "u"]
    ref = weakref.ref(beh)
    del beh
    gc.collect()
    assert ref() is not None  # the helm owns it
    res = missions.run_mission(mission, duration_s=40.0)
    # The mission's helm is a new one; run with this one explicitly too: the vehicle heads east.
    loop = mvp_gnc.SimulatedLoop(vehicle, 20.0, 200.0)
    loop.reset(np.r_[0, 0, 1.0, np.zeros(9)])
    loop.set_helm(helm)
    raw = loop.run(40.0, [])
    del helm
    gc.collect()
    assert ref() is not None  # the loop still owns the helm, which owns the behavior
    assert ref().calls == 800
    x = raw["state"][-1]
    assert abs(math.remainder(x[5] - math.pi / 2, 2 * math.pi)) < 0.05   # heading east
    # surge toward 0.8 m/s (ALPHA's surge loop is slow to settle after the turn: 0.63 at 40 s)
    assert 0.55 < x[6] < 0.85 and np.all(raw["setpoint"][:, 6] == 0.8)
    assert raw["setpoint"][-1, 2] == 3.0 and x[2] == pytest.approx(3.0, abs=0.15)  # depth: `deep`
    assert x[1] > 15.0 and abs(x[0]) < 3.0                                # it went east
    log = res.log.to_dataframe()
    assert set(log["owner.yaw"]) == {"east"} and set(log["owner.pitch"]) == {"hold"}
    assert set(log["helm.state"]) == {"go"}
    loop.set_helm(None)
    gc.collect()
    assert ref() is None  # released with the last owner


def test_python_exception_becomes_a_failed_status_with_its_text() -> None:
    class Broken(mvp_gnc.Behavior):
        def __init__(self):
            super().__init__("broken", "b", ["u"])

        def request(self, inp, out):
            raise RuntimeError("sonar on fire")

    mvp_gnc.register_behavior("broken", lambda name, p: Broken(), replace=True)
    text = f"""
name: broken
vehicle: {ALPHA}
behaviors: {{b: {{type: broken}}}}
states: {{s: {{mode: flight, behaviors: {{b: 1}}}}}}
initial: s
"""
    mission = mvp_gnc.load_mission_from_string(text, "broken.yaml", str(EXAMPLES))
    helm = mission.build_helm(mission.vehicle())
    out = helm.step(np.r_[0, 0, 2.0, np.zeros(9)], 0.0, 0.05)
    status, reason = helm.behavior_status("b")
    assert status == mvp_gnc.BehaviorStatus.failed
    assert "sonar on fire" in reason
    assert out["owners"]["u"] == "last"  # its (absent) proposal is not used


def test_registry_is_strict_about_plugin_parameters() -> None:
    _register()
    bad = MISSION.replace("speed_m_s: 0.8", "speed: 0.8")
    mission = mvp_gnc.load_mission_from_string(bad, "plugin.yaml", str(EXAMPLES))
    with pytest.raises(mvp_gnc.ConfigError) as err:
        mission.build_helm(mission.vehicle())
    text = str(err.value)
    assert "behaviors.east.speed_m_s = (missing): required" in text
    assert "behaviors.east.speed = 0.8: unknown parameter" in text


def test_operator_transitions_owners_and_teleoperation() -> None:
    text = f"""
name: teleop
vehicle: {ALPHA}
behaviors:
  joy: {{type: teleoperation, dofs: [u, q, r], limits: [1.0, 0.3, 0.3], deadman_timeout_s: 0.5}}
states:
  manual: {{mode: teleop, behaviors: {{joy: 1}}, transitions: [auto]}}
  auto: {{mode: flight, hold: {{pitch: 0.0}}}}
initial: manual
"""
    mission = mvp_gnc.load_mission_from_string(text, "teleop.yaml", str(EXAMPLES))
    vehicle = mission.vehicle()
    helm = mission.build_helm(vehicle)
    joy = helm.behavior("joy")
    assert isinstance(joy, mvp_gnc.TeleoperationBehavior)
    state = np.r_[0, 0, 2.0, 0, 0, 0.4, np.zeros(6)]
    helm.start(state, 0.0)
    assert joy.command({"surge": 5.0, "r": -0.1}, 0.0)
    out = helm.step(state, 0.1, 0.05)
    assert out["setpoint"] == {"u": 1.0, "q": 0.0, "r": -0.1}
    assert out["owners"] == {"u": "joy", "q": "joy", "r": "joy"}
    out = helm.step(state, 0.7, 0.05)  # dead-man: stop
    assert out["setpoint"]["u"] == 0.0
    assert helm.request_transition("nowhere")[0] is False
    ok, reason = helm.request_transition("auto")
    assert ok and reason == ""
    entered = []
    helm.set_entry_hook("auto", lambda a, b, cause: entered.append((a, b, cause)))
    out = helm.step(state, 0.75, 0.05)
    assert out["state"] == "auto" and entered == [("manual", "auto", "operator")]
    # flight: z u pitch yaw; z and yaw were never set → the measured state at start, u the last (0).
    assert out["setpoint"] == {"z": 2.0, "u": 0.0, "pitch": 0.0, "yaw": 0.4}
    assert out["owners"] == {"z": "last", "u": "last", "pitch": "hold", "yaw": "last"}
    refused, why = helm.request_transition("manual")
    assert not refused and "not an allowed transition from auto" in why
    assert [h[3] for h in helm.history] == ["start", "operator"]
