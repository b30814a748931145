// gransph_bench: times the step loop of a problem at a given size (issue 6). Each case is a problem binary's scene
// (the same build<D>, parameters and on_step hook as the binary), so what is timed is what a user runs, minus the
// frame and checkpoint output. See docs/performance.md for how the figures are used.
//
//   gransph_bench --case column_collapse --set scene.dp=0.002 --set time.fixed_dt=1e-5 --steps 500 --json out.json
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench_record.hpp"
#include "column_collapse_problem.hpp"
#include "dam_break_problem.hpp"
#include "dry_collapse_problem.hpp"
#include "gransph/build_info.hpp"
#include "gransph/core/profiler.hpp"
#include "gransph/solver/deferred_check.hpp"
#include "gransph/solver/solver_output.hpp"
#include "hydrostatic_problem.hpp"
#include "poiseuille_problem.hpp"
#include "spheric_dam_break_problem.hpp"
#include "static_bed_problem.hpp"

using namespace gransph;
namespace fs = std::filesystem;

namespace {

/// Free device memory (CUDA), to measure what a scene takes; 0 on the CPU backend.
std::size_t device_free_bytes() {
#if defined(GRANSPH_BACKEND_CUDA)
  std::size_t free_b = 0, total = 0;
  cuda_check(cudaMemGetInfo(&free_b, &total), "cudaMemGetInfo");
  return free_b;
#else
  return 0;
#endif
}

/// Wall time of a block of device work: CUDA events on the GPU, the steady clock on the CPU.
class Timer {
 public:
  Timer() {
#if defined(GRANSPH_BACKEND_CUDA)
    cuda_check(cudaEventCreate(&a_), "cudaEventCreate");
    cuda_check(cudaEventCreate(&b_), "cudaEventCreate");
#endif
  }
  ~Timer() {
#if defined(GRANSPH_BACKEND_CUDA)
    cudaEventDestroy(a_);
    cudaEventDestroy(b_);
#endif
  }
  void start() {
#if defined(GRANSPH_BACKEND_CUDA)
    cuda_check(cudaEventRecord(a_), "cudaEventRecord");
#else
    t0_ = std::chrono::steady_clock::now();
#endif
  }
  /// Seconds since start(), after the device has finished.
  double stop() {
#if defined(GRANSPH_BACKEND_CUDA)
    cuda_check(cudaEventRecord(b_), "cudaEventRecord");
    cuda_check(cudaEventSynchronize(b_), "cudaEventSynchronize");
    float ms = 0;
    cuda_check(cudaEventElapsedTime(&ms, a_, b_), "cudaEventElapsedTime");
    return ms * 1e-3;
#else
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
#endif
  }

