// The coupled MRF on face normals plus vertex fitting (normal_mrf.h).
#include "mrfmesh/normal_mrf.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "model/discrepancy.h"
#include "sample/threads.h"

namespace mrfmesh {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw UsageError(what);
}

void validate(const NormalMrfOptions& o, int num_vertices) {
  require(o.rounds >= 1 && o.label_updates >= 1 && o.normal_iterations >= 1 && o.vertex_iterations >= 1,
          "iteration counts must be at least 1");
  require(std::isfinite(o.lambda) && o.lambda >= 0, "lambda must be a finite number >= 0");
  require(std::isfinite(o.alpha) && o.alpha >= 0 && o.alpha < 1, "alpha must be in [0, 1)");
  require(std::isfinite(o.s) && o.s > 0, "the cut-off steepness s must be a finite number > 0");
  require(std::isfinite(o.threshold_factor) && o.threshold_factor > 0, "the threshold factor must be > 0");
  require(std::isfinite(o.min_phi0) && o.min_phi0 > 0 && o.min_phi0 < std::numbers::pi, "phi0 must be in (0, 180) degrees");
  require(!o.phi0 || (std::isfinite(*o.phi0) && *o.phi0 > 0 && *o.phi0 < std::numbers::pi),
          "phi0 must be in (0, 180) degrees");
  require(std::isfinite(o.line_straightness) && o.line_straightness > 0 && o.line_straightness <= std::numbers::pi,
          "the line straightness must be in (0, 180] degrees");
  require(std::isfinite(o.bias_gate) && o.bias_gate >= 0, "the bias gate must be a finite number >= 0");
  require(std::isfinite(o.bias_gain) && o.bias_gain >= 0, "the bias gain must be a finite number >= 0");
  require(o.threads >= 0, "threads must be >= 0 (0 = all cores)");
  require(!std::isnan(o.max_vertex_move) && o.max_vertex_move >= 0, "the vertex move bound must be >= 0");
  require(!std::isnan(o.stop_above_move) && o.stop_above_move >= 0, "the discrepancy bound must be >= 0");
  for (int v : o.pinned) require(v >= 0 && v < num_vertices, "pinned vertex " + std::to_string(v) + " does not exist");
}

// Cut-off function of thesis 8.3: the label of an edge of dihedral angle phi.
double cutoff(double phi, double phi0, double s) { return 1.0 / (1.0 + std::pow(phi / phi0, s)); }

// The element at index count/2 of the sorted values[i] with keep(i) (the median the code
// always took: nth_element's middle element), or 0 when none is kept. All values must be
// >= +0 and not NaN (angles, norms): then their bit patterns sort like the values, and a
// parallel histogram of the top 16 bits (sign, exponent, 4 mantissa bits) finds the bucket
// that holds the median; nth_element then runs on that bucket only. A serial nth_element
// over the 3M edges of the 1M-vertex cube took a tenth of the run time, 50 times a round.
// The value is the order statistic, so it is the same as before and for any thread count.
template <class Keep>
double median_of_nonnegative(const std::vector<double>& values, Keep keep, int threads, std::vector<double>& work) {
  constexpr int kBuckets = 1 << 16;
  const auto bucket = [](double x) { return static_cast<int>(std::bit_cast<std::uint64_t>(x) >> 48); };
  const int size = static_cast<int>(values.size());
  std::vector<long long> hist(kBuckets, 0);
#pragma omp parallel num_threads(threads)
  {
    std::vector<long long> local(kBuckets, 0);
#pragma omp for schedule(static) nowait
    for (int i = 0; i < size; ++i)
      if (keep(i)) ++local[bucket(values[i])];
#pragma omp critical
    for (int b = 0; b < kBuckets; ++b) hist[b] += local[b];  // integer sums: exact in any order
  }
  long long count = 0;
  for (long long h : hist) count += h;
  if (count == 0) return 0;
  long long rank = count / 2;
  int b = 0;
  while (rank >= hist[b]) rank -= hist[b++];
  work.clear();
  for (int i = 0; i < size; ++i)
    if (keep(i) && bucket(values[i]) == b) work.push_back(values[i]);
  std::nth_element(work.begin(), work.begin() + rank, work.end());
  return work[rank];
}

