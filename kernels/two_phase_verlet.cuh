/// @file two_phase_verlet.cuh
/// @brief One rates evaluation per step for granular scenes: the leapfrog of verlet_integrate.cuh with both phases
/// (Numerics::integrator = verlet; docs/numerics.md, "The two-phase leapfrog").
///
/// The rates pass (GranularRates with kSplit) writes the conservative rates C^n (fluid pressure and solid pressure
/// gradients, the solid's convective term, continuity, the solid flux dPhi/dt, gravity) into acc/acc_s/drho/dsolid
/// and the dissipative ones D^n (the fluid's and the solid's viscous sums, delta-SPH) into acc_diss/acc_s_diss/
/// drho_diss. With span = dt^{n-1} + dt^n, for u in {u_f, u_s}, rho~ and Phi:
///
///   u^{n+1}   = u^{n-1}   + span (C^n + D^{n-1}),  then the drag over span, implicitly (backward Euler)
///   rho~^{n+1} = rho~^{n-1} + span (Crho^n + Drho^{n-1})
///   Phi^{n+1} = Phi^{n-1} + span dPhi^n                       (clamped to phi_max V, as in the midpoint scheme)
///   r^{n+1}   = r^n + dt^n u_f^n + dt^n^2 / 2 (u_f^{n+1} - u_f^{n-1}) / span
///
/// and every euler_interval steps a forward Euler step from level n with C^n + D^n (span = dt^n). The drag's beta is
/// taken at the slip of level n. The position uses the effective acceleration of the fluid, drag included.
#pragma once

#include "integrate.cuh"
#include "two_phase_closures.cuh"

