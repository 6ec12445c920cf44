#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run of idcal:
#   1. builds build-asan/ (RelWithDebInfo, -fsanitize=address,undefined
#      -fno-sanitize-recover=undefined -fno-omit-frame-pointer; tests on, benchmarks off);
#   2. runs the whole CTest suite under it;
#   3. a CLI smoke run: calibrate, run configs/ur10_paper.yaml, fit, predict, compensate, export,
#      import, robot, select-poses, config --check on every shipped config, and bad inputs that
#      must exit with status 2;
#   4. when clang and libFuzzer are installed, a short run of every fuzz target
#      (scripts/fuzz.sh all IDCAL_SANITIZER_FUZZ_SECONDS, default 20; 0 skips it).
#
#   bash scripts/run_sanitizers.sh
#
# Environment: IDCAL_ASAN_BUILD_DIR (default build-asan), IDCAL_ASAN_JOBS (default 2),
# IDCAL_ASAN_CXX (default c++, i.e. gcc on Debian; clang++ works too), IDCAL_CTEST_TIMEOUT (the
# CTest timeout of every test in seconds, default 1200: the build's IDCAL_TEST_TIMEOUT and ctest
# --timeout), IDCAL_SANITIZER_FUZZ_SECONDS.
# The sanitizer flags reach CMake through CXXFLAGS/LDFLAGS, so that the install consumer test's
# own CMake project (tests/install/consumer_test.sh) is built with them as well.
# Logs: build-asan/sanitizer-logs/. Exit status 0 when every step passed, 1 otherwise.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${IDCAL_ASAN_BUILD_DIR:-$ROOT/build-asan}
JOBS=${IDCAL_ASAN_JOBS:-2}
CXX_COMPILER=${IDCAL_ASAN_CXX:-c++}
CTEST_TIMEOUT=${IDCAL_CTEST_TIMEOUT:-1200}
FUZZ_SECONDS=${IDCAL_SANITIZER_FUZZ_SECONDS:-20}
LOGS=$BUILD/sanitizer-logs
cd "$ROOT"

SAN_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
export CXXFLAGS="${CXXFLAGS:+$CXXFLAGS }$SAN_FLAGS"
export LDFLAGS="${LDFLAGS:+$LDFLAGS }-fsanitize=address,undefined"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:detect_invalid_pointer_pairs=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-}
if command -v llvm-symbolizer >/dev/null 2>&1; then
  export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer)}
fi

script_start=$(date +%s)
STEPS=()   # "name|seconds|status"
failures=0
step_begin() { step_name=$1; step_start=$(date +%s); echo "== run_sanitizers: $1" >&2; }
step_end() {  # step_end ok|FAILED
  local s=$(( $(date +%s) - step_start ))
  STEPS+=("$step_name|$s|$1")
  [[ $1 == ok ]] || failures=$((failures + 1))
  echo "== run_sanitizers: $step_name: $1 (${s} s)" >&2
}

bash "$ROOT/scripts/install_deps.sh"
mkdir -p "$LOGS"

# --- 1. build ---------------------------------------------------------------------------------
step_begin "build ($CXX_COMPILER, -j$JOBS)"
build_ok=ok
# Configured on every run (CMake keeps its cache and compiler), so that the tests' own timeout
# follows IDCAL_CTEST_TIMEOUT.
CXX=$CXX_COMPILER cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DIDCAL_BUILD_TESTS=ON -DIDCAL_BUILD_BENCHMARKS=OFF -DIDCAL_TEST_TIMEOUT="$CTEST_TIMEOUT" \
  > "$LOGS/configure.log" 2>&1 || build_ok=FAILED
if [[ $build_ok == ok ]]; then
  cmake --build "$BUILD" -j"$JOBS" > "$LOGS/build.log" 2>&1 || build_ok=FAILED
fi
[[ $build_ok == ok ]] || tail -n 30 "$LOGS/build.log" "$LOGS/configure.log" 2>/dev/null >&2 || true
step_end "$build_ok"
if [[ $build_ok != ok ]]; then
  echo "run_sanitizers: the build failed (logs in $LOGS)" >&2
  exit 1
fi
IDCAL=$BUILD/idcal

# --- 2. CTest ---------------------------------------------------------------------------------
step_begin "ctest (all tests, -j$JOBS, --timeout $CTEST_TIMEOUT)"
if ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" --timeout "$CTEST_TIMEOUT" \
     > "$LOGS/ctest.log" 2>&1; then
  step_end ok
