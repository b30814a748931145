// 2D dam break: runs to the end without instability, conserves mass exactly, dissipates mechanical energy, and the
// surge front reaches the far wall at about the time Martin & Moyce's data give.
#include <gtest/gtest.h>

#include <cstring>

#include "dam_break_scene.hpp"

using namespace gransph;
using namespace gransph::problems;

TEST(DamBreak, RunsStablyAndConservesMass) {
  DamBreakConfig c;
  c.dp = 0.05;
  auto s = build_dam_break(c);
  FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, Numerics{});
  const auto p0 = solver.snapshot();
  const double e0 = potential_energy(p0, c.g);
  const double m0 = solver.diagnostics().mass;
  double t_reach = -1;
  double max_energy_ratio = 0;
  int checks = 0;
  while (solver.time() < 2.0) {
    solver.step();
    if (solver.steps() % 200 == 0) {
      const auto p = solver.snapshot();
      const auto d = solver.diagnostics();
      const double e = potential_energy(p, c.g) + d.kinetic_energy;
      max_energy_ratio = std::max(max_energy_ratio, e / e0);
      if (t_reach < 0 && dam_break_front(p, c.dp) > c.tank_length - 2 * c.dp) t_reach = solver.time();
      ++checks;
    }
  }
  const auto d = solver.diagnostics();
  std::printf("dam break: %u particles, %llu steps, front reached the wall at t = %.3f s, max E/E0 = %.5f\n",
              solver.size(), static_cast<unsigned long long>(solver.steps()), t_reach, max_energy_ratio);
  EXPECT_GT(checks, 10);
  EXPECT_NEAR(d.mass, m0, 1e-12 * m0);  // constant particle masses: exact up to the summation order
  // Mechanical energy (referred to the floor) never exceeds its initial value beyond the weak compressibility.
  EXPECT_LT(max_energy_ratio, 1.005);
  // Front: Z = x/a = 4 (the far wall) at T = t sqrt(2g/a) ~ 3 in Martin & Moyce's n^2 = 2 data, i.e.
  // t ~ 0.68 s for a = 1 m; the front is sampled every 200 steps (~0.06 s), hence the wide window.
  EXPECT_GT(t_reach, 0.55);
  EXPECT_LT(t_reach, 0.85);
}

namespace {
template <class V>
bool same_bits(const V& u, const V& v) {
  return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0;
}

/// Runs the surge to 0.3 s with two numerics that must give the same state, for both wall models, and compares the
/// states bit for bit; `check` adds the test's own expectations on the two solvers.
template <class Check>
void expect_same_surge(Numerics with, Numerics without, Check check) {
  for (WallModel wm : {WallModel::adami, WallModel::dynamic}) {
    DamBreakConfig c;
    c.dp = 0.05;
    c.wall_model = wm;
    auto s = build_dam_break(c);
    FluidSolver<FluidFeatures<2>> a(s.particles, s.domain, s.model, with);
    FluidSolver<FluidFeatures<2>> b(s.particles, s.domain, s.model, without);
    while (a.time() < 0.3) {
      a.step();
      b.step();
    }
    const auto x = a.snapshot(), y = b.snapshot();
    EXPECT_TRUE(same_bits(x.pos, y.pos)) << (wm == WallModel::adami ? "adami" : "dynamic");
    EXPECT_TRUE(same_bits(x.vel, y.vel));
    EXPECT_TRUE(same_bits(x.rho, y.rho));
    EXPECT_TRUE(same_bits(x.pressure, y.pressure));
    EXPECT_GT(a.neighbour_builds(), 1u);
    check(a, b);
  }
}
}  // namespace

// The packed neighbour records (numerics.pair_records, kernels/pair_state.cuh) are copies of mass, density, pressure
// and velocity: the surge is the same to the bit with and without them, with Adami walls and with dynamic ones.
TEST(DamBreak, PairRecordsGiveTheSameState) {
  Numerics with, without;
  with.pair_records = true;
  without.pair_records = false;
  expect_same_surge(with, without, [](auto& a, auto& b) {
    EXPECT_TRUE(a.pair_records());
    EXPECT_FALSE(b.pair_records());
    EXPECT_GT(a.diagnostics().kinetic_energy, 1.0);  // the surge is moving
  });
}

