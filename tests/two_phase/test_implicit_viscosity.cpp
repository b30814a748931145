// The backward-Euler solid (and fluid) viscosity (kernels/two_phase_implicit_viscosity.cuh, docs/numerics.md). A fully periodic
// box of mixture at uniform phi_s = 0.58 (above phi_*, so p_s > 0 and, at the tiny shear rates used, nu_s = nu_max
// everywhere) carries a solid shear wave u_s = U0 + A sin(k y) x; the fluid is at rest, gravity is off.
//  * One implicit solve at 240x the explicit viscous limit damps the wave by 1 / (1 + dt nu k^2) (the backward-Euler
//    factor of the continuous operator, to the SPH Laplacian's error), keeps the mean U0 (the operator conserves the
//    grain momentum), leaves u_y at zero, and converges.
//  * Full steps of the explicit and the implicit scheme at the same small dt give the same solid velocities.
//  * With the implicit scheme nu_s no longer limits the adaptive dt.
//  * The same for the fluid's viscous term (fluid.viscous_scheme = implicit): a fluid shear wave.
#include <gtest/gtest.h>

#include <cmath>

#include "gransph/solver/granular_scene.hpp"
#include "gransph/solver/granular_solver.hpp"

using namespace gransph;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kN = 20;          // particles per side (one wavelength)
constexpr double kDp = 1e-3;    // spacing [m]
constexpr double kU0 = 2e-6;    // mean solid velocity [m/s]
constexpr double kA = 1e-6;     // wave amplitude [m/s]
using Feat = Features<2, Phases::two_phase>;

GranularScene<2> shear_box(double nu_max, bool implicit, double nu_f = 1.2e-5, bool implicit_fluid = false,
                           double amplitude = kA, double mean = kU0) {
  GranularMaterial mat;
  mat.nu_f = nu_f;
  mat.implicit_fluid_viscosity = implicit_fluid;
  mat.c1K = 0;
  mat.c3 = 0;  // no collisional pressure: with a large nu_f its shear-rate stiffness would set the step
  mat.Cs = 0;
  mat.nu_max = nu_max;
  mat.implicit_viscosity = implicit;
  mat.implicit_tolerance = 1e-6;
  GranularScene<2> s;
  s.model = make_granular_model<2>(mat, 1.3 * kDp, kDp, 0.0, KernelType::wendland_c2);
  const double L = kN * kDp;
  s.domain.lo = Vec<2, real>{{0, 0}};
  s.domain.hi = Vec<2, real>{{real(L), real(L)}};
  s.domain.periodic = 3u;
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      const Vec<2, real> x{{real((i + 0.5) * kDp), real((j + 0.5) * kDp)}};
      add_two_phase_particle<2>(s.particles, x, kDp * kDp, real(0.58), real(1000));
      const real u = real(mean + amplitude * std::sin(2 * kPi * x[1] / L));
      s.particles.vel_s.back()[0] = u;
      if (implicit_fluid) s.particles.vel.back()[0] = u;
    }
  return s;
}

/// Mean and sine amplitude of u_s,x over y, and the largest |u_s,y|.
struct Wave {
  double mean = 0, amp = 0, uy = 0;
};
Wave measure(const HostParticles<2>& h, bool fluid = false) {
  Wave w;
  const double L = kN * kDp;
  const std::size_t n = h.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& u = fluid ? h.vel[i] : h.vel_s[i];
    w.mean += u[0] / double(n);
    w.amp += 2 * u[0] * std::sin(2 * kPi * h.pos[i][1] / L) / double(n);
    w.uy = std::max(w.uy, std::fabs(double(u[1])));
  }
  return w;
}

}  // namespace

