/// @file run_problem.hpp
/// @brief The main program of a problem binary: parameters, scene, step loop, output, checkpoints and restart.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "gransph/build_info.hpp"
#include "gransph/io/atomic_file.hpp"
#include "gransph/io/io.hpp"
#if defined(GRANSPH_HAVE_VTK)
#include "gransph/io/vtp_writer.hpp"
#endif
#include "gransph/params/command_line.hpp"
#include "gransph/params/param_error.hpp"
#include "gransph/solver/deferred_check.hpp"
#include "gransph/solver/particle_io.hpp"
#include "gransph/solver/problem.hpp"
#include "gransph/solver/solver_output.hpp"
#include "gransph/solver/stop_signal.hpp"

namespace gransph {

/// Exit codes of problem binaries.
enum ExitCode : int { kExitOk = 0, kExitBadInput = 2, kExitNumerical = 3, kExitIo = 4 };

namespace detail {

/// Conjugate-gradient iterations done so far by a solver with an implicit viscosity (0 for other solvers).
template <class S>
auto implicit_iterations_of(const S& s, int) -> decltype(s.implicit_iterations_total(), std::uint64_t()) {
  return s.implicit_iterations_total();
}
template <class S>
std::uint64_t implicit_iterations_of(const S&, long) {
  return 0;
}

/// Steps a granular solver launched before the record of the step before was read back (0 for other solvers).
template <class S>
auto steps_launched_ahead_of(const S& s, int) -> decltype(s.steps_launched_ahead(), std::uint64_t()) {
  return s.steps_launched_ahead();
}
template <class S>
std::uint64_t steps_launched_ahead_of(const S&, long) {
  return 0;
}

/// Formats seconds as h:mm:ss.
inline std::string hms(double s) {
  if (!(s >= 0) || s > 1e8) return "--:--:--";
  const long t = static_cast<long>(s + 0.5);
  char b[32];
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

/// Applies the parameters recorded in a checkpoint (flat JSON, one "name": value per line) on resume: parameters
/// left at their default take the checkpoint's value; one set explicitly to a different value is an error, except
/// the run-control ones (time.end, time.max_steps, output.*), which may change between segments of a run, and those
/// named in `changing` (--resume-changing), which then keep the value given now.
void apply_checkpoint_parameters(ParamSet& params, const std::string& json, const std::string& file,
                                 const std::vector<std::string>& changing = {});

/// Fraction-free grid of output times: the first multiple of `interval` strictly after t.
inline double next_multiple(double t, double interval) {
  return (std::floor(t / interval + 1e-9) + 1.0) * interval;
}

/// A checkpoint's neighbour rebuild decision: 0 or 1, or -1 where it has none (an older checkpoint).
/// `field`: solver_neighbour_rebuild_due, or solver_neighbour_rebuild_due_after (launch-ahead's decision for the
/// step after the next one, also -1 where none was made).
inline int rebuild_due_from_checkpoint(const io::Checkpoint& ck, const char* field = "solver_neighbour_rebuild_due") {
  if (!ck.has_field(field)) return -1;
  const auto v = ck.field(field).to_vector<double>();
  return v.empty() || v[0] < 0 ? -1 : (v[0] != 0 ? 1 : 0);
}

/// The checkpoint that --resume continues from: the one given, else the output folder's.
inline std::filesystem::path resume_checkpoint(const RunOptions& opt) {
  return opt.resume_file.empty() ? std::filesystem::path(opt.output_dir) / "checkpoint.h5"
                                 : std::filesystem::path(opt.resume_file);
}

template <class P, int D>
int run_dimension(const P& problem, ParamSet& params, const RunOptions& opt) {
  namespace fs = std::filesystem;
  using Feat = typename P::template features<D>;
  using Solver = SolverFor<Feat>;
  using Out = SolverOutput<Solver>;
  const fs::path out = opt.output_dir;

  // On resume, read (and check) the checkpoint before anything is built or written.
  std::unique_ptr<io::Checkpoint> ck;
  if (opt.resume) {
    const fs::path file = resume_checkpoint(opt);
    ck = std::make_unique<io::Checkpoint>(io::read_checkpoint(file));
    io::check_checkpoint_compatible(*ck, kCheckpointFormatVersion, problem.name(), D, real_type_name());
    apply_checkpoint_parameters(params, ck->header.extra_json, file.string(), opt.resume_changing);
  }
  const auto scene = problem.template build<D>(params);
  const Numerics num = numerics_from(params);
  std::unique_ptr<Solver> solver =
      Out::make(scene, ck ? particles_from_checkpoint<D>(*ck) : scene.particles, num);
  Solver& s = *solver;
  if (ck) {
    s.set_clock(ck->header.time, ck->header.step, ck->header.dt);
    // The neighbour lists of the checkpoint, so that the resumed run is bit-identical (absent: rebuilt).
    if (ck->has_field("neighbour_reference_position"))
      s.restore_neighbour_reference(vectors_from_checkpoint<D>(*ck, "neighbour_reference_position"),
                                    rebuild_due_from_checkpoint(*ck),
                                    rebuild_due_from_checkpoint(*ck, "solver_neighbour_rebuild_due_after"));
  }
  io::ensure_writable_directory(out);

  const double t_end = params.real("time.end");
  const std::uint64_t max_steps = static_cast<std::uint64_t>(params.integer("time.max_steps"));
  const double frame_dt = params.real("output.frame_interval");
  const double probe_dt = params.real("output.probe_interval");
  const double ck_dt = params.real("output.checkpoint_interval");
  const double progress_dt = params.real("output.progress_interval");
  std::cout << problem.name() << " (" << D << "D): " << s.size() << " particles on " << device_description()
            << "; backend " << build_info::backend << ", real " << build_info::real_type << "; h = " << s.model().h
            << " m; output in " << out.string() << "\n";
  if (ck) std::cout << "resumed from " << ck->source.string() << " at t = " << s.time() << " s, step " << s.steps() << "\n";
  io::write_text_file_atomic(out / "run-config.toml", params.to_toml());

  io::FrameWriterOptions fopt;
  if (ck) fopt.resume_up_to_step = s.steps();
  io::FrameWriter frames(out, "frames", fopt);
#if defined(GRANSPH_HAVE_VTK)
  // With VTK present, every frame is also written as .vtp (VTK's XML writer) with a frames.pvd series.
  io::VtpSeriesWriter vtp(out, "frames", ck ? s.time() : -1.0);
#endif

  // Series: diagnostics, and the probe points. Their rows are also kept in the checkpoint, so a resumed run
  // continues the same files instead of starting them anew.
  std::vector<std::string> dcols{"time", "step", "dt", "dt_adaptive", "dt_limit"};
  std::vector<std::string> dunits{"s", "-", "s", "s", "0 acoustic; 1 force; 2 viscous; 3 fixed"};
  for (const auto& c : Out::diag_columns()) dcols.push_back(c);
  for (const auto& u : Out::diag_units()) dunits.push_back(u);
  io::SeriesWriter diag(out / "diagnostics", dcols, dunits);
  const auto probe_points = problem.template probes<D>(params);
  std::vector<Vec<D, real>> probe_pos;
  std::vector<std::string> pcols{"time", "step"}, punits{"s", "-"};
  for (const auto& pp : probe_points) {
    probe_pos.push_back(pp.position);
    const auto cols = Solver::probe_columns();
    const auto units = Solver::probe_units();
    for (std::size_t k = 0; k < cols.size(); ++k) {
      pcols.push_back(cols[k] + "_" + pp.name);
      punits.push_back(units[k]);
    }
  }
  std::unique_ptr<io::SeriesWriter> probes;
  if (!probe_points.empty()) {
    probes = std::make_unique<io::SeriesWriter>(out / "probes", pcols, punits);
    std::vector<double> coords;
    for (const auto& pp : probe_points)
      for (int a = 0; a < D; ++a) coords.push_back(pp.position[a]);
    probes->set_attribute("probe_positions", coords);
    std::string names;
    for (const auto& pp : probe_points) names += (names.empty() ? "" : ",") + pp.name;
    probes->set_attribute("probe_names", names);
  }
  std::vector<double> diag_rows, probe_rows;  // flat copies, saved in checkpoints
  auto restore_series = [&](const char* field, io::SeriesWriter* w, std::vector<double>& rows, std::size_t ncol) {
    if (!ck || !w || !ck->has_field(field)) return;
    const auto& f = ck->field(field);
    if (static_cast<std::size_t>(f.components) != ncol) return;  // columns changed: start afresh
    rows = f.to_vector<double>();
    for (std::size_t r = 0; r < f.count; ++r)
      w->append(std::vector<double>(rows.begin() + r * ncol, rows.begin() + (r + 1) * ncol));
  };
  restore_series("series_diagnostics", &diag, diag_rows, dcols.size());
  restore_series("series_probes", probes.get(), probe_rows, pcols.size());

  std::uint64_t last_frame_step = ck ? s.steps() : ~std::uint64_t(0);
  std::uint64_t last_sample_step = ck ? s.steps() : ~std::uint64_t(0);
  auto write_frame = [&]() {
    FrameFields<D> f;
    Out::frame(s, f);
    frames.write(io::FrameInfo{s.time(), s.steps(), D}, f.views);
#if defined(GRANSPH_HAVE_VTK)
    vtp.write(io::FrameInfo{s.time(), s.steps(), D}, f.views);
#endif
    last_frame_step = s.steps();
  };
  auto write_checkpoint = [&](const fs::path& file) {
    FrameFields<D> f;
    Out::frame(s, f);
    add_checkpoint_field_views(f);
    f.views.push_back(io::make_field("series_diagnostics", diag_rows.data(), diag_rows.size() / dcols.size(),
                                     static_cast<int>(dcols.size()), "-"));
    if (probes)
      f.views.push_back(io::make_field("series_probes", probe_rows.data(), probe_rows.size() / pcols.size(),
                                       static_cast<int>(pcols.size()), "-"));
    const auto ref = s.neighbour_reference();
    const double due = s.neighbour_rebuild_due() ? 1.0 : 0.0;
    const double due_after = s.neighbour_rebuild_due_after();
    if (ref.size() == s.size()) {
      f.views.push_back(io::make_field("neighbour_reference_position", &ref[0][0], ref.size(), D, "m"));
      f.views.push_back(io::make_field("solver_neighbour_rebuild_due", &due, 1, 1, "-"));
      f.views.push_back(io::make_field("solver_neighbour_rebuild_due_after", &due_after, 1, 1, "-"));
    }
    io::CheckpointHeader h{kCheckpointFormatVersion, problem.name(), build_info::version, real_type_name(), D,
                           s.time(), s.steps(), s.dt(), static_cast<std::uint64_t>(s.size()), params.to_json()};
    io::write_checkpoint(file, h, f.views);
    // Flush the series with every checkpoint, so a killed run keeps them up to the last checkpoint.
    diag.flush();
    if (probes) probes->flush();
  };
  auto sample = [&]() {
    std::vector<double> row{s.time(), double(s.steps()), s.dt(), s.dt_adaptive(), double(int(s.dt_limit()))};
    for (double v : Out::diag(s)) row.push_back(v);
    diag.append(row);
    diag_rows.insert(diag_rows.end(), row.begin(), row.end());
    if (probes) {
      const auto rows = s.probe(probe_pos);
      std::vector<double> pr{s.time(), double(s.steps())};
      for (const auto& r : rows) pr.insert(pr.end(), r.begin(), r.end());
      probes->append(pr);
      probe_rows.insert(probe_rows.end(), pr.begin(), pr.end());
    }
    last_sample_step = s.steps();
  };

  install_stop_handlers();
  if (!ck) s.check_state();  // a scene that starts non-finite or out of range stops before its first frame
  problem.template on_step<D>(s, params, out);
  if (!ck) {
    if (frame_dt > 0) write_frame();
    sample();
  }
  double next_frame = frame_dt > 0 ? next_multiple(s.time(), frame_dt) : 1e300;
  double next_probe = probe_dt > 0 ? next_multiple(s.time(), probe_dt) : 1e300;
  double next_checkpoint = ck_dt > 0 ? next_multiple(s.time(), ck_dt) : 1e300;

  using clock = std::chrono::steady_clock;
  const auto wall0 = clock::now();
  auto last_progress = wall0;
  const std::uint64_t step0 = s.steps();
  std::uint64_t progress_step = step0, progress_cg = implicit_iterations_of(s, 0);
  const double t0 = s.time();
  bool interrupted = false;
  static_assert(!has_own_on_step<P, D, Solver>() || has_own_next_event<P, D, Solver>(),
                "a problem with its own on_step must declare next_event<D>(solver, params): the earliest time at which "
                "on_step acts or measures (the run loop advances the solver up to it without calling on_step)");
  // The steps up to the next output, problem event or end run in one advance (GranularSolver::advance may then
  // launch each step before the last one's record is read back); the loop body runs where the old loop, which
  // stepped one at a time, would have found something to do. An output is due when the clock is within eps of its
  // time (below), so the horizon stops twice that short of it.
  auto short_of = [](double t) { return t - 2e-9 * std::max(1.0, std::abs(t)); };
  // Ask after every step: a signal, or a progress line due, ends the advance.
  auto keep_going = [&] {
    return !stop_requested() && std::chrono::duration<double>(clock::now() - last_progress).count() < progress_dt;
  };
  try {
    while (s.time() < t_end && (max_steps == 0 || s.steps() - step0 < max_steps)) {
      const double horizon = std::min({short_of(next_probe), short_of(next_frame), short_of(next_checkpoint), t_end,
                                       problem.template next_event<D>(s, params)});
      const std::uint64_t left = max_steps == 0 ? ~std::uint64_t(0) : max_steps - (s.steps() - step0);
      advance_solver(s, 0, horizon, left, keep_going);
      const double eps = 1e-9 * std::max(1.0, s.time());
      // A state an output reads is checked first (the step may have left its check to the next one).
      if (s.time() >= std::min({next_probe, next_frame, next_checkpoint}) - eps) check_deferred_state(s, 0);
      problem.template on_step<D>(s, params, out);
      if (s.time() >= next_probe - eps) {
        sample();
        next_probe = next_multiple(s.time(), probe_dt);
      }
      if (s.time() >= next_frame - eps) {
        write_frame();
        next_frame = next_multiple(s.time(), frame_dt);
      }
      if (s.time() >= next_checkpoint - eps) {
        write_checkpoint(out / "checkpoint.h5");
        next_checkpoint = next_multiple(s.time(), ck_dt);
      }
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= progress_dt) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - wall0).count();
        const double sps = (s.steps() - step0) / wall;
        const double eta = (t_end - s.time()) / ((s.time() - t0) / wall);
        std::printf("t = %.5g / %.4g s  dt = %.3e s (%s)  %.1f steps/s  %.3e particle-steps/s  ETA %s", s.time(),
                    t_end, s.dt(), to_string(s.dt_limit()), sps, sps * s.size(), hms(eta).c_str());
        // the implicit viscosity's cost: CG iterations per step since the last progress line
        const std::uint64_t cg = implicit_iterations_of(s, 0);
        if (cg > progress_cg && s.steps() > progress_step)
          std::printf("  CG %.1f it/step", double(cg - progress_cg) / double(s.steps() - progress_step));
        std::printf("\n");
        progress_step = s.steps();
        progress_cg = cg;
        std::fflush(stdout);
      }
      if (const int sig = stop_requested()) {
        std::cout << "signal " << sig << " received at t = " << s.time() << " s (step " << s.steps()
                  << "): writing a final frame and a checkpoint; continue with --resume\n";
        interrupted = true;
        break;
      }
    }
    check_deferred_state(s, 0);  // the last state, before the final frame and checkpoint
  } catch (const NumericalError& e) {
    std::cerr << "error: " << e.what() << "\n";
    try {
      problem.template on_finish<D>(s, params, out);
    } catch (const std::exception&) {
    }
    // Keep the failed state for inspection, beside (not over) the last good checkpoint.
    try {
      write_frame();
      write_checkpoint(out / "checkpoint-failed.h5");
    } catch (const std::exception& e2) {
      std::cerr << "error: could not write the failed state: " << e2.what() << "\n";
    }
    std::cerr << "the failed state is in " << (out / "checkpoint-failed.h5").string()
              << "; the last good checkpoint (if any) is " << (out / "checkpoint.h5").string() << "\n";
    return kExitNumerical;
  }
  if (last_sample_step != s.steps()) sample();
  problem.template on_finish<D>(s, params, out);
  if (last_frame_step != s.steps()) write_frame();  // the final state is always a frame
  write_checkpoint(out / "checkpoint.h5");
  const double wall = std::chrono::duration<double>(clock::now() - wall0).count();
  const double steps = double(s.steps() - step0);
  std::printf("done: t = %.6g s, %llu steps in %.2f s wall (%.3f ms/step, %.3e particle-steps/s), %llu neighbour builds",
              s.time(), static_cast<unsigned long long>(s.steps()), wall, steps > 0 ? 1e3 * wall / steps : 0.0,
              steps > 0 ? steps * s.size() / wall : 0.0, static_cast<unsigned long long>(s.neighbour_builds()));
  if (const std::uint64_t ahead = steps_launched_ahead_of(s, 0); ahead > 0)
    std::printf(", %llu steps launched ahead", static_cast<unsigned long long>(ahead));
  if (const std::uint64_t cg = implicit_iterations_of(s, 0); cg > 0 && steps > 0)
    std::printf(", %.1f CG iterations per step", double(cg) / steps);  // total since the start (or the resume)
  std::printf("\n");
  if (!interrupted) problem.template report<D>(s, params, std::cout);
  return kExitOk;
}

}  // namespace detail