// Median dihedral angle of the interior edges, phi the angles of the normal field
// (NormalField::compute_angles; they were computed twice before, once here): most edges
// lie in smooth parts, so this measures the noise left in the normals.
double median_angle(const Topology& t, const std::vector<double>& phi, int threads, std::vector<double>& work) {
  return median_of_nonnegative(phi, [&t](int e) { return !t.is_boundary_edge(e); }, threads, work);
}

// The edges continuing each edge along a line: at each end vertex a, the other edge of a
// most nearly opposite to e, if the two make at least `straightness` there (else -1).
// Boundary edges are never continuations (their angle is 0 by convention, not measured).
// Each edge writes only its own entry: parallel, and the same for any thread count. Into
// `cont`, with `unit` as scratch: both are kept across rounds (fresh 100 MB a round were
// page faults, 3% of the 1M-vertex run).
void line_continuations(const Topology& t, const Positions& V, double straightness, int threads,
                        std::vector<std::array<int, 2>>& cont, std::vector<Vec3>& unit) {
  const double max_cos = std::cos(straightness);
  // The unit vector of each edge once, instead of once per edge end it is compared at (a
  // dozen times). Seen from the other end it is the exact negation: q - p = -(p - q) and
  // the norm and the division are symmetric in sign, so the cosines are the same bits.
  unit.resize(t.num_edges);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int e = 0; e < t.num_edges; ++e) {
    const auto [x, y] = t.edge_vertices[e];
    unit[e] = (Vec3(V.row(y)) - Vec3(V.row(x))).normalized();
  }
  cont.resize(t.num_edges);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int e = 0; e < t.num_edges; ++e) {
    cont[e] = {-1, -1};
    for (int k = 0; k < 2; ++k) {
      const int a = t.edge_vertices[e][k];
      const Vec3 along = k == 0 ? unit[e] : Vec3(-unit[e]);
      double best = max_cos;
      for (int c : t.vertex_edges.row(a)) {
        if (c == e || t.is_boundary_edge(c)) continue;
        const int x = t.edge_vertices[c][0];
        const double cos_c = along.dot(x == a ? unit[c] : Vec3(-unit[c]));
        if (cos_c < best) {
          best = cos_c;
          cont[e][k] = c;
        }
      }
    }
  }
}

struct NormalField {
  const Topology& t;
  Positions m{};              // data normals of this round
  std::vector<double> w{};    // lambda * a_f / mean a
  Positions n{}, next{};
  std::vector<double> eps{};
  int threads = 1;
  std::vector<std::array<int, 2>> continuation{};  // line_continuations of this round, or empty
  std::vector<double> phi{};                       // dihedral angles of the field n
  std::vector<std::uint8_t> unfolded{};            // faces whose data normal this round's unfold turned over
  bool undo_isolated_unfolds = false;            // turn such a face back when it comes out isolated

  // Per-face copies of the edge structure, for the sweeps (50 per round): the face across
  // each edge of f (-1 on the border) once per call, and the labels of f's edges after each
  // label update. The sweeps then read two contiguous rows per face instead of chasing
  // face_edges -> edge_faces -> eps. Same values, same order of summation: same result.
  std::vector<std::array<int, 3>> across{};
  std::vector<std::array<double, 3>> face_eps{};
  // Scratch reused across rounds (fresh 50 MB buffers each round cost page faults).
  Positions d{}, x{}, y{};
  std::vector<double> sorted{};
  std::vector<std::uint8_t> candidate{};

  void build_across() {
    across.resize(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f)
      for (int k = 0; k < 3; ++k) {
        const auto [f0, f1] = t.edge_faces[t.face_edges[f][k]];
        across[f][k] = f0 == f ? f1 : f0;
      }
  }

  void refresh_face_eps() {
    face_eps.resize(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f)
      for (int k = 0; k < 3; ++k) face_eps[f][k] = eps[t.face_edges[f][k]];
  }

