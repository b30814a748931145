#!/usr/bin/env bash
# Session 30's device call: gpu.launch_ahead (each step launched before the record of the one before is read back).
# First, on the GPU: the problem binary with and without it, the lists rebuilt at every step (the outputs must be the
# same bytes: collapse.csv and the profiles here, the last frames under $OUT/outputs/ for tools on the project
# machine), and the resume check of cli.collapse_resume_end_check_in_dt with both integrators (the last frames under
# $OUT/resume/); both go back in parts.tar.gz. Then call_list_build.sh's parts: the GPU tests of the change, and the
# A/B at 1 mm and 2 mm with the leapfrog and at 1 mm with the midpoint scheme, session 29's binaries (OLD) against B
# without and with it, alternating.
#   B=devbin/s30 OLD=devbin/s29r validation/device/call_launch_ahead.sh
set -uo pipefail
B="${B:?B not set}"
OLD="${OLD:?OLD not set}"
OUT="${OUT:-/tmp/gransph-call}"
V="time.integrator=verlet"
mkdir -p "$OUT" res
CC="$B/problems/column_collapse/gransph_column_collapse"
# The outputs with and without launch-ahead (cli.collapse_launch_ahead_outputs' options, adaptive dt).
la="--scene.dp 0.004 --scene.flume_length 0.3 --sph.rebuild always --time.integrator verlet --output.frame_interval 0.004
  --output.probe_interval 0.0013 --output.checkpoint_interval 0 --measure.profile_times 0,0.0051,0.0117 --time.end 0.012"
d="$OUT/outputs"; mkdir -p "$d"
for on in true false; do
  # shellcheck disable=SC2086
  "$CC" $la --gpu.launch_ahead $on -o "res/la-$on" > "$d/log-$on.txt" 2>&1
  echo "outputs launch_ahead=$on rc $?: $(grep -E '^done:' "$d/log-$on.txt")" | tee -a "$OUT/summary.txt"
  f=$(ls res/la-$on/frames_*.h5 2>/dev/null | sort | tail -1); [ -n "$f" ] && cp "$f" "$d/last-$on.h5"
  ls res/la-$on/frames_*.h5 2>/dev/null | xargs -n1 basename > "$d/frames-$on.txt"
done
for f in collapse.csv profile_t0.005.csv profile_t0.012.csv; do
  cmp -s "res/la-true/$f" "res/la-false/$f" && r=same || r=DIFFERENT
  echo "outputs $f: $r" | tee -a "$OUT/summary.txt"
done
cmp -s "$d/frames-true.txt" "$d/frames-false.txt" && r=same || r=DIFFERENT
echo "outputs frame names: $r ($(wc -l < "$d/frames-true.txt") frames)" | tee -a "$OUT/summary.txt"
# Resume with launch-ahead (the default; a fixed dt checked at every step, as cli.collapse_resume_end_check_in_dt).
common="--scene.dp 0.008 --scene.flume_length 0.3 --time.fixed_dt 2e-5 --time.fixed_dt_check_interval 1 --sph.cell_skin 0.01
  --output.frame_interval 0.01 --output.probe_interval 0.002 --output.checkpoint_interval 0"
for integ in midpoint verlet; do
  d="$OUT/resume/$integ"; mkdir -p "$d"
  # shellcheck disable=SC2086
  { "$CC" $common --time.integrator $integ --time.end 0.02 -o "res/ra-$integ" \
    && "$CC" $common --time.integrator $integ --time.end 0.01 -o "res/rb-$integ" \
    && "$CC" $common --time.integrator $integ --time.end 0.02 -o "res/rb-$integ" --resume; } > "$d/log.txt" 2>&1
  echo "resume $integ rc $?: $(grep -E '^done:' "$d/log.txt" | tail -1)" | tee -a "$OUT/summary.txt"
  cmp -s "res/ra-$integ/collapse.csv" "res/rb-$integ/collapse.csv" && r=same || r=DIFFERENT
  echo "resume $integ collapse.csv: $r" | tee -a "$OUT/summary.txt"
  for r in ra rb; do f=$(ls res/$r-$integ/frames_*.h5 2>/dev/null | sort | tail -1); [ -n "$f" ] && cp "$f" "$d/$r-last.h5"; done
done
export B OLD OUT PARTS="${PARTS:-tests collapse collapse2}" BUDGET="${BUDGET:-420}"
export TESTS="${TESTS:-test_column_collapse:*LaunchAhead*:*EndCheckInDt*:*ProblemMeasurement*:*DtOnDevice* test_conservation:*DeviceStepChoice*:*Restart*}"
export COLLAPSE_CASES="column_collapse:scene.dp=0.001,$V;column_collapse:scene.dp=0.002,$V"
export COLLAPSE_BUILDS="${COLLAPSE_BUILDS:-old=$OLD off=$B:gpu.launch_ahead=false on=$B off2=$B:gpu.launch_ahead=false on2=$B old2=$OLD}"
export COLLAPSE2_CASES="column_collapse:scene.dp=0.001"
export COLLAPSE2_BUILDS="${COLLAPSE2_BUILDS:-old=$OLD off=$B:gpu.launch_ahead=false on=$B off2=$B:gpu.launch_ahead=false on2=$B}"
validation/device/call_list_build.sh
