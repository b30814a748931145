/// @file two_phase_rates.cuh
/// @brief Rates of the two-phase model (docs/model.md, "Discretisation"): apparent fluid density, solid volume,
/// and the explicit accelerations of both phases (the drag is applied implicitly by the integrator). Also the
/// dry-granular rates (one phase, the grains, moving with the particles).
#pragma once

#include "two_phase_closures.cuh"

namespace gransph::kernels {

/// Two-phase rates of fluid particle a:
///  d rho~_a/dt = rho~_a sum_b V_b (u_f,a - u_f,b).grad W + phi_f,a delta h c0 sum_b V_b 2 [rho_f,a - rho_f,b - rho0 g.r_ab/c0^2] F
///  d Phi_a/dt  = - sum_b lambda_ab V_a V_b (phi_s,a w_a + phi_s,b w_b) . grad W   (w = u_s - u_f; fluid b only:
///               exact balance; lambda_ab limits what a nearly empty donor gives: solid_pair_flux)
///  G_a = sum_b V_b (p_a + p_b) grad W                                       (~ grad p_f, shared by both phases)
/// Volume-weighted forms (V_b = m_b / rho~_b) rather than the mass-weighted m_b/rho~_b^2 ones: rho~ = phi_f rho_f
/// jumps by ~2 at the bed surface, and the mass-weighted forms would weigh the two sides of the jump differently.
///  du_f/dt = -G_a/rho_f,a + sum_b m_b (eta_f,a + eta_f,b) F u_f,ab / (rho~_a rho~_b) + g + P/rho_f
///  du_s/dt = - sum_b V_b (u_s,b - u_s,a)(w_a . grad W) - sum_b V_b (p_s,b - p_s,a) grad W / rho_s
///            + sum_b V_b 4 eta_s,a eta_s,b / (eta_s,a + eta_s,b) F u_s,ab / rho_s - G_a/rho_s + g + P/rho_s
/// With kSplit (the two-phase leapfrog, two_phase_verlet.cuh) the dissipative terms (the fluid's and the solid's
/// viscous sums, delta-SPH; dry: the viscous and artificial viscosity) go to acc_diss/acc_s_diss/drho_diss and
/// acc/acc_s/drho keep the conservative rest; without it everything is summed in the same order as always (the same
/// bits).
/// With kStrain (time.lagged_strain, leapfrog only) the pass also sums the strain pass's velocity gradients over the
/// same walk, with the same terms in the same order (add_gradient_term), and writes their norms ||S_s|| (kStrain >= 1)
/// and ||S_f|| (kStrain = 2: two-phase with turbulence) to strain_s/strain_f, for the next step's closures
/// (GranularLaggedClosures): the strain pass's walk is then not needed after the first step. (Dry scenes: GranularWallsB
/// rewrites the walls' rho~ between the two passes, so next to a wall the volumes, and the last bits, differ.)
template <int D, bool TwoPhase, bool kSplit = false, int kStrain = 0>
struct GranularRates {
  static_assert(kStrain >= 0 && kStrain <= 2, "kStrain: 0 (none), 1 (the solid's strain rate), 2 (and the fluid's)");
  static_assert(kStrain == 0 || kSplit, "the lagged strain rate (kStrain) is for the leapfrog's rates pass (kSplit)");
  static_assert(kStrain < 2 || TwoPhase, "the fluid's strain rate (kStrain = 2) needs a two-phase scene");
  ParticleView<D> p;
  GranularView<D> g;
  CellGrid<D, real> grid;
  const index_t* cell_start;
  const index_t* cell_end;
  GranularModel<D> m;
  real alpha_av;  ///< artificial viscosity (dry granular)
  NeighbourListView list{};  ///< Verlet lists (neighbour_list.hpp), or none: the loop walks the cells
  Vec<D, real>* acc_diss = nullptr;    ///< kSplit: the fluid's (dry: the grains') dissipative acceleration
  Vec<D, real>* acc_s_diss = nullptr;  ///< kSplit, two-phase: the solid's dissipative acceleration
  real* drho_diss = nullptr;           ///< kSplit: the dissipative density rate (delta-SPH)
  real* strain_s = nullptr;            ///< kStrain: ||S_s|| (dry: of the grains) at this evaluation's state
  real* strain_f = nullptr;            ///< kStrain = 2: ||S_f||

