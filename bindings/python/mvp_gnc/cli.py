"""The ``mvp-gnc`` command line. Each subcommand lives with the module that owns its concern and
registers itself here with ``register(subparsers)``."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Callable, Sequence

from . import __version__
from ._core import ConfigError, load_vehicle
from .describe import format_vehicle, vehicle_summary


def _check(args: argparse.Namespace) -> int:
    try:
        vehicle = load_vehicle(args.vehicle)
    except ConfigError as err:
        issues = getattr(err, "issues", None) or [str(err)]
        print(f"{args.vehicle}: {len(issues)} error(s)", file=sys.stderr)
        for issue in issues:
            print(f"  {issue}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(vehicle_summary(vehicle), indent=2))
    else:
        print(format_vehicle(vehicle))
        n = len(vehicle.warnings)
        print(f"OK: {args.vehicle} is a valid vehicle" + (f" ({n} warning(s))" if n else ""))
    return 0


def _register_check(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("check", help="validate a vehicle YAML and describe it",
                       description="Validate a vehicle file strictly and print a summary: "
                       "thrusters and their poses in the body frame (FRD about the CG), limits, "
                       "the force range each thrust curve can give, control modes and warnings. "
                       "Exits 1 listing every error when the file is invalid.")
    p.add_argument("vehicle", help="vehicle YAML file")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_check)


def _registrars() -> list[Callable[[argparse._SubParsersAction], None]]:
    registrars: list[Callable[[argparse._SubParsersAction], None]] = [_register_check]
    try:  # offline tools that need optional components
        from .calibration import cli as calibration_cli
    except ImportError:
        pass
    else:
        registrars.append(calibration_cli.register)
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


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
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


if __name__ == "__main__":
    sys.exit(main())
