"""The public Python API explains itself: numpydoc Parameters / Returns sections on every public
function and on the main classes' constructors and methods (the short ``help(mvp_gnc)`` is checked
in test_outputs.py)."""

from __future__ import annotations

import inspect
import re


import mvp_gnc
import mvp_gnc.missions
import mvp_gnc.navigation
import mvp_gnc.sim

MAIN_CLASSES = [mvp_gnc.Allocator, mvp_gnc.Controller, mvp_gnc.Pid, mvp_gnc.Helm,
                mvp_gnc.Simulator, mvp_gnc.ThrustCurve, mvp_gnc.ConstantVelocityFilter,
                mvp_gnc.SimulatedLoop, mvp_gnc.Vehicle, mvp_gnc.navigation.Ekf]
PYTHON_FUNCTIONS = [mvp_gnc.sim.run, mvp_gnc.sim.step_response, mvp_gnc.sim.read_log,
                    mvp_gnc.sim.nav_error, mvp_gnc.missions.read_kml,
                    mvp_gnc.missions.kml_waypoints, mvp_gnc.missions.load_mission,
                    mvp_gnc.missions.run_mission, mvp_gnc.missions.survey_summary,
                    mvp_gnc.missions.schedule_mission, mvp_gnc.missions.write_mission]

_SIGNATURE = re.compile(r"^(?:\d+\. )?\w+\((.*)\) -> (.+)$")


def _needs(obj) -> tuple[bool, bool]:
    """(takes arguments besides self, returns something other than None), from the signature:
    inspect for Python functions, the signature lines pybind11 writes into the docstring else."""
    if inspect.isfunction(obj):
        sig = inspect.signature(obj)
        params = [p for p in sig.parameters.values() if p.name != "self"]
        return bool(params), sig.return_annotation not in (None, "None")
    takes = returns = False
    for line in (obj.__doc__ or "").splitlines():
        m = _SIGNATURE.match(line.strip())
        if not m or line.strip().startswith("__init__(*args"):
            continue
        params = re.sub(r"^self(: [^,]*)?(, )?", "", m[1]).strip()
        takes |= bool(params)
        returns |= m[2].strip() != "None"
    return takes, returns


def _public_callables():
    out = []
    for name in mvp_gnc.__all__:
        obj = getattr(mvp_gnc, name)
        if callable(obj) and not inspect.isclass(obj):
            out.append((f"mvp_gnc.{name}", obj))
    for cls in MAIN_CLASSES:
        for name, attr in vars(cls).items():
            if (name.startswith("_") and name != "__init__") or isinstance(attr, property):
                continue
            if callable(attr):
                out.append((f"{cls.__name__}.{name}", getattr(cls, name)))
    out += [(f"{f.__module__}.{f.__name__}", f) for f in PYTHON_FUNCTIONS]
    return out


def test_public_callables_have_numpydoc_sections() -> None:
    missing = []
    for label, obj in _public_callables():
        doc = inspect.getdoc(obj) or ""
        takes, returns = _needs(obj)
        if takes and "Parameters\n----------" not in doc:
            missing.append(f"{label}: Parameters")
        elif not takes and returns and "Returns\n-------" not in doc:
            missing.append(f"{label}: Returns")
    assert not missing, "\n".join(missing)


def test_the_check_sees_the_api() -> None:
    """The scan covers what a user calls first (a check that looked at nothing would pass)."""
    labels = {label for label, _ in _public_callables()}
    for name in ("mvp_gnc.load_vehicle", "Allocator.allocate", "Allocator.__init__",
                 "Controller.step", "Helm.step", "Ekf.predict", "mvp_gnc.run_mission",
                 "mvp_gnc.sim.run"):
        assert name in labels, name
    assert len(labels) > 100
    assert _needs(mvp_gnc.Allocator.allocate) == (True, True)
    assert _needs(mvp_gnc.Allocator.reset) == (False, False)

