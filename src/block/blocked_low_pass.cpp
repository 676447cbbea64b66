// The SURE low-pass in blocks with halos (blocked_low_pass.h).
#include "block/blocked_low_pass.h"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include "block/block_store.h"
#include "mrfmesh/errors.h"
#include "solve/low_pass_chain.h"
#include "util/threads.h"

namespace mrfmesh::block {
namespace {

namespace lp = solve::lowpass;
using lp::Pair;

constexpr int kRow = 6;    // doubles per row: position and probe
constexpr int kPilot = 2;  // the rows' slot of the cotangent weights' pilot

// One block of this process with what the filter reads of it.
struct Part {
  Block block;
  std::vector<std::uint8_t> movable;
  Csr neighbours;
  Pair start;  // positions (l = 1) and probes of every vertex of the part
};

// A chain of the bank: its weighting and pass band.
struct Filter {
  UmbrellaWeights kind;
  double band;
};

// Which iterations of a batch add the squares of their risk terms (IterationSums::square):
// every one (a chain's run: its one-standard-error rule) or the last (a rerun's error).
enum class Squares { None, Last, All };

class LowPassParts {
 public:
  LowPassParts(const LowPassBlocks& in, const LowPassOptions& o, Communicator& comm, int threads)
      : in_(in), o_(o), comm_(comm), threads_(threads), s2_(o.sigma * o.sigma) {
    if (!in_.scratch.empty()) store_.emplace(in_.scratch);
    std::vector<int> pinned = in_.pinned;
    std::sort(pinned.begin(), pinned.end());
    pinned.erase(std::unique(pinned.begin(), pinned.end()), pinned.end());
    free_vertices_ = in_.vertices - static_cast<long long>(pinned.size());
    halo_from_.resize(comm_.size());
    std::vector<std::vector<std::pair<int, int>>> from(comm_.size());  // (vertex, its block) per owning rank
    parts_.resize(in_.count);
    own_ids_.resize(in_.count);
    for (auto& generation : rows_) generation.resize(in_.count);
    for (int b = 0; b < in_.count; ++b) {
      if (rank_of_block(b, in_.count, comm_.size()) != comm_.rank()) continue;
      mine_.push_back(b);
      Block block = in_.extract(b);
      std::vector<std::uint8_t> movable(block.vertex_ids.size(), 1);
      for (size_t i = 0; i < block.vertex_ids.size(); ++i) {
        const int v = block.vertex_ids[i];
        movable[i] = !std::binary_search(pinned.begin(), pinned.end(), v);
        if (block.owned_vertices[i]) {
          own_ids_[b].push_back(v);
          if (comm_.size() > 1) my_vertices_.push_back(v);
        }
        if (const int r = rank_of_block(block.vertex_blocks[i], in_.count, comm_.size()); r != comm_.rank())
          from[r].push_back({v, block.vertex_blocks[i]});
      }
      if (store_) store_->save_static(block, movable);
      else parts_[b] = make_part(std::move(block), std::move(movable));
    }
    if (in_.extracted) in_.extracted();
    // The halo's vertices with their blocks, so that their owners find the rows.
    std::vector<std::vector<int>> from_blocks(comm_.size());
    for (int r = 0; r < comm_.size(); ++r) {
      std::sort(from[r].begin(), from[r].end());
      from[r].erase(std::unique(from[r].begin(), from[r].end()), from[r].end());
      for (const auto& [v, c] : from[r]) {
        halo_from_[r].push_back(v);
        from_blocks[r].push_back(c);
      }
    }
    comm_.exchange(halo_from_, halo_to_);
    comm_.exchange(from_blocks, halo_to_blocks_);
    foreign_.resize(comm_.size());
  }

  long long free_vertices() const { return free_vertices_; }

