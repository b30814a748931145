/// @file cell_grid.hpp
/// @brief Uniform cell grid for the neighbour search: cell coordinates, linear cell index, periodic images.
#pragma once

#include <cmath>
#include <type_traits>

#include "gransph/core/lanes.hpp"
#include "gransph/core/vec.hpp"

namespace gransph {

/// Uniform grid of cells covering the domain. `reach` cells span at least the kernel support (plus a skin), so all
/// neighbours of a particle lie within `reach` cells of its own along each axis: reach 1 visits 3^D cells of size
/// 2h(1 + skin), reach 2 visits 5^D cells of half that size — in 3D a cube of 166 h^3 instead of 287 h^3 around the
/// kernel's 33.5 h^3 sphere, so 1.7x fewer candidates per neighbour for 4.6x more cell lookups. The grid describes one
/// subdomain: a later multi-GPU split gives each rank its own origin and extent plus halo cells.
template <int D, class T>
struct CellGrid {
  Vec<D, T> origin;     ///< lower corner of cell (0,..,0)
  Vec<D, T> cell;       ///< cell edge length along each axis
  Vec<D, T> length;     ///< domain extent along each axis (the period on periodic axes)
  int n[D];             ///< number of cells along each axis
  unsigned periodic;    ///< bit a set when axis a is periodic
  int reach;            ///< cells to visit on each side (1 or 2)

  GRANSPH_INLINE bool is_periodic(int a) const { return (periodic >> a) & 1u; }
  GRANSPH_INLINE index_t cell_count() const {
    index_t c = 1;
    for (int a = 0; a < D; ++a) c *= static_cast<index_t>(n[a]);
    return c;
  }
  /// Cell coordinate of x along axis a; positions outside the grid are clamped to the edge cells
  /// (the watchdog reports them; clamping keeps the search correct for particles within one support of the edge).
  GRANSPH_INLINE int coord(T x, int a) const {
    int c = static_cast<int>(floor((x - origin[a]) / cell[a]));
    if (c < 0) c = 0;
    if (c >= n[a]) c = n[a] - 1;
    return c;
  }
  GRANSPH_INLINE index_t linear(const int* c) const {
    index_t idx = static_cast<index_t>(c[D - 1]);
    for (int a = D - 2; a >= 0; --a) idx = idx * static_cast<index_t>(n[a]) + static_cast<index_t>(c[a]);
    return idx;
  }
  GRANSPH_INLINE index_t cell_of(const Vec<D, T>& x) const {
    int c[D];
    for (int a = 0; a < D; ++a) c[a] = coord(x[a], a);
    return linear(c);
  }
  /// r_a - r_b with the minimum-image convention on periodic axes.
  GRANSPH_INLINE Vec<D, T> displacement(const Vec<D, T>& xa, const Vec<D, T>& xb) const {
    Vec<D, T> r = xa - xb;
    for (int a = 0; a < D; ++a) {
      if (is_periodic(a)) {
        const T half = T(0.5) * length[a];
        if (r[a] > half) r[a] -= length[a];
        else if (r[a] < -half) r[a] += length[a];
      }
    }
    return r;
  }
  /// Maps a position back into [origin, origin + length) on periodic axes.
  GRANSPH_INLINE Vec<D, T> wrap(Vec<D, T> x) const {
    for (int a = 0; a < D; ++a) {
      if (is_periodic(a)) {
        if (x[a] < origin[a]) x[a] += length[a];
        else if (x[a] >= origin[a] + length[a]) x[a] -= length[a];
      }
    }
    return x;
  }
};

/// Sentinel for an empty cell in the cell start table.
constexpr index_t kEmptyCell = 0xffffffffu;

namespace detail {
/// The neighbour loop over the (2R + 1)^D cells around the cell coordinate ca; inside each cell it visits the
/// particles first, first + stride, ... (a team's lane; 0 and 1 for the whole cell).
template <int R, int D, class T, class Fn, class First, class Stride>
GRANSPH_INLINE void for_each_neighbour_within(const CellGrid<D, T>& g, const index_t* cell_start,
                                              const index_t* cell_end, const Vec<D, T>* pos, const Vec<D, T>& xa,
                                              const int* ca, T support2, Fn& fn, First first, Stride stride) {
  constexpr int W = 2 * R + 1;
  constexpr int ncomb = (D == 2) ? W * W : W * W * W;
  for (int k = 0; k < ncomb; ++k) {
    int o[3];
    o[0] = k % W - R;
    o[1] = (k / W) % W - R;
    o[2] = (D == 3) ? k / (W * W) - R : 0;
    int c[D];
    bool inside = true;
    for (int a = 0; a < D; ++a) {
      c[a] = ca[a] + o[a];
      if (c[a] < 0 || c[a] >= g.n[a]) {
        if (g.is_periodic(a)) c[a] = (c[a] + g.n[a]) % g.n[a];
        else inside = false;
      }
    }
    if (!inside) continue;
    const index_t cell = g.linear(c);
    const index_t s = cell_start[cell];
    if (s == kEmptyCell) continue;
    const index_t e = cell_end[cell];
    for (index_t b = s + static_cast<index_t>(first); b < e; b += static_cast<index_t>(stride)) {
      const Vec<D, T> r = g.displacement(xa, pos[b]);
      const T r2 = norm2(r);
      if (r2 < support2) fn(b, r, r2);
    }
  }
}
}  // namespace detail

/// Calls fn(b, r_ab, r2) for every particle b with |r_a - r_b|^2 < support^2 (including b == a, with r2 = 0),
/// visiting cells and, inside a cell, particles in sorted order so that sums are deterministic.
template <int D, class T, class Fn>
GRANSPH_INLINE void for_each_neighbour(const CellGrid<D, T>& g, const index_t* cell_start, const index_t* cell_end,
                                       const Vec<D, T>* pos, const Vec<D, T>& xa, T support2, Fn&& fn) {
  int ca[D];
  for (int a = 0; a < D; ++a) ca[a] = g.coord(xa[a], a);
  constexpr std::integral_constant<int, 0> first{};
  constexpr std::integral_constant<int, 1> stride{};
  if (g.reach == 2) detail::for_each_neighbour_within<2>(g, cell_start, cell_end, pos, xa, ca, support2, fn, first, stride);
  else detail::for_each_neighbour_within<1>(g, cell_start, cell_end, pos, xa, ca, support2, fn, first, stride);
}

/// The same loop shared by a team (lanes.hpp): each lane visits its share of every cell's particles, so fn sees
/// each neighbour once per team; the caller sums its partial results with lane_sum. One lane: the loop above.
template <int D, class T, class Fn>
GRANSPH_INLINE void for_each_neighbour(const CellGrid<D, T>& g, const index_t* cell_start, const index_t* cell_end,
                                       const Vec<D, T>* pos, const Vec<D, T>& xa, T support2, const Lanes& lanes,
                                       Fn&& fn) {
  int ca[D];
  for (int a = 0; a < D; ++a) ca[a] = g.coord(xa[a], a);
  if (g.reach == 2)
    detail::for_each_neighbour_within<2>(g, cell_start, cell_end, pos, xa, ca, support2, fn, lanes.lane, lanes.size);
  else
    detail::for_each_neighbour_within<1>(g, cell_start, cell_end, pos, xa, ca, support2, fn, lanes.lane, lanes.size);
}

}  // namespace gransph
