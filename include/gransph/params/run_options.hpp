/// @file run_options.hpp
/// @brief The standard engine options that every problem binary accepts on its command line.
#pragma once

#include <string>
#include <vector>

namespace gransph {

/// Engine options filled by parse_command_line() (they are not parameters: they are not written to
/// config files and cannot be set from one).
struct RunOptions {
  /// Output directory (--output DIR, -o DIR). When left empty, parse_command_line() sets it to
  /// "out/<program_name>"; a value pre-set by the program is kept unless --output is given.
  std::string output_dir;
  /// The last config file read (--config FILE); empty when none. All of them are in config_files.
  std::string config_file;
  /// Every --config FILE in command-line order (later files override earlier ones).
  std::vector<std::string> config_files;
  /// --resume [FILE]: continue from a checkpoint.
  bool resume = false;
  /// The checkpoint given to --resume; empty means "the latest checkpoint in output_dir".
  std::string resume_file;
  /// --resume-changing NAME[,NAME...]: parameters that may differ from the checkpoint's on resume (the run goes on
  /// with the new values, e.g. a stiffer solid for holding a deposit); others must match it.
  std::vector<std::string> resume_changing;
  /// --print-config: the TOML of all parameters was printed; the program should stop.
  bool print_config_only = false;
  /// --write-config FILE: the TOML of all (final) parameters was written to this file; the run goes on.
  std::string dump_config_file;
};

}  // namespace gransph
