// Dry granular column collapse (no fluid phase): runs to rest without instability, conserves mass exactly, and
// the runout stops growing.
#include <gtest/gtest.h>

#include <cstring>

#include "dry_collapse_problem.hpp"
#include "gransph/solver/granular_solver.hpp"

using namespace gransph;
using namespace gransph::problems;

TEST(DryCollapse, RunsToRest) {
  DryCollapseConfig c;
  auto s = build_dry_collapse(c);
  GranularSolver<Features<2, Phases::dry_granular>> solver(s.particles, s.domain, s.model, Numerics{}, s.alpha_av);
  const auto d0 = solver.diagnostics();
  double ke_max = 0, runout_06 = 0;
  while (solver.time() < 0.8) {
    solver.step();
    if (solver.steps() % 250 == 0) ke_max = std::max(ke_max, solver.diagnostics().kinetic_solid);
    if (runout_06 == 0 && solver.time() >= 0.6) {
      solver.refresh();
      runout_06 = dry_runout(solver.snapshot(), solver.solid_fraction(), c.dp, 0.3);
    }
  }
  solver.refresh();
  const auto d = solver.diagnostics();
  const double runout = dry_runout(solver.snapshot(), solver.solid_fraction(), c.dp, 0.3);
  std::printf("dry collapse: %llu steps, runout %.4f m ((x_f - a)/a = %.3f), KE/KE_max = %.3g, max|u| = %.3g m/s\n",
              static_cast<unsigned long long>(solver.steps()), runout, (runout - c.column_width) / c.column_width,
              d.kinetic_solid / ke_max, d.max_speed_solid);
  // Particle masses are constant; the double sum only changes with the summation order.
  EXPECT_NEAR(d.solid_volume, d0.solid_volume, 1e-12 * d0.solid_volume);
  EXPECT_GT(runout, 2 * c.column_width);       // it did collapse
  EXPECT_LT(runout, c.box_length);             // and stopped before the far wall
  EXPECT_NEAR(runout, runout_06, 2 * c.dp);    // the front has stopped
  EXPECT_LT(d.kinetic_solid, 2e-3 * ke_max);   // at rest, up to a slow creep of the surface layer
}

// The leapfrog (time.integrator = verlet) in the dry solver: the viscous and artificial-viscosity sums lagged by one
// step (GranularRates<2, false, true>, GranularVerletStep<2, false>). The collapse's runout after 0.5 s follows the
// midpoint scheme's (0.33995 against 0.33959 m, a tenth of dp, on the CPU) and the mass is exact.
TEST(DryCollapse, LeapfrogFollowsTheMidpointScheme) {
  DryCollapseConfig c;
  auto s = build_dry_collapse(c);
  Numerics lf;
  lf.integrator = TimeIntegrator::verlet;
  GranularSolver<Features<2, Phases::dry_granular>> mid(s.particles, s.domain, s.model, Numerics{}, s.alpha_av);
  GranularSolver<Features<2, Phases::dry_granular>> leap(s.particles, s.domain, s.model, lf, s.alpha_av);
  const auto d0 = leap.diagnostics();
  while (mid.time() < 0.5) mid.step();
  while (leap.time() < 0.5) leap.step();
  mid.refresh();
  leap.refresh();
  const double r_mid = dry_runout(mid.snapshot(), mid.solid_fraction(), c.dp, 0.3);
  const double r_leap = dry_runout(leap.snapshot(), leap.solid_fraction(), c.dp, 0.3);
  std::printf("dry collapse at 0.5 s: runout %.5f m (midpoint, %llu steps), %.5f m (leapfrog, %llu steps)\n", r_mid,
              static_cast<unsigned long long>(mid.steps()), r_leap, static_cast<unsigned long long>(leap.steps()));
  EXPECT_GT(r_leap, 2 * c.column_width);
  EXPECT_NEAR(r_leap, r_mid, 0.5 * c.dp);
  EXPECT_NEAR(double(leap.steps()), double(mid.steps()), 0.02 * double(mid.steps()));
  EXPECT_NEAR(leap.diagnostics().solid_volume, d0.solid_volume, 1e-12 * d0.solid_volume);
}

// The dry solver's time step chosen on the device (Numerics::dt_on_device: no sound speed, c = the solid wave speed)
// against the host's: the same dt at every step and the same state, through 400 steps of the collapse.
TEST(DryCollapse, DtOnDeviceGivesTheSameState) {
  DryCollapseConfig c;
  auto s = build_dry_collapse(c);
  Numerics with, without;
  with.dt_on_device = true;
  without.dt_on_device = false;
  GranularSolver<Features<2, Phases::dry_granular>> a(s.particles, s.domain, s.model, with, s.alpha_av);
  GranularSolver<Features<2, Phases::dry_granular>> b(s.particles, s.domain, s.model, without, s.alpha_av);
  for (int k = 0; k < 400; ++k) {
    a.step();
    b.step();
    ASSERT_EQ(a.dt(), b.dt()) << "step " << k;
    ASSERT_EQ(a.dt_limit(), b.dt_limit()) << "step " << k;
  }
  EXPECT_EQ(a.time(), b.time());
  const auto x = a.snapshot(), y = b.snapshot();
  ASSERT_EQ(x.pos.size(), y.pos.size());
  EXPECT_EQ(std::memcmp(x.pos.data(), y.pos.data(), x.pos.size() * sizeof(x.pos[0])), 0);
  EXPECT_EQ(std::memcmp(x.vel.data(), y.vel.data(), x.vel.size() * sizeof(x.vel[0])), 0);
  EXPECT_EQ(std::memcmp(x.rho.data(), y.rho.data(), x.rho.size() * sizeof(x.rho[0])), 0);
  EXPECT_GT(a.diagnostics().max_speed_solid, 1e-2);  // the column is moving
}
