#!/usr/bin/env python3
"""Tests of the column-collapse plotting tools on fake run folders.

Builds output folders mimicking problems/column_collapse (frames.xmf + frames_NNNNNN.h5,
collapse.h5/.csv, diagnostics.h5, probes.h5; layouts of docs/output-format.md), runs each tool as
a subprocess and checks that it writes a valid PNG; checks the surface-profile computation on a
synthetic triangular deposit.

Run: python3 tests/tools/test_plot_tools.py   (needs numpy, h5py, matplotlib: tools/requirements.txt)
"""
from __future__ import annotations

import os
import struct
import subprocess
import sys
import tempfile
import unittest

try:
    import h5py
    import matplotlib
    import numpy as np
except ImportError as e:  # CI installs them: a missing library is a failure, not a skip
    sys.stderr.write(f"FAILED: {e}. The plotting tools need numpy, h5py and matplotlib: "
                     "pip install -r tools/requirements.txt\n")
    sys.exit(1)

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
TOOLS = os.path.join(ROOT, "tools")
sys.path.insert(0, TOOLS)

import collapse_io  # noqa: E402
import gransph_io  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


# ---- fake output ---------------------------------------------------------------------------------

def _s(text):
    return np.bytes_(text)  # fixed-length string, as the C++ writer stores it


def _names(names):
    return np.array([n.encode() for n in names])  # 1-D array of fixed-length strings


def write_frame(path, time, step, x, z, phi, types, dim=2):
    """A frame file as FrameWriter writes it for a 2-D run (vectors padded to 3 components)."""
    n = len(x)
    pos = np.zeros((n, 3))
    pos[:, 0] = x
    pos[:, dim - 1] = z
    vel = np.zeros((n, 3))
    fields = [  # name, data, unit, padded
        ("position", pos, "m", dim == 2),
        ("velocity", vel, "m/s", dim == 2),
        ("solid_velocity", vel, "m/s", dim == 2),
        ("solid_fraction", np.asarray(phi, dtype=float), "1", False),
        ("solid_pressure", np.zeros(n), "Pa", False),
        ("pressure", 1000.0 * 9.81 * (0.15 - np.asarray(z)), "Pa", False),
        ("density", np.full(n, 1000.0), "kg/m^3", False),
        ("mass", np.full(n, 1e-3), "kg", False),
        ("type", np.asarray(types, dtype=np.int32), "", False),
        ("id", np.arange(n, dtype=np.uint64), "", False),
    ]
    with h5py.File(path, "w") as f:
        for name, data, unit, padded in fields:
            ds = f.create_dataset(name, data=data)
            ds.attrs["unit"] = _s(unit)
            if padded:
                ds.attrs["padded_to_3"] = np.int32(1)
        f.attrs["time"] = np.float64(time)
        f.attrs["step"] = np.uint64(step)
        f.attrs["dim"] = np.int32(dim)
        f.attrs["particles"] = np.uint64(n)
        f.attrs["fields"] = _names([fl[0] for fl in fields])
        f.attrs["format"] = _s("gransph-frame")
        f.attrs["format_version"] = np.int32(1)


def write_xmf(path, frames):
    """A minimal XDMF index: one Uniform grid per (time, file name, particle count)."""
    grids = "".join(
        f'      <Grid Name="{os.path.splitext(name)[0]}" GridType="Uniform">\n'
        f'        <Time Value="{time!r}"/>\n'
        f'        <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1"/>\n'
        f'        <Geometry GeometryType="XYZ">\n'
        f'          <DataItem Dimensions="{n} 3" NumberType="Float" Precision="8" Format="HDF">'
        f'{name}:/position</DataItem>\n'
        f'        </Geometry>\n'
        f'      </Grid>\n' for time, name, n in frames)
    with open(path, "w") as fh:
        fh.write('<?xml version="1.0" ?>\n<Xdmf Version="3.0">\n  <Domain>\n'
                 '    <Grid Name="particles" GridType="Collection" CollectionType="Temporal">\n'
                 f'{grids}    </Grid>\n  </Domain>\n</Xdmf>\n')


