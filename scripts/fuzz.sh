#!/usr/bin/env bash
# Builds idcal's libFuzzer targets (fuzz/) and runs one of them, or each in turn.
#
#   bash scripts/fuzz.sh TARGET SECONDS [extra libFuzzer args ...]
#   bash scripts/fuzz.sh all SECONDS [extra libFuzzer args ...]
#   bash scripts/fuzz.sh --list
#
# TARGET: fuzz_pose_csv fuzz_dialect fuzz_config fuzz_robot_yaml fuzz_urdf fuzz_bundle fuzz_json
# fuzz_yaml (fuzz/README.md says what each reads). The build is build-fuzz/ (clang, the whole
# project with -fsanitize=fuzzer-no-link,address,undefined, assertions on, tests and benchmarks
# off; IDCAL_FUZZ_BUILD_DIR moves it). Only the fuzz targets (and, for fuzz_bundle, the idcal
# executable that makes its bundles) are built.
#
# Each run: TARGET -max_total_time=SECONDS -rss_limit_mb=2048 -timeout=10 -print_final_stats=1
# -entropic_scale_per_exec_time=1 with the target's dictionary (fuzz/*.dict), the working corpus
# build-fuzz/corpus/TARGET/ (seeded from the shipped files on every call; new inputs are added
# there) plus the committed seeds fuzz/corpus/TARGET/, artifacts (crash-*, leak-*, timeout-*,
# oom-*) in build-fuzz/artifacts/TARGET/ and the log in build-fuzz/logs/TARGET.log. Extra
# arguments go to libFuzzer (e.g. -runs=1000000, -fork=1 for long runs, -max_len=65536). The
# targets run from the source tree.
# -entropic_scale_per_exec_time=1 schedules fast inputs up to 30x more often: without it a
# fuzz_config run fell from ~500 to ~32 executions a second (other jobs shared the cores); its
# corpus holds inputs that take up to ~3 s under ASan, such as the seed ur10_physics.yaml.
#
# Exit status: 0 when no run failed and no new crash/leak/timeout/oom artifact appeared, 1
# otherwise, 2 on bad usage or a missing tool.
#
# Dependencies: scripts/install_deps.sh --fuzz (idcal's own packages, clang and libFuzzer), which
# installs what is missing (Debian 12: clang and libclang-rt-14-dev for the fuzzers).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${IDCAL_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
JOBS=${IDCAL_FUZZ_JOBS:-2}
TARGETS=(fuzz_pose_csv fuzz_dialect fuzz_config fuzz_robot_yaml fuzz_urdf fuzz_bundle fuzz_json
         fuzz_yaml)

