// The default denoiser in blocks with halos (mrfmesh/blocked.h).
#include "mrfmesh/blocked.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "block/block_store.h"
#include "block/blocked_denoise.h"
#include "block/communicator.h"
#include "block/blocked_low_pass.h"
#include "block/blocks.h"
#include "block/file_blocks.h"
#include "block/write_parts.h"
#include "io/ply_stream.h"
#include "mesh/local_fit.h"
#include "mesh/noise_samples.h"
#include "mesh/outliers.h"
#include "mesh/reorder.h"
#include "mrfmesh/errors.h"
#include "solve/normal_rounds.h"
#include "solve/ordered.h"
#include "util/exact_sum.h"
#include "util/threads.h"

namespace mrfmesh {
namespace {

using block::Block;
using solve::NormalRoundsPart;

// More blocks than this is no request a mesh of 2^31 vertices could need.
constexpr int kMaxBlocks = 1 << 20;

// Rings of the noise estimate's halo: a fit reads the closed two-ring and its faces.
constexpr int kNoiseHalo = 3;
// At most this many vertices per block of the noise estimate: its blocks are cut while the
// whole mesh's faces and adjacency are held, the peak of a run from a file (at 20M vertices
// a block of the rounds' size would add 450 MB to it). The samples do not depend on the blocks.
constexpr int kNoiseBlockVertices = 1 << 18;

// Rings of the low-pass's halo at least: one lambda|mu pair per batch and the risk's normals
// (block/blocked_low_pass.h). The normal field's halo is wider, and the low-pass takes it.
constexpr int kLowPassHalo = 3;

// Every edge once, as (lower, higher) in increasing order: the order of build_topology's
// edges, so the running count is the edge's index there.
template <class Visit>
void for_each_edge(const Csr& vf, const Triangles& F, int num_vertices, Visit&& visit) {
  std::vector<int> around;
  for (int v = 0; v < num_vertices; ++v) {
    block::sorted_neighbours(vf, F, v, around);
    for (int u : around)
      if (u > v) visit(v, u);
  }
}

std::uint64_t edge_key(int a, int b) {
  return (std::uint64_t{static_cast<std::uint32_t>(std::min(a, b))} << 32) | static_cast<std::uint32_t>(std::max(a, b));
}

int edge_end(std::uint64_t key, int which) { return static_cast<int>(which == 0 ? key >> 32 : key & 0xffffffffu); }

// The blocks of the normal field, all in memory or one at a time with the rest on disk
// (block_store.h): the Parts of solve::run_normal_rounds.
class BlockParts {
 public:
  // `V`: the whole mesh's positions; `extract(b, V)`: block b with its halo at positions V
  // (extract_block's).
  BlockParts(Positions V, const std::vector<int>& owner, int count, const std::function<Block(int, const Positions&)>& extract,
             const std::vector<int>& pinned, const NormalMrfOptions& o, int threads, double l, const std::string& scratch,
             BlockedReport& report, block::Communicator& comm)
      : o_(o), threads_(threads), l_(l), V_(std::move(V)), report_(report), comm_(comm) {
    if (!scratch.empty()) store_.emplace(scratch);
    halo_from_.resize(comm_.size());
    slots_.resize(count);
    for (int b = 0; b < count; ++b) {
      if (block::rank_of_block(b, count, comm_.size()) != comm_.rank()) continue;
      mine_.push_back(b);
      auto block = std::make_unique<Block>(extract(b, V_));
      // Per vertex held: pinned or not, owned by the block, or owned by another rank (then its
      // row comes from there between rounds).
      std::vector<std::uint8_t> movable(block->vertex_ids.size(), 1);
      for (size_t i = 0; i < block->vertex_ids.size(); ++i) {
        const int v = block->vertex_ids[i];
        movable[i] = !std::binary_search(pinned.begin(), pinned.end(), v);
        if (block->owned_vertices[i] && comm_.size() > 1) my_vertices_.push_back(v);  // only sent to other ranks
        if (const int r = block::rank_of_block(owner[v], count, comm_.size()); r != comm_.rank()) halo_from_[r].push_back(v);
      }
      report_.part_vertices += static_cast<long long>(block->vertex_ids.size());
      report_.largest_part = std::max(report_.largest_part, static_cast<long long>(block->vertex_ids.size()));
      Slot& s = slots_[b];
      if (store_) {
        store_->save_static(*block, movable);
      } else {
        s.block = std::move(block);
        s.part = std::make_unique<NormalRoundsPart>(s.block->mesh, s.block->t, s.block->ownership(), std::move(movable), o_,
                                                    threads_, l_);
      }
    }
  }

