// Reduced bed-load Poiseuille case (issue 4, item 4), run through the problem binary gransph_poiseuille_bedload
// (GRANSPH_BEDLOAD_BIN): coarse (dp = 3 mm) and short (0.5 s from rest), PMMA. Checks, from the run's history.csv,
// that the SPH profile approaches the Ouriemi et al. (2009) solution and that the bed behaves: the fluid-layer
// velocity error decreases over the run and is below a bound at the end, the bed neither compacts nor dilates, the
// bed is not dragged along by the fluid layer, solid volume and fluid mass are conserved. Then that a run stopped
// and resumed (--time.max_steps, and SIGINT as from `timeout -s INT`) continues the same run: bit-identical state,
// profiles and history, profile numbering continued. Plus unit checks of the scene (static state) and of the C++
// metrics (validation/ouriemi/ouriemi_metrics.hpp).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gransph/io/checkpoint.hpp"
#include "gransph/solver/granular_solver.hpp"
#include "leaving_particle.hpp"
#include "scratch_dir.hpp"
#include "ouriemi_metrics.hpp"
#include "poiseuille_bedload_problem.hpp"
#include "poiseuille_bedload_scene.hpp"

using namespace gransph;
using namespace gransph::problems;
namespace o = gransph::validation::ouriemi;

namespace {

namespace fs = std::filesystem;

/// The coarse PMMA case: 10 rows (bed of 5), 3 cells of 2.2 h along x; one thread (160 particles: threads only add
/// barrier cost, and spin badly on a loaded machine).
const char* const kCoarse = "--scene.case pmma --scene.dp 3e-3 --scene.columns 10 --output.frame_interval 0 "
                            "--output.progress_interval 1000";

/// A fresh, empty folder for one test (removed at its end unless the test failed).
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gransph_bedload_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs the binary (prefix: e.g. a `timeout` command) with args, output to dir/log_name; returns the exit status.
int run_bin(const std::string& args, const fs::path& dir, const std::string& log_name, const std::string& prefix = {}) {
  const std::string cmd = "OMP_NUM_THREADS=1 " + prefix + " '" + GRANSPH_BEDLOAD_BIN + "' " + args + " -o '" +
                          dir.string() + "' > '" + (dir / log_name).string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + (WIFSIGNALED(rc) ? WTERMSIG(rc) : 0);
}

/// A series CSV (history.csv): columns by name.
std::map<std::string, std::vector<double>> read_series(const fs::path& f) {
  std::map<std::string, std::vector<double>> r;
  std::ifstream in(f);
  std::string line;
  std::vector<std::string> names;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells(1);
    for (char ch : line) {
      if (ch == ',') cells.emplace_back();
      else cells.back() += ch;
    }
    if (names.empty()) {
      names = cells;
      continue;
    }
    for (std::size_t k = 0; k < names.size() && k < cells.size(); ++k)
      r[names[k]].push_back(std::strtod(cells[k].c_str(), nullptr));
  }
  return r;
}

bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// Compares two checkpoints field by field, particle by particle (matched by id), bit for bit.
void expect_same_checkpoint(const fs::path& a_file, const fs::path& b_file) {
  const auto a = io::read_checkpoint(a_file), b = io::read_checkpoint(b_file);
  EXPECT_EQ(a.header.step, b.header.step);
  EXPECT_EQ(a.header.time, b.header.time);
  EXPECT_EQ(a.header.dt, b.header.dt);
  ASSERT_EQ(a.header.particles, b.header.particles);
  const auto ida = a.field("id").to_vector<index_t>(), idb = b.field("id").to_vector<index_t>();
  std::map<index_t, std::size_t> where;
  for (std::size_t i = 0; i < idb.size(); ++i) where[idb[i]] = i;
  for (const char* name : {"position", "velocity", "solid_velocity", "solid_volume", "solid_volume_carry", "density",
                           "pressure", "mass"}) {
    const auto& fa = a.field(name);
    const auto& fb = b.field(name);
    ASSERT_EQ(fa.bytes.size(), fb.bytes.size()) << name;
    const std::size_t row = fa.bytes.size() / fa.count;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < ida.size(); ++i)
      differ += std::memcmp(&fa.bytes[i * row], &fb.bytes[where.at(ida[i]) * row], row) != 0;
    EXPECT_EQ(differ, 0u) << name << ": " << differ << " particles differ";
  }
}

