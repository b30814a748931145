#!/usr/bin/env python3
"""Command-line tests of the GranSPH problem binaries (issue 7: bad input gets a clear error, a non-zero exit
status, and nothing is written half).

Each case runs the real binaries in a fresh temporary working directory and checks the exit status, the message
and the files left behind. Standard library only; h5py is used where a check must read HDF5 (tools/requirements.txt
installs it): without it, the sub-checks that need it are skipped and say so, and a case that is nothing but such
a check exits with status 77 (CTest: SKIP_RETURN_CODE).

    test_cli.py --bin-dir BUILD/problems CASE [CASE...]     # run cases (see --list)
    test_cli.py --bin-dir BUILD/problems --list
    test_cli.py --bin-dir BUILD/problems --keep CASE        # keep the temporary folders for inspection
"""
from __future__ import annotations

import argparse
import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

try:  # optional: only some sub-checks need it
    import h5py  # type: ignore
    import numpy as np  # type: ignore  (h5py depends on numpy)
except Exception:  # pragma: no cover - depends on the machine
    h5py = None
    np = None

SKIP_RC = 77
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
PROBLEMS = ("dam_break", "hydrostatic", "poiseuille")
BIN_DIR: Path = Path(".")
KEEP = False
RUN_TIMEOUT = 100  # seconds, for any single invocation (CTest kills the whole case at 120 s)


# ---- helpers --------------------------------------------------------------------------------------------------------

def binary(problem: str) -> Path:
    """The problem binary (single- or multi-config generator layouts)."""
    name = "gransph_" + problem
    candidates = [BIN_DIR / problem / name]
    candidates += [BIN_DIR / problem / cfg / name for cfg in ("Release", "RelWithDebInfo", "Debug", "MinSizeRel")]
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return c
    raise FileNotFoundError(f"problem binary {name} not found under {BIN_DIR / problem} (build the project first)")


class Result:
    def __init__(self, args, rc, out, err, wall):
        self.args, self.rc, self.out, self.err, self.wall = args, rc, out, err, wall

    def __str__(self):
        return (f"$ {' '.join(map(str, self.args))}\n  exit {self.rc} after {self.wall:.2f} s\n"
                f"  stdout: {self.out.strip()[-1500:]!r}\n  stderr: {self.err.strip()[-1500:]!r}")


def h5_signature_ok(path: Path) -> bool:
    """True if the file starts with the HDF5 superblock signature (a complete, renamed file, not a stub)."""
    with open(path, "rb") as f:
        return f.read(8) == HDF5_SIGNATURE


def tree(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) + ("/" if p.is_dir() else "") for p in root.rglob("*"))


def digest(root: Path) -> dict[str, str]:
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.rglob("*")) if p.is_file()}


def h5_attr(path: Path, name: str):
    with h5py.File(path, "r") as f:
        v = f.attrs[name]
        return v.decode() if isinstance(v, bytes) else v.item() if hasattr(v, "item") else v


def frame_files(d: Path) -> list[Path]:
    return sorted(d.glob("frames_*.h5"))


def help_range(problem: str, param: str) -> str:
    """The 'range: ...' text --help prints for a parameter (so the test follows the declared range)."""
    out = subprocess.run([str(binary(problem)), "--help"], capture_output=True, text=True, timeout=30).stdout
    for line in out.splitlines():
        if line.strip().startswith("--" + param + " "):
            m = re.search(r"range: (\[[^\]\)]*[\]\)])", line)
            if m:
                return m.group(1)
    raise AssertionError(f"--help of {problem} gives no range for {param}")


