/// @file two_phase_closures.cuh
/// @brief Per-particle state of the two-phase model: volume fraction, intrinsic fluid density and pressure (pass 1),
/// then the strain rates of both phases and the closures that depend on them (pass 2).
#pragma once

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/solver/granular_model.hpp"
#include "gransph/solver/particles.hpp"
#include "pair_state.cuh"

namespace gransph::kernels {

/// Derived per-particle fields of granular scenes (not part of the state: recomputed at every evaluation).
template <int D>
struct GranularView {
  real* phi_s;       ///< solid volume fraction
  real* rho_f;       ///< intrinsic fluid density (two-phase)
  real* p_s;         ///< solid pressure p_s = p_s^e + p_s^c [Pa]
  real* eta_f;       ///< rho~ (nu_f + nu_t,f): fluid dynamic viscosity per unit volume of mixture [Pa s]
  real* eta_s;       ///< rho_s (nu_s + nu_t,s) [Pa s]
  real* gammadot;    ///< 2 ||S_s|| [1/s]
  real* sound2;      ///< squared solid wave speed (phi_s / rho_s) dp_s0/dphi_s [m^2/s^2]
  real* nu_dt;       ///< the diffusivity that limits dt: nu_s + nu_t + (dp_s^c / d gammadot) / rho_s [m^2/s]
  Vec<D, real>* acc_s;      ///< explicit solid acceleration (no drag)
  Vec<D, real>* vel_s_ghost;  ///< wall particles: no-slip ghost of the solid velocity
  real* dsolid;      ///< dPhi/dt [m^D/s]
  PairState<D>* pair;  ///< two-phase: packed neighbour records (pair_state.cuh), or null (read field by field)
};

/// Neighbour b's record as the two-phase neighbour loops read it: from the packed records the state pass wrote, or,
/// without them, field by field (the same values; for the A/B of numerics.pair_records).
template <int D>
GRANSPH_INLINE PairState<D> pair_state_of(const ParticleView<D>& p, const GranularView<D>& g, index_t b) {
  if (g.pair) return g.pair[b];
  PairState<D> s;
  s.m = p.type[b] == static_cast<std::uint8_t>(ParticleType::wall) ? -p.mass[b] : p.mass[b];
  s.rho = p.rho[b];
  s.p = p.pressure[b];
  s.phi = g.phi_s[b];
  s.uf = p.vel[b];
  s.us = p.vel_s[b];
  return s;
}

/// Norm ||S|| = sqrt(S:S/2) of the deviatoric strain rate of a velocity gradient (3D convention: in 2D the
/// out-of-plane component of the deviator, -(div u)/3, is included).
template <int D>
GRANSPH_INLINE real strain_rate_norm(const Mat<D, real>& g) {
  real div = 0;
  for (int i = 0; i < D; ++i) div += g(i, i);
  const real third = div / real(3);
  real ss = 0;
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) {
      real s = real(0.5) * (g(i, j) + g(j, i));
      if (i == j) s -= third;
      ss += s * s;
    }
  if (D == 2) ss += third * third;  // S_zz = -div/3 in plane strain
  return sqrt(real(0.5) * ss);
}

/// Pair coefficient of the solid shear term: the harmonic mean 4 eta_a eta_b / (eta_a + eta_b), so the grain
/// stress acts between grain-bearing particles only (0 when either has no grain viscosity; eta_a + eta_b when equal).
/// Shared by the explicit rates and the implicit solve, which must use the same coefficient.
GRANSPH_INLINE real solid_pair_eta(real eta_a, real eta_b) {
  const real s = eta_a + eta_b;
  return s > real(0) ? real(4) * eta_a * eta_b / s : real(0);
}

