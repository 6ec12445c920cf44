#!/usr/bin/env bash
# Speed figures of idcal against scipy / scikit-learn, measured now on this machine.
#
#   bash scripts/bench_ratios.sh [BUILD_DIR]      (default: build; built with its benchmarks)
#
# Runs the Google benchmarks behind each figure (calibration of the 60 UR10 poses, Series A's
# 11,911 poses, the 1k-100k scaling curve, GBDT fits) and the whole-process run of
# bench/configs/paper_mode_gbdt.yaml, then bench/references.py (scipy least_squares, scikit-learn
# GradientBoostingRegressor, the same paper-mode run in Python) where python3 has numpy, scipy and
# scikit-learn (Debian: python3-numpy python3-scipy python3-sklearn); without them it says so and
# prints idcal's figures alone. Prints a Markdown table. Timings only: nothing here is a test.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build}" && pwd)"
TMP="$(mktemp -d)"
cd "$ROOT"  # the configs name their data relative to the checkout
trap 'rm -rf "$TMP"' EXIT

for target in calibration_benchmark regression_benchmark; do
  [[ -x "$BUILD/bench/$target" ]] || { echo "bench_ratios: $BUILD/bench/$target is missing (build the benchmarks)" >&2; exit 2; }
done
[[ -x "$BUILD/idcal" ]] || { echo "bench_ratios: $BUILD/idcal is missing" >&2; exit 2; }

# A Python with the reference libraries: Debian's first (a pyenv shim may shadow it).
PY=""
for candidate in /usr/bin/python3 python3; do
  if command -v "$candidate" > /dev/null 2>&1; then PY="$(command -v "$candidate")"; break; fi
done
[[ -n "$PY" ]] || { echo "bench_ratios: python3 is needed to read the benchmark output" >&2; exit 2; }

echo "benchmarks (single thread where the figure is)..." >&2
taskset_one=()
command -v taskset > /dev/null 2>&1 && taskset_one=(taskset -c 0)
"${taskset_one[@]}" "$BUILD/bench/calibration_benchmark" \
  --benchmark_filter='BM_CalibrateUr10/(dh|mcpc)$|SeriesA/normal_dogleg/0|scaling_normal_dogleg' \
  --benchmark_min_time=1 --benchmark_format=json > "$TMP/calibration.json" 2> /dev/null
"${taskset_one[@]}" "$BUILD/bench/regression_benchmark" --benchmark_filter='BM_Fit/gbdt' \
  --benchmark_min_time=1 --benchmark_format=json > "$TMP/regression.json" 2> /dev/null

echo "whole-process runs (5 each, median)..." >&2
# all: all cores; one: one core; rows: all cores with GBDT tie_order: rows (the faster mode).
for mode in all one rows; do
  for i in 1 2 3 4 5; do
    pin=()
    [[ $mode == one ]] && pin=("${taskset_one[@]}")
    extra=()
    [[ $mode == rows ]] && extra=(--set 'learners=[{name: gbdt, tie_order: rows}]')
    start=$(date +%s.%N)
    "${pin[@]}" "$BUILD/idcal" run "$ROOT/bench/configs/paper_mode_gbdt.yaml" "${extra[@]}" \
      --out "$TMP/run_$mode$i" > /dev/null 2> "$TMP/run.err" || {
        # A build older than tie_order: its rows mode is left out of the table.
        [[ $mode == rows ]] && { echo "rows mode not run: $(tail -1 "$TMP/run.err")" >&2; break; }
        cat "$TMP/run.err" >&2
        exit 1
      }
    end=$(date +%s.%N)
    echo "$start $end" >> "$TMP/runs_$mode.txt"
  done
done

echo "references (Python)..." >&2
OMP_NUM_THREADS=1 "$PY" "$ROOT/bench/references.py" --repeats 7 > "$TMP/references.json" \
  || echo '{"skipped": "bench/references.py failed"}' > "$TMP/references.json"

"$PY" - "$TMP" <<'EOF'
import json, os, sys
tmp = sys.argv[1]
def bench(name):
    out = {}
    for b in json.load(open(os.path.join(tmp, name)))["benchmarks"]:
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        out[b["name"]] = b["real_time"] * scale
    return out
cal, reg = bench("calibration.json"), bench("regression.json")
def median_run(mode):
    if not os.path.exists(os.path.join(tmp, "runs_%s.txt" % mode)):
        return None
    runs = sorted(float(e) - float(s) for s, e in (l.split() for l in open(os.path.join(tmp, "runs_%s.txt" % mode))))
    return runs[len(runs) // 2]
ref = json.load(open(os.path.join(tmp, "references.json")))
def ms(x): return "%.3g ms" % (x * 1e3) if x < 1 else "%.3g s" % x
rows = [
    ("calibrate 60 UR10 poses, MCPC (identifiability incl.)", cal.get("BM_CalibrateUr10/mcpc"), "calibrate_dh_60"),
    ("calibrate 60 UR10 poses, DH (same model as the reference)", cal.get("BM_CalibrateUr10/dh"), "calibrate_dh_60"),
    ("calibrate Series A, 11,911 poses, MCPC", cal.get("BM_CalibrateSeriesA/normal_dogleg/0/iterations:3"), None),
    ("GBDT fit, 3 axes, 42 rows (exact scikit-learn parity)", reg.get("BM_Fit/gbdt/42"), "gbdt_fit_42"),
    ("GBDT fit, 3 axes, 107 rows (42 + 65 ID-DE, parity)", reg.get("BM_Fit/gbdt/107"), "gbdt_fit_107"),
    ("GBDT fit, 3 axes, 107 rows, tie_order: rows", reg.get("BM_Fit/gbdt_rows/107"), "gbdt_fit_107"),
    ("whole run: 30 splits x {none, ID-DE} x GBDT, paper mode, all cores", median_run("all"), "paper_mode_run"),
    ("the same run on one core", median_run("one"), "paper_mode_run"),
    ("the same run, all cores, GBDT tie_order: rows", median_run("rows"), "paper_mode_run"),
]
print("| figure | idcal | reference | ratio |")
print("|---|---|---|---|")
for label, ours, key in rows:
    if ours is None:
        continue
    theirs = ref.get(key) if key else None
    if theirs is None:
        print("| %s | %s | - | - |" % (label, ms(ours)))
    else:
        print("| %s | %s | %s | %.1fx |" % (label, ms(ours), ms(theirs), theirs / ours))
print()
print("scaling curve (MCPC, dense normal equations + dogleg, identifiability included):")
print("| poses | total | per 1000 poses |")
print("|---|---|---|")
for name, t in sorted(((n, t) for n, t in cal.items() if "scaling" in n), key=lambda x: int(x[0].split("/")[2])):
    n = int(name.split("/")[2])
    print("| %d | %s | %s |" % (n, ms(t), ms(t * 1000 / n)))
print()
if "skipped" in ref:
    print("references: skipped (%s)" % ref["skipped"])
else:
    v = ref["versions"]
    print("references: numpy %s, scipy %s, scikit-learn %s, single-threaded, medians; scipy's DH fit "
          "reaches %.3f mm in %d evaluations" % (v["numpy"], v["scipy"], v["sklearn"],
                                                  ref["calibrate_dh_60_mean_mm"], ref["calibrate_dh_60_evaluations"]))
print("idcal: one core (taskset -c 0) for the benchmarks; the whole run on all cores (%d here) and on one, "
      "writing its tables and 6 figures; the Python run writes one CSV" % os.cpu_count())
EOF
