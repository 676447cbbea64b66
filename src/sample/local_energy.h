#pragma once
// Local energy of the vertex process (thesis 6.6, Fig. 6.2): the change of the posterior
// when one vertex moves, from cached face normals, edge lengths and edge potentials, touching
// only the vertex's faces and its stencil edges (incident and opposite).

#include <span>
#include <utility>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/model_types.h"
#include "mrfmesh/topology.h"

namespace mrfmesh::sample {

/// Work space for one proposal; one per thread, sized once (no allocation in a sweep).
struct Scratch {
  std::vector<Vec3> normals;        ///< new unit normals of the vertex's faces
  std::vector<double> areas;        ///< new |area normal| (twice the area) of the vertex's faces
  std::vector<double> potentials;   ///< new potentials of the vertex's stencil edges
  std::vector<double> lengths;      ///< new lengths of the vertex's inner stencil edges
};

/// Face f of a vertex's ring with its other two corners in orientation order: the face's
/// area normal is (V[a] - v) x (V[b] - v). Parallel to Topology::vertex_faces.
struct RingFace {
  int f, a, b;
};

/// A stencil edge of a vertex whose potential can change when the vertex moves. Inner edges
/// (incident to v) have both faces in v's ring: local slots `slot` and `other`. Outer edges
/// (opposite v) have one: local slot `slot` and the cached face `other`. Border edges and
/// edges with no face in the ring carry no changing potential and are left out.
struct StencilEdge {
  int e, slot, other;
};

class LocalEnergy {
 public:
  /// V0: data positions (scaled to l = 1); eps: one weight per edge (size E), or empty for
  /// eps_e = 1 everywhere (the vertex process alone).
  LocalEnergy(const Topology& topo, const Triangles& F, const Positions& V0, const PriorParams& prior, double alpha,
              std::vector<double> eps);

  /// Recomputes every cache from positions V.
  void reset(const Positions& V);

  /// Change of U_POST when vertex v moves from V.row(v) to p; fills `s` for commit().
  double delta(int v, const Vec3& p, const Positions& V, Scratch& s) const;

  /// Moves v to p and updates the caches with what delta(v, p, V, s) computed.
  void commit(int v, const Vec3& p, Positions& V, const Scratch& s);

  /// The part of commit() that every length-free prior needs, with the new values read
  /// through `face(i)` (unit normal and |area normal| of ring slot i) and `potential(k)` (the
  /// k-th stencil edge of v, inner edges first): commit() reads them from its Scratch, the
  /// batched sweep from its lanes (vertex_batch.cpp).
  template <class Face, class Potential>
  void store_move(int v, const Vec3& p, Positions& V, Face&& face, Potential&& potential) {
    V.row(v) = p.transpose();
    const auto faces = ring(v);
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const auto [normal, area2] = face(i);
      face_normal_[faces[i].f] = normal;
      face_area2_[faces[i].f] = area2;
    }
    const int first = stencil_begin_[v], last = stencil_begin_[v + 1];
    for (int j = first; j < last; ++j) edge_potential_[stencil_[j].e] = potential(j - first);
  }

  Scratch make_scratch() const;

  /// The faces around v, parallel to topology().vertex_faces.row(v) (proposal.cpp).
  std::span<const RingFace> ring(int v) const {
    const auto& o = topo_.vertex_faces.offsets;
    return {ring_.data() + o[v], static_cast<std::size_t>(o[v + 1] - o[v])};
  }

  const Vec3& face_normal(int f) const { return face_normal_[f]; }
  /// |(b - a) x (c - a)| of face f: twice its area, also |cross| of every corner (proposal.cpp).
  double face_area2(int f) const { return face_area2_[f]; }
  const Topology& topology() const { return topo_; }
  Prior prior() const { return prior_.prior; }
  const Triangles& faces() const { return F_; }
  /// eps_e per edge; empty when no weights were ever given (then every eps_e is 1).
  const std::vector<double>& weights() const { return eps_; }
  void set_weights(std::vector<double> eps);

  /// Full energy from the caches (equal to vertex_energy() of the cached state).
  EnergyTerms cached_energy(const Positions& V) const;

 private:
  friend class VertexBatch;  // reads the caches and commits eight lanes at once (vertex_batch.h)
  double potential(int e, const Vec3& n1, const Vec3& n2, double length) const;
  double weight(int e) const { return unit_weights_ ? 1.0 : eps_[e]; }
  void build_stencils();
  template <Prior P>
  double delta_for(int v, const Vec3& p, const Positions& V, Scratch& s) const;

  const Topology& topo_;
  const Triangles& F_;
  const Positions& V0_;
  PriorParams prior_;
  double alpha_;
  std::vector<double> eps_;
  bool unit_weights_ = true;  ///< every eps_e is 1 (vertex_batch.cpp then skips reading them)
  // Caches of the current state.
  std::vector<Vec3> face_normal_;
  std::vector<double> face_area2_;
  bool uses_length_ = true;  ///< the prior reads edge lengths (else edge_length_ is not kept)
  std::vector<double> edge_length_;
  std::vector<double> edge_potential_;  ///< f(e), unweighted
  // Per-vertex stencil data, precomputed contiguously so that delta() reads one array and
  // neither searches nor branches on the border (bench/README.md, profile): the ring faces,
  // then v's inner stencil edges [stencil_begin_[v], inner_end_[v]) and its outer ones
  // [inner_end_[v], stencil_begin_[v + 1]); for the length priors the endpoint of each inner
  // edge opposite v (parallel to stencil_, unused entries for outer edges).
  std::vector<RingFace> ring_;
  std::vector<StencilEdge> stencil_;
  std::vector<int> stencil_begin_, inner_end_;
  std::vector<int> stencil_far_;
  int max_faces_ = 0, max_stencil_ = 0;
};

}  // namespace mrfmesh::sample