  // Between rounds each rank receives the rows of its halo from their owners: the ids
  // once, here (a vertex in several of this rank's blocks once).
  void setup_halo_exchange() {
    for (auto& ids : halo_from_) {
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    }
    comm_.exchange(halo_from_, halo_to_);
  }

  template <class Step>
  void each(Step&& step) {
    for (int b : mine_) {
      NormalRoundsPart& p = acquire(b);
      step(p);
      release(b);
    }
  }

  void combine(util::ExactSum& x) { comm_.sum(x); }
  void combine(normal_field::MedianHistogram& h) { comm_.sum(h.counts); }
  void combine(solve::RoundSums& s) {
    for (util::ExactSum* x : {&s.energy, &s.move, &s.residual, &s.area}) comm_.sum(*x);
    std::vector<long long> ridges{s.ridge_edges};
    comm_.sum(ridges);
    s.ridge_edges = ridges[0];
  }

  void refine(const normal_field::MedianBucket& where, normal_field::MedianHistogram& hist) {
    for (int b : mine_) {
      if (store_) solve::refine_values(store_->load_values(b), where, hist);
      else slots_[b].part->refine(where, hist);
    }
    comm_.sum(hist.counts);
  }

  void collect(const normal_field::MedianBucket& where, std::vector<double>& out) {
    std::vector<double> mine;
    for (int b : mine_) {
      if (store_) solve::collect_values(store_->load_values(b), where, mine);
      else slots_[b].part->collect(where, mine);
    }
    comm_.gather(mine);
    out.insert(out.end(), mine.begin(), mine.end());
  }

  // The round's result: every block's own rows into the whole mesh's positions (on disk
  // each block published them when it was put away after the vertex step); every block
  // takes its halo's rows from their owners when it is next visited.
  void end_round() { publish(); }

  // `everything`: every rank gets every row (the end of the run: the whole result),
  // else only the rows of its halos (between rounds).
  void publish(bool everything = false) {
    publish_own();
    if (comm_.size() > 1 && !everything) {
      std::vector<std::vector<double>> out(comm_.size()), in;
      for (int r = 0; r < comm_.size(); ++r)
        for (int v : halo_to_[r]) out[r].insert(out[r].end(), {V_(v, 0), V_(v, 1), V_(v, 2)});
      comm_.exchange(out, in);
      for (int r = 0; r < comm_.size(); ++r)
        for (size_t i = 0; i < halo_from_[r].size(); ++i)
          for (int k = 0; k < 3; ++k) V_(halo_from_[r][i], k) = in[r][3 * i + k];
    } else if (comm_.size() > 1) {
      // The other ranks' vertices: every rank sends the rows it owns.
      std::vector<int> ids = my_vertices_;
      std::vector<double> rows(3 * ids.size());
      for (size_t i = 0; i < ids.size(); ++i)
        for (int k = 0; k < 3; ++k) rows[3 * i + k] = V_(ids[i], k);
      comm_.share_rows(ids, rows);
      for (size_t i = 0; i < ids.size(); ++i)
        for (int k = 0; k < 3; ++k) V_(ids[i], k) = rows[3 * i + k];
    }
    for (int b : mine_) slots_[b].refreshed = false;
  }

  // The labels of every block's own edges (of all ranks), by their ends' global indices.
  template <class Visit>
  void owned_labels(Visit&& visit) {
    std::vector<double> triples;  // (a, b, label): indices below 2^31 are exact in a double
    for (int b : mine_) {
      NormalRoundsPart& p = acquire(b);
      const Block& block = *slots_[b].block;
      for (int e = 0; e < block.t.num_edges; ++e)
        if (block.owned_edges[e])
          triples.insert(triples.end(), {static_cast<double>(block.vertex_ids[block.t.edge_vertices[e][0]]),
                                         static_cast<double>(block.vertex_ids[block.t.edge_vertices[e][1]]), p.labels()[e]});
      release(b, false);
    }
    comm_.gather(triples);
    for (size_t i = 0; i + 2 < triples.size(); i += 3)
      visit(static_cast<int>(triples[i]), static_cast<int>(triples[i + 1]), triples[i + 2]);
  }

