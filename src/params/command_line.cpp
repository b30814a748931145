/// @file command_line.cpp
/// @brief parse_command_line: tokenizes argv, reads config files, applies options with precedence.
///
/// The tokenizer is our own (not CLI11's parser) so that the accepted syntax and every error message are
/// identical with the CLI11 versions we build against (2.1 and 2.4); CLI11 provides its version string.
#include "gransph/params/command_line.hpp"

#include <fstream>
#include <utility>
#include <vector>

#if __has_include(<CLI/Version.hpp>)
#include <CLI/Version.hpp>
#else
#include <CLI/CLI.hpp>
#endif

#include "gransph/build_info.hpp"
#include "gransph/params/config_file.hpp"
#include "gransph/params/suggest.hpp"
#include "value_text.hpp"

namespace gransph {

namespace pd = params_detail;

namespace {

/// Engine options and whether they take a value: 0 none, 1 required, 2 optional.
struct EngineOption {
  const char* name;
  int value;
};
constexpr EngineOption engine_options[] = {{"config", 1},       {"output", 1},       {"resume", 2},
                                           {"print-config", 0}, {"write-config", 1}, {"help", 0},
                                           {"version", 0},      {"resume-changing", 1}};

const EngineOption* engine_option(const std::string& name) {
  for (const auto& o : engine_options)
    if (name == o.name) return &o;
  return nullptr;
}

/// What the command line asked for, before anything is applied.
struct Request {
  std::vector<std::pair<std::string, std::string>> assignments;  ///< parameter, value text (argv order)
  RunOptions options;
  bool output_given = false;
};

class Tokenizer {
 public:
  Tokenizer(std::vector<std::string> args, const ParamSet& params) : args_(std::move(args)), params_(params) {}

  Request run() {
    Request r;
    for (i_ = 0; i_ < args_.size(); ++i_) {
      const std::string& tok = args_[i_];
      if (tok == "--") {
        if (i_ + 1 < args_.size()) unexpected(args_[i_ + 1]);
        break;
      }
      if (tok == "-o") {
        r.options.output_dir = required_value("--output", "DIR", false, {});
        // An empty name (e.g. -o "$UNSET") must not silently fall back to the default folder.
        if (r.options.output_dir.empty()) throw ParamError("option '--output' needs a directory name", "output");
        r.output_given = true;
        continue;
      }
      if (tok == "-h") continue;  // handled before tokenizing
      if (tok.size() > 2 && tok.compare(0, 2, "--") == 0 && tok[2] != '-') {
        long_option(tok.substr(2), r);
        continue;
      }
      if (!tok.empty() && tok[0] == '-') unknown_option(tok);
      unexpected(tok);
    }
    return r;
  }

 private:
  void long_option(const std::string& body, Request& r) {
    const auto eq = body.find('=');
    const std::string name = body.substr(0, eq);
    const bool has_inline = eq != std::string::npos;
    const std::string inline_value = has_inline ? body.substr(eq + 1) : std::string();
    const std::string option = "--" + name;

    if (const EngineOption* e = engine_option(name)) {
      if (e->value == 0) {
        if (has_inline) throw ParamError("option '" + option + "' takes no value", name);
        if (name == "print-config") r.options.print_config_only = true;
        return;
      }
      if (e->value == 2) {  // --resume [FILE]
        r.options.resume = true;
        if (has_inline) r.options.resume_file = inline_value;
        else if (next_is_value()) r.options.resume_file = args_[++i_];
        return;
      }
      if (name == "resume-changing") {
        const std::string v = required_value(option, "NAME[,NAME...]", has_inline, inline_value);
        std::size_t b = 0;
        while (b <= v.size()) {
          const std::size_t e = std::min(v.find(',', b), v.size());
          const std::string key = v.substr(b, e - b);
          if (key.empty()) throw ParamError("option '--resume-changing' needs parameter names separated by commas", name);
          if (!params_.contains(key)) unknown_option("--" + key);
          r.options.resume_changing.push_back(key);
          b = e + 1;
        }
        return;
      }
      const std::string v = required_value(option, name == "output" ? "DIR" : "FILE", has_inline, inline_value);
      if (name == "config") {
        if (v.empty()) throw ParamError("option '--config' needs a file name", name);
        r.options.config_files.push_back(v);
        r.options.config_file = v;
      } else if (name == "output") {
        if (v.empty()) throw ParamError("option '--output' needs a directory name", name);
        r.options.output_dir = v;
        r.output_given = true;
      } else {
        if (v.empty()) throw ParamError("option '--write-config' needs a file name", name);
        r.options.dump_config_file = v;
      }
      return;
    }

    if (!params_.contains(name)) unknown_option("--" + body);
    const ParamInfo& p = params_.info(name);
    std::string v;
    if (p.kind == ParamKind::Boolean && !has_inline) {
      v = next_is_value() ? args_[++i_] : "true";
    } else {
      std::string hint = p.value_hint();
      const std::string c = p.constraint_text();
      if (!c.empty() && p.kind != ParamKind::String) hint += " " + c;
      if (p.unit != "-") hint += " " + p.unit;
      v = required_value(option, hint, has_inline, inline_value);
    }
    r.assignments.emplace_back(name, v);
  }

  /// True when the next token exists and is not an option (a negative number counts as a value).
  bool next_is_value() const {
    if (i_ + 1 >= args_.size()) return false;
    const std::string& t = args_[i_ + 1];
    if (t.empty() || t[0] != '-') return true;
    return pd::parse_real(t).has_value() || pd::parse_vector(t).has_value();
  }

