// Short, coarse column collapses (issue #5 item 6): a static start behind the gate, the loose column's excess pore
// pressure at Point A rising (and not without the contraction term), the dense column's falling, and the loose
// front moving faster than the dense one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <memory>

#include "column_collapse_problem.hpp"
#include "column_collapse_scene.hpp"
#include "gransph/solver/granular_solver.hpp"
#include "leaving_particle.hpp"
#include "scratch_dir.hpp"

using namespace gransph;
using namespace gransph::problems;

namespace {
using Solver = GranularSolver<Features<2, Phases::two_phase, true, true>>;

struct CollapseRun {
  double front0 = 0, front = 0, max_speed_before_gate = 0, p_max = -1e30, p_min = 1e30, min_wall_p = 1e30;
  double height = 0, solid_ke = 0;
  double fluid_mass0 = 0, fluid_mass = 0, solid_volume0 = 0, solid_volume = 0;
  std::uint64_t steps = 0;
};

/// The excess pore pressure at Point A (x = 2.5 cm, in the first particle row): the probed p_f less the hydrostatic
/// pressure there.
double excess_pore_pressure_at_A(Solver& s, const ColumnCollapseConfig& c) {
  const Vec<2, real> A{{real(0.025), real(0.5 * c.dp)}};
  return s.probe({A})[0][0] - c.material.rho_f * c.g * (c.water_depth - A[1]);
}

CollapseRun run_case(const std::string& which, double c1K, double t_end, double gate_time = 0,
                     Numerics n = Numerics{}, bool dilatancy_in_dt = false) {
  auto c = ColumnCollapseConfig::paper(which);
  c.dp = 6e-3;
  c.material.c1K = c1K;
  c.material.dilatancy_in_dt = dilatancy_in_dt;
  c.gate_open_time = gate_time;
  auto built = build_column_collapse(c);
  Solver s(built.scene.particles, built.scene.domain, built.scene.model, n);
  CollapseRun r;
  s.refresh();
  r.front0 = collapse_front(s.snapshot(), s.solid_fraction(), 0.3);
  r.fluid_mass0 = s.diagnostics().fluid_mass;
  r.solid_volume0 = s.diagnostics().solid_volume;
  bool gate_open = gate_time <= 0;
  int k = 0;
  while (s.time() < t_end) {
    if (!gate_open && s.time() >= gate_time) {
      s.translate_walls(built.gate_first, built.gate_last, Vec<2, real>{{0, real(0.3)}});
      gate_open = true;
    }
    s.step();
    if (!gate_open) r.max_speed_before_gate = std::max(r.max_speed_before_gate, s.diagnostics().max_speed_solid);
    if (++k % 20 == 0 && gate_open) {
      const double pe = excess_pore_pressure_at_A(s, c);
      r.p_max = std::max(r.p_max, pe);
      r.p_min = std::min(r.p_min, pe);
    }
  }
  s.refresh();
  const auto snap = s.snapshot();
  r.front = collapse_front(snap, s.solid_fraction(), 0.3);
  r.height = collapse_height(snap, s.solid_fraction(), 0.3, 0.01);
  r.solid_ke = s.diagnostics().kinetic_solid;
  r.fluid_mass = s.diagnostics().fluid_mass;
  r.solid_volume = s.diagnostics().solid_volume;
  r.steps = s.steps();
  for (std::size_t i = 0; i < snap.size(); ++i)
    if (snap.type[i] == static_cast<std::uint8_t>(ParticleType::wall))
      r.min_wall_p = std::min(r.min_wall_p, double(snap.pressure[i]));
  std::printf("%s c1K=%g: front %.4f -> %.4f m, excess pore pressure at A in [%.1f, %.1f] Pa, max |u_s| before "
              "the gate %.3g m/s\n", which.c_str(), c1K, r.front0, r.front, r.p_min, r.p_max, r.max_speed_before_gate);
  return r;
}

template <class V>
bool same_bits(const V& u, const V& v) {
  return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0;
}

/// The state fields of a snapshot in the order of the particle ids.
template <class H>
H by_id(const H& h) {
  H r = h;
  for (std::size_t i = 0; i < h.id.size(); ++i) {
    const std::size_t k = h.id[i];
    r.pos[k] = h.pos[i];
    r.vel[k] = h.vel[i];
    r.vel_s[k] = h.vel_s[i];
    r.solid_volume[k] = h.solid_volume[i];
  }
  return r;
}

/// Two runs that must be the same to the bit (an option that only repacks or reorders the work): every field of the
/// state and the time step, compared bit for bit, of a column that is moving (not a state at rest).
void expect_same_state(Solver& a, Solver& b, const char* what) {
  const auto x = a.snapshot(), y = b.snapshot();
  EXPECT_TRUE(same_bits(x.pos, y.pos)) << what;
  EXPECT_TRUE(same_bits(x.vel, y.vel)) << what;
  EXPECT_TRUE(same_bits(x.vel_s, y.vel_s)) << what;
  EXPECT_TRUE(same_bits(x.rho, y.rho)) << what;
  EXPECT_TRUE(same_bits(x.pressure, y.pressure)) << what;
  EXPECT_TRUE(same_bits(x.solid_volume, y.solid_volume)) << what;
  EXPECT_EQ(a.dt(), b.dt()) << what;
  EXPECT_GT(a.diagnostics().max_speed_solid, 1e-3) << what;
}

/// Two states, each in id order (by_id), the same to the bit in what a step moves: positions, both velocities, Phi.
void expect_same_particles(const HostParticles<2>& x, const HostParticles<2>& y, const std::string& what) {
  EXPECT_TRUE(same_bits(x.pos, y.pos)) << what;
  EXPECT_TRUE(same_bits(x.vel, y.vel)) << what;
  EXPECT_TRUE(same_bits(x.vel_s, y.vel_s)) << what;
  EXPECT_TRUE(same_bits(x.solid_volume, y.solid_volume)) << what;
}

/// The loose column at 6 mm stepped 300 times with `with` and with `without`, side by side: the same dt, adaptive
/// limit and active limit at every step, the same rebuilds, and the same state to the bit at the end.
void expect_same_steps(const Numerics& with, const Numerics& without, const char* what) {
  auto c = ColumnCollapseConfig::paper("loose");
  c.dp = 6e-3;
  auto built = build_column_collapse(c);
  Solver a(built.scene.particles, built.scene.domain, built.scene.model, with);
  Solver b(built.scene.particles, built.scene.domain, built.scene.model, without);
  for (int k = 0; k < 300; ++k) {
    a.step();
    b.step();
    ASSERT_EQ(a.dt(), b.dt()) << what << ", step " << k;
    ASSERT_EQ(a.dt_adaptive(), b.dt_adaptive()) << what << ", step " << k;
    ASSERT_EQ(a.dt_limit(), b.dt_limit()) << what << ", step " << k;
  }
  EXPECT_EQ(a.time(), b.time()) << what;
  EXPECT_EQ(a.neighbour_builds(), b.neighbour_builds()) << what;
  expect_same_state(a, b, what);
}

/// expect_same_steps with the midpoint scheme and with the leapfrog, the two Numerics set by `set(with, without)`.
template <class Set>
void expect_same_steps_with_both_integrators(const Set& set) {
  for (TimeIntegrator integrator : {TimeIntegrator::midpoint, TimeIntegrator::verlet}) {
    Numerics with, without;
    with.integrator = without.integrator = integrator;
    set(with, without);
    expect_same_steps(with, without, integrator == TimeIntegrator::verlet ? "leapfrog" : "midpoint");
  }
}
/// The loose column at 6 mm with a gate (built.gate_first..gate_last), stepped 300 times by `a` and `b` side by side;
/// the gate starts to rise at 1 m/s at step 50 (set_wall_velocity: the walls' records change, and they move). Both
/// must end with the same state to the bit, compared after refresh() as output sees it.
template <class Built>
void expect_same_with_rising_gate(Solver& a, Solver& b, const Built& built, const char* what) {
  for (int k = 0; k < 300; ++k) {
    if (k == 50) {
      a.set_wall_velocity(built.gate_first, built.gate_last, Vec<2, real>{{0, real(1)}});
      b.set_wall_velocity(built.gate_first, built.gate_last, Vec<2, real>{{0, real(1)}});
    }
    a.step();
    b.step();
  }
  EXPECT_GT(a.neighbour_builds(), 1u) << what;
  ASSERT_EQ(a.size(), b.size()) << what;
  a.refresh();
  b.refresh();
  expect_same_state(a, b, what);
  EXPECT_TRUE(same_bits(a.solid_fraction(), b.solid_fraction())) << what;
}

/// expect_same_with_rising_gate for two leapfrog solvers of the loose column at 6 mm with a gate (time.lagged_strain
/// as given), `b` changed by `tweak` before the run; `after(a, b)` then compares more of their end states.
template <class Tweak, class After>
void expect_leapfrog_variant_same(int lagged_strain, const char* what, const Tweak& tweak, const After& after) {
  auto c = ColumnCollapseConfig::paper("loose");
  c.dp = 6e-3;
  c.gate_open_time = 10;  // a gate in the scene (lifted by the run, not removed)
  auto built = build_column_collapse(c);
  ASSERT_GT(built.gate_last, built.gate_first);
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  n.lagged_strain = lagged_strain;
  Solver a(built.scene.particles, built.scene.domain, built.scene.model, n);
  Solver b(built.scene.particles, built.scene.domain, built.scene.model, n);
  tweak(b);
  expect_same_with_rising_gate(a, b, built, what);
  after(a, b);
}
}  // namespace

