#!/usr/bin/env bash
# Session 29's second device call: the block reduction by warp shuffles (include/gransph/core/algorithms.hpp) against
# the tree in shared memory it replaced. Parts, in order:
#   1. Nsight Compute, L2 kept: the reduction kernels of the 2D loose column at 1 mm (leapfrog), OLD's and B's;
#   2. the GPU tests: test_reductions (B's) and, where it is in B, test_column_collapse;
#   3. the A/B OLD/B/OLD/B: the leapfrog at 1 and 2 mm, the midpoint scheme at 1 mm, the implicit solid viscosity at
#      2 mm (its conjugate gradients run 2 reductions per iteration), SPHERIC over 200 steps.
# BUDGET (default 480 s) counts from the call's start, the Nsight part included.
# B: binaries with the change (bench, test_reductions[, test_column_collapse]); OLD: the binaries before it.
#   B=devbin/s29r OLD=devbin/s29 validation/device/call_reduce.sh
set -uo pipefail
T0=$(date +%s)
B="${B:?B not set}"
OLD="${OLD:?OLD not set}"
OUT="${OUT:-/tmp/gransph-call}"
V="time.integrator=verlet"
mkdir -p "$OUT/ncu"
for spec in "old:$OLD" "new:$B"; do
  IFS=: read -r lbl dir <<< "$spec"
  OUT="$OUT/ncu" B="$dir" NCU_CACHE=none NCU_STEPS=40 \
    NCU_CASES="$lbl|column_collapse|scene.dp=0.001,$V|reduce_one_pass|${NCU_SKIP:-30}|${NCU_COUNT:-3}" \
    validation/device/ncu_kernels.sh > /dev/null 2>&1
done
cat "$OUT/ncu/summary.txt" >> "$OUT/summary.txt" 2>/dev/null
T="test_reductions:*"
[ -x "$B/tests/column_collapse/test_column_collapse" ] && T="$T test_column_collapse:*"
export B OLD PARTS="${PARTS:-tests collapse collapse2}" BUDGET=$(( ${BUDGET:-480} - ($(date +%s) - T0) )) TESTS="${TESTS:-$T}"
export COLLAPSE_CASES="column_collapse:scene.dp=0.001,$V;column_collapse:scene.dp=0.002,$V"
export COLLAPSE_BUILDS="old=$OLD new=$B old2=$OLD new2=$B"
export COLLAPSE2_CASES="column_collapse:scene.dp=0.001;column_collapse:scene.dp=0.002,rheology.viscous_scheme=implicit,rheology.nu_max=10;spheric_dam_break:scene.dp=0.0094,$V"
export COLLAPSE2_BUILDS="old=$OLD new=$B old2=$OLD new2=$B"
OUT="$OUT" validation/device/call_list_build.sh
