/// @file granular_solver.hpp
/// @brief The step loop of granular scenes: two-phase (the paper's model) or dry granular.
#pragma once

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iostream>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "two_phase_closures.cuh"
#include "two_phase_implicit_viscosity.cuh"
#include "two_phase_integrate.cuh"
#include "two_phase_rates.cuh"
#include "two_phase_verlet.cuh"
#include "two_phase_walls.cuh"
#include "gransph/core/algorithms.hpp"
#include "gransph/core/maxima.hpp"
#include "gransph/neighbours/neighbour_search.hpp"
#include "gransph/solver/fluid_solver.hpp"
#include "gransph/solver/granular_model.hpp"
#include "gransph/solver/wall_list.hpp"

namespace gransph {

/// Integral diagnostics of a granular scene (double accumulation).
template <int D>
struct GranularDiagnostics {
  double fluid_mass = 0;     ///< sum of the fluid masses (two-phase) [kg or kg/m]
  double solid_volume = 0;   ///< sum Phi (two-phase) or sum m / rho_s (dry) [m^D]
  double kinetic_fluid = 0;  ///< sum 1/2 phi_f rho_f V |u_f|^2
  double kinetic_solid = 0;  ///< sum 1/2 phi_s rho_s V |u_s|^2
  double max_speed_fluid = 0, max_speed_solid = 0;
  std::array<double, D> mixture_momentum{};  ///< sum (rho~ u_f + phi_s rho_s u_s) V
};

/// Solver of granular scenes. Feat::phases is two_phase (each particle carries both phases and moves with the fluid)
/// or dry_granular (the particles are the grains).
template <class Feat>
class GranularSolver {
 public:
  static constexpr int D = Feat::dim;
  static constexpr bool kTwoPhase = Feat::two_phase;
  static_assert(Feat::has_solid, "GranularSolver needs a granular phase; use FluidSolver for single-phase scenes");

  GranularSolver(const HostParticles<D>& particles, const Domain<D>& domain, const GranularModel<D>& model,
                 const Numerics& numerics, real alpha_av = 0)
      : domain_(domain), m_(model), num_(numerics), alpha_av_(alpha_av) {
    if (particles.size() == 0) throw std::invalid_argument("the scene has no particles");
    if (!Feat::dilatancy && model.dilatancy.c1K > 0)
      throw std::invalid_argument("dilatancy.c1K > 0, but this problem is compiled without dilatancy "
                                  "(Features<..., Dilatancy = false>); set dilatancy.c1K = 0");
    if (!Feat::turbulence && model.smagorinsky.Cs > 0)
      throw std::invalid_argument("turbulence.Cs > 0, but this problem is compiled without turbulence "
                                  "(Features<..., Turbulence = false>); set turbulence.Cs = 0");
    if (!kTwoPhase && model.implicit_viscosity)
      throw std::invalid_argument("rheology.viscous_scheme = implicit is implemented for two-phase scenes only; use "
                                  "rheology.viscous_scheme = explicit for dry granular scenes");
    if (numerics.integrator == TimeIntegrator::verlet && (model.implicit_viscosity || model.implicit_fluid_viscosity))
      throw std::invalid_argument("time.integrator = verlet needs the explicit viscous schemes (its update lags the "
                                  "dissipative rates by one step; the implicit solves run after a midpoint "
                                  "corrector); set rheology.viscous_scheme = explicit and fluid.viscous_scheme = "
                                  "explicit, or time.integrator = midpoint");
    numerics.validate();
    if (kTwoPhase && (particles.vel_s.size() != particles.size() || particles.solid_volume.size() != particles.size()))
      throw std::invalid_argument("two-phase scene without solid velocity / solid volume on every particle");
    const real cell = real(2) * m_.h * real(1.0 + num_.cell_skin);
    grid_ = make_cell_grid<D, real>(domain.lo, domain.hi, domain.periodic, cell,
                                    cells_per_support_for(num_.cells_per_support, D),
                                    num_.row_ranges);
    HostParticles<D> p = particles;
    if (!kTwoPhase) p.vel_s.clear();
    store_.upload(p);
    if (leapfrog()) leapfrog_has_prev_ = store_.enable_leapfrog(p);
    lagged_ = num_.lagged_strain_for(true);
    if (lagged_) strain_lag_ready_ = store_.enable_lagged_strain(p, kLaggedFluidStrain);
    if (const char* e = std::getenv("GRANSPH_LAGGED_CLOSURES_IN_UPDATE"); e && *e) closures_in_update_ = *e != '0';
    if (const char* e = std::getenv("GRANSPH_WALLS_IN_ONE_PASS"); e && *e) walls_in_one_pass_ = *e != '0';
    if (const char* e = std::getenv("GRANSPH_RECORD_COPY"); e && *e) record_in_host_memory_ = *e == '0';
    // A wall's row is read only by the wall passes (GranularWallsA/B), which skip wall neighbours: fluid-only rows
    // serve (Numerics::wall_rows_fluid_only); the strain, rates and implicit passes skip wall particles.
    nb_.configure(grid_, m_.h, num_.cell_skin, num_.rebuild_every_step, num_.neighbour_list,
                  num_.skin_margin_for(num_.integrator), num_.wall_rows_fluid_only);
    n_ = store_.size();
    const index_t walls = count_walls(p.type);
    // Granular scenes keep the 2D rule of auto_lanes in 3D too: its 3D rule (4 lanes) was measured on single-phase
    // SPHERIC, and in the 3D two-phase slab (278 400 particles) 2 lanes were the fastest, 4 lost 10-11 % (session 19);
    // the 2D leapfrog has a rule of its own (session 23).
    if (num_.lanes <= 0) num_.lanes = auto_granular_lanes(n_, D, leapfrog(), lagged_);
    resolve_teams(num_, n_, walls, 2);
    walls_.configure(num_.wall_list > 0 ? walls : 0);  // the list only where the wall passes use it
    walls_.update(store_.view().type, n_);
    // Numerics::launch_ahead needs a bound on dt: the fixed dt, or the acoustic limit cfl h / c0 (its wave speed is
    // max(c0, the solid's) and the largest speed adds to it, so the device's dt is never above this, to the bit).
    if (num_.fixed_dt > 0)
      dt_bound_ = num_.fixed_dt;
    else if (kTwoPhase && m_.eos.c0 > 0)
      dt_bound_ = num_.cfl_acoustic * double(m_.h) / double(m_.eos.c0);
    ahead_ = num_.launch_ahead && num_.dt_on_device && num_.end_check_in_dt_reduction() &&
             !implicit_solve_after_corrector() && dt_bound_ > 0 && std::isfinite(dt_bound_);
    // Derived fields; the fluid and relative-motion ones only in two-phase scenes.
    for (auto* b : {&phi_s_, &p_s_, &eta_s_, &gammadot_, &sound2_, &nu_dt_}) {
      b->resize(n_);
      fill(*b, real(0));
    }
    if constexpr (kTwoPhase) {
      for (auto* b : {&rho_f_, &eta_f_, &dsolid_}) {
        b->resize(n_);
        fill(*b, real(0));
      }
      acc_s_.resize(n_);
      vel_s_ghost_.resize(n_);
      if (num_.pair_records) pair_.resize(n_);  // filled by every state pass before it is read
      fill(acc_s_, Vec<D, real>::zero());
      fill(vel_s_ghost_, Vec<D, real>::zero());
      if (m_.implicit_viscosity || m_.implicit_fluid_viscosity) {  // CG work vectors, only when used
        for (auto* b : {&cg_rhs_, &cg_res_, &cg_dir_, &cg_adir_}) {
          b->resize(n_);
          fill(*b, Vec<D, real>::zero());
        }
        cg_diag_.resize(n_);
        fill(cg_diag_, real(1));
        if (kTwoPhase && m_.implicit_viscosity && m_.implicit_drag_coupling) {  // the corrector's drag, in the solve
          drag_beta_.resize(n_);
          fill(drag_beta_, real(0));
        }
        const auto iterations = static_cast<std::size_t>(m_.implicit_max_iterations);
        cg_sums_.resize(iterations + 1);
        cg_pap_.resize(iterations);
        cg_active_.resize(iterations + 1);
        cg_outcome_.resize(1);
        // GRANSPH_IMPLICIT_COUPLINGS=<capacity> in the environment overrides the table's size (0: none), for A/B
        // measurements; the iterates do not depend on it.
        if (const char* e = std::getenv("GRANSPH_IMPLICIT_COUPLINGS"); e && *e)
          cg_ell_capacity_ = static_cast<index_t>(std::max(0L, std::strtol(e, nullptr, 10)));
        // the table itself is allocated at the first solve, after every buffer that cannot do without memory
      }
    }
  }

