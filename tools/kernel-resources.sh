#!/usr/bin/env bash
# Registers and stack frame of each per-particle kernel (sm_90 unless ARCH is set), from ptxas, for the kernels that
# tools/kernel_resources.cu instantiates; needs nvcc, no GPU. Marks a kernel whose stack frame exceeds MAX_STACK
# bytes (default 40: the executor's own frame; more means a local object was put in local memory) or that spills;
# with STRICT=1 a mark makes it exit 1. FluidRates spills by design: its launch bounds cap it at 64 registers
# (min_blocks_of, docs/performance.md session 13).
# NVCC_EXTRA adds compiler flags, e.g. NVCC_EXTRA=-maxrregcount=96 (what a register cap would spill).
#   tools/kernel-resources.sh            # in the repository; GENERATED=dir of gransph/config.hpp if not
#                                      build*/generated or build/<preset>/generated
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
NVCC="${NVCC:-$(command -v nvcc || echo /usr/local/cuda/bin/nvcc)}"
[ -x "$NVCC" ] || { echo "kernel-resources: nvcc not found" >&2; exit 2; }
gen="${GENERATED:-}"
if [ -z "$gen" ]; then
  found=$(ls -d "$root"/build*/generated/gransph "$root"/build/*/generated/gransph 2>/dev/null | head -1 || true)
  [ -n "$found" ] && gen=$(dirname "$found")
fi
[ -n "$gen" ] && [ -d "$gen/gransph" ] || { echo "kernel-resources: no generated headers (configure a build first, or set GENERATED)" >&2; exit 2; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# shellcheck disable=SC2086  # NVCC_EXTRA may hold several flags
"$NVCC" -O3 -DNDEBUG -DGRANSPH_BACKEND_CUDA=1 -DGRANSPH_CUDA_MIN_BLOCKS=0 -std=c++17 --expt-relaxed-constexpr \
  --extended-lambda --generate-code="arch=compute_${ARCH:-90},code=sm_${ARCH:-90}" -I"$root/include" -I"$root/kernels" \
  -I"$gen" ${NVCC_EXTRA:-} -Xptxas -v -c "$root/tools/kernel_resources.cu" -o /dev/null > "$log" 2>&1 || { cat "$log" >&2; exit 2; }
python3 - "$log" "${MAX_STACK:-40}" "${STRICT:-0}" <<'PY'
import re, sys
name, bad = None, 0
for line in open(sys.argv[1]):
    m = re.search(r"(?:Compiling entry function|info\s*:)\s*'(\S+)'", line)
    if m:
        name = m.group(1)
        continue
    s = re.search(r"(\d+) bytes stack frame, (\d+) bytes spill stores", line)
    if s:
        stack, spill = int(s.group(1)), int(s.group(2))
        continue
    r = re.search(r"Used (\d+) registers", line)
    if r and name:
        k = re.search(r"kernels\d+(\w+?)ILi(\d)E((?:L[bi]\d+E)*)", name)
        if k:
            flags = "".join(re.findall(r"L[bi](\d+)E", k.group(3)))
            over = stack > int(sys.argv[2]) or spill > 0
            bad += over
            print(f"{k.group(1):20s} {k.group(2)}D {flags:4s} registers {r.group(1):>3s}  stack {stack:>4d} B"
                  f"  spills {spill:>3d} B{'  <-- over' if over else ''}")
        name = None
sys.exit(1 if bad and sys.argv[3] == "1" else 0)
PY
