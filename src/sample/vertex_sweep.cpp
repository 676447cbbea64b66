#include "sample/vertex_sweep.h"

#include <algorithm>
#include <numeric>

#include "sample/metropolis.h"
#include "sample/threads.h"

namespace mrfmesh::sample {

int VertexSampler::colored_sweep(std::uint64_t sweep, double T) {
  // A random order of the colour classes per sweep, so that no direction of propagation is
  // preferred (6.7.1: "not in some given order"). Fisher-Yates from counter-based draws.
  std::vector<int>& order = color_order;  // reused: no allocation inside a sweep
  order.resize(colors.rows());
  std::iota(order.begin(), order.end(), 0);
  for (int i = static_cast<int>(order.size()) - 1; i > 0; --i) {
    const double u = order_rng.uniforms(sweep, static_cast<std::uint64_t>(i))[0];
    std::swap(order[i], order[std::min(i, static_cast<int>(u * (i + 1)))]);
  }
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
