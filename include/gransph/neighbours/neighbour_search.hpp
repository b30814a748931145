/// @file neighbour_search.hpp
/// @brief Deterministic cell-list neighbour search: cell hash, radix sort by (cell, type, id), cell start/end.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "gransph/core/algorithms.hpp"
#include "gransph/neighbours/cell_grid.hpp"

namespace gransph {

/// Builds a grid over [lo, hi] in which `reach` cells (1 or 2) span at least `span` (the support plus skin);
/// `row_ranges` makes the neighbour loops take each row of cells as one particle range (cell_grid.hpp).
/// Non-periodic axes get `reach` extra cells on each side so that particles slightly outside are still binned;
/// periodic axes are divided exactly into n >= 2 reach + 1 cells of their period (fewer would make a cell its own
/// neighbour twice).
template <int D, class T>
CellGrid<D, T> make_cell_grid(const Vec<D, T>& lo, const Vec<D, T>& hi, unsigned periodic_mask, T span,
                              int reach = 1, bool row_ranges = false) {
  if (!(span > T(0))) throw std::invalid_argument("make_cell_grid: the cell size must be positive");
  if (reach != 1 && reach != 2)
    throw std::invalid_argument("make_cell_grid: cells per support must be 1 or 2 (sph.cells_per_support), not " +
                                std::to_string(reach));
  const T min_cell = span / T(reach);
  CellGrid<D, T> g{};
  g.periodic = periodic_mask;
  g.reach = reach;
  g.row_ranges = row_ranges ? 1 : 0;
  for (int a = 0; a < D; ++a) {
    const T L = hi[a] - lo[a];
    if (!(L > T(0))) throw std::invalid_argument("make_cell_grid: empty domain along axis " + std::to_string(a));
    if (g.is_periodic(a)) {
      const int n = static_cast<int>(std::floor(L / min_cell));
      if (n < 2 * reach + 1)
        throw std::invalid_argument("make_cell_grid: periodic axis " + std::to_string(a) + " of length " +
                                    std::to_string(L) + " holds fewer than " + std::to_string(2 * reach + 1) +
                                    " cells of size " + std::to_string(min_cell) +
                                    "; make the domain longer or the kernel smaller");
      g.n[a] = n;
      g.cell[a] = L / T(n);
      g.origin[a] = lo[a];
      g.length[a] = L;
    } else {
      const int n = static_cast<int>(std::ceil(L / min_cell)) + 2 * reach;
      g.n[a] = n;
      g.cell[a] = min_cell;
      g.origin[a] = lo[a] - T(reach) * min_cell;
      g.length[a] = T(n) * min_cell;
    }
  }
  double cells = 1;
  for (int a = 0; a < D; ++a) cells *= g.n[a];
  if (cells > 4.0e9) throw std::invalid_argument("make_cell_grid: more than 2^32 cells; enlarge the cells");
  return g;
}

/// Sort key: cell (high 32 bits), particle type (3 bits), particle id (29 bits). Keys are unique, so the
/// sorted order, and every neighbour sum after it, is the same on every backend and every run.
GRANSPH_INLINE std::uint64_t make_sort_key(index_t cell, unsigned type, index_t id) {
  return (static_cast<std::uint64_t>(cell) << 32) | (static_cast<std::uint64_t>(type & 7u) << 29) |
         static_cast<std::uint64_t>(id & 0x1fffffffu);
}

/// Cell lists over a CellGrid. build() sorts the particles; the caller then gathers every particle field through
/// permutation() (new index i holds old particle permutation()[i]); cell_start/cell_end index the sorted order.
template <int D>
class NeighbourSearch {
 public:
  using Grid = CellGrid<D, real>;

  void configure(const Grid& grid) {
    grid_ = grid;
    cell_start_.resize(grid.cell_count());
    cell_end_.resize(grid.cell_count());
  }
  const Grid& grid() const { return grid_; }

  /// Hashes, sorts and fills the cell table for n particles. `type` and `id` break ties deterministically.
  void build(const Vec<D, real>* pos, const std::uint8_t* type, const index_t* id, index_t n) {
    keys_.resize(n);
    perm_.resize(n);
    std::uint64_t* keys = keys_.data();
    const Grid g = grid_;
    parallel_for("neighbour_hash", n, [=] GRANSPH_HD(index_t i) {
      keys[i] = make_sort_key(g.cell_of(pos[i]), type[i], id[i]);
    });
    iota(perm_.data(), n);
    sort_by_key(keys_.data(), perm_.data(), n);
    fill(cell_start_, kEmptyCell);
    fill(cell_end_, kEmptyCell);
    index_t* start = cell_start_.data();
    index_t* end = cell_end_.data();
    parallel_for("neighbour_cell_ranges", n, [=] GRANSPH_HD(index_t i) {
      const index_t c = static_cast<index_t>(keys[i] >> 32);
      if (i == 0 || static_cast<index_t>(keys[i - 1] >> 32) != c) start[c] = i;
      if (i == n - 1 || static_cast<index_t>(keys[i + 1] >> 32) != c) end[c] = i + 1;
    });
    ++builds_;
  }

  const index_t* permutation() const { return perm_.data(); }
  const index_t* cell_start() const { return cell_start_.data(); }
  const index_t* cell_end() const { return cell_end_.data(); }
  std::uint64_t builds() const { return builds_; }

 private:
  Grid grid_{};
  DeviceBuffer<std::uint64_t> keys_;
  DeviceBuffer<index_t> perm_;
  DeviceBuffer<index_t> cell_start_, cell_end_;
  std::uint64_t builds_ = 0;
};

/// Gathers dst[i] = src[perm[i]] (used to reorder every particle field after a sort).
template <class T>
void gather(const index_t* perm, const T* src, T* dst, index_t n) {
  parallel_for("gather", n, [=] GRANSPH_HD(index_t i) { dst[i] = src[perm[i]]; });
}

}  // namespace gransph
