// The cubic height-field fit of a vertex's two-ring (local_fit.h).
#include "mesh/local_fit.h"

#include <algorithm>
#include <cmath>
#include <optional>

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

namespace {

// The fit's frame at v: the unit area-weighted normal of v's faces in X and two tangents.
// False when the faces have no area.
bool frame_at(const Topology& t, const Positions& X, const Triangles& F, int v, Vec3& n, Vec3& u, Vec3& w) {
  n = Vec3::Zero();
  for (int f : t.vertex_faces.row(v)) n += triangle_area_normal(X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2)));
  if (!(n.norm() > 0)) return false;
  n.normalize();
  const Vec3 helper = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  u = n.cross(helper).normalized();
  w = n.cross(u);
  return true;
}

// The cubic's terms at (x, y), in the order of the coefficients (the constant last).
Eigen::Matrix<double, kParams, 1> cubic_terms(double x, double y) {
  Eigen::Matrix<double, kParams, 1> m;
  m << x * x * x, x * x * y, x * y * y, y * y * y, x * x, x * y, y * y, x, y, 1.0;
  return m;
}

// An LDLT of normal equations and whether it has a surface to fit: a pivot that vanishes
// against the largest means points on a line or a curve.
template <class Mat>
bool solvable(const Eigen::LDLT<Mat, Eigen::Lower>& ldlt) {
  const auto d = ldlt.vectorD().cwiseAbs();
  return ldlt.info() == Eigen::Success && d.minCoeff() > 1e-12 * d.maxCoeff();
}

// The least-squares normal equations of a height field over the points ring of X, offsets
// from v scaled by `scale`, heights along n, the field's terms terms(d) at offset d:
// fixed-size, no allocation per vertex.
template <int P>
struct NormalEquations {
  Eigen::Matrix<double, P, P> A = Eigen::Matrix<double, P, P>::Zero();  // lower triangle
  Eigen::Matrix<double, P, 1> rhs = Eigen::Matrix<double, P, 1>::Zero();
  double hh = 0;  // sum of the squared heights: RSS = h.h - c.rhs at the least-squares c
};
template <int P, class Terms>
NormalEquations<P> normal_equations(const Positions& X, const std::vector<int>& ring, int v, double scale, const Vec3& n,
                                    Terms terms) {
  NormalEquations<P> q;
  const Vec3 p = X.row(v);
  for (int i : ring) {
    const Vec3 d = (Vec3(X.row(i)) - p) * scale;
    const double height = d.dot(n);
    const Eigen::Matrix<double, P, 1> m = terms(d);
    q.A.template selfadjointView<Eigen::Lower>().rankUpdate(m);
    q.rhs += height * m;
    q.hh += height * height;
  }
  return q;
}

// The residual sum of squares of the least-squares fit whose normal equations ldlt solves.
template <class Ldlt, class Vec>
double residual_sum(const Ldlt& ldlt, const Vec& rhs, double hh) {
  return hh - ldlt.solve(rhs).dot(rhs);
}

}  // namespace

PatchFit fit_two_ring(const Topology& t, const Positions& X, const Triangles& F, int v, double scale, bool leave_out,
                      std::vector<int>& ring) {
  PatchFit out;
  closed_two_ring(t, v, ring);
  if (leave_out) ring.erase(std::find(ring.begin(), ring.end(), v));
  const int k = static_cast<int>(ring.size());
  if (k < kMinPoints) return out;
  Vec3 n, u, w;
  if (!frame_at(t, X, F, v, n, u, w)) return out;
  using VecP = Eigen::Matrix<double, kParams, 1>;
  using MatP = Eigen::Matrix<double, kParams, kParams>;
  const NormalEquations<kParams> q =
      normal_equations<kParams>(X, ring, v, scale, n, [&](const Vec3& d) { return cubic_terms(d.dot(u), d.dot(w)); });
  const Eigen::LDLT<MatP, Eigen::Lower> ldlt(q.A);
  if (!solvable(ldlt)) return out;
  const VecP c = ldlt.solve(q.rhs);
  const double rss = std::max(0.0, q.hh - c.dot(q.rhs));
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

std::optional<double> crease_gain(const Topology& t, const Positions& X, const Triangles& F, int v, double scale,
                                  const Vec3& along, std::vector<int>& ring) {
  closed_two_ring(t, v, ring);
  const int k = static_cast<int>(ring.size());
  if (k < kMinPoints + 1) return std::nullopt;
  Vec3 n, u, w;
  if (!frame_at(t, X, F, v, n, u, w)) return std::nullopt;
  // The crease's line through v in the fit's plane, and the unit direction across it.
  const Vec3 in_plane = along - along.dot(n) * n;
  if (!(in_plane.norm() > 0)) return std::nullopt;
  const Vec3 across = n.cross(in_plane).normalized();
  constexpr int kP = kParams + 1;  // the cubic and the crease term |d . across|
  const NormalEquations<kP> q = normal_equations<kP>(X, ring, v, scale, n, [&](const Vec3& d) {
    Eigen::Matrix<double, kP, 1> m;
    m << cubic_terms(d.dot(u), d.dot(w)), std::abs(d.dot(across));
    return m;
  });
  // The smooth fit is the leading block of the same normal equations.
  using MatP = Eigen::Matrix<double, kParams, kParams>;
  const Eigen::LDLT<MatP, Eigen::Lower> smooth(MatP(q.A.topLeftCorner<kParams, kParams>()));
  const Eigen::LDLT<Eigen::Matrix<double, kP, kP>, Eigen::Lower> crease(q.A);
  if (!solvable(smooth) || !solvable(crease)) return std::nullopt;
  const Eigen::Matrix<double, kParams, 1> rhs_smooth = q.rhs.head<kParams>();
  const double rss_smooth = residual_sum(smooth, rhs_smooth, q.hh);
  const double rss_crease = residual_sum(crease, q.rhs, q.hh);
  return std::max(0.0, rss_smooth - rss_crease);
}

}  // namespace mrfmesh::local_fit
