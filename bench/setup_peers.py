#!/usr/bin/env python3
"""One-time set-up of the compiled bench peers (scripts/setup.sh runs it; idempotent).

DAQP's C API peer of bench_qp_replay (bench/daqp/daqp_replay.c) is compiled against the C sources of
DAQP's PyPI source distribution, at the version pinned in requirements/constraints.txt (the same pin
as the `daqp` Python package the oracle tests use), checked against the SHA-256 below:

1. ``pip download --no-binary daqp --no-deps daqp==<pin>`` into build/bench-peers/ (only DAQP itself
   comes as source: the build tools pip uses to read the sdist's metadata, setuptools, wheel and
   Cython, come as wheels; nothing else is built);
2. the tarball is unpacked there, refusing links and paths outside it;
3. ``cc -O2 -std=c99`` (no -march=native) builds build/bench-peers/daqp_replay-<pin>.

A second run finds the executable newer than its driver and sources and does nothing (well under a
second). bench/run_allocation_bench.py only uses the prebuilt executable (peer_path() below) and
stops with a message naming this step when it is missing or stale; no test builds or downloads it.

    python bench/setup_peers.py [--peers-dir DIR]     (default build/bench-peers)
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
DEFAULT_PEERS_DIR = REPO / "build" / "bench-peers"
CONSTRAINTS = REPO / "requirements" / "constraints.txt"
DRIVER = HERE / "daqp" / "daqp_replay.c"
# SHA-256 of each DAQP sdist this set-up accepts (the pin itself lives in constraints.txt).
DAQP_SDIST_SHA256 = {
    "0.11.0": "2f27baf18d2acca14186498e651b34e0bed455627e777d3fd8ba655e7e40f920",
}
SETUP_HINT = "bash scripts/setup.sh (its bench-peer step: python bench/setup_peers.py)"


def pinned_version(package: str) -> str:
    """The `package==X` pin of requirements/constraints.txt."""
    for line in CONSTRAINTS.read_text().splitlines():
        name, sep, ver = line.split("#")[0].strip().partition("==")
        if sep and name.strip().lower() == package:
            return ver.strip()
    raise SystemExit(f"{CONSTRAINTS}: no pin `{package}==...`")


def daqp_version() -> str:
    return pinned_version("daqp")


def peer_path(peers_dir: Path) -> Path:
    """Where the DAQP replay executable of the pinned version is built."""
    return Path(peers_dir) / f"daqp_replay-{daqp_version()}"


def peer_problem(peers_dir: Path) -> str | None:
    """None when the prebuilt peer is usable; otherwise what is wrong, naming the set-up step."""
    exe = peer_path(peers_dir)
    if not exe.exists():
        return f"{exe}: the DAQP replay peer is not built; run {SETUP_HINT}"
    if exe.stat().st_mtime < DRIVER.stat().st_mtime:
        return f"{exe}: older than {DRIVER.relative_to(REPO)}; run {SETUP_HINT} to rebuild it"
    return None


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as fp:
        for chunk in iter(lambda: fp.read(1 << 16), b""):
            h.update(chunk)
    return h.hexdigest()


def safe_extract(tf: tarfile.TarFile, dest: Path) -> None:
    """Extracts a tarball refusing members that would land outside ``dest`` or are links/devices.

    Python 3.11.4+ has this as ``filter="data"``; Debian 12's 3.11.2 does not.
    """
    if hasattr(tarfile, "data_filter"):
        tf.extractall(dest, filter="data")
        return
    root = dest.resolve()
    for m in tf.getmembers():
        target = (dest / m.name).resolve()
        if not (m.isfile() or m.isdir()) or (target != root and root not in target.parents):
            raise RuntimeError(f"{tf.name}: refusing to extract {m.name!r}")
    tf.extractall(dest)


def build_daqp(peers: Path) -> Path:
    version = daqp_version()
    expected = DAQP_SDIST_SHA256.get(version)
    if expected is None:
        raise SystemExit(f"daqp=={version} (requirements/constraints.txt): no SHA-256 recorded in "
                         f"{Path(__file__).name} (DAQP_SDIST_SHA256); add the sdist's hash")
    exe = peer_path(peers)
    if peer_problem(peers) is None:
        print(f"  {exe.relative_to(REPO) if exe.is_relative_to(REPO) else exe}: up to date")
        return exe
    peers.mkdir(parents=True, exist_ok=True)
    tarball = peers / f"daqp-{version}.tar.gz"
    if not tarball.exists():
        print(f"  downloading the daqp=={version} source distribution")
        subprocess.run([sys.executable, "-m", "pip", "download", "--quiet", "--disable-pip-version-check",
                        "--no-deps", "--no-binary", "daqp", "-c", str(CONSTRAINTS),
                        f"daqp=={version}", "-d", str(peers)], check=True)
    got = sha256(tarball)
    if got != expected:
        tarball.unlink()
        raise SystemExit(f"{tarball}: SHA-256 = {got}: expected {expected} (daqp=={version}); removed")
    src = peers / f"daqp-{version}"
    if not (src / "csrc" / "src").is_dir():
        with tarfile.open(tarball) as tf:
            safe_extract(tf, peers)
    csrc = src / "csrc"
    sources = sorted(str(p) for p in (csrc / "src").glob("*.c"))
    if not sources:
        raise SystemExit(f"{csrc / 'src'}: no C sources in the daqp=={version} sdist")
    cc = os.environ.get("CC") or shutil.which("cc") or "gcc"
    tmp = exe.with_suffix(".tmp")
    subprocess.run([cc, "-O2", "-std=c99", "-o", str(tmp), str(DRIVER), *sources,
                    f"-I{csrc / 'include'}", "-lm"], check=True)
    tmp.replace(exe)  # never a half-written peer under the final name
    print(f"  built {exe}")
    return exe


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--peers-dir", default=str(DEFAULT_PEERS_DIR),
                    help="where the peers are built (default build/bench-peers)")
    args = ap.parse_args(argv)
    build_daqp(Path(args.peers_dir).resolve())
    return 0


if __name__ == "__main__":
    sys.exit(main())
