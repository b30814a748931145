/// @file two_phase_walls.cuh
/// @brief Wall particles in granular scenes: Adami et al. (2012) extrapolation of the fluid pressure, of the solid
/// pressure and of no-slip ghost velocities for both phases.
#pragma once

#include "two_phase_closures.cuh"

namespace gransph::kernels {

/// Pass A's sums over a wall's non-wall neighbours, and what it writes from them: no-slip ghost velocities
/// 2 u_wall - <u> of both phases and, two-phase, the fluid pressure p_w = (sum p_f W + g . sum rho_f r_wb W) / sum W
/// with rho_w from the inverse EOS; with no_tension floored at p_background (as AdamiWallState: no wall suction at a
/// free surface).
template <int D, bool TwoPhase>
struct WallGhostSums {
  real sw = 0, spw = 0;
  Vec<D, real> srw = Vec<D, real>::zero(), sufw = Vec<D, real>::zero(), susw = Vec<D, real>::zero();
  GRANSPH_INLINE void add(const ParticleView<D>& p, const GranularView<D>& g, index_t b, const Vec<D, real>& r,
                          real w) {
    sw += w;
    sufw += p.vel[b] * w;
    if (TwoPhase) {
      spw += p.pressure[b] * w;
      srw += r * (g.rho_f[b] * w);
      susw += p.vel_s[b] * w;
    }
  }
  GRANSPH_INLINE void write(const ParticleView<D>& p, const GranularView<D>& g, const GranularModel<D>& m,
                            bool no_tension, index_t a, const Lanes& L) {
    sw = lane_sum(L, sw);
    sufw = lane_sum(L, sufw);
    if (TwoPhase) {
      spw = lane_sum(L, spw);
      srw = lane_sum(L, srw);
      susw = lane_sum(L, susw);
    }
    const Vec<D, real> uw = p.vel[a];
    if (sw > real(0)) {
      const real inv = real(1) / sw;
      p.vel_ghost[a] = uw * real(2) - sufw * inv;
      if (TwoPhase) {
        g.vel_s_ghost[a] = uw * real(2) - susw * inv;
        real pw = (spw + dot(m.gravity, srw)) * inv;
        if (no_tension && pw < m.eos.p_background) pw = m.eos.p_background;
        p.pressure[a] = pw;
        p.rho[a] = m.eos.density(pw);
      }
    } else {
      p.vel_ghost[a] = uw;
      if (TwoPhase) {
        g.vel_s_ghost[a] = uw;
        p.pressure[a] = m.eos.p_background;
        p.rho[a] = m.eos.rho0;
      }
    }
    if (TwoPhase && g.pair && L.lane == 0) {  // the wall's record (written by the state pass) gets the new rho and p
      g.pair[a].rho = p.rho[a];
      g.pair[a].p = p.pressure[a];
    }
  }
};

/// Pass B's sums over a wall's solid-bearing neighbours (phi_s > phi_tiny), and the wall solid pressure from them.
/// Two-phase: extrapolated with the buoyant weight, p_s,w = sum phi_b (p_s,b + (rho_s - rho_f,b) g . r_wb) W /
/// sum phi_b W. Dry granular: p_w = (sum p_s W + g . sum rho~ r_wb W) / sum W (no tension), and the wall's
/// rho~ = rho_s phi(p_w) from inverting p_s0^e, so that the symmetric pressure term sees a consistent wall.
template <int D, bool TwoPhase>
struct WallSolidPressureSums {
  real sw = 0, sp = 0;
  Vec<D, real> srw = Vec<D, real>::zero();
  /// `w0` = W(r_wb); called for neighbours with phi_s > phi_tiny only.
  GRANSPH_INLINE void add(const ParticleView<D>& p, const GranularView<D>& g, const GranularModel<D>& m, index_t b,
                          const Vec<D, real>& r, real phi, real w0) {
    if (TwoPhase) {
      const real w = phi * w0;
      sw += w;
      sp += w * (g.p_s[b] + (m.rho_s - g.rho_f[b]) * dot(m.gravity, r));
    } else {
      sw += w0;
      sp += w0 * g.p_s[b];
      srw += r * (p.rho[b] * w0);
    }
  }
  GRANSPH_INLINE void write(const ParticleView<D>& p, const GranularView<D>& g, const GranularModel<D>& m, index_t a,
                            const Lanes& L) {
    sw = lane_sum(L, sw);
    sp = lane_sum(L, sp);
    if (!TwoPhase) srw = lane_sum(L, srw);
    real ps = 0;
    if (sw > real(0)) ps = TwoPhase ? sp / sw : (sp + dot(m.gravity, srw)) / sw;
    if (ps < real(0)) ps = 0;
    g.p_s[a] = ps;
    if (!TwoPhase) {
      p.pressure[a] = ps;
      const real phi = ps > real(0) ? closures::invert_static_frictional_pressure(ps, m.frictional)
                                    : m.frictional.phi_lo;
      p.rho[a] = phi * m.rho_s;
    }
  }
};

/// One walk of a wall's non-wall neighbours, summing pass A's terms (kGhosts: WallGhostSums) and/or pass B's
/// (kSolidPressure: WallSolidPressureSums, over the solid-bearing neighbours), then writing what each gives. With both,
/// the same sums in the same order as the two passes apart, so the same bits. All the wall passes skip non-wall
/// particles; the solver runs them over its wall list with a team of lanes per wall, or over all particles
/// (for_walls in wall_list.hpp).
template <int D, bool TwoPhase, bool kGhosts, bool kSolidPressure>
struct GranularWallWalk {
  static_assert(kGhosts || kSolidPressure, "a wall pass sums pass A's terms, pass B's, or both");
  ParticleView<D> p;
  GranularView<D> g;
  CellGrid<D, real> grid;
  const index_t* cell_start;
  const index_t* cell_end;
  GranularModel<D> m;
  bool no_tension;           ///< pass A: the wall's fluid pressure floored at p_background
  NeighbourListView list{};  ///< Verlet lists (neighbour_list.hpp), or none: the loop walks the cells
  GRANSPH_HD void operator()(index_t a, const Lanes& L) const {
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    if (p.type[a] != kWall) return;
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    WallGhostSums<D, TwoPhase> ghost;
    WallSolidPressureSums<D, TwoPhase> solid;
    for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, L,
                          [&](index_t b, const Vec<D, real>& r, real r2) {
                            if (p.type[b] == kWall) return;
                            const real phi = kSolidPressure ? g.phi_s[b] : real(0);
                            const bool grains = kSolidPressure && phi > m.phi_tiny;
                            if (!kGhosts && !grains) return;  // pass B alone: W only where there are grains
                            const real w = W.W(sqrt(r2));
                            if constexpr (kGhosts) ghost.add(p, g, b, r, w);
                            if (grains) solid.add(p, g, m, b, r, phi, w);
                          });
    if constexpr (kGhosts) ghost.write(p, g, m, no_tension, a, L);
    if constexpr (kSolidPressure) solid.write(p, g, m, a, L);
  }
};

/// Pass A (before the strain pass): the ghost velocities and, two-phase, the wall's fluid pressure.
template <int D, bool TwoPhase>
struct GranularWallsA : GranularWallWalk<D, TwoPhase, true, false> {};

/// Pass B (after the strain pass, which gives the neighbours' p_s): the wall solid pressure.
template <int D, bool TwoPhase>
struct GranularWallsB : GranularWallWalk<D, TwoPhase, false, true> {};

/// Passes A and B in one walk, where the neighbours' p_s is known before pass A (time.lagged_strain: the closures
/// take the last rates pass's strain rates, so no strain pass comes between).
template <int D, bool TwoPhase>
struct GranularWalls : GranularWallWalk<D, TwoPhase, true, true> {};

}  // namespace gransph::kernels
