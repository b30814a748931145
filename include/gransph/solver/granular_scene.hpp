/// @file granular_scene.hpp
/// @brief Granular scenes: particles, domain, model; and the paper's static initial state (§5.2).
#pragma once

#include <cmath>

#include "gransph/solver/granular_model.hpp"
#include "gransph/solver/scene.hpp"

namespace gransph {

template <int D>
struct GranularScene {
  HostParticles<D> particles;
  Domain<D> domain;
  GranularModel<D> model;
  real alpha_av = 0;
};

/// Physical parameters of a granular material and its interstitial fluid (SI units), with the paper's names.
struct GranularMaterial {
  double rho_s = 2500, d_s = 225e-6;
  double G = 1e9, phi_lo = 0.54 /*phi_* */, phi_hi = 0.625 /*phi^* */, chi = 2.64;
  closures::StaticPressureForm static_form = closures::StaticPressureForm::Power37;
  double c1K = 0, c2 = 0.1, phi_c0 = 0.58, gammadot_floor = 0;
  bool dilatancy_in_dt = false;  ///< dilatancy.in_time_step: count the tangent slope of I_d^c2 in the dt limit
  double c3 = 2.5, c4 = 0.1, phi0 = 0.61, gap_floor = 1e-3;
  bool collisional_in_dt = true;  ///< collisional.in_time_step: count d p_s^c / d gammadot in the dt limit
  double phi_donor = 1e-6;  ///< granular.donor_limit (0: the plain central solid flux)
  double mu1 = 0.364 /* tan 20 deg */, mu2 = 0.8, sqrt_I0 = 0.005;
  closures::FrictionReading reading = closures::FrictionReading::A;
  double S_floor = 1e-6, nu_max = 0.085;
  bool implicit_viscosity = false;        ///< rheology.viscous_scheme = implicit
  bool implicit_drag_coupling = true;     ///< rheology.drag_in_solve (GranularModel::implicit_drag_coupling)
  bool implicit_fluid_viscosity = false;  ///< fluid.viscous_scheme = implicit
  double implicit_tolerance = 1e-5;
  int implicit_max_iterations = 500;
  double Cs = 0, n_damp = 5;
  int pressure_iterations = 8;
  // Fluid.
  double rho_f = 1000, nu_f = 1.2e-5, c0 = 25, xi = 7, delta = 0.1;
};

/// Fills a GranularModel from a material and the discretisation.
template <int D>
GranularModel<D> make_granular_model(const GranularMaterial& c, double h, double dp, double g, KernelType kernel) {
  GranularModel<D> m{};
  m.rho_s = real(c.rho_s);
  m.d_s = real(c.d_s);
  // phi_s may exceed the jamming fraction phi_0 (the collisional gap is floored) but not random close packing.
  m.phi_max = real(c.phi_hi - 1e-4);
  m.frictional = closures::make_frictional_params(real(c.G), real(c.phi_lo), real(c.phi_hi), real(c.chi), c.static_form);
  m.dilatancy = closures::make_dilatancy_params(real(c.c1K), real(c.c2), real(c.phi_c0), real(c.gammadot_floor));
  m.collisional = closures::make_collisional_params(real(c.c3), real(c.c4), real(c.phi0), real(c.gap_floor));
  m.friction = closures::make_friction_params(real(c.mu1), real(c.mu2), real(c.sqrt_I0), c.reading);
  m.visc = closures::make_viscosity_regularisation(real(c.S_floor), real(c.nu_max));
  m.smagorinsky = closures::make_smagorinsky_params(real(c.Cs), real(dp), real(c.n_damp), real(c.phi_hi));
  m.pressure_iterations = c.pressure_iterations;
  m.dilatancy_in_dt = c.dilatancy_in_dt;
  m.collisional_in_dt = c.collisional_in_dt;
  m.implicit_viscosity = c.implicit_viscosity;
  m.implicit_drag_coupling = c.implicit_drag_coupling;
  m.implicit_fluid_viscosity = c.implicit_fluid_viscosity;
  m.implicit_tolerance = real(c.implicit_tolerance);
  m.implicit_max_iterations = c.implicit_max_iterations;
  m.eos = TaitEos::make(real(c.rho_f), real(c.c0), real(c.xi));
  m.nu_f = real(c.nu_f);
  m.delta = real(c.delta);
  m.delta_hydrostatic = true;
  m.gravity = Vec<D, real>::zero();
  m.gravity[D - 1] = real(-g);
  m.mean_pressure_gradient = Vec<D, real>::zero();
  m.kernel = kernel;
  m.h = real(h);
  m.phi_tiny = real(1e-4);
  m.phi_donor = real(c.phi_donor);
  return m;
}

/// The static submerged state of §5.2 at height z in a bed of thickness h_b under water of depth H (both from
/// the floor z = 0): phi_s(z) inverts p_s0^e(phi_s) = (rho_s - rho_f) g (h_b - z) inside the bed (0 above it), and
/// the fluid is hydrostatic. Returns phi_s and the intrinsic fluid density.
template <int D>
void static_submerged_state(const GranularModel<D>& m, double g, double h_b, double H, double z, real& phi_s,
                            real& rho_f) {
  const double rho_f0 = m.eos.rho0;
  phi_s = 0;
  if (z < h_b) {
    const double ps = (double(m.rho_s) - rho_f0) * g * (h_b - z);
    phi_s = closures::invert_static_frictional_pressure(real(ps), m.frictional);
  }
  rho_f = m.eos.density(real(rho_f0 * g * (H - z)));
}

/// Adds a two-phase particle at x with volume V in the static state.
template <int D>
void add_two_phase_particle(HostParticles<D>& p, const Vec<D, real>& x, double V, real phi_s, real rho_f) {
  const real rt = (real(1) - phi_s) * rho_f;
  p.add(x, Vec<D, real>::zero(), rt, real(rt * V), ParticleType::fluid);
  p.vel_s.push_back(Vec<D, real>::zero());
  p.solid_volume.push_back(real(phi_s * V));
}

/// Adds wall particles (two-phase scenes also carry an empty solid phase on walls).
template <int D>
void add_two_phase_walls(HostParticles<D>& p, const Vec<D, double>& lo, const Vec<D, double>& hi,
                         const Vec<D, double>& keep_lo, const Vec<D, double>& keep_hi, double dp, double rho0) {
  const std::size_t before = p.size();
  add_wall_shell<D>(p, lo, hi, keep_lo, keep_hi, dp, rho0);
  p.vel_s.resize(p.size(), Vec<D, real>::zero());
  p.solid_volume.resize(p.size(), real(0));
  (void)before;
}

}  // namespace gransph
