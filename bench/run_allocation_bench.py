#!/usr/bin/env python3
"""Thruster-allocation figures (QP solve time against DAQP, quadprog and OSQP, allocate() per cycle), in one run on one machine.

For each case (tests/oracles/qp_problems.py: a vehicle, a control mode, a fixed τ* sequence of slow sinusoids
at 20 Hz run through Allocator.allocate, every cycle's QP recorded before allocate() solves it):

* QP solve time alone, identical H, f, bounds and rows for every solver, in the recorded order:
  - mvp DenseQpSolver, warm (C++, bench_qp_replay)              batched blocks, median / p99
  - DAQP, C API, workspace kept, warm (bench/daqp/daqp_replay.c, compiled once by the set-up,
    bench/setup_peers.py, from DAQP's pinned PyPI source distribution into build/bench-peers/, -O2,
    no -march=native)   same batched blocks
  Both drivers size their blocks by time, alike (--block-us, default 20 µs: B = 20 µs / the warm-up
  pass's mean solve), and raise their passes until a run's timed part lasts --min-seconds (0.3 s):
  in blocks of 10, a 0.27 µs solve made 2.7 µs blocks and a run's timed part about 25 ms, short
  enough for one burst of another process on the shared cores to move a whole run's figure.
  - OSQP warm (one solver, update() each cycle) and OSQP set up every cycle (MVP's way), with MVP's
    settings (eps_abs = eps_rel = 1e-3, eps_prim_inf = eps_dual_inf = 1e-4, scaling off, no polish),
    timed by OSQP's own C-side timers (setup_time + solve_time, update_time + solve_time) per solve
  - quadprog (Python, cold: no warm start): quadprog.solve_qp alone, timed around the call on its
    matrices prebuilt in numpy (the call and its input checks are inside the timed region, the
    assembly of C = [-Aᵀ, I, -I] and b is not); one solve per sample, not batched
* the full Allocator::allocate() per cycle (C++, bench_allocate, same τ* sequence)
* agreement: objective gap of ours vs quadprog and vs DAQP, relative to max(1, |f*|) (target 1e-7),
  our max bound / row violation, OSQP at eps 1e-9 + polish as a sanity check
* the servo polygon: worst-case loss 1 - cos(pi / 32) and the radial loss measured over the run

    python bench/run_allocation_bench.py            full run (a few minutes)
    python bench/run_allocation_bench.py --smoke    tiny run (tests/python/test_bench_smoke.py)
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests" / "oracles"))  # the numpy references
import qp_problems as qpp  # noqa: E402
import setup_peers  # noqa: E402

REPO = HERE.parent
POLYGON_SIDES = 32


def run_json(cmd: list[str]) -> tuple[dict, str]:
    out = subprocess.run(cmd, check=False, capture_output=True, text=True)
    if out.returncode not in (0, 1):
        raise RuntimeError(f"{' '.join(cmd)} failed ({out.returncode}):\n{out.stdout}\n{out.stderr}")
    line = [l for l in out.stdout.splitlines() if l.startswith("json: ")][-1]
    return json.loads(line[len("json: "):]), out.stdout


def read_solutions(path: Path) -> tuple[list[str], np.ndarray]:
    status, xs = [], []
    for line in path.read_text().splitlines():
        parts = line.split()
        status.append(parts[0])
        xs.append(np.array([float(v) for v in parts[2:]]))
    return status, xs


# ----------------------------------------------------------------------------------------------
# Python-side peers

def _osqp_dense_upper(H):
    """Upper triangle of H as CSC with every entry stored (explicit zeros too), so that
    update(Px=...) always fits the pattern; returns (P, its data array)."""
    import scipy.sparse as sp
    n = H.shape[0]
    rows = np.concatenate([np.arange(j + 1) for j in range(n)])
    cols = np.concatenate([np.full(j + 1, j) for j in range(n)])
    indptr = np.concatenate([[0], np.cumsum(np.arange(1, n + 1))])
    data = H[rows, cols].copy()
    return sp.csc_matrix((data, rows, indptr), shape=(n, n)), data


def _osqp_constraints(p, m_pad):
    import scipy.sparse as sp
    n = p["H"].shape[0]
    m = p["A"].shape[0]
    dense = np.zeros((n + m_pad, n))
    dense[:n] = np.eye(n)
    dense[n:n + m] = p["A"]
    # full dense pattern of the A block (column-major CSC with explicit zeros), identity on top
    indptr = [0]
    indices, data = [], []
    for j in range(n):
        idx = [j] + list(range(n, n + m_pad))
        indices += idx
        data += list(dense[idx, j])
        indptr.append(len(indices))
    C = sp.csc_matrix((np.array(data), np.array(indices), np.array(indptr)), shape=(n + m_pad, n))
    lo = np.concatenate([p["lb"], np.full(m_pad, -np.inf)])
    hi = np.concatenate([p["ub"], p["b"], np.full(m_pad - m, np.inf)])
    return C, np.array(data), np.maximum(lo, -1e30), np.minimum(hi, 1e30)


MVP_OSQP = dict(verbose=False, eps_abs=1e-3, eps_rel=1e-3, eps_prim_inf=1e-4, eps_dual_inf=1e-4,
                max_iter=300000, scaling=0, polishing=False)
EXACT_OSQP = dict(verbose=False, eps_abs=1e-9, eps_rel=1e-9, max_iter=200000, polishing=True)


def osqp_times(problems):
    """(setup-every-cycle per-solve µs, warm per-solve µs, MVP-settings solutions) via OSQP's timers."""
    import osqp
    m_pad = max(p["A"].shape[0] for p in problems)
    cold, warm = [], []
    solver = None
    prev_h = prev_a = None
    for p in problems:
        P, px = _osqp_dense_upper(p["H"])
        C, cx, lo, hi = _osqp_constraints(p, m_pad)
        s = osqp.OSQP()
        s.setup(P, p["f"], C, lo, hi, **MVP_OSQP)
        r = s.solve(raise_error=False)
        cold.append(1e6 * (r.info.setup_time + r.info.solve_time))
        if solver is None:
            solver = osqp.OSQP()
            solver.setup(P, p["f"], C, lo, hi, **MVP_OSQP)
        else:
            kw = dict(q=p["f"], l=lo, u=hi)
            if not np.array_equal(px, prev_h):
                kw["Px"] = px
            if not np.array_equal(cx, prev_a):
                kw["Ax"] = cx
            solver.update(**kw)
        r = solver.solve(raise_error=False)
        warm.append(1e6 * (r.info.update_time + r.info.solve_time))
        prev_h, prev_a = px, cx
    return np.array(cold), np.array(warm)


