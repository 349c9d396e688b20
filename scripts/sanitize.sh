#!/usr/bin/env bash
# Builds the C++ tests with AddressSanitizer and UndefinedBehaviorSanitizer (C++ only: no Python
# module, no Ceres or Ipopt tools, to keep it short on 2 cores) in build/sanitize and runs them.
# Not part of CI: run it before a release or after touching memory-sensitive code. Any report fails
# the run (halt_on_error). Prints the build and test times. docs/robustness.md has its last figures.
#   bash scripts/sanitize.sh [ctest -R pattern]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
BUILD=build/sanitize
JOBS="${MVP_JOBS:-2}"
FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1 -g"
start=$(date +%s)
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMVP_BUILD_PYTHON=OFF -DMVP_BUILD_TESTS=ON -DMVP_WITH_CERES=OFF -DMVP_WITH_IPOPT=OFF \
  -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target mvp_tests
built=$(date +%s)
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export MVP_SHARED_DATA_DIR="${MVP_SHARED_DATA_DIR:-$(pwd)/../shared/data}"
"$BUILD/tests/cpp/mvp_tests" --gtest_filter="${1:-*}" --gtest_brief=1
done_s=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((done_s - built)) s, 0 sanitizer reports"
