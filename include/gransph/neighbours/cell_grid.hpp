/// @file cell_grid.hpp
/// @brief Uniform cell grid for the neighbour search: cell coordinates, linear cell index, periodic images.
#pragma once

#include <cstddef>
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
  int row_ranges = 0;   ///< 1: visit each row of 2 reach + 1 cells along x as one particle range (sph.row_ranges)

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
    // Without a periodic axis, one uniform branch per candidate instead of D predicated tests: the list build, which
    // is bound by its instructions (78 % of the SMs' issue in SPHERIC, session 20), does this for ~900 candidates.
    if (periodic == 0u) return r;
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

/// A Verlet neighbour list on the device (neighbour_list.hpp): row a holds, in the order of the cell walk, the
/// particles that lay within the cell size (support plus skin) of particle a at the last rebuild. Null index: no
/// list, the loops walk the cells.
struct NeighbourListView {
  const index_t* index = nullptr;  ///< index[a * capacity + k] for k < count[a]
  const index_t* count = nullptr;  ///< entries of row a
  index_t capacity = 0;            ///< row length
};

/// Sentinel for an empty cell in the cell start table.
constexpr index_t kEmptyCell = 0xffffffffu;

namespace detail {
/// Calls fn(b, r_ab, r2) if candidate b lies within the support: the one distance test of the cell walk and of the
/// Verlet lists, so that both pass the same pairs with the same r.
template <int D, class T, class Fn>
GRANSPH_INLINE void visit_candidate(const CellGrid<D, T>& g, const Vec<D, T>* pos, const Vec<D, T>& xa, T support2,
                                    Fn& fn, index_t b) {
  const Vec<D, T> r = g.displacement(xa, pos[b]);
  const T r2 = norm2(r);
  if (r2 < support2) fn(b, r, r2);
}

/// Calls fn for the particles first, first + stride, ... of the sorted range [s, e) that lie within the support.
template <int D, class T, class Fn, class First, class Stride>
GRANSPH_INLINE void visit_range(const CellGrid<D, T>& g, const Vec<D, T>* pos, const Vec<D, T>& xa, T support2,
                                Fn& fn, index_t s, index_t e, First first, Stride stride) {
  for (index_t b = s + static_cast<index_t>(first); b < e; b += static_cast<index_t>(stride))
    visit_candidate(g, pos, xa, support2, fn, b);
}

/// Calls visit(s, e) with the sorted particle range [s, e) of each non-empty cell among the (2R + 1)^D around the
/// cell coordinate ca, in the order of the per-cell walk (x fastest); periodic axes wrap, cells beyond a closed
/// boundary are skipped.
template <int R, int D, class T, class Visit>
GRANSPH_INLINE void for_each_cell_around(const CellGrid<D, T>& g, const index_t* cell_start, const index_t* cell_end,
                                         const int* ca, Visit&& visit) {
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
    visit(s, cell_end[cell]);
  }
}

/// The neighbour loop over the (2R + 1)^D cells around the cell coordinate ca; inside each cell it visits the
/// particles first, first + stride, ... (a team's lane; 0 and 1 for the whole cell).
template <int R, int D, class T, class Fn, class First, class Stride>
GRANSPH_INLINE void for_each_neighbour_within(const CellGrid<D, T>& g, const index_t* cell_start,
                                              const index_t* cell_end, const Vec<D, T>* pos, const Vec<D, T>& xa,
                                              const int* ca, T support2, Fn& fn, First first, Stride stride) {
  for_each_cell_around<R>(g, cell_start, cell_end, ca,
                          [&](index_t s, index_t e) { visit_range(g, pos, xa, support2, fn, s, e, first, stride); });
}
/// Margin by which the row pruning below widens its bounds, so that round-off in a particle's cell coordinate can
/// never drop a candidate within the support: a thousandth of a cell plus a few ulps of the coordinates.
template <class T>
GRANSPH_INLINE T prune_guard(T cell, T x, T origin) {
  constexpr T ulp = sizeof(T) == 4 ? T(1.2e-7) : T(2.3e-16);
  return T(1e-3) * cell + T(8) * ulp * (fabs(x) + fabs(origin));
}

