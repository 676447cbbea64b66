#pragma once
// Shared pieces of the subcommands: global flags, reading with reported repairs,
// validators for numeric options, and output helpers.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "mrfmesh/io.h"
#include "mrfmesh/mesh.h"

namespace mrfmesh::cli {

/// Flags every subcommand understands.
struct Globals {
  bool quiet = false;
};

/// Adds -q/--quiet to a subcommand.
void add_quiet_flag(CLI::App& cmd, Globals& g);

/// Reads a mesh and prints each repair as a warning on stderr (unless quiet).
Mesh load_mesh(const std::string& path, const Globals& g);

/// Reads a mesh with its other vertex and face properties (read_mesh_with_attributes),
/// repairs printed as load_mesh does.
MeshWithAttributes load_mesh_with_attributes(const std::string& path, const Globals& g, const MemoryNeed& need = {});

/// Writes a mesh atomically (see write_mesh).
void save_mesh(const std::string& path, const Mesh& mesh, const std::string& encoding);

/// Writes a mesh with the input's attributes (normals recomputed); warns (unless quiet) when
/// the output format cannot hold some of them.
void save_mesh(const std::string& path, const Mesh& mesh, const std::string& encoding, const MeshAttributes& attributes,
               const Globals& g);

/// Adds --ascii/--binary for the encoding of PLY and STL output; returns the chosen name.
void add_encoding_flags(CLI::App& cmd, std::string& encoding);

/// Message on stderr unless quiet.
void info(const Globals& g, const std::string& message);

/// Validators that, unlike CLI11's ranges, also reject NaN and infinity.
CLI::Validator finite_at_least(double lo);
CLI::Validator finite_positive();

/// An integer option of at least `lo` (CLI11's PositiveNumber prints a range up to 1.8e308).
CLI::Validator integer_at_least(long long lo);

/// A file a command writes: the option that names it, its path (empty: not written), and
/// whether it may replace an input (the mesh output with --in-place).
struct Output {
  std::string option, path;
  bool may_replace_input = false;
};

/// \brief Refuses (UsageError), before any work, an output that is one of the inputs (the
/// same path, or the same file through a symbolic or hard link) unless it may replace it, and
/// two outputs that are one file. The README promises that inputs are never modified.
void check_outputs(const std::vector<std::string>& inputs, const std::vector<Output>& outputs);

/// Adds --in-place: the output mesh may be the input file (written atomically).
void add_in_place_flag(CLI::App& cmd, bool& in_place);

/// Input file must exist (as CLI::ExistingFile, with our wording).
CLI::Validator existing_file();

/// SIGINT and SIGTERM remove the temporary file of an output being written and exit with
/// 128 + the signal (mrfmesh and mrfmesh-mpi; mpirun stops the other ranks with SIGTERM when
/// one dies).
void install_stop_handlers();

}  // namespace mrfmesh::cli
