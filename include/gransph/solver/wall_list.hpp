/// @file wall_list.hpp
/// @brief The indices of the wall particles in the current (sorted) particle order.
///
/// The wall passes (Adami extrapolation of pressure and ghost velocities) concern a few per cent of the particles.
/// Launched over all particles, the warps that hold one wall among fluid particles run the whole neighbour loop for
/// it; launched over this list, each wall gets a team of lanes of its own (lanes.hpp). The list is rebuilt whenever
/// the particles are reordered (a neighbour rebuild or a restore), which is the only time wall indices change.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "gransph/core/algorithms.hpp"
#include "gransph/solver/particles.hpp"

namespace gransph {

class WallList {
 public:
  /// Predicate of copy_indices_if: particle i is a wall.
  struct IsWall {
    const std::uint8_t* type;
    GRANSPH_HD bool operator()(index_t i) const { return type[i] == static_cast<std::uint8_t>(ParticleType::wall); }
  };

  /// Sizes the list for `walls` wall particles (their number never changes; 0: no list is kept).
  void configure(index_t walls) {
    walls_ = walls;
    list_.resize(walls);
  }
  /// Recomputes the list from the particle types of the current order.
  void update(const std::uint8_t* type, index_t n) {
    if (walls_ == 0) return;
    const index_t found = copy_indices_if(n, IsWall{type}, list_.data());
    if (found != walls_)
      throw std::logic_error("wall list: " + std::to_string(found) + " wall particles, expected " +
                             std::to_string(walls_));
  }
  const index_t* data() const { return list_.data(); }
  index_t size() const { return walls_; }

 private:
  DeviceBuffer<index_t> list_;
  index_t walls_ = 0;
};

/// Number of wall particles among host-side particle types.
inline index_t count_walls(const std::vector<std::uint8_t>& type) {
  index_t w = 0;
  for (auto t : type) w += t == static_cast<std::uint8_t>(ParticleType::wall) ? 1 : 0;
  return w;
}

/// Runs f(list[k], lanes) for k in [0, count) with a team of `lanes` threads per entry (CPU: one lane).
template <class F>
struct OnIndexList {
  const index_t* list;
  F f;
  GRANSPH_HD void operator()(index_t k, const Lanes& L) const { f(list[k], L); }
};
template <class F>
void parallel_for_list(const char* name, const index_t* list, index_t count, int lanes, const F& f) {
  parallel_for_lanes(name, count, lanes, OnIndexList<F>{list, f});
}

/// Measured defaults (docs/performance.md, "Fast path, steps 3 and 4" and session 18, H100): lanes per particle of the
/// mixture and fluid passes for n particles in `dim` dimensions. 2D: 4 at 27.8 k, 2 at 108 k were the fastest. 3D
/// (~256 neighbours): 4 at 1.38 M since the lists and records (3.318 against 3.390 ms/step with 2 lanes, session 18;
/// 2 had been fastest in session 5). 1 beyond the measured sizes.
inline int auto_lanes(index_t n, int dim) {
  if (n >= 2097152u) return 1;
  return dim == 3 || n < 65536u ? 4 : 2;
}
/// Granular scenes' lanes: in 2D with the leapfrog, measured on the H100 (session 23, docs/performance.md: the loose
/// column at 27.8 k, 55 k, 108 k and 221 k particles), 2 below 65 536 particles and 1 above with the lagged strain
/// rate (whose rates pass, at 106 registers, loses 11 % at 108 k with a second lane, which must also sum the strain
/// rates), 2 below 131 072 and 1 above without it; 4 lanes were slower than 2 at every size. Otherwise (the midpoint
/// scheme, 3D: not measured again) auto_lanes' 2D rule, which the 3D two-phase slab confirmed (session 19).
inline int auto_granular_lanes(index_t n, int dim, bool leapfrog, bool lagged_strain) {
  if (dim == 2 && leapfrog) return n < (lagged_strain ? 65536u : 131072u) ? 2 : 1;
  return auto_lanes(n, 2);
}
/// Whether the wall passes run over the wall list: it paid where walls are a few per cent of the particles (the 2D
/// collapse) and cost 3.6 % where they are 40 % (SPHERIC's tank shell).
inline bool auto_wall_list(index_t n, index_t walls) { return 4ull * walls <= n; }
/// Replaces the "auto" choices of the GPU teams (Numerics::lanes 0, Numerics::wall_list -1) by the measured
/// defaults for n particles of which `walls` are walls.
template <class Num>
void resolve_teams(Num& num, index_t n, index_t walls, int dim) {
  if (num.lanes <= 0) num.lanes = auto_lanes(n, dim);
  if (num.wall_list < 0) num.wall_list = auto_wall_list(n, walls) ? 1 : 0;
}

/// Runs a wall pass f(a, lanes) (which must skip non-wall particles itself) over the wall list with
/// numerics.wall_lanes lanes each, or, with numerics.wall_list off, over all n particles with one lane (the
/// reference for benchmarks).
template <class Num, class F>
void for_walls(const WallList& walls, const Num& numerics, index_t n, const char* name, const F& f) {
  if (numerics.wall_list > 0) parallel_for_list(name, walls.data(), walls.size(), numerics.wall_lanes, f);
  else parallel_for_lanes(name, n, 1, f);
}

}  // namespace gransph
