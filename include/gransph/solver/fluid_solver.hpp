/// @file fluid_solver.hpp
/// @brief The step loop of the single-phase WCSPH solver: neighbour maintenance, rates, dt control, integration.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fluid_pressure.cuh"
#include "fluid_rates.cuh"
#include "integrate.cuh"
#include "verlet_integrate.cuh"
#include "gransph/core/algorithms.hpp"
#include "gransph/core/maxima.hpp"
#include "gransph/neighbours/neighbour_search.hpp"
#include "gransph/solver/wall_list.hpp"
#include "gransph/solver/features.hpp"
#include "gransph/solver/fluid_model.hpp"
#include "gransph/solver/particles.hpp"
#include "gransph/solver/domain.hpp"
#include "gransph/solver/neighbour_maintenance.hpp"
#include "gransph/solver/step_record.hpp"

namespace gransph {

/// The time integration scheme.
enum class TimeIntegrator : int {
  midpoint = 0,  ///< predictor-corrector (integrate.cuh): two rates evaluations per step
  verlet = 1     ///< leapfrog with lagged dissipation (verlet_integrate.cuh; two_phase_verlet.cuh): one evaluation
};

/// Time-step control and neighbour-search numerics.
struct Numerics {
  TimeIntegrator integrator = TimeIntegrator::midpoint;
  /// verlet: a forward Euler step at every multiple of this step number; 0 = by scene (euler_interval_for()).
  int verlet_euler_interval = 0;
  /// verlet, granular scenes: the closures (p_s, mu(I_m), the viscosities) of step n take the strain rates that the
  /// rates pass of step n - 1 summed over its own walk, so the strain pass's walk runs only at the first step
  /// (docs/numerics.md, "The lagged strain rate"). 1 on, 0 off, -1 auto: on with the granular leapfrog, off
  /// otherwise (lagged_strain_for()). On is refused with the midpoint scheme and by single-phase scenes.
  int lagged_strain = -1;
  /// Whether a scene (granular or not) lags its strain rates: lagged_strain, or by the integrator where it is -1.
  bool lagged_strain_for(bool granular) const {
    return lagged_strain > 0 || (lagged_strain < 0 && granular && integrator == TimeIntegrator::verlet);
  }
  double cfl_acoustic = 0.25;  ///< dt <= C h / (c0 + |u|max)
  double cfl_force = 0.25;     ///< dt <= C sqrt(h / |a|max)
  double cfl_viscous = 0.125;  ///< dt <= C h^2 / nu
  double fixed_dt = 0;         ///< > 0: use this dt (the adaptive limits are still computed and reported)
  double dt_min = 1e-12;       ///< the run stops if the adaptive dt falls below this [s]
  double cell_skin = 0.1;      ///< cells are (1 + skin) 2h; the lists are rebuilt when a particle moved h skin
  bool rebuild_every_step = false;  ///< true: rebuild the cell lists before every step (no skin check)
  /// 1: cells of (1 + skin) 2h, 3^D visited; 2: half that, 5^D visited; 0: by dimension (cells_per_support_for)
  int cells_per_support = 0;
  bool row_ranges = true;           ///< neighbour loops take each row of cells as one particle range
  /// Neighbour loops over Verlet lists built at every rebuild (neighbour_list.hpp) instead of the cells; same pairs
  /// and, with one lane, the same sums (the order differs only where a row wraps around a periodic axis).
  bool neighbour_list = true;
  /// The skin rule's margin in steps of the fastest particle's motion (neighbour_maintenance.hpp); < 0: by the
  /// integrator (2 for the midpoint scheme, 0 for the leapfrog; skin_margin_for()).
  double skin_margin_steps = -1;
  /// With the lists, the walls' rows hold their fluid (mixture) neighbours only: in both solvers only the wall passes
  /// read a wall's row, and they skip wall neighbours (the same pairs are visited, in the same order).
  bool wall_rows_fluid_only = true;
  bool wall_no_tension = true;      ///< Adami walls: extrapolated fluid pressure floored at p_background
  int lanes = 0;       ///< GPU threads per particle in the mixture/fluid passes (lanes.hpp); 0: auto_lanes(n, dim)
  int wall_lanes = 8;  ///< GPU threads per wall particle in the wall passes when they run over the wall list
  int wall_list = -1;  ///< 1: wall passes over the wall list; 0: over all particles (the reference); -1: auto
  /// The pressure pass (single-phase) or the state pass (two-phase) packs what the neighbour loops read of a
  /// neighbour into one record per particle (kernels/pair_state.cuh; same results; in float 48 B more per particle,
  /// the position included; two-phase 32 B in 2D and 48 B in 3D; about twice that in double); false reads the fields
  /// one by one. Used on the CPU too.
  bool pair_records = true;
  /// With a fixed dt, steps between evaluations of the adaptive limit (only reported then: one reduction and one
  /// host round trip saved on the others).
  int fixed_dt_check_interval = 16;
  /// The dt reduction and its choice stay on the device; the host reads the dt back with the end-of-step
  /// reduction, in one copy (step_record.hpp: one host round trip per step instead of two; the same dt to the bit).
  /// With an implicit viscosity (whose solves need the dt on the host first) the step keeps the host path.
  bool dt_on_device = true;
  /// With the dt on the device, the end-of-step reduction (watchdog, skin check, largest speeds) runs inside the
  /// update's kernel (update_and_reduce_into) instead of as a pass of its own; the same values either way. For the
  /// A/B of docs/performance.md: on one binary it made no difference on the H100 (SPHERIC, the 2D dam break: 0.0 %;
  /// the 2D collapse, leapfrog or midpoint: the fused form 0.3 to 1.4 % slower), so it is off by default (session 18).
  bool fused_end_reduction = false;
  /// Granular scenes, with the dt on the device: the end-of-step check of step n (watchdog, skin check, largest
  /// speeds) runs in step n + 1's dt reduction, which reads the same state (the walls' and rates passes do not move
  /// it), instead of as a pass of its own: one reduction pass per step fewer, and the same dt. A failed check holds
  /// step n + 1 on the device (its update does nothing), so the failure is reported at step n with the state of step
  /// n, as before. What changes: the rebuild decision for step n + 2 comes from the state of step n, its reach
  /// adding a bound on step n + 1's motion (NeighbourMaintenance::update_lagged), and the last state of a run (or the
  /// one an output reads) is checked apart (GranularSolver::check_deferred). Not with gpu.fused_end_reduction, nor
  /// with a fixed dt whose adaptive limit is checked only every few steps (fixed_dt_check_interval > 1).
  bool end_check_in_dt = true;
  /// Granular scenes with end_check_in_dt and a known bound on dt (the acoustic limit cfl h / c0, or the fixed dt):
  /// GranularSolver::advance() launches step n + 1 before it reads step n's record back, so the GPU does not wait
  /// for the host between steps. The rebuild decision for step n + 2 then comes from the record of step n (its reach
  /// bounding two steps of motion: NeighbourMaintenance::decide_ahead), by step() and advance() alike, so both give
  /// the same bits. Off: the decision one step late (end_check_in_dt alone), and advance() waits after every step.
  bool launch_ahead = true;