/// The same visit with the cells of each row along x taken as one range of particles: the cells of a row are
/// consecutive in the linear index, hence in the sorted order, so the range from the first particle of the row's
/// first non-empty cell to the end of its last one holds exactly the row's particles, in the order of the per-cell
/// loop (the same sums). One inner loop per row (3^(D-1) instead of 3^D): fewer restarts of the dependent chain of
/// table and position loads, and a team's lanes share a longer range. A row that wraps around a periodic x axis is
/// two runs, in the same order as above.
///
/// Each row is pruned to what the support can reach from xa: a row whose slab (its y, z extent) lies farther than
/// the support is skipped, and the others keep only the x cells within sqrt(support^2 - gap_y^2 - gap_z^2) of xa,
/// all of it widened by the window's margin over the support (the particles' allowed drift from their cells). The
/// cells dropped hold no particle within the support, so the pairs and their order are those of the whole window
/// (one lane gives the same bits); only a team's lanes may split a row differently. In 3D when the support spans the
/// window (the list build: support = 2 cells) this visits ~84 of the 125 cells on average (2D: ~21.6 of 25). Along x
/// the edge cells of a closed axis, which also hold the particles clamped into them from outside the grid, reach
/// outwards.
/// for_each_row_range calls visit(s, e) with each run's particle range; for_each_neighbour_rows visits the particles.
template <int R, int D, class T, class Visit>
GRANSPH_INLINE void for_each_row_range(const CellGrid<D, T>& g, const index_t* cell_start, const index_t* cell_end,
                                       const Vec<D, T>& xa, const int* ca, T support2, Visit&& visit) {
  constexpr int W = 2 * R + 1;
  constexpr int nrows = (D == 2) ? W : W * W;
  const int n0 = g.n[0];
  const bool periodic_x = g.is_periodic(0);
  // The window of 2R + 1 cells is correct while no particle has left its cell (as sorted) by more than the window's
  // margin over the support, R cell - support, along any axis (the skin: the passes between two rebuilds walk
  // stale cells). The pruning keeps that margin too, so that it finds whatever the whole window finds.
  const T support = sqrt(support2);
  T widen[D];
  for (int a = 0; a < D; ++a) {
    const T margin = T(R) * g.cell[a] - support;
    widen[a] = prune_guard(g.cell[a], xa[a], g.origin[a]) + (margin > T(0) ? margin : T(0));
  }
  // The squared distance from xa to the near face of each slab of cells along y (and z), by offset: 0 for the
  // particle's own slab. The near face is never the open side of an edge cell, and images across a periodic axis lie
  // at least as far (n >= 2R + 1 cells). Computed once per axis, not per row.
  T gap2_axis[D > 1 ? D - 1 : 1][W];
  for (int a = 1; a < D; ++a) {
    for (int o = -R; o <= R; ++o) {
      T gap = T(0);
      if (o != 0) {
        const int cf = ca[a] + (o > 0 ? o : o + 1);
        const T face = g.origin[a] + T(cf) * g.cell[a];
        gap = (o > 0 ? face - xa[a] : xa[a] - face) - widen[a];
      }
      gap2_axis[a - 1][o + R] = gap > T(0) ? gap * gap : T(0);
    }
  }
  // x offsets are found by a product with 1/cell (the guard covers its rounding).
  const T inv0 = T(1) / g.cell[0];
  for (int k = 0; k < nrows; ++k) {
    int c[D];
    bool inside = true;
    T gap2 = T(0);
    for (int a = 1; a < D; ++a) {
      const int o = (a == 1 ? k % W : k / W) - R;
      c[a] = ca[a] + o;
      gap2 += gap2_axis[a - 1][o + R];
      if (c[a] < 0 || c[a] >= g.n[a]) {
        if (g.is_periodic(a)) c[a] = (c[a] + g.n[a]) % g.n[a];
        else inside = false;
      }
    }
    if (!inside || gap2 >= support2) continue;
    // The x cells within reach of xa, as offsets from its cell, kept within the window (fmin/fmax also map a NaN
    // position to a bounded offset, so no conversion below overflows). On a closed axis the edge cells reach
    // outwards (they hold the particles clamped into them); on a periodic one positions are wrapped.
    const T rx = sqrt(support2 - gap2) + widen[0];
    T flo = floor((xa[0] - rx - g.origin[0]) * inv0), fhi = floor((xa[0] + rx - g.origin[0]) * inv0);
    if (!periodic_x) {
      flo = fmin(flo, T(n0 - 1));
      fhi = fmax(fhi, T(0));
    }
    flo = fmax(fmin(flo - T(ca[0]), T(R)), T(-R));
    fhi = fmax(fmin(fhi - T(ca[0]), T(R)), T(-R));
    const int lo = ca[0] + static_cast<int>(flo), hi = ca[0] + static_cast<int>(fhi);
    if (lo > hi) continue;
    // The row's x cells as one or (wrapping around a periodic axis) two runs of consecutive cells, in the order of
    // the per-cell loop; one call site of fn, so that it is inlined once.
    int run0[2], run1[2], nruns = 1;
    run0[0] = lo;
    run1[0] = hi;
    if (!periodic_x) {
      if (run0[0] < 0) run0[0] = 0;
      if (run1[0] > n0 - 1) run1[0] = n0 - 1;
    } else if (run0[0] < 0) {
      nruns = 2;
      run0[1] = 0;
      run1[1] = run1[0];
      run0[0] += n0;
      run1[0] = n0 - 1;
      if (run1[1] < 0) {  // the whole reach lies below 0: one run, wrapped
        nruns = 1;
        run1[0] = hi + n0;
      }
    } else if (run1[0] >= n0) {
      nruns = 2;
      run0[1] = 0;
      run1[1] = run1[0] - n0;
      run1[0] = n0 - 1;
      if (run0[0] >= n0) {  // the whole reach lies above n0 - 1: one run, wrapped
        nruns = 1;
        run0[0] = lo - n0;
        run1[0] = hi - n0;
      }
    }
    for (int run = 0; run < nruns; ++run) {
      c[0] = run0[run];
      const index_t c0 = g.linear(c);
      // The range runs from the start of the run's first non-empty cell to the end of its last one: scanned from
      // each end (an empty cell's start and end are both kEmptyCell), two table loads where the cells are full.
      int x0 = 0, x1 = run1[run] - run0[run];
      index_t s = kEmptyCell;
      for (; x0 <= x1; ++x0) {
        s = cell_start[c0 + static_cast<index_t>(x0)];
        if (s != kEmptyCell) break;
      }
      if (s == kEmptyCell) continue;
      index_t e = cell_end[c0 + static_cast<index_t>(x1)];
      while (e == kEmptyCell) e = cell_end[c0 + static_cast<index_t>(--x1)];  // stops at x0's cell at the latest
      visit(s, e);
    }
  }
}
template <int R, int D, class T, class Fn, class First, class Stride>
GRANSPH_INLINE void for_each_neighbour_rows(const CellGrid<D, T>& g, const index_t* cell_start,
                                            const index_t* cell_end, const Vec<D, T>* pos, const Vec<D, T>& xa,
                                            const int* ca, T support2, Fn& fn, First first, Stride stride) {
  for_each_row_range<R>(g, cell_start, cell_end, xa, ca, support2,
                        [&](index_t s, index_t e) { visit_range(g, pos, xa, support2, fn, s, e, first, stride); });
}

