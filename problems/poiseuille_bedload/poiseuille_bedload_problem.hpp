/// @file poiseuille_bedload_problem.hpp
/// @brief The bed-load Poiseuille binary (issue 4; paper Appendix B against Ouriemi et al. 2009) on the common
/// problem driver: parameters, and the measurements written during the run.
///
/// Besides the driver's frames, series and checkpoints, the output folder holds
///   analytic.csv           the analytic solution (gransph_ouriemi format);
///   profile_NNNN.csv       the x-averaged profile at t = NNNN * measure.profile_interval (columns of profile_csv());
///   profile_final.csv      the profile of the last state of the run (also after a signal);
///   history.h5 / .csv      one row per profile: the metrics of validation/ouriemi/ouriemi_metrics.hpp, the
///                          steady-state drift over measure.drift_window, conservation, speeds, ms/step.
/// The profile number is the time's multiple of the interval, so a resumed run continues the numbering; the history
/// is read back from history.csv on --resume (the rows up to the checkpoint), so it continues too.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "gransph/io/atomic_file.hpp"
#include "gransph/io/fields.hpp"
#include "gransph/io/series_writer.hpp"
#include "gransph/solver/deferred_check.hpp"
#include "gransph/solver/granular_parameters.hpp"
#include "gransph/solver/problem.hpp"
#include "ouriemi_metrics.hpp"
#include "poiseuille_bedload_scene.hpp"

namespace gransph::problems {

/// Relative L2 norm of the difference of two profiles over the bins where both are finite (and z < z_max):
/// sqrt(sum (a - b)^2 / sum a^2); NaN when no bin qualifies or a is zero there.
inline double profile_change(const std::vector<double>& z, const std::vector<double>& a, const std::vector<double>& b,
                             double z_max = 1e300) {
  double num = 0, den = 0;
  for (std::size_t j = 0; j < a.size() && j < b.size() && j < z.size(); ++j) {
    if (!(z[j] < z_max) || !std::isfinite(a[j]) || !std::isfinite(b[j])) continue;
    num += (a[j] - b[j]) * (a[j] - b[j]);
    den += a[j] * a[j];
  }
  return den > 0 ? std::sqrt(num / den) : std::nan("");
}

class PoiseuilleBedloadProblem : public Problem {
 public:
  static constexpr bool supports_2d = true;
  static constexpr bool supports_3d = false;
  /// Two-phase, laminar, no dilatancy (the case has c1K = 0 and C_S = 0).
  template <int D>
  using features = Features<D, Phases::two_phase>;

  std::string name() const override { return "poiseuille_bedload"; }
  std::string description() const override {
    return "Laminar bed-load Poiseuille flow (paper Appendix B; Ouriemi, Aussillous & Guazzelli 2009), 2D, periodic "
           "in x: a granular bed of height scene.bed_height under a fluid layer, both driven by a mean pressure "
           "gradient, compared with the analytic solution. Writes analytic.csv, profile_NNNN.csv every "
           "measure.profile_interval (the format validation/ouriemi/compare_profiles.py reads), profile_final.csv "
           "and history.h5/.csv (L2 errors, mobile-layer thickness, steady-state drift).";
  }

  void declare(ParamSet& p) const override {
    const auto c = PoiseuilleBedloadConfig::glass();
    declare_engine_parameters(p, 8.0, 0.5, 1.5, /*wall no_tension: closed channel*/ false);
    p.add_string("scene.case", "glass",
                 "glass (rho_s 2490, d 132 um, G 1e9 Pa, chi 4.85) or pmma (rho_s 1177, d 193 um, G 1e8 Pa, "
                 "chi 4.87); sets granular.rho_s, granular.d, granular.G and granular.chi unless they are given",
                 {"glass", "pmma"});
    declare_granular_parameters(p, c.material, true);
    p.add_real("scene.dp", c.dp, "m", "particle spacing; scene.height and scene.bed_height must be multiples of it",
               1e-6);
    p.add_int("scene.columns", c.columns, "-", "particles along the periodic x axis (>= 3 cells of 2.2 h)", 3);
    p.add_string("scene.init", "rest",
                 "rest: the static state of section 5.2; analytic: the same state with both phases on the analytic "
                 "velocity (checks that the steady state is kept, and gets there sooner)",
                 {"rest", "analytic"});
    p.add_real("scene.height", c.H, "m", "wall-to-wall height H", 1e-4);
    p.add_real("scene.bed_height", c.bed_height, "m", "initial bed height h_p", 1e-4);
    p.add_real("scene.forcing", c.forcing, "m/s^2", "driving -(dp/dx) / rho_f, on both phases", 0.0);
    p.add_real("scene.gravity", c.g, "m/s^2", "gravitational acceleration", 0.0);
    p.add_real("scene.analytic_phi0", c.analytic_phi0, "-", "bed solid fraction of the analytic solution", 0.01, 0.9);
    p.add_int("wall.layers", c.wall_layers, "-", "wall particle layers", 1, 10);
    p.add_real("measure.profile_interval", 0.25, "s", "simulated time between profiles and history rows", 1e-9);
    p.add_real("measure.threshold", 0.01, "-", "mobile-layer bottom: where u_s falls to threshold * u_s(bed surface)",
               1e-6, 0.999);
    p.add_real("measure.phi_frac", 0.5, "-", "bed surface: the highest z where phi_s >= phi_frac * max phi_s", 0.01,
               0.99);
    p.add_real("measure.drift_window", 1.0, "s", "the steady-state drift compares with the profile this much earlier",
               1e-9);
  }

