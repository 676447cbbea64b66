#pragma once
// Edge colouring for exact sweeps of the edge process: the local energy of an edge reads its
// own label and those of its neighbours (edges sharing a vertex, Fig. 8.3, eq. 8.1), so edges
// that are neighbours get different colours and the edges of one colour can update together.

#include "mrfmesh/topology.h"

namespace mrfmesh::sample {

/// Colour classes as CSR: row c lists the edges of colour c in increasing order. Greedy in
/// edge order over `neighbors` (build_edge_neighbors): deterministic, at most
/// (max neighbours + 1) colours.
Csr color_edges(const Csr& neighbors);

}  // namespace mrfmesh::sample
