#!/usr/bin/env bash
# The benchmark suite of issue 6, for one call on the GPU machine (device tool). Times named cases at several sizes
# with gransph_bench (median of repeats after a warm-up, per-stage breakdown), each fast-path option against its
# reference (sph.rebuild = always), and writes bench.json / bench.csv / summary.txt under $OUT.
#
#   BUILD=build-cuda benchmarks/run_device.sh            # binaries carried from this machine, else built there
#   SETS="collapse dam2d hydro3d staticbed" benchmarks/run_device.sh
#   BUILD_DOUBLE=build-cuda-double ... also times the double-precision build on the same cases (float vs double)
#   SETS="spheric scaling2d scaling3d" ...             # SPHERIC test 2 at 1.4 M particles; 2D and 3D size scaling
#   SETS=cpu16 BUILD_CPU=build/cpu ...                 # OpenMP scaling of the CPU build (1, 2, 4, 8, 16 threads)
#   validation/device/call_perf.sh runs all of these in one device call (builds included).
#
# Sets: collapse staticbed dam2d hydro3d (fast path against sph.rebuild=always), lanes (wall list, lanes per particle,
# fixed-dt check interval, cells per support, A/B), rows (step 5, row ranges, alone), largest3d (the largest two-phase 3D problem in the card's memory), scaling3d_tp (the two-phase half of scaling3d), spheric, spheric_late (SPHERIC after
# 2000 warm-up steps, t ~ 0.4 s: the surge has reached the obstacle), scaling2d (dam break, static bed), collapse2d
# (column collapse at 4 mm ... 0.125 mm, adaptive dt), scaling3d (3D hydrostatic tank, 1e5 to 2e7 particles), double
# (float then double on the same cases: needs BUILD_DOUBLE), cpu16 (needs BUILD_CPU). scaling3d also times the two-phase
# static bed in 3D (periodic in x and y); the column collapse and the dry collapse are 2D only.
# Environment: LOGDIR (last.txt, bench-full.txt, build.log; default $OUT), SMALL=1 (tiny sizes and step counts, to
# check the script on a CPU build), DEADLINE (epoch seconds: a run whose estimate would end later is skipped and
# logged), SKIP_BUILD=1 (never build gransph_bench here), NO_TABLE=1 (no table at the end), HEADER=0 (no GPU line),
# AUTO_DOUBLE=0 (BUILD_DOUBLE does not add the double set), CPU_THREADS (cpu16's thread counts, "1 2 4 8 16").
set -uo pipefail
OUT="${OUT:-/tmp/gransph-bench}"
LOGDIR="${LOGDIR:-$OUT}"
mkdir -p "$OUT" "$LOGDIR"
BUILD="${BUILD:-build-cuda}"
SETS="${SETS:-collapse staticbed dam2d hydro3d}"
SMALL="${SMALL:-0}"
DEADLINE="${DEADLINE:-0}"
if [ -n "${BUILD_DOUBLE:-}" ] && [ "${AUTO_DOUBLE:-1}" = "1" ] && [[ " $SETS " != *" double "* ]]; then SETS="$SETS double"; fi
export PATH="/usr/local/cuda/bin:$PATH"
log() { echo "[$(date +%T)] $*" | tee -a "$OUT/summary.txt"; }
pick() { if [ "$SMALL" = "1" ]; then echo "$2"; else echo "$1"; fi; }  # pick FULL SMALL
if [ "${HEADER:-1}" = "1" ] && command -v nvidia-smi > /dev/null; then
  nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader | tee -a "$OUT/summary.txt"
fi
B="$BUILD/benchmarks/gransph_bench"
if ! "$B" --list > /dev/null 2>&1; then
  if [ "${SKIP_BUILD:-0}" = "1" ]; then
    log "no runnable $B (SKIP_BUILD=1: not building it; its runs will fail)"
  else
    log "no runnable $B: building it"
    cmake -S . -B "$BUILD" -DGRANSPH_BACKEND=cuda -DCMAKE_BUILD_TYPE=Release -DGRANSPH_BUILD_TESTS=OFF \
      -DGRANSPH_BUILD_VALIDATION=OFF -DGRANSPH_WITH_VTK=OFF > "$LOGDIR/build.log" 2>&1 \
      && cmake --build "$BUILD" -j 16 --target gransph_bench >> "$LOGDIR/build.log" 2>&1 \
      || { log "build FAILED"; tail -30 "$LOGDIR/build.log"; }
  fi