  /// The skin rule's margin (skin_margin_steps, or by the integrator when it is negative).
  double skin_margin_for(TimeIntegrator i) const {
    if (skin_margin_steps >= 0) return skin_margin_steps;
    return i == TimeIntegrator::verlet ? 0.0 : 2.0;
  }

  /// The leapfrog's Euler interval: verlet_euler_interval, or by scene where it is 0. Single-phase 40. Granular 4:
  /// with 40 the two-phase leapfrog's pore pressure in a deposit was ~3x noisier than the midpoint scheme's (its
  /// parasitic mode; every 4th step gives the midpoint's level, docs/numerics.md, session 18).
  int euler_interval_for(bool granular) const {
    return verlet_euler_interval > 0 ? verlet_euler_interval : (granular ? 4 : 40);
  }
  /// Whether leapfrog step `step` is a forward Euler step: every euler_interval_for() steps, and where there is no
  /// level n - 1 or no previous dt (a fresh scene, a checkpoint of a midpoint run).
  bool leapfrog_euler(std::uint64_t step, bool has_prev, double dt_prev, bool granular) const {
    return !has_prev || !(dt_prev > 0) || step % static_cast<std::uint64_t>(euler_interval_for(granular)) == 0;
  }

  /// Whether the end-of-step reduction runs in the update's kernel: fused_end_reduction, with the dt on the device.
  bool fused_end(bool dt_on_device) const { return dt_on_device && fused_end_reduction; }
  /// Whether a step whose dt is chosen on the device runs the end-of-step check of the step before in its dt
  /// reduction (end_check_in_dt); the same at every step of a run.
  bool end_check_in_dt_reduction() const {
    return end_check_in_dt && !fused_end_reduction && !(fixed_dt > 0 && fixed_dt_check_interval > 1);
  }
  /// Throws std::invalid_argument for settings no solver accepts (those the parameter ranges cannot express).
  void validate() const {
    if (integrator == TimeIntegrator::verlet && verlet_euler_interval < 0)
      throw std::invalid_argument("time.verlet_euler_interval must be >= 0 (0: by scene)");
    if (lagged_strain > 0 && integrator != TimeIntegrator::verlet)
      throw std::invalid_argument("time.lagged_strain needs time.integrator = verlet (the midpoint scheme's two "
                                  "evaluations per step have no rates pass of the step before to take the strain "
                                  "rates from); set time.integrator = verlet or time.lagged_strain = auto");
  }

