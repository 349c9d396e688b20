#!/usr/bin/env bash
# Builds the libFuzzer targets (needs clang and its runtime: apt-get install clang libclang-rt-dev,
# or clang-14 libclang-rt-14-dev on Debian 12) and runs each for a bounded number of inputs (or
# time), seeded with the examples and the hostile corpus. Prints, per target, the inputs executed
# and the findings (crash-*, timeout-*, oom-* files); exits 1 if any. Not part of CI.
#   bash tests/fuzz/run.sh [RUNS=1000000] [MAX_SECONDS=1800]
#   FUZZ_TARGETS="operator_channel" bash tests/fuzz/run.sh     # some targets only
#   FUZZ_TIMEOUT=60 bash tests/fuzz/run.sh                    # seconds one input may take (10):
#                                                              # libFuzzer's clock is the wall's,
#                                                              # so give more on a busy machine
# A slow-unit-* file (an input over 10 s) is kept for a look but is not a finding.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
RUNS="${1:-1000000}"
MAX_S="${2:-1800}"
CLANG="${CXX_FUZZ:-$(command -v clang++ || command -v clang++-14)}"
[ -n "$CLANG" ] || { echo "run.sh: no clang++ (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
BUILD=build/fuzz
cmake -S tests/fuzz -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER="$CLANG" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null || exit 2
TARGETS="${FUZZ_TARGETS:-vehicle_yaml mission_yaml thrust_curve mcu_lines links_yaml operator_channel nmea vectornav a50}"
cmake --build "$BUILD" -j"${MVP_JOBS:-2}" --target $(for t in $TARGETS; do printf 'fuzz_%s ' "$t"; done) || exit 2
WORK="$BUILD/work"
mkdir -p "$WORK"
python3 tests/hostile/generate.py "$WORK/hostile" >/dev/null
findings=0
for target in $TARGETS; do
  corpus="$WORK/corpus_$target"
  rm -rf "$WORK/findings_$target"
  mkdir -p "$corpus" "$WORK/findings_$target"
  case $target in
    vehicle_yaml) cp examples/*/vehicle.yaml "$corpus/" 2>/dev/null; cp "$WORK"/hostile/vehicle_*.yaml "$corpus/" ;;
    mission_yaml) cp examples/*/survey.yaml "$corpus/" 2>/dev/null; cp "$WORK"/hostile/mission_*.yaml "$corpus/" ;;
    links_yaml) cp examples/*/links*.yaml "$corpus/" 2>/dev/null ;;
    operator_channel) cp tests/fuzz/corpus/operator_channel/* "$corpus/" ;;
    mcu_lines) printf '$PWMC,3,-0.250*%s\r\n$PWMR,1,3.000,0,1*%s\r\n' 00 00 >"$corpus/lines" ;;
    nmea|vectornav|a50) cp tests/fuzz/corpus/$target/* "$corpus/" ;;
  esac
  start=$(date +%s)
  "$BUILD/fuzz_$target" "$corpus" -runs="$RUNS" -max_total_time="$MAX_S" -max_len=65536 \
    -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -artifact_prefix="$WORK/findings_$target/" -print_final_stats=1 \
    >"$WORK/$target.log" 2>&1
  rc=$?
  secs=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$WORK/$target.log" | tail -1)
  found=$(find "$WORK/findings_$target" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  findings=$((findings + found))
  echo "fuzz $target: ${execs:-?} inputs in ${secs} s, exit $rc, findings $found ($WORK/findings_$target)"
done
[ "$findings" -eq 0 ]
