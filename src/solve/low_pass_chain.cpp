// The low-pass's filter step, weights, probes and risk on a part of a mesh (low_pass_chain.h).
#include "solve/low_pass_chain.h"

#include "mrfmesh/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrfmesh::solve::lowpass {
namespace {

// Shortest edge length the inverse-distance weights divide by (mesh scaled to l = 1): a
// zero-length edge then ties its two vertices together instead of dividing by zero.
constexpr double kShortestEdge = 1e-9;
// Added to every clamped cotangent weight (a typical weight is about 0.5).
constexpr double kCotangentFloor = 1e-8;
// The angle scale of the cotangent weights' crease guide, radians: 60 deg, the edge process's
// default feature angle phi_0 (thesis ch. 9; docs/defaults.md, step 4).
constexpr double kCreaseAngle = 60.0 * 3.14159265358979323846 / 180.0;

using Vec6 = Eigen::Matrix<double, 6, 1>;

// A fixed Rademacher sign: +-1 from a SplitMix64 hash of i (no state, so the same for any
// thread count and on every run).
double rademacher(std::uint64_t i) {
  std::uint64_t z = i + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (z >> 63) ? 1.0 : -1.0;
}

}  // namespace

Csr neighbour_lists(const Topology& t) {
  return build_csr(t.num_vertices, [&t](auto&& emit) {
    for (int v = 0; v < t.num_vertices; ++v)
      for (int e : t.vertex_edges.row(v)) emit(v, t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0]);
  });
}

std::vector<double> umbrella_weights(const Topology& t, const Triangles& F, const Csr& neighbours, model::PositionsView X,
                                     UmbrellaWeights kind) {
  std::vector<double> w(neighbours.indices.size(), 1.0);
  // The cotangent weights' crease guide: the unit area-weighted vertex normals of X.
  Positions normals;
  if (kind == UmbrellaWeights::Cotangent) {
    normals = Positions::Zero(X.rows(), 3);
    for (int v = 0; v < t.num_vertices; ++v) {
      Vec3 n = Vec3::Zero();
      for (int f : t.vertex_faces.row(v)) n += triangle_area_normal(X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2)));
      const double len = n.norm();
      if (len > 0) normals.row(v) = (n / len).transpose();
    }
  }
  for (int v = 0; v < neighbours.rows(); ++v) {
    const int begin = neighbours.offsets[v], end = neighbours.offsets[v + 1];
    double sum = 0;
    if (t.vertex_boundary[v]) {
      // A boundary vertex is smoothed along its boundary curve, from its two neighbours on
      // it (Taubin 1995, sec. 5: boundary curves are filtered as curves). Its neighbours
      // inside the surface all lie on one side: their mean is off the boundary by about half
      // an edge, and the umbrella pulled the boundary inwards on every step (the open blade:
      // 5.20 deg / 0.041 l with that pull, against 0.018 l with the boundary held).
      // Uniform weights stay uniform; the others take the curve's own Laplacian, 1 / |e|.
      for (int j = begin; j < end; ++j) {
        const int e = t.vertex_edges.row(v)[j - begin];
        w[j] = !t.is_boundary_edge(e) ? 0.0
               : kind == UmbrellaWeights::Uniform
                   ? 1.0
                   : 1.0 / std::max((X.row(v) - X.row(neighbours.indices[j])).norm(), kShortestEdge);
        sum += w[j];
      }
      for (int j = begin; j < end; ++j) w[j] /= sum;
      continue;
    }
    for (int j = begin; j < end; ++j) {
      if (kind == UmbrellaWeights::InverseDistance) {
        w[j] = 1.0 / std::max((X.row(v) - X.row(neighbours.indices[j])).norm(), kShortestEdge);
      } else if (kind == UmbrellaWeights::Cotangent) {
        // Slot j is edge vertex_edges(v, j - begin) (neighbour_lists); a negative weight (an
        // obtuse pair of angles) would push the vertex away from its neighbour: clamped, with
        // a floor so that a vertex whose every weight is clamped takes the uniform mean.
        const int e = t.vertex_edges.row(v)[j - begin];
        const auto [a, b] = t.edge_vertices[e];
        double cot = 0;
        for (int c : t.opposite_corners(e)) {
          if (c < 0) continue;
          const Vec3 u = (X.row(a) - X.row(c)).transpose(), x = (X.row(b) - X.row(c)).transpose();
          cot += u.dot(x) / std::max(u.cross(x).norm(), kShortestEdge * kShortestEdge);
        }
        // Across a crease of the pilot the two ends' normals part: the weight fades with the
        // angle between them, on the scale of the thesis's crease angle (the edge process's
        // phi_0, ch. 9). Area-weighted normals, unlike the dihedral angle of two faces, do
        // not swing on long thin triangles.
        const double c = std::clamp(normals.row(v).dot(normals.row(neighbours.indices[j])), -1.0, 1.0);
        const double angle = std::acos(c) / kCreaseAngle;
        w[j] = std::max(cot / 2, 0.0) * std::exp(-angle * angle) + kCotangentFloor;
      }
      sum += w[j];
    }
    for (int j = begin; j < end; ++j) w[j] /= sum;
  }
  return w;
}

void start_row(Pair& start, Eigen::Index v, const Vec3& x, double l, bool movable, std::uint64_t id) {
  start.block<1, 3>(v, 0) = x.transpose() / l;
  for (int k = 0; k < 3; ++k) start(v, 3 + k) = movable ? rademacher(3 * id + static_cast<std::uint64_t>(k)) : 0.0;
}

