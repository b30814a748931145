#include <algorithm>
#include <iostream>
#include <sstream>
#include <vector>
#include <string>

#include "gransph/params/param_error.hpp"
#include "gransph/params/param_set.hpp"

namespace gransph::detail {

namespace {
bool run_control(const std::string& name) {
  return name == "time.end" || name == "time.max_steps" || name.rfind("output.", 0) == 0;
}
/// JSON literal -> the text ParamSet::set parses ("..." unquoted, [a, b] -> a,b).
std::string to_param_text(std::string v) {
  while (!v.empty() && (v.back() == ',' || v.back() == ' ' || v.back() == '\r')) v.pop_back();
  if (v.size() >= 2 && v.front() == '"' && v.back() == '"') {
    std::string out;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      if (v[i] == '\\' && i + 2 < v.size()) ++i;
      out += v[i];
    }
    return out;
  }
  if (v.size() >= 2 && v.front() == '[' && v.back() == ']') {
    std::string out;
    for (char c : v.substr(1, v.size() - 2))
      if (c != ' ') out += c;
    return out;
  }
  return v;
}
}  // namespace

void apply_checkpoint_parameters(ParamSet& params, const std::string& json, const std::string& file,
                                 const std::vector<std::string>& changing) {
  std::istringstream in(json);
  std::string line;
  while (std::getline(in, line)) {
    const auto q0 = line.find('"');
    if (q0 == std::string::npos) continue;
    const auto q1 = line.find('"', q0 + 1);
    const auto colon = q1 == std::string::npos ? std::string::npos : line.find(':', q1);
    if (colon == std::string::npos) continue;
    const std::string name = line.substr(q0 + 1, q1 - q0 - 1);
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    if (!params.contains(name)) continue;  // a parameter this build no longer has
    const std::string text = to_param_text(value);
    if (params.source(name) == ParamSource::Default) {
      params.set(name, text, ParamSource::Program, file);
      continue;
    }
    if (run_control(name)) continue;
    if (std::find(changing.begin(), changing.end(), name) != changing.end()) {  // --resume-changing
      std::cout << "resume: " << name << " = " << params.value_text(name) << " (the checkpoint was made with "
                << text << ")\n";
      continue;
    }
    ParamSet probe = params;
    probe.set(name, text, ParamSource::Program, file);
    if (probe.value_text(name) != params.value_text(name))
      throw ParamError("parameter '" + name + "' is " + params.value_text(name) + " but the checkpoint " + file +
                           " was made with " + probe.value_text(name) +
                           "; leave it unset to continue the run, or start a new run",
                       name);
  }
}

}  // namespace gransph::detail
