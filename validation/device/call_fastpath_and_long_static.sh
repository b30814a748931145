#!/usr/bin/env bash
# One device call with carried binaries (devbin/cuda, built on the project machine with nvcc for sm_90, no VTK):
#   1. GPU tests: neighbours (wall list), hydrostatic (fixed-dt check interval, lane counts), static bed
#      (dilatancy off: solid volume), column collapse;
#   2. benchmarks/run_device.sh set "lanes" (fast path steps 3-4 A/B), the card alone;
#   3. the 10^6-step static bed of issue #7 item 5 (validation/device/call_runs.sh settings) in the time left,
#      stopped by SIGINT at the budget with a checkpoint (RESUME=1 in validation/device/call_runs.sh continues it).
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
log "static bed, 10^6 steps (<= $left s)"
timeout -s INT -k 20 "$left" "$B/problems/static_bed/gransph_static_bed" --scene.dp 0.0025 --scene.columns 12 \
  --time.max_steps 1000000 --time.end 1e9 --output.frame_interval 2 --output.checkpoint_interval 5 \
  --output.progress_interval 100000 -o runs/long-static-gpu > res/long-static.log 2>&1
log "static bed rc $?: $(grep -E '^(done|signal|error)' res/long-static.log | tr '\n' ' ' | cut -c1-300)"
MPLBACKEND=Agg timeout 30 python3 validation/long_run/analyse_long_run.py runs/long-static-gpu --out res/long-static-gpu \
  > res/long-static-analysis.txt 2>&1
tail -20 res/long-static-analysis.txt >> "$OUT/summary.txt"
last=$(ls runs/long-static-gpu/frames_*.h5 2>/dev/null | tail -1)
{ find runs/long-static-gpu -type f ! -name 'frames_*'; [ -n "$last" ] && echo "$last"; find res -type f; } > /tmp/tar-list.txt
tar czf "$OUT/runs.tar.gz" -T /tmp/tar-list.txt 2>/dev/null
log "done"
grep -E "lanes:" "$OUT/summary.txt" | cut -c1-200 | tail -30
