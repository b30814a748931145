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

struct NoSetup {
  template <class A, class B>
  void operator()(A&, B&) const {}
};

/// Runs the surge to 0.3 s with two numerics that must give the same state, for both wall models, and compares the
/// states bit for bit; `setup` adjusts the two solvers before the run, `check` adds the test's own expectations.
template <class Check, class Setup = NoSetup>
void expect_same_surge(Numerics with, Numerics without, Check check, Setup setup = {}) {
  for (WallModel wm : {WallModel::adami, WallModel::dynamic}) {
    DamBreakConfig c;
    c.dp = 0.05;
    c.wall_model = wm;
    auto s = build_dam_break(c);
    FluidSolver<FluidFeatures<2>> a(s.particles, s.domain, s.model, with);
    FluidSolver<FluidFeatures<2>> b(s.particles, s.domain, s.model, without);
    setup(a, b);
    while (a.time() < 0.3) {
      a.step();
      b.step();
    }
    // The pressures of the present state (the leapfrog's update may already have written them, FluidSolver::
    // set_records_in_update), as output sees them.
    a.refresh();
    b.refresh();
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

// Walls' rows with their fluid neighbours only (sph.wall_rows_fluid_only) against whole rows, one lane per particle
// and per wall: the same bits. With them, the Adami pass reads its candidates' records whole, without a type test
// (AdamiWallState::rows_fluid_only); with whole rows it tests the type first. The same pairs in the same order.
TEST(DamBreak, WallRowsFluidOnlyGiveTheSameState) {
  Numerics with, without;
  with.lanes = without.lanes = 1;
  with.wall_lanes = without.wall_lanes = 1;
  with.wall_rows_fluid_only = true;
  without.wall_rows_fluid_only = false;
  expect_same_surge(with, without, [](auto& a, auto&) { EXPECT_GT(a.neighbour_list_capacity(), index_t(20)); });
}

namespace {
/// Pairs closer than the support at the present positions that the solver's neighbour lists do not hold: the cell
/// walk (which tolerates twice the displacement the skin rule allows) finds every pair, and each must be in the row
/// of its first particle; a wall's row must hold its fluid neighbours (Numerics::wall_rows_fluid_only).
template <class Solver>
double pairs_missing_from_the_lists(Solver& s) {
  const NeighbourListView list = s.neighbour_list();
  if (!list.index) return -1;
  const auto v = s.store().view();
  const auto grid = s.grid();
  const index_t* cs = s.cell_start();
  const index_t* ce = s.cell_end();
  const real support = SmoothingKernel<2, real>(s.model().kernel, s.model().h).support();
  const real s2 = support * support;
  const index_t n = s.size();
  DeviceBuffer<double> missing(n);
  double* out = missing.data();
  parallel_for("test_pairs_missing", n, [=] GRANSPH_HD(index_t a) {
    const bool wall = v.type[a] != 0;
    const index_t* row = list.index + static_cast<std::size_t>(a) * list.capacity;
    double m = 0;
    for_each_neighbour(grid, cs, ce, v.pos, v.pos[a], s2, [&](index_t b, const Vec<2, real>&, real) {
      if (wall && v.type[b] != 0) return;
      bool found = false;
      for (index_t k = 0; k < list.count[a]; ++k) found = found || row[k] == b;
      if (!found) m += 1;
    });
    out[a] = m;
  });
  double total = 0;
  for (double m : missing.download()) total += m;
  return total;
}
}  // namespace

// The leapfrog evaluates its rates only at the positions the end-of-step check has just measured, so its skin rule
// needs no margin (Numerics::skin_margin_for: 0, against the midpoint scheme's 2 |u|max dt): checked at every step of
// the surge, with both wall models, that the lists hold every pair the rates pass then visits; and the rule rebuilds
// less often than the midpoint scheme's.
TEST(DamBreak, VerletListsHoldEveryPairWithoutAMargin) {
  for (WallModel wm : {WallModel::adami, WallModel::dynamic}) {
    DamBreakConfig c;
    c.dp = 0.05;
    c.wall_model = wm;
    auto s = build_dam_break(c);
    Numerics verlet;
    verlet.integrator = TimeIntegrator::verlet;
    ASSERT_EQ(verlet.skin_margin_for(verlet.integrator), 0.0);
    FluidSolver<FluidFeatures<2>> a(s.particles, s.domain, s.model, verlet);
    FluidSolver<FluidFeatures<2>> b(s.particles, s.domain, s.model, Numerics{});
    double missing = 0, worst = 0;  // worst: the largest displacement from the build's positions, over h skin
    std::uint64_t checked = 0;
    const double allowance = double(s.model.h) * verlet.cell_skin;
    while (a.time() < 0.6) {
      a.step();
      ASSERT_GT(a.neighbour_list_capacity(), index_t(0));
      if (a.neighbour_rebuild_due()) continue;  // the next step rebuilds first
      // The rows are complete while no particle is more than h skin from where the build saw it: the rule's promise
      // at the positions the next rates pass evaluates at (a too small margin breaks it before a pair is missed).
      const auto now = a.snapshot();
      const auto ref = a.neighbour_reference();
      for (std::size_t i = 0; i < ref.size(); ++i)
        worst = std::max(worst, std::sqrt(double(norm2(now.pos[i] - ref[i]))) / allowance);
      missing += pairs_missing_from_the_lists(a);
      ++checked;
    }
    while (b.time() < 0.6) b.step();
    std::printf("%s walls: %llu steps checked, largest displacement %.4f h skin, %g pairs missing; builds %llu of "
                "%llu steps (verlet), %llu of %llu (midpoint)\n",
                wm == WallModel::adami ? "adami" : "dynamic", static_cast<unsigned long long>(checked), worst, missing,
                static_cast<unsigned long long>(a.neighbour_builds()), static_cast<unsigned long long>(a.steps()),
                static_cast<unsigned long long>(b.neighbour_builds()), static_cast<unsigned long long>(b.steps()));
    EXPECT_EQ(missing, 0.0);
    EXPECT_LE(worst, 1.0);
    EXPECT_GT(worst, 0.5);  // the rule let the lists age well into the skin
    EXPECT_GT(checked, 100u);
    EXPECT_GT(a.neighbour_builds(), 3u);  // the surge moved the particles through the skin several times
    // Builds per step: fewer without the margin.
    EXPECT_LT(double(a.neighbour_builds()) / double(a.steps()), double(b.neighbour_builds()) / double(b.steps()));
  }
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

// The end-of-step reduction inside the update's kernel (Numerics::fused_end_reduction) against its own pass: the same
// watchdog, skin and speed maxima from the same values, so the same rebuild decisions, dt and bits, with both
// integrators and both wall models. The CPU runs the fused path as the GPU does (the step record is host memory).
TEST(DamBreak, FusedEndOfStepReductionGivesTheSameState) {
  for (TimeIntegrator integrator : {TimeIntegrator::midpoint, TimeIntegrator::verlet}) {
    Numerics with, without;
    with.integrator = without.integrator = integrator;
    with.dt_on_device = without.dt_on_device = true;
    with.fused_end_reduction = true;
    without.fused_end_reduction = false;
    expect_same_surge(with, without, [](auto& a, auto& b) {
      EXPECT_EQ(a.time(), b.time());
      EXPECT_EQ(a.dt(), b.dt());
      EXPECT_EQ(a.neighbour_builds(), b.neighbour_builds());
      EXPECT_GT(a.neighbour_builds(), 1u);
      EXPECT_GT(a.diagnostics().kinetic_energy, 1.0);
    });
  }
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

// The leapfrog's update also writes the fluid's pressures and records (and a dynamic wall's), so that the next
// evaluation skips its EosPressure pass unless a rebuild came between: the same bits as that pass, with both wall
// models, over rebuilds and the forward Euler steps.
TEST(DamBreak, RecordsWrittenByTheLeapfrogUpdateGiveTheSameState) {
  Numerics num;
  num.integrator = TimeIntegrator::verlet;
  expect_same_surge(
      num, num,
      [](auto& a, auto& b) {
        EXPECT_EQ(a.time(), b.time());
        // Many steps without a rebuild (where the pass is skipped) and several rebuilds (where it runs).
        EXPECT_GT(a.neighbour_builds(), 3u);
        EXPECT_GT(a.steps(), 4 * a.neighbour_builds());
        EXPECT_GT(a.diagnostics().kinetic_energy, 1.0);
      },
      [](auto&, auto& b) { b.set_records_in_update(false); });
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
