"""The seeded studies (nav-drift, nav-consistency) and the control figures run on the campaign
engine (mvp_gnc.campaign.map_runs) and give, through its process pool, exactly the numbers their
own per-study loops gave: tests/data/golden/studies_small.json, written by
scripts/make_study_golden.py before the move (see its docstring)."""

from __future__ import annotations

import json
import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

from conftest import REPO  # noqa: E402

from mvp_gnc import campaign  # noqa: E402

GOLDEN = json.loads((REPO / "tests" / "data" / "golden" / "studies_small.json").read_text())


@pytest.fixture(scope="module")
def golden_script():
    import importlib.util
    import sys

    spec = importlib.util.spec_from_file_location("make_study_golden", REPO / "scripts" / "make_study_golden.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["make_study_golden"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_map_runs_keeps_the_items_order_in_process_and_in_a_pool():
    assert campaign.map_runs(abs, [-3, 2, -1]) == [3, 2, 1]
    assert campaign.map_runs(abs, [-3, 2, -1, -7], workers=2) == [3, 2, 1, 7]
    with pytest.raises(ValueError, match="workers = 0: expected >= 1"):
        campaign.map_runs(abs, [1], workers=0)


def test_nav_drift_on_the_pool_equals_its_old_loop(golden_script):
    assert golden_script.nav_drift_case(workers=2) == GOLDEN["nav_drift"]


def test_nav_consistency_on_the_pool_equals_its_old_loop(golden_script):
    assert golden_script.nav_consistency_case(workers=2) == GOLDEN["nav_consistency"]


def test_control_figures_on_the_pool_equal_their_old_loop(golden_script, monkeypatch):
    monkeypatch.setenv("MVP_GNC_REPO", str(REPO))  # the study flies this checkout's example vehicles
    cf = golden_script.control_figures_module()
    assert golden_script.control_case(cf, workers=2) == GOLDEN["control"]
