// A submerged bed initialised in the static state of §5.2 stays static (dilatancy off): after settling the solid
// pressure is linear, (rho_s - rho_f) g (h - z), within 2 % (relative L2), the speeds are negligible, the fluid mass is
// exact and the solid volume is conserved to round-off. With dilatancy on, the outcome depends on the strain-rate
// floor (docs/model.md): noise-level strain rates trigger the contraction term of (3.16) in this loose bed.
#include <gtest/gtest.h>

#include "gransph/solver/granular_solver.hpp"
#include "static_bed_problem.hpp"

using namespace gransph;
using namespace gransph::problems;

namespace {
struct Result {
  double l2, uf, us, dm, dphi;
};
template <int D = 2>
Result settle(StaticBedConfig c, double t_end, std::uint64_t max_steps = ~std::uint64_t(0), Numerics n = Numerics{}) {
  auto s = build_static_bed<D>(c);
  GranularSolver<Features<D, Phases::two_phase, false, true>> solver(s.particles, s.domain, s.model, n);
  const auto d0 = solver.diagnostics();
  while (solver.time() < t_end && solver.steps() < max_steps) solver.step();
  solver.refresh();
  const auto d = solver.diagnostics();
  Result r;
  r.l2 = static_bed_pressure_error(c, solver.snapshot(), solver.solid_pressure());
  r.uf = d.max_speed_fluid;
  r.us = d.max_speed_solid;
  r.dm = d.fluid_mass - d0.fluid_mass;
  r.dphi = (d.solid_volume - d0.solid_volume) / d0.solid_volume;
  std::printf("static bed %dD (c1K = %g, floor %g 1/s): %llu steps, L2(p_s) = %.4g, max|u_f| = %.3g m/s, "
              "max|u_s| = %.3g m/s, solid volume change %.3g\n",
              D, c.material.c1K, c.material.gammadot_floor, static_cast<unsigned long long>(solver.steps()), r.l2, r.uf,
              r.us, r.dphi);
  return r;
}
// Float: the compensated Phi update keeps it at ~1e-9 (without it the settling bed lost 8e-5 in these 14 859 steps).
const double kSolidVolumeTol = sizeof(real) == 4 ? 1e-7 : 1e-10;
}  // namespace

TEST(StaticBed, StaysStaticWithDilatancyOff) {
  StaticBedConfig c;
  const auto r = settle(c, 0.3);
  EXPECT_LT(r.l2, 0.02);
  EXPECT_LT(r.uf, 1e-3);  // 1 mm/s, against sqrt(g d) = 47 mm/s and sqrt(g h) = 0.6 m/s
  EXPECT_LT(r.us, 1e-3);
  EXPECT_LT(std::fabs(r.dm), 1e-12 * (c.water_depth * c.columns * c.dp * c.material.rho_f));
  EXPECT_LT(std::fabs(r.dphi), kSolidVolumeTol);
}

// The same bed in 3D (periodic in x and y): the same static state, kept as well, with the same conservation. A small
// bed (10 x 10 columns of 8 bed + 4 water particles) and 400 steps keep it cheap; against the 2D bed of the same
// spacing and heights after the same steps, the p_s error is of the same size (3D has ~3x the neighbours).
TEST(StaticBed, StaysStaticIn3D) {
  StaticBedConfig c;
  c.bed_height = 0.02;
  c.water_depth = 0.03;
  c.columns = 10;
  c.rows = 10;
  const auto r3 = settle<3>(c, 1.0, 400);
  const auto r2 = settle<2>(c, 1.0, 400);
  EXPECT_LT(r3.l2, 0.02);
  EXPECT_LT(r3.l2, 2 * r2.l2 + 0.002);
  EXPECT_LT(r3.uf, 1e-3);
  EXPECT_LT(r3.us, 1e-3);
  EXPECT_LT(std::fabs(r3.dm), 1e-12 * (c.water_depth * c.columns * c.rows * c.dp * c.dp * c.material.rho_f));
  EXPECT_LT(std::fabs(r3.dphi), kSolidVolumeTol);
}

