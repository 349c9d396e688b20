"""The allocation benchmark harness (bench/run_allocation_bench.py) runs end to end, tiny: the C++
replay benches from the build tree, DAQP built from its pinned sdist, OSQP and quadprog."""

from __future__ import annotations

import subprocess
import sys

from conftest import REPO


def test_allocation_bench_smoke() -> None:
    out = subprocess.run([sys.executable, str(REPO / "bench" / "run_allocation_bench.py"), "--smoke"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    text = out.stdout
    for case in ("alpha/flight", "articulated/flight5", "bluerov2/hold6", "azimuth4+vert2/dp5",
                 "overactuated16/hold6"):
        assert text.count(case) >= 4, f"{case} missing from:\n{text}"
    assert "DAQP/ours" in text and "Full Allocator::allocate()" in text
    assert "1 - cos(pi/32) = 0.00482" in text
    assert "summary: oracle agreement OK" in text, text
