#!/usr/bin/env python3
"""Several bed-load runs on one figure against the Ouriemi et al. (2009) solution, near the bed.

Each run is a gransph_poiseuille_bedload output folder (its analytic.csv and profile_NNNN.csv files). The profiles
whose time lies in [--from, --to] are averaged bin by bin (the bins are the same in every profile of a run), which
smooths the intermittent motion of an arrested or slipping layer. The figure has two panels in the paper's scaling
(z/H against u rho_f nu_f / ((rho_s - rho_f) g H^2)): the solid velocity and the fluid velocity, each run in its own
colour, the analytic solution in black. With --csv, the averaged profiles are written as one CSV (run, z, u_f, u_s,
phi_s). Printed for each run: the profiles used, the mean and range of u_s at the bed surface.

    python3 validation/ouriemi/plot_runs.py RUN1 RUN2 --labels "issue" "c3 = 0" --from 0.5 --to 1 \
        --zmin 0.4 --zmax 0.6 --out near_bed.png
"""
import argparse
import glob
import os
import sys
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ouriemi_metrics as om  # noqa: E402


def profile_time(path):
    """The '# time = ...' header value of a profile CSV (None when absent)."""
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            body = line[1:].strip()
            if body.startswith("time") and "=" in body:
                return float(body.split("=", 1)[1])
    return None


def averaged_profile(run, t_from, t_to):
    """Bin-by-bin mean of the run's profiles with t_from <= time <= t_to; also the list of times and the
    bed-surface u_s of each profile (u_ref of ouriemi_metrics.mobile_layer_from_us at the phi_s-based bed surface,
    as compare_profiles.py and the run's history define it)."""
    files = sorted(glob.glob(os.path.join(run, "profile_[0-9][0-9][0-9][0-9].csv")))
    chosen, times, surface = [], [], []
    for f in files:
        t = profile_time(f)
        if t is not None and t_from - 1e-3 <= t <= t_to + 1e-3:  # profile times are a step past their mark
            p = om.read_sph_profile(f)
            chosen.append(p)
            times.append(t)
            zp = om.bed_surface_from_phi(p["z"], p["phi_s"])
            surface.append(om.mobile_layer_from_us(p["z"], p["u_s"], zp)["u_ref"])
    if not chosen:
        raise SystemExit(f"{run}: no profile between t = {t_from} and {t_to} s")
    z = chosen[0]["z"]
    mean = {"z": z}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a bin with no grains in any profile: u_s stays nan
        for k in ("u_f", "u_s", "phi_s"):
            mean[k] = np.nanmean(np.vstack([p[k] for p in chosen]), axis=0)
    return mean, times, np.array(surface)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="gransph_poiseuille_bedload output folders")
    ap.add_argument("--labels", nargs="+", help="one label per run (default: the folder names)")
    ap.add_argument("--from", dest="t_from", type=float, default=0.0, help="first profile time averaged [s]")
    ap.add_argument("--to", dest="t_to", type=float, default=1e30, help="last profile time averaged [s]")
    ap.add_argument("--zmin", type=float, default=0.0, help="lower z/H of the plot")
    ap.add_argument("--zmax", type=float, default=1.0, help="upper z/H of the plot")
    ap.add_argument("--out", default="bedload_runs.png", help="PNG to write")
    ap.add_argument("--csv", help="also write the averaged profiles here")
    a = ap.parse_args(argv)
    labels = a.labels or [os.path.basename(os.path.normpath(r)) for r in a.runs]
    if len(labels) != len(a.runs):
        ap.error("--labels needs one label per run")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    meta, an = om.read_analytic_csv(os.path.join(a.runs[0], "analytic.csv"))
    H, U0 = float(meta["H"]), float(meta["U0"])
    fig, (ax_s, ax_f) = plt.subplots(1, 2, figsize=(10, 5), sharey=True)
    for ax in (ax_s, ax_f):
        ax.plot(an["u_f_bar"] if ax is ax_f else an["u_s_bar"], an["z_bar"], "k-", lw=2, label="Ouriemi et al. (2009)")
    rows = []
    for run, label in zip(a.runs, labels):
        m, times, us_surf = averaged_profile(run, a.t_from, a.t_to)
        zb = m["z"] / H
        line = ax_s.plot(m["u_s"] / U0, zb, "o-", ms=3, label=label)[0]
        ax_f.plot(m["u_f"] / U0, zb, "o-", ms=3, color=line.get_color(), label=label)
        print(f"{label}: {len(times)} profiles, t = {times[0]:.3g} .. {times[-1]:.3g} s; u_s at the bed surface "
              f"mean {np.nanmean(us_surf):.3g}, min {np.nanmin(us_surf):.3g}, max {np.nanmax(us_surf):.3g} m/s")
        for k in range(m["z"].size):
            rows.append((label, m["z"][k], m["u_f"][k], m["u_s"][k], m["phi_s"][k]))
    for ax, name in ((ax_s, "solid"), (ax_f, "fluid")):
        ax.set_ylim(a.zmin, a.zmax)
        ax.set_xlabel(r"$u\,\rho_f\nu_f/((\rho_s-\rho_f)gH^2)$, " + name)
        ax.grid(alpha=0.3)
    ax_s.set_ylabel("z / H")
    ax_s.legend(fontsize=8)
    fig.suptitle(f"bed-load profiles averaged over t = {a.t_from:g} .. {min(a.t_to, 1e9):g} s")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("run,z,u_f,u_s,phi_s\n")
            for r in rows:
                f.write(f"{r[0]},{r[1]:.6g},{r[2]:.6g},{r[3]:.6g},{r[4]:.6g}\n")
        print(f"wrote {a.csv}")


if __name__ == "__main__":
    main()
