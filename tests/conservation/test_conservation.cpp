// Conservation: total mass is exact (constant particle masses, no particle lost); total momentum in a fully
// periodic box is conserved to round-off (the pressure, viscous and artificial-viscosity pair terms are
// antisymmetric); a run resumed from a checkpoint is bit-for-bit identical to the uninterrupted run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include <unistd.h>

#include "gransph/solver/particle_io.hpp"
#include "gransph/solver/scene.hpp"

using namespace gransph;

namespace {

template <int D>
Scene<D> periodic_box(int n_per_axis, unsigned seed) {
  Scene<D> s;
  const double L = 1.0, dp = L / n_per_axis;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Vec<D, double> lo = Vec<D, double>::zero(), hi = Vec<D, double>::filled(L);
  for_each_lattice_point<D>(lo, hi, dp, [&](const Vec<D, double>& x) {
    Vec<D, real> v, xp = to_real(x);
    for (int a = 0; a < D; ++a) {
      v[a] = real(0.1 * u(rng));
      xp[a] += real(0.1 * dp * u(rng));  // off-lattice, so the pair forces do not cancel trivially
    }
    s.particles.add(xp, v, real(1000 * (1 + 0.01 * u(rng))), real(1000 * std::pow(dp, D)), ParticleType::fluid);
  });
  for (int a = 0; a < D; ++a) {
    s.domain.lo[a] = 0;
    s.domain.hi[a] = real(L);
  }
  s.domain.periodic = (1u << D) - 1;
  auto& M = s.model;
  M.eos = TaitEos::make(1000, 10, 7);
  M.nu = real(1e-3);
  M.alpha_av = real(0.1);
  M.delta = real(0.1);
  M.delta_hydrostatic = false;
  M.gravity = Vec<D, real>::zero();
  M.body_force = Vec<D, real>::zero();
  M.wall_model = WallModel::adami;
  M.kernel = KernelType::wendland_c2;
  M.h = real(1.5 * dp);
  return s;
}

template <int D>
void check_momentum(int n, int steps) {
  auto s = periodic_box<D>(n, 7);
  FluidSolver<FluidFeatures<D>> solver(s.particles, s.domain, s.model, Numerics{});
  const auto d0 = solver.diagnostics();
  double scale = 0;  // sum m |u|: the size round-off is measured against
  for (std::size_t i = 0; i < s.particles.size(); ++i) scale += s.particles.mass[i] * norm(s.particles.vel[i]);
  for (int k = 0; k < steps; ++k) solver.step();
  const auto d = solver.diagnostics();
  const double eps = sizeof(real) == 4 ? 1e-5 : 1e-12;
  for (int a = 0; a < D; ++a) {
    std::printf("%dD momentum[%d]: %.9e -> %.9e (scale %.3e)\n", D, a, d0.momentum[a], d.momentum[a], scale);
    EXPECT_NEAR(d.momentum[a], d0.momentum[a], eps * scale);
  }
  EXPECT_NEAR(d.mass, d0.mass, 1e-12 * d0.mass);
  // The flow did change: the check is not vacuous.
  EXPECT_NE(d.kinetic_energy, d0.kinetic_energy);
}

}  // namespace

TEST(Conservation, MomentumPeriodicBox2D) { check_momentum<2>(30, 200); }
TEST(Conservation, MomentumPeriodicBox3D) { check_momentum<3>(10, 60); }

