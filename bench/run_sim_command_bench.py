#!/usr/bin/env python3
"""``mvp-gnc sim`` against its own loop, on this machine: the articulated survey
(examples/articulated_auv/survey.yaml) run as a user runs it, each repetition timing, same run,

* ``mvp-gnc --help`` (the interpreter's start, importing mvp_gnc and registering the commands:
  the start-up every command pays),
* the whole ``mvp-gnc sim SURVEY --out DIR`` (its defaults: log.parquet and summary.json, no
  log.csv, no figures), and the same with ``--csv`` and with ``--plots`` (what they add),
* the loop's own time, as that run's summary.json reports it (``time_s / real_time_factor``: the
  wall time of ``SimulatedLoop.run_mission``, the C++ loop with the helm),

then the goal: the whole command less the start-up within 2x of the loop, with an honest YES/NO:
the median over the repetitions of (sim - help), each repetition's pair run back to back, over the
median loop. A second part breaks one run down in this process: the
loop, building the log's columns, Parquet, CSV, the figures, the summary.

    python bench/run_sim_command_bench.py                # 5 repetitions (about 2 minutes on 2 cores)
    python bench/run_sim_command_bench.py --reps 5
    python bench/run_sim_command_bench.py --smoke        # one repetition of a 20 s run: the harness only

Every command runs as ``python -m mvp_gnc`` with this interpreter, so that both sides start the
same way. On a machine shared with other jobs the figures move with its load: the script prints
the load average beside them.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
SURVEY = REPO / "examples/articulated_auv/survey.yaml"
GOAL = 2.0  # whole command less the start-up, over the loop


CPU: dict[str, list[float]] = {}  # CPU time (user + sys) of each run, s, by what ran


def _wall(argv: list[str], key: str) -> float:
    """Wall time of one ``python -m mvp_gnc ARGV`` run, s (its output captured, exit code 0); its
    CPU time goes to ``CPU[key]``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "mvp_gnc", *argv], capture_output=True, text=True,
                          env={**os.environ, "MPLBACKEND": "Agg"})
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"mvp-gnc {' '.join(argv)} exited {proc.returncode}:\n{proc.stdout}{proc.stderr}")
    CPU.setdefault(key, []).append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return wall


def _loop_s(out: Path) -> float:
    """The loop's wall time of the run that wrote ``out/summary.json``, s."""
    s = json.loads((out / "summary.json").read_text())
    return float(s["time_s"]) / float(s["real_time_factor"])


