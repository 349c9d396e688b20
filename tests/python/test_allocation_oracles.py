"""DenseQpSolver against exact oracles: quadprog and DAQP, objective within
1e-7 · max(1, |f*|), bounds never violated by more than 1e-9, rows by more than 1e-9 · max(1, |b|);
OSQP at eps 1e-9 + polish only as a loose sanity check.

Two sets: thousands of seeded random feasible QPs (sizes of allocation problems and a little beyond,
with the degenerate kinds allocation meets: parallel thrusters, rank-deficient modes, all bounds
active, fixed variables, redundant and degenerate rows), solved cold and as warm-started sequences;
and the QPs that Allocator.allocate solves for every example and bench vehicle in every control mode,
recorded cycle by cycle (tests/oracles/qp_problems.py) and replayed warm as allocate() does.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

import mvp_gnc

from conftest import REPO

sys.path.insert(0, str(REPO / "tests" / "oracles"))
import qp_problems as qpp  # noqa: E402

import daqp  # noqa: E402  (required: the oracles are never skipped)
import quadprog  # noqa: E402

OBJ_TOL = 1e-7
BOUND_TOL = 1e-9
ROW_TOL = 1e-9


# ---------------------------------------------------------------------------------------------
# oracles

def solve_quadprog(p):
    """quadprog: min ½xᵀGx − aᵀx s.t. Cᵀx ≥ b, the first meq as equalities. Raises ValueError
    ("constraints are inconsistent") on some feasible problems with linearly dependent active rows."""
    n = p["H"].shape[0]
    lb, ub = p["lb"], p["ub"]
    eye = np.eye(n)
    fixed = lb == ub
    lo = np.isfinite(lb) & ~fixed
    hi = np.isfinite(ub) & ~fixed
    cols = [eye[:, fixed], eye[:, lo], -eye[:, hi]]
    rhs = [lb[fixed], lb[lo], -ub[hi]]
    if p["A"].shape[0]:
        cols.append(-p["A"].T)
        rhs.append(-p["b"])
    C = np.hstack(cols)
    b = np.concatenate(rhs)
    if C.shape[1] == 0:
        return quadprog.solve_qp(p["H"], -p["f"])[0]
    return quadprog.solve_qp(p["H"], -p["f"], C, b, int(fixed.sum()))[0]


def solve_daqp(p):
    n = p["H"].shape[0]
    m = p["A"].shape[0]
    A = np.ascontiguousarray(p["A"].reshape(m, n), dtype=float)
    bu = np.concatenate([np.minimum(p["ub"], 1e30), p["b"]])
    bl = np.concatenate([np.maximum(p["lb"], -1e30), np.full(m, -1e30)])
    sense = np.zeros(n + m, dtype=np.intc)
    # Tight primal tolerance; DAQP 0.11.0 then calls some degenerate vertices (an articulated
    # thruster's cone rows and X >= 0 all active at X = Y = 0) infeasible: those at its default.
    for tol in (1e-10, 1e-6):
        x, _, flag, _ = daqp.solve(np.ascontiguousarray(p["H"]), np.ascontiguousarray(p["f"]), A,
                                   bu, bl, sense.copy(), primal_tol=tol)
        if flag == 1:
            return np.asarray(x)
    raise AssertionError(f"DAQP exit flag {flag}")


def solve_osqp(p):
    import osqp
    import scipy.sparse as sp
    n = p["H"].shape[0]
    C = sp.csc_matrix(np.vstack([np.eye(n), p["A"].reshape(-1, n)]))
    lo = np.concatenate([p["lb"], np.full(p["A"].shape[0], -np.inf)])
    hi = np.concatenate([p["ub"], p["b"]])
    s = osqp.OSQP()
    s.setup(sp.csc_matrix(np.triu(p["H"])), p["f"], C, np.maximum(lo, -1e30), np.minimum(hi, 1e30),
            verbose=False, eps_abs=1e-9, eps_rel=1e-9, polishing=True, max_iter=200000)
    return s.solve(raise_error=False).x


def feasible(p, x) -> bool:
    if np.any(x < p["lb"] - BOUND_TOL) or np.any(x > p["ub"] + BOUND_TOL):
        return False
    return not p["A"].shape[0] or bool(np.all(p["A"] @ x - p["b"] <= ROW_TOL * np.maximum(1.0, np.abs(p["b"]))))


def check(p, x, refs, label):
    """x feasible, and its objective within OBJ_TOL of f*, the best objective among the oracle
    solutions that are themselves feasible (on ill-conditioned H an oracle may return a point that
    violates a row by ~1e-8 with a lower objective: it does not count). Ours may only be lower than
    f* by more than OBJ_TOL if every feasible oracle is worse (ours is then the better point)."""
    x = np.asarray(x)
    assert np.all(np.isfinite(x)), label
    assert np.all(x >= p["lb"] - BOUND_TOL) and np.all(x <= p["ub"] + BOUND_TOL), \
        f"{label}: bound violated by {qpp.violation(p, x):.2e}"
    if p["A"].shape[0]:
        excess = p["A"] @ x - p["b"]
        assert np.all(excess <= ROW_TOL * np.maximum(1.0, np.abs(p["b"]))), \
            f"{label}: row violated by {excess.max():.2e}"
    good = {k: v for k, v in refs.items() if feasible(p, v)}
    assert good, f"{label}: no oracle returned a feasible point ({list(refs)})"
    f = qpp.objective(p, x)
    name, fr = min(((k, qpp.objective(p, v)) for k, v in good.items()), key=lambda kv: kv[1])
    assert f - fr <= OBJ_TOL * max(1.0, abs(fr)), \
        f"{label}: objective {f!r} vs {name} {fr!r} (gap {(f - fr) / max(1.0, abs(fr)):.2e})"


# ---------------------------------------------------------------------------------------------
# random feasible problems

KINDS = ["generic", "parallel", "rank_deficient", "all_bounds", "fixed", "degenerate_rows"]


def random_problem(rng: np.random.Generator, kind: str):
    n = int(rng.integers(1, 17))
    m = int(rng.integers(0, 25)) if kind != "all_bounds" else int(rng.integers(0, 4))
    rows = int(rng.integers(1, 13))
    M = rng.standard_normal((rows, n))
    if kind == "parallel" and n >= 2:
        # thrusters side by side: columns that are (nearly) multiples of each other
        for j in range(1, n, 2):
            M[:, j] = M[:, j - 1] * rng.choice([1.0, -1.0, 0.5, 2.0])
    if kind == "rank_deficient":
        r = int(rng.integers(1, max(2, min(rows, n))))
        M = rng.standard_normal((rows, r)) @ rng.standard_normal((r, n))
    H = M.T @ M
    ridge = 10.0 ** rng.uniform(-9, -2) if kind in ("parallel", "rank_deficient") else 10.0 ** rng.uniform(-3, 0)
    H += ridge * max(np.max(np.diag(H)), 1e-12) * np.eye(n)
    H = 0.5 * (H + H.T)
    scale = 10.0 ** rng.uniform(-1, 2)
    f = -M.T @ (scale * rng.standard_normal(rows)) + 0.1 * scale * rng.standard_normal(n)
    width = 10.0 ** rng.uniform(-1, 1.5, size=n)
    center = rng.standard_normal(n) * width * 0.3
    lb, ub = center - width, center + width
    if kind == "generic":
        lb[rng.random(n) < 0.1] = -np.inf
        ub[rng.random(n) < 0.1] = np.inf
    if kind == "all_bounds":
        # the unconstrained optimum far outside the box in every coordinate
        target = center + np.sign(rng.standard_normal(n)) * width * 100.0
        f = -H @ target
    if kind == "fixed":
        k = rng.random(n) < 0.4
        lb[k] = ub[k] = center[k]
    # a strictly box-feasible point, rows through or above it
    t = rng.uniform(0.1, 0.9, n)
    x0 = center.copy()
    both = np.isfinite(lb) & np.isfinite(ub)
    x0[both] = lb[both] + (ub[both] - lb[both]) * t[both]
    only_lb = np.isfinite(lb) & ~np.isfinite(ub)
    only_ub = ~np.isfinite(lb) & np.isfinite(ub)
    x0[only_lb] = lb[only_lb] + 1.0
    x0[only_ub] = ub[only_ub] - 1.0
    x0 = np.where(lb == ub, lb, x0)
    A = rng.standard_normal((m, n))
    b = A @ x0 + rng.uniform(0.0, 1.0, m) * scale * 0.1
    if kind == "degenerate_rows" and m >= 2:
        # redundant scaled copies, and rows all tight at one point (primal degeneracy)
        A[1::3] = A[0::3][: len(A[1::3])] * 2.0
        b[1::3] = b[0::3][: len(b[1::3])] * 2.0
        tight = rng.random(m) < 0.3
        b[tight] = A[tight] @ x0
    return {"H": H, "f": f, "lb": lb, "ub": ub, "A": A, "b": b}


def oracles(p) -> dict:
    """DAQP always; quadprog unless it gives up on dependent active rows (counted by callers)."""
    refs = {"daqp": solve_daqp(p)}
    try:
        refs["quadprog"] = solve_quadprog(p)
    except ValueError:
        pass
    return refs


RANDOM_PER_KIND = 1500


@pytest.mark.parametrize("kind", KINDS)
def test_random_feasible_problems_cold(kind: str) -> None:
    rng = np.random.default_rng(20240 + KINDS.index(kind))
    solver = mvp_gnc.DenseQpSolver(16, 24)
    quadprog_gave_up = 0
    for i in range(RANDOM_PER_KIND):
        p = random_problem(rng, kind)
        x, status = solver.solve(p["H"], p["f"], p["lb"], p["ub"], p["A"], p["b"], False)
        assert status == mvp_gnc.QpStatus.optimal, f"{kind} #{i}: {status}"
        refs = oracles(p)
        quadprog_gave_up += "quadprog" not in refs
        check(p, x, refs, f"{kind} #{i}")
    # quadprog only fails where rows are dependent by construction
    assert quadprog_gave_up == 0 or kind == "degenerate_rows", quadprog_gave_up
    assert quadprog_gave_up < RANDOM_PER_KIND // 5


@pytest.mark.parametrize("kind", KINDS)
def test_random_sequences_warm(kind: str) -> None:
    """Allocation's pattern: H, A fixed, f, b and the bounds drifting; warm start on each step."""
    rng = np.random.default_rng(777 + KINDS.index(kind))
    for s in range(12):
        base = random_problem(rng, kind)
        n = base["H"].shape[0]
        solver = mvp_gnc.DenseQpSolver(n, max(base["A"].shape[0], 1))
        df = rng.standard_normal(n) * np.abs(base["f"]).max()
        for k in range(40):
            p = dict(base)
            p["f"] = base["f"] + np.sin(0.2 * k) * df
            shift = 0.05 * np.sin(0.3 * k)
            fixed = base["lb"] == base["ub"]
            p["lb"] = np.where(fixed, base["lb"], base["lb"] + shift)
            p["ub"] = np.where(fixed, base["ub"], base["ub"] + shift)
            x, status = solver.solve(p["H"], p["f"], p["lb"], p["ub"], p["A"], p["b"], True)
            assert status == mvp_gnc.QpStatus.optimal, f"{kind} seq {s} step {k}: {status}"
            check(p, x, oracles(p), f"{kind} seq {s} step {k}")


