/// @file column_collapse_problem.hpp
/// @brief The submerged column collapse binary: parameters, the gate, and the measurements of issue #5 written
/// during the run (collapse.h5/.csv: front, height at the left wall, excess pore pressure and phi_s at Point A,
/// kinetic energy of each phase; profile_t*.csv: the granular surface at chosen times).
#pragma once

#include <cstdio>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>

#include "column_collapse_scene.hpp"
#include "gransph/io/atomic_file.hpp"
#include "gransph/io/series_writer.hpp"
#include "gransph/solver/deferred_check.hpp"
#include "gransph/solver/granular_parameters.hpp"
#include "gransph/solver/problem.hpp"

namespace gransph::problems {

class ColumnCollapseProblem : public Problem {
 public:
  static constexpr bool supports_2d = true;
  static constexpr bool supports_3d = true;  // a slab of the flume, periodic across its width (scene.dim 3)
  /// Two-phase with Smagorinsky turbulence and dilatancy (set turbulence.Cs = 0 or dilatancy.c1K = 0 at run time to
  /// switch them off; the compiled kernels keep the terms).
  template <int D>
  using features = Features<D, Phases::two_phase, true, true>;

  std::string name() const override { return "column_collapse"; }
  std::string description() const override {
    return "Submerged granular column collapse (Rondon et al. 2011; the paper's section 5), loose or dense "
           "(scene.configuration). The excess pore pressure and phi_s at Point A, the front position and the height "
           "at the left wall are written to collapse.h5/.csv. 2D, or with scene.dim 3 a slab of the flume, periodic "
           "across its width (y; z up).";
  }

  void declare(ParamSet& p) const override {
    const auto c = ColumnCollapseConfig::paper("loose");
    declare_engine_parameters(p, 4.0, 0.1);
    p.add_string("scene.configuration", "loose",
                 "loose (h 4.8 cm, mean phi_s 0.550) or dense (h 4.2 cm, mean phi_s 0.599); sets scene.column_height, "
                 "scene.mean_phi and granular.chi unless they are given. water: the flume's water at rest with no "
                 "column (the same walls and free surface), to see whether the water alone stays at rest",
                 {"loose", "dense", "water"});
    declare_granular_parameters(p, c.material, true);
    p.add_real("scene.flume_length", c.flume_length, "m", "flume length", 1e-3);
    p.add_real("scene.water_depth", c.water_depth, "m", "liquid depth H", 1e-3);
    p.add_real("scene.column_width", c.column_width, "m", "column width (behind the gate)", 1e-3);
    p.add_real("scene.column_height", c.column_height, "m", "column height h (default from the configuration)", 1e-3);
    p.add_real("scene.mean_phi", c.mean_phi, "-", "target mean phi_s of the initial column (chi is fitted to it)", 0.0,
               0.9);
    p.add_bool("scene.fit_chi", true, "fit granular.chi so that the static column has scene.mean_phi");
    p.add_real("scene.dp", c.dp, "m", "particle spacing (the paper: 2 mm)", 1e-5);
    p.add_int("scene.dim", 2, "-", "dimension: 2, or 3 for a slab of the flume, periodic across its width (y; z up)",
              2, 3);
    p.add_int("scene.slab_columns", 0, "-",
              "3D: particles across the slab's periodic width (0: the fewest the periodic axis allows, 3 neighbour "
              "cells)", 0);
    p.add_real("scene.gravity", c.g, "m/s^2", "gravitational acceleration", 0.0);
    p.add_real("gate.open_time", 0.0, "s", "time at which the gate is removed (0: no gate, free at t = 0)", 0.0);
    p.add_real("gate.withdraw_time", 0.0, "s", "0: the gate disappears at once; > 0: it is pulled up in this time",
               0.0);
    p.add_real("measure.phi_threshold", 0.3, "-", "phi_s defining the granular surface (front, height, profiles)",
               0.0, 1.0);
    p.add_real("measure.wall_band", 0.01, "m", "the height at the left wall is taken over x < wall_band", 1e-4);
    p.add_vector("measure.point_A", {0.025, 0.0}, "m", "Point A (x, z); z = 0 means the first particle row", 2);
    p.add_vector("measure.profile_times", {0.0, 0.5, 1.0, 2.0, 4.0}, "s", "times of the surface-profile CSVs");
    p.add_int("wall.layers", c.wall_layers, "-", "wall particle layers", 1, 10);
  }

