"""Shared fixtures: repository paths, the shared data folder, fixed seeds, a headless backend."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
SHARED_DATA = Path(os.environ.get("MVP_SHARED_DATA_DIR", REPO.parent / "shared" / "data"))


@pytest.fixture(autouse=True)
def _seed() -> None:
    np.random.seed(12345)


@pytest.fixture
def examples() -> Path:
    return EXAMPLES


@pytest.fixture
def shared_data() -> Path:
    if not SHARED_DATA.is_dir():
        pytest.skip(f"shared data folder {SHARED_DATA} is absent (set MVP_SHARED_DATA_DIR)")
    return SHARED_DATA


def run_notebook(path: Path, cwd: Path, timeout_s: int = 600):
    """Executes a notebook as a reader would (figures inline: no MPLBACKEND), with ``cwd`` as its
    working directory (not notebooks/), and returns the executed notebook. The repository is found
    by the notebook itself; MVP_GNC_REPO is set only when the installed package lies outside it."""
    import nbclient
    import nbformat

    import mvp_gnc

    nb = nbformat.read(path, as_version=4)
    env_before = dict(os.environ)
    os.environ.pop("MPLBACKEND", None)
    os.environ.setdefault("MVP_SHARED_DATA_DIR", str(SHARED_DATA))
    if REPO not in Path(mvp_gnc.__file__).resolve().parents:
        os.environ["MVP_GNC_REPO"] = str(REPO)
    try:
        client = nbclient.NotebookClient(nb, timeout=timeout_s, kernel_name="python3",
                                         resources={"metadata": {"path": str(cwd)}})
        client.execute()
    finally:
        os.environ.clear()
        os.environ.update(env_before)
    return nb


def notebook_images(nb) -> list:
    """The PNG outputs of a notebook's code cells (base64 strings)."""
    return [out["data"]["image/png"] for c in nb.cells if c.cell_type == "code"
            for out in c.get("outputs", []) if "image/png" in out.get("data", {})]