  // `pairs` lambda|mu pairs of filter f on every block of this process, from the rows of the
  // last batch (from the start when `first`); the rows of the own vertices become the
  // last batch's. With `sums`, iteration i's risk sums over this process's own vertices are
  // added to sums[i] (the caller combines them over the processes), with their squares for
  // every iteration or the last one (`square`). `first_step` < 1 (a batch of the first pair only): that pair
  // relaxed (lp::relax), before its sums.
  void batch(const Filter& f, int pairs, bool first, std::vector<lp::IterationSums>* sums, Squares square = Squares::None,
             double first_step = 1) {
    const double mu = lp::taubin_mu(o_.lambda, f.band);
    const int next = 1 - current_;
    for (int b : mine_) {
      std::unique_ptr<Part> loaded;
      Part& p = acquire(b, loaded);
      Pair Y = p.start, scratch;
      if (f.kind == UmbrellaWeights::Cotangent) refresh(p, Y, kPilot);  // its angles are the pilot's
      const std::vector<double> w = lp::umbrella_weights(p.block.t, p.block.mesh.F, p.neighbours, Y.leftCols<3>(), f.kind);
      if (f.kind == UmbrellaWeights::Cotangent) Y = p.start;
      if (!first) refresh(p, Y, current_);
      for (int i = 0; i < pairs; ++i) {
        for (double c : {o_.lambda, mu}) {
          lp::umbrella_step(p.neighbours, w, p.movable, c, threads_, Y, scratch);
          Y.swap(scratch);
        }
        if (first && i == 0) lp::relax(p.start, first_step, Y);
        if (sums)
          (*sums)[i].add(lp::iteration_sums(p.block.t, p.block.mesh.F, p.start, Y, p.block.ownership(), s2_,
                                            square == Squares::All || (square == Squares::Last && i + 1 == pairs),
                                            threads_, scratch));
      }
      keep_rows(b, next, own_rows(p, Y));
    }
    current_ = next;
    exchange_halo();
  }

  // The rows of the last batch become the pilot's (lp::pilot_chain), with the halo rows
  // received after it.
  void keep_pilot() {
    for (int b : mine_) keep_rows(b, kPilot, load_rows(b, current_));
    foreign_pilot_ = foreign_;
  }

  // The result: the input's rows, or with `take` the last batch's positions times l; pinned
  // vertices keep their input rows exactly (as in core). Rows of this process's own vertices:
  // with `ids` (this process's own vertices, increasing) in that order, else at their
  // numbers in #V rows.
  void result(Positions& V, bool take, const std::vector<int>* ids) {
    V.resize(ids ? static_cast<Eigen::Index>(ids->size()) : in_.vertices, 3);
    const auto at = [&](int v) {
      return ids ? static_cast<Eigen::Index>(std::lower_bound(ids->begin(), ids->end(), v) - ids->begin()) : v;
    };
    for (int b : mine_) {
      std::unique_ptr<Part> loaded;
      const Part& p = acquire(b, loaded);
      const std::vector<double> rows = take ? load_rows(b, current_) : std::vector<double>();
      int k = 0;
      for (size_t i = 0; i < p.block.vertex_ids.size(); ++i) {
        if (!p.block.owned_vertices[i]) continue;
        const int v = p.block.vertex_ids[i];
        if (take && p.movable[i])
          for (int c = 0; c < 3; ++c) V(at(v), c) = rows[kRow * k + c] * in_.l;
        else
          V.row(at(v)) = p.block.mesh.V.row(static_cast<Eigen::Index>(i));
        ++k;
      }
    }
  }

  /// This process's own vertices (filled when there are several), increasing.
  std::vector<int> own_vertices() const {
    std::vector<int> ids = my_vertices_;
    std::sort(ids.begin(), ids.end());
    return ids;
  }
  std::uint64_t bytes_written() const { return store_ ? store_->bytes_written() : 0; }
  std::uint64_t bytes_read() const { return store_ ? store_->bytes_read() : 0; }

 private:
  std::unique_ptr<Part> make_part(Block block, std::vector<std::uint8_t> movable) const {
    auto p = std::make_unique<Part>();
    p->block = std::move(block);
    p->movable = std::move(movable);
    p->neighbours = lp::neighbour_lists(p->block.t);
    p->start.resize(static_cast<Eigen::Index>(p->block.vertex_ids.size()), kRow);
    for (Eigen::Index i = 0; i < p->start.rows(); ++i)
      lp::start_row(p->start, i, p->block.mesh.V.row(i).transpose(), in_.l, p->movable[i] != 0,
                    static_cast<std::uint64_t>(p->block.vertex_ids[i]));
    return p;
  }

  // Block b in memory: kept, or loaded from the store into `loaded`.
  Part& acquire(int b, std::unique_ptr<Part>& loaded) {
    if (!store_) return *parts_[b];
    Block block;
    std::vector<std::uint8_t> movable;
    store_->load_static(b, block, movable);
    loaded = make_part(std::move(block), std::move(movable));
    return *loaded;
  }

