/// @file spheric_dam_break_scene.hpp
/// @brief The 3D dam break of SPHERIC validation test 2 (Kleefsman et al. 2005; the GPU benchmark of issue #6): a
/// water column at the far end of a 3.22 x 1 x 1 m tank runs against a box-shaped obstacle on the floor.
#pragma once

#include <algorithm>
#include <cmath>

#include "gransph/solver/scene.hpp"

namespace gransph::problems {

struct SphericDamBreakConfig {
  double tank_length = 3.22, tank_width = 1.0, tank_height = 1.0;  ///< [m]
  double column_length = 1.228, column_height = 0.55;              ///< water column at x >= L - column_length [m]
  /// The obstacle: a box on the floor, x in [box_x0, box_x0 + box_lx], centred across the tank.
  double box_x0 = 0.6635, box_lx = 0.161, box_ly = 0.403, box_lz = 0.161;  ///< [m]
  double rho0 = 1000, g = 9.81, nu = 1e-6, alpha_av = 0.01;
  double sound_factor = 10;  ///< c0 = sound_factor sqrt(g H_column)
  double dp = 0.02;          ///< particle spacing [m]
  double h_factor = 2.0;     ///< h = 2 dp, as the DualSPHysics / TNL-SPH logs the issue compares with
  int wall_layers = 4;       ///< wall thickness in particles; at least 2 h / dp (the support), see layers()
  KernelType kernel = KernelType::wendland_c2;
  WallModel wall_model = WallModel::adami;
  double gamma = 7;
  double c0() const { return sound_factor * std::sqrt(g * column_height); }
  int layers() const { return std::max(wall_layers, static_cast<int>(std::ceil(2 * h_factor))); }
};

inline Scene<3> build_spheric_dam_break(const SphericDamBreakConfig& c) {
  Scene<3> s;
  const double dp = c.dp, wl = c.layers() * dp;
  const double L = c.tank_length, W = c.tank_width, H = c.tank_height;
  const auto eos = TaitEos::make(real(c.rho0), real(c.c0()), real(c.gamma));
  const double vol = dp * dp * dp;
  for_each_lattice_point<3>(Vec<3, double>{{L - c.column_length, 0, 0}}, Vec<3, double>{{L, W, c.column_height}}, dp,
                            [&](const Vec<3, double>& x) {
                              const real rho = eos.density(real(c.rho0 * c.g * (c.column_height - x[2])));
                              s.particles.add(to_real(x), Vec<3, real>::zero(), rho, rho * real(vol),
                                              ParticleType::fluid);
                            });
  // Tank: floor and four side walls, open top (the wall shell keeps out the inside of [0, L] x [0, W] x [0, 2H]).
  add_wall_shell<3>(s.particles, Vec<3, double>{{-wl, -wl, -wl}}, Vec<3, double>{{L + wl, W + wl, H}},
                    Vec<3, double>{{0, 0, 0}}, Vec<3, double>{{L, W, 2 * H}}, dp, c.rho0);
  // Obstacle: the lattice points of the tank's interior lattice that fall inside the box (a filled box of walls).
  const double y0 = 0.5 * (W - c.box_ly);
  for_each_lattice_point<3>(Vec<3, double>{{0, 0, 0}}, Vec<3, double>{{L, W, c.box_lz + dp}}, dp,
                            [&](const Vec<3, double>& x) {
                              if (x[0] < c.box_x0 || x[0] > c.box_x0 + c.box_lx || x[1] < y0 || x[1] > y0 + c.box_ly ||
                                  x[2] > c.box_lz)
                                return;
                              s.particles.add(to_real(x), Vec<3, real>::zero(), real(c.rho0), real(c.rho0 * vol),
                                              ParticleType::wall);
                            });
  s.domain.lo = Vec<3, real>{{real(-wl), real(-wl), real(-wl)}};
  s.domain.hi = Vec<3, real>{{real(L + wl), real(W + wl), real(1.5 * H)}};
  s.model = free_surface_fluid_model<3>(eos, c.nu, c.alpha_av, c.g, c.wall_model, c.kernel, c.h_factor * dp);
  return s;
}

/// Front of the surge: the smallest x of a fluid particle within 2 dp of the floor (the water runs towards -x).
inline double spheric_front(const HostParticles<3>& p, double dp) {
  double front = 1e30;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 0 && p.pos[i][2] < 2 * dp) front = std::min(front, double(p.pos[i][0]));
  return front;
}

}  // namespace gransph::problems
