#!/usr/bin/env bash
# One device call for issue #6 (performance on the GPU), builds included, in about 480 s on one H100 + 16 cores:
#   1. builds, in parallel: CUDA float (gransph_bench + the agreement problems), CUDA double (gransph_bench), CPU
#      float (gransph_bench + the agreement problems); Release, no tests, no validation programs, no VTK;
#   2. CPU/GPU agreement (issue #6 item 5): the verification problems of validation/device/gpu_check.sh on both
#      builds, same fixed dt and steps, last frames compared with validation/backend_agreement/compare_frames.py
#      (plus the solid-phase fields) against the tolerances in TOL below;
#   3. benchmarks/run_device.sh sets spheric, scaling2d, double, scaling3d (GPU, the card alone; 60 s are kept for
#      cpu16), then cpu16 (OpenMP 1..16 threads, nothing else running), then, if time is left, collapse2d and
#      spheric_late. The GPU sets start as soon as the CUDA float build and its agreement runs are done; what still
#      ran beside each set (the double build, the CPU agreement runs) is logged.
# Every run has a time estimate; one that would end after the budget is skipped and listed, nothing stops the script.
# $OUT gets summary.txt, bench.json, bench.csv, agreement.json and logs.tar.gz (all logs, agreement runs' frames).
#
#   validation/device/call_perf.sh                                   # on the device (run from the repository root)
#   SMALL=1 BUILD_MODE=dry USE_CUDA=build USE_DOUBLE=build USE_CPU=build OMP_NUM_THREADS=1 \
#     PERF_BUILD_ROOT=/tmp/perf-builds OUT=/tmp/perf-out validation/device/call_perf.sh   # local check, CPU binaries
#
# Environment: BUDGET (s, default 460: no run may end later), RESERVE_CPU (s kept for cpu16 while the GPU sets run,
# 60), BUILD_ONLY=1 (build, then stop: see below), SMALL=1 (tiny sizes and step counts), BUILD_MODE full | dry (configure, then list what would be built, and
# take binaries from USE_CUDA/USE_DOUBLE/USE_CPU) | none (only USE_*), PERF_BUILD_ROOT (build-perf), J_CUDA/J_DOUBLE/
# J_CPU (build jobs, 8/3/5), AGREE_THREADS (OpenMP threads per CPU agreement run, 1; the six run at once), GPU_SETS,
# EXTRA_SETS, WORK (scratch folder, /tmp/gransph-perf-work), FORCE_NJSON_SHIM=1 (test the nlohmann fallback), AGREE_SERIAL=1 (CPU agreement runs in turn), CPU_THREADS
# (the cpu16 thread counts, "1 2 4 8 16"), QUIET_WAIT (s to wait for the double build and the CPU agreement runs
# before timing, 0).
set -uo pipefail
T0=$(date +%s)
OUT="${OUT:-/tmp/gransph-perf}"
WORK="${WORK:-/tmp/gransph-perf-work}"
LOG="$WORK/logs"
rm -rf "$WORK"
mkdir -p "$OUT" "$LOG/agree" "$LOG/bench" "$WORK/runs"
rm -f "$OUT"/{summary.txt,bench.json,bench.csv,agreement.json,logs.tar.gz}
BUDGET="${BUDGET:-460}"
DEADLINE=$((T0 + BUDGET))
RESERVE_CPU="${RESERVE_CPU:-60}"
SMALL="${SMALL:-0}"
BUILD_MODE="${BUILD_MODE:-full}"
ROOT="${PERF_BUILD_ROOT:-build-perf}"
BUILD_TIMEOUT="${BUILD_TIMEOUT:-$((BUDGET - 100))}"
GPU_SETS="${GPU_SETS:-spheric scaling2d double scaling3d}"
EXTRA_SETS="${EXTRA_SETS:-collapse2d spheric_late}"
export PATH="/usr/local/cuda/bin:$PATH"
export PYTHONUNBUFFERED=1
now() { echo $(( $(date +%s) - T0 )); }
log() { echo "[$(date +%T) +$(now)s] $*" | tee -a "$OUT/summary.txt"; }
part_start() { PART_T=$(date +%s); log "== $1"; }
part_end() { echo "$1 $(( $(date +%s) - PART_T ))" >> "$WORK/parts.txt"; log "== $1 done in $(( $(date +%s) - PART_T )) s"; }

