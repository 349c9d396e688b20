#!/usr/bin/env bash
# All the tests: set up (reusing build/py), then the C++ suite with ctest (GoogleTest, the install +
# find_package consumer test, benchmark smoke runs) and the Python suite with pytest.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
bash scripts/setup.sh || exit 1
export MPLBACKEND=Agg
status=0
echo "== C++ tests (ctest)"
# The ctest of the CMake that configured the build: another CMake's ctest (Debian's 3.25 beside a
# PyPI CMake 4) cannot read the generated GoogleTest discovery files and would run nothing.
CTEST="$(sed -n 's/^CMAKE_CTEST_COMMAND:INTERNAL=//p' "$MVP_BUILD_DIR/CMakeCache.txt" 2>/dev/null)"
if [ -z "$CTEST" ] || [ ! -x "$CTEST" ]; then
  echo "test.sh: no ctest recorded in $MVP_BUILD_DIR/CMakeCache.txt (CMAKE_CTEST_COMMAND)" >&2
  exit 1
fi
# --no-tests=error: a C++ stage that finds no test is a failure, not a pass.
"$CTEST" --test-dir "$MVP_BUILD_DIR" --output-on-failure --no-tests=error -j2 || status=1
echo "== Python tests (pytest)"
# On every core (pytest-xdist; MVP_TEST_WORKERS=0 runs them in this process), one test file per
# worker so that a file's module fixtures are computed once.
"$PY" -m pytest tests/python -q -p no:cacheprovider -n "${MVP_TEST_WORKERS:-auto}" --dist loadfile
rc=$?
# pytest exits 5 when it collected nothing: that is a failure here, not a pass.
[ $rc -eq 0 ] || status=1
exit $status