  PoiseuilleBedloadConfig config(const ParamSet& p) const {
    PoiseuilleBedloadConfig c = PoiseuilleBedloadConfig::by_name(p.string("scene.case"));
    const GranularMaterial ref = c.material;
    c.material = granular_material_from(p, true);
    // The case decides the grains unless the user set them.
    if (p.is_default("granular.rho_s")) c.material.rho_s = ref.rho_s;
    if (p.is_default("granular.d")) c.material.d_s = ref.d_s;
    if (p.is_default("granular.G")) c.material.G = ref.G;
    if (p.is_default("granular.chi")) c.material.chi = ref.chi;
    if (!(c.material.rho_s > c.material.rho_f))
      throw ParamError("granular.rho_s must exceed fluid.rho0", "granular.rho_s");
    c.dp = p.real("scene.dp");
    c.columns = static_cast<int>(p.integer("scene.columns"));
    c.init_analytic = p.string("scene.init") == "analytic";
    c.H = p.real("scene.height");
    c.bed_height = p.real("scene.bed_height");
    c.forcing = p.real("scene.forcing");
    c.g = p.real("scene.gravity");
    c.analytic_phi0 = p.real("scene.analytic_phi0");
    c.wall_layers = static_cast<int>(p.integer("wall.layers"));
    c.h_factor = p.real("sph.h_factor");
    c.kernel = kernel_from(p);
    if (!(c.bed_height < c.H)) throw std::invalid_argument("scene.bed_height must be below scene.height");
    return c;
  }

