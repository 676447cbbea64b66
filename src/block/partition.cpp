// The blocks as ranges of Morton codes (partition.h).
#include "block/partition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mrfmesh/errors.h"

namespace mrfmesh::block {
namespace {

constexpr double kCells = (1 << 21) - 1;  // per axis
constexpr std::uint64_t kTopCode = (std::uint64_t{1} << 63) - 1;
constexpr std::uint64_t kNoCode = std::numeric_limits<std::uint64_t>::max();  // above every code

// The 21 low bits of x spread to every third bit (the Morton interleave of one axis).
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// The codes of the rows of V, appended.
void add_codes(const CodeRanges& r, const Positions& V, std::vector<std::uint64_t>& codes) {
  for (Eigen::Index v = 0; v < V.rows(); ++v) codes.push_back(r.code(V.row(v).transpose()));
}

// The boundaries from every process's codes (sorted here) (n in all): first[b - 1] is the code of
// the element of rank ceil(b n / blocks) in code order, the smallest c with more than that
// many codes <= c, found by bisection of all boundaries at once.
std::vector<std::uint64_t> boundaries(std::vector<std::uint64_t>& codes, long long n, int blocks, Communicator& comm) {
  std::sort(codes.begin(), codes.end());
  blocks = std::max(1, blocks);
  const int m = blocks - 1;
  std::vector<std::uint64_t> lo(m, 0), hi(m, kTopCode);
  std::vector<long long> want(m);
  for (int b = 1; b <= m; ++b) want[b - 1] = (b * n + blocks - 1) / blocks;
  std::vector<std::uint64_t> mid(m);
  std::vector<long long> at_most(m);
  for (int step = 0; step < 64; ++step) {
    for (int i = 0; i < m; ++i) {
      mid[i] = lo[i] + (hi[i] - lo[i]) / 2;
      at_most[i] = std::upper_bound(codes.begin(), codes.end(), mid[i]) - codes.begin();
    }
    comm.sum(at_most);
    for (int i = 0; i < m; ++i) {
      if (at_most[i] > want[i]) hi[i] = mid[i];
      else lo[i] = mid[i] + 1;
    }
  }
  for (int i = 0; i < m; ++i)
    if (want[i] >= n) lo[i] = kNoCode;  // more blocks than vertices: the last ones own nothing
  return lo;
}

}  // namespace

std::uint64_t CodeRanges::code(const Vec3& p) const {
  std::uint64_t c = 0;
  for (int k = 0; k < 3; ++k) {
    const double extent = hi[k] - lo[k];
    const double q = extent > 0 ? std::floor((p[k] - lo[k]) / extent * kCells) : 0.0;
    c |= spread_bits(static_cast<std::uint64_t>(std::clamp(q, 0.0, kCells))) << k;
  }
  return c;
}

int CodeRanges::block_of(const Vec3& p) const {
  return static_cast<int>(std::upper_bound(first.begin(), first.end(), code(p)) - first.begin());
}

CodeRanges code_ranges(const Positions& V, int blocks) {
  CodeRanges r;
  if (V.rows() > 0) {
    r.lo = V.colwise().minCoeff();
    r.hi = V.colwise().maxCoeff();
  }
  std::vector<std::uint64_t> codes;
  codes.reserve(static_cast<size_t>(V.rows()));
  add_codes(r, V, codes);
  Communicator one_process;
  r.first = boundaries(codes, V.rows(), blocks, one_process);
  return r;
}

std::pair<int, int> row_share(long long n, int rank, int ranks) {
  return {static_cast<int>(n * rank / ranks), static_cast<int>(n * (rank + 1) / ranks)};
}

CodeRanges code_ranges(const io::PlyLayout& layout, int blocks, Communicator& comm) {
  const long long n = layout.num_vertices;
  const std::pair<int, int> share = row_share(n, comm.rank(), comm.size());
  const int begin = share.first, end = share.second;  // captured below (clang 14 cannot capture a structured binding)
  CodeRanges r;
  std::vector<double> box(6, -std::numeric_limits<double>::infinity());  // max x y z, -min x y z
  agreed(comm, [&] {
    io::for_each_ply_position_chunk(layout, [&](int, const Positions& rows) {
      for (int k = 0; k < 3; ++k) {
        box[k] = std::max(box[k], rows.col(k).maxCoeff());
        box[3 + k] = std::max(box[3 + k], -rows.col(k).minCoeff());
      }
    }, begin, end);
  });
  comm.max(box);
  if (n > 0)
    for (int k = 0; k < 3; ++k) {
      r.hi[k] = box[k];
      r.lo[k] = -box[3 + k];
    }
  std::vector<std::uint64_t> codes;
  codes.reserve(static_cast<size_t>(end - begin));
  io::for_each_ply_position_chunk(layout, [&](int, const Positions& rows) { add_codes(r, rows, codes); }, begin, end);
  r.first = boundaries(codes, n, blocks, comm);
  return r;
}

std::vector<int> morton_blocks(const Positions& V, int blocks) {
  const CodeRanges ranges = code_ranges(V, blocks);
  std::vector<int> owner(static_cast<size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) owner[v] = ranges.block_of(V.row(v).transpose());
  return owner;
}

}  // namespace mrfmesh::block
