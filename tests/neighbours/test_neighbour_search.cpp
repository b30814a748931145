// Neighbour search against brute force: random sets in 2D and 3D, periodic and not, with particles exactly on
// cell faces and on the domain edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "gransph/neighbours/neighbour_list.hpp"
#include "gransph/neighbours/neighbour_search.hpp"
#include "gransph/solver/wall_list.hpp"

using namespace gransph;

namespace {

template <int D>
struct Case {
  std::vector<Vec<D, real>> pos;
  Vec<D, real> lo, hi;
  unsigned periodic;
  real support;
  int reach;  ///< cells per support (sph.cells_per_support)
  bool rows = false;  ///< row ranges (sph.row_ranges)
};

/// A particle set on the device with ids 0..n-1, as the solvers hand it to the search.
template <int D>
struct DeviceSet {
  index_t n;
  DeviceBuffer<Vec<D, real>> pos;
  DeviceBuffer<std::uint8_t> type;
  DeviceBuffer<index_t> id;
  DeviceSet(const std::vector<Vec<D, real>>& p, const std::vector<std::uint8_t>& t) : n(static_cast<index_t>(p.size())) {
    std::vector<index_t> ids(n);
    for (index_t i = 0; i < n; ++i) ids[i] = i;
    pos.upload(p);
    type.upload(t);
    id.upload(ids);
  }
  /// Sorts the set into `ns` (configured with its grid).
  void build(NeighbourSearch<D>& ns) const { ns.build(pos.data(), type.data(), id.data(), n); }
};

template <int D>
Case<D> make_case(unsigned seed, unsigned periodic, int n_random, int reach = 1) {
  Case<D> c;
  c.periodic = periodic;
  c.reach = reach;
  c.support = real(0.1);
  for (int a = 0; a < D; ++a) {
    c.lo[a] = real(-0.3);
    c.hi[a] = real(0.5 + 0.1 * a);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n_random; ++i) {
    Vec<D, real> x;
    for (int a = 0; a < D; ++a) x[a] = real(c.lo[a] + u(rng) * (c.hi[a] - c.lo[a]));
    c.pos.push_back(x);
  }
  // Particles exactly on cell faces (multiples of the support from lo) and on the domain edges.
  const auto grid = make_cell_grid<D, real>(c.lo, c.hi, periodic, c.support, reach);
  for (int k = 0; k < 40; ++k) {
    Vec<D, real> x;
    for (int a = 0; a < D; ++a) {
      const int m = static_cast<int>(u(rng) * grid.n[a]);
      x[a] = grid.origin[a] + real(m) * grid.cell[a];
      if (x[a] < c.lo[a]) x[a] = c.lo[a];
      if (x[a] > c.hi[a]) x[a] = c.hi[a];
      if ((periodic >> a) & 1u) x[a] = grid.wrap(x)[a];
    }
    c.pos.push_back(x);
  }
  Vec<D, real> corner = c.lo;
  c.pos.push_back(corner);
  Vec<D, real> far = c.hi;
  for (int a = 0; a < D; ++a)
    if ((periodic >> a) & 1u) far[a] = std::nextafter(c.hi[a], c.lo[a]);
  c.pos.push_back(far);
  // Exact duplicates and pairs exactly one support apart (excluded: the test is r < support).
  c.pos.push_back(c.pos[3]);
  Vec<D, real> shifted = c.pos[5];
  shifted[0] = shifted[0] + c.support;
  if (shifted[0] <= c.hi[0]) c.pos.push_back(shifted);
  return c;
}

/// With skin > 0 the cells are (1 + skin) support wide and, after the build, every particle moves by up to
/// skin * support in a random direction without a rebuild: the stale lists must still find every pair (the
/// guarantee the solvers' skin check relies on, see neighbour_maintenance.hpp).
/// With `list`, the loops read Verlet lists (neighbour_list.hpp) built from the positions before the move, with the
/// cell size as cutoff; then each particle moves at most half that allowance (the skin check's h skin), and the lists
/// must find the same pairs as brute force and, on open axes, in the order of the cell walk.
template <int D>
void check_against_brute_force(Case<D> c, double skin = 0, unsigned seed = 0, bool list = false) {
  const index_t n = static_cast<index_t>(c.pos.size());
  const auto grid = make_cell_grid<D, real>(c.lo, c.hi, c.periodic, real(c.support * (1 + skin)), c.reach, c.rows);
  std::vector<std::uint8_t> type(n);
  for (index_t i = 0; i < n; ++i) type[i] = static_cast<std::uint8_t>(i % 2);
  DeviceSet<D> set(c.pos, type);

  NeighbourSearch<D> ns;
  ns.configure(grid);
  set.build(ns);
  NeighbourList<D> nl;
  if (list) {  // from the sorted reference positions, as NeighbourMaintenance::rebuild
    DeviceBuffer<Vec<D, real>> ref(n);
    gather(ns.permutation(), set.pos.data(), ref.data(), n);
    nl.build(grid, ns.cell_start(), ns.cell_end(), ref.data(), n, real(c.support * (1 + skin)));
    EXPECT_GE(nl.capacity(), nl.longest());
    EXPECT_GT(nl.longest(), index_t(1));
  }
  if (skin > 0) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double reach = 0.999 * skin * double(c.support) * (list ? 0.5 : 1.0);
    for (index_t i = 0; i < n; ++i) {
      Vec<D, double> d;
      double len = 0;
      for (int a = 0; a < D; ++a) {
        d[a] = g(rng);
        len += d[a] * d[a];
      }
      // Half the particles move the whole allowance, the others a random part of it.
      const double r = (i % 2 ? 1.0 : u(rng)) * reach / std::sqrt(len);
      Vec<D, real> x = c.pos[i];
      for (int a = 0; a < D; ++a) x[a] = real(x[a] + r * d[a]);
      c.pos[i] = grid.wrap(x);
    }
    set.pos.upload(c.pos);  // moved, in the original order: the lists are not rebuilt
  }

