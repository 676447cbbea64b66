// Blocks cut out of a binary PLY (file_blocks.h).
#include "block/file_blocks.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "mrfmesh/errors.h"
#include "util/sorted.h"

namespace mrfmesh::block {
namespace {

// Cells of a quarter of the halo's length, the region reaching four of them each way: the
// same reach (H l) as one whole cell, but the region follows the block's shape within a
// quarter cell instead of a whole one. A region the rings escape is cut again with cells
// twice as large (the same number of cells each way, so its list of cells stays short). With cells of H l the region around a block of the 2M
// bumpy torus (a tube 260 l across, cells of 82 l) took in much of the tube: 310 MB of the
// run's 523 MB peak under --memory 250M.
constexpr int kCellsPerHalo = 4;

}  // namespace

FileBlocks::FileBlocks(const io::PlyLayout& layout, const CodeRanges& ranges, double cell, Communicator* comm)
    : layout_(layout), ranges_(ranges), grid_(ranges.lo, (ranges.hi - ranges.lo).maxCoeff(), cell / kCellsPerHalo) {
  if (comm && comm->size() > 1) share_ = gather_rank_share(layout, ranges, grid_, kCellsPerHalo, *comm);
}

Block FileBlocks::extract(int b, int halo, bool check) {
  for (CellGrid grid = grid_;; grid = grid.scaled(2)) {  // doubled: a region a few times too small costs a few passes
    bool escaped = false;
    std::vector<std::uint64_t> near;
    Block block = cut(b, halo, grid, check, escaped, near);
    if (escaped) continue;
    regions_.insert_or_assign(b, Region{grid, std::move(near)});
    return block;
  }
}

bool FileBlocks::may_hold(int b, const Vec3& p) const {
  const auto it = regions_.find(b);
  if (it == regions_.end()) return true;
  const Region& r = it->second;
  return std::binary_search(r.cells.begin(), r.cells.end(), r.grid.key(p));
}

Positions FileBlocks::rows(const std::vector<int>& ids) const {
  if (!share_) return io::read_ply_rows(layout_, ids);
  Positions out(static_cast<Eigen::Index>(ids.size()), 3);
  std::vector<int> missing;
  std::vector<Eigen::Index> at;
  for (size_t i = 0; i < ids.size(); ++i)
    if (const Eigen::Index j = share_->find(ids[i]); j >= 0) {
      out.row(static_cast<Eigen::Index>(i)) = share_->rows.row(j);
    } else {
      missing.push_back(ids[i]);
      at.push_back(static_cast<Eigen::Index>(i));
    }
  if (missing.empty()) return out;
  const Positions read = io::read_ply_rows(layout_, missing);
  for (size_t i = 0; i < at.size(); ++i) out.row(at[i]) = read.row(static_cast<Eigen::Index>(i));
  return out;
}

// visit(vertex, position) for every vertex of `from` (the share), or of the file, in order.
template <class Visit>
void FileBlocks::each_position(const RankShare* from, Visit&& visit) const {
  if (from) {
    for (size_t i = 0; i < from->vertex_ids.size(); ++i) visit(from->vertex_ids[i], from->rows.row(static_cast<Eigen::Index>(i)).transpose());
    return;
  }
  io::for_each_ply_position_chunk(layout_, [&](int first, const Positions& rows) {
    for (Eigen::Index i = 0; i < rows.rows(); ++i) visit(first + static_cast<int>(i), rows.row(i).transpose());
  });
}

// visit(face, its 3 corners) for every face of `from`, or of the file, in order.
template <class Visit>
void FileBlocks::each_face(const RankShare* from, Visit&& visit) const {
  if (from) {
    for (size_t f = 0; f < from->face_ids.size(); ++f) visit(from->face_ids[f], from->faces.row(static_cast<Eigen::Index>(f)).data());
    return;
  }
  io::for_each_ply_face_chunk(layout_, [&](int first, const int* c, int count) {
    for (int i = 0; i < count; ++i) visit(first + i, c + 3 * i);
  });
}

Block FileBlocks::cut(int b, int halo, const CellGrid& grid, bool check, bool& escaped, std::vector<std::uint64_t>& near) {
  const int n = layout_.num_vertices;
  // The share holds every region cut with cells up to its limit; a wider one reads the file.
  const RankShare* from = share_ && grid.cell() <= share_->cut_cell_limit() ? &*share_ : nullptr;
  if (share_ && !from) ++file_cuts_;
  // The cells of b's own vertices, widened by kCellsPerHalo cells each way.
  std::vector<std::uint64_t> own_cells;
  std::vector<int> own;  // b's vertices
  each_position(from, [&](int v, const Vec3& p) {
    if (ranges_.block_of(p) == b) {
      own_cells.push_back(grid.key(p));
      own.push_back(v);
    }
  });
  util::sort_unique(own_cells);
  near.clear();
  for (std::uint64_t key : own_cells) CellGrid::around(key, kCellsPerHalo, [&](std::uint64_t c) { near.push_back(c); });
  util::sort_unique(near);
  candidate_.assign((static_cast<size_t>(n) + 63) / 64, 0);
  each_position(from, [&](int v, const Vec3& p) {
    if (std::binary_search(near.begin(), near.end(), grid.key(p)))
      candidate_[static_cast<size_t>(v) >> 6] |= std::uint64_t{1} << (v & 63);
  });

  // Every face that touches a candidate, in file order, and the vertices they use.
  std::vector<int> face_ids, corners;
  ++passes_;
  each_face(from, [&](int f, const int* c) {
    if (is_candidate(c[0]) || is_candidate(c[1]) || is_candidate(c[2])) {
      face_ids.push_back(f);
      corners.insert(corners.end(), c, c + 3);
    }
  });
  std::vector<int> ids = corners;
  util::sort_unique(ids);

  // The region as a mesh of its own, numbered in the global order, its vertices' blocks
  // from their positions in the file.
  Mesh region;
  region.V = rows(ids);  // from the share where it holds them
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
