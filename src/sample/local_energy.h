#pragma once
// Local energy of the vertex process (thesis 6.6, Fig. 6.2): the change of the posterior
// when one vertex moves, from cached face normals, edge lengths and edge potentials, touching
// only the vertex's faces and its stencil edges (incident and opposite).

#include <vector>

#include "mrfmesh/smooth.h"

namespace mrfmesh::sample {

/// Work space for one proposal; one per thread, sized once (no allocation in a sweep).
struct Scratch {
  std::vector<Vec3> normals;        ///< new unit normals of the vertex's faces
  std::vector<double> areas;        ///< new |area normal| (twice the area) of the vertex's faces
  std::vector<double> potentials;   ///< new potentials of the vertex's stencil edges
  std::vector<double> lengths;      ///< new lengths of the vertex's stencil edges
};

class LocalEnergy {
 public:
  /// V0: data positions (scaled to l = 1); eps: one weight per edge (size E).
  LocalEnergy(const Topology& topo, const Triangles& F, const Positions& V0, const PriorParams& prior, double alpha,
              std::vector<double> eps);

  /// Recomputes every cache from positions V.
  void reset(const Positions& V);

  /// Change of U_POST when vertex v moves from V.row(v) to p; fills `s` for commit().
  double delta(int v, const Vec3& p, const Positions& V, Scratch& s) const;

  /// Moves v to p and updates the caches with what delta(v, p, V, s) computed.
  void commit(int v, const Vec3& p, Positions& V, const Scratch& s);

  Scratch make_scratch() const;

  const Vec3& face_normal(int f) const { return face_normal_[f]; }
  /// |(b - a) x (c - a)| of face f: twice its area, also |cross| of every corner (proposal.cpp).
  double face_area2(int f) const { return face_area2_[f]; }
  const Topology& topology() const { return topo_; }
  const Triangles& faces() const { return F_; }
  const std::vector<double>& weights() const { return eps_; }
  void set_weights(std::vector<double> eps);

  /// Full energy from the caches (equal to vertex_energy() of the cached state).
  EnergyTerms cached_energy(const Positions& V) const;

 private:
  double potential(int e, const Vec3& n1, const Vec3& n2, double length) const;
  template <Prior P>
  double delta_for(int v, const Vec3& p, const Positions& V, Scratch& s) const;

  const Topology& topo_;
  const Triangles& F_;
  const Positions& V0_;
  PriorParams prior_;
  double alpha_;
  std::vector<double> eps_;
  // Caches of the current state.
  std::vector<Vec3> face_normal_;
  std::vector<double> face_area2_;
  bool uses_length_ = true;  ///< the prior reads edge lengths (else edge_length_ is not kept)
  std::vector<double> edge_length_;
  std::vector<double> edge_potential_;  ///< f(e), unweighted
  // Per stencil entry of vertex_stencil: local slot (in vertex_faces.row(v)) of the edge's
  // face 0 and face 1, or -1 when that face does not contain v; the endpoint opposite v on
  // an incident edge, or -1 for an opposite edge. Precomputed so delta() does no searching.
  std::vector<std::array<int, 2>> stencil_slot_;
  std::vector<int> stencil_other_;
  int max_faces_ = 0, max_stencil_ = 0;
};

}  // namespace mrfmesh::sample
