"""Bad argument types never crash the bindings: every bound function and method, called with text,
bytes, complex numbers, dicts, objects, None, ragged or object arrays where an array or a number
belongs, raises TypeError or ValueError (a ConfigError is one) naming the argument; none segfaults
and none leaks pybind11's `Unable to cast ... to C++ type` RuntimeError. The sweep runs in a
subprocess (tests/hostile/sweep_bindings.py) so that a crash names its call."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mvp_gnc

REPO = Path(__file__).resolve().parents[2]
VEHICLE = REPO / "examples" / "alpha" / "vehicle.yaml"


@pytest.mark.parametrize("bad", ["x", 1j, {}, b"x", object(), None, [[1.0], [1.0, 2.0]],
                                 np.array([1j]), np.array(["a"]), 10**400])
@pytest.mark.parametrize("method", ["force", "slope"])
def test_thrust_curve_bad_commands_raise_naming_the_argument(bad, method) -> None:
    curve = mvp_gnc.ThrustCurve([0.0, 30.0])
    with pytest.raises((TypeError, ValueError)) as err:
        getattr(curve, method)(bad)
    assert "command" in str(err.value)


def test_thrust_curve_good_commands_still_map() -> None:
    curve = mvp_gnc.ThrustCurve([0.0, 30.0])
    assert curve.force(0.5) == pytest.approx(15.0)
    assert curve.force(True) == pytest.approx(30.0)
    np.testing.assert_allclose(curve.force([[0.5, -0.5]]), [[15.0, -15.0]])
    np.testing.assert_allclose(curve.slope(np.float32(0.1)), 30.0)


@pytest.mark.skipif(not mvp_gnc.HAVE_CALIBRATION, reason="built without Ceres")
def test_thrust_fit_bad_commands_raise() -> None:
    u = np.linspace(-1, 1, 41)
    fit = mvp_gnc._core.calibration.fit_thrust_curve(u, 30 * u * np.abs(u))
    for bad in ("x", 1j, {}, b"x", object()):
        with pytest.raises((TypeError, ValueError), match="command"):
            fit.force(bad)


def test_sweep_of_every_binding_with_bad_types() -> None:
    proc = subprocess.run([sys.executable, str(REPO / "tests/hostile/sweep_bindings.py"), str(VEHICLE)],
                          capture_output=True, text=True, timeout=300)
    lines = [json.loads(s) for s in proc.stdout.splitlines() if s.startswith("{")]
    results = [r for r in lines if "call" in r]
    if proc.returncode != 0:
        started = [r["start"] for r in lines if "start" in r]
        pytest.fail(f"crash (exit {proc.returncode}) in {started[-1] if started else '?'}:\n"
                    f"{proc.stderr[-2000:]}")
    assert len(results) > 1500  # the sweep reached the whole API
    # ... through _core's submodules: the module-level functions of each are called
    reached = {r["call"].split("#")[0].rsplit(".", 1)[0] for r in results
               if r["call"].startswith("mvp_gnc._core.")}
    assert {"mvp_gnc._core.core", "mvp_gnc._core.config", "mvp_gnc._core.simulation",
            "mvp_gnc._core.guidance"} <= reached, sorted(reached)
    made = [r for r in results if r["call"].startswith("make ")]
    assert made == [], made
    bad = [r for r in results if r["outcome"] not in ("ok", "TypeError", "ValueError", "ConfigError",
                                                       "IndexError", "KeyError")
           or "Unable to cast" in r["message"] or "C++ type '?'" in r["message"]]
    assert bad == [], "\n".join(f"{r['call']}: {r['outcome']}: {r['message'][:160]}" for r in bad[:40]) \
        + f"\n({len(bad)} calls)"