  // Reorder positions and ids as the solver does.
  DeviceBuffer<Vec<D, real>> spos(n);
  DeviceBuffer<index_t> sid(n);
  gather(ns.permutation(), set.pos.data(), spos.data(), n);
  gather(ns.permutation(), set.id.data(), sid.data(), n);

  // Collect neighbour lists (as original ids) with the production loop, on the backend.
  const index_t max_nb = n;
  DeviceBuffer<index_t> lists(static_cast<std::size_t>(n) * max_nb);
  DeviceBuffer<index_t> counts(n);
  index_t* L = lists.data();
  index_t* C = counts.data();
  const Vec<D, real>* P = spos.data();
  const index_t* S = sid.data();
  const index_t* cs = ns.cell_start();
  const index_t* ce = ns.cell_end();
  const real s2 = c.support * c.support;
  parallel_for("test_collect", n, [=] GRANSPH_HD(index_t a) {
    index_t k = 0;
    for_each_neighbour(grid, cs, ce, P, P[a], s2, [&](index_t b, const Vec<D, real>&, real) {
      L[static_cast<std::size_t>(a) * max_nb + k++] = S[b];
    });
    C[a] = k;
  });
  const auto lh = lists.download();
  const auto ch = counts.download();
  const auto sid_h = sid.download();
  std::vector<index_t> lh_list, ch_list;
  if (list) {
    const NeighbourListView v = nl.view();
    parallel_for("test_collect_list", n, [=] GRANSPH_HD(index_t a) {
      index_t k = 0;
      for_each_neighbour_of(grid, cs, ce, v, P, a, s2, Lanes{}, [&](index_t b, const Vec<D, real>&, real) {
        L[static_cast<std::size_t>(a) * max_nb + k++] = S[b];
      });
      C[a] = k;
    });
    lh_list = lists.download();
    ch_list = counts.download();
    if (c.periodic == 0) {  // open axes: the order of the cell walk, hence the same sums
      EXPECT_EQ(lh_list, lh) << "the lists visit the neighbours in another order than the cell walk";
      EXPECT_EQ(ch_list, ch);
    }
  }
  if (c.rows) {  // row ranges visit the same neighbours in the same order as the per-cell loop (the same sums)
    auto cells = grid;
    cells.row_ranges = 0;
    parallel_for("test_collect_cells", n, [=] GRANSPH_HD(index_t a) {
      index_t k = 0;
      for_each_neighbour(cells, cs, ce, P, P[a], s2, [&](index_t b, const Vec<D, real>&, real) {
        L[static_cast<std::size_t>(a) * max_nb + k++] = S[b];
      });
      C[a] = k;
    });
    EXPECT_EQ(lists.download(), lh) << "row ranges visit the neighbours in another order than the per-cell loop";
    EXPECT_EQ(counts.download(), ch);
  }

