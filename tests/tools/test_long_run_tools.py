#!/usr/bin/env python3
"""validation/long_run/deposit_regions.py on synthetic frames whose velocities, pressures and motion are known:
the band and group means, the water above the grains, the displacement rates and the solid centre of mass's
velocity, a checkpoint-style file, and clear failures on bad input."""
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
TOOL = os.path.join(ROOT, "validation", "long_run", "deposit_regions.py")
sys.path.insert(0, os.path.dirname(TOOL))
import deposit_regions  # noqa: E402


def scene():
    """Particles (x, z, phi, p_s, type) with known groups: in 0-4 cm a body (2, p_s 100) and a surface particle
    (p_s 5), clear water 5 mm above them and water 2 cm above (outside the 1 cm layer); in 4-8 cm one body particle;
    one wall particle with grains (ignored)."""
    x = np.array([0.01, 0.02, 0.03, 0.02, 0.02, 0.05, 0.01])
    z = np.array([0.005, 0.005, 0.012, 0.017, 0.032, 0.004, 0.0])
    phi = np.array([0.55, 0.55, 0.45, 0.0, 0.0, 0.55, 0.6])
    ps = np.array([100.0, 100.0, 5.0, 0.0, 0.0, 80.0, 100.0])
    types = np.array([0, 0, 0, 0, 0, 0, 1], dtype=np.uint32)
    return x, z, phi, ps, types


def write(path, t, x, z, phi, ps, types, uf, us, checkpoint=False):
    n = len(x)
    pad = 2 if checkpoint else 3  # a checkpoint keeps 2-D vectors, a frame pads them to 3
    def vec(a, b):
        v = np.zeros((n, pad))
        v[:, 0], v[:, 1] = a, b
        return v
    with h5py.File(path, "w") as f:
        g = f.create_group("fields") if checkpoint else f
        g["id"] = np.arange(n, dtype=np.uint32)[::-1].copy()  # stored in reverse: the tool must sort by id
        rev = slice(None, None, -1)
        g["type"] = types[rev]
        g["position"] = vec(x, z)[rev]
        g["velocity"] = vec(*uf)[rev]
        g["solid_velocity"] = vec(*us)[rev]
        g["solid_fraction"] = phi[rev]
        g["solid_pressure"] = ps[rev]
        g["solid_volume"] = (phi * 1e-5)[rev]
        f.attrs["time"] = np.float64(t)
        f.attrs["dim"] = np.int32(2)


