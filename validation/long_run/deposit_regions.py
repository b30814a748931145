#!/usr/bin/env python3
"""Which part of a held deposit moves, and with what (issue 7, item 5). Reads a run's frames (frames_*.h5, all but
the first: a resumed run's first frame is its start state) and reports, per band of x along the flume, the mean grain
and fluid velocity of the grain-bearing particles (phi_s above a threshold), split into the confined body (p_s at or
above a threshold) and the unconfined surface layer (p_s below it), and the mean and rms velocity of the clear water
(phi_s < 0.05) within a given height above the band's highest grain-bearing particle. Also the solid centre of mass's
velocity (sum of solid_volume x / sum of solid_volume) and, per group, the particles' mean displacement per second,
from the first to the last frame read. Checkpoints (checkpoint.h5, fields under /fields) can be given instead of
frames, e.g. the tracked states of a hold at several times.

The particles and the bands are those of the first frame read (matched by id in the later ones), so a particle that
crosses a band's edge during the run stays in its band.

  validation/long_run/deposit_regions.py RUN_DIR|FILE.h5 ... [--phi 0.3] [--ps 20] [--bands 0,0.04,0.08,0.15]
                                         [--above 0.01] [--skip 1] [--csv OUT.csv]
"""
import argparse
import csv
import glob
import sys
from pathlib import Path

import h5py
import numpy as np

FIELDS = ("id", "type", "position", "velocity", "solid_velocity", "solid_fraction", "solid_pressure", "solid_volume")


def read_frame(path):
    """One frame's fields, sorted by particle id; vectors cut to the run's dimension."""
    with h5py.File(path, "r") as f:
        g = f["fields"] if "fields" in f else f  # a checkpoint keeps its fields in a group
        missing = [k for k in FIELDS if k not in g]
        if missing:
            raise ValueError(f"{path}: the frame has no {', '.join(missing)} (a two-phase frame is needed)")
        dim = int(f.attrs["dim"]) if "dim" in f.attrs else 2
        t = float(f.attrs["time"]) if "time" in f.attrs else float("nan")
        d = {k: g[k][()] for k in FIELDS}
    order = np.argsort(d["id"], kind="stable")
    d = {k: v[order] for k, v in d.items()}
    for k in ("position", "velocity", "solid_velocity"):
        d[k] = d[k][:, :dim].astype(np.float64)
    d["dim"], d["time"] = dim, t
    return d


def analyse(frames, phi=0.3, ps=20.0, bands=(0.0, 0.04, 0.08, 0.15), above=0.01):
    """Rows of {band, group, n, u_s, w_s, u_f, w_f, rms, dxdt, dzdt}: velocities in m/s averaged over the frames;
    dxdt, dzdt the group's mean displacement per second from the first frame to the last."""
    first, last = frames[0], frames[-1]
    span = last["time"] - first["time"]
    for fr in frames[1:]:
        if not np.array_equal(fr["id"], first["id"]):
            raise ValueError("the frames do not hold the same particles")
    up = first["dim"] - 1  # the vertical axis
    x, z = first["position"][:, 0], first["position"][:, up]
    fluid = first["type"] == 0
    grains = fluid & (first["solid_fraction"] > phi)
    rows = []
    for x0, x1 in zip(bands[:-1], bands[1:]):
        band = grains & (x >= x0) & (x < x1)
        name = f"{x0 * 100:g}-{x1 * 100:g} cm"
        for group, sel in (("body", first["solid_pressure"] >= ps), ("surface", first["solid_pressure"] < ps)):
            q = band & sel
            if not q.any():
                continue
            us = np.mean([fr["solid_velocity"][q].mean(0) for fr in frames], axis=0)
            uf = np.mean([fr["velocity"][q].mean(0) for fr in frames], axis=0)
            disp = (last["position"][q] - first["position"][q]).mean(0) / span
            rows.append(dict(band=name, group=group, n=int(q.sum()), u_s=us[0], w_s=us[up], u_f=uf[0], w_f=uf[up],
                             rms=float("nan"), dxdt=disp[0], dzdt=disp[up]))
        if band.any():
            top = z[band].max()
            water = fluid & (first["solid_fraction"] < 0.05) & (x >= x0) & (x < x1) & (z > top) & (z < top + above)
            if water.any():
                uf = np.mean([fr["velocity"][water].mean(0) for fr in frames], axis=0)
                rms = np.mean([np.sqrt((fr["velocity"][water] ** 2).sum(1).mean()) for fr in frames])
                disp = (last["position"][water] - first["position"][water]).mean(0) / span
                rows.append(dict(band=name, group="water above", n=int(water.sum()), u_s=float("nan"),
                                 w_s=float("nan"), u_f=uf[0], w_f=uf[up], rms=rms, dxdt=disp[0], dzdt=disp[up]))
    return rows


def centre_of_mass_velocity(a, b):
    """The solid centre of mass's velocity from frame a to frame b (m/s, per axis)."""
    def com(fr):
        v = fr["solid_volume"].astype(np.float64) * (fr["type"] == 0)
        return (v[:, None] * fr["position"]).sum(0) / v.sum()
    return (com(b) - com(a)) / (b["time"] - a["time"])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", help="a run folder (its frames_*.h5) or frame / checkpoint files, in time order")
    ap.add_argument("--phi", type=float, default=0.3, help="grain-bearing: phi_s above this")
    ap.add_argument("--ps", type=float, default=20.0, help="the body: p_s at or above this [Pa]")
    ap.add_argument("--bands", default="0,0.04,0.08,0.15", help="band edges along x [m], comma-separated")
    ap.add_argument("--above", type=float, default=0.01, help="the water's layer above the grains [m]")
    ap.add_argument("--skip", type=int, default=1,
                    help="a run folder's frames to skip first (a resumed run's start state)")
    ap.add_argument("--csv", help="write the rows here")
    a = ap.parse_args()
    paths = []
    for p in a.paths:
        if Path(p).is_dir():
            paths += sorted(glob.glob(str(Path(p) / "frames_*.h5")))[a.skip:]
        else:
            paths.append(p)
    if len(paths) < 2:
        print(f"deposit_regions: {' '.join(a.paths)}: fewer than two frames (folders' first {a.skip} skipped)",
              file=sys.stderr)
        return 1
    try:
        frames = [read_frame(p) for p in paths]
        bands = [float(s) for s in a.bands.split(",")]
        if len(bands) < 2 or any(b1 <= b0 for b0, b1 in zip(bands[:-1], bands[1:])):
            raise ValueError(f"--bands {a.bands}: needs two or more increasing edges")
        if not frames[-1]["time"] > frames[0]["time"]:
            raise ValueError("the last frame is not later than the first")
        rows = analyse(frames, a.phi, a.ps, bands, a.above)
    except (OSError, ValueError, KeyError) as e:
        print(f"deposit_regions: {e}", file=sys.stderr)
        return 1
    com = centre_of_mass_velocity(frames[0], frames[-1])
    print(f"{len(frames)} frames, t = {frames[0]['time']:.4f} to {frames[-1]['time']:.4f} s; solid centre of mass "
          f"moves ({com[0]:.3e}, {com[-1]:.3e}) m/s")
    cols = ("u_s", "w_s", "u_f", "w_f", "rms", "dxdt", "dzdt")
    print(f"{'band':>12} {'group':>12} {'n':>5} " + " ".join(f"{c:>9}" for c in cols) + "  [um/s]")
    for r in rows:
        print(f"{r['band']:>12} {r['group']:>12} {r['n']:5d} " + " ".join(f"{r[k] * 1e6:9.1f}" for k in cols))
    if a.csv:
        with open(a.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
