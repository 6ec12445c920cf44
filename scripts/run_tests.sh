#!/usr/bin/env bash
# Install what is missing, build idcal with its tests, and run them (CTest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DIDCAL_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 300