/// Solid volume exchanged by a pair: the rate into a is -c, c = V_a V_b (phi_s,a w_a + phi_s,b w_b) . grad_a W_ab
/// (the central flux). The donor (a when c > 0, else b) gives only min(1, phi_s,donor / phi_donor) of it, so a particle
/// without grains gives none: the central flux alone lets a settling bed draw grains out of the empty particles above
/// it (they go negative while, in float, the bed's gain on its much larger Phi rounds away: -2.1e-4 of the solid in
/// 1 s of the static bed). Both particles of a pair see c with opposite signs, pick the same donor and scale by the
/// same factor: the flux stays antisymmetric (exactly on the CPU build, where nothing is FMA-contracted; nvcc may fuse
/// q_a + q_b differently on the two sides, a difference of an ulp of c). phi_donor <= 0: the plain central flux.
/// A limiter is a one-way valve below phi_donor (a particle there receives in full and gives in part), hence the
/// small default, 1e-6.
GRANSPH_INLINE real solid_pair_flux(real c, real phi_a, real phi_b, real phi_donor) {
  if (!(phi_donor > real(0))) return -c;
  const real phi_give = c > real(0) ? phi_a : phi_b;
  const real lambda = phi_give >= phi_donor ? real(1) : (phi_give > real(0) ? phi_give / phi_donor : real(0));
  return -c * lambda;
}

/// Pass 1's work for mixture particle a with state (rho~, Phi, u_f, u_s): V = m / rho~, phi_s = Phi / V (clamped to
/// [0, phi_max]), rho_f = rho~ / (1 - phi_s), p_f (5.17), and its record. Shared by TwoPhaseState and the leapfrog's
/// update (GranularVerletStep), which calls it with the values it has just stored: the same operations on the same
/// values, so the two give the same bits.
template <int D>
GRANSPH_INLINE void set_two_phase_state(const ParticleView<D>& p, const GranularView<D>& g,
                                        const GranularModel<D>& m, index_t a, real rho, real Phi,
                                        const Vec<D, real>& uf, const Vec<D, real>& us) {
  const real V = p.mass[a] / rho;
  real phi = Phi / V;
  phi = phi < real(0) ? real(0) : (phi > m.phi_max ? m.phi_max : phi);
  g.phi_s[a] = phi;
  const real rf = rho / (real(1) - phi);
  g.rho_f[a] = rf;
  const real pf = m.eos.pressure(rf);
  p.pressure[a] = pf;
  if (g.pair) g.pair[a] = PairState<D>{p.mass[a], rho, pf, phi, uf, us};
}

/// Pass 1, two-phase: set_two_phase_state of every mixture particle; a wall gets phi_s = 0 and its record.
template <int D>
struct TwoPhaseState {
  ParticleView<D> p;
  GranularView<D> g;
  GranularModel<D> m;
  GRANSPH_HD void operator()(index_t a) const {
    if (p.type[a] == static_cast<std::uint8_t>(ParticleType::wall)) {
      g.phi_s[a] = 0;
      // rho and p of a wall are rewritten by GranularWallsA, before any neighbour loop reads them
      if (g.pair) g.pair[a] = PairState<D>{-p.mass[a], p.rho[a], p.pressure[a], real(0), p.vel[a], p.vel_s[a]};
      return;
    }
    set_two_phase_state(p, g, m, a, p.rho[a], p.solid_volume[a], p.vel[a], p.vel_s[a]);
  }
};

/// Adds the pair term du (x) gw of a velocity gradient sum_b V_b (u_b - u_a) (x) grad_a W_ab (du = V_b (u_b - u_a)):
/// shared by the strain pass and, with time.lagged_strain, the rates pass, which then sum the same terms in the same
/// order.
template <int D>
GRANSPH_INLINE void add_gradient_term(Mat<D, real>& grad, const Vec<D, real>& du, const Vec<D, real>& gw) {
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) grad(i, j) += du[i] * gw[j];
}

