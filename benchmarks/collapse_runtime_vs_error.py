#!/usr/bin/env python3
"""Run time against error for the column collapse (issue 6, item 2): runs the loose (or dense) column at several
particle spacings with one or more builds (e.g. float and double), reads the wall time from the binary's output and
the runout x_f(t_end), the wall height h(t_end) and the peak excess pore pressure at Point A from its collapse.csv,
and takes as the error of each run its difference from the finest run of the first build (the reference: the
collapse has no analytic solution). Writes collapse_runtime_error.csv and a figure (error against wall time).

  benchmarks/collapse_runtime_vs_error.py --build float=build --build double=build-double \\
      --dp 0.008 0.006 0.004 0.003 --t-end 0.6 --out runtime_error   [--configuration loose] [--threads 1]
  A build may carry extra arguments after '::' (e.g. another integrator with the same binary):
      --build midpoint=build --build "euler=build::--time.integrator symplectic_euler"
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from runtime_error_plot import error_panel, find_builds, pyplot, save_figure, write_rows


def read_series(path: Path):
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    head = lines[0].split(",")
    return [dict(zip(head, map(float, ln.split(",")))) for ln in lines[1:]]


def run_one(exe: Path, conf: str, dp: float, t_end: float, threads: int, peak_after: float, extra=()):
    with tempfile.TemporaryDirectory() as tmp:
        argv = [str(exe), "--scene.configuration", conf, "--scene.dp", str(dp), "--time.end", str(t_end),
                "--output.frame_interval", "0", "--output.checkpoint_interval", "0", "--output.probe_interval", "0.002",
                "--output.progress_interval", "1e9", "-o", tmp, *extra]
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        r = subprocess.run(argv, capture_output=True, text=True, env=env)
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(argv)} failed ({r.returncode}):\n{r.stderr}")
        rows = read_series(Path(tmp) / "collapse.csv")
    done = re.search(r"done: t = (\S+) s, (\d+) steps in (\S+) s wall \((\S+) ms/step", r.stdout)
    parts = re.search(r"\((\d)D\): (\d+) particles", r.stdout)
    if not (done and parts and rows):
        raise RuntimeError(f"unexpected output of {exe}:\n{r.stdout}")
    last = rows[-1]
    # The peak of the collapse, after the acoustic transient of the gate's removal (first few ms).
    peak = max((q for q in rows if q["time"] >= peak_after), key=lambda q: q["p_excess_A"])
    return {"particles": int(parts.group(2)), "steps": int(done.group(2)), "wall_s": float(done.group(3)),
            "ms_per_step": float(done.group(4)), "front_m": last["front"], "height_m": last["height"],
            "p_excess_peak_pa": peak["p_excess_A"], "t_peak_s": peak["time"], "min_p_excess_pa":
            min(q["p_excess_A"] for q in rows)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", action="append", required=True, metavar="LABEL=DIR",
                    help="a build folder holding problems/column_collapse/gransph_column_collapse, with a label; "
                         "the first build's finest run is the reference")
    ap.add_argument("--dp", type=float, nargs="+", default=[0.008, 0.006, 0.004], help="particle spacings [m]")
    ap.add_argument("--t-end", type=float, default=0.6, help="simulated time [s]")
    ap.add_argument("--configuration", default="loose", choices=["loose", "dense"])
    ap.add_argument("--threads", type=int, default=1, help="OpenMP threads (CPU builds)")
    ap.add_argument("--peak-after", type=float, default=0.05,
                    help="the pore-pressure peak is taken after this time [s] (skips the gate's acoustic transient)")
    ap.add_argument("--out", default="runtime_error", help="output folder (CSV, PNG)")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    builds = find_builds(a.build, "problems/column_collapse/gransph_column_collapse", extras=True)
    if builds is None:
        return 2
    rows = []
    for dp in sorted(a.dp, reverse=True):  # coarse first; each spacing with every build in turn
        for label, exe, extra in builds:
            r = run_one(exe, a.configuration, dp, a.t_end, a.threads, a.peak_after, extra)
            r.update(build=label, dp=dp)
            rows.append(r)
            print(f"{label:8s} dp {dp * 1e3:5.2f} mm: {r['particles']:7d} particles, {r['steps']:7d} steps, "
                  f"{r['wall_s']:8.1f} s wall, front {r['front_m'] * 100:.2f} cm, height {r['height_m'] * 100:.2f} cm, "
                  f"peak p_excess(A) {r['p_excess_peak_pa']:.1f} Pa at {r['t_peak_s']:.3f} s", flush=True)
    ref = min((r for r in rows if r["build"] == builds[0][0]), key=lambda r: r["dp"])
    for r in rows:
        r["front_error"] = abs(r["front_m"] - ref["front_m"]) / ref["front_m"]
        r["p_peak_error"] = abs(r["p_excess_peak_pa"] - ref["p_excess_peak_pa"]) / abs(ref["p_excess_peak_pa"])
    fields = ["build", "dp", "particles", "steps", "wall_s", "ms_per_step", "front_m", "height_m", "p_excess_peak_pa",
              "t_peak_s", "min_p_excess_pa", "front_error", "p_peak_error"]
    name = f"collapse_{a.configuration}_runtime_error"
    write_rows(out / f"{name}.csv", rows, fields,
               f"reference: {ref['build']} at dp {ref['dp']} m; t_end {a.t_end} s; {a.threads} thread(s)")
    plt = pyplot()
    if plt is None:
        return 0
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    others = [r for r in rows if r is not ref]
    for ax, key, title in ((axes[0], "front_error", f"runout x_f at t = {a.t_end} s"),
                           (axes[1], "p_peak_error", "peak excess pore pressure at Point A")):
        error_panel(ax, others, [b[0] for b in builds], key, lambda r: f"{r['dp'] * 1e3:g} mm", floor=1e-6)
        ax.set_ylabel(f"relative difference from {ref['build']} at {ref['dp'] * 1e3:g} mm")
        ax.set_title(title)
    fig.suptitle(f"{a.configuration} column collapse: run time against error ({a.threads} thread(s))")
    save_figure(fig, out, name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
