/// @file neighbour_list.hpp
/// @brief Verlet neighbour lists built from the cell lists at every rebuild (sph.neighbour_list).
///
/// Between two rebuilds no particle moves more than h skin from its reference position (the displacement check of
/// neighbour_maintenance.hpp), so every pair closer than the support 2h now was closer than 2h + 2h skin, the cell
/// size, at the rebuild (the rule's margin for a step is 2 |u|max dt of the step before: a particle that moves more
/// than twice as far in the next step can overshoot h skin a little, and a pair it misses then lies at the edge of
/// the support, where the kernel is ~0; docs/numerics.md). The list keeps, per particle, those candidates of the cell walk, in its order; the force
/// passes then read one index per candidate instead of walking 3^D (or 5^D) cells, and test ~(1.1)^D x the kernel's
/// neighbours instead of the cells' 3^D/(pi or 4 pi/3) x as many. The rows are fixed length (the capacity, grown
/// when a rebuild finds a fuller row), particle-major, so a team's lanes read consecutive entries.
#pragma once

#include <cstdint>

#include "gransph/core/algorithms.hpp"
#include "gransph/core/buffer.hpp"
#include "gransph/neighbours/cell_grid.hpp"

namespace gransph {

namespace detail {
/// Entries a row is written in: the build holds them in registers and stores them as one 32 B sector (two 16 B
/// stores on the GPU). One 4 B store per entry left each warp store touching 32 rows' lines with a partial sector,
/// which made the build cost ~3x a force pass in 3D (docs/performance.md, session 13). Rows are a multiple long.
constexpr index_t kListChunk = 8;

/// Calls fn(b, r, r2) for the candidates of type 0 (the moving particles) within `cutoff2` of xa, cell by cell in the
/// order of the cell walk (the row ranges visit the same cells in the same order). The sort key (cell, type, id) puts
/// a cell's moving particles before its walls, so each cell's loop stops at its first wall, and a cell that starts
/// with one costs a table and a type load: a wall far from the water walks no candidate at all.
template <int D, class Fn>
GRANSPH_INLINE void for_each_moving_candidate(const CellGrid<D, real>& g, const index_t* cell_start,
                                              const index_t* cell_end, const std::uint8_t* type,
                                              const Vec<D, real>* pos, const Vec<D, real>& xa, real cutoff2, Fn& fn) {
  int ca[D];
  for (int a = 0; a < D; ++a) ca[a] = g.coord(xa[a], a);
  auto moving = [&](index_t s, index_t e) {
    for (index_t b = s; b < e && type[b] == 0; ++b) visit_candidate(g, pos, xa, cutoff2, fn, b);
  };
  if (g.reach == 2) for_each_cell_around<2>(g, cell_start, cell_end, ca, moving);
  else for_each_cell_around<1>(g, cell_start, cell_end, ca, moving);
}

/// Fills row a with the particles of the cell walk within `cutoff2` of particle a (a itself included, as in the
/// walk); counts all of them, so that a row longer than the capacity (a multiple of kListChunk) is seen.
/// With `wall_types`, the row of a particle whose type is not 0 (a wall) keeps only the candidates of type 0 (the
/// moving particles), in the same order, and its walk skips the rest (for_each_moving_candidate).
template <int D>
struct FillNeighbourList {
  CellGrid<D, real> grid;
  const index_t* cell_start;
  const index_t* cell_end;
  const Vec<D, real>* pos;
  real cutoff2;
  index_t* index;
  index_t* count;
  index_t capacity;
  const std::uint8_t* wall_types = nullptr;  ///< the particle types, or null: every row keeps every candidate
  GRANSPH_HD void operator()(index_t a) const {
    index_t c = 0;
    index_t* row = index + static_cast<std::size_t>(a) * capacity;
    // The last kListChunk entries, newest in e7: a shift instead of an indexed write keeps them in registers.
    index_t e0 = 0, e1 = 0, e2 = 0, e3 = 0, e4 = 0, e5 = 0, e6 = 0, e7 = 0;
    auto keep = [&](index_t b, const Vec<D, real>&, real) {
      e0 = e1; e1 = e2; e2 = e3; e3 = e4; e4 = e5; e5 = e6; e6 = e7; e7 = b;
      ++c;
      if (c % kListChunk == 0 && c <= capacity) store_chunk(row + (c - kListChunk), e0, e1, e2, e3, e4, e5, e6, e7);
    };
    if (wall_types && wall_types[a] != 0) {
      for_each_moving_candidate(grid, cell_start, cell_end, wall_types, pos, pos[a], cutoff2, keep);
    } else {
      for_each_neighbour(grid, cell_start, cell_end, pos, pos[a], cutoff2, keep);
    }
    // The partial chunk at the end: its r entries are the newest r, written newest (e7) first, shifting down.
    const index_t r = c % kListChunk;
    if (c <= capacity) {
      for (index_t k = r; k-- > 0;) {
        row[c - r + k] = e7;
        e7 = e6; e6 = e5; e5 = e4; e4 = e3; e3 = e2; e2 = e1; e1 = e0;
      }
    }
    count[a] = c;
  }
  static GRANSPH_INLINE void store_chunk(index_t* p, index_t e0, index_t e1, index_t e2, index_t e3, index_t e4,
                                         index_t e5, index_t e6, index_t e7) {
#ifdef __CUDA_ARCH__
    // Rows start at multiples of kListChunk entries of a cudaMalloc'd buffer: 32 B aligned.
    reinterpret_cast<uint4*>(p)[0] = make_uint4(e0, e1, e2, e3);
    reinterpret_cast<uint4*>(p)[1] = make_uint4(e4, e5, e6, e7);
#else
    p[0] = e0; p[1] = e1; p[2] = e2; p[3] = e3; p[4] = e4; p[5] = e5; p[6] = e6; p[7] = e7;
#endif
  }
};
struct RowLength {
  const index_t* count;
  GRANSPH_HD double operator()(index_t i) const { return double(count[i]); }
};
}  // namespace detail

/// The neighbour lists of one (sub)domain's particles, in their sorted order.
template <int D>
class NeighbourList {
 public:
  /// Builds the rows from the cell lists of `grid` (cell_start/end over the sorted positions `pos`). One
  /// max-reduction per build checks the capacity; a fuller row grows it (with 1/8 to spare, rounded up to a whole
  /// chunk) and the build is redone. With `wall_types` (the particle types, 0 = moving), the rows of the walls
  /// (type != 0) hold their moving neighbours only: for solvers in which no pass reads a wall's wall neighbours.
  void build(const CellGrid<D, real>& grid, const index_t* cell_start, const index_t* cell_end,
             const Vec<D, real>* pos, index_t n, real cutoff, const std::uint8_t* wall_types = nullptr) {
    count_.resize(n);
    const real cutoff2 = cutoff * cutoff;
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (index_.size() < static_cast<std::size_t>(n) * capacity_) index_.resize(static_cast<std::size_t>(n) * capacity_);
      parallel_for("neighbour_list", n,
                   detail::FillNeighbourList<D>{grid, cell_start, cell_end, pos, cutoff2, index_.data(), count_.data(),
                                                capacity_, wall_types});
      longest_ = static_cast<index_t>(reduce_max<double>(n, detail::RowLength{count_.data()}, 0.0));
      if (longest_ <= capacity_) break;
      capacity_ = (longest_ + longest_ / 8 + 4 + detail::kListChunk - 1) / detail::kListChunk * detail::kListChunk;
    }
  }

  /// Frees the rows (the loops then walk the cells).
  void release() {
    index_.resize(0);
    count_.resize(0);
    capacity_ = 0;
    longest_ = 0;
  }

  NeighbourListView view() const { return NeighbourListView{index_.data(), count_.data(), capacity_}; }
  index_t capacity() const { return capacity_; }
  /// Longest row of the last build.
  index_t longest() const { return longest_; }

 private:
  DeviceBuffer<index_t> index_, count_;
  index_t capacity_ = 0;
  index_t longest_ = 0;
};

}  // namespace gransph
