/// @file dilatancy.hpp
/// @brief Frictional solid pressure WITH dilatation/contraction, p_s^e, paper eq (3.16), and its
///        ingredients: I_d (3.13), the critical fraction phi_c (3.12), the exponent of (3.15)/(A1).
///
///   p_s^e = p_s0^e(phi_s) exp[ Re(phi_s) * gammaK * (phi_s - phi_c) ],   Re = chi phi_s/(phi_s - phi_*)
///   gammaK = gamma_* K = (c1 K) I_d^c2   (3.14), (3.11)
///
/// Status: (3.16) RECONSTRUCTED, high confidence (model-equations.md §2); (3.13) FOUND-prose;
/// (3.12) RECONSTRUCTED, medium (Iverson & George form with the combined number).
///
/// Regularisation (NOT in the paper, reconstruction §8.9 item 3): with c2 = 0.1 the factor I_d^c2 barely
/// decays as I_d -> 0, so numerical noise in S_s would trigger dilatancy in a static bed. Below a shear-rate
/// floor (2||S_s|| < gammadot_floor) I_d is set to 0, i.e. p_s^e = p_s0^e. Default floor 0 (off).
#pragma once

#include "gransph/closures/math.hpp"
#include "gransph/closures/static_pressure.hpp"

namespace gransph {
namespace closures {

/// Which dilatancy ratio Re enters (3.16).
enum class DilatancyRatioForm : int {
  Eq310 = 0,       ///< Re = chi phi_s/(phi_s - phi_*) (3.10) whatever the static law (default)
  FromStatic = 1,  ///< Re = |phi p0'/p0| (3.5) of the selected static law (differs only for Column59)
};

/// Parameters of the dilatancy term (Table 1).
template <class T>
struct DilatancyParams {
  T c1K;             ///< c1 K, the single coefficient of (3.16) (c1 of (3.14) times K of (3.11))
  T c2;              ///< exponent c2 of (3.14), 0 < c2 < 1
  T phi_c0;          ///< critical fraction of dilatancy at I_m = 0
  T gammadot_floor;  ///< [1/s] below this 2||S_s|| the dilatancy term is off (I_d := 0); 0 disables the floor
  DilatancyRatioForm ratio_form;  ///< default Eq310
};

/// Make DilatancyParams (floor off, Re from (3.10) by default).
template <class T>
GRANSPH_INLINE DilatancyParams<T> make_dilatancy_params(T c1K, T c2, T phi_c0, T gammadot_floor = T(0),
                                                       DilatancyRatioForm f = DilatancyRatioForm::Eq310) {
  DilatancyParams<T> d;
  d.c1K = c1K;
  d.c2 = c2;
  d.phi_c0 = phi_c0;
  d.gammadot_floor = gammadot_floor;
  d.ratio_form = f;
  return d;
}

/// Dimensionless shear rate of the force-chain rearrangement, eq (3.13) [FOUND-prose]:
///   I_d = 2 d_s ||S_s|| / sqrt(p_s0^e / rho_s) = d_s gammadot / sqrt(p_s0^e / rho_s).
/// @param gammadot 2||S_s|| [1/s] (||S|| = sqrt(S:S/2)); @param p_s0 p_s0^e [Pa]. Returns 0 if p_s0 <= 0
/// (no enduring contacts: the dilatancy term is then irrelevant because p_s^e = 0).
template <class T>
GRANSPH_INLINE T rearrangement_number_Id(T gammadot, T p_s0, T rho_s, T d_s) {
  if (!(p_s0 > T(0)) || !(gammadot > T(0))) return T(0);
  return d_s * gammadot / cmath::sqrt(p_s0 / rho_s);
}

/// Critical fraction of dilatancy, eq (3.12) [RECONSTRUCTED, medium]:
///   phi_c = phi_c0 / (1 + sqrt(Kc)),  Kc = I_v + c4 I_i^2 the combined number of (3.18)
/// (= phi_c0/(1+sqrt(I_m)) if I_m = Kc, = phi_c0/(1+I_m) if I_m = sqrt(Kc); same function of Kc).
template <class T>
GRANSPH_INLINE T critical_fraction(T Kc, T phi_c0) {
  return phi_c0 / (T(1) + cmath::sqrt(cmath::max_(Kc, T(0))));
}

/// gamma_* K = (c1 K) I_d^c2, eqs (3.14) x (3.11); 0 for I_d <= 0.
template <class T>
GRANSPH_INLINE T strain_times_K(T I_d, const DilatancyParams<T>& d) {
  if (!(I_d > T(0))) return T(0);
  return d.c1K * cmath::pow(I_d, d.c2);
}

/// The exponent of (3.15)/(3.16)/(A1): Re(phi_s) * gammaK * (phi_s - phi_c), with Re from (3.10)
/// or (3.5) per @p rf. 0 for phi_s <= phi_*.
template <class T>
GRANSPH_INLINE T dilatancy_exponent(T phi_s, T gammaK, T phi_c, const FrictionalParams<T>& fp,
                                    DilatancyRatioForm rf = DilatancyRatioForm::Eq310) {
  const T Re = (rf == DilatancyRatioForm::FromStatic) ? dilatancy_ratio_eq35(phi_s, fp) : dilatancy_ratio_eq310(phi_s, fp);
  return Re * gammaK * (phi_s - phi_c);
}

/// p_s^e / p_s0^e = exp(exponent), eq (3.6) with (3.10),(3.11); the exponent is clamped to [-80, 80] so
/// that the factor stays finite in float (exp(80) ~ 5.5e34); 1 + (A1) of Appendix A.
template <class T>
GRANSPH_INLINE T dilatancy_factor(T phi_s, T gammaK, T phi_c, const FrictionalParams<T>& fp,
                                  DilatancyRatioForm rf = DilatancyRatioForm::Eq310) {
  if (!(phi_s > fp.phi_lo)) return T(0);
  return cmath::exp(cmath::clamp_(dilatancy_exponent(phi_s, gammaK, phi_c, fp, rf), T(-80), T(80)));
}

/// Frictional solid pressure with dilatation/contraction, eq (3.16) [RECONSTRUCTED, high]:
///   p_s^e = p_s0^e(phi_s) exp[ chi (c1K) I_d^c2 phi_s (phi_s - phi_c) / (phi_s - phi_*) ],  0 for phi_s <= phi_*.
/// @param gammadot 2||S_s|| [1/s]; @param phi_c the critical fraction (see critical_fraction()).
/// I_d is computed from p_s0^e by (3.13); below d.gammadot_floor I_d := 0 (p_s^e = p_s0^e).
template <class T>
GRANSPH_INLINE T frictional_pressure(T phi_s, T gammadot, T phi_c, T rho_s, T d_s, const FrictionalParams<T>& fp,
                                     const DilatancyParams<T>& d) {
  const T p0 = static_frictional_pressure(phi_s, fp);
  if (!(p0 > T(0))) return T(0);
  if (!(gammadot > d.gammadot_floor)) return p0;
  const T Id = rearrangement_number_Id(gammadot, p0, rho_s, d_s);
  return p0 * dilatancy_factor(phi_s, strain_times_K(Id, d), phi_c, fp, d.ratio_form);
}

}  // namespace closures
}  // namespace gransph