namespace gransph::kernels {

/// The leapfrog's level n - 1 and lagged rates of a granular scene (ParticleStore::enable_leapfrog).
template <int D>
struct GranularLeapfrogView {
  Vec<D, real>* vel_prev;        ///< u_f^{n-1} (dry: the grains' velocity)
  Vec<D, real>* vel_s_prev;      ///< u_s^{n-1} (two-phase)
  real* rho_prev;                ///< rho~^{n-1}
  real* rho_carry_prev;          ///< its Kahan carry (each parity chain keeps its own compensation)
  real* solid_prev;              ///< Phi^{n-1} (two-phase)
  real* solid_carry_prev;        ///< its Kahan carry (two-phase)
  const Vec<D, real>* acc_diss;  ///< D^n of the fluid (dry: of the grains)
  const Vec<D, real>* acc_s_diss;  ///< D^n of the solid (two-phase)
  const real* drho_diss;         ///< D^n of rho~
  Vec<D, real>* acc_diss_prev;   ///< D^{n-1}, advanced to D^n here
  Vec<D, real>* acc_s_diss_prev;
  real* drho_diss_prev;
};

/// The per-particle update of one leapfrog (or, with `euler`, forward Euler) step of a granular scene: the rates pass
/// (GranularRates with kSplit) wrote C^n into acc/acc_s/drho/dsolid and D^n into the view's acc_diss/acc_s_diss/
/// drho_diss; level n - 1 and D^{n-1} are in the view and are advanced to level n here.
/// kLagged (time.lagged_strain, two-phase): with write_state the update also evaluates the next evaluation's closures
/// (set_strain_closures, compiled with Turbulence and Dilatancy) from the strain rates this step's rates pass summed
/// (strain_s/strain_f), so that evaluation skips GranularLaggedClosures too: the same operations on the same values.
template <int D, bool TwoPhase, bool kLagged = false, bool Turbulence = false, bool Dilatancy = false>
struct GranularVerletStep {
  static_assert(!kLagged || TwoPhase, "the closures in the update (kLagged) need the two-phase state it writes");
  ParticleView<D> p;
  GranularView<D> g;
  GranularLeapfrogView<D> l;
  CellGrid<D, real> grid;
  GranularModel<D> m;
  StageDt step;   ///< dt^n
  real dt_prev;   ///< dt^{n-1} (unused by an Euler step)
  bool euler;
  /// Two-phase: the update also does the next evaluation's TwoPhaseState work for the mixture particle it updates
  /// (set_two_phase_state, from the values it stores), so that pass may be skipped unless the particles are re-sorted
  /// in between (GranularSolver::state_current_). A wall's state is left: its phi_s is 0 already, its record's
  /// velocities do not change here, and GranularWallsA rewrites its density and pressure.
  bool write_state = false;
  const real* strain_s = nullptr;  ///< kLagged: ||S_s|| of this step's rates pass
  const real* strain_f = nullptr;  ///< kLagged with Turbulence: ||S_f||
  /// dt^{n-1} in the step record of the step before, when this step was launched before the host had read it
  /// (GranularSolver::advance; else null and dt_prev holds it): the same double, so the same bits.
  const double* dt_prev_on_device = nullptr;
  GRANSPH_HD void operator()(index_t a) const {
    if (step.skip()) return;  // the dt chosen on the device collapsed: the state stays as it is
    const real dt = step.value();
    if (p.type[a] == static_cast<std::uint8_t>(ParticleType::wall)) {
      // Walls move only with their prescribed velocity (a gate being withdrawn); fixed walls have u = 0. Their
      // density and pressure are rewritten by GranularWallsA before anything reads them.
      const Vec<D, real> uw = p.vel[a];
      if (norm2(uw) > real(0)) p.pos[a] = p.pos[a] + uw * dt;
      return;
    }
    const real span = euler ? dt : (dt_prev_on_device ? real(*dt_prev_on_device) : dt_prev) + dt;
    // Every load first, every store after them (leapfrog_chain_start says why).
    // rho~
    const real rho_n = p.rho[a];
    const real rho_carry_n = p.rho_carry[a];
    const ChainStart<real> rho_chain =
        leapfrog_chain_start(euler, rho_n, rho_carry_n, l.rho_prev[a], l.rho_carry_prev[a]);
    real carry = rho_chain.carry;
    const real drho_dn = l.drho_diss[a];
    const real drho = p.drho[a] + (euler ? drho_dn : l.drho_diss_prev[a]);
    const real rho_new = compensated_add(rho_chain.base, span * drho, carry);
    // the fluid (dry: the grains)
    const Vec<D, real> uf_n = p.vel[a];
    const Vec<D, real> uf_base = euler ? uf_n : l.vel_prev[a];
    const Vec<D, real> df_n = l.acc_diss[a];
    Vec<D, real> uf = uf_base + (p.acc[a] + (euler ? df_n : l.acc_diss_prev[a])) * span;
    Vec<D, real> us_n{}, ds_n{}, us{};
    real Phi_n = 0, scarry_n = 0, Phi = 0, scarry = 0;
    if constexpr (TwoPhase) {
      us_n = p.vel_s[a];
      const Vec<D, real> us_base = euler ? us_n : l.vel_s_prev[a];
      ds_n = l.acc_s_diss[a];
      us = us_base + (g.acc_s[a] + (euler ? ds_n : l.acc_s_diss_prev[a])) * span;
      const real phi = g.phi_s[a];
      if (phi > m.phi_tiny) {
        const real beta = closures::gidaspow_beta(phi, norm(us_n - uf_n), g.rho_f[a], m.nu_f, m.d_s);
        closures::implicit_drag_update(rho_n, phi * m.rho_s, beta, span, uf, us, uf, us);
      } else {
        us = uf;
      }
      // Phi: central in time, compensated on each parity chain; no floor at 0 (GranularStage says why)
      Phi_n = p.solid_volume[a];
      scarry_n = p.solid_carry[a];
      const ChainStart<real> Phi_chain =
          leapfrog_chain_start(euler, Phi_n, scarry_n, l.solid_prev[a], l.solid_carry_prev[a]);
      scarry = Phi_chain.carry;
      Phi = compensated_add(Phi_chain.base, span * g.dsolid[a], scarry);
      const real Phi_max = m.phi_max * p.mass[a] / rho_new;
      if (Phi > Phi_max) {
        Phi = Phi_max;
        scarry = 0;
      }
    }
    const Vec<D, real> x_n = p.pos[a];
    Vec<D, real> pos_carry = p.pos_carry[a];
    const Vec<D, real> x =
        grid.wrap(compensated_add(x_n, uf_n * dt + (uf - uf_base) * (real(0.5) * dt * dt / span), pos_carry));
    // the stores: level n into the n - 1 slots, level n + 1 into the state
    l.rho_prev[a] = rho_n;
    l.rho_carry_prev[a] = rho_carry_n;
    l.drho_diss_prev[a] = drho_dn;
    l.acc_diss_prev[a] = df_n;
    l.vel_prev[a] = uf_n;
    if constexpr (TwoPhase) {
      l.acc_s_diss_prev[a] = ds_n;
      l.vel_s_prev[a] = us_n;
      l.solid_prev[a] = Phi_n;
      l.solid_carry_prev[a] = scarry_n;
      p.vel_s[a] = us;
      p.solid_volume[a] = Phi;
      p.solid_carry[a] = scarry;
      if (write_state) set_two_phase_state(p, g, m, a, rho_new, Phi, uf, us);
    }
    p.pos[a] = x;
    p.pos_carry[a] = pos_carry;
    p.vel[a] = uf;
    p.rho[a] = rho_new;
    p.rho_carry[a] = carry;
    // last: the closures read the stored phi_s, rho_f and rho~ of level n + 1
    if constexpr (kLagged)
      if (write_state)
        set_strain_closures<D, TwoPhase, Turbulence, Dilatancy>(p, g, m, a, strain_s[a],
                                                                Turbulence ? strain_f[a] : real(0));
  }
};

}  // namespace gransph::kernels
