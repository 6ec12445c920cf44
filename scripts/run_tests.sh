#!/usr/bin/env bash
# Install what is missing, build idcal with its tests and its Python module, and run them (CTest:
# the C++ suites and pytest on the module, python/tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh --python-tests
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DIDCAL_WARNINGS_AS_ERRORS=ON -DIDCAL_BUILD_PYTHON=ON >/dev/null
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 300
