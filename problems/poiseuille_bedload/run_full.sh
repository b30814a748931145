#!/usr/bin/env bash
# Steady runs of the bed-load Poiseuille validation (issue 4): every (case x dp) run at once (they are small and
# latency-bound, so they share one GPU well), each under a wall-time budget, each resumed from its checkpoint by the
# next call; then validation/ouriemi/compare_profiles.py on each run's latest profile and a summary table.
#
#   problems/poiseuille_bedload/run_full.sh [OUT_DIR]          (default runs/poiseuille_bedload)
#
# A run lives in OUT_DIR/<case>_dp<dp>/. It starts fresh, or with --resume when it holds a checkpoint.h5, under
# `timeout -s INT WALL`: at the budget the driver finishes the step, writes the final profile, a history row, a frame
# and a checkpoint, and exits 0. A run whose history has reached T_END is not started again. Call the script again
# with the same OUT_DIR (and the same settings: the checkpoint refuses others) to go on. Results:
# OUT_DIR/summary.{csv,md}; per run compare.{json,txt,png}, history.csv, profile_NNNN.csv, run.log.
#
# Environment [defaults]:
#   BUILD      build folder holding problems/poiseuille_bedload/gransph_poiseuille_bedload [the first of build/cuda,
#              build-cuda, build/cuda-release, build-bed, build/cpu-release, build whose binary is this driver and
#              runs here (a CUDA one only where nvidia-smi sees a GPU)]
#   WALL       wall-time budget of each run in this call [480] s
#   T_END      simulated end time [8] s (the fluid layer's slowest mode decays as exp(-t / 0.64 s))
#   CASES      [glass pmma];  DPS  [1e-3 7.5e-4 5e-4];  PMMA_DPS  extra PMMA-only spacings [] (e.g. 2.5e-4)
#   INIT       rest | analytic [rest]
#   SCHEME     explicit | implicit [explicit]. implicit: both viscosities by backward Euler and the collisional
#              slope out of dt (--rheology.viscous_scheme implicit --fluid.viscous_scheme implicit
#              --collisional.in_time_step false), so dt is the acoustic 0.25 h / c0 (3.7e-5 s at 1 mm, PMMA)
#   NU_MAX     frictional-viscosity cap [0.085 explicit, 10 implicit] m^2/s; explicit: it limits dt (2.8e-6 s at
#              1 mm, glass; dt ~ h^2 / NU_MAX)
#   PROFILE    profile interval [0.25] s;  CKPT  checkpoint interval [0.25] s;  FRAMES  frame interval [0.5] s
#   STEADY     drift of u_f over the last second under which a run counts as steady [1e-3]
#   EXTRA      extra driver arguments, e.g. "--fluid.c0 25"
#   STATE_IN   a .tar.gz of OUT_DIR's content to unpack first, if the file exists (carrying runs between machines)
#   STATE_OUT  write OUT_DIR's content as this .tar.gz at the end
#   OMP_NUM_THREADS  [1] per run (CPU backend: the runs share the cores)
#
# On the device machine (one call of at most 600 s; the runs travel as runs/bedload-state.tar.gz, an ignored path,
# named in the call's carry; a fresh machine first builds the binary, 1-3 min, hence WALL=420):
#   cmake -S . -B build/cuda -DGRANSPH_BACKEND=cuda -DCMAKE_BUILD_TYPE=Release -DGRANSPH_BUILD_TESTS=OFF \
#     -DGRANSPH_BUILD_VALIDATION=OFF > $OUT/build.log 2>&1 && cmake --build build/cuda -j 16 \
#     --target gransph_poiseuille_bedload >> $OUT/build.log 2>&1 && WALL=420 STATE_IN=runs/bedload-state.tar.gz \
#     STATE_OUT=$OUT/bedload-state.tar.gz problems/poiseuille_bedload/run_full.sh /tmp/bedload > $OUT/batch.log 2>&1; \
#     cp /tmp/bedload/summary.* $OUT/
# then here: cp <files_at>/bedload-state.tar.gz runs/ (the next call resumes from it) and, to look at the runs,
#   mkdir -p runs/bedload && tar xzf runs/bedload-state.tar.gz -C runs/bedload
# With a CUDA binary built here and carried (BUILD=devbin, devbin/problems/poiseuille_bedload/gransph_poiseuille_bedload,
# as validation/device/full_call.sh does) the build step goes and WALL can be 540.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
OUT="${1:-runs/poiseuille_bedload}"
NAME=problems/poiseuille_bedload/gransph_poiseuille_bedload
usable() {  # binary $1 is this driver (not an older one) and its backend runs here
  [[ -x "$1" ]] && "$1" --help 2>/dev/null | grep -- --scene.case > /dev/null || return 1
  "$1" --version 2>/dev/null | grep "backend: *cuda" > /dev/null && ! nvidia-smi -L > /dev/null 2>&1 && return 1
  return 0
}
if [[ -z "${BUILD:-}" ]]; then
  for b in build/cuda build-cuda build/cuda-release build-bed build/cpu-release build; do
    if usable "$ROOT/$b/$NAME"; then BUILD="$ROOT/$b"; break; fi
  done
