#!/usr/bin/env python3
"""Where a settling run still moves (issue 7, item 5): reads every frame of a run (frames_*.h5) and writes, per
frame, the largest fluid speed and where it is, the rms fluid speed, and the median and largest grain speed of the
grain-bearing particles (phi_s above a threshold), with their displacement since the previous frame (matched by id).
Also the directions: the mean fluid and grain velocity (x and vertical components) of the grain-bearing particles,
and their mean displacement per second since the previous frame; the particles move with the fluid velocity, so a
bed whose grains rest (u_s ~ 0) while u_f and the displacement point one way is carried by its pore water.

  validation/long_run/frame_speeds.py RUN_DIR [--phi 0.3] [--csv OUT.csv]
"""
import argparse
import csv
import glob
import sys
from pathlib import Path

import h5py
import numpy as np


def read_frame(path):
    with h5py.File(path, "r") as f:
        t = float(f.attrs["time"]) if "time" in f.attrs else float("nan")
        dim = int(f.attrs["dim"]) if "dim" in f.attrs else 2
        cols = {k: f[k][()] for k in ("id", "type", "position", "velocity", "solid_velocity", "solid_fraction")
                if k in f}
    return t, dim, cols


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--phi", type=float, default=0.3, help="phi_s above which a particle counts as grain-bearing")
    ap.add_argument("--csv", default=None, help="output CSV (default RUN_DIR/frame_speeds.csv)")
    a = ap.parse_args()
    frames = sorted(glob.glob(str(Path(a.run_dir) / "frames_*.h5")))
    if not frames:
        print(f"error: no frames_*.h5 in {a.run_dir}", file=sys.stderr)
        return 1
    out = Path(a.csv) if a.csv else Path(a.run_dir) / "frame_speeds.csv"
    rows, prev, prev_t = [], None, float("nan")
    for fn in frames:
        t, dim, c = read_frame(fn)
        fluid = c["type"] == 0
        if "solid_fraction" not in c:  # a single-phase run: no grains
            c["solid_fraction"] = np.zeros(len(c["type"]))
            c["solid_velocity"] = np.zeros_like(c["velocity"])
        # 2D frames store (x, z, 0): the vertical is the second column there, the third in 3D
        vertical = 1 if dim == 2 else 2
        uf = np.linalg.norm(c["velocity"][fluid], axis=1)
        k = int(np.argmax(uf))
        xk = c["position"][fluid][k]
        grains = fluid & (c["solid_fraction"] > a.phi)
        us = np.linalg.norm(c["solid_velocity"][grains], axis=1) if grains.any() else np.zeros(1)
        disp = float("nan")
        mean_disp = [float("nan"), float("nan")]
        if prev is not None and grains.any():
            pos_prev = dict(zip(prev["id"][prev["type"] == 0], prev["position"][prev["type"] == 0]))
            ids, pos_grains = c["id"][grains], c["position"][grains]
            dv = [pos_grains[i] - pos_prev[j] for i, j in enumerate(ids) if j in pos_prev]
            disp = float(np.median([np.linalg.norm(d) for d in dv])) if dv else float("nan")
            if dv and t > prev_t:
                m = np.mean(dv, axis=0) / (t - prev_t)
                mean_disp = [float(m[0]), float(m[vertical])]
        ufg = c["velocity"][grains] if grains.any() else np.zeros((1, 3))
        usg = c["solid_velocity"][grains] if grains.any() else np.zeros((1, 3))
        rows.append({"frame": Path(fn).stem, "time": t, "max_uf": float(uf[k]), "max_uf_x": float(xk[0]),
                     "max_uf_z": float(xk[vertical]),
                     "rms_uf": float(np.sqrt(np.mean(uf ** 2))), "grain_particles": int(grains.sum()),
                     "median_us": float(np.median(us)), "max_us": float(np.max(us)),
                     "median_grain_displacement": disp,
                     "grains_mean_uf_x": float(ufg[:, 0].mean()), "grains_mean_uf_z": float(ufg[:, vertical].mean()),
                     "grains_mean_us_x": float(usg[:, 0].mean()), "grains_mean_us_z": float(usg[:, vertical].mean()),
                     "grains_mean_drift_x": mean_disp[0], "grains_mean_drift_z": mean_disp[1]})
        prev, prev_t = c, t
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(f"{r['frame']}  t={r['time']:.3f}  max|u_f|={r['max_uf']:.3e} at ({r['max_uf_x']:.4f}, "
              f"{r['max_uf_z']:.4f})  rms={r['rms_uf']:.2e}  grains: median {r['median_us']:.2e} max "
              f"{r['max_us']:.2e} m/s, moved {r['median_grain_displacement']:.2e} m; means u_f "
              f"({r['grains_mean_uf_x']:+.2e}, {r['grains_mean_uf_z']:+.2e}) u_s ({r['grains_mean_us_x']:+.2e}, "
              f"{r['grains_mean_us_z']:+.2e}) drift ({r['grains_mean_drift_x']:+.2e}, {r['grains_mean_drift_z']:+.2e}) m/s")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
