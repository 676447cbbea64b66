// What the default in blocks starts from: the block count, the mean edge length, the noise,
// step 0 and the order (measure_blocks.h).
#include "block/measure_blocks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>

#include "block/blocks.h"
#include "io/ply_stream.h"
#include "mesh/local_fit.h"
#include "mesh/noise_samples.h"
#include "mesh/reorder.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/normal_mrf.h"

namespace mrfmesh::block {
namespace {

// More blocks than this is no request a mesh of 2^31 vertices could need.
constexpr int kMaxBlocks = 1 << 20;
// Rings of the noise estimate's halo: a fit reads the closed two-ring and its faces.
constexpr int kNoiseHalo = 3;
// At most this many vertices per block of the noise estimate in a run in memory (at 20M
// vertices a block of the rounds' size would add 450 MB beside the whole mesh's faces and
// adjacency, which that run holds). The samples do not depend on the blocks.
constexpr int kNoiseBlockVertices = 1 << 18;

// Blocks for a budget of `memory` bytes per block with its halo: 1 without a budget. A block
// of B vertices holds about B + c H sqrt(B) with its halo of H rings (c = kHaloSides,
// blocks.h). B is the root of B + c H sqrt(B) = memory / kBlockBytesPerVertex, but at least
// (c H)^2: below that
// the halo is larger than the block, and smaller blocks only hold more of their neighbours
// (on fandisk, 6475 vertices, a 2 MB budget asked for 500 blocks, each the whole mesh).
int block_count(const BlockedOptions& b, int num_vertices, int halo) {
  if (b.blocks > 0) return b.blocks;
  if (b.memory == 0) return 1;
  const double held = static_cast<double>(b.memory) / kBlockBytesPerVertex;
  const double h = kHaloSides / 2 * halo;  // sqrt(B) = -cH/2 + sqrt((cH/2)^2 + held)
  const double root = -h + std::sqrt(h * h + held);
  const double own = std::max(root * root, 4 * h * h);
  return std::max(1, static_cast<int>(std::min(std::ceil(num_vertices / own), static_cast<double>(kMaxBlocks))));
}

// The mean edge length (solve::unit_length) over `edges` (edge_key), summed exactly; the
// exact sum into `sum` (mean_edge_length_after).
double mean_edge_length(const Mesh& mesh, const std::vector<std::uint64_t>& edges, util::ExactSum& sum) {
  sum = util::ExactSum();
  for (std::uint64_t key : edges) sum.add((mesh.V.row(edge_end(key, 0)) - mesh.V.row(edge_end(key, 1))).norm());
  const double l = sum.value() / static_cast<double>(std::max<size_t>(1, edges.size()));
  if (!(l > 0) || !std::isfinite(l)) throw InputError("the mesh has no edge of positive length");
  return l;
}

// The mean edge length once `replacements` (sorted by vertex) are applied, from the edges
// that touch one: their lengths before leave the exact sum and their lengths after enter it,
// so the bits are those of mean_edge_length on the replaced mesh (what the models measure in
// core) without a copy of the positions. Each length as that function computes it: the
// difference of two position rows.
double mean_edge_length_after(const Mesh& mesh, const Csr& vf, long long edges, util::ExactSum sum,
                              const std::vector<outliers::Replacement>& replacements) {
  std::vector<std::uint64_t> touched;
  for (const outliers::Replacement& r : replacements)
    for (int f : vf.row(r.vertex))
      for (int k = 0; k < 3; ++k)
        if (mesh.F(f, k) != r.vertex) touched.push_back(edge_key(r.vertex, mesh.F(f, k)));
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  Positions ends(2, 3);
  const auto at = [&](int v, int row) {
    const auto it = std::lower_bound(replacements.begin(), replacements.end(), v,
                                     [](const outliers::Replacement& r, int x) { return r.vertex < x; });
    if (it != replacements.end() && it->vertex == v) ends.row(row) = it->position.transpose();
    else ends.row(row) = mesh.V.row(v);
  };
  for (std::uint64_t key : touched) {
    const int a = edge_end(key, 0), b = edge_end(key, 1);
    sum.add(-(mesh.V.row(a) - mesh.V.row(b)).norm());
    at(a, 0);
    at(b, 1);
    sum.add((ends.row(0) - ends.row(1)).norm());
  }
  return sum.value() / static_cast<double>(std::max(1LL, edges));
}

// The patch fits of the noise estimate (estimate_noise) on the sampled vertices (index %
// stride = 0) that `block` owns, into their slots of rms and dofs (noise_samples.h).
void fit_samples(const Block& block, int stride, double l, int threads, std::vector<double>& rms, std::vector<int>& dofs) {
  std::vector<int> mine;
  for (size_t i = 0; i < block.vertex_ids.size(); ++i)
    if (block.owned_vertices[i] && block.vertex_ids[i] % stride == 0) mine.push_back(static_cast<int>(i));
#pragma omp parallel num_threads(threads)
  {
    std::vector<int> ring;
#pragma omp for schedule(dynamic, 64)
    for (size_t j = 0; j < mine.size(); ++j) {
      const int v = mine[j];
      const local_fit::PatchFit fit = local_fit::fit_two_ring(block.t, block.mesh.V, block.mesh.F, v, 1.0 / l, false, ring);
      const int i = block.vertex_ids[v] / stride;
      rms[i] = fit.ok ? fit.rms : -1;
      dofs[i] = fit.dof;
    }
  }
}

// The estimate from the processes' fits: each sample was fitted by one process, the others
// hold -1 (and a dof that is not read).
NoiseEstimate shared_noise(std::vector<double>& rms, std::vector<int>& dofs, int n, Communicator& comm) {
  comm.max(rms);
  comm.max(dofs);
  return noise_from_samples(rms, dofs, n);
}

// The noise estimate (estimate_noise) in blocks of the caller's mesh with 3-ring halos.
NoiseEstimate blocked_noise(const Mesh& mesh, const Csr& vf, int count, int threads, Communicator& comm, double l) {
  const int n = mesh.num_vertices();
  const int stride = noise_sample_stride(n);
  const int samples = (n + stride - 1) / stride;
  std::vector<double> rms(samples, -1);
  std::vector<int> dofs(samples, 0);
  const std::vector<int> owner = block::morton_blocks(mesh.V, count);
  block::ExtractScratch ex;
  for (int b = 0; b < count; ++b)
    if (block::rank_of_block(b, count, comm.size()) == comm.rank())
      fit_samples(block::extract_block(mesh, vf, owner, b, kNoiseHalo, ex), stride, l, threads, rms, dofs);
  return shared_noise(rms, dofs, n, comm);
}

// One block's part of an outlier pass (outliers::run_passes): the replacements so far into
// its positions, then the rule on the candidates it owns (every own vertex on the first pass,
// candidates null), pinned ones (sorted) excepted. Its finds, in global numbers, into `found`.
void test_block(Block& block, const std::vector<int>* candidates, const std::vector<outliers::Replacement>& all,
                const std::vector<int>& pinned, double sigma, double z, int threads, std::vector<outliers::Replacement>& found) {
  take_replacements(block, all);
  std::vector<int> tested;  // local numbers
  for (size_t i = 0; i < block.vertex_ids.size(); ++i) {
    const int v = block.vertex_ids[i];
    if (!block.owned_vertices[i] || std::binary_search(pinned.begin(), pinned.end(), v)) continue;
    if (!candidates || std::binary_search(candidates->begin(), candidates->end(), v)) tested.push_back(static_cast<int>(i));
  }
  outliers::test_candidates(block.t, block.mesh.V, block.mesh.F, tested, sigma, z, threads,
                            [&](int v) { return block.vertex_ids[v]; }, found);
}

// Every process's finds of a pass to every process, into `found`.
void share_finds(const std::vector<outliers::Replacement>& mine, Communicator& comm,
                 std::vector<outliers::Replacement>& found) {
  std::vector<int> ids;
  std::vector<double> rows;
  for (const outliers::Replacement& r : mine) {
    ids.push_back(r.vertex);
    rows.insert(rows.end(), {r.position.x(), r.position.y(), r.position.z()});
  }
  comm.share_rows(ids, rows);
  for (size_t i = 0; i < ids.size(); ++i) found.push_back({ids[i], Vec3(rows[3 * i], rows[3 * i + 1], rows[3 * i + 2])});
}

// The outliers (outliers::find) in blocks of the caller's mesh with 3-ring halos: each pass
// tests the candidates each process's blocks own, on their positions with every earlier
// pass's replacements, and the processes share what they found. The first pass tests every
// vertex, a later one the closed two-rings of the vertices the pass before moved (from the
// whole mesh's vertex-face lists, which this phase holds).
std::vector<outliers::Replacement> blocked_outliers(const Mesh& mesh, const Csr& vf, int count, int threads,
                                                    Communicator& comm, double l, double sigma,
                                                    const std::vector<int>& pinned) {
  using outliers::Replacement;
  const double z = outliers::family_wise_z(mesh.num_vertices());
  const std::vector<int> owner = block::morton_blocks(mesh.V, count);
  block::ExtractScratch ex;
  const auto next = [&](const std::vector<Replacement>& now) { return outliers::two_rings_of(vf, mesh.F, now); };
  return outliers::run_passes(next, [&](const std::vector<int>* candidates, const std::vector<Replacement>& all,
                                        std::vector<Replacement>& found) {
    std::vector<char> busy(count, candidates == nullptr);
    if (candidates)
      for (int c : *candidates) busy[owner[c]] = 1;
    std::vector<Replacement> mine;
    for (int b = 0; b < count; ++b) {
      if (!busy[b] || block::rank_of_block(b, count, comm.size()) != comm.rank()) continue;
      Block block = block::extract_block(mesh, vf, owner, b, kNoiseHalo, ex);
      test_block(block, candidates, all, pinned, sigma * l, z, threads, mine);
    }
    share_finds(mine, comm, found);
  });
}

}  // namespace

std::vector<outliers::Replacement> replacements_among(const std::vector<int>& ids,
                                                      const std::vector<outliers::Replacement>& all) {
  std::vector<outliers::Replacement> out;
  for (const outliers::Replacement& r : all)
    if (const auto it = std::lower_bound(ids.begin(), ids.end(), r.vertex); it != ids.end() && *it == r.vertex)
      out.push_back({static_cast<int>(it - ids.begin()), r.position});
  return out;
}

int rounds_halo(const BlockedOptions& bo, const DenoiseOptions& o) {
  return bo.halo > 0 ? bo.halo : block::halo_rings(o.normal_field);
}

int blocks_for(const BlockedOptions& bo, const DenoiseOptions& o, int n) {
  if (bo.blocks < 0) throw UsageError("the number of blocks must be >= 0 (0 = from the memory budget)");
  if (bo.blocks > kMaxBlocks) throw UsageError("the number of blocks must be at most " + std::to_string(kMaxBlocks));
  if (bo.halo < 0) throw UsageError("the halo must be >= 0 rings (0 = what the rounds need)");
  return std::min(block_count(bo, n, rounds_halo(bo, o)), kMaxBlocks);
}

Start start_in_blocks(const Mesh& mesh, const Csr& vf, const std::vector<std::uint64_t>& edges, const DenoiseOptions& o,
                      const BlockedOptions& bo, int threads, Communicator& comm) {
  Start s;
  const int n = mesh.num_vertices();
  s.count = blocks_for(bo, o, n);
  util::ExactSum lengths;
  s.l = mean_edge_length(mesh, edges, lengths);
  const int measuring_blocks = std::max(s.count, (n + kNoiseBlockVertices - 1) / kNoiseBlockVertices);
  s.noise = blocked_noise(mesh, vf, measuring_blocks, threads, comm, s.l);
  if (!(s.noise.sigma > 0)) return s;
  if (o.replace_outliers) {
    std::vector<int> pinned = o.pinned;
    std::sort(pinned.begin(), pinned.end());
    s.outliers = blocked_outliers(mesh, vf, measuring_blocks, threads, comm, s.l, s.noise.sigma, pinned);
    // The models measure the mesh they are given, the replaced one (as in core).
    if (!s.outliers.empty()) s.l = mean_edge_length_after(mesh, vf, static_cast<long long>(edges.size()), lengths, s.outliers);
  }
  // Breadth-first when the file's order is scattered (as reorder::Reordered decides for denoise:
  // from the file order's spans and n alone).
  const auto each_edge = [&](auto&& visit) {
    for (std::uint64_t key : edges) visit(edge_end(key, 0), edge_end(key, 1));
  };
  if (!reorder::worth_reordering(reorder::median_edge_span(each_edge, {}), n)) return s;
  s.scattered = true;
  std::vector<int> around;
  s.order = reorder::breadth_first_order(n, [&](int v, auto&& visit) {
    block::sorted_neighbours(vf, mesh.F, v, around);
    for (int u : around) visit(u);
  });
  s.rank = reorder::inverse(s.order);
  return s;
}

double cell_length(const io::PlyLayout& in, const CodeRanges& ranges) {
  const int faces = static_cast<int>(std::min<std::int64_t>(in.num_faces, 1 << 16));
  std::vector<int> corners;
  io::for_each_ply_face_chunk(in, [&](int, const int* c, int count) { corners.insert(corners.end(), c, c + 3 * count); }, 1 << 16, 0,
                              faces);
  std::vector<int> ids = corners;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const Positions rows = io::read_ply_rows(in, ids);
  const auto at = [&](int v) { return rows.row(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin()); };
  double sum = 0;
  for (size_t i = 0; i < corners.size(); i += 3)
    for (size_t k = 0; k < 3; ++k) sum += (at(corners[i + k]) - at(corners[i + (k + 1) % 3])).norm();
  const double l = !corners.empty() ? sum / static_cast<double>(corners.size()) : 0.0;
  if (l > 0 && std::isfinite(l)) return l;
  const double extent = (ranges.hi - ranges.lo).norm();
  return extent > 0 ? extent / std::sqrt(static_cast<double>(std::max(1, in.num_vertices))) : 1.0;
}

Start start_from_file_blocks(FileBlocks& source, int count, int halo, const DenoiseOptions& o, int threads, Communicator& comm,
                             std::vector<std::optional<Block>>* kept) {
  using outliers::Replacement;
  Start s;
  s.count = count;
  const int n = source.layout().num_vertices;
  std::vector<int> mine;
  for (int b = 0; b < count; ++b)
    if (block::rank_of_block(b, count, comm.size()) == comm.rank()) mine.push_back(b);
  const auto visit = [&](int b, bool check, auto&& step) {
    if (kept && (*kept)[b]) return step(*(*kept)[b]);
    Block block = source.extract(b, halo, check);
    step(block);
    if (kept) (*kept)[b] = std::move(block);
  };

  // The checks, the edges' lengths and spans. A fault any process finds stops all of them.
  util::ExactSum lengths;
  std::vector<long long> counts{0, 0};  // own edges, and those spanning at most scattered_span
  const double within = reorder::scattered_span(n);
  agreed(comm, [&] {
    for (int b : mine)
      visit(b, true, [&](const Block& block) {
        for (int e = 0; e < block.t.num_edges; ++e) {
          if (!block.owned_edges[e]) continue;
          const auto [a, c] = block.t.edge_vertices[e];
          lengths.add((block.mesh.V.row(a) - block.mesh.V.row(c)).norm());
          ++counts[0];
          counts[1] += std::abs(block.vertex_ids[a] - block.vertex_ids[c]) <= within;
        }
      });
  });
  comm.sum(lengths);
  comm.sum(counts);
  s.l = lengths.value() / static_cast<double>(std::max(1LL, counts[0]));
  if (!(s.l > 0) || !std::isfinite(s.l)) throw InputError("the mesh has no edge of positive length");

  // The noise.
  const int stride = noise_sample_stride(n);
  std::vector<double> rms((n + stride - 1) / stride, -1);
  std::vector<int> dofs(rms.size(), 0);
  for (int b : mine) visit(b, false, [&](const Block& block) { fit_samples(block, stride, s.l, threads, rms, dofs); });
  s.noise = shared_noise(rms, dofs, n, comm);
  if (!(s.noise.sigma > 0)) return s;

  // Step 0: the passes, each on the blocks that own a candidate.
  if (o.replace_outliers) {
    std::vector<int> pinned = o.pinned;
    std::sort(pinned.begin(), pinned.end());
    const double z = outliers::family_wise_z(n);
    // A later pass tests the own vertices within two rings of a vertex the pass before moved
    // (an own vertex's two-ring lies in its block). They are found in the same visit that
    // tests them, on the blocks whose part may hold a moved vertex (FileBlocks::may_hold, from
    // the moved vertices' rows in the file): one visit per pass of the blocks near a find.
    // The finders share each moved vertex's row in the file with its first find (the block
    // holds it then), so no rank reads rows outside its share.
    std::vector<Replacement> last;  // the finds of the pass before
    std::map<int, Vec3> original;   // the file's row of every vertex moved so far
    std::vector<char> near(count, 0);
    const auto next = [&](const std::vector<Replacement>& now) {
      last = now;
      std::vector<Vec3> rows;
      for (const Replacement& r : now) rows.push_back(original.at(r.vertex));
      for (int b : mine) {
        near[b] = 0;
        for (size_t i = 0; i < rows.size() && !near[b]; ++i) near[b] = source.may_hold(b, rows[i]);
      }
      return std::vector<int>();  // each block finds its own candidates (below)
    };
    s.outliers = outliers::run_passes(next, [&](const std::vector<int>* later, const std::vector<Replacement>& all,
                                                std::vector<Replacement>& found) {
      std::vector<Replacement> finds, firsts;  // firsts: the file's rows of the first finds
      for (int b : mine) {
        if (later && !near[b]) continue;
        visit(b, false, [&](Block& block) {
          const size_t before = finds.size();
          if (!later) {
            test_block(block, nullptr, all, pinned, s.noise.sigma * s.l, z, threads, finds);
          } else {
            // The last pass's finds in the block, in local numbers, and the own vertices near them.
            std::vector<int> candidates;  // global numbers, increasing (vertex_ids is)
            for (int u : outliers::two_rings_of(block.t.vertex_faces, block.mesh.F, replacements_among(block.vertex_ids, last)))
              if (block.owned_vertices[u]) candidates.push_back(block.vertex_ids[u]);
            if (!candidates.empty()) test_block(block, &candidates, all, pinned, s.noise.sigma * s.l, z, threads, finds);
          }
          // A vertex not moved before still has the file's row in the block.
          for (size_t i = before; i < finds.size(); ++i)
            if (const int v = finds[i].vertex; !original.count(v)) {
              const auto at = std::lower_bound(block.vertex_ids.begin(), block.vertex_ids.end(), v) - block.vertex_ids.begin();
              firsts.push_back({v, block.mesh.V.row(at).transpose()});
            }
        });
      }
      share_finds(finds, comm, found);
      std::vector<Replacement> rows;
      share_finds(firsts, comm, rows);
      for (const Replacement& r : rows) original.emplace(r.vertex, r.position);
    });
    // The models measure the mesh they are given, the replaced one (as in core): the own
    // edges at a replaced vertex leave the sum with their lengths before and enter it with
    // their lengths after (mean_edge_length_after); the kept blocks take every replacement.
    if (!s.outliers.empty()) {
      // `original`: the moved vertices' rows in the file (the blocks may hold replaced rows already).
      Positions ends(2, 3);
      const auto is_moved = [&](int v) { return original.count(v) > 0; };
      util::ExactSum change;
      for (int b : mine)
        visit(b, false, [&](Block& block) {
          take_replacements(block, s.outliers);
          for (int e = 0; e < block.t.num_edges; ++e) {
            const auto [a, c] = block.t.edge_vertices[e];
            const int ga = block.vertex_ids[a], gc = block.vertex_ids[c];
            if (!block.owned_edges[e] || (!is_moved(ga) && !is_moved(gc))) continue;
            // The length as the first visit summed it: the difference of two position rows.
            for (const auto [row, local, v] : {std::array{0, a, ga}, std::array{1, c, gc}}) {
              if (const auto it = original.find(v); it != original.end()) ends.row(row) = it->second.transpose();
              else ends.row(row) = block.mesh.V.row(local);
            }
            change.add(-(ends.row(0) - ends.row(1)).norm());
            change.add((block.mesh.V.row(a) - block.mesh.V.row(c)).norm());
          }
        });
      comm.sum(change);
      lengths.add(change);
      s.l = lengths.value() / static_cast<double>(counts[0]);
    }
  }
  s.scattered = reorder::worth_reordering_counted(counts[1], counts[0]);
  return s;
}

}  // namespace mrfmesh::block
