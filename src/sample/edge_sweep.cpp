#include "sample/edge_sweep.h"

#include "mesh/fast_angle.h"
#include "sample/coloring.h"

#include <algorithm>
#include <cmath>

#include "sample/fast_math.h"
#include "sample/metropolis.h"
#include "util/threads.h"

namespace mrfmesh::sample {

// Below these sizes a parallel region costs more than it saves (thread start and one
// barrier per loop or colour class against a few microseconds of work): set_geometry runs
// serially on meshes of at most this many edges, a coloured sweep when its classes hold at
// most this many edges on average.
constexpr int kParallelMinEdges = 2048;
constexpr std::size_t kParallelMinClassSize = 512;

using model::is_detected;

namespace {

// The corners of the support angle of neighbouring edges e and n (thesis 8.4, Fig. 8.4): their
// shared vertex v, e's other end p and n's other end q; theta = atan2_nonneg of model::support_angle_args(p, v, q).
struct PairCorners {
  int p, v, q;
};

PairCorners pair_corners(const Topology& topo, int e, int n) {
  const auto [a, b] = topo.edge_vertices[e];
  const auto [c, d] = topo.edge_vertices[n];
  const bool at_a = (c == a) | (d == a);  // not ||: no branch, the orientation is irregular
  const int v = at_a ? a : b;
  return {at_a ? b : a, v, c == v ? d : c};
}

}  // namespace

EdgeField::EdgeField(const Topology& topo, const EdgeModel& model, int threads)
    : eps(topo.num_edges, 1.0),
      topo_(topo),
      opposite_(all_opposite_corners(topo)),
      model_(model),
      neighbors_(build_edge_neighbors(topo)),
      threads_(threads),
      sharp_(topo.num_edges, {0.0, 1.0}),
      theta_(neighbors_.indices.size(), 0.0),
      mirror_(neighbors_.indices.size(), -1),
      ends_moved_(topo.num_edges, 0),
      phi_moved_(topo.num_edges, 0),
      moved_edges_(topo.num_edges),
      sharp_change_(topo.num_edges, 0.0) {
  const Csr& nb = neighbors_;
  for (int e = 0; e < topo.num_edges; ++e)
    for (int k = nb.offsets[e]; k < nb.offsets[e + 1]; ++k) {
      const int n = nb.indices[k];
      for (int j = nb.offsets[n]; j < nb.offsets[n + 1]; ++j)
        if (nb.indices[j] == e) mirror_[k] = j;
      if (n > e) pairs_.push_back({k, e, n});
    }
  // Sized for the most that can move, so that set_geometry never allocates. A pair is listed
  // once, a slot past the end takes the write of an entry that is not listed.
  support_change_.assign(pairs_.size(), 0.0);
  moved_pairs_.resize(pairs_.size() + 1);
}

EdgeEnergy EdgeField::set_geometry(const Positions& V) {
  const int nv = static_cast<int>(V.rows());
  const bool incremental = last_V_.rows() == nv && nv == topo_.num_vertices;
  moved_.resize(nv);
  const EdgeModel& m = model_;
  const Csr& nb = neighbors_;
  // Only the cliques with a moved vertex are recomputed, and they are listed first, so that the
  // loops over them have no test per clique: dense loops with one were bound by mispredicted
  // branches and the latency of each angle (bench/README.md, profile). An edge's phi moves with
  // its 4-clique; a pair's theta with the ends of its two edges. A pair is listed once: by the
  // smaller edge when both edges' ends moved, else by the one whose ends moved. The lists are
  // built serially in edge order, so they, the writes and the summation order below are the
  // same for any number of threads; all other writes are disjoint (a vertex or edge flag, an
  // edge's phi/h, a pair's theta in both rows).
  int n_edges = 0, n_pairs = 0;
#pragma omp parallel if (topo_.num_edges > kParallelMinEdges) num_threads(threads_)
  {
#pragma omp for schedule(static)
    for (int v = 0; v < nv; ++v) moved_[v] = !incremental || last_V_.row(v) != V.row(v);
#pragma omp for schedule(static)
    for (int e = 0; e < topo_.num_edges; ++e) {
      const auto [a, b] = topo_.edge_vertices[e];
      const auto [v1, v4] = opposite_[e];
      const bool ends = moved_[a] || moved_[b];
      ends_moved_[e] = ends;
      phi_moved_[e] = ends || (!topo_.is_boundary_edge(e) && (moved_[v1] || moved_[v4]));
    }
#pragma omp single
    {
      for (int e = 0; e < topo_.num_edges; ++e) {  // without a branch: the flags are irregular
        moved_edges_[n_edges] = e;
        n_edges += phi_moved_[e];
      }
      for (int i = 0; i < n_edges; ++i) {
        const int e = moved_edges_[i];
        if (!ends_moved_[e]) continue;
        for (int k = nb.offsets[e]; k < nb.offsets[e + 1]; ++k) {
          const int n = nb.indices[k];
          moved_pairs_[n_pairs] = {e, k};
          n_pairs += !ends_moved_[n] || e < n;
        }
      }
    }
    // Both kinds of cliques in batches, each in three loops (gathers and atan2 arguments, the
    // angles, the energy changes): one loop over the whole computation was bound by the
    // latency of its chain (sqrt, two divisions, polynomial), short loops overlap the
    // iterations. Each recomputed value also stores its energy change under the current
    // labels; the changes are summed serially in list order below, so that the energy can be
    // updated without a full evaluation.
    constexpr int kBatch = 64;
#pragma omp for schedule(static) nowait
    for (int begin = 0; begin < n_edges; begin += kBatch) {
      const int size = std::min(kBatch, n_edges - begin);
      AngleArgs args[kBatch];
      double phi[kBatch];
      for (int j = 0; j < size; ++j) {
        const int e = moved_edges_[begin + j];
        const auto [a, b] = topo_.edge_vertices[e];
        const auto [v1, v4] = opposite_[e];
        // Boundary edges are flat (thesis 6.3): (0, 1) has the angle 0.
        args[j] = topo_.is_boundary_edge(e) ? AngleArgs{0.0, 1.0}
                                            : dihedral_angle_args(V.row(v1), V.row(a), V.row(b), V.row(v4));
      }
      for (int j = 0; j < size; ++j) phi[j] = atan2_nonneg(args[j].s, args[j].c);  // = dihedral_angle
      for (int j = 0; j < size; ++j) {
        const int e = moved_edges_[begin + j];
        const model::EdgeSharpness now{phi[j], m.uses_h ? model::cutoff_h(phi[j], m.phi0, m.s) : 1.0};
        sharp_change_[begin + j] = model::sharpness(m.sharpness, now, m.phi0, eps[e]) -
                                   model::sharpness(m.sharpness, sharp_[e], m.phi0, eps[e]);
        sharp_[e] = now;
      }
    }
#pragma omp for schedule(static)
    for (int begin = 0; begin < n_pairs; begin += kBatch) {
      const int size = std::min(kBatch, n_pairs - begin);
      AngleArgs args[kBatch];
      double theta[kBatch];
      for (int j = 0; j < size; ++j) {
        const auto [e, k] = moved_pairs_[begin + j];
        const PairCorners c = pair_corners(topo_, e, nb.indices[k]);
        args[j] = model::support_angle_args(V.row(c.p), V.row(c.v), V.row(c.q));
      }
      for (int j = 0; j < size; ++j) theta[j] = atan2_nonneg(args[j].s, args[j].c);  // theta, thesis 8.4
      for (int j = 0; j < size; ++j) {
        const auto [e, k] = moved_pairs_[begin + j];
        const int n = nb.indices[k];
        support_change_[begin + j] = model::support(m.support, theta[j], m.theta0, eps[e], eps[n]) -
                                     model::support(m.support, theta_[k], m.theta0, eps[e], eps[n]);
        theta_[k] = theta_[mirror_[k]] = theta[j];
      }
    }
  }
  last_V_ = V;  // same size after the first call: no allocation
  EdgeEnergy change;
  for (int i = 0; i < n_edges; ++i) change.sharpness += sharp_change_[i];
  double support = 0;
  for (int i = 0; i < n_pairs; ++i) support += support_change_[i];
  change.support = m.beta * support;
  return change;
}

template <Support K>
double EdgeField::support_delta(int e, double from, double to) const {
  const Csr& nb = neighbors_;
  double sum = 0;
  if constexpr (K == Support::Linear) {
    // Affine in eps_e: (from - to) times the summed gaps (edge_potentials.h). For from = 1,
    // to = 0 (label_gap, Gibbs) these are the bits of the difference of potentials.
    for (int k = nb.offsets[e]; k < nb.offsets[e + 1]; ++k)
      sum += model::support_linear_gap(theta_[k], model_.theta0, eps[nb.indices[k]]);
    return (from - to) * sum;
  }
  for (int k = nb.offsets[e]; k < nb.offsets[e + 1]; ++k) {
    const double other = eps[nb.indices[k]];
    sum += model::support(K, theta_[k], model_.theta0, to, other) - model::support(K, theta_[k], model_.theta0, from, other);
  }
  return sum;
}

EdgeEnergy EdgeField::local_delta(int e, double from, double to) const {
  EdgeEnergy d;
  d.sharpness = model_.sharpness == Sharpness::Linear
                    ? (from - to) * model::sharpness_linear_gap(sharp_[e].phi, model_.phi0)  // affine, as the support
                    : model::sharpness(model_.sharpness, sharp_[e], model_.phi0, to) -
                          model::sharpness(model_.sharpness, sharp_[e], model_.phi0, from);
  // Dispatch once per edge so that the neighbour loop is specialised for the potential.
  switch (model_.support) {
    case Support::None:
      break;
    case Support::Linear:
      d.support = model_.beta * support_delta<Support::Linear>(e, from, to);
      break;
    case Support::Difference:
      d.support = model_.beta * support_delta<Support::Difference>(e, from, to);
      break;
  }
  return d;
}

// full_energy() for potentials known at compile time: the switches of model::sharpness and
// model::support fold away in the loops. The same terms in the same order as the generic
// form (sharpness, then support pairs in (e, k) order), so the result is bit-identical to it.
template <Sharpness S, Support K>
EdgeEnergy EdgeField::full_energy_for() const {
  EdgeEnergy u;
  double support = 0;
  for (int e = 0; e < topo_.num_edges; ++e) {
    u.sharpness += model::sharpness(S, sharp_[e], model_.phi0, eps[e]);
  }
  // pairs_ lists the unordered pairs in the order of the loop over (e, k) with n > e.
  if constexpr (K != Support::None)
    for (const Pair& t : pairs_) support += model::support(K, theta_[t.k], model_.theta0, eps[t.e], eps[t.n]);
  u.support = model_.beta * support;
  return u;
}

EdgeEnergy EdgeField::full_energy() const {
  auto with = [&]<Sharpness S>() {
    switch (model_.support) {
      case Support::None: return full_energy_for<S, Support::None>();
      case Support::Linear: return full_energy_for<S, Support::Linear>();
      case Support::Difference: return full_energy_for<S, Support::Difference>();
    }
    return EdgeEnergy{};
  };
  return model_.sharpness == Sharpness::Linear ? with.template operator()<Sharpness::Linear>()
                                               : with.template operator()<Sharpness::Quadratic>();
}


EdgeSampler::EdgeSampler(EdgeField& field, const Csr& colors, std::uint64_t seed, double step, int threads)
    : field_(field),
      colors_(colors),
      proposal_rng_(seed, Purpose::EdgeProposal),
      accept_rng_(seed, Purpose::EdgeAccept),
      order_rng_(seed, Purpose::SweepOrder),
      step_(step),
      threads_(threads),
      order_(colors.rows()),
      delta_(field.topology().num_edges) {}

void EdgeSampler::sum_deltas(SweepCounts& c) const {
  for (int color : order_)
    for (int e : colors_.row(color)) {
      c.delta.sharpness += delta_[e].sharpness;
      c.delta.support += delta_[e].support;
    }
}

namespace {

// Integer bookkeeping of one accepted label change (sums in any order are exact).
void count_change(int& changed, int& flipped, int& detected_change, double from, double to) {
  ++changed;
  if (is_detected(from) != is_detected(to)) {
    ++flipped;
    detected_change += is_detected(to) ? 1 : -1;
  }
}

}  // namespace

void EdgeSampler::draw_color_order(std::uint64_t sweep) {
  // Block 1 keeps these draws apart from the vertex sweep's colour order (same purpose).
  shuffle_color_order(order_, static_cast<int>(order_.size()), order_rng_, sweep, 1);
}

// The loop shared by the stochastic sweeps: colour classes in a drawn order, the edges of
// one class in parallel (neighbours never share a colour, so each update reads labels that
// no other thread writes). `propose(e, to, delta)` returns whether edge e changes, with its
// new label and energy change; deltas are summed afterwards in edge order, so the result
// does not depend on the thread count.
template <class Propose>
SweepCounts EdgeSampler::colored_sweep(std::uint64_t sweep, Propose&& propose) {
  draw_color_order(sweep);
  std::fill(delta_.begin(), delta_.end(), EdgeEnergy{});
  std::vector<double>& eps = field_.eps;
  int changed = 0, flipped = 0, detected_change = 0;
  // One parallel region per sweep, a work-shared loop per class (its closing barrier keeps
  // the classes in order); serial when the classes are small on average.
  const bool parallel = colors_.indices.size() > kParallelMinClassSize * static_cast<std::size_t>(colors_.rows());
#pragma omp parallel reduction(+ : changed, flipped, detected_change) if (parallel) num_threads(threads_)
  for (int color : order_) {
    const auto members = colors_.row(color);
    const int n = static_cast<int>(members.size());
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      const int e = members[i];
      double to = eps[e];
      EdgeEnergy d;
      if (!propose(e, to, d)) continue;
      count_change(changed, flipped, detected_change, eps[e], to);
      delta_[e] = d;
      eps[e] = to;
    }
  }
  SweepCounts c;
  c.changed = changed;
  c.flipped = flipped;
  c.detected_change = detected_change;
  sum_deltas(c);
  return c;
}

