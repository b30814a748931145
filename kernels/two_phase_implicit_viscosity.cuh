/// @file two_phase_implicit_viscosity.cuh
/// @brief Backward-Euler solid viscosity (docs/numerics.md, "Implicit solid viscosity"): after the explicit step,
/// the grain velocity solves
///     rho_s V_a u_a + dt sum_b k_ab (u_a - u_b) = rho_s V_a u*_a,   k_ab = -V_a V_b eta2_ab F_ab >= 0,
/// the implicit form of the explicit solid viscous term of GranularRates (same eta2, same walls). k is symmetric,
/// so the matrix is symmetric positive definite and is solved by Jacobi-preconditioned conjugate gradients.
/// Unknowns are the grain-bearing mixture particles; walls (no-slip ghosts) and grain-free neighbours (u_s = u_f)
/// enter with their current velocities, as known values on the right-hand side.
#pragma once

#include "two_phase_closures.cuh"
#include "gransph/core/maxima.hpp"

namespace gransph::kernels {

/// Whether particle a's grain velocity is an unknown of the implicit solve.
template <int D>
GRANSPH_INLINE bool implicit_unknown(const ParticleView<D>& p, const GranularView<D>& g, const GranularModel<D>& m,
                                     index_t a) {
  return p.type[a] == static_cast<std::uint8_t>(ParticleType::fluid) && g.phi_s[a] > m.phi_tiny;
}

/// The pair coefficient eta2 of the explicit term (harmonic mean; a wall takes the particle's own eta_s).
template <int D>
GRANSPH_INLINE real implicit_pair_eta(const GranularView<D>& g, real eta_a, index_t b, bool wall_b) {
  const real eta_b = wall_b ? eta_a : g.eta_s[b];
  const real s = eta_a + eta_b;
  return s > real(0) ? real(4) * eta_a * eta_b / s : real(0);
}

/// Work vectors of the solve (all indexed like the particles).
template <int D>
struct ImplicitViscosityView {
  Vec<D, real>* rhs;   ///< right-hand side b
  real* diag;          ///< diagonal of the matrix (the Jacobi preconditioner)
  Vec<D, real>* res;   ///< residual r = b - A x
  Vec<D, real>* dir;   ///< search direction
  Vec<D, real>* adir;  ///< A dir
};

/// Assembles the diagonal and the right-hand side from the explicit-step velocity u* (= p.vel_s).
template <int D>
struct ImplicitViscositySetup {
  ParticleView<D> p;
  GranularView<D> g;
  ImplicitViscosityView<D> w;
  CellGrid<D, real> grid;
  const index_t* cell_start;
  const index_t* cell_end;
  GranularModel<D> m;
  real dt;
  GRANSPH_HD void operator()(index_t a) const {
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    if (!implicit_unknown(p, g, m, a)) {
      w.diag[a] = real(1);
      w.rhs[a] = Vec<D, real>::zero();
      return;
    }
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    const real Va = p.mass[a] / p.rho[a];
    const real eta_a = g.eta_s[a];
    real diag = m.rho_s * Va;
    Vec<D, real> rhs = p.vel_s[a] * diag;
    for_each_neighbour(grid, cell_start, cell_end, p.pos, p.pos[a], s * s,
                       [&](index_t b, const Vec<D, real>&, real r2) {
                         if (b == a) return;
                         const bool wall_b = p.type[b] == kWall;
                         const real eta2 = implicit_pair_eta(g, eta_a, b, wall_b);
                         if (!(eta2 > real(0))) return;
                         const real k = -Va * (p.mass[b] / p.rho[b]) * eta2 * W.F(sqrt(r2)) * dt;
                         diag += k;
                         if (wall_b) rhs += g.vel_s_ghost[b] * k;
                         else if (!implicit_unknown(p, g, m, b)) rhs += p.vel_s[b] * k;
                       });
    w.diag[a] = diag;
    w.rhs[a] = rhs;
  }
};

/// out = A x over the unknowns (0 elsewhere): diag_a x_a - dt sum_{b unknown} k_ab x_b.
template <int D>
struct ImplicitViscosityApply {
  ParticleView<D> p;
  GranularView<D> g;
  ImplicitViscosityView<D> w;
  CellGrid<D, real> grid;
  const index_t* cell_start;
  const index_t* cell_end;
  GranularModel<D> m;
  real dt;
  const Vec<D, real>* x;
  Vec<D, real>* out;
  GRANSPH_HD void operator()(index_t a) const {
    if (!implicit_unknown(p, g, m, a)) {
      out[a] = Vec<D, real>::zero();
      return;
    }
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    const real Va = p.mass[a] / p.rho[a];
    const real eta_a = g.eta_s[a];
    Vec<D, real> off = Vec<D, real>::zero();
    for_each_neighbour(grid, cell_start, cell_end, p.pos, p.pos[a], s * s,
                       [&](index_t b, const Vec<D, real>&, real r2) {
                         if (b == a || p.type[b] == kWall || !implicit_unknown(p, g, m, b)) return;
                         const real eta2 = implicit_pair_eta(g, eta_a, b, false);
                         if (!(eta2 > real(0))) return;
                         off += x[b] * (-Va * (p.mass[b] / p.rho[b]) * eta2 * W.F(sqrt(r2)) * dt);
                       });
    out[a] = x[a] * w.diag[a] - off;
  }
};

/// r = b - A x (A x already in w.adir), dir = r / diag; returns {r.z, r.r, b.b} of particle a.
template <int D>
struct ImplicitViscosityStart {
  ImplicitViscosityView<D> w;
  GRANSPH_HD Sums<3> operator()(index_t a) const {
    const Vec<D, real> r = w.rhs[a] - w.adir[a];
    w.res[a] = r;
    const Vec<D, real> z = r * (real(1) / w.diag[a]);
    w.dir[a] = z;
    Sums<3> s;
    s.v[0] = double(dot(r, z));
    s.v[1] = double(dot(r, r));
    s.v[2] = double(dot(w.rhs[a], w.rhs[a]));
    return s;
  }
};

/// dir . A dir of particle a.
template <int D>
struct ImplicitViscosityCurvature {
  ImplicitViscosityView<D> w;
  GRANSPH_HD double operator()(index_t a) const { return double(dot(w.dir[a], w.adir[a])); }
};

/// x += alpha dir, r -= alpha A dir; returns {r.z, r.r} with z = r / diag.
template <int D>
struct ImplicitViscosityUpdate {
  ImplicitViscosityView<D> w;
  Vec<D, real>* x;
  real alpha;
  GRANSPH_HD Sums<3> operator()(index_t a) const {
    x[a] = x[a] + w.dir[a] * alpha;
    const Vec<D, real> r = w.res[a] - w.adir[a] * alpha;
    w.res[a] = r;
    Sums<3> s;
    s.v[0] = double(dot(r, r)) / double(w.diag[a]);
    s.v[1] = double(dot(r, r));
    s.v[2] = 0;
    return s;
  }
};

/// dir = r / diag + beta dir.
template <int D>
struct ImplicitViscosityDirection {
  ImplicitViscosityView<D> w;
  real beta;
  GRANSPH_HD void operator()(index_t a) const { w.dir[a] = w.res[a] * (real(1) / w.diag[a]) + w.dir[a] * beta; }
};

}  // namespace gransph::kernels
