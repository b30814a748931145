/// @file param_set.cpp
/// @brief ParamSet: declaration, lookup, typed access, parsing/validation of assigned values.
#include "gransph/params/param_set.hpp"

#include <algorithm>
#include <cmath>

#include "gransph/params/suggest.hpp"
#include "value_text.hpp"

namespace gransph {

namespace pd = params_detail;

namespace {

/// Names taken by the engine options of parse_command_line().
const char* const reserved_names[] = {"config", "output", "o", "resume", "print-config", "write-config",
                                      "help", "h", "version", "resume-changing"};

bool valid_component(const std::string& c) {
  if (c.empty() || c[0] == '-') return false;
  for (const char ch : c) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-';
    if (!ok) return false;
  }
  return true;
}

bool valid_name(const std::string& name) {
  std::size_t start = 0;
  while (true) {
    const auto dot = name.find('.', start);
    if (!valid_component(name.substr(start, dot == std::string::npos ? std::string::npos : dot - start)))
      return false;
    if (dot == std::string::npos) return true;
    start = dot + 1;
  }
}

std::string unit_suffix(const ParamInfo& p) {
  return (p.unit.empty() || p.unit == "-") ? std::string() : " " + p.unit;
}

/// What is wrong with `value` for `p`, or "" when it is acceptable.
std::string violation(const ParamInfo& p, const ParamValue& value) {
  switch (p.kind) {
    case ParamKind::Real: {
      const double x = std::get<double>(value);
      if (!std::isfinite(x)) return "expected a finite real number";
      if ((p.min_real && x < *p.min_real) || (p.max_real && x > *p.max_real))
        return "out of range, allowed range is " + p.constraint_text() + unit_suffix(p);
      return {};
    }
    case ParamKind::Integer: {
      const long long x = std::get<long long>(value);
      if ((p.min_int && x < *p.min_int) || (p.max_int && x > *p.max_int))
        return "out of range, allowed range is " + p.constraint_text() + unit_suffix(p);
      return {};
    }
    case ParamKind::String: {
      const auto& s = std::get<std::string>(value);
      if (!p.choices.empty() && std::find(p.choices.begin(), p.choices.end(), s) == p.choices.end()) {
        std::string r = "allowed values are ";
        for (std::size_t i = 0; i < p.choices.size(); ++i) r += (i ? ", '" : "'") + p.choices[i] + "'";
        const std::string near = nearest_name(s, p.choices);
        if (!near.empty()) r += "; did you mean '" + near + "'?";
        return r;
      }
      return {};
    }
    case ParamKind::Vector: {
      const auto& v = std::get<std::vector<double>>(value);
      for (const double x : v)
        if (!std::isfinite(x)) return "expected finite components";
      if (p.length && v.size() != *p.length)
        return "expected " + std::to_string(*p.length) + " components, got " + std::to_string(v.size());
      return {};
    }
    case ParamKind::Boolean: return {};
  }
  return {};
}

std::string parse_failure(const ParamInfo& p) {
  const std::string range = p.constraint_text();
  switch (p.kind) {
    case ParamKind::Real:
      return "expected a real number" + (range.empty() ? std::string() : " in " + range) + unit_suffix(p);
    case ParamKind::Integer:
      return "expected an integer" + (range.empty() ? std::string() : " in " + range) + unit_suffix(p);
    case ParamKind::Boolean: return "expected true or false (or yes/no, on/off, 1/0)";
    case ParamKind::Vector:
      return "expected comma-separated real numbers such as 0.5,1" +
             (p.length ? " (" + std::to_string(*p.length) + " components)" : std::string()) + unit_suffix(p);
    case ParamKind::String: return "expected a string";
  }
  return "bad value";
}

}  // namespace

ParamInfo& ParamSet::declare(const std::string& name, ParamKind kind, const std::string& unit,
                             const std::string& help) {
  if (!valid_name(name))
    throw ParamError("invalid parameter name '" + pd::printable(name) +
                         "': use dotted names of letters, digits, '_' and '-', e.g. 'fluid.rho0'",
                     name);
  for (const char* r : reserved_names)
    if (name == r) throw ParamError("parameter name '" + name + "' is reserved for an engine option", name);
  if (index_.count(name)) throw ParamError("parameter '" + name + "' is declared twice", name);
  for (const auto& q : params_) {
    if (q.name.compare(0, name.size() + 1, name + ".") == 0 || name.compare(0, q.name.size() + 1, q.name + ".") == 0)
      throw ParamError("parameter '" + name + "' clashes with '" + q.name + "': a name cannot also be a section",
                       name);
  }
  ParamInfo p;
  p.name = name;
  p.kind = kind;
  p.unit = unit.empty() ? "-" : unit;
  p.help = help;
  params_.push_back(std::move(p));
  index_[name] = params_.size() - 1;
  return params_.back();
}