SweepCounts EdgeSampler::gibbs_sweep(std::uint64_t sweep, double T) {
  const std::vector<double>& eps = field_.eps;
  return colored_sweep(sweep, [&](int e, double& to, EdgeEnergy& d) {
    const EdgeEnergy gap = field_.local_delta(e, 1.0, 0.0);  // U(0) - U(1)
    const double dU = gap.total();
    if (T > 0)
      to = accept_rng_.uniforms(sweep, static_cast<std::uint64_t>(e))[0] < sample::gibbs_p0(dU, T) ? 0.0 : 1.0;
    else if (dU != 0)
      to = dU < 0 ? 0.0 : 1.0;
    if (to == eps[e]) return false;
    const double sign = to == 0.0 ? 1.0 : -1.0;  // gap is the change 1 -> 0
    d = {sign * gap.sharpness, sign * gap.support};
    return true;
  });
}

SweepCounts EdgeSampler::metropolis_sweep(std::uint64_t sweep, double T) {
  const std::vector<double>& eps = field_.eps;
  return colored_sweep(sweep, [&](int e, double& to, EdgeEnergy& d) {
    // One counter-based draw per (sweep, edge) serves the whole update: lanes 0 and 1 give
    // one standard normal (Box-Muller, thesis App. A), lane 2 the acceptance test. Half the
    // cost of separate proposal and acceptance draws, which dominated this loop. The step is
    // a proposal, so the cheap log and cos of fast_math.h serve (errors ~1e-9).
    const auto u = proposal_rng_.uniforms(sweep, static_cast<std::uint64_t>(e));
    double c, s;
    fast::sincos_2pi(u[1], c, s);
    const double z = std::sqrt(-2.0 * fast::log(u[0])) * c;
    to = model::reflect_unit(eps[e] + step_ * z);
    if (to == eps[e]) return false;
    d = field_.local_delta(e, eps[e], to);
    return metropolis_accept(d.total(), T, u[2]);
  });
}

SweepCounts support_jacobi_sweep(EdgeField& field, double gamma, std::vector<double>& next) {
  SweepCounts c;
  const int n = field.topology().num_edges;
  for (int e = 0; e < n; ++e) next[e] = model::support_g(field.label_gap(e), gamma);  // thesis 8.6
  for (int e = 0; e < n; ++e) {
    if (std::fabs(next[e] - field.eps[e]) > model::kLabelTolerance) ++c.changed;
    if (is_detected(next[e]) != is_detected(field.eps[e])) {
      ++c.flipped;
      c.detected_change += is_detected(next[e]) ? 1 : -1;
    }
  }
  field.eps.swap(next);
  return c;
}

}  // namespace mrfmesh::sample