  ColumnCollapseConfig config(const ParamSet& p) const {
    const std::string which = p.string("scene.configuration");
    ColumnCollapseConfig c = ColumnCollapseConfig::paper(which);
    const ColumnCollapseConfig ref = c;
    c.material = granular_material_from(p, true);
    // The configuration decides h, mean phi_s and chi unless the user set them.
    c.column_height = p.is_default("scene.column_height") ? ref.column_height : p.real("scene.column_height");
    c.mean_phi = p.is_default("scene.mean_phi") ? ref.mean_phi : p.real("scene.mean_phi");
    if (p.is_default("granular.chi")) c.material.chi = ref.material.chi;
    c.fit_chi = p.boolean("scene.fit_chi");
    c.flume_length = p.real("scene.flume_length");
    c.water_depth = p.real("scene.water_depth");
    c.column_width = p.real("scene.column_width");
    c.dp = p.real("scene.dp");
    c.g = p.real("scene.gravity");
    c.gate_open_time = p.real("gate.open_time");
    c.gate_withdraw_time = p.real("gate.withdraw_time");
    c.h_factor = p.real("sph.h_factor");
    c.wall_layers = static_cast<int>(p.integer("wall.layers"));
    c.kernel = kernel_from(p);
    const auto slab = p.integer("scene.slab_columns");
    c.slab_columns = slab > 0 ? static_cast<int>(slab) : fewest_periodic_particles(p, c.dp);
    if (p.integer("scene.dim") == 2 && !p.is_default("scene.slab_columns"))
      throw std::invalid_argument("scene.slab_columns is set, but scene.dim = 2: the slab's width exists only in 3D "
                                  "(add --scene.dim 3)");
    if (p.integer("scene.dim") == 3) check_periodic_particles(p, "scene.slab_columns", "y", c.slab_columns, c.dp);
    if (which == "water") {
      if (!p.is_default("scene.column_height") || !p.is_default("scene.mean_phi"))
        throw std::invalid_argument("scene.configuration water has no column: drop scene.column_height and "
                                    "scene.mean_phi");
      c.column_height = 0;
      c.fit_chi = false;
      return c;
    }
    if (c.column_height >= c.water_depth) throw std::invalid_argument("scene.column_height must be below scene.water_depth");
    if (c.column_width >= c.flume_length) throw std::invalid_argument("scene.column_width must be below scene.flume_length");
    if (3 * c.dp > c.column_width || 3 * c.dp > c.column_height)
      throw std::invalid_argument("scene.dp is larger than a third of the column (width " +
                                  std::to_string(c.column_width) + " m, height " + std::to_string(c.column_height) + " m)");
    if (c.mean_phi <= c.material.phi_lo || c.mean_phi >= c.material.phi_hi)
      throw std::invalid_argument("scene.mean_phi must lie between granular.phi_rlp and granular.phi_rcp");
    return c;
  }

  template <int D>
  GranularScene<D> build(const ParamSet& p) const {
    const auto c = config(p);
    auto built = build_column_collapse<D>(c);
    gate_first_ = built.gate_first;
    gate_last_ = built.gate_last;
    chi_ = built.chi;
    GranularMaterial fitted = c.material;
    fitted.chi = built.chi;
    if (c.configuration == "water") {
      std::printf("column collapse (water): the flume's water at rest, no column\n");
      return built.scene;
    }
    check_initial_packing((c.material.rho_s - c.material.rho_f) * c.g * c.column_height, fitted,
                          "the " + c.configuration + " column (scene.column_height = " + std::to_string(c.column_height) +
                              " m, chi " + (c.fit_chi ? "fitted to scene.mean_phi" : "= granular.chi") + ")");
    std::printf("column collapse (%s): chi = %.4f (%s), mean phi_s target %.3f\n", c.configuration.c_str(), chi_,
                c.fit_chi ? "fitted" : "given", c.mean_phi);
    return built.scene;
  }