else
  grep -E '(Failed|Timeout|\*\*\*|tests passed)' "$LOGS/ctest.log" | tail -n 30 >&2 || true
  step_end FAILED
fi

# --- 3. CLI smoke -----------------------------------------------------------------------------
step_begin "CLI smoke"
work=$(mktemp -d /tmp/idcal-sanitizers.XXXXXX)
trap 'rm -rf "$work"' EXIT
cli_failures=0
cli_count=0
# expect STATUS NAME CMD...: runs CMD (from the source tree), logs it, checks its exit status.
expect() {
  local want=$1 name=$2
  shift 2
  local log=$LOGS/cli-$name.log rc=0 t0
  cli_count=$((cli_count + 1))
  t0=$(date +%s)
  "$@" > "$log" 2>&1 || rc=$?
  local s=$(( $(date +%s) - t0 ))
  if [[ $rc -ne $want ]] || grep -q -E 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:' "$log"; then
    cli_failures=$((cli_failures + 1))
    echo "  FAILED $name: exit $rc, expected $want (${s} s; log $log)" >&2
    grep -E -A12 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:' "$log" | head -n 30 >&2 || true
  else
    echo "  ok     $name (exit $rc, ${s} s)" >&2
  fi
}

data=data/ur10/ur10_laser_tracker.csv
head -n 11 "$data" | cut -d, -f1-7 > "$work/joints.csv"
{ echo "id,x,y,z"; sed -n '2,6p' "$data" | cut -d, -f1,8-10; } > "$work/targets.csv"

expect 0 calibrate "$IDCAL" calibrate --train "$data" --model mcpc --out "$work/calib"
expect 0 calibrate-dh-test "$IDCAL" calibrate --train "$data" --test "$data" --model dh \
  --loss huber:1 --out "$work/calib-dh"
expect 0 run-ur10_paper "$IDCAL" run configs/ur10_paper.yaml --out "$work/run" --quiet
expect 0 fit "$IDCAL" fit configs/ur10_paper.yaml --out "$work/model"
expect 0 predict "$IDCAL" predict --model "$work/model" --joints "$work/joints.csv" \
  --out "$work/predicted.csv"
expect 0 compensate "$IDCAL" compensate --model "$work/model" --targets "$work/targets.csv" \
  --out "$work/compensated.csv"
for format in ur-yaml urdf; do
  expect 0 "export-$format" "$IDCAL" export --model "$work/model" --format "$format" \
    --out "$work/export.$format"
done
# A DH table needs a dh or mdh model.
expect 0 fit-mdh "$IDCAL" fit configs/ur10_paper.yaml --set calibration.model=mdh \
  --set 'learners=[{name: bayesian_ridge}]' --out "$work/model-mdh"
expect 0 export-dh-table "$IDCAL" export --model "$work/model-mdh" --format dh-table \
  --out "$work/export.dh-table"
series_d=data/landgraf2021/Series_D/measurements_iso_cubes.csv
if [[ -f $series_d ]]; then
  head -n 21 "$series_d" > "$work/series_d_head.csv"
  expect 0 import "$IDCAL" import --dialect configs/data/landgraf2021.yaml \
    --in "$work/series_d_head.csv" --out "$work/imported.csv"
