/// @file fluid_pressure.cuh
/// @brief Pressure from the equation of state, and the wall-particle extrapolation of Adami et al. (2012).
#pragma once

#include "gransph/neighbours/cell_grid.hpp"
#include "gransph/solver/fluid_model.hpp"
#include "gransph/solver/particles.hpp"
#include "pair_state.cuh"

namespace gransph::kernels {

/// p_a from the Tait EOS for fluid particles (and for dynamic boundary particles).
/// With pair records, also writes every particle's record, walls included (FluidRates reads a wall neighbour's mass,
/// density, pressure and velocity from it); AdamiWallState then rewrites an Adami wall's density and pressure.
/// Particle a's pressure from the EOS at density rho, and (with records) its record at x, signed mass (negative for
/// walls), rho and velocity u: the one form of this work, shared by EosPressure and the leapfrog's update
/// (VerletStep::pair), so that both give the same bits.
template <int D>
GRANSPH_INLINE void set_eos_state(const ParticleView<D>& p, FluidPairState<D>* pair, const TaitEos& eos, index_t a,
                                  const Vec<D, real>& x, real mass, real rho, const Vec<D, real>& u) {
  const real pa = eos.pressure(rho);
  p.pressure[a] = pa;
  if (pair) pair[a] = FluidPairState<D>::make(x, mass, rho, pa, u);
}

template <int D>
struct EosPressure {
  ParticleView<D> p;
  TaitEos eos;
  bool walls_too;
  FluidPairState<D>* pair = nullptr;
  GRANSPH_HD void operator()(index_t a) const {
    const bool wall = p.type[a] == static_cast<std::uint8_t>(ParticleType::wall);
    const real mass = wall ? -p.mass[a] : p.mass[a];
    if (!wall || walls_too) {
      set_eos_state(p, pair, eos, a, p.pos[a], mass, p.rho[a], p.vel[a]);
    } else if (pair) {  // an Adami wall: its pressure is AdamiWallState's
      pair[a] = FluidPairState<D>::make(p.pos[a], mass, p.rho[a], p.pressure[a], p.vel[a]);
    }
  }
};

/// Neighbour b's record: from the packed records, or field by field (the same values; a caller that does not read
/// the position lets the compiler drop its load).
template <int D>
GRANSPH_INLINE FluidPairState<D> fluid_pair_state_of(const ParticleView<D>& p, const FluidPairState<D>* pair,
                                                     index_t b) {
  if (pair) return pair[b];
  return FluidPairState<D>::make(p.pos[b],
                                 p.type[b] == static_cast<std::uint8_t>(ParticleType::wall) ? -p.mass[b] : p.mass[b],
                                 p.rho[b], p.pressure[b], p.vel[b]);
}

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
  FluidPairState<D>* pair = nullptr;  ///< records (EosPressure); this wall's density and pressure are rewritten
  NeighbourListView list{};  ///< Verlet lists (neighbour_list.hpp), or none: the loop walks the cells
  /// The walls' rows hold fluid neighbours only (Numerics::wall_rows_fluid_only): with the records, the loop reads
  /// each candidate's record whole (position included) and needs no type test.
  bool rows_fluid_only = false;
  GRANSPH_HD void operator()(index_t a, const Lanes& L) const {
    if (p.type[a] != static_cast<std::uint8_t>(ParticleType::wall)) return;
    const Vec<D, real> xa = p.pos[a];
    const real ma = p.mass[a];  // a wall's |m| (its record holds -m), loaded before the loop
    real sw = 0, spw = 0;
    Vec<D, real> srw = Vec<D, real>::zero(), svw = Vec<D, real>::zero();
    const real s = kernel.support();
    auto add = [&](const FluidPairState<D>& nb, const Vec<D, real>& r, real r2) {
      const real w = kernel.W(sqrt(r2));
      sw += w;
      spw += nb.p * w;
      srw += r * (nb.rho * w);
      svw += nb.v * w;
    };
    if (rows_fluid_only && list.index && pair) {
      // Only fluid records are read, and this pass rewrites walls' records only: no race (same sums, same order).
      for_each_listed_record(grid, list, pair, xa, a, s * s, L,
                             [&](index_t, const FluidPairState<D>& nb, const Vec<D, real>& r, real r2) {
                               add(nb, r, r2);
                             });
    } else {
      for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, L, [&](index_t b, const Vec<D, real>& r, real r2) {
        // The type first: other walls' records are being rewritten by this pass (their rho and p), so a wall
        // neighbour's record must not be read at all.
        if (p.type[b] == static_cast<std::uint8_t>(ParticleType::wall)) return;
        add(fluid_pair_state_of(p, pair, b), r, r2);
      });
    }
    sw = lane_sum(L, sw);
    spw = lane_sum(L, spw);
    srw = lane_sum(L, srw);
    svw = lane_sum(L, svw);
    const Vec<D, real> uw = p.vel[a];
    real pw = eos.p_background, rhow = eos.rho0;
    Vec<D, real> ghost = uw;
    if (sw > real(0)) {
      pw = (spw + dot(gravity, srw)) / sw;
      if (no_tension && pw < eos.p_background) pw = eos.p_background;
      rhow = eos.density(pw);
      ghost = uw * real(2) - svw * (real(1) / sw);
    }
    p.pressure[a] = pw;
    p.rho[a] = rhow;
    p.vel_ghost[a] = ghost;
    // From registers: reading p.rho[a] and the record's mass back after the stores would add a dependent load at the
    // end of this latency-bound pass (it ran 12-38 % slower with the read-backs, session 13).
    if (pair && L.lane == 0) pair[a].set_state(rhow, pw, ma);
  }
};

}  // namespace gransph::kernels