  /// A team of lanes (lanes.hpp) shares the neighbour sums of particle a.
  GRANSPH_HD void operator()(index_t a, const Lanes& L) const {
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    if (p.type[a] == kWall) {
      p.drho[a] = 0;
      p.acc[a] = Vec<D, real>::zero();
      if (TwoPhase) {
        g.dsolid[a] = 0;
        g.acc_s[a] = Vec<D, real>::zero();
      }
      if constexpr (kSplit) {
        drho_diss[a] = 0;
        acc_diss[a] = Vec<D, real>::zero();
        if (TwoPhase) acc_s_diss[a] = Vec<D, real>::zero();
      }
      return;
    }
    if constexpr (TwoPhase) two_phase(a, L);
    else dry(a, L);
  }

  GRANSPH_HD void two_phase(index_t a, const Lanes& L) const {
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    const Vec<D, real> xa = p.pos[a];
    const Vec<D, real> ufa = p.vel[a], usa = p.vel_s[a];
    const real rta = p.rho[a], Va = p.mass[a] / rta;
    const real phia = g.phi_s[a], rfa = g.rho_f[a], pa = p.pressure[a], psa = g.p_s[a];
    const real eta_fa = g.eta_f[a], eta_sa = g.eta_s[a];
    const bool solid_a = phia > m.phi_tiny;
    const Vec<D, real> qa = (usa - ufa) * phia;  // phi_s w
    const Vec<D, real> wa = usa - ufa;
    const real c0 = m.eos.c0, rho0 = m.eos.rho0, inv_c02 = real(1) / (c0 * c0);
    real drho = 0, dphi = 0;
    Vec<D, real> G = Vec<D, real>::zero(), af = Vec<D, real>::zero(), as = Vec<D, real>::zero();
    // The dissipative sums: separate accumulators with kSplit, else the same ones (so the order is unchanged).
    [[maybe_unused]] real drho_split = 0;
    [[maybe_unused]] Vec<D, real> af_split = Vec<D, real>::zero(), as_split = Vec<D, real>::zero();
    real& drho_d = kSplit ? drho_split : drho;
    Vec<D, real>& af_d = kSplit ? af_split : af;
    Vec<D, real>& as_d = kSplit ? as_split : as;
    [[maybe_unused]] Mat<D, real> gs = Mat<D, real>::zero(), gf = Mat<D, real>::zero();  // kStrain
    for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, L, [&](index_t b, const Vec<D, real>& r, real r2) {
      if (b == a) return;
      const PairState<D> nb = pair_state_of(p, g, b);  // one record per neighbour (pair_state.cuh)
      const bool wall_b = nb.wall();
      const real F = W.F(sqrt(r2));
      const Vec<D, real> gw = r * F;
      const real mb = nb.mass(), rtb = nb.rho, Vb = mb / rtb;
      const Vec<D, real> ufb = nb.uf;
      drho += rta * Vb * dot(ufa - ufb, gw);
      G += gw * (Vb * (pa + nb.p));
      const Vec<D, real> ufb_v = wall_b ? p.vel_ghost[b] : ufb;
      const real eta_fb = wall_b ? rtb * m.nu_f : g.eta_f[b];
      if (!m.implicit_fluid_viscosity) af_d += (ufa - ufb_v) * (mb * (eta_fa + eta_fb) * F / (rta * rtb));
      if (!wall_b) {
        if (m.delta > real(0)) {
          real d = rfa - g.rho_f[b];
          if (m.delta_hydrostatic) d -= rho0 * dot(m.gravity, r) * inv_c02;
          drho_d += (real(1) - phia) * m.delta * m.h * c0 * Vb * real(2) * d * F;
        }
        const Vec<D, real> qb = (nb.us - ufb) * nb.phi;
        dphi += solid_pair_flux(Va * Vb * dot(qa + qb, gw), phia, nb.phi, m.phi_donor);
      }
      if constexpr (kStrain > 0) {  // the strain pass's sums (GranularStrain), for the next step's closures
        const Vec<D, real> usb = wall_b ? g.vel_s_ghost[b] : nb.us;
        if (wall_b || nb.phi > m.phi_tiny) add_gradient_term<D>(gs, (usb - usa) * Vb, gw);
        if constexpr (kStrain > 1) add_gradient_term<D>(gf, (ufb_v - ufa) * Vb, gw);
      }
      if (solid_a) {
        const Vec<D, real> usb = wall_b ? g.vel_s_ghost[b] : nb.us;
        if (!wall_b) as -= (nb.us - usa) * (Vb * dot(wa, gw));
        as -= gw * (Vb * (g.p_s[b] - psa));
        // Harmonic mean: the grain stress acts between grain-bearing particles only, so a neighbour without
        // grains (eta_s = 0, u_s = u_f) does not drag the bed along with the fluid. Equals eta_a + eta_b when equal.
        if (!m.implicit_viscosity) {  // else solved implicitly after the step (two_phase_implicit_viscosity.cuh)
          as_d += (usa - usb) * (Vb * solid_pair_eta(eta_sa, wall_b ? eta_sa : g.eta_s[b]) * F);
        }
      }
    });
    drho = lane_sum(L, drho);
    dphi = lane_sum(L, dphi);
    G = lane_sum(L, G);
    af = lane_sum(L, af);
    as = lane_sum(L, as);
    const real inv_rs = real(1) / m.rho_s;
    af = af - G * (real(1) / rfa) + m.gravity + m.mean_pressure_gradient * (real(1) / rfa);
    if (solid_a) as = as * inv_rs - G * inv_rs + m.gravity + m.mean_pressure_gradient * inv_rs;
    else as = af;  // no solid here: the solid velocity follows the fluid
    p.drho[a] = drho;
    g.dsolid[a] = dphi;
    p.acc[a] = af;
    g.acc_s[a] = as;
    if constexpr (kStrain > 0) {
      gs = lane_sum(L, gs);
      strain_s[a] = strain_rate_norm<D>(gs);
      if constexpr (kStrain > 1) {
        gf = lane_sum(L, gf);
        strain_f[a] = strain_rate_norm<D>(gf);
      }
    }
    if constexpr (kSplit) {
      drho_diss[a] = lane_sum(L, drho_split);
      const Vec<D, real> dfa = lane_sum(L, af_split);
      const Vec<D, real> dsa = lane_sum(L, as_split);
      acc_diss[a] = dfa;
      // no solid here: the solid velocity follows the fluid (as = af above), and so does its dissipative part
      acc_s_diss[a] = solid_a ? dsa * inv_rs : dfa;
    }
  }

