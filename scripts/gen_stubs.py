"""Regenerates the type stubs of the compiled module (bindings/python/mvp_gnc/_core/*.pyi) with
pybind11-stubgen. Run after changing a binding:  python scripts/gen_stubs.py
tests/python/test_stubs.py fails when the committed stubs differ from what this script writes."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "bindings" / "python" / "mvp_gnc" / "_core"


def generate(out_dir: Path) -> Path:
    subprocess.run([sys.executable, "-m", "pybind11_stubgen", "mvp_gnc._core", "-o", str(out_dir),
                    "--numpy-array-use-type-var", "--ignore-invalid-expressions", ".*"],
                   check=True, capture_output=True, text=True)
    return out_dir / "mvp_gnc" / "_core"


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        produced = generate(Path(tmp))
        if TARGET.exists():
            shutil.rmtree(TARGET)
        shutil.copytree(produced, TARGET)
    print(f"wrote {TARGET.relative_to(ROOT)}: {', '.join(sorted(p.name for p in TARGET.iterdir()))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
