#!/usr/bin/env python3
"""validation/ouriemi/plot_runs.py on two synthetic run folders: the profiles inside the time window are averaged
bin by bin (a bin without grains in one profile keeps the other's value), those outside it are not, and a PNG and
the CSV are written; a window without profiles fails with a message."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "validation", "ouriemi", "plot_runs.py")
sys.path.insert(0, os.path.join(HERE, "..", "..", "validation", "ouriemi"))
import ouriemi_metrics as om  # noqa: E402


def write_profile(path, t, rows):
    with open(path, "w") as f:
        f.write("# GranSPH poiseuille_bedload SPH profile\n# time = %r\n" % t)
        f.write("z,u_f,u_s,phi_s,p_s\n")
        for z, uf, us, phi in rows:
            f.write("%r,%r,%s,%r,0\n" % (z, uf, "" if us is None else repr(us), phi))


class PlotRuns(unittest.TestCase):
    def test_average_and_outputs(self):
        with tempfile.TemporaryDirectory() as d:
            runs = []
            for name, scale in (("a", 1.0), ("b", 2.0)):
                r = os.path.join(d, name)
                os.makedirs(r)
                om.write_analytic_csv(os.path.join(r, "analytic.csv"), om.Params(rho_s=1177.0, d=193e-6))
                write_profile(os.path.join(r, "profile_0000.csv"), 0.0, [(0.01, 9.0, 9.0, 0.58), (0.02, 9.0, None, 0)])
                write_profile(os.path.join(r, "profile_0001.csv"), 0.5001,
                              [(0.01, 1e-3 * scale, 1e-4 * scale, 0.58), (0.02, 3e-2 * scale, None, 0)])
                write_profile(os.path.join(r, "profile_0002.csv"), 1.0001,
                              [(0.01, 3e-3 * scale, None, 0.57), (0.02, 5e-2 * scale, None, 0)])
                runs.append(r)
            png, csv = os.path.join(d, "f.png"), os.path.join(d, "f.csv")
            out = subprocess.run([sys.executable, SCRIPT] + runs + ["--labels", "A", "B", "--from", "0.5", "--to",
                                 "1", "--out", png, "--csv", csv], capture_output=True, text=True)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertIn("A: 2 profiles", out.stdout)
            self.assertTrue(os.path.getsize(png) > 1000)
            rows = [line.strip().split(",") for line in open(csv)][1:]
            got = {(r[0], float(r[1])): (float(r[2]), float(r[3]), float(r[4])) for r in rows}
            uf, us, phi = got[("A", 0.01)]
            self.assertAlmostEqual(uf, 2e-3, places=9)  # mean of 1e-3 and 3e-3; the t = 0 profile is outside
            self.assertAlmostEqual(us, 1e-4, places=9)  # only one profile has u_s in that bin
            self.assertAlmostEqual(phi, 0.575, places=9)
            self.assertAlmostEqual(got[("B", 0.02)][0], 8e-2, places=9)
            bad = subprocess.run([sys.executable, SCRIPT, runs[0], "--from", "5", "--to", "6", "--out", png],
                                 capture_output=True, text=True)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("no profile between", bad.stderr + bad.stdout)


if __name__ == "__main__":
    unittest.main()
