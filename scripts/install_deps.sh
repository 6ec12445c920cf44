#!/usr/bin/env bash
# Installs the Debian 12 packages idcal needs to build, test and plot.
# Idempotent: asks dpkg first and runs apt-get update/install only for what is missing.
#   bash scripts/install_deps.sh           the build, the tests and the figures
#   bash scripts/install_deps.sh --fuzz    also clang and libFuzzer (scripts/fuzz.sh)
#   bash scripts/install_deps.sh --python-tests   also scikit-learn and pandas (the Python tests'
#                                          interoperability checks; skipped without them) and
#                                          chromium (the reports' browser test; skipped without it)
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libceres-dev libsuitesparse-dev libgoogle-glog-dev libgflags-dev
  libnlopt-cxx-dev libboost-dev libyaml-cpp-dev libxgboost-dev libsvm-dev
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox liburdfdom-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)
for arg in "$@"; do
  case $arg in
    --fuzz) PACKAGES+=(clang libclang-rt-14-dev) ;;
    --python-tests) PACKAGES+=(python3-sklearn python3-pandas chromium) ;;
    *) echo "install_deps: unknown argument '$arg' (use --fuzz, --python-tests or nothing)" >&2
       exit 2 ;;
  esac
done

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present" >&2
  exit 0
fi

SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=(sudo); else
    echo "install_deps: not root and no sudo; install: ${missing[*]}" >&2; exit 1
  fi
fi
echo "install_deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -qq
"${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
