/// @file checkpoint.cpp
/// @brief Checkpoint files: header attributes, /extra_json, and bit-exact field datasets under /fields.
#include "gransph/io/checkpoint.hpp"

#include <set>

#include "gransph/io/atomic_file.hpp"
#include "gransph/io/hdf5_handle.hpp"

namespace gransph::io {
namespace {

constexpr const char* kFormatTag = "gransph-checkpoint";

std::string compatibility_problems(const CheckpointHeader& h, int expected_format_version,
                                   const std::string& problem, int dim, const std::string& real_type) {
  std::string why;
  auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  if (h.format_version != expected_format_version) {
    add("format version is " + std::to_string(h.format_version) + ", this program expects " +
        std::to_string(expected_format_version));
  }
  if (h.problem != problem) add("problem is '" + h.problem + "', this program runs '" + problem + "'");
  if (h.dim != dim) add("dim is " + std::to_string(h.dim) + ", this program runs in " + std::to_string(dim) + "-D");
  if (h.real_type != real_type) {
    add("real type is '" + h.real_type + "', this build uses '" + real_type + "'");
  }
  return why;
}

}  // namespace

const LoadedField& Checkpoint::field(const std::string& name) const {
  for (const LoadedField& f : fields) {
    if (f.name == name) return f;
  }
  std::string have;
  for (const LoadedField& f : fields) have += (have.empty() ? "" : ", ") + f.name;
  throw IoError(source.string() + ": checkpoint has no field '" + name + "' (fields present: " +
                (have.empty() ? std::string("none") : have) + ")");
}

bool Checkpoint::has_field(const std::string& name) const noexcept {
  for (const LoadedField& f : fields) {
    if (f.name == name) return true;
  }
  return false;
}

void write_checkpoint(const std::filesystem::path& file, const CheckpointHeader& header,
                      const std::vector<FieldView>& fields) {
  const std::string f = file.string();
  std::set<std::string> names;
  for (const FieldView& v : fields) {
    check_name(v.name, f, "field");
    if (!names.insert(v.name).second) throw IoError(f + ": field '" + v.name + "' given twice");
  }
  std::error_code ec;
  const std::filesystem::path parent = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent, ec)) {
    throw IoError(f + ": cannot write checkpoint: directory " + parent.string() + " does not exist");
  }

  h5::ErrorSilencer quiet;
  TempPath tmp(file);
  const std::filesystem::path& t = tmp.path();
  {
    h5::Handle h = h5::create_file(t);
    const hid_t root = h.get();
    h5::write_attribute(root, "format", std::string(kFormatTag), t);
    h5::write_attribute(root, "layout_version", std::int32_t{kCheckpointLayoutVersion}, t);
    h5::write_attribute(root, "format_version", std::int32_t{header.format_version}, t);
    h5::write_attribute(root, "problem", header.problem, t);
    h5::write_attribute(root, "engine_version", header.engine_version, t);
    h5::write_attribute(root, "real_type", header.real_type, t);
    h5::write_attribute(root, "dim", std::int32_t{header.dim}, t);
    h5::write_attribute(root, "time", header.time, t);
    h5::write_attribute(root, "step", std::uint64_t{header.step}, t);
    h5::write_attribute(root, "dt", header.dt, t);
    h5::write_attribute(root, "particles", std::uint64_t{header.particles}, t);
    std::vector<std::string> order;
    for (const FieldView& v : fields) order.push_back(v.name);
    h5::write_attribute(root, "field_names", order, t);
    h5::write_string_dataset(root, "extra_json", header.extra_json, t);
    h5::Handle g = h5::create_group(root, "fields", t);
    for (const FieldView& v : fields) {
      h5::Handle ds = h5::write_dataset(g.get(), v.name, v.type, v.components, v.count, v.data, t);
      h5::write_attribute(ds.get(), "unit", v.unit, t);
      ds.close(t, "dataset '/fields/" + v.name + "'", "H5Dclose");
    }
    g.close(t, "group '/fields'", "H5Gclose");
    h.close(t, "file", "H5Fclose");
  }
  tmp.commit();
}

