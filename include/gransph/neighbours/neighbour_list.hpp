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
/// when a rebuild finds a fuller row) and slot-major (slot k of particle a at k n + a), so that the threads of a warp
/// write and read neighbouring addresses; a team of lanes builds them, each lane its own slots (FillNeighbourList).
#pragma once

#include "gransph/core/algorithms.hpp"
#include "gransph/core/buffer.hpp"
#include "gransph/neighbours/cell_grid.hpp"

namespace gransph {

namespace detail {
/// Fills the slots of particle a with the particles of the cell walk within `cutoff2` of it (a itself included, as in
/// the walk), shared by a team: lane l writes its j-th candidate to slot l + L j, so that a loop of the same team
/// size reads back exactly its own share of the walk; a lane with fewer candidates than the team's most fills its
/// last slots with kNoNeighbour. Counts all slots, so that a row longer than the capacity is seen.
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
  index_t stride;
  GRANSPH_HD void operator()(index_t a, const Lanes& L) const {
    const index_t lanes = static_cast<index_t>(L.size), lane = static_cast<index_t>(L.lane);
    index_t c = 0;
    for_each_neighbour(grid, cell_start, cell_end, pos, pos[a], cutoff2, L, [&](index_t b, const Vec<D, real>&, real) {
      const index_t slot = lane + lanes * c;
      if (slot < capacity) index[static_cast<std::size_t>(slot) * stride + a] = b;
      ++c;
    });
    const index_t most = L.max(c);
    for (index_t j = c; j < most; ++j) {
      const index_t slot = lane + lanes * j;
      if (slot < capacity) index[static_cast<std::size_t>(slot) * stride + a] = kNoNeighbour;
    }
    if (lane == 0) count[a] = most * lanes;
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
  /// Builds the rows from the cell lists of `grid` (cell_start/end over the sorted positions `pos`) with a team of
  /// `lanes` threads per particle (the team size of the loops that read them; the CPU: one). One max-reduction per
  /// build checks the capacity; a fuller row grows it (with 1/8 to spare) and the build is redone.
  void build(const CellGrid<D, real>& grid, const index_t* cell_start, const index_t* cell_end,
             const Vec<D, real>* pos, index_t n, real cutoff, int lanes = 1) {
    count_.resize(n);
    stride_ = n;
    const real cutoff2 = cutoff * cutoff;
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (index_.size() < static_cast<std::size_t>(n) * capacity_) index_.resize(static_cast<std::size_t>(n) * capacity_);
      parallel_for_lanes("neighbour_list", n, lanes,
                         detail::FillNeighbourList<D>{grid, cell_start, cell_end, pos, cutoff2, index_.data(),
                                                      count_.data(), capacity_, stride_});
      longest_ = static_cast<index_t>(reduce_max<double>(n, detail::RowLength{count_.data()}, 0.0));
      if (longest_ <= capacity_) break;
      capacity_ = longest_ + longest_ / 8 + 4;
    }
  }

  /// Frees the rows (the loops then walk the cells).
  void release() {
    index_.resize(0);
    count_.resize(0);
    capacity_ = 0;
    stride_ = 0;
    longest_ = 0;
  }

  NeighbourListView view() const { return NeighbourListView{index_.data(), count_.data(), capacity_, stride_}; }
  index_t capacity() const { return capacity_; }
  /// Longest row of the last build.
  index_t longest() const { return longest_; }

 private:
  DeviceBuffer<index_t> index_, count_;
  index_t capacity_ = 0;
  index_t stride_ = 0;
  index_t longest_ = 0;
};

}  // namespace gransph