/// The closures of mixture particle a that depend on its strain rates: from ||S_s|| (`normS`) and, two-phase with
/// turbulence, ||S_f|| (`normSf`), with the particle's phi_s, rho_f and rho~: gammadot = 2 ||S_s||, p_s (3.16)+(3.17),
/// mu(I_m) (3.19), nu_s (2.5), the damped Smagorinsky viscosities (5.13), and the dt limit's diffusivity and solid
/// wave speed. Called by the strain pass with the norms it has just summed, and with time.lagged_strain by
/// GranularLaggedClosures with the norms of the last step's rates pass.
template <int D, bool TwoPhase, bool Turbulence, bool Dilatancy>
GRANSPH_INLINE void set_strain_closures(const ParticleView<D>& p, const GranularView<D>& g, const GranularModel<D>& m,
                                        index_t a, real normS, real normSf) {
  const real phi = g.phi_s[a];
  const real gd = real(2) * normS;
  g.gammadot[a] = gd;
  const real eta_fluid = TwoPhase ? g.rho_f[a] * m.nu_f : real(0);  // rho_f nu_f, in (3.17)-(3.18)
  real ps = 0, mu = 0;
  if (phi > m.phi_tiny) {
    if constexpr (Dilatancy) {
      const auto st = closures::solid_pressure(phi, gd, eta_fluid, m.rho_s, m.d_s, m.frictional, m.dilatancy,
                                               m.collisional, m.dilatancy.c1K > real(0), m.pressure_iterations,
                                               real(1e-6));
      ps = st.p_s;
      mu = closures::friction_coefficient(st.Kc, m.friction);
    } else {
      // Scenes compiled without dilatancy: p_s^e = p_s0^e, no phi_c(I_m) iteration.
      ps = closures::static_frictional_pressure(phi, m.frictional) +
           closures::collisional_pressure(phi, gd, eta_fluid, m.rho_s, m.d_s, m.collisional);
      mu = closures::friction_coefficient(
          closures::combined_number(gd, ps, eta_fluid, m.rho_s, m.d_s, m.collisional.c4), m.friction);
    }
  }
  g.p_s[a] = ps;
  real nu_s = closures::frictional_viscosity(mu, ps, m.rho_s, normS, m.visc);
  if (TwoPhase && Turbulence) {
    nu_s += closures::smagorinsky_viscosity(normS, phi, m.smagorinsky);
    const real nu_t = closures::smagorinsky_viscosity(normSf, phi, m.smagorinsky);
    g.eta_f[a] = p.rho[a] * (m.nu_f + nu_t);
  } else if (TwoPhase) {
    g.eta_f[a] = p.rho[a] * m.nu_f;
  }
  g.eta_s[a] = m.rho_s * nu_s;
  // p_s depends on the shear rate (collisional part (3.17), and the dilatancy factor of (3.16) through I_d^c2), so
  // it acts like a viscosity |dp_s/dgammadot| / rho_s, which the explicit step must resolve. The dilatancy factor's
  // tangent slope (by a finite difference) counts only with m.dilatancy_in_dt: it diverges as gammadot^(c2-1) just
  // above the dilatancy floor (~1 m^2/s in the dense column) without governing stability (docs/numerics.md). The
  // collisional slope counts unless m.collisional_in_dt is off.
  real dps = 0;
  if (phi > m.phi_tiny) {
    if (m.collisional_in_dt) {
      const real pack = closures::collisional_packing_factor(phi, m.collisional);
      dps = pack * (eta_fluid + real(2) * m.collisional.c4 * m.rho_s * m.d_s * m.d_s * gd);
    }
    if constexpr (Dilatancy) {
      if (m.dilatancy_in_dt && m.dilatancy.c1K > real(0) && gd > m.dilatancy.gammadot_floor) {
        const real dg = real(0.01) * gd;
        const auto s1 = closures::solid_pressure(phi, gd + dg, eta_fluid, m.rho_s, m.d_s, m.frictional, m.dilatancy,
                                                 m.collisional, true, m.pressure_iterations, real(1e-6));
        const real slope = fabs(s1.p_s - ps) / dg;
        if (slope > dps) dps = slope;
      }
    }
  }
  // The implicit solid viscosity (two-phase) is unconditionally stable: only the shear-pressure term limits dt.
  g.nu_dt[a] = (TwoPhase && m.implicit_viscosity ? real(0) : nu_s) + dps / m.rho_s;
  g.sound2[a] = phi * closures::static_frictional_pressure_derivative(phi, m.frictional) / m.rho_s;
}