// Every step is a deterministic function of the saved state (unique sort keys, fixed summation order, no atomics,
// order-independent max reductions), so this holds on the GPU backend too.
TEST(Conservation, RestartIsBitIdentical) {
  namespace fs = std::filesystem;
  auto s = periodic_box<2>(20, 3);
  using Solver = FluidSolver<FluidFeatures<2>>;
  Solver a(s.particles, s.domain, s.model, Numerics{});
  for (int k = 0; k < 50; ++k) a.step();
  // Checkpoint through the real I/O layer, then continue both the original and a restored copy.
  const fs::path dir = fs::temp_directory_path() / ("gransph_restart_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  FrameFields<2> f;
  f.p = a.snapshot();
  make_field_views(f);
  add_checkpoint_field_views(f);  // the Kahan carries, as the driver writes them
  // The neighbour lists are kept between steps (skin check), so the checkpoint carries their reference positions.
  const auto ref = a.neighbour_reference();
  f.views.push_back(io::make_field("neighbour_reference_position", &ref[0][0], ref.size(), 2, "m"));
  io::write_checkpoint(dir / "ck.h5",
                       io::CheckpointHeader{kCheckpointFormatVersion, "test", "0", real_type_name(), 2, a.time(),
                                            a.steps(), a.dt(), a.size(), "{}"},
                       f.views);
  const auto ck = io::read_checkpoint(dir / "ck.h5");
  Solver b(particles_from_checkpoint<2>(ck), s.domain, s.model, Numerics{});
  b.set_clock(ck.header.time, ck.header.step, ck.header.dt);
  b.restore_neighbour_reference(vectors_from_checkpoint<2>(ck, "neighbour_reference_position"));
  EXPECT_LT(a.neighbour_builds(), 50u) << "the skin check should have skipped most rebuilds";
  for (int k = 0; k < 50; ++k) {
    a.step();
    b.step();
  }
  const auto pa = a.snapshot(), pb = b.snapshot();
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ(a.time(), b.time());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    ASSERT_EQ(pa.id[i], pb.id[i]);
    for (int d = 0; d < 2; ++d) {
      ASSERT_EQ(pa.pos[i][d], pb.pos[i][d]) << "particle " << pa.id[i];
      ASSERT_EQ(pa.vel[i][d], pb.vel[i][d]) << "particle " << pa.id[i];
    }
    ASSERT_EQ(pa.rho[i], pb.rho[i]);
  }
  fs::remove_all(dir);
}

// The skin check skips most rebuilds (the particle order and so the summation order then differ from rebuilding
// every step) but must not change the answer beyond round-off growth: the same flow with both strategies.
TEST(Conservation, SkinRebuildMatchesRebuildEveryStep) {
  auto s = periodic_box<2>(20, 5);
  using Solver = FluidSolver<FluidFeatures<2>>;
  Numerics always;
  always.rebuild_every_step = true;
  Solver a(s.particles, s.domain, s.model, Numerics{}), b(s.particles, s.domain, s.model, always);
  const int steps = 100;
  for (int k = 0; k < steps; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(b.neighbour_builds(), std::uint64_t(steps));
  EXPECT_LT(a.neighbour_builds(), std::uint64_t(steps / 4));
  EXPECT_GT(a.neighbour_builds(), 1u) << "the particles moved more than the skin: the check must have rebuilt";
  auto pa = a.snapshot(), pb = b.snapshot();
  std::vector<Vec<2, real>> xa(pa.size()), xb(pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    xa[pa.id[i]] = pa.pos[i];
    xb[pb.id[i]] = pb.pos[i];
  }
  double worst = 0;
  for (std::size_t i = 0; i < xa.size(); ++i) worst = std::max(worst, double(norm(s.domain.displacement(xa[i], xb[i]))));
  const double dp = 1.0 / 20;
  std::printf("skin: %llu rebuilds in %d steps; max position difference to rebuilding every step: %.3e dp\n",
              static_cast<unsigned long long>(a.neighbour_builds()), steps, worst / dp);
  EXPECT_LT(worst, (sizeof(real) == 4 ? 1e-4 : 1e-10) * dp);
}

// The watchdog's speed bound: a particle faster than the sound speed stops the run with a message that names it,
// although every value is still finite.
TEST(Conservation, WatchdogStopsSupersonicParticle) {
  auto s = periodic_box<2>(20, 11);
  s.particles.vel[7][0] = real(3 * s.model.eos.c0);
  FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, Numerics{});
  try {
    solver.step();
    FAIL() << "no NumericalError for a particle at 3 c0";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("above the sound speed"), std::string::npos) << m;
    EXPECT_NE(m.find("particle id 7"), std::string::npos) << m;
  }
  // At 0.5 c0 the same scene runs.
  auto ok = periodic_box<2>(20, 11);
  ok.particles.vel[7][0] = real(0.5 * ok.model.eos.c0);
  FluidSolver<FluidFeatures<2>> fine(ok.particles, ok.domain, ok.model, Numerics{});
  EXPECT_NO_THROW(fine.step());
}

