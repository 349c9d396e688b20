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
