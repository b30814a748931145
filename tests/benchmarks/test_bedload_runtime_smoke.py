#!/usr/bin/env python3
"""Smoke run of benchmarks/bedload_runtime_vs_error.py (issue 6, item 2): two tiny spacings, a few hundredths of a
second, one build; checks that the CSV has a row per spacing with a finite fluid-layer error below 1 and the
wall time and steps filled in. No timing assertion.
  test_bedload_runtime_smoke.py <build folder holding problems/poiseuille_bedload/gransph_poiseuille_bedload>"""
import csv
import math
import subprocess
import sys
import tempfile
from pathlib import Path

script = Path(__file__).resolve().parents[2] / "benchmarks" / "bedload_runtime_vs_error.py"
build = sys.argv[1]
with tempfile.TemporaryDirectory() as out:
    r = subprocess.run([sys.executable, str(script), "--build", f"float={build}", "--dp", "3e-3", "2.5e-3",
                        "--t-end", "0.03", "--average", "0.02", "--out", out], capture_output=True, text=True)
    print(r.stdout, r.stderr)
    assert r.returncode == 0, f"exit {r.returncode}"
    path = Path(out) / "bedload_pmma_runtime_error.csv"
    rows = list(csv.DictReader(ln for ln in path.read_text().splitlines() if not ln.startswith("#")))
    assert [float(x["dp"]) for x in rows] == [3e-3, 2.5e-3], rows
    for x in rows:
        e = float(x["err_fluid"])
        assert math.isfinite(e) and 0 <= e < 1, x
        assert int(x["steps"]) > 0 and float(x["wall_s"]) > 0, x
        assert abs(float(x["t_end"]) - 0.03) < 1e-3, x
# A missing build is a clear error, exit 2.
r = subprocess.run([sys.executable, str(script), "--build", "x=/nonexistent"], capture_output=True, text=True)
assert r.returncode == 2 and "not found" in r.stderr, (r.returncode, r.stderr)
print("bedload runtime-vs-error smoke: ok")
