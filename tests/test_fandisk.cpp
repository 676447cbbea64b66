// Issue 5 on the thesis's real model: fandisk (6475 vertices) with noise of 0.1 mean edge
// lengths. Skipped when Debian's libcgal-demo data is not installed (scripts/setup.sh does).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <utility>

#include "mrfmesh/coupled.h"
#include "mrfmesh/distance.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/ridge_metrics.h"
#include "mrfmesh/ridges.h"

using namespace mrfmesh;

namespace {

struct Fandisk {
  Mesh clean, noisy;
  Topology topo;
  EdgeLabels truth;  // 0 on the clean edges sharper than 30 degrees (as bench/quality.py)
};

const Fandisk* fandisk() {
  static const Fandisk* f = [] () -> Fandisk* {
    if (!std::filesystem::exists(MRFMESH_FANDISK)) return nullptr;
    auto* d = new Fandisk;
    d->clean = read_mesh(MRFMESH_FANDISK);
    d->noisy = d->clean;
    d->noisy.V = add_gaussian_noise(d->clean, 0.1, 1);
    d->topo = build_topology(d->clean.F, d->clean.num_vertices());
    d->truth = threshold_truth(d->clean, 30 * kDeg);
    return d;
  }();
  return f;
}

double normal_error(const Fandisk& f, const Positions& V) {
  return mean_normal_error_deg(f.clean.V, V, f.clean.F);
}
}  // namespace

// Thesis 11.2 / Figs. 11.6-11.7: the coupled model denoises better than the pure quadratic
// prior (which rounds the features) and keeps most feature edges.
TEST(Fandisk, CoupledModelBeatsPureQuadraticAndFindsTheRidges) {
  const Fandisk* f = fandisk();
  if (!f) GTEST_SKIP() << "fandisk not installed (" << MRFMESH_FANDISK << ")";
  CoupledOptions c;  // Fig. 11.5's parameters; 100 sweeps
  const CoupledResult coupled = smooth_coupled(f->noisy, f->topo, c);
  SmoothOptions pure = c.vertex;  // the same vertex process without the edge process
  const SmoothResult quad = smooth(f->noisy, f->topo, pure);
  const double e_noisy = normal_error(*f, f->noisy.V), e_quad = normal_error(*f, quad.V),
               e_coupled = normal_error(*f, coupled.V);
  const RidgeScore s = score_ridges(to_edge_labels(f->topo, coupled.labels), f->truth);
  std::printf("fandisk 0.1: normal error noisy %.2f, pure quadratic %.2f, coupled %.2f deg; ridges recall %.3f "
              "precision %.3f\n",
              e_noisy, e_quad, e_coupled, s.recall, s.precision);
  EXPECT_LT(e_coupled, e_quad);
  EXPECT_LT(e_coupled, e_noisy);
  EXPECT_GT(s.recall, 0.8);
}

// The default beats the best peer of bench/README.md (MeshLab Taubin: 6.6 deg, 0.065 l) by
// far, and the best published numbers of issue 5 for this case (1.62 deg / 0.025 l), in
// well under a second. Measured: 1.29 deg, 0.0222 l, 0 flipped, recall 0.999.
TEST(Fandisk, DefaultDenoiserIsCloseToTheCleanModel) {
  const Fandisk* f = fandisk();
  if (!f) GTEST_SKIP() << "fandisk not installed (" << MRFMESH_FANDISK << ")";
  const NormalMrfResult r = smooth_normal_mrf(f->noisy, f->topo, {});
  const Comparison c = compare_meshes(f->clean, Mesh{r.V, f->clean.F});
  const RidgeScore s = score_ridges(to_edge_labels(f->topo, r.labels), f->truth);
  std::printf("fandisk 0.1 default: normal error %.2f deg, mean distance %.4f l, flipped %d, ridge recall %.3f\n",
              *c.normal_error_deg, c.symmetric.mean / c.reference_mean_edge, *c.flipped_faces, s.recall);
  EXPECT_LT(*c.normal_error_deg, 1.62);
  EXPECT_LT(c.symmetric.mean / c.reference_mean_edge, 0.025);
  EXPECT_EQ(*c.flipped_faces, 0);
  EXPECT_GT(s.recall, 0.9);
}

// The two label/normal refinements of the default each pay for themselves on fandisk (the
// reasons in docs/defaults.md): without the line-averaged label angles 1.36 deg / 0.0233 l,
// without the bias correction 1.51 deg / 0.0306 l, against 1.29 / 0.0222 with both.
TEST(Fandisk, LineSupportAndBiasCorrectionEachHelp) {
  const Fandisk* f = fandisk();
  if (!f) GTEST_SKIP() << "fandisk not installed (" << MRFMESH_FANDISK << ")";
  const auto run = [&](const NormalMrfOptions& o) {
    const Comparison c = compare_meshes(f->clean, Mesh{smooth_normal_mrf(f->noisy, f->topo, o).V, f->clean.F});
    return std::pair{*c.normal_error_deg, c.symmetric.mean / c.reference_mean_edge};
  };
  const auto both = run({});
  NormalMrfOptions o;
  o.line_support = false;
  const auto no_line = run(o);
  o = {};
  o.bias_correction = false;
  const auto no_bias = run(o);
  std::printf("fandisk 0.1: default %.3f / %.4f, no line support %.3f / %.4f, no bias correction %.3f / %.4f\n",
              both.first, both.second, no_line.first, no_line.second, no_bias.first, no_bias.second);
  EXPECT_LT(both.first, no_line.first);
  EXPECT_LT(both.second, no_line.second);
  EXPECT_LT(both.first, no_bias.first);
  EXPECT_LT(both.second, 0.9 * no_bias.second);
}
