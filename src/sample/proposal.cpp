#include "sample/proposal.h"

#include "mrfmesh/geometry.h"
#include "sample/fast_math.h"

namespace mrfmesh::sample {
namespace {

// Any unit vector orthogonal to the unit vector n (for the tangent plane of the proposal).
Vec3 orthogonal(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t = n.cross(a);
  return t * (1.0 / t.norm());  // |n x a| >= sqrt(1 - 0.81) for a unit n
}

// Corner angle phi_f at v of ring face r: atan2(|a x b|, a.b) with a, b the edges from v,
// where |a x b| is the face's cached |area normal| (the same at every corner). The cheap
// atan2 of fast_math.h (2e-5 rad): the angle is only a weight of the proposal direction.
double corner_at(const LocalEnergy& energy, const Positions& V, const RingFace& r, const Vec3& p) {
  const Vec3 a = Vec3(V.row(r.a)) - p, b = Vec3(V.row(r.b)) - p;
  return fast::atan2_nonneg_approx(energy.face_area2(r.f), a.dot(b));
}

}  // namespace

Vec3 vertex_normal(const LocalEnergy& energy, const Positions& V, int v) {
  const Vec3 p = V.row(v);
  Vec3 n = Vec3::Zero();
  for (const RingFace& r : energy.ring(v)) n += corner_at(energy, V, r, p) * energy.face_normal(r.f);
  const double len = n.norm();
  return len > 0 ? Vec3(n * (1.0 / len)) : Vec3::Zero();
}

Vec3 propose(const ProposalParams& p, const LocalEnergy& energy, const Positions& V, int v,
             const std::array<double, 4>& z, const RandomStream& rng, std::uint64_t sweep) {
  const Vec3 here = V.row(v);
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
      for (const RingFace& r : energy.ring(v)) {
        if (i % 4 == 0) zf = rng.normals(sweep, static_cast<std::uint64_t>(v), 1 + i / 4);
        const double phi = corner_at(energy, V, r, here);
        s += zf[i % 4] * phi * energy.face_normal(r.f);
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
