/// @file fluid_pressure.cuh
/// @brief Pressure from the equation of state, and the wall-particle extrapolation of Adami et al. (2012).
#pragma once

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/solver/fluid_model.hpp"
#include "gransph/solver/particles.hpp"

namespace gransph::kernels {

/// p_a from the Tait EOS for fluid particles (and for dynamic boundary particles).
template <int D>
struct EosPressure {
  ParticleView<D> p;
  TaitEos eos;
  bool walls_too;
  GRANSPH_HD void operator()(index_t a) const {
    if (p.type[a] == static_cast<std::uint8_t>(ParticleType::wall) && !walls_too) return;
    p.pressure[a] = eos.pressure(p.rho[a]);
  }
};

/// Adami et al. (2012) wall state: p_w = (sum_f p_f W + (g - a_w) . sum_f rho_f r_wf W) / sum_f W, the wall density
/// from the inverse EOS, and the no-slip ghost velocity 2 u_w - (sum_f u_f W / sum_f W). Fixed walls: a_w = 0.
/// With no_tension, p_w >= p_background: above a free surface the hydrostatic term makes p_w negative, and the
/// pressure term then pulls the surface particles up the wall (a "sticking" artefact that keeps a free-surface corner
/// moving for ever); a wall can push, not pull.
template <int D>
struct AdamiWallState {
  ParticleView<D> p;
  CellGrid<D, real> grid;
  const index_t* cell_start;
  const index_t* cell_end;
  SmoothingKernel<D, real> kernel;
  TaitEos eos;
  Vec<D, real> gravity;
  bool no_tension;
  GRANSPH_HD void operator()(index_t a, const Lanes& L) const {
    if (p.type[a] != static_cast<std::uint8_t>(ParticleType::wall)) return;
    const Vec<D, real> xa = p.pos[a];
    real sw = 0, spw = 0;
    Vec<D, real> srw = Vec<D, real>::zero(), svw = Vec<D, real>::zero();
    const real s = kernel.support();
    for_each_neighbour(grid, cell_start, cell_end, p.pos, xa, s * s, L, [&](index_t b, const Vec<D, real>& r, real r2) {
      if (p.type[b] == static_cast<std::uint8_t>(ParticleType::wall)) return;
      const real w = kernel.W(sqrt(r2));
      sw += w;
      spw += p.pressure[b] * w;
      srw += r * (p.rho[b] * w);
      svw += p.vel[b] * w;
    });
    sw = lane_sum(L, sw);
    spw = lane_sum(L, spw);
    srw = lane_sum(L, srw);
    svw = lane_sum(L, svw);
    const Vec<D, real> uw = p.vel[a];
    if (sw > real(0)) {
      real pw = (spw + dot(gravity, srw)) / sw;
      if (no_tension && pw < eos.p_background) pw = eos.p_background;
      p.pressure[a] = pw;
      p.rho[a] = eos.density(pw);
      p.vel_ghost[a] = uw * real(2) - svw * (real(1) / sw);
    } else {
      p.pressure[a] = eos.p_background;
      p.rho[a] = eos.rho0;
      p.vel_ghost[a] = uw;
    }
  }
};

}  // namespace gransph::kernels
