// The coupled MRF on face normals plus vertex fitting (normal_mrf.h).
#include "mrfmesh/normal_mrf.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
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
  for (int v : o.pinned) require(v >= 0 && v < num_vertices, "pinned vertex " + std::to_string(v) + " does not exist");
}

// Cut-off function of thesis 8.3: the label of an edge of dihedral angle phi.
double cutoff(double phi, double phi0, double s) { return 1.0 / (1.0 + std::pow(phi / phi0, s)); }

// Median dihedral angle of the interior edges of the normal field N: most edges lie in
// smooth parts, so this measures the noise left in the normals.
double median_angle(const Topology& t, const Positions& N, std::vector<double>& work) {
  work.clear();
  for (int e = 0; e < t.num_edges; ++e)
    if (!t.is_boundary_edge(e)) work.push_back(angle_between(N.row(t.edge_faces[e][0]), N.row(t.edge_faces[e][1])));
  if (work.empty()) return 0;
  std::nth_element(work.begin(), work.begin() + work.size() / 2, work.end());
  return work[work.size() / 2];
}

// The edges continuing each edge along a line: at each end vertex a, the other edge of a
// most nearly opposite to e, if the two make at least `straightness` there (else -1).
// Boundary edges are never continuations (their angle is 0 by convention, not measured).
std::vector<std::array<int, 2>> line_continuations(const Topology& t, const Positions& V, double straightness) {
  const double max_cos = std::cos(straightness);
  std::vector<std::array<int, 2>> cont(t.num_edges, {-1, -1});
  for (int e = 0; e < t.num_edges; ++e) {
    for (int k = 0; k < 2; ++k) {
      const int a = t.edge_vertices[e][k], b = t.edge_vertices[e][1 - k];
      const Vec3 along = (Vec3(V.row(b)) - Vec3(V.row(a))).normalized();
      double best = max_cos;
      for (int c : t.vertex_edges.row(a)) {
        if (c == e || t.is_boundary_edge(c)) continue;
        const auto [x, y] = t.edge_vertices[c];
        const double cos_c = along.dot((Vec3(V.row(x == a ? y : x)) - Vec3(V.row(a))).normalized());
        if (cos_c < best) {
          best = cos_c;
          cont[e][k] = c;
        }
      }
    }
  }
  return cont;
}

struct NormalField {
  const Topology& t;
  Positions m;                // data normals of this round
  std::vector<double> w;      // lambda * a_f / mean a
  Positions n, next;
  std::vector<double> eps;
  int threads;
  std::vector<std::array<int, 2>> continuation;  // line_continuations of this round, or empty
  std::vector<double> phi;                       // dihedral angles of the field n
  std::vector<std::uint8_t> unfolded;            // faces whose data normal this round's unfold turned over
  bool undo_isolated_unfolds = false;            // turn such a face back when it comes out isolated

