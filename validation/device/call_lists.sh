#!/usr/bin/env bash
# Session 15's device call: the leapfrog's skin rule without a margin (sph.skin_margin -1 = 0 for verlet) and the
# walls' rows holding their fluid neighbours only (sph.wall_rows_fluid_only), against the binaries before them
# (OLD, devbin/cc15) and against each other on one binary (B). Parts, in the order PARTS names them:
#   tests    GPU tests of the change: test_neighbours (all, the wall rows included), test_dam_break (all, the
#            margin-free lists checked at every step among them);
#   ab       gransph_bench (ab_binaries.sh, 3 x 300 steps after 20, with the per-stage profile): SPHERIC at the
#            benchmark's spacing with verlet in the old binary, the new one with each change alone and both, and the
#            midpoint scheme old/new (where only the wall rows change); the 2D dam break at dp 3 mm old/new; the
#            2D two-phase collapse at 1 and 2 mm old/new (the wall rows only: it is a midpoint scene);
#   skin     the new binary's SPHERIC (verlet) at sph.cell_skin SKINS;
#   spheric  SPHERIC to SPHERIC_T_END s with verlet in the new binary (probes every 5 ms): the rebuilds over a whole
#            run and the accuracy against session 14's series (benchmarks/results/spheric-1s-h100-session14-*.csv);
#   ab2      SPHERIC (verlet) in OLD against B only (a second round of changes);
#   abx      ABX_CASES against ABX_BUILDS (ab_binaries.sh's forms; default SPHERIC, verlet, OLD against B); abx2
#            reads ABX2_CASES and ABX2_BUILDS, and so on;
#   lanes    the new binary's SPHERIC (verlet) with each of LANES_SETS (threads per particle and per wall);
#   water    the flume's water at rest (scene.configuration water) with the 6 mm deposit's settings, WATER_SHARE s;
#   ncu      Nsight Compute on NCU_CASES (ncu_kernels.sh);
#   waters   variants of the still water side by side (water_variants.sh: VARIANTS, WATERS_SHARE s, WATERS_B);
#   hold     call_hold_and_collapse.sh's hold part (HOLD_DIR, HOLD_STEPS, HOLD_SHARE; the binaries of HOLD_B, default B).
#   B=devbin/cc16 OLD=devbin/cc15 PARTS="tests ab skin spheric" validation/device/call_lists.sh
set -uo pipefail
T0=$(date +%s)
OUT="${OUT:-/tmp/gransph-call}"
B="${B:-devbin/cc16}"
OLD="${OLD:-devbin/cc15}"
BUDGET="${BUDGET:-560}"
PARTS="${PARTS:-tests ab skin spheric}"
SP="spheric_dam_break:scene.dp=0.0094"
mkdir -p "$OUT" res
now() { echo $(( $(date +%s) - T0 )); }
log() { echo "[+$(now)s] $*" | tee -a "$OUT/summary.txt"; }
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee -a "$OUT/summary.txt"
log "binaries: new $(cat "$B/COMMIT" 2>/dev/null || echo unknown), old $(cat "$OLD/COMMIT" 2>/dev/null || echo unknown); parts: $PARTS"
V="time.integrator=verlet"