  /// One step: launched, then its record read back and checked (the clock and the step count advance).
  void step() {
    launch_step();
    finish_step();
  }

  /// Steps until the clock reaches `horizon` (the first step that ends at or after it is the last), `max_steps` are
  /// done, or `keep_going()` (asked after every step) says stop; returns the steps made. The caller promises not to
  /// look at the state in between, so with Numerics::launch_ahead (ahead()) each step is launched before the record
  /// of the one before is read back, where the acoustic bound on dt shows that the clock will still be short of the
  /// horizon after that one, and the GPU does not wait for the host between steps. The same bits as that many step()
  /// calls. A failure (NumericalError) is reported at the step that made it, as by step(): a step launched after it
  /// was held on the device and left the state (positions, velocities, densities, solid volumes) as it was. Its
  /// host-side bookkeeping did move on (it may have rebuilt the lists and re-sorted, swapped the lagged strain rates,
  /// used up a rebuild decision), so a failed state written after it differs from one without launch-ahead there.
  template <class KeepGoing>
  std::uint64_t advance(double horizon, std::uint64_t max_steps, KeepGoing&& keep_going) {
    std::uint64_t done = 0;
    bool go = true;
    try {
      while (done < max_steps) {
        if (pending_ == 0) launch_step();
        if (go && ahead_ && done + 1 < max_steps && nb_.next_decided() && time_ + dt_bound_ < horizon) launch_step();
        finish_step();
        ++done;
        go = keep_going();
        if (pending_ == 0 && (!go || !(time_ < horizon))) break;
      }
    } catch (...) {
      pending_ = 0;  // a step launched after the failing one was held: nothing of it is left to read
      throw;
    }
    return done;
  }
  std::uint64_t advance(double horizon, std::uint64_t max_steps) {
    return advance(horizon, max_steps, [] { return true; });
  }
  /// Whether advance() launches steps ahead (Numerics::launch_ahead, with the end-of-step check in the dt reduction
  /// and a bound on dt: the acoustic limit cfl h / c0 or the fixed dt).
  bool ahead() const { return ahead_; }
  /// Steps launched before the record of the step before them was read back (advance() with launch-ahead).
  std::uint64_t steps_launched_ahead() const { return launched_ahead_; }

  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  double dt() const { return dt_; }
  double dt_adaptive() const { return dt_adaptive_; }
  DtLimit dt_limit() const { return limit_; }
  index_t size() const { return n_; }
  const GranularModel<D>& model() const { return m_; }
  const Domain<D>& domain() const { return domain_; }
  std::uint64_t neighbour_builds() const { return nb_.builds(); }
  /// The neighbour lists in use (sph.neighbour_list): row length, 0 when the loops walk the cells.
  index_t neighbour_list_capacity() const { return nb_.list_capacity(); }
  /// True when the next step starts with a rebuild (saved in checkpoints: with Numerics::end_check_in_dt it was
  /// decided from the state of the step before, which a resumed run does not have).
  bool neighbour_rebuild_due() const { return nb_.due(); }
  /// Numerics::launch_ahead: the rebuild decision for the step after the next one (1, 0, or -1 not made yet), also
  /// saved in checkpoints; -1 without launch-ahead.
  int neighbour_rebuild_due_after() const { return ahead_ ? nb_.due_after() : -1; }
  /// The rebuild threshold h skin [m]: the largest displacement from the reference positions the lists allow.
  double neighbour_threshold() const { return nb_.threshold(); }
  /// Numerics::end_check_in_dt: the watchdog over the current state, when the last step left its check to the next
  /// step's dt reduction (call before an output reads the state, and at the end of a run). Throws NumericalError as
  /// the step's own check would have; the rebuild decision is left as the step made it (so outputs change nothing).
  void check_deferred() {
    if (!end_deferred_) return;
    watch(end_of_step_maxima());
    end_deferred_ = false;
  }
  /// Whether the current state's end-of-step check is still to come (Numerics::end_check_in_dt).
  bool end_check_deferred() const { return end_deferred_; }
  /// Implicit solid viscosity: conjugate-gradient iterations of the last solve, their total, the largest relative
  /// residual at exit so far (0 when the scheme is explicit).
  int implicit_iterations() const { return cg_last_iterations_; }
  std::uint64_t implicit_iterations_total() const { return cg_total_iterations_; }
  double implicit_max_residual() const { return cg_max_residual_; }
  /// How often the implicit solve reads its stop flag back: n >= 1 after every n-th iteration, -1 first where the
  /// last solve stopped and then every 1/8 of that (the GPU default), 0 the backend's default (CPU: 1). Every
  /// choice gives the same iterates; only the iterations queued past the stop (which do nothing) differ.
  void set_implicit_read_interval(int n) { cg_read_interval_ = n; }
  /// Off-diagonal couplings stored per particle for the implicit solve's operator (kernels::ImplicitViscosityView;
  /// default 40 in 2D, 128 in 3D: ~1.5x the Wendland neighbours at h = 1.3 dp, 2 dp); 0 = none, the operator then
  /// searches the neighbours in every iteration. Particles with more couplings fall back to the search. Either way
  /// the iterates are the same (for tests and measurements).
  void set_implicit_stored_couplings(index_t capacity) {
    cg_ell_capacity_ = capacity;
    allocate_implicit_table();
  }
  /// Slots per particle of the implicit solve's coupling table as allocated (0: none, or not yet allocated).
  index_t implicit_stored_couplings() const { return cg_ell_count_.allocated() ? cg_ell_capacity_ : 0; }
  /// True when the neighbour loops read the packed records (numerics.pair_records, two-phase scenes).
  bool pair_records() const { return pair_.allocated(); }
  /// Two-phase leapfrog: whether its update also writes the next evaluation's phi_s, rho_f, p_f and records
  /// (kernels::GranularVerletStep::write_state; default on), for the A/B of the same-bits test.
  void set_state_in_update(bool on) { state_in_update_ = on; }
  /// Whether this solver lags its strain rates (time.lagged_strain, or by the integrator: Numerics::lagged_strain_for).
  bool lagged_strain() const { return lagged_; }
  /// time.lagged_strain: whether the next evaluation's closures take the last rates pass's strain rates (false before
  /// the first step of a fresh run, or after a checkpoint without them: that evaluation runs the strain pass).
  bool lagged_strain_ready() const { return strain_lag_ready_; }
  /// time.lagged_strain: the strain-rate norms ||S_s|| and (two-phase with turbulence; else empty) ||S_f|| that the
  /// next evaluation's closures take, in the order of snapshot().
  std::vector<real> lagged_solid_strain_rate() const { return store_.strain_s_prev.download(); }
  std::vector<real> lagged_fluid_strain_rate() const { return store_.strain_f_prev.download(); }
  /// time.lagged_strain: makes the strain rates of the last evaluation the ones the next evaluation's closures take,
  /// as a step does after its update (for tests: refresh(), this, refresh() evaluates the closures at the same state
  /// from the rates pass's sums instead of the strain pass's).
  void lag_strain_of_last_evaluation() {
    if (!lagged_) throw std::logic_error("lag_strain_of_last_evaluation needs time.lagged_strain");
    store_.advance_lagged_strain();
    strain_lag_ready_ = true;
    state_current_ = false;  // the next evaluation recomputes the state and the closures from the lagged rates
  }
  /// time.lagged_strain, two-phase: whether the leapfrog's update also evaluates the next evaluation's closures when
  /// it writes the state (kernels::GranularVerletStep's kLagged; default on; the environment's
  /// GRANSPH_LAGGED_CLOSURES_IN_UPDATE=0 turns it off, for A/B measurements), for the same-bits test.
  void set_closures_in_update(bool on) { closures_in_update_ = on; }
  /// time.lagged_strain: whether the walls' passes A and B run as one walk once the closures need no strain pass
  /// (kernels::GranularWalls; default on, the same bits; the environment's GRANSPH_WALLS_IN_ONE_PASS=0 turns it off
  /// for A/B measurements).
  void set_walls_in_one_pass(bool on) { walls_in_one_pass_ = on; }
  /// Iterations queued so far (>= implicit_iterations_total(); the excess did nothing).
  std::uint64_t implicit_iterations_queued() const { return cg_queued_iterations_; }

