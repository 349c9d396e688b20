"""The notebooks run as a reader runs them: from any working directory, figures inline, and they are
stored with their outputs (small images) so that GitHub shows them. The thrust-fit notebook is run
by tests/python/test_calibration.py."""

from __future__ import annotations

import base64

import pytest

from conftest import REPO, SHARED_DATA, notebook_images, run_notebook

pytest.importorskip("nbclient")
nbformat = pytest.importorskip("nbformat")

NOTEBOOKS = {  # notebook: needs the shared data folder
    "step_response.ipynb": False,
    "mission.ipynb": False,
    "navigation_drift.ipynb": False,
    "navigation_dtu_fixes.ipynb": True,
    "identify_tartan.ipynb": True,
    "tune_from_log.ipynb": False,
}


def test_every_notebook_is_covered() -> None:
    found = {p.name for p in (REPO / "notebooks").glob("*.ipynb")}
    assert found == set(NOTEBOOKS) | {"fit_t200_thrust_curve.ipynb"}


@pytest.mark.parametrize("name", sorted(NOTEBOOKS))
def test_stored_with_small_figures(name: str) -> None:
    nb = nbformat.read(REPO / "notebooks" / name, as_version=4)
    images = notebook_images(nb)
    assert images, f"{name}: store it executed, with its figures"
    for img in images:
        assert len(base64.b64decode(img)) < 150_000, f"{name}: keep the stored images small"
    text = nbformat.writes(nb)
    assert "matplotlib.use(" not in text  # figures inline


@pytest.mark.parametrize("name", sorted(NOTEBOOKS))
def test_runs_from_another_directory_with_inline_figures(name: str, tmp_path) -> None:
    if NOTEBOOKS[name] and not SHARED_DATA.is_dir():
        pytest.skip(f"shared data folder {SHARED_DATA} is absent (set MVP_SHARED_DATA_DIR)")
    nb = run_notebook(REPO / "notebooks" / name, cwd=tmp_path)
    stored = nbformat.read(REPO / "notebooks" / name, as_version=4)
    assert len(notebook_images(nb)) == len(notebook_images(stored)) > 0
