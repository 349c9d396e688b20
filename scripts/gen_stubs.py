"""Regenerates the type stubs of the compiled module (bindings/python/mvp_gnc/_core/*.pyi: the root
and one per submodule) with pybind11-stubgen, with numpy.typing types where the bindings take or
give arrays (see ARRAY_PARAMETERS). Run after changing a binding:  python scripts/gen_stubs.py
tests/python/test_stubs.py fails when the committed stubs differ from what this script writes."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "bindings" / "python" / "mvp_gnc" / "_core"


# Parameters the bindings take as numpy arrays (as py::object, to check the shape themselves and
# name the argument in the error): pybind11-stubgen can only see `object` and writes typing.Any. They
# accept anything numpy converts (lists, tuples, arrays), which is numpy.typing.ArrayLike; the
# shape, unit and frame of each are in its docstring. Names used for other things (a mode, a DOF, a
# thruster name or index, a callback) are not listed and stay typing.Any.
ARRAY_PARAMETERS = frozenset("""
    A H achieved angles_rad angular_rate_rad_s attitude attitude_rate_rad_s attitude_rpy_rad
    attitude_std_rad attitude_time_s attitudes b command commands covariance_m2 current
    current_ned_m_s depth_lever_arm_m depth_m depth_time_s dvl_mount_position_m dvl_mount_rpy_rad
    dvl_rpy_rad dvl_time_s dvl_velocity_m_s f force_N frame_i frame_j gains geodetic
    gps_lever_arm_m image initial_angles_rad initial_attitude_std_rad initial_position_std_m
    initial_velocity_std_m_s lb mag_field_T mag_hard_iron_T mag_mount_rpy_rad mag_rpy_rad mag_soft_iron
    mag_time_s ned_m position position_m position_std_m previous_forces_N
    prior_ij quaternion_wxyz rotation rpy rpy_rad servo_angles_rad servo_setpoints setpoint
    specific_force_m_s2 state std_m_s std_rad tau_desired time_s ub valid velocity_m_s
    velocity_std_m_s voltage_V wrenches
""".split())
# Functions that return a float for a float and an array for an array (py::object in C++).
SCALAR_OR_ARRAY = ("force", "slope", "wrap_angle")


def _numpy_types(text: str) -> str:
    """typing.Any where the binding takes or gives arrays -> numpy.typing types."""
    names = "|".join(sorted(ARRAY_PARAMETERS))
    text = re.sub(rf"([(, ])({names}): typing\.Any\b", r"\1\2: numpy.typing.ArrayLike", text)
    text = text.replace("numpy.ndarray[typing.Any, numpy.dtype[typing.Any]]",
                        "numpy.typing.NDArray[typing.Any]")
    funcs = "|".join(SCALAR_OR_ARRAY)
    text = re.sub(rf"(def (?:{funcs})\(.*\)) -> typing\.Any:",
                  r"\1 -> numpy.typing.NDArray[numpy.float64] | float:", text)
    for module in ("numpy", "numpy.typing"):
        if f"{module}." in text and f"\nimport {module}\n" not in text:
            text = _add_import(text, module)
    return text


def _add_import(text: str, module: str) -> str:
    """`import module` in the sorted block of plain imports at the top of a stub (a submodule's stub
    has no numpy import of its own when only the typing.Any above became numpy.typing)."""
    lines = text.split("\n")
    imports = [i for i, line in enumerate(lines) if line.startswith("import ")]
    at = next((i for i in imports if lines[i] > f"import {module}"), imports[-1] + 1 if imports else
              next(i for i, line in enumerate(lines) if line.startswith("from __future__")) + 1)
    lines.insert(at, f"import {module}")
    return "\n".join(lines)


def generate(out_dir: Path) -> Path:
    subprocess.run([sys.executable, "-m", "pybind11_stubgen", "mvp_gnc._core", "-o", str(out_dir),
                    "--numpy-array-use-type-var", "--ignore-invalid-expressions", ".*"],
                   check=True, capture_output=True, text=True)
    core = out_dir / "mvp_gnc" / "_core"
    for stub in core.glob("*.pyi"):
        stub.write_text(_numpy_types(stub.read_text()))
    return core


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