class _quiet_stdout:
    """OSQP's polishing prints from C even with verbose off: silence fd 1 around it."""

    def __enter__(self):
        sys.stdout.flush()
        self.saved = os.dup(1)
        self.null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(self.null, 1)

    def __exit__(self, *exc):
        os.dup2(self.saved, 1)
        os.close(self.saved)
        os.close(self.null)


def osqp_exact(p):
    import osqp
    m = p["A"].shape[0]
    P, _ = _osqp_dense_upper(p["H"])
    C, _, lo, hi = _osqp_constraints(p, m)
    s = osqp.OSQP()
    with _quiet_stdout():
        s.setup(P, p["f"], C, lo, hi, **EXACT_OSQP)
        return s.solve(raise_error=False).x


def quadprog_matrices(p):
    """quadprog's form of min ½xᵀHx + fᵀx, lb ≤ x ≤ ub, Ax ≤ b: (G, a, C, b) with Cᵀx ≥ b
    (finite bounds only). Built in numpy before the timed region."""
    n = p["H"].shape[0]
    cols, rhs = [], []
    if p["A"].shape[0]:
        cols.append(-p["A"].T)
        rhs.append(-p["b"])
    eye = np.eye(n)
    lo = np.isfinite(p["lb"])
    hi = np.isfinite(p["ub"])
    cols += [eye[:, lo], -eye[:, hi]]
    rhs += [p["lb"][lo], -p["ub"][hi]]
    G = np.ascontiguousarray(p["H"], dtype=float)
    a = np.ascontiguousarray(-p["f"], dtype=float)
    C = np.ascontiguousarray(np.hstack(cols), dtype=float)
    b = np.ascontiguousarray(np.concatenate(rhs), dtype=float)
    return G, a, C, b