  static std::vector<double> own_rows(const Part& p, const Pair& Y) {
    std::vector<double> rows;
    for (size_t i = 0; i < p.block.vertex_ids.size(); ++i)
      if (p.block.owned_vertices[i])
        for (int c = 0; c < kRow; ++c) rows.push_back(Y(static_cast<Eigen::Index>(i), c));
    return rows;
  }

  // The rows of generation `gen` (0 or 1, or kPilot) of block b's own vertices.
  static const char* slot_name(int gen) { return gen == 0 ? "rows0" : gen == 1 ? "rows1" : "pilot"; }
  void keep_rows(int b, int gen, std::vector<double> rows) {
    if (store_) store_->save_doubles(b, slot_name(gen), rows);
    else rows_[gen][b] = std::move(rows);
  }
  std::vector<double> load_rows(int b, int gen) { return store_ ? store_->load_doubles(b, slot_name(gen)) : rows_[gen][b]; }

  // The rows of ids (vertices of this process, of blocks `blocks`) of generation `gen` into
  // out (kRow per id, in the order of ids): each owning block's rows are loaded once, a
  // vertex's row found at its place among the block's own vertices.
  void rows_of(const std::vector<int>& ids, const std::vector<int>& blocks, std::vector<double>& out, int gen) {
    out.resize(kRow * ids.size());
    std::vector<int> order(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return blocks[a] < blocks[c]; });
    int loaded_block = -1;
    std::vector<double> rows;
    const std::vector<double>* from = nullptr;
    for (int i : order) {
      const int c = blocks[i];
      if (c != loaded_block) {
        loaded_block = c;
        if (store_) {
          rows = store_->load_doubles(c, slot_name(gen));
          from = &rows;
        } else {
          from = &rows_[gen][c];
        }
      }
      const std::vector<int>& own = own_ids_[c];
      const auto slot = std::lower_bound(own.begin(), own.end(), ids[i]) - own.begin();
      std::copy_n(from->data() + kRow * slot, kRow, out.data() + kRow * i);
    }
  }

  // Part p's rows of generation `gen` into Y: its own blocks' from them, the others' from the
  // rows exchanged after that batch.
  void refresh(const Part& p, Pair& Y, int gen) {
    const std::vector<std::vector<double>>& foreign = gen == kPilot ? foreign_pilot_ : foreign_;
    std::vector<int> local_ids, local_blocks;  // vertices of this process, and their blocks
    std::vector<int> at;                       // their rows in Y
    for (size_t i = 0; i < p.block.vertex_ids.size(); ++i) {
      const int v = p.block.vertex_ids[i];
      const int r = rank_of_block(p.block.vertex_blocks[i], in_.count, comm_.size());
      if (r == comm_.rank()) {
        local_ids.push_back(v);
        local_blocks.push_back(p.block.vertex_blocks[i]);
        at.push_back(static_cast<int>(i));
        continue;
      }
      const std::vector<int>& ids = halo_from_[r];
      const size_t k = static_cast<size_t>(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin());
      for (int c = 0; c < kRow; ++c) Y(static_cast<Eigen::Index>(i), c) = foreign[r][kRow * k + c];
    }
    std::vector<double> rows;
    rows_of(local_ids, local_blocks, rows, gen);
    for (size_t j = 0; j < at.size(); ++j)
      for (int c = 0; c < kRow; ++c) Y(at[j], c) = rows[kRow * j + c];
  }

  // After a batch each process receives its halo's rows from their owners.
  void exchange_halo() {
    if (comm_.size() == 1) return;
    std::vector<std::vector<double>> out(comm_.size());
    for (int r = 0; r < comm_.size(); ++r) rows_of(halo_to_[r], halo_to_blocks_[r], out[r], current_);
    comm_.exchange(out, foreign_);
  }

  const LowPassBlocks& in_;
  const LowPassOptions& o_;
  Communicator& comm_;
  int threads_;
  double s2_;  // sigma^2
  std::optional<BlockStore> store_;
  long long free_vertices_ = 0;
  std::vector<std::vector<int>> own_ids_;  // each block of this process: its own vertices, increasing
  std::vector<int> mine_, my_vertices_;
  std::vector<std::unique_ptr<Part>> parts_;  // in memory (no store)
  std::vector<std::vector<double>> rows_[3];  // in memory: each block's own rows, two generations and the pilot's
  int current_ = 0;                           // the generation of the last batch
  // halo_from_[r]: this process's halo vertices that rank r owns (sorted), foreign_[r] their
  // rows of the last batch; halo_to_[r]: this process's vertices that rank r's blocks hold,
  // halo_to_blocks_[r] their blocks.
  std::vector<std::vector<int>> halo_from_, halo_to_, halo_to_blocks_;
  std::vector<std::vector<double>> foreign_, foreign_pilot_;
};

}  // namespace