  // The sort must be by (cell, type, id): check the keys are strictly increasing.
  std::vector<Vec<D, real>> sp = spos.download();
  for (index_t i = 1; i < n && skin == 0; ++i) {
    const auto k0 = make_sort_key(grid.cell_of(sp[i - 1]), type[sid_h[i - 1]], sid_h[i - 1]);
    const auto k1 = make_sort_key(grid.cell_of(sp[i]), type[sid_h[i]], sid_h[i]);
    ASSERT_LT(k0, k1) << "sorted order is not strictly increasing at " << i;
  }

  std::size_t pairs = 0;
  for (index_t a = 0; a < n; ++a) {
    const index_t ida = sid_h[a];
    std::vector<index_t> got(lh.begin() + static_cast<std::ptrdiff_t>(a) * max_nb,
                             lh.begin() + static_cast<std::ptrdiff_t>(a) * max_nb + ch[a]);
    std::sort(got.begin(), got.end());
    if (list) {
      std::vector<index_t> from_list(lh_list.begin() + static_cast<std::ptrdiff_t>(a) * max_nb,
                                     lh_list.begin() + static_cast<std::ptrdiff_t>(a) * max_nb + ch_list[a]);
      std::sort(from_list.begin(), from_list.end());
      ASSERT_EQ(from_list, got) << "the Verlet list of particle " << ida << " misses or adds a pair";
    }
    std::vector<index_t> want;
    for (index_t b = 0; b < n; ++b) {
      const auto r = grid.displacement(c.pos[ida], c.pos[b]);
      if (norm2(r) < s2) want.push_back(b);
    }
    ASSERT_EQ(got, want) << "neighbour list of particle " << ida << " differs from brute force";
    pairs += want.size();
  }
  EXPECT_GT(pairs, static_cast<std::size_t>(n));  // not only self-pairs
}