def write_series(base, columns, units, attributes, csv=True, h5=True):
    """A series as SeriesWriter writes it: <base>.h5 and <base>.csv."""
    names = list(columns)
    if h5:
        with h5py.File(base + ".h5", "w") as f:
            for name, unit in zip(names, units):
                ds = f.create_dataset(name, data=np.asarray(columns[name], dtype=np.float64))
                ds.attrs["unit"] = _s(unit)
            f.attrs["format"] = _s("gransph-series")
            f.attrs["format_version"] = np.int32(1)
            f.attrs["rows"] = np.uint64(len(columns[names[0]]))
            f.attrs["columns"] = _names(names)
            f.attrs["units"] = _names(units)
            for key, value in attributes.items():
                f.attrs[key] = _s(value) if isinstance(value, str) else np.asarray(value, np.float64)
    if csv:
        lines = ["# gransph-series format_version 1", "# units: " + ",".join(units)]
        for key, value in attributes.items():
            text = value if isinstance(value, str) else " ".join(f"{v:.17g}" for v in value)
            lines.append(f"# {key}: {text}")
        lines.append(",".join(names))
        for row in zip(*(columns[n] for n in names)):
            lines.append(",".join(f"{v:.17g}" for v in row))
        with open(base + ".csv", "w") as fh:
            fh.write("\n".join(lines) + "\n")


def column_particles(width, height, spacing):
    """Lattice points filling a rectangle [0, width] x [0, height] (particle centres at spacing/2)."""
    xs = np.arange(spacing / 2, width, spacing)
    zs = np.arange(spacing / 2, height, spacing)
    X, Z = np.meshgrid(xs, zs)
    return X.ravel(), Z.ravel()


def make_run(run_dir, configuration, c1k, csv_only=False, n_frames=5, t_end=2.0):
    """A fake column_collapse output folder: a column slumping into a wedge, and its series."""
    os.makedirs(run_dir, exist_ok=True)
    spacing, h0, w0 = 0.002, 0.048, 0.06
    x0, z0 = column_particles(w0, h0, spacing)
    wall_x = np.full(20, -0.002)
    wall_z = np.linspace(0.0, 0.15, 20)
    frames = []
    for k, t in enumerate(np.linspace(0.0, t_end, n_frames)):
        s = t / t_end  # 0 -> column, 1 -> spread out at constant area
        x = x0 * (1 + 2 * s)
        z = z0 / (1 + 2 * s) * (1 - 0.5 * s * x / x.max())
        phi = np.full(x.size, 0.55)
        phi[z > z.max() * 0.98] = 0.1  # a few diluted particles on top: not granular
        name = f"frames_{k:06d}.h5"
        write_frame(os.path.join(run_dir, name), t, 100 * k, np.concatenate([x, wall_x]),
                    np.concatenate([z, wall_z]), np.concatenate([phi, np.full(20, 0.6)]),
                    np.concatenate([np.zeros(x.size, int), np.ones(20, int)]))
        frames.append((float(t), name, x.size + 20))
    write_xmf(os.path.join(run_dir, "frames.xmf"), frames)

    t = np.linspace(0.0, t_end, 201)
    sign = (1.0 if configuration == "loose" else -1.0) * (1.0 if c1k > 0 else 0.3)
    cols = {
        "time": t, "step": np.arange(t.size) * 10.0,
        "front": 0.06 + 0.16 * (1 - np.exp(-t)), "height": 0.048 - 0.02 * (1 - np.exp(-t)),
        "p_excess_A": sign * 200 * t * np.exp(-3 * t), "phi_s_A": 0.55 + sign * 0.02 * (1 - np.exp(-t)),
        "p_f_A": np.full(t.size, 1471.5), "p_s_A": np.full(t.size, 700.0),
        "kinetic_energy_fluid": np.exp(-t), "kinetic_energy_solid": 0.5 * np.exp(-t),
    }
    units = ["s", "1", "m", "m", "Pa", "1", "Pa", "Pa", "J", "J"]
    attrs = {"point_A": [0.025, 0.0], "phi_threshold": [0.3], "configuration": configuration,
             "dilatancy": [c1k]}
    write_series(os.path.join(run_dir, "collapse"), cols, units, attrs, h5=not csv_only)
    write_series(os.path.join(run_dir, "diagnostics"), {"time": t, "mass": np.ones(t.size)},
                 ["s", "kg"], {})
    write_series(os.path.join(run_dir, "probes"), {"time": t, "p_A": np.ones(t.size)}, ["s", "Pa"],
                 {"probe_positions": [0.025, 0.0], "probe_names": "A"})
    return run_dir


def png_size(path):
    """(width, height) of a PNG file; raises AssertionError when it is not one."""
    with open(path, "rb") as fh:
        head = fh.read(24)
    assert head[:8] == PNG_SIGNATURE, f"{path}: not a PNG file"
    assert head[12:16] == b"IHDR", f"{path}: PNG without IHDR chunk"
    return struct.unpack(">II", head[16:24])


