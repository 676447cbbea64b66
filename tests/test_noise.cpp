// Gaussian noise in mean edge lengths (thesis 7.1): reproducible and of the asked size.
#include <gtest/gtest.h>

#include <cmath>

#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"

using namespace mrfmesh;

TEST(Noise, SameSeedSameOutputOtherSeedOther) {
  const Shape s = make_cube(10);
  const Positions a = add_gaussian_noise(s.mesh, 0.3, 7);
  const Positions b = add_gaussian_noise(s.mesh, 0.3, 7);
  const Positions c = add_gaussian_noise(s.mesh, 0.3, 8);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(Noise, IsotropicStandardDeviationInMeanEdgeLengths) {
  const Shape s = make_cube(40);  // 9602 vertices: 28806 samples
  const double l = mean_edge_length(s.mesh);
  const double sigma = 0.2;
  const Positions d = add_gaussian_noise(s.mesh, sigma, 3) - s.mesh.V;
  const double n = 3.0 * d.rows();
  const double mean = d.sum() / n;
  const double sd = std::sqrt((d.array() - mean).square().sum() / n);
  // Standard error of the sd estimate is sd/sqrt(2n) ~ 0.4%: allow 2%.
  EXPECT_NEAR(sd / (sigma * l), 1.0, 0.02);
  EXPECT_NEAR(mean / (sigma * l), 0.0, 0.02);
  // Coordinates are independent: the correlation of x and y is near 0.
  const double cxy = (d.col(0).array() * d.col(1).array()).mean() / (sigma * l * sigma * l);
  EXPECT_NEAR(cxy, 0.0, 0.05);
}

TEST(Noise, NormalDirectionMovesAlongTheVertexNormal) {
  const Shape s = make_cube(10);
  const Positions N = vertex_normals(s.mesh.V, s.mesh.F);
  const Positions d = add_gaussian_noise(s.mesh, 0.3, 1, NoiseDirection::Normal) - s.mesh.V;
  for (int v = 0; v < d.rows(); ++v)
    EXPECT_NEAR(d.row(v).cross(N.row(v)).norm(), 0.0, 1e-12);
  EXPECT_GT(d.norm(), 0.0);
}

TEST(Noise, RejectsBadSigma) {
  const Shape s = make_cube(2);
  EXPECT_THROW(add_gaussian_noise(s.mesh, -1, 1), UsageError);
  EXPECT_THROW(add_gaussian_noise(s.mesh, std::nan(""), 1), UsageError);
  EXPECT_TRUE(add_gaussian_noise(s.mesh, 0, 1) == s.mesh.V);
}