usage() {
  sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

if [[ ${1:-} == --list ]]; then
  printf '%s\n' "${TARGETS[@]}"
  exit 0
fi
[[ $# -ge 2 ]] || usage
TARGET=$1
SECONDS_PER_TARGET=$2
shift 2
EXTRA=("$@")
if [[ ! $SECONDS_PER_TARGET =~ ^[0-9]+$ ]]; then
  echo "fuzz.sh: SECONDS must be a whole number, got '$SECONDS_PER_TARGET'" >&2
  exit 2
fi
if [[ $TARGET == all ]]; then
  RUN=("${TARGETS[@]}")
else
  found=0
  for t in "${TARGETS[@]}"; do [[ $t == "$TARGET" ]] && found=1; done
  if [[ $found -eq 0 ]]; then
    echo "fuzz.sh: unknown target '$TARGET' (targets: all ${TARGETS[*]})" >&2
    exit 2
  fi
  RUN=("$TARGET")
fi

# --- dependencies -----------------------------------------------------------------------------
bash "$ROOT/scripts/install_deps.sh" --fuzz
CLANG=${IDCAL_FUZZ_CC:-clang}
CLANGXX=${IDCAL_FUZZ_CXX:-clang++}
if ! command -v "$CLANGXX" >/dev/null 2>&1; then
  echo "fuzz.sh: $CLANGXX not found; install Debian's clang and libclang-rt-14-dev" >&2
  exit 2
fi
probe=$(mktemp -d)
printf '#include <cstddef>\n#include <cstdint>\nextern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n' \
  > "$probe/probe.cc"
if ! "$CLANGXX" -fsanitize=fuzzer,address,undefined "$probe/probe.cc" -o "$probe/probe" \
     >"$probe/log" 2>&1; then
  cat "$probe/log" >&2
  rm -rf "$probe"
  echo "fuzz.sh: $CLANGXX cannot link with -fsanitize=fuzzer; install libclang-rt-14-dev" >&2
  exit 2
fi
rm -rf "$probe"

# --- build ------------------------------------------------------------------------------------
FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
if [[ ! -f $BUILD/CMakeCache.txt ]] || ! grep -q '^IDCAL_BUILD_FUZZERS:BOOL=ON' "$BUILD/CMakeCache.txt"; then
  echo "fuzz.sh: configuring $BUILD" >&2
  CC=$CLANG CXX=$CLANGXX cmake -S "$ROOT" -B "$BUILD" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_FLAGS="$FLAGS" \
    -DIDCAL_BUILD_TESTS=OFF -DIDCAL_BUILD_BENCHMARKS=OFF -DIDCAL_BUILD_FUZZERS=ON >/dev/null
fi
build_targets=("${RUN[@]}")
for t in "${RUN[@]}"; do [[ $t == fuzz_bundle ]] && build_targets+=(idcal); done
echo "fuzz.sh: building ${build_targets[*]} in $BUILD (-j$JOBS)" >&2
cmake --build "$BUILD" -j"$JOBS" --target "${build_targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:symbolize=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if command -v llvm-symbolizer >/dev/null 2>&1; then
  export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer)}
fi

# --- seeds ------------------------------------------------------------------------------------
# Writes a seed file (overwriting an older one of the same name).
seed() {  # seed DIR NAME < bytes
  cat > "$1/seed-$2"
}
first_rows() {  # first_rows FILE N: the header and N data lines
  head -n "$(( $2 + 1 ))" "$1"
}

make_bundles() {
  local dir=$BUILD/fuzz-bundles
  mkdir -p "$dir"
  # paper: configs/ur10_paper.yaml's pipeline (MCPC, ID-DE, GBDT) with 10 trees and 20 virtual
  # samples, so that an input that reaches the re-fit costs ~10x less than with the paper's 100
  # trees (the same code runs); fast: Bayesian ridge without ID-DE.
  local -A recipe=(
    [paper]="--set learners=[{name: gbdt, n_estimators: 10}] --set diffusion.samples=20"
    [fast]="--set learners=[{name: bayesian_ridge}] --set diffusion.enabled=false"
  )
  local b
  for b in paper fast; do
    # A bundle is checked bit for bit against the build that loads it: made by this build's
    # idcal, again whenever that is newer or the recipe changed.
    if [[ ! -f $dir/$b/bundle.json || $BUILD/idcal -nt $dir/$b/bundle.json ||
          $(cat "$dir/$b.recipe" 2>/dev/null) != "${recipe[$b]}" ]]; then
      echo "fuzz.sh: making $dir/$b (idcal fit configs/ur10_paper.yaml ${recipe[$b]})" >&2
      local -a sets=()
      local part
      while IFS= read -r part; do [[ -n $part ]] && sets+=(--set "$part"); done \
        < <(printf '%s\n' "${recipe[$b]}" | sed 's/ *--set /\n/g')
      (cd "$ROOT" && "$BUILD/idcal" fit configs/ur10_paper.yaml "${sets[@]}" --out "$dir/$b" \
         --force >/dev/null)
      printf '%s' "${recipe[$b]}" > "$dir/$b.recipe"
    fi
  done
}

prepare_corpus() {  # prepare_corpus TARGET
  local t=$1 c=$BUILD/corpus/$1 f n
  mkdir -p "$c"
  case $t in
    fuzz_pose_csv)
      for f in "$ROOT"/data/ur10/*.csv "$ROOT"/tests/data_files/*.csv; do
        [[ -f $f ]] && first_rows "$f" 4 | seed "$c" "$(basename "$f")"
      done
      ;;
    fuzz_dialect)
      n=0
      for f in "$ROOT"/data/landgraf2021/*/*.csv; do
        n=$((n + 1))
        # Shipped dialect, the table alone; and the same with the dialect text in front.
        first_rows "$f" 4 | seed "$c" "landgraf-$n.csv"
        for d in "$ROOT"/configs/data/*.yaml; do
          { cat "$d"; printf '\0'; first_rows "$f" 4; } | seed "$c" "$(basename "$d" .yaml)-nul-$n"
          { cat "$d"; printf '%%%%CSV%%%%\n'; first_rows "$f" 4; } | seed "$c" "$(basename "$d" .yaml)-sep-$n"
        done
      done
      ;;
    fuzz_config)
      for f in "$ROOT"/configs/*.yaml; do
        seed "$c" "$(basename "$f")" < "$f"
      done
      { cat "$ROOT/configs/ur10_paper.yaml"; printf '\0split.repeats=2\ndiffusion.mu=[0.98]'; } \
        | seed "$c" "ur10_paper-set.yaml"
      ;;
    fuzz_robot_yaml)
      for f in "$ROOT"/robots/*.yaml "$ROOT"/tests/data_files/robots/*.yaml; do
        [[ -f $f ]] && seed "$c" "$(basename "$f")" < "$f"
      done
      ;;
    fuzz_urdf)
      while IFS= read -r f; do
        seed "$c" "$(basename "$f")" < "$f"
      done < <(find "$ROOT/tests" "$ROOT/robots" -name '*.urdf' -type f | sort)
      ;;
    fuzz_bundle)
      make_bundles
      local b sel
      for b in fast paper; do
        [[ $b == paper ]] && sel=128 || sel=0
        f=$BUILD/fuzz-bundles/$b
        { printf "\\x$(printf %02x $((sel + 0)))"; cat "$f/bundle.json"; } | seed "$c" "$b-bundle-raw"
        { printf "\\x$(printf %02x $((sel + 2)))"; cat "$f/bundle.json"; } | seed "$c" "$b-bundle-fixed"
        { printf "\\x$(printf %02x $((sel + 4)))"; cat "$f/training_poses.csv"; } | seed "$c" "$b-training"
        { printf "\\x$(printf %02x $((sel + 5)))"; cat "$f/check.csv"; } | seed "$c" "$b-check"
        { printf "\\x$(printf %02x $((sel + 6)))"; first_rows "$f/training_poses.csv" 3; } | seed "$c" "$b-training-raw"
      done
      ;;
    fuzz_json)
      if [[ -d $BUILD/fuzz-bundles ]]; then
        for f in "$BUILD"/fuzz-bundles/*/*.json; do
          [[ -f $f ]] && seed "$c" "$(basename "$(dirname "$f")")-$(basename "$f")" < "$f"
        done
      fi
      n=0
      while IFS= read -r f; do
        n=$((n + 1))
        seed "$c" "results-$n-$(basename "$f")" < "$f"
      done < <(find "$ROOT/results" -name '*.json' -size -32k -type f 2>/dev/null | sort | head -n 6)
      ;;
    fuzz_yaml)
      for f in "$ROOT"/configs/*.yaml "$ROOT"/configs/data/*.yaml "$ROOT"/robots/*.yaml; do
        seed "$c" "$(basename "$f")" < "$f"
      done
      if [[ -d $BUILD/fuzz-bundles ]]; then
        for f in "$BUILD"/fuzz-bundles/*/*.yaml; do
          [[ -f $f ]] && seed "$c" "$(basename "$(dirname "$f")")-$(basename "$f")" < "$f"
        done
      fi
      ;;
  esac
}

