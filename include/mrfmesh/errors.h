#pragma once
// The two kinds of failure a user can cause. The CLI maps them to exit codes:
// InputError -> 1 (a file or mesh that cannot be used), UsageError -> 2 (bad options).

#include <stdexcept>
#include <string>

namespace mrfmesh {

/// A file that cannot be read or written, or a mesh that cannot be processed.
/// The message names the file (when there is one) and what is wrong.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A file that is a usable mesh but cannot be run from by offsets (denoise_file_in_blocks):
/// read_mesh would repair it (polygons, repeated corners, pinch points, ...), or its vertex
/// order is scattered. Reading it into memory instead works.
struct NotRunnableFromFile : InputError {
  using InputError::InputError;
};

/// A parameter outside its domain (negative sigma, NaN alpha, unknown name ...).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace mrfmesh