TEST(ColumnCollapse, StaticBehindTheGateThenCollapses) {
  const CollapseRun r = run_case("loose", 2.5, 0.15, 0.05);
  EXPECT_LT(r.max_speed_before_gate, 5e-3);  // at rest before the gate opens (free fall of 0.05 s would be 0.3 m/s)
  EXPECT_GT(r.front, r.front0 + 0.006);       // and moving after
  // The flume's walls rise above the water: their extrapolated pore pressure is floored at 0 there (wall.no_tension)
  // instead of pulling the surface up the wall. (refresh() recomputes the wall pressures.)
  EXPECT_GE(r.min_wall_p, 0.0);
}

TEST(ColumnCollapse, LoosePorePressureRisesThroughContraction) {
  const CollapseRun on = run_case("loose", 2.5, 0.1);
  const CollapseRun off = run_case("loose", 0.0, 0.1);
  EXPECT_GT(on.p_max, 100.0);   // positive excess pore pressure of order 100 Pa (paper: peak ~200 Pa)
  EXPECT_LT(off.p_max, 30.0);   // without the contraction term it does not build up
  EXPECT_GT(on.front, off.front);
}

TEST(ColumnCollapse, DensePorePressureFallsAndItsFrontIsSlower) {
  const CollapseRun dense = run_case("dense", 2.5, 0.05);
  const CollapseRun loose = run_case("loose", 2.5, 0.05);
  EXPECT_LT(dense.p_min, -50.0);  // dilatant: suction at Point A
  EXPECT_GT(loose.front - loose.front0, dense.front - dense.front0);
}


// The tangent slope dp_s/dgammadot of the dilatancy factor I_d^c2 grows as gammadot^(c2 - 1) at small shear rates;
// counted in the viscous dt limit it made the dense column's step 12x smaller at 4 mm (9e-7 s at 2 mm) without
// changing its evolution (docs/numerics.md). Off by default: the step is then several times larger and the column
// does the same.
TEST(ColumnCollapse, DenseStepIsNotSetByTheDilatancySlope) {
  const CollapseRun with = run_case("dense", 2.5, 0.02, 0, Numerics{}, true);
  const CollapseRun without = run_case("dense", 2.5, 0.02);
  std::printf("steps with the dilatancy slope in dt %llu, without %llu; height %.5f / %.5f m, solid KE %.3g / %.3g J/m\n",
              (unsigned long long)with.steps, (unsigned long long)without.steps, with.height, without.height,
              with.solid_ke, without.solid_ke);
  EXPECT_GT(with.steps, 4 * without.steps);
  EXPECT_NEAR(without.front, with.front, 5e-4);
  EXPECT_NEAR(without.height, with.height, 5e-4);
  EXPECT_NEAR(without.solid_ke, with.solid_ke, 0.1 * with.solid_ke);
  EXPECT_LT(without.p_min, -50.0);
  EXPECT_NEAR(without.p_min, with.p_min, 0.25 * std::fabs(with.p_min));
}

// The two-phase leapfrog (time.integrator = verlet, kernels/two_phase_verlet.cuh: one rates evaluation per step, the
// dissipative rates lagged by one step, the drag implicit over the leapfrog's span) against the midpoint scheme: the
// loose column's contraction (pore-pressure peak at A, front) and the dense column's suction, at the same adaptive
// dt, with the fluid mass exact and the solid volume conserved to round-off. At 6 mm over 1 s the two schemes' fronts
// differed by 0.5 mm of 0.13 m (docs/numerics.md).
TEST(ColumnCollapse, LeapfrogFollowsTheMidpointScheme) {
  Numerics lf;
  lf.integrator = TimeIntegrator::verlet;
  for (const char* which : {"loose", "dense"}) {
    const double t_end = std::strcmp(which, "loose") == 0 ? 0.1 : 0.05;
    const CollapseRun mid = run_case(which, 2.5, t_end);
    const CollapseRun leap = run_case(which, 2.5, t_end, 0, lf);
    std::printf("%s: steps %llu / %llu, front %.5f / %.5f m, height %.5f / %.5f m, p_e at A in [%.1f, %.1f] / "
                "[%.1f, %.1f] Pa, solid KE %.4g / %.4g J/m (midpoint / leapfrog)\n",
                which, (unsigned long long)mid.steps, (unsigned long long)leap.steps, mid.front, leap.front,
                mid.height, leap.height, mid.p_min, mid.p_max, leap.p_min, leap.p_max, mid.solid_ke, leap.solid_ke);
    EXPECT_NEAR(double(leap.steps), double(mid.steps), 0.02 * double(mid.steps)) << which;
    EXPECT_NEAR(leap.front, mid.front, 5e-4) << which;
    EXPECT_NEAR(leap.height, mid.height, 5e-4) << which;
    EXPECT_NEAR(leap.solid_ke, mid.solid_ke, 0.05 * mid.solid_ke) << which;
    if (std::strcmp(which, "loose") == 0) {
      EXPECT_GT(leap.p_max, 100.0);
      EXPECT_NEAR(leap.p_max, mid.p_max, 0.1 * mid.p_max);
    } else {
      EXPECT_LT(leap.p_min, -50.0);
      EXPECT_NEAR(leap.p_min, mid.p_min, 0.1 * std::fabs(mid.p_min));
    }
    EXPECT_EQ(leap.fluid_mass, leap.fluid_mass0) << which;
    const double tol = sizeof(real) == 4 ? 1e-7 : 1e-10;
    EXPECT_LT(std::fabs(leap.solid_volume - leap.solid_volume0), tol * leap.solid_volume0)
        << which;
  }
}