  /// The time-step rule as plain numbers (for the device).
  DtRule dt_rule() const { return DtRule{cfl_acoustic, cfl_force, cfl_viscous, fixed_dt, dt_min}; }

  /// True when step `step` (0-based) can skip the adaptive-limit reduction: fixed dt, not a check step, and an
  /// estimate exists (after a restart the first step computes one).
  bool skip_dt_reduction(std::uint64_t step, double dt_adaptive) const {
    return fixed_dt > 0 && fixed_dt_check_interval > 1 && dt_adaptive > 0 &&
           step % static_cast<std::uint64_t>(fixed_dt_check_interval) != 0;
  }
};


/// The cells per support a solver uses: the requested 1 or 2, or for 0 ("auto") 2 in 3D and 1 in 2D. On the H100
/// two cells per support cut SPHERIC's step by 14 % (25 % with row ranges) but slowed the 2D collapse (docs/performance.md).
inline int cells_per_support_for(int requested, int dim) { return requested != 0 ? requested : (dim == 3 ? 2 : 1); }

/// Raised when the state becomes unphysical (NaN, particle out of the domain, dt collapse).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The time step chosen on the host from the reduced maxima (time_step_limits); throws NumericalError (naming the
/// step, the time, the active limit and `context`) when the adaptive dt falls below numerics.dt_min or is not
/// finite.
inline TimeStepChoice choose_time_step(const Numerics& n, double h, double c, double vmax, double amax, double numax,
                                       std::uint64_t step, double time, const std::string& context) {
  const DtRule rule = n.dt_rule();
  const TimeStepChoice r = time_step_limits(rule, h, c, vmax, amax, numax);
  if (time_step_collapsed(rule, r)) throw NumericalError(time_step_collapse_message(rule, r, step, time, context));
  return r;
}

/// The time step a step record holds (chosen on the device, Numerics::dt_on_device); throws NumericalError with
/// choose_time_step's message when it collapsed (the stages then did nothing).
template <int K>
TimeStepChoice recorded_time_step(const Numerics& n, const StepRecord<K>& r, std::uint64_t step, double time) {
  const TimeStepChoice c = r.choice();
  if (r.collapsed) throw NumericalError(time_step_collapse_message(n.dt_rule(), c, step, time, r.context()));
  return c;
}


/// The watchdog's rare path, shared by the solvers: the index of the first particle whose state is non-finite, whose
/// density is not positive, that left a non-periodic side of the domain or (when `phi` is given) whose phi_s is
/// outside [0, phi_max]; h.size() when there is none.
template <int D>
std::size_t first_bad_particle(const HostParticles<D>& h, const Domain<D>& dom, const std::vector<real>* phi = nullptr,
                               real phi_max = 1) {
  for (std::size_t i = 0; i < h.size(); ++i) {
    bool out = !(h.rho[i] > 0) || !std::isfinite(h.rho[i]) || !std::isfinite(h.pressure[i]);
    if (phi) out = out || (*phi)[i] < 0 || (*phi)[i] > phi_max;
    for (int a = 0; a < D; ++a) {
      out = out || !std::isfinite(h.pos[i][a]) || !std::isfinite(h.vel[i][a]);
      if (!((dom.periodic >> a) & 1u)) out = out || h.pos[i][a] < dom.lo[a] || h.pos[i][a] > dom.hi[a];
    }
    if (out) return i;
  }
  return h.size();
}

/// The watchdog's speed bound, shared by the solvers: a particle (either phase) faster than the sound speed c0 means
/// the weakly compressible state has blown up even while every value is still finite (e.g. grains thrown out of a
/// bed). Called (rarely) when the step's largest squared speed `max_speed2` exceeds c0^2; names the fastest particle.
template <int D>
[[noreturn]] void speed_bound_failure(double max_speed2, double c0, const HostParticles<D>& h, std::uint64_t step,
                                      double time, double dt, DtLimit limit) {
  std::size_t k = 0;
  double best = -1;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (h.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) continue;
    double u2 = double(norm2(h.vel[i]));
    if (!h.vel_s.empty()) u2 = std::max(u2, double(norm2(h.vel_s[i])));
    if (!(u2 <= best)) {
      best = u2;
      k = i;
    }
  }
  std::ostringstream s;
  s << "numerical failure at step " << step << ", t = " << time << " s (dt = " << dt << " s, limit " << to_string(limit)
    << "): speed " << std::sqrt(max_speed2) << " m/s above the sound speed c0 = " << c0
    << " m/s (the weakly compressible model needs |u| << c0: the flow has blown up)";
  if (k < h.size()) {
    s << "; fastest: particle id " << h.id[k] << " at (";
    for (int a = 0; a < D; ++a) s << (a ? ", " : "") << h.pos[k][a];
    s << ")";
  }
  throw NumericalError(s.str());
}

