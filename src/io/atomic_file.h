#pragma once
// Writing a file so that it is either replaced completely or not at all: every output of
// mrfmesh (meshes, ridge CSV/OBJ, JSON) goes through here, so that a full disk or a crash
// never leaves a truncated file that looks valid.

#include <cstddef>
#include <cstdint>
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

/// \brief The same through the temporary file's descriptor and name, for output written by
/// offsets: `write(fd, temporary_name)` fills it (write_at), possibly with other processes
/// writing their parts of it by the name meanwhile (mrfmesh-mpi: each rank writes its own
/// vertices); it must return only once every part is written. Then the file is synced and
/// renamed as above, and on any failure removed.
void write_file_atomically_at(const std::string& path, const std::function<void(int, const std::string&)>& write);

/// All of `data` at `offset` of the open file `fd` (pwrite), InputError naming `path` and
/// the cause otherwise.
void write_at(const std::string& path, int fd, std::uint64_t offset, const char* data, std::size_t size);

/// \brief For a SIGINT/SIGTERM handler: removes the temporary file of a write in progress
/// (if any), so that an interrupted write leaves nothing behind. Async-signal-safe (one
/// unlink(2) of a name kept in a static buffer); the handler must then _exit.
void remove_pending_temporary_file() noexcept;

}  // namespace mrfmesh::io