def test_osqp_sanity_on_random_problems() -> None:
    rng = np.random.default_rng(99)
    solver = mvp_gnc.DenseQpSolver(16, 24)
    for i in range(120):
        p = random_problem(rng, KINDS[i % 2 * 5])  # generic and degenerate rows (well conditioned)
        x, status = solver.solve(p["H"], p["f"], p["lb"], p["ub"], p["A"], p["b"], False)
        assert status == mvp_gnc.QpStatus.optimal
        xo = solve_osqp(p)
        f, fo = qpp.objective(p, x), qpp.objective(p, xo)
        # loose: OSQP's 1e-9 is on residuals, not on the objective
        assert f <= fo + 1e-5 * max(1.0, abs(fo)), f"#{i}: ours {f} vs OSQP {fo}"


# ---------------------------------------------------------------------------------------------
# the problems allocate() solves, every vehicle, every mode

VEHICLE_MODES = qpp.all_vehicle_modes()


@pytest.mark.parametrize("vehicle,mode", VEHICLE_MODES, ids=[f"{v.split('/')[-2] if v.endswith('vehicle.yaml') else v.split('/')[-1][:-5]}-{m}" for v, m in VEHICLE_MODES])
def test_recorded_allocation_problems(vehicle: str, mode: str) -> None:
    problems, _, _, _ = qpp.record(vehicle, mode, 250)
    n = problems[0]["H"].shape[0]
    m_max = max(max(p["A"].shape[0] for p in problems), 1)
    solver = mvp_gnc.DenseQpSolver(n, m_max)
    daqp_failures = 0
    for k, p in enumerate(problems):
        x, status = solver.solve(p["H"], p["f"], p["lb"], p["ub"], p["A"], p["b"], True)
        assert status == mvp_gnc.QpStatus.optimal, f"cycle {k}: {status}"
        refs = {"quadprog": solve_quadprog(p)}  # quadprog must cope here
        try:
            refs["daqp"] = solve_daqp(p)
        except AssertionError:
            # DAQP 0.11.0 reports some feasible degenerate vertices (an azimuth pod at X = Y = 0
            # with its cone rows and X >= 0 active) infeasible; quadprog is the oracle there.
            daqp_failures += 1
        check(p, x, refs, f"{vehicle} {mode} cycle {k}")
    assert daqp_failures <= 0.2 * len(problems), f"DAQP failed on {daqp_failures} problems"
    for k in range(0, len(problems), 50):  # OSQP: sanity only
        p = problems[k]
        x, _ = mvp_gnc.DenseQpSolver(n, m_max).solve(p["H"], p["f"], p["lb"], p["ub"], p["A"], p["b"], False)
        fo = qpp.objective(p, solve_osqp(p))
        assert qpp.objective(p, x) <= fo + 1e-5 * max(1.0, abs(fo))


def test_recorded_problems_are_what_allocate_solves() -> None:
    """qp_problem() before allocate() gives the QP whose solution allocate() returns."""
    vehicle = mvp_gnc.load_vehicle(str(REPO / "bench/vehicles/azimuth4_vertical2.yaml"))
    tau = qpp.tau_sequence(vehicle, "dp5", 60)
    alloc = mvp_gnc.Allocator(vehicle)
    solver = mvp_gnc.DenseQpSolver(alloc.num_columns, 64)
    for k in range(60):
        p = alloc.qp_problem(tau[k], "dp5", (0.0, 0.0, 0.0), 0.05)
        r = alloc.allocate(tau[k], "dp5", (0.0, 0.0, 0.0), 0.05)
        x, _ = solver.solve(p["H"], p["f"], p["lb"], p["ub"], p["A"], p["b"], False)
        # same optimum (the least-norm ridge leaves x itself determined only to ~1e-5 here)
        fa, fx = qpp.objective(p, r.variables), qpp.objective(p, x)
        assert abs(fa - fx) <= OBJ_TOL * max(1.0, abs(fx))
        assert feasible(p, r.variables)
