#include <sstream>
#include "gransph/solver/granular_parameters.hpp"

#include <cmath>

#include "gransph/params/param_error.hpp"

namespace gransph {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

void declare_granular_parameters(ParamSet& p, const GranularMaterial& d, bool with_fluid) {
  p.add_real("granular.rho_s", d.rho_s, "kg/m^3", "grain material density", 1.0);
  p.add_real("granular.d", d.d_s, "m", "grain diameter d_s", 1e-9);
  p.add_real("granular.G", d.G, "Pa", "grain compressibility coefficient G of (3.7)", 1.0);
  p.add_real("granular.phi_rlp", d.phi_lo, "-", "random loose packing phi_* (p_s^e = 0 below it)", 0.0, 0.9);
  p.add_real("granular.phi_rcp", d.phi_hi, "-", "random close packing phi^*", 0.0, 0.95);
  p.add_real("granular.chi", d.chi, "-", "force-chain exponent chi of (3.7) (the paper's range)", 1.5, 5.5);
  p.add_real("granular.donor_limit", d.phi_donor, "-",
             "solid flux limiter: a particle with phi_s below this gives only phi_s/limit of the central pair flux "
             "(an empty particle gives no grains); 0 = the plain central flux",
             0.0, 0.5);
  p.add_string("granular.static_form", d.static_form == closures::StaticPressureForm::Column59 ? "column" : "power",
               "static frictional pressure: power = (3.7) G (phi-phi_*)^chi; column = the inferred (5.9) candidate",
               {"power", "column"});
  p.add_real("dilatancy.c1K", d.c1K, "-", "c1 K of (3.16); 0 switches dilatation/contraction off", 0.0, 100.0);
  p.add_real("dilatancy.c2", d.c2, "-", "exponent c2 of (3.14)", 0.0, 1.0);
  p.add_real("dilatancy.phi_c0", d.phi_c0, "-", "critical fraction at I_m = 0 (3.12)", 0.0, 0.95);
  p.add_real("dilatancy.shear_rate_floor", d.gammadot_floor, "1/s",
             "below this 2||S_s|| the dilatancy term is off (noise floor; see docs/model.md)", 0.0);
  p.add_bool("dilatancy.in_time_step", d.dilatancy_in_dt,
             "count the tangent slope dp_s/dgammadot of the dilatancy factor I_d^c2 in the viscous time-step limit "
             "(it grows as gammadot^(c2-1) at small shear rates and set dt to 9e-7 s in the dense column at 2 mm; "
             "without it the dense column evolves the same at a 5-14x larger step: docs/numerics.md)");
  p.add_real("collisional.c3", d.c3, "-", "c3 of (3.17)", 0.0, 10.0);
  p.add_real("collisional.c4", d.c4, "-", "c4 of (3.17)-(3.18), weight of the inertial term", 0.0, 10.0);
  p.add_real("collisional.phi0", d.phi0, "-", "jamming fraction phi_0 of (3.17)", 0.0, 0.95);
  p.add_real("collisional.gap_floor", d.gap_floor, "-",
             "floor of phi_0 - phi_s in (3.17): caps the collisional pressure near jamming (sedFoam: 1e-3)", 1e-6, 0.5);
  p.add_bool("collisional.in_time_step", d.collisional_in_dt,
             "count the slope dp_s^c/dgammadot of the collisional pressure (3.17) in the viscous time-step limit "
             "(near phi_0 it sets the bed-load step, dt ~ dp^2: docs/numerics.md)");
  p.add_real("friction.angle", std::atan(d.mu1) * 180 / kPi, "deg", "internal friction angle: mu1 = tan(angle)", 0.0,
             89.0);
  p.add_real("friction.mu2", d.mu2, "-", "friction coefficient at large I_m, mu2 of (3.19)", 0.0, 10.0);
  p.add_real("friction.sqrt_I0", d.sqrt_I0, "-", "the paper's sqrt(I0) of (3.19)", 1e-12, 10.0);
  p.add_string("friction.reading", d.reading == closures::FrictionReading::A   ? "A"
                                   : d.reading == closures::FrictionReading::B ? "B"
                                                                               : "C",
               "reading of (3.19): A mu1+dmu/(1+sqrt(I0/K)), B Boyer in K, C in sqrt(K) (docs/model.md)",
               {"A", "B", "C"});
  p.add_real("rheology.strain_floor", d.S_floor, "1/s", "floor of ||S_s|| in the frictional viscosity (2.5)", 0.0);
  p.add_real("rheology.nu_max", d.nu_max, "m^2/s", "cap of the frictional viscosity nu_s (2.5)", 1e-12);
  p.add_string("rheology.viscous_scheme", d.implicit_viscosity ? "implicit" : "explicit",
               "solid viscosity: explicit (in the rates; dt <= 0.125 h^2 / nu_max) or implicit (backward Euler by "
               "conjugate gradients after each step; nu_s no longer limits dt, so rheology.nu_max may be large)",
               {"explicit", "implicit"});
  p.add_bool("rheology.drag_in_solve", d.implicit_drag_coupling,
             "with rheology.viscous_scheme = implicit: solve the corrector's drag together with the solid viscosity "
             "(exact elimination into the solve's diagonal) instead of applying it before the solve, which lets a "
             "deposit held by friction drive a spurious pore-water flow proportional to dt (see docs/stability.md)");
  p.add_real("rheology.implicit_tolerance", d.implicit_tolerance, "-",
             "implicit solid viscosity: relative residual at which the conjugate gradients stop", 1e-12, 0.1);
  p.add_int("rheology.implicit_max_iterations", d.implicit_max_iterations, "-",
            "implicit solid viscosity: iteration limit (a solve that does not converge stops the run)", 1, 100000);
  p.add_int("rheology.pressure_iterations", d.pressure_iterations, "-",
            "fixed-point iterations of p_s <-> phi_c(I_m(p_s)); 0 = one evaluation", 0, 200);
  if (with_fluid) {
    p.add_real("fluid.rho0", d.rho_f, "kg/m^3", "reference density of the interstitial fluid", 1e-6);
    p.add_real("fluid.nu", d.nu_f, "m^2/s", "fluid kinematic viscosity", 0.0);
    p.add_real("fluid.c0", d.c0, "m/s", "numerical sound speed of the Tait EOS (5.17)", 1e-6);
    p.add_real("fluid.gamma", d.xi, "-", "Tait exponent xi of (5.17)", 1.0, 10.0);
    p.add_string("fluid.viscous_scheme", d.implicit_fluid_viscosity ? "implicit" : "explicit",
                 "fluid viscosity: explicit (dt <= 0.125 h^2 / (nu + nu_t)) or implicit (backward Euler by conjugate "
                 "gradients after each step, as rheology.viscous_scheme; it then no longer limits dt)",
                 {"explicit", "implicit"});
    p.add_real("fluid.delta", d.delta, "-", "delta-SPH coefficient on the intrinsic fluid density (0: off)", 0.0, 1.0);
    p.add_real("turbulence.Cs", d.Cs, "-", "Smagorinsky constant C_S of (5.13), both phases (0: laminar)", 0.0, 1.0);
    p.add_real("turbulence.n", d.n_damp, "-", "damping exponent n of (5.13)", 0.0, 20.0);
  }
}

GranularMaterial granular_material_from(const ParamSet& p, bool with_fluid) {
  GranularMaterial m;
  m.rho_s = p.real("granular.rho_s");
  m.d_s = p.real("granular.d");
  m.G = p.real("granular.G");
  m.phi_lo = p.real("granular.phi_rlp");
  m.phi_hi = p.real("granular.phi_rcp");
  m.chi = p.real("granular.chi");
  m.phi_donor = p.real("granular.donor_limit");
  m.static_form = p.string("granular.static_form") == "column" ? closures::StaticPressureForm::Column59
                                                               : closures::StaticPressureForm::Power37;
  m.c1K = p.real("dilatancy.c1K");
  m.c2 = p.real("dilatancy.c2");
  m.phi_c0 = p.real("dilatancy.phi_c0");
  m.gammadot_floor = p.real("dilatancy.shear_rate_floor");
  m.dilatancy_in_dt = p.boolean("dilatancy.in_time_step");
  m.c3 = p.real("collisional.c3");
  m.c4 = p.real("collisional.c4");
  m.phi0 = p.real("collisional.phi0");
  m.gap_floor = p.real("collisional.gap_floor");
  m.collisional_in_dt = p.boolean("collisional.in_time_step");
  m.mu1 = std::tan(p.real("friction.angle") * kPi / 180);
  m.mu2 = p.real("friction.mu2");
  m.sqrt_I0 = p.real("friction.sqrt_I0");
  const std::string r = p.string("friction.reading");
  m.reading = r == "A" ? closures::FrictionReading::A : r == "B" ? closures::FrictionReading::B
                                                                 : closures::FrictionReading::C;
  m.S_floor = p.real("rheology.strain_floor");
  m.nu_max = p.real("rheology.nu_max");
  m.pressure_iterations = static_cast<int>(p.integer("rheology.pressure_iterations"));
  m.implicit_viscosity = p.string("rheology.viscous_scheme") == "implicit";
  m.implicit_drag_coupling = p.boolean("rheology.drag_in_solve");
  m.implicit_tolerance = p.real("rheology.implicit_tolerance");
  m.implicit_max_iterations = static_cast<int>(p.integer("rheology.implicit_max_iterations"));
  if (with_fluid) {
    m.rho_f = p.real("fluid.rho0");
    m.nu_f = p.real("fluid.nu");
    m.c0 = p.real("fluid.c0");
    m.xi = p.real("fluid.gamma");
    m.delta = p.real("fluid.delta");
    m.implicit_fluid_viscosity = p.string("fluid.viscous_scheme") == "implicit";
    m.Cs = p.real("turbulence.Cs");
    m.n_damp = p.real("turbulence.n");
    if (!(m.rho_s > m.rho_f))
      throw ParamError("granular.rho_s (" + std::to_string(m.rho_s) + ") must exceed fluid.rho0 (" +
                           std::to_string(m.rho_f) + ") for a bed that settles",
                       "granular.rho_s");
  }
  if (!(m.phi_lo < m.phi_hi))
    throw ParamError("granular.phi_rlp (phi_* = " + std::to_string(m.phi_lo) + ") must be below granular.phi_rcp (phi^* = " +
                         std::to_string(m.phi_hi) + ")",
                     "granular.phi_rlp");
  if (!(m.phi_lo < m.phi0))
    throw ParamError("granular.phi_rlp (phi_* = " + std::to_string(m.phi_lo) +
                         ") must be below collisional.phi0 (phi_0 = " + std::to_string(m.phi0) + ")",
                     "collisional.phi0");
  return m;
}

}  // namespace gransph

namespace gransph {

void check_initial_packing(double bottom_pressure, const GranularMaterial& m, const std::string& where) {
  const auto f = closures::make_frictional_params<double>(m.G, m.phi_lo, m.phi_hi, m.chi, m.static_form);
  const double phi = closures::invert_static_frictional_pressure(bottom_pressure, f);
  std::ostringstream s;
  s << "the static initial state of " << where << " needs phi_s = " << phi << " at its bottom (solid pressure "
    << bottom_pressure << " Pa with granular.G = " << m.G << " Pa, granular.chi = " << m.chi << ")";
  if (!(phi < m.phi_hi - 1e-4)) {
    s << ", at or above granular.phi_rcp = " << m.phi_hi
      << " (no packing carries that load): raise granular.G or granular.chi, or lower the bed";
    throw std::invalid_argument(s.str());
  }
  if (!(phi < m.phi0)) {
    s << ", at or above the jamming fraction collisional.phi0 = " << m.phi0
      << ", where the collisional pressure diverges: raise collisional.phi0 or lower the packing";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace gransph