  /// Dry granular: the particles are the grains; rho~ = phi_s rho_s, p = p_s, and the stress enters in the
  /// conservative symmetric form du/dt = -sum m_b (p_a/rho~_a^2 + p_b/rho~_b^2) grad W
  ///   + sum m_b (eta_a + eta_b) F u_ab / (rho~_a rho~_b) + g, with eta = rho~ nu_s.
  GRANSPH_HD void dry(index_t a, const Lanes& L) const {
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    const Vec<D, real> xa = p.pos[a], ua = p.vel[a];
    const real ra = p.rho[a], pa = g.p_s[a];
    const real eta_a = g.phi_s[a] * g.eta_s[a];
    const real pa_r2 = pa / (ra * ra);
    real drho = 0;
    Vec<D, real> acc = Vec<D, real>::zero();
    [[maybe_unused]] Vec<D, real> acc_split = Vec<D, real>::zero();
    Vec<D, real>& acc_d = kSplit ? acc_split : acc;
    [[maybe_unused]] Mat<D, real> gs = Mat<D, real>::zero();  // kStrain
    const real c_ref = m.eos.c0;
    for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, L, [&](index_t b, const Vec<D, real>& r, real r2) {
      if (b == a) return;
      const bool wall_b = p.type[b] == kWall;
      const real F = W.F(sqrt(r2));
      const Vec<D, real> gw = r * F;
      const real mb = p.mass[b], rb = p.rho[b];
      drho += mb * dot(ua - p.vel[b], gw);
      acc -= gw * (mb * (pa_r2 + g.p_s[b] / (rb * rb)));
      const Vec<D, real> ub = wall_b ? p.vel_ghost[b] : p.vel[b];
      const real eta_b = wall_b ? eta_a : g.phi_s[b] * g.eta_s[b];
      const Vec<D, real> uab = ua - ub;
      if constexpr (kStrain > 0) add_gradient_term<D>(gs, (ub - ua) * (mb / rb), gw);  // as GranularStrain
      acc_d += uab * (mb * (eta_a + eta_b) * F / (ra * rb));
      if (alpha_av > real(0)) {
        const real vr = dot(uab, r);
        if (vr < real(0)) {
          const real mu_ab = m.h * vr / (r2 + real(0.01) * m.h * m.h);
          acc_d += gw * (mb * alpha_av * c_ref * mu_ab / (real(0.5) * (ra + rb)));
        }
      }
    });
    drho = lane_sum(L, drho);
    acc = lane_sum(L, acc);
    p.drho[a] = drho;
    p.acc[a] = acc + m.gravity;
    if constexpr (kSplit) {
      drho_diss[a] = 0;
      acc_diss[a] = lane_sum(L, acc_split);
    }
    if constexpr (kStrain > 0) strain_s[a] = strain_rate_norm<D>(lane_sum(L, gs));
  }
};

}  // namespace gransph::kernels
