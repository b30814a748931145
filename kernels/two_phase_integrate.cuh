/// @file two_phase_integrate.cuh
/// @brief Predictor-corrector stages for granular scenes, with the Gidaspow drag applied implicitly per particle
/// (model-equations.md §8.6: the explicit drag is unstable at the paper's time step).
#pragma once

#include "integrate.cuh"
#include "two_phase_closures.cuh"

namespace gransph::kernels {

/// One stage: X = X0 + dt_stage * rates. Positions use the trapezoid of the fluid velocity in the corrector
/// (stage == 1) and the start velocity in the predictor (stage == 0). After the explicit update the drag couples the
/// two velocities implicitly over dt_stage with beta evaluated at the slip of the stage's start; the mixture momentum
/// phi_f rho_f u_f + phi_s rho_s u_s is unchanged by it.
template <int D, bool TwoPhase>
struct GranularStage {
  ParticleView<D> p;
  GranularView<D> g;
  Vec<D, real>* pos0;
  Vec<D, real>* vel0;
  Vec<D, real>* vel_s0;
  real* rho0;
  real* solid0;
  CellGrid<D, real> grid;
  GranularModel<D> m;
  StageDt step;  ///< this stage's step (dt/2 for the predictor, dt for the corrector)
  int stage;     ///< 0 predictor (also saves the start state), 1 corrector
  /// Non-null (corrector with the drag solved in the implicit solid viscosity, GranularModel::implicit_drag_coupling):
  /// the drag is not applied here; its beta is stored for ImplicitViscositySetup and ImplicitDragFinish.
  real* drag_beta = nullptr;
  GRANSPH_HD void operator()(index_t a) const {
    if (step.skip()) return;  // the dt chosen on the device collapsed: the state stays as it is
    const real dt = step.value();
    // Every load before every store (leapfrog_chain_start, integrate.cuh, says why). The stage starts from the
    // present state in the predictor, which saves it, and from the saved one in the corrector.
    const bool save = stage == 0;
    const Vec<D, real> x_now = p.pos[a], u_now = p.vel[a];
    const real rho_now = p.rho[a];
    Vec<D, real> us_now{};
    real Phi_now = 0;
    if constexpr (TwoPhase) {
      us_now = p.vel_s[a];
      Phi_now = p.solid_volume[a];
    }
    const Vec<D, real> x0 = save ? x_now : pos0[a];
    const Vec<D, real> uf0 = save ? u_now : vel0[a];
    const real r0 = save ? rho_now : rho0[a];
    auto save_start = [&] {
      pos0[a] = x_now;
      vel0[a] = u_now;
      rho0[a] = rho_now;
      if constexpr (TwoPhase) {
        vel_s0[a] = us_now;
        solid0[a] = Phi_now;
      }
    };
    if (p.type[a] == static_cast<std::uint8_t>(ParticleType::wall)) {
      // Walls move only with their prescribed velocity (e.g. a gate being withdrawn); fixed walls have u = 0.
      if (save) save_start();
      if (norm2(uf0) > real(0)) p.pos[a] = x0 + uf0 * dt;
      return;
    }
    Vec<D, real> uf = uf0 + p.acc[a] * dt;
    real rho_carry = save ? real(0) : p.rho_carry[a];
    const real rho_new = save ? r0 + dt * p.drho[a] : compensated_add(r0, dt * p.drho[a], rho_carry);
    Vec<D, real> us{};
    real Phi = 0, solid_carry = 0, beta_out = 0;
    if constexpr (TwoPhase) {
      const Vec<D, real> us0 = save ? us_now : vel_s0[a];
      us = us0 + g.acc_s[a] * dt;
      const real phi = g.phi_s[a];
      if (phi > m.phi_tiny) {
        // Lagged slip: beta from the current (stage-start) velocities.
        const real slip = norm(us_now - u_now);
        const real beta = closures::gidaspow_beta(phi, slip, g.rho_f[a], m.nu_f, m.d_s);
        if (drag_beta) {
          beta_out = beta;
        } else {
          closures::implicit_drag_update(rho_now, phi * m.rho_s, beta, dt, uf, us, uf, us);
        }
      } else {
        us = uf;
      }
      // No floor at 0: the pair flux is antisymmetric, and clamping a particle that the flux drives below zero
      // manufactured grains (+0.86 % of the solid volume in 6 s of the loose collapse at 6 mm). A small negative Phi
      // is a debt that later fluxes repay; the closures see phi_s clamped to [0, phi_max] (TwoPhaseState).
      // The corrector's update is compensated (Kahan, HostParticles::solid_carry): increments below half of Phi's ulp
      // would otherwise be lost, and lost one-sidedly where a pair's Phi differ a lot.
      const real inc = dt * g.dsolid[a];
      const real Phi0 = save ? Phi_now : solid0[a];
      if (!save) solid_carry = p.solid_carry[a];
      Phi = save ? Phi0 + inc : compensated_add(Phi0, inc, solid_carry);
      const real Phi_max = m.phi_max * p.mass[a] / rho_new;
      if (Phi > Phi_max) {
        Phi = Phi_max;
        solid_carry = 0;
      }
    }
    Vec<D, real> pos_carry{};
    Vec<D, real> x{};
    if (save) {
      x = grid.wrap(x0 + uf0 * dt);
    } else {  // compensated (Kahan), as Phi: increments below half the ulp of x are kept in pos_carry, not lost
      pos_carry = p.pos_carry[a];
      x = grid.wrap(compensated_add(x0, (uf0 + uf) * (real(0.5) * dt), pos_carry));
    }
    // the stores
    if (save) save_start();
    if constexpr (TwoPhase) {
      if (drag_beta) drag_beta[a] = beta_out;
      p.vel_s[a] = us;
      p.solid_volume[a] = Phi;
      if (!save) p.solid_carry[a] = solid_carry;
    }
    p.pos[a] = x;
    if (!save) {
      p.pos_carry[a] = pos_carry;
      p.rho_carry[a] = rho_carry;
    }
    p.vel[a] = uf;
    p.rho[a] = rho_new;
  }
};

}  // namespace gransph::kernels