def _breakdown(duration: list[str]) -> list[tuple[str, float]]:
    """One run in this process, each stage timed once, s."""
    from mvp_gnc import missions
    from mvp_gnc.analysis.plots import plot_mission

    stages = []
    t0 = time.perf_counter()
    import pandas  # noqa: F401
    import pyarrow.parquet  # noqa: F401
    stages.append(("import pandas, pyarrow.parquet (--help imports pandas)", time.perf_counter() - t0))
    t0 = time.perf_counter()
    res = missions.run_mission(SURVEY, duration_s=float(duration[1]) if duration else None)
    whole = time.perf_counter() - t0
    stages.append(("run_mission (load, loop, log, summary)", whole))
    stages.append(("  of which the loop (SimulatedLoop.run_mission)", res.wall_time_s))
    t0 = time.perf_counter()
    res.log.columns()
    stages.append(("  SimLog.columns() (the log's columns)", time.perf_counter() - t0))
    with tempfile.TemporaryDirectory() as d:
        for name, write in (("log.parquet", res.log.to_parquet), ("log.csv", res.log.to_csv),
                            ("summary.json", lambda p: missions.write_summary(res.summary, p)),
                            ("figures", lambda p: plot_mission(res, Path(d)))):
            t0 = time.perf_counter()
            write(Path(d) / name)
            stages.append((f"write {name}" if name != "figures" else
                           "plots (path3d.png, actuators.png, states.png)", time.perf_counter() - t0))
        size = (Path(d) / "log.csv").stat().st_size / 1e6, (Path(d) / "log.parquet").stat().st_size / 1e6
    stages.append((f"(log.csv {size[0]:.1f} MB, log.parquet {size[1]:.1f} MB, {len(res.log.time_s)} rows)", float("nan")))
    return stages


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reps", type=int, default=5, help="repetitions (default 5, at least 3 for the goal; the medians count)")
    ap.add_argument("--smoke", action="store_true", help="one repetition of a 20 s run: the harness only")
    args = ap.parse_args()
    reps = 1 if args.smoke else args.reps
    if reps < 1:
        raise SystemExit(f"--reps = {reps}: expected >= 1")
    duration = ["--duration", "20"] if args.smoke else []
    rows: dict[str, list[float]] = {k: [] for k in ("help", "sim", "loop", "csv", "csv_loop", "plots", "plots_loop")}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(reps):
            rows["help"].append(_wall(["--help"], "help"))
            for key, extra in (("sim", []), ("csv", ["--csv"]), ("plots", ["--plots"])):
                out = Path(tmp) / key
                rows[key].append(_wall(["sim", str(SURVEY), "--out", str(out), *duration, *extra], key))
                rows["loop" if key == "sim" else f"{key}_loop"].append(_loop_s(out))
            files = sorted(p.name for p in (Path(tmp) / "sim").iterdir())
    med = {k: statistics.median(v) for k, v in rows.items()}

    print(f"mvp-gnc sim {SURVEY.relative_to(REPO)}{' ' + ' '.join(duration) if duration else ''}: "
          f"median of {reps} repetition(s), s (load average {os.getloadavg()[0]:.2f}, "
          f"{os.cpu_count()} CPUs)")
    print(f"  default outputs: {', '.join(files)}")
    print(f"  {'':48} {'median':>8}   each run")

    def line(label: str, key: str) -> None:
        print(f"  {label:48} {med[key]:8.3f}   " + " ".join(f"{v:.3f}" for v in rows[key]))

    for key in ("sim", "csv", "plots"):  # each run less the start-up of its repetition
        rows[f"{key}_extra"] = [s - h for s, h in zip(rows[key], rows["help"])]
        med[f"{key}_extra"] = statistics.median(rows[f"{key}_extra"])
    line("mvp-gnc --help (start-up)", "help")
    line("mvp-gnc sim (whole command, defaults)", "sim")
    line("  less the start-up", "sim_extra")
    line("the loop (summary.json: time / real-time factor)", "loop")
    ratio = med["sim_extra"] / med["loop"]
    verdict = "YES" if ratio <= GOAL else "NO"
    note = "" if reps >= 3 else " (fewer than 3 repetitions: not a measurement of the goal)"
    print(f"  ratio (whole - start-up) / loop: {ratio:.2f}x   goal <= {GOAL:g}x: {verdict}{note}")
    cpu = {k: statistics.median(v) for k, v in CPU.items()}
    print(f"  CPU time (user + sys), medians: --help {cpu['help']:.3f}, sim {cpu['sim']:.3f}, less the "
          f"start-up {cpu['sim'] - cpu['help']:.3f} ({(cpu['sim'] - cpu['help']) / med['loop']:.2f}x the loop's "
          "wall; less moved by the machine's load than wall times)")
    for key, label in (("csv", "mvp-gnc sim --csv (log.csv too)"), ("plots", "mvp-gnc sim --plots (+ figures)")):
        line(label, key)
        r = med[f"{key}_extra"] / med[f"{key}_loop"]
        print(f"  {'  less the start-up':48} {med[f'{key}_extra']:8.3f}   ({r:.2f}x its loop)")

    print("where one run's time goes (in this process, each stage once), s:")
    for label, s in _breakdown(duration):
        print(f"  {label:56} {s:8.3f}" if s == s else f"  {label}")
    print("json: " + json.dumps({"help_s": med["help"], "sim_s": med["sim"], "sim_less_startup_s": med["sim_extra"],
                                 "loop_s": med["loop"], "ratio": ratio,
                                 "goal": GOAL, "met": ratio <= GOAL, "files": files, "reps": reps}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