  // The dihedral angles phi of the field n (used by the median and by the labels).
  void compute_angles() {
    phi.resize(t.num_edges);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int e = 0; e < t.num_edges; ++e) {
      const auto [f0, f1] = t.edge_faces[e];
      // A boundary edge has no face across to smooth with, and it is no ridge either: label 1
      // (phi_e = 0 on the border, thesis 6.3), so that --labels and --ridges do not report the
      // border as a feature.
      phi[e] = f1 < 0 ? 0.0 : angle_between(n.row(f0), n.row(f1));
    }
  }

  // Labels from the field's dihedral angles phi (compute_angles first). `adaptive` labels use
  // the cut-off h of 8.3 on the line-averaged angle and join isolated faces; fixed-threshold
  // labels are binary on each edge's own angle (see NormalMrfOptions::phi0).
  void update_labels(double phi0, double s, bool binary, bool connect_isolated) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int e = 0; e < t.num_edges; ++e) {
      if (t.is_boundary_edge(e)) {
        eps[e] = 1.0;
      } else if (binary) {
        eps[e] = phi[e] > phi0 ? 0.0 : 1.0;
      } else {
        eps[e] = cutoff(line_average(e), phi0, s);
      }
    }
    if (connect_isolated && !binary) join_isolated_faces();
    refresh_face_eps();
  }

  // The mean angle of e and the edges continuing it. On fandisk (sigma 0.1) a 22-degree
  // crease edge read 4 degrees in the noisy field while its neighbours along the crease read
  // 20-45: alone it was smoothed away, and the crease next to it grew to 76 degrees instead.
  double line_average(int e) const {
    if (continuation.empty()) return phi[e];
    double sum = phi[e];
    int count = 1;
    for (int c : continuation[e])
      if (c >= 0) {
        sum += phi[c];
        ++count;
      }
    return sum / count;
  }

  // A face with all three labels below 1/2 is smoothed with nothing and keeps its noisy
  // normal; at a cube corner (sigma 0.1, seed 1) such a face pulled the corner vertex 0.4 l
  // off. A real feature rarely cuts a single triangle out on all sides, so the edge to the
  // neighbour nearest in normal is made smooth. Serial: a face reads labels another face
  // may set, and the order must not depend on the thread count.
  //
  // An isolated face that the unfold turned over (undo_isolated_unfolds, the first round) is
  // turned back first: an unfolded face should agree with the neighbours it was turned
  // towards, and one that agrees with none of them was no fold. The unfold's reference, the
  // sum of three neighbours' normals, fails where they lie on different planes: at the cube
  // corner (5,5,-5) of sigma 0.1, seed 1, it turned a face 35 degrees off its plane to 145,
  // which was then joined to the bottom face and cut the corner (docs/defaults.md).
  //
  // Labels only ever rise to 1 in this loop, so a face with a label >= 1/2 before it stays
  // joined: a parallel pre-pass marks the few faces that may be isolated, and the serial
  // loop (unchanged, in face order) visits only those.
  void join_isolated_faces() {
    candidate.resize(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) {
      const auto& fe = t.face_edges[f];
      candidate[f] = eps[fe[0]] < 0.5 && eps[fe[1]] < 0.5 && eps[fe[2]] < 0.5;
    }
    for (int f = 0; f < t.num_faces; ++f) {
      if (!candidate[f]) continue;
      int nearest = -1;
      bool isolated = true;
      for (int e : t.face_edges[f]) {
        if (eps[e] >= 0.5) {
          isolated = false;
          break;
        }
        if (!t.is_boundary_edge(e) && (nearest < 0 || phi[e] < phi[nearest])) nearest = e;
      }
      if (!isolated) continue;
      if (undo_isolated_unfolds && unfolded[f]) {
        unfolded[f] = 0;  // once: the face is now joined in its original orientation
        m.row(f) = -m.row(f);
        n.row(f) = -n.row(f);
        nearest = -1;
        for (int e : t.face_edges[f]) {
          if (t.is_boundary_edge(e)) continue;
          phi[e] = std::numbers::pi - phi[e];
          if (nearest < 0 || phi[e] < phi[nearest]) nearest = e;
        }
      }
      if (nearest >= 0) eps[nearest] = 1.0;
    }
  }

  // Twicing (Tukey) against the flattening of curved parts: the part of the residual
  // d = m - n that survives the same smoothing again is the signal the smoothing removed
  // (noise averages out, curvature does not); it is added back where it stands out from
  // the median face, which lies in a flat or evenly curved part where smoothing is unbiased.
  void restore_smoothing_bias(double gate, double scale, int sweeps, std::vector<double>& work) {
    d = m - n;
    x = d;
    y.resize(t.num_faces, 3);
    for (int it = 0; it < sweeps; ++it) {
      // Linear Jacobi sweep of (w + sum eps) x_f = w d_f + sum_g eps x_g: the smoothing of
      // the normal field without the unit-length constraint (a residual is not a direction).
#pragma omp parallel for schedule(static) num_threads(threads)
      for (int f = 0; f < t.num_faces; ++f) {
        Vec3 acc = w[f] * Vec3(d.row(f));
        double weight = w[f];
        for (int k = 0; k < 3; ++k) {
          const int g = across[f][k];
          if (g < 0) continue;
          acc += face_eps[f][k] * Vec3(x.row(g));
          weight += face_eps[f][k];
        }
        if (weight > 0) {
          y.row(f) = (acc / weight).transpose();
        } else {
          y.row(f) = x.row(f);
        }
      }
      x.swap(y);
    }
    work.resize(t.num_faces);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) work[f] = x.row(f).norm();
    const double floor = gate * median_of_nonnegative(work, [](int) { return true; }, threads, sorted);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) {
      if (!(work[f] > floor)) continue;
      double gain = scale * (1 - (floor / work[f]) * (floor / work[f]));
      double smallest = 1;
      for (double e : face_eps[f]) smallest = std::min(smallest, e);
      const Vec3 corrected = Vec3(n.row(f)) + gain * smallest * Vec3(x.row(f));
      if (corrected.norm() > 0) n.row(f) = corrected.normalized().transpose();
    }
  }

  // One Jacobi sweep: n_f <- normalise(w_f m_f + sum_g eps_fg n_g), the minimiser of U_N
  // in n_f with the neighbours fixed (up to the unit-length constraint).
  void sweep() {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) {
      Vec3 acc = w[f] * Vec3(m.row(f));
      for (int k = 0; k < 3; ++k) {
        const int g = across[f][k];
        if (g >= 0) acc += face_eps[f][k] * Vec3(n.row(g));
      }
      const double len = acc.norm();
      if (len > 0) {
        next.row(f) = (acc / len).transpose();
      } else {
        next.row(f) = n.row(f);
      }
    }
    n.swap(next);
  }

  // A face whose normal points against the sum of its neighbours' normals is folded over
  // (noise pushed a vertex through the surface; no feature turns the surface back on itself
  // across all three edges): its data normal is turned back, and the vertex fit unfolds it.
  int unfold_data_normals() {
    unfolded.assign(t.num_faces, 0);
    next.resize(t.num_faces, 3);
    int count = 0;
    // Each face reads m and writes only its own rows (integer count: exact in any order).
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : count)
    for (int f = 0; f < t.num_faces; ++f) {
      Vec3 around = Vec3::Zero();
      for (int g : across[f])
        if (g >= 0) around += Vec3(m.row(g));
      if (Vec3(m.row(f)).dot(around) < 0) {
        next.row(f) = -m.row(f);
        unfolded[f] = 1;
        ++count;
      } else {
        next.row(f) = m.row(f);
      }
    }
    m.swap(next);  // next is scratch: the sweeps overwrite all of it
    return count;
  }

  // The terms are computed in parallel into `terms`, the sum is taken serially in the order
  // it always had (faces, then interior edges), so that it does not depend on the threads.
  double energy(std::vector<double>& terms) const {
    terms.resize(static_cast<size_t>(t.num_faces) + t.num_edges);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) terms[f] = w[f] * (n.row(f) - m.row(f)).squaredNorm();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int e = 0; e < t.num_edges; ++e)
      terms[t.num_faces + e] = t.edge_faces[e][1] >= 0
                                   ? eps[e] * (n.row(t.edge_faces[e][0]) - n.row(t.edge_faces[e][1])).squaredNorm()
                                   : 0.0;
    double u = 0;  // boundary terms are +0.0: adding them leaves u's bits unchanged
    for (double term : terms) u += term;
    return u;
  }
};