/// Pass 2: velocity gradients grad u = sum_b V_b (u_b - u_a) (x) grad_a W_ab of both phases (walls enter with their
/// no-slip ghost velocities), then the closures that depend on them (set_strain_closures).
template <int D, bool TwoPhase, bool Turbulence, bool Dilatancy>
struct GranularStrain {
  ParticleView<D> p;
  GranularView<D> g;
  CellGrid<D, real> grid;
  const index_t* cell_start;
  const index_t* cell_end;
  GranularModel<D> m;
  NeighbourListView list{};  ///< Verlet lists (neighbour_list.hpp), or none: the loop walks the cells
  /// With a team of lanes (lanes.hpp) the neighbour sums are shared; every lane then evaluates the closures on the
  /// same sums and writes the same values.
  GRANSPH_HD void operator()(index_t a, const Lanes& L) const {
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    if (p.type[a] == kWall) {  // no strain rate of its own; 0 rather than what a re-sort left here (frames show it)
      g.gammadot[a] = 0;
      return;
    }
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    // Two-phase: vel is the fluid velocity and vel_s the solid one; dry: vel is the grain velocity.
    const Vec<D, real> usa = TwoPhase ? p.vel_s[a] : p.vel[a];
    const Vec<D, real> ufa = p.vel[a];
    Mat<D, real> gs = Mat<D, real>::zero(), gf = Mat<D, real>::zero();
    for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, L, [&](index_t b, const Vec<D, real>& r, real r2) {
      if (b == a) return;
      bool wall_b;
      real Vb, phib;
      Vec<D, real> usb, ufb;
      if constexpr (TwoPhase) {  // one record per neighbour (pair_state.cuh)
        const PairState<D> nb = pair_state_of(p, g, b);
        wall_b = nb.wall();
        Vb = nb.mass() / nb.rho;
        phib = nb.phi;
        usb = wall_b ? g.vel_s_ghost[b] : nb.us;
        ufb = wall_b ? p.vel_ghost[b] : nb.uf;
      } else {
        wall_b = p.type[b] == kWall;
        Vb = p.mass[b] / p.rho[b];
        phib = g.phi_s[b];
        usb = wall_b ? p.vel_ghost[b] : p.vel[b];
        ufb = usb;
      }
      const Vec<D, real> gw = r * W.F(sqrt(r2));
      // The grain strain rate is measured between grain-bearing particles (and walls): a grain-free neighbour's
      // "solid velocity" is the fluid's, and counting it would load the bed surface with the fluid's shear.
      if (!TwoPhase || wall_b || phib > m.phi_tiny) add_gradient_term<D>(gs, (usb - usa) * Vb, gw);
      if (TwoPhase && Turbulence) add_gradient_term<D>(gf, (ufb - ufa) * Vb, gw);
    });
    gs = lane_sum(L, gs);
    if (TwoPhase && Turbulence) gf = lane_sum(L, gf);
    const real normSf = TwoPhase && Turbulence ? strain_rate_norm<D>(gf) : real(0);
    set_strain_closures<D, TwoPhase, Turbulence, Dilatancy>(p, g, m, a, strain_rate_norm<D>(gs), normSf);
  }
};

/// time.lagged_strain: the closures of set_strain_closures from the strain-rate norms that the last step's rates pass
/// summed (GranularRates with kStrain; docs/numerics.md, "The lagged strain rate"), in place of the strain pass and
/// its neighbour walk. Per particle, no neighbours; walls are skipped as by the strain pass.
template <int D, bool TwoPhase, bool Turbulence, bool Dilatancy>
struct GranularLaggedClosures {
  ParticleView<D> p;
  GranularView<D> g;
  GranularModel<D> m;
  const real* strain_s;  ///< ||S_s|| (dry: of the grains) of the last rates pass
  const real* strain_f;  ///< ||S_f|| of the last rates pass (two-phase with turbulence; else unused)
  GRANSPH_HD void operator()(index_t a) const {
    if (p.type[a] == static_cast<std::uint8_t>(ParticleType::wall)) {  // as GranularStrain
      g.gammadot[a] = 0;
      return;
    }
    const real normSf = TwoPhase && Turbulence ? strain_f[a] : real(0);
    set_strain_closures<D, TwoPhase, Turbulence, Dilatancy>(p, g, m, a, strain_s[a], normSf);
  }
};

}  // namespace gransph::kernels
