/// @file granular_model.hpp
/// @brief Constants of the two-phase (and dry granular) model, passed by value into kernels.
#pragma once

#include "gransph/closures/closures.hpp"
#include "gransph/solver/fluid_model.hpp"

namespace gransph {

/// The granular model of the paper: grain properties, the closures' parameter sets and the regularisations.
/// Every field has the meaning and units of docs/model.md; parameter names are in problems' --help.
template <int D>
struct GranularModel {
  // Grains.
  real rho_s;  ///< grain material density [kg/m^3]
  real d_s;    ///< grain diameter [m]
  real phi_max;  ///< phi_s is clamped to [0, phi_max] after each update (below 1; e.g. phi^*)
  closures::FrictionalParams<real> frictional;     ///< (3.7) / (5.9)
  closures::DilatancyParams<real> dilatancy;       ///< (3.12)-(3.16); c1K = 0 switches it off
  closures::CollisionalParams<real> collisional;   ///< (3.17)
  closures::FrictionLawParams<real> friction;      ///< (3.18)-(3.19)
  closures::ViscosityRegularisation<real> visc;    ///< (2.5) floor and cap
  closures::SmagorinskyParams<real> smagorinsky;   ///< (5.13), both phases; Cs = 0: laminar
  int pressure_iterations;  ///< fixed-point iterations of p_s <-> phi_c(K(p_s)); 0: one evaluation
  /// Count the tangent slope d p_s / d gammadot of the dilatancy factor I_d^c2 (3.16) in the viscous dt limit
  /// (dilatancy.in_time_step; off by default: it diverges as gammadot^(c2-1) at small shear rates, and the dense
  /// column evolves the same without it, docs/numerics.md).
  bool dilatancy_in_dt;
  /// Count the slope d p_s^c / d gammadot of the collisional pressure (3.17) in the viscous dt limit
  /// (collisional.in_time_step, on by default). Near phi_0 it sets the bed-load step (dt ~ dp^2).
  bool collisional_in_dt;
  /// Solid viscosity solved by backward Euler after the explicit step (kernels/two_phase_implicit_viscosity.cuh)
  /// instead of explicitly in the rates: nu_s then no longer limits dt, so nu_max can be large (two-phase only).
  bool implicit_viscosity;
  bool implicit_fluid_viscosity;  ///< the same for the fluid's viscous term (fluid.viscous_scheme = implicit)
  /// With implicit_viscosity: the corrector's drag is solved together with the solid viscosity (its coupling
  /// eliminated into the solve's diagonal, rheology.drag_in_solve), instead of before it. Applied before, the drag
  /// has already handed the water its share of the grains' driving force when the frictional stress stops the
  /// grains, so a deposit held by friction drives a pore-water flow proportional to dt (docs/stability.md).
  bool implicit_drag_coupling;
  real implicit_tolerance;  ///< relative residual ||b - A u|| / ||b|| at which the conjugate gradients stop
  int implicit_max_iterations;
  // Fluid (two-phase scenes).
  TaitEos eos;      ///< (5.17) on the intrinsic fluid density
  real nu_f;        ///< fluid kinematic viscosity [m^2/s]
  real delta;       ///< delta-SPH on the intrinsic fluid density
  bool delta_hydrostatic;
  // Forcing.
  Vec<D, real> gravity;
  Vec<D, real> mean_pressure_gradient;  ///< -dp/dx imposed on both phases as -phi_k grad p [Pa/m]
  // Discretisation.
  KernelType kernel;
  real h;
  real phi_tiny;  ///< below this phi_s the solid phase is absent: u_s := u_f, no solid stress
  real phi_donor;  ///< solid flux limiter: a donor with phi_s below this gives phi_s/phi_donor of the central flux
};

}  // namespace gransph
