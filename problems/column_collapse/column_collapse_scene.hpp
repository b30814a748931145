/// @file column_collapse_scene.hpp
/// @brief The submerged granular column collapse of Rondon et al. (2011), §5 of the paper: a column of glass beads
/// against the left wall of a flume filled with liquid, held by a gate that is removed at t = gate_open_time.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "gransph/solver/granular_scene.hpp"

namespace gransph::problems {

/// Parameters of §5.2 and Table 1 (loose or dense configuration).
struct ColumnCollapseConfig {
  GranularMaterial material;
  std::string configuration = "loose";
  double flume_length = 0.70;   ///< [m]
  double water_depth = 0.15;    ///< H [m]
  double column_width = 0.06;   ///< [m]
  double column_height = 0.048; ///< h [m]: 4.8 cm loose, 4.2 cm dense
  double mean_phi = 0.550;      ///< the paper's mean phi_s (0.550 loose, 0.599 dense)
  bool fit_chi = true;          ///< fit chi so that the initial mean phi_s is mean_phi (else use material.chi)
  double dp = 4e-3;             ///< particle spacing [m]
  double h_factor = 1.5;
  double g = 9.81;
  double gate_open_time = 0;    ///< [s] the gate is removed at this time
  double gate_withdraw_time = 0;  ///< [s] 0: removed instantly; > 0: pulled up out of the water in this time
  int wall_layers = 3;
  KernelType kernel = KernelType::wendland_c2;
  /// 3D slab: particles across the width (the y axis, periodic; the vertical axis is z). Unused in 2D. 10 is the
  /// fewest the binary allows at h = 1.5 dp (three neighbour cells of (1 + skin) 2h).
  int slab_columns = 10;

