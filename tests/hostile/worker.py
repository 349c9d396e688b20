"""Runs corpus inputs through the Python loaders and the CLI in-process, one JSON line per input.

    python tests/hostile/worker.py OUT_DIR FILE...

Before each input it prints {"start": name} (flushed), so that a crash names the input it died on.
Each result: {"name", "kind", "load": "ok" | "ConfigError" | "<other exception type>",
"load_message", "cli_rc", "cli_stderr", "cli_traceback": bool}.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
import traceback
from pathlib import Path

import mvp_gnc
from mvp_gnc import cli, missions


def load(kind: str, path: Path) -> tuple[str, str]:
    try:
        if kind == "vehicle":
            mvp_gnc.load_vehicle(path)
        else:
            # A mission's behaviors are checked against the registry when its helm is built.
            m = missions.load_mission(path)
            m.build_helm(m.vehicle())
        return "ok", ""
    except mvp_gnc.ConfigError as err:
        return "ConfigError", str(err)
    except Exception as err:  # noqa: BLE001 - any other exception is the finding
        return type(err).__name__, "".join(traceback.format_exception(err))


def run_cli(kind: str, path: Path, out: Path) -> tuple[int, str, bool]:
    argv = ["check", str(path)] if kind == "vehicle" else \
        ["sim", str(path), "--out", str(out), "--duration", "1", "--no-plots"]
    err, std = io.StringIO(), io.StringIO()
    tb = False
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(std):
        try:
            rc = cli.main(argv)
        except SystemExit as e:
            rc = int(e.code) if isinstance(e.code, int) else 2
        except Exception:  # noqa: BLE001 - a traceback the user would see
            traceback.print_exc()
            tb, rc = True, -1
    return rc, err.getvalue(), tb


def main() -> None:
    out = Path(sys.argv[1])
    for name in sys.argv[2:]:
        path = Path(name)
        kind = "mission" if path.name.startswith("mission") else "vehicle"
        print(json.dumps({"start": path.name}), flush=True)
        status, message = load(kind, path)
        rc, stderr, tb = run_cli(kind, path, out / path.stem)
        print(json.dumps({"name": path.name, "kind": kind, "load": status, "load_message": message,
                          "cli_rc": rc, "cli_stderr": stderr, "cli_traceback": tb}), flush=True)


if __name__ == "__main__":
    main()
