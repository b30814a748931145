#!/usr/bin/env bash
# The CPU backend's OpenMP scaling on the device machine's 16 cores (issue #6 item 4), the cases of the 2-core set
# (docs/performance.md, "CPU backend, 2 cores"): the dam break at 10 mm, the loose column at 4 mm with the midpoint
# scheme and with the leapfrog, and the column at 2 mm with the leapfrog; 1, 2, 4, 8 and 16 threads pinned to cores,
# nothing else running. gransph_bench of a CPU build (BUILD_CPU/benchmarks/gransph_bench); $OUT/cpu16.{json,csv}.
#   BUILD_CPU=devbin/cpu OUT=/tmp/cpu16 validation/device/call_cpu16.sh   [CPU_THREADS="1 2 4 8 16"]
set -uo pipefail
OUT="${OUT:-/tmp/gransph-cpu16}"
BIN="${BUILD_CPU:-build}/benchmarks/gransph_bench"
mkdir -p "$OUT"
echo "$(getconf _NPROCESSORS_ONLN) CPUs; $(lscpu | grep -m1 'Model name' | sed 's/  */ /g'); $BIN ($(cat "${BUILD_CPU:-build}/COMMIT" 2>/dev/null))" \
  | tee -a "$OUT/summary.txt"
run() {  # threads label steps case overrides...
  local t=$1 label=$2 steps=$3 case=$4; shift 4
  local sets=(); for s in "$@"; do sets+=(--set "$s"); done
  OMP_NUM_THREADS=$t OMP_PROC_BIND=close OMP_PLACES=cores timeout 120 "$BIN" -c "$case" "${sets[@]}" \
    --steps "$steps" --warmup 20 --repeats 3 --no-profile --label "cpu16:omp$t:$label" \
    --json "$OUT/cpu16.json" --csv "$OUT/cpu16.csv" > "$OUT/run-$label-$t.log" 2>&1
  echo "omp $t $label rc $?: $(grep -m1 'ms/step' "$OUT/run-$label-$t.log" | sed 's/.*float)://' | cut -c1-150)" | tee -a "$OUT/summary.txt"
}
for t in ${CPU_THREADS:-1 2 4 8 16}; do
  run "$t" dam10mm 100 dam_break scene.dp=0.01
  run "$t" collapse4mm-midpoint 100 column_collapse scene.dp=0.004
  run "$t" collapse4mm-verlet 200 column_collapse scene.dp=0.004 time.integrator=verlet
  run "$t" collapse2mm-verlet 100 column_collapse scene.dp=0.002 time.integrator=verlet
done