/// Integral diagnostics of the particle set (fluid particles only), accumulated in double.
template <int D>
struct Diagnostics {
  double mass = 0;
  std::array<double, D> momentum{};
  double kinetic_energy = 0;
  double max_speed = 0;
};

/// Single-phase WCSPH solver in D dimensions (Feat = FluidFeatures<D>).
template <class Feat>
class FluidSolver {
 public:
  static constexpr int D = Feat::dim;
  static_assert(Feat::phases == Phases::fluid, "FluidSolver runs single-phase scenes; use the two-phase solver");

  FluidSolver(const HostParticles<D>& particles, const Domain<D>& domain, const FluidModel<D>& model,
              const Numerics& numerics)
      : domain_(domain), model_(model), num_(numerics) {
    if (particles.size() == 0) throw std::invalid_argument("the scene has no particles");
    if (numerics.lagged_strain > 0)  // before validate(), whose message would point at the integrator
      throw std::invalid_argument("time.lagged_strain applies to granular scenes (it lags their strain-rate "
                                  "closures); this scene is single-phase and has none: set time.lagged_strain = auto");
    numerics.validate();
    if (particles.size() >= (1u << 29)) throw std::invalid_argument("more than 2^29 particles");
    model_.eta2 = real(0.01) * model_.h * model_.h;
    const real cell = real(2) * model_.h * real(1.0 + num_.cell_skin);
    grid_ = make_cell_grid<D, real>(domain.lo, domain.hi, domain.periodic, cell,
                                    cells_per_support_for(num_.cells_per_support, D),
                                    num_.row_ranges);
    store_.upload(particles);
    nb_.configure(grid_, model_.h, num_.cell_skin, num_.rebuild_every_step, num_.neighbour_list,
                  num_.skin_margin_for(num_.integrator), num_.wall_rows_fluid_only);
    n_ = store_.size();
    const index_t walls = count_walls(particles.type);
    resolve_teams(num_, n_, walls, D);
    walls_.configure(num_.wall_list > 0 ? walls : 0);  // the list only where the wall passes use it
    walls_.update(store_.view().type, n_);
    if (num_.pair_records) pair_.resize(n_);  // written by every pressure update before a neighbour loop reads it
    if (leapfrog()) leapfrog_has_prev_ = store_.enable_leapfrog(particles);
  }

  /// True when the neighbour loops read the packed records (numerics.pair_records).
  bool pair_records() const { return pair_.allocated(); }

  /// Advances the state by one time step.
  void step() {
    if (nb_.due()) rebuild_neighbours();
    if (leapfrog()) {
      leapfrog_step();
      return;
    }
    compute_rates();
    choose_dt();
    const bool dyn = model_.wall_model == WallModel::dynamic;
    auto v = store_.view();
    {
      profile::Scope prof("stage:integrate");
      parallel_for("predictor", n_,
                   kernels::Predictor<D>{v, store_.pos0.data(), store_.vel0.data(), store_.rho0.data(), grid_,
                                         stage_dt(0.5), dyn});
    }
    compute_rates();
    {
      profile::Scope prof("stage:integrate");
      parallel_for("corrector", n_,
                   kernels::Corrector<D>{v, store_.pos0.data(), store_.vel0.data(), store_.rho0.data(), grid_,
                                         stage_dt(1.0), dyn});
    }
    end_of_step();  // advances time and the step count
  }

  /// True when the step is the one-evaluation leapfrog (Numerics::integrator = verlet).
  bool leapfrog() const { return num_.integrator == TimeIntegrator::verlet; }

  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  double dt() const { return dt_; }
  DtLimit dt_limit() const { return limit_; }
  /// The adaptive dt computed at the last step (equal to dt() unless a fixed dt is set; then it is the estimate of
  /// the last check step, Numerics::fixed_dt_check_interval).
  double dt_adaptive() const { return dt_adaptive_; }
  index_t size() const { return n_; }
  const FluidModel<D>& model() const { return model_; }
  const CellGrid<D, real>& grid() const { return grid_; }
  const Domain<D>& domain() const { return domain_; }
  std::uint64_t neighbour_builds() const { return nb_.builds(); }
  /// The neighbour lists in use (sph.neighbour_list): row length, 0 when the loops walk the cells.
  index_t neighbour_list_capacity() const { return nb_.list_capacity(); }
  /// The neighbour lists in use (empty when the loops walk the cells) and the cell tables they were built from, in
  /// the current particle order (for tests that check the rows against the cell walk).
  NeighbourListView neighbour_list() const { return nb_.list(); }
  const index_t* cell_start() const { return nb_.cell_start(); }
  const index_t* cell_end() const { return nb_.cell_end(); }
  /// True when the next step starts with a rebuild (the skin rule found the lists too stale).
  bool neighbour_rebuild_due() const { return nb_.due(); }
  /// The decision for the step after the next one: -1, none (only granular scenes launch steps ahead).
  int neighbour_rebuild_due_after() const { return -1; }

