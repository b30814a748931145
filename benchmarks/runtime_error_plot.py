"""Shared by the run-time-against-error scripts (runtime_vs_error.py, collapse_runtime_vs_error.py,
bedload_runtime_vs_error.py): the --build specs, the CSV writer, the log-log panel of error against wall time (one
line per build) and the figure's saving."""
import csv
import sys
from pathlib import Path


def find_builds(specs, exe_rel: str, extras: bool = False):
    """--build specs LABEL=DIR (with extras: LABEL=DIR[::extra driver arguments]) -> [(label, exe, [extra args])],
    exe = DIR/exe_rel; None, with a message naming it, when an executable is missing."""
    builds = []
    for spec in specs:
        label, _, rest = spec.partition("=")
        d, _, extra = rest.partition("::") if extras else (rest, "", "")
        exe = Path(d) / exe_rel
        if not exe.exists():
            print(f"error: {exe} not found", file=sys.stderr)
            return None
        builds.append((label, exe, extra.split()))
    return builds


def save_figure(fig, out: Path, name: str):
    """Lays out and writes fig as out/name.png, and says where the CSV and the figure are."""
    fig.tight_layout()
    fig.savefig(out / f"{name}.png", dpi=120)
    print(f"wrote {out / (name + '.csv')} and .png")


def write_rows(path: Path, rows, fields, comment=None):
    """Writes rows (dicts) as CSV with the given columns, after an optional '# ...' comment line."""
    with open(path, "w", newline="") as f:
        if comment:
            f.write(f"# {comment}\n")
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)


def pyplot():
    """matplotlib.pyplot on the Agg backend, or None (with a message) where matplotlib is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not importable: CSV only")
        return None
    return plt


def error_panel(ax, rows, builds, key, point_label, floor=0.0):
    """One line per build label of error rows[key] (at least `floor`, for log axes) against wall time, each point
    annotated with point_label(row)."""
    for label in builds:
        rr = [r for r in rows if r["build"] == label]
        y = [max(r[key], floor) for r in rr]
        ax.loglog([r["wall_s"] for r in rr], y, "o-", label=label)
        for r, yy in zip(rr, y):
            ax.annotate(point_label(r), (r["wall_s"], yy), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_xlabel("wall time [s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
