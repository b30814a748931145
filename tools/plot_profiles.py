#!/usr/bin/env python3
"""Plot the granular surface profile of a column_collapse run at given times.

For each requested time the frame nearest in time is read (its time is given in the legend). The
surface is computed in x bins of width --dx: the surface height of a bin is the largest vertical
coordinate (y in 2-D, z in 3-D) of a mixture particle (type 0) with phi_s above --phi-threshold.
Empty bins between occupied ones are left as gaps. --scatter overlays phi_s of the granular
particles of the last requested time.

Examples:
    plot_profiles.py runs/loose --times 0 0.5 1 2 4 --out profiles.png
    plot_profiles.py runs/dense --times 0 5 10 33 --dx 0.002 --scatter --out profiles.png
    plot_profiles.py runs/loose --times 0 0.5 1 2 4 --from-csv --out profiles.png   # the run's profile_t*.csv

--from-csv reads the surface profiles the run itself wrote at measure.profile_times (profile_tT.csv, x and z
columns, at the exact times) instead of the frames: for runs whose frames were not kept.
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import collapse_io as cio  # noqa: E402
import gransph_io  # noqa: E402

DEFAULT_THRESHOLD = 0.3


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", metavar="RUN_DIR", help="output folder of a run")
    parser.add_argument("--times", nargs="+", type=float, required=True, metavar="T",
                        help="times [s]; the frame nearest to each is used")
    parser.add_argument("--out", required=True, help="output PNG file")
    parser.add_argument("--phi-threshold", type=float,
                        help="phi_s above which a particle is granular (default: the run's "
                             f"'phi_threshold' attribute in collapse.h5, else {DEFAULT_THRESHOLD})")
    parser.add_argument("--dx", type=float, default=0.004, help="bin width [m] (default: 0.004)")
    parser.add_argument("--time-tolerance", type=float, default=0.05, metavar="DT",
                        help="print a note when the frame used is more than DT from the time asked "
                             "for (default: 0.05 s)")
    parser.add_argument("--scatter", action="store_true",
                        help="overlay phi_s of the granular particles at the last time")
    parser.add_argument("--title", help="figure title (default: run label)")
    parser.add_argument("--dpi", type=int, default=150, help="resolution (default: 150)")
    parser.add_argument("--from-csv", action="store_true",
                        help="use the run's profile_tT.csv files (written at measure.profile_times) instead of frames")
    args = parser.parse_args(argv)
    if args.dx <= 0:
        parser.error("--dx must be positive")
    if args.from_csv:
        return plot_from_csv(args, parser)

    try:
        frames = cio.list_run_frames(args.run)
        try:
            attributes = cio.read_collapse(args.run)["attributes"]
        except cio.RunError:
            attributes = {}
        threshold = args.phi_threshold
        if threshold is None:
            threshold = cio.attr_number(attributes, "phi_threshold")
        if threshold is None:
            threshold = DEFAULT_THRESHOLD
        chosen = [cio.nearest_frame(frames, t) for t in args.times]
        for t, (frame_time, _) in zip(args.times, chosen):
            if abs(frame_time - t) > args.time_tolerance:
                print(f"note: t = {t:g} s: nearest frame is at t = {frame_time:g} s", file=sys.stderr)
        data = [gransph_io.read_frame(path) for _, path in chosen]
        profiles = [cio.frame_surface(f, threshold, args.dx) for f in data]
    except (cio.RunError, OSError, ValueError, KeyError) as e:
        parser.error(str(e))

    scatter = None
    if args.scatter:
        x, z, phi = cio.granular_points(data[-1], threshold)
        scatter = (x, z, phi, rf"$\phi_s$ at t = {data[-1]['time']:.3g} s")
    curves = [(f"t = {t:g} s (frame t = {frame['time']:.4g} s)", xc, h)
              for t, frame, (xc, h) in zip(args.times, data, profiles)]
    left = min([0.0] + [float(np.nanmin(xc)) - args.dx for xc, _ in profiles if xc.size])
    title = args.title or (f"{cio.run_label(args.run, attributes)}: surface "
                           rf"($\phi_s$ > {threshold:g}, dx = {args.dx:g} m)")
    return save_figure(args, curves, title, (left, None), scatter)


def save_figure(args, curves, title, xlim, scatter=None):
    """One figure of surface profiles: curves are (label, x, z); xlim (left, right or None); scatter (x, z, phi,
    colour-bar label) or None."""
    plt = cio.matplotlib_pyplot()
    fig, ax = plt.subplots(figsize=(8.0, 4.0))
    if scatter is not None:
        x, z, phi, label = scatter
        points = ax.scatter(x, z, c=phi, s=2, cmap="viridis", zorder=1)
        fig.colorbar(points, ax=ax, label=label)
    for label, x, z in curves:
        ax.plot(x, z, drawstyle="steps-mid", zorder=2, label=label)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("surface height [m]")
    ax.set_ylim(bottom=0.0)
    if xlim[1] is None:
        ax.set_xlim(left=xlim[0])
    else:
        ax.set_xlim(*xlim)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    plt.close(fig)
    print(f"wrote {args.out}")
    return 0


def plot_from_csv(args, parser):
    """The profiles the run wrote itself (profile_tT.csv: a comment line, then x,z)."""
    curves = []
    for t in args.times:
        path = os.path.join(args.run, f"profile_t{t:.3f}.csv")
        try:
            rows = [ln.split(",") for ln in open(path) if ln.strip() and not ln.startswith("#")][1:]
        except OSError as e:
            parser.error(f"{path}: {e.strerror} (the run writes profiles only at measure.profile_times)")
        curves.append((f"t = {t:g} s", np.array([float(r[0]) for r in rows]), np.array([float(r[1]) for r in rows])))
    reach = max([float(x[z > 0].max()) for _, x, z in curves if np.any(z > 0)] + [0.01])
    title = args.title or f"{os.path.basename(os.path.normpath(args.run))}: granular surface (run's profiles)"
    return save_figure(args, curves, title, (0.0, 1.25 * reach))


if __name__ == "__main__":
    sys.exit(main())