  // The rows of this process's own blocks into the whole mesh's positions (on disk each
  // block published them when it was put away). Alone at the end of a result written in
  // parts (write_parts.h): the other rows are not needed there.
  void publish_own() {
    if (!store_)
      for (int b : mine_) publish_rows(slots_[b], slots_[b].part->positions());
  }

  Positions& positions() { return V_; }
  /// The vertices this process's blocks own (filled when there are several processes),
  /// handed over at the end of the run.
  std::vector<int> take_own_vertices() { return std::move(my_vertices_); }
  std::uint64_t bytes_written() const { return store_ ? store_->bytes_written() : 0; }
  std::uint64_t bytes_read() const { return store_ ? store_->bytes_read() : 0; }

 private:
  struct Slot {
    std::unique_ptr<Block> block;
    std::unique_ptr<NormalRoundsPart> part;
    bool started = false;         // has live state on disk
    bool refreshed = true;        // its halo rows are those of the last published round
    bool moved = true;            // its positions changed since they were last saved
  };

  void publish_rows(const Slot& s, const Positions& P) {
    const Block& block = *s.block;
    for (size_t i = 0; i < block.vertex_ids.size(); ++i)
      if (block.owned_vertices[i]) V_.row(block.vertex_ids[i]) = P.row(static_cast<Eigen::Index>(i));
  }

