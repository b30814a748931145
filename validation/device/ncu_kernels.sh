#!/usr/bin/env bash
# Nsight Compute on the device (Firecracker machines only; see the device library's KINDS.md): one gransph_bench case,
# the kernels whose demangled names match a regex, after the warm-up; per kernel its duration, registers,
# occupancy, the compute and memory throughputs as % of peak, and the L1/L2 hit rates. The clocks are left alone
# (--clock-control none, METHOD.md). NCU_CACHE=none keeps the L2 between kernels; ncu's default, all, flushes it
# before each, so a small kernel that reads what the one before it wrote looks slower than it is in the step
# (session 29). NCU_EXTRA: more ncu arguments, e.g. "--section WarpStateStats" (stall reasons; session 30). Writes
# $OUT/ncu-<label>.csv (ncu's raw CSV) and appends a short table to $OUT/summary.txt.
#   NCU_CASES="label|case|overrides|kernel-regex|skip|count;..." B=devbin/ccN validation/device/ncu_kernels.sh
# e.g. NCU_CASES="spheric|spheric_dam_break|scene.dp=0.0094|FluidRates|FillNeighbourList|AdamiWallState|20|6"
# (the regex may hold '|': the last two fields are skip and count).
set -uo pipefail
OUT="${OUT:-/tmp/gransph-ncu}"
B="${B:-devbin/cuda}"
mkdir -p "$OUT"
NCU=$(command -v ncu || ls /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -1)
[ -n "$NCU" ] || { echo "ncu: not found" | tee -a "$OUT/summary.txt"; exit 0; }
IFS=';' read -r -a cases <<< "${NCU_CASES:?NCU_CASES not set}"
for spec in "${cases[@]}"; do
  IFS='|' read -r -a f <<< "$spec"
  n=${#f[@]}
  label=${f[0]}; c=${f[1]}; o=${f[2]}; skip=${f[$((n - 2))]}; count=${f[$((n - 1))]}
  regex=$(IFS='|'; echo "${f[*]:3:$((n - 5))}")
  sets=""; for kv in ${o//,/ }; do sets="$sets -s $kv"; done
  # shellcheck disable=SC2086
  timeout "${NCU_TIMEOUT:-150}" "$NCU" --clock-control none --cache-control "${NCU_CACHE:-all}" --kernel-name-base demangled \
    --kernel-name "regex:$regex" --launch-skip "$skip" --launch-count "$count" \
    --section SpeedOfLight --section LaunchStats --section Occupancy --section MemoryWorkloadAnalysis ${NCU_EXTRA:-} \
    --csv --page details "$B/benchmarks/gransph_bench" -c "$c" $sets --steps "${NCU_STEPS:-40}" --warmup 20 \
    --repeats 1 --no-profile > "$OUT/ncu-$label.csv" 2> "$OUT/ncu-$label.err"
  echo "ncu $label ($c $o, /$regex/, skip $skip, count $count) rc $?" | tee -a "$OUT/summary.txt"
  python3 - "$OUT/ncu-$label.csv" <<'EOF' | tee -a "$OUT/summary.txt"
import csv, re, sys
rows = [r for r in csv.reader(open(sys.argv[1])) if len(r) > 10]
if not rows:
    print("  no kernel rows"); sys.exit(0)
h = rows[0]; rows = rows[1:]
ix = {k: h.index(k) for k in ("ID", "Kernel Name", "Section Name", "Metric Name", "Metric Unit", "Metric Value")}
sol, mwa = "GPU Speed Of Light Throughput", "Memory Workload Analysis"
want = {(sol, "Duration"): "dur", ("Launch Statistics", "Registers Per Thread"): "regs",
        ("Occupancy", "Theoretical Occupancy"): "occ_max", ("Occupancy", "Achieved Occupancy"): "occ",
        (sol, "Compute (SM) Throughput"): "sm%", (sol, "Memory Throughput"): "mem%",
        (sol, "L1/TEX Cache Throughput"): "l1%", (sol, "DRAM Throughput"): "dram%", (mwa, "L1/TEX Hit Rate"): "L1hit",
        (mwa, "L2 Hit Rate"): "L2hit", (mwa, "Local Memory Spilling Requests"): "spills"}
k = {}
for r in rows:
    key = (r[ix["Section Name"]], r[ix["Metric Name"]])
    if key in want:
        name = re.sub(r"^.*?kernels::", "", r[ix["Kernel Name"]])[:48]
        k.setdefault(r[ix["ID"]], {"name": name})[want[key]] = (r[ix["Metric Value"]], r[ix["Metric Unit"]])
for kid, d in k.items():
    cols = " ".join(f"{w}={d[w][0]}{d[w][1] if w == 'dur' else ''}" for w in want.values() if w in d)
    print(f"  {d['name']:48s} {cols}")
EOF
done