fi
EXE="${BUILD:-$ROOT/build}/$NAME"
[[ -x "$EXE" ]] || { echo "run_full.sh: $EXE not built (cmake --build <build> --target gransph_poiseuille_bedload)" >&2; exit 1; }
WALL="${WALL:-480}"; T_END="${T_END:-8}"; CASES="${CASES:-glass pmma}"; DPS="${DPS:-1e-3 7.5e-4 5e-4}"
PMMA_DPS="${PMMA_DPS:-}"; INIT="${INIT:-rest}"; SCHEME="${SCHEME:-explicit}"; PROFILE="${PROFILE:-0.25}"
case "$SCHEME" in
  explicit) NU_MAX="${NU_MAX:-0.085}"; scheme_args=() ;;
  implicit) NU_MAX="${NU_MAX:-10}"
            scheme_args=(--rheology.viscous_scheme implicit --fluid.viscous_scheme implicit --collisional.in_time_step false) ;;
  *) echo "run_full.sh: SCHEME must be explicit or implicit (got '$SCHEME')" >&2; exit 2 ;;
esac
CKPT="${CKPT:-0.25}"; FRAMES="${FRAMES:-0.5}"; STEADY="${STEADY:-1e-3}"; EXTRA="${EXTRA:-}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
CMP="$ROOT/validation/ouriemi/compare_profiles.py"
mkdir -p "$OUT"
if [[ -n "${STATE_IN:-}" && -f "$STATE_IN" ]]; then tar xzf "$STATE_IN" -C "$OUT" && echo "unpacked $STATE_IN"; fi

runs=()
for c in $CASES; do
  for dp in $DPS; do runs+=("$c:$dp"); done
  [[ "$c" == pmma ]] && for dp in $PMMA_DPS; do runs+=("$c:$dp"); done
done

last_time() {  # the time of the last history row of run folder $1 (empty: none)
  [[ -f "$1/history.csv" ]] && grep -v '^#' "$1/history.csv" | tail -n +2 | tail -1 | cut -d, -f1
}

echo "run_full.sh: $EXE; ${#runs[@]} runs, wall budget ${WALL} s each, t_end ${T_END} s, output in $OUT"
pids=()
for r in "${runs[@]}"; do
  c="${r%%:*}"; dp="${r#*:}"; d="$OUT/${c}_dp${dp}"
  mkdir -p "$d"
  rm -f "$d/status"
  t="$(last_time "$d")"
  if [[ -n "$t" ]] && awk -v t="$t" -v e="$T_END" 'BEGIN { exit !(t >= e * (1 - 1e-9)) }'; then
    echo "  $c dp $dp: done (t = $t s)"; echo "done 0" > "$d/status"; continue
  fi
  args=(--scene.case "$c" --scene.dp "$dp" --scene.init "$INIT" --rheology.nu_max "$NU_MAX" --time.end "$T_END"
        --measure.profile_interval "$PROFILE" --output.checkpoint_interval "$CKPT" --output.frame_interval "$FRAMES"
        --output.progress_interval 60 -o "$d" ${scheme_args[@]+"${scheme_args[@]}"})
  how=fresh
  if [[ -f "$d/checkpoint.h5" ]]; then args+=(--resume); how="resumed at t = ${t:-?} s"; fi
  echo "  $c dp $dp: $how"
  {
    echo "=== $(date -u +%FT%TZ) $how, wall budget ${WALL} s: $EXE ${args[*]} $EXTRA"
    # shellcheck disable=SC2086
    timeout --preserve-status -s INT -k 60 "$WALL" "$EXE" "${args[@]}" $EXTRA
    rc=$?
    echo "=== exit status $rc"
    echo "ran $rc" > "$d/status"
  } >> "$d/run.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done

plot=()
python3 -c "import matplotlib" 2>/dev/null && plot=(--plot)
for r in "${runs[@]}"; do
  c="${r%%:*}"; dp="${r#*:}"; d="$OUT/${c}_dp${dp}"
  [[ -f "$d/profile_final.csv" && -f "$d/analytic.csv" ]] || continue
  python3 "$CMP" --analytic "$d/analytic.csv" --sph "$d/profile_final.csv" --json "$d/compare.json" \
    ${plot[@]:+--plot "$d/compare.png"} > "$d/compare.txt" 2>&1 || echo "  $c dp $dp: compare_profiles.py failed (see $d/compare.txt)"
done

# Summary: the metrics of the latest profile (compare_profiles.py) and the history (drift, time step, speed).
python3 - "$OUT" "$T_END" "$WALL" "$STEADY" "${runs[@]}" <<'PY'
import csv, json, math, os, sys
out, t_end, wall, steady = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
def num(x):
    try:
        v = float(x)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None
