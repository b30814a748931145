// Dry granular column collapse (no fluid phase): runs to rest without instability, conserves mass exactly, and
// the runout stops growing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

// The lagged strain rate (time.lagged_strain, on by default with the leapfrog) in the dry solver: its rates pass sums
// the grains' velocity gradient with the strain pass's terms in the same order (GranularRates<2, false, true, 1>), so
// at a moving state (300 leapfrog steps, the cells rebuilt at every step so that a solver made from the snapshot walks
// the same neighbours in the same order) the closures from those sums equal the strain pass's to the bit away from
// the walls, and within 1e-3 next to them.
TEST(DryCollapse, LaggedStrainClosuresEqualTheStrainPass) {
  DryCollapseConfig c;
  auto s = build_dry_collapse(c);
  using Dry = GranularSolver<Features<2, Phases::dry_granular>>;
  Numerics lag;
  lag.integrator = TimeIntegrator::verlet;
  lag.rebuild_every_step = true;
  Dry a(s.particles, s.domain, s.model, lag, s.alpha_av);
  ASSERT_TRUE(a.lagged_strain());  // by default with the leapfrog
  for (int k = 0; k < 300; ++k) a.step();
  Numerics plain = lag;
  plain.lagged_strain = 0;
  Dry b(a.snapshot(), s.domain, s.model, plain, s.alpha_av);
  ASSERT_FALSE(b.lagged_strain());
  b.refresh();
  a.refresh();
  a.lag_strain_of_last_evaluation();
  a.refresh();
  const auto ha = a.snapshot(), hb = b.snapshot();
  ASSERT_EQ(ha.size(), hb.size());
  auto by_id = [](const HostParticles<2>& h, const std::vector<real>& v) {
    std::vector<real> r(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      r[h.id[i]] = h.type[i] == static_cast<std::uint8_t>(ParticleType::wall) ? real(0) : v[i];
    return r;
  };
  // Next to the walls the two differ a little: in a dry scene GranularWallsB rewrites the walls' rho~ after the strain
  // pass, so the strain pass weighs a wall neighbour with the last evaluation's wall volume and the rates pass with
  // this one's (measured: 76 of the 400 sheared particles, by at most 1e-4 relative). Everywhere else: the same bits.
  auto compare = [&](const std::vector<real>& x, const std::vector<real>& y, const char* what) {
    int same = 0, n = 0;
    double worst = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i] == 0 && y[i] == 0) continue;
      ++n;
      same += x[i] == y[i];
      worst = std::max(worst, std::fabs(double(x[i]) - double(y[i])) / std::max(1e-30, std::fabs(double(y[i]))));
    }
    std::printf("%s: %d of %d the same to the bit, the largest relative difference %.3g\n", what, same, n, worst);
    EXPECT_GT(n, 100) << what;
    EXPECT_GE(same, 3 * n / 4) << what;
    EXPECT_LT(worst, 1e-3) << what;
  };
  const auto ga = by_id(ha, a.shear_rate()), gb = by_id(hb, b.shear_rate());
  compare(ga, gb, "shear rate");
  compare(by_id(ha, a.solid_pressure()), by_id(hb, b.solid_pressure()), "solid pressure");
  compare(by_id(ha, a.solid_viscosity()), by_id(hb, b.solid_viscosity()), "solid viscosity");
  EXPECT_GT(*std::max_element(ga.begin(), ga.end()), real(1));  // the grains are sheared
  a.step();
  b.step();
  EXPECT_NEAR(a.dt(), b.dt(), 1e-3 * b.dt());
}

// The dry solver's time step chosen on the device (Numerics::dt_on_device: no sound speed, c = the solid wave speed)
// against the host's: the same dt at every step and the same state, through 400 steps of the collapse.

