/// @file poiseuille_problem.hpp
/// @brief The Poiseuille problem binary: parameters -> PoiseuilleConfig, report against the series solution.
#pragma once

#include <ostream>

#include "gransph/solver/problem.hpp"
#include "poiseuille_scene.hpp"

namespace gransph::problems {

class PoiseuilleProblem : public Problem {
 public:
  static constexpr bool supports_2d = true;
  static constexpr bool supports_3d = false;
  template <int D>
  using features = FluidFeatures<D>;
  std::string name() const override { return "poiseuille"; }
  std::string description() const override {
    return "Plane Poiseuille flow between no-slip walls, driven by a body force, periodic along x; compared with "
           "the transient series solution of Morris et al. (1997).";
  }
  void declare(ParamSet& p) const override {
    const PoiseuilleConfig c;
    declare_engine_parameters(p, 1.0, 0.1, 1.5, /*wall no_tension: closed channel*/ false);
    declare_fluid_parameters(p, c.rho0, c.nu, 0.0, 0.1);
    p.add_real("scene.width", c.width, "m", "channel width L", 1e-9);
    p.add_real("scene.force", c.force, "m/s^2", "body force per unit mass along x", 0.0);
    p.add_real("scene.mach", c.mach, "-", "Mach number: c0 = u_max / mach", 1e-4, 0.5);
    p.add_int("scene.particles_across", c.particles_across, "-", "fluid particles across the channel", 4);
    p.add_int("scene.columns", c.columns, "-", "particles along the periodic x axis", 3);
    p.add_int("wall.layers", c.wall_layers, "-", "wall particle layers", 1, 10);
  }
  PoiseuilleConfig config(const ParamSet& p) const {
    PoiseuilleConfig c;
    c.width = p.real("scene.width");
    c.rho0 = p.real("fluid.rho0");
    c.nu = p.real("fluid.nu");
    if (!(c.nu > 0)) throw std::invalid_argument("fluid.nu must be positive for Poiseuille flow");
    c.force = p.real("scene.force");
    c.mach = p.real("scene.mach");
    c.particles_across = static_cast<int>(p.integer("scene.particles_across"));
    c.columns = static_cast<int>(p.integer("scene.columns"));
    c.h_factor = p.real("sph.h_factor");
    c.wall_layers = static_cast<int>(p.integer("wall.layers"));
    c.kernel = kernel_from(p);
    c.wall_model = wall_model_from(p);
    c.gamma = p.real("fluid.gamma");
    return c;
  }
  template <int D>
  Scene<D> build(const ParamSet& p) const {
    auto s = build_poiseuille(config(p));
    s.model.alpha_av = real(p.real("fluid.alpha_av"));
    s.model.delta = real(p.real("fluid.delta"));
    return s;
  }
  template <int D>
  std::vector<ProbePoint<D>> probes(const ParamSet& p) const {
    const double L = p.real("scene.width");
    return {ProbePoint<D>{"centre", Vec<D, real>{{real(0.5 * L / p.integer("scene.particles_across")), real(L / 2)}}}};
  }
  template <int D, class S>
  void report(S& solver, const ParamSet& p, std::ostream& out) const {
    solver.refresh();
    const auto h = solver.snapshot();
    const double t = solver.time();
    const auto c = config(p);
    out << "Poiseuille: relative L2 error of u against the series solution at t = " << t << " s: "
        << poiseuille_l2_error(c, h, t) << " (u_max = " << c.u_max() << " m/s)\n";
  }
};

}  // namespace gransph::problems
