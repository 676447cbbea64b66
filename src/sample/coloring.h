#pragma once
// Graph colouring for exact parallel sweeps (DESIGN.md erratum 7): two vertices get
// different colours when their energy stencils share an edge, so vertices of one colour
// can move at the same time and the energy change is the sum of their local changes.

#include "mrfmesh/topology.h"

namespace mrfmesh::sample {

/// Colour classes as CSR: row c lists the vertices of colour c in increasing order.
/// Greedy, in vertex order: deterministic.
Csr color_vertices(const Topology& topo);

}  // namespace mrfmesh::sample
