#include "sample/proposal.h"

#include "mrfmesh/geometry.h"
#include "sample/fast_angle.h"

namespace mrfmesh::sample {
namespace {

// Any unit vector orthogonal to the unit vector n (for the tangent plane of the proposal).
Vec3 orthogonal(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return n.cross(a).normalized();
}

// Corner angle phi_f at v of face f: atan2(|a x b|, a.b) with a, b the edges from v, where
// |a x b| is the face's cached |area normal| (the same at every corner).
double corner_at(const LocalEnergy& energy, const Positions& V, int f, int v) {
  const Triangles& F = energy.faces();
  const int k = F(f, 0) == v ? 0 : F(f, 1) == v ? 1 : 2;
  static constexpr int next[3] = {1, 2, 0}, prev[3] = {2, 0, 1};
  const Vec3 p = V.row(v);
  const Vec3 a = Vec3(V.row(F(f, next[k]))) - p, b = Vec3(V.row(F(f, prev[k]))) - p;
  return atan2_nonneg(energy.face_area2(f), a.dot(b));
}

}  // namespace

Vec3 vertex_normal(const LocalEnergy& energy, const Positions& V, int v) {
  Vec3 n = Vec3::Zero();
  for (int f : energy.topology().vertex_faces.row(v)) n += corner_at(energy, V, f, v) * energy.face_normal(f);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

Vec3 propose(const ProposalParams& p, const LocalEnergy& energy, const Positions& V, int v, const RandomStream& rng,
             std::uint64_t sweep) {
  const Vec3 here = V.row(v);
  const auto z = rng.normals(sweep, static_cast<std::uint64_t>(v));
  switch (p.kind) {
    case Proposal::Normal: {
      const Vec3 n = vertex_normal(energy, V, v);
      if (n.isZero()) break;  // no normal (degenerate neighbourhood): isotropic below
      const Vec3 t1 = orthogonal(n), t2 = n.cross(t1);
      return here + p.sigma_n * z[0] * n + p.sigma_t * (z[1] * t1 + z[2] * t2);
    }
    case Proposal::Face: {
      // Fig. 6.8: each incident face pushes along its own normal, weighted by its corner angle.
      Vec3 s = Vec3::Zero();
      double weight = 0;
      int i = 0;
      std::array<double, 4> zf{};
      for (int f : energy.topology().vertex_faces.row(v)) {
        if (i % 4 == 0) zf = rng.normals(sweep, static_cast<std::uint64_t>(v), 1 + i / 4);
        const double phi = corner_at(energy, V, f, v);
        s += zf[i % 4] * phi * energy.face_normal(f);
        weight += phi;
        ++i;
      }
      if (weight <= 0) break;
      return here + p.sigma_n * s / weight;
    }
    case Proposal::Isotropic:
      break;
  }
  return here + p.sigma_n * Vec3(z[0], z[1], z[2]);
}

}  // namespace mrfmesh::sample