  NormalRoundsPart& acquire(int b) {
    Slot& s = slots_[b];
    if (store_) {
      s.block = std::make_unique<Block>();
      std::vector<std::uint8_t> movable;
      store_->load_static(b, *s.block, movable);
      s.part = std::make_unique<NormalRoundsPart>(s.block->mesh, s.block->t, s.block->ownership(), std::move(movable), o_,
                                                  threads_, l_);
      if (s.started) s.part->resume(store_->load_live(b));
    }
    if (!s.refreshed) {
      Positions& P = s.part->positions();
      for (size_t i = 0; i < s.block->vertex_ids.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = V_.row(s.block->vertex_ids[i]);
      s.refreshed = true;
      s.moved = true;
    }
    return *s.part;
  }

  // Puts a block away after a step (on disk: its state saved, its memory freed); `changed`
  // false after a visit that only read it.
  void release(int b, bool changed = true) {
    Slot& s = slots_[b];
    if (!store_) return;
    if (!changed) {
      s.part.reset();
      s.block.reset();
      return;
    }
    if (s.part->after_fit()) {
      publish_rows(s, s.part->positions());
      s.moved = true;
    }
    store_->save_values(b, s.part->counted_values());
    store_->save_live(b, s.part->suspend(), s.moved || !s.started);
    s.moved = false;
    s.started = true;
    s.part.reset();
    s.block.reset();
  }

  const NormalMrfOptions& o_;
  int threads_;
  double l_;
  Positions V_;  // the whole mesh's positions as of the last published round
  BlockedReport& report_;
  block::Communicator& comm_;
  std::optional<block::BlockStore> store_;
  std::vector<Slot> slots_;
  std::vector<int> mine_;         // the blocks this process holds
  std::vector<int> my_vertices_;  // the vertices they own
  // The halo exchange: halo_from_[r], the vertices of this rank's blocks that rank r owns;
  // halo_to_[r], the vertices of this rank that rank r's blocks hold.
  std::vector<std::vector<int>> halo_from_, halo_to_;
};

// Blocks for a budget of `memory` bytes per block with its halo: 1 without a budget. A
// Morton block of B vertices on a surface holds about B + c H sqrt(B) with its halo of H
// rings; measured on the 1M cube, c = 3.7 in 4 blocks (1.60 vertices held per vertex) and
// 5.6 in 5 (2.02): the blocks are not square, and the worst case is taken, c = 6. B is the
// root of B + c H sqrt(B) = memory / kBlockBytesPerVertex, but at least (c H)^2: below that
// the halo is larger than the block, and smaller blocks only hold more of their neighbours
// (on fandisk, 6475 vertices, a 2 MB budget asked for 500 blocks, each the whole mesh).
int block_count(const BlockedOptions& b, int num_vertices, int halo) {
  if (b.blocks > 0) return b.blocks;
  if (b.memory == 0) return 1;
  const double held = static_cast<double>(b.memory) / kBlockBytesPerVertex;
  const double h = 3.0 * halo;  // sqrt(B) = -cH/2 + sqrt((cH/2)^2 + held), c = 6
  const double root = -h + std::sqrt(h * h + held);
  const double own = std::max(root * root, 4 * h * h);
  return std::max(1, static_cast<int>(std::min(std::ceil(num_vertices / own), static_cast<double>(kMaxBlocks))));
}

// The mean edge length (solve::unit_length): every edge once (each_edge(visit) calls
// visit(a, b) per edge), summed exactly.
// Its exact sum and edge count into sum and edges (mean_edge_length_after).
template <class EachEdge>
double mean_edge_length(const Mesh& mesh, EachEdge&& each_edge, util::ExactSum& sum, long long& edges) {
  sum = util::ExactSum();
  edges = 0;
  each_edge([&](int a, int b) {
    sum.add((mesh.V.row(a) - mesh.V.row(b)).norm());
    ++edges;
  });
  const double l = sum.value() / static_cast<double>(std::max(1LL, edges));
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
NoiseEstimate shared_noise(std::vector<double>& rms, std::vector<int>& dofs, int n, block::Communicator& comm) {
  comm.max(rms);
  comm.max(dofs);
  return noise_from_samples(rms, dofs, n);
}

// The noise estimate (estimate_noise) in blocks of the caller's mesh with 3-ring halos.
NoiseEstimate blocked_noise(const Mesh& mesh, const Csr& vf, int count, int threads, block::Communicator& comm, double l) {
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

// The replacements (sorted by vertex) into the rows of the block's vertices they move.
void take_replacements(Block& block, const std::vector<outliers::Replacement>& all) {
  for (const outliers::Replacement& r : all) {
    const auto it = std::lower_bound(block.vertex_ids.begin(), block.vertex_ids.end(), r.vertex);
    if (it != block.vertex_ids.end() && *it == r.vertex) block.mesh.V.row(it - block.vertex_ids.begin()) = r.position.transpose();
  }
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
void share_finds(const std::vector<outliers::Replacement>& mine, block::Communicator& comm,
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
                                                    block::Communicator& comm, double l, double sigma,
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

// What the rounds in blocks start from, measured on the whole mesh's faces and adjacency
// (a run from a file holds them only for this): the block count, the mean edge length, the
// noise and the order the rounds run in. each_edge(visit): every edge once, in the order of
// build_topology's edges (the run in memory lists them once; a run from a file enumerates
// them from the adjacency, having no room for the list). A run from a file measures the same
// on its blocks (start_from_file_blocks).
struct Start {
  int count = 1;
  double l = 0;
  NoiseEstimate noise;
  std::vector<outliers::Replacement> outliers;  // step 0 (outliers.h), in the caller's numbering
  bool scattered = false;        // worth_reordering: the models run in breadth-first order
  std::vector<int> order, rank;  // breadth-first order and its inverse (start_in_blocks); empty: the file's order
};

// The rounds' halo (halo_rings: what a round of the normal field reaches; its rounds and
// sweeps do not depend on the measured noise), or the request's.
int rounds_halo(const BlockedOptions& bo, const DenoiseOptions& o) {
  return bo.halo > 0 ? bo.halo : block::halo_rings(o.normal_field);
}

// The block count of a request (block_count), after its checks.
int blocks_for(const BlockedOptions& bo, const DenoiseOptions& o, int n) {
  if (bo.blocks < 0) throw UsageError("the number of blocks must be >= 0 (0 = from the memory budget)");
  if (bo.blocks > kMaxBlocks) throw UsageError("the number of blocks must be at most " + std::to_string(kMaxBlocks));
  if (bo.halo < 0) throw UsageError("the halo must be >= 0 rings (0 = what the rounds need)");
  return std::min(block_count(bo, n, rounds_halo(bo, o)), kMaxBlocks);
}

template <class EachEdge>
Start start_in_blocks(const Mesh& mesh, const Csr& vf, EachEdge&& each_edge, const DenoiseOptions& o,
                      const BlockedOptions& bo, int threads, block::Communicator& comm) {
  Start s;
  const int n = mesh.num_vertices();
  s.count = blocks_for(bo, o, n);
  util::ExactSum lengths;
  long long edges = 0;
  s.l = mean_edge_length(mesh, each_edge, lengths, edges);
  const int measuring_blocks = std::max(s.count, (n + kNoiseBlockVertices - 1) / kNoiseBlockVertices);
  s.noise = blocked_noise(mesh, vf, measuring_blocks, threads, comm, s.l);
  if (!(s.noise.sigma > 0)) return s;
  if (o.replace_outliers) {
    std::vector<int> pinned = o.pinned;
    std::sort(pinned.begin(), pinned.end());
    s.outliers = blocked_outliers(mesh, vf, measuring_blocks, threads, comm, s.l, s.noise.sigma, pinned);
    // The models measure the mesh they are given, the replaced one (as in core).
    if (!s.outliers.empty()) s.l = mean_edge_length_after(mesh, vf, edges, lengths, s.outliers);
  }
  // Breadth-first when the file's order is scattered (as reorder::Reordered decides for denoise:
  // from the file order's spans and n alone).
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

// A length for the cells FileBlocks finds a block's region in (any positive length gives the
// same blocks; a region too small is widened): the mean edge length of the file's first faces,
// counted once per face.
double cell_length(const io::PlyLayout& in, const Positions& V) {
  double sum = 0;
  long long count = 0;
  io::for_each_ply_face_chunk(in, [&](int, const int* c, int faces) {
    for (int i = 0; i < 3 * faces; i += 3)
      for (int k = 0; k < 3; ++k) {
        sum += (V.row(c[i + k]) - V.row(c[i + (k + 1) % 3])).norm();
        ++count;
      }
  }, 1 << 16, 0, static_cast<int>(std::min<std::int64_t>(in.num_faces, 1 << 16)));
  const double l = count > 0 ? sum / static_cast<double>(count) : 0.0;
  if (l > 0 && std::isfinite(l)) return l;
  const double extent = V.rows() > 0 ? (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm() : 0.0;
  return extent > 0 ? extent / std::sqrt(static_cast<double>(V.rows())) : 1.0;
}

// start_in_blocks for a run from the file, measured on the rounds' blocks of this process, cut
// out of the file, instead of the whole mesh's faces and adjacency: read_mesh's checks on
// every block's region (FileBlocks::extract), the mean edge length and the order's spans over
// the blocks' own edges, the noise's fits and step 0's tests on their own vertices, each pass's
// candidates from the two-rings in the blocks. The same numbers as start_in_blocks: every sum
// is exact and every fit and test runs on a block's topology, which orders each neighbourhood
// as the whole mesh's (blocks.h); the halo (82 rings) holds the three rings they read. V: the
// whole mesh's positions; `kept`: room for this process's blocks when they stay in memory
// (null: every visit cuts its block again); they leave with step 0's replacements in their
// positions.
Start start_from_file_blocks(block::FileBlocks& source, const Positions& V, const std::vector<int>& owner, int count, int halo,
                             const DenoiseOptions& o, int threads, block::Communicator& comm,
                             std::vector<std::optional<Block>>* kept) {
  using outliers::Replacement;
  Start s;
  s.count = count;
  const int n = static_cast<int>(V.rows());
  std::vector<int> mine;
  for (int b = 0; b < count; ++b)
    if (block::rank_of_block(b, count, comm.size()) == comm.rank()) mine.push_back(b);
  const auto visit = [&](int b, bool check, auto&& step) {
    if (kept && (*kept)[b]) return step(*(*kept)[b]);
    Block block = source.extract(b, halo, V, check);
    step(block);
    if (kept) (*kept)[b] = std::move(block);
  };

  // The checks, the edges' lengths and spans. A fault any process finds stops all of them.
  util::ExactSum lengths;
  std::vector<long long> counts{0, 0};  // own edges, and those spanning at most scattered_span
  const double within = reorder::scattered_span(n);
  std::string error;
  try {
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
  } catch (const NotRunnableFromFile& e) {
    error = std::string("N") + e.what();
  } catch (const InputError& e) {
    error = std::string("I") + e.what();
  }
  comm.agree(error);
  if (!error.empty() && error[0] == 'N') throw NotRunnableFromFile(error.substr(1));
  if (!error.empty()) throw InputError(error.substr(1));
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
    // The next pass's candidates: the own vertices within two rings of a moved one, in every
    // block (an own vertex's two-ring lies in its block).
    const auto next = [&](const std::vector<Replacement>& now) {
      std::vector<double> near;  // vertex numbers, exact in a double
      for (int b : mine)
        visit(b, false, [&](const Block& block) {
          std::vector<Replacement> here;  // in local numbers
          for (const Replacement& r : now) {
            const auto it = std::lower_bound(block.vertex_ids.begin(), block.vertex_ids.end(), r.vertex);
            if (it != block.vertex_ids.end() && *it == r.vertex) here.push_back({static_cast<int>(it - block.vertex_ids.begin()), r.position});
          }
          for (int u : outliers::two_rings_of(block.t.vertex_faces, block.mesh.F, here))
            if (block.owned_vertices[u]) near.push_back(block.vertex_ids[u]);
        });
      comm.gather(near);
      std::vector<int> out(near.begin(), near.end());
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      return out;
    };
    s.outliers = outliers::run_passes(next, [&](const std::vector<int>* candidates, const std::vector<Replacement>& all,
                                                std::vector<Replacement>& found) {
      std::vector<char> busy(count, candidates == nullptr);
      if (candidates)
        for (int c : *candidates) busy[owner[c]] = 1;
      std::vector<Replacement> finds;
      for (int b : mine)
        if (busy[b]) visit(b, false, [&](Block& block) { test_block(block, candidates, all, pinned, s.noise.sigma * s.l, z, threads, finds); });
      share_finds(finds, comm, found);
    });
    // The models measure the mesh they are given, the replaced one (as in core): the own
    // edges at a replaced vertex leave the sum with their lengths before and enter it with
    // their lengths after (mean_edge_length_after); the kept blocks take every replacement.
    if (!s.outliers.empty()) {
      std::vector<int> moved;
      for (const Replacement& r : s.outliers) moved.push_back(r.vertex);
      const auto is_moved = [&](int v) { return std::binary_search(moved.begin(), moved.end(), v); };
      util::ExactSum change;
      for (int b : mine)
        visit(b, false, [&](Block& block) {
          take_replacements(block, s.outliers);
          for (int e = 0; e < block.t.num_edges; ++e) {
            const auto [a, c] = block.t.edge_vertices[e];
            const int ga = block.vertex_ids[a], gc = block.vertex_ids[c];
            if (!block.owned_edges[e] || (!is_moved(ga) && !is_moved(gc))) continue;
            change.add(-(V.row(ga) - V.row(gc)).norm());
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

// The normal field's rounds on `parts`. At the end every process holds the whole result, or
// with `own_rows_only` only the rows of its own vertices (they are written in parts).
NormalMrfResult run_rounds(BlockParts& parts, const NormalMrfOptions& nf, int vertices, long long faces, double l,
                           bool own_rows_only = false) {
  parts.setup_halo_exchange();
  NormalMrfResult r = solve::run_normal_rounds(parts, nf, {vertices, faces}, l);
  if (own_rows_only)
    parts.publish_own();
  else
    parts.publish(true);
  return r;
}

}  // namespace

namespace block {

DenoiseResult denoise_in_blocks(const Mesh& mesh, const DenoiseOptions& o, const BlockedOptions& bo, BlockedReport* out,
                                Communicator& comm) {
  const util::AdaptiveThreads adaptive(o.threads);
  const int threads = solve::validate_denoise(o, mesh.num_vertices());
  BlockedReport report;
  const int n = mesh.num_vertices();
  // A non-manifold or inconsistently oriented mesh is refused here, as build_topology would
  // refuse it, before any block is built.
  const Csr vf = block::checked_vertex_faces(mesh.F, n);
  // The edges of the caller's mesh in build_topology's order (by their ends), listed once: the
  // mean edge length, the median spans of the order decision and the labels' numbers.
  std::vector<std::uint64_t> edges;
  for_each_edge(vf, mesh.F, n, [&](int a, int b) { edges.push_back(edge_key(a, b)); });
  const auto each_edge = [&](auto&& visit) {
    for (std::uint64_t key : edges) visit(edge_end(key, 0), edge_end(key, 1));
  };
  const Start start = start_in_blocks(mesh, vf, each_edge, o, bo, threads, comm);
  DenoiseResult r;
  r.noise = start.noise;
  if (!(r.noise.sigma > 0)) {
    r.V = mesh.V;
    r.labels.assign(edges.size(), 1.0);
    if (out) *out = report;
    return r;
  }
  // Step 0's replacements: the models take them as the input (as denoise does).
  r.outliers = static_cast<int>(start.outliers.size());
  std::optional<Mesh> replaced;
  if (!start.outliers.empty()) {
    replaced.emplace(mesh);
    outliers::apply(start.outliers, replaced->V);
  }
  const Mesh& input = replaced ? *replaced : mesh;
  const bool reordered = !start.order.empty();
  std::optional<Mesh> permuted;
  std::optional<Csr> permuted_vf;
  if (reordered) {
    permuted = reorder::permuted(input, start.order, start.rank);
    permuted_vf = block::checked_vertex_faces(permuted->F, n);
  }
  const Mesh& P = reordered ? *permuted : input;
  const Csr& pvf = reordered ? *permuted_vf : vf;
  std::vector<int> pinned;
  for (int v : o.pinned) pinned.push_back(reordered ? start.rank[v] : v);
  std::sort(pinned.begin(), pinned.end());

  NormalMrfOptions nf = solve::default_normal_field(o, r, threads, n);
  nf.pinned.clear();
  const std::vector<int> owner = block::morton_blocks(P.V, start.count);
  ExtractScratch ex;
  const int halo = bo.halo > 0 ? bo.halo : block::halo_rings(nf);
  report.blocks = start.count;
  report.halo = halo;
  {
    BlockParts parts(P.V, owner, start.count, [&](int b, const Positions&) { return block::extract_block(P, pvf, owner, b, halo, ex); },
                     pinned, nf, threads, start.l, bo.scratch, report, comm);
    r.normal_field = run_rounds(parts, nf, n, P.F.rows(), start.l);
    // Labels per edge of the caller's topology: its edges in key order.
    r.normal_field.labels.assign(edges.size(), 1.0);
    parts.owned_labels([&](int a, int b, double label) {
      const int ca = reordered ? start.order[a] : a, cb = reordered ? start.order[b] : b;
      const auto it = std::lower_bound(edges.begin(), edges.end(), edge_key(ca, cb));
      r.normal_field.labels[it - edges.begin()] = label;
    });
    Positions& V = parts.positions();
    if (reordered) {
      r.normal_field.V.resize(n, 3);
      for (int i = 0; i < n; ++i) r.normal_field.V.row(start.order[i]) = V.row(i);
    } else {
      r.normal_field.V = std::move(V);
    }
    report.bytes_written = parts.bytes_written();
    report.bytes_read = parts.bytes_read();
  }
  if (!solve::accept_normal_field(o, r)) {
    // The smooth model, in the same blocks (block/blocked_low_pass.h).
    const LowPassOptions lp = solve::default_low_pass(o, r, threads, n);
    const int lhalo = std::max(halo, kLowPassHalo);
    const LowPassBlocks lb{n, start.count, &owner, lhalo, [&](int b) { return block::extract_block(P, pvf, owner, b, lhalo, ex); },
                           pinned, start.l, bo.scratch, {}};
    LowPassResult low = low_pass_in_blocks(lb, lp, comm, true, nullptr, report);
    if (reordered) {
      Positions V(n, 3);
      for (int i = 0; i < n; ++i) V.row(start.order[i]) = low.V.row(i);
      low.V = std::move(V);
    }
    solve::take_low_pass(std::move(low), static_cast<long long>(edges.size()), r);
  }
  if (out) *out = report;
  return r;
}

DenoiseResult denoise_file_in_blocks(const io::PlyLayout& in, const std::string& output, const DenoiseOptions& o,
                                     const BlockedOptions& bo, BlockedReport* out, Communicator& comm) {
  const util::AdaptiveThreads adaptive(o.threads);
  const int n = in.num_vertices;
  const int threads = solve::validate_denoise(o, n);
  BlockedReport report;
  report.from_file = true;

  // The whole mesh's positions and the block of every vertex are all this run holds over the
  // whole mesh: the checks, the noise, step 0 and the order are measured on the rounds'
  // blocks, cut out of the file (start_from_file_blocks).
  Positions V = io::read_ply_positions(in);
  const int count = blocks_for(bo, o, n);
  const int halo = rounds_halo(bo, o);
  const std::vector<int> owner = block::morton_blocks(V, count);
  std::optional<FileBlocks> source(std::in_place, in, V, owner, halo * cell_length(in, V));
  std::vector<std::optional<Block>> kept(bo.scratch.empty() ? count : 0);  // the blocks, when they stay in memory
  const Start start = start_from_file_blocks(*source, V, owner, count, halo, o, threads, comm, kept.empty() ? nullptr : &kept);
  DenoiseResult r;
  r.noise = start.noise;
  r.outliers = static_cast<int>(start.outliers.size());
  outliers::apply(start.outliers, V);  // step 0: the models take the replaced positions as the input
  if (!(r.noise.sigma > 0)) {
    if (comm.rank() == 0) io::write_ply_streamed(output, V, in);
    r.V = std::move(V);
    if (out) *out = report;
    return r;
  }
  if (start.scattered)
    throw NotRunnableFromFile(in.path + ": the vertex order is scattered (its median edge span is above 2 sqrt(#V), and "
                              "the default reorders such a mesh), and a run from the file keeps the file's order");
  std::vector<int> pinned = o.pinned;
  std::sort(pinned.begin(), pinned.end());
  NormalMrfOptions nf = solve::default_normal_field(o, r, threads, n);
  nf.pinned.clear();
  report.blocks = start.count;
  report.halo = halo;
  std::vector<int> own;  // this process's vertices, when there are several
  {
    BlockParts parts(std::move(V), owner, start.count,
                     [&](int b, const Positions& at) {
                       if (kept.empty() || !kept[b]) return source->extract(b, halo, at);
                       Block block = std::move(*kept[b]);  // cut while measuring, with step 0's rows
                       kept[b].reset();
                       return block;
                     },
                     pinned, nf, threads, start.l, bo.scratch, report, comm);
    report.face_passes = source->face_passes();
    // Over several processes each writes its own rows of the result (write_parts.h).
    r.normal_field = run_rounds(parts, nf, n, in.num_faces, start.l, comm.size() > 1);
    r.normal_field.V = std::move(parts.positions());
    own = parts.take_own_vertices();
    report.bytes_written = parts.bytes_written();
    report.bytes_read = parts.bytes_read();
  }
  if (solve::accept_normal_field(o, r)) {
    if (comm.size() > 1)
      write_ply_in_parts(output, r.V, std::move(own), in, comm);  // r.V: valid on this rank's vertices only
    else
      io::write_ply_streamed(output, r.V, in);
  } else {
    // The smooth model in the same blocks (block/blocked_low_pass.h), cut out of the file at
    // its positions; those and the cutting's arrays are freed once every block is cut.
    const LowPassOptions lp = solve::default_low_pass(o, r, threads, n);
    std::optional<Positions> X0(io::read_ply_positions(in));
    outliers::apply(start.outliers, *X0);
    const int lhalo = std::max(halo, kLowPassHalo);
    const LowPassBlocks lb{n, start.count, &owner, lhalo, [&](int b) { return source->extract(b, lhalo, *X0); }, pinned,
                           start.l, bo.scratch, [&] {
                             report.face_passes = source->face_passes();
                             source.reset();
                             X0.reset();
                           }};
    LowPassResult low = low_pass_in_blocks(lb, lp, comm, false, &own, report);
    solve::take_low_pass(std::move(low), 0, r);
    if (comm.size() > 1) write_ply_in_parts(output, r.V, std::move(own), in, comm);
    else io::write_ply_streamed(output, r.V, in);
  }
  r.labels.clear();
  if (out) *out = report;
  return r;
}

}  // namespace block

DenoiseResult denoise_in_blocks(const Mesh& mesh, const DenoiseOptions& o, const BlockedOptions& blocks, BlockedReport* report) {
  block::Communicator one_process;
  return block::denoise_in_blocks(mesh, o, blocks, report, one_process);
}

DenoiseResult denoise_file_in_blocks(const std::string& input, const std::string& output, const DenoiseOptions& o,
                                     const BlockedOptions& blocks, BlockedReport* report) {
  std::string why;
  const std::optional<io::PlyLayout> layout = io::streamable_ply(input, &why);
  if (!layout) throw NotRunnableFromFile(input + ": cannot be read by offsets (" + why + ")");
  block::Communicator one_process;
  return block::denoise_file_in_blocks(*layout, output, o, blocks, report, one_process);
}

}  // namespace mrfmesh
