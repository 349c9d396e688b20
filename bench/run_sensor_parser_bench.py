"""Parse throughput of the navigation sensors' formats: mvp-vehicle's NMEA 0183 and DVL A50 parsers
(bench_sensor_parsers, C++) beside pynmea2 and Python's json on the same bytes, in the same run.

    python bench/run_sensor_parser_bench.py [--build build/py] [--seconds 3]

Each side parses every line of the same files (the C++ bench writes them): the C++ side cuts the
stream with the drivers' line assembler and parses each line (checksum, fields, ranges); pynmea2
parses each line with its checksum check; json.loads decodes each A50 report (and only decodes:
no field checks), so the peers do less than the drivers do."""
from __future__ import annotations

import argparse
import importlib.metadata
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _rate(lines: list[str], nbytes: int, parse, seconds: float) -> tuple[float, int]:
    passes = 0
    t0 = time.perf_counter()
    ok = 0
    while True:
        for line in lines:
            ok += parse(line)
        passes += 1
        elapsed = time.perf_counter() - t0
        if elapsed >= seconds:
            break
    return nbytes * passes / 1e6 / elapsed, ok // passes


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=str(ROOT / "build" / "py"))
    ap.add_argument("--seconds", type=float, default=3.0)
    args = ap.parse_args(argv)
    exe = Path(args.build) / "bench" / "bench_sensor_parsers"
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([str(exe), "--write", tmp], check=True, capture_output=True)
        nmea_path, a50_path = Path(tmp) / "nmea.txt", Path(tmp) / "a50.jsonl"
        cxx = subprocess.run([str(exe), "--nmea", str(nmea_path), "--a50", str(a50_path), "--seconds",
                              str(args.seconds)], check=True, capture_output=True, text=True).stdout
        print(cxx, end="")
        nmea_bytes = nmea_path.read_bytes()
        a50_bytes = a50_path.read_bytes()
    nmea_lines = nmea_bytes.decode().splitlines()
    a50_lines = a50_bytes.decode().splitlines()
    try:
        import pynmea2
    except ImportError:
        print("pynmea2: not installed (pip install -c requirements/constraints.txt pynmea2)")
    else:
        def parse_nmea(line: str) -> int:
            try:
                pynmea2.parse(line, check=True)
                return 1
            except pynmea2.ParseError:
                return 0
        rate, ok = _rate(nmea_lines, len(nmea_bytes), parse_nmea, args.seconds)
        print(f"nmea (pynmea2 {importlib.metadata.version('pynmea2')}, Python {sys.version.split()[0]}): {rate:.1f} MB/s "
              f"({len(nmea_lines)} lines, {ok} parsed)")
    rate, ok = _rate(a50_lines, len(a50_bytes), lambda line: isinstance(json.loads(line), dict), args.seconds)
    print(f"a50 (Python json.loads, Python {sys.version.split()[0]}): {rate:.1f} MB/s ({len(a50_lines)} lines, {ok} parsed)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
