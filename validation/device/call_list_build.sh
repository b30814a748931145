#!/usr/bin/env bash
# A device call of A/B parts against the binaries before a change (OLD), then long runs for what is left of the budget
# (written for session 20: SPHERIC's list build and the leapfrog's updates; since used by sessions 22 and 23, and its
# first call's part "sweep", the team-built list, is gone: docs/performance.md, session 20). Parts, in the order
# PARTS names them:
#   whole    SPHERIC (the leapfrog) over its whole 1 s (10 x 580 steps after 20: steps 20-5 820, the run's 5 820
#            steps), OLD and B; the mean of the repeats is the whole run's ms/step;
#   ncu      Nsight Compute of the list build in SPHERIC, OLD's and B's
#            (NCU_BUILDS "label=dir|[case@]overrides|kernel-regex ...", one launch after NCU_SKIP = 2);
#   tests    GPU tests, TESTS (call_hold_and_collapse.sh's form; default test_neighbours:*);
#   collapse the 2D two-phase leapfrog at 1 mm and 2 mm, OLD against B (COLLAPSE_BUILDS: ab_binaries.sh's builds);
#   (WHOLE_BUILDS replaces the builds of whole; COLLAPSE_CASES, ab_binaries.sh's cases, those of collapse.)
#   collapse2 a second A/B of the same form: COLLAPSE2_CASES with COLLAPSE2_BUILDS (e.g. the midpoint scheme, whose
#            builds cannot take a leapfrog-only override);
#   runs     collapse_runs.sh, one run after another (RUNS_SERIAL=0: side by side): RUNS_SPEC (its RUNS form) with
#            RUNS_B's column_collapse, each for at most RUNS_BUDGET seconds and what is left less the later parts'
#            reserve RUNS_RESERVE; in runs/.
#   dense    collapse_runs.sh: the dense column, leapfrog, 2 mm, to 33 s, with DENSE_B's column_collapse, resumed
#            from runs/dense-verlet when carried; what it leaves in dense/runs.tar.gz continues it.
#   deposit  the 3 mm deposit's hold under still water (water_variants.sh, dep-3mm, DEPOSIT_B's column_collapse), from
#            waters/dep-3mm or the tracked state, for what is left of the budget; its state in deposit/waters.tar.gz.
#            DEPOSIT_VARIANT: water_variants.sh's variant with extra arguments, e.g.
#            "dep-3mm:--resume-changing,rheology.nu_max,--rheology.nu_max,100" (docs/stability.md, session 26).
# Everything but summary.txt comes back in $OUT/parts.tar.gz.
#   B=devbin/cc31 OLD=devbin/cc29 DENSE_B=devbin/cc29 BUDGET=560 validation/device/call_list_build.sh
set -uo pipefail
T0=$(date +%s)
OUT="${OUT:-/tmp/gransph-call}"
B="${B:-devbin/cc31}"
OLD="${OLD:-devbin/cc29}"
DENSE_B="${DENSE_B:-$OLD}"
BUDGET="${BUDGET:-560}"
PARTS="${PARTS:-whole ncu tests collapse dense}"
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
    whole) ab whole 580 10 "$SP" "${WHOLE_BUILDS:-old=$OLD:$V new=$B:$V}" ;;
    ncu)
      # NCU_BUILDS: "label=dir|case-overrides|kernel-regex ..." (ncu_kernels.sh's form, one launch after 2 skipped)
      c="scene.dp=0.0094,$V"
      for nb in ${NCU_BUILDS:-old=$OLD|$c|FillNeighbourList new=$B|$c|FillNeighbourList}; do
        lbl="${nb%%=*}"; rest="${nb#*=}"; dir="${rest%%|*}"; rest="${rest#*|}"
        ncase="${NCU_CASE:-spheric_dam_break}"; [ "${rest#*@}" != "$rest" ] && ncase="${rest%%@*}" && rest="${rest#*@}"
        OUT="$OUT/ncu" B="$dir" NCU_CASES="$lbl|$ncase|${rest%%|*}|${rest#*|}|${NCU_SKIP:-2}|${NCU_COUNT:-1}" \
          validation/device/ncu_kernels.sh >> res/ncu.log 2>&1
      done
      log "ncu done"
      cat "$OUT/ncu/summary.txt" >> "$OUT/summary.txt" 2>/dev/null ;;
    tests)
      OUT="$OUT" B="$B" BUDGET=$(( BUDGET - $(now) )) PARTS=tests TESTS="${TESTS:-test_neighbours:*}" \
        validation/device/call_hold_and_collapse.sh > res/tests.log 2>&1
      log "tests rc $?"
      grep -h "rc \|FAILED\|PASSED" "$OUT"/test_*.log 2>/dev/null | tail -20 >> "$OUT/summary.txt" ;;
    collapse) ab collapse 600 3 "${COLLAPSE_CASES:-column_collapse:scene.dp=0.001,$V;column_collapse:scene.dp=0.002,$V}" \
                "${COLLAPSE_BUILDS:-old=$OLD new=$B}" ;;
    collapse2) ab collapse2 600 3 "${COLLAPSE2_CASES:-column_collapse:scene.dp=0.001}" "${COLLAPSE2_BUILDS:-old=$OLD new=$B}" ;;
    runs)
      left=$(( BUDGET - $(now) - ${RUNS_RESERVE:-45} ))
      [ -n "${RUNS_BUDGET:-}" ] && [ "$RUNS_BUDGET" -lt "$left" ] && left=$RUNS_BUDGET
      if [ "$left" -gt 30 ]; then
        OUT="$OUT/runs" BIN="${RUNS_B:-$B}" BUDGET=$left SERIAL="${RUNS_SERIAL:-1}" RUNS="${RUNS_SPEC:?RUNS_SPEC not set}" \
          validation/device/collapse_runs.sh > res/runs.log 2>&1
        log "runs rc $?"
        cat res/summary.txt >> "$OUT/summary.txt" 2>/dev/null
      else
        log "runs: no time left ($left s)"
      fi ;;
    dense)
      left=$(( BUDGET - $(now) - 45 ))
      if [ "$left" -gt 30 ]; then
        OUT="$OUT/dense" BIN="$DENSE_B" BUDGET=$left SERIAL=1 \
          RUNS="dense-verlet:--scene.configuration,dense,--time.end,33,--time.integrator,verlet" \
          validation/device/collapse_runs.sh > res/dense.log 2>&1
        log "dense rc $?"
        cat res/summary.txt >> "$OUT/summary.txt" 2>/dev/null
      else
        log "dense: no time left ($left s)"
      fi ;;
    deposit)
      # the 3 mm deposit's hold (docs/stability.md, session 19), resumed from its tracked state, alone on the card
      [ -f waters/dep-3mm/checkpoint.h5 ] || { mkdir -p waters && tar xzf "${DEPOSIT_STATE:-validation/device/state/deposit-3mm-204.3s-session29.tar.gz}" -C waters; }
      left=$(( BUDGET - $(now) - 45 ))
      if [ "$left" -gt 30 ]; then
        OUT="$OUT/deposit" B="${DEPOSIT_B:-$OLD}" SHARE=$left MPS=0 VARIANTS="${DEPOSIT_VARIANT:-dep-3mm}" validation/device/water_variants.sh > res/deposit.log 2>&1
        log "deposit rc $?"
        cat "$OUT/deposit/waters-summary.txt" >> "$OUT/summary.txt" 2>/dev/null
      else
        log "deposit: no time left ($left s)"
      fi ;;
    *) log "unknown part '$part' (whole, ncu, tests, collapse, collapse2, runs, dense, deposit)" ;;
  esac
done
# The device returns a limited number of files: the parts' folders go back as one archive.
tar czf "$OUT/parts.tar.gz" -C "$OUT" --exclude=parts.tar.gz --exclude=summary.txt . 2>/dev/null \
  && find "$OUT" -mindepth 1 -maxdepth 1 ! -name parts.tar.gz ! -name summary.txt -exec rm -rf {} +
log "call done"