TEST(ImplicitViscosity, ShearWaveDampsByTheBackwardEulerFactor) {
  const double nu = 1.0, k = 2 * kPi / (kN * kDp);
  const double dt = 5.0 / (nu * k * k);  // dt nu k^2 = 5
  const double explicit_limit = 0.125 * (1.3 * kDp) * (1.3 * kDp) / nu;
  ASSERT_GT(dt / explicit_limit, 200.0);
  auto s = shear_box(nu, true);
  GranularSolver<Feat> solver(s.particles, s.domain, s.model, Numerics{});
  solver.refresh();  // viscosities and ghosts of the initial state
  solver.implicit_viscosity_solve<false>(real(dt));
  const Wave w = measure(solver.snapshot());
  const double expected = kA / (1 + dt * nu * k * k);
  std::printf("shear wave, dt = %.3g s (%.0fx the explicit limit): amplitude %.4g (backward Euler %.4g), mean %.6g "
              "(%.6g), CG %d iterations, residual %.2g\n",
              dt, dt / explicit_limit, w.amp, expected, w.mean, kU0, solver.implicit_iterations(),
              solver.implicit_max_residual());
  EXPECT_NEAR(w.amp / expected, 1.0, 0.05);
  EXPECT_NEAR(w.mean / kU0, 1.0, 1e-4);  // grain momentum: the operator only exchanges it between particles
  EXPECT_LT(w.uy, 1e-3 * kA);
  EXPECT_GT(solver.implicit_iterations(), 0);
  EXPECT_LE(solver.implicit_max_residual(), 1e-5);
}

TEST(ImplicitViscosity, FluidShearWaveDampsByTheBackwardEulerFactor) {
  const double nu = 0.01, k = 2 * kPi / (kN * kDp);
  const double dt = 5.0 / (nu * k * k);
  auto s = shear_box(0.085, false, nu, true);
  GranularSolver<Feat> solver(s.particles, s.domain, s.model, Numerics{});
  solver.refresh();
  const Wave solid0 = measure(solver.snapshot());
  solver.implicit_viscosity_solve<true>(real(dt));
  const auto h = solver.snapshot();
  const Wave w = measure(h, true), solid = measure(h);
  const double expected = kA / (1 + dt * nu * k * k);
  std::printf("fluid shear wave, dt nu k^2 = 5: amplitude %.4g (backward Euler %.4g), mean %.6g (%.6g), CG %d\n", w.amp,
              expected, w.mean, kU0, solver.implicit_iterations());
  EXPECT_NEAR(w.amp / expected, 1.0, 0.05);
  EXPECT_NEAR(w.mean / kU0, 1.0, 1e-4);  // fluid momentum
  EXPECT_LT(w.uy, 1e-3 * kA);
  EXPECT_EQ(solid.amp, solid0.amp);  // the grains (phi_s = 0.58 everywhere) are not touched by the fluid solve
}

TEST(ImplicitViscosity, MatchesTheExplicitSchemeAtASmallStep) {
  const double nu = 0.01, k = 2 * kPi / (kN * kDp);
  Numerics num;
  num.fixed_dt = 0.1 * 0.125 * (1.3 * kDp) * (1.3 * kDp) / nu;  // a tenth of the explicit limit
  const double t_end = 0.5 / (nu * k * k);
  Wave w[2];
  for (int implicit = 0; implicit < 2; ++implicit) {
    auto s = shear_box(nu, implicit == 1);
    GranularSolver<Feat> solver(s.particles, s.domain, s.model, num);
    while (solver.time() < t_end) solver.step();
    w[implicit] = measure(solver.snapshot());
    std::printf("%s: %llu steps, amplitude %.5g of %.3g (pure diffusion exp(-nu k^2 t) %.4g), mean %.6g\n",
                implicit ? "implicit" : "explicit", (unsigned long long)solver.steps(), w[implicit].amp, kA,
                kA * std::exp(-0.5), w[implicit].mean);
  }
  ASSERT_LT(w[0].amp, 0.9 * kA);  // the wave did decay
  EXPECT_NEAR(w[1].amp / w[0].amp, 1.0, 0.01);
  EXPECT_NEAR(w[1].mean / w[0].mean, 1.0, 1e-3);
}