/// The rows of a NeighbourList hold, for every particle, the cell walk's candidates within the cutoff in the walk's
/// order, whatever the row's length modulo the chunk the build stores at once (neighbour_list.hpp): the particles
/// cluster towards one corner so that the rows run from a few entries to ~100 and every remainder occurs.
/// With `wall_rows` (NeighbourList::build's wall_types), every third particle is a wall (type 1), and a wall's row
/// must hold the fluid (type 0) candidates of its cell walk only, in the walk's order; the fluid rows keep all.
template <int D>
void check_list_rows(unsigned seed, bool wall_rows = false, int reach = 1, bool row_ranges = false) {
  Case<D> c;
  c.periodic = 0;
  c.reach = 1;
  c.support = real(0.1);
  for (int a = 0; a < D; ++a) {
    c.lo[a] = 0;
    c.hi[a] = 1;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < (D == 2 ? 3000 : 6000); ++i) {
    Vec<D, real> x;
    for (int a = 0; a < D; ++a) x[a] = real(u(rng) * u(rng));  // denser towards the origin
    c.pos.push_back(x);
  }
  const index_t n = static_cast<index_t>(c.pos.size());
  const auto grid = make_cell_grid<D, real>(c.lo, c.hi, 0u, c.support, reach, row_ranges);
  std::vector<std::uint8_t> types(n, 0);
  if (wall_rows)
    for (index_t i = 0; i < n; i += 3) types[i] = 1;
  DeviceSet<D> set(c.pos, types);
  DeviceBuffer<Vec<D, real>> spos(n);
  DeviceBuffer<std::uint8_t> stype(n);
  NeighbourSearch<D> ns;
  ns.configure(grid);
  set.build(ns);
  gather(ns.permutation(), set.pos.data(), spos.data(), n);
  gather(ns.permutation(), set.type.data(), stype.data(), n);
  NeighbourList<D> nl;
  nl.build(grid, ns.cell_start(), ns.cell_end(), spos.data(), n, c.support, wall_rows ? stype.data() : nullptr);
  EXPECT_EQ(nl.capacity() % detail::kListChunk, 0u) << "rows must be whole chunks";
  EXPECT_GE(nl.capacity(), nl.longest());

  const index_t cap = nl.capacity();
  const NeighbourListView v = nl.view();
  DeviceBuffer<index_t> rows(static_cast<std::size_t>(n) * cap), counts(n), walk(static_cast<std::size_t>(n) * cap),
      walk_counts(n);
  index_t* R = rows.data();
  index_t* C = counts.data();
  index_t* W = walk.data();
  index_t* WC = walk_counts.data();
  const index_t* cs = ns.cell_start();
  const index_t* ce = ns.cell_end();
  const Vec<D, real>* P = spos.data();
  const std::uint8_t* T = stype.data();
  const real s2 = c.support * c.support;
  parallel_for("test_list_rows", n, [=] GRANSPH_HD(index_t a) {
    C[a] = v.count[a];
    for (index_t k = 0; k < v.count[a]; ++k)
      R[static_cast<std::size_t>(a) * cap + k] = v.index[static_cast<std::size_t>(a) * v.capacity + k];
    index_t k = 0;
    for_each_neighbour(grid, cs, ce, P, P[a], s2, [&](index_t b, const Vec<D, real>&, real) {
      if (wall_rows && T[a] != 0 && T[b] != 0) return;  // a wall's row: its fluid candidates only
      if (k < cap) W[static_cast<std::size_t>(a) * cap + k] = b;
      ++k;
    });
    WC[a] = k;
  });
  const auto rh = rows.download(), ch = counts.download(), wh = walk.download(), wch = walk_counts.download();
  ASSERT_EQ(ch, wch) << "the row lengths differ from the cell walk's counts";
  std::vector<bool> remainder(detail::kListChunk, false);
  index_t shortest = cap;
  for (index_t a = 0; a < n; ++a) {
    remainder[ch[a] % detail::kListChunk] = true;
    shortest = std::min(shortest, ch[a]);
    for (index_t k = 0; k < ch[a]; ++k)
      ASSERT_EQ(rh[static_cast<std::size_t>(a) * cap + k], wh[static_cast<std::size_t>(a) * cap + k])
          << "row " << a << " entry " << k << " of " << ch[a];
  }
  EXPECT_EQ(std::count(remainder.begin(), remainder.end(), true), static_cast<long>(detail::kListChunk))
      << "not every row length modulo the chunk occurred";
  if (wall_rows) {  // the walls' rows are shorter: about a third of their candidates are gone
    const auto th = stype.download();
    double wall_mean = 0, fluid_mean = 0;
    index_t walls = 0;
    for (index_t a = 0; a < n; ++a) {
      if (th[a] != 0) ++walls, wall_mean += ch[a];
      else fluid_mean += ch[a];
    }
    wall_mean /= walls;
    fluid_mean /= (n - walls);
    EXPECT_LT(wall_mean, 0.8 * fluid_mean) << "the walls' rows still hold their wall neighbours";
  }
  EXPECT_LT(shortest, detail::kListChunk);
  EXPECT_GT(nl.longest(), 4 * detail::kListChunk);
}

}  // namespace

TEST(NeighbourSearch, BruteForce2DOpen) { check_against_brute_force(make_case<2>(1, 0u, 800)); }
TEST(NeighbourSearch, BruteForce2DPeriodicX) { check_against_brute_force(make_case<2>(2, 1u, 800)); }
TEST(NeighbourSearch, BruteForce2DPeriodicXY) { check_against_brute_force(make_case<2>(3, 3u, 800)); }
TEST(NeighbourSearch, BruteForce3DOpen) { check_against_brute_force(make_case<3>(4, 0u, 1500)); }
TEST(NeighbourSearch, BruteForce3DPeriodicXZ) { check_against_brute_force(make_case<3>(5, 5u, 1500)); }
TEST(NeighbourSearch, BruteForce3DPeriodicAll) { check_against_brute_force(make_case<3>(6, 7u, 1500)); }

TEST(NeighbourSearch, SkinKeepsStaleLists2DOpen) { check_against_brute_force(make_case<2>(11, 0u, 800), 0.1, 1); }
TEST(NeighbourSearch, SkinKeepsStaleLists2DPeriodicXY) {
  check_against_brute_force(make_case<2>(12, 3u, 800), 0.25, 2);
}
TEST(NeighbourSearch, SkinKeepsStaleLists3DPeriodicAll) {
  check_against_brute_force(make_case<3>(13, 7u, 1500), 0.1, 3);
}