void umbrella_step(const Csr& neighbours, const std::vector<double>& w, const std::vector<std::uint8_t>& movable, double c,
                   int threads, const Pair& Y, Pair& out) {
  out.resize(Y.rows(), 6);
  const int n = neighbours.rows();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < n; ++v) {
    const int begin = neighbours.offsets[v], end = neighbours.offsets[v + 1];
    if (!movable[v] || begin == end) {
      out.row(v) = Y.row(v);
      continue;
    }
    Vec6 mean = Vec6::Zero();
    for (int j = begin; j < end; ++j) mean += w[j] * Y.row(neighbours.indices[j]).transpose();
    out.row(v) = Y.row(v) + c * (mean.transpose() - Y.row(v));
  }
}

IterationSums iteration_sums(const Topology& t, const Triangles& F, const Pair& start, const Pair& Y, const Ownership& owned,
                             double s2, bool square, int threads, Pair& spare) {
  const model::PositionsView X = Y.leftCols<3>(), X0 = start.leftCols<3>();
  Positions own;
  if (3 * static_cast<Eigen::Index>(t.num_faces) > spare.size()) own.resize(t.num_faces, 3);
  const Eigen::Map<Positions> faces(own.size() > 0 ? own.data() : spare.data(), t.num_faces, 3);
  model::face_area_normals(t, F, X, threads, faces);
  // Each sum exact (util::ExactSum), so that a mesh split into blocks adds up to the same bits.
  IterationSums total;
  const int n = static_cast<int>(Y.rows());
#pragma omp parallel num_threads(threads)
  {
    IterationSums local;
#pragma omp for schedule(static) nowait
    for (int v = 0; v < n; ++v) {
      if (!owned.vertex(v)) continue;
      const double move = model::normal_residual_term(t, faces, X, X0, v);
      const double probe = start.block<1, 3>(v, 3).dot(Y.block<1, 3>(v, 3));
      local.move.add(move);
      local.trace.add(probe);
      if (square) {
        const double r = move + 2 * s2 * probe / 3;
        local.square.add(r * r);
      }
    }
#pragma omp critical
    total.add(local);
  }
  return total;
}

double relaxed_step(double s2, double mean_move, double mean_trace) {
  if (!(mean_move > 0)) return 1.0;
  return std::clamp(s2 * (1 - mean_trace) / mean_move, std::numeric_limits<double>::min(), 1.0);
}

void relax(const Pair& start, double t, Pair& Y) {
  if (t < 1) Y = start + t * (Y - start);
}

bool ChainRisk::add(const IterationSums& s) {
  ++iterations_;
  const double rss = s.move.value();
  const double trace = s.trace.value() / 3;  // the mean of the three probes
  const double n = static_cast<double>(free_);
  double risk = (rss + 2 * s2_ * trace) / n - s2_;
  double step = iterations_ == 1 ? relaxed_step(s2_, rss / n, trace / n) : 1.0;  // (above)
  const double move = std::sqrt(rss / static_cast<double>(vertices_));  // a whole pair's
  if (iterations_ == 1 && step * move > cap_) step = cap_ / move;        // the discrepancy bound (above)
  if (step < 1) risk = step * step * rss / n + 2 * s2_ * (1 - step + step * trace / n) - s2_;
  if (iterations_ > 1 && move > cap_) risk = std::numeric_limits<double>::infinity();
  risks_.push_back(risk);
  moves_.push_back(step * move);
  if (risk < best_risk_) {
    since_best_ = 0;
    best_iteration_ = iterations_;
    best_risk_ = risk;
    // The error of a whole pair's risk (the one-standard-error rule needs it from the second on).
    best_error_ = iterations_ >= 2 ? risk_error(s.square, risk, s2_, free_) : 0.0;
    if (iterations_ == 1) first_step_ = step;
    return true;
  }
  ++since_best_;
  return false;
}

int ChainRisk::kept_iteration() const {
  if (best_iteration_ < 2) return best_iteration_;
  int k = 2;
  while (risks_[k - 1] > best_risk_ + best_error_) ++k;
  return k;
}

double risk_error(const util::ExactSum& square, double risk, double s2, long long free_vertices) {
  // The terms r_v have mean risk + sigma^2 (the risk is their mean minus sigma^2).
  const double n = static_cast<double>(free_vertices), mean = risk + s2;
  return std::sqrt(std::max(0.0, square.value() / n - mean * mean) / n);
}

namespace {

// The lowest risk among the chains that took an iterate and pass `among` (the first on a tie).
template <class Among>
int lowest(const std::vector<ChainChoice>& chains, Among among) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(chains.size()); ++i)
    if (chains[i].iterations > 0 && among(chains[i]) && (best < 0 || chains[i].risk < chains[best].risk)) best = i;
  return best;
}

}  // namespace

void describe_chain(const ChainChoice& c, LowPassResult& r) {
  r.iterations = c.iterations;
  r.first_step = c.first_step;
  r.risk = c.risk;
  r.pass_band = c.band;
  r.weights = c.weights;
  r.normal_move = c.move;
}

int pilot_chain(const std::vector<ChainChoice>& chains) {
  return lowest(chains, [](const ChainChoice&) { return true; });
}

int choose_chain(const std::vector<ChainChoice>& chains, const std::function<double(int)>& error) {
  const int best = lowest(chains, [](const ChainChoice&) { return true; });
  const int uniform = lowest(chains, [](const ChainChoice& c) { return c.weights == UmbrellaWeights::Uniform; });
  if (best >= 0 && uniform >= 0 && uniform != best && chains[uniform].risk <= chains[best].risk + error(best)) return uniform;
  return best;
}

}  // namespace mrfmesh::solve::lowpass
