#!/usr/bin/env bash
# Issue 7, item 5: the still water's free-surface bursts (docs/stability.md, "the water alone, at rest"). Runs
# several variants of the water at rest at once on the GPU machine, each until SHARE s of wall (then SIGINT: a
# final frame and a checkpoint), and packs their diagnostics, frame tables and logs into $OUT/waters.tar.gz.
#
#   B=devbin/cc29 SHARE=300 VARIANTS="sp-base sp-delta0.2 sp-av0.01 tp-base" validation/device/water_variants.sh
#
# A variant is NAME[:extra args, commas = spaces]. Names starting with sp- run the single-phase tank of session 17
# (gransph_hydrostatic, the flume's size, depth and settings); tp- the two-phase solver's flume water
# (gransph_column_collapse, scene.configuration water, validation/long_run/water-6mm.toml); dep- the same settings with
# the loose column (its deposit, held under that water). The presets below add
# what their name says. Each is small (3 500 particles at 6 mm) and latency-bound, so they share the card; with
# MPS=1 (default) an MPS daemon lets their kernels run side by side (checked first; without it they time-slice).
set -uo pipefail
OUT="${OUT:-/tmp/gransph-waters}"
B="${B:-build/cuda}"
SHARE="${SHARE:-300}"
VARIANTS="${VARIANTS:-sp-base sp-delta0.2 sp-av0.01 tp-base}"
FRAMES="${FRAMES:-5}"
mkdir -p "$OUT" waters
log() { echo "[$(date +%T)] $*" | tee -a waters/summary.txt; }
SP_ARGS="--scene.depth 0.15 --scene.width 0.7 --scene.particles_deep 25 --scene.sound_factor 20.61 --fluid.nu 1.2e-5 --fluid.alpha_av 0"
preset() {
  case $1 in
    sp-base|tp-base) echo "" ;;
    sp-delta0.2|tp-delta0.2) echo "--fluid.delta 0.2" ;;
    sp-av0.01) echo "--fluid.alpha_av 0.01" ;;
    sp-av0.05) echo "--fluid.alpha_av 0.05" ;;
    sp-3mm) echo "--scene.particles_deep 50" ;;
    tp-3mm) echo "--scene.dp 0.003" ;;
    dep-3mm) echo "--scene.configuration loose --scene.dp 0.003" ;;
    *) echo "" ;;
  esac
}
binary_and_args() {  # the binary and the base arguments of a variant
  case $1 in
    sp-*) echo "$B/problems/hydrostatic/gransph_hydrostatic $SP_ARGS" ;;
    tp-*|dep-*) echo "$B/problems/column_collapse/gransph_column_collapse --config validation/long_run/water-6mm.toml" ;;
  esac
}
mps=0
if [ "${MPS:-1}" = 1 ] && command -v nvidia-cuda-mps-control > /dev/null; then
  export CUDA_MPS_PIPE_DIRECTORY=/tmp/mps-pipe CUDA_MPS_LOG_DIRECTORY=/tmp/mps-log
  mkdir -p "$CUDA_MPS_PIPE_DIRECTORY" "$CUDA_MPS_LOG_DIRECTORY"
  if nvidia-cuda-mps-control -d; then
    # a short client run: if it fails, the daemon goes and the runs time-slice
    if timeout 60 $(binary_and_args sp-base) --time.end 0.01 -o waters/mps-check > waters/mps-check.log 2>&1; then
      mps=1
    else
      echo quit | nvidia-cuda-mps-control; sleep 2
      unset CUDA_MPS_PIPE_DIRECTORY CUDA_MPS_LOG_DIRECTORY
    fi
  fi
fi
log "$(nvidia-smi --query-gpu=name,driver_version --format=csv,noheader); MPS $mps; variants: $VARIANTS; share $SHARE s"
pids=()
for spec in $VARIANTS; do
  name="${spec%%:*}"; extra=""
  [[ "$spec" == *:* ]] && extra="$(echo "${spec#*:}" | tr ',' ' ')"
  d="waters/$name"; res_args=""
  [ -f "$d/checkpoint.h5" ] && res_args="--resume"
  # shellcheck disable=SC2046
  timeout -s INT -k 60 "$SHARE" $(binary_and_args "$name") $(preset "$name") $extra --time.end 1e9 \
    --output.frame_interval "$FRAMES" --output.probe_interval 0.05 --output.checkpoint_interval 50 \
    --output.progress_interval 60 -o "$d" $res_args > "waters/$name.log" 2>&1 &
  pids+=($!)
  log "start $name: $(preset "$name") $extra $res_args"
done
wait "${pids[@]}"
[ "$mps" = 1 ] && echo quit | nvidia-cuda-mps-control
for spec in $VARIANTS; do
  name="${spec%%:*}"; d="waters/$name"
  log "$name: $(grep -E '^(done|resumed|signal|error)' "waters/$name.log" | tr '\n' ' ' | cut -c1-300)"
  python3 validation/long_run/frame_speeds.py "$d" --csv "$d/frame_speeds.csv" > /dev/null 2>&1
  tail -n 1 "$d/diagnostics.csv" 2>/dev/null | tee -a waters/summary.txt
done
# diagnostics, frame tables, configs, logs and each run's checkpoint and last frame (to go on in a later call)
{ find waters -maxdepth 1 -type f; for spec in $VARIANTS; do d="waters/${spec%%:*}"
  ls "$d"/diagnostics.csv "$d"/frame_speeds.csv "$d"/probes.csv "$d"/collapse.csv "$d"/run-config.toml "$d"/checkpoint.h5 "$d"/frames.xmf 2>/dev/null
  find "$d" -maxdepth 1 -name 'frames_*.h5' | sort | tail -1; done; } > waters/files.txt
tar czf "$OUT/waters.tar.gz" -T waters/files.txt
cp waters/summary.txt "$OUT/waters-summary.txt"