namespace {
/// Undoes a declaration whose default turned out invalid, then throws.
[[noreturn]] void reject_default(std::vector<ParamInfo>& params, std::map<std::string, std::size_t>& index,
                                 const std::string& why) {
  index.erase(params.back().name);
  const std::string name = params.back().name;
  params.pop_back();
  throw ParamError("bad declaration of parameter '" + name + "': " + why, name);
}
}  // namespace

ParamSet& ParamSet::add_real(const std::string& name, double default_value, const std::string& unit,
                             const std::string& help, std::optional<double> min, std::optional<double> max) {
  ParamInfo& p = declare(name, ParamKind::Real, unit, help);
  p.min_real = min;
  p.max_real = max;
  p.default_value = p.value = default_value;
  if ((min && !std::isfinite(*min)) || (max && !std::isfinite(*max)) || (min && max && *min > *max))
    reject_default(params_, index_, "bounds must be finite with min <= max");
  const std::string why = violation(p, p.value);
  if (!why.empty()) reject_default(params_, index_, "default " + pd::format_real(default_value) + ": " + why);
  return *this;
}

ParamSet& ParamSet::add_int(const std::string& name, long long default_value, const std::string& unit,
                            const std::string& help, std::optional<long long> min, std::optional<long long> max) {
  ParamInfo& p = declare(name, ParamKind::Integer, unit, help);
  p.min_int = min;
  p.max_int = max;
  p.default_value = p.value = default_value;
  if (min && max && *min > *max) reject_default(params_, index_, "min > max");
  const std::string why = violation(p, p.value);
  if (!why.empty()) reject_default(params_, index_, "default " + std::to_string(default_value) + ": " + why);
  return *this;
}

ParamSet& ParamSet::add_bool(const std::string& name, bool default_value, const std::string& help) {
  ParamInfo& p = declare(name, ParamKind::Boolean, "-", help);
  p.default_value = p.value = default_value;
  return *this;
}

ParamSet& ParamSet::add_string(const std::string& name, const std::string& default_value, const std::string& help,
                               std::vector<std::string> choices) {
  ParamInfo& p = declare(name, ParamKind::String, "-", help);
  p.choices = std::move(choices);
  p.default_value = p.value = default_value;
  const std::string why = violation(p, p.value);
  if (!why.empty()) reject_default(params_, index_, "default '" + default_value + "': " + why);
  return *this;
}

ParamSet& ParamSet::add_vector(const std::string& name, std::vector<double> default_value, const std::string& unit,
                               const std::string& help, std::optional<std::size_t> length) {
  ParamInfo& p = declare(name, ParamKind::Vector, unit, help);
  p.length = length;
  p.default_value = p.value = std::move(default_value);
  const std::string why = violation(p, p.value);
  if (!why.empty()) reject_default(params_, index_, "default " + format_value(p.value) + ": " + why);
  return *this;
}

ParamInfo& ParamSet::find(const std::string& name) {
  return const_cast<ParamInfo&>(static_cast<const ParamSet&>(*this).find(name));
}

const ParamInfo& ParamSet::find(const std::string& name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) {
    const std::string near = suggest(name);
    throw ParamError("unknown parameter '" + pd::printable(name) + "'" +
                         (near.empty() ? std::string() : "; did you mean '" + near + "'?"),
                     name);
  }
  return params_[it->second];
}

const ParamInfo& ParamSet::find(const std::string& name, ParamKind kind) const {
  const ParamInfo& p = find(name);
  if (p.kind != kind)
    throw ParamError("parameter '" + name + "' is of type " + kind_name(p.kind) + ", not " + kind_name(kind), name);
  return p;
}

double ParamSet::real(const std::string& name) const { return std::get<double>(find(name, ParamKind::Real).value); }
long long ParamSet::integer(const std::string& name) const {
  return std::get<long long>(find(name, ParamKind::Integer).value);
}
bool ParamSet::boolean(const std::string& name) const { return std::get<bool>(find(name, ParamKind::Boolean).value); }
const std::string& ParamSet::string(const std::string& name) const {
  return std::get<std::string>(find(name, ParamKind::String).value);
}
const std::vector<double>& ParamSet::vector(const std::string& name) const {
  return std::get<std::vector<double>>(find(name, ParamKind::Vector).value);
}

