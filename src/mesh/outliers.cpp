// Impulsive noise: the leave-one-out test and its passes (outliers.h).
#include "mesh/outliers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <iterator>
#include <optional>

#include <Eigen/Dense>

#include "mesh/local_fit.h"
#include "mrfmesh/geometry.h"
#include "util/threads.h"
#include "util/bisect.h"

namespace mrfmesh::outliers {
namespace {

constexpr int kQuadric = 6;           // coefficients of the quadric height field
constexpr int kMinPoints = kQuadric + 4;  // at least 4 residual degrees of freedom
constexpr double kTrim = 3.0;         // residual RMS multiples beyond which a point is left out once
constexpr double kScreen = 0.5;       // the screen's share of the threshold (is_outlier)

using Vec6 = Eigen::Matrix<double, kQuadric, 1>;
using Mat6 = Eigen::Matrix<double, kQuadric, kQuadric>;

Vec6 monomials(double x, double y) {
  Vec6 m;
  m << 1.0, x, y, x * x, x * y, y * y;
  return m;
}

// The least-squares quadric through the points of `local` (x, y, h per row) with keep[i]: its
// coefficients c, the residual RMS, and the leverage m^T (M^T M)^-1 m of the point `at` (its
// monomials m): the variance of the fit's value there in units of the noise's. False when too
// few points or the points lie on a curve.
bool fit_quadric(const std::vector<Vec3>& local, const std::vector<char>& keep, const Vec6& at, Vec6& c, double& rms,
                 double& leverage) {
  Mat6 A = Mat6::Zero();
  Vec6 rhs = Vec6::Zero();
  int k = 0;
  for (size_t i = 0; i < local.size(); ++i) {
    if (!keep[i]) continue;
    const Vec6 m = monomials(local[i].x(), local[i].y());
    A.selfadjointView<Eigen::Lower>().rankUpdate(m);
    rhs += local[i].z() * m;
    ++k;
  }
  if (k < kMinPoints) return false;
  const Eigen::LDLT<Mat6, Eigen::Lower> ldlt(A);
  const auto d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-12 * d.maxCoeff())) return false;
  c = ldlt.solve(rhs);
  leverage = at.dot(ldlt.solve(at));
  double rss = 0;
  for (size_t i = 0; i < local.size(); ++i)
    if (keep[i]) {
      const double r = local[i].z() - monomials(local[i].x(), local[i].y()).dot(c);
      rss += r * r;
    }
  rms = std::sqrt(rss / (k - kQuadric));
  return true;
}

}  // namespace

double family_wise_z(int n) {
  // P(|N(0, 1)| > z) = erfc(z / sqrt 2), decreasing in z: bisection to the last bit.
  const double p = kFamilyWiseP / std::max(1, n);
  return util::bisect(0, 40, [p](double z) { return std::erfc(z / std::sqrt(2.0)) > p; });
}

bool test_vertex(const Topology& t, const Positions& X, int v, double sigma, double z, Vec3& position,
                 std::vector<int>& ring) {
  local_fit::closed_two_ring(t, v, ring);
  ring.erase(std::find(ring.begin(), ring.end(), v));  // leave one out
  const int k = static_cast<int>(ring.size());
  if (k < kMinPoints) return false;
  // The frame: the principal axes of the two-ring without v (v's own faces would tilt with it).
  Vec3 centre = Vec3::Zero();
  for (int u : ring) centre += X.row(u).transpose();
  centre /= k;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int u : ring) {
    const Vec3 d = X.row(u).transpose() - centre;
    cov += d * d.transpose();
  }
  const double radius = std::sqrt(cov.trace() / k);  // the fit runs on the patch scaled to radius 1
  if (!(radius > 0)) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes;
  axes.computeDirect(cov / (radius * radius));
  const Vec3 n = axes.eigenvectors().col(0), a = axes.eigenvectors().col(2), b = axes.eigenvectors().col(1);
  std::vector<Vec3> local(k);
  for (int i = 0; i < k; ++i) {
    const Vec3 d = (X.row(ring[i]).transpose() - centre) / radius;
    local[i] = Vec3(d.dot(a), d.dot(b), d.dot(n));
  }
  const Vec3 d = (X.row(v).transpose() - centre) / radius;
  const Vec6 at = monomials(d.dot(a), d.dot(b));
  std::vector<char> keep(k, 1);
  Vec6 c;
  double rms = 0, leverage = 0;
  if (!fit_quadric(local, keep, at, c, rms, leverage)) return false;
  // Trimmed once: another outlier among the points would lift the fit and its RMS.
  int kept = 0, fitted = k;  // fitted: the points of the fit in use
  for (int i = 0; i < k; ++i) {
    keep[i] = std::abs(local[i].z() - monomials(local[i].x(), local[i].y()).dot(c)) <= kTrim * rms;
    kept += keep[i];
  }
  if (kept < k && kept >= kMinPoints) {
    Vec6 trimmed;
    double trimmed_rms = 0, trimmed_leverage = 0;
    if (fit_quadric(local, keep, at, trimmed, trimmed_rms, trimmed_leverage))
      c = trimmed, rms = trimmed_rms, leverage = trimmed_leverage, fitted = kept;
  }
  // The two-ring must be a smooth surface within the noise, or it predicts nothing: its RMS
  // at most the family-wise upper quantile of sigma sqrt(chi2_nu / nu) (Wilson-Hilferty, the
  // same z). Features of clean CAD parts fail here (joint: 400 sigma), true outliers of the
  // impulsive cases do not (at most 3.3 sigma, most below 2).
  if (!(rms * radius <= sigma * local_fit::chi_ratio_quantile(fitted - kQuadric, z))) return false;
  // The studentized deleted residual: the prediction's own error counts too, so a vertex
  // outside its ring's footprint (the fit extrapolated: a thin limb, a boundary) needs more.
  const double height = d.dot(n) - at.dot(c);
  if (!(std::abs(height) > z * std::max(rms, sigma / radius) * std::sqrt(1 + leverage))) return false;
  position = X.row(v).transpose() - height * radius * n;
  return true;
}