class CliCase(unittest.TestCase):
    """One test method per case; main() runs the named ones."""

    maxDiff = None

    def setUp(self):
        self.cwd = Path(tempfile.mkdtemp(prefix="gransph-cli-"))
        self.log: list[str] = []

    def tearDown(self):
        if KEEP:
            print(f"[kept {self.cwd}]")
        else:
            shutil.rmtree(self.cwd, ignore_errors=True)

    # -- running the binaries --
    def run_bin(self, problem: str, *args, timeout=RUN_TIMEOUT, cwd=None) -> Result:
        argv = [str(binary(problem))] + [str(a) for a in args]
        t0 = time.monotonic()
        p = subprocess.run(argv, cwd=cwd or self.cwd, capture_output=True, text=True, timeout=timeout)
        r = Result([f"gransph_{problem}"] + list(map(str, args)), p.returncode, p.stdout, p.stderr,
                   time.monotonic() - t0)
        self.log.append(str(r))
        print(r)
        return r

    def note(self, text: str):
        print("  note: " + text)

    def check(self, cond, msg, r: Result | None = None):
        if not cond:
            self.fail(msg + ("\n" + str(r) if r is not None else ""))

    def check_rc(self, r: Result, expected):
        ok = r.rc in expected if isinstance(expected, (set, tuple, list)) else r.rc == expected
        self.check(ok, f"exit status {r.rc}, expected {expected}", r)

    def check_bad_input(self, r: Result, *needles: str, rc=2):
        """Exit status, every needle in stderr, one 'error:' line, and nothing written in the working folder."""
        self.check_rc(r, rc)
        self.check("error" in r.err.lower(), "no 'error' in stderr", r)
        for n in needles:
            self.check(n in r.err, f"stderr does not contain {n!r}", r)
        self.check(r.out.strip() == "", "bad input printed something on stdout (a run started?)", r)
        left = tree(self.cwd)
        self.check(not left, f"bad input left files behind in the working folder: {left}", r)

    def check_no_tmp(self, d: Path):
        tmp = [p.name for p in d.rglob("*.tmp")]
        self.check(not tmp, f"temporary files left in {d}: {tmp}")

    def check_xmf(self, d: Path):
        """frames.xmf parses, references only existing files (and datasets), lists every frame file once."""
        xmf = d / "frames.xmf"
        self.check(xmf.is_file(), f"{xmf} missing")
        root = ET.parse(xmf).getroot()  # raises on malformed XML
        self.check(root.tag == "Xdmf", f"root element is {root.tag}, not Xdmf")
        refs: dict[str, set[str]] = {}
        for item in root.iter("DataItem"):
            if item.get("Format") != "HDF":
                continue
            text = (item.text or "").strip()
            self.check(":" in text, f"HDF DataItem without file:dataset: {text!r}")
            fname, dset = text.split(":", 1)
            self.check(not os.path.isabs(fname), f"{xmf} references an absolute path {fname}")
            self.check((d / fname).is_file(), f"{xmf} references {fname}, which does not exist")
            refs.setdefault(fname, set()).add(dset.lstrip("/"))
        frames = [p.name for p in frame_files(d)]
        self.check(set(refs) == set(frames),
                   f"{xmf} references {sorted(refs)} but the folder holds the frames {frames}")
        times = [float(t.get("Value")) for t in root.iter("Time")]
        self.check(len(times) == len(frames), f"{len(times)} <Time> entries for {len(frames)} frame files")
        self.check(all(a <= b for a, b in zip(times, times[1:])), f"frame times not increasing: {times}")
        for f in frames:
            self.check(h5_signature_ok(d / f), f"{f} is not a complete HDF5 file")
        if h5py is not None:
            grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
            for g in grids:
                topo = g.find("Topology")
                fname = g.find("Geometry/DataItem").text.strip().split(":", 1)[0]
                with h5py.File(d / fname, "r") as h:
                    for dset in refs[fname]:
                        self.check(dset in h, f"{fname} has no dataset /{dset} referenced by {xmf.name}")
                    n = int(topo.get("NumberOfElements"))
                    self.check(h["position"].shape[0] == n, f"{fname}: {h['position'].shape[0]} positions, xmf says {n}")
                    t = float(g.find("Time").get("Value"))
                    self.check(abs(float(h.attrs["time"]) - t) <= 1e-12 * max(1.0, abs(t)),
                               f"{fname}: time {float(h.attrs['time'])} but xmf says {t}")
        else:
            self.note("h5py not importable: the frames' datasets and times were not checked against frames.xmf")
        return times

    def check_frame_complete(self, f: Path):
        self.check(h5_signature_ok(f), f"{f} is not a complete HDF5 file")
        if h5py is None:
            return
        with h5py.File(f, "r") as h:
            names = [n.decode() if isinstance(n, bytes) else str(n) for n in h.attrs["fields"]]
            n = int(h.attrs["particles"])
            for name in names:
                self.check(name in h and h[name].shape[0] == n, f"{f}: field {name} missing or not {n} long")

    def check_checkpoint_complete(self, f: Path, problem: str):
        self.check(f.is_file() and h5_signature_ok(f), f"{f} missing or not a complete HDF5 file")
        if h5py is None:
            return
        with h5py.File(f, "r") as h:
            self.check(h.attrs["format"] in (b"gransph-checkpoint", "gransph-checkpoint"), f"{f}: not a checkpoint")
            p = h.attrs["problem"]
            self.check((p.decode() if isinstance(p, bytes) else p) == problem, f"{f}: problem {p!r}")
            n = int(h.attrs["particles"])
            for name in h.attrs["field_names"]:
                if str(name if isinstance(name, str) else name.decode()).startswith(("series_", "solver_")):
                    continue  # output history kept for --resume (rows x columns), the solver's scalars
                name = name.decode() if isinstance(name, bytes) else str(name)
                self.check(name in h["fields"] and h["fields"][name].shape[0] == n,
                           f"{f}: field {name} missing or not {n} long")

    # ---- cases: bad input ------------------------------------------------------------------------------------------

    def test_unknown_option(self):
        r = self.run_bin("dam_break", "--fluid.rh0", "1000")
        self.check_bad_input(r, "fluid.rh0", "fluid.rho0")
        self.check(re.search(r"did you mean '?-*fluid\.rho0", r.err) is not None, "no 'did you mean fluid.rho0'", r)
        r = self.run_bin("hydrostatic", "--scene.particles_dep=10")
        self.check_bad_input(r, "scene.particles_dep", "scene.particles_deep")

    def test_unknown_config_key(self):
        cfg = Path(tempfile.mkdtemp(prefix="gransph-cli-cfg-"))  # outside the working folder, which must stay empty
        try:
            f = cfg / "bad.toml"
            f.write_text("# a config with a typo\n[fluid]\nrho0 = 1000\nnuu = 1e-6\n")
            r = self.run_bin("dam_break", "--config", f)
            self.check_bad_input(r, "fluid.nuu", "bad.toml", "fluid.nu'")
            self.check(re.search(r"line 4\b", r.err) is not None, "the message does not give line 4", r)
            self.check(re.search(r"did you mean '?fluid\.nu'", r.err) is not None, "no 'did you mean fluid.nu'", r)
            f2 = cfg / "bad.ini"
            f2.write_text("[time]\nend = 0.1\n\n[sph]\nh_fator = 1.5\n")
            r = self.run_bin("dam_break", "--config", f2)
            self.check_bad_input(r, "sph.h_fator", "bad.ini", "sph.h_factor")
            self.check(re.search(r"line 5\b", r.err) is not None, "the message does not give line 5", r)
        finally:
            shutil.rmtree(cfg, ignore_errors=True)

    def test_out_of_range(self):
        rng = help_range("dam_break", "fluid.nu")
        r = self.run_bin("dam_break", "--fluid.nu", "-1")
        self.check_bad_input(r, "fluid.nu", "'-1'", rng, "range")
        rng = help_range("dam_break", "sph.h_factor")
        r = self.run_bin("dam_break", "--sph.h_factor", "100")
        self.check_bad_input(r, "sph.h_factor", "100", rng, "range")
        rng = help_range("hydrostatic", "scene.dim")
        r = self.run_bin("hydrostatic", "--scene.dim=4")
        self.check_bad_input(r, "scene.dim", "4", rng)

    def test_unparsable_value(self):
        r = self.run_bin("dam_break", "--time.end", "abc")
        self.check_bad_input(r, "time.end", "abc")
        r = self.run_bin("dam_break", "--time.max_steps", "1.5")
        self.check_bad_input(r, "time.max_steps", "1.5")
        r = self.run_bin("dam_break", "--sph.kernel", "gauss")
        self.check_bad_input(r, "sph.kernel", "gauss", "wendland")
        r = self.run_bin("dam_break", "--time.end")  # missing value
        self.check_bad_input(r, "time.end")

    def test_dp_larger_than_domain(self):
        out = self.cwd / "dp5"
        r = self.run_bin("dam_break", "--scene.dp", "5", "-o", out)
        self.check(r.rc not in (0,) and r.rc > 0, "a spacing larger than the domain did not fail (or crashed)", r)
        self.check("scene.dp" in r.err and "error" in r.err, "the message does not name scene.dp", r)
        self.check(len(r.err.strip().splitlines()) <= 5, "the message is not short", r)
        left = tree(out) if out.exists() else []
        self.check(not any(n.startswith("frames") for n in left), f"frames written: {left}", r)
        self.check(not any(n.endswith(".tmp") or n.endswith(".h5") for n in left), f"files written: {left}", r)
        if out.exists():
            self.note(f"the output folder was created (contents: {left})")

    def test_resume_3d(self):
        # a 3D run resumed without repeating --scene.dim 3 continues in 3D (the dimension is the checkpoint's)
        out = self.cwd / "bed3d"
        args = ("--scene.dim", "3", "--scene.dp", "0.004", "--scene.columns", "10", "--scene.bed_height", "0.012",
                "--scene.water_depth", "0.02")
        r = self.run_bin("static_bed", *args, "--time.max_steps", "5", "--time.end", "1", "-o", out)
        self.check_rc(r, 0)
        self.check("(3D)" in r.out, "the first run was not 3D", r)
        r = self.run_bin("static_bed", "--time.max_steps", "8", "--time.end", "1", "-o", out, "--resume")
        self.check_rc(r, 0)
        self.check("(3D)" in r.out and "resumed from" in r.out, "the resumed run is not a 3D resume", r)
        m = re.search(r"done: t = \S+ s, (\d+) steps", r.out)  # the run's total: 5 + time.max_steps of this call
        self.check(m is not None and int(m.group(1)) == 13, "the resumed run did not go on from step 5 to 13", r)

    def test_slab_errors(self):
        # the 3D slab's width: set without scene.dim 3, and too narrow for its periodic axis
        r = self.run_bin("column_collapse", "--scene.slab_columns", "12")
        self.check_bad_input(r, "scene.slab_columns", "scene.dim")
        r = self.run_bin("column_collapse", "--scene.dim", "3", "--scene.slab_columns", "5")
        self.check_bad_input(r, "scene.slab_columns = 5", ">= 10")

    def test_water_tank(self):
        # scene.configuration water: the flume's water with no column; a column's parameters are refused with it
        r = self.run_bin("column_collapse", "--scene.configuration", "water", "--scene.column_height", "0.03")
        self.check_bad_input(r, "scene.configuration water", "scene.column_height")
        out = self.cwd / "water"
        r = self.run_bin("column_collapse", "--scene.configuration", "water", "--scene.dp", "0.01",
                         "--time.max_steps", "10", "--output.frame_interval", "0", "-o", str(out))
        self.check_rc(r, 0)
        self.check("water, no column" in r.out, "the water tank's run does not say it has no column", r)
        if h5py is not None:
            with h5py.File(out / "checkpoint.h5", "r") as h:
                self.check(int(h.attrs["particles"]) > 0, "the water tank has no particles", r)
                self.check(float(abs(h["fields"]["solid_volume"][()]).max()) == 0.0, "the water tank holds grains", r)

    def test_unwritable_output(self):
        blocker = self.cwd / "blocker"
        blocker.write_text("a regular file\n")
        target = Path("blocker") / "run"
        r = self.run_bin("dam_break", "--scene.dp", "0.1", "--time.end", "0.01", "-o", target)
        self.check_rc(r, (2, 4))
        self.check(str(target) in r.err, f"the message does not name the folder {target}", r)
        self.check(blocker.read_text() == "a regular file\n", "the blocking file was modified")
        self.check(tree(self.cwd) == ["blocker"], f"files left: {tree(self.cwd)}")

    def test_resume_missing_checkpoint(self):
        out = self.cwd / "fresh"
        r = self.run_bin("dam_break", "-o", out, "--resume")
        self.check_rc(r, (2, 4))
        self.check(str(out / "checkpoint.h5") in r.err, "the message does not name the checkpoint path", r)
        left = tree(out) if out.exists() else []
        self.check(not left, f"files written: {left}", r)
        missing = self.cwd / "nowhere" / "ck.h5"
        r = self.run_bin("dam_break", "-o", out, "--resume", missing)
        self.check_rc(r, (2, 4))
        self.check(str(missing) in r.err, "the message does not name the checkpoint path", r)

    def test_resume_other_problem(self):
        hy = self.cwd / "hy"
        r = self.run_bin("hydrostatic", "-o", hy, "--scene.particles_deep", "8", "--time.end", "0.01")
        self.check_rc(r, 0)
        self.check_checkpoint_complete(hy / "checkpoint.h5", "hydrostatic")
        before = digest(hy)
        db = self.cwd / "db"
        r = self.run_bin("dam_break", "-o", db, "--resume", hy / "checkpoint.h5")
        self.check_rc(r, (2, 4))
        self.check(str(hy / "checkpoint.h5") in r.err, "the message does not name the checkpoint", r)
        self.check("problem" in r.err and "hydrostatic" in r.err and "dam_break" in r.err,
                   "the message does not say that the field 'problem' differs (hydrostatic vs dam_break)", r)
        left = tree(db) if db.exists() else []
        self.check(not left, f"files written in {db}: {left}", r)
        # Resuming into the other problem's own folder must not touch its files either.
        r = self.run_bin("dam_break", "-o", hy, "--resume")
        self.check_rc(r, (2, 4))
        self.check("hydrostatic" in r.err and "dam_break" in r.err, "the message does not say which field differs", r)
        self.check(digest(hy) == before, "a refused resume modified the other problem's output folder")

    def test_resume_changing(self):
        hy = self.cwd / "hy"
        r = self.run_bin("hydrostatic", "-o", hy, "--scene.particles_deep", "8", "--time.end", "0.01")
        self.check_rc(r, 0)
        # A physical parameter set to another value than the checkpoint's is refused, naming it ...
        r = self.run_bin("hydrostatic", "-o", hy, "--resume", "--time.end", "0.02", "--fluid.nu", "2e-6")
        self.check_rc(r, (2, 4))
        self.check("fluid.nu" in r.err, "the refusal does not name fluid.nu", r)
        # ... unless --resume-changing names it: the run goes on with the new value and says so.
        r = self.run_bin("hydrostatic", "-o", hy, "--resume", "--resume-changing", "fluid.nu", "--time.end", "0.02",
                         "--fluid.nu", "2e-6")
        self.check_rc(r, 0)
        self.check("resume: fluid.nu = 2e-06" in r.out or "resume: fluid.nu = 2e-6" in r.out,
                   "the changed parameter is not reported", r)
        # --resume-changing without --resume, or with an unknown name, is an input error.
        r = self.run_bin("hydrostatic", "-o", self.cwd / "x", "--resume-changing", "fluid.nu")
        self.check_rc(r, (2, 4))
        self.check("--resume" in r.err, "the message does not say that --resume is needed", r)
        r = self.run_bin("hydrostatic", "-o", hy, "--resume", "--resume-changing", "fluid.nuu")
        self.check_rc(r, (2, 4))
        self.check("fluid.nuu" in r.err, "the message does not name the unknown parameter", r)

    # ---- cases: information ----------------------------------------------------------------------------------------

    def test_help(self):
        for prob in PROBLEMS:
            r = self.run_bin(prob, "--help")
            self.check_rc(r, 0)
            self.check(f"gransph_{prob}" in r.out, "--help does not name the program", r)
            for p in ("time.end", "time.max_steps", "time.fixed_dt", "time.cfl", "sph.h_factor", "sph.kernel",
                      "wall.model", "fluid.rho0", "fluid.nu", "output.frame_interval", "--resume", "--config",
                      "--output"):
                self.check(p in r.out, f"--help does not list {p}", r)
            self.check("[kg/m^3]" in r.out and "[m^2/s]" in r.out and "[s]" in r.out, "--help lists no units", r)
            self.check(re.search(r"--time\.cfl REAL .*default: 0\.25", r.out) is not None,
                       "--help does not show the default of time.cfl", r)
            self.check(re.search(r"--fluid\.rho0 REAL .*\[kg/m\^3\] \(default: 1000", r.out) is not None,
                       "--help does not show fluid.rho0 with its unit and default", r)
            params = [ln for ln in r.out.splitlines() if ln.strip().startswith("--") and "." in ln.split()[0]]
            nodefault = [ln.split()[0] for ln in params if "default:" not in ln]
            self.check(not nodefault, f"--help lines without a default: {nodefault}", r)
            self.check(r.err.strip() == "", "--help wrote to stderr", r)
        self.check(not tree(self.cwd), "--help wrote files")

    def test_version(self):
        for prob in PROBLEMS:
            r = self.run_bin(prob, "--version")
            self.check_rc(r, 0)
            self.check(re.search(r"backend:\s+(cpu|cuda)\b", r.out) is not None, "--version names no backend", r)
            self.check(re.search(r"real type:\s+(float|double)\b", r.out) is not None, "--version names no real type",
                       r)
            self.check(re.search(r"HDF5:\s+\d+\.\d+", r.out) is not None, "--version names no HDF5 version", r)
            self.check(re.search(r"GranSPH \d+\.\d+", r.out) is not None, "--version gives no GranSPH version", r)
        self.check(not tree(self.cwd), "--version wrote files")

    # ---- cases: runs -----------------------------------------------------------------------------------------------

    def test_normal_run(self):
        out = self.cwd / "run"
        r = self.run_bin("dam_break", "--scene.dp", "0.05", "--time.end", "0.05", "-o", out)
        self.check_rc(r, 0)
        self.check(r.err.strip() == "", "a normal run wrote to stderr", r)
        for name in ("frames.xmf", "checkpoint.h5", "probes.h5", "diagnostics.h5", "run-config.toml"):
            self.check((out / name).is_file(), f"{name} missing", r)
        for name in ("checkpoint.h5", "probes.h5", "diagnostics.h5"):
            self.check(h5_signature_ok(out / name), f"{name} is not a complete HDF5 file")
        self.check(len(frame_files(out)) >= 2, f"fewer than 2 frames: {tree(out)}")
        self.check_no_tmp(out)
        self.check_xmf(out)
        for f in frame_files(out):
            self.check_frame_complete(f)
        self.check_checkpoint_complete(out / "checkpoint.h5", "dam_break")
        # run-config.toml is a valid config for the same program, and holds the command-line values.
        cfg = (out / "run-config.toml").read_text()
        self.check(re.search(r"(?m)^\s*dp\s*=\s*0\.05\b", cfg) is not None, "run-config.toml does not hold dp = 0.05")
        r = self.run_bin("dam_break", "--config", out / "run-config.toml", "--print-config")
        self.check_rc(r, 0)
        if h5py is not None:
            last = frame_files(out)[-1]
            t = float(h5_attr(last, "time"))
            self.check(0.05 <= t < 0.05 + 1e-3, f"the last frame is at t = {t}, not at the end time 0.05")
            self.check(h5_attr(last, "step") == h5_attr(out / "checkpoint.h5", "step"),
                       "the last frame and the checkpoint are not of the same step")

    def test_max_steps(self):
        out = self.cwd / "ms"
        r = self.run_bin("dam_break", "--scene.dp", "0.05", "--time.max_steps", "10", "-o", out)
        self.check_rc(r, 0)
        m = re.search(r"done: t = (\S+) s, (\d+) steps", r.out)
        self.check(m is not None, "no 'done:' line", r)
        self.check(int(m.group(2)) == 10, f"the run took {m.group(2)} steps, not 10", r)
        self.check(float(m.group(1)) < 2.0, "the run reached time.end instead of stopping at 10 steps", r)
        self.check_no_tmp(out)
        self.check_xmf(out)
        if h5py is None:
            print("SKIPPED sub-check: h5py is not importable, so the 'step' attribute of the last frame and of the "
                  "checkpoint was not read (the step count was checked from the 'done:' line only)")
            return
        last = frame_files(out)[-1]
        self.check(h5_attr(last, "step") == 10, f"{last.name}: step = {h5_attr(last, 'step')}, not 10")
        self.check(h5_attr(out / "checkpoint.h5", "step") == 10, "checkpoint.h5: step is not 10")
        print(f"  last frame {last.name}: step = {h5_attr(last, 'step')}, t = {h5_attr(last, 'time')}")

    def test_sigterm_resume(self):
        out = self.cwd / "sig"
        argv = [str(binary("dam_break")), "--scene.dp", "0.02", "--time.end", "100", "-o", str(out)]
        t0 = time.monotonic()
        p = subprocess.Popen(argv, cwd=self.cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        lines: list[str] = []
        progress = threading.Event()

        def reader():
            for ln in p.stdout:  # type: ignore[union-attr]
                lines.append(ln)
                if ln.startswith("t = "):
                    progress.set()

        th = threading.Thread(target=reader, daemon=True)
        th.start()
        try:
            # The first progress line comes after output.progress_interval (2 s); allow slow (debug) builds longer.
            progress.wait(timeout=6.0)
            self.check(p.poll() is None, "the run ended before SIGTERM was sent:\n" + "".join(lines))
            if not progress.is_set():
                self.note("no progress line within 6 s; sending SIGTERM anyway")
            t_sig = time.monotonic()
            p.send_signal(signal.SIGTERM)
            try:
                rc = p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
                self.fail("the run did not exit within 30 s of SIGTERM")
            waited = time.monotonic() - t_sig
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
        th.join(timeout=5)
        err = p.stderr.read()  # type: ignore[union-attr]
        outtxt = "".join(lines)
        r = Result(["gransph_dam_break"] + argv[1:] + ["(SIGTERM)"], rc, outtxt, err, time.monotonic() - t0)
        print(r)
        print(f"  exited {waited:.2f} s after SIGTERM")
        self.check_rc(r, 0)
        self.check(waited <= 5.0, f"the run took {waited:.1f} s to stop after SIGTERM (more than 5 s)", r)
        m = re.search(r"signal (\d+) received at t = (\S+) s \(step (\d+)\)", outtxt)
        self.check(m is not None and int(m.group(1)) == signal.SIGTERM, "no 'signal 15 received' line", r)
        t_stop, step_stop = float(m.group(2)), int(m.group(3))
        self.check_no_tmp(out)
        self.check_xmf(out)
        last = frame_files(out)[-1]
        self.check_frame_complete(last)
        self.check_checkpoint_complete(out / "checkpoint.h5", "dam_break")
        if h5py is not None:
            self.check(h5_attr(last, "step") == step_stop, f"the final frame is of step {h5_attr(last, 'step')}, "
                       f"not of the step {step_stop} at which the signal was handled")
            self.check(h5_attr(out / "checkpoint.h5", "step") == step_stop, "the checkpoint is not of the final step")
            t_ck = float(h5_attr(out / "checkpoint.h5", "time"))
        else:
            t_ck = t_stop
        # Resume into the same folder and run a little further.
        t_end = round(t_ck + 0.01, 6)
        r = self.run_bin("dam_break", "--scene.dp", "0.02", "--time.end", t_end, "-o", out, "--resume")
        self.check_rc(r, 0)
        m = re.search(r"resumed from (\S+) at t = (\S+) s, step (\d+)", r.out)
        self.check(m is not None, "the resumed run does not print 'resumed from'", r)
        self.check(Path(m.group(1)) == out / "checkpoint.h5", "resumed from another file", r)
        self.check(abs(float(m.group(2)) - t_ck) <= 1e-5 * max(1.0, t_ck), "resumed at another time", r)
        self.check(int(m.group(3)) == step_stop, "resumed at another step", r)
        m = re.search(r"done: t = (\S+) s, (\d+) steps", r.out)
        self.check(m is not None, "no 'done:' line", r)
        t_done = float(m.group(1))
        self.check(t_end <= t_done < t_end + 1e-3, f"the resumed run finished at t = {t_done}, not at {t_end}", r)
        self.check(int(m.group(2)) > step_stop, "the resumed run took no steps", r)
        self.check_no_tmp(out)
        times = self.check_xmf(out)
        self.check(times[0] == 0.0 and times[-1] >= t_end, f"frame times after the resume: {times}")
        if h5py is not None:
            self.check(float(h5_attr(out / "checkpoint.h5", "time")) >= t_end, "the checkpoint was not updated")

    def test_resume_equality(self):
        self.expect_resume_equality(["--output.checkpoint_interval", "0"])

    def test_resume_equality_verlet(self):
        """The leapfrog (time.integrator verlet): its checkpoint keeps the earlier level and the lagged dissipative
        rates, and its Euler steps follow the step count, so the resumed run is bit-identical too."""
        self.expect_resume_equality(["--time.integrator", "verlet", "--output.checkpoint_interval", "0"])

    def expect_resume_equality(self, extra):
        if h5py is None:
            print("SKIPPED: h5py is not importable; the frames cannot be compared")
            raise unittest.SkipTest("h5py")
        common = ["--scene.dp", "0.05", "--time.fixed_dt", "2e-4", "--output.frame_interval", "0.05"] + extra
        a, b = self.cwd / "a", self.cwd / "b"
        r = self.run_bin("dam_break", *common, "--time.end", "0.1", "-o", a)
        self.check_rc(r, 0)
        r = self.run_bin("dam_break", *common, "--time.end", "0.05", "-o", b)
        self.check_rc(r, 0)
        r = self.run_bin("dam_break", *common, "--time.end", "0.1", "-o", b, "--resume")
        self.check_rc(r, 0)
        self.check("resumed from" in r.out, "no 'resumed from'", r)
        fa, fb = frame_files(a)[-1], frame_files(b)[-1]
        with h5py.File(fa, "r") as ha, h5py.File(fb, "r") as hb:
            sa, sb = int(ha.attrs["step"]), int(hb.attrs["step"])
            ta, tb = float(ha.attrs["time"]), float(hb.attrs["time"])
            print(f"  A: {fa.name} step {sa} t = {ta!r};  B: {fb.name} step {sb} t = {tb!r}")
            self.check(sa == sb and ta == tb, f"final frames differ in step/time: A {sa} {ta!r}, B {sb} {tb!r}")
            self.check(ta >= 0.1, f"the final frame is at t = {ta}, before 0.1")
            ia, ib = np.argsort(ha["id"][()], kind="stable"), np.argsort(hb["id"][()], kind="stable")
            self.check(np.array_equal(ha["id"][()][ia], hb["id"][()][ib]), "the two runs have different particle ids")
            report = {}
            for name in ("position", "velocity", "density", "pressure"):
                xa, xb = ha[name][()][ia], hb[name][()][ib]
                same = xa.dtype == xb.dtype and xa.shape == xb.shape and xa.tobytes() == xb.tobytes()
                report[name] = "identical" if same else f"differ (max |diff| = {np.abs(xa - xb).max():.3e})"
            print("  resume equality (bit-for-bit, by id): " + ", ".join(f"{k} {v}" for k, v in report.items()))
            self.check(report["position"] == "identical",
                       f"positions after resume are not bit-identical to the uninterrupted run: {report}")

    def test_collapse_resume(self):
        """The two-phase column collapse resumed from a checkpoint: the final state is bit-identical to the
        uninterrupted run, and collapse.csv (the problem's own series) keeps its rows before the checkpoint and
        continues them without a gap or a duplicate."""
        self.expect_collapse_resume([])

    def test_collapse_resume_verlet(self):
        """The two-phase leapfrog: its checkpoint keeps both phases' earlier level and lagged dissipative rates. With
        an Euler step every 40th (the granular default is every 4th) the checkpoint's step (500) is not one of them, so
        the resumed run continues the leapfrog mid-chain, bit-identical to the uninterrupted one."""
        self.expect_collapse_resume(["--time.integrator", "verlet", "--time.verlet_euler_interval", "40"])

    def test_collapse_resume_lagged_strain(self):
        """The leapfrog with time.lagged_strain: the checkpoint also keeps the last rates pass's strain rates, which
        the next step's closures take, so the resumed run (mid-chain, as above) is bit-identical to the uninterrupted
        one; without them the resumed step would run the strain pass at the new level and differ."""
        self.expect_collapse_resume(["--time.integrator", "verlet", "--time.verlet_euler_interval", "40",
                                     "--time.lagged_strain", "on"])

    def test_collapse_resume_end_check_in_dt(self):
        """gpu.end_check_in_dt (the default where the dt is chosen on the device at every step, here a fixed dt
        checked at every step): the rebuild decision that the last step before the checkpoint made from the state
        before it is in the checkpoint (solver_neighbour_rebuild_due), so the resumed run rebuilds where the
        uninterrupted one does and is bit-identical to it; with both integrators."""
        for extra in ([], ["--time.integrator", "verlet", "--time.verlet_euler_interval", "40"]):
            self.expect_collapse_resume(["--time.fixed_dt_check_interval", "1", "--sph.cell_skin", "0.01"] + extra,
                                        tag="v" if extra else "m")

    def test_collapse_launch_ahead_outputs(self):
        """gpu.launch_ahead: the run loop advances the solver to its next output or the problem's next event (the
        gate, collapse.csv's samples, the profiles), launching each step before the one before is read back. With
        the lists rebuilt at every step (so that the decisions launch-ahead changes play no part) and an adaptive dt,
        the frames, collapse.csv, the profiles and the last state are those of the run that steps one at a time:
        nothing is written a step late, and no step is launched past an output. The reference steps one at a time
        (a progress line due after every step ends each advance), and the gate is lifted out at 2 ms (one of the
        problem's own events)."""
        if h5py is None:
            raise unittest.SkipTest("h5py")
        common = ["--scene.dp", "0.008", "--scene.flume_length", "0.3", "--sph.rebuild", "always",
                  "--time.integrator", "verlet", "--output.frame_interval", "0.004", "--output.probe_interval",
                  "0.0013", "--output.checkpoint_interval", "0", "--measure.profile_times", "0,0.0051,0.0117",
                  "--time.end", "0.012", "--gate.open_time", "0.002"]
        a, b = self.cwd / "la_on", self.cwd / "la_off"
        ra = self.run_bin("column_collapse", *common, "--gpu.launch_ahead", "true", "-o", a)
        self.check_rc(ra, 0)
        self.check_rc(self.run_bin("column_collapse", *common, "--gpu.launch_ahead", "false",
                                   "--output.progress_interval", "0", "-o", b), 0)
        ahead = re.search(r"(\d+) steps launched ahead", ra.out)
        self.check(ahead is not None and int(ahead.group(1)) > 20,
                   f"the run with launch-ahead launched no (or few) steps ahead: {ra.out}")
        rows_a = (a / "collapse.csv").read_text()
        rows_b = (b / "collapse.csv").read_text()
        print(f"  collapse.csv: {len(rows_a.splitlines())} lines with launch-ahead, {len(rows_b.splitlines())} without")
        self.check(rows_a == rows_b, "collapse.csv differs with launch-ahead")
        for name in ("profile_t0.005.csv", "profile_t0.012.csv"):
            self.check((a / name).exists() and (a / name).read_text() == (b / name).read_text(),
                       f"{name} differs with launch-ahead (or is missing)")
        fa, fb = frame_files(a), frame_files(b)
        self.check([f.name for f in fa] == [f.name for f in fb], f"other frames: {[f.name for f in fa]} against "
                   f"{[f.name for f in fb]}")
        for x, y in zip(fa, fb):
            with h5py.File(x, "r") as ha, h5py.File(y, "r") as hb:
                self.check(dict(ha.attrs).keys() == dict(hb.attrs).keys(), f"{x.name}: other attributes")
                for key in ("time", "step"):
                    if key in ha.attrs:
                        self.check(np.array_equal(ha.attrs[key], hb.attrs[key]), f"{x.name}: other {key}")
                same = all(ha[n][()].tobytes() == hb[n][()].tobytes() for n in ("id", "position", "velocity"))
                self.check(same, f"{x.name}: the state differs with launch-ahead")
        print(f"  {len(fa)} frames, the same steps, times and bits")

    def expect_collapse_resume(self, extra, tag=""):
        if h5py is None:
            raise unittest.SkipTest("h5py")
        common = ["--scene.dp", "0.008", "--scene.flume_length", "0.3", "--time.fixed_dt", "2e-5",
                  "--output.frame_interval", "0.01", "--output.probe_interval", "0.002",
                  "--output.checkpoint_interval", "0", "--measure.profile_times", "0,0.005,0.02"] + extra
        a, b = self.cwd / ("ca" + tag), self.cwd / ("cb" + tag)
        self.check_rc(self.run_bin("column_collapse", *common, "--time.end", "0.02", "-o", a), 0)
        self.check_rc(self.run_bin("column_collapse", *common, "--time.end", "0.01", "-o", b), 0)
        r = self.run_bin("column_collapse", *common, "--time.end", "0.02", "-o", b, "--resume")
        self.check_rc(r, 0)
        rows_a = [ln for ln in (a / "collapse.csv").read_text().splitlines() if ln and ln[0] != "#"]
        rows_b = [ln for ln in (b / "collapse.csv").read_text().splitlines() if ln and ln[0] != "#"]
        print(f"  collapse.csv: {len(rows_a) - 1} rows uninterrupted, {len(rows_b) - 1} resumed")
        self.check(len(rows_a) == len(rows_b), f"collapse.csv has {len(rows_b) - 1} rows after resume, "
                   f"{len(rows_a) - 1} uninterrupted")
        tb = [float(x.split(",")[0]) for x in rows_b[1:]]
        self.check(all(t1 > t0 for t0, t1 in zip(tb, tb[1:])), f"collapse.csv times not increasing: {tb}")
        self.check(rows_a == rows_b, "collapse.csv differs between the resumed and the uninterrupted run")
        self.check((b / "profile_t0.020.csv").exists(), "the profile after the checkpoint was not written")
        fa, fb = frame_files(a)[-1], frame_files(b)[-1]
        with h5py.File(fa, "r") as ha, h5py.File(fb, "r") as hb:
            ia, ib = np.argsort(ha["id"][()], kind="stable"), np.argsort(hb["id"][()], kind="stable")
            for name in ("position", "velocity", "solid_velocity", "solid_volume"):
                same = ha[name][()][ia].tobytes() == hb[name][()][ib].tobytes()
                print(f"  {name}: {'identical' if same else 'differs'}")
                self.check(same, f"{name} after resume is not bit-identical to the uninterrupted run")

    def test_resume_vtp(self):
        """With VTK, a resumed run keeps the .vtp frames of the earlier segment in frames.pvd and numbers on."""
        out = self.cwd / "v"
        common = ["--scene.dp", "0.05", "--time.fixed_dt", "2e-4", "--output.frame_interval", "0.02",
                  "--output.checkpoint_interval", "0"]
        self.check_rc(self.run_bin("dam_break", *common, "--time.end", "0.04", "-o", out), 0)
        if not (out / "frames.pvd").exists():
            print("SKIPPED: this build has no VTK (no frames.pvd)")
            raise unittest.SkipTest("VTK")
        self.check_rc(self.run_bin("dam_break", *common, "--time.end", "0.08", "-o", out, "--resume"), 0)
        entries = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', (out / "frames.pvd").read_text())
        times = [float(t) for t, _ in entries]
        files = [f for _, f in entries]
        print(f"  frames.pvd: {len(entries)} entries, t = {times}")
        h5 = frame_files(out)
        self.check(len(entries) == len(h5) and len(entries) >= 5,
                   f"frames.pvd has {len(entries)} entries, the HDF5 frames are {len(h5)} (t = 0 .. 0.08)")
        self.check(times[-1] >= 0.08, f"the last .vtp frame is at t = {times[-1]}")
        self.check(times[0] == 0.0 and all(b > a for a, b in zip(times, times[1:])), f"times not increasing: {times}")
        self.check(len(set(files)) == len(files) and all((out / f).exists() for f in files),
                   f"duplicate or missing .vtp files: {files}")

    def test_spheric_smoke(self):
        """The SPHERIC 3D dam break (issue 6's benchmark case) at its coarsest spacing: a few steps run, the water
        starts towards the obstacle, and a spacing too coarse for the obstacle is refused naming scene.dp."""
        out = self.cwd / "sp"
        r = self.run_bin("spheric_dam_break", "--scene.dp", "0.04", "--time.max_steps", "12",
                         "--output.frame_interval", "0", "-o", out)
        self.check_rc(r, 0)
        m = re.search(r"front at x = (\S+) m", r.out)
        # The first lattice column of the water is at x = 3.22 - 1.228 + dp/2 = 2.012 m; it must have moved towards -x.
        self.check(m is not None and 1.9 < float(m.group(1)) < 2.0119, "no front report, or the column did not move", r)
        r = self.run_bin("spheric_dam_break", "--scene.dp", "0.05", "-o", self.cwd / "sp2")
        self.check_rc(r, 2)
        self.check("scene.dp" in r.err, "the refusal does not name scene.dp", r)

    # ---- known engine bugs (registered DISABLED in CMakeLists.txt until fixed) -------------------------------------

    def test_resume_keeps_series(self):
        """After --resume, diagnostics.h5 and probes.h5 still hold the rows before the checkpoint."""
        if h5py is None:
            raise unittest.SkipTest("h5py")
        out = self.cwd / "s"
        common = ["--scene.dp", "0.05", "--output.checkpoint_interval", "0"]
        self.check_rc(self.run_bin("dam_break", *common, "--time.end", "0.05", "-o", out), 0)
        self.check_rc(self.run_bin("dam_break", *common, "--time.end", "0.1", "-o", out, "--resume"), 0)
        for name in ("diagnostics.h5", "probes.h5"):
            with h5py.File(out / name, "r") as h:
                t = h["time"][()]
            print(f"  {name}: {len(t)} rows, t from {t[0]} to {t[-1]}")
            self.check(t[0] == 0.0, f"{name} lost the rows before the checkpoint (first row at t = {t[0]})")
            self.check(bool(np.all(np.diff(t) > 0)), f"{name}: times not strictly increasing (duplicate rows)")

    def test_resume_other_parameters(self):
        """--resume with parameters that differ from the checkpoint's (here scene.dp left at its default) either
        takes the checkpoint's parameters and runs, or stops with exit 2 naming the parameter; never a numerical
        failure, and a refused resume leaves the folder as it was."""
        out = self.cwd / "p"
        self.check_rc(self.run_bin("dam_break", "--scene.dp", "0.05", "--time.end", "0.02", "-o", out), 0)
        before = digest(out)
        r = self.run_bin("dam_break", "--time.end", "0.04", "-o", out, "--resume")
        self.check(r.rc in (0, 2), f"exit status {r.rc}: neither a run with the checkpoint's parameters (0) nor a "
                   "refusal naming the differing parameter (2)", r)
        if r.rc == 2:
            self.check("scene.dp" in r.err, "the refusal does not name scene.dp", r)
            self.check(digest(out) == before, "a refused resume modified the output folder")
        else:
            self.check(re.search(r"(?m)^\s*dp\s*=\s*0\.05\b", (out / "run-config.toml").read_text()) is not None,
                       "the resumed run did not use the checkpoint's scene.dp = 0.05", r)

    def test_no_duplicate_final_frame(self):
        """The final frame is not written twice when the last step also reached a frame time."""
        out = self.cwd / "d"
        r = self.run_bin("dam_break", "--scene.dp", "0.05", "--time.end", "0.05", "-o", out)
        self.check_rc(r, 0)
        times = self.check_xmf(out)
        self.check(len(times) == len(set(times)), f"frames.xmf lists the same time twice: {times}")


def cases() -> list[str]:
    return sorted(n[len("test_"):] for n in dir(CliCase) if n.startswith("test_"))


def main() -> int:
    global BIN_DIR, KEEP
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin-dir", required=True, type=Path, help="the build's problems/ folder")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folders")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    ap.add_argument("cases", nargs="*")
    a = ap.parse_args()
    if a.list:
        print("\n".join(cases()))
        return 0
    BIN_DIR, KEEP = a.bin_dir.resolve(), a.keep
    unknown = [c for c in a.cases if c not in cases()]
    if unknown or not a.cases:
        print(f"unknown or no cases {unknown}; known: {', '.join(cases())}", file=sys.stderr)
        return 2
    print(f"binaries under {BIN_DIR}; h5py {'available' if h5py is not None else 'NOT importable'}")
    suite = unittest.TestSuite(CliCase("test_" + c) for c in a.cases)
    res = unittest.TextTestRunner(stream=sys.stdout, verbosity=2).run(suite)
    if not res.wasSuccessful():
        return 1
    if res.skipped and len(res.skipped) == res.testsRun:
        return SKIP_RC
    return 0


if __name__ == "__main__":
    sys.exit(main())