def fmt(v, f="%.4g"):
    return "" if v is None else f % v
rows = []
for r in sys.argv[5:]:
    case, dp = r.split(":")
    d = os.path.join(out, f"{case}_dp{dp}")
    row = dict(case=case, dp_mm=float(dp) * 1e3)
    try:
        st = open(os.path.join(d, "status")).read().split()
        row["status"] = {"0": "stopped" if st[0] == "ran" else "done"}.get(st[1], f"failed (exit {st[1]})")
    except (OSError, IndexError):
        row["status"] = "not run"
    try:
        h = list(csv.DictReader(l for l in open(os.path.join(d, "history.csv")) if not l.startswith("#")))
    except OSError:
        h = []
    try:
        m = json.load(open(os.path.join(d, "compare.json")))
    except (OSError, ValueError):
        m = None
    if h:
        last = h[-1]
        t = num(last["time"])
        row.update(t=t, steps=int(float(last["step"])), dt=num(last["dt"]), drift_u_f=num(last["drift_u_f"]),
                   drift_err_fluid=num(last["drift_err_fluid"]))
        if row["status"] == "stopped" and t is not None and t >= t_end * (1 - 1e-9):
            row["status"] = "done"
        ms = [num(x["ms_per_step"]) for x in h if (num(x["ms_per_step"]) or 0) > 0]
        row["ms_per_step"] = ms[-1] if ms else None
        if row["ms_per_step"] and row["dt"]:
            per_call = wall / (row["ms_per_step"] * 1e-3) * row["dt"]
            row["sim_s_per_call"] = per_call
            row["calls_left"] = max(0.0, (t_end - t) / per_call)
        row["steady"] = "yes" if (row["drift_u_f"] is not None and row["drift_u_f"] < steady) else "no"
    if m:
        ml = m["sph_mobile_layer"]
        row.update(l2_fluid_u_f=num(m["l2_fluid_u_f"]["error"]), l2_mobile_u_s=num(m["l2_mobile_u_s"]["error"]),
                   l2_bed_u_s=num(m["l2_bed_u_s"]["error"]), layer_d=num(ml["thickness_d"]),
                   layer_analytic_same_d=num(ml["analytic_same_definition_d"]),
                   layer_analytic_d=num(m["analytic"]["mobile_thickness_d"]),
                   layer_reached_bottom=bool(ml.get("reached_bottom")))
    rows.append(row)
cols = [("case", "case", "%s"), ("dp_mm", "dp [mm]", "%.3g"), ("status", "status", "%s"), ("t", "t [s]", "%.4g"),
        ("steps", "steps", "%d"), ("l2_fluid_u_f", "L2 fluid u_f", "%.4f"), ("l2_mobile_u_s", "L2 mobile u_s", "%.4f"),
        ("l2_bed_u_s", "L2 bed u_s", "%.4f"), ("layer_d", "layer SPH [d]", "%.2f"),
        ("layer_analytic_same_d", "layer analytic, same def. [d]", "%.3f"), ("layer_analytic_d", "layer analytic [d]", "%.3f"),
        ("layer_reached_bottom", "layer reached bottom", "%s"), ("drift_u_f", "drift u_f / last s", "%.2e"),
        ("drift_err_fluid", "drift L2 fluid / last s", "%+.2e"), ("steady", f"steady (drift < {steady:g})", "%s"),
        ("dt", "dt [s]", "%.3g"), ("ms_per_step", "ms/step", "%.3f"), ("sim_s_per_call", f"sim s per {wall:g} s call", "%.3g"),
        ("calls_left", "calls left", "%.1f")]
with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow([k for k, _, _ in cols])
    for r in rows:
        w.writerow(["" if r.get(k) is None else r[k] for k, _, _ in cols])
md = ["| " + " | ".join(t for _, t, _ in cols) + " |", "|" + "---|" * len(cols)]
for r in rows:
    md.append("| " + " | ".join("" if r.get(k) is None else (fmt(r[k], f) if not isinstance(r[k], (str, bool)) else str(r[k]))
                                for k, _, f in cols) + " |")
md += ["", f"Latest profile of each run (profile_final.csv) against Ouriemi et al. (2009) by compare_profiles.py; "
       "layer: SPH mobile-layer thickness in grain diameters (bed surface at phi_s = 0.5 max, bottom where "
       "u_s = 1 % of its surface value) against the analytic one with the same definition and the exact one; drift: "
       "relative change of u_f (and change of the L2 error) over the last second of the history; sim s per call: at "
       "the last measured ms/step."]
open(os.path.join(out, "summary.md"), "w").write("\n".join(md) + "\n")
print("\n".join(md))
PY
if [[ -n "${STATE_OUT:-}" ]]; then tar czf "$STATE_OUT" -C "$OUT" . && echo "state written to $STATE_OUT"; fi