def quadprog_solve(p):
    """Builds quadprog's matrices and solves (the whole step, as bench/numpy_loop.py uses it)."""
    import quadprog
    return quadprog.solve_qp(*quadprog_matrices(p), 0)[0]


def quadprog_times(problems):
    """Per problem: the time of one ``quadprog.solve_qp(G, a, C, b, 0)`` call on matrices prebuilt in
    quadprog's form (its cold solve: it has no warm start; the Python call and quadprog's own input
    conversion are inside, the numpy assembly of C and b is not), and its solution."""
    import quadprog
    out, xs = [], []
    for p in problems:
        G, a, C, b = quadprog_matrices(p)
        t0 = time.perf_counter()
        x = quadprog.solve_qp(G, a, C, b, 0)[0]
        out.append(1e6 * (time.perf_counter() - t0))
        xs.append(x)
    return np.array(out), xs


# ----------------------------------------------------------------------------------------------
# agreement and the polygon

def rel_gap(p, x, x_ref):
    f_ref = qpp.objective(p, x_ref)
    return (qpp.objective(p, x) - f_ref) / max(1.0, abs(f_ref))


def bound_violation(p, x):
    return max(0.0, float(np.max(p["lb"] - x)), float(np.max(x - p["ub"])))


def row_violation(p, x):
    """max_j (A x - b)_j / max(1, |b_j|), 0 if none."""
    if not p["A"].shape[0]:
        return 0.0
    return max(0.0, float(np.max((p["A"] @ x - p["b"]) / np.maximum(1.0, np.abs(p["b"])))))


def gap_to_best(p, x, refs):
    """(f(x) - f*) / max(1, |f*|), f* the best objective among the oracle points that are feasible
    (bounds 1e-9, rows 1e-9 max(1, |b|)); -inf if none is."""
    good = [qpp.objective(p, r) for r in refs
            if bound_violation(p, r) <= 1e-9 and row_violation(p, r) <= 1e-9]
    if not good:
        return -math.inf
    f_star = min(good)
    return (qpp.objective(p, x) - f_star) / max(1.0, abs(f_star))


def radial_loss(problems, xs):
    """Largest 1 - |(X, Y)| / T_max over cycles where a polygon edge of an articulated thruster is
    active (polygon rows: b > 0, two non-zeros; T_max = b / cos(pi / sides))."""
    worst, active = 0.0, 0
    edge = math.cos(math.pi / POLYGON_SIDES)
    for p, x in zip(problems, xs):
        A, b = p["A"], p["b"]
        for j in range(A.shape[0]):
            if b[j] <= 0.0:
                continue
            nz = np.flatnonzero(A[j])
            if len(nz) != 2:
                continue
            if A[j] @ x < b[j] - 1e-7 * b[j]:
                continue
            active += 1
            reach = b[j] / edge
            worst = max(worst, 1.0 - float(np.hypot(x[nz[0]], x[nz[1]])) / reach)
    return worst, active


def median_run(runs: list[dict]) -> dict:
    """The first run's record with median_us / p99_us replaced by their medians over the runs."""
    out = dict(runs[0])
    for key in ("median_us", "p99_us"):
        out[key] = float(np.median([r[key] for r in runs]))
    return out


def pct(v, q):
    return float(np.percentile(v, q)) if len(v) else float("nan")


