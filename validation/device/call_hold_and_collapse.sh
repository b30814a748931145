#!/usr/bin/env bash
# One device call with carried binaries (devbin/cuda: built on the project machine with nvcc for sm_90, no VTK),
# its parts one after another, in the order PARTS names them, so that each has the card alone (two processes sharing
# it run ~3x slower each):
#   tests    GPU test binaries: TESTS="binary:gtest-filter ..." (default: neighbours incl. row ranges, hydrostatic incl.
#            the wall-tension floor, collapse);
#   bench    benchmarks/run_device.sh SETS="$BENCH_SETS" (default rows: fast path step 5 A/B; bench.json/csv
#            under $OUT/bench);
#   hold     the settled loose deposit held for HOLD_STEPS steps: resumed from the checkpoint carried in
#            runs-hold/deposit-6mm (settled on the CPU), stopped by SIGINT after HOLD_SHARE s at most; analysed with
#            validation/long_run/analyse_long_run.py --from (the hold only) and frame_speeds.py;
#   abbench  A/B on one binary with gransph_bench: side A with AB_ENV in the environment and the overrides AB_SET_A,
#            side B the defaults, for each of AB_CASES (default: the implicit solve's stored couplings,
#            GRANSPH_IMPLICIT_COUPLINGS=0 against the table, on the 2 mm collapse with the implicit scheme), each with
#            its per-stage profile; records in $OUT/abbench.{json,csv};
#   rte      run time against error of the column collapse (benchmarks/collapse_runtime_vs_error.py) with the builds
#            RTE_BUILDS ("float=devbin/cc7 double=devbin/cc7d"), spacings RTE_DP, to RTE_T_END s; CSV and figure
#            under $OUT/rte;
#   collapse validation/device/collapse_runs.sh SERIAL=1 with COLLAPSE_RUNS, COLLAPSE_SHARE s each (runs/ carried back
#            as $OUT/collapse/runs.tar.gz for the next call).
#   PARTS="tests bench hold collapse" BUDGET=560 validation/device/call_hold_and_collapse.sh
# Only a few files come back from a device call: pack $OUT into one tarball afterwards.
set -uo pipefail
T0=$(date +%s)
OUT="${OUT:-/tmp/gransph-call}"
B="${B:-devbin/cuda}"
BUDGET="${BUDGET:-560}"
PARTS="${PARTS:-tests bench hold collapse}"
BENCH_SETS="${BENCH_SETS:-rows}"
HOLD_DIR="${HOLD_DIR:-runs-hold/deposit-6mm}"
HOLD_STEPS="${HOLD_STEPS:-1000000}"
HOLD_SHARE="${HOLD_SHARE:-330}"
# HOLD_EXTRA: more driver arguments for the hold, e.g. "--resume-changing rheology.nu_max --rheology.nu_max 1"
COLLAPSE_RUNS="${COLLAPSE_RUNS:-loose}"
COLLAPSE_SHARE="${COLLAPSE_SHARE:-150}"
mkdir -p "$OUT" res
now() { echo $(( $(date +%s) - T0 )); }
left() { echo $(( BUDGET - $(now) )); }
log() { echo "[+$(now)s] $*" | tee -a "$OUT/summary.txt"; }
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee -a "$OUT/summary.txt"
log "binaries: $(cat "$B/COMMIT" 2>/dev/null || echo unknown commit); parts: $PARTS"

part_tests() {
  local specs="${TESTS:-test_neighbours:* test_hydrostatic:*Tank2D:*Walls* test_column_collapse:*}"
  set -f  # the gtest filters are not file patterns
  for spec in $specs; do
    t="${spec%%:*}"; filter="${spec#*:}"
    exe=$(find "$B/tests" -name "$t" -type f | head -1)
    [ -x "$exe" ] || { log "$t: not carried"; continue; }
    timeout 120 "$exe" --gtest_brief=1 --gtest_filter="$filter" > "res/$t.log" 2>&1
    log "$t (GPU) rc $?: $(grep -E 'PASSED|FAILED' "res/$t.log" | tr '\n' ' ' | cut -c1-200)"
    grep -E "walls above|hydrostatic 2D|front|CG|read interval" "res/$t.log" | head -6 | tee -a "$OUT/summary.txt"
  done
  set +f
  cp res/test_*.log "$OUT/" 2>/dev/null
}

