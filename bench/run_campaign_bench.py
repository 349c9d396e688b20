#!/usr/bin/env python3
"""Campaign throughput on this machine: the same campaign (the articulated survey of
examples/campaigns/articulated_survey.yaml, its first RUNS runs) run

* in one local process (``--workers 1``), in a local pool of 2 processes, and
* through a ``dask.distributed.LocalCluster`` of 2 worker processes (1 thread each), by its scheduler
  address, as ``--scheduler`` runs it,

printing runs/s for each, the Dask overhead per run against the 2-process local pool, checking that
the three tables are equal bit for bit, and an estimate of what 10 000 runs need on 64 cores.

    python bench/run_campaign_bench.py               # 16 runs of each (a few minutes on 2 cores)
    python bench/run_campaign_bench.py --runs 40
    python bench/run_campaign_bench.py --smoke       # 2 short runs of each (the smoke test)

Wall times include each pool's start (spawned processes importing mvp_gnc) and, for Dask, the
client's connection; the cluster's own start is printed apart and counted in the overhead. On a machine shared with other jobs the figures
move with its load: the script prints the load average beside them.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
CAMPAIGN = REPO / "examples/campaigns/articulated_survey.yaml"


def _campaign(tmp: Path, runs: int, duration_s: float | None):
    from mvp_gnc import campaign as cp

    doc = yaml.safe_load(CAMPAIGN.read_text())
    doc["mission"] = str((CAMPAIGN.parent / doc["mission"]).resolve())
    doc["runs"] = runs
    if duration_s is not None:
        doc["duration_s"] = duration_s
    path = tmp / "bench_campaign.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return cp.load_campaign(path)


def _equal(a, b) -> bool:
    a = a.drop(columns=["wall_s"])
    b = b.drop(columns=["wall_s"])
    return a.astype(str).equals(b.astype(str))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=16, help="runs of each setting (default 16)")
    ap.add_argument("--smoke", action="store_true", help="2 runs of 20 s each: the harness only")
    args = ap.parse_args()
    from mvp_gnc import campaign as cp

    runs = 2 if args.smoke else args.runs
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        c = _campaign(tmp, runs, 20.0 if args.smoke else None)
        walls, tables = {}, {}
        for name, kw in (("local, 1 process", {"workers": 1}), ("local pool, 2 processes", {"workers": 2})):
            t0 = time.perf_counter()
            tables[name] = cp.run_campaign(c, tmp / name.replace(" ", "_").replace(",", ""), progress=False, **kw)
            walls[name] = time.perf_counter() - t0
        try:
            from dask.distributed import LocalCluster
        except ImportError:
            print("dask.distributed not installed: the LocalCluster row is skipped", file=sys.stderr)
        else:
            t0 = time.perf_counter()
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
                cluster_start = time.perf_counter() - t0
                t0 = time.perf_counter()
                tables["Dask LocalCluster, 2 workers"] = cp.run_campaign(c, tmp / "dask", progress=False,
                                                                         scheduler=cluster.scheduler_address)
                walls["Dask LocalCluster, 2 workers"] = time.perf_counter() - t0
        one = tables["local, 1 process"]
        cpu_per_run = float(one["wall_s"].mean())
        load = os.getloadavg()
        print(f"campaign throughput: {runs} runs of {c.name} ({'20 s each' if args.smoke else 'the whole survey'}), "
              f"{os.cpu_count()} cores, load average {load[0]:.1f} / {load[1]:.1f}")
        print(f"  one run: {cpu_per_run:.2f} s of simulation in its process (mean of wall_s, 1 process)")
        for name, w in walls.items():
            same = "" if name == "local, 1 process" else \
                (", table equal bit for bit" if _equal(one, tables[name]) else ", table DIFFERS")
            print(f"  {name:<30} {w:7.1f} s wall  {runs / w:6.2f} runs/s{same}")
        pool = walls["local pool, 2 processes"]
        # With W workers busy, wall ~ runs x (t + o) / W: the overhead o per run (worker time) of
        # Dask over the pool is the wall difference x W / runs.
        overhead = 0.0
        if "Dask LocalCluster, 2 workers" in walls:
            # The pool's wall includes spawning its processes; so does this, with the cluster's start.
            dask = walls["Dask LocalCluster, 2 workers"] + cluster_start
            overhead = max(0.0, (dask - pool) * 2 / runs)
            print(f"  (the LocalCluster took {cluster_start:.1f} s to start, not in its row above)")
            print(f"  Dask overhead vs the local pool, both with their start: {dask - pool:+.1f} s wall over {runs} "
                  f"runs on 2 workers = {1000 * (dask - pool) * 2 / runs:+.0f} ms of worker time per run")
        est = 10000 * (cpu_per_run + overhead) / 64
        print(f"  estimate, 10 000 runs on 64 cores: {10000 * cpu_per_run / 3600:.1f} core-hours of simulation; "
              f"{math.ceil(10000 / 64)} runs per core at {cpu_per_run:.2f} s + {1000 * overhead:.0f} ms of Dask "
              f"overhead each -> {est / 60:.1f} min wall, with cores as fast as these and one scheduler")
        if not args.smoke and not all(_equal(one, t) for t in tables.values()):
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
