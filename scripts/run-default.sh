#!/usr/bin/env bash
# The main job on the built-in default: the most complete Test Case I study that exists so far
# (today: the static analysis of TEST-1 at its design torque). Writes under results/TEST-1/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/gearopt static configs/gears/TEST-1.yaml --json results/TEST-1/static/summary.json "$@"