class DepositRegions(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        x, z, phi, ps, types = scene()
        # every particle moves at (1e-5 * (i+1), -2e-6) m/s; u_s = 2 u_f; frames at t = 1 (start state), 2, 3
        self.u = 1e-5 * np.arange(1, len(x) + 1)
        self.w = np.full(len(x), -2e-6)
        for k, t in enumerate([1.0, 2.0, 3.0]):
            xt, zt = x + self.u * (t - 2.0), z + self.w * (t - 2.0)
            write(os.path.join(self.dir, f"frames_{k:06d}.h5"), t, xt, zt, phi, ps, types,
                  (self.u, self.w), (2 * self.u, 2 * self.w))

    def tearDown(self):
        self.tmp.cleanup()

    def run_tool(self, *args):
        return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True, timeout=60)

    def rows(self, paths, **kw):
        frames = [deposit_regions.read_frame(p) for p in paths]
        return {(r["band"], r["group"]): r for r in deposit_regions.analyse(frames, **kw)}, frames

    def test_groups_and_means(self):
        paths = [os.path.join(self.dir, f"frames_{k:06d}.h5") for k in (1, 2)]
        rows, frames = self.rows(paths, bands=(0.0, 0.04, 0.08))
        body = rows[("0-4 cm", "body")]
        self.assertEqual(body["n"], 2)
        self.assertAlmostEqual(body["u_f"], (self.u[0] + self.u[1]) / 2, delta=1e-12)
        self.assertAlmostEqual(body["u_s"], self.u[0] + self.u[1], delta=1e-12)
        self.assertAlmostEqual(body["w_s"], -4e-6, delta=1e-12)
        self.assertAlmostEqual(body["dxdt"], (self.u[0] + self.u[1]) / 2, delta=1e-9)
        self.assertAlmostEqual(body["dzdt"], -2e-6, delta=1e-9)
        surface = rows[("0-4 cm", "surface")]
        self.assertEqual(surface["n"], 1)
        self.assertAlmostEqual(surface["u_f"], self.u[2], delta=1e-12)
        water = rows[("0-4 cm", "water above")]  # only the particle 5 mm above the top grain, not the one 2 cm above
        self.assertEqual(water["n"], 1)
        self.assertAlmostEqual(water["u_f"], self.u[3], delta=1e-12)
        self.assertAlmostEqual(water["rms"], np.hypot(self.u[3], 2e-6), delta=1e-12)
        self.assertEqual(rows[("4-8 cm", "body")]["n"], 1)
        self.assertNotIn(("4-8 cm", "surface"), rows)
        # the solid centre of mass: the grain-bearing fluid particles' volume-weighted mean velocity (the wall's
        # grains are not counted)
        fluid = scene()[4] == 0
        vol = scene()[2] * fluid
        com = deposit_regions.centre_of_mass_velocity(frames[0], frames[-1])
        self.assertAlmostEqual(com[0], (vol * self.u).sum() / vol.sum(), delta=1e-9)
        self.assertAlmostEqual(com[1], -2e-6, delta=1e-9)

    def test_thresholds(self):
        paths = [os.path.join(self.dir, f"frames_{k:06d}.h5") for k in (1, 2)]
        rows, _ = self.rows(paths, ps=1.0, bands=(0.0, 0.04, 0.08))  # p_s 5 is then body
        self.assertEqual(rows[("0-4 cm", "body")]["n"], 3)
        rows, _ = self.rows(paths, phi=0.5, bands=(0.0, 0.04, 0.08))  # phi 0.45 is then no grain-bearing particle
        self.assertNotIn(("0-4 cm", "surface"), rows)

    def test_command_line_and_checkpoints(self):
        r = self.run_tool(self.dir, "--bands", "0,0.04,0.08", "--csv", os.path.join(self.dir, "out.csv"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 frames", r.stdout)  # the folder's first frame (a resumed run's start) is skipped
        with open(os.path.join(self.dir, "out.csv")) as fh:
            self.assertEqual(len(fh.read().strip().splitlines()), 1 + 4)
        x, z, phi, ps, types = scene()
        a, b = os.path.join(self.dir, "ckpt_a.h5"), os.path.join(self.dir, "ckpt_b.h5")
        write(a, 10.0, x, z, phi, ps, types, (self.u, self.w), (self.u, self.w), checkpoint=True)
        write(b, 20.0, x + 10 * self.u, z + 10 * self.w, phi, ps, types, (self.u, self.w), (self.u, self.w),
              checkpoint=True)
        r = self.run_tool(a, b, "--bands", "0,0.04,0.08")
        self.assertEqual(r.returncode, 0, r.stderr)
        rows, _ = self.rows([a, b], bands=(0.0, 0.04, 0.08))
        self.assertAlmostEqual(rows[("0-4 cm", "body")]["dxdt"], (self.u[0] + self.u[1]) / 2, delta=1e-9)

    def test_bad_input_fails_clearly(self):
        r = self.run_tool(os.path.join(self.dir, "frames_000001.h5"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("fewer than two frames", r.stderr)
        r = self.run_tool(self.dir, "--bands", "0.04,0.0")
        self.assertEqual(r.returncode, 1)
        self.assertIn("increasing", r.stderr)
        r = self.run_tool(os.path.join(self.dir, "frames_000002.h5"), os.path.join(self.dir, "frames_000001.h5"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("not later", r.stderr)
        bad = os.path.join(self.dir, "single_phase.h5")
        with h5py.File(bad, "w") as f:
            f["id"] = np.arange(3, dtype=np.uint32)
        r = self.run_tool(bad, bad)
        self.assertEqual(r.returncode, 1)
        self.assertIn("two-phase frame", r.stderr)
        r = self.run_tool(os.path.join(self.dir, "missing.h5"), bad)
        self.assertEqual(r.returncode, 1)
        self.assertIn("deposit_regions:", r.stderr)


if __name__ == "__main__":
    unittest.main()