// Vertex update fitting the mesh to target normals N: each vertex moves to reduce
// sum_f (n_f . (c_f - v))^2 over its faces, i.e. v += 1/|F_v| sum_f n_f n_f^T (c_f - v)
// (the usual update of normal-filtering denoisers). Gathered per vertex: parallel and exact.
// The face centroids go first into `centroid` (each was computed three times, once per
// corner; the same expression gives the same bits).
void fit_vertices(const Topology& t, const Triangles& F, const Positions& N, const std::vector<std::uint8_t>& movable,
                  const Positions& V0, double alpha, int threads, Positions& V, Positions& next, Positions& centroid) {
  next.resize(V.rows(), 3);
  centroid.resize(F.rows(), 3);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int f = 0; f < t.num_faces; ++f)
    centroid.row(f) = ((Vec3(V.row(F(f, 0))) + Vec3(V.row(F(f, 1))) + Vec3(V.row(F(f, 2)))) / 3.0).transpose();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < t.num_vertices; ++v) {
    const auto faces = t.vertex_faces.row(v);
    if (!movable[v] || faces.empty()) {
      next.row(v) = V.row(v);
      continue;
    }
    Vec3 d = Vec3::Zero();
    const Vec3 p = V.row(v);
    for (int f : faces) {
      const Vec3 c = centroid.row(f);
      const Vec3 n = N.row(f);
      d += n * n.dot(c - p);
    }
    // With the likelihood of thesis 6.5: a gradient step on alpha |v0 - v|^2 as well.
    next.row(v) = (p + d / static_cast<double>(faces.size()) + alpha * (Vec3(V0.row(v)) - p)).transpose();
  }
  V.swap(next);
}

