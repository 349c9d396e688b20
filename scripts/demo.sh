#!/usr/bin/env bash
# The main job: set up (first run only does real work), then check and describe the ALPHA vehicle.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
bash scripts/setup.sh
"$PY" -m mvp_gnc check examples/alpha/vehicle.yaml
