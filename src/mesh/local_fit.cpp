// The cubic height-field fit of a vertex's two-ring (local_fit.h).
#include "mesh/local_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "mrfmesh/geometry.h"

namespace mrfmesh::local_fit {

void closed_two_ring(const Topology& t, int v, std::vector<int>& ring) {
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

PatchFit fit_two_ring(const Topology& t, const Positions& X, const Triangles& F, int v, double scale, bool leave_out,
                      std::vector<int>& ring) {
  PatchFit out;
  closed_two_ring(t, v, ring);
  if (leave_out) ring.erase(std::find(ring.begin(), ring.end(), v));
  const int k = static_cast<int>(ring.size());
  if (k < kMinPoints) return out;
  Vec3 n = Vec3::Zero();  // area-weighted normal of v's faces
  for (int f : t.vertex_faces.row(v)) n += triangle_area_normal(X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2)));
  if (!(n.norm() > 0)) return out;
  n.normalize();
  const Vec3 helper = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = n.cross(helper).normalized(), w = n.cross(u);
  // Normal equations of the fit: fixed-size, no allocation per vertex.
  using VecP = Eigen::Matrix<double, kParams, 1>;
  using MatP = Eigen::Matrix<double, kParams, kParams>;
  MatP A = MatP::Zero();
  VecP rhs = VecP::Zero();
  double hh = 0;  // sum of the squared heights: RSS = h.h - c.rhs at the least-squares c
  const Vec3 p = X.row(v);
  const auto row = [&](int i, double& height) {
    const Vec3 d = (Vec3(X.row(ring[i])) - p) * scale;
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
    hh += height * height;
  }
  // LDLT of the normal equations (symmetric positive semi-definite); a pivot that vanishes
  // against the largest means points on a line or a curve: no surface to fit.
  const Eigen::LDLT<MatP, Eigen::Lower> ldlt(A);
  const auto d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-12 * d.maxCoeff())) return out;
  const VecP c = ldlt.solve(rhs);
  const double rss = std::max(0.0, hh - c.dot(rhs));
  VecP e = VecP::Zero();
  e[kParams - 1] = 1.0;
  out.ok = true;
  out.dof = k - kParams;
  out.rms = std::sqrt(rss / out.dof);
  out.normal = n;
  out.height = c[kParams - 1];
  out.height_scale = std::sqrt(1.0 + e.dot(ldlt.solve(e)));
  return out;
}

}  // namespace mrfmesh::local_fit
