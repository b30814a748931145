#!/usr/bin/env bash
# Column-collapse runs on the GPU machine (issue 5), continued across device calls: every run resumes from its
# checkpoint when runs/<name>/checkpoint.h5 exists (carry runs/ into the call), runs until BUDGET seconds of wall
# time and is then stopped with SIGINT (the driver writes a final frame and a checkpoint). Several runs share the GPU
# (each is latency-bound). At the end the Point A / front / profile plots are drawn and everything a later call needs
# to continue is packed into $OUT/runs.tar.gz (checkpoints, series, profiles; frames only the last).
#
#   BIN=devbin BUDGET=300 RUNS="loose loose-c1K0" validation/device/collapse_runs.sh
# A run is NAME[:extra args], NAME one of the presets below or any name with its args after ':' (commas = spaces).
# SERIAL=1 runs them one after another (BUDGET seconds each) instead of all at once.
set -uo pipefail
OUT="${OUT:-/tmp/gransph-out}"
BIN="${BIN:-build/cuda}"
BUDGET="${BUDGET:-300}"
RUNS="${RUNS:-loose loose-c1K0 dense dense-c1K0}"
DP="${DP:-0.002}"
mkdir -p "$OUT" runs res
log() { echo "[$(date +%T)] $*" | tee -a res/summary.txt; }
B="$BIN/problems/column_collapse/gransph_column_collapse"
common="--scene.dp $DP --output.frame_interval 0.25 --output.probe_interval 0.005 --output.checkpoint_interval 0.25 --output.progress_interval 60"
preset() {
  case $1 in
    loose) echo "--scene.configuration loose --time.end 4" ;;
    loose-c1K0) echo "--scene.configuration loose --dilatancy.c1K 0 --time.end 4" ;;
    dense) echo "--scene.configuration dense --time.end 33" ;;
    dense-c1K0) echo "--scene.configuration dense --dilatancy.c1K 0 --time.end 33" ;;
    *) echo "" ;;
  esac
}
pids=()
for spec in $RUNS; do
  name="${spec%%:*}"; extra=""
  [[ "$spec" == *:* ]] && extra="$(echo "${spec#*:}" | tr ',' ' ')"
  args="$(preset "$name") $extra"
  resume=""
  [ -f "runs/$name/checkpoint.h5" ] && resume="--resume"
  log "start $name ($args) $resume"
  if [ "${SERIAL:-0}" = 1 ]; then  # one at a time, the card alone (processes sharing it run ~3x slower each)
    timeout -s INT -k 60 "$BUDGET" "$B" $common $args -o "runs/$name" $resume > "res/$name.log" 2>&1
  else
    timeout -s INT -k 60 "$BUDGET" "$B" $common $args -o "runs/$name" $resume > "res/$name.log" 2>&1 &
    pids+=($!)
  fi
done
[ ${#pids[@]} -gt 0 ] && wait "${pids[@]}"
for spec in $RUNS; do
  name="${spec%%:*}"
  log "$name: $(grep -E '^(done|resumed|signal|error)' res/$name.log | tr '\n' ' ' | cut -c1-300)"
  tail -n 2 "runs/$name/collapse.csv" 2>/dev/null | tee -a res/summary.txt
done
names=""
for spec in $RUNS; do names="$names runs/${spec%%:*}"; done
MPLBACKEND=Agg python3 tools/plot_point_a.py $names --out res/point_A.png > res/plot.log 2>&1
MPLBACKEND=Agg python3 tools/plot_front.py $names --ref-front 0.221 0.120 --out res/front.png >> res/plot.log 2>&1
for spec in $RUNS; do
  n="${spec%%:*}"
  MPLBACKEND=Agg python3 tools/plot_profiles.py runs/$n --times 0 0.5 1 2 4 --out res/profiles-$n.png >> res/plot.log 2>&1
done
tail -3 res/plot.log
# For the next call: checkpoints, series, profiles, logs; of the frames only the index and the last one.
. validation/device/run_files.sh
run_files runs/*/ > res/run-files.txt
tar czf "$OUT/runs.tar.gz" -T res/run-files.txt
tar czf "$OUT/res.tar.gz" res
cp res/summary.txt res/point_A.png res/front.png "$OUT/" 2>/dev/null
log "collapse runs done"
