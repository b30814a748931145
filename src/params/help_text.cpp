/// @file help_text.cpp
/// @brief The --help text of a problem binary, generated from its declared parameters.
#include <algorithm>
#include <vector>

#include "gransph/params/command_line.hpp"

namespace gransph {

namespace {

struct HelpRow {
  std::string option;  ///< "--fluid.rho0 REAL"
  std::string text;    ///< description
};

constexpr std::size_t max_column = 34;

/// Width of the option column: the longest option that fits max_column.
std::size_t column_width(const std::vector<HelpRow>& rows, std::size_t width) {
  for (const auto& r : rows)
    if (r.option.size() <= max_column) width = std::max(width, r.option.size());
  return width;
}

/// Two columns; options longer than the column get their description on the next line.
void write_rows(std::string& out, const std::vector<HelpRow>& rows, std::size_t width) {
  for (const auto& r : rows) {
    out += "  " + r.option;
    if (r.option.size() <= width) {
      out += std::string(width - r.option.size() + 2, ' ');
    } else {
      out += "\n" + std::string(width + 4, ' ');
    }
    out += r.text + "\n";
  }
}

std::string describe(const ParamInfo& p) {
  std::string s = p.help;
  if (p.unit != "-") s += " [" + p.unit + "]";
  std::string d = format_value(p.default_value);
  if (p.kind == ParamKind::String) d = "'" + d + "'";
  s += " (default: " + d;
  const std::string c = p.constraint_text();
  if (!c.empty()) {
    if (p.kind == ParamKind::Real || p.kind == ParamKind::Integer) s += "; range: " + c;
    else s += "; " + c;
  }
  return s + ")";
}

}  // namespace

std::string help_text(const std::string& program_name, const std::string& description, const ParamSet& params) {
  std::string out = program_name + (description.empty() ? std::string() : " - " + description) + "\n\n";
  out += "Usage: " + program_name + " [options] [--section.name VALUE]...\n\n";
  out += "Parameters are set, in increasing precedence, by their defaults, by config files (--config) and by\n"
         "--name VALUE (or --name=VALUE) options. Booleans also accept a bare --name for true.\n\n";
  const std::vector<HelpRow> engine_rows{
                      {"--config FILE", "read parameters from a TOML or INI file (repeatable; later files win)"},
                      {"-o, --output DIR", "output directory (default: out/" + program_name + ")"},
                      {"--resume [FILE]", "continue from a checkpoint (default: the latest in the output directory)"},
                      {"--resume-changing NAMES", "with --resume: these parameters (comma-separated) may differ from "
                                                  "the checkpoint's; the run goes on with the new values"},
                      {"--print-config", "print all parameters as TOML and exit"},
                      {"--write-config FILE", "write all parameters as TOML to FILE, then run"},
                      {"-h, --help", "print this help and exit"},
                      {"--version", "print the version and build configuration and exit"},
  };
  std::vector<HelpRow> param_rows;
  for (const auto& p : params.parameters()) param_rows.push_back({"--" + p.name + " " + p.value_hint(), describe(p)});
  const std::size_t width = column_width(param_rows, column_width(engine_rows, 0));

  out += "Run options:\n";
  write_rows(out, engine_rows, width);
  for (const std::string& section : params.sections()) {
    out += "\n" + (section.empty() ? std::string("Parameters:") : "Parameters [" + section + "]:") + "\n";
    std::vector<HelpRow> rows;
    for (std::size_t i = 0; i < param_rows.size(); ++i)
      if (params.parameters()[i].section() == section) rows.push_back(param_rows[i]);
    write_rows(out, rows, width);
  }
  return out;
}

}  // namespace gransph
