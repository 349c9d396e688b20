#!/usr/bin/env bash
# The main job: set up (first run only does real work), check the articulated-thruster AUV, then run
# the paper's simulated survey (out/survey: log, summary.json, plots).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
bash scripts/setup.sh
"$PY" -m mvp_gnc check examples/articulated_auv/vehicle.yaml
"$PY" -m mvp_gnc sim examples/articulated_auv/survey.yaml --out out/survey --plots