// The rms of the successive differences of the loose column's excess pore pressure at A, sampled every 5 ms of
// simulated time over [t_from, t_end] (the problem binary's probe interval): the leapfrog's parasitic mode shows as
// sample-to-sample noise there long after the contraction peak (docs/numerics.md, "The two-phase leapfrog").
double pore_pressure_noise(const Numerics& n, double t_from, double t_end, double& peak, int& samples) {
  auto c = ColumnCollapseConfig::paper("loose");
  c.dp = 6e-3;
  auto built = build_column_collapse(c);
  Solver s(built.scene.particles, built.scene.domain, built.scene.model, n);
  double next = 0.005, prev = 0, sum2 = 0;
  peak = -1e30;
  samples = 0;
  while (s.time() < t_end) {
    s.step();
    if (s.time() < next) continue;
    next += 0.005;
    const double pe = excess_pore_pressure_at_A(s, c);
    peak = std::max(peak, pe);
    if (s.time() >= t_from) {
      if (samples > 0) sum2 += (pe - prev) * (pe - prev);
      ++samples;
    }
    prev = pe;
  }
  return samples > 1 ? std::sqrt(sum2 / (samples - 1)) : 0.0;
}

// The two-phase leapfrog's pore pressure in the running-out flow is no noisier than the midpoint scheme's, within
// 1.5x: with an Euler step every 4th step (the granular default), 6 mm, 1.0-2.5 s, the rms of its successive
// differences was 50.2 Pa, against 45.0 for the midpoint scheme and 126.2 with an Euler step every 40th (the
// single-phase default, which left the 2 mm pore pressure ~3x noisier than the midpoint's on the GPU, session 18).
// With the lagged strain rate (the leapfrog's default since session 23) it is 58.9 Pa here; at 2 mm on the GPU the
// lag made it quieter (27-28 against 31-32 Pa, docs/numerics.md).
// The midpoint figure is not rerun here (it costs twice the leapfrog's 40 s); the bound is 1.5x its 45 Pa.
TEST(ColumnCollapse, LeapfrogPorePressureIsNotNoisierThanTheMidpointScheme) {
  Numerics lf;
  lf.integrator = TimeIntegrator::verlet;
  ASSERT_EQ(lf.euler_interval_for(true), 4);
  double peak = 0;
  int samples = 0;
  const double noise = pore_pressure_noise(lf, 1.0, 2.5, peak, samples);
  std::printf("leapfrog, loose, 6 mm: rms of the 5 ms differences of p_e at A over 1.0-2.5 s %.1f Pa (%d samples), "
              "peak p_e %.1f Pa (midpoint at this commit: 45.0 Pa, peak 296.7 Pa)\n", noise, samples, peak);
  EXPECT_GE(samples, 290);
  EXPECT_GT(peak, 150.0);  // the contraction's peak is there: the probe reads the pore pressure
  EXPECT_GT(noise, 5.0);   // and it varies (a probe stuck at one value would pass the bound below)
  EXPECT_LT(noise, 1.5 * 45.0);
}

// The packed neighbour records (numerics.pair_records, kernels/pair_state.cuh) hold copies of the fields the strain
// and rates passes read, so the run is the same to the bit with and without them: the loose column with the
// contraction term, turbulence and walls, through neighbour rebuilds; with both integrators, and a gate that starts
// to rise at step 50 (the walls' records change, and with the leapfrog the update writes the mixture's records).
TEST(ColumnCollapse, PairRecordsGiveTheSameState) {
  for (const TimeIntegrator ti : {TimeIntegrator::midpoint, TimeIntegrator::verlet}) {
    SCOPED_TRACE(ti == TimeIntegrator::verlet ? "verlet" : "midpoint");
    auto c = ColumnCollapseConfig::paper("loose");
    c.dp = 6e-3;
    c.gate_open_time = 10;  // a gate in the scene (lifted below, not removed)
    auto built = build_column_collapse(c);
    ASSERT_GT(built.gate_last, built.gate_first);
    Numerics with, without;
    with.integrator = without.integrator = ti;
    with.pair_records = true;
    without.pair_records = false;
    Solver a(built.scene.particles, built.scene.domain, built.scene.model, with);
    Solver b(built.scene.particles, built.scene.domain, built.scene.model, without);
    EXPECT_TRUE(a.pair_records());
    EXPECT_FALSE(b.pair_records());
    expect_same_with_rising_gate(a, b, built, "pair records");
  }
}

// The two-phase leapfrog's update writes the next evaluation's phi_s, rho_f, p_f and records
// (GranularVerletStep::write_state), so that evaluation skips the state pass unless a rebuild re-sorted the particles:
// the same bits as with the pass, through 300 steps with rebuilds and a gate that starts to rise at step 50
// (set_wall_velocity changes the walls' records). The pressures are compared after refresh(), as output sees them
// (the update has already written the next level's).
TEST(ColumnCollapse, LeapfrogStateWrittenByTheUpdateGivesTheSameState) {
  expect_leapfrog_variant_same(
      Numerics{}.lagged_strain, "state written by the update", [](Solver& b) { b.set_state_in_update(false); },
      [](Solver&, Solver&) {});
}

