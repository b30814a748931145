#!/usr/bin/env bash
# Session 14's device call: the one-evaluation leapfrog (time.integrator = verlet) and the drag solved in the
# implicit solid viscosity (rheology.drag_in_solve), each against the scheme before it on one binary and one card.
# Parts, in the order PARTS names them:
#   tests     GPU tests of both changes (call_hold_and_collapse.sh PARTS=tests with TESTS below);
#   ab        gransph_bench A/B (ab_binaries.sh): midpoint against verlet on SPHERIC and the 2D dam break, the drag
#             before the solve against in it on the implicit 2 mm collapse; records in $OUT/ab;
#   spheric   SPHERIC at the benchmark's spacing to SPHERIC_T_END s with both integrators (the problem binary, probes
#             every 5 ms): the accuracy the leapfrog's speed is bought at; $OUT/spheric-{midpoint,verlet}.csv;
#   hold      the 6 mm deposit held on from its tracked 199.5 s state with the drag in the solve (the default now):
#             call_hold_and_collapse.sh PARTS=hold with HOLD_DIR, HOLD_STEPS, HOLD_SHARE.
#   B=devbin/cc15 PARTS="tests ab spheric" validation/device/call_integrators.sh
set -uo pipefail
T0=$(date +%s)
OUT="${OUT:-/tmp/gransph-call}"
B="${B:-devbin/cc15}"
BUDGET="${BUDGET:-560}"
PARTS="${PARTS:-tests ab spheric}"
mkdir -p "$OUT" res
now() { echo $(( $(date +%s) - T0 )); }
log() { echo "[+$(now)s] $*" | tee -a "$OUT/summary.txt"; }
log "binaries: $(cat "$B/COMMIT" 2>/dev/null || echo unknown commit); parts: $PARTS"

for part in $PARTS; do
  case $part in
    tests)
      OUT="$OUT" B="$B" BUDGET=$(( BUDGET - $(now) )) PARTS=tests \
        TESTS="${TESTS:-test_dam_break:* test_hydrostatic:*Verlet*:*Tank2D test_poiseuille:*Verlet* test_static_bed:*Inclined*:*StaysStaticWithDilatancyOff}" \
        validation/device/call_hold_and_collapse.sh > res/tests.log 2>&1
      log "tests rc $?" ;;
    ab)
      mkdir -p "$OUT/ab"
      OUT="$OUT/ab" AB_STEPS="${AB_STEPS:-300}" AB_BUILDS="midpoint=$B verlet=$B:time.integrator=verlet" \
        AB_CASES="${AB_CASES_VERLET:-spheric_dam_break:scene.dp=0.0094;dam_break:scene.dp=0.003}" \
        validation/device/ab_binaries.sh > res/ab-verlet.log 2>&1
      log "ab verlet rc $?"
      OUT="$OUT/ab" AB_STEPS="${AB_STEPS:-300}" AB_BUILDS="before=$B:rheology.drag_in_solve=false insolve=$B" \
        AB_CASES="${AB_CASES_DRAG:-column_collapse:scene.dp=0.002,rheology.viscous_scheme=implicit,rheology.nu_max=10}" \
        validation/device/ab_binaries.sh > res/ab-drag.log 2>&1
      log "ab drag rc $?"
      cat "$OUT/ab/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    spheric)
      for integ in midpoint verlet; do
        rm -rf "runs/spheric-$integ"
        timeout "${SPHERIC_SHARE:-150}" "$B/problems/spheric_dam_break/gransph_spheric_dam_break" \
          --scene.dp "${SPHERIC_DP:-0.0094}" --time.end "${SPHERIC_T_END:-1.0}" --time.integrator "$integ" \
          --output.frame_interval 0 --output.probe_interval 0.005 --output.checkpoint_interval 0 \
          --output.progress_interval 20 -o "runs/spheric-$integ" > "res/spheric-$integ.log" 2>&1
        log "spheric $integ rc $?: $(grep -E '^(done|error|SPHERIC)' "res/spheric-$integ.log" | tr '\n' ' ' | cut -c1-300)"
        cp "runs/spheric-$integ/probes.csv" "$OUT/spheric-$integ.csv" 2>/dev/null
        cp "runs/spheric-$integ/diagnostics.csv" "$OUT/spheric-$integ-diagnostics.csv" 2>/dev/null
        cp "res/spheric-$integ.log" "$OUT/" 2>/dev/null
      done ;;
    hold)
      OUT="$OUT" B="$B" BUDGET=$(( BUDGET - $(now) )) PARTS=hold HOLD_DIR="${HOLD_DIR:-runs-hold/deposit-6mm-199}" \
        HOLD_STEPS="${HOLD_STEPS:-1000000}" HOLD_SHARE="${HOLD_SHARE:-470}" \
        validation/device/call_hold_and_collapse.sh > res/hold-call.log 2>&1
      log "hold rc $?" ;;
    *) log "unknown part '$part' (tests, ab, spheric, hold)" ;;
  esac
done
log "done in $(now) s"
# Only a few files come back from a call: everything in one tarball, beside the summary.
tar czf /tmp/call.tar.gz -C "$OUT" . && find "$OUT" -mindepth 1 -delete && mv /tmp/call.tar.gz "$OUT/call.tar.gz"
cp res/tests.log "$OUT/" 2>/dev/null
