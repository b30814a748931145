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

#include "integrate.cuh"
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
  /// The off-diagonal couplings dt k_ab to unknown neighbours, stored by the setup pass in an ELL table (slot s of
  /// particle a at s * n + a: neighbouring threads read neighbouring addresses), so that the operator pass of
  /// every iteration is a loop of independent loads instead of a neighbour search. Up to `capacity` per particle;
  /// a particle with more (count > capacity) falls back to the search. capacity 0: no table.
  index_t* ell_nbr;
  real* ell_coef;
  index_t* ell_count;
  index_t capacity;
  index_t n;
};

/// The drag solved in the solid solve (GranularModel::implicit_drag_coupling): eliminating u_f' from the fluid's
/// implicit drag, rt u_f' = rt u_f* - dt beta (u_f' - u_s'), turns the grains' drag dt V beta / phi (u_f' - u_s') into
/// kappa (u_f* - u_s') with kappa = dt V beta rt / (phi (rt + dt beta)) in the solve's units (weight rho_s V): kappa
/// on the diagonal and kappa u_f* on the right-hand side (still symmetric positive definite). rt = rho~, V = m/rho~,
/// so V rt = m: kappa = dt beta m / (phi (rt + dt beta)).
template <int D>
GRANSPH_INLINE real drag_solve_coefficient(const ParticleView<D>& p, const GranularView<D>& g, real beta, real dt,
                                           index_t a) {
  const real dtb = dt * beta;
  return dtb * p.mass[a] / (g.phi_s[a] * (p.rho[a] + dtb));
}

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
  NeighbourListView list{};  ///< Verlet lists (neighbour_list.hpp), or none: the loop walks the cells
  const real* drag_beta = nullptr;  ///< solid solve with the drag in it (drag_solve_coefficient), or null
  GRANSPH_HD void operator()(index_t a) const {
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    if (!implicit_unknown<Fluid>(p, g, m, a)) {
      w.diag[a] = real(1);
      w.rhs[a] = Vec<D, real>::zero();
      if (w.capacity > 0) w.ell_count[a] = 0;
      return;
    }
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    const Vec<D, real>* u = implicit_velocity<Fluid>(p);
    real diag = implicit_weight<Fluid>(p, m, a);
    Vec<D, real> rhs = u[a] * diag;
    index_t stored = 0;
    for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, Lanes{},
                       [&](index_t b, const Vec<D, real>&, real r2) {
                         if (b == a) return;
                         const bool wall_b = p.type[b] == kWall;
                         const real k = implicit_pair_coefficient<Fluid>(p, g, m, W, a, b, wall_b, r2, dt);
                         if (!(k > real(0))) return;
                         diag += k;
                         if (wall_b) {
                           rhs += implicit_ghost<Fluid>(p, g, b) * k;
                         } else if (!implicit_unknown<Fluid>(p, g, m, b)) {
                           rhs += u[b] * k;
                         } else {  // an off-diagonal entry, in the order the operator's search would meet it
                           if (stored < w.capacity) {
                             // 64-bit: n * capacity may pass 2^32
                             const std::size_t slot = std::size_t(stored) * w.n + a;
                             w.ell_nbr[slot] = b;
                             w.ell_coef[slot] = k;
                           }
                           ++stored;
                         }
                       });
    if (!Fluid && drag_beta) {
      const real kappa = drag_solve_coefficient(p, g, drag_beta[a], dt, a);
      diag += kappa;
      rhs += p.vel[a] * kappa;
    }
    w.diag[a] = diag;
    w.rhs[a] = rhs;
    if (w.capacity > 0) w.ell_count[a] = stored;
  }
};

/// After the solid solve with the drag in it: u_f' = (rt u_f* + dt beta u_s') / (rt + dt beta), the fluid's side of
/// the implicit drag (so the mixture momentum exchanged by the drag balances, to the solve's tolerance), and the
/// position's trapezoid, which the corrector took with u_f*, moved to u_f': x += dt/2 (u_f' - u_f*).
template <int D>
struct ImplicitDragFinish {
  ParticleView<D> p;
  GranularView<D> g;
  GranularModel<D> m;
  CellGrid<D, real> grid;
  const real* drag_beta;
  real dt;
  GRANSPH_HD void operator()(index_t a) const {
    if (!implicit_unknown<false>(p, g, m, a)) return;
    const real rt = p.rho[a];
    const real dtb = dt * drag_beta[a];
    const Vec<D, real> uf_star = p.vel[a];
    const Vec<D, real> uf = (uf_star * rt + p.vel_s[a] * dtb) * (real(1) / (rt + dtb));
    p.vel[a] = uf;
    p.pos[a] = grid.wrap(compensated_add(p.pos[a], (uf - uf_star) * (real(0.5) * dt), p.pos_carry[a]));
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
  NeighbourListView list{};  ///< Verlet lists (neighbour_list.hpp), or none: the loop walks the cells
  GRANSPH_HD void operator()(index_t a) const {
    if (!implicit_unknown<Fluid>(p, g, m, a)) {
      out[a] = Vec<D, real>::zero();
      return;
    }
    Vec<D, real> off = Vec<D, real>::zero();
    if (w.capacity > 0 && w.ell_count[a] <= w.capacity) {  // the stored couplings: same terms, same order
      const index_t c = w.ell_count[a];
      for (index_t k = 0; k < c; ++k) {
        const std::size_t slot = std::size_t(k) * w.n + a;
        off += x[w.ell_nbr[slot]] * w.ell_coef[slot];
      }
      out[a] = x[a] * w.diag[a] - off;
      return;
    }
    constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleType::wall);
    const SmoothingKernel<D, real> W(m.kernel, m.h);
    const real s = W.support();
    for_each_neighbour_of(grid, cell_start, cell_end, list, p.pos, a, s * s, Lanes{},
                       [&](index_t b, const Vec<D, real>&, real r2) {
                         if (b == a || p.type[b] == kWall || !implicit_unknown<Fluid>(p, g, m, b)) return;
                         const real k = implicit_pair_coefficient<Fluid>(p, g, m, W, a, b, false, r2, dt);
                         if (!(k > real(0))) return;  // as the diagonal and the stored table: the same terms
                         off += x[b] * k;
                       });
    out[a] = x[a] * w.diag[a] - off;
  }
};

