#!/usr/bin/env python3
"""Writes tests/data/golden/studies_small.json: small cases of the seeded studies (nav-drift,
nav-consistency) and of the control figures, which tests/python/test_study_engine.py compares,
exactly, with the same cases run on the campaign engine's process pool.

The file in the repository was written by the studies' own per-study loops, before they ran on the
campaign engine (their modules as at aaf087b, run on the current C++ core: the EKF's fixed-size
update moved their numbers by up to 3e-10 relative; its P − W Wᵀ update and the predict on the
kinematic rows only, by up to 6.4e-10 relative, the curves' digests with them), so the test checks
that the move changed no number.
Floats are stored as JSON numbers (repr: they read back bit for bit); each run's error-vs-distance
curve as the SHA-256 of its float64 bytes.

Run from the repository root with mvp_gnc installed:  python scripts/make_study_golden.py
Regenerate only when a change of the numbers is intended, and say so in the commit.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "data" / "golden" / "studies_small.json"
ALPHA = ROOT / "examples" / "alpha" / "vehicle.yaml"

# The small cases: what the test runs again.
NAV_DRIFT = {"seeds": 2, "distance_m": 300.0, "pairs": [["tactical", "dvl_0p2"], ["mems", "a50"]],
             "paths": ["transect", "lawnmower"]}
NAV_CONSISTENCY = {"runs": 3, "duration_s": 40.0, "sample_s": 10.0}
CONTROL_STEPS = ["alpha/flight/z", "articulated_auv/flight5/yaw"]
CONTROL_CURRENTS = 1  # the first current case


def control_figures_module():
    """The control-figures study (it flies the checkout's example vehicles: run from inside it)."""
    from mvp_gnc.analysis import control_figures
    return control_figures


def _digest(a: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(a, dtype=np.float64).tobytes()).hexdigest()


def nav_drift_case(**engine) -> dict:
    from mvp_gnc.analysis import nav_drift

    summary, runs = nav_drift.study(ALPHA, seeds=NAV_DRIFT["seeds"], distance_m=NAV_DRIFT["distance_m"],
                                    pairs=[tuple(p) for p in NAV_DRIFT["pairs"]], paths=NAV_DRIFT["paths"],
                                    progress=False, **engine)
    return {"summary": [{k: (v.item() if hasattr(v, "item") else v) for k, v in row.items()}
                        for row in summary.to_dict(orient="records")],
            "runs": [{**{k: v for k, v in r.items() if k != "curve"},
                      "curve_distance_sha256": _digest(r["curve"][0]), "curve_error_sha256": _digest(r["curve"][1])}
                     for r in runs]}


def nav_consistency_case(**engine) -> dict:
    from mvp_gnc import load_vehicle
    from mvp_gnc.analysis import nav_consistency

    return nav_consistency.monte_carlo(load_vehicle(str(ALPHA)), progress=False, **NAV_CONSISTENCY, **engine)


def control_case(cf, **engine) -> dict:
    steps = [c for c in cf.STEP_CASES if c.id in CONTROL_STEPS]
    assert [c.id for c in steps] == CONTROL_STEPS, [c.id for c in cf.STEP_CASES][:5]
    currents = cf.CURRENT_CASES[:CONTROL_CURRENTS]
    step_results = cf.run_steps(steps, **engine) if engine else [cf.run_step(c) for c in steps]
    current_results = cf.run_currents(currents, **engine) if engine else [cf.run_current(c) for c in currents]
    return {"steps": {c.id: {k: float(v) for k, v in r.metrics.items()} for c, r in zip(steps, step_results)},
            "steps_state_sha256": {c.id: _digest(r.log.raw["state"]) for c, r in zip(steps, step_results)},
            "currents": {c.id: m for c, m in zip(currents, current_results)}}


def main() -> int:
    cf = control_figures_module()
    doc = {"nav_drift": nav_drift_case(), "nav_consistency": nav_consistency_case(), "control": control_case(cf)}
    GOLDEN.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {GOLDEN}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