/// The message of the NumericalError that one step of `solver` must throw ("" and a test failure if none).
template <class S>
std::string step_failure(S& solver) {
  try {
    solver.step();
  } catch (const NumericalError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the step threw no NumericalError";
  return "";
}

// A time step that collapses below numerics.dt_min stops the run at the step's start, whether the dt is chosen on the
// host or on the device (Numerics::dt_on_device: the stages then skip and the host reports it at the end of the
// step): the same message, naming the active limit, and the state, the time and the step count unchanged.
TEST(Conservation, TimeStepCollapseStopsTheRunAtTheStepsStart) {
  std::string messages[2];
  for (bool on_device : {false, true}) {
    auto s = periodic_box<2>(20, 17);
    Numerics num;
    num.dt_on_device = on_device;
    num.dt_min = 1.0;  // far above any acoustic dt of this box
    FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, num);
    const auto before = solver.snapshot();
    messages[on_device] = step_failure(solver);
    EXPECT_NE(messages[on_device].find("time step collapsed"), std::string::npos) << messages[on_device];
    EXPECT_NE(messages[on_device].find("active limit: acoustic CFL"), std::string::npos) << messages[on_device];
    EXPECT_EQ(solver.steps(), 0u);
    EXPECT_EQ(solver.time(), 0.0);
    const auto after = solver.snapshot();  // re-sorted by the step's neighbour build: compare particle by id
    ASSERT_EQ(after.pos.size(), before.pos.size());
    std::vector<std::size_t> at(before.id.size());
    for (std::size_t i = 0; i < before.id.size(); ++i) at[before.id[i]] = i;
    for (std::size_t j = 0; j < after.id.size(); ++j) {
      const std::size_t i = at[after.id[j]];
      ASSERT_EQ(std::memcmp(&after.pos[j], &before.pos[i], sizeof(before.pos[i])), 0) << "particle " << after.id[j];
      ASSERT_EQ(std::memcmp(&after.vel[j], &before.vel[i], sizeof(before.vel[i])), 0) << "particle " << after.id[j];
      ASSERT_EQ(std::memcmp(&after.rho[j], &before.rho[i], sizeof(before.rho[i])), 0) << "particle " << after.id[j];
    }
  }
  EXPECT_EQ(messages[0], messages[1]);
}

// A non-finite time step (a NaN speed reaches the dt reduction before the watchdog sees it) stops the step the same
// way on both paths: "collapsed to nan", the state of the step's start.
TEST(Conservation, NonFiniteTimeStepStopsBothWays) {
  std::string messages[2];
  for (bool on_device : {false, true}) {
    auto s = periodic_box<2>(20, 19);
    s.particles.vel[4][0] = std::numeric_limits<real>::quiet_NaN();
    Numerics num;
    num.dt_on_device = on_device;
    FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, num);
    messages[on_device] = step_failure(solver);
    EXPECT_NE(messages[on_device].find("time step collapsed to nan"), std::string::npos) << messages[on_device];
    EXPECT_EQ(solver.steps(), 0u);
    EXPECT_EQ(solver.time(), 0.0);
  }
  EXPECT_EQ(messages[0], messages[1]);
}

// A granular scene's acoustic limit takes max(c0, solid wave speed); a NaN wave speed must not drop out of it
// (std::max(c0, NaN) is c0), so that the dt is NaN and the run stops at the step's start, as for a NaN speed.
TEST(Conservation, NanSolidWaveSpeedMakesTheTimeStepNan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(granular_wave_speed(40.0, 3.0), 40.0);
  EXPECT_EQ(granular_wave_speed(40.0, 55.0), 55.0);
  EXPECT_EQ(granular_wave_speed(0.0, 3.0), 3.0);  // dry scenes: c0 = 0
  EXPECT_TRUE(std::isnan(granular_wave_speed(40.0, nan)));
  const DtRule rule{0.25, 0.25, 0.125, 0.0, 1e-12};  // CFLs, no fixed dt, dt_min
  const TimeStepChoice finite = time_step_limits(rule, 1e-3, granular_wave_speed(40.0, 3.0), 0.1, 1.0, 1e-3);
  EXPECT_FALSE(time_step_collapsed(rule, finite));
  const TimeStepChoice bad = time_step_limits(rule, 1e-3, granular_wave_speed(40.0, nan), 0.1, 1.0, 1e-3);
  EXPECT_TRUE(std::isnan(bad.dt));
  EXPECT_TRUE(time_step_collapsed(rule, bad));
}

