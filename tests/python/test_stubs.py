"""The committed type stubs of mvp_gnc._core match the compiled module (scripts/gen_stubs.py)."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import pytest

from conftest import REPO

sys.path.insert(0, str(REPO / "scripts"))


def test_stubs_are_up_to_date(tmp_path: Path) -> None:
    if importlib.util.find_spec("pybind11_stubgen") is None:
        pytest.fail("pybind11-stubgen is a pinned test requirement (requirements/test.txt)")
    import gen_stubs

    produced = gen_stubs.generate(tmp_path)
    committed = REPO / "bindings" / "python" / "mvp_gnc" / "_core"
    names = sorted(p.name for p in produced.iterdir())
    assert names == sorted(p.name for p in committed.iterdir()), "run: python scripts/gen_stubs.py"
    for name in names:
        assert (produced / name).read_text() == (committed / name).read_text(), (
            f"{name} is stale: run python scripts/gen_stubs.py")


def test_package_is_typed() -> None:
    import mvp_gnc

    assert (Path(mvp_gnc.__file__).parent / "py.typed").exists()


def test_array_parameters_are_numpy_typed() -> None:
    """Arrays the bindings take are numpy.typing.ArrayLike in the stubs, not typing.Any (and the
    list of such names in gen_stubs.py names only parameters that exist)."""
    import gen_stubs

    stubs = "\n".join(p.read_text() for p in
                      (REPO / "bindings" / "python" / "mvp_gnc" / "_core").glob("*.pyi"))
    for name in sorted(gen_stubs.ARRAY_PARAMETERS):
        assert re.search(rf"[(, ]{name}: numpy\.typing\.ArrayLike\b", stubs), name
        assert not re.search(rf"[(, ]{name}: typing\.Any\b", stubs), name
    assert "numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]" not in stubs
    assert "def allocate(self, tau_desired: numpy.typing.ArrayLike" in stubs


CORE_SUBMODULES = ("actuators", "allocation", "calibration", "config", "control", "core", "guidance",
                   "imaging", "navigation", "reference", "runtime", "simulation", "tuning")


def test_core_is_one_submodule_per_cpp_module() -> None:
    """_core's root holds only the version, the HAVE_* flags and one documented submodule per C++
    module; a class lives in (and pickles by) the submodule of its module, and the stubs reference
    a type of another module by that name, not as typing.Any."""
    import pickle
    import types

    import mvp_gnc
    from mvp_gnc import _core

    built = [n for n in CORE_SUBMODULES if n not in ("calibration", "tuning", "reference", "imaging")
             or getattr(_core, f"HAVE_{n.upper()}")]
    subs = sorted(n for n in dir(_core) if isinstance(getattr(_core, n), types.ModuleType))
    assert subs == built
    rest = sorted(n for n in dir(_core) if not n.startswith("__") and n not in subs)
    assert rest == ["HAVE_CALIBRATION", "HAVE_IMAGING", "HAVE_REFERENCE", "HAVE_TUNING"]
    for n in subs:
        assert len((getattr(_core, n).__doc__ or "").strip()) > 40, n
    assert mvp_gnc.Vehicle.__module__ == "mvp_gnc._core.config"
    assert mvp_gnc.Allocator.__module__ == "mvp_gnc._core.allocation"
    assert mvp_gnc.ConstantVelocityFilter.__module__ == "mvp_gnc._core.navigation"
    assert mvp_gnc.chi_square_quantile.__module__ == "mvp_gnc._core.core"
    err = pickle.loads(pickle.dumps(mvp_gnc.ConfigError("limits.min = x: a number")))
    assert type(err) is mvp_gnc.ConfigError and str(err) == "limits.min = x: a number"
    assert pickle.loads(pickle.dumps(mvp_gnc.Status.ok)) == mvp_gnc.Status.ok

    stub_dir = REPO / "bindings" / "python" / "mvp_gnc" / "_core"
    assert sorted(p.stem for p in stub_dir.glob("*.pyi")) == sorted(["__init__", *built])
    allocation = (stub_dir / "allocation.pyi").read_text()
    assert "import mvp_gnc._core.config\n" in allocation
    assert "def __init__(self, vehicle: mvp_gnc._core.config.Vehicle" in allocation
