/// @file neighbour_maintenance.hpp
/// @brief When to rebuild the cell lists: a Verlet-style skin with a displacement check.
///
/// Cells are (1 + skin) 2h wide, so a cell list built from the reference positions x_ref still finds every pair
/// closer than the support 2h as long as no particle has moved more than 2h skin from x_ref (the query side uses
/// the current position). The lists (and the particle order) are therefore rebuilt only when the largest
/// displacement since the last build, plus a margin for the positions the next step evaluates at (twice the motion of
/// one step for the midpoint scheme, none for the leapfrog: see configure()), exceeds half that allowance, h skin: the
/// other half is the cells' spare margin. The Verlet lists (neighbour_list.hpp) use all of h skin, since a pair's
/// distance changes by the motion of both particles. The check is one max-reduction that the
/// solvers fuse with their watchdog, so it costs no extra pass or host round trip.
#pragma once

#include <cmath>
#include <exception>
#include <iostream>
#include <vector>

#include "gransph/neighbours/neighbour_list.hpp"
#include "gransph/neighbours/neighbour_search.hpp"
#include "gransph/solver/domain.hpp"

namespace gransph {

/// Keeps the neighbour search and the reference positions of one solver.
template <int D>
class NeighbourMaintenance {
 public:
  /// `every_step` rebuilds before every step (the reference behaviour); otherwise the skin check decides.
  /// `list` also builds a Verlet list at every rebuild (neighbour_list.hpp; not with every-step rebuilds, where
  /// it would be built for one step). `margin_steps`: the rule's margin in steps of the fastest particle's motion
  /// (2 for the midpoint scheme, whose corrector evaluates at half-step positions the check has not seen; 0 for the
  /// leapfrog, which evaluates only at the positions the check has just measured). `wall_rows_fluid_only`: the
  /// walls' rows hold their fluid neighbours only (for solvers in which no pass reads a wall's wall neighbours).
  void configure(const CellGrid<D, real>& grid, real h, double skin, bool every_step, bool list = false,
                 double margin_steps = 2.0, bool wall_rows_fluid_only = false) {
    ns_.configure(grid);
    threshold_ = double(h) * skin;
    margin_steps_ = margin_steps;
    wall_rows_fluid_only_ = wall_rows_fluid_only;
    every_step_ = every_step || !(skin > 0);
    use_list_ = list && !every_step_;
    // the cell size (what the cells guarantee to hold), and a little round-off to spare
    cutoff_ = real(2) * h * real(1.0 + skin) * real(1.00001);
    due_ = true;
    next_known_ = true;
    due_after_ = -1;
  }

  /// True when the next step must rebuild first.
  bool due() const { return due_ || every_step_; }
  /// Makes the next step rebuild (after particles were moved from outside the step, e.g. a gate lifted out).
  void force() {
    due_ = true;
    next_known_ = true;
  }

  /// Sorts the particles of `store` by the cells of their current positions and records those positions.
  template <class Store>
  void rebuild(Store& store) {
    auto v = store.view();
    const index_t n = store.size();
    ns_.build(v.pos, v.type, v.id, n);
    store.reorder(ns_.permutation());
    ref_.copy_from(store.pos);
    build_list(n, store.view().type);
    due_ = false;
  }

  /// Restores the lists of a checkpoint: the cell lists are rebuilt from the saved reference positions (in the
  /// saved particle order, which is their sorted order), so a resumed run makes the same rebuild decisions and
  /// sums in the same order as the uninterrupted one. `due` >= 0: the rebuild decision the checkpoint kept (0 or 1),
  /// taken as it is; -1: none kept (the caller decides from the state).
  template <class Store>
  void restore(Store& store, const std::vector<Vec<D, real>>& reference, int due = -1) {
    const index_t n = store.size();
    next_known_ = true;
    due_after_ = -1;
    if (reference.size() != static_cast<std::size_t>(n)) {
      due_ = true;
      return;
    }
    ref_.upload(reference);
    auto v = store.view();
    ns_.build(ref_.data(), v.type, v.id, n);
    store.reorder(ns_.permutation());
    DeviceBuffer<Vec<D, real>> tmp(n);
    gather(ns_.permutation(), ref_.data(), tmp.data(), n);
    ref_.swap(tmp);
    build_list(n, store.view().type);  // from the reference positions, as the interrupted run built it
    due_ = due > 0;
  }