  /// Solves the backward-Euler viscous step over dt in place on the fluid (Fluid = true) or the grain velocities
  /// (called by step() when model().implicit_fluid_viscosity / implicit_viscosity; public for tests). Uses the
  /// viscosities and ghosts of the last evaluation. Throws NumericalError when the conjugate gradients do not reach
  /// the tolerance within the iteration limit. `with_drag` (solid solve after a corrector that left the drag to it,
  /// GranularModel::implicit_drag_coupling): the drag is solved together with the viscosity, then the fluid side.
  template <bool Fluid = false>
  void implicit_viscosity_solve(real dt, bool with_drag = false) {
    if constexpr (kTwoPhase) {
      profile::Scope prof(Fluid ? "stage:implicit_fluid_viscosity" : "stage:implicit_solid_viscosity");
      auto p = store_.view();
      auto g = view();
      if (!cg_ell_tried_) allocate_implicit_table();
      const index_t cap = implicit_stored_couplings();
      const kernels::ImplicitViscosityView<D> w{cg_rhs_.data(),     cg_diag_.data(),     cg_res_.data(),
                                                cg_dir_.data(),     cg_adir_.data(),     cg_ell_nbr_.data(),
                                                cg_ell_coef_.data(), cg_ell_count_.data(), cap,
                                                n_};
      const index_t* cs = nb_.cell_start();
      const index_t* ce = nb_.cell_end();
      const NeighbourListView nl = nb_.list();
      Vec<D, real>* x = Fluid ? p.vel : p.vel_s;
      const real* beta = !Fluid && with_drag ? drag_beta_.data() : nullptr;
      parallel_for("implicit_visc_setup", n_,
                   kernels::ImplicitViscositySetup<Fluid, D>{p, g, w, grid_, cs, ce, m_, dt, nl, beta});
      // A x of the explicit-step velocity, the first guess
      parallel_for("implicit_visc_apply", n_,
                   kernels::ImplicitViscosityApply<Fluid, D>{p, g, w, grid_, cs, ce, m_, dt, x, w.adir, nl});
      const kernels::ImplicitViscosityControl c{cg_sums_.data(), cg_pap_.data(), cg_active_.data(),
                                                cg_outcome_.data(), double(m_.implicit_tolerance),
                                                m_.implicit_max_iterations};
      transform_reduce_index_into(n_, kernels::ImplicitViscosityStart<D>{w}, Sums<3>::zero(), SumOf<3>(), c.sums);
      parallel_for("implicit_visc_begin", 1, kernels::ImplicitViscosityBegin{c});
      // The scalars stay on the device; the host reads the stop flag only now and then. On the GPU the first read
      // is where the last solve stopped (consecutive solves take similar counts), then every ~1/8 of that; on the
      // CPU a read costs nothing, so after every iteration. Iterations queued past the stop do nothing.
      const int mode = cg_read_interval_ != 0 ? cg_read_interval_ : (kBackendIsCuda ? -1 : 1);
      // predicted from the last solve of the same velocity (fluid or solid: different systems); after a solve at
      // the iteration limit, read early rather than queue hundreds of iterations that may do nothing
      const int last = cg_last_count_[Fluid ? 1 : 0];
      const int guess = last >= m_.implicit_max_iterations ? std::max(1, last / 8) : last;
      const int first_read = mode > 0 ? mode : std::max(1, guess);
      const int read_every = mode > 0 ? mode : std::max(1, guess / 8);
      int active = 1;
      if (mode == 1) cg_active_.copy_out(&active, 0, 1);
      const kernels::ImplicitViscosityApply<Fluid, D> apply_dir{p, g, w, grid_, cs, ce, m_, dt, w.dir, w.adir, nl};
      for (int k = 0, next_read = first_read; active && k < m_.implicit_max_iterations;) {
        transform_reduce_index_into(n_, kernels::ImplicitViscosityApplyCurvature<Fluid, D>{apply_dir, c, k}, 0.0,
                                    thrust::plus<double>(), c.pap + k);
        transform_reduce_index_into(n_, kernels::ImplicitViscosityUpdate<D>{w, x, c, k}, Sums<3>::zero(),
                                    SumOf<3>(), c.sums + k + 1);
        parallel_for("implicit_visc_direction", n_, kernels::ImplicitViscosityDirection<D>{w, c, k});
        ++k;
        ++cg_queued_iterations_;
        if (k >= next_read) {
          cg_active_.copy_out(&active, static_cast<std::size_t>(k), 1);
          next_read = k + read_every;
        }
      }
      kernels::ImplicitViscosityOutcome outcome{};
      cg_outcome_.copy_out(&outcome, 0, 1);
      const int it = outcome.iterations;
      const double rr = outcome.rr;
      const double bnorm = std::sqrt(outcome.bb);
      const double rel = bnorm > 0 ? std::sqrt(rr) / bnorm : 0.0;
      cg_last_iterations_ = it;
      cg_last_count_[Fluid ? 1 : 0] = it;
      cg_total_iterations_ += static_cast<std::uint64_t>(it);
      if (rel > cg_max_residual_ || rel != rel) cg_max_residual_ = rel;
      // Float round-off bounds what CG can reach; a residual within 10x the tolerance is accepted.
      if (!(rel <= 10 * double(m_.implicit_tolerance))) {
        std::ostringstream e;
        e << "numerical failure at step " << steps_ << ", t = " << time_ << " s (dt = " << dt_ << " s): the implicit "
          << (Fluid ? "fluid" : "solid") << " viscosity did not converge (relative residual " << rel << " after "
          << it << " conjugate-gradient iterations, rheology.implicit_tolerance = " << m_.implicit_tolerance
          << ", rheology.implicit_max_iterations = " << m_.implicit_max_iterations
          << "); lower rheology.nu_max or the time step, or raise the iteration limit";
        throw NumericalError(e.str());
      }
      if constexpr (Fluid)  // where there are no grains the solid velocity is the fluid's
        parallel_for("implicit_visc_follow", n_, FollowFluid{p, g, m_.phi_tiny});
      if (beta) parallel_for("implicit_drag_finish", n_, kernels::ImplicitDragFinish<D>{p, g, m_, grid_, beta, dt});
    } else {
      (void)dt;
    }
  }
  struct FollowFluid {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    real phi_tiny;
    GRANSPH_HD void operator()(index_t a) const {
      if (p.type[a] == static_cast<std::uint8_t>(ParticleType::fluid) && !(g.phi_s[a] > phi_tiny))
        p.vel_s[a] = p.vel[a];
    }
  };

  /// Runs the watchdog on the present state (e.g. the initial one, before anything is written): throws
  /// NumericalError naming the first bad particle.
  void check_state() {
    refresh();
    watch(end_of_step_maxima());
    end_deferred_ = false;
  }