LowPassResult low_pass_in_blocks(const LowPassBlocks& in, const LowPassOptions& o, Communicator& comm, bool everything,
                                 std::vector<int>* own, BlockedReport& report) {
  if (in.halo < 3) throw UsageError("the low-pass in blocks needs a halo of at least 3 rings");
  const int threads = util::resolve_threads(o.threads);
  const int per_batch = pairs_per_batch(in.halo);
  LowPassParts parts(in, o, comm, threads);
  const double s2 = o.sigma * o.sigma;

  // The bank, chain by chain, as in core (the cotangent chains last, on the pilot), and the
  // chain kept by the same rule.
  std::vector<lp::ChainChoice> chains;
  const auto run_chain = [&](UmbrellaWeights kind, double band) {
    const Filter f{kind, band};
    lp::ChainRisk risk(s2, in.vertices, parts.free_vertices(), o);
    bool first = true;
    while (risk.wants_more()) {
      const int pairs = std::min(per_batch, o.max_iterations - risk.iterations());
      std::vector<lp::IterationSums> sums(pairs);
      parts.batch(f, pairs, first, &sums, Squares::All);
      ++report.low_pass_batches;
      first = false;
      for (lp::IterationSums& s : sums) {
        comm.sum(s.move);
        comm.sum(s.trace);
        comm.sum(s.square);
      }
      for (const lp::IterationSums& s : sums) {
        if (!risk.wants_more()) break;
        risk.add(s);
      }
    }
    chains.push_back(lp::chain_choice(kind, band, risk));
  };
  // Chain i again to its best iterate (the rows of the last batch), and the standard error of
  // its risk (kept: a later chain's batches overwrite the rows, not the error).
  int held = -1;  // the chain the rows of the last batch are the best iterate of
  std::map<int, double> errors;
  const auto hold = [&](int i) {
    if (held == i) return errors.at(i);
    held = i;
    const lp::ChainChoice& c = chains[i];
    const Filter f{c.weights, c.band};
    std::vector<lp::IterationSums> sums;
    for (int done = 0; done < c.iterations;) {
      const int pairs = std::min(per_batch, c.iterations - done);
      const bool last = done + pairs == c.iterations;
      sums.assign(last ? pairs : 0, {});
      parts.batch(f, pairs, done == 0, last ? &sums : nullptr, last ? Squares::Last : Squares::None,
                  c.iterations == 1 ? c.first_step : 1.0);
      ++report.low_pass_batches;
      done += pairs;
    }
    comm.sum(sums.back().square);
    return errors[i] = lp::risk_error(sums.back().square, c.risk, s2, parts.free_vertices());
  };
  lp::run_bank(
      o, chains,
      [&](UmbrellaWeights kind) {
        for (double band : o.pass_bands) run_chain(kind, band);
        held = -1;  // the rows are a later chain's now
      },
      [&](int p) {
        hold(p);
        parts.keep_pilot();
      });
  // The error of a chain rerun before (its rows may be gone) is known; others are rerun.
  const int kept = lp::choose_chain(chains, [&](int i) { return errors.count(i) ? errors.at(i) : hold(i); });
  if (kept >= 0) hold(kept);

  LowPassResult r;
  r.sigma = o.sigma;
  if (kept >= 0) lp::describe_chain(chains[kept], r);  // the rows of the last batch are its best iterate
  const bool whole = everything || comm.size() == 1;
  std::vector<int> mine = parts.own_vertices();
  parts.result(r.V, kept >= 0, whole ? nullptr : &mine);
  if (everything && comm.size() > 1) {
    std::vector<double> rows(3 * mine.size());
    for (size_t i = 0; i < mine.size(); ++i)
      for (int k = 0; k < 3; ++k) rows[3 * i + k] = r.V(mine[i], k);
    comm.share_rows(mine, rows);
    for (size_t i = 0; i < mine.size(); ++i)
      for (int k = 0; k < 3; ++k) r.V(mine[i], k) = rows[3 * i + k];
  } else if (own) {
    *own = std::move(mine);
  }
  report.bytes_written += parts.bytes_written();
  report.bytes_read += parts.bytes_read();
  return r;
}

}  // namespace mrfmesh::block