/// Writes a record's collapsed flag and its maxima (|u|^2, |a|^2, nu, solid wave speed^2; end check passed) on the
/// device, for the test below.
struct SetRecord {
  StepRecord<4>* rec;
  int collapsed;
  GRANSPH_HD void operator()(index_t) const {
    rec->collapsed = collapsed;
    const double m[4] = {0.01, 1.0, 1e-3, 9.0};
    for (int k = 0; k < 4; ++k) {
      rec->dt_maxima.v[k] = m[k];
      rec->end.v[k] = 0;
    }
  }
};

// A step launched before the record of the step before was read (GranularSolver::advance with launch-ahead) is held
// when that step collapsed or was held (`previous`), whatever its own dt: the state then stays the one the host
// reports the failure with. Its own limits are kept in the record; the host reads it back by post() and collect(),
// or by collect() after mark() where the choice wrote it into host memory itself (mirror).
TEST(Conservation, DeviceStepChoiceHoldsAStepAfterAHeldOne) {
  StepRecordBuffer<4> rec;
  const DtRule rule{0.25, 0.25, 0.125, 0.0, 1e-12};
  auto choose = [&](int previous_collapsed, bool with_previous) {
    parallel_for("set_previous", 1, SetRecord{rec.data(0), previous_collapsed});
    parallel_for("set_this", 1, SetRecord{rec.data(1), 0});
    ChooseStepOnDevice<4> c{rec.data(1), rule, 1e-3, 40.0, 0.0};
    c.hold_on_failed_end = true;
    c.speed_bound2 = 1600.0;
    c.previous = with_previous ? rec.data(0) : nullptr;
    parallel_for("choose", 1, c);
    rec.post(1);
    return rec.collect(1);
  };
  const StepRecord<4> ok = choose(0, true);
  EXPECT_EQ(ok.collapsed, 0);
  EXPECT_EQ(ok.dt, time_step_limits(rule, 1e-3, 40.0, 0.1, 1.0, 1e-3).dt);
  for (int before : {1, 2, 3}) {
    const StepRecord<4> r = choose(before, true);
    EXPECT_EQ(r.collapsed, 3) << before;
    EXPECT_EQ(r.dt, ok.dt) << before;
  }
  EXPECT_EQ(choose(1, false).collapsed, 0);  // launched after the record was read: no previous to follow
  EXPECT_EQ(rec.read(1).collapsed, 0);
  // The record written into host memory by the choice itself (mirror), read after mark() with no copy: the same.
  parallel_for("set_previous", 1, SetRecord{rec.data(0), 2});
  parallel_for("set_this", 1, SetRecord{rec.data(1), 0});
  ChooseStepOnDevice<4> m{rec.data(1), rule, 1e-3, 40.0, 0.0};
  m.previous = rec.data(0);
  m.mirror = rec.mirror(1);
  parallel_for("choose_into_host_memory", 1, m);
  rec.mark(1);
  const StepRecord<4> mirrored = rec.collect(1), copied = rec.read(1);
  EXPECT_EQ(mirrored.collapsed, 3);
  EXPECT_EQ(std::memcmp(&mirrored, &copied, sizeof mirrored), 0);
  rec.clear();
  EXPECT_EQ(rec.read(0).dt, 0.0);
}

// The driver checks the initial state before its first frame: a non-finite particle is reported, not written.
TEST(Conservation, CheckStateNamesANonFiniteInitialParticle) {
  auto s = periodic_box<2>(20, 13);
  s.particles.vel[5][1] = std::numeric_limits<real>::quiet_NaN();
  FluidSolver<FluidFeatures<2>> solver(s.particles, s.domain, s.model, Numerics{});
  try {
    solver.check_state();
    FAIL() << "no NumericalError for a NaN velocity";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("particle id 5"), std::string::npos) << e.what();
  }
  auto ok = periodic_box<2>(20, 13);
  FluidSolver<FluidFeatures<2>> fine(ok.particles, ok.domain, ok.model, Numerics{});
  EXPECT_NO_THROW(fine.check_state());
}