TEST(ImplicitViscosity, FluidMatchesTheExplicitSchemeAtASmallStep) {
  const double nu = 0.01, k = 2 * kPi / (kN * kDp);
  Numerics num;
  num.fixed_dt = 0.1 * 0.125 * (1.3 * kDp) * (1.3 * kDp) / nu;
  const double t_end = 0.5 / (nu * k * k);
  Wave w[2];
  for (int implicit = 0; implicit < 2; ++implicit) {
    auto s = shear_box(0.085, true, nu, true);  // the solid implicit in both: only the fluid's scheme differs
    s.model.implicit_fluid_viscosity = implicit == 1;
    GranularSolver<Feat> solver(s.particles, s.domain, s.model, num);
    while (solver.time() < t_end) solver.step();
    w[implicit] = measure(solver.snapshot(), true);
    std::printf("fluid %s: %llu steps, amplitude %.5g of %.3g\n", implicit ? "implicit" : "explicit",
                (unsigned long long)solver.steps(), w[implicit].amp, kA);
  }
  ASSERT_LT(w[0].amp, 0.9 * kA);
  EXPECT_NEAR(w[1].amp / w[0].amp, 1.0, 0.01);
}

TEST(ImplicitViscosity, SolidViscosityNoLongerLimitsTheTimeStep) {
  for (int implicit = 0; implicit < 2; ++implicit) {
    auto s = shear_box(1.0, implicit == 1);
    GranularSolver<Feat> solver(s.particles, s.domain, s.model, Numerics{});
    solver.step();
    if (implicit) EXPECT_NE(solver.dt_limit(), DtLimit::viscous);
    else EXPECT_EQ(solver.dt_limit(), DtLimit::viscous);
  }
}

TEST(ImplicitViscosity, DryScenesRefuseIt) {
  auto s = shear_box(1.0, true);
  for (auto& v : s.particles.vel_s) v = Vec<2, real>::zero();
  s.particles.vel_s.clear();
  s.particles.solid_volume.clear();
  EXPECT_THROW((GranularSolver<Features<2, Phases::dry_granular>>(s.particles, s.domain, s.model, Numerics{})),
               std::invalid_argument);
}

// The CG scalars stay on the device and the host reads the stop flag only now and then (the GPU default): the
// iterations queued past the stop must do nothing, so every read interval gives the same bits and iteration counts.
TEST(ImplicitViscosity, LazyStopReadsGiveTheSameIterates) {
  const int intervals[3] = {1, 7, -1};  // every iteration, every 7th, the GPU's adaptive reads
  HostParticles<2> h[3];
  std::uint64_t total[3], queued[3];
  for (int c = 0; c < 3; ++c) {
    auto s = shear_box(1.0, true);
    GranularSolver<Feat> solver(s.particles, s.domain, s.model, Numerics{});
    solver.set_implicit_read_interval(intervals[c]);
    for (int i = 0; i < 12; ++i) solver.step();
    h[c] = solver.snapshot();
    total[c] = solver.implicit_iterations_total();
    queued[c] = solver.implicit_iterations_queued();
    std::printf("read interval %d: %llu CG iterations in 12 steps (%llu queued), last solve %d\n", intervals[c],
                (unsigned long long)total[c], (unsigned long long)queued[c], solver.implicit_iterations());
  }
  ASSERT_GT(total[0], 12u * 3u);  // several iterations a solve
  EXPECT_EQ(queued[0], total[0]);
  EXPECT_GT(queued[1], total[1]);  // iterations were queued past the stop: they must have done nothing
  for (int c = 1; c < 3; ++c) {
    EXPECT_EQ(total[c], total[0]);
    for (std::size_t i = 0; i < h[0].size(); ++i) {
      ASSERT_EQ(h[0].vel_s[i][0], h[c].vel_s[i][0]) << "particle " << i << ", interval " << intervals[c];
      ASSERT_EQ(h[0].vel_s[i][1], h[c].vel_s[i][1]) << "particle " << i << ", interval " << intervals[c];
    }
  }
}

