// Generates the noisy cube, smooths it with the default method and checks that the result is
// closer to the clean cube than the noisy one: the installed headers and library work.
#include <cstdio>

#include <mrfmesh/denoise.h>
#include <mrfmesh/distance.h>
#include <mrfmesh/noise.h>
#include <mrfmesh/shapes.h>
#include <mrfmesh/topology.h>

int main() {
  const mrfmesh::Shape cube = mrfmesh::make_cube(6);
  mrfmesh::Mesh noisy = cube.mesh;
  noisy.V = mrfmesh::add_gaussian_noise(cube.mesh, 0.3, 1);
  mrfmesh::Mesh smoothed = noisy;
  smoothed.V = mrfmesh::denoise(noisy, mrfmesh::build_topology(noisy.F, noisy.num_vertices())).V;
  const double before = mrfmesh::compare_meshes(cube.mesh, noisy).symmetric.rms;
  const double after = mrfmesh::compare_meshes(cube.mesh, smoothed).symmetric.rms;
  std::printf("rms distance to the clean cube: noisy %.4f, smoothed %.4f\n", before, after);
  return after < before ? 0 : 1;
}