// Folds: a face whose geometric normal points against its target normal is turned over in
// the tangent plane, which moves along the normals cannot undo. Each vertex of such a face
// moves to the centroid of its neighbours (an umbrella step), the standard untangling move;
// the following fits put it back on the target planes.
// The face test (run 60 times, finding folds in few of them) and the vertex moves, which
// read only `before`, are parallel; the flags are set serially from the few folded faces.
int untangle_folds(const Topology& t, const Triangles& F, const Positions& N, const std::vector<std::uint8_t>& movable,
                   int threads, Positions& V, std::vector<std::uint8_t>& folded, std::vector<std::uint8_t>& face_folded,
                   Positions& before) {
  face_folded.resize(t.num_faces);
  int faces = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : faces)
  for (int f = 0; f < t.num_faces; ++f) {
    const Vec3 g = triangle_area_normal(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
    face_folded[f] = g.dot(Vec3(N.row(f))) < 0;
    faces += face_folded[f];
  }
  folded.assign(t.num_vertices, 0);
  if (faces == 0) return 0;
  for (int f = 0; f < t.num_faces; ++f)
    if (face_folded[f])
      for (int k = 0; k < 3; ++k) folded[F(f, k)] = 1;
  before = V;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < t.num_vertices; ++v) {
    if (!folded[v] || !movable[v]) continue;
    Vec3 c = Vec3::Zero();
    for (int e : t.vertex_edges.row(v)) {
      const auto [a, b] = t.edge_vertices[e];
      c += Vec3(before.row(a == v ? b : a));
    }
    // Only the tangential part of the step: the offset along the surface normal is the
    // fit's business, and moving it here would pull the vertex off the target planes.
    Vec3 nv = Vec3::Zero();
    for (int f : t.vertex_faces.row(v)) nv += Vec3(N.row(f));
    const Vec3 p = before.row(v);
    Vec3 step = c / static_cast<double>(t.vertex_edges.row_size(v)) - p;
    if (nv.norm() > 0) step -= nv.normalized() * nv.normalized().dot(step);
    V.row(v) = (p + step).transpose();
  }
  return faces;
}

// The data bound: every vertex is put back into the ball of radius `radius` around its input
// position (the nearest point of the ball), a set that holds the clean position with high
// probability when the radius is a high quantile of the noise (denoise.h).
void clamp_moves(const Positions& V0, double radius, int threads, Positions& V) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Vec3 d = Vec3(V.row(v)) - Vec3(V0.row(v));
    const double len = d.norm();
    if (len > radius) V.row(v) = (Vec3(V0.row(v)) + d * (radius / len)).transpose();
  }
}

}  // namespace