rev="no git here"
git rev-parse --short HEAD > /dev/null 2>&1 && rev="$(git rev-parse --short HEAD)$(git diff --quiet HEAD 2>/dev/null || echo '+changes')"
log "GranSPH issue #6 performance call ($rev): SMALL=$SMALL BUILD_MODE=$BUILD_MODE budget ${BUDGET} s"
# ---- Environment ---------------------------------------------------------------------------------------------------
{
  echo "### nvidia-smi"; nvidia-smi 2>&1 | head -25
  echo "### nvcc"; nvcc --version 2>&1 | tail -2
  echo "### cmake / ninja / g++"; cmake --version 2>&1 | head -1; ninja --version 2>&1; g++ --version 2>&1 | head -1
  echo "### lscpu"; lscpu 2>&1 | grep -E "Model name|^CPU\(s\)|Thread|Core|Socket|MHz|NUMA node\(s\)"
  echo "### memory"; free -g 2>&1
  echo "### python"; python3 -c "import numpy, h5py; print('numpy', numpy.__version__, 'h5py', h5py.__version__)" 2>&1
} > "$LOG/env.txt" 2>&1
if command -v nvidia-smi > /dev/null; then
  log "GPU: $(nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader 2>&1 | head -1)"
fi
log "host: $(getconf _NPROCESSORS_ONLN) CPUs, $(lscpu 2>/dev/null | grep -E '^Model name' | sed 's/Model name: *//'); $(grep -E 'numpy' "$LOG/env.txt" || echo 'python numpy/h5py MISSING: agreement not compared here')"
# Headers the build needs (no network there): CLI11 and HDF5 are required, nlohmann-json for gransph_bench.
NJSON=()
hdr() { find /usr/include /usr/local/include -maxdepth 3 -path "*/$1" 2>/dev/null | head -1; }
cli=$(hdr CLI/CLI.hpp); h5=$(hdr hdf5.h); nj=$(hdr nlohmann/json.hpp)
njcfg=$(ls -d /usr/lib/cmake/nlohmann_json* /usr/lib/*/cmake/nlohmann_json* /usr/lib64/cmake/nlohmann_json* \
  /usr/share/cmake/nlohmann_json* /usr/local/lib/cmake/nlohmann_json* /usr/local/share/cmake/nlohmann_json* 2>/dev/null | head -1)
log "headers: CLI11 ${cli:-MISSING}; HDF5 ${h5:-MISSING}; nlohmann ${nj:-not in /usr/include} (CMake config ${njcfg:-none})"
if [ -z "$njcfg" ] || [ "${FORCE_NJSON_SHIM:-0}" = "1" ]; then
  # No CMake package for nlohmann-json: point CMake at a minimal one over any json.hpp on the machine (PyTorch ships
  # one), else gransph_bench is not built (benchmarks/CMakeLists.txt skips it).
  [ -n "$nj" ] || nj=$(find /usr /opt -path '*/include/nlohmann/json.hpp' 2>/dev/null | head -1)
  if [ -n "$nj" ]; then
    mkdir -p "$WORK/njson/include"
    cp -r "$(dirname "$nj")" "$WORK/njson/include/"
    cat > "$WORK/njson/nlohmann_jsonConfig.cmake" <<EOF
if(NOT TARGET nlohmann_json::nlohmann_json)
  add_library(nlohmann_json::nlohmann_json INTERFACE IMPORTED)
  set_target_properties(nlohmann_json::nlohmann_json PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "$WORK/njson/include")
endif()
EOF
    printf 'set(PACKAGE_VERSION "3.11.0")\nset(PACKAGE_VERSION_COMPATIBLE TRUE)\n' > "$WORK/njson/nlohmann_jsonConfigVersion.cmake"
    NJSON=(-Dnlohmann_json_DIR="$WORK/njson")
    log "nlohmann-json: no CMake package; using a minimal one over $nj"
  else
    log "nlohmann-json: NOT FOUND anywhere: gransph_bench cannot be built (only the agreement check will run)"
  fi
fi

# ---- 1. Builds -----------------------------------------------------------------------------------------------------
AGREE_TARGETS=(gransph_static_bed gransph_dry_collapse gransph_dam_break gransph_hydrostatic gransph_poiseuille)
GEN=()
command -v ninja > /dev/null && GEN=(-G Ninja)
build() {  # name dir backend real jobs targets...: writes $WORK/build-<name>.status when done
  local name=$1 dir=$2 be=$3 rl=$4 j=$5; shift 5
  local t rc tc
  t=$(date +%s)
  cmake -S . -B "$dir" "${GEN[@]}" -DGRANSPH_BACKEND="$be" -DGRANSPH_REAL="$rl" -DCMAKE_BUILD_TYPE=Release \
    -DGRANSPH_BUILD_TESTS=OFF -DGRANSPH_BUILD_VALIDATION=OFF -DGRANSPH_WITH_VTK=OFF "${NJSON[@]}" \
    > "$LOG/build-$name.log" 2>&1
  rc=$?
  tc=$(( $(date +%s) - t ))
  if [ $rc -eq 0 ]; then
    if [ "$BUILD_MODE" = "dry" ]; then  # only check that every target exists
      cmake --build "$dir" --target help > "$WORK/targets-$name.txt" 2>&1
      for tg in "$@"; do grep -qw -- "$tg" "$WORK/targets-$name.txt" || { echo "no target $tg"; rc=1; }; done \
        >> "$LOG/build-$name.log"
      [ "$rc" = 0 ]
    else
      timeout "$BUILD_TIMEOUT" cmake --build "$dir" -j "$j" --target "$@" >> "$LOG/build-$name.log" 2>&1
    fi
    rc=$?
  fi
  echo "build $name ($be, $rl, -j$j, ${#@} targets): rc $rc, configure ${tc} s, total $(( $(date +%s) - t )) s" \
    > "$WORK/build-$name.status"
}
if [ "$BUILD_MODE" = "none" ]; then
  for n in cuda double cpu; do echo "build $n: skipped (BUILD_MODE=none)" > "$WORK/build-$n.status"; done
else
  part_start "builds (${GEN[*]:-make}; CUDA float -j${J_CUDA:-8}, CUDA double -j${J_DOUBLE:-3}, CPU -j${J_CPU:-5})"
  build cuda "$ROOT/cuda" cuda float "${J_CUDA:-8}" gransph_bench "${AGREE_TARGETS[@]}" &
  build double "$ROOT/cuda-double" cuda double "${J_DOUBLE:-3}" gransph_bench &
  build cpu "$ROOT/cpu" cpu float "${J_CPU:-5}" gransph_bench "${AGREE_TARGETS[@]}" &
fi
if [ "${BUILD_ONLY:-0}" = "1" ]; then
  # The builds alone take most of one call at the device's build speed: build in one call, run in the next (the
  # build folders survive while the machine stays warm), e.g.
  #   BUILD_ONLY=1 validation/device/call_perf.sh                                   # call 1
  #   BUILD_MODE=none USE_CUDA=build-perf/cuda USE_DOUBLE=build-perf/cuda-double USE_CPU=build-perf/cpu \
  #     validation/device/call_perf.sh                                              # call 2, within the idle time
  wait
  for n in cuda double cpu; do log "$(cat "$WORK/build-$n.status" 2>/dev/null || echo "build $n: no status")"; done
  part_end builds
  exit 0
fi
if [ "$BUILD_MODE" = "full" ]; then
  CUDA="$ROOT/cuda"; DOUBLE="$ROOT/cuda-double"; CPU="$ROOT/cpu"
else
  CUDA="${USE_CUDA:-build}"; DOUBLE="${USE_DOUBLE:-$CUDA}"; CPU="${USE_CPU:-build}"
fi

# ---- 2. Agreement runs (started as soon as their build is there) ---------------------------------------------------
common=(--output.frame_interval 0 --output.checkpoint_interval 0 --output.progress_interval 100000)
# name | binary | dp (position unit) | steps | arguments (as validation/device/gpu_check.sh)
AGREE=(
  "static_bed|static_bed|2.5e-3|10000|--time.fixed_dt 2e-5 --time.end 10"
  "dry_collapse|dry_collapse|5e-3|5000|--time.fixed_dt 8e-5 --time.end 10"
  "dam_break|dam_break|0.02|4000|--scene.dp 0.02 --time.fixed_dt 1e-4 --time.end 10"
  "hydrostatic2d|hydrostatic|0.0125|10000|--scene.particles_deep 40 --time.fixed_dt 1e-4 --time.end 10"
  "hydrostatic3d|hydrostatic|0.0125|3000|--scene.dim 3 --scene.depth 0.2 --scene.width 0.1 --scene.particles_deep 16 --time.fixed_dt 1e-4 --time.end 10"
  "poiseuille|poiseuille|2.5e-5|6000|--scene.particles_across 40 --time.fixed_dt 1.5e-4 --time.end 10"
  # Teams of lanes (gpu.lanes; the CPU ignores it): the GPU's team sums against the CPU's one-thread sums.
  "static_bed_L4|static_bed|2.5e-3|10000|--time.fixed_dt 2e-5 --time.end 10 --gpu.lanes 4"
  "dam_break_L4|dam_break|0.02|4000|--scene.dp 0.02 --time.fixed_dt 1e-4 --time.end 10 --gpu.lanes 4"
)
agree_one() {  # backend build-dir spec
  local be=$1 dir=$2 name bin steps args
  IFS='|' read -r name bin _ steps args <<< "$3"
  [ "$SMALL" = "1" ] && steps=$(( steps / 50 > 20 ? steps / 50 : 20 ))
  local t rc
  t=$(date +%s)
  # shellcheck disable=SC2086
  timeout "${AGREE_TIMEOUT:-150}" env OMP_NUM_THREADS="${AGREE_THREADS:-1}" OMP_WAIT_POLICY=PASSIVE \
    "$dir/problems/$bin/gransph_$bin" "${common[@]}" $args --time.max_steps "$steps" -o "$WORK/runs/$name-$be" \
    < /dev/null > "$LOG/agree/run-$name-$be.log" 2>&1
  rc=$?
  echo "$name $be: rc $rc, $(( $(date +%s) - t )) s; $(grep -E '^done' "$LOG/agree/run-$name-$be.log" | cut -c1-110)" \
    >> "$LOG/agree/status-$be.txt"
}
agree_cpu() {  # all at once, one OpenMP thread each (the result does not depend on the thread count)
  for spec in "${AGREE[@]}"; do
    if [ "${AGREE_SERIAL:-0}" = "1" ]; then agree_one cpu "$CPU" "$spec"; else agree_one cpu "$CPU" "$spec" & fi
  done
  wait
}
agree_gpu() {  # one after the other (the card alone for each)
  for spec in "${AGREE[@]}"; do agree_one cuda "$CUDA" "$spec"; done
}
st_ok() { grep -q "rc 0," "$WORK/build-$1.status" 2>/dev/null || [ "$BUILD_MODE" = "none" ]; }
done_cuda=0; done_cpu=0; pid_acpu=""; pid_agpu=""
while [ $done_cuda = 0 ] || [ $done_cpu = 0 ]; do
  if [ $done_cpu = 0 ] && [ -f "$WORK/build-cpu.status" ]; then
    done_cpu=1; log "$(cat "$WORK/build-cpu.status")"
    st_ok cpu || log "CPU build FAILED: $(grep -m3 -E 'error|Error' "$LOG/build-cpu.log" | cut -c1-200 | tr '\n' ' ')"
    agree_cpu & pid_acpu=$!
    log "CPU agreement runs started ($([ "${AGREE_SERIAL:-0}" = "1" ] && echo 'in turn' || echo '6 at once'))"
  fi
  if [ $done_cuda = 0 ] && [ -f "$WORK/build-cuda.status" ]; then
    done_cuda=1; log "$(cat "$WORK/build-cuda.status")"
    st_ok cuda || log "CUDA build FAILED: $(grep -m3 -E 'error|Error' "$LOG/build-cuda.log" | cut -c1-200 | tr '\n' ' ')"
    agree_gpu & pid_agpu=$!
    log "GPU agreement runs started (in turn)"
  fi
  [ $(( $(date +%s) )) -gt $DEADLINE ] && { log "builds not done by the deadline"; break; }
  sleep 1
done
[ -n "$pid_agpu" ] && wait "$pid_agpu"
[ -n "$pid_agpu" ] && log "GPU agreement runs done"
# Timings want the machine quiet: wait up to QUIET_WAIT s more for the double build and the CPU agreement runs (0 by
# default: spheric, GPU-bound, goes first; what ran beside each set is logged).
qw=$(( $(date +%s) + ${QUIET_WAIT:-0} ))
while [ "$(date +%s)" -lt $qw ] && { [ ! -f "$WORK/build-double.status" ] || { [ -n "$pid_acpu" ] && kill -0 "$pid_acpu" 2>/dev/null; }; }; do
  sleep 1
done
echo "start-to-gpu-timing $(now)" >> "$WORK/parts.txt"
busy() {  # what else is running now (for the record)
  local b=""
  [ -f "$WORK/build-double.status" ] || b="$b double-build"
  [ -f "$WORK/build-cpu.status" ] || b="$b cpu-build"
  [ -n "$pid_acpu" ] && kill -0 "$pid_acpu" 2>/dev/null && b="$b cpu-agreement-runs"
  echo "${b:- nothing}"
}

# ---- 3. GPU benchmarks ---------------------------------------------------------------------------------------------
bench_sets() {  # deadline sets...
  local dl=$1; shift
  OUT="$OUT" LOGDIR="$LOG/bench" SMALL="$SMALL" DEADLINE="$dl" SKIP_BUILD=1 NO_TABLE=1 HEADER=0 AUTO_DOUBLE=0 BUILD="$CUDA" \
    BUILD_DOUBLE="$DOUBLE" BUILD_CPU="$CPU" SETS="$*" benchmarks/run_device.sh >> "$LOG/bench/run_device.log" 2>&1
}
command -v nvidia-smi > /dev/null && log "GPU processes before the timings: $(nvidia-smi --query-compute-apps=pid,process_name --format=csv,noheader 2>&1 | tr '\n' ';' | cut -c1-200)"
for s in $GPU_SETS; do
  if [ "$s" = "double" ]; then  # the double build has to be there
    while [ ! -f "$WORK/build-double.status" ] && [ "$(date +%s)" -lt $((DEADLINE - RESERVE_CPU - 30)) ]; do sleep 2; done
    [ -f "$WORK/build-double.status" ] || { log "double build still running: double set skipped"; continue; }
    log "$(cat "$WORK/build-double.status")"
  fi
  part_start "GPU set $s (running beside it:$(busy))"
  bench_sets $((DEADLINE - RESERVE_CPU)) "$s"
  part_end "$s"
done

# ---- Agreement comparison -------------------------------------------------------------------------------------------
[ -n "$pid_acpu" ] && { wait "$pid_acpu"; log "CPU agreement runs done"; }
part_start "CPU/GPU agreement"
cat "$LOG/agree/status-cpu.txt" "$LOG/agree/status-cuda.txt" 2>/dev/null | sort >> "$LOG/agree/status.txt"
python3 - "$WORK/runs" "$LOG/agree" "$OUT/agreement.json" "${AGREE[@]}" <<'PY' 2>&1 | tee -a "$OUT/summary.txt"
import json, subprocess, sys
from pathlib import Path
runs, logdir, out = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
# Tolerances (this script's: the repository states none): docs/validation.md's H100 figures with ~10x margin for the
# fluid cases; the two-phase ones are provisional (no earlier figure). None = reported, not judged.
TOL = {
    "poiseuille":    {"pos": 1e-5, "velocity": 1e-5, "pressure": 1e-4},   # measured 2.9e-7, 6.2e-8, 0
    "hydrostatic3d": {"pos": 1e-3, "velocity": None, "pressure": 3e-4},   # 9.7e-5, 2.1e-2 (noise), 2.7e-5
    "hydrostatic2d": {"pos": 3e-2, "velocity": None, "pressure": 3e-3},   # 3.2e-3, 5.5e-2 (noise), 2.5e-4
    "dam_break":     {"pos": 5.0, "velocity": 0.2, "pressure": 0.5},      # 1.7, 3.3e-2, 7.8e-2
    "static_bed":    {"pos": 1e-2, "velocity": None, "pressure": 1e-2, "solid_pressure": 1e-2, "solid_fraction": 1e-3},
    "dry_collapse":  {"pos": 2.0, "velocity": 0.3, "solid_fraction": 0.05, "solid_pressure": 0.5},  # grains only
}
TOL["static_bed_L4"], TOL["dam_break_L4"] = TOL["static_bed"], TOL["dam_break"]
sys.path.insert(0, "validation/backend_agreement")
sys.path.insert(0, "tools")
results, lines = {}, []
for spec in sys.argv[4:]:
    name, _, dp, _, _ = spec.split("|")
    a, b = runs / f"{name}-cpu", runs / f"{name}-cuda"
    res = {"tolerance": TOL.get(name, {})}
    if not (a / "frames.xmf").exists() or not (b / "frames.xmf").exists():
        res["verdict"] = "NO RUN"
        lines.append(f"  {name:14s} NO RUN (cpu frames: {(a / 'frames.xmf').exists()}, cuda frames: {(b / 'frames.xmf').exists()})")
        results[name] = res
        continue
    js = logdir / f"agree-{name}.json"
    p = subprocess.run([sys.executable, "validation/backend_agreement/compare_frames.py", str(a), str(b), "--dp", dp,
                        "--json", str(js)], capture_output=True, text=True)
    if p.returncode != 0 or not js.exists():
        res["verdict"] = "COMPARE FAILED"
        res["error"] = (p.stderr or p.stdout)[-400:]
        lines.append(f"  {name:14s} compare_frames.py FAILED: {res['error'][-200:]!r}")
        results[name] = res
        continue
    m = json.loads(js.read_text())
    res.update(m)
    try:  # the solid phase, which compare_frames.py does not look at
        import numpy as np
        from compare_frames import last_frame
        fa, fb = last_frame(a), last_frame(b)
        ia, ib = np.argsort(fa["id"]), np.argsort(fb["id"])
        for f in ("solid_velocity", "solid_fraction", "solid_pressure"):
            if f in fa and f in fb:
                xa, xb = np.asarray(fa[f])[ia], np.asarray(fb[f])[ib]
                den = np.linalg.norm(xa)
                res[f"relative_l2_{f}"] = float(np.linalg.norm(xa - xb) / den) if den > 0 else float(np.linalg.norm(xa - xb))
    except Exception as e:  # noqa: BLE001
        res["solid_error"] = repr(e)
    got = {"pos": m["max_position_difference_over_dp"]}
    for k, v in res.items():
        if k.startswith("relative_l2_"):
            got[k[len("relative_l2_"):]] = v
    bad = [k for k, t in res["tolerance"].items() if t is not None and k in got and got[k] > t]
    bad += [f"{k} missing" for k, t in res["tolerance"].items() if t is not None and k not in got]
    same = m["step_a"] == m["step_b"]
    res["verdict"] = "PASS" if same and not bad else "FAIL"
    if not same:
        bad.append(f"steps {m['step_a']} vs {m['step_b']}")
    figs = " ".join(f"{k}={v:.2e}" + (f"(<{res['tolerance'][k]:.0e})" if res["tolerance"].get(k) is not None else "")
                    for k, v in got.items())
    lines.append(f"  {name:14s} {res['verdict']:4s} step {m['step_a']}: {figs}" + (f"  over: {', '.join(bad)}" if bad else ""))
    results[name] = res
print("CPU vs GPU, last frames (max |dx|/dp, relative L2 of each field; (<tol) judged):")
print("\n".join(lines))
npass = sum(r.get("verdict") == "PASS" for r in results.values())
print(f"  agreement: {npass}/{len(results)} PASS")
out.write_text(json.dumps(results, indent=2))
PY
part_end "agreement"

# ---- 4. CPU OpenMP scaling (nothing else running), then the extras -------------------------------------------------
log "before cpu16, waiting for:$(busy)"
wait  # any build still going (they have timeouts)
part_start "cpu16 (OpenMP 1..16 threads)"
st_ok cpu || [ "$BUILD_MODE" = "dry" ] || log "CPU build not ok: cpu16 runs will fail"
bench_sets "$DEADLINE" cpu16
part_end "cpu16"
part_start "extras if time is left: $EXTRA_SETS"
bench_sets "$DEADLINE" $EXTRA_SETS
part_end "extras"

# ---- Summary -------------------------------------------------------------------------------------------------------
{
  echo
  echo "================ SUMMARY ($(now) s) ================"
  cat "$WORK"/build-*.status 2>/dev/null
  echo "parts (s): $(tr '\n' ' ' < "$WORK/parts.txt" 2>/dev/null)"
  grep -h "running beside" "$OUT/summary.txt" | sed 's/^\[[^]]*\] == /  /'
  [ -s "$LOG/bench/skipped.txt" ] && { echo "skipped for time ($(wc -l < "$LOG/bench/skipped.txt")):"; sed 's/^/  /' "$LOG/bench/skipped.txt"; }
  grep -h -E "exit [0-9]+|no binary|no runnable" "$OUT/summary.txt" | sed 's/^/  /' | sort -u | head -20
} | tee -a "$OUT/summary.txt"
if [ -f "$OUT/bench.json" ]; then
python3 - "$OUT/bench.json" <<'PY' 2>&1 | tee -a "$OUT/summary.txt"
import json, sys
from collections import defaultdict
recs = json.load(open(sys.argv[1]))
def size(r):
    o = dict(kv.split("=", 1) for kv in r["overrides"].split() if "=" in kv)
    for k in ("scene.dp", "scene.columns", "scene.particles_deep"):
        if k in o:
            return f"{k.split('.')[1]}={o[k]}" + (" dt=fixed" if "time.fixed_dt" in o else "") + (" always" if o.get("sph.rebuild") == "always" else "")
    return ""
print(f"{'label':14s} {'case':17s} {'real':6s} {'D':1s} {'size':22s} {'N':>9s} {'nb':>5s} {'ms/step':>9s} {'spread':>6s} "
      f"{'ns/p-st':>7s} {'Gpair/s':>7s} {'B/part':>6s} {'rb/st':>5s}")
for r in recs:
    ms = r["ms_per_step_median"]
    spread = (r["ms_per_step_max"] - r["ms_per_step_min"]) / ms * 100 if ms > 0 else 0
    bpp = r.get("device_bytes_per_particle", -1)
    print(f"{r['label'][:14]:14s} {r['case'][:17]:17s} {r['real'][:6]:6s} {r['dim']:1d} {size(r)[:22]:22s} {r['particles']:9d} "
          f"{r['mean_neighbours']:5.1f} {ms:9.3f} {spread:5.1f}% {1e6 * ms / r['particles']:7.2f} "
          f"{r['pair_interactions_per_s'] / 1e9:7.2f} {bpp:6.0f} {r['rebuilds_per_step']:5.3f}")
# SPHERIC against the issue's DualSPHysics figure (1.4 M particles, 3.29 ms/step, 1.1e11 pairs/s)
for r in recs:
    if r["case"] == "spheric_dam_break" and r["label"] in ("spheric", "spheric-late") and r["particles"] > 1e6:
        print(f"SPHERIC {r['label']}: {r['particles']} particles, {r['ms_per_step_median']:.3f} ms/step "
              f"({r['ms_per_step_median'] / 3.29:.2f} x the issue's 3.29 ms), {r['pair_interactions_per_s']:.3g} pairs/s "
              f"({r['pair_interactions_per_s'] / 1.1e11:.3f} x 1.1e11), {r['mean_neighbours']:.0f} neighbours")
# float against double
key = lambda r: (r["case"], r["overrides"])
fl = {key(r): r for r in recs if r["label"] == "double:float"}
for r in recs:
    if r["label"] == "double:double" and key(r) in fl:
        f = fl[key(r)]
        bd, bf = r.get("device_bytes_per_particle", -1), f.get("device_bytes_per_particle", -1)
        print(f"double/float {r['case']:17s} {size(r):22s}: {r['ms_per_step_median'] / f['ms_per_step_median']:.2f} x the time"
              + (f", {bd / bf:.2f} x the bytes/particle ({bf:.0f} -> {bd:.0f})" if bd > 0 and bf > 0 else ""))
# OpenMP scaling
by = defaultdict(dict)
for r in recs:
    if r["label"].startswith("cpu16:omp"):
        by[(r["case"], size(r))][int(r["label"][9:])] = r["ms_per_step_median"]
for (c, s), d in by.items():
    if 1 in d:
        print(f"OpenMP {c} {s}: " + ", ".join(f"{t} thr {ms:.1f} ms (x{d[1] / ms:.2f})" for t, ms in sorted(d.items())))
gpu = {(r["case"], size(r)): r["ms_per_step_median"] for r in recs if r["label"] == "double:float"}
for (c, s), d in by.items():
    if 16 in d and (c, s) in gpu:
        print(f"GPU (float) vs CPU 16 threads, {c} {s}: {d[16] / gpu[(c, s)]:.1f} x faster on the GPU")
PY
fi
log "packing logs"
tar czf "$OUT/logs.tar.gz" --exclude='*.vtp' --exclude='*.pvd' -C "$WORK" logs runs 2>/dev/null \
  || tar czf "$OUT/logs.tar.gz" -C "$WORK" logs
log "call done in $(now) s; \$OUT: $(ls "$OUT" | tr '\n' ' ')"