  /// Runs the watchdog on the present state (e.g. the initial one, before anything is written): throws
  /// NumericalError naming the first bad particle.
  void check_state() {
    refresh();
    watch(end_of_step_maxima());
  }

  /// Positions at the last neighbour build, in the current particle order (saved in checkpoints).
  std::vector<Vec<D, real>> neighbour_reference() const { return nb_.reference(); }
  /// Restores the neighbour lists of a checkpoint (call after set_clock) so the resumed run is bit-identical.
  /// `due`: the checkpoint's rebuild decision (neighbour_rebuild_due()), or -1 (an older checkpoint): decided from
  /// the state, as the step that wrote it did. (`due_after` is for granular scenes' launch-ahead; unused here.)
  void restore_neighbour_reference(const std::vector<Vec<D, real>>& ref, int due = -1, int due_after = -1) {
    (void)due_after;
    nb_.restore(store_, ref, due);
    walls_.update(store_.view().type, n_);
    records_current_ = false;
    if (nb_.due() || due >= 0) return;  // rebuilt, or the checkpoint's own decision
    const auto m = end_of_step_maxima();
    nb_.update(m.v[1], m.v[2], dt_);
  }

  /// Restores the clock after loading a checkpoint.
  void set_clock(double time, std::uint64_t steps, double dt) {
    time_ = time;
    steps_ = steps;
    dt_ = dt;
  }

  /// Copies the particle state (in the current sorted order; the id field gives the original numbering).
  HostParticles<D> snapshot() const { return store_.download(); }

  /// Mass, momentum, kinetic energy and maximum speed of the fluid particles.
  Diagnostics<D> diagnostics() {
    auto v = store_.view();
    Diagnostics<D> d;
    constexpr std::uint8_t kF = static_cast<std::uint8_t>(ParticleType::fluid);
    d.mass = reduce_sum<double>(n_, FluidSum{v, -1}, 0.0);
    for (int a = 0; a < D; ++a) d.momentum[a] = reduce_sum<double>(n_, FluidSum{v, a}, 0.0);
    d.kinetic_energy = reduce_sum<double>(n_, FluidSum{v, D}, 0.0);
    d.max_speed = std::sqrt(reduce_max<double>(n_, MaxSpeed2{v}, 0.0));
    (void)kF;
    return d;
  }

  /// Names and units of the probe columns, per point (see probe()).
  static std::vector<std::string> probe_columns() {
    std::vector<std::string> c{"p", "rho"};
    for (int a = 0; a < D; ++a) c.push_back(std::string("u") + char('x' + a));
    c.push_back("completeness");
    return c;
  }
  static std::vector<std::string> probe_units() {
    std::vector<std::string> u{"Pa", "kg/m^3"};
    for (int a = 0; a < D; ++a) u.push_back("m/s");
    u.push_back("-");
    return u;
  }
  /// Recomputes pressures for the current state (before output).
  void refresh() {
    if (nb_.due()) rebuild_neighbours();
    update_pressure();
  }

  /// SPH-interpolated (Shepard-normalised) pressure, density and velocity at fixed points; one row per point:
  /// {p, rho, u_0, .., u_{D-1}, sum_b V_b W} (the last is the kernel completeness: < 0.5 means the point is dry).
  std::vector<std::vector<double>> probe(const std::vector<Vec<D, real>>& points) {
    const index_t np = static_cast<index_t>(points.size());
    if (np == 0) return {};
    constexpr int ncol = D + 3;
    DeviceBuffer<Vec<D, real>> dp;
    dp.upload(points);
    DeviceBuffer<double> out(static_cast<std::size_t>(np) * ncol);
    if (nb_.due()) rebuild_neighbours();
    update_pressure();
    parallel_for("probe", np,
                 ProbeKernel{store_.view(), grid_, nb_.cell_start(), nb_.cell_end(),
                             SmoothingKernel<D, real>(model_.kernel, model_.h), dp.data(), out.data()});
    const auto h = out.download();
    std::vector<std::vector<double>> rows(np, std::vector<double>(ncol));
    for (index_t i = 0; i < np; ++i)
      for (int c = 0; c < ncol; ++c) rows[i][c] = h[static_cast<std::size_t>(i) * ncol + c];
    return rows;
  }