  // Labels from the field's dihedral angles. `adaptive` labels use the cut-off h of 8.3 on
  // the line-averaged angle and join isolated faces; fixed-threshold labels are binary on
  // each edge's own angle (see NormalMrfOptions::phi0).
  void update_labels(double phi0, double s, bool binary, bool connect_isolated) {
    phi.resize(t.num_edges);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int e = 0; e < t.num_edges; ++e) {
      const auto [f0, f1] = t.edge_faces[e];
      // A boundary edge has no face across to smooth with, and it is no ridge either: label 1
      // (phi_e = 0 on the border, thesis 6.3), so that --labels and --ridges do not report the
      // border as a feature.
      phi[e] = f1 < 0 ? 0.0 : angle_between(n.row(f0), n.row(f1));
    }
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
  void join_isolated_faces() {
    for (int f = 0; f < t.num_faces; ++f) {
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
    const Positions d = m - n;
    Positions x = d, y(t.num_faces, 3);
    for (int it = 0; it < sweeps; ++it) {
      // Linear Jacobi sweep of (w + sum eps) x_f = w d_f + sum_g eps x_g: the smoothing of
      // the normal field without the unit-length constraint (a residual is not a direction).
#pragma omp parallel for schedule(static) num_threads(threads)
      for (int f = 0; f < t.num_faces; ++f) {
        Vec3 acc = w[f] * Vec3(d.row(f));
        double weight = w[f];
        for (int e : t.face_edges[f]) {
          const auto [f0, f1] = t.edge_faces[e];
          const int g = f0 == f ? f1 : f0;
          if (g < 0) continue;
          acc += eps[e] * Vec3(x.row(g));
          weight += eps[e];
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
    for (int f = 0; f < t.num_faces; ++f) work[f] = x.row(f).norm();
    std::vector<double> sorted = work;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double floor = gate * sorted[sorted.size() / 2];
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int f = 0; f < t.num_faces; ++f) {
      if (!(work[f] > floor)) continue;
      double gain = scale * (1 - (floor / work[f]) * (floor / work[f]));
      double smallest = 1;
      for (int e : t.face_edges[f]) smallest = std::min(smallest, eps[e]);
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
      for (int e : t.face_edges[f]) {
        const auto [f0, f1] = t.edge_faces[e];
        const int g = f0 == f ? f1 : f0;
        if (g >= 0) acc += eps[e] * Vec3(n.row(g));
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
    int count = 0;
    for (int f = 0; f < t.num_faces; ++f) {
      Vec3 around = Vec3::Zero();
      for (int e : t.face_edges[f]) {
        const auto [f0, f1] = t.edge_faces[e];
        const int g = f0 == f ? f1 : f0;
        if (g >= 0) around += Vec3(m.row(g));
      }
      if (Vec3(m.row(f)).dot(around) < 0) {
        next.row(f) = -m.row(f);
        unfolded[f] = 1;
        ++count;
      } else {
        next.row(f) = m.row(f);
      }
    }
    m = next;
    return count;
  }

  double energy() const {
    double u = 0;
    for (int f = 0; f < t.num_faces; ++f) u += w[f] * (n.row(f) - m.row(f)).squaredNorm();
    for (int e = 0; e < t.num_edges; ++e)
      if (t.edge_faces[e][1] >= 0) u += eps[e] * (n.row(t.edge_faces[e][0]) - n.row(t.edge_faces[e][1])).squaredNorm();
    return u;
  }
};

// Vertex update fitting the mesh to target normals N: each vertex moves to reduce
// sum_f (n_f . (c_f - v))^2 over its faces, i.e. v += 1/|F_v| sum_f n_f n_f^T (c_f - v)
// (the usual update of normal-filtering denoisers). Gathered per vertex: parallel and exact.
void fit_vertices(const Topology& t, const Triangles& F, const Positions& N, const std::vector<std::uint8_t>& movable,
                  const Positions& V0, double alpha, int threads, Positions& V, Positions& next) {
  next = V;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int v = 0; v < t.num_vertices; ++v) {
    if (!movable[v]) continue;
    const auto faces = t.vertex_faces.row(v);
    if (faces.empty()) continue;
    Vec3 d = Vec3::Zero();
    const Vec3 p = V.row(v);
    for (int f : faces) {
      const Vec3 c = (Vec3(V.row(F(f, 0))) + Vec3(V.row(F(f, 1))) + Vec3(V.row(F(f, 2)))) / 3.0;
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
int untangle_folds(const Topology& t, const Triangles& F, const Positions& N, const std::vector<std::uint8_t>& movable,
                   Positions& V, std::vector<std::uint8_t>& folded) {
  folded.assign(t.num_vertices, 0);
  int faces = 0;
  for (int f = 0; f < t.num_faces; ++f) {
    const Vec3 g = triangle_area_normal(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
    if (g.dot(Vec3(N.row(f))) < 0) {
      ++faces;
      for (int k = 0; k < 3; ++k) folded[F(f, k)] = 1;
    }
  }
  if (faces == 0) return 0;
  const Positions before = V;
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
  NormalField field{t, {}, std::vector<double>(t.num_faces), {}, Positions(t.num_faces, 3), std::vector<double>(t.num_edges, 1.0), threads, {}, {}, {}, false};
  std::vector<double> work;
  std::vector<std::uint8_t> folded;
  for (int round = 1; round <= o.rounds; ++round) {
    field.m = face_normals(V, mesh.F);
    if (o.line_support) field.continuation = line_continuations(t, V, o.line_straightness);
    double mean_area = 0;
    for (int f = 0; f < t.num_faces; ++f) {
      field.w[f] = triangle_area_normal(V.row(mesh.F(f, 0)), V.row(mesh.F(f, 1)), V.row(mesh.F(f, 2))).norm();
      mean_area += field.w[f];
    }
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
      phi0 = fixed ? *o.phi0 : std::max(o.min_phi0, o.threshold_factor * median_angle(t, field.n, work));
      field.update_labels(phi0, o.s, fixed, o.connect_isolated_faces);
      for (int i = 0; i < o.normal_iterations; ++i) field.sweep();
    }
    if (o.bias_correction && t.num_faces > 0) field.restore_smoothing_bias(o.bias_gate, o.bias_gain, o.label_updates * o.normal_iterations, work);
    const Positions before = V;
    for (int i = 0; i < o.vertex_iterations; ++i) {
      untangle_folds(t, mesh.F, field.n, movable, V, folded);
      fit_vertices(t, mesh.F, field.n, movable, mesh.V, o.alpha, threads, V, next);
    }
    NormalMrfRound rec{round, phi0, field.energy(), 0, (V - before).rowwise().norm().mean() / l};
    for (double e : field.eps) rec.ridge_edges += e < 0.5;
    r.trace.push_back(rec);
  }
  r.V = V;
  r.labels = field.eps;
  return r;
}

}  // namespace mrfmesh