// time.lagged_strain in a dry scene: the walls' passes A and B in one walk (kernels::GranularWalls) give the same bits
// as the two passes through 300 steps with re-sorts; the dry walls' solid pressure and rho~ come from pass B's sums.
TEST(DryCollapse, LaggedStrainWallsInOnePassGiveTheSameState) {
  DryCollapseConfig c;
  auto s = build_dry_collapse(c);
  using Dry = GranularSolver<Features<2, Phases::dry_granular>>;
  Numerics lag;
  lag.integrator = TimeIntegrator::verlet;
  lag.rebuild_every_step = true;
  Dry a(s.particles, s.domain, s.model, lag, s.alpha_av);
  Dry b(s.particles, s.domain, s.model, lag, s.alpha_av);
  ASSERT_TRUE(a.lagged_strain());
  b.set_walls_in_one_pass(false);
  for (int k = 0; k < 300; ++k) {
    a.step();
    b.step();
  }
  a.refresh();
  b.refresh();
  const auto ha = a.snapshot(), hb = b.snapshot();
  ASSERT_EQ(ha.size(), hb.size());
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  EXPECT_TRUE(same(ha.pos, hb.pos));
  EXPECT_TRUE(same(ha.vel, hb.vel));
  EXPECT_TRUE(same(ha.rho, hb.rho));
  EXPECT_TRUE(same(a.solid_pressure(), b.solid_pressure()));
  double wall_ps_max = 0;
  const auto ps = a.solid_pressure();
  for (std::size_t i = 0; i < ha.size(); ++i)
    if (ha.type[i] == static_cast<std::uint8_t>(ParticleType::wall)) wall_ps_max = std::max(wall_ps_max, double(ps[i]));
  EXPECT_GT(wall_ps_max, 0.0);  // the walls carry the grains' weight
  double moved = 0;
  for (std::size_t i = 0; i < ha.size(); ++i) moved = std::max(moved, double(norm(ha.vel[i])));
  EXPECT_GT(moved, 1e-3);  // the collapse has started
}
// The dt chosen on the device against the host's: the same dt at every step and the same bits. With the end-of-step
// check of each step in the next one's dt reduction (Numerics::end_check_in_dt, the default) only the rebuild
// decision lags, so it is compared where the lists are rebuilt at every step.
TEST(DryCollapse, DtOnDeviceGivesTheSameState) {
  for (bool end_in_dt : {false, true}) {
    DryCollapseConfig c;
    auto s = build_dry_collapse(c);
    Numerics with, without;
    with.dt_on_device = true;
    without.dt_on_device = false;
    with.end_check_in_dt = end_in_dt;
    with.rebuild_every_step = without.rebuild_every_step = end_in_dt;
    GranularSolver<Features<2, Phases::dry_granular>> a(s.particles, s.domain, s.model, with, s.alpha_av);
    GranularSolver<Features<2, Phases::dry_granular>> b(s.particles, s.domain, s.model, without, s.alpha_av);
    for (int k = 0; k < 400; ++k) {
      a.step();
      b.step();
      ASSERT_EQ(a.dt(), b.dt()) << "step " << k << ", end check in dt " << end_in_dt;
      ASSERT_EQ(a.dt_limit(), b.dt_limit()) << "step " << k << ", end check in dt " << end_in_dt;
    }
    EXPECT_EQ(a.end_check_deferred(), end_in_dt);
    EXPECT_EQ(a.time(), b.time());
    const auto x = a.snapshot(), y = b.snapshot();
    ASSERT_EQ(x.pos.size(), y.pos.size());
    EXPECT_EQ(std::memcmp(x.pos.data(), y.pos.data(), x.pos.size() * sizeof(x.pos[0])), 0) << end_in_dt;
    EXPECT_EQ(std::memcmp(x.vel.data(), y.vel.data(), x.vel.size() * sizeof(x.vel[0])), 0) << end_in_dt;
    EXPECT_EQ(std::memcmp(x.rho.data(), y.rho.data(), x.rho.size() * sizeof(x.rho[0])), 0) << end_in_dt;
    EXPECT_GT(a.diagnostics().max_speed_solid, 1e-2);  // the column is moving
  }
}