/// Reference transient of the fluid-layer error: the fluid layer h_p < z < H alone, started from rest, with its
/// bottom held at the analytic bed-surface velocity u(h_p) and no slip at H (u_t = nu_f u_zz + G): u = u_a minus the
/// decaying sine series of the steady profile u_a. Returns the relative L2 error against u_a at time t, i.e. what
/// err_fluid_u_f would be if the bed surface were at its steady state from the start. It is
/// 0.854, 0.731, 0.625, 0.535, 0.457 at t = 0.1 ... 0.5 s, 0.21 at 1 s, 0.009 at 3 s.
double reference_fluid_error(const o::Parameters& p, double t) {
  const int n = 2001, modes = 400;
  const double L = p.H - p.h_p, pi = 3.14159265358979323846;
  std::vector<double> y(n), ua(n), u(n);
  for (int i = 0; i < n; ++i) {
    y[i] = L * i / (n - 1);
    ua[i] = u[i] = o::fluid_velocity(p, p.h_p + y[i]);
  }
  auto trap = [&](const std::vector<double>& f) {
    double s = 0;
    for (int i = 0; i + 1 < n; ++i) s += 0.5 * (f[i] + f[i + 1]) * (y[i + 1] - y[i]);
    return s;
  };
  std::vector<double> w(n);
  for (int k = 1; k <= modes; ++k) {
    const double kk = k * pi / L;
    for (int i = 0; i < n; ++i) w[i] = ua[i] * std::sin(kk * y[i]);
    const double b = 2 / L * trap(w) * std::exp(-p.nu_f * kk * kk * t);
    for (int i = 0; i < n; ++i) u[i] -= b * std::sin(kk * y[i]);
  }
  std::vector<double> e2(n), r2(n);
  for (int i = 0; i < n; ++i) {
    e2[i] = (u[i] - ua[i]) * (u[i] - ua[i]);
    r2[i] = ua[i] * ua[i];
  }
  return std::sqrt(trap(e2) / trap(r2));
}

}  // namespace

TEST(PoiseuilleBedload, StaticStateHasThePaperPorosity) {
  const PoiseuilleBedloadConfig c = PoiseuilleBedloadConfig::pmma();  // 1 mm
  const auto s = build_poiseuille_bedload(c);
  double phi = 0, zmax = 0;
  int n = 0, walls = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    if (s.particles.type[i] != 0) {
      ++walls;
      continue;
    }
    const double V = s.particles.mass[i] / s.particles.rho[i];
    const double ph = s.particles.solid_volume[i] / V;
    if (s.particles.pos[i][1] < c.bed_height) {
      phi += ph;
      ++n;
    } else {
      EXPECT_EQ(ph, 0.0);
    }
    zmax = std::max(zmax, double(s.particles.pos[i][1]));
  }
  EXPECT_EQ(n, 15 * 12);
  EXPECT_EQ(walls, 2 * 3 * 12);  // both walls
  EXPECT_NEAR(phi / n, 0.585, 0.002) << "mean bed porosity 0.415 (Appendix B)";
  EXPECT_NEAR(zmax, c.H - 0.5 * c.dp, 1e-6);
  EXPECT_NEAR(s.model.mean_pressure_gradient[0], 0.05 * 1038, 1e-3);
}

