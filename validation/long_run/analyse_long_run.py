#!/usr/bin/env python3
"""Long-run check (issue 7, item 5): reads a run's diagnostics and probe series and reports, over the whole run,
the relative drift of the fluid mass and of the solid volume, the largest fluid and solid speeds per time window
(spurious velocities must not grow), and the drift of the probed solid pressure and phi_s (the bed must not move).
Writes a CSV of the windows and, with matplotlib, a figure.

  validation/long_run/analyse_long_run.py RUN_DIR [--windows 10] [--out long_run] [--from T]

--from T analyses only the samples at t >= T (a hold resumed from a settled state: the drifts are then taken
against the first sample kept). A column-collapse run's front and wall height (collapse series) are added per window.
"""
import argparse
import csv
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import gransph_io  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--windows", type=int, default=10, help="number of equal time windows")
    ap.add_argument("--out", default=None, help="output prefix (default RUN_DIR/long_run)")
    ap.add_argument("--from", dest="t_from", type=float, default=None, help="analyse only samples at t >= T [s]")
    a = ap.parse_args()
    run = Path(a.run_dir)

    def series(name):
        if not ((run / f"{name}.csv").exists() or (run / f"{name}.h5").exists()):
            return None
        cols = gransph_io.read_series(run / name)["columns"]
        if a.t_from is not None:
            keep = cols["time"] >= a.t_from
            cols = {k: v[keep] for k, v in cols.items()}
        return cols

    d = series("diagnostics")
    if d is None or len(d["time"]) < 2:
        print(f"error: {run}: fewer than two diagnostics samples" + (f" at t >= {a.t_from}" if a.t_from else ""),
              file=sys.stderr)
        return 1
    p = series("probes")
    cc = series("collapse")
    t, steps = d["time"], d["step"]
    out = Path(a.out) if a.out else run / "long_run"
    m0, v0 = d["fluid_mass"][0], d["solid_volume"][0]
    print(f"{run}: steps {int(steps[0])} .. {int(steps[-1])} ({int(steps[-1] - steps[0])}), t = {t[0]:.4g} .. "
          f"{t[-1]:.4g} s, {len(t)} samples")
    print(f"  fluid mass drift   max |m/m0 - 1| = {np.max(np.abs(d['fluid_mass'] / m0 - 1)):.3e}")
    print(f"  solid volume drift max |V/V0 - 1| = {np.max(np.abs(d['solid_volume'] / v0 - 1)):.3e}")
    windows = max(1, min(a.windows, len(t) - 1))  # a short run: fewer windows, not an empty one
    edges = np.linspace(t[0], t[-1], windows + 1)
    rows = []
    probe_cols = [c for c in (p or {}) if c.startswith(("p_s_", "phi_s_"))]
    for k in range(windows):
        sel = (t >= edges[k]) & (t <= edges[k + 1])
        row = {"t_from": edges[k], "t_to": edges[k + 1],
               "max_speed_fluid": float(np.max(d["max_speed_fluid"][sel])),
               "max_speed_solid": float(np.max(d["max_speed_solid"][sel])),
               "kinetic_energy": float(np.max(d["kinetic_energy_fluid"][sel] + d["kinetic_energy_solid"][sel]))}
        if p is not None:
            ps = (p["time"] >= edges[k]) & (p["time"] <= edges[k + 1])
            for c in probe_cols:
                row[c] = float(np.mean(p[c][ps])) if np.any(ps) else float("nan")
        if cc is not None:
            cs = (cc["time"] >= edges[k]) & (cc["time"] <= edges[k + 1])
            for c in ("front", "height"):
                row[c] = float(np.mean(cc[c][cs])) if np.any(cs) else float("nan")
        rows.append(row)
    if cc is not None:
        probe_cols = probe_cols + ["front", "height"]
    print(f"  {'window [s]':>17s} {'max|u_f|':>10s} {'max|u_s|':>10s} {'KE max':>10s} " +
          " ".join(f"{c:>12s}" for c in probe_cols))
    for r in rows:
        print(f"  {r['t_from']:7.3f}-{r['t_to']:7.3f}  {r['max_speed_fluid']:10.3e} {r['max_speed_solid']:10.3e} "
              f"{r['kinetic_energy']:10.3e} " + " ".join(f"{r[c]:12.5g}" for c in probe_cols))
    for c in probe_cols:
        first, last = rows[0][c], rows[-1][c]
        print(f"  {c}: first window {first:.6g}, last window {last:.6g} (relative change {last / first - 1:+.2e})")
    with open(f"{out}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return 0
    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax[0].semilogy(t, np.maximum(d["max_speed_fluid"], 1e-12), label="max |u_f|")
    ax[0].semilogy(t, np.maximum(d["max_speed_solid"], 1e-12), label="max |u_s|")
    ax[0].set_ylabel("speed [m/s]")
    ax[0].legend()
    ax[0].grid(True, alpha=0.3)
    ax[1].plot(t, d["fluid_mass"] / m0 - 1, label="fluid mass / initial - 1")
    ax[1].plot(t, d["solid_volume"] / v0 - 1, label="solid volume / initial - 1")
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("relative drift")
    ax[1].legend()
    ax[1].grid(True, alpha=0.3)
    fig.suptitle(f"{run.name}: {int(steps[-1])} steps")
    fig.tight_layout()
    fig.savefig(f"{out}.png", dpi=110)
    print(f"wrote {out}.csv and {out}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
