// Binary PLY read by offsets (ply_stream.h). The header is read_ply.cpp's (streamable_ply).
#include "io/ply_stream.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "io/io_common.h"
#include "mrfmesh/errors.h"

namespace mrfmesh::io {
namespace {

template <class T>
T load(const unsigned char* bytes, bool swap) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, bytes, sizeof(T));
  if (swap) std::reverse(raw, raw + sizeof(T));
  T value;
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

// A file read by offsets, in pieces.
class Reader {
 public:
  explicit Reader(const PlyLayout& layout)
      : path_(layout.path), counter_(*layout.bytes_read), file_(std::fopen(path_.c_str(), "rb"), &std::fclose) {
    if (!file_) fail(path_, fmt::format("cannot open: {}", std::strerror(errno)));
  }
  void read(std::uint64_t offset, unsigned char* out, std::size_t bytes) {
    if (fseeko(file_.get(), static_cast<off_t>(offset), SEEK_SET) != 0 || std::fread(out, 1, bytes, file_.get()) != bytes)
      fail(path_, fmt::format("truncated or unreadable at byte {}", offset));
    counter_ += bytes;
  }

 private:
  const std::string& path_;
  std::atomic<std::uint64_t>& counter_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
};

}  // namespace

std::size_t scalar_size(Scalar t) {
  switch (t) {
    case Scalar::Int8:
    case Scalar::UInt8: return 1;
    case Scalar::Int16:
    case Scalar::UInt16: return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 1;
}

namespace {

// One value of type t as R; an integer R takes no float type (the header parser allows none
// where an integer is read), for which 0 is returned.
template <class R>
R decode(Scalar t, const unsigned char* b, bool swap) {
  switch (t) {
    case Scalar::Int8: return load<std::int8_t>(b, swap);
    case Scalar::UInt8: return load<std::uint8_t>(b, swap);
    case Scalar::Int16: return load<std::int16_t>(b, swap);
    case Scalar::UInt16: return load<std::uint16_t>(b, swap);
    case Scalar::Int32: return load<std::int32_t>(b, swap);
    case Scalar::UInt32: return load<std::uint32_t>(b, swap);
    case Scalar::Float32:
      if constexpr (std::is_floating_point_v<R>) return load<float>(b, swap);
      break;
    case Scalar::Float64:
      if constexpr (std::is_floating_point_v<R>) return load<double>(b, swap);
      break;
  }
  return 0;
}

}  // namespace

double decode_real(Scalar t, const unsigned char* b, bool swap) { return decode<double>(t, b, swap); }
std::int64_t decode_integer(Scalar t, const unsigned char* b, bool swap) { return decode<std::int64_t>(t, b, swap); }

namespace {

constexpr int kPositionChunk = 1 << 16;

// Rows [first, first + count) of the file into rows 0.. of `out` (resized), through `buffer`.
void read_position_rows(const PlyLayout& L, Reader& in, int first, int count, std::vector<unsigned char>& buffer,
                        Positions& out) {
  buffer.resize(static_cast<std::size_t>(count) * L.vertex_stride);
  out.resize(count, 3);
  const std::uint64_t at = L.vertex_offset + static_cast<std::uint64_t>(first) * L.vertex_stride;
  in.read(at, buffer.data(), buffer.size());
  for (int i = 0; i < count; ++i) {
    const unsigned char* record = buffer.data() + i * L.vertex_stride;
    std::array<double, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = out(i, k) = decode_real(L.xyz_type[k], record + L.xyz_offset[k], L.swap);
    if (const char* problem = nonfinite_problem(p))
      fail(L.path, fmt::format("vertex {} has {} at byte {}", first + i, problem, at + i * L.vertex_stride));
  }
}

}  // namespace

void for_each_ply_position_chunk(const PlyLayout& L, const std::function<void(int, const Positions&)>& visit, int begin,
                                 int end) {
  if (end < 0) end = L.num_vertices;
  Reader in(L);
  std::vector<unsigned char> buffer;
  Positions rows;
  for (int first = begin; first < end; first += kPositionChunk) {
    read_position_rows(L, in, first, std::min(kPositionChunk, end - first), buffer, rows);
    visit(first, rows);
  }
}

Positions read_ply_positions(const PlyLayout& L) {
  Positions V(L.num_vertices, 3);
  for_each_ply_position_chunk(L, [&](int first, const Positions& rows) { V.middleRows(first, rows.rows()) = rows; });
  return V;
}

Positions read_ply_rows(const PlyLayout& L, const std::vector<int>& ids) {
  Positions out(static_cast<Eigen::Index>(ids.size()), 3);
  if (ids.empty()) return out;
  Reader in(L);
  std::vector<unsigned char> buffer;
  Positions rows;
  for (std::size_t i = 0; i < ids.size();) {  // the chunk from each id not yet read
    const int first = ids[i];
    if (first < 0 || first >= L.num_vertices) fail(L.path, fmt::format("vertex {} is not in the file", first));
    read_position_rows(L, in, first, std::min(kPositionChunk, L.num_vertices - first), buffer, rows);
    for (; i < ids.size() && ids[i] < first + rows.rows(); ++i) out.row(static_cast<Eigen::Index>(i)) = rows.row(ids[i] - first);
  }
  return out;
}

void for_each_ply_face_chunk(const PlyLayout& L, const std::function<void(int, const int*, int)>& visit, int chunk, int begin,
                             int end) {
  if (end < 0) end = L.num_faces;
  Reader in(L);
  const std::size_t stride = L.face_stride(), count_size = scalar_size(L.count_type), index_size = scalar_size(L.index_type);
  std::vector<unsigned char> buffer(static_cast<std::size_t>(chunk) * stride);
  std::vector<int> corners(3 * static_cast<std::size_t>(chunk));
  for (int first = begin; first < end; first += chunk) {
    const int count = std::min(chunk, end - first);
    const std::uint64_t at = L.face_offset + static_cast<std::uint64_t>(first) * stride;
    in.read(at, buffer.data(), count * stride);
    for (int i = 0; i < count; ++i) {
      const unsigned char* record = buffer.data() + i * stride;
      const std::uint64_t byte = at + i * stride;
      const int f = first + i;
      if (const std::int64_t n = decode_integer(L.count_type, record, L.swap); n != 3)
        throw NotRunnableFromFile(fmt::format("{}: face {} has {} corners at byte {}: only triangles are read by offsets",
                                              L.path, f, n, byte));
      int* c = &corners[3 * static_cast<std::size_t>(i)];
      for (int k = 0; k < 3; ++k) {
        const std::int64_t v = decode_integer(L.index_type, record + count_size + k * index_size, L.swap);
        if (v < 0 || v >= L.num_vertices)
          fail(L.path, fmt::format("face {} refers to vertex {} but the file has {} at byte {}", f, v,
                                   count_of(static_cast<std::uint64_t>(L.num_vertices), "vertex", "vertices"), byte));
        c[k] = static_cast<int>(v);
      }
      if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2])
        throw NotRunnableFromFile(fmt::format("{}: face {} repeats a vertex at byte {} (read_mesh removes such faces)",
                                              L.path, f, byte));
    }
    visit(first, corners.data(), count);
  }
}

Triangles read_ply_triangles(const PlyLayout& L) {
  Triangles F(L.num_faces, 3);
  for_each_ply_face_chunk(L, [&](int first, const int* c, int count) {
    for (int i = 0; i < count; ++i)
      for (int k = 0; k < 3; ++k) F(first + i, k) = c[3 * i + k];
  });
  return F;
}

}  // namespace mrfmesh::io