// Two cells per support (sph.cells_per_support = 2): 5^D half-size cells visited, the same pairs.
TEST(NeighbourSearch, HalfCellsBruteForce2DOpen) { check_against_brute_force(make_case<2>(21, 0u, 800, 2)); }
TEST(NeighbourSearch, HalfCellsBruteForce2DPeriodicXY) { check_against_brute_force(make_case<2>(22, 3u, 800, 2)); }
TEST(NeighbourSearch, HalfCellsBruteForce3DPeriodicXZ) { check_against_brute_force(make_case<3>(23, 5u, 1500, 2)); }
TEST(NeighbourSearch, HalfCellsSkinKeepsStaleLists3DPeriodicAll) {
  check_against_brute_force(make_case<3>(24, 7u, 1500, 2), 0.1, 4);
}
// Row ranges (sph.row_ranges): the same pairs as brute force and the same order as the per-cell loop.
template <int D>
Case<D> with_rows(Case<D> c) {
  c.rows = true;
  return c;
}
/// Adds clusters of particles outside the grid's closed axes, up to ~3 supports beyond the domain (past the grid's
/// extra cells, so the search clamps them into its edge cells): the pruned rows (cell_grid.hpp) must still find
/// their pairs, with each other and with the particles inside.
template <int D>
Case<D> with_outliers(Case<D> c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 24; ++k) {
    Vec<D, real> centre;
    for (int a = 0; a < D; ++a) centre[a] = real(c.lo[a] + u(rng) * (c.hi[a] - c.lo[a]));
    const int a = k % D;
    if ((c.periodic >> a) & 1u) continue;
    const double out = (0.1 + 3.0 * u(rng)) * c.support;
    centre[a] = real(k % 2 ? c.hi[a] + out : c.lo[a] - out);
    for (int m = 0; m < 4; ++m) {
      Vec<D, real> x = centre;
      for (int b = 0; b < D; ++b) x[b] = real(x[b] + (u(rng) - 0.5) * c.support);
      for (int b = 0; b < D; ++b)  // jittered out of a periodic axis's period: the cluster's centre instead
        if (((c.periodic >> b) & 1u) && !(x[b] >= c.lo[b] && x[b] < c.hi[b])) x = centre;
      c.pos.push_back(x);
    }
  }
  return c;
}
TEST(NeighbourSearch, RowRangesWithParticlesOutsideTheGrid2D) {
  check_against_brute_force(with_rows(with_outliers(make_case<2>(36, 0u, 600), 1)));
  check_against_brute_force(with_rows(with_outliers(make_case<2>(37, 2u, 600, 2), 2)));
}
TEST(NeighbourSearch, RowRangesWithParticlesOutsideTheGrid3DHalfCells) {
  check_against_brute_force(with_rows(with_outliers(make_case<3>(38, 0u, 1200, 2), 3)));
  check_against_brute_force(with_rows(with_outliers(make_case<3>(39, 1u, 1200, 2), 4)), 0.1, 11, true);
}
TEST(NeighbourSearch, RowRanges2DOpen) { check_against_brute_force(with_rows(make_case<2>(31, 0u, 800))); }
TEST(NeighbourSearch, RowRanges2DPeriodicXY) { check_against_brute_force(with_rows(make_case<2>(32, 3u, 800))); }
TEST(NeighbourSearch, RowRanges3DPeriodicX) { check_against_brute_force(with_rows(make_case<3>(33, 1u, 1500))); }
TEST(NeighbourSearch, RowRanges3DPeriodicYZHalfCells) {
  check_against_brute_force(with_rows(make_case<3>(34, 6u, 1500, 2)));
}
TEST(NeighbourSearch, RowRangesSkin2DPeriodicX) { check_against_brute_force(with_rows(make_case<2>(35, 1u, 800)), 0.2, 5); }

