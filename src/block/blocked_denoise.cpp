// The default denoiser in blocks with halos (mrfmesh/blocked.h).
#include "mrfmesh/blocked.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <utility>

#include "block/block_store.h"
#include "block/blocked_denoise.h"
#include "block/communicator.h"
#include "block/blocked_low_pass.h"
#include "block/blocks.h"
#include "block/file_blocks.h"
#include "block/held_rows.h"
#include "block/measure_blocks.h"
#include "block/write_parts.h"
#include "io/ply_stream.h"
#include "mesh/outliers.h"
#include "mesh/reorder.h"
#include "mrfmesh/errors.h"
#include "solve/normal_rounds.h"
#include "solve/ordered.h"
#include "util/exact_sum.h"
#include "util/sorted.h"
#include "util/threads.h"

namespace mrfmesh {
namespace {

using block::Block;
using block::HeldRows;
using block::CodeRanges;
using block::edge_key;
using block::for_each_edge;
using block::Start;
using solve::NormalRoundsPart;

// Rings of the low-pass's halo at least: one lambda|mu pair per batch and the risk's normals
// (block/blocked_low_pass.h). The normal field's halo is wider, and the low-pass takes it.
constexpr int kLowPassHalo = 3;

// The blocks of the normal field, all in memory or one at a time with the rest on disk
// (block_store.h): the Parts of solve::run_normal_rounds.
class BlockParts {
 public:
  // `V`: the positions the rounds start from, of every vertex, or (V.all false) none yet: then
  // `read_held` gives the rows of the vertices this process's blocks hold, once they are
  // cut. `extract(b)`: block b with its halo at those positions (extract_block's).
  BlockParts(int vertices, HeldRows V, const std::function<Positions(const std::vector<int>&)>& read_held, int count,
             const std::function<Block(int)>& extract, const std::vector<int>& pinned, const NormalMrfOptions& o, int threads,
             double l, const std::string& scratch, BlockedReport& report, block::Communicator& comm)
      : o_(o), threads_(threads), l_(l), V_(std::move(V)), read_held_(read_held), vertices_(vertices), report_(report),
        comm_(comm) {
    if (!scratch.empty()) store_.emplace(scratch);
    // On disk and without every vertex's row: a block's halo rows of this process's other
    // blocks come from the files they leave for it (Neighbour), and V_ holds only the rows
    // exchanged with other ranks.
    by_file_ = store_ && !V_.all;
    halo_from_.resize(comm_.size());
    slots_.resize(count);
    if (by_file_) {
      from_.resize(count);
      to_.resize(count);
    }
    for (int b = 0; b < count; ++b) {
      if (block::rank_of_block(b, count, comm_.size()) != comm_.rank()) continue;
      mine_.push_back(b);
      auto block = std::make_unique<Block>(extract(b));
      if (!V_.all && !by_file_) V_.ids.insert(V_.ids.end(), block->vertex_ids.begin(), block->vertex_ids.end());
      // Per vertex held: pinned or not, owned by the block, or owned by another rank (then its
      // row comes from there between rounds).
      std::vector<std::uint8_t> movable(block->vertex_ids.size(), 1);
      std::map<int, std::vector<int>> from;  // by_file_: the halo's vertices of this process's other blocks
      for (size_t i = 0; i < block->vertex_ids.size(); ++i) {
        const int v = block->vertex_ids[i];
        movable[i] = !std::binary_search(pinned.begin(), pinned.end(), v);
        if (block->owned_vertices[i] && comm_.size() > 1) my_vertices_.push_back(v);  // only sent to other ranks
        const int c = block->vertex_blocks[i];
        if (const int r = block::rank_of_block(c, count, comm_.size()); r != comm_.rank()) {
          halo_from_[r].push_back(v);
        } else if (by_file_ && c != b) {
          from[c].push_back(v);
        }
      }
      for (auto& [c, ids] : from) {
        to_[c].push_back(b);
        from_[b].push_back({c, std::move(ids)});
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
    if (!V_.all && !by_file_) hold(std::move(V_.ids));
    setup_halo_exchange();  // the last read of the input: the caller may drop its source
  }

 private:
  // Between rounds each rank receives the rows of its halo from their owners: the ids
  // once, here (a vertex in several of this rank's blocks once).
  void setup_halo_exchange() {
    for (auto& ids : halo_from_) {
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    }
    comm_.exchange(halo_from_, halo_to_);
    if (!by_file_) return;
    // The rows that cross ranks: this rank's halo from the others, its vertices they hold.
    std::vector<int> ids;
    for (const auto& list : {std::cref(halo_from_), std::cref(halo_to_)})
      for (const auto& part : list.get()) ids.insert(ids.end(), part.begin(), part.end());
    hold(std::move(ids));
  }

 public:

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
    for (util::ExactSum* x : {&s.energy, &s.move, &s.residual, &s.area, &s.creases.gain, &s.creases.square}) comm_.sum(*x);
    std::vector<long long> ridges{s.ridge_edges, s.ridge_vertices.ridge, s.ridge_vertices.curve, s.creases.vertices};
    comm_.sum(ridges);
    s.ridge_edges = ridges[0];
    s.ridge_vertices = {ridges[1], ridges[2]};
    s.creases.vertices = ridges[3];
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
        for (int v : halo_to_[r]) {
          const auto row = V_.row(v);
          out[r].insert(out[r].end(), {row(0), row(1), row(2)});
        }
      comm_.exchange(out, in);
      for (int r = 0; r < comm_.size(); ++r)
        for (size_t i = 0; i < halo_from_[r].size(); ++i)
          V_.row(halo_from_[r][i]) = Eigen::RowVector3d(in[r][3 * i], in[r][3 * i + 1], in[r][3 * i + 2]);
    } else if (comm_.size() > 1) {
      // The other ranks' vertices: every rank sends the rows it owns (V_ holds every vertex).
      std::vector<int> ids = my_vertices_;
      std::vector<double> rows(3 * ids.size());
      for (size_t i = 0; i < ids.size(); ++i)
        for (int k = 0; k < 3; ++k) rows[3 * i + k] = V_.rows(ids[i], k);
      comm_.share_rows(ids, rows);
      for (size_t i = 0; i < ids.size(); ++i)
        for (int k = 0; k < 3; ++k) V_.rows(ids[i], k) = rows[3 * i + k];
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

  HeldRows& positions() { return V_; }
  /// The rows of the vertices this process's blocks own (when there are several processes),
  /// taken at the end of the run.
  HeldRows take_own_rows() {
    if (!by_file_) {
      std::vector<int> ids = std::move(my_vertices_);
      std::sort(ids.begin(), ids.end());
      Positions rows(static_cast<Eigen::Index>(ids.size()), 3);
      for (size_t i = 0; i < ids.size(); ++i) rows.row(static_cast<Eigen::Index>(i)) = V_.row(ids[i]);
      return HeldRows::some(std::move(ids), std::move(rows));
    }
    // From the blocks' states, one block at a time: in one process every vertex's row.
    std::vector<int> ids;
    if (comm_.size() > 1) {
      ids = std::move(my_vertices_);
      std::sort(ids.begin(), ids.end());
    }
    HeldRows out = comm_.size() > 1 ? HeldRows::some(std::move(ids), {}) : HeldRows::every({});
    out.rows.resize(comm_.size() > 1 ? static_cast<Eigen::Index>(out.ids.size()) : vertices_, 3);
    for (int b : mine_) {
      const Positions& P = acquire(b).positions();
      const Block& block = *slots_[b].block;
      for (size_t i = 0; i < block.vertex_ids.size(); ++i)
        if (block.owned_vertices[i]) out.row(block.vertex_ids[i]) = P.row(static_cast<Eigen::Index>(i));
      release(b, false);
    }
    return out;
  }
  std::uint64_t bytes_written() const { return store_ ? store_->bytes_written() : 0; }
  std::uint64_t bytes_read() const { return store_ ? store_->bytes_read() : 0; }

 private:
  // A block of this process whose own rows another of its blocks holds: those vertices.
  struct Neighbour {
    int block;
    std::vector<int> ids;  // increasing
  };
  const Neighbour& neighbour(int b, int c) const {
    return *std::find_if(from_[b].begin(), from_[b].end(), [c](const Neighbour& x) { return x.block == c; });
  }

  struct Slot {
    std::unique_ptr<Block> block;
    std::unique_ptr<NormalRoundsPart> part;
    bool started = false;         // has live state on disk
    bool refreshed = true;        // its halo rows are those of the last published round
    bool moved = true;            // its positions changed since they were last saved
  };

  void publish_rows(const Slot& s, const Positions& P) {
    const Block& block = *s.block;
    if (!by_file_) {
      for (size_t i = 0; i < block.vertex_ids.size(); ++i)
        if (block.owned_vertices[i]) V_.row(block.vertex_ids[i]) = P.row(static_cast<Eigen::Index>(i));
      return;
    }
    // The rows other ranks take, and a file for each of this process's blocks that holds
    // some of this block's vertices.
    for (size_t i = 0; i < block.vertex_ids.size(); ++i)
      if (const int v = block.vertex_ids[i]; block.owned_vertices[i] && V_.holds(v)) V_.row(v) = P.row(static_cast<Eigen::Index>(i));
    for (int to : to_[block.id]) {
      const Neighbour& x = neighbour(to, block.id);
      std::vector<double> rows;
      rows.reserve(3 * x.ids.size());
      for (int v : x.ids) {
        const auto i = std::lower_bound(block.vertex_ids.begin(), block.vertex_ids.end(), v) - block.vertex_ids.begin();
        rows.insert(rows.end(), {P(i, 0), P(i, 1), P(i, 2)});
      }
      store_->save_doubles(to, "from" + std::to_string(block.id), rows);
    }
  }

  // The halo rows of block b: from the files of this process's blocks and from V_ (the
  // other ranks' vertices); its own rows are its state's.
  void refresh_from_files(int b, Positions& P) {
    const Block& block = *slots_[b].block;
    const auto local = [&](int v) { return std::lower_bound(block.vertex_ids.begin(), block.vertex_ids.end(), v) - block.vertex_ids.begin(); };
    for (const Neighbour& x : from_[b]) {
      const std::vector<double> rows = store_->load_doubles(b, "from" + std::to_string(x.block));
      for (size_t j = 0; j < x.ids.size(); ++j) P.row(local(x.ids[j])) = Eigen::RowVector3d(rows[3 * j], rows[3 * j + 1], rows[3 * j + 2]);
    }
    if (comm_.size() == 1) return;
    for (size_t i = 0; i < block.vertex_ids.size(); ++i)
      if (block::rank_of_block(block.vertex_blocks[i], static_cast<int>(slots_.size()), comm_.size()) != comm_.rank())
        P.row(static_cast<Eigen::Index>(i)) = V_.row(block.vertex_ids[i]);
  }


  // V_ becomes the rows of `ids` (any order, repeats allowed) at the input's positions.
  void hold(std::vector<int> ids) {
    util::sort_unique(ids);
    ids.shrink_to_fit();
    Positions rows = read_held_(ids);
    V_ = HeldRows::some(std::move(ids), std::move(rows));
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
      if (by_file_) refresh_from_files(b, P);
      else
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
  HeldRows V_;  // the positions of the held vertices as of the last published round
  std::function<Positions(const std::vector<int>&)> read_held_;
  bool by_file_ = false;  // on disk without every vertex's row (V_ holds the rows crossing ranks)
  std::vector<std::vector<Neighbour>> from_;  // by_file_: per block, the blocks its halo rows come from
  std::vector<std::vector<int>> to_;          // by_file_: per block, the blocks that take some of its rows
  int vertices_;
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

// The normal field's rounds on `parts`. At the end every process holds the whole result, or
// with `own_rows_only` only the rows of its own vertices (they are written in parts).
NormalMrfResult run_rounds(BlockParts& parts, const NormalMrfOptions& nf, int vertices, long long faces, double l,
                           bool own_rows_only = false) {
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
  const Start start = block::start_in_blocks(mesh, vf, edges, o, bo, threads, comm);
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
    BlockParts parts(n, HeldRows::every(P.V), {}, start.count, [&](int b) { return block::extract_block(P, pvf, owner, b, halo, ex); },
                     pinned, nf, threads, start.l, bo.scratch, report, comm);
    r.normal_field = run_rounds(parts, nf, n, P.F.rows(), start.l);
    // Labels per edge of the caller's topology: its edges in key order.
    r.normal_field.labels.assign(edges.size(), 1.0);
    parts.owned_labels([&](int a, int b, double label) {
      const int ca = reordered ? start.order[a] : a, cb = reordered ? start.order[b] : b;
      const auto it = std::lower_bound(edges.begin(), edges.end(), edge_key(ca, cb));
      r.normal_field.labels[it - edges.begin()] = label;
    });
    Positions& V = parts.positions().rows;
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
    const LowPassBlocks lb{n, start.count, lhalo, [&](int b) { return block::extract_block(P, pvf, owner, b, lhalo, ex); },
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
  const bool alone = comm.size() == 1;
  const std::uint64_t read_before = *in.bytes_read;

  // Nothing over the whole mesh is held on a rank of several, but one bit per vertex while a
  // block is cut: the blocks are code ranges (partition.h), cut out of the file
  // (file_blocks.h), and the checks, the noise, step 0 and the order are measured on them
  // (start_from_file_blocks). One process holds the positions of every vertex between rounds,
  // as it holds every block.
  const int count = block::blocks_for(bo, o, n);
  const int halo = block::rounds_halo(bo, o);
  const CodeRanges ranges = block::code_ranges(in, count, comm);
  const double cell = halo * block::cell_length(in, ranges);
  std::optional<FileBlocks> source(std::in_place, in, ranges, cell, &comm);
  std::vector<std::optional<Block>> kept(bo.scratch.empty() ? count : 0);  // the blocks, when they stay in memory
  const Start start = block::start_from_file_blocks(*source, count, halo, o, threads, comm, kept.empty() ? nullptr : &kept);
  DenoiseResult r;
  r.noise = start.noise;
  r.outliers = static_cast<int>(start.outliers.size());
  // The input's rows of `ids` with step 0's replacements (the models' input), and a block at
  // those positions.
  const auto input_rows = [&](const std::vector<int>& ids) {
    Positions rows = source->rows(ids);
    outliers::apply(block::replacements_among(ids, start.outliers), rows);
    return rows;
  };
  // The cuts' counts into the report, and the source (its share of the file) freed.
  const auto drop_source = [&] {
    report.face_passes += source->face_passes();
    report.file_cuts += source->file_cuts();
    source.reset();
  };
  const auto cut = [&](int b, int rings) {
    Block block = source->extract(b, rings);
    take_replacements(block, start.outliers);
    return block;
  };
  // The result, each rank its own rows (write_parts.h), or one process all of them.
  const auto write = [&](HeldRows rows) {
    if (alone) {
      io::write_ply_streamed(output, rows.rows, in);
      r.V = std::move(rows.rows);
    } else {
      write_ply_in_parts(output, rows, in, comm);
    }
  };
  if (!(r.noise.sigma > 0)) {  // the input as it is (no outliers without noise), each rank its share of it
    if (alone) {
      write(HeldRows::every(io::read_ply_positions(in)));
    } else {
      const auto [begin, end] = block::row_share(n, comm.rank(), comm.size());
      std::vector<int> share(static_cast<size_t>(end - begin));
      std::iota(share.begin(), share.end(), begin);
      Positions rows = io::read_ply_rows(in, share);
      write(HeldRows::some(std::move(share), std::move(rows)));
    }
    report.input_bytes_read = *in.bytes_read - read_before;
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
  HeldRows result;
  {
    // One process with its blocks in memory holds every vertex's row; on a rank of several, or
    // with the blocks on disk, BlockParts holds only the rows that cross ranks and blocks
    // leave each other their halos' rows in files.
    const bool every = alone && bo.scratch.empty();
    HeldRows start_rows = HeldRows::some({}, {});
    if (every) {
      start_rows = HeldRows::every(io::read_ply_positions(in));
      outliers::apply(start.outliers, start_rows.rows);
    }
    BlockParts parts(n, std::move(start_rows), input_rows, start.count,
                     [&](int b) {
                       if (kept.empty() || !kept[b]) return cut(b, halo);
                       Block block = std::move(*kept[b]);  // cut while measuring, with step 0's rows
                       kept[b].reset();
                       return block;
                     },
                     pinned, nf, threads, start.l, bo.scratch, report, comm);
    // Every block is cut (and on disk stored): the rank's share of the file (rank_share.h)
    // is not held beside them through the rounds (58 MB of -np 2's 422 on the 1M cube).
    drop_source();
    // Over several processes each writes its own rows of the result.
    r.normal_field = run_rounds(parts, nf, n, in.num_faces, start.l, !alone);
    result = every ? std::move(parts.positions()) : parts.take_own_rows();
    report.bytes_written = parts.bytes_written();
    report.bytes_read = parts.bytes_read();
  }
  if (solve::accept_normal_field(o, r)) {
    write(std::move(result));
  } else {
    // The smooth model in the same blocks (block/blocked_low_pass.h), cut out of the file at
    // the input's positions; the cutting's arrays are freed once every block is cut.
    result = {};
    const LowPassOptions lp = solve::default_low_pass(o, r, threads, n);
    source.emplace(in, ranges, cell, &comm);  // on every rank: the normal field's verdict is shared
    const int lhalo = std::max(halo, kLowPassHalo);
    const LowPassBlocks lb{n, start.count, lhalo, [&](int b) { return cut(b, lhalo); }, pinned, start.l, bo.scratch, drop_source};
    std::vector<int> own;
    LowPassResult low = low_pass_in_blocks(lb, lp, comm, false, &own, report);
    Positions rows = std::move(low.V);
    solve::take_low_pass(std::move(low), 0, r);
    write(alone ? HeldRows::every(std::move(rows)) : HeldRows::some(std::move(own), std::move(rows)));
  }
  r.labels.clear();
  report.input_bytes_read = *in.bytes_read - read_before;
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