  /// Direct access for tests and extensions (the next step then recomputes every pressure and record).
  ParticleStore<Feat>& store() {
    records_current_ = false;
    return store_;
  }
  /// Whether the leapfrog's update also writes the fluid's pressures and records, so that the next evaluation skips
  /// the EosPressure pass when no rebuild comes between (default on; off for tests: the same bits either way).
  void set_records_in_update(bool on) { records_in_update_ = on; }

 // Reduction and probe functors; public because nvcc needs kernel argument types to be accessible.
  struct FluidSum {
    ParticleView<D> v;
    int what;  // -1: mass, 0..D-1: momentum component, D: kinetic energy
    GRANSPH_HD double operator()(index_t i) const {
      if (v.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) return 0.0;
      const double m = v.mass[i];
      if (what < 0) return m;
      if (what < D) return m * double(v.vel[i][what]);
      return 0.5 * m * double(norm2(v.vel[i]));
    }
  };
  struct MaxSpeed2 {
    ParticleView<D> v;
    GRANSPH_HD double operator()(index_t i) const {
      if (v.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) return 0.0;
      return double(norm2(v.vel[i]));
    }
  };
  struct MaxAcc2 {
    ParticleView<D> v;
    const Vec<D, real>* acc_diss = nullptr;  ///< the leapfrog's dissipative part, added when given
    GRANSPH_HD double operator()(index_t i) const {
      if (v.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) return 0.0;
      return double(norm2(acc_diss ? v.acc[i] + acc_diss[i] : v.acc[i]));
    }
  };
  /// {|u|^2, |a|^2} of the fluid particles, for the time step.
  struct DtMaxima {
    ParticleView<D> v;
    const Vec<D, real>* acc_diss = nullptr;
    GRANSPH_HD Maxima<2> operator()(index_t i) const {
      Maxima<2> m;
      m.v[0] = MaxSpeed2{v}(i);
      m.v[1] = MaxAcc2{v, acc_diss}(i);
      return m;
    }
  };
  /// {bad (0/1), squared displacement since the neighbour build, |u|^2, |u|^2 of the fluid} of every particle.
  struct EndOfStep {
    ParticleView<D> v;
    Domain<D> dom;
    const Vec<D, real>* ref;
    GRANSPH_HD Maxima<4> operator()(index_t i) const {
      Maxima<4> m;
      m.v[0] = BadCount{v, dom}(i);
      m.v[1] = displacement2<D>(dom, v.pos[i], ref[i]);
      m.v[2] = double(norm2(v.vel[i]));
      m.v[3] = v.type[i] == static_cast<std::uint8_t>(ParticleType::fluid) ? m.v[2] : 0.0;
      return m;
    }
  };
  /// 1 for a particle whose state is not finite or that left a non-periodic side of the domain.
  struct BadCount {
    ParticleView<D> v;
    Domain<D> dom;
    GRANSPH_HD double operator()(index_t i) const {
      const Vec<D, real> x = v.pos[i];
      double s = double(v.rho[i]) + double(norm2(v.vel[i])) + double(v.pressure[i]);
      bool bad = !(s == s) || !(s < 1e300 && s > -1e300);
      for (int a = 0; a < D; ++a) {
        if (!(x[a] == x[a])) bad = true;
        if (!((dom.periodic >> a) & 1u) && (x[a] < dom.lo[a] || x[a] > dom.hi[a])) bad = true;
      }
      if (!(v.rho[i] > real(0))) bad = true;
      return bad ? 1.0 : 0.0;
    }
  };
  struct ProbeKernel {
    ParticleView<D> v;
    CellGrid<D, real> grid;
    const index_t* cs;
    const index_t* ce;
    SmoothingKernel<D, real> W;
    const Vec<D, real>* pts;
    double* out;
    GRANSPH_HD void operator()(index_t k) const {
      constexpr int ncol = D + 3;
      double sw = 0, sp = 0, sr = 0, su[D] = {};
      const real s = W.support();
      for_each_neighbour(grid, cs, ce, v.pos, pts[k], s * s, [&](index_t b, const Vec<D, real>&, real r2) {
        if (v.type[b] != static_cast<std::uint8_t>(ParticleType::fluid)) return;
        const double w = double(W.W(sqrt(r2))) * double(v.mass[b]) / double(v.rho[b]);
        sw += w;
        sp += w * v.pressure[b];
        sr += w * v.rho[b];
        for (int a = 0; a < D; ++a) su[a] += w * v.vel[b][a];
      });
      const double inv = sw > 0 ? 1.0 / sw : 0.0;
      out[k * ncol + 0] = sp * inv;
      out[k * ncol + 1] = sr * inv;
      for (int a = 0; a < D; ++a) out[k * ncol + 2 + a] = su[a] * inv;
      out[k * ncol + 2 + D] = sw;
    }
  };