# ----------------------------------------------------------------------------------------------

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--smoke", action="store_true", help="tiny run (< 30 s)")
    ap.add_argument("--build-dir", default=str(REPO / "build" / "py"),
                    help="CMake build dir holding bench/bench_qp_replay (default build/py)")
    ap.add_argument("--peers-dir", default=str(setup_peers.DEFAULT_PEERS_DIR),
                    help="where the set-up built the DAQP peer (default build/bench-peers)")
    ap.add_argument("--work-dir", default=str(REPO / "build" / "bench-peers"),
                    help="where problem files are written (default build/bench-peers)")
    ap.add_argument("--cycles", type=int, default=None, help="cycles per case (default 3000; smoke 60)")
    ap.add_argument("--passes", type=int, default=None, help="timed passes (default 31; smoke 3)")
    ap.add_argument("--block", type=int, default=10,
                    help="solves per timed block of bench_allocate (default 10)")
    ap.add_argument("--block-us", type=float, default=20.0,
                    help="QP replays (ours and DAQP alike): blocks sized by time, about this many µs "
                         "each, from each driver's warm-up mean (default 20; 0: --block solves)")
    ap.add_argument("--min-seconds", type=float, default=None,
                    help="QP replays: passes raised until a run's timed part lasts this long, s "
                         "(default 0.3; smoke 0)")
    ap.add_argument("--repeats", type=int, default=None,
                    help="interleaved process runs of each C bench, medians over runs reported "
                         "(default 10; smoke 1)")
    args = ap.parse_args(argv)
    cycles = args.cycles or (60 if args.smoke else 3000)
    passes = args.passes or (3 if args.smoke else 31)
    block = args.block
    block_us = args.block_us
    min_seconds = args.min_seconds if args.min_seconds is not None else (0.0 if args.smoke else 0.3)
    repeats = args.repeats or (1 if args.smoke else 10)
    bench_dir = Path(args.build_dir) / "bench"
    replay = bench_dir / "bench_qp_replay"
    allocate = bench_dir / "bench_allocate"
    for exe in (replay, allocate):
        if not exe.exists():
            print(f"{exe}: not built (pip install . -C build-dir=build/py -C "
                  "cmake.define.MVP_BUILD_TESTS=ON builds the benches)", file=sys.stderr)
            return 2
    peers = Path(args.peers_dir)
    problem = setup_peers.peer_problem(peers)
    if problem is not None:
        print(problem, file=sys.stderr)
        return 2
    daqp_exe = setup_peers.peer_path(peers)
    daqp_version = setup_peers.daqp_version()
    work = Path(args.work_dir)
    data = work / ("smoke" if args.smoke else "data")
    data.mkdir(parents=True, exist_ok=True)
    import osqp  # noqa: F401
    import quadprog  # noqa: F401
    from importlib.metadata import version
    if version("daqp") != daqp_version:
        print(f"daqp Python package {version('daqp')} != the C peer's pin {daqp_version} "
              "(requirements/constraints.txt): re-run bash scripts/setup.sh", file=sys.stderr)
        return 2

    print("Thruster allocation QP benchmark" + (" -- SMOKE RUN, figures not meaningful" if args.smoke else ""))
    sizing = (f"QP replays: blocks of ~{block_us:g} µs of consecutive solves (sized by each driver from its "
              f"warm-up mean), at least {passes} passes and {min_seconds:g} s timed per run; allocate(): "
              f"blocks of {block} solves, {passes} passes" if block_us > 0 else
              f"timed blocks of {block} consecutive solves, {passes} passes")
    print(f"  {cycles} cycles per case at {qpp.CONTROL_RATE_HZ:.0f} Hz, level attitude; {sizing};\n"
          f"  median / p99 over blocks of the per-solve time;\n"
          f"  C benches run {repeats}x as separate processes, interleaved (ours, DAQP, allocate); each figure is\n"
          f"  the median over those runs of a run's median (p99: of its p99)")
    print(f"  peers: DAQP {daqp_version} (C, from its sdist, -O2), OSQP {version('osqp')} (Python package, "
          f"its C-side timers), quadprog {version('quadprog')} (Python, solve_qp alone on prebuilt "
          "matrices: includes the Python call)")
    print(f"  OSQP timing settings = MVP's: {MVP_OSQP}; sanity check: {EXACT_OSQP}")
    rows = []
    for case in qpp.CASES:
        slug = case.name.replace("/", "_").replace("+", "_")
        problems, tau, dofs, dt = qpp.record(case.vehicle, case.mode, cycles)
        pfile, tfile = data / f"{slug}.qp", data / f"{slug}.tau"
        qpp.write_problems(pfile, problems)
        qpp.write_tau(tfile, tau, dofs, dt)
        ours_sol, daqp_sol = data / f"{slug}.ours.txt", data / f"{slug}.daqp.txt"
        common = ["--passes", str(passes), "--block", str(block)]
        # The QP replays, ours and DAQP's alike: blocks and passes sized by time (a 0.3 µs solve in
        # blocks of 10 is a 3 µs block, and a run's timed part a few ms: one interrupt or another
        # process's burst then moves a whole run's figure).
        qp_common = (["--passes", str(passes), "--block-us", str(block_us), "--min-seconds", str(min_seconds)]
                     if block_us > 0 else common)
        # Interleaved process runs (ours, DAQP, allocate, ours, ...): the machine is shared, so each
        # figure is the median over runs of a run's median (p99: of its p99), and the pairwise
        # ratio DAQP / ours of each run is kept for the worst-run figure.
        runs_o, runs_d, runs_a = [], [], []
        for rep in range(repeats):
            sol = ["--solutions", str(ours_sol)] if rep == 0 else []
            o, _ = run_json([str(replay), str(pfile), *qp_common, *sol])
            sol = ["--solutions", str(daqp_sol)] if rep == 0 else []
            d, _ = run_json([str(daqp_exe), str(pfile), *qp_common, *sol])
            a, _ = run_json([str(allocate), str(REPO / case.vehicle), str(tfile), *common])
            runs_o.append(o)
            runs_d.append(d)
            runs_a.append(a)
        ours, dq, alloc = (median_run(runs) for runs in (runs_o, runs_d, runs_a))
        run_ratios = [d["median_us"] / o["median_us"] for o, d in zip(runs_o, runs_d)]
        osqp_cold, osqp_warm = osqp_times(problems)
        qp_t, qp_x = quadprog_times(problems)
        ours_status, ours_x = read_solutions(ours_sol)
        daqp_flag, daqp_x = read_solutions(daqp_sol)
        gap_qp = max(abs(rel_gap(p, x, r)) for p, x, r in zip(problems, ours_x, qp_x))
        # DAQP's points count only where it reports optimal (exit flag 1)
        daqp_ok = [f == "1" for f in daqp_flag]
        gap_dq = max((abs(rel_gap(p, x, r)) for p, x, r, ok in zip(problems, ours_x, daqp_x, daqp_ok)
                      if ok), default=0.0)
        daqp_bad_flags = sorted({f for f in daqp_flag if f != "1"})
        # signed: ours below the oracle (negative) would mean ours violates a constraint
        low_qp = min(rel_gap(p, x, r) for p, x, r in zip(problems, ours_x, qp_x))
        viol = max(bound_violation(p, x) for p, x in zip(problems, ours_x))
        row_viol = max(row_violation(p, x) for p, x in zip(problems, ours_x))
        # the test's criterion: ours within 1e-7 of the best feasible oracle point
        worst_best = max(gap_to_best(p, x, [r, d] if ok else [r])
                         for p, x, r, d, ok in zip(problems, ours_x, qp_x, daqp_x, daqp_ok))
        viol_qp = max(qpp.violation(p, x) for p, x in zip(problems, qp_x))
        k_osqp = range(0, len(problems), max(1, len(problems) // (10 if args.smoke else 100)))
        gap_osqp = max(abs(rel_gap(problems[k], ours_x[k], osqp_exact(problems[k]))) for k in k_osqp)
        loss, n_active = radial_loss(problems, ours_x)
        n = problems[0]["H"].shape[0]
        ms = sorted({p["A"].shape[0] for p in problems})
        active = np.mean([np.sum((np.abs(x - p["lb"]) < 1e-12) | (np.abs(x - p["ub"]) < 1e-12))
                          for p, x in zip(problems, ours_x)])
        sizes = [(o.get("block"), d.get("block"), o.get("passes"), d.get("passes")) for o, d in zip(runs_o, runs_d)]
        rows.append(dict(case=case.name, n=n, m=ms, ours=ours, daqp=dq, alloc=alloc, run_ratios=run_ratios,
                         sizes=sizes,
                         osqp_cold=(np.median(osqp_cold), pct(osqp_cold, 99)),
                         osqp_warm=(np.median(osqp_warm), pct(osqp_warm, 99)),
                         quadprog=(np.median(qp_t), pct(qp_t, 99)),
                         gap_qp=gap_qp, gap_dq=gap_dq, low_qp=low_qp, viol=viol, viol_qp=viol_qp,
                         row_viol=row_viol, worst_best=worst_best, daqp_bad_flags=daqp_bad_flags,
                         gap_osqp=gap_osqp, loss=loss, n_active_edges=n_active,
                         not_optimal=ours["not_optimal"], daqp_not_optimal=dq["not_optimal"],
                         iters=ours["mean_iterations"], daqp_iters=dq["mean_iterations"],
                         active_bounds=active))

    print()
    print("QP solve time per solve, µs (median / p99); ratio = peer median / ours median (> 1: ours faster)")
    hdr = (f"  {'case':22} {'n':>3} {'m':>6}  {'ours':>13}  {'DAQP warm':>13}  {'OSQP warm':>13}  "
           f"{'OSQP setup':>13}  {'quadprog*':>13}")
    print(hdr)
    for r in rows:
        m = str(r["m"][0]) if len(r["m"]) == 1 else f"{r['m'][0]}-{r['m'][-1]}"
        f2 = lambda a, b: f"{a:6.3f}/{b:6.3f}" if a < 10 else f"{a:6.1f}/{b:6.1f}"
        print(f"  {r['case']:22} {r['n']:>3} {m:>6}  {f2(r['ours']['median_us'], r['ours']['p99_us']):>13}  "
              f"{f2(r['daqp']['median_us'], r['daqp']['p99_us']):>13}  {f2(*r['osqp_warm']):>13}  "
              f"{f2(*r['osqp_cold']):>13}  {f2(*r['quadprog']):>13}")
    if block_us > 0:
        print("  solves per block / passes (ours; DAQP), first run: " + ", ".join(
            f"{r['case']} {r['sizes'][0][0]}/{r['sizes'][0][2]}; {r['sizes'][0][1]}/{r['sizes'][0][3]}" for r in rows))
    print("  * quadprog: quadprog.solve_qp(G, a, C, b) alone, cold (no warm start), on matrices prebuilt in\n"
          "    numpy outside the timed region (the Python call and quadprog's input conversion are inside);\n"
          "    OSQP: its C-side timers (update+solve warm, setup+solve cold); both one solve per sample\n"
          "    (not batched)")
    print()
    print("Ratios (peer / ours, median; p99 in brackets) and the DAQP goals: ours faster (median over runs),")
    print(f"never slower than 1.2x in any single run (worst of the {repeats} runs' DAQP/ours), p99 below DAQP's")
    print(f"  {'case':22} {'DAQP/ours':>16} {'OSQP warm/ours':>16} {'OSQP setup/ours':>17} "
          f"{'quadprog/ours':>15} {'worst run':>9}  faster  <=1.2x  p99")
    goals = {"faster": [], "1.2x": [], "p99": []}
    for r in rows:
        o = r["ours"]
        d = r["daqp"]
        ratio = d["median_us"] / o["median_us"]
        ratio99 = d["p99_us"] / o["p99_us"]
        worst = min(r["run_ratios"])
        met = {"faster": ratio > 1.0, "1.2x": worst >= 1.0 / 1.2, "p99": o["p99_us"] < d["p99_us"]}
        for key, ok in met.items():
            if not ok:
                goals[key].append(r["case"])
        yn = lambda ok: "yes" if ok else "NO"
        print(f"  {r['case']:22} {ratio:7.2f} [{ratio99:5.2f}] "
              f"{r['osqp_warm'][0] / o['median_us']:8.1f} [{r['osqp_warm'][1] / o['p99_us']:5.1f}] "
              f"{r['osqp_cold'][0] / o['median_us']:9.1f} [{r['osqp_cold'][1] / o['p99_us']:5.1f}] "
              f"{r['quadprog'][0] / o['median_us']:7.1f} [{r['quadprog'][1] / o['p99_us']:5.1f}] "
              f"{worst:9.2f}  {yn(met['faster']):>6}  {yn(met['1.2x']):>6}  {yn(met['p99']):>3}")
    if repeats < 10:
        print(f"  (the goals are stated over 10 process runs; this run made {repeats}: --repeats 10)")
    print()
    print("Full Allocator::allocate() per cycle (rows, problem build, solve, curve inversions), µs")
    for r in rows:
        a = r["alloc"]
        print(f"  {r['case']:22} median {a['median_us']:7.3f}  p99 {a['p99_us']:7.3f}   "
              f"(QP alone {r['ours']['median_us']:.3f}: {100 * r['ours']['median_us'] / a['median_us']:.0f} %)")
    print()
    print("Agreement with the oracles (relative objective gap |f - f*| / max(1, |f*|), target 1e-7)")
    print(f"  {'case':22} {'vs quadprog':>11} {'vs DAQP':>9} {'vs best':>9} {'OSQP 1e-9':>9} "
          f"{'bound viol':>10} {'row viol':>9} {'qp viol':>8} {'!opt':>4} {'DAQP !opt':>9} "
          f"{'iter':>5} {'DAQP it':>7} {'at bound':>8}")
    ok_gap = True
    for r in rows:
        ok_gap = ok_gap and r["worst_best"] <= 1e-7 and r["viol"] <= 1e-9 and r["row_viol"] <= 1e-9 \
            and r["not_optimal"] == 0
        print(f"  {r['case']:22} {r['gap_qp']:11.1e} {r['gap_dq']:9.1e} {r['worst_best']:9.1e} "
              f"{r['gap_osqp']:9.1e} {r['viol']:10.1e} {r['row_viol']:9.1e} {r['viol_qp']:8.1e} "
              f"{r['not_optimal']:4d} {r['daqp_not_optimal']:9d} {r['iters']:5.2f} {r['daqp_iters']:7.2f} "
              f"{r['active_bounds']:8.2f}")
    print("  vs quadprog / DAQP: max |gap| over the run; vs best: max of (ours - f*) / max(1, |f*|), f* the\n"
          "  best feasible oracle point (the pass criterion, as in tests/python/test_allocation_oracles.py);\n"
          "  OSQP 1e-9 + polish: sanity check only, on a subset; bound viol: max over x of ours (absolute);\n"
          "  row viol: max (Ax - b) / max(1, |b|); qp viol: quadprog's; DAQP at its default primal_tol 1e-6,\n"
          "  its points compared only where it reports optimal (DAQP !opt: how often it does not);\n"
          "  iter: active-set changes per solve (mean); at bound: variables at a bound per solve (mean)")
    print()
    print(f"Servo polygon ({POLYGON_SIDES} sides): worst-case loss of reach 1 - cos(pi/{POLYGON_SIDES}) = "
          f"{1 - math.cos(math.pi / POLYGON_SIDES):.5f}")
    for r in rows:
        if r["n_active_edges"]:
            print(f"  {r['case']:22} measured radial loss over the run: max {r['loss']:.5f} "
                  f"({r['n_active_edges']} active polygon edges)")
        elif any(m > 0 for m in r["m"]):
            print(f"  {r['case']:22} no polygon edge active over the run")
    print()
    for r in rows:
        if r["daqp_bad_flags"]:
            print(f"  DAQP exit flags other than optimal on {r['case']}: {', '.join(r['daqp_bad_flags'])} "
                  f"({r['daqp_not_optimal']} problems)")
    def goal_text(label: str, missed: list[str]) -> str:
        met = len(rows) - len(missed)
        return (f"{label} {met}/{len(rows)} cases" + ("" if not missed else f" (MISSED: {', '.join(missed)})"))
    print(f"summary: oracle agreement {'OK' if ok_gap else 'FAILED'}; DAQP goals over {repeats} run(s): "
          f"{goal_text('faster', goals['faster'])}; {goal_text('within 1.2x in every run', goals['1.2x'])}; "
          f"{goal_text('p99 below', goals['p99'])}")
    return 0 if ok_gap else 1


if __name__ == "__main__":
    sys.exit(main())