  /// Decides whether the next step rebuilds, from the largest squared displacement since the last build and the
  /// largest squared speed and time step of the step just made.
  void update(double max_disp2, double max_speed2, double dt) {
    if (every_step_) return;
    const double reach = std::sqrt(max_disp2) + margin_steps_ * std::sqrt(max_speed2) * dt;
    if (!(reach <= threshold_)) due_ = true;  // NaN rebuilds too
  }

  /// As update(), one step late (Numerics::end_check_in_dt): the decision for step n + 2 from the state of step n,
  /// after step n + 1 (of dt `dt` and leapfrog span `span`, dt + the dt before it; dt for the midpoint scheme) was
  /// made from it. The reach adds a bound on step n + 1's motion to the rule's margin, from the largest speed
  /// (either phase) and acceleration of state n: a position moves by at most dt (|u^n| + |u^{n+1} - u^{n-1}| dt /
  /// (2 span)) in the leapfrog (dt |u^{n+1/2}| in the midpoint scheme), and |u^{n+1}| <= |u|max + |a|max span, the
  /// implicit drag only mixing the phases' velocities. Twice (|u|max + |a|max span) dt covers both.
  void update_lagged(double max_disp2, double max_speed2, double max_acc2, double dt, double span) {
    if (every_step_) return;
    const double speed = std::sqrt(max_speed2) + std::sqrt(max_acc2) * span;
    const double reach = std::sqrt(max_disp2) + (2.0 + margin_steps_) * speed * dt;
    if (!(reach <= threshold_)) due_ = true;  // NaN rebuilds too
  }
  /// Numerics::launch_ahead: step n + 1 may be launched before step n's record is read, so the decision for step
  /// n + 2 comes from the record of step n (the end-of-step check of state n - 1, the speeds and accelerations there,
  /// step n's dt and leapfrog span). Its reach bounds the motion of steps n and n + 1 as update_lagged() bounds one
  /// step's, each of dt at most dt_bound (the acoustic limit), with the speed bound widened by two more steps of
  /// acceleration; where step n + 1 rebuilds, only step n + 1's motion counts (the reference is then state n).
  /// `next_launched`: step n + 1 was launched already (this decides the next step to launch); else this decides the
  /// step after the next one (due_after()), and the next one too if it is not decided yet (as update_lagged()).
  void decide_ahead(double max_disp2, double max_speed2, double max_acc2, double dt, double span, double dt_bound,
                    bool next_launched) {
    if (every_step_) return;
    const double speed = std::sqrt(max_speed2) + std::sqrt(max_acc2) * (span + 2.0 * dt_bound);
    auto two_steps = [&](bool rebuilt_between) {
      const double before = rebuilt_between ? 0.0 : std::sqrt(max_disp2) + 2.0 * speed * dt;
      return !(before + (2.0 + margin_steps_) * speed * dt_bound <= threshold_);  // NaN rebuilds too
    };
    if (next_launched) {
      due_ = two_steps(last_rebuilt_);
      next_known_ = true;
      return;
    }
    if (!next_known_) {
      due_ = false;
      update_lagged(max_disp2, max_speed2, max_acc2, dt, span);
      next_known_ = true;
    }
    due_after_ = two_steps(due_) ? 1 : 0;
  }
  /// Numerics::launch_ahead: a step was launched (`rebuilt`: it rebuilt first); the decision for the step after it
  /// becomes the next one (still to be made if due_after() was -1).
  void launched(bool rebuilt) {
    last_rebuilt_ = rebuilt;
    if (every_step_) return;
    due_ = due_after_ == 1;
    next_known_ = due_after_ >= 0;
    due_after_ = -1;
  }
  /// Whether the next step's decision is made (Numerics::launch_ahead: else it waits for the last step's record).
  bool next_decided() const { return every_step_ || next_known_; }
  /// Numerics::launch_ahead: the decision for the step after the next one (1 rebuild, 0 not, -1 not made yet);
  /// saved in checkpoints with due() so that a resumed run decides as the uninterrupted one.
  int due_after() const { return every_step_ ? 1 : due_after_; }
  /// Restores due_after() from a checkpoint (-1: none kept).
  void set_due_after(int d) { due_after_ = d < 0 ? -1 : (d > 0 ? 1 : 0); }
  /// The rebuild threshold h skin [m] (what update() compares the reach with).
  double threshold() const { return threshold_; }

