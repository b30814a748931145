#!/usr/bin/env python3
"""Run time against error for the bed-load Poiseuille flow (issue 6, item 2): PMMA (or glass) started from the
analytic profile and run to t_end at several particle spacings with one or more builds (e.g. float and double),
with the scheme of the steady runs (both viscosities implicit, the collisional slope out of dt, nu_max 10). The
error is the relative L2 error of the fluid velocity in the fluid layer against Ouriemi's analytic solution, from
the driver's history, averaged over the last `--average` seconds (it fluctuates by ~±0.006 from profile to profile).
The runs of one spacing (one per build) run at the same time, one OpenMP thread each, so that they share the
machine alike. Writes bedload_<case>_runtime_error.csv and a figure (error against wall time).

  benchmarks/bedload_runtime_vs_error.py --build float=build --build double=build-double \\
      --dp 1e-3 7.5e-4 5e-4 --t-end 2 --out runtime_error   [--case pmma] [--average 0.5]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from runtime_error_plot import error_panel, find_builds, pyplot, save_figure, write_rows

SCHEME = ["--rheology.viscous_scheme", "implicit", "--fluid.viscous_scheme", "implicit",
          "--collisional.in_time_step", "false", "--rheology.nu_max", "10"]


def read_history(path: Path):
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    head = lines[0].split(",")
    return [dict(zip(head, map(float, ln.split(",")))) for ln in lines[1:]]


def start(exe: Path, case: str, dp: float, t_end: float, tmp: str):
    argv = [str(exe), "--scene.case", case, "--scene.dp", str(dp), "--scene.init", "analytic",
            "--time.end", str(t_end), "--measure.profile_interval", "0.1", "--output.frame_interval", "0",
            "--output.checkpoint_interval", "0", "--output.progress_interval", "1e9", "-o", tmp, *SCHEME]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return argv, subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def finish(argv, proc, tmp: str, average: float):
    out, err = proc.communicate()
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed ({proc.returncode}):\n{err}")
    done = re.search(r"done: t = (\S+) s, (\d+) steps in (\S+) s wall \((\S+) ms/step", out)
    parts = re.search(r"(\d+) particles", out)
    hist = read_history(Path(tmp) / "history.csv")
    if not (done and parts and hist):
        raise RuntimeError(f"unexpected output of {argv[0]}:\n{out}")
    t_last = hist[-1]["time"]
    tail = [h for h in hist if h["time"] >= t_last - average - 1e-9]
    errs = [h["err_fluid_u_f"] for h in tail]
    return {"particles": int(parts.group(1)), "steps": int(done.group(2)), "wall_s": float(done.group(3)),
            "ms_per_step": float(done.group(4)), "t_end": t_last, "err_fluid": sum(errs) / len(errs),
            "err_fluid_min": min(errs), "err_fluid_max": max(errs), "profiles_averaged": len(errs),
            "u_s_surface": sum(h["u_s_surface"] for h in tail) / len(tail),
            "solid_volume_rel": hist[-1]["solid_volume_rel"]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", action="append", required=True, metavar="LABEL=DIR",
                    help="a build folder holding problems/poiseuille_bedload/gransph_poiseuille_bedload, with a label")
    ap.add_argument("--dp", type=float, nargs="+", default=[1e-3, 7.5e-4, 5e-4], help="particle spacings [m]")
    ap.add_argument("--t-end", type=float, default=2.0, help="simulated time [s]")
    ap.add_argument("--case", default="pmma", choices=["pmma", "glass"])
    ap.add_argument("--average", type=float, default=0.5, help="average the error over the last ... s")
    ap.add_argument("--out", default="runtime_error", help="output folder (CSV, PNG)")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    builds = find_builds(a.build, "problems/poiseuille_bedload/gransph_poiseuille_bedload")
    if builds is None:
        return 2
    rows = []
    for dp in sorted(a.dp, reverse=True):  # coarse first; the builds of one spacing side by side
        tmps = [tempfile.TemporaryDirectory() for _ in builds]
        procs = [start(exe, a.case, dp, a.t_end, t.name) for (_, exe, _), t in zip(builds, tmps)]
        for (label, _, _), (argv, proc), t in zip(builds, procs, tmps):
            r = finish(argv, proc, t.name, a.average)
            t.cleanup()
            r.update(build=label, dp=dp)
            rows.append(r)
            print(f"{label:8s} dp {dp * 1e3:5.2f} mm: {r['particles']:7d} particles, {r['steps']:7d} steps, "
                  f"{r['wall_s']:8.1f} s wall ({r['ms_per_step']:.2f} ms/step), fluid-layer error "
                  f"{r['err_fluid']:.4f} ({r['err_fluid_min']:.4f}-{r['err_fluid_max']:.4f}), u_s at the bed "
                  f"surface {r['u_s_surface']:.2e} m/s", flush=True)
    fields = ["build", "dp", "particles", "steps", "wall_s", "ms_per_step", "t_end", "err_fluid", "err_fluid_min",
              "err_fluid_max", "profiles_averaged", "u_s_surface", "solid_volume_rel"]
    name = f"bedload_{a.case}_runtime_error"
    write_rows(out / f"{name}.csv", rows, fields,
               f"{a.case} from the analytic profile to {a.t_end} s, implicit viscosities, nu_max 10; error: fluid "
               f"layer, mean over the last {a.average} s; 1 thread per run, the builds of a spacing side by side")
    plt = pyplot()
    if plt is None:
        return 0
    fig, ax = plt.subplots(figsize=(6, 4.4))
    error_panel(ax, rows, [b[0] for b in builds], "err_fluid", lambda r: f"{r['dp'] * 1e3:g} mm")
    ax.set_ylabel("relative L2 error of u_f, fluid layer (vs Ouriemi)")
    ax.set_title(f"bed load ({a.case}) at t = {a.t_end} s: run time against error")
    save_figure(fig, out, name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