NormalMrfResult smooth_normal_mrf(const Mesh& mesh, const Topology& t, const NormalMrfOptions& o) {
  validate(o, mesh.num_vertices());
  const int threads = sample::resolve_threads(o.threads);
  const double l = mean_edge_length(t, mesh.V);
  if (!(l > 0) || !std::isfinite(l)) throw InputError("the mesh has no edge of positive length");
  std::vector<std::uint8_t> movable(mesh.num_vertices(), 1);
  for (int v : o.pinned) movable[v] = 0;

  NormalMrfResult r;
  Positions V = mesh.V, next;
  NormalField field{.t = t,
                    .w = std::vector<double>(t.num_faces),
                    .next = Positions(t.num_faces, 3),
                    .eps = std::vector<double>(t.num_edges, 1.0),
                    .threads = threads};
  field.build_across();
  std::vector<double> work;
  std::vector<std::uint8_t> folded, face_folded;
  Positions centroid, before_untangle, round_start;
  std::vector<Vec3> unit_edges;
  for (int round = 1; round <= o.rounds; ++round) {
    // The data normals as face_normals(V, F) computes them, and the areas; parallel per face,
    // the mean summed serially in face order as before.
    field.m.resize(t.num_faces, 3);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) {
      const auto a = V.row(mesh.F(f, 0)), b = V.row(mesh.F(f, 1)), c = V.row(mesh.F(f, 2));
      field.m.row(f) = triangle_unit_normal(a, b, c).transpose();
      field.w[f] = triangle_area_normal(a, b, c).norm();
    }
    if (o.line_support) line_continuations(t, V, o.line_straightness, threads, field.continuation, unit_edges);
    double mean_area = 0;
    for (int f = 0; f < t.num_faces; ++f) mean_area += field.w[f];
    mean_area /= std::max(1, t.num_faces);
    for (double& w : field.w) w = mean_area > 0 ? o.lambda * w / mean_area : o.lambda;
    field.unfold_data_normals();
    // Only in the first round, on the raw noisy normals: undoing in later rounds as well
    // added flipped faces (27 against 22 on the 36 benchmark runs) for the same quality.
    field.undo_isolated_unfolds = o.undo_isolated_unfolds && round == 1;
    field.n = field.m;
    double phi0 = 0;
    for (int k = 0; k < o.label_updates; ++k) {
      // A fixed threshold applies from the second half of the rounds on: the first half
      // denoises with the adaptive threshold, which keeps every feature, so that noise on a
      // ridge does not push some of its edges below phi_0 and unzip it (thesis 11.2: the order
      // of denoising and labeling matters on noisy input).
      const bool fixed = o.phi0 && 2 * round > o.rounds;
      field.compute_angles();
      phi0 = fixed ? *o.phi0 : std::max(o.min_phi0, o.threshold_factor * median_angle(t, field.phi, threads, work));
      field.update_labels(phi0, o.s, fixed, o.connect_isolated_faces);
      for (int i = 0; i < o.normal_iterations; ++i) field.sweep();
    }
    if (o.bias_correction && t.num_faces > 0) field.restore_smoothing_bias(o.bias_gate, o.bias_gain, o.label_updates * o.normal_iterations, work);
    round_start = V;
    for (int i = 0; i < o.vertex_iterations; ++i) {
      untangle_folds(t, mesh.F, field.n, movable, threads, V, folded, face_folded, before_untangle);
      fit_vertices(t, mesh.F, field.n, movable, mesh.V, o.alpha, threads, V, next, centroid);
      if (std::isfinite(o.max_vertex_move)) clamp_moves(mesh.V, o.max_vertex_move * l, threads, V);
    }
    NormalMrfRound rec{round, phi0, field.energy(work), 0, (V - round_start).rowwise().norm().mean() / l,
                       model::normal_residual_rms(t, mesh.F, V, mesh.V, threads) / l};
    for (double e : field.eps) rec.ridge_edges += e < 0.5;
    r.trace.push_back(rec);
    if (rec.normal_move > o.stop_above_move) {
      r.stopped_above_move = true;
      break;
    }
  }
  r.V = V;
  r.labels = field.eps;
  return r;
}

}  // namespace mrfmesh
