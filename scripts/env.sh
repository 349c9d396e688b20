# Sourced by the scripts: picks the Python to use and the build settings shared by every command,
# so that the demo and the tests reuse one build (build/py) and nothing compiles twice.
MVP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$MVP_ROOT"
PY="${PYTHON:-python3}"
SYSTEM_PY="$PY"
MVP_NEED_VENV=0
# A Debian system Python refuses pip installs (PEP 668): use a project venv there (setup.sh
# creates it once python3-venv is installed). No python3 at all means a bare Debian, whose python3
# setup.sh installs (python3-venv pulls it in): a venv again.
mvp_externally_managed() {
  "$1" -c 'import sys, sysconfig, os; sys.exit(0 if os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")) else 1)' 2>/dev/null
}
if [ -z "${VIRTUAL_ENV:-}" ] && [ -z "${PYTHON:-}" ] && \
   { ! command -v "$PY" >/dev/null 2>&1 || mvp_externally_managed "$PY"; }; then
  MVP_NEED_VENV=1
  PY="$MVP_ROOT/.venv/bin/python"
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
MVP_BUILD_DIR=build/py
MVP_PIP_BUILD_ARGS=(--no-build-isolation -c requirements/constraints.txt
  --config-settings=build-dir="$MVP_BUILD_DIR"
  --config-settings=cmake.define.MVP_BUILD_TESTS=ON
  --config-settings=cmake.define.MVP_REQUIRE_ALL=ON)
