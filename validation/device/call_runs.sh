#!/usr/bin/env bash
# One device call for issues 7 (item 5, the long runs) and the GPU side of the implicit solid viscosity:
#   1. CUDA build (Release, float, no VTK) of the static bed, the column collapse and a few test binaries;
#   2. those tests on the GPU (the implicit viscosity's fused CG reductions, static bed, collapse, neighbours,
#      conservation);
#   3. 10^6 steps of the static bed (the CPU long run's settings) and then 10^6 steps of the loose column collapse at
#      4 mm (it settles within ~2 s, so most of the run holds the settled deposit), one after the other, the card
#      alone; each stopped by SIGINT at its share of the budget (checkpoint and final frame written);
#   4. validation/long_run/analyse_long_run.py on both; the runs' series (no frames but the last) come back as one
#      tarball.
#   BUDGET=540 validation/device/call_runs.sh
set -uo pipefail
T0=$(date +%s)
OUT="${OUT:-/tmp/gransph-runs}"
BUDGET="${BUDGET:-540}"
STATIC_SHARE="${STATIC_SHARE:-150}"   # seconds at most for the static bed
STEPS="${STEPS:-1000000}"
B="${B:-build/cuda-runs}"   # SKIP_BUILD=1 B=build: a local check with the CPU build
export PATH="/usr/local/cuda/bin:$PATH"
mkdir -p "$OUT" runs res
now() { echo $(( $(date +%s) - T0 )); }
log() { echo "[+$(now)s] $*" | tee -a "$OUT/summary.txt"; }
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee -a "$OUT/summary.txt"
log "commit $(git rev-parse --short HEAD 2>/dev/null)"
TESTS="${TESTS:-test_implicit_viscosity test_static_bed test_column_collapse test_neighbours test_conservation}"
[ "${SKIP_BUILD:-0}" = 1 ] || cmake -S . -B $B -DGRANSPH_BACKEND=cuda -DCMAKE_BUILD_TYPE=Release -DGRANSPH_WITH_VTK=OFF -DGRANSPH_BUILD_TESTS=ON \
  -DGRANSPH_BUILD_VALIDATION=OFF -DGRANSPH_BUILD_BENCHMARKS=OFF > res/build.log 2>&1 \
  && cmake --build $B -j 16 --target gransph_static_bed gransph_column_collapse $TESTS >> res/build.log 2>&1
log "build rc $? ($(grep -c ' error' res/build.log) error lines)"
grep -E " error" res/build.log | head -5 | tee -a "$OUT/summary.txt"

common="--output.checkpoint_interval 5 --output.progress_interval 100000"
RUNS="${RUNS:-static deposit}"   # which long runs; RESUME=1 continues them from their checkpoints (runs/ carried back)
res=()
[ "${RESUME:-0}" = 1 ] && res=(--resume)
SB="$B/problems/static_bed/gransph_static_bed"
CC="$B/problems/column_collapse/gransph_column_collapse"
if [[ " $RUNS " == *" static "* ]]; then
log "long run 1: static bed, $STEPS steps (<= $STATIC_SHARE s)"
timeout -s INT -k 30 "$STATIC_SHARE" "$SB" --scene.dp 0.0025 --scene.columns 12 --time.max_steps "$STEPS" \
  --time.end 1e9 --output.frame_interval 2 $common -o runs/long-static-gpu "${res[@]}" > res/long-static.log 2>&1
log "static bed rc $?: $(grep -E '^(done|signal|error)' res/long-static.log | tr '\n' ' ' | cut -c1-300)"
fi

left=$((BUDGET - $(now) - 90))   # keep 90 s for the tests, the analysis and the packing
if [[ " $RUNS " == *" deposit "* ]] && [ "$left" -gt 30 ]; then
log "long run 2: loose collapse 4 mm, $STEPS steps (<= $left s)"
timeout -s INT -k 30 "$left" "$CC" --scene.configuration loose --scene.dp 0.004 --time.max_steps "$STEPS" \
  --time.end 1e9 --output.frame_interval 5 --output.probe_interval 0.01 $common -o runs/long-deposit-gpu "${res[@]}" \
  > res/long-deposit.log 2>&1
log "deposit rc $?: $(grep -E '^(done|signal|error)' res/long-deposit.log | tr '\n' ' ' | cut -c1-300)"
fi

for t in $TESTS; do
  exe=$(find $B/tests -name "$t" -type f | head -1)
  [ -x "$exe" ] || { log "$t: not built"; continue; }
  timeout 150 "$exe" --gtest_brief=1 > "res/$t.log" 2>&1
  log "$t (GPU) rc $?: $(grep -E 'PASSED|FAILED' res/$t.log | tr '\n' ' ' | cut -c1-200)"
  grep -E "shear wave|explicit:|implicit:|static bed" "res/$t.log" | head -4 | tee -a "$OUT/summary.txt"
done

for r in long-static-gpu long-deposit-gpu; do
  [ -d "runs/$r" ] || continue
  MPLBACKEND=Agg timeout 60 python3 validation/long_run/analyse_long_run.py "runs/$r" --out "res/$r" \
    > "res/$r-analysis.txt" 2>&1
  log "analysis $r rc $?"
  tail -25 "res/$r-analysis.txt" | tee -a "$OUT/summary.txt"
done
# Everything but the frames (the last kept) comes back in one tarball; the frames stay on the machine, so a later
# call on the warm machine can continue with RESUME=1.
. validation/device/run_files.sh
run_files runs/long-static-gpu runs/long-deposit-gpu > res/tar-list.txt
find res -type f >> res/tar-list.txt
tar czf "$OUT/runs.tar.gz" -T res/tar-list.txt 2>/dev/null
log "done in $(now) s"
