/// @file verlet_integrate.cuh
/// @brief One rates evaluation per step: the two-step leapfrog ("Verlet" in DualSPHysics) with the dissipative
/// rates lagged by one step (single-phase; Numerics::integrator = verlet, docs/numerics.md).
///
/// With C^n the conservative rates (pressure gradient, continuity, body forces) and D^n the dissipative ones
/// (laminar and artificial viscosity, delta-SPH diffusion), both evaluated at state n:
///
///   u^{n+1}   = u^{n-1}   + (dt^{n-1} + dt^n) (C^n + D^{n-1})
///   rho^{n+1} = rho^{n-1} + (dt^{n-1} + dt^n) (Crho^n + Drho^{n-1})
///   r^{n+1}   = r^n + dt^n u^n + dt^n^2 / 2 (C^n + D^{n-1})
///
/// and every `euler_interval` steps (and after a restart or a checkpoint) a forward Euler step from state n with
/// C^n + D^n. Central in time for the conservative part (neutral for the acoustic pair up to omega dt = 1), while
/// the lagged dissipative part is a forward Euler step of 2 dt on each parity chain: stable for lambda dt < 1 and it
/// damps the leapfrog's parasitic root (|z|^2 = 1 - 2 lambda dt), where the plain leapfrog, with D^n, grows it by
/// about 1 + lambda dt per step (the reason the plain scheme blew up in session 6, docs/performance.md).
#pragma once

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/solver/fluid_model.hpp"
#include "gransph/solver/particles.hpp"
#include "gransph/solver/step_record.hpp"
#include "fluid_pressure.cuh"
#include "integrate.cuh"

namespace gransph::kernels {

/// The per-particle update of one leapfrog (or, with `euler`, forward Euler) step; the rates pass wrote C^n into
/// acc/drho and D^n into acc_diss/drho_diss. The level n - 1 is kept in vel_prev, rho_prev, rho_carry_prev and
/// the lagged D^{n-1} in acc_diss_prev/drho_diss_prev; each is advanced to level n here.
template <int D>
struct VerletStep {
  ParticleView<D> p;
  Vec<D, real>* vel_prev;
  real* rho_prev;
  real* rho_carry_prev;  ///< the Kahan carry of rho^{n-1}: each parity chain keeps its own compensation
  const Vec<D, real>* acc_diss;
  const real* drho_diss;
  Vec<D, real>* acc_diss_prev;
  real* drho_diss_prev;
  CellGrid<D, real> grid;
  StageDt step;   ///< dt^n
  real dt_prev;   ///< dt^{n-1} (unused by an Euler step)
  bool euler;
  bool evolve_wall_density;
  /// Non-null: the step also does the next rates evaluation's EosPressure work for what it updates (a fluid
  /// particle's, or with evolve_wall_density a dynamic wall's, pressure from the new density, and its record), from
  /// the values in its registers and through EosPressure's own set_eos_state: the same operations on the same values,
  /// so the next evaluation may skip that pass unless the particles are re-sorted in between
  /// (FluidSolver::records_current_). An Adami wall's record is left as it is: the wall does not move, and
  /// AdamiWallState rewrites its density and pressure before anything reads them.
  FluidPairState<D>* pair = nullptr;
  TaitEos eos{};
  GRANSPH_HD void operator()(index_t a) const {
    if (step.skip()) return;  // the dt chosen on the device collapsed: the state stays as it is
    const real dt = step.value();
    const real span = euler ? dt : dt_prev + dt;
    const real rho_n = p.rho[a];
    const real carry_n = p.rho_carry[a];
    const ChainStart<real> rho_chain = leapfrog_chain_start(euler, rho_n, carry_n, rho_prev[a], rho_carry_prev[a]);
    const real rho_base = rho_chain.base;
    real carry = rho_chain.carry;
    if (p.type[a] == static_cast<std::uint8_t>(ParticleType::wall)) {
      if (evolve_wall_density) {  // dynamic walls: continuity only, no dissipative part
        const real rho = compensated_add(rho_base, span * p.drho[a], carry);
        p.rho[a] = rho;
        p.rho_carry[a] = carry;
        if (pair) set_eos_state(p, pair, eos, a, p.pos[a], -p.mass[a], rho, p.vel[a]);
      }
      rho_prev[a] = rho_n;
      rho_carry_prev[a] = carry_n;
      return;
    }
    const Vec<D, real> dn = acc_diss[a];
    const real drho_dn = drho_diss[a];
    const Vec<D, real> acc = p.acc[a] + (euler ? dn : acc_diss_prev[a]);
    const real drho = p.drho[a] + (euler ? drho_dn : drho_diss_prev[a]);
    const Vec<D, real> u_n = p.vel[a];
    const Vec<D, real> u_base = euler ? u_n : vel_prev[a];
    const Vec<D, real> x = grid.wrap(compensated_add(p.pos[a], u_n * dt + acc * (real(0.5) * dt * dt), p.pos_carry[a]));
    const Vec<D, real> u = u_base + acc * span;
    const real rho = compensated_add(rho_base, span * drho, carry);
    p.pos[a] = x;
    p.vel[a] = u;
    p.rho[a] = rho;
    p.rho_carry[a] = carry;
    vel_prev[a] = u_n;
    rho_prev[a] = rho_n;
    rho_carry_prev[a] = carry_n;
    acc_diss_prev[a] = dn;
    drho_diss_prev[a] = drho_dn;
    if (pair) set_eos_state(p, pair, eos, a, x, p.mass[a], rho, u);
  }
};

}  // namespace gransph::kernels