double umbrella_offset(const Topology& t, const Positions& X, const Triangles& F, int v) {
  Vec3 n = Vec3::Zero(), mean = Vec3::Zero();
  for (int f : t.vertex_faces.row(v)) n += triangle_area_normal(X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2)));
  int k = 0;
  for (int e : t.vertex_edges.row(v)) {
    const int u = t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0];
    mean += X.row(u).transpose();
    ++k;
  }
  const double len = n.norm();
  if (k == 0 || !(len > 0)) return std::numeric_limits<double>::infinity();  // no frame: the full test decides
  return std::abs((X.row(v).transpose() - mean / k).dot(n / len));
}

bool is_outlier(const Topology& t, const Positions& X, const Triangles& F, int v, double sigma, double z, Vec3& position,
                std::vector<int>& ring) {
  // The screen: an outlier stands out from its neighbours' mean too. On the impulsive and
  // isotropic cases of bench/generalize.py and the 27 development inputs the test alone found
  // 9 vertices more than with the screen (3 684 with it, over those and the normal-noise
  // cases), all at features of the CAD parts b9_mesh and cheese; the test on every vertex
  // cost 15% of the default's time on the 1M-vertex cube.
  return umbrella_offset(t, X, F, v) > kScreen * z * sigma && test_vertex(t, X, v, sigma, z, position, ring);
}

void merge_pass(std::vector<Replacement>& all, const std::vector<Replacement>& now) {
  std::vector<Replacement> merged;
  merged.reserve(all.size() + now.size());
  std::merge(all.begin(), all.end(), now.begin(), now.end(), std::back_inserter(merged),
             [](const Replacement& x, const Replacement& y) { return x.vertex < y.vertex; });  // all's first on a tie
  all.clear();
  for (const Replacement& r : merged) {
    if (!all.empty() && all.back().vertex == r.vertex) all.back() = r;
    else all.push_back(r);
  }
}

void apply(const std::vector<Replacement>& replacements, Positions& X) {
  for (const Replacement& r : replacements) X.row(r.vertex) = r.position.transpose();
}

std::vector<int> two_rings_of(const Csr& vertex_faces, const Triangles& F, const std::vector<Replacement>& moved) {
  std::vector<int> out;
  for (const Replacement& r : moved)
    for (int f : vertex_faces.row(r.vertex))
      for (int k = 0; k < 3; ++k)
        for (int g : vertex_faces.row(F(f, k)))
          for (int j = 0; j < 3; ++j) out.push_back(F(g, j));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Replacement> find(const Mesh& mesh, const Topology& t, double sigma, double l, const std::vector<int>& pinned,
                              int threads) {
  const util::AdaptiveThreads adaptive(threads);
  threads = util::resolve_threads(threads);
  const int n = mesh.num_vertices();
  const double z = family_wise_z(n);
  std::optional<Positions> moved_positions;  // a copy of the positions once something moves
  std::vector<int> tested;
  const auto next = [&](const std::vector<Replacement>& now) { return two_rings_of(t.vertex_faces, mesh.F, now); };
  return run_passes(next, [&](const std::vector<int>* candidates, const std::vector<Replacement>& all,
                              std::vector<Replacement>& found) {
    if (!all.empty()) {
      if (!moved_positions) moved_positions.emplace(mesh.V);
      apply(all, *moved_positions);
    }
    tested.clear();
    const auto consider = [&](int v) {
      if (!std::binary_search(pinned.begin(), pinned.end(), v)) tested.push_back(v);
    };
    if (candidates) std::for_each(candidates->begin(), candidates->end(), consider);
    else for (int v = 0; v < n; ++v) consider(v);
    test_candidates(t, moved_positions ? *moved_positions : mesh.V, mesh.F, tested, sigma * l, z, threads,
                    [](int v) { return v; }, found);
  });
}

}  // namespace mrfmesh::outliers
