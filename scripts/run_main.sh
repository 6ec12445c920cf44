#!/usr/bin/env bash
# The main job: install what is missing, build idcal, and calibrate every kinematic error model on
# the shipped UR10 data (in-sample, and over 20 seeded random 42/18 splits). The table is printed
# and written with its metrics to a new directory results/ur10_calibration/<UTC time>/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target idcal -j "$(nproc)"
run_id=$(date -u +%Y%m%dT%H%M%SZ)
./build/idcal compare --data data/ur10/ur10_laser_tracker.csv --models dh,mdh,poe,cpc,mcpc \
  --splits 20 --train-size 42 --seed 0 --out "results/ur10_calibration/${run_id}"
