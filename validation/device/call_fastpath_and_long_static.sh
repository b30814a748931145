#!/usr/bin/env bash
# One device call with carried binaries (devbin/cuda, built on the project machine with nvcc for sm_90, no VTK):
#   1. GPU tests: neighbours (wall list), hydrostatic (fixed-dt check interval, lane counts), static bed
#      (dilatancy off: solid volume), column collapse;
#   2. benchmarks/run_device.sh set "lanes" (fast path steps 3-4 A/B), the card alone;
#   3. the 10^6-step static bed of issue #7 item 5 (validation/device/call_runs.sh RUNS=static, which also analyses
#      it and packs runs.tar.gz) in the time left, stopped by SIGINT at the budget with a checkpoint (RESUME=1
#      continues it).
#   BUDGET=560 validation/device/call_fastpath_and_long_static.sh
set -uo pipefail
T0=$(date +%s)
OUT="${OUT:-/tmp/gransph-call}"
BUDGET="${BUDGET:-560}"
B="${B:-devbin/cuda}"
mkdir -p "$OUT" res runs
now() { echo $(( $(date +%s) - T0 )); }
log() { echo "[+$(now)s] $*" | tee -a "$OUT/summary.txt"; }
log "$(nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader 2>&1 | head -1); commit $(git rev-parse --short HEAD 2>/dev/null)"
for t in neighbours/test_neighbours verification/test_hydrostatic column_collapse/test_column_collapse; do
  timeout 90 "$B/tests/$t" --gtest_brief=1 > "res/$(basename $t).log" 2>&1
  log "$(basename $t) (GPU) rc $?: $(grep -E 'PASSED|FAILED' res/$(basename $t).log | tr '\n' ' ' | cut -c1-200)"
done
timeout 90 "$B/tests/two_phase/test_static_bed" --gtest_brief=1 --gtest_filter='*DilatancyOff*:*In3D*' > res/test_static_bed.log 2>&1
log "test_static_bed (GPU, 2 tests) rc $?: $(grep -E 'PASSED|FAILED' res/test_static_bed.log | tr '\n' ' ' | cut -c1-200)"
grep -hE "static bed|solid volume" res/test_static_bed.log | head -4 | tee -a "$OUT/summary.txt"
log "lanes set"
OUT="$OUT" LOGDIR=res SKIP_BUILD=1 NO_TABLE=0 BUILD="$B" SETS=lanes DEADLINE=$((T0 + ${LANES_SHARE:-230})) \
  benchmarks/run_device.sh > res/run_device.log 2>&1
log "lanes set done"
left=$((BUDGET - $(now) - 40))
log "static bed, 10^6 steps (<= $left s): validation/device/call_runs.sh RUNS=static"
OUT="$OUT" BUDGET=$((left + 90)) STATIC_SHARE="$left" SKIP_BUILD=1 B="$B" TESTS=" " RUNS=static \
  validation/device/call_runs.sh > res/call_runs.log 2>&1
log "done"
grep -E "lanes:" "$OUT/summary.txt" | cut -c1-200 | tail -30
