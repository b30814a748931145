#!/usr/bin/env bash
# Session 28's device call: gpu.end_check_in_dt (the end-of-step check in the next step's dt reduction) on one
# binary, off/on/off/on, for the 2D loose column with the leapfrog at 1 mm and 2 mm and with the midpoint scheme at
# 1 mm, with the GPU tests of the change first; gpu.wall_lanes 4 and 16 on the same cases, to see whether the walls'
# pass (16 us at 1 mm) moves with its team size. B: the binaries (benchmarks/gransph_bench,
# tests/.../test_column_collapse, problems/column_collapse/gransph_column_collapse), e.g. devbin/s28. Last, the resume
# check of cli.collapse_resume_end_check_in_dt on the GPU (both integrators): the final frames of the uninterrupted
# and the resumed run go back under $OUT/resume/ for tools/compare on the project machine.
#   B=devbin/s28 validation/device/call_end_check.sh
set -uo pipefail
B="${B:?B not set}"
V="time.integrator=verlet"
export B OLD="$B" PARTS="${PARTS:-tests collapse collapse2}" BUDGET="${BUDGET:-500}"
export TESTS="${TESTS:-test_column_collapse:*EndCheckInDt*:*DtOnDevice*:*FusedEnd*:*WallsInOnePass*:*LaggedStrainClosuresInTheUpdate*}"
export COLLAPSE_CASES="column_collapse:scene.dp=0.001,$V;column_collapse:scene.dp=0.002,$V"
export COLLAPSE_BUILDS="${COLLAPSE_BUILDS:-off=$B:gpu.end_check_in_dt=false on=$B off2=$B:gpu.end_check_in_dt=false on2=$B wl4=$B:gpu.wall_lanes=4 wl16=$B:gpu.wall_lanes=16}"
export COLLAPSE2_CASES="column_collapse:scene.dp=0.001"
export COLLAPSE2_BUILDS="off=$B:gpu.end_check_in_dt=false on=$B off2=$B:gpu.end_check_in_dt=false on2=$B"
validation/device/call_list_build.sh
CC="$B/problems/column_collapse/gransph_column_collapse"
common="--scene.dp 0.008 --scene.flume_length 0.3 --time.fixed_dt 2e-5 --time.fixed_dt_check_interval 1 --sph.cell_skin 0.01
  --output.frame_interval 0.01 --output.probe_interval 0.002 --output.checkpoint_interval 0"
for integ in midpoint verlet; do
  d="${OUT:-/tmp/gransph-call}/resume/$integ"; mkdir -p "$d"
  # shellcheck disable=SC2086
  { "$CC" $common --time.integrator $integ --time.end 0.02 -o "res/ra-$integ" \
    && "$CC" $common --time.integrator $integ --time.end 0.01 -o "res/rb-$integ" \
    && "$CC" $common --time.integrator $integ --time.end 0.02 -o "res/rb-$integ" --resume; } > "$d/log.txt" 2>&1
  echo "resume $integ rc $?" | tee -a "${OUT:-/tmp/gransph-call}/summary.txt"
  for r in ra rb; do f=$(ls res/$r-$integ/frames_*.h5 2>/dev/null | sort | tail -1); [ -n "$f" ] && cp "$f" "$d/$r-last.h5"; done
done
