#include "sample/vertex_sweep.h"

#include <algorithm>
#include <numeric>

#include "sample/coloring.h"
#include "sample/metropolis.h"
#include "util/threads.h"

namespace mrfmesh::sample {

// A synchronous sweep or dummy sweep over at most this many vertices runs serially: the
// parallel region would cost more than the work.
constexpr int kParallelMinVertices = 256;

namespace {

// Thread t's share [lo, hi) of n items split evenly over `team` threads (as schedule(static)).
std::pair<int, int> share(int n, int t, int team) {
  return {static_cast<int>(std::int64_t(n) * t / team), static_cast<int>(std::int64_t(n) * (t + 1) / team)};
}

}  // namespace

// One proposal and Metropolis test at v against the current state; the numbers of both come
// from one Philox call keyed by (sweep, v) (RandomStream::proposal_numbers).
int VertexSampler::try_move(int v, std::uint64_t sweep, double T, Scratch& s) {
  if (!movable[v]) return 0;
  const ProposalNumbers r = proposal_rng.proposal_numbers(sweep, static_cast<std::uint64_t>(v));
  const Vec3 p = propose(proposal, energy, V, v, r.z, proposal_rng, sweep);
  if (!metropolis_accept(energy.delta(v, p, V, s), T, r.u)) return 0;
  energy.commit(v, p, V, s);
  return 1;
}

void VertexSampler::prepare_batches() {
  if (!VertexBatch::applies(proposal.kind, energy.prior())) return;
  batches.assign(scratch.size(), VertexBatch(energy));
  // A batch runs its loops to the largest ring of its lanes: sorting each thread's share of a
  // class by ring size (stable, so memory order is kept among equals) fills the lanes. Sorting
  // whole classes instead would interleave the threads' vertices over the mesh and make them
  // write to the same cache lines (2 threads were no faster than 1). The order of the moves
  // inside a class does not change the result (disjoint stencils).
  batch_colors = colors;
  for (int c = 0; c < colors.rows(); ++c)
    for (int t = 0; t < threads; ++t) {
      const auto [lo, hi] = share(colors.row_size(c), t, threads);
      auto* row = batch_colors.indices.data() + colors.offsets[c];
      std::stable_sort(row + lo, row + hi, [&](int a, int b) { return energy.ring(a).size() < energy.ring(b).size(); });
    }
}

int VertexSampler::colored_sweep(std::uint64_t sweep, double T) {
  shuffle_color_order(color_order, colors.rows(), order_rng, sweep, 0);
  int accepted = 0;
  // One parallel region per sweep and a work-shared loop per colour class: the barrier at
  // the end of each `omp for` keeps the classes in order, without starting a region per
  // class. Vertices of one colour have disjoint stencils: their deltas and commits touch
  // disjoint caches, so the static split gives the same result for any number of threads.
  // Small classes are not worth a barrier: serial below 256 vertices per class on average.
  const bool parallel = threads > 1 && colors.indices.size() > 256 * static_cast<std::size_t>(colors.rows());
  // Eight vertices at a time where the CPU and the model allow (vertex_batch.h; same bits):
  // each thread batches the movable vertices of an even share of the class (the same split
  // as schedule(static); any split gives the same result).
  const bool batched = VertexBatch::applies(proposal.kind, energy.prior());
  if (batched && batches.size() != scratch.size()) prepare_batches();  // normally done by the owner
  const Csr& classes = batched ? batch_colors : colors;
#pragma omp parallel num_threads(threads) reduction(+ : accepted) if (parallel)
  {
    Scratch& s = scratch[util::thread_index()];
    for (int c : color_order) {
      const auto members = classes.row(c);
      const int n = static_cast<int>(members.size());
      if (batched) {
        const auto [lo, hi] = share(n, util::thread_index(), util::team_size());
        accepted += batches[util::thread_index()].moves(*this, members.subspan(lo, hi - lo), sweep, T);
#pragma omp barrier
      } else {
#pragma omp for schedule(static)
        for (int i = 0; i < n; ++i) accepted += try_move(members[i], sweep, T, s);
      }
    }
  }
  return accepted;
}

int VertexSampler::synchronous_sweep(std::uint64_t sweep, double T, Positions& next) {
  next = V;
  int accepted = 0;
  const int n = static_cast<int>(V.rows());
#pragma omp parallel for schedule(static) reduction(+ : accepted) num_threads(threads) if (n > kParallelMinVertices)
  for (int v = 0; v < n; ++v) {
    if (!movable[v]) continue;
    Scratch& s = scratch[util::thread_index()];
    const ProposalNumbers r = proposal_rng.proposal_numbers(sweep, static_cast<std::uint64_t>(v));
    const Vec3 p = propose(proposal, energy, V, v, r.z, proposal_rng, sweep);
    if (metropolis_accept(energy.delta(v, p, V, s), T, r.u)) {
      next.row(v) = p.transpose();
      ++accepted;
    }
  }
  V.swap(next);
  energy.reset(V);
  return accepted;
}

double VertexSampler::max_dummy_increase(std::uint64_t sweep) {
  double worst = 0;
  const int n = static_cast<int>(V.rows());
#pragma omp parallel for schedule(static) reduction(max : worst) num_threads(threads) if (n > kParallelMinVertices)
  for (int v = 0; v < n; ++v) {
    if (!movable[v]) continue;
    Scratch& s = scratch[util::thread_index()];
    const ProposalNumbers r = proposal_rng.proposal_numbers(sweep, static_cast<std::uint64_t>(v));
    const Vec3 p = propose(proposal, energy, V, v, r.z, proposal_rng, sweep);
    worst = std::max(worst, energy.delta(v, p, V, s));
  }
  return worst;
}

}  // namespace mrfmesh::sample
