/// @file checkpoint.hpp
/// @brief Restart files: every field needed to continue a run, plus a versioned header.
///
/// Two version numbers are involved:
///  - the *layout* version (kCheckpointLayoutVersion, root attribute "layout_version") says how this
///    I/O layer stores things; read_checkpoint() refuses layouts it does not know;
///  - the *format* version (CheckpointHeader::format_version) is chosen by the solver and says what is
///    stored (which fields, their meaning); check_checkpoint_compatible() compares it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gransph/io/fields.hpp"

namespace gransph::io {

/// Layout version written by this build; read_checkpoint() reads layouts 1..kCheckpointLayoutVersion.
inline constexpr int kCheckpointLayoutVersion = 1;

/// Checkpoint header (root attributes of the file; extra_json is a string dataset).
struct CheckpointHeader {
  int format_version;          ///< Solver-defined content version (bump when the field set changes).
  std::string problem;         ///< Problem name, e.g. "column_collapse".
  std::string engine_version;  ///< Engine version string (informative, not checked).
  std::string real_type;       ///< "float" or "double": GRANSPH_REAL of the writing build.
  int dim;                     ///< 2 or 3.
  double time;                 ///< Physical time [s].
  std::uint64_t step;          ///< Time-step counter.
  double dt;                   ///< Current time step [s].
  std::uint64_t particles;     ///< Particle count.
  std::string extra_json;      ///< Free-form text, e.g. the parameter set as JSON (any length).
};

/// A checkpoint read back.
struct Checkpoint {
  CheckpointHeader header;           ///< The header.
  std::vector<LoadedField> fields;   ///< Fields in the order they were written.
  std::filesystem::path source;      ///< The file it was read from (for messages).

  /// The field called @p name; throws IoError naming the file and the missing field.
  const LoadedField& field(const std::string& name) const;
  /// True when a field called @p name is present.
  bool has_field(const std::string& name) const noexcept;
};

/// Writes a checkpoint atomically (temporary file in the same directory, then rename). Field values are
/// stored bit-exactly in their own type. Field names must be unique; counts need not be equal.
/// Throws IoError; an existing checkpoint under @p file is then left untouched.
void write_checkpoint(const std::filesystem::path& file, const CheckpointHeader& header,
                      const std::vector<FieldView>& fields);

/// Reads a checkpoint written by write_checkpoint(). Throws IoError for a missing file, a file that is
/// not HDF5, a truncated file, a file that is not a GranSPH checkpoint, an unknown layout version, or a
/// missing / unreadable field.
Checkpoint read_checkpoint(const std::filesystem::path& file);
/// Only the header of a checkpoint (no fields; extra_json left empty), e.g. to learn its dimension before the run
/// is set up. Throws IoError as read_checkpoint().
CheckpointHeader read_checkpoint_header(const std::filesystem::path& file);

/// Checks a loaded header against what the running program expects. Throws IoError listing every
/// difference (format version, problem, dim, real type).
void check_checkpoint_compatible(const CheckpointHeader& loaded, int expected_format_version,
                                 const std::string& problem, int dim, const std::string& real_type);

/// As above, with the checkpoint's file named in the message.
void check_checkpoint_compatible(const Checkpoint& loaded, int expected_format_version,
                                 const std::string& problem, int dim, const std::string& real_type);

}  // namespace gransph::io