namespace {
/// The root attributes of an open checkpoint (format, layout and the header; not extra_json or the fields).
CheckpointHeader read_header_attributes(hid_t root, const std::filesystem::path& file) {
  if (!h5::has_attribute(root, "format", file) || h5::read_string_attribute(root, "format", file) != kFormatTag) {
    throw IoError(file.string() + ": not a GranSPH checkpoint (root attribute format != \"" + kFormatTag + "\")");
  }
  const std::int64_t layout = h5::read_int_attribute(root, "layout_version", file);
  if (layout < 1 || layout > kCheckpointLayoutVersion) {
    throw IoError(file.string() + ": checkpoint layout version " + std::to_string(layout) +
                  " is not supported by this build (it reads 1.." + std::to_string(kCheckpointLayoutVersion) +
                  "); use a newer GranSPH");
  }
  CheckpointHeader hd;
  hd.format_version = static_cast<int>(h5::read_int_attribute(root, "format_version", file));
  hd.problem = h5::read_string_attribute(root, "problem", file);
  hd.engine_version = h5::read_string_attribute(root, "engine_version", file);
  hd.real_type = h5::read_string_attribute(root, "real_type", file);
  hd.dim = static_cast<int>(h5::read_int_attribute(root, "dim", file));
  hd.time = h5::read_double_attribute(root, "time", file);
  hd.step = h5::read_uint_attribute(root, "step", file);
  hd.dt = h5::read_double_attribute(root, "dt", file);
  hd.particles = h5::read_uint_attribute(root, "particles", file);
  return hd;
}
}  // namespace

CheckpointHeader read_checkpoint_header(const std::filesystem::path& file) {
  h5::ErrorSilencer quiet;
  h5::Handle h = h5::open_file_readonly(file);
  CheckpointHeader hd = read_header_attributes(h.get(), file);
  h.close(file, "file", "H5Fclose");
  return hd;
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  h5::ErrorSilencer quiet;
  Checkpoint c;
  c.source = file;
  h5::Handle h = h5::open_file_readonly(file);
  const hid_t root = h.get();
  c.header = read_header_attributes(root, file);
  CheckpointHeader& hd = c.header;
  hd.extra_json = h5::read_string_dataset(root, "extra_json", file);
  const std::vector<std::string> order = h5::read_string_array_attribute(root, "field_names", file);
  h5::Handle g = h5::open_group(root, "fields", file);
  for (const std::string& name : order) {
    if (h5::check_status(H5Lexists(g.get(), name.c_str(), H5P_DEFAULT), file, "dataset '/fields/" + name + "'",
                         "H5Lexists") == 0) {
      throw IoError(file.string() + ": checkpoint is missing field '" + name + "' listed in its header (damaged file)");
    }
    c.fields.push_back(h5::read_dataset(g.get(), name, file));
  }
  g.close(file, "group '/fields'", "H5Gclose");
  h.close(file, "file", "H5Fclose");
  return c;
}

void check_checkpoint_compatible(const CheckpointHeader& loaded, int expected_format_version,
                                 const std::string& problem, int dim, const std::string& real_type) {
  const std::string why = compatibility_problems(loaded, expected_format_version, problem, dim, real_type);
  if (!why.empty()) throw IoError("checkpoint (problem '" + loaded.problem + "', step " +
                                  std::to_string(loaded.step) + ") is incompatible: " + why);
}

void check_checkpoint_compatible(const Checkpoint& loaded, int expected_format_version, const std::string& problem,
                                 int dim, const std::string& real_type) {
  const std::string why = compatibility_problems(loaded.header, expected_format_version, problem, dim, real_type);
  if (!why.empty()) throw IoError(loaded.source.string() + ": checkpoint is incompatible: " + why);
}

}  // namespace gransph::io