namespace {
/// Mean x velocities of the bed's grain-bearing particles (phi_s > 0.3) after `t_end` s of the bed inclined by
/// `degrees` (gravity tilted; the mean pressure gradient -rho_f g_x keeps the water hydrostatic, so only the grains'
/// buoyant weight drives anything and friction holds it) with the implicit solid viscosity.
struct InclinedBed {
  double uf = 0, us = 0, dt = 0;
};
InclinedBed hold_inclined_bed(bool drag_in_solve, double degrees, double t_end) {
  StaticBedConfig c;
  c.material.implicit_viscosity = true;
  c.material.nu_max = 10;
  c.material.implicit_drag_coupling = drag_in_solve;
  auto s = build_static_bed<2>(c);
  const double th = degrees * 3.14159265358979323846 / 180;
  s.model.gravity = Vec<2, real>{{real(c.g * std::sin(th)), real(-c.g * std::cos(th))}};
  s.model.mean_pressure_gradient[0] = real(-c.material.rho_f * c.g * std::sin(th));
  GranularSolver<Features<2, Phases::two_phase, false, true>> solver(s.particles, s.domain, s.model, Numerics{});
  while (solver.time() < t_end) solver.step();
  solver.refresh();
  const auto h = solver.snapshot();
  const auto phi = solver.solid_fraction();
  InclinedBed r;
  int n = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (h.type[i] != 0 || !(phi[i] > 0.3)) continue;
    r.uf += h.vel[i][0];
    r.us += h.vel_s[i][0];
    ++n;
  }
  r.uf /= n;
  r.us /= n;
  r.dt = solver.dt();
  std::printf("inclined bed (%g deg), drag %s the implicit solve: %llu steps, dt %.3g s, bed mean u_f,x %.3g m/s, "
              "u_s,x %.3g m/s\n", degrees, drag_in_solve ? "in" : "before", (unsigned long long)solver.steps(), r.dt,
              r.uf, r.us);
  return r;
}
}  // namespace

// A bed held by friction on a 5 degree slope (far below the friction angle): with the drag applied before the
// implicit solid viscosity (the scheme up to session 13), each step hands the water its share of the grains'
// down-slope drive before friction stops the grains, so the pore water seeps down-slope through the grains at
// ~ dt g' sin(theta) (the 6 mm deposit's spurious seepage, docs/stability.md). Solved together
// (rheology.drag_in_solve, the default), the water moves with the grains: no seepage. (Both still creep together,
// ~2e-5 m/s in these 0.05 s: the start from the unsheared lattice and the regularised law, not this coupling.)
TEST(StaticBed, InclinedBedHeldByFrictionKeepsItsPoreWaterStill) {
  const auto before = hold_inclined_bed(false, 5.0, 0.05);
  const auto joint = hold_inclined_bed(true, 5.0, 0.05);
  const double drive = joint.dt * 9.81 * std::sin(5.0 * 3.14159265358979323846 / 180) * (1 - 1000.0 / 2500.0);
  const double seep_before = before.uf - before.us, seep_joint = joint.uf - joint.us;
  std::printf("seepage u_f - u_s: %.3g m/s before, %.3g m/s in the solve; dt g' sin(theta) = %.3g m/s\n", seep_before,
              seep_joint, drive);
  EXPECT_GT(seep_before, 0.5 * drive);  // the splitting's seepage is there to be removed
  EXPECT_LT(std::fabs(seep_joint), 0.05 * seep_before);
}

TEST(StaticBed, DilatancyOnStaysStaticAboveTheNoiseFloor) {
  StaticBedConfig c;
  c.material.c1K = 2.5;  // the loose column's values
  c.material.c2 = 0.1;
  c.material.gammadot_floor = 0.1;
  const auto r = settle(c, 0.15);
  EXPECT_LT(r.l2, 0.02);
  EXPECT_LT(r.us, 1e-3);
}

TEST(StaticBed, DilatancyOnWithoutFloorLiquefiesTheLooseBed) {
  // phi_s ~ 0.544 < phi_c ~ 0.58: (3.16) is contractant and, with c2 = 0.1, I_d^c2 stays O(0.1) even at noise-level
  // strain rates (~1e-2 1/s), so p_s^e collapses: the documented reason for the floor.
  StaticBedConfig c;
  c.material.c1K = 2.5;
  c.material.c2 = 0.1;
  c.material.gammadot_floor = 0;
  const auto r = settle(c, 0.1);
  EXPECT_GT(r.l2, 0.5);
}