// The operator's couplings stored by the setup pass (an ELL table) against the neighbour search in every iteration,
// and a table too small for most particles (they fall back to the search): the same bits, solid and fluid solves.
TEST(ImplicitViscosity, StoredCouplingsGiveTheSameIterates) {
  const index_t capacities[3] = {0, 40, 3};
  for (int fluid = 0; fluid < 2; ++fluid) {
    HostParticles<2> h[3];
    std::uint64_t total[3];
    for (int c = 0; c < 3; ++c) {
      auto s = fluid ? shear_box(0.085, true, 0.01, true) : shear_box(1.0, true);
      GranularSolver<Feat> solver(s.particles, s.domain, s.model, Numerics{});
      solver.set_implicit_stored_couplings(capacities[c]);
      for (int i = 0; i < 12; ++i) solver.step();
      EXPECT_EQ(solver.implicit_stored_couplings(), capacities[c]);  // the table was there (or not) as asked
      h[c] = solver.snapshot();
      total[c] = solver.implicit_iterations_total();
    }
    std::printf("%s: %llu CG iterations in 12 steps with every capacity\n", fluid ? "fluid and solid" : "solid",
                (unsigned long long)total[0]);
    ASSERT_GT(total[0], 12u);
    for (int c = 1; c < 3; ++c) {
      EXPECT_EQ(total[c], total[0]);
      for (std::size_t i = 0; i < h[0].size(); ++i)
        for (int k = 0; k < 2; ++k) {
          ASSERT_EQ(h[0].vel_s[i][k], h[c].vel_s[i][k]) << "particle " << i << ", capacity " << capacities[c];
          ASSERT_EQ(h[0].vel[i][k], h[c].vel[i][k]) << "particle " << i << ", capacity " << capacities[c];
        }
    }
  }
}

// Grains at rest: b = 0 and u = 0 is the solution, so with every read interval the solve ends before its first
// iteration and leaves the velocities as they were, also when a read interval queues iterations past the stop.
TEST(ImplicitViscosity, ASolutionAtTheStartTakesNoIteration) {
  for (int interval : {1, 6, -1}) {
    auto s = shear_box(1.0, true, 1.2e-5, false, 0.0, 0.0);
    GranularSolver<Feat> solver(s.particles, s.domain, s.model, Numerics{});
    solver.set_implicit_read_interval(interval);
    solver.refresh();
    const auto before = solver.snapshot();
    const double nu = 1.0, k = 2 * kPi / (kN * kDp);
    solver.implicit_viscosity_solve<false>(real(5.0 / (nu * k * k)));
    const auto after = solver.snapshot();
    EXPECT_EQ(solver.implicit_iterations(), 0) << "interval " << interval;
    if (interval == 6) EXPECT_EQ(solver.implicit_iterations_queued(), 6u);  // queued, and they did nothing
    for (std::size_t i = 0; i < before.size(); ++i) {
      ASSERT_EQ(before.vel_s[i][0], after.vel_s[i][0]) << "particle " << i << ", interval " << interval;
      ASSERT_EQ(before.vel_s[i][1], after.vel_s[i][1]) << "particle " << i << ", interval " << interval;
    }
  }
}

// At the iteration limit the solve stops, with either read policy, and the run fails naming the limit.
TEST(ImplicitViscosity, IterationLimitStopsTheRunWithAClearMessage) {
  for (int interval : {1, 5, -1}) {
    auto s = shear_box(1.0, true);
    s.model.implicit_max_iterations = 2;
    s.model.implicit_tolerance = real(1e-7);
    GranularSolver<Feat> solver(s.particles, s.domain, s.model, Numerics{});
    solver.set_implicit_read_interval(interval);
    solver.refresh();
    const double nu = 1.0, k = 2 * kPi / (kN * kDp);
    try {
      solver.implicit_viscosity_solve<false>(real(5.0 / (nu * k * k)));
      ADD_FAILURE() << "no error after 2 iterations";
    } catch (const NumericalError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("after 2 conjugate-gradient iterations"), std::string::npos) << m;
      EXPECT_NE(m.find("rheology.implicit_max_iterations = 2"), std::string::npos) << m;
    }
    EXPECT_EQ(solver.implicit_iterations(), 2);
  }
}
