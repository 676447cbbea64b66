// Block files of an out-of-core run (block_store.h).
#include "block/block_store.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <type_traits>

#include <unistd.h>

#include "mrfmesh/errors.h"

namespace mrfmesh::block {
namespace {

using solve::NormalRoundsPart;

// A file written or read as a sequence of arrays, each with its element count first; every
// failure is an InputError naming the file and the cause.
class RawFile {
 public:
  RawFile(const std::string& path, const char* mode, std::uint64_t& bytes) : path_(path), bytes_(bytes) {
    file_ = std::fopen(path.c_str(), mode);
    if (!file_) fail("cannot open");
  }
  ~RawFile() {
    if (file_) std::fclose(file_);
  }
  void close() {
    const bool bad = std::ferror(file_) != 0;
    const int rc = std::fclose(file_);
    file_ = nullptr;
    if (bad || rc != 0) fail("write failed");
  }

  template <class T>
  void put(const T* data, std::uint64_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    write_bytes(&count, sizeof count);
    write_bytes(data, count * sizeof(T));
  }
  template <class T>
  void put_value(const T& x) {
    put(&x, 1);
  }
  template <class T>
  std::uint64_t get_count() {
    std::uint64_t count = 0;
    read_bytes(&count, sizeof count);
    return count;
  }
  template <class T>
  void get(T* data, std::uint64_t expected) {
    if (get_count<T>() != expected) fail("unexpected array size (corrupt block file)");
    read_bytes(data, expected * sizeof(T));
  }
  template <class T>
  T get_value() {
    T x{};
    get(&x, 1);
    return x;
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put(v.data(), v.size());
  }
  template <class T>
  std::vector<T> get_vector() {
    std::vector<T> v(get_count<T>());
    read_bytes(v.data(), v.size() * sizeof(T));
    return v;
  }
  template <class Matrix>
  void put_matrix(const Matrix& m) {
    put_value<std::int64_t>(m.rows());
    put(m.data(), static_cast<std::uint64_t>(m.size()));
  }
  template <class Matrix>
  void get_matrix(Matrix& m) {
    const auto rows = get_value<std::int64_t>();
    m.resize(rows, 3);
    get(m.data(), static_cast<std::uint64_t>(m.size()));
  }
 private:
  [[noreturn]] void fail(const char* what) const {
    throw InputError(path_ + ": " + what + (errno ? std::string(": ") + std::strerror(errno) : std::string()));
  }
  void write_bytes(const void* p, std::uint64_t n) {
    if (n && std::fwrite(p, 1, n, file_) != n) fail("write failed");
    bytes_ += n;
  }
  void read_bytes(void* p, std::uint64_t n) {
    errno = 0;
    if (n && std::fread(p, 1, n, file_) != n) fail("truncated block file");
    bytes_ += n;
  }
  std::string path_;
  std::uint64_t& bytes_;
  std::FILE* file_ = nullptr;
};

}  // namespace


BlockStore::BlockStore(const std::string& parent) {
  std::error_code ec;
  const std::filesystem::path base = parent.empty() ? std::filesystem::temp_directory_path(ec) : std::filesystem::path(parent);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const auto candidate = base / ("mrfmesh-blocks-" + std::to_string(::getpid()) + "-" + std::to_string(attempt));
    if (std::filesystem::create_directory(candidate, ec)) {
      dir_ = candidate.string();
      return;
    }
    if (ec) break;
  }
  throw InputError(base.string() + ": cannot create a directory for the blocks" + (ec ? ": " + ec.message() : std::string()));
}

BlockStore::~BlockStore() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string BlockStore::path(int id, const char* kind) const { return dir_ + "/" + std::to_string(id) + "." + kind; }

void BlockStore::save_static(const Block& b, const std::vector<std::uint8_t>& movable) {
  RawFile f(path(b.id, "static"), "wb", written_);
  f.put_matrix(b.mesh.V);
  f.put_matrix(b.mesh.F);
  f.put_vector(b.vertex_ids);
  f.put_vector(b.vertex_blocks);
  f.put_value(b.t.num_vertices);
  f.put_value(b.t.num_faces);
  f.put_value(b.t.num_edges);
  // The edges only: complete_topology rebuilds the rest in linear time on load (half the
  // bytes of a block's file, read at every step).
  f.put_vector(b.t.edge_vertices);
  f.put_vector(b.t.edge_faces);
  f.put_vector(b.owned_vertices);
  f.put_vector(b.owned_faces);
  f.put_vector(b.owned_edges);
  f.put_vector(movable);
  f.close();
}

void BlockStore::load_static(int id, Block& b, std::vector<std::uint8_t>& movable) {
  RawFile f(path(id, "static"), "rb", read_);
  b.id = id;
  f.get_matrix(b.mesh.V);
  f.get_matrix(b.mesh.F);
  b.vertex_ids = f.get_vector<int>();
  b.vertex_blocks = f.get_vector<int>();
  b.t.num_vertices = f.get_value<int>();
  b.t.num_faces = f.get_value<int>();
  b.t.num_edges = f.get_value<int>();
  b.t.edge_vertices = f.get_vector<std::array<int, 2>>();
  b.t.edge_faces = f.get_vector<std::array<int, 2>>();
  complete_topology(b.t, b.mesh.F);
  b.owned_vertices = f.get_vector<std::uint8_t>();
  b.owned_faces = f.get_vector<std::uint8_t>();
  b.owned_edges = f.get_vector<std::uint8_t>();
  movable = f.get_vector<std::uint8_t>();
}

void BlockStore::save_live(int id, const NormalRoundsPart::Live& live, bool positions) {
  if (positions) {
    RawFile p(path(id, "positions"), "wb", written_);
    p.put_matrix(live.V);
    p.close();
  }
  RawFile f(path(id, "live"), "wb", written_);
  f.put_value(live.round);
  f.put_value(live.mean_area);
  f.put_value(live.counted);
  f.put_value(live.after_fit);
  f.put_matrix(live.n);
  f.put_matrix(live.residual);
  f.put_vector(live.unfolded);
  f.put_vector(live.eps);
  f.close();
}

NormalRoundsPart::Live BlockStore::load_live(int id) {
  NormalRoundsPart::Live live;
  {
    RawFile p(path(id, "positions"), "rb", read_);
    p.get_matrix(live.V);
  }
  RawFile f(path(id, "live"), "rb", read_);
  live.round = f.get_value<int>();
  live.mean_area = f.get_value<double>();
  live.counted = f.get_value<solve::Counted>();
  live.after_fit = f.get_value<bool>();
  f.get_matrix(live.n);
  f.get_matrix(live.residual);
  live.unfolded = f.get_vector<std::uint8_t>();
  live.eps = f.get_vector<double>();
  return live;
}

void BlockStore::save_values(int id, const std::vector<double>& values) { save_doubles(id, "values", values); }

std::vector<double> BlockStore::load_values(int id) { return load_doubles(id, "values"); }

void BlockStore::save_doubles(int id, const std::string& kind, const std::vector<double>& values) {
  RawFile f(path(id, kind.c_str()), "wb", written_);
  f.put_vector(values);
  f.close();
}

std::vector<double> BlockStore::load_doubles(int id, const std::string& kind) {
  RawFile f(path(id, kind.c_str()), "rb", read_);
  return f.get_vector<double>();
}

}  // namespace mrfmesh::block