/// Values of `v` (in the order of the snapshot `h`) put in the order of the particle ids; `mixture_only`: the walls'
/// set to 0 (the viscosities are not defined there: no pass writes them, and a re-sort leaves other values behind).
static std::vector<real> in_id_order(const HostParticles<2>& h, const std::vector<real>& v, bool mixture_only = false) {
  std::vector<real> r(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    r[h.id[i]] = mixture_only && h.type[i] == static_cast<std::uint8_t>(ParticleType::wall) ? real(0) : v[i];
  return r;
}

// time.lagged_strain: the rates pass sums the strain pass's velocity gradients over its own walk (the same terms in
// the same order), and the closures then come from those sums. At one state of a moving column (200 leapfrog steps
// with the option, the cell lists rebuilt at every step so that a solver made from the snapshot walks the same
// neighbours in the same order), the closures taken from the rates pass's sums (refresh, lag, refresh) equal the strain
// pass's (a solver without the option, refresh) to the bit: shear rate, solid pressure, both viscosities (the fluid's
// carries the Smagorinsky part of the fluid's strain rate; mixture particles: walls have none), and the dt that follows.
TEST(ColumnCollapse, LaggedStrainClosuresEqualTheStrainPass) {
  auto c = ColumnCollapseConfig::paper("loose");
  c.dp = 6e-3;
  auto built = build_column_collapse(c);
  ASSERT_GT(built.scene.model.smagorinsky.Cs, 0);
  Numerics lag;
  lag.integrator = TimeIntegrator::verlet;
  lag.lagged_strain = 1;
  lag.rebuild_every_step = true;
  Solver a(built.scene.particles, built.scene.domain, built.scene.model, lag);
  EXPECT_FALSE(a.lagged_strain_ready());
  // before a rates pass has filled them, a snapshot (a checkpoint) offers no lagged strain rates, and a solver made
  // from it runs the strain pass first
  a.refresh();
  EXPECT_TRUE(a.snapshot().strain_s_prev.empty());
  EXPECT_TRUE(a.snapshot().strain_f_prev.empty());
  EXPECT_FALSE(Solver(a.snapshot(), built.scene.domain, built.scene.model, lag).lagged_strain_ready());
  for (int k = 0; k < 200; ++k) a.step();
  EXPECT_TRUE(a.lagged_strain_ready());
  EXPECT_EQ(a.snapshot().strain_s_prev.size(), a.size());
  EXPECT_TRUE(Solver(a.snapshot(), built.scene.domain, built.scene.model, lag).lagged_strain_ready());
  Numerics plain = lag;
  plain.lagged_strain = 0;
  Solver b(a.snapshot(), built.scene.domain, built.scene.model, plain);
  b.refresh();
  a.refresh();  // the rates pass sums the strain rates of this state ...
  a.lag_strain_of_last_evaluation();
  a.refresh();  // ... and the closures take them
  const auto ha = a.snapshot(), hb = b.snapshot();
  ASSERT_EQ(ha.size(), hb.size());
  EXPECT_TRUE(same_bits(in_id_order(ha, a.shear_rate()), in_id_order(hb, b.shear_rate())));
  EXPECT_TRUE(same_bits(in_id_order(ha, a.solid_pressure()), in_id_order(hb, b.solid_pressure())));
  EXPECT_TRUE(same_bits(in_id_order(ha, a.solid_viscosity(), true), in_id_order(hb, b.solid_viscosity(), true)));
  EXPECT_TRUE(same_bits(in_id_order(ha, a.fluid_viscosity(), true), in_id_order(hb, b.fluid_viscosity(), true)));
  // a column in motion: sheared, with a solid pressure
  const auto gd = a.shear_rate();
  EXPECT_GT(*std::max_element(gd.begin(), gd.end()), real(1));
  const auto ls = a.lagged_solid_strain_rate(), lf = a.lagged_fluid_strain_rate();
  ASSERT_EQ(ls.size(), ha.size());
  ASSERT_EQ(lf.size(), ha.size());
  EXPECT_GT(*std::max_element(lf.begin(), lf.end()), real(1));
  for (std::size_t i = 0; i < ha.size(); ++i)
    if (ha.type[i] == static_cast<std::uint8_t>(ParticleType::fluid)) ASSERT_EQ(real(2) * ls[i], gd[i]) << i;
  a.step();
  b.step();
  EXPECT_EQ(a.dt(), b.dt());
}

// time.lagged_strain against the plain leapfrog: the closures of step n from the strain rates of step n - 1 change the
// loose column's contraction (pore-pressure peak at A, front) and the dense column's suction by much less than the
// leapfrog's difference from the midpoint scheme (LeapfrogFollowsTheMidpointScheme), at the same adaptive dt, with
// the fluid mass exact and the solid volume conserved to round-off. The first step runs the strain pass.
TEST(ColumnCollapse, LaggedStrainFollowsTheLeapfrog) {
  Numerics lf, lag;
  lf.integrator = lag.integrator = TimeIntegrator::verlet;
  lf.lagged_strain = 0;
  lag.lagged_strain = 1;
  for (const char* which : {"loose", "dense"}) {
    const double t_end = std::strcmp(which, "loose") == 0 ? 0.1 : 0.05;
    const CollapseRun leap = run_case(which, 2.5, t_end, 0, lf);
    const CollapseRun lagged = run_case(which, 2.5, t_end, 0, lag);
    std::printf("%s: steps %llu / %llu, front %.6f / %.6f m, height %.6f / %.6f m, p_e at A in [%.2f, %.2f] / "
                "[%.2f, %.2f] Pa, solid KE %.5g / %.5g J/m (leapfrog / lagged strain)\n",
                which, (unsigned long long)leap.steps, (unsigned long long)lagged.steps, leap.front, lagged.front,
                leap.height, lagged.height, leap.p_min, leap.p_max, lagged.p_min, lagged.p_max, leap.solid_ke,
                lagged.solid_ke);
    EXPECT_NE(lagged.solid_ke, leap.solid_ke) << which;  // the option took effect (the closures lag by a step)
    EXPECT_NEAR(double(lagged.steps), double(leap.steps), 0.01 * double(leap.steps)) << which;
    EXPECT_NEAR(lagged.front, leap.front, 2e-4) << which;
    EXPECT_NEAR(lagged.height, leap.height, 2e-4) << which;
    EXPECT_NEAR(lagged.solid_ke, leap.solid_ke, 0.02 * leap.solid_ke) << which;
    if (std::strcmp(which, "loose") == 0) {
      EXPECT_GT(lagged.p_max, 100.0);
      EXPECT_NEAR(lagged.p_max, leap.p_max, 0.03 * leap.p_max);
    } else {
      EXPECT_LT(lagged.p_min, -50.0);
      EXPECT_NEAR(lagged.p_min, leap.p_min, 0.03 * std::fabs(leap.p_min));
    }
    EXPECT_EQ(lagged.fluid_mass, lagged.fluid_mass0) << which;
    const double tol = sizeof(real) == 4 ? 1e-7 : 1e-10;
    EXPECT_LT(std::fabs(lagged.solid_volume - lagged.solid_volume0), tol * lagged.solid_volume0) << which;
  }
}

// time.lagged_strain: the leapfrog's update, where it writes the next evaluation's state, also evaluates that
// evaluation's closures from the strain rates its rates pass has just summed (GranularVerletStep's kLagged), so the
// evaluation skips GranularLaggedClosures unless a re-sort came between: the same bits as with the pass, through 300
// steps with rebuilds and a gate that starts to rise at step 50.
TEST(ColumnCollapse, LaggedStrainClosuresInTheUpdateGiveTheSameState) {
  expect_leapfrog_variant_same(
      1, "closures evaluated by the update", [](Solver& b) { b.set_closures_in_update(false); },
      [](Solver& a, Solver& b) {
        EXPECT_TRUE(same_bits(a.shear_rate(), b.shear_rate()));
        EXPECT_TRUE(same_bits(a.solid_pressure(), b.solid_pressure()));
      });
}

// time.lagged_strain: with the closures taken from the last rates pass, the neighbours' p_s is known before the walls'
// pass A, so A and B run as one walk (kernels::GranularWalls): the same sums in the same order, so the same bits as the
// two passes through 300 steps with rebuilds and a rising gate, the walls' own pressures included.
TEST(ColumnCollapse, LaggedStrainWallsInOnePassGiveTheSameState) {
  expect_leapfrog_variant_same(
      1, "the walls' passes in one walk", [](Solver& b) { b.set_walls_in_one_pass(false); },
      [](Solver& a, Solver& b) {
        EXPECT_TRUE(same_bits(a.solid_pressure(), b.solid_pressure()));
        EXPECT_TRUE(same_bits(a.shear_rate(), b.shear_rate()));
        // the walls' extrapolated pressures are there to compare: the flume's bottom carries grains, its side water
        const auto h = a.snapshot();
        const auto ps = a.solid_pressure();
        double wall_ps_max = 0;
        for (std::size_t i = 0; i < h.size(); ++i)
          if (h.type[i] == static_cast<std::uint8_t>(ParticleType::wall))
            wall_ps_max = std::max(wall_ps_max, double(ps[i]));
        EXPECT_GT(wall_ps_max, 10.0);
      });
}

// time.lagged_strain is a leapfrog option of granular scenes, on by default there and off elsewhere; asked for with the
// midpoint scheme it is refused by name.
TEST(ColumnCollapse, LaggedStrainNeedsTheLeapfrog) {
  auto c = ColumnCollapseConfig::paper("loose");
  c.dp = 6e-3;
  auto built = build_column_collapse(c);
  Numerics n;
  // by default (-1, auto) on with the granular leapfrog only, and off for single-phase scenes
  EXPECT_FALSE(n.lagged_strain_for(true));
  EXPECT_FALSE(Solver(built.scene.particles, built.scene.domain, built.scene.model, n).lagged_strain());
  n.integrator = TimeIntegrator::verlet;
  EXPECT_TRUE(n.lagged_strain_for(true));
  EXPECT_FALSE(n.lagged_strain_for(false));
  EXPECT_TRUE(Solver(built.scene.particles, built.scene.domain, built.scene.model, n).lagged_strain());
  n.integrator = TimeIntegrator::midpoint;
  n.lagged_strain = 1;
  try {
    Solver s(built.scene.particles, built.scene.domain, built.scene.model, n);
    FAIL() << "accepted time.lagged_strain with the midpoint scheme";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time.lagged_strain needs time.integrator = verlet"), std::string::npos)
        << e.what();
  }
}

// Verlet lists (sph.neighbour_list) against the cell walk: the same pairs in the same order (the flume has no
// periodic axis), so 300 steps with neighbour rebuilds give the same bits; also with the implicit solid viscosity,
// whose stored couplings are built from the same loop. One lane per particle and per wall, so that the GPU compares
// the same sums too: a team's lanes split each cell's range of the walk, but the list's row as a whole, so with
// several lanes the partial sums (and their round-off) differ between the two (seen on the H200, session 12, with
// the default 8 lanes per wall).
TEST(ColumnCollapse, NeighbourListGivesTheSameState) {
  for (bool implicit : {false, true}) {
    auto c = ColumnCollapseConfig::paper("loose");
    c.dp = 6e-3;
    auto built = build_column_collapse(c);
    if (implicit) {
      built.scene.model.implicit_viscosity = true;
      built.scene.model.visc.nu_max = real(10);
    }
    Numerics with, without;
    with.lanes = without.lanes = 1;
    with.wall_lanes = without.wall_lanes = 1;
    with.neighbour_list = true;
    without.neighbour_list = false;
    if (implicit) with.cell_skin = without.cell_skin = 0.001;  // rebuilds within the fewer steps
    Solver a(built.scene.particles, built.scene.domain, built.scene.model, with);
    Solver b(built.scene.particles, built.scene.domain, built.scene.model, without);
    const int steps = implicit ? 60 : 300;
    for (int k = 0; k < steps; ++k) {
      a.step();
      b.step();
    }
    EXPECT_GT(a.neighbour_list_capacity(), index_t(20));
    EXPECT_EQ(b.neighbour_list_capacity(), index_t(0));
    EXPECT_GT(a.neighbour_builds(), 1u);
    expect_same_state(a, b, implicit ? "implicit" : "explicit");
  }
}

// The end-of-step reduction inside the update's kernel (Numerics::fused_end_reduction) against its own pass, with
// both integrators: 300 steps of the loose column give the same dt and the same bits.
TEST(ColumnCollapse, FusedEndOfStepReductionGivesTheSameState) {
  expect_same_steps_with_both_integrators([](Numerics& with, Numerics& without) {
    with.dt_on_device = without.dt_on_device = true;
    with.fused_end_reduction = true;
    without.fused_end_reduction = false;
    without.end_check_in_dt = false;  // the check of the step's own state at its end, as the fused form has it
  });
}

// The time step chosen on the device (Numerics::dt_on_device) against the host's: the loose column through 300
// adaptive steps (and a fixed dt, whose check steps alternate with host-side steps) gives the same bits and the same
// dt; a dt below dt_min stops both ways with the same message and the state of the step's start.
TEST(ColumnCollapse, DtOnDeviceGivesTheSameState) {
  for (double fixed : {0.0, 2e-5}) {
    Numerics with, without;
    with.dt_on_device = true;
    without.dt_on_device = false;
    with.end_check_in_dt = false;  // the host path checks each state at its step's end (EndCheckInDt* below)
    with.fixed_dt = without.fixed_dt = fixed;
    expect_same_steps(with, without, fixed > 0 ? "fixed dt" : "adaptive dt");
  }
  std::string messages[2];
  for (bool on_device : {false, true}) {
    auto c = ColumnCollapseConfig::paper("loose");
    c.dp = 6e-3;
    auto built = build_column_collapse(c);
    Numerics num;
    num.dt_on_device = on_device;
    num.dt_min = 1.0;  // far above the column's dt
    Solver t(built.scene.particles, built.scene.domain, built.scene.model, num);
    const auto before = t.snapshot();
    try {
      t.step();
      ADD_FAILURE() << "no NumericalError for dt below dt_min";
    } catch (const NumericalError& e) {
      messages[on_device] = e.what();
    }
    EXPECT_NE(messages[on_device].find("time step collapsed"), std::string::npos) << messages[on_device];
    EXPECT_EQ(t.steps(), 0u);
    const auto after = by_id(t.snapshot());  // re-sorted by the step's neighbour build: compare in id order
    const auto start = by_id(before);
    expect_same_particles(after, start, on_device ? "dt on the device" : "dt on the host");
  }
  EXPECT_EQ(messages[0], messages[1]);
}

// Numerics::end_check_in_dt: the end-of-step check of step n in step n + 1's dt reduction. Where the cell lists are
// rebuilt at every step (no skin decision to lag) it changes nothing: with both integrators, 300 steps of the loose
// column give the same dt at every step and the same bits as the check in its own pass.
TEST(ColumnCollapse, EndCheckInDtGivesTheSameStateWhenRebuildingEveryStep) {
  expect_same_steps_with_both_integrators([](Numerics& with, Numerics& without) {
    with.rebuild_every_step = without.rebuild_every_step = true;
    with.end_check_in_dt = true;
    without.end_check_in_dt = false;
  });
}

/// The largest displacement of a solver's particles from the positions of its last neighbour build.
double largest_displacement(const Solver& s) {
  const auto h = s.snapshot();
  const auto ref = s.neighbour_reference();
  double d2 = 0;
  for (std::size_t i = 0; i < h.size(); ++i) d2 = std::max(d2, double(norm2(s.domain().displacement(h.pos[i], ref[i]))));
  return std::sqrt(d2);
}

// Numerics::end_check_in_dt with the skin rule: the decision for step n + 2 comes from the state of step n, its reach
// adding a bound on step n + 1's motion. So whenever a step is to run on the lists as they are (no rebuild due), no
// particle has moved more than the threshold h skin from where they were built, at every one of 300 steps of the
// collapsing column with both integrators, with a thin skin (0.005) so that there are many decisions (a failure would
// mean pairs the lists miss). The price is a few rebuilds more than the check in its own pass makes: at most 1.5x as
// many here.
// With launch-ahead (the default) the decision comes one step later still, from the record of step n for step n + 2,
// whether or not step n + 1 was launched early (LaunchAhead* below): the same holds, at some more rebuilds.
TEST(ColumnCollapse, EndCheckInDtKeepsTheListsValid) {
  for (const bool ahead : {false, true})
  for (TimeIntegrator integrator : {TimeIntegrator::midpoint, TimeIntegrator::verlet}) {
    const std::string label = std::string(integrator == TimeIntegrator::verlet ? "leapfrog" : "midpoint") +
                              (ahead ? ", launch-ahead" : "");
    const char* what = label.c_str();
    auto c = ColumnCollapseConfig::paper("loose");
    c.dp = 6e-3;
    auto built = build_column_collapse(c);
    Numerics with, without;
    with.integrator = without.integrator = integrator;
    with.cell_skin = without.cell_skin = 0.005;  // a thin skin: many rebuild decisions in 300 steps
    without.end_check_in_dt = false;
    with.launch_ahead = ahead;
    Solver a(built.scene.particles, built.scene.domain, built.scene.model, with);
    Solver b(built.scene.particles, built.scene.domain, built.scene.model, without);
    ASSERT_EQ(a.ahead(), ahead) << what;
    double worst = 0;
    int checked = 0;
    for (int k = 0; k < 300; ++k) {
      a.step();
      b.step();
      ASSERT_TRUE(a.end_check_deferred()) << what;
      ASSERT_FALSE(b.end_check_deferred()) << what;
      if (a.neighbour_rebuild_due()) continue;
      const double d = largest_displacement(a);
      ++checked;
      worst = std::max(worst, d / a.neighbour_threshold());
      ASSERT_LE(d, a.neighbour_threshold()) << what << ", step " << k;
    }
    std::printf("%s: %llu rebuilds with the check in the dt reduction, %llu without; largest displacement %.2f of the "
                "threshold over %d steps on unchanged lists\n",
                what, static_cast<unsigned long long>(a.neighbour_builds()),
                static_cast<unsigned long long>(b.neighbour_builds()), worst, checked);
    EXPECT_GT(checked, 150) << what;
    EXPECT_GT(worst, 0.5) << what << ": the column barely moved; the test shows nothing";
    EXPECT_GT(b.neighbour_builds(), 10u) << what;
    EXPECT_LE(double(a.neighbour_builds()), 1.5 * double(b.neighbour_builds())) << what;
    EXPECT_GE(a.neighbour_builds(), b.neighbour_builds()) << what;
    // The same flow: the time step and the front agree closely after 300 steps (the sums differ only in order).
    EXPECT_NEAR(a.time(), b.time(), 1e-6 * b.time()) << what;
    a.check_deferred();
    EXPECT_FALSE(a.end_check_deferred());
  }
}

// Numerics::end_check_in_dt and resuming: the rebuild decision a step leaves was made from the state before it, which a
// resumed run does not have, so checkpoints keep it (solver_neighbour_rebuild_due). At a step of the collapsing
// leapfrog column where that decision differs from the one its own state gives, a solver restored with the kept
// decision rebuilds where the uninterrupted run does and continues it to the bit; one that decides from the state (an
// older checkpoint) rebuilds at other steps. (A rebuild that moves no particle to another cell leaves the order and
// the sums as they were, so the bits alone would not always show the difference.)
TEST(ColumnCollapse, EndCheckInDtResumeKeepsTheRebuildDecision) {
  auto c = ColumnCollapseConfig::paper("loose");
  c.dp = 6e-3;
  auto built = build_column_collapse(c);
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  n.cell_skin = 0.005;
  Solver a(built.scene.particles, built.scene.domain, built.scene.model, n);
  auto restored = [&](int due, int due_after = -1) {
    auto r = std::make_unique<Solver>(a.snapshot(), built.scene.domain, built.scene.model, n);
    r->set_clock(a.time(), a.steps(), a.dt());
    r->restore_neighbour_reference(a.neighbour_reference(), due, due_after);
    return r;
  };
  int at = -1;
  for (int k = 0; k < 400 && at < 0; ++k) {
    a.step();
    if (k >= 20 && restored(-1)->neighbour_rebuild_due() != a.neighbour_rebuild_due()) at = k;
  }
  ASSERT_GE(at, 0) << "no step whose kept decision differs from its state's";
  // with launch-ahead (the default) the decision for the step after the next one too
  ASSERT_GE(a.neighbour_rebuild_due_after(), 0);
  auto kept = restored(a.neighbour_rebuild_due() ? 1 : 0, a.neighbour_rebuild_due_after());
  auto decided = restored(-1);
  EXPECT_EQ(kept->neighbour_rebuild_due(), a.neighbour_rebuild_due());
  const std::uint64_t a0 = a.neighbour_builds(), k0 = kept->neighbour_builds(), d0 = decided->neighbour_builds();
  std::vector<std::uint64_t> ra, rk, rd;  // the rebuilds since the restart, after each step
  for (int k = 0; k < 40; ++k) {
    a.step();
    kept->step();
    decided->step();
    ra.push_back(a.neighbour_builds() - a0);
    rk.push_back(kept->neighbour_builds() - k0);
    rd.push_back(decided->neighbour_builds() - d0);
  }
  std::printf("decisions differ after step %d; %llu rebuilds in the next 40 steps uninterrupted\n", at,
              static_cast<unsigned long long>(ra.back()));
  EXPECT_EQ(ra, rk) << "resumed with the kept decision: other rebuilds";
  EXPECT_NE(ra, rd) << "resumed deciding from the state: the same rebuilds (the test shows nothing)";
  expect_same_state(a, *kept, "resumed with the kept decision");
}

static ColumnCollapseConfig loose_6mm() {
  auto c = ColumnCollapseConfig::paper("loose");
  c.dp = 6e-3;
  return c;
}

// Numerics::end_check_in_dt when a state goes bad: a fluid particle at the top of the domain, moving up at c0 / 2,
// leaves it in the first step. The check in its own pass stops the run at the end of that step; with the check in
// the next step's dt reduction that step is held on the device (its update does nothing) and the failure is reported
// the same: the same message (step 1, its time, the particle), and the same state, that of step 1.
// With launch-ahead, advance() launches step 3 before step 2's record is read: step 3 is held too (its record's
// `previous` was held), and the failure and the state are again those of step 1.
TEST(ColumnCollapse, EndCheckInDtReportsAFailureAtTheStepThatMadeIt) {
  std::string messages[3];
  HostParticles<2> states[3];
  for (int in_dt : {0, 1, 2}) {
    auto built = build_column_collapse(loose_6mm());
    const std::size_t top = test_support::send_top_particle_out(built.scene);
    const auto& parts = built.scene.particles;
    Numerics n;
    n.integrator = TimeIntegrator::verlet;
    n.end_check_in_dt = in_dt;
    Solver s(parts, built.scene.domain, built.scene.model, n);
    try {
      if (in_dt == 2) {
        s.advance(std::numeric_limits<double>::infinity(), 5);
      } else {
        for (int k = 0; k < 5; ++k) s.step();
      }
      ADD_FAILURE() << "no NumericalError for a particle leaving the domain";
    } catch (const NumericalError& e) {
      messages[in_dt] = e.what();
    }
    EXPECT_EQ(s.steps(), 1u) << in_dt;
    EXPECT_EQ(s.steps_launched_ahead(), in_dt == 2 ? 1u : 0u) << in_dt;
    EXPECT_NE(messages[in_dt].find("numerical failure at step 1"), std::string::npos) << messages[in_dt];
    EXPECT_NE(messages[in_dt].find("particle id " + std::to_string(parts.id[top])), std::string::npos)
        << messages[in_dt];
    states[in_dt] = by_id(s.snapshot());
  }
  for (int k : {1, 2}) {
    EXPECT_EQ(messages[0], messages[k]) << k;
    expect_same_particles(states[0], states[k], std::to_string(k));
  }
}

// Numerics::launch_ahead: advance() launches each step before the record of the one before is read back. The rebuild
// decisions are made from the same records whether or not it did, so 300 steps of the collapsing column in one
// advance() give the same bits, dt, clock and rebuilds as 300 step() calls, with both integrators and a thin skin
// (many decisions); nearly every step was launched ahead.
TEST(ColumnCollapse, LaunchAheadGivesTheSameBitsAsSteppingOneByOne) {
  for (TimeIntegrator integrator : {TimeIntegrator::midpoint, TimeIntegrator::verlet}) {
    const char* what = integrator == TimeIntegrator::verlet ? "leapfrog" : "midpoint";
    auto built = build_column_collapse(loose_6mm());
    Numerics n;
    n.integrator = integrator;
    n.cell_skin = 0.005;
    Solver a(built.scene.particles, built.scene.domain, built.scene.model, n);
    Solver b(built.scene.particles, built.scene.domain, built.scene.model, n);
    ASSERT_TRUE(a.ahead()) << what;
    EXPECT_EQ(a.advance(std::numeric_limits<double>::infinity(), 300), 300u) << what;
    for (int k = 0; k < 300; ++k) b.step();
    EXPECT_EQ(a.steps(), 300u) << what;
    EXPECT_GE(a.steps_launched_ahead(), 280u) << what;
    EXPECT_EQ(b.steps_launched_ahead(), 0u) << what;
    EXPECT_EQ(a.time(), b.time()) << what;
    EXPECT_EQ(a.dt_adaptive(), b.dt_adaptive()) << what;
    EXPECT_EQ(a.neighbour_builds(), b.neighbour_builds()) << what;
    EXPECT_GT(a.neighbour_builds(), 10u) << what;
    EXPECT_EQ(a.neighbour_rebuild_due(), b.neighbour_rebuild_due()) << what;
    EXPECT_EQ(a.neighbour_rebuild_due_after(), b.neighbour_rebuild_due_after()) << what;
    expect_same_state(a, b, what);
  }
}

// advance() stops at the first step that ends at or after its horizon, as a loop of step() calls that looks at the
// clock after every step does: a step launched ahead never runs past it (the acoustic bound on dt says the step before
// it ends short of the horizon). Horizons at step ends, between them and a step's length apart, on the leapfrog
// column; the same steps and, at the end, the same bits. A keep_going() that says stop ends the advance after that
// step or (one was launched ahead already) the next.
TEST(ColumnCollapse, LaunchAheadStopsAtTheHorizon) {
  auto built = build_column_collapse(loose_6mm());
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  Solver ref(built.scene.particles, built.scene.domain, built.scene.model, n);
  std::vector<double> t{0};
  for (int k = 0; k < 220; ++k) {
    ref.step();
    t.push_back(ref.time());
  }
  // horizon -> the steps after which a loop of step() calls stops
  const std::vector<std::pair<double, std::uint64_t>> stops{
      {t[13], 13}, {0.5 * (t[40] + t[41]), 41}, {std::nextafter(t[42], 0.0), 42}, {t[97], 97},
      {0.5 * (t[97] + t[98]), 98}, {t[150] + 1e-15, 151}, {t[200], 200}};
  Solver a(built.scene.particles, built.scene.domain, built.scene.model, n);
  for (const auto& [horizon, steps] : stops) {
    a.advance(horizon, 1000);
    ASSERT_EQ(a.steps(), steps) << "horizon " << horizon;
    ASSERT_EQ(a.time(), t[steps]);
  }
  EXPECT_GT(a.steps_launched_ahead(), 150u);
  int asked = 0;
  const std::uint64_t made = a.advance(std::numeric_limits<double>::infinity(), 1000, [&] { return ++asked < 5; });
  EXPECT_EQ(made, a.steps() - 200);
  EXPECT_EQ(made, 6u) << "the step launched ahead when keep_going() said stop is finished too";
  EXPECT_EQ(a.advance(std::numeric_limits<double>::infinity(), 220 - a.steps()), 220 - 200 - made);
  EXPECT_EQ(a.steps(), 220u);
  expect_same_state(a, ref, "advanced to horizons");
}

// Launch-ahead and a gate that starts to rise (set_wall_velocity, as the problem's on_step does it between steps):
// the decision for the step after the next one was made from a record in which the gate stood still, and the gate
// moves by u dt in the next step, so it is made again from that step's record. With a thin skin (h skin < u dt: one
// step of the gate makes the lists stale) no step runs on lists the gate has moved more than h skin from (without
// that, the second step after the start runs on them with the gate 2.0 h skin away).
TEST(ColumnCollapse, LaunchAheadKeepsTheListsValidWhenAGateStarts) {
  auto c = loose_6mm();
  c.gate_open_time = 10;  // a gate in the scene
  auto built = build_column_collapse(c);
  ASSERT_GT(built.gate_last, built.gate_first);
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  n.cell_skin = 0.005;
  Solver a(built.scene.particles, built.scene.domain, built.scene.model, n);
  Solver b(built.scene.particles, built.scene.domain, built.scene.model, n);
  ASSERT_TRUE(a.ahead());
  a.advance(std::numeric_limits<double>::infinity(), 50);
  ASSERT_GT(1.0 * a.dt(), a.neighbour_threshold()) << "the gate moves less than h skin per step: the test shows nothing";
  a.set_wall_velocity(built.gate_first, built.gate_last, Vec<2, real>{{0, real(1)}});
  double worst = 0;
  for (int k = 0; k < 70; ++k) {  // one step at a time, to look at every state
    a.step();
    if (a.neighbour_rebuild_due()) continue;
    const double d = largest_displacement(a) / a.neighbour_threshold();
    worst = std::max(worst, d);
    EXPECT_LE(d, 1.0) << "step " << a.steps();
  }
  for (int k = 0; k < 120; ++k) {
    if (k == 50) b.set_wall_velocity(built.gate_first, built.gate_last, Vec<2, real>{{0, real(1)}});
    b.step();
  }
  std::printf("largest displacement %.2f of the threshold on unchanged lists with the gate rising at 1 m/s\n", worst);
  expect_same_state(a, b, "advance() and step() with a rising gate");
}

// A dt collapse while a step is launched ahead: dt_min between the dt of the first steps and a later one's. advance()
// stops at the same step with the same message and the same state as step() does (the step launched after the
// collapsed one is held).
TEST(ColumnCollapse, LaunchAheadReportsADtCollapseAsStepDoes) {
  auto built = build_column_collapse(loose_6mm());
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  std::vector<double> dts;
  {
    Solver r(built.scene.particles, built.scene.domain, built.scene.model, n);
    for (int k = 0; k < 60; ++k) {
      r.step();
      dts.push_back(r.dt_adaptive());
    }
  }
  // the first step (from 10 on) whose dt is below every dt before it
  std::size_t at = 0;
  for (std::size_t k = 10; k < dts.size() && at == 0; ++k)
    if (dts[k] < *std::min_element(dts.begin(), dts.begin() + static_cast<long>(k))) at = k;
  ASSERT_GT(at, 0u) << "the dt does not fall in 60 steps";
  n.dt_min = 0.5 * (dts[at] + *std::min_element(dts.begin(), dts.begin() + static_cast<long>(at)));
  std::string messages[2];
  HostParticles<2> states[2];
  for (int ahead : {0, 1}) {
    Solver s(built.scene.particles, built.scene.domain, built.scene.model, n);
    try {
      if (ahead) {
        s.advance(std::numeric_limits<double>::infinity(), 100);
      } else {
        for (int k = 0; k < 100; ++k) s.step();
      }
      ADD_FAILURE() << "no collapse";
    } catch (const NumericalError& e) {
      messages[ahead] = e.what();
    }
    EXPECT_EQ(s.steps(), at) << ahead;
    EXPECT_EQ(s.steps_launched_ahead() > 0, ahead == 1);
    states[ahead] = by_id(s.snapshot());
  }
  EXPECT_NE(messages[0].find("time step collapsed"), std::string::npos) << messages[0];
  EXPECT_EQ(messages[0], messages[1]);
  expect_same_particles(states[0], states[1], "advance() against step()");
}

// The problem's own measurements (collapse.h5 at its sampling grid, the profiles at measure.profile_times) need not
// fall on the run loop's output times, where a state whose check was left to the next step is checked. So the
// problem checks it before reading it: a state the watchdog would stop is not written as a measurement. The step
// that sends a particle out of the domain (as above) returns with its check still to come; the problem's first
// measurement then raises the error of step 1 and writes no row.
TEST(ColumnCollapse, ProblemMeasurementChecksTheStateFirst) {
  auto built = build_column_collapse(loose_6mm());
  test_support::send_top_particle_out(built.scene);
  Numerics n;
  n.integrator = TimeIntegrator::verlet;
  Solver s(built.scene.particles, built.scene.domain, built.scene.model, n);
  s.step();
  ASSERT_TRUE(s.end_check_deferred()) << "the step left its check to the next one (else this shows nothing)";
  const test_support::ScratchDir out("gransph_collapse_measure");
  {
    ColumnCollapseProblem problem;  // its series writer flushes on destruction: before the folder goes
    ParamSet params;
    problem.declare(params);
    params.set("scene.dp", "0.006");
    try {
      problem.on_step<2>(s, params, out.path);
      ADD_FAILURE() << "the problem measured a state that leaves the domain";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("numerical failure at step 1"), std::string::npos) << e.what();
    }
  }
}