void ParamSet::assign(ParamInfo& p, ParamValue value, ParamSource source, const std::string& location,
                      const std::string& original_text) {
  const std::string why = violation(p, value);
  if (!why.empty())
    throw ParamError("invalid value '" + pd::printable(original_text) + "' for parameter '" + p.name + "'" + location + ": " +
                         why,
                     p.name);
  p.value = std::move(value);
  p.source = source;
}

void ParamSet::set(const std::string& name, const std::string& value_text) {
  set(name, value_text, ParamSource::Program);
}

void ParamSet::set(const std::string& name, const std::string& value_text, ParamSource source,
                   const std::string& location) {
  const auto it = index_.find(name);
  if (it == index_.end()) {
    const std::string near = suggest(name);
    throw ParamError("unknown parameter '" + pd::printable(name) + "'" + location +
                         (near.empty() ? std::string() : "; did you mean '" + near + "'?"),
                     name);
  }
  ParamInfo& p = params_[it->second];
  ParamValue v;
  bool ok = true;
  switch (p.kind) {
    case ParamKind::Real: {
      const auto x = pd::parse_real(value_text);
      ok = x.has_value();
      if (ok) v = *x;
      break;
    }
    case ParamKind::Integer: {
      const auto x = pd::parse_integer(value_text);
      ok = x.has_value();
      if (ok) v = *x;
      break;
    }
    case ParamKind::Boolean: {
      const auto x = pd::parse_bool(value_text);
      ok = x.has_value();
      if (ok) v = *x;
      break;
    }
    case ParamKind::String: v = value_text; break;
    case ParamKind::Vector: {
      auto x = pd::parse_vector(value_text);
      ok = x.has_value();
      if (ok) v = std::move(*x);
      break;
    }
  }
  if (!ok)
    throw ParamError("invalid value '" + pd::printable(value_text) + "' for parameter '" + p.name + "'" + location + ": " +
                         parse_failure(p),
                     p.name);
  assign(p, std::move(v), source, location, value_text);
}

void ParamSet::set_real(const std::string& name, double value) {
  find(name, ParamKind::Real);
  assign(find(name), value, ParamSource::Program, {}, pd::format_real(value));
}
void ParamSet::set_int(const std::string& name, long long value) {
  find(name, ParamKind::Integer);
  assign(find(name), value, ParamSource::Program, {}, std::to_string(value));
}
void ParamSet::set_bool(const std::string& name, bool value) {
  find(name, ParamKind::Boolean);
  assign(find(name), value, ParamSource::Program, {}, value ? "true" : "false");
}
void ParamSet::set_string(const std::string& name, const std::string& value) {
  find(name, ParamKind::String);
  assign(find(name), value, ParamSource::Program, {}, value);
}
void ParamSet::set_vector(const std::string& name, const std::vector<double>& value) {
  find(name, ParamKind::Vector);
  assign(find(name), value, ParamSource::Program, {}, format_value(ParamValue(value)));
}

void ParamSet::reset(const std::string& name) {
  ParamInfo& p = find(name);
  p.value = p.default_value;
  p.source = ParamSource::Default;
}

bool ParamSet::contains(const std::string& name) const { return index_.count(name) != 0; }
bool ParamSet::is_default(const std::string& name) const {
  const ParamInfo& p = find(name);
  return p.value == p.default_value;
}
ParamSource ParamSet::source(const std::string& name) const { return find(name).source; }
const ParamInfo& ParamSet::info(const std::string& name) const { return find(name); }
std::string ParamSet::value_text(const std::string& name) const { return format_value(find(name).value); }

std::vector<std::string> ParamSet::sections() const {
  std::vector<std::string> out;
  for (const auto& p : params_) {
    const std::string s = p.section();
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  // Undotted names come first (in TOML they must precede every [section] header).
  const auto top = std::find(out.begin(), out.end(), std::string());
  if (top != out.end()) std::rotate(out.begin(), top, top + 1);
  return out;
}

std::string ParamSet::suggest(const std::string& name) const {
  std::vector<std::string> names;
  names.reserve(params_.size());
  for (const auto& p : params_) names.push_back(p.name);
  return nearest_name(name, names);
}

void ParamSet::validate() const {
  for (const auto& p : params_) {
    const std::string why = violation(p, p.value);
    if (!why.empty())
      throw ParamError("invalid value '" + pd::printable(format_value(p.value)) + "' for parameter '" + p.name + "': " + why,
                       p.name);
  }
}

}  // namespace gransph