/// Runs problem P from the command line; returns the process exit code. P derives from Problem and provides
/// `template <int D> using features`, `build<D>`, `probes<D>`, `report<D>(solver, params, out)` and
/// `static constexpr bool supports_2d, supports_3d`.
template <class P>
int run_problem(int argc, char** argv) {
  P problem;
  ParamSet params;
  RunOptions opt;
  const std::string prog = "gransph_" + problem.name();
  try {
    problem.declare(params);
  } catch (const std::exception& e) {
    std::cerr << prog << ": internal error declaring parameters: " << e.what() << "\n";
    return 1;
  }
  if (auto rc = parse_command_line(argc, argv, prog, problem.description(), params, opt)) return *rc;
  if (opt.print_config_only) return 0;
  try {
    int dim = problem.dimension(params);
    // A resumed run keeps the checkpoint's dimension unless scene.dim is given: its other parameters come from the
    // checkpoint too (apply_checkpoint_parameters), but the dimension picks the program before they are read. A
    // missing or unreadable checkpoint is reported by the run itself, with its usual message.
    if (opt.resume && params.contains("scene.dim") && params.source("scene.dim") == ParamSource::Default) {
      const std::filesystem::path file = detail::resume_checkpoint(opt);
      try {
        if (std::filesystem::exists(file)) dim = io::read_checkpoint_header(file).dim;
      } catch (const std::exception&) {
      }
    }
    if (dim == 2) {
      if constexpr (P::supports_2d) return detail::run_dimension<P, 2>(problem, params, opt);
    } else if (dim == 3) {
      if constexpr (P::supports_3d) return detail::run_dimension<P, 3>(problem, params, opt);
    }
    std::cerr << prog << ": error: problem " << problem.name() << " does not run in " << dim << "D\n";
    return kExitBadInput;
  } catch (const ParamError& e) {
    std::cerr << prog << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << prog << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const io::IoError& e) {
    std::cerr << prog << ": error: " << e.what() << "\n";
    return kExitIo;
  } catch (const NumericalError& e) {
    std::cerr << prog << ": error: " << e.what() << "\n";
    return kExitNumerical;
  } catch (const std::exception& e) {
    std::cerr << prog << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace gransph
