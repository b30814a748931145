/// @file bench_record.hpp
/// @brief One benchmark measurement and its JSON / CSV output (host-only code, kept out of nvcc).
#pragma once

#include <string>
#include <vector>

namespace gransph::bench {

/// A timed stage or kernel of the profiled run, per step.
struct StageTime {
  std::string name;
  double ms_per_step = 0;
  double calls_per_step = 0;
};

/// Everything one case at one size measured.
struct Record {
  std::string case_name, label, card, backend, real_type, version, overrides;
  int dim = 2;
  long long particles = 0, moving_particles = 0;
  double mean_neighbours = 0;       ///< neighbours within the support per moving particle (self excluded)
  long long steps = 0, warmup = 0, repeats = 0;
  double ms_median = 0, ms_min = 0, ms_max = 0;  ///< wall time per step over the repeats
  /// Per repeat, in the order run: the repeats continue one run, so a trend across them is the flow's (a later part
  /// of a dam break rebuilds its lists more often), not noise.
  std::vector<double> ms_repeats, rebuilds_per_step_repeats;
  double particle_steps_per_s = 0;
  double pair_interactions_per_s = 0;  ///< particles x mean neighbours / time per step
  double dt = 0;                       ///< last time step [s]
  double simulated_s_per_wall_s = 0;
  double rebuilds_per_step = 0;        ///< neighbour-list rebuilds per step in the timed window
  double device_bytes_per_particle = -1;  ///< GPU memory taken by the scene / particles (-1: not measured)
  double profiled_ms_per_step = 0;        ///< the profiled run's time per step (synchronises every kernel)
  std::vector<StageTime> stages;
};

/// Appends the records to a JSON file (an array; created if missing) and a CSV file (header written once).
void append_json(const std::string& file, const std::vector<Record>& records);
void append_csv(const std::string& file, const std::vector<Record>& records);
/// A one-screen table.
std::string summary(const Record& r);

}  // namespace gransph::bench

namespace gransph::bench {

/// The benchmark's command line.
struct Options {
  std::string case_name;
  std::vector<std::string> sets;  ///< "name=value" parameter overrides, applied in order
  long long steps = 100, warmup = 20, repeats = 3;
  bool profile = true;
  std::string json, csv, label;
  bool list = false;
};

/// Parses argv (CLI11); returns an exit code when the program should stop (help, error), else -1.
int parse_options(int argc, char** argv, const std::vector<std::string>& cases, Options& o);

}  // namespace gransph::bench
