#!/usr/bin/env bash
# Cross-builds mvp-vehicle and the C++ tests for aarch64 (the Raspberry Pi 4's architecture) with
# Debian's cross toolchain, runs the tests and a hardware-in-the-loop survey (mvp-vehicle in front
# of the simulated motor board, with the DVL, GNSS and AHRS each behind its own protocol, lockstep
# clock: links_sensors.yaml) under qemu-aarch64, and prints how long each
# stage took. Not in CI: on a 2-core machine the build and the emulated test suite are expected to take tens of
# minutes (docs/deploy.md says what was measured).
#
#   bash scripts/cross_aarch64.sh [--no-tests] [--jobs N]
#
# What it needs, once, as root (each step is idempotent; the script does them when run as root):
#   dpkg --add-architecture arm64 && apt-get update        # so that apt-get can fetch arm64 .debs
#   apt-get install g++-aarch64-linux-gnu qemu-user        # the cross compiler, user-mode qemu
# The arm64 dependencies cannot be installed beside the host's amd64 dev packages (they share
# paths), so they are fetched with `apt-get download` and unpacked with `dpkg-deb -x` into a
# sysroot, build/aarch64/sysroot; the C library and libstdc++ for the build come with the cross
# compiler, the ones the programs run on under qemu from the sysroot.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
JOBS=2
TESTS=1
while [ $# -gt 0 ]; do
  case $1 in
    --no-tests) TESTS=0 ;;
    --jobs) JOBS=$2; shift ;;
    *) echo "cross_aarch64.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
OUT=$ROOT/build/aarch64
SYSROOT=$OUT/sysroot
DEBS=$OUT/debs
mkdir -p "$OUT" "$DEBS"
declare -a STAGES
stage_start() { STAGE=$1; T0=$(date +%s.%N); echo "== $STAGE"; }
stage_end() {
  local t; t=$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$T0" "$(date +%s.%N)")
  STAGES+=("$STAGE: $t s${1:+ ($1)}")
  echo "   $STAGE took $t s"
}

stage_start "tools"
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  [ "$(id -u)" -eq 0 ] || { echo "run as root once: dpkg --add-architecture arm64 && apt-get update" >&2; exit 2; }
  dpkg --add-architecture arm64
  apt-get update -q
fi
if ! command -v aarch64-linux-gnu-g++ >/dev/null || ! command -v qemu-aarch64 >/dev/null; then
  [ "$(id -u)" -eq 0 ] || { echo "run as root once: apt-get install g++-aarch64-linux-gnu qemu-user" >&2; exit 2; }
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends g++-aarch64-linux-gnu qemu-user
fi
aarch64-linux-gnu-g++ --version | head -1
qemu-aarch64 --version | head -1
stage_end

stage_start "sysroot"
# Eigen and nlohmann-json are header-only (architecture all); the others are arm64 builds. The
# runtime (libc6, libstdc++6, libgcc-s1) is what qemu loads the programs with.
PACKAGES=(libeigen3-dev nlohmann-json3-dev libyaml-cpp-dev:arm64 libyaml-cpp0.7:arm64
          libgeographiclib-dev:arm64 libgeographiclib23:arm64 libgtest-dev:arm64
          libc6:arm64 libstdc++6:arm64 libgcc-s1:arm64)
if [ ! -f "$SYSROOT/.complete" ]; then
  (cd "$DEBS" && apt-get download "${PACKAGES[@]}")
  rm -rf "$SYSROOT"
  mkdir -p "$SYSROOT"
  for deb in "$DEBS"/*.deb; do dpkg-deb -x "$deb" "$SYSROOT"; done
  # Absolute symbolic links (/lib/ld-linux-aarch64.so.1 -> /lib/aarch64-linux-gnu/...) would
  # resolve on the host: point them into the sysroot.
  find "$SYSROOT" -type l | while read -r link; do
    target=$(readlink "$link")
    case $target in /*) ln -sfn "$SYSROOT$target" "$link" ;; esac
  done
  touch "$SYSROOT/.complete"
fi
stage_end "$(ls "$DEBS"/*.deb | wc -l) packages"

stage_start "build"
cmake -S "$ROOT" -B "$OUT/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$ROOT/cmake/aarch64-linux-gnu.cmake" -DMVP_AARCH64_SYSROOT="$SYSROOT" \
  -DMVP_BUILD_PYTHON=OFF -DMVP_BUILD_TESTS="$([ $TESTS = 1 ] && echo ON || echo OFF)" \
  -DMVP_WITH_CERES=OFF -DMVP_WITH_NLOPT=OFF -DMVP_WITH_IPOPT=OFF -DMVP_WITH_OPENCV=OFF >"$OUT/configure.log"
TARGETS=(mvp_vehicle)
[ $TESTS = 1 ] && TARGETS+=(mvp_tests)
nice -n 5 cmake --build "$OUT/build" -j"$JOBS" --target "${TARGETS[@]}" >"$OUT/build.log" 2>&1 || { tail -30 "$OUT/build.log"; exit 1; }
file "$OUT/build/mvp-vehicle" | cut -d, -f1-2
stage_end

QEMU=(qemu-aarch64 -L "$SYSROOT")
status=0
if [ $TESTS = 1 ]; then
  stage_start "C++ tests under qemu"
  set +e
  MVP_SHARED_DATA_DIR="$ROOT/../shared/data" "${QEMU[@]}" "$OUT/build/tests/cpp/mvp_tests" --gtest_brief=1 \
    >"$OUT/tests.log" 2>&1
  rc=$?
  set -e
  tail -5 "$OUT/tests.log"
  summary=$(grep -E "^\[  PASSED  \]|^\[  FAILED  \]" "$OUT/tests.log" | tr '\n' ' ')
  [ $rc -eq 0 ] || status=1
  stage_end "exit $rc; $summary"
fi

stage_start "HIL run under qemu"
EX=$ROOT/examples/articulated_auv
rm -rf "$OUT/hil"
set +e
"${QEMU[@]}" "$OUT/build/mvp-vehicle" "$EX/vehicle.yaml" "$EX/survey.yaml" --links "$EX/links_sensors.yaml" \
  --log "$OUT/hil" | tee "$OUT/hil.txt"
rc=${PIPESTATUS[0]}
set -e
[ $rc -eq 0 ] || status=1
stage_end "exit $rc; $(head -2 "$OUT/hil.txt" | tail -1 | cut -c1-100)"

echo "== times"
for s in "${STAGES[@]}"; do echo "  $s"; done
exit $status