  template <int D>
  GranularScene<D> build(const ParamSet& p) const {
    static_assert(D == 2, "poiseuille_bedload is 2D");
    const auto c = config(p);
    auto scene = build_poiseuille_bedload(c);
    // Initial totals, the references of the conservation columns (also on --resume: this is the t = 0 scene).
    // The mean phi_s of the lower half of the bed likewise (the log prints its change).
    solid_volume0_ = fluid_mass0_ = 0;
    double sphi = 0;
    int nphi = 0;
    const auto& q = scene.particles;
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q.type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) continue;
      solid_volume0_ += q.solid_volume[i];
      fluid_mass0_ += q.mass[i];
      if (q.pos[i][1] < 0.5 * c.bed_height) {
        sphi += double(q.solid_volume[i]) * q.rho[i] / q.mass[i];
        ++nphi;
      }
    }
    phi_lower0_ = nphi ? sphi / nphi : std::nan("");
    return scene;
  }

  template <int D>
  std::vector<ProbePoint<D>> probes(const ParamSet& p) const {
    const auto c = config(p);
    const real x = real(0.5 * c.columns * c.dp);
    return {ProbePoint<D>{"bed", Vec<D, real>{{x, real(0.5 * c.bed_height)}}},
            ProbePoint<D>{"surface", Vec<D, real>{{x, real(c.bed_height - 0.5 * c.dp)}}},
            ProbePoint<D>{"fluid", Vec<D, real>{{x, real(0.5 * (c.bed_height + c.H))}}}};
  }

  /// First call (fresh or resumed): set-up; then a profile and a history row at every multiple of the interval.
  template <int D, class S>
  void on_step(S& s, const ParamSet& p, const std::filesystem::path& out) const {
    if (!history_) start(s, p, out);
    if (s.time() < next_time_) return;
    check_deferred_state(s, 0);  // the profile times need not be output times, where the run loop checks the state
    const long long k = std::max(next_k_, index_of(s.time()));
    measure(s, out, k);
    set_next(k + 1);
  }

  /// The earliest time on_step measures (the next profile time; before the first on_step, at once).
  template <int D, class S>
  double next_event(const S&, const ParamSet&) const {
    return history_ ? next_time_ : -std::numeric_limits<double>::infinity();
  }

  /// The last state as profile_final.csv, and as a history row unless the last row is of the same step.
  template <int D, class S>
  void on_finish(S& s, const ParamSet& p, const std::filesystem::path& out) const {
    if (!history_) start(s, p, out);
    if (last_step_ != s.steps() || last_csv_.empty()) measure(s, out, -1, last_step_ != s.steps());
    io::write_text_file_atomic(out / "profile_final.csv", last_csv_);
    history_->flush();
  }

  template <int D, class S>
  void report(S& s, const ParamSet&, std::ostream& os) const {
    namespace o = validation::ouriemi;
    const o::ProfileMetrics& m = last_;
    char b[1024];
    std::snprintf(b, sizeof b,
                  "poiseuille_bedload (%s, dp %.4g m) at t = %.5g s: relative L2 error fluid layer u_f %.4g, mobile "
                  "layer u_s %.4g (u_f %.4g), whole bed u_s %.4g\n"
                  "  mobile layer: SPH %.3f d%s (bed surface z_p/H %.4f, h_c/H %.4f); analytic %.3f d exact, %.3f d "
                  "with the same threshold\n",
                  cfg_.case_name.c_str(), cfg_.dp, s.time(), m.fluid_u_f.error, m.mobile_u_s.error, m.mobile_u_f.error,
                  m.bed_u_s.error, m.thickness_d, m.layer.reached_bottom ? " (reached the bottom)" : "",
                  m.layer.z_surface / cfg_.H, m.layer.z_c / cfg_.H, m.analytic_thickness_d,
                  m.analytic_same_definition_d);
    os << b;
    if (std::isfinite(last_drift_[0])) {
      std::snprintf(b, sizeof b, "  drift over the last %.3g s: u_f %.3g (relative), L2 fluid error %+.3g\n",
                    last_drift_[0], last_drift_[1], last_drift_[2]);
      os << b;
    }
    const std::string dir = out_.string();
    os << "  compare: python3 validation/ouriemi/compare_profiles.py --analytic " << dir << "/analytic.csv --sph "
       << dir << "/profile_final.csv --plot " << dir << "/compare.png\n";
  }

 private:
  static constexpr double kTol = 1e-9;  ///< in units of the profile interval

  long long index_of(double t) const { return static_cast<long long>(std::floor(t / interval_ + kTol)); }
  void set_next(long long k) const {
    next_k_ = k;
    next_time_ = (double(k) - kTol) * interval_;
  }
  static std::string profile_name(long long k) {
    char b[48];
    std::snprintf(b, sizeof b, "profile_%04lld.csv", k);
    return b;
  }
  static const std::vector<std::string>& columns() {
    static const std::vector<std::string> c{
        "time",           "step",           "dt",             "dt_limit",      "err_fluid_u_f", "err_mobile_u_s",
        "err_mobile_u_f", "err_bed_u_s",    "z_surface",      "z_c",           "thickness_d",   "reached_bottom",
        "u_s_surface",    "mean_phi_lower", "solid_volume_rel", "fluid_mass_rel", "max_u_f",     "max_u_s",
        "drift_window",   "drift_u_f",      "drift_u_s",      "drift_err_fluid", "profile",      "ms_per_step"};
    return c;
  }
  static const std::vector<std::string>& units() {
    static const std::vector<std::string> u{
        "s", "-", "s", "0 acoustic; 1 force; 2 viscous; 3 fixed", "-", "-", "-", "-", "m", "m", "d", "0/1", "m/s", "-",
        "-", "-", "m/s", "m/s", "s", "-", "-", "-", "number of profile_NNNN.csv; -1: profile_final.csv only",
        "ms (wall)"};
    return u;
  }

  template <class S>
  void start(S& s, const ParamSet& p, const std::filesystem::path& out) const {
    namespace fs = std::filesystem;
    namespace o = validation::ouriemi;
    cfg_ = config(p);
    ap_ = cfg_.analytic();
    out_ = out;
    interval_ = p.real("measure.profile_interval");
    threshold_ = p.real("measure.threshold");
    phi_frac_ = p.real("measure.phi_frac");
    window_ = p.real("measure.drift_window");
    const o::Summary as = o::summarize(ap_);
    {
      io::TempPath tmp(out / "analytic.csv");
      if (!o::write_analytic_csv(tmp.path().string(), ap_, cfg_.case_name))
        throw io::IoError("cannot write " + tmp.path().string());
      tmp.commit();
    }
    const bool resumed = s.steps() > 0;
    if (!resumed) {
      // A fresh run: remove what an earlier run in this folder left (profiles, history), so that every file is ours.
      for (const auto& e : fs::directory_iterator(out)) {
        const std::string f = e.path().filename().string();
        if ((f.rfind("profile_", 0) == 0 && e.path().extension() == ".csv") || f == "history.csv" || f == "history.h5")
          fs::remove(e.path());
      }
    }
    history_ = std::make_unique<io::SeriesWriter>(out / "history", columns(), units());
    history_->set_attribute("case", cfg_.case_name);
    history_->set_attribute("dp", std::vector<double>{cfg_.dp});
    history_->set_attribute("threshold", std::vector<double>{threshold_});
    history_->set_attribute("profile_interval", std::vector<double>{interval_});
    history_->set_attribute("analytic_shields", std::vector<double>{as.shields});
    history_->set_attribute("analytic_mobile_thickness_d", std::vector<double>{as.mobile_thickness_d});
    history_->set_attribute("analytic_same_definition_d",
                            std::vector<double>{as.mobile_thickness_d * (1 - std::sqrt(threshold_))});
    history_->set_attribute("analytic_u_hp", std::vector<double>{as.u_hp});
    // Resumed: the rows up to the checkpoint (a run killed after its last checkpoint wrote later ones).
    const std::size_t kept = resumed ? history_->restore_rows(s.time() + 1e-12) : 0;
    if (kept > 0) last_step_ = static_cast<std::uint64_t>(history_->last_row()[1]);
    const double umax = cfg_.u_max_analytic(), c0 = cfg_.material.c0;
    std::printf("poiseuille_bedload %s: dp %.4g m, h %.4g m, %u particles (%d columns), c0 %.3g m/s (Ma %.3f, "
                "g H / c0^2 = %.3g), nu_max %.3g m^2/s, init %s\n"
                "  analytic: Shields %.4f, h_c/H %.4f, (h_p-h_c)/d %.3f (%.3f with threshold %.3g), U0 %.4g m/s, "
                "u(h_p) %.4g m/s, u_max %.4g m/s\n",
                cfg_.case_name.c_str(), cfg_.dp, cfg_.h_factor * cfg_.dp, unsigned(s.size()), cfg_.columns, c0,
                umax / c0, cfg_.g * cfg_.H / (c0 * c0), cfg_.material.nu_max, cfg_.init_analytic ? "analytic" : "rest",
                as.shields, as.bar.h_c, as.mobile_thickness_d, as.mobile_thickness_d * (1 - std::sqrt(threshold_)),
                threshold_, as.U0, as.u_hp, umax);
    if (resumed)
      std::printf("  history: %zu rows kept from %s%s; next profile %s\n", kept, history_->csv_path().string().c_str(),
                  kept ? "" : " (none: the history restarts here)", profile_name(index_of(s.time()) + 1).c_str());
    clock_ = std::chrono::steady_clock::now();
    clock_step_ = s.steps();
    if (resumed) {
      set_next(index_of(s.time()) + 1);
    } else {
      set_next(0);  // the initial state is profile 0, written by the first on_step
    }
  }

  /// Bins the state, writes profile k (k < 0: none), appends a history row (unless !row) and prints a line.
  template <class S>
  void measure(S& s, const std::filesystem::path& out, long long k, bool row = true) const {
    namespace o = validation::ouriemi;
    s.refresh();
    const auto snap = s.snapshot();
    const auto pr = bin_profile(cfg_, snap, s.solid_fraction(), s.solid_pressure());
    last_csv_ = profile_csv(cfg_, pr, s.time());
    if (k >= 0) io::write_text_file_atomic(out / profile_name(k), last_csv_);
    const auto m = o::compare_profile(ap_, pr.z, pr.u_f, pr.u_s, pr.phi_s, threshold_, phi_frac_);
    // Steady-state drift: against the latest numbered profile at or before t - window.
    double drift_dt = std::nan(""), du_f = std::nan(""), du_s = std::nan(""), derr = std::nan("");
    const long long kr = static_cast<long long>(std::floor((s.time() - window_) / interval_ + kTol));
    BedloadProfile ref;
    double t_ref = 0;
    if (kr >= 0 && (k < 0 || kr < k) && read_profile_csv((out / profile_name(kr)).string(), ref, t_ref)) {
      drift_dt = s.time() - t_ref;
      du_f = profile_change(pr.z, pr.u_f, ref.u_f);
      du_s = profile_change(pr.z, pr.u_s, ref.u_s, cfg_.bed_height);
      derr = m.fluid_u_f.error - o::compare_profile(ap_, ref.z, ref.u_f, ref.u_s, ref.phi_s, threshold_, phi_frac_)
                                     .fluid_u_f.error;
    }
    double sphi = 0;
    int nphi = 0;
    for (std::size_t j = 0; j < pr.z.size(); ++j)
      if (pr.z[j] < 0.5 * cfg_.bed_height && std::isfinite(pr.phi_s[j])) {
        sphi += pr.phi_s[j];
        ++nphi;
      }
    const double phl = nphi ? sphi / nphi : std::nan("");
    last_ = m;
    last_drift_[0] = drift_dt;
    last_drift_[1] = du_f;
    last_drift_[2] = derr;
    if (!row) return;
    const auto d = s.diagnostics();
    const auto now = std::chrono::steady_clock::now();
    const double ms = s.steps() > clock_step_ ? std::chrono::duration<double, std::milli>(now - clock_).count() /
                                                    double(s.steps() - clock_step_)
                                              : 0.0;
    const double cg = s.steps() > clock_step_ ? double(s.implicit_iterations_total() - cg_total_) /
                                                    double(s.steps() - clock_step_)
                                              : 0.0;
    cg_total_ = s.implicit_iterations_total();
    clock_ = now;
    clock_step_ = s.steps();
    const double sv = d.solid_volume / solid_volume0_ - 1, fm = d.fluid_mass / fluid_mass0_ - 1;
    history_->append({s.time(), double(s.steps()), s.dt(), double(int(s.dt_limit())), m.fluid_u_f.error,
                      m.mobile_u_s.error, m.mobile_u_f.error, m.bed_u_s.error, m.layer.z_surface, m.layer.z_c,
                      m.thickness_d, double(m.layer.reached_bottom), m.layer.u_ref, phl, sv, fm, d.max_speed_fluid,
                      d.max_speed_solid, drift_dt, du_f, du_s, derr, double(k), ms});
    history_->flush();
    last_step_ = s.steps();
    std::printf("[%s] t %.4f s  step %llu  L2 fluid u_f %.4g  mobile u_s %.4g  | z_p/H %.4f  layer %.2f d%s  | "
                "u_s(z_p) %.3g m/s  phi_lower %+.3f%%  dV_s %.1e  dm_f %.1e  | drift u_f %.2g  %.3f ms/step  dt %.3g s"
                "  CG %.1f it/step\n",
                k >= 0 ? profile_name(k).c_str() : "final", s.time(), (unsigned long long)s.steps(),
                m.fluid_u_f.error, m.mobile_u_s.error, m.layer.z_surface / cfg_.H, m.thickness_d,
                m.layer.reached_bottom ? " (bottom)" : "", m.layer.u_ref, 100 * (phl / phi_lower0_ - 1), sv, fm, du_f,
                ms, s.dt(), cg);
    std::fflush(stdout);
  }

  mutable PoiseuilleBedloadConfig cfg_;
  mutable std::filesystem::path out_;
  mutable validation::ouriemi::Parameters ap_;
  mutable double interval_ = 0.25, threshold_ = 0.01, phi_frac_ = 0.5, window_ = 1.0;
  mutable double solid_volume0_ = 0, fluid_mass0_ = 0, phi_lower0_ = std::nan("");
  mutable std::unique_ptr<io::SeriesWriter> history_;
  mutable long long next_k_ = 0;
  mutable double next_time_ = 0;
  mutable std::uint64_t last_step_ = ~std::uint64_t(0);
  mutable std::string last_csv_;
  mutable validation::ouriemi::ProfileMetrics last_;
  mutable double last_drift_[3] = {std::nan(""), std::nan(""), std::nan("")};
  mutable std::chrono::steady_clock::time_point clock_;
  mutable std::uint64_t clock_step_ = 0;
  mutable std::uint64_t cg_total_ = 0;
};

}  // namespace gransph::problems
