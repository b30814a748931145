/// @file static_bed_problem.hpp
/// @brief The static submerged bed binary: a bed initialised as in §5.2 must stay at rest.
#pragma once

#include <cmath>
#include <ostream>

#include "gransph/solver/granular_parameters.hpp"
#include "gransph/solver/problem.hpp"
#include "static_bed_scene.hpp"

namespace gransph::problems {

/// Relative L2 error of p_s against (rho_s - rho_f) g (h_b - z) over the bed particles.
template <int D>
double static_bed_pressure_error(const StaticBedConfig& c, const HostParticles<D>& p, const std::vector<real>& ps) {
  double num = 0, den = 0;
  const double dr = c.material.rho_s - c.material.rho_f;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != 0 || p.pos[i][D - 1] > c.bed_height) continue;
    const double ref = dr * c.g * (c.bed_height - p.pos[i][D - 1]);
    num += (ps[i] - ref) * (ps[i] - ref);
    den += ref * ref;
  }
  return std::sqrt(num / den);
}

class StaticBedProblem : public Problem {
 public:
  static constexpr bool supports_2d = true;
  static constexpr bool supports_3d = true;
  template <int D>
  using features = Features<D, Phases::two_phase, false, true>;  // dilatancy compiled in (c1K = 0 by default)
  std::string name() const override { return "static_bed"; }
  std::string description() const override {
    return "A submerged granular bed (2D periodic in x, or 3D periodic in x and y: scene.dim) initialised in the static state of the paper's §5.2: "
           "phi_s(z) from p_s0^e = (rho_s - rho_f) g (h - z), hydrostatic pore fluid. It must stay at rest.";
  }
  void declare(ParamSet& p) const override {
    const StaticBedConfig c;
    declare_engine_parameters(p, 0.5, 0.05);
    declare_granular_parameters(p, c.material, true);
    p.add_real("scene.bed_height", c.bed_height, "m", "bed thickness h", 1e-6);
    p.add_real("scene.water_depth", c.water_depth, "m", "water depth H above the floor", 1e-6);
    p.add_real("scene.dp", c.dp, "m", "particle spacing", 1e-7);
    p.add_int("scene.dim", 2, "-", "dimension (2 or 3; in 3D periodic in x and y, the vertical axis is z)", 2, 3);
    p.add_int("scene.columns", static_cast<long long>(c.columns), "-", "particles along the periodic x axis", 3);
    p.add_int("scene.rows", 0, "-", "particles along the periodic y axis (3D; 0: as many as scene.columns)", 0);
    p.add_real("scene.gravity", c.g, "m/s^2", "gravitational acceleration", 0.0);
    p.add_int("wall.layers", c.wall_layers, "-", "wall particle layers", 1, 10);
  }
  StaticBedConfig config(const ParamSet& p) const {
    StaticBedConfig c;
    c.material = granular_material_from(p, true);
    c.bed_height = p.real("scene.bed_height");
    c.water_depth = p.real("scene.water_depth");
    c.dp = p.real("scene.dp");
    c.columns = static_cast<double>(p.integer("scene.columns"));
    c.rows = static_cast<double>(p.integer("scene.rows") > 0 ? p.integer("scene.rows") : p.integer("scene.columns"));
    c.g = p.real("scene.gravity");
    c.h_factor = p.real("sph.h_factor");
    c.wall_layers = static_cast<int>(p.integer("wall.layers"));
    c.kernel = kernel_from(p);
    if (c.bed_height > c.water_depth) throw std::invalid_argument("scene.bed_height exceeds scene.water_depth");
    if (2 * c.dp > c.bed_height) throw std::invalid_argument("scene.dp is larger than half the bed");
    check_periodic_particles(p, "scene.columns", "x", c.columns, c.dp);
    if (p.integer("scene.dim") == 3) check_periodic_particles(p, "scene.rows", "y", c.rows, c.dp);
    check_initial_packing((c.material.rho_s - c.material.rho_f) * c.g * c.bed_height, c.material,
                          "the bed (scene.bed_height = " + std::to_string(c.bed_height) + " m)");
    return c;
  }
  template <int D>
  GranularScene<D> build(const ParamSet& p) const {
    return build_static_bed<D>(config(p));
  }
  template <int D>
  std::vector<ProbePoint<D>> probes(const ParamSet& p) const {
    const auto c = config(p);
    Vec<D, real> a = Vec<D, real>::zero();
    a[0] = real(c.columns * c.dp / 2);
    if (D == 3) a[1] = real(c.rows * c.dp / 2);
    Vec<D, real> mid = a;
    a[D - 1] = real(c.dp);
    mid[D - 1] = real(c.bed_height / 2);
    return {ProbePoint<D>{"A", a}, ProbePoint<D>{"mid", mid}};
  }
  template <int D, class S>
  void report(S& solver, const ParamSet& p, std::ostream& out) const {
    const auto c = config(p);
    solver.refresh();
    const auto d = solver.diagnostics();
    out << "static bed: relative L2 error of p_s against (rho_s - rho_f) g (h - z): "
        << static_bed_pressure_error(c, solver.snapshot(), solver.solid_pressure())
        << "; max |u_f| = " << d.max_speed_fluid << " m/s, max |u_s| = " << d.max_speed_solid << " m/s\n";
  }
};

}  // namespace gransph::problems