  /// True when tok looks like one of our options ("--name" or "--name=..."), so it cannot be a value.
  bool is_known_option(const std::string& tok) const {
    if (tok == "-o" || tok == "-h") return true;
    if (tok.size() <= 2 || tok.compare(0, 2, "--") != 0) return false;
    const std::string name = tok.substr(2, tok.find('=') == std::string::npos ? std::string::npos : tok.find('=') - 2);
    return engine_option(name) != nullptr || params_.contains(name);
  }

  std::string required_value(const std::string& option, const std::string& hint, bool has_inline,
                             const std::string& inline_value) {
    if (has_inline) return inline_value;
    if (i_ + 1 >= args_.size() || is_known_option(args_[i_ + 1]))
      throw ParamError("option '" + option + "' needs a value (" + hint + ")", option.substr(2));
    return args_[++i_];
  }

  [[noreturn]] void unknown_option(const std::string& tok) const {
    std::string name = tok;
    while (!name.empty() && name[0] == '-') name.erase(0, 1);
    name = name.substr(0, name.find('='));
    std::vector<std::string> candidates;
    for (const auto& o : engine_options) candidates.emplace_back(o.name);
    for (const auto& p : params_.parameters()) candidates.push_back(p.name);
    const std::string near = nearest_name(name, candidates);
    throw ParamError("unknown option '" + pd::printable(tok.substr(0, tok.find('='))) + "'" +
                         (near.empty() ? std::string() : "; did you mean '--" + near + "'?"),
                     name);
  }

  [[noreturn]] void unexpected(const std::string& tok) const {
    throw ParamError("unexpected argument '" + pd::printable(tok) + "' (parameters are set as --name VALUE)");
  }

  std::vector<std::string> args_;
  const ParamSet& params_;
  std::size_t i_ = 0;
};

/// Index of the first --help/-h or --version before a "--", or -1.
int first_info_request(const std::vector<std::string>& args, bool& is_help) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--") break;
    if (args[i] == "--help" || args[i] == "-h" || args[i] == "--version") {
      is_help = args[i] != "--version";
      return static_cast<int>(i);
    }
  }
  return -1;
}

void write_config(const ParamSet& params, const std::string& path) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw ParamError("cannot write config file '" + pd::printable(path) + "'", path);
  f << params.to_toml();
  f.close();
  if (!f) throw ParamError("cannot write config file '" + pd::printable(path) + "'", path);
}

std::optional<int> parse(int argc, const char* const* argv, const std::string& program_name,
                         const std::string& description, ParamSet& params, RunOptions& options, std::ostream& out) {
  std::vector<std::string> args;
  if (argv != nullptr)
    for (int i = 1; i < argc; ++i)
      if (argv[i] != nullptr) args.emplace_back(argv[i]);

  bool is_help = false;
  if (first_info_request(args, is_help) >= 0) {
    out << (is_help ? help_text(program_name, description, params) : version_text(program_name));
    return 0;
  }

  Request r = Tokenizer(std::move(args), params).run();
  for (const auto& file : r.options.config_files) read_config_file(params, file);
  for (const auto& [name, value] : r.assignments)
    params.set(name, value, ParamSource::CommandLine, " on the command line");
  params.validate();

  if (!r.options.resume_changing.empty() && !r.options.resume)
    throw ParamError("option '--resume-changing' needs --resume", "resume-changing");
  if (!r.output_given) r.options.output_dir = options.output_dir;
  if (r.options.output_dir.empty()) r.options.output_dir = "out/" + program_name;
  if (!r.options.dump_config_file.empty()) write_config(params, r.options.dump_config_file);
  options = std::move(r.options);
  if (options.print_config_only) {
    out << params.to_toml();
    return 0;
  }
  return std::nullopt;
}

std::string or_none(const char* s) {
  const std::string t = pd::trim(s ? s : "");
  return t.empty() ? "none" : t;
}

}  // namespace

std::optional<int> parse_command_line(int argc, const char* const* argv, const std::string& program_name,
                                      const std::string& description, ParamSet& params, RunOptions& options,
                                      std::ostream& out, std::ostream& err) {
  std::string message;
  try {
    return parse(argc, argv, program_name, description, params, options, out);
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "unexpected internal error while reading the command line";
  }
  try {
    err << program_name << ": error: " << message << "\n"
        << "Run '" << program_name << " --help' to list the options and parameters.\n";
  } catch (...) {
    // A throwing error stream must not turn a usage error into a crash.
  }
  return 2;
}

std::string version_text(const std::string& program_name) {
  namespace bi = build_info;
  std::string s = program_name + " (GranSPH " + bi::version + ")\n";
  const std::pair<const char*, std::string> rows[] = {
      {"backend", or_none(bi::backend)},
      {"architecture", or_none(bi::arch)},
      {"real type", or_none(bi::real_type)},
      {"build type", or_none(bi::build_type)},
      {"C++ compiler", or_none(bi::cxx_compiler)},
      {"CUDA compiler", or_none(bi::cuda_compiler)},
      {"HDF5", or_none(bi::hdf5_version)},
      {"Eigen", or_none(bi::eigen_version)},
      {"VTK", or_none(bi::vtk_version)},
      {"Thrust", or_none(bi::thrust_source)},
      {"CLI11", CLI11_VERSION},
  };
  for (const auto& [key, value] : rows) s += "  " + std::string(key) + ":" + std::string(15 - std::string(key).size(), ' ') + value + "\n";
  return s;
}

}  // namespace gransph
