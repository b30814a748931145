#!/usr/bin/env bash
# Session 20's device call: SPHERIC's list build (a row's range from two table loads; the team build, gpu.list_lanes)
# against the binaries before it (OLD), then the dense column with the two-phase leapfrog at 2 mm for what is left of
# the budget. Parts, in the order PARTS names them:
#   whole    SPHERIC (the leapfrog) over its whole 1 s (10 x 580 steps after 20: steps 20-5 820, the run's 5 820
#            steps), OLD, B, and B with gpu.list_lanes 4; the mean of the repeats is the whole run's ms/step;
#   sweep    B's SPHERIC with gpu.list_lanes 1, 2, 8 and 32 over 3 x 600 steps;
#   ncu      Nsight Compute of the list build in SPHERIC: OLD's and B's one-thread build, B's team build at 4 lanes;
#   tests    test_neighbours on the GPU (the team-built rows against the cell walk, lanes 4, 8 and 32);
#   collapse the 2D two-phase leapfrog at 1 mm and 2 mm, OLD against B (the build is rare there: expected equal);
#   dense    collapse_runs.sh: the dense column, leapfrog, 2 mm, to 33 s, with DENSE_B's column_collapse, resumed
#            from runs/dense-verlet when carried; what it leaves in $OUT/runs.tar.gz continues it.
#   B=devbin/cc31 OLD=devbin/cc29 DENSE_B=devbin/cc29 BUDGET=560 validation/device/call_list_build.sh
set -uo pipefail
T0=$(date +%s)
OUT="${OUT:-/tmp/gransph-call}"
B="${B:-devbin/cc31}"
OLD="${OLD:-devbin/cc29}"
DENSE_B="${DENSE_B:-$OLD}"
BUDGET="${BUDGET:-560}"
PARTS="${PARTS:-whole sweep ncu tests collapse dense}"
SP="spheric_dam_break:scene.dp=0.0094"
V="time.integrator=verlet"
mkdir -p "$OUT" res
now() { echo $(( $(date +%s) - T0 )); }
log() { echo "[+$(now)s] $*" | tee -a "$OUT/summary.txt"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader | tee -a "$OUT/summary.txt"
log "binaries: new $(cat "$B/COMMIT" 2>/dev/null || echo unknown), old $(cat "$OLD/COMMIT" 2>/dev/null || echo unknown); parts: $PARTS"
ab() {  # dir steps repeats cases builds
  mkdir -p "$OUT/$1"
  OUT="$OUT/$1" AB_STEPS=$2 AB_REPEATS=$3 AB_CASES="$4" AB_BUILDS="$5" validation/device/ab_binaries.sh > "res/$1.log" 2>&1
  log "$1 rc $?"
  cat "$OUT/$1/summary.txt" >> "$OUT/summary.txt" 2>/dev/null
}
for part in $PARTS; do
  case $part in
    whole) ab whole 580 10 "$SP" "old=$OLD:$V new=$B:$V team4=$B:$V,gpu.list_lanes=4" ;;
    sweep) ab sweep 600 3 "$SP" "l1=$B:$V l2=$B:$V,gpu.list_lanes=2 l8=$B:$V,gpu.list_lanes=8 l32=$B:$V,gpu.list_lanes=32" ;;
    ncu)
      c="spheric_dam_break|scene.dp=0.0094,$V"
      OUT="$OUT/ncu" B="$OLD" NCU_CASES="old-build|$c|FillNeighbourList|2|1" validation/device/ncu_kernels.sh > res/ncu-old.log 2>&1
      OUT="$OUT/ncu" B="$B" NCU_CASES="new-build|$c|FillNeighbourList<|2|1;team4-build|$c,gpu.list_lanes=4|FillNeighbourListTeam|2|1" \
        validation/device/ncu_kernels.sh > res/ncu-new.log 2>&1
      log "ncu done"
      cat "$OUT/ncu/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    tests)
      OUT="$OUT" B="$B" BUDGET=$(( BUDGET - $(now) )) PARTS=tests TESTS="test_neighbours:*" \
        validation/device/call_hold_and_collapse.sh > res/tests.log 2>&1
      log "tests rc $?" ;;
    collapse) ab collapse 600 3 "column_collapse:scene.dp=0.001,$V;column_collapse:scene.dp=0.002,$V" "old=$OLD new=$B" ;;
    dense)
      left=$(( BUDGET - $(now) - 45 ))
      if [ "$left" -gt 30 ]; then
        OUT="$OUT" BIN="$DENSE_B" BUDGET=$left SERIAL=1 \
          RUNS="dense-verlet:--scene.configuration,dense,--time.end,33,--time.integrator,verlet" \
          validation/device/collapse_runs.sh > res/dense.log 2>&1
        log "dense rc $?"
        cat res/summary.txt >> "$OUT/summary.txt" 2>/dev/null
      else
        log "dense: no time left ($left s)"
      fi ;;
    *) log "unknown part '$part' (whole, sweep, ncu, tests, collapse, dense)" ;;
  esac
done
log "call done"