// The profiles and the history rows are written at multiples of measure.profile_interval, which need not be output
// times of the run loop, where a state whose check the step left to the next one is checked. So the problem checks
// the state before it measures it: a fluid particle sent out of the top of the domain in the first step gives, at
// the profile after that step, the watchdog's error for step 1, and no profile of it is written.
TEST(PoiseuilleBedload, ProblemProfileChecksTheStateFirst) {
  // declared before `problem`, whose writers still flush into the folder as it goes
  const test_support::ScratchDir scratch_dir("gransph_bedload_measure_checks");
  const fs::path& dir = scratch_dir.path;
  PoiseuilleBedloadProblem problem;
  ParamSet params;
  problem.declare(params);
  params.set("scene.case", "pmma");
  params.set("scene.dp", "3e-3");
  params.set("scene.columns", "10");
  params.set("measure.profile_interval", "1e-9");  // every step is a profile time
  auto scene = problem.build<2>(params);
  test_support::send_top_particle_out(scene);
  GranularSolver<PoiseuilleBedloadProblem::features<2>> s(scene.particles, scene.domain, scene.model, Numerics{});
  problem.on_step<2>(s, params, dir);  // the set-up and profile 0, of the initial state (still in the domain)
  ASSERT_TRUE(fs::exists(dir / "profile_0000.csv"));
  s.step();
  ASSERT_TRUE(s.end_check_deferred()) << "the step left its check to the next one (else this shows nothing)";
  try {
    problem.on_step<2>(s, params, dir);
    ADD_FAILURE() << "the problem measured a state that leaves the domain";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("numerical failure at step 1"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "profile_0001.csv")) << "a profile of the bad state";
}

TEST(PoiseuilleBedload, MetricsReproduceTheirDefinitions) {
  const o::Parameters p = o::Parameters::pmma();
  const o::Summary s = o::summarize(p);
  std::vector<double> z, u, us, phi;
  for (int i = 0; i <= 3000; ++i) {
    const double zi = p.H * i / 3000.0;
    z.push_back(zi);
    u.push_back(o::fluid_velocity(p, zi));
    us.push_back(zi <= p.h_p ? u.back() : std::nan(""));
    phi.push_back(p.phi0 * 0.5 * (1 - std::tanh((zi - p.h_p) / (0.02 * p.d))));
  }
  auto m = o::compare_profile(p, z, u, us, phi);
  EXPECT_LT(m.fluid_u_f.error, 1e-4);
  EXPECT_LT(m.mobile_u_s.error, 1e-3);
  EXPECT_NEAR(m.layer.z_surface, p.h_p, 1e-3 * p.d);
  EXPECT_NEAR(m.thickness_d, s.mobile_thickness_d * 0.9, 0.01);  // delta (1 - sqrt 0.01)
  for (auto& v : u) v *= 1.1;
  for (auto& v : us) v *= 1.1;
  m = o::compare_profile(p, z, u, us, phi);
  EXPECT_NEAR(m.fluid_u_f.error, 0.1, 1e-3);
  EXPECT_NEAR(m.mobile_u_s.error, 0.1, 2e-3);
}