  /// Positions at the last neighbour build, in the current particle order (saved in checkpoints).
  std::vector<Vec<D, real>> neighbour_reference() const { return nb_.reference(); }
  /// Restores the neighbour lists of a checkpoint (call after set_clock) so the resumed run is bit-identical.
  /// `due`: the checkpoint's rebuild decision (neighbour_rebuild_due()), or -1 (an older checkpoint): decided from
  /// the state, as the step that wrote it did without Numerics::end_check_in_dt.
  /// `due_after`: with launch-ahead, the checkpoint's neighbour_rebuild_due_after(), or -1 (none kept).
  void restore_neighbour_reference(const std::vector<Vec<D, real>>& ref, int due = -1, int due_after = -1) {
    nb_.restore(store_, ref, due);
    if (ahead_ && due >= 0) nb_.set_due_after(due_after);
    state_current_ = false;
    walls_.update(store_.view().type, n_);
    if (nb_.due() || due >= 0) return;  // rebuilt, or the checkpoint's own decision
    const auto m = end_of_step_maxima();
    nb_.update(m.v[1], m.v[2], dt_);
  }
  void set_clock(double t, std::uint64_t s, double dt) {
    time_ = t;
    steps_ = s;
    dt_ = dt;
    record_.clear();
  }

  /// Sets the prescribed velocity of the wall particles whose id is in [first, last) (a moving gate); walls move
  /// with it in the integrator.
  void set_wall_velocity(index_t first, index_t last, const Vec<D, real>& u) {
    parallel_for("set_wall_velocity", n_, WallEdit{store_.view(), first, last, u, Vec<D, real>::zero()});
    state_current_ = false;  // the walls' records hold their velocity
    // Launch-ahead: the decision for the step after the next one came from a record without this speed, and the
    // walls move by u dt in the next step; it is made again from the next step's record (as without launch-ahead).
    if (ahead_) nb_.set_due_after(-1);
  }
  /// Moves the wall particles whose id is in [first, last) by dx at once (a gate removed instantly: it is lifted
  /// out of the material, where it has no neighbours).
  void translate_walls(index_t first, index_t last, const Vec<D, real>& dx) {
    parallel_for("translate_walls", n_, WallEdit{store_.view(), first, last, Vec<D, real>::zero(), dx});
    state_current_ = false;
    nb_.force();  // the moved walls are far from their cells
    if (ahead_) nb_.set_due_after(-1);  // and the decision after it is made from the next step's record
  }
  struct WallEdit {
    ParticleView<D> p;
    index_t first, last;
    Vec<D, real> u, dx;
    GRANSPH_HD void operator()(index_t i) const {
      if (p.type[i] != static_cast<std::uint8_t>(ParticleType::wall) || p.id[i] < first || p.id[i] >= last) return;
      p.vel[i] = u;
      p.pos[i] = p.pos[i] + dx;
    }
  };

  /// Recomputes the derived fields (phi_s, p_s, ...) for the current state, e.g. before output.
  void refresh() {
    if (nb_.due()) rebuild_neighbours();
    evaluate();
  }

  /// The state on the host (frames, checkpoints). The lagged strain rates only once a rates pass has filled them: a
  /// checkpoint of a run that has not stepped yet must not offer zeros as the last step's strain rates.
  HostParticles<D> snapshot() const {
    HostParticles<D> h = store_.download();
    if (!strain_lag_ready_) {
      h.strain_s_prev.clear();
      h.strain_f_prev.clear();
    }
    return h;
  }
  /// Derived fields of the last evaluation, in the order of snapshot().
  std::vector<real> solid_fraction() const { return phi_s_.download(); }
  std::vector<real> solid_pressure() const { return p_s_.download(); }
  std::vector<real> shear_rate() const { return gammadot_.download(); }
  /// rho_s (nu_s + nu_t,s) and (two-phase; else empty) rho~ (nu_f + nu_t,f) [Pa s] of the last evaluation.
  std::vector<real> solid_viscosity() const { return eta_s_.download(); }
  std::vector<real> fluid_viscosity() const { return eta_f_.download(); }

  /// Names of the probe columns, per point (see probe()).
  static std::vector<std::string> probe_columns() {
    std::vector<std::string> c{"p_f", "p_s", "phi_s"};
    for (int a = 0; a < D; ++a) c.push_back(std::string("uf") + char('x' + a));
    for (int a = 0; a < D; ++a) c.push_back(std::string("us") + char('x' + a));
    c.push_back("completeness");
    return c;
  }
  static std::vector<std::string> probe_units() {
    std::vector<std::string> u{"Pa", "Pa", "-"};
    for (int a = 0; a < 2 * D; ++a) u.push_back("m/s");
    u.push_back("-");
    return u;
  }
  /// Shepard-normalised SPH interpolation at fixed points of the fluid pressure, the solid pressure, phi_s and both
  /// velocities, plus the kernel completeness sum_b V_b W (< 0.5: the point is outside the material).
  /// Dry scenes report p_f = 0 and the grain velocity as both velocities.
  std::vector<std::vector<double>> probe(const std::vector<Vec<D, real>>& points) {
    const index_t np = static_cast<index_t>(points.size());
    if (np == 0) return {};
    refresh();
    const int ncol = 3 + 2 * D + 1;
    DeviceBuffer<Vec<D, real>> dp;
    dp.upload(points);
    DeviceBuffer<double> out(static_cast<std::size_t>(np) * ncol);
    parallel_for("granular_probe", np,
                 ProbeKernel{store_.view(), view(), grid_, nb_.cell_start(), nb_.cell_end(),
                             SmoothingKernel<D, real>(m_.kernel, m_.h), dp.data(), out.data()});
    const auto h = out.download();
    std::vector<std::vector<double>> rows(np, std::vector<double>(ncol));
    for (index_t i = 0; i < np; ++i)
      for (int c = 0; c < ncol; ++c) rows[i][c] = h[static_cast<std::size_t>(i) * ncol + c];
    return rows;
  }

  struct ProbeKernel {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    CellGrid<D, real> grid;
    const index_t* cs;
    const index_t* ce;
    SmoothingKernel<D, real> W;
    const Vec<D, real>* pts;
    double* out;
    GRANSPH_HD void operator()(index_t k) const {
      const int ncol = 3 + 2 * D + 1;
      double sw = 0, spf = 0, sps = 0, sphi = 0, suf[D] = {}, sus[D] = {};
      const real s = W.support();
      for_each_neighbour(grid, cs, ce, p.pos, pts[k], s * s, [&](index_t b, const Vec<D, real>&, real r2) {
        if (p.type[b] != static_cast<std::uint8_t>(ParticleType::fluid)) return;
        const double w = double(W.W(sqrt(r2))) * double(p.mass[b]) / double(p.rho[b]);
        sw += w;
        spf += kTwoPhase ? w * p.pressure[b] : 0.0;
        sps += w * g.p_s[b];
        sphi += w * g.phi_s[b];
        for (int a = 0; a < D; ++a) {
          suf[a] += w * p.vel[b][a];
          sus[a] += w * (kTwoPhase ? p.vel_s[b][a] : p.vel[b][a]);
        }
      });
      const double inv = sw > 0 ? 1.0 / sw : 0.0;
      double* o = out + static_cast<std::size_t>(k) * ncol;
      o[0] = spf * inv;
      o[1] = sps * inv;
      o[2] = sphi * inv;
      for (int a = 0; a < D; ++a) {
        o[3 + a] = suf[a] * inv;
        o[3 + D + a] = sus[a] * inv;
      }
      o[3 + 2 * D] = sw;
    }
  };

  GranularDiagnostics<D> diagnostics() {
    GranularDiagnostics<D> d;
    Sum f{store_.view(), view(), m_.rho_s, 0};
    auto with = [&](int w) {
      f.what = w;
      return reduce_sum<double>(n_, f, 0.0);
    };
    d.fluid_mass = kTwoPhase ? with(0) : 0.0;
    d.solid_volume = with(1);
    d.kinetic_fluid = kTwoPhase ? with(2) : 0.0;
    d.kinetic_solid = with(3);
    for (int a = 0; a < D; ++a) d.mixture_momentum[a] = with(10 + a);
    MaxSpeed ms{store_.view(), view(), 0, m_.phi_tiny};
    d.max_speed_fluid = kTwoPhase ? std::sqrt(reduce_max<double>(n_, ms, 0.0)) : 0.0;
    ms.solid = 1;
    d.max_speed_solid = std::sqrt(reduce_max<double>(n_, ms, 0.0));
    return d;
  }

