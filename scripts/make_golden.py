#!/usr/bin/env python3
"""Writes the golden run summaries under tests/data/golden/ that tests/python/test_golden.py compares
every later run with (the runs are deterministic: same code, same numbers).

* both example surveys: ``mvp-gnc sim examples/<vehicle>/survey.yaml --out DIR --no-plots``, its
  summary.json as ``survey_<vehicle>.json``;
* every step response of docs/control_figures.md (its ``mvp-gnc step ...`` lines, which
  mvp_gnc.analysis.control_figures writes): ``mvp-gnc step ... --out DIR``, its summary.json as
  ``step_<vehicle>_<mode>_<dof>_<step>.json``, listed with its command in ``steps.json``.

Run from the repository root with mvp_gnc installed:  python scripts/make_golden.py
Regenerate only when a change of the numbers is intended, and say so in the commit.
"""

from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "data" / "golden"
SURVEYS = ("articulated_auv", "alpha")


def step_commands() -> list[list[str]]:
    """The ``mvp-gnc step`` commands of docs/control_figures.md, without their ``--out``."""
    out = []
    for line in (ROOT / "docs" / "control_figures.md").read_text(encoding="utf-8").splitlines():
        if not line.startswith("mvp-gnc step "):
            continue
        args = shlex.split(line)[1:]
        if "--out" in args:
            i = args.index("--out")
            del args[i:i + 2]
        out.append(args)
    return out


def step_name(args: list[str]) -> str:
    vehicle = Path(args[1]).parent.name
    opt = dict(zip(args[2::2], args[3::2]))
    step = opt["--step"].replace("-", "m").replace(".", "p")
    name = f"step_{vehicle}_{opt['--mode']}_{opt['--dof']}_{step}"
    if "--duration" in opt:
        name += f"_{opt['--duration']}s"
    return re.sub(r"[^A-Za-z0-9_]", "_", name)


def run(args: list[str], out: Path) -> dict:
    subprocess.run([sys.executable, "-m", "mvp_gnc.cli", *args, "--out", str(out)], cwd=ROOT,
                   check=True, stdout=subprocess.DEVNULL)
    return json.loads((out / "summary.json").read_text())


def main() -> int:
    GOLDEN.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for vehicle in SURVEYS:
            args = ["sim", f"examples/{vehicle}/survey.yaml", "--no-plots"]
            summary = run(args, Path(tmp) / vehicle)
            (GOLDEN / f"survey_{vehicle}.json").write_text(json.dumps(summary, indent=2) + "\n")
            print(f"survey_{vehicle}.json")
        cases = []
        for args in step_commands():
            name = step_name(args)
            summary = run(args, Path(tmp) / name)
            (GOLDEN / f"{name}.json").write_text(json.dumps(summary, indent=2) + "\n")
            cases.append({"name": name, "args": args})
            print(f"{name}.json")
        (GOLDEN / "steps.json").write_text(json.dumps(cases, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
