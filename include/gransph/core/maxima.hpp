/// @file maxima.hpp
/// @brief Several maxima (or sums) in one reduction pass (one kernel, one device-to-host copy).
#pragma once

#include "gransph/core/config.hpp"

namespace gransph {

/// K values reduced together by their component-wise maximum.
template <int K>
struct Maxima {
  double v[K];
  /// All components at `x` (use 0 for non-negative quantities).
  GRANSPH_HD static Maxima filled(double x) {
    Maxima m;
    for (int k = 0; k < K; ++k) m.v[k] = x;
    return m;
  }
};

/// Component-wise maximum (NaN-propagating: a NaN component wins, so the watchdog sees it).
template <int K>
struct MaxOf {
  GRANSPH_HD Maxima<K> operator()(const Maxima<K>& a, const Maxima<K>& b) const {
    Maxima<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = (a.v[k] != a.v[k] || a.v[k] > b.v[k]) ? a.v[k] : b.v[k];
    return r;
  }
};

/// K values reduced together by their component-wise sum (several dot products in one pass).
template <int K>
struct Sums {
  double v[K];
  GRANSPH_HD static Sums zero() {
    Sums s;
    for (int k = 0; k < K; ++k) s.v[k] = 0;
    return s;
  }
};

/// Component-wise sum.
template <int K>
struct SumOf {
  GRANSPH_HD Sums<K> operator()(const Sums<K>& a, const Sums<K>& b) const {
    Sums<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = a.v[k] + b.v[k];
    return r;
  }
};

}  // namespace gransph