dict_for() {
  case $1 in
    fuzz_pose_csv | fuzz_dialect) echo "$ROOT/fuzz/csv.dict" ;;
    fuzz_urdf) echo "$ROOT/fuzz/xml.dict" ;;
    fuzz_json | fuzz_bundle) echo "$ROOT/fuzz/json.dict" ;;
    *) echo "$ROOT/fuzz/yaml.dict" ;;
  esac
}

count_artifacts() {
  find "$1" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
       -o -name 'oom-*' \) 2>/dev/null | wc -l
}

# Scratch copies of bundles left by fuzz_bundle processes that died (a crash skips atexit).
clean_scratch() {
  local d pid
  for d in /dev/shm/idcal-fuzz-bundle-*; do
    [[ -d $d ]] || continue
    pid=${d##*-}
    kill -0 "$pid" 2>/dev/null || rm -rf "$d"
  done
}

# --- run ---------------------------------------------------------------------------------------
failed=()
for t in "${RUN[@]}"; do
  prepare_corpus "$t"
  art=$BUILD/artifacts/$t
  mkdir -p "$art" "$BUILD/logs"
  before=$(count_artifacts "$art")
  log=$BUILD/logs/$t.log
  echo "fuzz.sh: $t for up to ${SECONDS_PER_TARGET} s ${EXTRA[*]} (log: $log)" >&2
  start=$(date +%s)
  set +e
  corpora=("$BUILD/corpus/$t")
  [[ -d $ROOT/fuzz/corpus/$t ]] && corpora+=("$ROOT/fuzz/corpus/$t")
  (cd "$ROOT" && exec "$BUILD/fuzz/$t" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 \
     -timeout=10 -print_final_stats=1 -entropic_scale_per_exec_time=1 -artifact_prefix="$art/" \
     -dict="$(dict_for "$t")" \
     "${EXTRA[@]}" "${corpora[@]}") >"$log" 2>&1
  rc=$?
  set -e
  clean_scratch
  elapsed=$(( $(date +%s) - start ))
  after=$(count_artifacts "$art")
  # The last status line, the final stats and any report.
  grep -E '^#[0-9]+' "$log" | tail -n 1 >&2 || true
  grep -E '^(stat::|SUMMARY:|==[0-9]+==ERROR|==idcal-fuzz== FINDING|.*runtime error:|artifact_prefix|Test unit written)' \
    "$log" | head -n 40 >&2 || true
  if [[ $rc -ne 0 || $after -gt $before ]]; then
    echo "fuzz.sh: $t FAILED after ${elapsed} s (exit $rc, $((after - before)) new artifact(s) in $art)" >&2
    failed+=("$t")
  else
    echo "fuzz.sh: $t ok (${elapsed} s)" >&2
  fi
done

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz.sh: failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: all ${#RUN[@]} target(s) ran without findings" >&2
