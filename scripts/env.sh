# Sourced by the scripts: picks the Python to use and the build settings shared by every command,
# so that the demo and the tests reuse one build (build/py) and nothing compiles twice.
MVP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$MVP_ROOT"
PY="${PYTHON:-python3}"
SYSTEM_PY="$PY"
MVP_NEED_VENV=0
# A Debian system Python refuses pip installs (PEP 668): use a project venv there (setup.sh
# creates it once python3-venv is installed).
if [ -z "${VIRTUAL_ENV:-}" ] && [ -z "${PYTHON:-}" ] && \
   "$PY" -c 'import sys, sysconfig, os; sys.exit(0 if os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")) else 1)'; then
  MVP_NEED_VENV=1
  PY="$MVP_ROOT/.venv/bin/python"
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
MVP_PIP_BUILD_ARGS=(--no-build-isolation -c requirements/constraints.txt
  -C build-dir=build/py
  -C cmake.define.MVP_BUILD_TESTS=ON
  -C cmake.define.MVP_REQUIRE_ALL=ON)
