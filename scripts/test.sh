#!/usr/bin/env bash
# All the tests: set up (reusing build/py), then the C++ suite with ctest (GoogleTest, the install +
# find_package consumer test, benchmark smoke runs) and the Python suite with pytest.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
bash scripts/setup.sh || exit 1
export MPLBACKEND=Agg
status=0
echo "== C++ tests (ctest)"
ctest --test-dir build/py --output-on-failure -j2 || status=1
echo "== Python tests (pytest)"
"$PY" -m pytest tests/python -q -p no:cacheprovider
rc=$?
# pytest exits 5 when it collected nothing: that is a failure here, not a pass.
[ $rc -eq 0 ] || status=1
exit $status
