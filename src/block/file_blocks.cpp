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

FileBlocks::FileBlocks(const io::PlyLayout& layout, const CodeRanges& ranges, double cell)
    : layout_(layout), ranges_(ranges), lo_(ranges.lo), cell_(cell) {
  const double extent = (ranges.hi - ranges.lo).maxCoeff();
  // A cell no smaller than the grid allows (the superset only grows with the cell).
  cell_ = std::max({cell_ / kCellsPerHalo, extent / static_cast<double>(kAxisCells - 2), 1e-300});
}

std::uint64_t FileBlocks::cell_key(const Vec3& p, double cell) const {
  std::int64_t c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = std::clamp(static_cast<std::int64_t>(std::floor((p[k] - lo_[k]) / cell)), std::int64_t{0}, kAxisCells - 1);
  return pack(c[0], c[1], c[2]);
}

Block FileBlocks::extract(int b, int halo, bool check) {
  for (double cell = cell_;; cell *= 2) {  // doubled: a region a few times too small costs a few passes
    bool escaped = false;
    std::vector<std::uint64_t> near;
    Block block = cut(b, halo, cell, check, escaped, near);
    if (escaped) continue;
    regions_[b] = {cell, std::move(near)};
    return block;
  }
}

bool FileBlocks::may_hold(int b, const Vec3& p) const {
  const auto it = regions_.find(b);
  if (it == regions_.end()) return true;
  const Region& r = it->second;
  return std::binary_search(r.cells.begin(), r.cells.end(), cell_key(p, r.cell));
}

Block FileBlocks::cut(int b, int halo, double cell, bool check, bool& escaped, std::vector<std::uint64_t>& near) {
  const int n = layout_.num_vertices;
  // The cells of b's own vertices, widened by kCellsPerHalo cells each way.
  constexpr int reach = kCellsPerHalo;
  std::vector<std::uint64_t> own_cells;
  std::vector<int> own;  // b's vertices
  io::for_each_ply_position_chunk(layout_, [&](int first, const Positions& rows) {
    for (Eigen::Index i = 0; i < rows.rows(); ++i)
      if (const Vec3 p = rows.row(i).transpose(); ranges_.block_of(p) == b) {
        own_cells.push_back(cell_key(p, cell));
        own.push_back(first + static_cast<int>(i));
      }
  });
  std::sort(own_cells.begin(), own_cells.end());
  own_cells.erase(std::unique(own_cells.begin(), own_cells.end()), own_cells.end());
  near.clear();
  const std::uint64_t mask = kAxisCells - 1;
  for (std::uint64_t key : own_cells) {
    const std::int64_t x = static_cast<std::int64_t>(key >> (2 * kAxisBits)), y = static_cast<std::int64_t>((key >> kAxisBits) & mask),
                       z = static_cast<std::int64_t>(key & mask);
    for (std::int64_t i = std::max<std::int64_t>(0, x - reach); i <= std::min(kAxisCells - 1, x + reach); ++i)
      for (std::int64_t j = std::max<std::int64_t>(0, y - reach); j <= std::min(kAxisCells - 1, y + reach); ++j)
        for (std::int64_t k = std::max<std::int64_t>(0, z - reach); k <= std::min(kAxisCells - 1, z + reach); ++k)
          near.push_back(pack(i, j, k));
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  candidate_.assign((static_cast<size_t>(n) + 63) / 64, 0);
  io::for_each_ply_position_chunk(layout_, [&](int first, const Positions& rows) {
    for (Eigen::Index i = 0; i < rows.rows(); ++i)
      if (std::binary_search(near.begin(), near.end(), cell_key(rows.row(i).transpose(), cell))) {
        const size_t v = static_cast<size_t>(first) + static_cast<size_t>(i);
        candidate_[v >> 6] |= std::uint64_t{1} << (v & 63);
      }
  });

  // Every face that touches a candidate, in file order, and the vertices they use.
  std::vector<int> face_ids, corners;
  ++passes_;
  io::for_each_ply_face_chunk(layout_, [&](int first, const int* c, int count) {
    for (int i = 0; i < count; ++i)
      if (is_candidate(c[3 * i]) || is_candidate(c[3 * i + 1]) || is_candidate(c[3 * i + 2])) {
        face_ids.push_back(first + i);
        corners.insert(corners.end(), c + 3 * i, c + 3 * i + 3);
      }
  });
  std::vector<int> ids = corners;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());

  // The region as a mesh of its own, numbered in the global order, its vertices' blocks
  // from their positions in the file.
  Mesh region;
  region.V = io::read_ply_rows(layout_, ids);
  std::vector<int> region_owner(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) region_owner[i] = ranges_.block_of(region.V.row(static_cast<Eigen::Index>(i)).transpose());
  region.F.resize(static_cast<Eigen::Index>(face_ids.size()), 3);
  for (size_t f = 0; f < face_ids.size(); ++f)
    for (int k = 0; k < 3; ++k)
      region.F(static_cast<Eigen::Index>(f), k) =
          static_cast<int>(std::lower_bound(ids.begin(), ids.end(), corners[3 * f + k]) - ids.begin());
  corners = {};
  const int m = static_cast<int>(ids.size());
  if (check) check_region(region, ids, face_ids, own);
  const Csr vf = build_csr(m, [&](auto&& emit) {
    for (Eigen::Index f = 0; f < region.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) emit(region.F(f, k), static_cast<int>(f));
  });
  Block block = extract_block(region, vf, region_owner, b, halo, scratch_);
  // Back to the whole mesh's numbers; a vertex that is not a candidate may lack faces.
  for (int& v : block.vertex_ids) {
    v = ids[v];
    if (!is_candidate(v)) escaped = true;
  }
  for (int& f : block.face_ids) f = face_ids[f];
  return block;
}

void FileBlocks::check_region(const Mesh& region, const std::vector<int>& ids, const std::vector<int>& face_ids,
                              const std::vector<int>& own) const {
  // An own vertex that no face uses is in no region.
  for (int v : own)
    if (!std::binary_search(ids.begin(), ids.end(), v))
      throw NotRunnableFromFile(layout_.path + ": vertex " + std::to_string(v) + " is used by no face (read_mesh removes it)");
  // A candidate has all its faces in the region; the others may lack some, which only hides
  // a fault their own block finds (fewer faces make no edge non-manifold or misoriented).
  std::vector<std::uint8_t> whole(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) whole[i] = is_candidate(ids[i]);
  try {
    const Csr vf = checked_vertex_faces(region.F, static_cast<int>(ids.size()), ids, face_ids);
    check_needs_no_repair(region.F, vf, static_cast<int>(ids.size()), whole, ids, face_ids);
  } catch (const InputError& e) {
    throw NotRunnableFromFile(layout_.path + ": " + e.what() + " (read_mesh repairs or refuses it)");
  }
}

}  // namespace mrfmesh::block