/// The conjugate-gradient scalars, kept in device memory so that an iteration needs no host round trip
/// (docs/performance.md, "Implicit viscosity on the GPU"). Iteration k (0-based) turns x_k into x_{k+1}:
/// sums[k] = {r_k.z_k, r_k.r_k, (k = 0: b.b)}, pap[k] = dir_k . A dir_k, active[k] = whether iteration k runs
/// (written by the kernel before it). Once a solve has stopped (converged, broken down, or at the iteration
/// limit), the later iterations' kernels do nothing, so the host may queue several iterations between reads of
/// `active` and still gets exactly the iterates of a loop that tested after every iteration.
struct ImplicitViscosityOutcome {
  double rr;       ///< r.r at exit
  double bb;       ///< b.b
  int iterations;  ///< iterations done
  int pad;
};
struct ImplicitViscosityControl {
  Sums<3>* sums;  ///< max_iterations + 1 entries
  double* pap;    ///< max_iterations entries
  int* active;    ///< max_iterations + 1 entries
  ImplicitViscosityOutcome* outcome;
  double tolerance;  ///< relative residual at which to stop
  int max_iterations;
  /// Whether iteration k + 1 runs, given the scalars up to iteration k (k = -1: before the first).
  GRANSPH_HD bool continues_after(int k) const {
    const bool ran = k < 0 || (active[k] != 0 && pap[k] > 0);
    const int next = k + 1;
    return ran && next < max_iterations && sqrt(sums[next].v[1]) > tolerance * sqrt(sums[0].v[2]);
  }
  /// Records how the solve ended when iteration k + 1 does not run (k = -1: it stopped before the first).
  GRANSPH_HD void record_end(int k) const {
    const bool ran = k < 0 || pap[k] > 0;  // a breakdown (dir . A dir <= 0) leaves x_k and r_k
    outcome->iterations = ran ? k + 1 : k;
    outcome->rr = sums[ran ? k + 1 : k].v[1];
    outcome->bb = sums[0].v[2];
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

/// One thread, after the start: whether the first iteration runs.
struct ImplicitViscosityBegin {
  ImplicitViscosityControl c;
  GRANSPH_HD void operator()(index_t) const {
    const bool go = c.continues_after(-1);
    c.active[0] = go ? 1 : 0;
    if (!go) c.record_end(-1);
  }
};

/// adir = A dir over the unknowns (ImplicitViscosityApply) and dir . A dir of particle a, in one pass; nothing
/// when iteration k does not run.
template <bool Fluid, int D>
struct ImplicitViscosityApplyCurvature {
  ImplicitViscosityApply<Fluid, D> apply;  ///< with x = dir, out = adir
  ImplicitViscosityControl c;
  int k;
  GRANSPH_HD double operator()(index_t a) const {
    if (!c.active[k]) return 0;
    apply(a);
    return double(dot(apply.x[a], apply.out[a]));
  }
};

/// x += alpha dir, r -= alpha A dir with alpha = r_k.z_k / pap_k; returns {r.z, r.r} with z = r / diag. Nothing
/// (zero sums) when iteration k does not run or has broken down.
template <int D>
struct ImplicitViscosityUpdate {
  ImplicitViscosityView<D> w;
  Vec<D, real>* x;
  ImplicitViscosityControl c;
  int k;
  GRANSPH_HD Sums<3> operator()(index_t a) const {
    Sums<3> s = Sums<3>::zero();
    if (!c.active[k] || !(c.pap[k] > 0)) return s;
    const real alpha = real(c.sums[k].v[0] / c.pap[k]);
    x[a] = x[a] + w.dir[a] * alpha;
    const Vec<D, real> r = w.res[a] - w.adir[a] * alpha;
    w.res[a] = r;
    s.v[0] = double(dot(r, r)) / double(w.diag[a]);
    s.v[1] = double(dot(r, r));
    return s;
  }
};

/// dir = r / diag + beta dir with beta = r_{k+1}.z_{k+1} / r_k.z_k, when iteration k + 1 runs; particle 0 also
/// writes active[k + 1] and, when the solve ends here, the outcome (only iteration k's slots are read
/// otherwise, so there is no race).
template <int D>
struct ImplicitViscosityDirection {
  ImplicitViscosityView<D> w;
  ImplicitViscosityControl c;
  int k;
  GRANSPH_HD void operator()(index_t a) const {
    if (!c.active[k]) {
      if (a == 0) c.active[k + 1] = 0;  // a stopped solve stays stopped (the slot may hold an earlier solve's flag)
      return;
    }
    const bool go = c.continues_after(k);
    if (a == 0) {
      c.active[k + 1] = go ? 1 : 0;
      if (!go) c.record_end(k);
    }
    if (!go) return;
    const real beta = real(c.sums[k + 1].v[0] / c.sums[k].v[0]);
    w.dir[a] = w.res[a] * (real(1) / w.diag[a]) + w.dir[a] * beta;
  }
};

}  // namespace gransph::kernels