for part in $PARTS; do
  case $part in
    tests)
      OUT="$OUT" B="$B" BUDGET=$(( BUDGET - $(now) )) PARTS=tests \
        TESTS="${TESTS:-test_neighbours:* test_dam_break:* test_column_collapse:*NeighbourList*:*PairRecords*:*DtOnDevice*}" \
        validation/device/call_hold_and_collapse.sh > res/tests.log 2>&1
      log "tests rc $?" ;;
    ab)
      mkdir -p "$OUT/ab"
      OUT="$OUT/ab" AB_STEPS="${AB_STEPS:-300}" AB_CASES="$SP" \
        AB_BUILDS="before=$OLD:$V rowsonly=$B:$V,sph.skin_margin=2 marginonly=$B:$V,sph.wall_rows_fluid_only=false after=$B:$V mid_before=$OLD mid_after=$B" \
        validation/device/ab_binaries.sh > res/ab-spheric.log 2>&1
      log "ab spheric rc $?"
      OUT="$OUT/ab" AB_STEPS="${AB_STEPS:-300}" AB_CASES="dam_break:scene.dp=0.003" \
        AB_BUILDS="before=$OLD:$V after=$B:$V" validation/device/ab_binaries.sh > res/ab-dambreak.log 2>&1
      log "ab dam break rc $?"
      OUT="$OUT/ab" AB_STEPS="${AB_STEPS:-300}" AB_CASES="column_collapse:scene.dp=0.001;column_collapse:scene.dp=0.002" \
        AB_BUILDS="before=$OLD after=$B" validation/device/ab_binaries.sh > res/ab-collapse.log 2>&1
      log "ab collapse rc $?"
      cat "$OUT/ab/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    ab2)
      mkdir -p "$OUT/ab2"
      OUT="$OUT/ab2" AB_STEPS="${AB_STEPS:-300}" AB_CASES="$SP" AB_BUILDS="before=$OLD:$V after=$B:$V" \
        validation/device/ab_binaries.sh > res/ab2.log 2>&1
      log "ab2 rc $?"
      cat "$OUT/ab2/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    abx*)
      # any cases against any builds: ABX_CASES ("case:k=v,k=v;case:..."), ABX_BUILDS (ab_binaries.sh's AB_BUILDS);
      # a part abx2 reads ABX2_CASES and ABX2_BUILDS, and so on
      tag=$(echo "$part" | tr a-z A-Z); cv="${tag}_CASES"; bv="${tag}_BUILDS"
      mkdir -p "$OUT/$part"
      OUT="$OUT/$part" AB_STEPS="${AB_STEPS:-300}" AB_CASES="${!cv:-$SP}" AB_BUILDS="${!bv:-before=$OLD:$V after=$B:$V}" \
        validation/device/ab_binaries.sh > "res/$part.log" 2>&1
      log "$part rc $?"
      cat "$OUT/$part/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    lanes)
      mkdir -p "$OUT/lanes"
      # the label is the setting without its '=' (ab_binaries.sh splits a build at the first '=': session 16's call
      # lost the sweep to labels like "lanes=1")
      builds=""; for kv in ${LANES_SETS:-gpu.lanes=1 gpu.lanes=4 gpu.wall_lanes=2 gpu.wall_lanes=4 gpu.wall_lanes=16}; do
        lbl="${kv#gpu.}"; builds="$builds ${lbl//=/}=$B:$V,$kv"; done
      OUT="$OUT/lanes" AB_STEPS="${AB_STEPS:-300}" AB_CASES="$SP" AB_BUILDS="$builds" \
        validation/device/ab_binaries.sh > res/lanes.log 2>&1
      log "lanes rc $?"
      cat "$OUT/lanes/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    skin)
      mkdir -p "$OUT/skin"
      builds=""; for s in ${SKINS:-0.05 0.15 0.2}; do builds="$builds skin$s=$B:$V,sph.cell_skin=$s"; done
      OUT="$OUT/skin" AB_STEPS="${AB_STEPS:-300}" AB_CASES="$SP" AB_BUILDS="$builds" \
        validation/device/ab_binaries.sh > res/skin.log 2>&1
      log "skin rc $?"
      cat "$OUT/skin/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    spheric)
      rm -rf runs/spheric-verlet
      timeout "${SPHERIC_SHARE:-150}" "${SPHERIC_B:-$B}/problems/spheric_dam_break/gransph_spheric_dam_break" \
        --scene.dp "${SPHERIC_DP:-0.0094}" --time.end "${SPHERIC_T_END:-1.0}" --time.integrator verlet \
        --output.frame_interval 0 --output.probe_interval 0.005 --output.checkpoint_interval 0 \
        --output.progress_interval 20 -o runs/spheric-verlet > res/spheric-verlet.log 2>&1
      log "spheric verlet rc $?: $(grep -E '^(done|error|SPHERIC|neighbour)' res/spheric-verlet.log | tr '\n' ' ' | cut -c1-300)"
      cp runs/spheric-verlet/probes.csv "$OUT/spheric-verlet.csv" 2>/dev/null
      cp runs/spheric-verlet/diagnostics.csv "$OUT/spheric-verlet-diagnostics.csv" 2>/dev/null
      cp res/spheric-verlet.log "$OUT/" 2>/dev/null ;;
    water)
      # the flume's water at rest with no column (scene.configuration water), with the settings of the 6 mm deposit
      # hold (WATER_CONFIG, a run-config.toml), until WATER_SHARE s of wall; SIGINT then writes a final frame and a
      # checkpoint; with a checkpoint in WATER_DIR already, it resumes from it
      wd="${WATER_DIR:-runs/water-6mm}"; res_args=""
      [ -f "$wd/checkpoint.h5" ] && res_args="--resume --time.max_steps 0"
      # shellcheck disable=SC2086
      timeout -s INT "${WATER_SHARE:-200}" "${WATER_B:-$B}/problems/column_collapse/gransph_column_collapse" \
        --config "${WATER_CONFIG:-validation/long_run/water-6mm.toml}" --time.end 1e9 \
        --output.frame_interval 5 --output.probe_interval 0.05 --output.checkpoint_interval 20 \
        --output.progress_interval 30 -o "$wd" $res_args > res/water.log 2>&1
      log "water rc $?: $(grep -E '^(done|error|signal)' res/water.log | tr '\n' ' ' | cut -c1-300)"
      mkdir -p "$OUT/water" && cp "$wd"/*.csv "$wd"/run-config.toml "$OUT/water/" 2>/dev/null
      tar czf "$OUT/water/state.tar.gz" "$wd"/checkpoint.h5 "$wd"/run-config.toml "$wd"/frames* 2>/dev/null ;;
    ncu)
      # Nsight Compute on NCU_CASES (ncu_kernels.sh's form), with the binaries of B
      OUT="$OUT/ncu" B="$B" validation/device/ncu_kernels.sh > res/ncu.log 2>&1
      log "ncu rc $?"
      cat "$OUT/ncu/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    waters)
      # several variants of the still water at once (water_variants.sh: VARIANTS, WATERS_SHARE s of wall each)
      OUT="$OUT/waters" B="${WATERS_B:-$B}" SHARE="${WATERS_SHARE:-$(( BUDGET - $(now) - 40 ))}" \
        VARIANTS="${VARIANTS:-sp-base sp-delta0.2 sp-av0.01 tp-base}" validation/device/water_variants.sh \
        > res/waters.log 2>&1
      log "waters rc $?"
      cat "$OUT/waters/waters-summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    hold)
      OUT="$OUT" B="${HOLD_B:-$B}" BUDGET=$(( BUDGET - $(now) )) PARTS=hold HOLD_DIR="${HOLD_DIR:-runs-hold/deposit-6mm-237}" \
        HOLD_STEPS="${HOLD_STEPS:-2000000}" HOLD_SHARE="${HOLD_SHARE:-470}" \
        validation/device/call_hold_and_collapse.sh > res/hold-call.log 2>&1
      log "hold rc $?" ;;
    *) log "unknown part '$part' (tests, ab, ab2, abx, lanes, skin, spheric, water, waters, ncu, hold)" ;;
  esac
done
log "done in $(now) s"
# Only a few files come back from a call: everything in one tarball, beside the summary.
cp res/*.log "$OUT/" 2>/dev/null
tar czf /tmp/call.tar.gz -C "$OUT" . && find "$OUT" -mindepth 1 -delete && mv /tmp/call.tar.gz "$OUT/call.tar.gz"
