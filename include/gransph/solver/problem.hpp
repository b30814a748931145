/// @file problem.hpp
/// @brief The problem base class and the engine parameters every problem binary has.
#pragma once

#include <filesystem>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "gransph/params/param_set.hpp"
#include "gransph/solver/fluid_solver.hpp"
#include "gransph/solver/scene.hpp"

namespace gransph {

/// A named point where fields are sampled into the probe series.
template <int D>
struct ProbePoint {
  std::string name;
  Vec<D, real> position;
};

/// Base class of every problem. A concrete problem also provides, for each dimension it supports,
///   template <int D> using features = Features<D, ...>;               // phases, turbulence, dilatancy
///   template <int D> auto build(const ParamSet&) const;               // Scene<D> or GranularScene<D>
///   template <int D> std::vector<ProbePoint<D>> probes(const ParamSet&) const;
///   template <int D, class S> void report(S& solver, const ParamSet&, std::ostream&) const;  // end-of-run summary
/// and the constants `static constexpr bool supports_2d, supports_3d`.
class Problem {
 public:
  virtual ~Problem() = default;
  /// Short name: the binary is gransph_<name>, output goes to out/<name> by default.
  virtual std::string name() const = 0;
  /// One paragraph for --help.
  virtual std::string description() const = 0;
  /// Declares the problem's parameters (with their defaults) on top of the engine's.
  virtual void declare(ParamSet& params) const = 0;
  /// The dimension to run (default: the parameter scene.dim, when declared; else 2).
  virtual int dimension(const ParamSet& params) const {
    return params.contains("scene.dim") ? static_cast<int>(params.integer("scene.dim")) : 2;
  }
  /// Called by the driver once before the loop and after every step (a problem may hide it with its own template,
  /// to move a gate or record its own measurements); `out` is the output folder. Default: nothing.
  template <int D, class S>
  void on_step(S&, const ParamSet&, const std::filesystem::path&) const {}
  /// The earliest time at which on_step acts on the solver or reads its state (a gate event, a measurement time):
  /// the driver advances the solver up to it without calling on_step in between (GranularSolver::advance, which may
  /// launch steps ahead), then calls on_step. A problem that hides on_step must hide this too (run_problem checks
  /// it at compile time); -infinity: after every step. Default (no on_step of its own): never.
  template <int D, class S>
  double next_event(const S&, const ParamSet&) const {
    return std::numeric_limits<double>::infinity();
  }
  /// Called when the run ends (also on a signal), to flush the problem's own series. Default: nothing.
  template <int D, class S>
  void on_finish(S&, const ParamSet&, const std::filesystem::path&) const {}
};

/// True when problem P hides Problem::on_step (or next_event) with its own, for solver S in D dimensions.
template <class P, int D, class S>
constexpr bool has_own_on_step() {
  return !std::is_same_v<decltype(&P::template on_step<D, S>),
                         void (Problem::*)(S&, const ParamSet&, const std::filesystem::path&) const>;
}
template <class P, int D, class S>
constexpr bool has_own_next_event() {
  return !std::is_same_v<decltype(&P::template next_event<D, S>), double (Problem::*)(const S&, const ParamSet&) const>;
}

/// Declares the engine's numerical and output parameters (shared by all problems). `default_wall_no_tension`:
/// the default of wall.no_tension (true for scenes with a free surface, false for closed channels).
void declare_engine_parameters(ParamSet& p, double default_end_time, double default_frame_interval,
                               double default_h_factor = 1.5, bool default_wall_no_tension = true);

/// Declares the fluid parameters with the given defaults.
void declare_fluid_parameters(ParamSet& p, double rho0, double nu, double alpha_av, double delta);

/// Reads the time-step parameters.
Numerics numerics_from(const ParamSet& p);

/// The fewest particles of spacing dp that a periodic axis can hold: three neighbour cells of (1 + sph.cell_skin) 2h
/// with h = sph.h_factor dp.
int fewest_periodic_particles(const ParamSet& p, double dp);
/// Throws std::invalid_argument, naming `key` and the periodic `axis`, when `count` particles of spacing dp are
/// fewer than fewest_periodic_particles() (said here, before make_cell_grid's generic refusal).
void check_periodic_particles(const ParamSet& p, const std::string& key, const char* axis, double count, double dp);

/// Reads kernel, smoothing-length factor and wall model.
KernelType kernel_from(const ParamSet& p);
WallModel wall_model_from(const ParamSet& p);

}  // namespace gransph
