// Hydrostatic tank in 2D and 3D: after settling, p against rho0 g (H - z) within 2 % (relative L2) and no
// spurious motion (max speed under 1 % of sqrt(g H)).
#include <gtest/gtest.h>

#include "hydrostatic_scene.hpp"
#include "gransph/solver/problem.hpp"

using namespace gransph;
using namespace gransph::problems;

namespace {
template <int D>
void settle_and_check(HydrostaticConfig c, double t_end, Numerics n = Numerics{}) {
  auto s = build_hydrostatic<D>(c);
  FluidSolver<FluidFeatures<D>> solver(s.particles, s.domain, s.model, n);
  const auto d0 = solver.diagnostics();
  while (solver.time() < t_end) solver.step();
  const auto d = solver.diagnostics();
  solver.probe({});  // refresh pressures on the final state
  const auto snap = solver.snapshot();
  const double err = hydrostatic_pressure_error<D>(c, snap);
  const double vref = std::sqrt(c.g * c.depth);
  std::printf("hydrostatic %dD: %u particles, %llu steps, L2(p) = %.4g, max|u|/sqrt(gH) = %.4g\n", D, solver.size(),
              static_cast<unsigned long long>(solver.steps()), err, d.max_speed / vref);
  EXPECT_LT(err, 0.02);
  EXPECT_LT(d.max_speed, 0.01 * vref);
  EXPECT_NEAR(d.mass, d0.mass, 1e-12 * d0.mass);  // constant particle masses: exact up to the summation order
}
}  // namespace

TEST(Hydrostatic, Tank2D) {
  HydrostaticConfig c;
  c.particles_deep = 30;
  settle_and_check<2>(c, 1.5);
}

TEST(Hydrostatic, Tank3D) {
  HydrostaticConfig c;
  c.depth = 0.2;
  c.width = 0.1;
  c.particles_deep = 12;
  settle_and_check<3>(c, 0.6);
}

// The one-evaluation leapfrog (time.integrator = verlet): the same bounds as the midpoint scheme, with Adami and with
// dynamic walls (the CPU, float: L2(p) 0.0046 against 0.0044 at 3 s in the problem's default tank).
TEST(Hydrostatic, Tank2DVerlet) {
  HydrostaticConfig c;
  c.particles_deep = 30;
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  settle_and_check<2>(c, 1.5, n);
  c.wall_model = WallModel::dynamic;
  settle_and_check<2>(c, 1.5, n);
}

TEST(Hydrostatic, Tank2DDynamicBoundaryParticles) {
  // The optional wall model: fixed particles that solve continuity and the EOS (Crespo et al. 2007).
  HydrostaticConfig c;
  c.particles_deep = 30;
  c.wall_model = WallModel::dynamic;
  settle_and_check<2>(c, 1.5);
}

// With a fixed dt the adaptive limit is only reported, so evaluating it every 16 steps instead of every step
// (time.fixed_dt_check_interval) leaves the state bit-identical, and the reported estimate is that of the last check
// step.
TEST(Hydrostatic, FixedDtCheckIntervalLeavesTheStateUnchanged) {
  HydrostaticConfig c;
  c.particles_deep = 12;
  auto s = build_hydrostatic<2>(c);
  Numerics every, sparse;
  every.fixed_dt = sparse.fixed_dt = 1e-4;
  every.fixed_dt_check_interval = 1;
  sparse.fixed_dt_check_interval = 16;
  FluidSolver<FluidFeatures<2>> a(s.particles, s.domain, s.model, every), b(s.particles, s.domain, s.model, sparse);
  double dt_adaptive_at_check = 0;
  for (int k = 0; k < 40; ++k) {
    a.step();
    b.step();
    if (k == 32) dt_adaptive_at_check = a.dt_adaptive();  // step index 32 is b's last check step
  }
  const auto sa = a.snapshot(), sb = b.snapshot();
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    for (int d = 0; d < 2; ++d) {
      ASSERT_EQ(sa.pos[i][d], sb.pos[i][d]) << "particle " << i;
      ASSERT_EQ(sa.vel[i][d], sb.vel[i][d]) << "particle " << i;
    }
    ASSERT_EQ(sa.rho[i], sb.rho[i]) << "particle " << i;
  }
  EXPECT_EQ(b.dt(), 1e-4);
  EXPECT_EQ(b.dt_limit(), DtLimit::fixed);
  EXPECT_GT(dt_adaptive_at_check, 0.0);
  EXPECT_EQ(b.dt_adaptive(), dt_adaptive_at_check);
  std::printf("fixed dt 1e-4: dt_adaptive %.6g (reported from step 32 with interval 16, %.6g every step)\n",
              b.dt_adaptive(), a.dt_adaptive());
}

