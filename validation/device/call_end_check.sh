#!/usr/bin/env bash
# Session 28's device call: gpu.end_check_in_dt (the end-of-step check in the next step's dt reduction) on one
# binary, off/on/off/on, for the 2D loose column with the leapfrog at 1 mm and 2 mm and with the midpoint scheme at
# 1 mm, with the GPU tests of the change first; gpu.wall_lanes 4 and 16 on the same cases, to see whether the walls'
# pass (16 us at 1 mm) moves with its team size. B: the binaries (benchmarks/gransph_bench,
# tests/.../test_column_collapse), e.g. devbin/s28.
#   B=devbin/s28 validation/device/call_end_check.sh
set -uo pipefail
B="${B:?B not set}"
V="time.integrator=verlet"
export B OLD="$B" PARTS="${PARTS:-tests collapse collapse2}" BUDGET="${BUDGET:-500}"
export TESTS="${TESTS:-test_column_collapse:*EndCheckInDt*:*DtOnDevice*:*FusedEnd*:*WallsInOnePass*:*LaggedStrainClosuresInTheUpdate*}"
export COLLAPSE_CASES="column_collapse:scene.dp=0.001,$V;column_collapse:scene.dp=0.002,$V"
export COLLAPSE_BUILDS="off=$B:gpu.end_check_in_dt=false on=$B off2=$B:gpu.end_check_in_dt=false on2=$B wl4=$B:gpu.wall_lanes=4 wl16=$B:gpu.wall_lanes=16"
export COLLAPSE2_CASES="column_collapse:scene.dp=0.001"
export COLLAPSE2_BUILDS="off=$B:gpu.end_check_in_dt=false on=$B off2=$B:gpu.end_check_in_dt=false on2=$B"
exec validation/device/call_list_build.sh
