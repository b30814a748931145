/// @file two_phase_implicit_viscosity.cuh
/// @brief Backward-Euler viscosity of either phase (docs/model.md, Discretisation, item 7): after the explicit
/// step, the grain velocity solves
///     rho_s V_a u_a + dt sum_b k_ab (u_a - u_b) = rho_s V_a u*_a,   k_ab = -V_a V_b eta2_ab F_ab >= 0,
/// the implicit form of the explicit solid viscous term of GranularRates (same eta2, same walls); the fluid velocity
/// likewise with m_a on the diagonal and eta2 = eta_f,a + eta_f,b (the fluid term of GranularRates). k is symmetric,
/// so the matrix is symmetric positive definite and is solved by Jacobi-preconditioned conjugate gradients.
/// Unknowns are the grain-bearing mixture particles; walls (no-slip ghosts) and grain-free neighbours (u_s = u_f)
/// enter with their current velocities, as known values on the right-hand side.
#pragma once

#include "two_phase_closures.cuh"
#include "gransph/core/maxima.hpp"

namespace gransph::kernels {

/// Whether particle a's velocity is an unknown of the implicit solve: every mixture particle for the fluid
/// (Fluid = true), the grain-bearing ones for the solid.
template <bool Fluid, int D>
GRANSPH_INLINE bool implicit_unknown(const ParticleView<D>& p, const GranularView<D>& g, const GranularModel<D>& m,
                                     index_t a) {
  return p.type[a] == static_cast<std::uint8_t>(ParticleType::fluid) && (Fluid || g.phi_s[a] > m.phi_tiny);
}

/// The pair coefficient -k_ab / (dt V_a V_b F_ab) of the explicit term. Solid: the harmonic mean
/// 4 eta_a eta_b / (eta_a + eta_b) (a wall takes the particle's own eta_s). Fluid: (eta_f,a + eta_f,b) / (rho~_a
/// rho~_b) * rho~_a rho~_b, i.e. eta_f,a + eta_f,b, with a wall's eta_f = rho~_w nu_f (GranularRates).
template <bool Fluid, int D>
GRANSPH_INLINE real implicit_pair_eta(const ParticleView<D>& p, const GranularView<D>& g, const GranularModel<D>& m,
                                      index_t a, index_t b, bool wall_b) {
  if constexpr (Fluid) {
    return g.eta_f[a] + (wall_b ? p.rho[b] * m.nu_f : g.eta_f[b]);
  } else {
    return solid_pair_eta(g.eta_s[a], wall_b ? g.eta_s[a] : g.eta_s[b]);
  }
}

/// dt k_ab = -dt V_a V_b eta2_ab F_ab of the pair (a, b) at squared distance r2 (>= 0; 0 without viscosity).
template <bool Fluid, int D>
GRANSPH_INLINE real implicit_pair_coefficient(const ParticleView<D>& p, const GranularView<D>& g,
                                              const GranularModel<D>& m, const SmoothingKernel<D, real>& W, index_t a,
                                              index_t b, bool wall_b, real r2, real dt) {
  const real eta2 = implicit_pair_eta<Fluid>(p, g, m, a, b, wall_b);
  if (!(eta2 > real(0))) return real(0);
  return -(p.mass[a] / p.rho[a]) * (p.mass[b] / p.rho[b]) * eta2 * W.F(sqrt(r2)) * dt;
}

/// The velocity being solved for (fluid: p.vel; solid: p.vel_s), its wall ghost, and the diagonal weight (fluid: the
/// particle's fluid mass m_a; solid: rho_s V_a).
template <bool Fluid, int D>
GRANSPH_INLINE Vec<D, real>* implicit_velocity(const ParticleView<D>& p) {
  return Fluid ? p.vel : p.vel_s;
}
template <bool Fluid, int D>
GRANSPH_INLINE Vec<D, real> implicit_ghost(const ParticleView<D>& p, const GranularView<D>& g, index_t b) {
  return Fluid ? p.vel_ghost[b] : g.vel_s_ghost[b];
}
template <bool Fluid, int D>
GRANSPH_INLINE real implicit_weight(const ParticleView<D>& p, const GranularModel<D>& m, index_t a) {
  return Fluid ? p.mass[a] : m.rho_s * p.mass[a] / p.rho[a];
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

/// Assembles the diagonal and the right-hand side from the explicit-step velocity u* (p.vel or p.vel_s).
template <bool Fluid, int D>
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
    if (!implicit_unknown<Fluid>(p, g, m, a)) {
      w.diag[a] = real(1);
      w.rhs[a] = Vec<D, real>::zero();
      return;
    }
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    const Vec<D, real>* u = implicit_velocity<Fluid>(p);
    real diag = implicit_weight<Fluid>(p, m, a);
    Vec<D, real> rhs = u[a] * diag;
    for_each_neighbour(grid, cell_start, cell_end, p.pos, p.pos[a], s * s,
                       [&](index_t b, const Vec<D, real>&, real r2) {
                         if (b == a) return;
                         const bool wall_b = p.type[b] == kWall;
                         const real k = implicit_pair_coefficient<Fluid>(p, g, m, W, a, b, wall_b, r2, dt);
                         if (!(k > real(0))) return;
                         diag += k;
                         if (wall_b) rhs += implicit_ghost<Fluid>(p, g, b) * k;
                         else if (!implicit_unknown<Fluid>(p, g, m, b)) rhs += u[b] * k;
                       });
    w.diag[a] = diag;
    w.rhs[a] = rhs;
  }
};

/// out = A x over the unknowns (0 elsewhere): diag_a x_a - dt sum_{b unknown} k_ab x_b.
template <bool Fluid, int D>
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
    if (!implicit_unknown<Fluid>(p, g, m, a)) {
      out[a] = Vec<D, real>::zero();
      return;
    }
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    Vec<D, real> off = Vec<D, real>::zero();
    for_each_neighbour(grid, cell_start, cell_end, p.pos, p.pos[a], s * s,
                       [&](index_t b, const Vec<D, real>&, real r2) {
                         if (b == a || p.type[b] == kWall || !implicit_unknown<Fluid>(p, g, m, b)) return;
                         off += x[b] * implicit_pair_coefficient<Fluid>(p, g, m, W, a, b, false, r2, dt);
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
