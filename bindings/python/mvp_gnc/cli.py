"""The ``mvp-gnc`` command line. Every subcommand lives with the module that owns its concern and
registers itself with that module's ``register(subparsers)`` (the table ``COMMANDS``); this module
builds the parser from them, runs the command and turns its errors into messages. The output
helpers the commands share (``write_outputs``, ``file_text``) live here too."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Callable, Sequence

from . import __version__, _core
from ._core.core import ConfigError
from .describe import figure


def file_text(path: Path) -> str:
    """``path`` as a command prints it among the files it wrote, with its size when >= 0.1 MB."""
    size = path.stat().st_size
    return f"{path} ({figure(size / 1e6, 'MB')})" if size >= 1e5 else f"{path}"


def write_outputs(out: Path, steps: list, progress: bool = True) -> list[Path]:
    """Runs ``(name, write(path))`` for each output file under ``out``, with a tqdm line on stderr
    naming the file being written (the CSV of a long run takes seconds); returns the files written
    (a writer that returns None, e.g. Parquet without pyarrow, wrote nothing)."""
    from tqdm import tqdm

    files = []
    with tqdm(steps, desc="writing", unit="file", disable=not progress, leave=False,
              file=sys.stderr) as bar:
        for name, write in bar:
            bar.set_postfix_str(str(out / name))
            result = write(out / name)
            if isinstance(result, list):
                files += [Path(r) for r in result]
            elif result is not None and (out / name).exists():
                files.append(out / name)
    return files


#: Every command, in the order ``mvp-gnc --help`` lists them: (the commands, the module that owns
#: and registers them with its ``register(subparsers)``, whether this build has the part of the
#: C++ core they need (None: the core alone), what that part needs). When the part is off, or the
#: module cannot be imported (a Python package it imports is missing), the commands are still
#: listed and each says what is missing when it runs: none goes silently missing.
COMMANDS: list[tuple[tuple[str, ...], str, Callable[[], bool] | None, str]] = [
    (("check",), ".describe", None, ""),
    (("step",), ".step_cli", None, ""),
    (("sim",), ".sim_cli", None, ""),
    (("nav-fixes",), ".analysis.navigation_data", None, ""),
    (("nav-drift",), ".analysis.nav_drift", None, ""),
    (("nav-consistency",), ".analysis.nav_consistency", None, ""),
    (("campaign",), ".campaign", None, ""),
    (("fit-thrust", "calibrate-sensors", "calibration-mission", "align-tracks"), ".calibration.cli",
     lambda: bool(getattr(_core, "HAVE_CALIBRATION", False)), "Ceres (Debian: libceres-dev)"),
    (("excite", "identify"), ".tuning.cli",
     lambda: bool(getattr(_core, "HAVE_TUNING", False)), "Ceres (Debian: libceres-dev)"),
    (("tune",), ".tuning.tune_cli",
     lambda: bool(getattr(_core, "HAVE_TUNING", False)) and bool(getattr(_core.tuning, "HAVE_AUTOTUNE", False)),
     "Ceres and NLopt (Debian: libceres-dev, libnlopt-cxx-dev)"),
    (("color-correct",), ".analysis.colour_cli",
     lambda: bool(getattr(_core, "HAVE_IMAGING", False)), "OpenCV (Debian: libopencv-imgproc-dev and friends)"),
    (("mosaic",), ".analysis.mosaic_cli",
     lambda: bool(getattr(_core, "HAVE_IMAGING", False)) and hasattr(_core.imaging, "build_mosaic"),
     "OpenCV and Ceres (Debian: libopencv-stitching-dev, libceres-dev)"),
]

#: The pip name of a Python package where it differs from the name it is imported as.
_PIP_NAMES = {"dask": "distributed", "yaml": "PyYAML", "cv2": "opencv-python"}


def log_outputs(log, csv: bool) -> list:
    """The ``write_outputs`` steps of a run's log, as ``mvp-gnc sim`` and ``mvp-gnc step`` write
    it: log.parquet, and log.csv too with ``csv`` (their ``--csv``) or instead when pyarrow is not
    installed (the Parquet writer then writes nothing)."""
    import importlib.util

    steps = [("log.parquet", lambda p: log.to_parquet(p))]
    if csv or importlib.util.find_spec("pyarrow") is None:
        steps.append(("log.csv", lambda p: log.to_csv(p)))
    return steps


def missing_package(err: ImportError) -> str | None:
    """The Python package outside mvp_gnc that ``err`` says could not be imported (``pyarrow`` for
    ``pyarrow.parquet``), or None for an import error of mvp_gnc's own (a bug, shown as it is)."""
    name = (getattr(err, "name", None) or "").split(".")[0]
    return None if not name or name == __package__ else name


def _needs_package(name: str) -> str:
    pip = _PIP_NAMES.get(name, name)
    return (f"needs the Python package {name}, which is not installed (pip install -r "
            f"requirements/test.txt, or that package alone{': pip install ' + pip if pip != name else ''})")


def _unavailable(command: str, why: str) -> Callable[[argparse._SubParsersAction], None]:
    """A stand-in for ``command`` when this installation cannot run it: listed in ``--help``, and
    when run an error saying ``why`` (exit 1)."""

    def run(args: argparse.Namespace) -> int:
        print(f"error: mvp-gnc {command} {why}", file=sys.stderr)
        return 1

    def register(sub: argparse._SubParsersAction) -> None:
        p = sub.add_parser(command, help=f"(unavailable here: {why.split(';')[0]})",
                           description=f"mvp-gnc {command} {why}")
        p.add_argument("args", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
        p.set_defaults(func=run)
    return register


def _registrars() -> list[Callable[[argparse._SubParsersAction], None]]:
    import importlib

    registrars: list[Callable[[argparse._SubParsersAction], None]] = []
    for commands, module, available, needs in COMMANDS:
        why = None
        if available is not None and not available():
            why = (f"needs mvp_gnc built with {needs}; this build has it off (bash scripts/setup.sh "
                   "installs the Debian packages and rebuilds)")
        else:
            try:
                registrars.append(importlib.import_module(module, __package__).register)
            except ImportError as err:  # a Python package that the commands' module imports
                why = _needs_package(missing_package(err) or err.name or str(err))
        if why:
            registrars += [_unavailable(c, why) for c in commands]
    return registrars


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mvp-gnc",
        description="mvp-gnc: guidance, navigation and control for AUVs. SI units, radians, "
        "NED world frame, FRD body frame.")
    parser.add_argument("--version", action="version", version=f"mvp-gnc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for register in _registrars():
        register(sub)
    return parser


_NEGATIVE_LIST = re.compile(r"^-\d[\d.eE+-]*(,[-+]?[\d.eE+-]+)+$")


def _attach_negative_lists(argv: Sequence[str]) -> list[str]:
    """``--flag -5,5`` -> ``--flag=-5,5``: argparse takes a value that starts with '-' for an option
    unless it is one plain negative number; comma lists (--command-range, --current) need this."""
    out: list[str] = []
    for a in argv:
        if out and out[-1].startswith("--") and "=" not in out[-1] and _NEGATIVE_LIST.match(a):
            out[-1] = f"{out[-1]}={a}"
        else:
            out.append(a)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(_attach_negative_lists(sys.argv[1:] if argv is None else list(argv)))
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except ConfigError as err:  # a bad file met by any subcommand: the message, never a traceback
        print(f"error: {err}", file=sys.stderr)
        return 1
    except (ValueError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    except ImportError as err:  # an optional package the command imports when it needs it
        package = missing_package(err)
        if package is None:
            raise
        print(f"error: mvp-gnc {args.command} {_needs_package(package)}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
