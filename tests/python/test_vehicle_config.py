"""The vehicle loader seen from Python: every malformed file gives a ConfigError naming the field."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest
import yaml

import mvp_gnc

from conftest import EXAMPLES

ALPHA = EXAMPLES / "alpha" / "vehicle.yaml"


def alpha_doc() -> dict[str, Any]:
    return yaml.safe_load(ALPHA.read_text())


def load_doc(doc: dict[str, Any]) -> mvp_gnc.Vehicle:
    return mvp_gnc.load_vehicle_string(yaml.safe_dump(doc, sort_keys=False))


def setter(path: str, value: Any) -> Callable[[dict[str, Any]], None]:
    """A mutation that sets doc[path] (dotted, with [i] indices) to value."""
    def mutate(doc: dict[str, Any]) -> None:
        keys: list[Any] = []
        for part in path.split("."):
            if "[" in part:
                name, idx = part[:-1].split("[")
                keys += [name, int(idx)]
            else:
                keys.append(part)
        node: Any = doc
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = value
    return mutate


def deleter(path: str) -> Callable[[dict[str, Any]], None]:
    def mutate(doc: dict[str, Any]) -> None:
        *parents, last = path.split(".")
        node: Any = doc
        for part in parents:
            if "[" in part:
                name, idx = part[:-1].split("[")
                node = node[name][int(idx)]
            else:
                node = node[part]
        del node[last]
    return mutate


# (mutation, the message line that must appear)
MUTATIONS: list[tuple[str, Callable[[dict[str, Any]], None], str]] = [
    ("negative mass", setter("body.mass_kg", -1), "body.mass_kg = -1: must be > 0"),
    ("mass as text", setter("body.mass_kg", "heavy"), "body.mass_kg = heavy: expected a number"),
    ("missing mass", deleter("body.mass_kg"), "body.mass_kg = (missing): required"),
    ("unknown top key", setter("colour", "yellow"), "colour = yellow: unknown key"),
    ("typo in body key", setter("body.masss_kg", 3), "body.masss_kg = 3: unknown key"),
    ("both volume and buoyancy", setter("body.buoyancy_N", 300), "body.volume_m3 = given with buoyancy_N"),
    ("inertia wrong length", setter("body.inertia_kg_m2", [1, 2]), "body.inertia_kg_m2 = [1, 2]: expected a list of 3"),
    ("non-physical inertia", setter("body.inertia_kg_m2", [0.1, 0.1, 5.0]), "violates the triangle inequality"),
    ("asymmetric inertia", setter("body.inertia_kg_m2", [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]), "body.inertia_kg_m2 = [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]: must be symmetric"),
    ("unknown hull shape", setter("body.hull.shape", "sphere"), "body.hull.shape = sphere: expected cylinder or box"),
    ("negative damping", setter("hydrodynamics.linear_damping", [-1, 0, 0, 0, 0, 0]), "hydrodynamics.linear_damping = [-1, 0, 0, 0, 0, 0]: diagonal entries must be >= 0"),
    ("damping 5 entries", setter("hydrodynamics.quadratic_damping", [1, 2, 3, 4, 5]), "hydrodynamics.quadratic_damping = [1, 2, 3, 4, 5]: expected a list of 6"),
    ("no thrusters", setter("thrusters", []), "thrusters = []: expected a non-empty list"),
    ("limits inverted", setter("thrusters[0].limits_N", {"min": 10, "max": -10}), "thrusters[0].limits_N.max = -10: must be > thrusters[0].limits_N.min (10)"),
    ("missing limit", deleter("thrusters[1].limits_N.max"), "thrusters[1].limits_N.max = (missing): required"),
    ("unknown thruster kind", setter("thrusters[1].kind", "azimuth"), "thrusters[1].kind = azimuth: expected fixed or articulated"),
    ("duplicate thruster", setter("thrusters[1].name", "surge"), "thrusters[1].name = surge: duplicate thruster name"),
    ("unknown frame", setter("thrusters[0].pose.frame", "base_footprint"), "thrusters[0].pose.frame = base_footprint: unknown frame (defined: body, base_link)"),
    ("rpy and quaternion", setter("thrusters[0].pose.quaternion_wxyz", [1, 0, 0, 0]), "thrusters[0].pose.quaternion_wxyz = [1, 0, 0, 0]: give either rpy_rad or quaternion_wxyz"),
    ("non-unit quaternion", lambda d: (d["thrusters"][0]["pose"].pop("rpy_rad"), d["thrusters"][0]["pose"].__setitem__("quaternion_wxyz", [2, 0, 0, 0])), "must be a unit quaternion (norm 2)"),
    ("missing orientation", deleter("thrusters[0].pose.rpy_rad"), "thrusters[0].pose.rpy_rad = (missing): required: an orientation"),
    ("falling thrust curve", setter("thrusters[0].thrust_curve.coefficients", [0, -10, 0]), "thrusters[0].thrust_curve.coefficients = [0, -10, 0]: force must increase"),
    ("curve coefficient text", setter("thrusters[0].thrust_curve.coefficients", [0, "x"]), "thrusters[0].thrust_curve.coefficients = [0, x]: expected a non-empty list of numbers"),
    ("dead band outside range", setter("thrusters[0].thrust_curve.dead_band", [0.1, 0.2]), "thrusters[0].thrust_curve.dead_band = [0.1, 0.2]: must be [min, max]"),
    ("articulation on fixed", setter("thrusters[0].articulation", {"axis": [0, 0, 1]}), "thrusters[0].articulation = {axis: [0, 0, 1]}: only for kind: articulated"),
    ("negative slew", setter("thrusters[0].slew_N_per_s", -5), "thrusters[0].slew_N_per_s = -5: must be > 0"),
    ("unknown sensor type", setter("sensors[0].type", "sonar"), "sensors[0].type = sonar: expected imu, dvl, depth, gps, ahrs, usbl, camera or magnetometer"),
    ("sensor rate zero", setter("sensors[0].rate_Hz", 0), "sensors[0].rate_Hz = 0: must be > 0"),
    ("unknown sensor spec", setter("sensors[0].specs", {"wobble": 1}), "sensors[0].specs.wobble = 1: unknown key"),
    ("unknown DOF in mode", setter("control_modes.flight.altitude", {"p": 1}), "control_modes.flight.altitude = {p: 1}: unknown key"),
    ("alias duplicates DOF", setter("control_modes.flight.depth", {"p": 1}), "DOF z given twice"),
    ("negative gain", setter("control_modes.flight.z.p", -10), "control_modes.flight.z.p = -10: must be finite and >= 0"),
    ("gain as list", setter("control_modes.flight.u.i", [1, 2]), "control_modes.flight.u.i = [1, 2]: expected a number"),
    ("zero integral limit", setter("control_modes.flight.u.integral_limit", 0), "control_modes.flight.u.integral_limit = 0: must be > 0"),
    ("frame with both poses", setter("frames.base_link.frame_in_body", {"position_m": [0, 0, 0], "rpy_rad": [0, 0, 0]}), "frames.base_link.body_in_frame = given with frame_in_body"),
    ("name with space", setter("name", "my auv"), "name = my auv: letters, digits, _ and - only"),
    ("missing pose", deleter("thrusters[0].pose"), "thrusters[0].pose = (missing): required: {position_m, rpy_rad | quaternion_wxyz; optional frame}"),
]


@pytest.mark.parametrize("label,mutate,expected", MUTATIONS, ids=[m[0] for m in MUTATIONS])
def test_malformed_vehicle_names_the_field(label: str, mutate: Callable, expected: str) -> None:
    doc = alpha_doc()
    mutate(doc)
    with pytest.raises(mvp_gnc.ConfigError) as info:
        load_doc(doc)
    message = str(info.value)
    assert expected in message, f"{label}: {message}"
    assert isinstance(info.value, ValueError)
    assert all(" = " in str(issue) and ": " in str(issue) for issue in info.value.issues)


def test_at_least_twenty_distinct_malformations() -> None:
    assert len({m[2] for m in MUTATIONS}) >= 20


def test_all_errors_reported_at_once() -> None:
    independent = [MUTATIONS[i] for i in (0, 3, 5, 9, 13, 16, 26, 31)]  # touch different fields
    doc = alpha_doc()
    for _, mutate, _ in independent:
        mutate(doc)
    with pytest.raises(mvp_gnc.ConfigError) as info:
        load_doc(doc)
    found = [str(i) for i in info.value.issues]
    for _, _, expected in independent:
        assert any(expected in line for line in found), expected
    assert len(found) == len(independent), found


@pytest.mark.parametrize("text,expected", [
    ("", " = null: expected a mapping"),
    ("- just\n- a list\n", "expected a mapping"),
    ("name: [unclosed\n", "not valid YAML"),
])
def test_not_a_vehicle_document(text: str, expected: str) -> None:
    with pytest.raises(mvp_gnc.ConfigError, match=expected.replace("[", r"\[")):
        mvp_gnc.load_vehicle_string(text)


def test_missing_file_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(mvp_gnc.ConfigError, match="cannot be opened"):
        mvp_gnc.load_vehicle(tmp_path / "nope.yaml")


def test_alpha_warnings_name_the_unreachable_limit() -> None:
    vehicle = mvp_gnc.load_vehicle(ALPHA)
    assert [w.path for w in vehicle.warnings] == ["thrusters[2].limits_N.min", "thrusters[3].limits_N.min"]
    heave = vehicle.thruster("heave_bow")
    assert heave.limits_N.min == -40.0
    assert heave.effective_limits_N.min == pytest.approx(-36.405, abs=1e-3)


def _body_reach(vehicle: mvp_gnc.Vehicle, axis: int) -> float:
    """What the (fixed) thrusters together give along a body axis, the larger direction, N."""
    up = down = 0.0
    for t in vehicle.thrusters:
        lo, hi = (t.direction[axis] * f for f in (t.effective_limits_N.min, t.effective_limits_N.max))
        up += max(lo, hi, 0.0)
        down += max(-lo, -hi, 0.0)
    return max(up, down)


def _integral_warnings(vehicle: mvp_gnc.Vehicle) -> list:
    return [w for w in vehicle.warnings if w.path.endswith(".integral_limit")]


def test_integral_limit_below_what_body_outputs_add_warns() -> None:
    """A world x/y integral must cancel what the mode's u/v outputs add as the heading turns (and a
    z integral what w adds): a limit below that warns with the figure."""
    doc = alpha_doc()
    doc["control_modes"]["station"] = {"x": {"p": 1.0, "i": 0.1, "integral_limit": 10.0},
                                       "y": {"p": 1.0, "i": 0.1, "integral_limit": 500.0},
                                       "u": {"p": 10.0}, "v": {"p": 10.0}}
    vehicle = load_doc(doc)
    assert all(t.kind == mvp_gnc.ThrusterKind.fixed for t in vehicle.thrusters)
    need = math.hypot(_body_reach(vehicle, 0), _body_reach(vehicle, 1))
    assert 50.0 < need < 100.0  # ALPHA: the surge thruster and the sway thruster
    [w] = _integral_warnings(vehicle)  # y's 500 N covers it
    assert (w.path, w.value) == ("control_modes.station.x.integral_limit", "10")
    import re
    figure = float(re.match(r"at least the ([0-9.]+) N that the mode's u and v outputs", w.expected)[1])
    assert figure == pytest.approx(need, rel=1e-5)
    assert "steady offset remains while the allocator reports ok" in w.expected
    # The outputs' own limits bound what they add: then 10 N covers it.
    doc["control_modes"]["station"]["u"]["output_limit"] = 6.0
    doc["control_modes"]["station"]["v"]["output_limit"] = 8.0
    assert _integral_warnings(load_doc(doc)) == []
    doc["control_modes"]["station"]["v"]["output_limit"] = 9.0  # hypot(6, 9) = 10.8 N > 10 N
    [w] = _integral_warnings(load_doc(doc))
    figure = float(re.match(r"at least the ([0-9.]+) N", w.expected)[1])
    assert figure == pytest.approx(math.hypot(6.0, 9.0), rel=1e-9)
    # No integral (i = 0): nothing to cover with.
    doc["control_modes"]["station"]["x"]["i"] = 0.0
    assert _integral_warnings(load_doc(doc)) == []
    # z beside w, level: w's output adds to z directly.
    doc["control_modes"]["hover"] = {"z": {"p": 1.0, "i": 0.1, "integral_limit": 20.0},
                                     "w": {"p": 5.0}}
    [w] = _integral_warnings(load_doc(doc))
    assert w.path == "control_modes.hover.z.integral_limit"
    figure = float(re.match(r"at least the ([0-9.]+) N that the mode's w output", w.expected)[1])
    assert figure == pytest.approx(_body_reach(vehicle, 2), rel=1e-5) and figure > 20.0


@pytest.mark.parametrize("name", ["alpha", "articulated_auv", "bluerov2_heavy"])
def test_shipped_modes_need_no_integral_limit_warning(name: str) -> None:
    assert _integral_warnings(mvp_gnc.load_vehicle(EXAMPLES / name / "vehicle.yaml")) == []


def test_buoyancy_far_from_neutral_warns() -> None:
    doc = alpha_doc()
    doc["body"]["volume_m3"] *= 1.3
    vehicle = load_doc(doc)
    assert any(w.path == "body.volume_m3" and "away from neutral" in w.expected for w in vehicle.warnings)


@pytest.mark.parametrize("name", ["alpha", "articulated_auv", "bluerov2_heavy"])
def test_round_trip_gives_the_same_vehicle(name: str, tmp_path: Path) -> None:
    vehicle = mvp_gnc.load_vehicle(EXAMPLES / name / "vehicle.yaml")
    out = tmp_path / "saved.yaml"
    mvp_gnc.save_vehicle(vehicle, out)
    again = mvp_gnc.load_vehicle(out)
    assert again == vehicle
    assert again.to_yaml() == vehicle.to_yaml()
    for a, b in zip(vehicle.thrusters, again.thrusters):
        np.testing.assert_array_equal(a.pose.position_m, b.pose.position_m)
        np.testing.assert_array_equal(a.pose.quaternion_wxyz, b.pose.quaternion_wxyz)


def test_alpha_thrusters_in_frd_about_the_cg() -> None:
    vehicle = mvp_gnc.load_vehicle(ALPHA)
    directions = {t.name: np.round(t.direction, 12) for t in vehicle.thrusters}
    np.testing.assert_allclose(directions["surge"], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(directions["heave_bow"], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(directions["heave_stern"], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(directions["sway_bow"], [0, -1, 0], atol=1e-12)
    np.testing.assert_allclose(vehicle.thruster("surge").pose.position_m, [-0.654, 0, 0], atol=1e-12)


def test_alpha_control_modes_load_as_written() -> None:
    vehicle = mvp_gnc.load_vehicle(ALPHA)
    flight = vehicle.mode("flight")
    assert flight.dofs == ["z", "pitch", "yaw", "u"]
    pitch = flight.gains["pitch"]  # MVP's; z, u and yaw are retuned (see the file's comment)
    assert (pitch.p, pitch.i, pitch.d, pitch.integral_limit) == (10, 0, 10, 20)
    hold3 = vehicle.mode("hold3")  # retuned (MVP's are in the file's comment and the C++ tests)
    assert hold3.dofs == ["x", "y", "z", "pitch", "yaw"]
    z, y = hold3.gains["z"], hold3.gains["y"]
    assert (z.p, z.i, z.d, z.integral_limit) == (20, 0.02, 35, 20) and math.isinf(z.output_limit)
    assert (y.p, y.i, y.d, y.output_limit) == (0.2, 0, 2, 1)
    teleop = vehicle.mode("teleop")
    assert teleop.dofs == ["u", "q", "r"]
    q = teleop.gains["q"]
    assert (q.p, q.i, q.d, q.integral_limit) == (10, 5, 1, 20)
    with pytest.raises(ValueError, match="mode = cruise: unknown control mode"):
        vehicle.mode("cruise")


def test_bluerov2_hydrodynamics_from_the_data_file(shared_data: Path) -> None:
    vehicle = mvp_gnc.load_vehicle(EXAMPLES / "bluerov2_heavy" / "vehicle.yaml")
    rows = {}
    for line in (shared_data / "hydro" / "bluerov2_heavy_vonbenzon2022.csv").read_text().splitlines():
        if line and not line.startswith("#") and not line.startswith("parameter"):
            parts = line.split(",")
            try:
                rows[parts[0]] = float(parts[1])
            except ValueError:
                pass
    assert vehicle.body.mass_kg == pytest.approx(rows["m"])
    assert len(vehicle.thrusters) == 8