  /// Point A: (x, z) of measure.point_A; in 3D at the middle of the slab's width.
  template <int D>
  Vec<D, real> point_a(const ParamSet& p) const {
    const auto v = p.vector("measure.point_A");
    const double dp = p.real("scene.dp");
    Vec<D, real> a = Vec<D, real>::zero();
    a[0] = real(v[0]);
    a[D - 1] = real(v[1] > 0 ? v[1] : 0.5 * dp);
    if (D == 3) a[1] = real(0.5 * (config_ ? config_->slab_columns : config(p).slab_columns) * dp);
    return a;
  }

  template <int D>
  std::vector<ProbePoint<D>> probes(const ParamSet& p) const {
    return {ProbePoint<D>{"A", point_a<D>(p)}};
  }

  /// Gate motion and the collapse measurements (every output.probe_interval), profiles at measure.profile_times.
  template <int D, class S>
  void on_step(S& s, const ParamSet& p, const std::filesystem::path& out) const {
    if (!config_) config_ = std::make_unique<ColumnCollapseConfig>(config(p));  // read once, not every step
    const ColumnCollapseConfig& c = *config_;
    // Gate (a run resumed after the gate's removal finds it already gone: the checkpoint holds its position).
    if (!series_ && s.time() > c.gate_open_time + c.gate_withdraw_time && s.time() > 0) gate_done_ = true;
    if (gate_last_ > gate_first_ && !gate_done_ && s.time() >= c.gate_open_time) {
      const double lift = c.water_depth + 4 * c.wall_layers * c.dp;
      auto up = [](double v) {
        Vec<D, real> u = Vec<D, real>::zero();
        u[D - 1] = real(v);
        return u;
      };
      if (c.gate_withdraw_time > 0) {
        if (!gate_moving_) {
          s.set_wall_velocity(gate_first_, gate_last_, up(lift / c.gate_withdraw_time));
          gate_moving_ = true;
        } else if (s.time() >= c.gate_open_time + c.gate_withdraw_time) {
          s.set_wall_velocity(gate_first_, gate_last_, Vec<D, real>::zero());
          gate_done_ = true;
        }
      } else {
        s.translate_walls(gate_first_, gate_last_, up(lift));
        gate_done_ = true;
      }
    }
    // Measurements.
    const double interval = p.real("output.probe_interval");
    if (!series_) {
      series_ = std::make_unique<io::SeriesWriter>(
          out / "collapse",
          std::vector<std::string>{"time", "step", "front", "height", "p_excess_A", "phi_s_A", "p_f_A", "p_s_A",
                                   "kinetic_energy_fluid", "kinetic_energy_solid"},
          std::vector<std::string>{"s", "-", "m", "m", "Pa", "-", "Pa", "Pa", D == 2 ? "J/m" : "J", D == 2 ? "J/m" : "J"});
      const auto A = point_a<D>(p);
      series_->set_attribute("point_A", std::vector<double>(A.v, A.v + D));
      series_->set_attribute("phi_threshold", std::vector<double>{p.real("measure.phi_threshold")});
      series_->set_attribute("configuration", c.configuration);
      series_->set_attribute("dilatancy", std::vector<double>{c.material.c1K});
      series_->set_attribute("chi", std::vector<double>{chi_});
      next_sample_ = s.time();
      const auto& times = p.vector("measure.profile_times");
      profile_times_.assign(times.begin(), times.end());
      if (s.steps() > 0) {
        // Resumed: keep the rows written up to the checkpoint and continue their sampling grid; the profiles of
        // earlier times are already on disk.
        if (series_->restore_rows(s.time() + 1e-12) > 0) {
          const auto last = series_->last_row();
          next_sample_ = last[0] + (interval > 0 ? interval : 1e300);
        }
        while (next_profile_ < profile_times_.size() && profile_times_[next_profile_] < s.time() - 1e-12)
          ++next_profile_;
      }
    }
    const bool want_profile = next_profile_ < profile_times_.size() && s.time() >= profile_times_[next_profile_] - 1e-12;
    if (s.time() + 1e-12 < next_sample_ && !want_profile) return;
    // This grid need not meet the run loop's output times, where the state is checked: check it before it is read.
    check_deferred_state(s, 0);
    // probe() refreshes the derived fields itself; refresh explicitly only for a profile-only call.
    const bool want_sample = s.time() + 1e-12 >= next_sample_;
    const auto A = point_a<D>(p);
    std::vector<double> row;
    if (want_sample) row = s.probe({A})[0];  // p_f, p_s, phi_s, ...
    else s.refresh();
    const auto h = s.snapshot();
    const auto phi = s.solid_fraction();
    const double thr = p.real("measure.phi_threshold");
    if (want_sample) {
      const double p_hydro = c.material.rho_f * c.g * (c.water_depth - A[D - 1]);
      const auto d = s.diagnostics();
      series_->append({s.time(), double(s.steps()), collapse_front(h, phi, thr),
                       collapse_height(h, phi, thr, p.real("measure.wall_band")), row[0] - p_hydro, row[2], row[0],
                       row[1], d.kinetic_fluid, d.kinetic_solid});
      next_sample_ += interval > 0 ? interval : 1e300;
      if (series_->rows() % 50 == 0) series_->flush();
    }
    while (want_profile && next_profile_ < profile_times_.size() && s.time() >= profile_times_[next_profile_] - 1e-12) {
      const auto z = collapse_profile(h, phi, thr, c.dp, c.flume_length);
      std::ostringstream csv;
      csv << "# granular surface (largest particle-centre z with phi_s > " << thr << ") at t = " << s.time()
          << " s\nx,z\n";
      for (std::size_t b = 0; b < z.size(); ++b) csv << (b + 0.5) * c.dp << "," << z[b] << "\n";
      char name[64];
      std::snprintf(name, sizeof name, "profile_t%.3f.csv", profile_times_[next_profile_]);
      io::write_text_file_atomic(out / name, csv.str());
      ++next_profile_;
    }
  }

