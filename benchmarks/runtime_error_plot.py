"""Shared by the run-time-against-error scripts (runtime_vs_error.py, collapse_runtime_vs_error.py): the CSV
writer and the log-log panel of error against wall time, one line per build."""
import csv
from pathlib import Path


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