fi
SKIPPED=0
# bench label case steps args... (args: parameter overrides name=value). Per call, as prefix assignments:
# W warm-up steps (50), R repeats (5), NP=1 no profiled run, EST expected seconds of the whole run (30; used for
# the DEADLINE and for the timeout, 3 x EST, at least 60 s; default 40), BIN another gransph_bench, TH OMP_NUM_THREADS.
# SMALL=1 divides steps by 20 and warm-up by 10 and caps the repeats at 2 and the estimate at 5 s.
bench() {
  local label=$1 case=$2 steps=$3; shift 3
  local w=${W:-50} r=${R:-5} est=${EST:-40} bin=${BIN:-$B}
  if [ "$SMALL" = "1" ]; then
    steps=$(( steps / 20 > 2 ? steps / 20 : 2 )); w=$(( w / 10 > 1 ? w / 10 : 1 )); r=$(( r < 2 ? r : 2 ))
    est=$(( est < 5 ? est : 5 ))
  fi
  local sets=() prof=() now tmo
  for s in "$@"; do sets+=(--set "$s"); done
  [ "${NP:-0}" = "1" ] && prof=(--no-profile)
  now=$(date +%s)
  tmo=$(( 3 * est > 60 ? 3 * est : 60 ))
  if [ "$DEADLINE" -gt 0 ]; then
    if (( now + est > DEADLINE )); then
      log "  SKIPPED (time: ~${est} s, $(( DEADLINE - now )) s left): $case $label $*"
      echo "$label $case $*" >> "$LOGDIR/skipped.txt"
      SKIPPED=$((SKIPPED + 1))
      return 0
    fi
    (( now + tmo > DEADLINE + 5 )) && tmo=$(( DEADLINE + 5 - now ))
  fi
  if [ ! -x "$bin" ]; then
    log "  $case $label: no binary $bin"
    return 0
  fi
  local t0=$SECONDS
  timeout "$tmo" env ${TH:+OMP_NUM_THREADS=$TH} "$bin" --case "$case" --steps "$steps" --warmup "$w" --repeats "$r" \
    "${prof[@]}" --label "$label" --json "$OUT/bench.json" --csv "$OUT/bench.csv" "${sets[@]}" < /dev/null > "$LOGDIR/last.txt" 2>&1
  local rc=$?
  grep -v "^column collapse (loose): chi" "$LOGDIR/last.txt" | head -1 | cut -c1-230 | tee -a "$OUT/summary.txt"
  echo "    ($(( SECONDS - t0 )) s wall, estimate ${est} s)" >> "$OUT/summary.txt"
  [ $rc -eq 0 ] || { log "  $case $label: exit $rc"; tail -3 "$LOGDIR/last.txt" | tee -a "$OUT/summary.txt"; }
  { echo "=== $label $case steps=$steps warmup=$w repeats=$r ${TH:+threads=$TH} $*"; cat "$LOGDIR/last.txt"; } \
    >> "$LOGDIR/bench-full.txt"
}
both() {  # case steps args...: the fast path (skin) and the reference (rebuild every step)
  local case=$1 steps=$2; shift 2
  bench skin "$case" "$steps" "$@"
  bench always "$case" "$steps" "$@" sph.rebuild=always
}
# table_run label case args...: rows "size steps warmup repeats noprofile est" from stdin; size goes to SIZE_PARAM.
table_run() {
  local label=$1 case=$2; shift 2
  local size st w r np e
  while read -r size st w r np e; do
    [ -n "$size" ] || continue
    W=$w R=$r NP=$np EST=$e bench "$label" "$case" "$st" "$@" "$SIZE_PARAM=$size"
  done
}
STATIC_BED="scene.dp=1e-3 scene.bed_height=0.05 scene.water_depth=0.11 rheology.nu_max=0.028 time.fixed_dt=1e-5"
HYDRO64="scene.dim=3 scene.depth=0.4 scene.width=0.2 scene.particles_deep=64"   # 110 188 particles
# Two-phase 3D: the static bed periodic in x and y (dp 1 mm, bed 5 cm under 11 cm of water, fixed dt 1e-5 s),
# n x n columns of 113 particles: 1.0e5 (30), 1.0e6 (94), 1.0e7 (298), 2.0e7 (421). Part of scaling3d, and a set of
# its own (scaling3d_tp).
scaling3d_two_phase() {
  log "3D scaling, two phase: static bed (periodic in x and y), 1.0e5 to 2.0e7 particles"
  # shellcheck disable=SC2086
  SIZE_PARAM=scene.columns table_run scaling3d static_bed scene.dim=3 $STATIC_BED <<< "$(pick "
    30   100 20 3 0 5
    94    50 10 3 0 8
    298   10  3 3 1 25
    421    8  3 3 1 40" "
    10    20  5 2 0 3
    12    20  5 2 0 3")"
}
for set in $SETS; do
  case $set in
    collapse)
      log "two-phase column collapse (loose, gate removed; fixed dt 1e-5 s as the paper)"
      for dp in 0.002 0.001; do both column_collapse 400 scene.dp=$dp time.fixed_dt=1e-5; done
      bench adaptive-dt column_collapse 400 scene.dp=0.001
      ;;
    staticbed)
      log "two-phase static bed (113 k particles at 1 mm; fixed dt 1e-5 s)"
      # shellcheck disable=SC2086
      both static_bed 400 $STATIC_BED scene.columns=1000
      ;;
    dam2d)
      log "single-phase 2D dam break"
      for dp in ${DAM_DPS:-0.01 0.005 0.0025 0.00125}; do both dam_break 400 scene.dp=$dp; done
      ;;
    hydro3d)
      log "single-phase 3D hydrostatic tank"
      [ "${HYDRO_SMALL:-1}" = "1" ] && both hydrostatic 200 scene.dim=3 scene.depth=0.2 scene.width=0.1 scene.particles_deep=32
      # shellcheck disable=SC2086
      both hydrostatic 200 $HYDRO64
      ;;
    spheric)
      # N = fluid + tank shell (4 layers) + obstacle: 213 488 at dp 0.02, 1 379 293 at dp 0.0094 (819 274 fluid),
      # 45 574 at 0.04 (N ~ 0.686/dp^3 + 46.6/dp^2: the walls scale as dp^-2, not dp^-3).
      log "SPHERIC test 2 (3D dam break against a box, Wendland, h = 2 dp); issue: 3.29 ms/step, 1.1e11 pairs/s at 1.4 M"
      SIZE_PARAM=scene.dp table_run spheric spheric_dam_break <<< "$(pick "
        0.02    50 50 3 0 6
        0.0094  50 50 3 0 12" "
        0.04    50 50 3 0 5")"
      W=50 R=3 EST=14 bench spheric-always spheric_dam_break 50 "scene.dp=$(pick 0.0094 0.04)" sph.rebuild=always
      ;;
    spheric_late)
      log "SPHERIC at 1.4 M after 2000 warm-up steps (t ~ 0.4 s: the surge at the obstacle, lists rebuilt often)"
      W=$(pick 2000 20) R=3 NP=1 EST=60 bench spheric-late spheric_dam_break 50 "scene.dp=$(pick 0.0094 0.04)"
      ;;
    scaling2d)
      # dam break: N = 2/dp^2 + 30/dp + 18 (10 930 ... 9.94 M); static bed at dp 1 mm: N = 113 x columns.
      log "2D scaling, single phase: dam break (adaptive dt), 1.1e4 to 9.9e6 particles"
      SIZE_PARAM=scene.dp table_run scaling2d dam_break <<< "$(pick "
        0.015    200 50 3 0 3
        0.0045   200 50 3 0 3
        0.0014   200 30 3 0 5
        0.0008   100 20 3 1 6
        0.00045   50 10 3 1 12" "
        0.05     200 50 3 0 3
        0.03     200 50 3 0 3")"
      log "2D scaling, two phase: static bed (dp 1 mm, periodic, fixed dt 1e-5 s), 1.1e4 to 1.0e7 particles"
      # shellcheck disable=SC2086
      SIZE_PARAM=scene.columns table_run scaling2d static_bed $STATIC_BED <<< "$(pick "
        100      200 50 3 0 3
        1000     200 50 3 0 3
        10000    200 30 3 0 5
        30000    100 20 3 1 6
        88500     50 10 3 1 12" "
        20       200 50 3 0 3
        40       200 50 3 0 3")"
      ;;
    collapse2d)
      # N ~ 0.1048/dp^2 + 3.3/dp: 7.5 k (4 mm) ... 108 k (1 mm) ... 6.7 M (0.125 mm); the host builds the scene in
      # ~1.5 us per particle (chi fit), hence the larger estimates.
      log "2D scaling, two phase: column collapse (loose, adaptive dt), 7.5e3 to 6.7e6 particles"
      SIZE_PARAM=scene.dp table_run collapse2d column_collapse <<< "$(pick "
        0.004     200 50 3 0 3
        0.001     200 50 3 0 3
        0.0005    200 30 3 0 4
        0.00025   100 20 3 1 8
        0.000125   50 10 3 1 15" "
        0.008     200 50 3 0 3
        0.006     200 50 3 0 3")"
      ;;
    scaling3d)
      # width = depth = 0.5 m, n particles deep: N = n^3 + (n+6)^2 (3 + 1.5 n) - 1.5 n^3
      # (101 308 at 40, 653 708 at 80, 2.45 M at 128, 6.53 M at 180, 19.9 M at 264).
      log "3D scaling, single phase: hydrostatic tank (width = depth = 0.5 m), 1.0e5 to 2.0e7 particles"
      SIZE_PARAM=scene.particles_deep table_run scaling3d hydrostatic scene.dim=3 scene.depth=0.5 scene.width=0.5 <<< "$(pick "
        40   100 20 3 0 4
        80   100 20 3 0 5
        128   30 10 3 1 7
        180   10  5 3 1 8
        264    8  3 3 1 20" "
        8    100 20 3 0 3
        12   100 20 3 0 3")"
      scaling3d_two_phase
      ;;
    lanes)
      # Fast path, step 3 (docs/performance.md): the wall passes over a wall list with a team of lanes per wall, a
      # team of lanes per particle in the mixture/fluid passes, and step 4, the fixed-dt check interval. Each line
      # changes one thing from the line before; "ref" is the pre-session-5 code path. Every option is explicit (the
      # defaults chosen from these measurements, gpu.lanes 0 and gpu.wall_list auto, would change the lines).
      log "fast path steps 3-4: wall list, lanes per particle, fixed-dt check interval (two-phase collapse, SPHERIC)"
      cc="scene.dp=$(pick 0.001 0.004) time.fixed_dt=1e-5"
      ref="gpu.wall_list=off gpu.wall_lanes=1 gpu.lanes=1 time.fixed_dt_check_interval=1"
      # shellcheck disable=SC2086
      {
        W=50 R=5 EST=4 bench lanes:ref column_collapse 400 $cc $ref
        W=50 R=5 EST=4 bench lanes:list column_collapse 400 $cc gpu.wall_list=on gpu.wall_lanes=1 gpu.lanes=1 time.fixed_dt_check_interval=1
        W=50 R=5 EST=4 bench lanes:list+wl8 column_collapse 400 $cc gpu.wall_list=on gpu.wall_lanes=8 gpu.lanes=1 time.fixed_dt_check_interval=1
        W=50 R=5 EST=4 bench lanes:+ci16 column_collapse 400 $cc gpu.wall_list=on gpu.wall_lanes=8 gpu.lanes=1 time.fixed_dt_check_interval=16
        for L in 2 4 8; do W=50 R=5 EST=4 bench lanes:L$L column_collapse 400 $cc gpu.wall_list=on gpu.wall_lanes=8 gpu.lanes=$L; done
        W=50 R=5 EST=4 bench lanes:wl32 column_collapse 400 $cc gpu.wall_list=on gpu.wall_lanes=32 gpu.lanes=1
        W=50 R=5 EST=4 bench lanes:cps2 column_collapse 400 $cc gpu.wall_list=on gpu.lanes=1 sph.cells_per_support=2
        # step 5 (sph.row_ranges): the defaults (gpu.lanes 0 = 2 lanes here) without and with row ranges
        W=50 R=5 EST=4 bench lanes:default column_collapse 400 $cc
        W=50 R=5 EST=4 bench lanes:rows column_collapse 400 $cc sph.row_ranges=true
        # the paper's spacing, 2 mm (~27 k particles): the small-problem case lanes are meant for
        W=50 R=5 EST=4 bench lanes:ref column_collapse 400 "scene.dp=$(pick 0.002 0.006)" time.fixed_dt=1e-5 $ref
        for L in 1 2 4 8; do W=50 R=5 EST=4 bench lanes:L$L column_collapse 400 "scene.dp=$(pick 0.002 0.006)" time.fixed_dt=1e-5 gpu.wall_list=on gpu.lanes=$L; done
        W=50 R=5 EST=4 bench lanes:rows column_collapse 400 "scene.dp=$(pick 0.002 0.006)" time.fixed_dt=1e-5 sph.row_ranges=true
        # single phase 3D at 1.4 M (the GPU is full here: lanes change the memory access, not the occupancy)
        sp="scene.dp=$(pick 0.0094 0.04)"
        W=30 R=3 EST=10 bench lanes:ref spheric_dam_break 50 $sp gpu.wall_list=off gpu.wall_lanes=1 gpu.lanes=1
        for L in 1 2 4 8; do W=30 R=3 EST=10 bench lanes:L$L spheric_dam_break 50 $sp gpu.wall_list=on gpu.lanes=$L; done
        W=30 R=3 EST=10 bench lanes:cps2 spheric_dam_break 50 $sp gpu.wall_list=on gpu.lanes=1 sph.cells_per_support=2
        W=30 R=3 EST=10 bench lanes:default spheric_dam_break 50 $sp
        W=30 R=3 EST=10 bench lanes:default+cps2 spheric_dam_break 50 $sp sph.cells_per_support=2
        W=30 R=3 EST=10 bench lanes:rows spheric_dam_break 50 $sp sph.row_ranges=true
        W=30 R=3 EST=10 bench lanes:rows+cps2 spheric_dam_break 50 $sp sph.row_ranges=true sph.cells_per_support=2
      }
      ;;
    rows)
      # Fast path step 5 alone (sph.row_ranges) against the defaults, at 108 k and 27 k (two-phase collapse, fixed dt)
      # and in SPHERIC 1.4 M, where also two cells per support with the wall passes over all particles (the wall
      # list with 8 lanes cost +0.56 ms there in session 5).
      log "fast path step 5: row ranges against the defaults; SPHERIC cells_per_support 2 with the walls over all"
      # shellcheck disable=SC2086
      {
        for dpc in $(pick "0.001 0.002" "0.004 0.006"); do
          W=50 R=5 EST=4 bench rows:default column_collapse 400 scene.dp=$dpc time.fixed_dt=1e-5
          W=50 R=5 EST=4 bench rows:rows column_collapse 400 scene.dp=$dpc time.fixed_dt=1e-5 sph.row_ranges=true
        done
        sp="scene.dp=$(pick 0.0094 0.04)"
        W=30 R=3 EST=10 bench rows:default spheric_dam_break 50 $sp
        W=30 R=3 EST=10 bench rows:rows spheric_dam_break 50 $sp sph.row_ranges=true
        W=30 R=3 EST=10 bench rows:cps2+walls-all spheric_dam_break 50 $sp sph.cells_per_support=2 gpu.wall_list=off
        W=30 R=3 EST=10 bench rows:cps2+walls-all+rows spheric_dam_break 50 $sp sph.cells_per_support=2 gpu.wall_list=off sph.row_ranges=true
      }
      ;;
    scaling3d_tp)
      scaling3d_two_phase
      ;;
    largest3d)
      # The largest two-phase 3D problem that fits the card (issue 6, target 3): the static bed at 2.0e7 particles
      # gives the device bytes per particle, then n x n columns sized for 85 % of the free memory run a few steps.
      log "largest two-phase 3D problem: static bed, sized from the bytes per particle at 2.0e7"
      # shellcheck disable=SC2086
      W=2 R=1 NP=1 EST=40 bench largest3d:probe static_bed 5 scene.dim=3 $STATIC_BED scene.columns=$(pick 421 12)
      cols=$(python3 - "$OUT/bench.json" "$(pick 0 1)" <<'PY'
import json, math, subprocess, sys
try:
    rows = json.load(open(sys.argv[1]))
except (OSError, ValueError):
    rows = []
rows = [r for r in rows if r.get("label") == "largest3d:probe" and r.get("device_bytes_per_particle", 0) > 0]
if sys.argv[2] == "1" or not rows:
    print(14)
    sys.exit()
bpp = rows[-1]["device_bytes_per_particle"]
free = int(subprocess.run(["nvidia-smi", "--query-gpu=memory.free", "--format=csv,noheader,nounits"],
                          capture_output=True, text=True).stdout.split()[0]) * 2**20
# 85 % of the free memory, at most 1000 x 1000 columns (1.1e8 particles: the scene is built on the host, ~1 us each)
print(min(int(math.sqrt(0.85 * free / bpp / 113)), 1000))
PY
)
      log "  largest3d: $cols x $cols columns (~$(( cols * cols * 113 )) particles)"
      # shellcheck disable=SC2086
      W=1 R=1 NP=1 EST=100 bench largest3d:max static_bed 3 scene.dim=3 $STATIC_BED scene.columns=$cols
      ;;
    double)
      if [ -z "${BUILD_DOUBLE:-}" ] || ! "$BUILD_DOUBLE/benchmarks/gransph_bench" --list > /dev/null 2>&1; then
        log "double: no runnable ${BUILD_DOUBLE:-(BUILD_DOUBLE unset)}/benchmarks/gransph_bench"
      fi
      log "float against double (same cases, same options; each case float then double)"
      fd() {  # est case steps args...
        local e=$1; shift
        W=50 R=3 EST=$e BIN=$B bench double:float "$@"
        W=50 R=3 EST=$e BIN="${BUILD_DOUBLE:-none}/benchmarks/gransph_bench" bench double:double "$@"
      }
      fd 4 column_collapse 400 "scene.dp=$(pick 0.001 0.004)" time.fixed_dt=1e-5       # 108 090 particles
      fd 4 dam_break 400 "scene.dp=$(pick 0.0025 0.03)"                                # 332 018
      # shellcheck disable=SC2046
      fd 4 hydrostatic 200 $(pick "$HYDRO64" "scene.dim=3 scene.particles_deep=10")    # 110 188
      fd 6 spheric_dam_break 50 "scene.dp=$(pick 0.015 0.04)"                          # 428 885
      ;;
    cpu16)
      cb="${BUILD_CPU:-build}/benchmarks/gransph_bench"
      log "CPU build, OpenMP threads ${CPU_THREADS:-1 2 4 8 16} ($(getconf _NPROCESSORS_ONLN) CPUs; $cb; OMP_PROC_BIND=close OMP_PLACES=cores)"
      for t in ${CPU_THREADS:-1 2 4 8 16}; do
        e1=$(( 14 / t + 2 )); e2=$(( 7 / t + 2 ))  # estimates (s): 16 ... 2 and 9 ... 2
        OMP_PROC_BIND=close OMP_PLACES=cores TH=$t BIN=$cb W=3 R=3 NP=1 EST=$e1 \
          bench cpu16:omp$t dam_break 10 "scene.dp=$(pick 0.0025 0.03)"
        OMP_PROC_BIND=close OMP_PLACES=cores TH=$t BIN=$cb W=10 R=3 NP=1 EST=$e2 \
          bench cpu16:omp$t column_collapse 40 "scene.dp=$(pick 0.002 0.006)" time.fixed_dt=1e-5
      done
      ;;
    *) log "unknown set '$set'" ;;
  esac
done
[ "$SKIPPED" -gt 0 ] && log "$SKIPPED runs skipped for time (list: skipped.txt)"
if [ "${NO_TABLE:-0}" != "1" ] && [ -f "$OUT/bench.json" ]; then
python3 - "$OUT/bench.json" <<'PY' | tee -a "$OUT/summary.txt"
import json, sys
recs = json.load(open(sys.argv[1]))
print(f"{'case':16s} {'label':12s} {'N':>9s} {'nb':>6s} {'ms/step':>9s} {'Mpart-st/s':>11s} {'Gpair/s':>8s} {'rebuild/st':>10s} {'B/part':>7s}")
for r in recs:
    print(f"{r['case']:16s} {r['label']:12s} {r['particles']:9d} {r['mean_neighbours']:6.1f} {r['ms_per_step_median']:9.4f} "
          f"{r['particle_steps_per_s']/1e6:11.1f} {r['pair_interactions_per_s']/1e9:8.2f} {r['rebuilds_per_step']:10.3f} "
          f"{r.get('device_bytes_per_particle', -1):7.0f}")
PY
fi
log "benchmarks done"
