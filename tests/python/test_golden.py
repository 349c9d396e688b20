"""Runs are deterministic: both example surveys (`mvp-gnc sim`) and every step response of
docs/control_figures.md (`mvp-gnc step`) give the summary.json saved in tests/data/golden by
scripts/make_golden.py. Numbers agree to 1e-12 relative (integers, text and flags exactly); the
wall-clock keys (real-time factor) are left out. A moved or restructured loop must keep them."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from mvp_gnc import cli

REPO = Path(__file__).resolve().parents[2]
GOLDEN = REPO / "tests" / "data" / "golden"
WALL_CLOCK = {"real_time_factor"}
STEPS = json.loads((GOLDEN / "steps.json").read_text())


def differences(got: Any, want: Any, path: str = "") -> list[str]:
    """Where ``got`` differs from ``want`` (a JSON tree): one line per difference."""
    if isinstance(want, dict):
        if not isinstance(got, dict) or set(got) != set(want):
            return [f"{path}: keys {sorted(got) if isinstance(got, dict) else got} != {sorted(want)}"]
        out: list[str] = []
        for k in want:
            if k not in WALL_CLOCK:
                out += differences(got[k], want[k], f"{path}.{k}")
        return out
    if isinstance(want, list):
        if not isinstance(got, list) or len(got) != len(want):
            return [f"{path}: {got!r} != {want!r}"]
        return [d for i, (g, w) in enumerate(zip(got, want)) for d in differences(g, w, f"{path}[{i}]")]
    if isinstance(want, float) and not isinstance(got, bool) and isinstance(got, (int, float)):
        if math.isnan(want):
            return [] if math.isnan(got) else [f"{path}: {got!r} != nan"]
        if got == want or (math.isfinite(want) and abs(got - want) <= 1e-12 * abs(want)):
            return []
        return [f"{path}: {got!r} != {want!r}"]
    return [] if type(got) is type(want) and got == want else [f"{path}: {got!r} != {want!r}"]


def test_the_comparison_sees_a_change_beyond_1e_12() -> None:
    want = {"a": 1.0, "b": [2, "x", float("nan")], "real_time_factor": 5.0}
    assert differences({"a": 1.0 + 1e-13, "b": [2, "x", float("nan")], "real_time_factor": 9.0}, want) == []
    assert differences({"a": 1.0 + 1e-11, "b": [2, "x", float("nan")], "real_time_factor": 5.0}, want) == [
        f".a: {1.0 + 1e-11!r} != 1.0"]
    assert differences({"a": 1.0, "b": [3, "x", 0.0], "real_time_factor": 5.0}, want) == [
        ".b[0]: 3 != 2", ".b[2]: 0.0 != nan"]


def run_cli(args: list[str], out: Path) -> Any:
    assert cli.main([*args, "--out", str(out)]) == 0
    return json.loads((out / "summary.json").read_text())


@pytest.mark.parametrize("vehicle", ["articulated_auv", "alpha"])
def test_survey_summary_is_the_golden_one(vehicle: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPO)
    got = run_cli(["sim", f"examples/{vehicle}/survey.yaml", "--no-plots"], tmp_path)
    want = json.loads((GOLDEN / f"survey_{vehicle}.json").read_text())
    assert differences(got, want) == []


@pytest.mark.parametrize("case", STEPS, ids=[c["name"] for c in STEPS])
def test_step_summary_is_the_golden_one(case: dict, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPO)
    got = run_cli(case["args"], tmp_path)
    want = json.loads((GOLDEN / f"{case['name']}.json").read_text())
    assert differences(got, want) == []