fi
expect 0 robot-urdf "$IDCAL" robot --show tests/data_files/urdf/ur10.urdf
expect 0 robot-yaml "$IDCAL" robot --show robots/ur5e.yaml
expect 0 select-poses "$IDCAL" select-poses --generate 200 --count 12 --out "$work/chosen.csv"
for config in configs/*.yaml; do
  expect 0 "config-check-$(basename "$config" .yaml)" "$IDCAL" config --check "$config"
done
expect 0 config-describe "$IDCAL" config --describe

# Bad inputs: exit status 2, nothing written.
printf 'experiment: x\nno_such_key: 1\n' > "$work/unknown_key.yaml"
printf 'experiment: [unclosed\n' > "$work/syntax.yaml"
printf '<robot name="r"><link name="base_link"></robot>\n' > "$work/bad.urdf"
printf 'delimiter: ";;"\njoints: {columns: [a]}\nposition: {columns: [x, y, z]}\n' > "$work/bad_dialect.yaml"
printf 'id,q1,q2,q3,q4,q5,q6,meas_x,meas_y,meas_z\n1,0,0,0,0,0,0,1,2,nan\n' > "$work/nan.csv"
cp -r "$work/model" "$work/model-edited"
sed -i 's/"n_estimators": 100/"n_estimators": 101/' "$work/model-edited/bundle.json"
expect 2 bad-command "$IDCAL" no-such-command
expect 2 bad-flag "$IDCAL" calibrate --no-such-flag
expect 2 bad-missing-train "$IDCAL" calibrate --train "$work/none.csv" --model dh --out "$work/o1"
expect 2 bad-missing-column "$IDCAL" calibrate --train tests/data_files/missing_meas_z.csv \
  --model dh --out "$work/o2"
expect 2 bad-nan "$IDCAL" calibrate --train "$work/nan.csv" --model dh --out "$work/o3"
expect 2 bad-model-name "$IDCAL" calibrate --train "$data" --model nope --out "$work/o4"
expect 2 bad-config-key "$IDCAL" config --check "$work/unknown_key.yaml"
expect 2 bad-config-syntax "$IDCAL" run "$work/syntax.yaml" --out "$work/o5"
expect 2 bad-set "$IDCAL" run configs/ur10_paper.yaml --set split.kind=bogus --out "$work/o6"
expect 2 bad-set-syntax "$IDCAL" config --check configs/ur10_paper.yaml --set novalue
expect 2 bad-urdf "$IDCAL" robot --show "$work/bad.urdf"
expect 2 bad-dialect "$IDCAL" import --dialect "$work/bad_dialect.yaml" --in "$data" \
  --out "$work/o7.csv"
expect 2 bad-bundle-edited "$IDCAL" predict --model "$work/model-edited" \
  --joints "$work/joints.csv" --out "$work/o8.csv"
expect 2 bad-bundle-missing "$IDCAL" predict --model "$work/none" --joints "$work/joints.csv" \
  --out "$work/o9.csv"
for o in o1 o2 o3 o4 o5 o6 o7.csv o8.csv o9.csv; do
  if [[ -e $work/$o ]]; then
    echo "  FAILED: a bad input left $work/$o behind" >&2
    cli_failures=$((cli_failures + 1))
  fi
done
echo "  CLI smoke: $((cli_count - cli_failures)) of $cli_count checks passed" >&2
if [[ $cli_failures -eq 0 ]]; then step_end ok; else step_end FAILED; fi

# --- 4. fuzzers -------------------------------------------------------------------------------
if [[ $FUZZ_SECONDS -gt 0 ]]; then
  if command -v clang++ >/dev/null 2>&1; then
    step_begin "fuzz targets (scripts/fuzz.sh all $FUZZ_SECONDS)"
    # fuzz.sh sets its own sanitizer options; the ASan build's flags are not for it.
    if env -u CXXFLAGS -u LDFLAGS -u ASAN_OPTIONS -u UBSAN_OPTIONS \
         bash "$ROOT/scripts/fuzz.sh" all "$FUZZ_SECONDS" > "$LOGS/fuzz.log" 2>&1; then
      step_end ok
    else
      grep -E 'fuzz.sh: .*(FAILED|failed)|FINDING|ERROR|SUMMARY' "$LOGS/fuzz.log" | head -n 30 >&2 || true
      step_end FAILED
    fi
  else
    echo "== run_sanitizers: clang++ not found: fuzz targets skipped (Debian: clang libclang-rt-14-dev)" >&2
    STEPS+=("fuzz targets|0|skipped (no clang)")
  fi
fi

# --- summary ----------------------------------------------------------------------------------
total=$(( $(date +%s) - script_start ))
echo >&2
echo "run_sanitizers summary (logs: $LOGS)" >&2
for s in "${STEPS[@]}"; do
  IFS='|' read -r name secs status <<< "$s"
  printf '  %-60s %6s s  %s\n' "$name" "$secs" "$status" >&2
done
reports=$(grep -l -E 'ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:' "$LOGS"/*.log 2>/dev/null || true)
if [[ -n $reports ]]; then
  echo "  logs with sanitizer reports:" >&2
  printf '    %s\n' $reports >&2
fi
printf '  %-60s %6s s\n' "total wall time" "$total" >&2
[[ $failures -eq 0 ]]