  /// Table 1 values for "loose" or "dense".
  static ColumnCollapseConfig paper(const std::string& which) {
    ColumnCollapseConfig c;
    GranularMaterial& m = c.material;
    m.rho_s = 2500;
    m.d_s = 225e-6;
    m.mu1 = std::tan(20.0 * 3.14159265358979323846 / 180);
    m.phi_lo = 0.540;
    m.phi_hi = 0.625;
    m.G = 1e9;
    m.c1K = 2.5;
    m.c2 = 0.10;
    m.c3 = 2.50;
    m.c4 = 0.10;
    m.phi0 = 0.610;
    m.mu2 = 0.8;
    m.sqrt_I0 = 0.005;
    m.phi_c0 = 0.58;
    m.Cs = 0.1;
    m.n_damp = 5;
    m.xi = 7;
    m.c0 = 25;
    m.rho_f = 1000;
    m.nu_f = 1.2e-5;
    m.gammadot_floor = 0.1;  // noise floor of the dilatancy term (docs/model.md)
    // Caps (3.17) near jamming: the dense column starts 3e-5 below phi0 and the SPH shear rate at its collapsing face
    // grows like 1/dp; at 3 mm a floor of 0.0075 or less throws it apart, 0.01 does not, and 2 mm needs ~2.25x the
    // margin (docs/validation.md). Inactive in the loose column (phi0 - phi_s > 0.05 there).
    m.gap_floor = 0.03;
    c.configuration = which;
    if (which == "dense") {
      c.column_height = 0.042;
      c.mean_phi = 0.599;
      m.chi = 5.50;
    } else {
      c.column_height = 0.048;
      c.mean_phi = 0.550;
      m.chi = 2.64;
    }
    return c;
  }
};

/// Mean phi_s over the column height of the static state with exponent chi (fine quadrature, independent of dp).
inline double column_mean_phi(const ColumnCollapseConfig& c, double chi) {
  GranularMaterial m = c.material;
  m.chi = chi;
  const auto model = make_granular_model<2>(m, 1.0, 1.0, c.g, c.kernel);
  const int n = 400;
  double s = 0;
  for (int k = 0; k < n; ++k) {
    const double z = (k + 0.5) * c.column_height / n;
    const double p = (m.rho_s - m.rho_f) * c.g * (c.column_height - z);
    s += closures::invert_static_frictional_pressure(real(p), model.frictional);
  }
  return s / n;
}

/// The chi in [1.5, 5.5] whose static column has the mean phi_s of the paper (bisection; the mean grows with chi).
/// Returns the bound if the target is out of reach.
inline double fit_column_chi(const ColumnCollapseConfig& c) {
  double lo = 1.5, hi = 5.5;
  if (column_mean_phi(c, lo) >= c.mean_phi) return lo;
  if (column_mean_phi(c, hi) <= c.mean_phi) return hi;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (column_mean_phi(c, mid) < c.mean_phi ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The built scene and the id range of the gate's wall particles (empty when the gate is removed at t = 0).
template <int D = 2>
struct ColumnCollapseScene {
  GranularScene<D> scene;
  index_t gate_first = 0, gate_last = 0;
  double chi = 0;
};

/// The flume in 2D (x along it, z up), or in 3D a slab of it, periodic across the width (y; z up): the column
/// against the wall at x = 0, the floor and the end walls, and the gate where one is removed later.
template <int D = 2>
ColumnCollapseScene<D> build_column_collapse(ColumnCollapseConfig c) {
  static_assert(D == 2 || D == 3, "the column collapse runs in 2D or as a 3D slab");
  ColumnCollapseScene<D> out;
  if (c.fit_chi) c.material.chi = fit_column_chi(c);
  out.chi = c.material.chi;
  auto& s = out.scene;
  s.model = make_granular_model<D>(c.material, c.h_factor * c.dp, c.dp, c.g, c.kernel);
  const double dp = c.dp, V = std::pow(dp, D), wl = c.wall_layers * dp;
  const double width = D == 3 ? c.slab_columns * dp : 0.0;  // the periodic y extent [0, width)
  constexpr int Z = D - 1;
  const bool gate = c.gate_open_time > 0 || c.gate_withdraw_time > 0;
  const double gate_lo = c.column_width, gate_hi = c.column_width + (gate ? c.wall_layers * dp : 0);
  // Corners of a box along x and z, spanning the slab's width in 3D.
  auto box = [&](double x, double z) {
    Vec<D, double> v = Vec<D, double>::zero();
    v[0] = x;
    v[Z] = z;
    return v;
  };
  auto across = [&](Vec<D, double> v, double y) {
    if (D == 3) v[1] = y;
    return v;
  };
  for_each_lattice_point<D>(box(0, 0), across(box(c.flume_length, c.water_depth), width), dp,
                            [&](const Vec<D, double>& x) {
                              if (x[0] > gate_lo && x[0] < gate_hi) return;  // the gate's place
                              real phi = 0, rf = 0;
                              const double hb = x[0] < c.column_width ? c.column_height : 0.0;
                              static_submerged_state<D>(s.model, c.g, hb, c.water_depth, x[Z], phi, rf);
                              add_two_phase_particle<D>(s.particles, to_real(x), V, phi, rf);
                            });
  // Flume: floor and end walls up to above the water (in 3D across the whole periodic width).
  const double top = c.water_depth + 4 * wl;
  add_two_phase_walls<D>(s.particles, across(box(-wl, -wl), 0), across(box(c.flume_length + wl, top), width),
                         across(box(0, 0), -1), across(box(c.flume_length, 2 * top), width + 1), dp,
                         c.material.rho_f);
  if (gate) {
    out.gate_first = static_cast<index_t>(s.particles.size());
    add_two_phase_walls<D>(s.particles, across(box(gate_lo, 0), 0), across(box(gate_hi, top), width),
                           Vec<D, double>::filled(1e9), Vec<D, double>::filled(-1e9), dp, c.material.rho_f);
    out.gate_last = static_cast<index_t>(s.particles.size());
  }
  s.domain.lo = Vec<D, real>::zero();
  s.domain.hi = Vec<D, real>::zero();
  s.domain.lo[0] = real(-wl);
  s.domain.lo[Z] = real(-wl);
  s.domain.hi[0] = real(c.flume_length + wl);
  s.domain.hi[Z] = real(2 * top + c.water_depth);
  if (D == 3) {
    s.domain.hi[1] = real(width);
    s.domain.periodic = 2u;  // y
  }
  return out;
}

/// Front position: the largest x of a mixture particle with phi_s above the threshold (in 3D over the slab).
template <int D>
double collapse_front(const HostParticles<D>& p, const std::vector<real>& phi, double threshold) {
  double xf = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 0 && phi[i] > threshold) xf = std::max(xf, double(p.pos[i][0]));
  return xf;
}

/// Column height at the left wall: the largest z of a mixture particle with phi_s above the threshold within
/// `band` of the wall.
template <int D>
double collapse_height(const HostParticles<D>& p, const std::vector<real>& phi, double threshold, double band) {
  double h = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == 0 && phi[i] > threshold && p.pos[i][0] < band) h = std::max(h, double(p.pos[i][D - 1]));
  return h;
}

/// Granular surface z(x) on bins of width dx from 0 to `length` (0 where there is no granular material; in 3D the
/// highest over the slab's width).
template <int D>
std::vector<double> collapse_profile(const HostParticles<D>& p, const std::vector<real>& phi, double threshold,
                                     double dx, double length) {
  const int nb = static_cast<int>(std::ceil(length / dx));
  std::vector<double> z(nb, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != 0 || !(phi[i] > threshold)) continue;
    const int b = static_cast<int>(p.pos[i][0] / dx);
    if (b >= 0 && b < nb) z[b] = std::max(z[b], double(p.pos[i][D - 1]));
  }
  return z;
}

}  // namespace gransph::problems
