#!/usr/bin/env bash
# A/B of the implicit solid viscosity on the GPU, same card, same state: the settled 2 mm deposit (runs-hold/l2c0,
# implicit, nu_max 10) resumed for STEPS steps by the binaries in OLD and in NEW (each in a copy of the folder),
# frames off. Prints each run's done line (ms/step, CG iterations per step when the binary reports them).
# OLD_ENV / NEW_ENV: environment settings for that side (e.g. OLD_ENV=GRANSPH_THRUST_REDUCE=1 with OLD=NEW).
#   OLD=devbin/cc NEW=devbin/cc2 STEPS=4000 validation/device/ab_implicit_hold.sh
set -uo pipefail
OLD="${OLD:-devbin/cc}"; NEW="${NEW:-devbin/cc2}"; STEPS="${STEPS:-4000}"; SRC="${SRC:-runs-hold/l2c0}"
OUT="${OUT:-/tmp/ab}"; mkdir -p "$OUT"
for side in OLD NEW; do
  b="${!side}"
  d=$(mktemp -d); cp -r "$SRC"/. "$d"/
  envs="${side}_ENV"
  # shellcheck disable=SC2086
  env ${!envs:-} timeout -s INT -k 20 120 "$b/problems/column_collapse/gransph_column_collapse" -o "$d" --resume \
    --time.max_steps "$STEPS" --time.end 1e9 --output.frame_interval 0 --output.checkpoint_interval 0 \
    --output.progress_interval 5 > "$OUT/ab-$side.log" 2>&1
  rc=$?
  echo "$side ($(cat "$b/COMMIT")${!envs:+, ${!envs}}) rc $rc: $(grep -E '^(resumed|done|error)' "$OUT/ab-$side.log" | tr '\n' ' ' | cut -c1-400)"
  grep -E 'CG' "$OUT/ab-$side.log" | tail -2
  rm -rf "$d"
done
