#!/usr/bin/env bash
# The main job: install what is missing, build idcal, and run the UR10 experiment on the shipped
# data (configs/ur10_paper.yaml: geometric calibration, the paper's seven learners with and
# without ID-DE under the leak-free protocol, the membership x count ablation, Figs. 4-7), after
# the comparison of the five kinematic error models (configs/ur10_calibration.yaml). Each writes a new results/<name>/<UTC time>/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DIDCAL_BUILD_PYTHON=ON >/dev/null
cmake --build build --target idcal idcal_python -j "$(nproc)"
./build/idcal run configs/ur10_calibration.yaml
./build/idcal run configs/ur10_paper.yaml
