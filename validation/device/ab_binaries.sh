#!/usr/bin/env bash
# A/B of two (or more) builds on the same card, in one device call: for each case, gransph_bench of every build in
# AB_BUILDS ("label=dir ..."; a label may carry overrides after a colon: "lists1=devbin/cc9:gpu.list_lanes=1"),
# one after another, each with its per-stage profile; after a '|', environment settings for that side
# ("twopass=devbin/cc13|GRANSPH_TWO_PASS_REDUCE=1", comma-separated). Records in $OUT/abbuilds.{json,csv}, logs in
# $OUT/abbuilds.log.
#   AB_BUILDS="before=devbin/cc8 after=devbin/cc9" AB_CASES="column_collapse:scene.dp=0.001;spheric_dam_break:scene.dp=0.0094" \
#     validation/device/ab_binaries.sh
set -uo pipefail
OUT="${OUT:-/tmp/gransph-abbuilds}"
mkdir -p "$OUT"
IFS=';' read -r -a cases <<< "${AB_CASES:-column_collapse:scene.dp=0.001}"
for spec in "${cases[@]}"; do
  c="${spec%%:*}"; o="${spec#*:}"; [ "$o" = "$spec" ] && o=""
  sets=""; for kv in ${o//,/ }; do sets="$sets -s $kv"; done
  for b in ${AB_BUILDS:-}; do
    envs=""; [ "${b#*|}" != "$b" ] && envs="${b#*|}" && b="${b%%|*}"
    label="${b%%=*}"; rest="${b#*=}"; dir="${rest%%:*}"; extra="${rest#*:}"; [ "$extra" = "$rest" ] && extra=""
    xs=""; for kv in ${extra//,/ }; do xs="$xs -s $kv"; done
    # shellcheck disable=SC2086
    env ${envs//,/ } timeout 150 "$dir/benchmarks/gransph_bench" -c "$c" $sets $xs --steps "${AB_STEPS:-300}" --warmup 20 --repeats "${AB_REPEATS:-3}" \
      --label "$label" --json "$OUT/abbuilds.json" --csv "$OUT/abbuilds.csv" > "$OUT/ab-now.log" 2>&1
    rc=$?
    cat "$OUT/ab-now.log" >> "$OUT/abbuilds.log"
    echo "$c ($o) $label (${dir}${extra:+ $extra}${envs:+ $envs}) rc $rc: $(grep -E 'ms/step \(min' "$OUT/ab-now.log" | tail -1 | cut -c1-200)" \
      | tee -a "$OUT/summary.txt"
    grep -F 'repeats in order' "$OUT/ab-now.log" | tail -1 | tee -a "$OUT/summary.txt"  # since dfec204's bench
  done
done
rm -f "$OUT/ab-now.log"
