#include "bench_record.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace gransph::bench {

namespace {
nlohmann::json to_json(const Record& r) {
  nlohmann::json j;
  j["case"] = r.case_name;
  j["label"] = r.label;
  j["card"] = r.card;
  j["backend"] = r.backend;
  j["real"] = r.real_type;
  j["version"] = r.version;
  j["overrides"] = r.overrides;
  j["dim"] = r.dim;
  j["particles"] = r.particles;
  j["moving_particles"] = r.moving_particles;
  j["mean_neighbours"] = r.mean_neighbours;
  j["steps"] = r.steps;
  j["warmup"] = r.warmup;
  j["repeats"] = r.repeats;
  j["ms_per_step_median"] = r.ms_median;
  j["ms_per_step_min"] = r.ms_min;
  j["ms_per_step_max"] = r.ms_max;
  j["ms_per_step_repeats"] = r.ms_repeats;
  j["rebuilds_per_step_repeats"] = r.rebuilds_per_step_repeats;
  j["particle_steps_per_s"] = r.particle_steps_per_s;
  j["pair_interactions_per_s"] = r.pair_interactions_per_s;
  j["dt"] = r.dt;
  j["simulated_s_per_wall_s"] = r.simulated_s_per_wall_s;
  j["rebuilds_per_step"] = r.rebuilds_per_step;
  j["device_bytes_per_particle"] = r.device_bytes_per_particle;
  j["profiled_ms_per_step"] = r.profiled_ms_per_step;
  nlohmann::json st = nlohmann::json::array();
  for (const auto& s : r.stages)
    st.push_back({{"name", s.name}, {"ms_per_step", s.ms_per_step}, {"calls_per_step", s.calls_per_step}});
  j["stages"] = st;
  return j;
}
}  // namespace

void append_json(const std::string& file, const std::vector<Record>& records) {
  nlohmann::json all = nlohmann::json::array();
  {
    std::ifstream in(file);
    if (in) {
      try {
        in >> all;
      } catch (const std::exception&) {
        throw std::runtime_error(file + " exists but is not a JSON array of benchmark records");
      }
    }
  }
  for (const auto& r : records) all.push_back(to_json(r));
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp);
    out << all.dump(1) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + file);
}

void append_csv(const std::string& file, const std::vector<Record>& records) {
  const bool exists = static_cast<bool>(std::ifstream(file));
  std::ofstream out(file, std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + file);
  if (!exists)
    out << "case,label,card,backend,real,dim,particles,moving_particles,mean_neighbours,steps,repeats,"
           "ms_per_step_median,ms_per_step_min,ms_per_step_max,particle_steps_per_s,pair_interactions_per_s,dt,"
           "simulated_s_per_wall_s,rebuilds_per_step,device_bytes_per_particle,stages\n";
  for (const auto& r : records) {
    std::ostringstream st;
    for (std::size_t k = 0; k < r.stages.size(); ++k)
      st << (k ? ";" : "") << r.stages[k].name << "=" << r.stages[k].ms_per_step;
    out << r.case_name << "," << r.label << ",\"" << r.card << "\"," << r.backend << "," << r.real_type << "," << r.dim
        << "," << r.particles << "," << r.moving_particles << "," << r.mean_neighbours << "," << r.steps << ","
        << r.repeats << "," << r.ms_median << "," << r.ms_min << "," << r.ms_max << "," << r.particle_steps_per_s
        << "," << r.pair_interactions_per_s << "," << r.dt << "," << r.simulated_s_per_wall_s << ","
        << r.rebuilds_per_step << "," << r.device_bytes_per_particle << ",\"" << st.str() << "\"\n";
  }
}

std::string summary(const Record& r) {
  std::ostringstream s;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s %s (%dD, %s, %s): %lld particles, %.1f neighbours; %.4f ms/step (min %.4f, max %.4f) over %lld x "
                "%lld steps; %.3e particle-steps/s, %.3e pairs/s; dt %.3e s, %.3g simulated s per wall s; %.3f "
                "rebuilds/step",
                r.case_name.c_str(), r.label.c_str(), r.dim, r.backend.c_str(), r.real_type.c_str(), r.particles,
                r.mean_neighbours, r.ms_median, r.ms_min, r.ms_max, r.repeats, r.steps, r.particle_steps_per_s,
                r.pair_interactions_per_s, r.dt, r.simulated_s_per_wall_s, r.rebuilds_per_step);
  s << buf << "\n";
  if (r.ms_repeats.size() > 1) {  // in the order run: the repeats continue one run
    s << "  repeats in order [ms/step (rebuilds/step)]:";
    for (std::size_t i = 0; i < r.ms_repeats.size(); ++i) {
      std::snprintf(buf, sizeof buf, " %.4f (%.3f)", r.ms_repeats[i],
                    i < r.rebuilds_per_step_repeats.size() ? r.rebuilds_per_step_repeats[i] : 0.0);
      s << buf;
    }
    s << "\n";
  }
  if (r.device_bytes_per_particle > 0) s << "  device memory: " << r.device_bytes_per_particle << " bytes/particle\n";
  if (!r.stages.empty()) {
    s << "  profiled breakdown (" << r.profiled_ms_per_step << " ms/step with a synchronisation per kernel):\n";
    for (int pass = 0; pass < 2; ++pass)
    for (const auto& st : r.stages) {
      if ((st.name.rfind("stage:", 0) == 0) != (pass == 0)) continue;  // stages first, then kernels
      std::snprintf(buf, sizeof buf, "    %-34s %9.4f ms/step  %6.2f calls/step\n", st.name.c_str(), st.ms_per_step,
                    st.calls_per_step);
      s << buf;
    }
  }
  return s.str();
}

}  // namespace gransph::bench
