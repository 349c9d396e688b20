#!/usr/bin/env python3
"""Fails on any C++ include that goes up or sideways in the module layering.

The vehicle modules, lowest first (a module may include only the modules on rows below its own; the
modules on one row may not include each other):

    core < actuators < config < sensors < {allocation, control, navigation, guidance, simulation} < runtime

The offline tools (calibration, reference, tuning, imaging) may include any vehicle module, and no vehicle
module may include them; tuning sits above calibration (it shares calibration's robust-loss choice),
the other tools do not include each other. Runtime holds both loops: the vehicle's (VehicleLoop and
the vehicle program, in the vehicle library mvp::core) and the simulated ones (SimulatedLoop and the
simulated motor board and sensors, in mvp::simulation, above simulation); only their files (SIMULATED_RUNTIME)
may include simulation, or their headers. Scans ``#include "mvp/<module>/..."`` in cpp/include/mvp/<module>/ and cpp/src/<module>/
(tests and bindings may include anything). Prints one line per violation,
``file:line: module A includes module B (not below it)``, and exits 1 if there is any.

Usage: check_layering.py [REPO_ROOT]   (default: the folder above this script)
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

# Rank of each vehicle module: a module may include only modules of a strictly lower rank.
RANKS = {
    "core": 0,
    "actuators": 1,
    "config": 2,
    "sensors": 3,
    "allocation": 4,
    "control": 4,
    "navigation": 4,
    "guidance": 4,
    "simulation": 4,
    "runtime": 5,
}
# Offline tools: above every vehicle module; nothing in the vehicle build includes them.
TOOLS = {"calibration", "reference", "tuning", "imaging"}
TOOL_RANK = max(RANKS.values()) + 1
# Tools that may include other tools: tool -> the tools below it.
TOOLS_BELOW = {"tuning": {"calibration"}}

# The runtime files that belong to the simulation library rather than the vehicle's.
SIMULATED_RUNTIME = {"simulated_loop.hpp", "simulated_loop.cpp", "simulated_board.hpp", "simulated_board.cpp",
                     "simulated_sensors.hpp", "simulated_sensors.cpp"}

INCLUDE = re.compile(r'^\s*#\s*include\s*"mvp/([A-Za-z0-9_]+)/([^"]*)"')


def rank(module: str) -> int | None:
    if module in RANKS:
        return RANKS[module]
    if module in TOOLS:
        return TOOL_RANK
    return None


def violations(root: Path) -> list[str]:
    out: list[str] = []
    for base in (root / "cpp" / "include" / "mvp", root / "cpp" / "src"):
        if not base.is_dir():
            continue
        for path in sorted(base.rglob("*")):
            if path.suffix not in {".hpp", ".h", ".cpp", ".cc"} or not path.is_file():
                continue
            module = path.relative_to(base).parts[0]
            rel = path.relative_to(root).as_posix()
            own = rank(module)
            if own is None:
                out.append(f"{rel}:1: module {module} is not in the layering (scripts/check_layering.py)")
                continue
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                vehicle_runtime = module == "runtime" and path.name not in SIMULATED_RUNTIME
                if vehicle_runtime and (m.group(1) == "simulation" or
                                        (m.group(1) == "runtime" and Path(m.group(2)).name in SIMULATED_RUNTIME)):
                    out.append(f"{rel}:{number}: vehicle runtime file includes {m.group(1)}/{m.group(2)} "
                               "(only the simulated loop may)")
                    continue
                if m.group(1) == module:
                    continue
                other = m.group(1)
                theirs = rank(other)
                tool_ok = other in TOOLS_BELOW.get(module, set())
                if theirs is None or (not tool_ok and (theirs >= own or (other in TOOLS and module in TOOLS))):
                    out.append(f"{rel}:{number}: module {module} includes module {other} (not below it)")
    return out


def main(argv: list[str]) -> int:
    root = Path(argv[1]) if len(argv) > 1 else Path(__file__).resolve().parent.parent
    found = violations(root)
    for v in found:
        print(v)
    if found:
        print(f"{len(found)} layering violation(s)", file=sys.stderr)
        return 1
    print("layering: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
