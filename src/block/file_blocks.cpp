// Blocks cut out of a binary PLY (file_blocks.h).
#include "block/file_blocks.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "mrfmesh/errors.h"

namespace mrfmesh::block {
namespace {

// 21 bits per axis: a grid of 2^21 cells a side is finer than any cell this is used with.
constexpr int kAxisBits = 21;
// Cells of a quarter of the halo's length, the region reaching four of them each way: the
// same reach (H l) as one whole cell, but the region follows the block's shape within a
// quarter cell instead of a whole one. A region the rings escape is cut again with cells
// twice as large (the same number of cells each way, so its list of cells stays short). With cells of H l the region around a block of the 2M
// bumpy torus (a tube 260 l across, cells of 82 l) took in much of the tube: 310 MB of the
// run's 523 MB peak under --memory 250M.
constexpr int kCellsPerHalo = 4;
constexpr std::int64_t kAxisCells = std::int64_t{1} << kAxisBits;

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return static_cast<std::uint64_t>(x) << (2 * kAxisBits) | static_cast<std::uint64_t>(y) << kAxisBits |
         static_cast<std::uint64_t>(z);
}

}  // namespace

FileBlocks::FileBlocks(const io::PlyLayout& layout, const Positions& V, const std::vector<int>& owner, double cell)
    : layout_(layout), owner_(owner), cell_(cell) {
  lo_ = V.rows() > 0 ? Vec3(V.colwise().minCoeff()) : Vec3::Zero();
  const double extent = V.rows() > 0 ? (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff() : 0.0;
  // A cell no smaller than the grid allows (the superset only grows with the cell).
  cell_ = std::max({cell_ / kCellsPerHalo, extent / static_cast<double>(kAxisCells - 2), 1e-300});
}

std::uint64_t FileBlocks::cell_key(const Positions& V, int v, double cell) const {
  std::int64_t c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = std::clamp(static_cast<std::int64_t>(std::floor((V(v, k) - lo_[k]) / cell)), std::int64_t{0}, kAxisCells - 1);
  return pack(c[0], c[1], c[2]);
}

Block FileBlocks::extract(int b, int halo, const Positions& V, bool check) {
  for (double cell = cell_;; cell *= 2) {  // doubled: a region a few times too small costs a few passes
    bool escaped = false;
    Block block = cut(b, halo, V, cell, check, escaped);
    if (!escaped) return block;
  }
}

Block FileBlocks::cut(int b, int halo, const Positions& V, double cell, bool check, bool& escaped) {
  const int n = static_cast<int>(V.rows());
  // The cells of b's own vertices, widened by kCellsPerHalo cells each way.
  constexpr int reach = kCellsPerHalo;
  std::vector<std::uint64_t> own;
  for (int v = 0; v < n; ++v)
    if (owner_[v] == b) own.push_back(cell_key(V, v, cell));
  const size_t owned = own.size();
  std::sort(own.begin(), own.end());
  own.erase(std::unique(own.begin(), own.end()), own.end());
  std::vector<std::uint64_t> near;
  const std::uint64_t mask = kAxisCells - 1;
  for (std::uint64_t key : own) {
    const std::int64_t x = static_cast<std::int64_t>(key >> (2 * kAxisBits)), y = static_cast<std::int64_t>((key >> kAxisBits) & mask),
                       z = static_cast<std::int64_t>(key & mask);
    for (std::int64_t i = std::max<std::int64_t>(0, x - reach); i <= std::min(kAxisCells - 1, x + reach); ++i)
      for (std::int64_t j = std::max<std::int64_t>(0, y - reach); j <= std::min(kAxisCells - 1, y + reach); ++j)
        for (std::int64_t k = std::max<std::int64_t>(0, z - reach); k <= std::min(kAxisCells - 1, z + reach); ++k)
          near.push_back(pack(i, j, k));
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  candidate_.assign(n, 0);
  for (int v = 0; v < n; ++v) candidate_[v] = std::binary_search(near.begin(), near.end(), cell_key(V, v, cell));

  // Every face that touches a candidate, in file order, and the vertices they use.
  std::vector<int> face_ids, corners;
  ++passes_;
  io::for_each_ply_face_chunk(layout_, [&](int first, const int* c, int count) {
    for (int i = 0; i < count; ++i)
      if (candidate_[c[3 * i]] || candidate_[c[3 * i + 1]] || candidate_[c[3 * i + 2]]) {
        face_ids.push_back(first + i);
        corners.insert(corners.end(), c + 3 * i, c + 3 * i + 3);
      }
  });
  std::vector<int> ids = corners;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (local_.size() != static_cast<size_t>(n)) local_.assign(n, -1);
  for (size_t i = 0; i < ids.size(); ++i) local_[ids[i]] = static_cast<int>(i);

  // The region as a mesh of its own, numbered in the global order.
  Mesh region;
  region.V.resize(static_cast<Eigen::Index>(ids.size()), 3);
  std::vector<int> region_owner(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) {
    region.V.row(static_cast<Eigen::Index>(i)) = V.row(ids[i]);
    region_owner[i] = owner_[ids[i]];
  }
  region.F.resize(static_cast<Eigen::Index>(face_ids.size()), 3);
  for (size_t f = 0; f < face_ids.size(); ++f)
    for (int k = 0; k < 3; ++k) region.F(static_cast<Eigen::Index>(f), k) = local_[corners[3 * f + k]];
  for (int v : ids) local_[v] = -1;
  const int m = static_cast<int>(ids.size());
  if (check) check_region(b, region, ids, face_ids, region_owner, owned);
  const Csr vf = build_csr(m, [&](auto&& emit) {
    for (Eigen::Index f = 0; f < region.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) emit(region.F(f, k), static_cast<int>(f));
  });
  Block block = extract_block(region, vf, region_owner, b, halo, scratch_);
  // Back to the whole mesh's numbers; a vertex that is not a candidate may lack faces.
  for (int& v : block.vertex_ids) {
    v = ids[v];
    if (!candidate_[v]) escaped = true;
  }
  for (int& f : block.face_ids) f = face_ids[f];
  return block;
}

void FileBlocks::check_region(int b, const Mesh& region, const std::vector<int>& ids, const std::vector<int>& face_ids,
                              const std::vector<int>& region_owner, size_t owned) const {
  // An own vertex that no face uses is in no region.
  if (static_cast<size_t>(std::count(region_owner.begin(), region_owner.end(), b)) != owned)
    for (int v = 0; v < static_cast<int>(owner_.size()); ++v)
      if (owner_[v] == b && !std::binary_search(ids.begin(), ids.end(), v))
        throw NotRunnableFromFile(layout_.path + ": vertex " + std::to_string(v) + " is used by no face (read_mesh removes it)");
  // A candidate has all its faces in the region; the others may lack some, which only hides
  // a fault their own block finds (fewer faces make no edge non-manifold or misoriented).
  std::vector<std::uint8_t> whole(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) whole[i] = candidate_[ids[i]];
  try {
    const Csr vf = checked_vertex_faces(region.F, static_cast<int>(ids.size()), ids, face_ids);
    check_needs_no_repair(region.F, vf, static_cast<int>(ids.size()), whole, ids, face_ids);
  } catch (const InputError& e) {
    throw NotRunnableFromFile(layout_.path + ": " + e.what() + " (read_mesh repairs or refuses it)");
  }
}

}  // namespace mrfmesh::block
