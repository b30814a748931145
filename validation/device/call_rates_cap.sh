#!/usr/bin/env bash
# Session 29's device call: the register cap of the 2D rates pass (GRANSPH_GRANULAR_RATES_2D_MIN_BLOCKS, a build
# option at 6976d0f, removed after this call: 5 or 6 resident blocks of 128 threads per SM, i.e. at most 96 or 80
# registers, against the compiler's 106), and the step's kernels under Nsight Compute with the L2 kept between
# kernels (NCU_CACHE=none) and flushed (ncu's default), so that the breakdown is the one the step sees. Parts, in order:
#   1. Nsight Compute of the 2D loose column at 1 mm, leapfrog, 12 launches after NCU_SKIP (three steps): B warm and
#      cold, each cap variant warm; into $OUT/ncu;
#      then SPHERIC's step kernels (the list build among them), warm, on B;
#   2. the GPU tests (all of test_column_collapse at B);
#   3. the A/B base/mb5/mb6/base2 at 1 and 2 mm with the leapfrog, and at 1 mm with the midpoint scheme.
# BUDGET (default 480 s) counts from the call's start, the Nsight part included.
# B: the binaries of HEAD (bench, test_column_collapse, column_collapse); MB5, MB6: gransph_bench built with the cap.
#   B=devbin/s29 MB5=devbin/mb5 MB6=devbin/mb6 validation/device/call_rates_cap.sh
set -uo pipefail
T0=$(date +%s)
B="${B:?B not set}"
MB5="${MB5:?MB5 not set}"
MB6="${MB6:?MB6 not set}"
OUT="${OUT:-/tmp/gransph-call}"
V="time.integrator=verlet"
mkdir -p "$OUT/ncu"
c="scene.dp=0.001,$V"
for spec in "warm:$B:none" "cold:$B:all" "mb5:$MB5:none" "mb6:$MB6:none"; do
  IFS=: read -r lbl dir cache <<< "$spec"
  OUT="$OUT/ncu" B="$dir" NCU_CACHE=$cache NCU_STEPS=40 \
    NCU_CASES="$lbl|column_collapse|$c|.*|${NCU_SKIP:-150}|${NCU_COUNT:-12}" validation/device/ncu_kernels.sh \
    > /dev/null 2>&1
done
# SPHERIC (target 2), L2 kept: the list build against the rates pass, the step's other kernels
OUT="$OUT/ncu" B="$B" NCU_CACHE=none NCU_STEPS=12 \
  NCU_CASES="spheric|spheric_dam_break|scene.dp=0.0094,$V|FillNeighbourList|FluidRates|AdamiWallState|VerletStep|reduce_one_pass|EosPressure|${NCU_SPH_SKIP:-4}|${NCU_SPH_COUNT:-12}" \
  validation/device/ncu_kernels.sh > /dev/null 2>&1
cat "$OUT/ncu/summary.txt" >> "$OUT/summary.txt" 2>/dev/null
export B OLD="$B" PARTS="${PARTS:-tests collapse collapse2}" BUDGET=$(( ${BUDGET:-480} - ($(date +%s) - T0) ))
export TESTS="${TESTS:-test_column_collapse:*}"
export COLLAPSE_CASES="column_collapse:scene.dp=0.001,$V;column_collapse:scene.dp=0.002,$V"
export COLLAPSE_BUILDS="base=$B mb5=$MB5 mb6=$MB6 base2=$B mb5b=$MB5 mb6b=$MB6"
export COLLAPSE2_CASES="column_collapse:scene.dp=0.001"
export COLLAPSE2_BUILDS="base=$B mb5=$MB5 mb6=$MB6 base2=$B mb5b=$MB5 mb6b=$MB6"
OUT="$OUT" validation/device/call_list_build.sh