part_bench() {
  OUT="$OUT/bench" LOGDIR="$OUT/bench" BUILD="$B" SKIP_BUILD=1 HEADER=0 SETS="$BENCH_SETS" \
    DEADLINE=$(( T0 + BUDGET - ${BENCH_RESERVE:-60} )) benchmarks/run_device.sh > res/bench.log 2>&1
  log "bench sets ($BENCH_SETS) rc $?"
  tail -15 res/bench.log | tee -a "$OUT/summary.txt"
}

part_abbench() {
  # AB_CASES: "case:override,override;case:..." (default the implicit 2 mm collapse); side A adds AB_ENV to the
  # environment and AB_SET_A (overrides, comma-separated) to every case; side B runs the binary's defaults.
  local cases="${AB_CASES:-column_collapse:scene.dp=0.002,rheology.viscous_scheme=implicit,rheology.nu_max=10}"
  local envs="${AB_ENV-GRANSPH_IMPLICIT_COUPLINGS=0}"
  local seta="${AB_SET_A:-}"
  local IFS_OLD="$IFS"; IFS=';'; read -r -a list <<< "$cases"; IFS="$IFS_OLD"
  for spec in "${list[@]}"; do
    local c="${spec%%:*}" o="${spec#*:}"
    local sets=""; for kv in ${o//,/ }; do sets="$sets -s $kv"; done
    for side in A B; do
      [ "$(left)" -gt "${AB_RESERVE:-25}" ] || { log "abbench $c $side skipped: no time left"; continue; }
      local e="" sa=""
      if [ "$side" = A ]; then
        e="$envs"; for kv in ${seta//,/ }; do sa="$sa -s $kv"; done
      fi
      local label="${e:+$e }${seta:+$seta}"; [ "$side" = B ] && label="default"
      # shellcheck disable=SC2086
      env $e timeout 150 "$B/benchmarks/gransph_bench" -c "$c" $sets $sa --steps "${AB_STEPS:-200}" --warmup 20 \
        --repeats 3 --label "$label" --json "$OUT/abbench.json" --csv "$OUT/abbench.csv" > "res/ab-now.log" 2>&1
      local rc=$?
      cat res/ab-now.log >> "res/ab-$side.log"
      log "abbench $c ($o) $side ($label) rc $rc: $(grep -E 'ms/step \(|error' res/ab-now.log | tail -1 | cut -c1-220)"
    done
  done
  cp res/ab-*.log "$OUT/" 2>/dev/null
}

part_hold() {
  share=$(( $(left) - 40 ))
  [ "$share" -gt "$HOLD_SHARE" ] && share=$HOLD_SHARE
  if [ -f "$HOLD_DIR/checkpoint.h5" ] && [ "$share" -gt 30 ]; then
    log "hold: $HOLD_DIR, $HOLD_STEPS steps (<= $share s)"
    timeout -s INT -k 30 "$share" "$B/problems/column_collapse/gransph_column_collapse" -o "$HOLD_DIR" --resume \
      --time.max_steps "$HOLD_STEPS" --time.end 1e9 --output.frame_interval 2.5 --output.probe_interval 0.05 \
      --output.checkpoint_interval 10 --output.progress_interval 60 ${HOLD_EXTRA:-} > res/hold.log 2>&1
    log "hold rc $?: $(grep -E '^(resumed|done|signal|error)' res/hold.log | tr '\n' ' ' | cut -c1-400)"
    t0=$(grep -oE 'resumed from .* at t = [0-9.e+-]+' res/hold.log | grep -oE '[0-9.e+-]+$')
    from=$(awk -v t="${t0:-0}" 'BEGIN { print t - 1e-3 }')  # the printed time is rounded: keep the resume sample
    MPLBACKEND=Agg timeout 60 python3 validation/long_run/analyse_long_run.py "$HOLD_DIR" --from "$from" \
      --out res/hold > res/hold-analysis.txt 2>&1
    log "analysis rc $?"
    tail -16 res/hold-analysis.txt | tee -a "$OUT/summary.txt"
    timeout 60 python3 validation/long_run/frame_speeds.py "$HOLD_DIR" --csv res/hold-frame-speeds.csv \
      > res/hold-frames.txt 2>&1
    tail -6 res/hold-frames.txt | tee -a "$OUT/summary.txt"
    # everything but the frames (the last kept); the next call can hold on from the checkpoint
    . validation/device/run_files.sh
    run_files "$HOLD_DIR" > res/hold-list.txt
    tar czf "$OUT/hold.tar.gz" -T res/hold-list.txt
    cp res/hold* "$OUT/" 2>/dev/null
  else
    log "hold skipped (no $HOLD_DIR/checkpoint.h5 or no time: $share s)"
  fi
}

part_rte() {
  local builds=""; for b in ${RTE_BUILDS:-float=$B}; do builds="$builds --build $b"; done
  # shellcheck disable=SC2086
  MPLBACKEND=Agg timeout $(( $(left) - 20 )) python3 benchmarks/collapse_runtime_vs_error.py $builds \
    --dp ${RTE_DP:-0.006 0.004 0.003 0.002 0.0015} --t-end "${RTE_T_END:-0.6}" --out "$OUT/rte" > res/rte.log 2>&1
  log "rte rc $?"
  tail -14 res/rte.log | tee -a "$OUT/summary.txt"
  cp res/rte.log "$OUT/rte/" 2>/dev/null
  # the Poiseuille flow (against its series solution), where the builds carry gransph_poiseuille
  local pb=""; for b in ${RTE_BUILDS:-float=$B}; do [ -x "${b#*=}/problems/poiseuille/gransph_poiseuille" ] && pb="$pb --build $b"; done
  if [ -n "$pb" ] && [ "$(left)" -gt 40 ]; then
    # shellcheck disable=SC2086
    MPLBACKEND=Agg timeout $(( $(left) - 15 )) python3 benchmarks/runtime_vs_error.py $pb --across ${RTE_ACROSS:-10 20 40 80} \
      --out "$OUT/rte" > res/rte-poiseuille.log 2>&1
    log "rte poiseuille rc $?"
    tail -10 res/rte-poiseuille.log | tee -a "$OUT/summary.txt"
    cp res/rte-poiseuille.log "$OUT/rte/" 2>/dev/null
  fi
}

part_collapse() {
  share=$(( ($(left) - 40) / $(echo $COLLAPSE_RUNS | wc -w) ))
  [ "$share" -gt "$COLLAPSE_SHARE" ] && share=$COLLAPSE_SHARE
  if [ "$share" -gt 30 ]; then
    log "collapse runs ($COLLAPSE_RUNS), $share s each"
    OUT="$OUT/collapse" BIN="$B" BUDGET="$share" SERIAL=1 RUNS="$COLLAPSE_RUNS" validation/device/collapse_runs.sh \
      > res/collapse.log 2>&1
    log "collapse rc $?"
    tail -12 res/collapse.log | tee -a "$OUT/summary.txt"
  else
    log "collapse skipped (no time: $share s each)"
  fi
}

for part in $PARTS; do
  case $part in
    tests|bench|abbench|hold|rte|collapse) "part_$part" ;;
    *) log "unknown part '$part' (tests, bench, abbench, hold, rte, collapse)" ;;
  esac
done
log "done in $(now) s"
