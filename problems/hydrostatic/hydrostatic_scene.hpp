/// @file hydrostatic_scene.hpp
/// @brief Still water in a tank (2D or 3D), initialised with the hydrostatic density, against p = rho0 g (H - z).
#pragma once

#include <cmath>

#include "gransph/solver/scene.hpp"

namespace gransph::problems {

struct HydrostaticConfig {
  double depth = 0.5;        ///< water depth H [m]
  double width = 0.5;        ///< tank width (x, and y in 3D) [m]
  double rho0 = 1000;        ///< [kg/m^3]
  double g = 9.81;           ///< [m/s^2]
  double nu = 1e-6;          ///< [m^2/s]
  double alpha_av = 0.1;     ///< artificial viscosity (damps the acoustic start-up transient)
  double sound_factor = 14.142;  ///< c0 = sound_factor sqrt(g H); 14.142: c0 = 10 sqrt(2 g H), ten times the free-fall speed
  int particles_deep = 40;   ///< fluid particles over the depth
  double h_factor = 1.5;
  int wall_layers = 3;
  KernelType kernel = KernelType::wendland_c2;
  WallModel wall_model = WallModel::adami;
  double gamma = 7;
  double dp() const { return depth / particles_deep; }
  double c0() const { return sound_factor * std::sqrt(g * depth); }
};

/// Builds the tank: fluid in [0, W]^(D-1) x [0, H], walls below and beside it; open top (free surface).
template <int D>
Scene<D> build_hydrostatic(const HydrostaticConfig& c) {
  Scene<D> s;
  const double dp = c.dp();
  const double wl = c.wall_layers * dp;
  const auto eos = TaitEos::make(real(c.rho0), real(c.c0()), real(c.gamma));
  const double vol = std::pow(dp, D);
  const int up = D - 1;  // vertical axis
  Vec<D, double> lo, hi;
  for (int a = 0; a < D; ++a) {
    lo[a] = 0;
    hi[a] = (a == up) ? c.depth : c.width;
  }
  for_each_lattice_point<D>(lo, hi, dp, [&](const Vec<D, double>& x) {
    const double p = c.rho0 * c.g * (c.depth - x[up]);
    const real rho = eos.density(real(p));
    // Mass rho_H dp^D: the lattice volume dp^D and the hydrostatic density agree, so the initial state is already
    // in equilibrium (with mass rho0 dp^D the column would first have to compress by ~rho0 g H / c0^2).
    s.particles.add(to_real(x), Vec<D, real>::zero(), rho, rho * real(vol), ParticleType::fluid);
  });
  Vec<D, double> wlo, whi, klo, khi;
  for (int a = 0; a < D; ++a) {
    wlo[a] = -wl;
    whi[a] = (a == up) ? c.depth * 1.5 : c.width + wl;
    klo[a] = 0;
    khi[a] = (a == up) ? c.depth * 2 : c.width;
  }
  add_wall_shell<D>(s.particles, wlo, whi, klo, khi, dp, c.rho0);
  for (int a = 0; a < D; ++a) {
    s.domain.lo[a] = real(wlo[a]);
    s.domain.hi[a] = real((a == up) ? c.depth * 2 : whi[a]);
  }
  s.domain.periodic = 0;
  s.model = free_surface_fluid_model<D>(eos, c.nu, c.alpha_av, c.g, c.wall_model, c.kernel, c.h_factor * dp, up);
  return s;
}

/// Relative L2 error of the fluid pressure against rho0 g (H - z).
template <int D>
double hydrostatic_pressure_error(const HydrostaticConfig& c, const HostParticles<D>& p) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) continue;
    const double ref = c.rho0 * c.g * (c.depth - p.pos[i][D - 1]);
    num += (p.pressure[i] - ref) * (p.pressure[i] - ref);
    den += ref * ref;
  }
  return std::sqrt(num / den);
}

}  // namespace gransph::problems