// The reduced run, through the binary. One TEST so that it runs once (gtest_discover_tests: one process per TEST).
TEST(PoiseuilleBedload, CoarseRunApproachesAnalyticProfile) {
  const fs::path d = scratch("coarse");
  ASSERT_EQ(run_bin(std::string(kCoarse) + " --time.end 0.5 --measure.profile_interval 0.1", d, "run.log"), 0)
      << slurp(d / "run.log");
  std::printf("%s", slurp(d / "run.log").c_str());
  PoiseuilleBedloadConfig c = PoiseuilleBedloadConfig::pmma();
  c.dp = 3e-3;
  const o::Parameters ap = c.analytic();
  const o::Summary as = o::summarize(ap);
  // Files: the analytic solution, profiles 0..5 in the format of compare_profiles.py, the final profile.
  EXPECT_TRUE(fs::exists(d / "analytic.csv"));
  for (int k = 0; k <= 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "profile_%04d.csv", k);
    BedloadProfile pr;
    double t = 0;
    ASSERT_TRUE(read_profile_csv((d / name).string(), pr, t)) << name;
    EXPECT_EQ(pr.z.size(), 10u);
    EXPECT_NEAR(t, 0.1 * k, 1e-3) << name;
  }
  EXPECT_EQ(slurp(d / "profile_final.csv"), slurp(d / "profile_0005.csv")) << "the run ends on profile 5";
  auto h = read_series(d / "history.csv");
  ASSERT_EQ(h["time"].size(), 6u) << "one history row per profile, no extra final row";
  std::vector<double> err, ref;
  for (std::size_t k = 1; k < h["time"].size(); ++k) {
    err.push_back(h["err_fluid_u_f"][k]);
    ref.push_back(reference_fluid_error(ap, h["time"][k]));
    std::printf("t %.3f s: L2 fluid u_f %.4f (reference transient %.4f), u_s(bed surface) %.3g m/s (analytic u(h_p) "
                "%.3g), mean phi_s lower half %.5f\n",
                h["time"][k], err.back(), ref.back(), h["u_s_surface"][k], as.u_hp, h["mean_phi_lower"][k]);
  }
  // 1. The fluid layer converges towards the analytic profile: the error decreases at every output and ends below
  //    0.5 (from 1 at rest; 0.41 at t = 0.5 s in this configuration, the slowest mode decays as exp(-t / 0.64 s)).
  //    It also follows the transient of the fluid layer over a bed at its steady state (reference_fluid_error) to
  //    within 0.06 (measured: within 0.045 at dp = 3 mm, 0.01 at 1 mm); a fluid viscosity off by 20 % shifts it by 0.07.
  for (std::size_t k = 1; k < err.size(); ++k) EXPECT_LT(err[k], err[k - 1]) << "output " << k;
  for (std::size_t k = 0; k < err.size(); ++k) EXPECT_NEAR(err[k], ref[k], 0.06) << "output " << k;
  EXPECT_LT(err.back(), 0.5);
  // 2. The bed stays in place: mean phi_s of the lower half of the bed within 0.5 % of the initial value.
  EXPECT_NEAR(h["mean_phi_lower"].back() / h["mean_phi_lower"].front(), 1.0, 5e-3);
  // 3. Conservation: solid volume (conservative flux, float accumulation) and fluid mass (constant masses).
  EXPECT_NEAR(h["solid_volume_rel"].back(), 0.0, 1e-4);
  EXPECT_NEAR(h["fluid_mass_rel"].back(), 0.0, 1e-6);
  // 4. The bed is not dragged along by the fluid layer: the grains at the bed surface move slower than twice the
  //    analytic steady u(h_p) (they start from rest and the steady value is approached from below).
  EXPECT_LT(h["u_s_surface"].back(), 2.0 * as.u_hp)
      << "the bed is dragged by the fluid layer (see the issue-4 report: solid viscous term couples to neighbours "
         "without grains)";
  // 5. No grains leak into the fluid layer: the bins above the bed hold (sum of their mean phi_s) 2.6e-8 at 0.5 s.
  //    With granular.donor_limit = 1e-3 they held 2.3e-7 here and kept growing (4e-3 at 8 s at 1.5 mm): a dilute
  //    particle below the limit received grains in full but gave them back only in part (docs/model.md).
  BedloadProfile fin;
  double tf = 0;
  ASSERT_TRUE(read_profile_csv((d / "profile_final.csv").string(), fin, tf));
  double above = 0;
  for (std::size_t j = 0; j < fin.z.size(); ++j)
    if (fin.z[j] > c.bed_height && std::isfinite(fin.phi_s[j])) above += fin.phi_s[j];
  EXPECT_LT(above, 1e-7) << "grains leak into the fluid layer above the bed";
  if (!HasFailure()) fs::remove_all(d);
}

