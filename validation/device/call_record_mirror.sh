#!/usr/bin/env bash
# Session 30's second device call. First, the problem binary's whole loop at 1 mm with the leapfrog (probes and the
# problem's series included, no frames or checkpoints but the final ones, which the done: line includes), launch-ahead
# on and off (PB: the binaries with gransph_column_collapse, e.g. devbin/s30). Then the GPU tests of launch-ahead, and
# the step record written into mapped host memory by the dt reduction's epilogue (ChooseStepOnDevice::mirror) against
# the copy after the step (GRANSPH_RECORD_COPY=1), on one binary B, alternating, at 1 mm and 2 mm with the leapfrog and
# at 1 mm with the midpoint scheme. Last, Nsight Compute of the dt reduction with its stall reasons.
#   B=devbin/s30m PB=devbin/s30 validation/device/call_record_mirror.sh
set -uo pipefail
B="${B:?B not set}"
PB="${PB:-$B}"
OUT="${OUT:-/tmp/gransph-call}"
V="time.integrator=verlet"
mkdir -p "$OUT" res
CC="$PB/problems/column_collapse/gransph_column_collapse"
d="$OUT/whole"; mkdir -p "$d"
for on in true false true false; do
  "$CC" --scene.dp 0.001 --time.integrator verlet --time.max_steps 20000 --output.frame_interval 0 \
    --output.checkpoint_interval 0 --gpu.launch_ahead $on -o res/whole > "$d/log-$on.txt" 2>&1
  echo "whole loop 1 mm leapfrog, launch_ahead=$on rc $?: $(grep -E '^done:' "$d/log-$on.txt")" | tee -a "$OUT/summary.txt"
done
# Last, Nsight Compute of the dt reduction (the one-pass kernel, 15.8 us in session 29) with its stall reasons.
export NCU_BUILDS="${NCU_BUILDS:-mirror=$B|scene.dp=0.001,$V|reduce_one_pass_kernel}" NCU_CASE=column_collapse \
  NCU_CACHE=none NCU_SKIP=4 NCU_COUNT=2 NCU_EXTRA="--section WarpStateStats --section ComputeWorkloadAnalysis"
export B OLD="$B" OUT PARTS="${PARTS:-tests collapse collapse2 ncu}" BUDGET="${BUDGET:-300}"
export TESTS="${TESTS:-test_column_collapse:*LaunchAhead*:*EndCheckInDt*:*DtOnDevice* test_conservation:*DeviceStepChoice*}"
export COLLAPSE_CASES="column_collapse:scene.dp=0.001,$V;column_collapse:scene.dp=0.002,$V"
export COLLAPSE_BUILDS="${COLLAPSE_BUILDS:-copy=$B|GRANSPH_RECORD_COPY=1 mirror=$B copy2=$B|GRANSPH_RECORD_COPY=1 mirror2=$B}"
export COLLAPSE2_CASES="column_collapse:scene.dp=0.001"
export COLLAPSE2_BUILDS="${COLLAPSE2_BUILDS:-copy=$B|GRANSPH_RECORD_COPY=1 mirror=$B copy2=$B|GRANSPH_RECORD_COPY=1 mirror2=$B}"
validation/device/call_list_build.sh
