"""Calls every bound function and method of mvp_gnc._core (and its submodules) with arguments of the
wrong type, one JSON line per call:

    python tests/hostile/sweep_bindings.py VEHICLE_YAML

{"start": call} is printed (flushed) before each call, so that a crash names it. Each result:
{"call", "outcome": "ok" | exception type name, "message"}.
"""

from __future__ import annotations

import inspect
import json
import re
import sys
import types

import numpy as np

import mvp_gnc
from mvp_gnc import _core

# Values a careless caller passes where an array or a number belongs.
BAD = {"str": "x", "complex": 1j, "dict": {}, "bytes": b"x", "object": object(), "none": None,
       "nested": [[1, "a"]], "ragged": [[1.0], [1.0, 2.0]], "huge_int": 10**400,
       "complex_array": np.array([1j]), "object_array": np.array([object()])}
# Methods that would block, draw or change process-wide state rather than check their arguments.
SKIP = {"register_behavior", "set_helm", "__init__", "__setstate__", "__getstate__", "__reduce__",
        "__reduce_ex__", "__init_subclass__", "__new__", "__subclasshook__", "__class_getitem__",
        "__delattr__", "__setattr__", "__getattribute__", "__dir__", "__format__", "__sizeof__",
        "__eq__", "__ne__", "__hash__", "__repr__", "__str__", "__lt__", "__le__", "__gt__",
        "__ge__", "__int__", "__index__", "__bool__", "__copy__", "__deepcopy__"}


def arity(fn) -> int:
    """Number of arguments (self excluded) of the first pybind11 overload."""
    doc = (getattr(fn, "__doc__", None) or "").strip().splitlines()
    line = next((d for d in doc if "(" in d), "")
    m = re.match(r"^\s*(?:\d+\.\s*)?\w+\((.*)\)\s*->", line)
    if not m:
        return 1
    inner = m.group(1)
    depth, parts, cur = 0, [], ""
    for ch in inner:
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        parts.append(cur)
    parts = [p for p in parts if not p.strip().startswith("self") and not p.strip().startswith("*")]
    return len(parts)


def instances(vehicle_path: str) -> dict[str, object]:
    v = _core.config.load_vehicle(vehicle_path)
    out: dict[str, object] = {"Vehicle": v}
    factories = {
        "ThrustCurve": lambda: _core.actuators.ThrustCurve([0.0, 30.0]),
        "Allocator": lambda: _core.allocation.Allocator(v),
        "Controller": lambda: _core.control.Controller(v),
        "Pid": lambda: _core.control.Pid(p=1.0),
        "Simulator": lambda: _core.simulation.Simulator(v),
        "DenseQpSolver": lambda: _core.allocation.DenseQpSolver(4, 4),
        "SimulatedLoop": lambda: _core.runtime.SimulatedLoop(v),
        "ConstantVelocityFilter": lambda: _core.navigation.ConstantVelocityFilter(),
        "ImuModel": lambda: _core.simulation.ImuModel(_core.simulation.ImuSettings.preset("mems")),
        "DvlModel": lambda: _core.simulation.DvlModel(_core.simulation.DvlSettings.preset("a50")),
        "DepthModel": lambda: _core.simulation.DepthModel(_core.simulation.DepthSettings()),
        "AhrsModel": lambda: _core.simulation.AhrsModel(_core.simulation.AhrsSettings.preset("mems")),
        "BehaviorInput": lambda: _core.guidance.BehaviorInput(),
    }
    nav = getattr(_core, "navigation", None)
    if nav is not None and hasattr(nav, "Ekf"):
        factories["Ekf"] = lambda: nav.Ekf(nav.EkfSettings())
        factories["EkfSettings"] = lambda: nav.EkfSettings()
    cal = getattr(_core, "calibration", None)
    if cal is not None and hasattr(cal, "fit_thrust_curve"):
        u = np.linspace(-1, 1, 41)
        factories["ThrustFit"] = lambda: cal.fit_thrust_curve(u, 30 * u * np.abs(u))
    for name, make in factories.items():
        try:
            out[name] = make()
        except Exception as err:  # noqa: BLE001 - an instance the sweep cannot make is reported
            print(json.dumps({"call": f"make {name}", "outcome": type(err).__name__,
                              "message": str(err)[:300]}), flush=True)
    return out


def call(label: str, fn, args) -> None:
    print(json.dumps({"start": label}), flush=True)
    try:
        fn(*args)
        outcome, message = "ok", ""
    except Exception as err:  # noqa: BLE001 - the outcome is what the sweep records
        outcome, message = type(err).__name__, str(err)[:300]
    print(json.dumps({"call": label, "outcome": outcome, "message": message}), flush=True)


def callables(owner) -> list[tuple[str, object]]:
    out = []
    for name in sorted(dir(owner)):
        if name in SKIP or (name.startswith("__") and name not in ("__call__", "__getitem__")):
            continue
        try:
            attr = getattr(owner, name)
        except Exception:  # noqa: BLE001 - a property that raises is no callable
            continue
        if callable(attr) and not inspect.isclass(attr):
            out.append((name, attr))
    return out


def modules(mod: types.ModuleType) -> list[types.ModuleType]:
    """mod and, recursively, its submodules (mvp_gnc._core.config, ...), in name order."""
    out = [mod]
    for name in sorted(dir(mod)):
        sub = getattr(mod, name)
        if isinstance(sub, types.ModuleType) and sub.__name__.startswith(mod.__name__ + "."):
            out += modules(sub)
    return out


def main() -> None:
    for mod in modules(_core):
        for name, fn in callables(mod):
            n = max(1, arity(fn))
            for bad_name, bad in BAD.items():
                for i in range(n):
                    args = [bad] * n if i == 0 else [bad if k == i else 1.0 for k in range(n)]
                    call(f"{mod.__name__}.{name}#{i}({bad_name})", fn, args)
    for cls_name, obj in instances(sys.argv[1]).items():
        for name, fn in callables(obj):
            n = arity(fn)
            if n == 0:
                continue
            for bad_name, bad in BAD.items():
                for i in range(n):
                    args = [bad] * n if i == 0 else [bad if k == i else 1.0 for k in range(n)]
                    call(f"{cls_name}.{name}#{i}({bad_name})", fn, args)


if __name__ == "__main__":
    main()