// collisional.in_time_step (issue 4): with both viscosities implicit, the slope dp_s^c/dgammadot of the collisional
// pressure (3.17), ~0.033 m^2/s where phi_s nears phi_0 at the bed's bottom, sets dt ~ dp^2 (1.9e-5 s at 1.5 mm). Off,
// the step is the acoustic one, 0.25 h / c0 (5.6e-5 s), and the fluid-layer error after 0.02 s is the same to 1e-3
// (0.02421 / 0.02428 here; at 1 mm over 0.2 s 0.07446 / 0.07447).
TEST(PoiseuilleBedload, CollisionalSlopeOffGivesTheAcousticStep) {
  const fs::path a = scratch("slope_on"), b = scratch("slope_off");
  const std::string common = "--scene.case pmma --scene.dp 1.5e-3 --scene.columns 10 --scene.init analytic "
                             "--rheology.viscous_scheme implicit --rheology.nu_max 10 --fluid.viscous_scheme implicit "
                             "--output.frame_interval 0 --output.progress_interval 1000 --time.end 0.02 "
                             "--measure.profile_interval 0.01";
  ASSERT_EQ(run_bin(common, a, "run.log"), 0) << slurp(a / "run.log");
  ASSERT_EQ(run_bin(common + " --collisional.in_time_step false", b, "run.log"), 0) << slurp(b / "run.log");
  const auto ca = io::read_checkpoint(a / "checkpoint.h5"), cb = io::read_checkpoint(b / "checkpoint.h5");
  const double h = 1.5 * 1.5e-3, c0 = 10.0;
  std::printf("dt with the collisional slope %.4g s (%llu steps), without %.4g s (%llu steps); 0.25 h / c0 = %.4g s\n",
              ca.header.dt, static_cast<unsigned long long>(ca.header.step), cb.header.dt,
              static_cast<unsigned long long>(cb.header.step), 0.25 * h / c0);
  EXPECT_NEAR(cb.header.dt, 0.25 * h / c0, 0.02 * 0.25 * h / c0) << "without the slope the step is the acoustic one";
  EXPECT_GT(cb.header.dt, 2.5 * ca.header.dt) << "the slope no longer limits the step";
  auto ha = read_series(a / "history.csv"), hb = read_series(b / "history.csv");
  ASSERT_EQ(ha["time"].size(), hb["time"].size());
  std::printf("fluid-layer error %.5f / %.5f, bed u_s error %.4f / %.4f, max u_f %.5g / %.5g m/s\n",
              ha["err_fluid_u_f"].back(), hb["err_fluid_u_f"].back(), ha["err_bed_u_s"].back(),
              hb["err_bed_u_s"].back(), ha["max_u_f"].back(), hb["max_u_f"].back());
  EXPECT_NEAR(ha["err_fluid_u_f"].back(), hb["err_fluid_u_f"].back(), 1e-3);
  EXPECT_NEAR(ha["err_bed_u_s"].back(), hb["err_bed_u_s"].back(), 5e-3);  // ~1: the layer is arrested in both
  EXPECT_NEAR(hb["max_u_f"].back() / ha["max_u_f"].back(), 1.0, 5e-3);
  EXPECT_NEAR(hb["solid_volume_rel"].back(), 0.0, 1e-6);
  if (!HasFailure()) {
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

// N steps, then --resume for M more, against N + M steps in one go: the same state bit for bit, the same profiles
// (numbering continued) and the same history, plus one row for the end of the first segment.
TEST(PoiseuilleBedload, ResumeContinuesTheSameRun) {
  const fs::path a = scratch("resume_a"), b = scratch("resume_b");
  const std::string common = std::string(kCoarse) + " --measure.profile_interval 0.002";
  ASSERT_EQ(run_bin(common + " --time.max_steps 300", a, "run1.log"), 0) << slurp(a / "run1.log");
  ASSERT_EQ(run_bin(common + " --time.max_steps 300 --resume", a, "run2.log"), 0) << slurp(a / "run2.log");
  EXPECT_NE(slurp(a / "run2.log").find("resumed from"), std::string::npos) << slurp(a / "run2.log");
  ASSERT_EQ(run_bin(common + " --time.max_steps 600", b, "run.log"), 0) << slurp(b / "run.log");
  expect_same_checkpoint(a / "checkpoint.h5", b / "checkpoint.h5");
  EXPECT_EQ(slurp(a / "profile_final.csv"), slurp(b / "profile_final.csv"));
  int profiles = 0;
  for (const auto& e : fs::directory_iterator(b)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("profile_0", 0) != 0) continue;
    ++profiles;
    EXPECT_EQ(slurp(a / f), slurp(e.path())) << f;
  }
  EXPECT_GE(profiles, 6);
  auto ha = read_series(a / "history.csv"), hb = read_series(b / "history.csv");
  // The resumed history: the uninterrupted one plus the row of the first segment's end (profile -1, step 300).
  std::vector<std::size_t> keep;
  int segment_ends = 0;
  for (std::size_t r = 0; r < ha["time"].size(); ++r) {
    if (ha["profile"][r] < 0 && ha["step"][r] == 300.0) {
      ++segment_ends;
      continue;
    }
    keep.push_back(r);
  }
  EXPECT_EQ(segment_ends, 1);
  ASSERT_EQ(keep.size(), hb["time"].size());
  for (const auto& [name, col] : hb) {
    if (name == "ms_per_step") continue;
    for (std::size_t r = 0; r < col.size(); ++r)
      EXPECT_TRUE(same_double(ha[name][keep[r]], col[r])) << name << " row " << r << ": " << ha[name][keep[r]]
                                                          << " vs " << col[r];
  }
  if (!HasFailure()) {
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

// The wall-time budget of run_full.sh: SIGINT (timeout -s INT) stops the run with a checkpoint and exit 0, and a
// resumed run continues: contiguous times, profile numbers without gaps. Bad input exits with 2.
TEST(PoiseuilleBedload, SignalStopThenResume) {
  if (std::system("command -v timeout > /dev/null 2>&1") != 0) GTEST_SKIP() << "no timeout(1)";
  const fs::path d = scratch("signal");
  const std::string common = std::string(kCoarse) + " --measure.profile_interval 0.002";
  ASSERT_EQ(run_bin(common + " --time.end 100", d, "run1.log", "timeout --preserve-status -s INT 3"), 0)
      << slurp(d / "run1.log");
  const std::string log1 = slurp(d / "run1.log");
  EXPECT_NE(log1.find("signal 2 received"), std::string::npos) << log1;
  const auto ck = io::read_checkpoint(d / "checkpoint.h5");
  ASSERT_GT(ck.header.step, 0u);
  ASSERT_EQ(run_bin(common + " --time.end 100 --time.max_steps 200 --resume", d, "run2.log"), 0)
      << slurp(d / "run2.log");
  auto h = read_series(d / "history.csv");
  const auto& t = h["time"];
  const auto& k = h["profile"];
  ASSERT_GE(t.size(), 3u);
  double last_k = -1;
  int stops = 0;
  bool checkpoint_row = false;
  for (std::size_t r = 0; r < t.size(); ++r) {
    if (r > 0) {
      EXPECT_GT(t[r], t[r - 1]) << "row " << r;
    }
    if (h["step"][r] == double(ck.header.step)) checkpoint_row = true;
    if (k[r] < 0) {  // the end of a segment, off the profile grid
      ++stops;
      // The signal's stop row is the checkpoint's state; any other stop row is the end of the resumed run. (A signal
      // that lands on a profile step adds no stop row: the profile row is then the checkpoint's state.)
      if (h["step"][r] != double(ck.header.step)) {
        EXPECT_EQ(r, t.size() - 1) << "a stop row that is not the checkpoint's state ends the resumed run";
      }
      continue;
    }
    EXPECT_EQ(k[r], last_k + 1) << "profile numbers continue without gaps, row " << r;
    EXPECT_NEAR(t[r], 0.002 * k[r], 1e-4) << "row " << r;
    char name[32];
    std::snprintf(name, sizeof name, "profile_%04d.csv", int(k[r]));
    EXPECT_TRUE(fs::exists(d / name)) << name;
    last_k = k[r];
  }
  EXPECT_TRUE(checkpoint_row) << "the checkpoint's state (step " << ck.header.step << ") is a row of the history";
  EXPECT_GE(stops, 1) << "a row for the end of a segment";
  EXPECT_LE(stops, 2) << "and one for the end of the resumed segment, unless it ended on a profile";
  EXPECT_GT(h["step"].back(), double(ck.header.step));
  // Common exit code for bad input: H / dp is not an integer.
  EXPECT_EQ(run_bin("--scene.dp 7e-4 --time.max_steps 1", d, "bad.log"), 2) << slurp(d / "bad.log");
  if (!HasFailure()) fs::remove_all(d);
}