  // Reduction functors; public because nvcc needs kernel argument types to be accessible.
  struct Sum {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    real rho_s;
    int what;
    GRANSPH_HD double operator()(index_t i) const {
      if (p.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) return 0.0;
      const double V = double(p.mass[i]) / double(p.rho[i]);
      const Vec<D, real> us = kTwoPhase ? p.vel_s[i] : p.vel[i];
      const double ms = kTwoPhase ? double(p.solid_volume[i]) * rho_s : double(p.mass[i]);
      switch (what) {
        case 0: return double(p.mass[i]);
        // Phi less its Kahan carry: the compensated total (the carry holds what Phi's last sums over-stored).
        case 1: return kTwoPhase ? double(p.solid_volume[i]) - double(p.solid_carry[i]) : double(p.mass[i]) / rho_s;
        case 2: return 0.5 * double(p.mass[i]) * double(norm2(p.vel[i]));
        case 3: return 0.5 * ms * double(norm2(us));
        default: {
          const int a = what - 10;
          return kTwoPhase ? double(p.mass[i]) * p.vel[i][a] + ms * us[a] : ms * us[a];
        }
      }
      (void)V;
    }
  };
  struct MaxSpeed {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    int solid;
    real phi_tiny;  ///< the solid speed counts where the solid phase exists (below, u_s is set to u_f)
    GRANSPH_HD double operator()(index_t i) const {
      if (p.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) return 0.0;
      if (solid) {
        if (kTwoPhase && !(g.phi_s[i] > phi_tiny)) return 0.0;
        return double(norm2(kTwoPhase ? p.vel_s[i] : p.vel[i]));
      }
      return double(norm2(p.vel[i]));
    }
  };
  struct MaxAcc {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    const Vec<D, real>* acc_diss = nullptr;    ///< the leapfrog's dissipative parts, added to acc and acc_s
    const Vec<D, real>* acc_s_diss = nullptr;
    GRANSPH_HD double operator()(index_t i) const {
      if (p.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) return 0.0;
      double a2 = double(norm2(acc_diss ? p.acc[i] + acc_diss[i] : p.acc[i]));
      if (kTwoPhase) {
        const double b2 = double(norm2(acc_s_diss ? g.acc_s[i] + acc_s_diss[i] : g.acc_s[i]));
        if (b2 > a2) a2 = b2;
      }
      return a2;
    }
  };
  struct MaxNu {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    real rho_s;
    bool implicit_fluid;
    GRANSPH_HD double operator()(index_t i) const {
      if (p.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) return 0.0;
      double nu = double(g.nu_dt[i]);
      if (kTwoPhase && !implicit_fluid) {  // an implicit fluid viscosity does not limit dt
        const double nf = double(g.eta_f[i]) / double(p.rho[i]);
        if (nf > nu) nu = nf;
      }
      return nu;
    }
  };
  /// Mixture particles only, as the other maxima: a wall's slot keeps what a mixture particle left there before a
  /// re-sort (the closures skip walls), which must not set the dt.
  struct MaxSound2 {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    GRANSPH_HD double operator()(index_t i) const {
      if (p.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) return 0.0;
      return double(g.sound2[i]);
    }
  };
  /// {max |u|^2 of either phase, max |a|^2 of either phase, max nu, max solid wave speed^2}, for the time step.
  struct DtMaxima {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    real rho_s;
    bool implicit_fluid;
    const Vec<D, real>* acc_diss = nullptr;  ///< the leapfrog's dissipative accelerations (MaxAcc)
    const Vec<D, real>* acc_s_diss = nullptr;
    GRANSPH_HD Maxima<4> operator()(index_t i) const {
      Maxima<4> m;
      m.v[0] = MaxSpeed{p, g, 0, real(0)}(i);
      const double vs = MaxSpeed{p, g, 1, real(1e-6)}(i);
      if (vs > m.v[0] || vs != vs) m.v[0] = vs;
      m.v[1] = MaxAcc{p, g, acc_diss, acc_s_diss}(i);
      m.v[2] = MaxNu{p, g, rho_s, implicit_fluid}(i);
      m.v[3] = MaxSound2{p, g}(i);
      return m;
    }
  };
  /// {bad (0/1), squared displacement since the neighbour build, |u|^2 (walls included), |u|^2 of either phase of
  /// the mixture particles} of every particle.
  struct EndOfStep {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    Domain<D> dom;
    real phi_max;
    const Vec<D, real>* ref;
    GRANSPH_HD Maxima<4> operator()(index_t i) const {
      Maxima<4> m;
      m.v[0] = BadCount{p, g, dom, phi_max}(i);
      m.v[1] = displacement2<D>(dom, p.pos[i], ref[i]);
      m.v[2] = double(norm2(p.vel[i]));
      m.v[3] = 0;
      if (p.type[i] == static_cast<std::uint8_t>(ParticleType::fluid)) {
        m.v[3] = m.v[2];
        if (kTwoPhase) {
          const double s2 = double(norm2(p.vel_s[i]));
          if (s2 > m.v[3] || s2 != s2) m.v[3] = s2;
        }
      }
      return m;
    }
  };
  /// DtMaxima of this evaluation and EndOfStep of the state it evaluates, in one pass (Numerics::end_check_in_dt).
  struct DtAndEndMaxima {
    DtMaxima dt;
    EndOfStep end;
    GRANSPH_HD Maxima<8> operator()(index_t i) const {
      const Maxima<4> a = dt(i), b = end(i);
      Maxima<8> m;
      for (int k = 0; k < 4; ++k) {
        m.v[k] = a.v[k];
        m.v[4 + k] = b.v[k];
      }
      return m;
    }
  };
  struct BadCount {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    Domain<D> dom;
    real phi_max;
    GRANSPH_HD double operator()(index_t i) const {
      const Vec<D, real> x = p.pos[i];
      double s = double(p.rho[i]) + double(norm2(p.vel[i])) + double(g.p_s[i]);
      if (kTwoPhase) s += double(norm2(p.vel_s[i])) + double(p.solid_volume[i]);
      bool bad = !(s == s) || !(s < 1e300 && s > -1e300) || !(p.rho[i] > real(0));
      for (int a = 0; a < D; ++a) {
        if (!(x[a] == x[a])) bad = true;
        if (!((dom.periodic >> a) & 1u) && (x[a] < dom.lo[a] || x[a] > dom.hi[a])) bad = true;
      }
      if (g.phi_s[i] < real(0) || g.phi_s[i] > phi_max) bad = true;
      return bad ? 1.0 : 0.0;
    }
  };

