#include "sample/vertex_sweep.h"

#include <algorithm>
#include <numeric>

#include "sample/coloring.h"
#include "sample/metropolis.h"
#include "sample/threads.h"

namespace mrfmesh::sample {

int VertexSampler::colored_sweep(std::uint64_t sweep, double T) {
  std::vector<int>& order = color_order;
  shuffle_color_order(order, colors.rows(), order_rng, sweep, 0);
  int accepted = 0;
  for (int c : order) {
    const auto members = colors.row(c);
    const int n = static_cast<int>(members.size());
    // Vertices of one colour have disjoint stencils: their deltas and commits touch disjoint
    // caches, so they run in parallel and give the same result for any number of threads.
#pragma omp parallel for schedule(static) reduction(+ : accepted) num_threads(threads) if (n > 256)
    for (int i = 0; i < n; ++i) {
      const int v = members[i];
      if (!movable[v]) continue;
      Scratch& s = scratch[thread_index()];
      const Vec3 p = propose(proposal, energy, V, v, proposal_rng, sweep);
      const double dU = energy.delta(v, p, V, s);
      if (metropolis_accept_lazy(dU, T, [&] { return accept_rng.uniforms(sweep, static_cast<std::uint64_t>(v))[0]; })) {
        energy.commit(v, p, V, s);
        ++accepted;
      }
    }
  }
  return accepted;
}

int VertexSampler::synchronous_sweep(std::uint64_t sweep, double T, Positions& next) {
  next = V;
  int accepted = 0;
  const int n = static_cast<int>(V.rows());
#pragma omp parallel for schedule(static) reduction(+ : accepted) num_threads(threads) if (n > 256)
  for (int v = 0; v < n; ++v) {
    if (!movable[v]) continue;
    Scratch& s = scratch[thread_index()];
    const Vec3 p = propose(proposal, energy, V, v, proposal_rng, sweep);
    const double dU = energy.delta(v, p, V, s);
    if (metropolis_accept_lazy(dU, T, [&] { return accept_rng.uniforms(sweep, static_cast<std::uint64_t>(v))[0]; })) {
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
#pragma omp parallel for schedule(static) reduction(max : worst) num_threads(threads) if (n > 256)
  for (int v = 0; v < n; ++v) {
    if (!movable[v]) continue;
    Scratch& s = scratch[thread_index()];
    const Vec3 p = propose(proposal, energy, V, v, proposal_rng, sweep);
    worst = std::max(worst, energy.delta(v, p, V, s));
  }
  return worst;
}

}  // namespace mrfmesh::sample