  /// The reference positions (in the current particle order), for checkpoints; empty before the first build.
  std::vector<Vec<D, real>> reference() const { return ref_.download(); }
  const Vec<D, real>* reference_data() const { return ref_.data(); }
  const index_t* cell_start() const { return ns_.cell_start(); }
  const index_t* cell_end() const { return ns_.cell_end(); }
  /// The Verlet lists for the neighbour loops (for_each_neighbour_of); empty (walk the cells) when not in use.
  NeighbourListView list() const { return use_list_ ? list_.view() : NeighbourListView{}; }
  /// True when the lists are in use and a wall's row holds its moving (fluid, mixture) neighbours only.
  bool wall_rows_fluid_only() const { return use_list_ && wall_rows_fluid_only_; }
  /// Row length of the lists (0 when not in use).
  index_t list_capacity() const { return use_list_ ? list_.capacity() : 0; }
  std::uint64_t builds() const { return ns_.builds(); }

 private:
  /// Builds the Verlet lists; if their memory cannot be had (a rebuild that finds longer rows on a full card), the
  /// run goes on walking the cells (the same pairs; on the GPU with teams of lanes the sums differ by round-off).
  void build_list(index_t n, const std::uint8_t* type) {
    if (!use_list_) return;
    try {
      list_.build(ns_.grid(), ns_.cell_start(), ns_.cell_end(), ref_.data(), n, cutoff_,
                  wall_rows_fluid_only_ ? type : nullptr);
    } catch (const std::exception& e) {
#if defined(GRANSPH_BACKEND_CUDA)
      (void)cudaGetLastError();  // a failed cudaMalloc is not sticky: clear it so later launches do not report it
#endif
      list_.release();
      use_list_ = false;
      std::cerr << "warning: no memory for the neighbour lists (" << e.what()
                << "); the neighbour loops walk the cells from now on (sph.neighbour_list false saves it)\n";
    }
  }

  NeighbourSearch<D> ns_;
  NeighbourList<D> list_;
  DeviceBuffer<Vec<D, real>> ref_;
  double threshold_ = 0;
  double margin_steps_ = 2.0;
  bool wall_rows_fluid_only_ = false;
  bool every_step_ = true;
  bool use_list_ = false;
  real cutoff_ = 0;
  bool due_ = true;
  bool next_known_ = true;    // launch-ahead: due_ is decided (else the next record decides it)
  int due_after_ = -1;        // launch-ahead: the decision for the step after the next one (-1: not yet)
  bool last_rebuilt_ = false; // launch-ahead: whether the last step launched rebuilt first
};

/// Squared displacement of particle i from its reference position (minimum image on periodic axes); a device
/// functor term for the solvers' fused end-of-step reductions.
template <int D>
GRANSPH_HD inline double displacement2(const Domain<D>& dom, const Vec<D, real>& x, const Vec<D, real>& ref) {
  return double(norm2(dom.displacement(x, ref)));
}

}  // namespace gransph