 private:
#if defined(GRANSPH_BACKEND_CUDA)
  cudaEvent_t a_{}, b_{};
#else
  std::chrono::steady_clock::time_point t0_{};
#endif
};

/// Neighbours within the support of each moving particle (self excluded), counted once on the device.
template <int D>
struct CountNeighbours {
  CellGrid<D, real> grid;
  const index_t* cs;
  const index_t* ce;
  const Vec<D, real>* pos;
  const std::uint8_t* type;
  real r2;
  double* out;
  GRANSPH_HD void operator()(index_t i) const {
    if (type[i] != static_cast<std::uint8_t>(ParticleType::fluid)) {
      out[i] = 0;
      return;
    }
    double c = 0;
    for_each_neighbour(grid, cs, ce, pos, pos[i], r2, [&](index_t b, const Vec<D, real>&, real) { c += b != i; });
    out[i] = c;
  }
};

template <int D>
double mean_neighbours(const HostParticles<D>& h, const Domain<D>& dom, real support) {
  const auto grid = make_cell_grid<D, real>(dom.lo, dom.hi, dom.periodic, support);
  NeighbourSearch<D> ns;
  ns.configure(grid);
  DeviceBuffer<Vec<D, real>> pos, sorted;
  DeviceBuffer<std::uint8_t> type, stype;
  DeviceBuffer<index_t> id;
  pos.upload(h.pos);
  type.upload(h.type);
  id.upload(h.id);
  const index_t n = static_cast<index_t>(h.size());
  ns.build(pos.data(), type.data(), id.data(), n);
  sorted.resize(n);
  stype.resize(n);
  gather(ns.permutation(), pos.data(), sorted.data(), n);
  gather(ns.permutation(), type.data(), stype.data(), n);
  DeviceBuffer<double> count(n);
  parallel_for("count_neighbours", n,
               CountNeighbours<D>{grid, ns.cell_start(), ns.cell_end(), sorted.data(), stype.data(), support * support,
                                  count.data()});
  // The counts are in the sorted order (walls count 0): sum them all. (Until session 4 this summed c[i] where the
  // unsorted h.type[i] was fluid, a wrong subset; the "neighbours" and pairs/s of earlier records are off by 1-5 % in 2D and 20-35 % in 3D.)
  const auto c = count.download();
  double sum = 0;
  for (double v : c) sum += v;
  long long moving = 0;
  for (auto t : h.type) moving += t == static_cast<std::uint8_t>(ParticleType::fluid);
  return moving ? sum / moving : 0.0;
}

template <class P, int D>
bench::Record run_case(const P& problem, ParamSet& params, const bench::Options& o) {
  using Feat = typename P::template features<D>;
  using Solver = SolverFor<Feat>;
  const fs::path tmp = fs::temp_directory_path() / ("gransph_bench_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  device_synchronize("benchmark start");
  const std::size_t free0 = device_free_bytes();
  std::unique_ptr<Solver> solver;
  {
    const auto scene = problem.template build<D>(params);
    solver = SolverOutput<Solver>::make(scene, scene.particles, numerics_from(params));
  }
  Solver& s = *solver;
  // `count` steps of the driver's loop without frame or checkpoint output: the solver advances to the problem's
  // next event (a gate, its own measurements every output.probe_interval), where the problem's hook runs. With
  // launch-ahead (GranularSolver::advance) the steps in between are launched before the last one is read back, as
  // in the problem binary.
  auto run_steps = [&](long long count) {
    for (long long done = 0; done < count;) {
      const double horizon = problem.template next_event<D>(s, params);
      done += static_cast<long long>(
          advance_solver(s, 0, horizon, static_cast<std::uint64_t>(count - done), [] { return true; }));
      profile::Scope prof("stage:problem hook");
      problem.template on_step<D>(s, params, tmp);
    }
  };
  problem.template on_step<D>(s, params, tmp);
  run_steps(o.warmup);
  device_synchronize("benchmark warm-up");

  bench::Record r;
  r.case_name = o.case_name;
  r.label = o.label;
  r.card = device_description();
  r.backend = build_info::backend;
  r.real_type = build_info::real_type;
  r.version = build_info::version;
  for (const auto& x : o.sets) r.overrides += (r.overrides.empty() ? "" : " ") + x;
  r.dim = D;
  r.particles = s.size();
  r.steps = o.steps;
  r.warmup = o.warmup;
  r.repeats = o.repeats;
  // after the warm-up: buffers allocated at the first rebuild or solve (Verlet lists, the implicit table) count too
  if (free0 > 0) r.device_bytes_per_particle = double(free0 - device_free_bytes()) / double(s.size());

  std::vector<double> ms;
  Timer timer;
  const std::uint64_t builds0 = s.neighbour_builds();
  const double t0 = s.time();
  double wall = 0;
  for (long long rep = 0; rep < o.repeats; ++rep) {
    const std::uint64_t builds_rep = s.neighbour_builds();
    timer.start();
    run_steps(o.steps);
    const double sec = timer.stop();
    wall += sec;
    ms.push_back(1e3 * sec / double(o.steps));
    r.rebuilds_per_step_repeats.push_back(double(s.neighbour_builds() - builds_rep) / double(o.steps));
  }
  r.ms_repeats = ms;
  std::sort(ms.begin(), ms.end());
  r.ms_median = ms[ms.size() / 2];
  r.ms_min = ms.front();
  r.ms_max = ms.back();
  r.rebuilds_per_step = double(s.neighbour_builds() - builds0) / double(o.steps * o.repeats);
  r.dt = s.dt();
  r.simulated_s_per_wall_s = (s.time() - t0) / wall;
  r.particle_steps_per_s = double(s.size()) / (1e-3 * r.ms_median);

  const auto h = s.snapshot();
  long long moving = 0;
  for (auto t : h.type) moving += t == static_cast<std::uint8_t>(ParticleType::fluid);
  r.moving_particles = moving;
  const SmoothingKernel<D, real> W(s.model().kernel, s.model().h);
  r.mean_neighbours = mean_neighbours<D>(h, s.domain(), W.support());
  r.pair_interactions_per_s = double(moving) * r.mean_neighbours / (1e-3 * r.ms_median);

  if (o.profile) {
    profile::reset();
    profile::set_enabled(true);
    Timer pt;
    pt.start();
    run_steps(o.steps);
    r.profiled_ms_per_step = 1e3 * pt.stop() / double(o.steps);
    profile::set_enabled(false);
    for (const auto& e : profile::entries())
      r.stages.push_back(bench::StageTime{e.name, 1e3 * e.seconds / double(o.steps), double(e.calls) / double(o.steps)});
  }
  problem.template on_finish<D>(s, params, tmp);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return r;
}

template <class P>
bench::Record run(const bench::Options& o) {
  P problem;
  ParamSet params;
  problem.declare(params);
  for (const auto& kv : o.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw ParamError("--set expects name=value, got '" + kv + "'");
    params.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  params.validate();
  const int dim = problem.dimension(params);
  if (dim == 2) {
    if constexpr (P::supports_2d) return run_case<P, 2>(problem, params, o);
  } else if (dim == 3) {
    if constexpr (P::supports_3d) return run_case<P, 3>(problem, params, o);
  }
  throw ParamError("case " + o.case_name + " does not run in " + std::to_string(dim) + "D");
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> cases{"dam_break",       "hydrostatic",  "poiseuille",       "static_bed",
                                       "column_collapse", "dry_collapse", "spheric_dam_break"};
  bench::Options o;
  if (const int rc = bench::parse_options(argc, argv, cases, o); rc >= 0) return rc;
  if (o.list) {
    for (const auto& c : cases) std::cout << c << "\n";
    return 0;
  }
  try {
    bench::Record r;
    if (o.case_name == "dam_break") r = run<problems::DamBreakProblem>(o);
    else if (o.case_name == "hydrostatic") r = run<problems::HydrostaticProblem>(o);
    else if (o.case_name == "poiseuille") r = run<problems::PoiseuilleProblem>(o);
    else if (o.case_name == "static_bed") r = run<problems::StaticBedProblem>(o);
    else if (o.case_name == "column_collapse") r = run<problems::ColumnCollapseProblem>(o);
    else if (o.case_name == "dry_collapse") r = run<problems::DryCollapseProblem>(o);
    else if (o.case_name == "spheric_dam_break") r = run<problems::SphericDamBreakProblem>(o);
    else {
      std::cerr << "gransph_bench: error: unknown case '" << o.case_name << "' (--list shows them)\n";
      return 2;
    }
    std::cout << bench::summary(r);
    if (!o.json.empty()) bench::append_json(o.json, {r});
    if (!o.csv.empty()) bench::append_csv(o.csv, {r});
  } catch (const ParamError& e) {
    std::cerr << "gransph_bench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "gransph_bench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "gransph_bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
