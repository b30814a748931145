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
    if (stage == 0) {
      pos0[a] = p.pos[a];
      vel0[a] = p.vel[a];
      rho0[a] = p.rho[a];
      if (TwoPhase) {
        vel_s0[a] = p.vel_s[a];
        solid0[a] = p.solid_volume[a];
      }
    }
    if (p.type[a] == static_cast<std::uint8_t>(ParticleType::wall)) {
      // Walls move only with their prescribed velocity (e.g. a gate being withdrawn); fixed walls have u = 0.
      const Vec<D, real> uw = vel0[a];
      if (norm2(uw) > real(0)) p.pos[a] = pos0[a] + uw * dt;
      return;
    }
    const Vec<D, real> uf0 = vel0[a];
    Vec<D, real> uf = uf0 + p.acc[a] * dt;
    const real rho_new = stage == 0 ? rho0[a] + dt * p.drho[a] : compensated_add(rho0[a], dt * p.drho[a], p.rho_carry[a]);
    if constexpr (TwoPhase) {
      const Vec<D, real> us0 = vel_s0[a];
      Vec<D, real> us = us0 + g.acc_s[a] * dt;
      const real phi = g.phi_s[a];
      if (phi > m.phi_tiny) {
        // Lagged slip: beta from the current (stage-start) velocities.
        const real slip = norm(p.vel_s[a] - p.vel[a]);
        const real beta = closures::gidaspow_beta(phi, slip, g.rho_f[a], m.nu_f, m.d_s);
        if (drag_beta) {
          drag_beta[a] = beta;
        } else {
          closures::implicit_drag_update(p.rho[a], phi * m.rho_s, beta, dt, uf, us, uf, us);
        }
      } else {
        us = uf;
        if (drag_beta) drag_beta[a] = real(0);
      }
      p.vel_s[a] = us;
      // No floor at 0: the pair flux is antisymmetric, and clamping a particle that the flux drives below zero
      // manufactured grains (+0.86 % of the solid volume in 6 s of the loose collapse at 6 mm). A small negative Phi
      // is a debt that later fluxes repay; the closures see phi_s clamped to [0, phi_max] (TwoPhaseState).
      // The corrector's update is compensated (Kahan, HostParticles::solid_carry): increments below half of Phi's ulp
      // would otherwise be lost, and lost one-sidedly where a pair's Phi differ a lot.
      const real inc = dt * g.dsolid[a];
      real Phi = stage == 1 ? compensated_add(solid0[a], inc, p.solid_carry[a]) : solid0[a] + inc;
      const real Phi_max = m.phi_max * p.mass[a] / rho_new;
      if (Phi > Phi_max) {
        Phi = Phi_max;
        if (stage == 1) p.solid_carry[a] = 0;
      }
      p.solid_volume[a] = Phi;
    }
    if (stage == 0) {
      p.pos[a] = grid.wrap(pos0[a] + uf0 * dt);
    } else {  // compensated (Kahan), as Phi: increments below half the ulp of x are kept in pos_carry, not lost
      p.pos[a] = grid.wrap(compensated_add(pos0[a], (uf0 + uf) * (real(0.5) * dt), p.pos_carry[a]));
    }
    p.vel[a] = uf;
    p.rho[a] = rho_new;
  }
};

}  // namespace gransph::kernels
