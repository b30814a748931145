/// @file fluid_rates.cuh
/// @brief Continuity (with delta-SPH diffusion) and momentum for the single-phase weakly compressible fluid.
#pragma once

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/solver/fluid_model.hpp"
#include "gransph/solver/particles.hpp"
#include "fluid_pressure.cuh"

namespace gransph::kernels {

/// Per-particle rates drho/dt and du/dt.
///  - continuity: drho_a = sum_b m_b (u_a - u_b) . grad_a W_ab
///                + delta h c0 sum_b V_b 2 [(rho_a - rho_b) - (rho_a^H - rho_b^H)] F_ab  (fluid b only)
///  - momentum:   du_a = -sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a W_ab
///                + sum_b m_b (mu_a + mu_b) F_ab / (rho_a rho_b) (u_a - u_b)                  [Morris 1997]
/// F_ab = (1/r) dW/dr is finite at r = 0 for our kernels, so the usual r^2/(r^2 + 0.01h^2) regulariser of
/// r.gradW/r^2 is not needed (it biases the Laplacian by ~1% at r ~ h).
///                - sum_b m_b Pi_ab grad_a W_ab                                               [Monaghan 1992]
///                + g + f
/// Wall neighbours enter with their extrapolated pressure/density and, in the viscous term, the ghost velocity.
/// With kSplit (the leapfrog, verlet_integrate.cuh) the dissipative terms (delta-SPH, laminar and artificial
/// viscosity) go to acc_diss/drho_diss and acc/drho keep the conservative rest; without it everything is summed
/// into acc/drho in the same order as always (the same bits).
template <int D, bool kSplit = false>
struct FluidRates {
  /// 64 registers (from 80), 50 % occupancy: SPHERIC's pass 3.12 -> 2.58 ms, the 2D dam break's 92 -> 87 us on the
  /// H100, despite a few spills (docs/performance.md, session 13; the two-phase passes lost with the same cap).
  static constexpr int kMinBlocksPerSM = 8;
  ParticleView<D> p;
  CellGrid<D, real> grid;
  const index_t* cell_start;
  const index_t* cell_end;
  FluidModel<D> m;
  const FluidPairState<D>* pair = nullptr;  ///< packed neighbour records (EosPressure, AdamiWallState), or null
  NeighbourListView list{};  ///< Verlet lists (neighbour_list.hpp), or none: the loop walks the cells
  Vec<D, real>* acc_diss = nullptr;  ///< kSplit: the dissipative acceleration
  real* drho_diss = nullptr;         ///< kSplit: the dissipative density rate

  /// A team of lanes (lanes.hpp) shares the neighbour sums of particle a.
  GRANSPH_HD void operator()(index_t a, const Lanes& L) const {
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    const bool wall_a = p.type[a] == kWall;
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const Vec<D, real> xa = p.pos[a];
    const Vec<D, real> va = p.vel[a];
    const real rhoa = p.rho[a];
    const real pa = p.pressure[a];
    const real s = W.support();
    const real c0 = m.eos.c0;
    const real rho0 = m.eos.rho0;
    const real inv_c02 = real(1) / (c0 * c0);
    real drho = 0;
    Vec<D, real> acc = Vec<D, real>::zero();
    // The dissipative sums: separate accumulators with kSplit, else the same ones (so the order is unchanged).
    [[maybe_unused]] real drho_split = 0;
    [[maybe_unused]] Vec<D, real> acc_split = Vec<D, real>::zero();
    real& drho_d = kSplit ? drho_split : drho;
    Vec<D, real>& acc_d = kSplit ? acc_split : acc;
    if (wall_a) {
      // Dynamic boundary particles solve continuity with their fluid neighbours; Adami walls need no rates.
      if (m.wall_model == WallModel::dynamic) {
        for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, L, [&](index_t b, const Vec<D, real>& r, real r2) {
          if (p.type[b] == kWall) return;
          const Vec<D, real> gw = r * W.F(sqrt(r2));
          drho += p.mass[b] * dot(va - p.vel[b], gw);
        });
        drho = lane_sum(L, drho);
      }
      p.drho[a] = drho;
      p.acc[a] = acc;
      if constexpr (kSplit) {
        drho_diss[a] = real(0);
        acc_diss[a] = Vec<D, real>::zero();
      }
      return;
    }
    const real pa_rho2 = pa / (rhoa * rhoa);
    const real mua = rhoa * m.nu;
    auto pair_terms = [&](index_t b, const FluidPairState<D>& nb, const Vec<D, real>& r, real r2) {
      if (b == a) return;
      const bool wall_b = nb.wall();
      const real rr = sqrt(r2);
      const real F = W.F(rr);
      const Vec<D, real> gw = r * F;
      const real mb = nb.mass();
      const real rhob = nb.rho;
      const Vec<D, real> vb = nb.v;
      const Vec<D, real> vb_visc = (wall_b && m.wall_model == WallModel::adami) ? p.vel_ghost[b] : vb;
      // Continuity.
      drho += mb * dot(va - vb, gw);
      if (!wall_b && m.delta > real(0)) {
        real drho_ab = rhoa - rhob;
        if (m.delta_hydrostatic) drho_ab -= rho0 * dot(m.gravity, r) * inv_c02;
        drho_d += m.delta * m.h * c0 * nb.vol * real(2) * drho_ab * F;  // nb.vol = mb / rhob
      }
      // Pressure.
      acc -= gw * (mb * (pa_rho2 + nb.p_rho2));  // nb.p_rho2 = pb / (rhob rhob)
      // Laminar viscosity (Morris et al. 1997).
      const Vec<D, real> vab = va - vb_visc;
      if (m.nu > real(0)) {
        const real mub = rhob * m.nu;
        acc_d += vab * (mb * (mua + mub) * F / (rhoa * rhob));
      }
      // Artificial viscosity (Monaghan 1992), on approaching pairs only.
      if (m.alpha_av > real(0)) {
        const real vr = dot(vab, r);
        if (vr < real(0)) {
          const real mu_ab = m.h * vr / (r2 + m.eta2);
          const real pi_ab = -m.alpha_av * c0 * mu_ab / (real(0.5) * (rhoa + rhob));
          acc_d -= gw * (mb * pi_ab);
        }
      }
    };
    if (list.index && pair) {
      // The records carry the positions: one record load per candidate (pair_state.cuh).
      for_each_listed_record(grid, list, pair, xa, a, s * s, L, pair_terms);
    } else {
      for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, L,
                            [&](index_t b, const Vec<D, real>& r, real r2) {
                              pair_terms(b, fluid_pair_state_of(p, pair, b), r, r2);  // the same values, field by field
                            });
    }
    drho = lane_sum(L, drho);
    acc = lane_sum(L, acc);
    acc += m.gravity;
    acc += m.body_force;
    p.drho[a] = drho;
    p.acc[a] = acc;
    if constexpr (kSplit) {
      drho_diss[a] = lane_sum(L, drho_split);
      acc_diss[a] = lane_sum(L, acc_split);
    }
  }
};

}  // namespace gransph::kernels
