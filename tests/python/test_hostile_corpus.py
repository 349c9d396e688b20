"""The hostile-input corpus (tests/hostile: hand-written files and the variants generate.py makes of
the examples) through the Python loaders and the CLI: no crash, no hang, no traceback, every error in
the `path = value: expected` form naming the field or the file, and no echo of a file that is not
YAML. Inputs run in batches, each in a subprocess (a crash names its input); the only time limit is
a generous safety timeout that turns a hang into a failure rather than a stuck run."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tests" / "hostile"))
import generate  # noqa: E402

SAFETY_TIMEOUT_S = 30.0
BATCH = 20
ISSUE_FORM = re.compile(r"\S+ = .+: .+")
SECRET = "root:x:0:0"  # the start of the account list some inputs point at


@pytest.fixture(scope="module")
def corpus(tmp_path_factory: pytest.TempPathFactory) -> list[tuple[generate.Case, Path]]:
    return generate.write(tmp_path_factory.mktemp("hostile"))


def _run_batch(paths: list[Path], out: Path) -> list[dict]:
    cmd = [sys.executable, str(REPO / "tests/hostile/worker.py"), str(out), *map(str, paths)]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=SAFETY_TIMEOUT_S)
    except subprocess.TimeoutExpired as err:
        started = [json.loads(s) for s in (err.stdout or b"").decode().splitlines() if s.startswith('{"start"')]
        pytest.fail(f"hang: no result within {SAFETY_TIMEOUT_S} s, last input started: "
                    f"{started[-1]['start'] if started else paths[0].name}")
    lines = [json.loads(s) for s in proc.stdout.splitlines() if s.startswith("{")]
    results = [r for r in lines if "start" not in r]
    if proc.returncode != 0:
        started = [r["start"] for r in lines if "start" in r]
        pytest.fail(f"crash (exit {proc.returncode}) on {started[-1] if started else '?'}:\n"
                    f"{proc.stderr[-2000:]}")
    return results


def test_corpus_is_large_and_covers_every_class(corpus: list[tuple[generate.Case, Path]]) -> None:
    names = [c.name for c, _ in corpus]
    assert len(names) >= 400
    for needle in ("recursive_alias", "billion_laughs", "deep_flow_5000", "duplicate_top_key",
                   "latin1_byte", "mass_1e308", "priority_huge", "vehicle_passwd", "vehicle_dev_zero",
                   "preset_navy", "dropout_1p5", "end_state_nowhere", "end_after_negative"):
        assert any(needle in n for n in names), needle


def test_every_input_is_refused_or_loaded_without_crash_hang_or_traceback(
        corpus: list[tuple[generate.Case, Path]], tmp_path: Path) -> None:
    paths = [p for _, p in corpus]
    results = []
    for i in range(0, len(paths), BATCH):
        results += _run_batch(paths[i:i + BATCH], tmp_path)
    assert len(results) == len(paths)
    problems = []
    refused = 0
    for r in results:
        where = r["name"]
        if r["load"] not in ("ok", "ConfigError"):
            problems.append(f"{where}: load raised {r['load']}: {r['load_message'][-300:]}")
        if r["cli_traceback"] or "Traceback" in r["cli_stderr"]:
            problems.append(f"{where}: CLI traceback: {r['cli_stderr'][-300:]}")
        if SECRET in r["load_message"] or SECRET in r["cli_stderr"]:
            problems.append(f"{where}: echoes a file that is not YAML")
        if r["load"] == "ConfigError":
            refused += 1
            if r["cli_rc"] not in (1, 2):
                problems.append(f"{where}: refused by the loader but the CLI exits {r['cli_rc']}")
            for line in r["load_message"].splitlines():
                if not ISSUE_FORM.search(line):
                    problems.append(f"{where}: message not in `path = value: expected` form: {line[:200]}")
            if not ISSUE_FORM.search(r["cli_stderr"]):
                problems.append(f"{where}: CLI error names no field or file: {r['cli_stderr'][:200]}")
        elif r["cli_rc"] != 0:
            problems.append(f"{where}: loads but the CLI exits {r['cli_rc']}: {r['cli_stderr'][:300]}")
    assert problems == [], "\n".join(problems[:40]) + f"\n({len(problems)} problems)"
    assert refused >= 0.5 * len(results)  # most variants are wrong on purpose


# A few inputs of each class through the installed entry point itself, as a user runs it.
CLI_SAMPLE = ["vehicle_recursive_alias_alpha.yaml", "vehicle_billion_laughs_alpha.yaml",
              "vehicle_alpha_latin1_byte.yaml", "vehicle_duplicate_block_alpha.yaml",
              "vehicle_mass_1e308_alpha.yaml", "vehicle_passwd_like.txt", "vehicle_binary.png",
              "mission_survey_syntax_error.yaml", "mission_survey_bad_tag.yaml",
              "mission_survey_undefined_alias.yaml", "mission_survey_vehicle_passwd.yaml",
              "mission_survey_vehicle_dev_zero.yaml", "mission_survey_priority_huge.yaml",
              "mission_survey_end_state_nowhere.yaml", "mission_laughs_only.yaml"]


@pytest.mark.parametrize("name", CLI_SAMPLE)
def test_cli_subprocess_refuses_with_one_clear_error(
        corpus: list[tuple[generate.Case, Path]], tmp_path: Path, name: str) -> None:
    path = next(p for c, p in corpus if c.name == name)
    args = ["check", str(path)] if name.startswith("vehicle") else \
        ["sim", str(path), "--out", str(tmp_path), "--duration", "1", "--no-plots"]
    proc = subprocess.run([sys.executable, "-m", "mvp_gnc", *args], capture_output=True, text=True,
                          timeout=SAFETY_TIMEOUT_S)
    assert proc.returncode in (1, 2), proc.stderr
    assert "Traceback" not in proc.stderr
    assert ISSUE_FORM.search(proc.stderr), proc.stderr
    assert SECRET not in proc.stderr + proc.stdout
