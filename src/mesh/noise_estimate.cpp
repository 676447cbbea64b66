// Noise estimate from local quadric fits (noise_estimate.h).
#include "mrfmesh/noise_estimate.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "mrfmesh/geometry.h"
#include "sample/threads.h"

namespace mrfmesh {
namespace {

constexpr int kParams = 10;          // the cubic height field
constexpr int kMinPoints = 14;       // a 10-parameter fit with at least 4 residual degrees of freedom
constexpr double kQuantile = 0.10;   // low quantile of the patch estimates (features only raise them)
// Fewer fits than this and the 10% quantile rests on fewer than 5 patches: on the 16-vertex
// corner.off every patch crosses a crease and the "noise" came out 0.83 l. Such a mesh is too
// small to tell noise from shape, so no noise is reported and the default leaves it alone.
constexpr int kMinFits = 50;
constexpr double kNormalQuantile10 = -1.2815515655446004;  // z of the 10% quantile of N(0, 1)

// The 10% quantile of sqrt(chi2_nu / nu), by the Wilson-Hilferty cube-root approximation
// (within 1% for nu >= 4): the ratio of the quantile of s_v to sigma for pure noise.
double chi_ratio_quantile(int nu) {
  const double a = 2.0 / (9.0 * nu);
  const double c = 1.0 - a + kNormalQuantile10 * std::sqrt(a);
  return std::sqrt(std::max(c, 0.0) * c * c);
}

// The closed two-ring of v (v, its neighbours and theirs), sorted, in `ring`.
void two_ring(const Topology& t, int v, std::vector<int>& ring) {
  ring.clear();
  ring.push_back(v);
  const auto other = [&t](int e, int a) { return t.edge_vertices[e][0] == a ? t.edge_vertices[e][1] : t.edge_vertices[e][0]; };
  for (int e : t.vertex_edges.row(v)) {
    const int u = other(e, v);
    ring.push_back(u);
    for (int e2 : t.vertex_edges.row(u)) ring.push_back(other(e2, u));
  }
  std::sort(ring.begin(), ring.end());
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
}

// s_v of one patch, or -1 when it cannot be fitted.
double patch_rms(const Topology& t, const Positions& V, const Triangles& F, int v, std::vector<int>& ring, int& dof) {
  two_ring(t, v, ring);
  const int k = static_cast<int>(ring.size());
  if (k < kMinPoints) return -1;
  Vec3 n = Vec3::Zero();  // area-weighted normal of v's faces
  for (int f : t.vertex_faces.row(v)) n += triangle_area_normal(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
  if (!(n.norm() > 0)) return -1;
  n.normalize();
  const Vec3 helper = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = n.cross(helper).normalized(), w = n.cross(u);
  // Normal equations of the fit: fixed-size, no allocation per vertex.
  using VecP = Eigen::Matrix<double, kParams, 1>;
  using MatP = Eigen::Matrix<double, kParams, kParams>;
  MatP A = MatP::Zero();
  VecP rhs = VecP::Zero();
  const Vec3 p = V.row(v);
  const auto row = [&](int i, double& height) {
    const Vec3 d = Vec3(V.row(ring[i])) - p;
    const double x = d.dot(u), y = d.dot(w);
    height = d.dot(n);
    VecP m;
    m << x * x * x, x * x * y, x * y * y, y * y * y, x * x, x * y, y * y, x, y, 1.0;
    return m;
  };
  for (int i = 0; i < k; ++i) {
    double height;
    const VecP m = row(i, height);
    A.selfadjointView<Eigen::Lower>().rankUpdate(m);
    rhs += height * m;
  }
  A = A.selfadjointView<Eigen::Lower>();
  const Eigen::FullPivLU<MatP> lu(A);
  if (lu.rank() < kParams) return -1;  // points on a line or a curve: no surface to fit
  const VecP c = lu.solve(rhs);
  double rss = 0;
  for (int i = 0; i < k; ++i) {
    double height;
    const VecP m = row(i, height);
    rss += (height - m.dot(c)) * (height - m.dot(c));
  }
  dof = k - kParams;
  return std::sqrt(rss / dof);
}

}  // namespace

NoiseEstimate estimate_noise(const Mesh& mesh, const Topology& t, int threads) {
  const Positions& V = mesh.V;
  threads = sample::resolve_threads(threads);
  NoiseEstimate out;
  const double l = mean_edge_length(t, V);
  if (!(l > 0) || !std::isfinite(l)) return out;
  const Positions X = V / l;
  std::vector<double> rms(t.num_vertices, -1);
  std::vector<int> dofs(t.num_vertices, 0);
#pragma omp parallel num_threads(threads)
  {
    std::vector<int> ring;
#pragma omp for schedule(dynamic, 256)
    for (int v = 0; v < t.num_vertices; ++v) rms[v] = patch_rms(t, X, mesh.F, v, ring, dofs[v]);
  }
  std::vector<double> s;
  std::vector<int> nu;
  for (int v = 0; v < t.num_vertices; ++v)
    if (rms[v] >= 0) {
      s.push_back(rms[v]);
      nu.push_back(dofs[v]);
    }
  out.fits = static_cast<int>(s.size());
  if (out.fits < kMinFits) return out;
  const auto q = static_cast<std::ptrdiff_t>(kQuantile * static_cast<double>(s.size() - 1));
  std::nth_element(s.begin(), s.begin() + q, s.end());
  std::nth_element(nu.begin(), nu.begin() + nu.size() / 2, nu.end());
  out.dof = nu[nu.size() / 2];
  out.sigma = s[q] / chi_ratio_quantile(out.dof);
  return out;
}

}  // namespace mrfmesh