// Verlet lists (sph.neighbour_list): the same pairs after the particles moved within the skin check's allowance.
TEST(NeighbourSearch, ListSkin2DOpen) { check_against_brute_force(with_rows(make_case<2>(41, 0u, 800)), 0.2, 6, true); }
TEST(NeighbourSearch, ListSkin2DPeriodicXY) {
  check_against_brute_force(with_rows(make_case<2>(42, 3u, 800)), 0.1, 7, true);
}
TEST(NeighbourSearch, ListSkin3DOpenCells) { check_against_brute_force(make_case<3>(43, 0u, 1500), 0.1, 8, true); }
TEST(NeighbourSearch, ListSkin3DPeriodicAllHalfCells) {
  check_against_brute_force(with_rows(make_case<3>(44, 7u, 1500, 2)), 0.1, 9, true);
}
TEST(NeighbourSearch, ListSkin3DOpenHalfCellsRows) {  // the 3D default (two cells per support, rows): same order too
  check_against_brute_force(with_rows(make_case<3>(46, 0u, 1500, 2)), 0.1, 10, true);
}
TEST(NeighbourSearch, ListRowsHoldTheCellWalk2D) { check_list_rows<2>(51); }
TEST(NeighbourSearch, ListRowsHoldTheCellWalk3D) { check_list_rows<3>(52); }
TEST(NeighbourSearch, WallRowsHoldTheirFluidNeighboursOnly2D) { check_list_rows<2>(53, true); }
TEST(NeighbourSearch, WallRowsHoldTheirFluidNeighboursOnly3D) { check_list_rows<3>(54, true); }
TEST(NeighbourSearch, WallRowsHoldTheirFluidNeighboursOnly3DHalfCellsRows) {  // the 3D default: the same order
  check_list_rows<3>(55, true, 2, true);
}
TEST(NeighbourSearch, ListWithoutSkin2DPeriodicX) { check_against_brute_force(make_case<2>(45, 1u, 800), 0, 0, true); }

TEST(NeighbourSearch, HalfCellsNeedFivePeriodicCellsAndReachOneOrTwo) {
  Vec<2, real> lo{{0, 0}}, hi{{real(0.24), 1}};  // 4 cells of 0.06 >= 0.05: too few for reach 2
  EXPECT_THROW((make_cell_grid<2, real>(lo, hi, 1u, real(0.1), 2)), std::invalid_argument);
  hi[0] = real(0.26);  // 5 cells of 0.052
  EXPECT_NO_THROW((make_cell_grid<2, real>(lo, hi, 1u, real(0.1), 2)));
  EXPECT_THROW((make_cell_grid<2, real>(lo, hi, 1u, real(0.1), 3)), std::invalid_argument);
}

TEST(NeighbourSearch, RejectsPeriodicAxisWithFewerThanThreeCells) {
  Vec<2, real> lo{{0, 0}}, hi{{real(0.25), 1}};
  EXPECT_THROW((make_cell_grid<2, real>(lo, hi, 1u, real(0.1))), std::invalid_argument);
}

TEST(NeighbourSearch, SortIsDeterministic) {
  auto c = make_case<2>(9, 1u, 500);
  const index_t n = static_cast<index_t>(c.pos.size());
  const auto grid = make_cell_grid<2, real>(c.lo, c.hi, c.periodic, c.support);
  DeviceSet<2> set(c.pos, std::vector<std::uint8_t>(n, 0));
  NeighbourSearch<2> a, b;
  a.configure(grid);
  b.configure(grid);
  set.build(a);
  set.build(b);
  DeviceBuffer<index_t> pa(n), pb(n);
  gather(a.permutation(), set.id.data(), pa.data(), n);
  gather(b.permutation(), set.id.data(), pb.data(), n);
  EXPECT_EQ(pa.download(), pb.download());
}

namespace {
// A functor, not a lambda: nvcc refuses extended device lambdas inside a TEST body.
struct CopyIndices {
  const index_t* src;
  index_t* dst;
  GRANSPH_HD void operator()(index_t i) const { dst[i] = src[i]; }
};
}  // namespace

// The wall list (solver/wall_list.hpp): the indices of the wall particles in the current order, increasing; a count
// other than the configured one is a logic error (walls are never created or destroyed).
TEST(WallList, IndicesOfTheWallsInOrder) {
  const std::uint8_t f = static_cast<std::uint8_t>(ParticleType::fluid), w = static_cast<std::uint8_t>(ParticleType::wall);
  DeviceBuffer<std::uint8_t> type;
  type.upload(std::vector<std::uint8_t>{f, w, w, f, f, w, f});
  WallList walls;
  walls.configure(3);
  walls.update(type.data(), 7);
  ASSERT_EQ(walls.size(), 3u);
  DeviceBuffer<index_t> copy(3);
  parallel_for("copy_wall_list", 3, CopyIndices{walls.data(), copy.data()});
  EXPECT_EQ(copy.download(), (std::vector<index_t>{1, 2, 5}));
  WallList wrong;
  wrong.configure(2);
  EXPECT_THROW(wrong.update(type.data(), 7), std::logic_error);
  WallList none;  // no walls: nothing allocated, nothing launched
  none.configure(0);
  none.update(type.data(), 7);
  EXPECT_EQ(none.size(), 0u);
}