// time.lagged_strain lags the strain-rate closures of granular scenes: "auto" (the default) leaves a single-phase scene
// alone with either integrator, "on" is refused by name (also with the midpoint scheme, where validate() would point
// at the integrator instead); numerics_from maps auto/on/off to -1/1/0.
TEST(Hydrostatic, LaggedStrainIsRefusedBySinglePhaseScenes) {
  ParamSet p;
  declare_engine_parameters(p, 1.0, 0.1, 1.3);
  EXPECT_EQ(numerics_from(p).lagged_strain, -1);
  p.set_string("time.lagged_strain", "on");
  EXPECT_EQ(numerics_from(p).lagged_strain, 1);
  p.set_string("time.lagged_strain", "off");
  EXPECT_EQ(numerics_from(p).lagged_strain, 0);
  HydrostaticConfig c;
  c.particles_deep = 12;
  auto s = build_hydrostatic<2>(c);
  for (const TimeIntegrator ti : {TimeIntegrator::midpoint, TimeIntegrator::verlet}) {
    Numerics n;
    n.integrator = ti;
    EXPECT_NO_THROW((FluidSolver<FluidFeatures<2>>(s.particles, s.domain, s.model, n)));  // auto
    n.lagged_strain = 1;
    try {
      FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, n);
      ADD_FAILURE() << "a single-phase scene accepted time.lagged_strain = on";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("time.lagged_strain applies to granular scenes"), std::string::npos)
          << e.what();
    }
  }
}

