// The result written in parts by the ranks that own them (write_parts.h).
#include "block/write_parts.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdint>
#include <exception>

#include "block/partition.h"
#include "io/atomic_file.h"
#include "mrfmesh/errors.h"

namespace mrfmesh::block {
namespace {

// This rank's rows and its share of the faces (copied from the input) into the open file.
void write_part(const std::string& output, int fd, std::uint64_t header_bytes, const HeldRows& mine,
                const io::PlyLayout& faces_from, const Communicator& comm) {
  io::write_ply_rows_at(output, fd, header_bytes, mine.rows, mine.ids);
  // This rank's share of the faces, the one it read to cut its blocks (partition.h).
  const auto [begin, end] = row_share(faces_from.num_faces, comm.rank(), comm.size());
  io::write_ply_faces_at(output, fd, header_bytes + io::kPlyVertexBytes * static_cast<std::uint64_t>(faces_from.num_vertices), faces_from,
                         begin, end);
}

// This rank's part into the temporary file `name`, synced (on a shared file system each
// writer's data must be durable before rank 0 renames the file).
void write_own_part(const std::string& output, const std::string& name, std::uint64_t header_bytes, const HeldRows& mine,
                    const io::PlyLayout& faces_from, const Communicator& comm) {
  const int fd = ::open(name.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(output + ": cannot write its part: " + std::strerror(errno));
  try {
    write_part(output, fd, header_bytes, mine, faces_from, comm);
  } catch (...) {
    ::close(fd);
    throw;
  }
  const bool synced = ::fsync(fd) == 0;
  const int error = errno;
  if (::close(fd) != 0 || !synced) throw InputError(output + ": write failed: " + std::strerror(synced ? errno : error));
}

}  // namespace

void write_ply_in_parts(const std::string& output, const HeldRows& mine, const io::PlyLayout& faces_from, Communicator& comm) {
  const std::string header = io::ply_streamed_header(faces_from.num_vertices, faces_from.num_faces);
  if (comm.rank() != 0) {
    std::string name, error;
    comm.broadcast(name);  // empty: rank 0 failed before the file was ready
    if (!name.empty()) {
      try {
        write_own_part(output, name, header.size(), mine, faces_from, comm);
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    comm.agree(error);
    if (!error.empty()) throw InputError(error);
    return;
  }
  bool handed_over = false;  // the name was broadcast and the errors agreed on
  try {
    io::write_file_atomically_at(output, [&](int fd, const std::string& temporary) {
      std::string name, error;
      try {
        io::write_at(output, fd, 0, header.data(), header.size());
        name = temporary;
      } catch (const std::exception& e) {
        error = e.what();
      }
      comm.broadcast(name);  // the others write their parts while this rank writes its own
      if (!name.empty()) {
        try {
          write_part(output, fd, header.size(), mine, faces_from, comm);
        } catch (const std::exception& e) {
          error = e.what();
        }
      }
      comm.agree(error);
      handed_over = true;
      if (!error.empty()) throw InputError(error);  // the temporary file is removed
    });
  } catch (const std::exception& e) {
    if (!handed_over) {  // the file could not even be created: release the others
      std::string name, error = e.what();
      comm.broadcast(name);
      comm.agree(error);
    }
    throw;
  }
}

}  // namespace mrfmesh::block
