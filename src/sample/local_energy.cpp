#include "sample/local_energy.h"

#include <algorithm>

#include "model/likelihood.h"
#include "model/smoothness.h"

namespace mrfmesh::sample {

LocalEnergy::LocalEnergy(const Topology& topo, const Triangles& F, const Positions& V0, const PriorParams& prior,
                         double alpha, std::vector<double> eps)
    : topo_(topo), F_(F), V0_(V0), prior_(prior), alpha_(alpha), eps_(std::move(eps)) {
  // No weights (no edge process): every eps_e is 1 and none is stored, 24 bytes per vertex
  // less; unit_weights_ tells the energy loops not to read them (1 * x == x: same bits).
  unit_weights_ = std::all_of(eps_.begin(), eps_.end(), [](double w) { return w == 1.0; });
  // Edge lengths and the endpoint opposite v are kept only for the priors that read lengths
  // (curvature, thresholded): 72 bytes per vertex less on a 1M-vertex mesh otherwise.
  uses_length_ = model::uses_length(prior_.prior);
  build_stencils();
  face_normal_.resize(topo.num_faces);
  face_area2_.resize(topo.num_faces);
  if (uses_length_) edge_length_.resize(topo.num_edges);
  edge_potential_.resize(topo.num_edges);
}

void LocalEnergy::build_stencils() {
  const Topology& topo = topo_;
  ring_.resize(topo.vertex_faces.indices.size());
  stencil_begin_.assign(topo.num_vertices + 1, 0);
  inner_end_.assign(topo.num_vertices, 0);
  stencil_.clear();
  stencil_.reserve(topo.vertex_edges.indices.size() + topo.vertex_faces.indices.size());  // stencil sizes
  std::vector<StencilEdge> outer;
  for (int v = 0; v < topo.num_vertices; ++v) {
    const auto faces = topo.vertex_faces.row(v);
    max_faces_ = std::max(max_faces_, static_cast<int>(faces.size()));
    max_stencil_ = std::max(max_stencil_, topo.vertex_edges.row_size(v) + static_cast<int>(faces.size()));
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const int f = faces[i];
      const int k = F_(f, 0) == v ? 0 : F_(f, 1) == v ? 1 : 2;
      ring_[topo.vertex_faces.offsets[v] + i] = {f, F_(f, (k + 1) % 3), F_(f, (k + 2) % 3)};
    }
    auto slot_of = [&](int f) {
      const auto it = std::find(faces.begin(), faces.end(), f);
      return (f >= 0 && it != faces.end()) ? static_cast<int>(it - faces.begin()) : -1;
    };
    stencil_begin_[v] = static_cast<int>(stencil_.size());
    outer.clear();
    for_each_stencil_edge(topo, F_, v, [&](int e) {
      const auto [f0, f1] = topo.edge_faces[e];
      if (f1 < 0 || topo.is_boundary_edge(e)) return;  // no smoothness potential on the border (6.3)
      const int s0 = slot_of(f0), s1 = slot_of(f1);
      if (s0 >= 0 && s1 >= 0) {
        stencil_.push_back({e, s0, s1});
        if (uses_length_) {
          const auto [a, b] = topo.edge_vertices[e];
          stencil_far_.resize(stencil_.size());
          stencil_far_.back() = a == v ? b : a;
        }
      } else if (s0 >= 0 || s1 >= 0) {
        outer.push_back(s0 >= 0 ? StencilEdge{e, s0, f1} : StencilEdge{e, s1, f0});
      }
    });
    inner_end_[v] = static_cast<int>(stencil_.size());
    stencil_.insert(stencil_.end(), outer.begin(), outer.end());
  }
  stencil_begin_[topo.num_vertices] = static_cast<int>(stencil_.size());
  stencil_.shrink_to_fit();
}

void LocalEnergy::set_weights(std::vector<double> eps) {
  eps_ = std::move(eps);
  unit_weights_ = std::all_of(eps_.begin(), eps_.end(), [](double w) { return w == 1.0; });
}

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
  // New normals of the ring faces. n * (1 / len) instead of n / len (triangle_unit_normal):
  // one division instead of three; the values differ in the last bit at most.
  const auto ring = this->ring(v);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec3 n = (Vec3(V.row(ring[i].a)) - p).cross(Vec3(V.row(ring[i].b)) - p);
    const double len = n.norm();
    s.areas[i] = len;
    s.normals[i] = len > 0 ? Vec3(n * (1.0 / len)) : Vec3::Zero();
  }
  double d = 0;
  const int first = stencil_begin_[v], inner_end = inner_end_[v], last = stencil_begin_[v + 1];
  for (int j = first; j < inner_end; ++j) {  // incident edges: both normals new
    const StencilEdge& t = stencil_[j];
    double length = 0;
    if constexpr (kLength) length = s.lengths[j - first] = (p - Vec3(V.row(stencil_far_[j]))).norm();
    const double f = potential_of<P>(prior_, s.normals[t.slot], s.normals[t.other], length);
    s.potentials[j - first] = f;
    d += weight(t.e) * (f - edge_potential_[t.e]);
  }
  for (int j = inner_end; j < last; ++j) {  // opposite edges: one new normal, same length
    const StencilEdge& t = stencil_[j];
    double length = 0;
    if constexpr (kLength) length = edge_length_[t.e];
    const double f = potential_of<P>(prior_, s.normals[t.slot], face_normal_[t.other], length);
    s.potentials[j - first] = f;
    d += weight(t.e) * (f - edge_potential_[t.e]);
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
  store_move(
      v, p, V, [&](std::size_t i) { return std::pair{s.normals[i], s.areas[i]}; },
      [&](int k) { return s.potentials[k]; });
  const int first = stencil_begin_[v], inner_end = inner_end_[v];
  if (uses_length_)  // else never read
    for (int j = first; j < inner_end; ++j) edge_length_[stencil_[j].e] = s.lengths[j - first];
}

EnergyTerms LocalEnergy::cached_energy(const Positions& V) const {
  EnergyTerms t;
  for (int v = 0; v < topo_.num_vertices; ++v) t.likelihood += model::likelihood(alpha_, V0_.row(v), V.row(v));
  for (int e = 0; e < topo_.num_edges; ++e) t.smoothness += weight(e) * edge_potential_[e];
  return t;
}

}  // namespace mrfmesh::sample