/// Dispatches on the grid's reach and row_ranges.
template <int D, class T, class Fn, class First, class Stride>
GRANSPH_INLINE void for_each_neighbour_dispatch(const CellGrid<D, T>& g, const index_t* cell_start,
                                                const index_t* cell_end, const Vec<D, T>* pos, const Vec<D, T>& xa,
                                                T support2, Fn& fn, First first, Stride stride) {
  int ca[D];
  for (int a = 0; a < D; ++a) ca[a] = g.coord(xa[a], a);
  if (g.row_ranges) {
    if (g.reach == 2) for_each_neighbour_rows<2>(g, cell_start, cell_end, pos, xa, ca, support2, fn, first, stride);
    else for_each_neighbour_rows<1>(g, cell_start, cell_end, pos, xa, ca, support2, fn, first, stride);
  } else {
    if (g.reach == 2) for_each_neighbour_within<2>(g, cell_start, cell_end, pos, xa, ca, support2, fn, first, stride);
    else for_each_neighbour_within<1>(g, cell_start, cell_end, pos, xa, ca, support2, fn, first, stride);
  }
}
}  // namespace detail

/// Calls fn(b, r_ab, r2) for every particle b with |r_a - r_b|^2 < support^2 (including b == a, with r2 = 0),
/// visiting cells and, inside a cell, particles in sorted order so that sums are deterministic.
template <int D, class T, class Fn>
GRANSPH_INLINE void for_each_neighbour(const CellGrid<D, T>& g, const index_t* cell_start, const index_t* cell_end,
                                       const Vec<D, T>* pos, const Vec<D, T>& xa, T support2, Fn&& fn) {
  constexpr std::integral_constant<int, 0> first{};
  constexpr std::integral_constant<int, 1> stride{};
  detail::for_each_neighbour_dispatch(g, cell_start, cell_end, pos, xa, support2, fn, first, stride);
}