 private:
  kernels::GranularView<D> view() {
    return kernels::GranularView<D>{phi_s_.data(),  rho_f_.data(),    p_s_.data(),    eta_f_.data(),
                                    eta_s_.data(),  gammadot_.data(), sound2_.data(), nu_dt_.data(),
                                    acc_s_.data(),  vel_s_ghost_.data(), dsolid_.data(),
                                    pair_.data()};
  }
  void rebuild_neighbours() {
    profile::Scope prof("stage:neighbours");
    nb_.rebuild(store_);
    state_current_ = false;  // re-sorted: the derived fields and records are in the old order
    walls_.update(store_.view().type, n_);
    // Derived fields are recomputed by evaluate(); the solid-velocity ghosts too.
  }
  void evaluate() {
    profile::Scope prof("stage:rates");
    auto p = store_.view();
    auto g = view();
    const index_t* cs = nb_.cell_start();
    const index_t* ce = nb_.cell_end();
    const NeighbourListView nl = nb_.list();
    // With time.lagged_strain the last leapfrog update may also have done the closures' work (closures_in_update_).
    const bool closures_current = state_current_ && closures_current_;
    closures_current_ = false;
    if constexpr (kTwoPhase) {
      if (state_current_) {  // the last leapfrog update did TwoPhaseState's work
        state_current_ = false;
      } else {
        parallel_for("two_phase_state", n_, kernels::TwoPhaseState<D>{p, g, m_});
      }
    } else {
      parallel_for("dry_state", n_, DryState{p, g, m_.rho_s});
    }
    const int L = num_.lanes;  // resolved from "auto" in the constructor
    // The walls' passes (kernels::GranularWallWalk: A, B, or both in one walk) take the same arguments.
    const auto walls = [&](const char* name, auto pass) {
      for_walls(walls_, num_, n_, name, decltype(pass){p, g, grid_, cs, ce, m_, num_.wall_no_tension, nl});
    };
    if (lagged_ && strain_lag_ready_) {  // the closures from the last step's rates pass: no walk for them
      if (!closures_current)
        parallel_for("granular_lagged_closures", n_,
                     kernels::GranularLaggedClosures<D, kTwoPhase, Feat::turbulence, Feat::dilatancy>{
                         p, g, m_, store_.strain_s_prev.data(), store_.strain_f_prev.data()});
      if constexpr (!kTwoPhase) parallel_for("dry_pressure", n_, DryPressure{p, g});
      // The neighbours' p_s is known, so the walls' two passes are one walk (their order against the closures does
      // not matter: the closures touch only non-walls, the walls' passes write only walls).
      if (walls_in_one_pass_) {
        walls("granular_walls", kernels::GranularWalls<D, kTwoPhase>{});
      } else {
        walls("granular_walls_a", kernels::GranularWallsA<D, kTwoPhase>{});
        walls("granular_walls_b", kernels::GranularWallsB<D, kTwoPhase>{});
      }
    } else {
      walls("granular_walls_a", kernels::GranularWallsA<D, kTwoPhase>{});
      parallel_for_lanes("granular_strain", n_, L,
                         kernels::GranularStrain<D, kTwoPhase, Feat::turbulence, Feat::dilatancy>{p, g, grid_, cs, ce,
                                                                                                  m_, nl});
      if constexpr (!kTwoPhase) parallel_for("dry_pressure", n_, DryPressure{p, g});
      walls("granular_walls_b", kernels::GranularWallsB<D, kTwoPhase>{});
    }
    if (leapfrog() && lagged_) {  // ... and the strain rates summed for the next step's closures
      constexpr int kStrain = kLaggedFluidStrain ? 2 : 1;
      parallel_for_lanes("granular_rates", n_, L,
                         kernels::GranularRates<D, kTwoPhase, true, kStrain>{
                             p, g, grid_, cs, ce, m_, alpha_av_, nl, store_.acc_diss.data(), store_.acc_s_diss.data(),
                             store_.drho_diss.data(), store_.strain_s.data(), store_.strain_f.data()});
      return;
    }
    if (leapfrog()) {  // the dissipative rates apart, for the leapfrog's lag
      parallel_for_lanes("granular_rates", n_, L,
                         kernels::GranularRates<D, kTwoPhase, true>{p, g, grid_, cs, ce, m_, alpha_av_, nl,
                                                                    store_.acc_diss.data(), store_.acc_s_diss.data(),
                                                                    store_.drho_diss.data()});
      return;
    }
    parallel_for_lanes("granular_rates", n_, L,
                       kernels::GranularRates<D, kTwoPhase>{p, g, grid_, cs, ce, m_, alpha_av_, nl});
  }

 public:
  struct DryState {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    real rho_s;
    GRANSPH_HD void operator()(index_t a) const {
      g.phi_s[a] = p.type[a] == static_cast<std::uint8_t>(ParticleType::wall) ? real(0) : p.rho[a] / rho_s;
    }
  };
  struct DryPressure {
    ParticleView<D> p;
    kernels::GranularView<D> g;
    GRANSPH_HD void operator()(index_t a) const {
      if (p.type[a] != static_cast<std::uint8_t>(ParticleType::wall)) p.pressure[a] = g.p_s[a];
    }
  };