// Verlet lists (sph.neighbour_list) against the cell walk, one lane per particle and per wall: the same bits (no
// periodic axis). With teams the lanes split a cell's candidates and a row's slots differently, so the partial sums
// differ by round-off.
TEST(DamBreak, NeighbourListGivesTheSameState) {
  Numerics with, without;
  with.lanes = without.lanes = 1;
  with.wall_lanes = without.wall_lanes = 1;
  with.neighbour_list = true;
  without.neighbour_list = false;
  expect_same_surge(with, without, [](auto& a, auto&) {
    EXPECT_GT(a.neighbour_list_capacity(), index_t(20));
  });
}

// The time step chosen on the device (Numerics::dt_on_device, one host round trip per step) against the host's: the
// same arithmetic in double, so the same dt at every step and the same bits, with both wall models.
TEST(DamBreak, DtOnDeviceGivesTheSameState) {
  Numerics with, without;
  with.dt_on_device = true;
  without.dt_on_device = false;
  expect_same_surge(with, without, [](auto& a, auto& b) {
    EXPECT_EQ(a.time(), b.time());  // every step's dt the same
    EXPECT_EQ(a.dt(), b.dt());
    EXPECT_EQ(a.dt_adaptive(), b.dt_adaptive());
    EXPECT_EQ(a.dt_limit(), b.dt_limit());
  });
}

// The leapfrog (time.integrator = verlet) keeps its level n - 1 and the lagged dissipative rates through the sorts;
// with it too, the dt chosen on the device and the packed records leave the surge the same to the bit.
TEST(DamBreak, VerletDtOnDeviceAndPairRecordsGiveTheSameState) {
  Numerics with, without;
  with.integrator = without.integrator = TimeIntegrator::verlet;
  with.dt_on_device = true;
  without.dt_on_device = false;
  without.pair_records = false;
  expect_same_surge(with, without, [](auto& a, auto& b) {
    EXPECT_TRUE(a.leapfrog());
    EXPECT_EQ(a.time(), b.time());
    EXPECT_GT(a.diagnostics().kinetic_energy, 1.0);
  });
}

// One rates evaluation per step against two: the leapfrog's surge follows the midpoint scheme's (front within half a
// particle spacing at 0.2, 0.4 and 0.6 s), conserves mass exactly and does not create energy, with both wall models.
TEST(DamBreak, VerletFollowsTheMidpointSurge) {
  for (WallModel wm : {WallModel::adami, WallModel::dynamic}) {
    DamBreakConfig c;
    c.dp = 0.05;
    c.wall_model = wm;
    auto s = build_dam_break(c);
    Numerics verlet;
    verlet.integrator = TimeIntegrator::verlet;
    FluidSolver<FluidFeatures<2>> a(s.particles, s.domain, s.model, Numerics{});
    FluidSolver<FluidFeatures<2>> b(s.particles, s.domain, s.model, verlet);
    const double e0 = potential_energy(a.snapshot(), c.g), m0 = b.diagnostics().mass;
    double max_energy_ratio = 0;
    for (double t : {0.2, 0.4, 0.6}) {
      while (a.time() < t) a.step();
      while (b.time() < t) {
        b.step();
        if (b.steps() % 50 == 0)
          max_energy_ratio =
              std::max(max_energy_ratio, (potential_energy(b.snapshot(), c.g) + b.diagnostics().kinetic_energy) / e0);
      }
      const double fa = dam_break_front(a.snapshot(), c.dp), fb = dam_break_front(b.snapshot(), c.dp);
      std::printf("%s walls, t = %.1f s: front %.4f m (midpoint, %llu steps), %.4f m (verlet, %llu steps)\n",
                  wm == WallModel::adami ? "adami" : "dynamic", t, fa, static_cast<unsigned long long>(a.steps()), fb,
                  static_cast<unsigned long long>(b.steps()));
      EXPECT_NEAR(fb, fa, 0.5 * c.dp) << "t = " << t;  // measured: within 0.01 dp
    }
    EXPECT_NEAR(b.diagnostics().mass, m0, 1e-12 * m0);
    EXPECT_LT(max_energy_ratio, 1.005);
  }
}
