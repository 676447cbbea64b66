#pragma once
// Binary PLY read and written by offsets, for meshes larger than memory (issue 16;
// docs/scale.md): the positions and the faces are read in chunks straight into arrays (no copy
// of the file, no polygon soup), the faces again in chunks whenever a block of the mesh is cut
// out of the file, and the result is written with the faces copied from the input. Only a file
// that is already a valid mesh in the sense of validate.h streams; anything the reader would
// repair or keep as an attribute goes through read_mesh instead (`why` says what).

#include <cstddef>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrfmesh/mesh.h"

namespace mrfmesh::io {

/// The PLY scalar types (both the original names and the sized ones map to these).
enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::size_t scalar_size(Scalar t);
inline bool is_integer(Scalar t) { return t != Scalar::Float32 && t != Scalar::Float64; }
/// One value of type t stored at `bytes` (scalar_size(t) bytes; `swap`: in the other byte order).
double decode_real(Scalar t, const unsigned char* bytes, bool swap);
std::int64_t decode_integer(Scalar t, const unsigned char* bytes, bool swap);

/// Where the mesh lies in a binary PLY whose vertex records all have one size and whose
/// faces are all triangles: every record is found by arithmetic.
struct PlyLayout {
  std::string path;
  bool swap = false;                  ///< stored in the byte order this machine does not use
  int num_vertices = 0, num_faces = 0;
  std::uint64_t vertex_offset = 0;    ///< file offset of the first vertex record
  std::size_t vertex_stride = 0;      ///< bytes per vertex record
  std::size_t xyz_offset[3] = {0, 0, 0};
  Scalar xyz_type[3] = {Scalar::Float64, Scalar::Float64, Scalar::Float64};
  std::uint64_t face_offset = 0;      ///< file offset of the first face record
  Scalar count_type = Scalar::UInt8, index_type = Scalar::Int32;
  std::size_t face_stride() const { return scalar_size(count_type) + 3 * scalar_size(index_type); }
  /// Bytes read from the file through this layout and its copies by the functions below.
  std::shared_ptr<std::atomic<std::uint64_t>> bytes_read = std::make_shared<std::atomic<std::uint64_t>>(0);
};

/// \brief The layout of `path` when it can be streamed, else nullopt with the reason in
/// `why` ("ASCII PLY", "the vertices carry other properties (red)", ...). Throws InputError
/// for a file that cannot be opened or whose header is broken (as read_mesh would).
/// Streams: binary, x y z and nothing else per vertex, the face element holding only its
/// index list, every element before the faces of fixed record size, the file long enough for
/// triangles. Whether every face is a triangle is only known while reading them.
std::optional<PlyLayout> streamable_ply(const std::string& path, std::string* why = nullptr);

/// \brief All positions, read in chunks. InputError "<path>: vertex N has a NaN coordinate
/// at byte B" (read_mesh's words) for a non-finite one.
Positions read_ply_positions(const PlyLayout& layout);

/// \brief The positions in file order, 2^16 rows at a time: visit(first vertex, rows); only
/// vertices [begin, end) when given (end -1: to the last). Throws as read_ply_positions.
void for_each_ply_position_chunk(const PlyLayout& layout, const std::function<void(int, const Positions&)>& visit,
                                 int begin = 0, int end = -1);

/// \brief The rows of vertices `ids` (increasing, in the file), in that order, reading only the
/// chunks that hold them. Throws as read_ply_positions for a non-finite coordinate among the
/// rows read.
Positions read_ply_rows(const PlyLayout& layout, const std::vector<int>& ids);

/// \brief The faces in file order, `chunk` at a time: visit(first face, corners, count), the
/// corners 3 per face; only faces [begin, end) when given (end -1: to the last). Throws
/// InputError naming the face and its byte for a corner out of range, NotRunnableFromFile for
/// a polygon that is not a triangle or a repeated corner (read_mesh would triangulate or
/// remove them).
void for_each_ply_face_chunk(const PlyLayout& layout, const std::function<void(int, const int*, int)>& visit,
                             int chunk = 1 << 18, int begin = 0, int end = -1);

/// All faces (for_each_ply_face_chunk into one array).
Triangles read_ply_triangles(const PlyLayout& layout);

/// \brief Writes `path` (binary PLY, atomically) as write_mesh writes a mesh without
/// attributes, byte for byte: the positions V and the faces of `faces_from`, copied in chunks.
/// Built from the three functions below, which also let several processes write one file
/// (block/write_parts.h).
void write_ply_streamed(const std::string& path, const Positions& V, const PlyLayout& faces_from);

/// The layout write_ply_streamed writes: its header's bytes, then 24 bytes per vertex (three
/// little-endian doubles), then 13 per triangle (a count byte and three 32-bit indices).
constexpr std::uint64_t kPlyVertexBytes = 24, kPlyTriangleBytes = 13;
std::string ply_streamed_header(std::int64_t vertices, std::int64_t faces);
/// Rows [first, first + count) of V at their places in such a file open as `fd` (pwrite),
/// the vertex section starting at `header_bytes`. InputError naming `path` on failure.
void write_ply_rows_at(const std::string& path, int fd, std::uint64_t header_bytes, const Positions& V, int first,
                       int count);
/// The vertices `ids` (increasing) with `rows` (one per id, in that order), each run of
/// consecutive ids in one go. InputError naming the vertex for a non-finite coordinate.
void write_ply_rows_at(const std::string& path, int fd, std::uint64_t header_bytes, const Positions& rows,
                       const std::vector<int>& ids);
/// The faces [begin, end) of `faces_from` (end -1: to the last) at their places in the face
/// section that starts at `offset` of the file open as `fd`, in chunks.
void write_ply_faces_at(const std::string& path, int fd, std::uint64_t offset, const PlyLayout& faces_from, int begin = 0,
                        int end = -1);

}  // namespace mrfmesh::io