// The solid pair flux (kernels::solid_pair_flux): a particle without grains gives none, a nearly empty one gives in
// proportion, and both sides of a pair always book opposite amounts (the solid volume is conserved exactly).
TEST(SolidPairFlux, EmptyDonorGivesNothingAndThePairStaysAntisymmetric) {
  using kernels::solid_pair_flux;
  const real lim = real(1e-3), c = real(3e-12);  // c > 0: a gives to b
  EXPECT_EQ(solid_pair_flux(c, real(0), real(0.5), lim), real(0));
  EXPECT_EQ(solid_pair_flux(-c, real(0.5), real(0), lim), real(0));  // the same pair seen from b
  EXPECT_EQ(solid_pair_flux(c, real(0.5), real(0), lim), -c);       // a full donor gives the central flux
  EXPECT_EQ(solid_pair_flux(-c, real(0), real(0.5), lim), c);
  EXPECT_NEAR(solid_pair_flux(c, real(2.5e-4), real(0.5), lim), -0.25 * c, 1e-6 * c);
  EXPECT_EQ(solid_pair_flux(c, real(0), real(0.5), real(0)), -c);   // limiter off: plain central flux
  for (int k = 0; k < 200; ++k) {
    const real pa = real(k % 7) * real(3e-4), pb = real(k % 5) * real(4e-4), ck = real(k - 100) * real(1e-13);
    EXPECT_EQ(solid_pair_flux(ck, pa, pb, lim), -solid_pair_flux(-ck, pb, pa, lim)) << k;
  }
}

// The leapfrog (time.integrator = verlet, kernels/two_phase_verlet.cuh) keeps the static bed as the midpoint scheme
// does, with the same conservation: the same bed, the same 0.3 s.
TEST(StaticBed, LeapfrogStaysStatic) {
  StaticBedConfig c;
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  const auto r = settle(c, 0.3, ~std::uint64_t(0), n);
  EXPECT_LT(r.l2, 0.02);
  EXPECT_LT(r.uf, 1e-3);
  EXPECT_LT(r.us, 1e-3);
  EXPECT_LT(std::fabs(r.dm), 1e-12 * (c.water_depth * c.columns * c.dp * c.material.rho_f));
  EXPECT_LT(std::fabs(r.dphi), kSolidVolumeTol);
}

// The leapfrog lags the dissipative rates by a step, which an implicit viscosity solve after the step cannot join:
// the solver refuses the combination by name.
TEST(StaticBed, LeapfrogRefusesTheImplicitViscosity) {
  for (bool fluid : {false, true}) {
    StaticBedConfig c;
    c.material.nu_max = 10;
    auto s = build_static_bed<2>(c);
    (fluid ? s.model.implicit_fluid_viscosity : s.model.implicit_viscosity) = true;
    Numerics n;
    n.integrator = TimeIntegrator::verlet;
    try {
      GranularSolver<Features<2, Phases::two_phase, false, true>> solver(s.particles, s.domain, s.model, n);
      ADD_FAILURE() << "the two-phase solver accepted time.integrator = verlet with the implicit "
                    << (fluid ? "fluid" : "solid") << " viscosity";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("time.integrator = verlet needs the explicit viscous schemes"),
                std::string::npos)
          << e.what();
    }
  }
}

// The dt's maxima count mixture particles only: a wall's slot keeps the squared solid wave speed that a mixture
// particle left there before a re-sort (the closures skip walls), and it must not set the dt. Before the fix the wall
// below gave its stale 1e6 m^2/s^2.
TEST(StaticBed, DtMaximaSkipWallSlots) {
  using Solver = GranularSolver<Features<2, Phases::two_phase, false, true>>;
  std::vector<Vec<2, real>> pos(2), vel(2), vel_s(2), acc(2), acc_s(2);
  std::vector<real> rho(2, real(1000)), mass(2, real(1e-3)), pressure(2, real(0)), phi_s{real(0.55), real(0)},
      rho_f(2, real(1000)), eta_f(2, real(0.012)), nu_dt(2, real(0)), sound2{real(4), real(1e6)};
  std::vector<std::uint8_t> type{static_cast<std::uint8_t>(ParticleType::fluid),
                                 static_cast<std::uint8_t>(ParticleType::wall)};
  vel[0][0] = real(0.1);
  vel[1][0] = real(5);  // a wall's velocity does not count either
  ParticleView<2> p{};
  p.n = 2;
  p.pos = pos.data();
  p.vel = vel.data();
  p.rho = rho.data();
  p.mass = mass.data();
  p.pressure = pressure.data();
  p.type = type.data();
  p.acc = acc.data();
  p.vel_s = vel_s.data();
  kernels::GranularView<2> g{};
  g.phi_s = phi_s.data();
  g.rho_f = rho_f.data();
  g.eta_f = eta_f.data();
  g.sound2 = sound2.data();
  g.nu_dt = nu_dt.data();
  g.acc_s = acc_s.data();
  const Solver::DtMaxima f{p, g, real(2500), false};
  const auto m = MaxOf<4>()(f(0), f(1));
  EXPECT_DOUBLE_EQ(m.v[3], 4.0);  // the mixture particle's, not the wall slot's 1e6
  EXPECT_NEAR(m.v[0], 0.01, 1e-8);
  const auto w = f(1);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(w.v[k], 0.0) << k;
}