# ---- tests ---------------------------------------------------------------------------------------

class PlotToolsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory(prefix="gransph_plot_tools_")
        cls.tmp = cls._tmp.name
        cls.loose = make_run(os.path.join(cls.tmp, "loose"), "loose", 2.5)
        cls.dense = make_run(os.path.join(cls.tmp, "dense"), "dense", 2.5)
        cls.loose0 = make_run(os.path.join(cls.tmp, "loose_c1K0"), "loose", 0.0, csv_only=True)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def run_tool(self, tool, *args):
        env = dict(os.environ, MPLBACKEND="Agg")
        return subprocess.run([sys.executable, os.path.join(TOOLS, tool), *args], env=env,
                              capture_output=True, text=True, timeout=100)

    def assert_png(self, tool, out, *args):
        r = self.run_tool(tool, *args, "--out", out)
        self.assertEqual(r.returncode, 0, f"{tool} failed:\n{r.stdout}\n{r.stderr}")
        self.assertTrue(os.path.isfile(out), f"{tool} wrote no {out}")
        self.assertGreater(os.path.getsize(out), 0)
        w, h = png_size(out)
        self.assertGreater(w, 0)
        self.assertGreater(h, 0)
        image = matplotlib.image.imread(out)  # decodes the whole file
        self.assertEqual(image.shape[:2], (h, w))
        return r

    def test_help(self):
        for tool in ("plot_point_a.py", "plot_front.py", "plot_profiles.py"):
            r = self.run_tool(tool, "--help")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("--out", r.stdout)
            self.assertIn("Example", r.stdout)

    def test_point_a(self):
        out = os.path.join(self.tmp, "point_a.png")
        self.assert_png("plot_point_a.py", out, self.loose, self.dense, self.loose0, "--tmax", "1.5")
        out = os.path.join(self.tmp, "point_a_labels.png")
        self.assert_png("plot_point_a.py", out, self.loose, self.dense, "--labels", "L", "D")

    def test_front(self):
        out = os.path.join(self.tmp, "front.png")
        self.assert_png("plot_front.py", out, self.loose, self.dense, "--ref-front", "0.221", "0.120")
        self.assert_png("plot_front.py", os.path.join(self.tmp, "front1.png"), self.loose0)

    def test_profiles(self):
        out = os.path.join(self.tmp, "profiles.png")
        r = self.assert_png("plot_profiles.py", out, self.loose, "--times", "0", "0.5", "1", "2", "4",
                            "--scatter")
        self.assertIn("wrote", r.stdout)
        out = os.path.join(self.tmp, "profiles_dx.png")
        self.assert_png("plot_profiles.py", out, self.loose0, "--times", "0", "1",
                        "--phi-threshold", "0.5", "--dx", "0.002")

    def test_profiles_from_the_runs_csv(self):
        run = os.path.join(self.tmp, "csvrun")
        os.makedirs(run, exist_ok=True)
        for t, top in ((0.0, 0.048), (1.0, 0.03)):
            with open(os.path.join(run, f"profile_t{t:.3f}.csv"), "w") as f:
                f.write(f"# granular surface at t = {t:g} s\nx,z\n")
                for i in range(40):
                    x = 0.002 + 0.004 * i
                    f.write(f"{x},{max(0.0, top * (1 - x / 0.12))}\n")
        out = os.path.join(self.tmp, "profiles_csv.png")
        self.assert_png("plot_profiles.py", out, run, "--times", "0", "1", "--from-csv")
        r = self.run_tool("plot_profiles.py", run, "--times", "2", "--from-csv", "--out", out + "x.png")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("profile_t2.000.csv", r.stderr)

    def test_bad_input_fails_clearly(self):
        out = os.path.join(self.tmp, "none.png")
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty, exist_ok=True)
        for tool, args in (("plot_point_a.py", [empty]), ("plot_front.py", [empty]),
                           ("plot_profiles.py", [empty, "--times", "0"]),
                           ("plot_point_a.py", [self.loose, "--labels", "only", "too many"])):
            r = self.run_tool(tool, *args, "--out", out)
            self.assertNotEqual(r.returncode, 0, f"{tool} {args} should fail")
            self.assertIn("error:", r.stderr)
            self.assertFalse(os.path.exists(out))

    def test_labels_from_attributes(self):
        dirs = [self.loose, self.dense, self.loose0]
        attrs = [collapse_io.read_collapse(d)["attributes"] for d in dirs]
        self.assertEqual(collapse_io.run_labels(dirs, attrs),
                         ["loose, c1K = 2.5", "dense, c1K = 2.5", "loose, c1K = 0 (dilatancy off)"])
        # equal attributes: the folder name tells the runs apart
        self.assertEqual(collapse_io.run_labels([self.loose, self.loose0], [attrs[0], attrs[0]]),
                         ["loose, c1K = 2.5 [loose]", "loose, c1K = 2.5 [loose_c1K0]"])
        self.assertEqual(collapse_io.run_label("/x/run7", {}), "run7")

    def test_nearest_frame(self):
        frames = collapse_io.list_run_frames(self.loose)  # times 0, 0.5, 1, 1.5, 2
        self.assertEqual(len(frames), 5)
        self.assertAlmostEqual(collapse_io.nearest_frame(frames, 0.7)[0], 0.5)
        self.assertAlmostEqual(collapse_io.nearest_frame(frames, 0.8)[0], 1.0)
        self.assertAlmostEqual(collapse_io.nearest_frame(frames, 10.0)[0], 2.0)

    def test_surface_profile_small(self):
        # bins of 0.1 starting at 0: [0, 0.1) has z 0.3 and 0.5, [0.1, 0.2) is empty, [0.2, 0.3) z 0.2
        xc, h = collapse_io.surface_profile([0.01, 0.09, 0.25], [0.3, 0.5, 0.2], 0.1)
        np.testing.assert_allclose(xc, [0.05, 0.15, 0.25])
        np.testing.assert_allclose(h[[0, 2]], [0.5, 0.2])
        self.assertTrue(np.isnan(h[1]))
        xc, h = collapse_io.surface_profile([], [], 0.1)
        self.assertEqual(xc.size, 0)

    def test_surface_profile_triangle(self):
        """A triangular deposit z <= H (1 - x / L) on a fine lattice, with wall particles and diluted
        particles above it that must be ignored: the surface of each bin is the triangle at the bin's
        left edge, to within the lattice spacing."""
        H, L, s, dx = 0.05, 0.20, 0.0005, 0.004
        X, Z = column_particles(L, H, s)
        inside = Z <= H * (1 - X / L)
        x, z = X[inside], Z[inside]
        phi = np.full(x.size, 0.58)
        # diluted particles (phi_s below the threshold) floating above the deposit
        xd = np.linspace(0.001, 0.19, 50)
        zd = H * (1 - xd / L) + 0.01
        # wall particles (type 1) higher than everything, dense
        xw = np.linspace(-0.002, 0.2, 30)
        zw = np.full(30, 0.1)
        path = os.path.join(self.tmp, "triangle.h5")
        write_frame(path, 1.0, 10, np.concatenate([x, xd, xw]), np.concatenate([z, zd, zw]),
                    np.concatenate([phi, np.full(50, 0.1), np.full(30, 0.6)]),
                    np.concatenate([np.zeros(x.size + 50, int), np.ones(30, int)]))
        frame = gransph_io.read_frame(path)
        xc, h = collapse_io.frame_surface(frame, 0.3, dx)
        self.assertEqual(xc.size, int(round(L / dx)))
        np.testing.assert_allclose(xc, (np.arange(xc.size) + 0.5) * dx, atol=1e-12)
        expected = H * (1 - (xc - dx / 2) / L)  # the triangle at each bin's left edge
        self.assertFalse(np.any(np.isnan(h)))
        self.assertTrue(np.all(h <= expected + 1e-12), "surface above the triangle")
        self.assertLess(np.max(expected - h), 1.5 * s, "surface too far below the triangle")
        # a threshold above every phi_s leaves no granular surface
        xc, h = collapse_io.frame_surface(frame, 0.7, dx)
        self.assertEqual(xc.size, 0)

    def test_surface_3d_uses_z(self):
        path = os.path.join(self.tmp, "slab3d.h5")
        write_frame(path, 0.0, 0, [0.001, 0.002, 0.006], [0.01, 0.02, 0.03], [0.6, 0.6, 0.6],
                    [0, 0, 0], dim=3)
        xc, h = collapse_io.frame_surface(gransph_io.read_frame(path), 0.3, 0.004)
        np.testing.assert_allclose(h, [0.02, 0.03])


if __name__ == "__main__":
    unittest.main(verbosity=2)