 private:
  void rebuild_neighbours() {
    profile::Scope prof("stage:neighbours");
    nb_.rebuild(store_);
    walls_.update(store_.view().type, n_);
    records_current_ = false;  // re-sorted: the records are in the old order
  }
  void update_pressure() {
    records_current_ = false;
    auto v = store_.view();
    parallel_for("eos_pressure", n_,
                 kernels::EosPressure<D>{v, model_.eos, model_.wall_model == WallModel::dynamic, pair_.data()});
    update_wall_state();
  }
  /// The Adami walls' extrapolated state (after the fluid's pressures and records).
  void update_wall_state() {
    auto v = store_.view();
    if (model_.wall_model == WallModel::adami) {
      for_walls(walls_, num_, n_, "adami_wall_state",
                kernels::AdamiWallState<D>{v, grid_, nb_.cell_start(), nb_.cell_end(),
                                           SmoothingKernel<D, real>(model_.kernel, model_.h), model_.eos,
                                           model_.gravity, num_.wall_no_tension, pair_.data(), nb_.list(),
                                           nb_.wall_rows_fluid_only()});
    }
  }
  void compute_rates() {
    profile::Scope prof("stage:rates");
    if (records_current_) {  // the last leapfrog update did EosPressure's work: the Adami walls' state only
      update_wall_state();
      records_current_ = false;
    } else {
      update_pressure();
    }
    if (leapfrog()) {  // the dissipative rates apart, for the leapfrog's lag
      parallel_for_lanes("fluid_rates", n_, num_.lanes,
                         kernels::FluidRates<D, true>{store_.view(), grid_, nb_.cell_start(), nb_.cell_end(), model_,
                                                      pair_.data(), nb_.list(), store_.acc_diss.data(),
                                                      store_.drho_diss.data()});
      return;
    }
    parallel_for_lanes("fluid_rates", n_, num_.lanes,
                       kernels::FluidRates<D>{store_.view(), grid_, nb_.cell_start(), nb_.cell_end(), model_,
                                              pair_.data(), nb_.list()});
  }
  /// One leapfrog step (kernels/verlet_integrate.cuh): one rates evaluation, then one update; a forward Euler
  /// step at every step number that is a multiple of Numerics::euler_interval_for(), and where there is no level
  /// n - 1 (a fresh scene, or a checkpoint of a midpoint run). The schedule follows the step count, and checkpoints
  /// keep level n - 1 (HostParticles::vel_prev ...), so a resumed run is bit-identical to the uninterrupted one.
  void leapfrog_step() {
    const double dt_prev = dt_;  // the last step's dt: choose_dt() overwrites dt_ on the host path
    compute_rates();
    choose_dt();
    const bool euler = num_.leapfrog_euler(steps_, leapfrog_has_prev_, dt_prev, false);
    auto v = store_.view();
    const kernels::VerletStep<D> update{v, store_.vel0.data(), store_.rho0.data(), store_.rho_carry_prev.data(),
                                        store_.acc_diss.data(), store_.drho_diss.data(),
                                        store_.acc_diss_prev.data(), store_.drho_diss_prev.data(), grid_,
                                        stage_dt(1.0), real(dt_prev), euler,
                                        model_.wall_model == WallModel::dynamic,
                                        records_in_update_ ? pair_.data() : nullptr, model_.eos};
    {
      profile::Scope prof("stage:integrate");
      // The end-of-step reduction in the update's kernel, when fused: it reads only the particle updated.
      if (num_.fused_end(dt_on_device_)) {
        update_and_reduce_into("verlet", n_, update, EndOfStep{v, domain_, nb_.reference_data()},
                               Maxima<4>::filled(0), MaxOf<4>(), record_.end());
      } else {
        parallel_for("verlet", n_, update);
      }
    }
    leapfrog_has_prev_ = true;
    records_current_ = update.pair != nullptr;
    end_of_step(num_.fused_end(dt_on_device_));
  }
  /// The dt of this step: on the host (fixed dt between check steps, or Numerics::dt_on_device off), or left on the
  /// device in the step record (the stages read it there; end_of_step() reads it back).
  void choose_dt() {
    dt_on_device_ = false;
    if (num_.skip_dt_reduction(steps_, dt_adaptive_)) {  // fixed dt: the adaptive limit only every k steps
      dt_ = num_.fixed_dt;
      limit_ = DtLimit::fixed;
      return;
    }
    profile::Scope prof("stage:dt");
    if (num_.dt_on_device) {
      // The choice runs in the reduction's last block (its epilogue): no launch of its own.
      transform_reduce_index_into(n_, DtMaxima{store_.view(), store_.acc_diss.data()}, Maxima<2>::filled(0),
                                  MaxOf<2>(), record_.dt_maxima(),
                                  ChooseStepOnDevice<2>{record_.data(), num_.dt_rule(), double(model_.h),
                                                        double(model_.eos.c0), double(model_.nu)});
      dt_on_device_ = true;
      return;
    }
    const auto m = transform_reduce_index(n_, DtMaxima{store_.view(), store_.acc_diss.data()}, Maxima<2>::filled(0),
                                          MaxOf<2>());
    const double vmax = std::sqrt(m.v[0]);
    const double amax = std::sqrt(m.v[1]);
    const auto c = choose_time_step(num_, model_.h, model_.eos.c0, vmax, amax, model_.nu, steps_, time_,
                                    time_step_context(vmax, amax));
    dt_ = c.dt;
    dt_adaptive_ = c.dt_adaptive;
    limit_ = c.limit;
  }
  Maxima<4> end_of_step_maxima() {
    return transform_reduce_index(n_, EndOfStep{store_.view(), domain_, nb_.reference_data()},
                                  Maxima<4>::filled(0), MaxOf<4>());
  }
  /// A stage's dt: `fraction` of the step's dt, from the host or the step record.
  StageDt stage_dt(double fraction) { return record_.stage_dt(fraction, dt_on_device_, dt_); }
  /// The watchdog and the neighbour skin check, in one reduction; with the dt chosen on the device, its read-back
  /// comes in the same copy (the step's one host round trip). `reduced`: the update already wrote that reduction
  /// into the step record (update_and_reduce_into). Advances the time and the step count.
  void end_of_step(bool reduced = false) {
    profile::Scope prof("stage:watchdog");
    Maxima<4> m;
    if (dt_on_device_) {
      if (!reduced)
        transform_reduce_index_into(n_, EndOfStep{store_.view(), domain_, nb_.reference_data()},
                                    Maxima<4>::filled(0), MaxOf<4>(), record_.end());
      const StepRecord<2> r = record_.read();
      const TimeStepChoice ch = recorded_time_step(num_, r, steps_, time_);
      dt_ = ch.dt;
      dt_adaptive_ = ch.dt_adaptive;
      limit_ = ch.limit;
      m = r.end;
    } else {
      m = end_of_step_maxima();
    }
    time_ += dt_;
    ++steps_;
    watch(m);
    nb_.update(m.v[1], m.v[2], dt_);
  }
  /// Throws NumericalError (naming the first bad or the fastest particle) when the reduced state is bad.
  void watch(const Maxima<4>& m) {
    if (!(m.v[0] == 0)) {
      const double bad = reduce_sum<double>(n_, BadCount{store_.view(), domain_}, 0.0);
      // Rare path: find and name the first bad particle.
      const auto h = store_.download();
      std::ostringstream s;
      s << "numerical failure at step " << steps_ << ", t = " << time_ << " s (dt = " << dt_ << " s, limit "
        << to_string(limit_) << "): " << bad << " particle(s) non-finite, non-positive density or outside the domain";
      const std::size_t i = first_bad_particle<D>(h, domain_);
      if (i < h.size()) {
        s << "; first: particle id " << h.id[i] << " (" << (h.type[i] == 0 ? "fluid" : "wall") << ") at (";
        for (int a = 0; a < D; ++a) s << (a ? ", " : "") << h.pos[i][a];
        s << "), rho = " << h.rho[i] << ", p = " << h.pressure[i];
      }
      throw NumericalError(s.str());
    }
    if (model_.eos.c0 > 0 && !(m.v[3] <= double(model_.eos.c0) * double(model_.eos.c0)))  // rare path: download only then
      speed_bound_failure<D>(m.v[3], model_.eos.c0, store_.download(), steps_, time_, dt_, limit_);
  }

  Domain<D> domain_;
  FluidModel<D> model_;
  Numerics num_;
  CellGrid<D, real> grid_{};
  ParticleStore<Feat> store_;
  NeighbourMaintenance<D> nb_;
  WallList walls_;
  DeviceBuffer<kernels::FluidPairState<D>> pair_;  // numerics.pair_records: the neighbour loops' records
  index_t n_ = 0;
  double time_ = 0, dt_ = 0, dt_adaptive_ = 0;
  std::uint64_t steps_ = 0;
  DtLimit limit_ = DtLimit::acoustic;
  StepRecordBuffer<2> record_;  // the step's dt and end-of-step reduction, on the device (Numerics::dt_on_device)
  bool dt_on_device_ = false;   // this step's dt is in record_, not yet in dt_
  bool leapfrog_has_prev_ = false;  // the leapfrog's level n - 1 exists (else its next step is a forward Euler one)
  bool records_in_update_ = true;   // the leapfrog's update writes the pressures and records (set_records_in_update)
  bool records_current_ = false;    // ... and did so after the last pressure update, with no re-sort since
};

}  // namespace gransph
