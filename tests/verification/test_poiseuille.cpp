// Plane Poiseuille flow against the transient series solution (Morris et al. 1997).
#include <gtest/gtest.h>

#include "poiseuille_scene.hpp"

using namespace gransph;
using namespace gransph::problems;

namespace {
double run_error(PoiseuilleConfig c, double t_end, Numerics n = Numerics{}) {
  auto s = build_poiseuille(c);
  FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, n);
  while (solver.time() < t_end) solver.step();
  return poiseuille_l2_error(c, solver.snapshot(), solver.time());
}
}  // namespace

TEST(Poiseuille, SteadyProfileWithin1PercentAt40Particles) {
  PoiseuilleConfig c;
  c.particles_across = 40;
  const double err = run_error(c, 1.0);  // e^{-pi^2 nu t / L^2} ~ 5e-5: steady
  std::printf("Poiseuille steady L2 error (40 across): %.4g\n", err);
  EXPECT_LT(err, 0.01);
}

TEST(Poiseuille, TransientErrorDecreasesWithResolution) {
  double prev = 1e9;
  for (int n : {10, 20, 40}) {
    PoiseuilleConfig c;
    c.particles_across = n;
    const double err = run_error(c, 0.1);  // mid-transient: u is ~60% of steady
    std::printf("Poiseuille transient L2 error at t = 0.1 s, %d across: %.4g\n", n, err);
    EXPECT_LT(err, prev);
    prev = err;
  }
}

// The leapfrog with lagged dissipation (time.integrator = verlet) at the viscous limit that sets this channel's dt
// (lambda dt = O(1), where the plain leapfrog blew up within 17 steps in session 6): steady within 1 %. The lag is
// first order in the viscous term, so mid-transient its error is larger than the midpoint scheme's: measured at 20
// across 0.0095 against 0.0064 (1.49x) at the same viscous CFL, and 0.0079 (1.23x) at half of it, i.e. with the
// same number of rates evaluations as the midpoint scheme.
TEST(Poiseuille, VerletAtTheViscousLimit) {
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  PoiseuilleConfig c;
  c.particles_across = 40;
  const double steady = run_error(c, 1.0, n);
  c.particles_across = 20;
  const double transient = run_error(c, 0.1, n), transient_midpoint = run_error(c, 0.1);
  Numerics half = n;
  half.cfl_viscous = 0.5 * n.cfl_viscous;
  const double transient_half = run_error(c, 0.1, half);
  std::printf("Poiseuille, verlet: steady L2 %.4g (40 across); transient (20 across) %.4g, %.4g at half the viscous "
              "CFL, against midpoint %.4g\n", steady, transient, transient_half, transient_midpoint);
  EXPECT_LT(steady, 0.01);
  EXPECT_LT(transient, 1.6 * transient_midpoint);
  EXPECT_LT(transient_half, 1.35 * transient_midpoint);
}
