/// @file lanes.hpp
/// @brief Several GPU threads per particle: a team of lanes shares one particle's neighbour loop.
///
/// At ~10^5 particles every thread of a one-thread-per-particle pass is resident at once, and a pass takes as long
/// as the slowest thread's serial neighbour loop (issue #6: latency-bound, not bandwidth-bound). A team of L lanes
/// (L consecutive threads of a warp, L a power of two <= 32) splits that loop: inside every visited cell, lane k takes
/// the particles k, k + L, ... (neighbouring lanes read neighbouring particles: coalesced), and the partial sums are
/// combined by a butterfly of warp shuffles, after which every lane holds the same, bit-identical sum (each level
/// adds the same two operands, only in swapped order). The order of a team's sum is fixed, so a GPU run stays
/// deterministic for a given lane count; it differs from the one-lane order by round-off.
///
/// On the CPU backend a team is always one lane: the members are compile-time constants, and the loops compile to
/// exactly the one-thread-per-particle code.
#pragma once

#include "gransph/core/config.hpp"
#include "gransph/core/vec.hpp"

namespace gransph {

#if defined(GRANSPH_BACKEND_CUDA)
/// The team of one particle (CUDA backend).
struct Lanes {
  int lane = 0;               ///< this thread's rank in the team, 0 .. size-1
  int size = 1;               ///< team size L (power of two <= 32)
  unsigned mask = 0xffffffffu;  ///< the team's lanes within the warp (for the shuffles)
  /// Sum of x over the team, returned to every lane. All lanes of the team must call it together.
  template <class T>
  GRANSPH_INLINE T sum(T x) const {
#if defined(__CUDA_ARCH__)
    for (int off = size >> 1; off > 0; off >>= 1) x += __shfl_xor_sync(mask, x, off, size);
#endif
    return x;
  }
};
#else
/// The team of one particle (CPU backend: one lane).
struct Lanes {
  static constexpr int lane = 0;
  static constexpr int size = 1;
  template <class T>
  T sum(T x) const { return x; }
};
#endif

/// Component-wise team sums of vectors and matrices.
template <int D, class T>
GRANSPH_INLINE Vec<D, T> lane_sum(const Lanes& L, Vec<D, T> v) {
  for (int i = 0; i < D; ++i) v[i] = L.sum(v[i]);
  return v;
}
template <int D, class T>
GRANSPH_INLINE Mat<D, T> lane_sum(const Lanes& L, Mat<D, T> m) {
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) m(i, j) = L.sum(m(i, j));
  return m;
}
template <class T>
GRANSPH_INLINE T lane_sum(const Lanes& L, T x) { return L.sum(x); }

/// True when n is a valid team size (a power of two, 1 .. 32).
inline bool valid_lane_count(int n) { return n >= 1 && n <= 32 && (n & (n - 1)) == 0; }

}  // namespace gransph
