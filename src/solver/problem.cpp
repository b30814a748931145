#include "gransph/solver/problem.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gransph/core/lanes.hpp"

namespace gransph {

void declare_engine_parameters(ParamSet& p, double default_end_time, double default_frame_interval,
                               double default_h_factor, bool default_wall_no_tension) {
  p.add_real("time.end", default_end_time, "s", "simulated time at which the run stops", 0.0);
  p.add_int("time.max_steps", 0, "-", "stop after this many steps (0: no limit); for benchmarks and comparisons", 0);
  p.add_real("time.fixed_dt", 0.0, "s", "fixed time step; 0 = adaptive (acoustic, force and viscous limits)", 0.0);
  p.add_real("time.cfl", 0.25, "-", "acoustic CFL number: dt <= cfl h / (c0 + |u|max)", 1e-6, 2.0);
  p.add_real("time.cfl_force", 0.25, "-", "force limit: dt <= cfl_force sqrt(h / |a|max)", 1e-6, 2.0);
  p.add_real("time.cfl_viscous", 0.125, "-", "viscous limit: dt <= cfl_viscous h^2 / nu", 1e-6, 2.0);
  p.add_int("time.fixed_dt_check_interval", 16, "-",
            "with time.fixed_dt: steps between evaluations of the adaptive limit, which is then only reported "
            "(dt_adaptive in the series); 1 = every step",
            1);
  p.add_string("time.integrator", "midpoint",
               "time integration: midpoint (predictor-corrector, two rates evaluations per step) or verlet (leapfrog "
               "with the dissipative terms lagged one step: one evaluation per step; granular scenes with the explicit "
               "viscous schemes only; see docs/numerics.md)",
               {"midpoint", "verlet"});
  p.add_int("time.verlet_euler_interval", 0, "-",
            "with time.integrator = verlet: a forward Euler step at every step number that is a multiple of this "
            "(and at the start of a run without the leapfrog's earlier level), which re-couples its two parity "
            "chains; 0 = by scene: 40 single-phase, 4 granular (docs/numerics.md)",
            0);
  p.add_string("time.lagged_strain", "auto",
               "granular scenes with time.integrator = verlet: the closures (p_s, mu(I_m), viscosities) take the strain "
               "rates the last step's rates pass summed, so the strain pass's neighbour walk runs only at the first "
               "step (faster; changes the closures by O(dt); see docs/numerics.md): on, off, or auto = on with the "
               "granular leapfrog",
               {"auto", "on", "off"});
  p.add_real("time.dt_min", 1e-12, "s", "the run stops with an error if the adaptive dt falls below this", 0.0);
  p.add_real("sph.h_factor", default_h_factor, "-", "smoothing length h = h_factor * particle spacing (support 2h)", 0.5, 4.0);
  p.add_string("sph.kernel", "wendland", "smoothing kernel", {"wendland", "cubic"});
  p.add_real("sph.cell_skin", 0.1, "-",
             "neighbour cells are (1 + skin) 2h wide; the lists are rebuilt when a particle has moved h skin", 0.0, 1.0);
  p.add_int("sph.cells_per_support", 0, "-",
            "neighbour cells per kernel support (plus skin): 1 visits 3^D cells, 2 visits 5^D half-size cells "
            "(fewer distance checks, more cell lookups); 0 = by dimension: 2 in 3D, 1 in 2D (see docs/performance.md)",
            0, 2);
  p.add_bool("sph.row_ranges", true,
             "neighbour loops take each row of 2R + 1 cells as one particle range (same pairs, same order, fewer "
             "inner loops: -4 to -14 % per step on the H100, see docs/performance.md)");
  p.add_bool("sph.neighbour_list", true,
             "neighbour loops read a Verlet list per particle, built at every rebuild of the cell lists, instead of "
             "walking the cells (same pairs; one index per candidate within the cell size; 4 B per particle per list "
             "entry; see docs/performance.md)");
  p.add_real("sph.skin_margin", -1.0, "steps",
             "the neighbour rebuild rule's margin, in steps of the fastest particle's motion: a rebuild when the largest "
             "displacement plus this many times |u|max dt exceeds h skin; -1 = by the integrator (2 for midpoint, whose "
             "corrector evaluates at half-step positions; 0 for verlet, which evaluates only where the check measured; "
             "see docs/numerics.md)",
             -1.0, 8.0);
  p.add_bool("sph.wall_rows_fluid_only", true,
             "with the neighbour lists, a wall's row holds its fluid (mixture) neighbours only (only the wall passes "
             "read a wall's row, and they skip wall neighbours: same pairs, same order; shorter wall rows, empty ones "
             "away from the water)");
  p.add_bool("gpu.dt_on_device", true,
             "choose the time step on the device and read it back with the end-of-step check, in one copy (one host "
             "round trip per step instead of two; the same dt; see docs/performance.md)");
  p.add_bool("gpu.fused_end_reduction", false,
             "with gpu.dt_on_device: run the end-of-step check (watchdog, neighbour skin, largest speeds) inside the "
             "update's kernel instead of as a pass of its own (the same values; see docs/performance.md)");
  p.add_bool("gpu.end_check_in_dt", true,
             "granular scenes, with gpu.dt_on_device: run the end-of-step check (watchdog, neighbour skin) of each step "
             "inside the next step's dt reduction, one pass per step fewer (the same dt; a failure still stops the run "
             "at the step that made it; the rebuild decision comes one step later with that step's motion added; not "
             "with gpu.fused_end_reduction or a fixed dt checked every few steps; see docs/performance.md)");
  p.add_bool("gpu.launch_ahead", true,
             "granular scenes, with gpu.end_check_in_dt: launch each step before the record of the step before is "
             "read back, between the run loop's outputs and the problem's own events, so the GPU does not wait for "
             "the host (the rebuild decision then comes two steps late, with two steps' motion added: a few more "
             "rebuilds; the same bits whether or not a step was launched early; see docs/performance.md)");
  p.add_int("gpu.lanes", 0, "-",
            "GPU threads per particle in the neighbour loops (1, 2, 4 ... 32: a team shares the loop; 0 = by size: 4 "
            "below 65 536 particles, 2 below 2 097 152 (3D: 4), else 1; ignored on the CPU; see docs/performance.md)",
            0, 32);
  p.add_int("gpu.wall_lanes", 8, "-",
            "GPU threads per wall particle in the wall passes over the wall list (1, 2, 4 ... 32; ignored on the CPU)",
            1, 32);
  p.add_string("gpu.wall_list", "auto",
               "run the wall passes over a list of the wall particles: on, off (over all particles, the reference) or "
               "auto (on when walls are at most a quarter of the particles)",
               {"auto", "on", "off"});
  p.add_bool("gpu.pair_records", true,
             "pack what the neighbour loops read of a neighbour (mass, density, pressure, velocity; two-phase: also "
             "phi_s and the solid velocity) into one record per particle, loaded whole (same results; also used on "
             "the CPU; see docs/performance.md)");
  p.add_string("sph.rebuild", "skin",
               "when to rebuild the neighbour lists: skin (displacement check) or always (every step)", {"skin", "always"});
  p.add_string("wall.model", "adami", "wall treatment: adami (dummy particles, Adami et al. 2012) or dynamic",
               {"adami", "dynamic"});
  p.add_bool("wall.no_tension", default_wall_no_tension,
             "Adami walls: floor the extrapolated fluid pressure of a wall particle at the background pressure, so that "
             "wall particles above a free surface do not pull the water up the wall (on for open tanks; off in closed "
             "channels, where it would only bias low pressures; see docs/model.md)");
  p.add_real("output.frame_interval", default_frame_interval, "s", "simulated time between frames; 0 = none", 0.0);
  p.add_real("output.probe_interval", default_frame_interval / 10, "s", "simulated time between probe samples", 0.0);
  p.add_real("output.checkpoint_interval", default_end_time / 4, "s",
             "simulated time between checkpoints; 0 = only at the end", 0.0);
  p.add_real("output.progress_interval", 2.0, "s (wall)", "wall-clock seconds between progress lines", 0.0);
}

void declare_fluid_parameters(ParamSet& p, double rho0, double nu, double alpha_av, double delta) {
  p.add_real("fluid.rho0", rho0, "kg/m^3", "reference density", 1e-6);
  p.add_real("fluid.nu", nu, "m^2/s", "laminar kinematic viscosity", 0.0);
  p.add_real("fluid.gamma", 7.0, "-", "Tait exponent (xi)", 1.0, 10.0);
  p.add_real("fluid.alpha_av", alpha_av, "-", "Monaghan artificial viscosity coefficient (0: off)", 0.0, 10.0);
  p.add_real("fluid.delta", delta, "-", "delta-SPH density diffusion coefficient (0: off)", 0.0, 1.0);
  p.add_bool("fluid.delta_hydrostatic", true, "remove the hydrostatic part from the density diffusion");
}

Numerics numerics_from(const ParamSet& p) {
  Numerics n;
  n.cfl_acoustic = p.real("time.cfl");
  n.cfl_force = p.real("time.cfl_force");
  n.cfl_viscous = p.real("time.cfl_viscous");
  n.fixed_dt = p.real("time.fixed_dt");
  n.dt_min = p.real("time.dt_min");
  n.cell_skin = p.real("sph.cell_skin");
  n.rebuild_every_step = p.string("sph.rebuild") == "always";
  n.cells_per_support = static_cast<int>(p.integer("sph.cells_per_support"));
  n.row_ranges = p.boolean("sph.row_ranges");
  n.neighbour_list = p.boolean("sph.neighbour_list");
  n.skin_margin_steps = p.real("sph.skin_margin");
  if (n.skin_margin_steps < 0 && n.skin_margin_steps != -1.0)
    throw std::invalid_argument("sph.skin_margin = " + std::to_string(n.skin_margin_steps) +
                                ": the margin is a number of steps >= 0, or -1 for the integrator's default");
  n.wall_rows_fluid_only = p.boolean("sph.wall_rows_fluid_only");
  n.wall_no_tension = p.boolean("wall.no_tension");
  n.fixed_dt_check_interval = static_cast<int>(p.integer("time.fixed_dt_check_interval"));
  n.integrator = p.string("time.integrator") == "verlet" ? TimeIntegrator::verlet : TimeIntegrator::midpoint;
  n.verlet_euler_interval = static_cast<int>(p.integer("time.verlet_euler_interval"));
  const std::string ls = p.string("time.lagged_strain");
  n.lagged_strain = ls == "auto" ? -1 : (ls == "on" ? 1 : 0);
  n.lanes = static_cast<int>(p.integer("gpu.lanes"));
  n.wall_lanes = static_cast<int>(p.integer("gpu.wall_lanes"));
  const std::string wl = p.string("gpu.wall_list");
  n.wall_list = wl == "auto" ? -1 : (wl == "on" ? 1 : 0);
  n.pair_records = p.boolean("gpu.pair_records");
  n.dt_on_device = p.boolean("gpu.dt_on_device");
  n.fused_end_reduction = p.boolean("gpu.fused_end_reduction");
  n.end_check_in_dt = p.boolean("gpu.end_check_in_dt");
  n.launch_ahead = p.boolean("gpu.launch_ahead");
  auto check_lanes = [](const char* key, int value, bool zero_is_auto) {
    if (zero_is_auto && value == 0) return;
    if (!valid_lane_count(value))
      throw std::invalid_argument(std::string(key) + " = " + std::to_string(value) +
                                  ": threads per particle must be a power of two (1, 2, 4, 8, 16 or 32)" +
                                  (zero_is_auto ? ", or 0 for the size-based default" : ""));
  };
  check_lanes("gpu.lanes", n.lanes, true);
  check_lanes("gpu.wall_lanes", n.wall_lanes, false);
  return n;
}

namespace {
double periodic_cell(const ParamSet& p, double dp) {
  return 2 * p.real("sph.h_factor") * dp * (1 + p.real("sph.cell_skin"));
}
}  // namespace

int fewest_periodic_particles(const ParamSet& p, double dp) {
  return static_cast<int>(std::ceil(3 * periodic_cell(p, dp) / dp));
}

void check_periodic_particles(const ParamSet& p, const std::string& key, const char* axis, double count, double dp) {
  const double cell = periodic_cell(p, dp);
  if (count * dp < 3 * cell)
    throw std::invalid_argument(key + " = " + std::to_string(static_cast<long long>(count)) + " is too few: the periodic " +
                                axis + " axis must hold 3 neighbour cells of (1 + sph.cell_skin) 2h = " +
                                std::to_string(cell) + " m, i.e. " + key + " >= " +
                                std::to_string(fewest_periodic_particles(p, dp)));
}

KernelType kernel_from(const ParamSet& p) {
  return p.string("sph.kernel") == "cubic" ? KernelType::cubic_spline : KernelType::wendland_c2;
}

WallModel wall_model_from(const ParamSet& p) {
  return p.string("wall.model") == "dynamic" ? WallModel::dynamic : WallModel::adami;
}

}  // namespace gransph
