/// @file particle_io.hpp
/// @brief Particle sets to and from the I/O layer: frame fields, checkpoints.
#pragma once

#include <string>
#include <vector>

#include "gransph/io/io.hpp"
#include "gransph/solver/particles.hpp"

namespace gransph {

/// Content version of the solver's checkpoints: bump when the saved field set changes in a way an older reader or
/// writer cannot follow. (Fields only added and optional on reading, like `solid_volume_carry`, which an older
/// checkpoint lacks and which is then zero, keep the version.)
constexpr int kCheckpointFormatVersion = 1;

/// Name of the real type of this build ("float" or "double"), recorded in checkpoints.
inline std::string real_type_name() { return sizeof(real) == 4 ? "float" : "double"; }

/// Host arrays kept alive while their FieldViews are written.
template <int D>
struct FrameFields {
  HostParticles<D> p;
  std::vector<std::uint32_t> type32;
  /// Derived scalar fields written with the frame (e.g. solid_fraction), in the order of p.
  std::vector<std::string> extra_names, extra_units;
  std::vector<std::vector<real>> extra;
  std::vector<io::FieldView> views;
  void add_extra(std::string name, std::string unit, std::vector<real> values) {
    extra_names.push_back(std::move(name));
    extra_units.push_back(std::move(unit));
    extra.push_back(std::move(values));
  }
};

/// Every field the particle set has, as FieldViews over `f.p` (frames and checkpoints share the names).
template <int D>
void make_field_views(FrameFields<D>& f) {
  auto& p = f.p;
  const std::size_t n = p.size();
  f.type32.assign(p.type.begin(), p.type.end());
  f.views.clear();
  f.views.push_back(io::make_field("position", &p.pos[0][0], n, D, "m"));
  f.views.push_back(io::make_field("velocity", &p.vel[0][0], n, D, "m/s"));
  f.views.push_back(io::make_field("density", p.rho.data(), n, 1, "kg/m^3"));
  f.views.push_back(io::make_field("pressure", p.pressure.data(), n, 1, "Pa"));
  f.views.push_back(io::make_field("mass", p.mass.data(), n, 1, D == 2 ? "kg/m" : "kg"));
  f.views.push_back(io::make_field("type", f.type32.data(), n, 1, "-"));
  f.views.push_back(io::make_field("id", p.id.data(), n, 1, "-"));
  if (!p.vel_s.empty()) f.views.push_back(io::make_field("solid_velocity", &p.vel_s[0][0], n, D, "m/s"));
  if (!p.solid_volume.empty())
    f.views.push_back(io::make_field("solid_volume", p.solid_volume.data(), n, 1, D == 2 ? "m^2" : "m^3"));
  for (std::size_t k = 0; k < f.extra.size(); ++k)
    f.views.push_back(io::make_field(f.extra_names[k], f.extra[k].data(), n, 1, f.extra_units[k]));
}

/// A D-component field of a checkpoint as vectors (IoError if its component count is not D).
template <int D>
std::vector<Vec<D, real>> vectors_from_checkpoint(const io::Checkpoint& c, const std::string& name) {
  const auto& f = c.field(name);
  if (f.components != D)
    throw io::IoError(c.source.string() + ": field '" + name + "' has " + std::to_string(f.components) +
                      " components, expected " + std::to_string(D));
  const auto v = f.to_vector<real>();
  std::vector<Vec<D, real>> out(f.count);
  for (std::size_t i = 0; i < f.count; ++i)
    for (int a = 0; a < D; ++a) out[i][a] = v[i * D + a];
  return out;
}

/// Adds what only a checkpoint needs to the views of `f` (after make_field_views): the Kahan carry of Phi, without
/// which a resumed run would not be bit-for-bit the uninterrupted one. Frames leave it out (it is below Phi's ulp).
template <int D>
void add_checkpoint_field_views(FrameFields<D>& f) {
  const auto& p = f.p;
  if (p.solid_carry.size() == p.size())
    f.views.push_back(
        io::make_field("solid_volume_carry", p.solid_carry.data(), p.size(), 1, D == 2 ? "m^2" : "m^3"));
  if (p.pos_carry.size() == p.size() && p.size() > 0)
    f.views.push_back(io::make_field("position_carry", &p.pos_carry[0][0], p.size(), D, "m"));
  if (p.rho_carry.size() == p.size())
    f.views.push_back(io::make_field("density_carry", p.rho_carry.data(), p.size(), 1, "kg/m^3"));
  // The leapfrog's level n - 1 (time.integrator = verlet), so that a resumed run continues it bit for bit.
  if (p.vel_prev.size() == p.size() && p.size() > 0) {
    f.views.push_back(io::make_field("leapfrog_velocity_prev", &p.vel_prev[0][0], p.size(), D, "m/s"));
    f.views.push_back(io::make_field("leapfrog_acceleration_dissipative_prev", &p.acc_diss_prev[0][0], p.size(), D,
                                     "m/s^2"));
    f.views.push_back(io::make_field("leapfrog_density_prev", p.rho_prev.data(), p.size(), 1, "kg/m^3"));
    f.views.push_back(io::make_field("leapfrog_density_carry_prev", p.rho_carry_prev.data(), p.size(), 1, "kg/m^3"));
    f.views.push_back(
        io::make_field("leapfrog_density_rate_dissipative_prev", p.drho_diss_prev.data(), p.size(), 1, "kg/m^3/s"));
  }
  if (p.vel_s_prev.size() == p.size() && p.size() > 0) {  // the two-phase leapfrog's solid level n - 1
    const char* vol = D == 2 ? "m^2" : "m^3";
    f.views.push_back(io::make_field("leapfrog_solid_velocity_prev", &p.vel_s_prev[0][0], p.size(), D, "m/s"));
    f.views.push_back(io::make_field("leapfrog_solid_acceleration_dissipative_prev", &p.acc_s_diss_prev[0][0],
                                     p.size(), D, "m/s^2"));
    f.views.push_back(io::make_field("leapfrog_solid_volume_prev", p.solid_prev.data(), p.size(), 1, vol));
    f.views.push_back(io::make_field("leapfrog_solid_volume_carry_prev", p.solid_carry_prev.data(), p.size(), 1, vol));
  }
  // time.lagged_strain: the last rates pass's strain-rate norms, which the next step's closures read.
  if (p.strain_s_prev.size() == p.size() && p.size() > 0)
    f.views.push_back(io::make_field("lagged_strain_rate_solid", p.strain_s_prev.data(), p.size(), 1, "1/s"));
  if (p.strain_f_prev.size() == p.size() && p.size() > 0)
    f.views.push_back(io::make_field("lagged_strain_rate_fluid", p.strain_f_prev.data(), p.size(), 1, "1/s"));
}

/// Rebuilds a particle set from a checkpoint (the fields make_field_views and add_checkpoint_field_views write).
template <int D>
HostParticles<D> particles_from_checkpoint(const io::Checkpoint& c) {
  HostParticles<D> p;
  auto vecs = [&](const std::string& name, std::vector<Vec<D, real>>& out) { out = vectors_from_checkpoint<D>(c, name); };
  vecs("position", p.pos);
  vecs("velocity", p.vel);
  p.rho = c.field("density").to_vector<real>();
  p.pressure = c.field("pressure").to_vector<real>();
  p.mass = c.field("mass").to_vector<real>();
  const auto t = c.field("type").to_vector<std::uint32_t>();
  p.type.assign(t.begin(), t.end());
  p.id = c.field("id").to_vector<index_t>();
  if (c.has_field("solid_velocity")) vecs("solid_velocity", p.vel_s);
  if (c.has_field("solid_volume")) p.solid_volume = c.field("solid_volume").to_vector<real>();
  if (c.has_field("solid_volume_carry")) p.solid_carry = c.field("solid_volume_carry").to_vector<real>();
  if (c.has_field("position_carry")) vecs("position_carry", p.pos_carry);
  if (c.has_field("density_carry")) p.rho_carry = c.field("density_carry").to_vector<real>();
  if (c.has_field("leapfrog_velocity_prev")) {
    vecs("leapfrog_velocity_prev", p.vel_prev);
    vecs("leapfrog_acceleration_dissipative_prev", p.acc_diss_prev);
    p.rho_prev = c.field("leapfrog_density_prev").to_vector<real>();
    p.rho_carry_prev = c.field("leapfrog_density_carry_prev").to_vector<real>();
    p.drho_diss_prev = c.field("leapfrog_density_rate_dissipative_prev").to_vector<real>();
  }
  if (c.has_field("leapfrog_solid_velocity_prev")) {
    vecs("leapfrog_solid_velocity_prev", p.vel_s_prev);
    vecs("leapfrog_solid_acceleration_dissipative_prev", p.acc_s_diss_prev);
    p.solid_prev = c.field("leapfrog_solid_volume_prev").to_vector<real>();
    p.solid_carry_prev = c.field("leapfrog_solid_volume_carry_prev").to_vector<real>();
  }
  if (c.has_field("lagged_strain_rate_solid")) p.strain_s_prev = c.field("lagged_strain_rate_solid").to_vector<real>();
  if (c.has_field("lagged_strain_rate_fluid")) p.strain_f_prev = c.field("lagged_strain_rate_fluid").to_vector<real>();
  return p;
}

}  // namespace gransph