// The 3D slab (periodic across the width) starts uniform across it, so it must do what the 2D column does: the
// loose column at 6 mm in a 10 cm flume for 0.02 s (the contraction's pore-pressure rise at Point A, the first
// millimetre of the front), 2D against a 3D slab of the fewest columns the periodic axis allows.
TEST(ColumnCollapse, ThreeDSlabFollowsTheTwoDColumn) {
  // both integrators; the leapfrog with its default lagged strain rate (the 3D rates pass sums 18 gradient terms)
  for (const TimeIntegrator ti : {TimeIntegrator::midpoint, TimeIntegrator::verlet}) {
    SCOPED_TRACE(ti == TimeIntegrator::verlet ? "verlet" : "midpoint");
    Numerics n;
    n.integrator = ti;
    auto c = ColumnCollapseConfig::paper("loose");
    c.dp = 6e-3;
    c.flume_length = 0.10;
    c.slab_columns = 10;
    auto b2 = build_column_collapse<2>(c);
    auto b3 = build_column_collapse<3>(c);
    GranularSolver<Features<2, Phases::two_phase, true, true>> s2(b2.scene.particles, b2.scene.domain, b2.scene.model,
                                                                     n);
    GranularSolver<Features<3, Phases::two_phase, true, true>> s3(b3.scene.particles, b3.scene.domain, b3.scene.model,
                                                                     n);
    EXPECT_EQ(s3.lagged_strain(), ti == TimeIntegrator::verlet);
    EXPECT_EQ(b3.scene.particles.size(), 10 * b2.scene.particles.size());  // ten copies across the width
    const Vec<2, real> A2{{real(0.025), real(0.5 * c.dp)}};
    const Vec<3, real> A3{{real(0.025), real(0.03), real(0.5 * c.dp)}};
    s2.refresh();
    s3.refresh();
    const double f2 = collapse_front(s2.snapshot(), s2.solid_fraction(), 0.3);
    const double f3 = collapse_front(s3.snapshot(), s3.solid_fraction(), 0.3);
    while (s2.time() < 0.02) s2.step();
    while (s3.time() < 0.02) s3.step();
    s2.refresh();
    s3.refresh();
    const double p_hydro = c.material.rho_f * c.g * (c.water_depth - 0.5 * c.dp);
    const auto r2 = s2.probe({A2})[0], r3 = s3.probe({A3})[0];
    const double df2 = collapse_front(s2.snapshot(), s2.solid_fraction(), 0.3) - f2;
    const double df3 = collapse_front(s3.snapshot(), s3.solid_fraction(), 0.3) - f3;
    const double h2 = collapse_height(s2.snapshot(), s2.solid_fraction(), 0.3, 0.01);
    const double h3 = collapse_height(s3.snapshot(), s3.solid_fraction(), 0.3, 0.01);
    std::printf("2D / 3D slab at t = %.4f / %.4f s: front moved %.3g / %.3g m, height %.5f / %.5f m, p_excess at A "
                "%.1f / %.1f Pa, phi_s at A %.6f / %.6f\n",
                s2.time(), s3.time(), df2, df3, h2, h3, r2[0] - p_hydro, r3[0] - p_hydro, r2[2], r3[2]);
    EXPECT_GT(df2, 2e-4);  // the column has started to move
    EXPECT_NEAR(df3, df2, 0.05 * df2);
    EXPECT_NEAR(h3, h2, 1e-4);
    EXPECT_GT(r2[0] - p_hydro, 100.0);  // the loose column's contraction: positive excess pore pressure in both
    EXPECT_NEAR(r3[0] - p_hydro, r2[0] - p_hydro, 0.15 * (r2[0] - p_hydro));
    EXPECT_NEAR(r3[2], r2[2], 1e-4);
  }
}
