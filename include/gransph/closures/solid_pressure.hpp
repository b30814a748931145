/// @file solid_pressure.hpp
/// @brief Total solid pressure p_s = p_s^e + p_s^c, paper eqs (2.6)/(5.5), with the implicit coupling
///        through phi_c(Kc(p_s)) resolved by a damped fixed-point iteration.
///
///   p_s = p_s0^e(phi_s) exp[chi c1K I_d^c2 phi_s (phi_s - phi_c)/(phi_s - phi_*)] + p_s^c(phi_s, gammadot),
///   phi_c = phi_c0 / (1 + sqrt(Kc)),  Kc = (rho_f nu_f gammadot + c4 rho_s d_s^2 gammadot^2) / p_s.
/// Status: RECONSTRUCTED (structure high; see the individual closures). I_d uses p_s0^e (3.13), so only phi_c
/// depends on p_s. The iteration p <- (p + F(p))/2 starts from p_s0^e + p_s^c; it is the one of the
/// reconstruction's check script (§1) and converges in a few tens of steps for the paper's cases.
/// A solver that prefers no iteration can pass max_iter = 0: phi_c is then evaluated once from the
/// starting guess (or can be lagged by calling the individual closures with the previous step's p_s).
#pragma once

#include "gransph/closures/collisional_pressure.hpp"
#include "gransph/closures/dilatancy.hpp"
#include "gransph/closures/friction_law.hpp"
#include "gransph/closures/math.hpp"
#include "gransph/closures/static_pressure.hpp"

namespace gransph {
namespace closures {

/// Everything the total-pressure evaluation produces.
template <class T>
struct SolidPressureState {
  T p_s0;   ///< p_s0^e, static frictional pressure [Pa]
  T p_e;    ///< p_s^e, frictional pressure with dilatancy [Pa]
  T p_c;    ///< p_s^c, collisional pressure [Pa]
  T p_s;    ///< p_s = p_e + p_c [Pa]
  T Kc;     ///< combined number Kc of (3.18) at p_s
  T phi_c;  ///< critical fraction used in p_e
  int iterations;  ///< fixed-point iterations performed
};

/// Total solid pressure with the phi_c(Kc(p_s)) coupling.
/// @param gammadot 2||S_s||; @param eta_f rho_f nu_f (0 for dry); @param phic_from_K if false phi_c = phi_c0
/// (no rate dependence of the critical fraction); @param max_iter iteration cap; @param rtol relative tolerance;
/// @param p_floor pressure floor in Kc.
template <class T>
GRANSPH_INLINE SolidPressureState<T> solid_pressure(T phi_s, T gammadot, T eta_f, T rho_s, T d_s,
                                                    const FrictionalParams<T>& fp, const DilatancyParams<T>& dp,
                                                    const CollisionalParams<T>& cp, bool phic_from_K = true,
                                                    int max_iter = 200, T rtol = T(1e-12), T p_floor = T(1e-6)) {
  SolidPressureState<T> s;
  s.p_s0 = static_frictional_pressure(phi_s, fp);
  s.p_c = collisional_pressure(phi_s, gammadot, eta_f, rho_s, d_s, cp);
  T p = s.p_s0 + s.p_c;
  s.iterations = 0;
  for (int it = 0;; ++it) {
    s.Kc = combined_number(gammadot, p, eta_f, rho_s, d_s, cp.c4, p_floor);
    s.phi_c = phic_from_K ? critical_fraction(s.Kc, dp.phi_c0) : dp.phi_c0;
    s.p_e = frictional_pressure(phi_s, gammadot, s.phi_c, rho_s, d_s, fp, dp);
    const T pn = s.p_e + s.p_c;
    if (it >= max_iter || !phic_from_K || cmath::fabs(pn - p) <= rtol * cmath::max_(pn, p_floor)) {
      p = pn;
      break;
    }
    p = T(0.5) * (p + pn);
    s.iterations = it + 1;
  }
  s.p_s = p;
  return s;
}

}  // namespace closures
}  // namespace gransph