// Threads per particle must be a power of two: numerics_from refuses anything else and names the parameter.
TEST(Hydrostatic, LaneCountsMustBePowersOfTwo) {
  ParamSet p;
  declare_engine_parameters(p, 1.0, 0.1, 1.3);
  EXPECT_EQ(numerics_from(p).lanes, 0);  // auto: resolved by the solver from the particle count
  EXPECT_EQ(numerics_from(p).wall_lanes, 8);
  EXPECT_EQ(numerics_from(p).wall_list, -1);
  // The measured defaults (docs/performance.md, fast path steps 3-4).
  EXPECT_EQ(auto_lanes(27840, 2), 4);
  EXPECT_EQ(auto_lanes(108090, 2), 2);
  EXPECT_EQ(auto_lanes(1379293, 2), 2);
  EXPECT_EQ(auto_lanes(6744090, 2), 1);
  EXPECT_EQ(auto_lanes(1379293, 3), 4);  // 3D, ~256 neighbours: SPHERIC's fastest (session 18)
  // The 2D granular leapfrog's own rule (session 23): 1 lane from 65 536 particles with the lagged strain, from
  // 131 072 without it, else 2; the midpoint scheme and 3D keep auto_lanes' 2D rule.
  EXPECT_EQ(auto_granular_lanes(27840, 2, true, true), 2);
  EXPECT_EQ(auto_granular_lanes(108090, 2, true, true), 1);
  EXPECT_EQ(auto_granular_lanes(108090, 2, true, false), 2);
  EXPECT_EQ(auto_granular_lanes(221000, 2, true, false), 1);
  EXPECT_EQ(auto_granular_lanes(27840, 2, false, false), 4);
  EXPECT_EQ(auto_granular_lanes(278400, 3, true, true), 2);
  // The leapfrog's Euler interval by scene (time.verlet_euler_interval 0), or as given.
  EXPECT_EQ(numerics_from(p).verlet_euler_interval, 0);
  EXPECT_EQ(Numerics{}.euler_interval_for(false), 40);
  EXPECT_EQ(Numerics{}.euler_interval_for(true), 4);
  Numerics given;
  given.verlet_euler_interval = 7;
  EXPECT_EQ(given.euler_interval_for(true), 7);
  given.integrator = TimeIntegrator::verlet;
  given.verlet_euler_interval = -1;  // both solvers' constructors call validate()
  EXPECT_THROW(given.validate(), std::invalid_argument);
  EXPECT_EQ(auto_lanes(27840, 3), 4);
  EXPECT_EQ(auto_lanes(6744090, 3), 1);
  EXPECT_TRUE(auto_wall_list(108090, 3000));
  EXPECT_FALSE(auto_wall_list(1379293, 560000));
  Numerics n;
  resolve_teams(n, 27840, 1000, 2);
  EXPECT_EQ(n.lanes, 4);
  EXPECT_EQ(n.wall_list, 1);
  n.lanes = 1;
  n.wall_list = 0;
  resolve_teams(n, 27840, 1000, 2);  // explicit choices are kept
  EXPECT_EQ(n.lanes, 1);
  EXPECT_EQ(n.wall_list, 0);
  p.set_string("gpu.wall_list", "off");
  EXPECT_EQ(numerics_from(p).wall_list, 0);
  p.set_int("gpu.lanes", 4);
  EXPECT_EQ(numerics_from(p).lanes, 4);
  for (const char* key : {"gpu.lanes", "gpu.wall_lanes"}) {
    ParamSet q;
    declare_engine_parameters(q, 1.0, 0.1, 1.3);
    q.set_int(key, 6);
    try {
      numerics_from(q);
      ADD_FAILURE() << key << " = 6 accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// Adami walls above a free surface: the extrapolation's hydrostatic term makes their pressure negative, and the
// pressure term then pulls the surface water up the wall (a corner that never comes to rest). With
// Numerics::wall_no_tension (wall.no_tension, on for open tanks) no wall particle's pressure falls below the
// background, and the tank still matches rho0 g (H - z); without it the tension is there (so this test can fail).
TEST(Hydrostatic, WallsAboveTheSurfaceDoNotPull) {
  HydrostaticConfig c;
  c.particles_deep = 16;
  auto s = build_hydrostatic<2>(c);
  double min_wall_p[2] = {0, 0}, err[2] = {0, 0};
  for (int clip = 0; clip < 2; ++clip) {
    Numerics n;
    n.wall_no_tension = clip == 1;
    FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, n);
    while (solver.time() < 0.5) solver.step();
    solver.probe({});
    const auto snap = solver.snapshot();
    double mp = 1e30;
    for (std::size_t i = 0; i < snap.size(); ++i)
      if (snap.type[i] == static_cast<std::uint8_t>(ParticleType::wall)) mp = std::min(mp, double(snap.pressure[i]));
    min_wall_p[clip] = mp;
    err[clip] = hydrostatic_pressure_error<2>(c, snap);
  }
  std::printf("walls above the surface: lowest wall pressure %.4g Pa without the floor, %.4g Pa with it; L2(p) %.4g / "
              "%.4g\n", min_wall_p[0], min_wall_p[1], err[0], err[1]);
  const double dp_head = c.rho0 * c.g * c.dp();  // one particle row of water
  EXPECT_LT(min_wall_p[0], -0.5 * dp_head);  // the tension the floor removes
  EXPECT_GE(min_wall_p[1], 0.0);
  EXPECT_LT(err[1], 0.02);
}

// Float round-off of the state updates: a step u dt below half the ulp of x (6e-8 m for x in [0.5, 1) m) or dt drho
// below half the ulp of rho (6e-5 kg/m^3) is lost, so in float the slow flow of a tank at rest stands still in x while
// its density random-walks, and the spurious motion grew with the distance from the origin and as dt fell (before the
// compensated updates, at 1 s: kinetic energy 8e-6 at the origin with dt 1e-4 s, 6e-3 J/m 2 m away with dt 1e-5 s).
// With the Kahan carries (HostParticles::pos_carry, rho_carry) it is the same for any offset and step.
namespace {
void expect_spurious_motion_independent_of_offset_and_step(TimeIntegrator integrator) {
  double ke[2] = {0, 0};
  const double shift[2] = {0.0, 2.0}, dts[2] = {1e-4, 1e-5};
  for (int k = 0; k < 2; ++k) {
    HydrostaticConfig c;
    c.particles_deep = 16;
    auto s = build_hydrostatic<2>(c);
    for (auto& x : s.particles.pos) x[0] += real(shift[k]);
    s.domain.lo[0] += real(shift[k]);
    s.domain.hi[0] += real(shift[k]);
    Numerics n;
    n.fixed_dt = dts[k];
    n.integrator = integrator;
    FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, n);
    while (solver.time() < 0.4) solver.step();
    ke[k] = solver.diagnostics().kinetic_energy;
    std::printf("tank shifted by %.0f m, dt %.0e s: %llu steps, kinetic energy %.4g J/m\n", shift[k], dts[k],
                static_cast<unsigned long long>(solver.steps()), ke[k]);
  }
  EXPECT_LT(ke[1], 1.5 * ke[0]);
  EXPECT_GT(ke[1], ke[0] / 1.5);
}
}  // namespace

TEST(Hydrostatic, SpuriousMotionIndependentOfOffsetAndTimeStep) {
  expect_spurious_motion_independent_of_offset_and_step(TimeIntegrator::midpoint);
}

// The leapfrog keeps a Kahan carry per parity chain of rho (kernels/verlet_integrate.cuh) and one for the positions,
// so its spurious motion does not grow with the offset or as dt falls either.
TEST(Hydrostatic, SpuriousMotionIndependentOfOffsetAndTimeStepVerlet) {
  expect_spurious_motion_independent_of_offset_and_step(TimeIntegrator::verlet);
}
