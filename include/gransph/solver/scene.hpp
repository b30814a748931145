/// @file scene.hpp
/// @brief A built scene: the initial particles, the domain and the fluid model.
#pragma once

#include "gransph/solver/fluid_model.hpp"
#include "gransph/solver/fluid_solver.hpp"
#include "gransph/solver/particles.hpp"
#include "gransph/sph/lattice.hpp"

namespace gransph {

template <int D>
struct Scene {
  HostParticles<D> particles;
  Domain<D> domain;
  FluidModel<D> model;
};

/// Adds wall particles filling [lo, hi] on a lattice of spacing dp, skipping points inside [keep_lo, keep_hi]
/// (the fluid region), so that thick walls surround a box.
template <int D>
void add_wall_shell(HostParticles<D>& p, const Vec<D, double>& lo, const Vec<D, double>& hi,
                    const Vec<D, double>& keep_lo, const Vec<D, double>& keep_hi, double dp, double rho0) {
  const double vol = std::pow(dp, D);
  for_each_lattice_point<D>(lo, hi, dp, [&](const Vec<D, double>& x) {
    bool inside = true;
    for (int a = 0; a < D; ++a) inside = inside && x[a] > keep_lo[a] && x[a] < keep_hi[a];
    if (!inside) p.add(to_real(x), Vec<D, real>::zero(), real(rho0), real(rho0 * vol), ParticleType::wall);
  });
}

/// The fluid model of a free-surface water scene (tanks and dam breaks): Tait EOS, laminar + artificial viscosity,
/// delta-SPH (0.1) with the hydrostatic part removed, gravity along -axis `up` (the last axis by default), no body
/// force. One place for what the hydrostatic tank and both dam breaks share.
template <int D>
FluidModel<D> free_surface_fluid_model(const TaitEos& eos, double nu, double alpha_av, double g, WallModel wall_model,
                                       KernelType kernel, double h, int up = D - 1) {
  FluidModel<D> M{};
  M.eos = eos;
  M.nu = real(nu);
  M.alpha_av = real(alpha_av);
  M.delta = real(0.1);
  M.delta_hydrostatic = true;
  M.gravity = Vec<D, real>::zero();
  M.gravity[up] = real(-g);
  M.body_force = Vec<D, real>::zero();
  M.wall_model = wall_model;
  M.kernel = kernel;
  M.h = real(h);
  return M;
}

}  // namespace gransph