 private:
  /// True when the step is the one-evaluation leapfrog (Numerics::integrator = verlet, two_phase_verlet.cuh).
  bool leapfrog() const { return num_.integrator == TimeIntegrator::verlet; }
  /// What finish_step() needs to know of a launched step (one per record slot).
  struct Launched {
    bool dt_on_device = false;  // the dt is in the record, read back by finish_step()
    bool end_in_dt = false;     // the record's end-of-step check is of the state the step started from
  };
  /// Launches the next step (the one after those launched and not yet finished): the rebuild its decision asks
  /// for, the evaluation(s), the dt and the update, and the asynchronous copy of its record. `pending_` > 0: it is
  /// launched early, before the step before it was read back (advance()).
  void launch_step() {
    const bool early = pending_ > 0;
    const std::uint64_t number = steps_ + static_cast<std::uint64_t>(pending_) + 1;
    const int slot = static_cast<int>(number % StepRecordBuffer<4>::kSlots);
    const StepRecord<4>* previous = early ? record_.data(1 - slot) : nullptr;
    if (early) ++launched_ahead_;
    bool rebuilt = false;
    if (nb_.due()) {
      rebuild_neighbours();
      rebuilt = true;
    }
    if (ahead_) nb_.launched(rebuilt);
    bool reduced = false;  // the end-of-step reduction ran in the update's kernel
    if (leapfrog()) {
      reduced = leapfrog_launch(slot, previous);
    } else {
      evaluate();
      choose_dt(slot, previous);
      stage(0.5, 0, false, slot);
      evaluate();
      // With the dt on the device and gpu.fused_end_reduction (never with an implicit solve, which changes the
      // state after the corrector), the end-of-step reduction runs in the corrector's kernel.
      reduced = num_.fused_end(dt_on_device_) && !implicit_solve_after_corrector() && !end_in_dt_;
      stage(1.0, 1, reduced, slot);
      if (kTwoPhase && m_.implicit_fluid_viscosity) implicit_viscosity_solve<true>(real(dt_));
      if (kTwoPhase && m_.implicit_viscosity) implicit_viscosity_solve<false>(real(dt_), drag_beta_.allocated());
    }
    launched_[slot] = Launched{dt_on_device_, end_in_dt_};
    if (dt_on_device_) {
      if (!reduced && !end_in_dt_)
        transform_reduce_index_into(n_, EndOfStep{store_.view(), view(), domain_, m_.phi_max, nb_.reference_data()},
                                    Maxima<4>::filled(0), MaxOf<4>(), record_.end(slot));
      if (end_in_dt_ && record_in_host_memory_)
        record_.mark(slot);  // the dt reduction's epilogue wrote it into host memory: no copy in the stream
      else
        record_.post(slot);
    }
    ++pending_;
  }
  /// Finishes the oldest launched step: reads its record (waiting for it), checks it and advances the clock.
  void finish_step() {
    const std::uint64_t number = steps_ + 1;
    const int slot = static_cast<int>(number % StepRecordBuffer<4>::kSlots);
    --pending_;
    end_of_step(slot, launched_[slot]);
  }
  /// One leapfrog step, launched: one rates evaluation, then one update (with the end-of-step reduction in its
  /// kernel when the dt is on the device and gpu.fused_end_reduction); a forward Euler step at every multiple of
  /// Numerics::euler_interval_for() and where there is no level n - 1 (a fresh scene, or a checkpoint of a midpoint
  /// run). Checkpoints keep level n - 1, so a resumed run is bit-identical to the uninterrupted one. `previous`: the
  /// record of the step before when this one is launched early (its dt is then read there). Returns whether the
  /// end-of-step reduction ran in the update's kernel.
  bool leapfrog_launch(int slot, const StepRecord<4>* previous) {
    const double dt_prev = dt_;  // the last step's dt (when it was read back: else in `previous`)
    evaluate();
    choose_dt(slot, previous);
    // A step launched early follows one that did not collapse (else it is held): its dt was positive.
    const bool euler = num_.leapfrog_euler(steps_ + static_cast<std::uint64_t>(pending_), leapfrog_has_prev_,
                                           previous ? 1.0 : dt_prev, true);
    const bool reduced = num_.fused_end(dt_on_device_) && !end_in_dt_;  // (the leapfrog has no implicit solve)
    const double* dt_prev_on_device = previous ? record_.dt(1 - slot) : nullptr;
    const kernels::GranularLeapfrogView<D> l{store_.vel0.data(),          store_.vel_s0.data(),
                                             store_.rho0.data(),          store_.rho_carry_prev.data(),
                                             store_.solid_volume0.data(), store_.solid_carry_prev.data(),
                                             store_.acc_diss.data(),      store_.acc_s_diss.data(),
                                             store_.drho_diss.data(),     store_.acc_diss_prev.data(),
                                             store_.acc_s_diss_prev.data(), store_.drho_diss_prev.data()};
    const bool write_state = kTwoPhase && state_in_update_;
    const StageDt sdt = record_.stage_dt(1.0, dt_on_device_, dt_, slot);
    {
      profile::Scope prof("stage:integrate");
      const EndOfStep eos{store_.view(), view(), domain_, m_.phi_max, nb_.reference_data()};
      auto run = [&](auto update) {
        update.dt_prev_on_device = dt_prev_on_device;
        if (reduced) {  // the end-of-step reduction in the update's kernel: it reads only the particle updated
          update_and_reduce_into("granular_verlet", n_, update, eos, Maxima<4>::filled(0), MaxOf<4>(),
                                 record_.end(slot));
        } else {
          parallel_for("granular_verlet", n_, update);
        }
      };
      if constexpr (kTwoPhase) {
        if (lagged_ && closures_in_update_ && write_state) {  // and the next evaluation's closures
          run(kernels::GranularVerletStep<D, true, true, Feat::turbulence, Feat::dilatancy>{
              store_.view(), view(), l, grid_, m_, sdt, real(dt_prev), euler, true, store_.strain_s.data(),
              store_.strain_f.data()});
          closures_current_ = true;
        } else {
          run(kernels::GranularVerletStep<D, true>{store_.view(), view(), l, grid_, m_, sdt, real(dt_prev), euler,
                                                   write_state});
        }
      } else {
        run(kernels::GranularVerletStep<D, false>{store_.view(), view(), l, grid_, m_, sdt, real(dt_prev), euler,
                                                  false});
      }
    }
    leapfrog_has_prev_ = true;
    state_current_ = write_state;
    if (lagged_) {  // this step's strain rates serve the next step's closures
      store_.advance_lagged_strain();
      strain_lag_ready_ = true;
    }
    return reduced;
  }
  /// An implicit viscosity solve runs after the corrector: it needs the dt on the host, and it changes the state
  /// that the end-of-step reduction checks.
  bool implicit_solve_after_corrector() const {
    return kTwoPhase && (m_.implicit_viscosity || m_.implicit_fluid_viscosity);
  }
  /// A stage over `fraction` of the step's dt (0.5: the predictor, 1: the corrector). `end_reduction`: the
  /// end-of-step reduction runs in the same kernel (update_and_reduce_into) into the step record.
  void stage(double fraction, int which, bool end_reduction, int slot) {
    profile::Scope prof("stage:integrate");
    const StageDt dt = record_.stage_dt(fraction, dt_on_device_, dt_, slot);
    const kernels::GranularStage<D, kTwoPhase> update{store_.view(), view(), store_.pos0.data(), store_.vel0.data(),
                                                      store_.vel_s0.data(), store_.rho0.data(),
                                                      store_.solid_volume0.data(), grid_, m_, dt, which,
                                                      which == 1 ? drag_beta_.data() : nullptr};
    const char* name = which == 0 ? "granular_predictor" : "granular_corrector";
    if (end_reduction) {
      update_and_reduce_into(name, n_, update, EndOfStep{store_.view(), view(), domain_, m_.phi_max,
                                                         nb_.reference_data()},
                             Maxima<4>::filled(0), MaxOf<4>(), record_.end(slot));
    } else {
      parallel_for(name, n_, update);
    }
  }
  /// The dt of this step: on the host (fixed dt between check steps, Numerics::dt_on_device off, or an implicit
  /// viscosity, whose solves need it on the host before the end of the step), or left on the device in the step
  /// record (the stages read it there; end_of_step() reads it back).
  void choose_dt(int slot, const StepRecord<4>* previous) {
    dt_on_device_ = false;
    end_in_dt_ = false;
    if (num_.skip_dt_reduction(steps_, dt_adaptive_)) {  // fixed dt: the adaptive limit only every k steps
      dt_ = num_.fixed_dt;
      limit_ = DtLimit::fixed;
      return;
    }
    profile::Scope prof("stage:dt");
    const DtMaxima maxima{store_.view(), view(), m_.rho_s, m_.implicit_fluid_viscosity,
                          leapfrog() ? store_.acc_diss.data() : nullptr,
                          leapfrog() && kTwoPhase ? store_.acc_s_diss.data() : nullptr};
    if (num_.dt_on_device && !implicit_solve_after_corrector()) {
      // The choice runs in the reduction's last block (its epilogue): no launch of its own.
      ChooseStepOnDevice<4> choose{record_.data(slot), num_.dt_rule(), double(m_.h),
                                   kTwoPhase ? double(m_.eos.c0) : 0.0, 0.0};
      choose.previous = previous;
      dt_on_device_ = true;
      end_in_dt_ = num_.end_check_in_dt_reduction();
      if (end_in_dt_) {  // and the end-of-step check of the state this step starts from, holding it if that fails
        choose.hold_on_failed_end = true;
        if (record_in_host_memory_) choose.mirror = record_.mirror(slot);  // the record is whole after the choice
        choose.speed_bound2 = speed_bound2();
        transform_reduce_index_into(n_,
                                    DtAndEndMaxima{maxima, EndOfStep{store_.view(), view(), domain_, m_.phi_max,
                                                                     nb_.reference_data()}},
                                    Maxima<8>::filled(0), MaxOf<8>(), record_.dt_and_end_maxima(slot), choose);
        return;
      }
      transform_reduce_index_into(n_, maxima, Maxima<4>::filled(0), MaxOf<4>(), record_.dt_maxima(slot), choose);
      return;
    }
    const auto m = transform_reduce_index(n_, maxima, Maxima<4>::filled(0), MaxOf<4>());
    const double vmax = std::sqrt(m.v[0]);
    const double amax = std::sqrt(m.v[1]);
    const double numax = m.v[2];
    const double cs = std::sqrt(m.v[3]);
    const double c = granular_wave_speed(kTwoPhase ? double(m_.eos.c0) : 0.0, cs);
    const auto ch =
        choose_time_step(num_, m_.h, c, vmax, amax, numax, steps_, time_, time_step_context(vmax, amax, numax, cs));
    dt_ = ch.dt;
    dt_adaptive_ = ch.dt_adaptive;
    limit_ = ch.limit;
  }
  Maxima<4> end_of_step_maxima() {
    return transform_reduce_index(n_, EndOfStep{store_.view(), view(), domain_, m_.phi_max, nb_.reference_data()},
                                  Maxima<4>::filled(0), MaxOf<4>());
  }
  /// The watchdog and the neighbour skin check, in one reduction; with the dt chosen on the device, its read-back
  /// comes in the same copy (the step's one host round trip: record `slot`, posted at the step's launch).
  /// Advances the time and the step count.
  void end_of_step(int slot, const Launched& l) {
    profile::Scope prof("stage:watchdog");
    Maxima<4> m;
    double acc2 = 0;  // with end_in_dt: the largest |a|^2 of the state the step started from
    const double dt_before = dt_;
    if (l.dt_on_device) {
      const StepRecord<4> r = record_.collect(slot);
      if (l.end_in_dt) {  // r.end checks the state the step started from: before the clock moves, as its own step did
        watch(r.end);
        if (r.collapsed >= 2)
          throw std::logic_error("the device held a step on an end-of-step check that the host's watchdog passed");
      }
      const TimeStepChoice ch = recorded_time_step(num_, r, steps_, time_);
      dt_ = ch.dt;
      dt_adaptive_ = ch.dt_adaptive;
      limit_ = ch.limit;
      m = r.end;
      acc2 = r.dt_maxima.v[1];
    } else {
      m = end_of_step_maxima();
    }
    time_ += dt_;
    ++steps_;
    end_deferred_ = l.end_in_dt;
    if (l.end_in_dt) {  // the decision for a later step, from the state before this one (update_lagged)
      const double span = leapfrog() && dt_before > 0 ? dt_ + dt_before : dt_;
      const double speed2 = std::max(m.v[2], m.v[3]);
      if (ahead_)
        nb_.decide_ahead(m.v[1], speed2, acc2, dt_, span, dt_bound_, pending_ > 0);
      else
        nb_.update_lagged(m.v[1], speed2, acc2, dt_, span);
      return;
    }
    watch(m);
    nb_.update(m.v[1], m.v[2], dt_);
  }

