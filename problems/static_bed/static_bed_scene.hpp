/// @file static_bed_scene.hpp
/// @brief A submerged granular bed at rest (issue: "a static submerged bed stays static"): periodic in x (and y in
/// 3D), a bed of thickness h_b on a no-slip floor under water of depth H, initialised in the static state of §5.2.
/// The vertical axis is the last one.
#pragma once

#include "gransph/solver/granular_scene.hpp"

namespace gransph::problems {

struct StaticBedConfig {
  GranularMaterial material;
  double bed_height = 0.04;    ///< h_b [m]
  double water_depth = 0.06;   ///< H [m], from the floor
  double columns = 12;         ///< particles along x (the periodic axis needs >= 3 cells of 2.2 h)
  double rows = 12;            ///< particles along y (3D only; periodic too)
  double dp = 2.5e-3;          ///< particle spacing [m]
  double h_factor = 1.5;
  double g = 9.81;
  int wall_layers = 3;
  KernelType kernel = KernelType::wendland_c2;
};

template <int D>
GranularScene<D> build_static_bed(const StaticBedConfig& c) {
  GranularScene<D> s;
  s.model = make_granular_model<D>(c.material, c.h_factor * c.dp, c.dp, c.g, c.kernel);
  const double dp = c.dp, V = std::pow(dp, D), wl = c.wall_layers * dp;
  // Horizontal extents (periodic), then the vertical axis D - 1.
  Vec<D, double> L = Vec<D, double>::zero();
  L[0] = c.columns * dp;
  if (D == 3) L[1] = c.rows * dp;
  Vec<D, double> lo = Vec<D, double>::zero(), top = L;
  top[D - 1] = c.water_depth;
  for_each_lattice_point<D>(lo, top, dp, [&](const Vec<D, double>& x) {
    real phi, rf;
    static_submerged_state<D>(s.model, c.g, c.bed_height, c.water_depth, x[D - 1], phi, rf);
    add_two_phase_particle<D>(s.particles, to_real(x), V, phi, rf);
  });
  // The floor: wall layers under z = 0 across the whole periodic extent (nothing to keep out of it).
  Vec<D, double> wlo = Vec<D, double>::zero(), whi = L, keep_lo = Vec<D, double>::filled(-1), keep_hi = L;
  wlo[D - 1] = -wl;
  whi[D - 1] = 0;
  for (int a = 0; a < D - 1; ++a) keep_hi[a] = L[a] + 1;
  keep_lo[D - 1] = 0;
  keep_hi[D - 1] = 1;
  add_two_phase_walls<D>(s.particles, wlo, whi, keep_lo, keep_hi, dp, c.material.rho_f);
  s.domain.lo = Vec<D, real>::zero();
  s.domain.lo[D - 1] = real(-wl);
  for (int a = 0; a < D - 1; ++a) s.domain.hi[a] = real(L[a]);
  s.domain.hi[D - 1] = real(2 * c.water_depth);
  s.domain.periodic = D == 3 ? 3u : 1u;
  return s;
}

}  // namespace gransph::problems
