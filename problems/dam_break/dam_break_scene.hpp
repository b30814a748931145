/// @file dam_break_scene.hpp
/// @brief 2D dam break: a water column of width a and height 2a at the left wall of a tank (the classic case of
/// Martin & Moyce 1952 and Colagrossi & Landrini 2003).
#pragma once

#include <cmath>

#include "gransph/solver/scene.hpp"

namespace gransph::problems {

struct DamBreakConfig {
  double column_width = 1.0;   ///< a [m]
  double column_height = 2.0;  ///< 2a [m]
  double tank_length = 4.0;    ///< [m]
  double tank_height = 3.0;    ///< [m]
  double rho0 = 1000;
  double g = 9.81;
  double nu = 1e-6;
  double alpha_av = 0.02;
  double sound_factor = 10;    ///< c0 = sound_factor sqrt(2 g H_column)
  double dp = 0.02;            ///< particle spacing [m]
  double h_factor = 1.5;
  int wall_layers = 3;
  KernelType kernel = KernelType::wendland_c2;
  WallModel wall_model = WallModel::adami;
  double gamma = 7;
  double c0() const { return sound_factor * std::sqrt(2 * g * column_height); }
};

inline Scene<2> build_dam_break(const DamBreakConfig& c) {
  Scene<2> s;
  const double dp = c.dp, wl = c.wall_layers * dp;
  const auto eos = TaitEos::make(real(c.rho0), real(c.c0()), real(c.gamma));
  for_each_lattice_point<2>(Vec<2, double>{{0, 0}}, Vec<2, double>{{c.column_width, c.column_height}}, dp,
                            [&](const Vec<2, double>& x) {
                              const real rho = eos.density(real(c.rho0 * c.g * (c.column_height - x[1])));
                              s.particles.add(to_real(x), Vec<2, real>::zero(), rho, rho * real(dp * dp),
                                              ParticleType::fluid);
                            });
  add_wall_shell<2>(s.particles, Vec<2, double>{{-wl, -wl}}, Vec<2, double>{{c.tank_length + wl, c.tank_height}},
                    Vec<2, double>{{0, 0}}, Vec<2, double>{{c.tank_length, 2 * c.tank_height}}, dp, c.rho0);
  s.domain.lo = Vec<2, real>{{real(-wl), real(-wl)}};
  s.domain.hi = Vec<2, real>{{real(c.tank_length + wl), real(1.5 * c.tank_height)}};
  s.model = free_surface_fluid_model<2>(eos, c.nu, c.alpha_av, c.g, c.wall_model, c.kernel, c.h_factor * dp);
  return s;
}

/// Front position: the largest x of a fluid particle near the floor (y < 2 dp above the lowest fluid particle).
inline double dam_break_front(const HostParticles<2>& p, double dp) {
  double front = -1e30;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 0 && p.pos[i][1] < 2 * dp) front = std::max(front, double(p.pos[i][0]));
  return front;
}

/// Potential energy m g y of the fluid particles.
inline double potential_energy(const HostParticles<2>& p, double g) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 0) e += double(p.mass[i]) * g * p.pos[i][1];
  return e;
}

}  // namespace gransph::problems
