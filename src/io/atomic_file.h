#pragma once
// Writing a file so that it is either replaced completely or not at all: every output of
// mrfmesh (meshes, ridge CSV/OBJ, JSON) goes through here, so that a full disk or a crash
// never leaves a truncated file that looks valid.

#include <functional>
#include <ostream>
#include <string>

namespace mrfmesh::io {

/// \brief Writes `path` through a temporary file in the same directory.
///
/// `write` fills a stream connected to "<dir>/.<name>.tmp-<pid>-<counter>"; the stream is
/// then flushed, checked, synced to disk, closed, and the temporary renamed over `path`
/// (an existing file keeps its permission bits). On any failure the temporary file is
/// removed, an existing `path` is left untouched, and InputError is thrown naming `path`
/// and the cause ("<path>: write failed: No space left on device",
/// "<path>: cannot write: Permission denied"). An exception thrown by `write` itself
/// propagates unchanged, after the same clean-up.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// \brief For a SIGINT/SIGTERM handler: removes the temporary file of a write in progress
/// (if any), so that an interrupted write leaves nothing behind. Async-signal-safe (one
/// unlink(2) of a name kept in a static buffer); the handler must then _exit.
void remove_pending_temporary_file() noexcept;

}  // namespace mrfmesh::io
