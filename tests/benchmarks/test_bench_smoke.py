#!/usr/bin/env python3
"""Smoke test of gransph_bench: runs two tiny cases, checks the JSON and CSV records and a bad-input error."""
import csv
import json
import subprocess
import sys
import tempfile
from pathlib import Path


def main() -> int:
    exe = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        js, cs = Path(tmp) / "b.json", Path(tmp) / "b.csv"
        runs = [("dam_break", ["scene.dp=0.04"]),
                ("column_collapse", ["scene.dp=0.008", "scene.flume_length=0.2", "time.fixed_dt=1e-5"])]
        for case, sets in runs:
            argv = [exe, "--case", case, "--steps", "5", "--warmup", "2", "--repeats", "2",
                    "--json", str(js), "--csv", str(cs), "--label", "smoke"]
            for s in sets:
                argv += ["--set", s]
            r = subprocess.run(argv, capture_output=True, text=True, timeout=240)
            print(r.stdout, r.stderr)
            if r.returncode != 0:
                failures.append(f"{case}: exit {r.returncode}")
        records = json.loads(js.read_text())
        if len(records) != len(runs):
            failures.append(f"{len(records)} JSON records, expected {len(runs)}")
        for rec, (case, _) in zip(records, runs):
            if rec["case"] != case:
                failures.append(f"record case {rec['case']} != {case}")
            for key in ("particles", "mean_neighbours", "ms_per_step_median", "particle_steps_per_s",
                        "pair_interactions_per_s", "dt"):
                if not rec[key] > 0:
                    failures.append(f"{case}: {key} = {rec[key]} is not positive")
            if not rec["ms_per_step_min"] <= rec["ms_per_step_median"] <= rec["ms_per_step_max"]:
                failures.append(f"{case}: min/median/max out of order")
            reps, builds = rec["ms_per_step_repeats"], rec["rebuilds_per_step_repeats"]
            if len(reps) != 2 or len(builds) != 2:
                failures.append(f"{case}: per-repeat lists {reps}, {builds}: expected one entry per repeat")
            elif sorted(reps)[1] != rec["ms_per_step_median"] or min(reps) != rec["ms_per_step_min"]:
                failures.append(f"{case}: per-repeat times {reps} do not give the median and minimum")
            elif abs(sum(builds) / 2 - rec["rebuilds_per_step"]) > 1e-12:
                failures.append(f"{case}: per-repeat rebuilds {builds} do not average to {rec['rebuilds_per_step']}")
            names = {s["name"] for s in rec["stages"]}
            for stage in ("stage:rates", "stage:dt", "stage:watchdog"):
                if stage not in names:
                    failures.append(f"{case}: stage {stage} missing from the breakdown {sorted(names)}")
            if not 0 <= rec["rebuilds_per_step"] <= 1:
                failures.append(f"{case}: rebuilds_per_step = {rec['rebuilds_per_step']}")
        rows = list(csv.DictReader(cs.open()))
        if len(rows) != len(runs):
            failures.append(f"{len(rows)} CSV rows, expected {len(runs)}")
        # Bad input: an unknown parameter is an error naming it (exit 2), and nothing is appended.
        r = subprocess.run([exe, "--case", "dam_break", "--set", "scene.dpp=0.04", "--json", str(js)],
                           capture_output=True, text=True, timeout=60)
        if r.returncode != 2 or "scene.dpp" not in r.stderr:
            failures.append(f"unknown parameter: exit {r.returncode}, stderr {r.stderr!r}")
        if len(json.loads(js.read_text())) != len(runs):
            failures.append("a failed run appended a record")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
