#!/usr/bin/env bash
# Set-up of a fresh Debian 12 or 13 machine, idempotent: Debian packages, the pinned Python build
# and test requirements, then the build and install of mvp_gnc (C++ core, Python module, C++ tests)
# into build/py, which later runs reuse.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
# Runs one step and prints its wall time, so that a slow set-up shows where it spent it.
timed() { local t0=$SECONDS; "$@"; echo "   ($((SECONDS - t0)) s)"; }

APT_PACKAGES=(
  build-essential pkg-config          # compiler, pkg-config (Ipopt, GeographicLib)
  libeigen3-dev libyaml-cpp-dev libgeographiclib-dev nlohmann-json3-dev   # the vehicle build
  libceres-dev                         # calibration and tuning tools (identification)
  libnlopt-cxx-dev                     # tuning tools (PID auto-tuning)
  coinor-libipopt-dev                  # offline allocation reference
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev   # imaging tools (colour correction)
  libopencv-features2d-dev libopencv-calib3d-dev libopencv-flann-dev libopencv-stitching-dev   # photomosaics (~116 more packages)
  libgtest-dev libgmock-dev            # C++ tests
  python3-venv
)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing Debian packages: ${missing[*]}"
  timed $SUDO apt-get update -q
  timed $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ "$MVP_NEED_VENV" = 1 ] && [ ! -x "$PY" ]; then
  echo "== creating .venv (the system Python is externally managed)"
  "$SYSTEM_PY" -m venv .venv
fi

# A pinned pip first, whatever the environment: Debian 12's venv comes with pip 23.0.1, older than
# what the build step below and the tests rely on.
echo "== pip ($("$PY" --version))"
"$PY" -m pip install -q --disable-pip-version-check -c requirements/constraints.txt pip
echo "== Python requirements"
timed "$PY" -m pip install -q -c requirements/constraints.txt -r requirements/build.txt -r requirements/test.txt

echo "== building and installing mvp_gnc ($MVP_BUILD_DIR)"
timed "$PY" -m pip install -q "${MVP_PIP_BUILD_ARGS[@]}" .

# The bench peers, once: DAQP's C replay driver against the sources of its pinned sdist (only DAQP
# is taken as source; the tools pip reads its metadata with come as wheels). A later run finds it
# built and does nothing; the benches and their smoke tests only use what this step built.
echo "== bench peers (build/bench-peers)"
timed "$PY" bench/setup_peers.py
