/// @file integrate.cuh
/// @brief Two-stage predictor-corrector time integration (explicit midpoint for rates, trapezoid for positions).
///
/// Stage 1 (predictor), rates at t^n:      X* = X^n + dt/2 F(X^n)
/// Stage 2 (corrector), rates at t^n+1/2:  u^{n+1} = u^n + dt a*,  rho^{n+1} = rho^n + dt drho*,
///                                          r^{n+1} = r^n + dt (u^n + u^{n+1}) / 2
/// Both stages are second-order accurate; wall particles never move, dynamic walls evolve their density.
#pragma once

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/solver/particles.hpp"
#include "gransph/solver/step_record.hpp"

namespace gransph::kernels {

/// x0 + inc with Kahan compensation: `carry` holds what earlier additions failed to store and receives what this
/// one fails to (the correctors' updates of x, rho and, two-phase, Phi; in float an increment below half the ulp
/// is lost).
template <class T>
GRANSPH_HD inline T compensated_add(const T& x0, const T& inc, T& carry) {
  const T y = inc - carry;
  const T x = x0 + y;
  carry = (x - x0) - y;
  return x;
}

/// Where a leapfrog step of a Kahan-compensated scalar starts (verlet_integrate.cuh, two_phase_verlet.cuh): the
/// value and carry of level n - 1, or of level n for a forward Euler step. Each parity chain keeps its own
/// compensation, so the carry travels with the level. The caller then moves level n into the n - 1 slot, after its
/// last load: a store ahead of a load keeps the compiler from hoisting that load above it (the pointers may alias as
/// far as it knows), and a store of a loaded value waits for that load, so an early store costs the update, which is
/// latency-bound, one more memory latency (session 20: +15 us, +50 %, at 108 k particles when this helper stored).
template <class T>
struct ChainStart {
  T base;   ///< the value the step's increment is added to
  T carry;  ///< its Kahan carry, for compensated_add
};
template <class T>
GRANSPH_HD inline ChainStart<T> leapfrog_chain_start(bool euler, T value_n, T carry_n, const T& value_prev,
                                                     const T& carry_prev) {
  return ChainStart<T>{euler ? value_n : value_prev, euler ? carry_n : carry_prev};
}

/// The stages below load everything they need before they store anything (leapfrog_chain_start says why).
template <int D>
struct Predictor {
  ParticleView<D> p;
  Vec<D, real>* pos0;
  Vec<D, real>* vel0;
  real* rho0;
  CellGrid<D, real> grid;
  StageDt step;  ///< dt/2
  bool evolve_wall_density;
  GRANSPH_HD void operator()(index_t a) const {
    if (step.skip()) return;  // the dt chosen on the device collapsed: the state stays as it is
    const real half_dt = step.value();
    const Vec<D, real> x = p.pos[a];
    const Vec<D, real> u = p.vel[a];
    const real rho = p.rho[a];
    // a wall keeps its position and velocity; its density evolves if asked
    const bool moves = p.type[a] != static_cast<std::uint8_t>(ParticleType::wall);
    const bool evolves = moves || evolve_wall_density;
    const Vec<D, real> acc = moves ? p.acc[a] : Vec<D, real>{};
    const real drho = evolves ? p.drho[a] : real(0);
    pos0[a] = x;
    vel0[a] = u;
    rho0[a] = rho;
    if (evolves) p.rho[a] = rho + half_dt * drho;
    if (!moves) return;
    p.pos[a] = grid.wrap(x + u * half_dt);
    p.vel[a] = u + acc * half_dt;
  }
};

template <int D>
struct Corrector {
  ParticleView<D> p;
  const Vec<D, real>* pos0;
  const Vec<D, real>* vel0;
  const real* rho0;
  CellGrid<D, real> grid;
  StageDt step;  ///< dt
  bool evolve_wall_density;
  GRANSPH_HD void operator()(index_t a) const {
    if (step.skip()) return;
    const real dt = step.value();
    if (p.type[a] == static_cast<std::uint8_t>(ParticleType::wall)) {
      if (evolve_wall_density) p.rho[a] = compensated_add(rho0[a], dt * p.drho[a], p.rho_carry[a]);
      return;
    }
    const Vec<D, real> u0 = vel0[a];
    const Vec<D, real> v_new = u0 + p.acc[a] * dt;
    // Compensated (Kahan) position update: increments below half the ulp of x are kept in pos_carry, not lost.
    Vec<D, real> pos_carry = p.pos_carry[a];
    const Vec<D, real> x = grid.wrap(compensated_add(pos0[a], (u0 + v_new) * (real(0.5) * dt), pos_carry));
    real rho_carry = p.rho_carry[a];
    const real rho = compensated_add(rho0[a], dt * p.drho[a], rho_carry);
    p.pos[a] = x;
    p.pos_carry[a] = pos_carry;
    p.vel[a] = v_new;
    p.rho[a] = rho;
    p.rho_carry[a] = rho_carry;
  }
};

}  // namespace gransph::kernels