  /// Throws NumericalError (naming the first bad or the fastest particle) when the reduced state is bad.
  void watch(const Maxima<4>& m) {
    if (!(m.v[0] == 0)) {
      const double bad = reduce_sum<double>(n_, BadCount{store_.view(), view(), domain_, m_.phi_max}, 0.0);
      const auto h = store_.download();
      const auto phi = phi_s_.download();
      std::ostringstream s;
      s << "numerical failure at step " << steps_ << ", t = " << time_ << " s (dt = " << dt_ << " s, limit "
        << to_string(limit_) << "): " << bad
        << " particle(s) non-finite, non-positive density, phi_s out of [0, phi_max] or outside the domain";
      const std::size_t i = first_bad_particle<D>(h, domain_, &phi, m_.phi_max);
      if (i < h.size()) {
        s << "; first: particle id " << h.id[i] << " (" << (h.type[i] == 0 ? "mixture" : "wall") << ") at (";
        for (int a = 0; a < D; ++a) s << (a ? ", " : "") << h.pos[i][a];
        s << "), rho~ = " << h.rho[i] << ", phi_s = " << phi[i];
      }
      throw NumericalError(s.str());
    }
    if (end_of_step_failed(m, speed_bound2()))  // rare path: download only then
      speed_bound_failure<D>(m.v[3], m_.eos.c0, store_.download(), steps_, time_, dt_, limit_);
  }
  /// The watchdog's speed bound c0^2 on the mixture's speeds (0: none, the dry scenes).
  double speed_bound2() const { return m_.eos.c0 > 0 ? double(m_.eos.c0) * double(m_.eos.c0) : 0.0; }

  Domain<D> domain_;
  GranularModel<D> m_;
  Numerics num_;
  real alpha_av_;
  CellGrid<D, real> grid_{};
  ParticleStore<Feat> store_;
  NeighbourMaintenance<D> nb_;
  WallList walls_;
  index_t n_ = 0;
  DeviceBuffer<real> phi_s_, rho_f_, p_s_, eta_f_, eta_s_, gammadot_, sound2_, nu_dt_, dsolid_;
  DeviceBuffer<Vec<D, real>> acc_s_, vel_s_ghost_;
  DeviceBuffer<kernels::PairState<D>> pair_;  // two-phase with numerics.pair_records: the neighbour loops' records
  DeviceBuffer<Vec<D, real>> cg_rhs_, cg_res_, cg_dir_, cg_adir_;  // implicit solid viscosity only
  DeviceBuffer<real> cg_diag_;
  DeviceBuffer<real> drag_beta_;  // the corrector's drag coefficient, left to the solid solve (implicit_drag_coupling)
  // The conjugate-gradient scalars of a solve, on the device (kernels::ImplicitViscosityControl).
  DeviceBuffer<Sums<3>> cg_sums_;
  DeviceBuffer<double> cg_pap_;
  DeviceBuffer<int> cg_active_;
  DeviceBuffer<kernels::ImplicitViscosityOutcome> cg_outcome_;
  int cg_last_iterations_ = 0;
  int cg_read_interval_ = 0;
  int cg_last_count_[2] = {0, 0};  // the last solid and fluid solves' iteration counts (the lazy reads' guess)
  index_t cg_ell_capacity_ = D == 2 ? 40 : 128;
  DeviceBuffer<index_t> cg_ell_nbr_, cg_ell_count_;
  DeviceBuffer<real> cg_ell_coef_;
  bool cg_ell_tried_ = false;
  void allocate_implicit_table() {
    cg_ell_tried_ = true;
    const bool on = (m_.implicit_viscosity || m_.implicit_fluid_viscosity) && cg_ell_capacity_ > 0;
    const std::size_t cells = on ? std::size_t(n_) * std::size_t(cg_ell_capacity_) : 0;
#if defined(GRANSPH_BACKEND_CUDA)
    // Leave half of the free memory to the rest of the run (frames, probes, Thrust's temporaries).
    std::size_t free_b = 0, total_b = 0;
    if (on && cudaMemGetInfo(&free_b, &total_b) == cudaSuccess &&
        cells * (sizeof(index_t) + sizeof(real)) > free_b / 2) {
      std::cerr << "note: the implicit solve's table of " << cg_ell_capacity_ << " couplings per particle would "
                << "take more than half of the free GPU memory; solving without it (slower, same result)\n";
      cg_ell_capacity_ = 0;
      return;
    }
#endif
    try {
      cg_ell_nbr_.resize(cells);
      cg_ell_coef_.resize(cells);
      cg_ell_count_.resize(on ? n_ : 0);
    } catch (const std::exception& e) {  // the table only saves time: without it the operator searches
      cg_ell_nbr_.release();
      cg_ell_coef_.release();
      cg_ell_count_.release();
#if defined(GRANSPH_BACKEND_CUDA)
      (void)cudaGetLastError();  // clear the failed allocation, or the next launch check would report it
#endif
      std::cerr << "note: no memory for the implicit solve's table of " << cg_ell_capacity_
                << " couplings per particle (" << e.what() << "); solving without it (slower, same result)\n";
      cg_ell_capacity_ = 0;
    }
  }
  std::uint64_t cg_queued_iterations_ = 0;
  std::uint64_t cg_total_iterations_ = 0;
  double cg_max_residual_ = 0;
  double time_ = 0, dt_ = 0, dt_adaptive_ = 0;
  std::uint64_t steps_ = 0;
  DtLimit limit_ = DtLimit::acoustic;
  StepRecordBuffer<4> record_;  // the steps' dt and end-of-step reductions, on the device (Numerics::dt_on_device)
  Launched launched_[StepRecordBuffer<4>::kSlots];  // what finish_step() needs of the steps in record_'s slots
  int pending_ = 0;             // steps launched and not yet finished (0 outside advance(); at most 2 inside)
  std::uint64_t launched_ahead_ = 0;  // steps launched with the one before still pending (steps_launched_ahead)
  bool ahead_ = false;          // advance() may launch a step before the one before it is read back (launch_ahead)
  double dt_bound_ = 0;         // ... as long as dt <= this (the acoustic limit cfl h / c0, or the fixed dt)
  /// With the end-of-step check in the dt reduction, the record is written into host memory by that reduction's
  /// epilogue instead of copied after the step (no copy between the step's kernels; GRANSPH_RECORD_COPY=1 in the
  /// environment copies it, for A/B measurements).
  bool record_in_host_memory_ = true;
  bool dt_on_device_ = false;   // this step's dt is in record_, not yet in dt_
  bool end_in_dt_ = false;      // ... and the last state's end-of-step check is in the same reduction (end_check_in_dt)
  bool end_deferred_ = false;   // the current state's end-of-step check is left to the next step (check_deferred)
  bool leapfrog_has_prev_ = false;  // the leapfrog's level n - 1 exists (else its next step is a forward Euler one)
  bool state_in_update_ = true;     // the leapfrog's update writes the state pass's fields (set_state_in_update)
  bool state_current_ = false;      // ... and the last one did, with no re-sort since: the next evaluation skips it
  bool lagged_ = false;             // time.lagged_strain in effect (Numerics::lagged_strain_for)
  bool strain_lag_ready_ = false;   // time.lagged_strain: the last step's strain rates exist (else the strain pass)
  bool closures_in_update_ = true;  // time.lagged_strain: the update evaluates the closures (set_closures_in_update)
  bool walls_in_one_pass_ = true;   // time.lagged_strain: GranularWalls instead of A and B (set_walls_in_one_pass)
  bool closures_current_ = false;   // ... and the last one did (valid while state_current_)
  /// time.lagged_strain also lags the fluid's strain rate where it is used: two-phase scenes with turbulence.
  static constexpr bool kLaggedFluidStrain = kTwoPhase && Feat::turbulence;
};

}  // namespace gransph
