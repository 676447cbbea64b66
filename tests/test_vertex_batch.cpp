// The batched (AVX-512 and AVX2) vertex sweeps give the same bits as the scalar one (vertex_batch.h).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/topology.h"
#include "sample/vertex_batch.h"

using namespace mrfmesh;

namespace {

enum class Path { Best, Avx2, Scalar };

// smooth() on the widest batched path the CPU has, on the four-lane AVX2 path
// (MRFMESH_SIMD=avx2), or on the scalar path (MRFMESH_NO_SIMD).
SmoothResult run(const Mesh& m, const SmoothOptions& o, Path path) {
  if (path == Path::Avx2) setenv("MRFMESH_SIMD", "avx2", 1);
  if (path == Path::Scalar) setenv("MRFMESH_NO_SIMD", "1", 1);
  SmoothResult r = smooth(m, o);
  unsetenv("MRFMESH_SIMD");
  unsetenv("MRFMESH_NO_SIMD");
  return r;
}

void expect_same(const SmoothResult& a, const SmoothResult& b, const std::string& what) {
  EXPECT_TRUE(a.V == b.V) << what << ": max |difference| " << (a.V - b.V).cwiseAbs().maxCoeff();
  ASSERT_EQ(a.trace.size(), b.trace.size()) << what;
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].energy.total(), b.trace[i].energy.total()) << what << " sweep " << i;
    EXPECT_EQ(a.trace[i].accepted, b.trace[i].accepted) << what << " sweep " << i;
  }
}

}  // namespace

// Coloured sweeps with the Normal proposal, batched (8 and 4 lanes) and scalar, on 1 and 2 threads: identical
// positions and traces. The meshes have a border (open ridge: border vertices and border
// stencil edges), varying valence (ridge, sphere), pinned vertices, edge weights, and
// permanently degenerate faces (two pinned vertices on the same point: every ring face with
// both of them has zero area, so delta's len == 0 branch runs; a vertex with no normal).
TEST(VertexBatch, SameBitsAsScalarSweep) {
  const int width = sample::VertexBatch::simd_width();
  if (width < 8) std::printf("note: %d SIMD lanes on this CPU: not every path below is batched\n", width);
  Shape ridge = make_ridge(60, 12, 24);
  ridge.mesh.V = add_gaussian_noise(ridge.mesh, 0.15, 3);
  Shape sphere = make_sphere(4);
  sphere.mesh.V = add_gaussian_noise(sphere.mesh, 0.1, 4);
  // Degenerate faces: vertex b moved onto its neighbour a, both pinned.
  Mesh degenerate = sphere.mesh;
  const Topology topo = build_topology(degenerate.F, degenerate.num_vertices());
  const int a = degenerate.F(100, 0), b = degenerate.F(100, 1);
  degenerate.V.row(b) = degenerate.V.row(a);
  // No normal at all: every neighbour of vertex c on one point (pinned), so each of c's ring
  // faces has zero area wherever c goes and c takes the isotropic step of propose().
  const int c = degenerate.F(900, 0);
  std::vector<int> pinned = {a, b};
  for (int e : topo.vertex_edges.row(c)) {
    const int w = topo.edge_vertices[e][0] == c ? topo.edge_vertices[e][1] : topo.edge_vertices[e][0];
    degenerate.V.row(w) = degenerate.V.row(degenerate.F(900, 1));
    pinned.push_back(w);
  }

  struct Case {
    const char* name;
    const Mesh* mesh;
    std::vector<int> pinned;
    bool weights;
  };
  const Case cases[] = {{"ridge", &ridge.mesh, {}, false},
                        {"sphere pinned weighted", &sphere.mesh, {0, 5, 17, 400}, true},
                        {"degenerate", &degenerate, pinned, false}};
  for (const Case& c : cases)
    for (Prior prior : {Prior::Quadratic, Prior::Sqrt})
      for (int threads : {1, 2}) {
        SmoothOptions o;
        o.prior.prior = prior;
        o.iterations = 6;
        o.stop_fraction = 0;
        o.t0 = 0.02;  // uphill moves too, so the acceptance uniforms matter
        o.threads = threads;
        o.pinned = c.pinned;
        if (c.weights) {
          const Topology t = build_topology(c.mesh->F, c.mesh->num_vertices());
          o.edge_weights.resize(t.num_edges);
          for (int e = 0; e < t.num_edges; ++e) o.edge_weights[e] = (e % 7) / 6.0;
        }
        const std::string what = std::string(c.name) + (prior == Prior::Quadratic ? " quadratic" : " sqrt") +
                                 " threads " + std::to_string(threads);
        const SmoothResult scalar = run(*c.mesh, o, Path::Scalar);
        expect_same(run(*c.mesh, o, Path::Best), scalar, what + " widest");
        expect_same(run(*c.mesh, o, Path::Avx2), scalar, what + " avx2");
        EXPECT_GT(scalar.trace.back().accepted, 0) << what;
      }
}