  /// The earliest time on_step acts: the gate's next move, the next sample of the series, the next profile (each
  /// with on_step's own tolerance); before the first on_step, at once.
  template <int D, class S>
  double next_event(const S&, const ParamSet&) const {
    if (!config_ || !series_) return -std::numeric_limits<double>::infinity();
    const ColumnCollapseConfig& c = *config_;
    double t = next_sample_ - 2e-12;
    if (next_profile_ < profile_times_.size()) t = std::min(t, profile_times_[next_profile_] - 2e-12);
    if (gate_last_ > gate_first_ && !gate_done_)
      t = std::min(t, gate_moving_ ? c.gate_open_time + c.gate_withdraw_time : c.gate_open_time);
    return t;
  }

  template <int D, class S>
  void on_finish(S&, const ParamSet&, const std::filesystem::path&) const {
    if (series_) series_->flush();
  }

  template <int D, class S>
  void report(S& s, const ParamSet& p, std::ostream& out) const {
    const auto c = config(p);
    s.refresh();
    const auto h = s.snapshot();
    const auto phi = s.solid_fraction();
    const double thr = p.real("measure.phi_threshold");
    if (c.configuration == "water") {
      out << "column collapse (water, no column): at t = " << s.time() << " s\n";
      return;
    }
    out << "column collapse (" << c.configuration << ", c1K = " << c.material.c1K << ", chi = " << chi_
        << "): at t = " << s.time() << " s the front is at x = " << collapse_front(h, phi, thr)
        << " m and the height at the wall is " << collapse_height(h, phi, thr, p.real("measure.wall_band"))
        << " m (paper: front stops near " << (c.configuration == "dense" ? "0.120" : "0.221") << " m)\n";
  }

 private:
  mutable index_t gate_first_ = 0, gate_last_ = 0;
  mutable double chi_ = 0;
  mutable bool gate_done_ = false, gate_moving_ = false;
  mutable std::unique_ptr<ColumnCollapseConfig> config_;
  mutable std::unique_ptr<io::SeriesWriter> series_;
  mutable double next_sample_ = 0;
  mutable std::vector<double> profile_times_;
  mutable std::size_t next_profile_ = 0;
};

}  // namespace gransph::problems
