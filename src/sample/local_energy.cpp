#include "sample/local_energy.h"

#include <algorithm>

#include "model/smoothness.h"

namespace mrfmesh::sample {

LocalEnergy::LocalEnergy(const Topology& topo, const Triangles& F, const Positions& V0, const PriorParams& prior,
                         double alpha, std::vector<double> eps)
    : topo_(topo), F_(F), V0_(V0), prior_(prior), alpha_(alpha), eps_(std::move(eps)) {
  if (eps_.empty()) eps_.assign(topo.num_edges, 1.0);
  // Edge lengths and the endpoint opposite v are kept only for the priors that read lengths
  // (curvature, thresholded): 72 bytes per vertex less on a 1M-vertex mesh otherwise.
  uses_length_ = model::uses_length(prior_.prior);
  stencil_slot_.resize(topo.vertex_stencil.indices.size());
  if (uses_length_) stencil_other_.resize(topo.vertex_stencil.indices.size());
  for (int v = 0; v < topo.num_vertices; ++v) {
    const auto faces = topo.vertex_faces.row(v);
    max_faces_ = std::max(max_faces_, static_cast<int>(faces.size()));
    max_stencil_ = std::max(max_stencil_, topo.vertex_stencil.row_size(v));
    for (int j = topo.vertex_stencil.offsets[v]; j < topo.vertex_stencil.offsets[v + 1]; ++j) {
      const int e = topo.vertex_stencil.indices[j];
      for (int side = 0; side < 2; ++side) {
        const int f = topo.edge_faces[e][side];
        const auto it = std::find(faces.begin(), faces.end(), f);
        stencil_slot_[j][side] = (f >= 0 && it != faces.end()) ? static_cast<int>(it - faces.begin()) : -1;
      }
      const auto [a, b] = topo.edge_vertices[e];
      if (uses_length_) stencil_other_[j] = a == v ? b : b == v ? a : -1;
    }
  }
  face_normal_.resize(topo.num_faces);
  face_area2_.resize(topo.num_faces);
  if (uses_length_) edge_length_.resize(topo.num_edges);
  edge_potential_.resize(topo.num_edges);
}

void LocalEnergy::set_weights(std::vector<double> eps) { eps_ = std::move(eps); }

Scratch LocalEnergy::make_scratch() const {
  Scratch s;
  s.normals.resize(max_faces_);
  s.areas.resize(max_faces_);
  s.potentials.resize(max_stencil_);
  s.lengths.resize(max_stencil_);
  return s;
}

double LocalEnergy::potential(int e, const Vec3& n1, const Vec3& n2, double length) const {
  // Boundary edges carry no smoothness potential (thesis 6.3: phi_e = 0 on the border).
  return topo_.is_boundary_edge(e) ? 0.0 : model::edge_potential(prior_, n1, n2, length);
}

void LocalEnergy::reset(const Positions& V) {
  for (int f = 0; f < topo_.num_faces; ++f) {
    const Vec3 n = triangle_area_normal(V.row(F_(f, 0)), V.row(F_(f, 1)), V.row(F_(f, 2)));
    face_area2_[f] = n.norm();
    face_normal_[f] = face_area2_[f] > 0 ? Vec3(n / face_area2_[f]) : Vec3::Zero();  // triangle_unit_normal
  }
  for (int e = 0; e < topo_.num_edges; ++e) {
    const auto [a, b] = topo_.edge_vertices[e];
    const double length = uses_length_ ? (edge_length_[e] = (V.row(a) - V.row(b)).norm()) : 0.0;
    const auto [f0, f1] = topo_.edge_faces[e];
    edge_potential_[e] = f1 < 0 ? 0.0 : potential(e, face_normal_[f0], face_normal_[f1], length);
  }
}

namespace {

// edge_potential() for a prior known at compile time: the switch folds away in the loop.
template <Prior P>
inline double potential_of(const PriorParams& prior, const Vec3& n1, const Vec3& n2, double length) {
  return model::edge_potential({P, prior.phi0}, n1, n2, length);
}

}  // namespace

template <Prior P>
double LocalEnergy::delta_for(int v, const Vec3& p, const Positions& V, Scratch& s) const {
  constexpr bool kLength = P == Prior::Curvature || P == Prior::Thresholded;  // model::uses_length
  const auto faces = topo_.vertex_faces.row(v);
  for (size_t i = 0; i < faces.size(); ++i) {
    const int f = faces[i];
    auto corner = [&](int k) -> Vec3 { return F_(f, k) == v ? p : Vec3(V.row(F_(f, k))); };
    // triangle_unit_normal(), keeping the length for the proposal's corner angles.
    const Vec3 n = triangle_area_normal(corner(0), corner(1), corner(2));
    const double len = n.norm();
    s.areas[i] = len;
    s.normals[i] = len > 0 ? Vec3(n / len) : Vec3::Zero();
  }
  double d = 0;
  const int first = topo_.vertex_stencil.offsets[v];
  const auto stencil = topo_.vertex_stencil.row(v);
  for (size_t j = 0; j < stencil.size(); ++j) {
    const int e = stencil[j];
    double length = 0;
    if constexpr (kLength) {
      const int other = stencil_other_[first + j];
      length = s.lengths[j] = other >= 0 ? (p - Vec3(V.row(other))).norm() : edge_length_[e];
    }
    const auto [f0, f1] = topo_.edge_faces[e];
    if (f1 < 0 || topo_.is_boundary_edge(e)) {  // no smoothness potential on the border (6.3)
      s.potentials[j] = 0.0;
      continue;
    }
    const auto [s0, s1] = stencil_slot_[first + j];
    const Vec3& n1 = s0 >= 0 ? s.normals[s0] : face_normal_[f0];
    const Vec3& n2 = s1 >= 0 ? s.normals[s1] : face_normal_[f1];
    s.potentials[j] = potential_of<P>(prior_, n1, n2, length);
    d += eps_[e] * (s.potentials[j] - edge_potential_[e]);
  }
  const Vec3 v0 = V0_.row(v);
  return d + model::likelihood(alpha_, v0, p) - model::likelihood(alpha_, v0, V.row(v));
}

double LocalEnergy::delta(int v, const Vec3& p, const Positions& V, Scratch& s) const {
  switch (prior_.prior) {
    case Prior::Curvature: return delta_for<Prior::Curvature>(v, p, V, s);
    case Prior::Angle: return delta_for<Prior::Angle>(v, p, V, s);
    case Prior::Quadratic: return delta_for<Prior::Quadratic>(v, p, V, s);
    case Prior::Sqrt: return delta_for<Prior::Sqrt>(v, p, V, s);
    case Prior::Thresholded: return delta_for<Prior::Thresholded>(v, p, V, s);
  }
  return 0.0;
}

void LocalEnergy::commit(int v, const Vec3& p, Positions& V, const Scratch& s) {
  V.row(v) = p.transpose();
  const auto faces = topo_.vertex_faces.row(v);
  for (size_t i = 0; i < faces.size(); ++i) {
    face_normal_[faces[i]] = s.normals[i];
    face_area2_[faces[i]] = s.areas[i];
  }
  const auto stencil = topo_.vertex_stencil.row(v);
  for (size_t j = 0; j < stencil.size(); ++j) {
    if (uses_length_) edge_length_[stencil[j]] = s.lengths[j];  // else never read
    edge_potential_[stencil[j]] = s.potentials[j];
  }
}

EnergyTerms LocalEnergy::cached_energy(const Positions& V) const {
  EnergyTerms t;
  for (int v = 0; v < topo_.num_vertices; ++v) t.likelihood += model::likelihood(alpha_, V0_.row(v), V.row(v));
  for (int e = 0; e < topo_.num_edges; ++e) t.smoothness += eps_[e] * edge_potential_[e];
  return t;
}

}  // namespace mrfmesh::sample