/// The same loop shared by a team (lanes.hpp): each lane visits its share of every cell's (or row's) particles, so
/// fn sees each neighbour once per team; the caller sums its partial results with lane_sum. One lane: the loop above.
template <int D, class T, class Fn>
GRANSPH_INLINE void for_each_neighbour(const CellGrid<D, T>& g, const index_t* cell_start, const index_t* cell_end,
                                       const Vec<D, T>* pos, const Vec<D, T>& xa, T support2, const Lanes& lanes,
                                       Fn&& fn) {
  detail::for_each_neighbour_dispatch(g, cell_start, cell_end, pos, xa, support2, fn, lanes.lane, lanes.size);
}

/// The neighbour loop of particle a (a team's share, as above), over its Verlet list when `list` holds one and over
/// the cells otherwise. Both visit the same particles in the same order (ascending sorted index, except where a row
/// wraps around a periodic axis), so one lane gives the same sums to the bit; the list only skips the candidates that
/// were beyond the cell size at the rebuild, and the cell-range lookups.
template <int D, class T, class Fn>
GRANSPH_INLINE void for_each_neighbour_of(const CellGrid<D, T>& g, const index_t* cell_start, const index_t* cell_end,
                                          const NeighbourListView& list, const Vec<D, T>* pos, index_t a, T support2,
                                          const Lanes& lanes, Fn&& fn) {
  const Vec<D, T> xa = pos[a];
  if (list.index) {
    const index_t* row = list.index + static_cast<std::size_t>(a) * list.capacity;
    const index_t count = list.count[a];
    for (index_t k = static_cast<index_t>(lanes.lane); k < count; k += static_cast<index_t>(lanes.size))
      detail::visit_candidate(g, pos, xa, support2, fn, row[k]);
    return;
  }
  detail::for_each_neighbour_dispatch(g, cell_start, cell_end, pos, xa, support2, fn, lanes.lane, lanes.size);
}

/// The Verlet-list loop over particle records that carry their position (`rec[b].x`, a copy of pos[b], as in
/// kernels/pair_state.cuh): each candidate's record is loaded whole, then tested, so a candidate costs the row's index
/// and one record load instead of the position, the test and then the record. Calls fn(b, rec[b], r_ab, r2) for the
/// candidates within the support, the same pairs with the same r as for_each_neighbour_of over the list; a candidate
/// beyond the support (the skin) costs its whole record.
template <int D, class T, class Rec, class Fn>
GRANSPH_INLINE void for_each_listed_record(const CellGrid<D, T>& g, const NeighbourListView& list, const Rec* rec,
                                           const Vec<D, T>& xa, index_t a, T support2, const Lanes& lanes, Fn&& fn) {
  const index_t* row = list.index + static_cast<std::size_t>(a) * list.capacity;
  const index_t count = list.count[a];
  for (index_t k = static_cast<index_t>(lanes.lane); k < count; k += static_cast<index_t>(lanes.size)) {
    const index_t b = row[k];
    const Rec nb = rec[b];
    const Vec<D, T> r = g.displacement(xa, nb.x);
    const T r2 = norm2(r);
    if (r2 < support2) fn(b, nb, r, r2);
  }
}

}  // namespace gransph
