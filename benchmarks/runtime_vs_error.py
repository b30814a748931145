#!/usr/bin/env python3
"""Run time against error (issue 6): runs the Poiseuille problem at several resolutions with one or more builds
(e.g. float and double), reads the wall time and the relative L2 error against the series solution from the
binary's output, and writes a CSV and a log-log figure of error against wall time.

  benchmarks/runtime_vs_error.py --build float=build --build double=build-double --across 10 20 40 80 \\
      --out runtime_error   [--threads 1] [--t-end 1]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from runtime_error_plot import error_panel, find_builds, pyplot, save_figure, write_rows


def run_one(exe: Path, across: int, t_end: float, threads: int):
    with tempfile.TemporaryDirectory() as tmp:
        argv = [str(exe), "--scene.particles_across", str(across), "--time.end", str(t_end),
                "--output.frame_interval", "0", "--output.checkpoint_interval", "0",
                "--output.progress_interval", "1e9", "-o", tmp]
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        r = subprocess.run(argv, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed ({r.returncode}):\n{r.stderr}")
    done = re.search(r"done: t = (\S+) s, (\d+) steps in (\S+) s wall \((\S+) ms/step", r.stdout)
    err = re.search(r"relative L2 error of u against the series solution at t = \S+ s: (\S+)", r.stdout)
    parts = re.search(r"\(2D\): (\d+) particles", r.stdout)
    if not (done and err and parts):
        raise RuntimeError(f"unexpected output of {exe}:\n{r.stdout}")
    return {"particles": int(parts.group(1)), "steps": int(done.group(2)), "wall_s": float(done.group(3)),
            "ms_per_step": float(done.group(4)), "l2_error": float(err.group(1))}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", action="append", required=True, metavar="LABEL=DIR",
                    help="a build folder holding problems/poiseuille/gransph_poiseuille, with a label")
    ap.add_argument("--across", type=int, nargs="+", default=[10, 20, 40], help="particles across the channel")
    ap.add_argument("--t-end", type=float, default=1.0, help="simulated time [s]")
    ap.add_argument("--threads", type=int, default=1, help="OpenMP threads (CPU builds)")
    ap.add_argument("--out", default="runtime_error", help="output folder (CSV, PNG)")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    builds = find_builds(a.build, "problems/poiseuille/gransph_poiseuille")
    if builds is None:
        return 2
    # Interleaved (each resolution with every build in turn), so a change of the machine's load biases no build.
    for n in a.across:
        for label, exe, _ in builds:
            r = run_one(exe, n, a.t_end, a.threads)
            r.update(build=label, across=n)
            rows.append(r)
            print(f"{label:8s} {n:4d} across: {r['particles']:6d} particles, {r['steps']:7d} steps, "
                  f"{r['wall_s']:8.2f} s wall, {r['ms_per_step']:.3f} ms/step, L2 error {r['l2_error']:.3e}",
                  flush=True)
    write_rows(out / "poiseuille_runtime_error.csv", rows,
               ["build", "across", "particles", "steps", "wall_s", "ms_per_step", "l2_error"])
    plt = pyplot()
    if plt is None:
        return 0
    fig, ax = plt.subplots(figsize=(6, 4.5))
    error_panel(ax, rows, dict.fromkeys(r["build"] for r in rows), "l2_error", lambda r: f"{r['across']}")
    ax.set_ylabel("relative L2 error of u (Poiseuille, series solution)")
    ax.set_title(f"Poiseuille flow to t = {a.t_end} s (labels: particles across)")
    save_figure(fig, out, "poiseuille_runtime_error")
    return 0


if __name__ == "__main__":
    sys.exit(main())
