// The default denoiser (denoise.h): no harm on organic and irregular meshes, clean input left
// alone, the noise estimate, the SURE low-pass. Meshes of Debian's libcgal-demo data (the
// tests skip when it is missing; scripts/setup.sh installs it). The noise here is the
// library's own (add_gaussian_noise), not the development set's: the same distribution,
// other draws, so these runs also check that the default is not fitted to those files.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mrfmesh/denoise.h"
#include "mrfmesh/distance.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/io.h"
#include "mrfmesh/low_pass.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/noise_estimate.h"
#include "mrfmesh/ridge_metrics.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/edge_labels.h"
#include "mrfmesh/shapes.h"
#include "mesh/reorder.h"
#include "solve/low_pass_chain.h"

using namespace mrfmesh;

namespace {

// The symmetric mean distance in mean edge lengths of the clean mesh (`compare`'s mean_l).
double mean_l(const Comparison& c) { return c.symmetric.mean / c.reference_mean_edge; }

std::string cgal_mesh(const std::string& name) { return std::string(MRFMESH_CGAL_MESHES_DIR) + "/" + name + ".off"; }

#define REQUIRE_CGAL_MESH(name)                                                          \
  if (!std::filesystem::exists(cgal_mesh(name))) GTEST_SKIP() << cgal_mesh(name) << " missing (libcgal-demo)"

struct Trial {
  Comparison noisy, result;
  DenoiseResult r;
};

Trial run(const Mesh& clean, double sigma, std::uint64_t seed) {
  Mesh noisy = clean;
  noisy.V = add_gaussian_noise(clean, sigma, seed);
  Trial out;
  out.r = denoise(noisy, build_topology(noisy.F, noisy.num_vertices()));
  out.noisy = compare_meshes(clean, noisy);
  out.result = compare_meshes(clean, Mesh{out.r.V, clean.F});
  std::printf("sigma %.1f: %s, noise %.3f, input %.2f deg / %.4f l, result %.2f deg / %.4f l\n", sigma,
              model_name(out.r.model), out.r.noise.sigma, *out.noisy.normal_error_deg, mean_l(out.noisy),
              *out.result.normal_error_deg, mean_l(out.result));
  return out;
}

// Issue 13, "no harm": both the normal error and the mean distance below the input's.
void expect_no_harm(const Trial& x) {
  EXPECT_LT(*x.result.normal_error_deg, *x.noisy.normal_error_deg);
  EXPECT_LT(mean_l(x.result), mean_l(x.noisy));
}

}  // namespace

// The coarse curved elephant, where the piecewise-flat model facets the surface: the
// discrepancy rejects it and the low-pass improves on the input.
TEST(Denoise, ElephantNoHarm) {
  REQUIRE_CGAL_MESH("elephant");
  const Mesh clean = read_mesh(cgal_mesh("elephant"));
  for (double sigma : {0.1, 0.3}) {
    const Trial x = run(clean, sigma, 11);
    expect_no_harm(x);
    EXPECT_EQ(x.r.model, DenoiseModel::LowPass) << "sigma " << sigma;
  }
}

// Long thin triangles and fans (a CAD export): the old default cracked it after one round.
TEST(Denoise, CouplingdownNoHarm) {
  REQUIRE_CGAL_MESH("couplingdown");
  expect_no_harm(run(read_mesh(cgal_mesh("couplingdown")), 0.2, 11));
}

// The open turbine blade (8231 vertices, long thin triangles), a smooth curved surface: the
// normal field stays within the noise (0.93 sigma) but labels a web of ridges and facets it
// (12.37 deg). Step 3a rejects it, its ridges not being curves, and the low-pass smooths it.
TEST(Denoise, SmoothBladeIsNotFaceted) {
  REQUIRE_CGAL_MESH("blade");
  const Trial x = run(read_mesh(cgal_mesh("blade")), 0.1, 11);
  const NormalMrfRound& last = x.r.normal_field.trace.back();
  EXPECT_LE(x.r.normal_field_move, 1.0) << "within the noise: the move alone would accept it";
  EXPECT_LT(2 * last.curve_vertices, last.ridge_vertices);
  EXPECT_EQ(x.r.normal_field_verdict, NormalFieldVerdict::RidgesNotCurves);
  EXPECT_EQ(x.r.model, DenoiseModel::LowPass);
  expect_no_harm(x);
  EXPECT_LT(*x.result.normal_error_deg, 8.0) << "the normal field's facets gave 12-13 deg, the low-pass 5.4";
}

// The normal field only where the data show its ridges as creases (step 3b): on the smooth
// mushroom at noise 0.3 it flattens facets joined by ridge curves (57-80% of ridge vertices
// inside a curve, so step 3a passes it) and moves within the noise, but a crease term at its
// ridges explains the input no better than noise would. The low-pass is far better there.
TEST(Denoise, SmoothMushroomIsNotFaceted) {
  REQUIRE_CGAL_MESH("mushroom");
  const Mesh clean = read_mesh(cgal_mesh("mushroom"));
  const Trial x = run(clean, 0.3, 5);
  const RidgeCreases& c = x.r.normal_field.ridge_creases;
  const double s2 = x.r.noise.sigma * x.r.noise.sigma;
  std::printf("mushroom 0.3: normal field moved %.2f sigma, %lld ridge vertices, crease gain %.2f +- %.2f sigma^2\n",
              x.r.normal_field_move, c.vertices, c.mean_gain / s2, c.gain_error / s2);
  EXPECT_LE(x.r.normal_field_move, 1.0) << "within the noise: the move alone would accept it";
  EXPECT_GT(c.vertices, 100);
  EXPECT_LT(c.mean_gain, 2 * s2);
  EXPECT_EQ(x.r.normal_field_verdict, NormalFieldVerdict::RidgesNotCreases);
  EXPECT_EQ(x.r.model, DenoiseModel::LowPass);
  expect_no_harm(x);
  // The field itself (forced, as `--method normal-field`) is worse on both metrics.
  Mesh noisy = clean;
  noisy.V = add_gaussian_noise(clean, 0.3, 5);
  const NormalMrfResult field = smooth_normal_mrf(noisy, build_topology(noisy.F, noisy.num_vertices()), NormalMrfOptions{});
  const Comparison f = compare_meshes(clean, Mesh{field.V, clean.F});
  std::printf("mushroom 0.3: default %.2f deg / %.4f l, normal field %.2f / %.4f\n", *x.result.normal_error_deg,
              mean_l(x.result), *f.normal_error_deg, mean_l(f));
  EXPECT_LT(*x.result.normal_error_deg, *f.normal_error_deg);
  EXPECT_LT(mean_l(x.result), mean_l(f));
}

// A noisy sphere (generated): smooth everywhere, no ridge is reported.
TEST(Denoise, SphereNoHarmNoRidges) {
  const Shape sphere = make_sphere(4);
  for (double sigma : {0.1, 0.3}) {
    const Trial x = run(sphere.mesh, sigma, 5);
    expect_no_harm(x);
    int ridges = 0;
    for (double e : x.r.labels) ridges += e < 0.5;
    EXPECT_EQ(ridges, 0) << "sigma " << sigma;
  }
}

// The CAD results stay: on the noisy cube and fandisk the normal field is accepted, so the
// default keeps the numbers the normal-field tests assert (test_default_denoiser.cpp,
// test_fandisk.cpp), and its ridges.
TEST(Denoise, CubeAndFandiskKeepTheNormalField) {
  const Shape cube = make_cube(10);
  for (double sigma : {0.1, 0.2, 0.3}) EXPECT_EQ(run(cube.mesh, sigma, 7).r.model, DenoiseModel::NormalField);
  REQUIRE_CGAL_MESH("fandisk");
  const Mesh fandisk = read_mesh(cgal_mesh("fandisk"));
  for (double sigma : {0.1, 0.3}) {
    const Trial x = run(fandisk, sigma, 3);
    EXPECT_EQ(x.r.model, DenoiseModel::NormalField) << "sigma " << sigma;
    expect_no_harm(x);
  }
}

// The default on a clean CGAL mesh, and how far its result is from it.
struct CleanRun {
  DenoiseResult r;
  Comparison c;
};
CleanRun denoise_clean(const char* name) {
  const Mesh clean = read_mesh(cgal_mesh(name));
  CleanRun out{denoise(clean, build_topology(clean.F, clean.num_vertices())), {}};
  out.c = compare_meshes(clean, Mesh{out.r.V, clean.F});
  return out;
}

// Clean input is left alone (issue 13, point 8): the small CAD solids keep their shape (the
// old default turned cube.off inside out: 111 degrees), and clean fandisk barely moves.
TEST(Denoise, CleanSolidsUnchanged) {
  for (const char* name : {"cube", "hedra", "beam", "corner", "fandisk-box", "tetrahedron", "fandisk"}) {
    if (!std::filesystem::exists(cgal_mesh(name))) GTEST_SKIP() << cgal_mesh(name) << " missing (libcgal-demo)";
    const auto [r, c] = denoise_clean(name);
    std::printf("%s: %s, noise %.4f, moved %.5f l, normals %.4f deg\n", name, model_name(r.model), r.noise.sigma,
                mean_l(c), *c.normal_error_deg);
    EXPECT_LT(*c.normal_error_deg, 0.5) << name;
    EXPECT_LE(mean_l(c), 0.02) << name;
    EXPECT_EQ(*c.flipped_faces, 0) << name;
  }
}

// Clean input is left alone (issue 13, point 8) on curved meshes whose shape the fits do not
// wholly absorb: the noise is the lower tail's lowest bound (step 1), which falls towards the
// flat patches on a clean mesh, so the filter moves them within the limits (0.02 l,
// 1 deg). With the 10% quantile as the noise they moved 0.008 l / 1.14 deg (knot2), 0.002 l /
// 1.02 deg (rotor_small) and 0.008 l / 2.26 deg (elk).
TEST(Denoise, CleanCurvedMeshesBarelyMove) {
  for (const char* name : {"knot2", "rotor_small", "elk"}) {
    if (!std::filesystem::exists(cgal_mesh(name))) GTEST_SKIP() << cgal_mesh(name) << " missing (libcgal-demo)";
    const auto [r, c] = denoise_clean(name);
    std::printf("%s: %s, noise %.4f (10%% quantile's %.4f), moved %.5f l, normals %.4f deg\n", name, model_name(r.model),
                r.noise.sigma, r.noise.upper, mean_l(c), *c.normal_error_deg);
    EXPECT_LE(*c.normal_error_deg, 1.0) << name;
    EXPECT_LE(mean_l(c), 0.02) << name;
  }
}

// The noise estimate: close to the truth on a noisy plane-like surface (the cube's sides) and
// a sphere, 0 on a clean piecewise-flat mesh, and proportional under scaling (scale-free).
TEST(NoiseEstimate, MeasuresTheNoise) {
  const Shape sphere = make_sphere(5);  // 10242 vertices
  const Topology ts = build_topology(sphere.mesh.F, sphere.mesh.num_vertices());
  for (double sigma : {0.05, 0.1, 0.2}) {
    Mesh noisy = sphere.mesh;
    noisy.V = add_gaussian_noise(sphere.mesh, sigma, 3);
    const double est = estimate_noise(noisy, ts).sigma;
    std::printf("sphere sigma %.2f: estimate %.4f\n", sigma, est);
    EXPECT_NEAR(est, sigma, 0.15 * sigma);
    noisy.V *= 1000.0;
    EXPECT_NEAR(estimate_noise(noisy, ts).sigma, est, 1e-9 * est);
  }
  const Shape cube = make_cube(10);
  EXPECT_EQ(estimate_noise(cube.mesh, build_topology(cube.mesh.F, cube.mesh.num_vertices())).sigma, 0.0);
}

// The noise is the lowest of the lower tail's bounds (NoiseEstimate::sigma): on pure noise
// over a smooth surface the lower tail of the patch estimates is the noise's, so every bound
// is within a few percent of the 10% quantile's; on a coarse clean mesh the residuals are
// shape, flat patches have almost none, and the lowest bound falls far below the 10%
// quantile's. It never exceeds it.
TEST(NoiseEstimate, LowerTailIsTheNoiseOnNoiseAndBelowItOnShape) {
  const Shape sphere = make_sphere(5);
  const Topology ts = build_topology(sphere.mesh.F, sphere.mesh.num_vertices());
  for (double sigma : {0.05, 0.2}) {
    Mesh noisy = sphere.mesh;
    noisy.V = add_gaussian_noise(sphere.mesh, sigma, 5);
    const NoiseEstimate e = estimate_noise(noisy, ts);
    std::printf("sphere sigma %.2f: estimate %.4f, 10%% quantile's %.4f\n", sigma, e.sigma, e.upper);
    EXPECT_LE(e.sigma, e.upper);
    EXPECT_GT(e.sigma, 0.9 * e.upper);
  }
  REQUIRE_CGAL_MESH("elephant");
  const Mesh elephant = read_mesh(cgal_mesh("elephant"));
  const NoiseEstimate e = estimate_noise(elephant, build_topology(elephant.F, elephant.num_vertices()));
  std::printf("clean elephant: estimate %.4f, 10%% quantile's %.4f\n", e.sigma, e.upper);
  EXPECT_GT(e.sigma, 0.0);
  EXPECT_LT(e.sigma, 0.7 * e.upper);
}

// The discrepancy bound (LowPassOptions::max_normal_move; docs/defaults.md, step 4b): the
// kept iterate moves the surface no further than the bound, a first iterate beyond it is
// shortened to it, and the default sets it to the measured noise. On the clean elephant the
// default stays within it; a bound below the free filter's move holds the move down, and no
// bound gives the unbounded bits.
TEST(LowPass, MovesNoFurtherThanTheDiscrepancyBound) {
  REQUIRE_CGAL_MESH("elephant");
  const Mesh elephant = read_mesh(cgal_mesh("elephant"));
  const Topology t = build_topology(elephant.F, elephant.num_vertices());
  const DenoiseResult r = denoise(elephant, t);
  ASSERT_EQ(r.model, DenoiseModel::LowPass);
  std::printf("clean elephant: noise %.4f (10%% quantile's %.4f), moved %.4f in %d pairs (first step %.3f)\n",
              r.noise.sigma, r.noise.upper, r.low_pass.normal_move, r.low_pass.iterations, r.low_pass.first_step);
  EXPECT_LE(r.low_pass.normal_move, r.noise.sigma * (1 + 1e-12));
  LowPassOptions free;
  free.sigma = r.noise.sigma;
  const LowPassResult unbounded = low_pass(elephant, t, free);
  LowPassOptions bounded = free;
  bounded.max_normal_move = r.noise.sigma;
  EXPECT_TRUE(low_pass(elephant, t, bounded).V == r.V) << "the default's bound is the noise";
  bounded.max_normal_move = unbounded.normal_move / 2;
  const LowPassResult held = low_pass(elephant, t, bounded);
  EXPECT_LE(held.normal_move, bounded.max_normal_move * (1 + 1e-12));
  EXPECT_LT(held.normal_move, unbounded.normal_move) << "the bound did not bind";
  // A bound far above every move changes nothing.
  bounded.max_normal_move = 100;
  EXPECT_TRUE(low_pass(elephant, t, bounded).V == unbounded.V);
  bounded.max_normal_move = -1;
  EXPECT_THROW(low_pass(elephant, t, bounded), UsageError);
}

// SURE stops the low-pass at a finite number of iterations on noise; its risk estimate is
// close to the true squared error along the normals (Stein: unbiased for a linear filter);
// the bank keeps the filter of lowest risk; pinned vertices stay; with no iteration, or
// with no noise, the input comes back bit for bit.
TEST(LowPass, SureTracksTheErrorAndPinsHold) {
  const Shape sphere = make_sphere(4);
  Mesh noisy = sphere.mesh;
  noisy.V = add_gaussian_noise(sphere.mesh, 0.2, 9);
  const Topology t = build_topology(noisy.F, noisy.num_vertices());
  const double l = mean_edge_length(t, noisy.V);
  LowPassOptions one;
  one.sigma = 0.2 * mean_edge_length(t, sphere.mesh.V) / l;  // the true noise, in the input's l
  one.pass_bands = {0.1};
  one.weightings = {UmbrellaWeights::Uniform};
  const LowPassResult free_run = low_pass(noisy, t, one);
  EXPECT_GT(free_run.iterations, 0);
  EXPECT_LT(free_run.iterations, LowPassOptions{}.max_iterations);
  // The true error along the result's normals, per vertex, in l^2 (the risk's unit).
  const Positions N = vertex_normals(free_run.V, noisy.F);
  double err = 0;
  for (int v = 0; v < noisy.num_vertices(); ++v) {
    const double d = (free_run.V.row(v) - sphere.mesh.V.row(v)).dot(N.row(v)) / l;
    err += d * d;
  }
  err /= noisy.num_vertices();
  EXPECT_NEAR(free_run.risk, err, 0.25 * err);
  LowPassOptions bank_options;
  bank_options.sigma = one.sigma;
  const LowPassResult bank = low_pass(noisy, t, bank_options);
  EXPECT_LE(bank.risk, free_run.risk);
  EXPECT_LT(*compare_meshes(sphere.mesh, Mesh{bank.V, noisy.F}).normal_error_deg,
            *compare_meshes(sphere.mesh, noisy).normal_error_deg);
  // Pinned vertices stay (the bank runs in another vertex order: they must map back), the
  // rest comes back in the caller's order: the result is closer to the clean sphere vertex
  // by vertex than the input.
  LowPassOptions o;
  o.pinned = {0, 17, 400};
  const LowPassResult pinned = low_pass(noisy, t, o);
  EXPECT_GT(pinned.sigma, 0.1);  // estimated
  EXPECT_GT(pinned.normal_move, 0);
  for (int v : o.pinned) EXPECT_TRUE(pinned.V.row(v) == noisy.V.row(v)) << v;
  EXPECT_LT((pinned.V - sphere.mesh.V).rowwise().norm().mean(), 0.8 * (noisy.V - sphere.mesh.V).rowwise().norm().mean());
  o.max_iterations = 0;
  EXPECT_TRUE(low_pass(noisy, t, o).V == noisy.V);
  const Shape cube = make_cube(6);  // clean and piecewise flat: no noise measured
  EXPECT_TRUE(low_pass(cube.mesh, build_topology(cube.mesh.F, cube.mesh.num_vertices()), {}).V == cube.mesh.V);
  o.lambda = 1.5;
  EXPECT_THROW(low_pass(noisy, t, o), UsageError);
  LowPassOptions no_weighting;
  no_weighting.weightings.clear();
  EXPECT_THROW(low_pass(noisy, t, no_weighting), UsageError);
}

// The scale-dependent umbrella does not drag the vertices of an irregular CAD export along
// its long thin triangles and fans: ten filter iterations on the clean couplingdown move the
// vertices far less with inverse-distance weights than with uniform ones (measured: RMS
// 0.13 l against 0.70 l), and bend its surface less (normal error 14 against 27 degrees).
TEST(LowPass, InverseDistanceDriftsLessOnIrregularMeshes) {
  REQUIRE_CGAL_MESH("couplingdown");
  const Mesh clean = read_mesh(cgal_mesh("couplingdown"));
  const Topology t = build_topology(clean.F, clean.num_vertices());
  const double l = mean_edge_length(t, clean.V);
  double drift[2], normal_error[2];
  for (int k = 0; k < 2; ++k) {
    LowPassOptions o;
    o.sigma = 10;  // so large that the risk falls with every iteration: all ten are kept
    o.max_iterations = 10;
    o.patience = 100;
    o.weightings = {k == 0 ? UmbrellaWeights::Uniform : UmbrellaWeights::InverseDistance};
    o.pass_bands = {0.1};
    const LowPassResult r = low_pass(clean, t, o);
    ASSERT_EQ(r.iterations, 10);
    drift[k] = std::sqrt((r.V - clean.V).rowwise().squaredNorm().mean()) / l;
    normal_error[k] = *compare_meshes(clean, Mesh{r.V, clean.F}).normal_error_deg;
  }
  std::printf("RMS move %.3f l / %.3f l, normal error %.2f / %.2f deg (uniform / inverse distance)\n", drift[0],
              drift[1], normal_error[0], normal_error[1]);
  EXPECT_LT(drift[1], 0.5 * drift[0]);
  EXPECT_LT(normal_error[1], 0.75 * normal_error[0]);
}

// The cotangent weights (low_pass.h): on a flat grid of equilateral triangles every angle is
// 60 deg, so an inner vertex's six weights are equal (the uniform umbrella); an edge facing
// two obtuse angles (cot a + cot b < 0) gets no weight beyond the floor, not a negative one.
TEST(LowPass, CotangentWeightsOfEquilateralAndObtuseTriangles) {
  // Rows of an equilateral grid, 5 x 5 vertices, the middle vertex (12) inner.
  Mesh grid;
  grid.V.resize(25, 3);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) grid.V.row(5 * r + c) << c + 0.5 * r, r * std::sqrt(3.0) / 2, 0;
  std::vector<std::array<int, 3>> faces;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const int a = 5 * r + c;
      faces.push_back({a, a + 1, a + 5});
      faces.push_back({a + 1, a + 6, a + 5});
    }
  grid.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) grid.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  const Topology t = build_topology(grid.F, grid.num_vertices());
  const Csr nb = solve::lowpass::neighbour_lists(t);
  const std::vector<double> w = solve::lowpass::umbrella_weights(t, grid.F, nb, grid.V, UmbrellaWeights::Cotangent);
  ASSERT_EQ(nb.row_size(12), 6);
  for (int j = nb.offsets[12]; j < nb.offsets[13]; ++j) EXPECT_NEAR(w[j], 1.0 / 6, 1e-12);
  // A rhombus folded flat the other way: the diagonal 0-1 faces two 150 deg angles.
  Mesh kite;
  kite.V.resize(4, 3);
  kite.V << 0, 0, 0, 1, 0, 0, 0.5, 0.1, 0, 0.5, -0.1, 0;
  kite.F.resize(2, 3);
  kite.F << 0, 1, 2, 1, 0, 3;
  const Topology tk = build_topology(kite.F, 4);
  const Csr nk = solve::lowpass::neighbour_lists(tk);
  const std::vector<double> wk = solve::lowpass::umbrella_weights(tk, kite.F, nk, kite.V, UmbrellaWeights::Cotangent);
  for (int j = nk.offsets[0]; j < nk.offsets[1]; ++j) {
    EXPECT_GE(wk[j], 0);
    if (nk.indices[j] == 1) EXPECT_LT(wk[j], 1e-6);
  }
}

// A boundary is smoothed as a curve (Taubin 1995, sec. 5; low_pass_chain.cpp): a boundary
// vertex's weights fall on its two neighbours along the boundary only, for every weighting.
// Its other neighbours all lie on one side of it, and with them in its umbrella the boundary
// crept inwards on every step: on the noisy hemisphere below, the equator rose 0.36 l along
// the surface (mean distance 0.073 l); along itself it stays within 0.05 l (0.057 l).
TEST(LowPass, BoundaryIsSmoothedAlongItself) {
  // The upper half of the sphere (faces above the equator), renumbered.
  const Shape sphere = make_sphere(4);
  std::vector<int> map(sphere.mesh.num_vertices(), -1), ids;
  std::vector<std::array<int, 3>> faces;
  for (Eigen::Index f = 0; f < sphere.mesh.F.rows(); ++f) {
    double z = 0;
    for (int k = 0; k < 3; ++k) z += sphere.mesh.V(sphere.mesh.F(f, k), 2);
    if (z <= 0) continue;
    std::array<int, 3> g{};
    for (int k = 0; k < 3; ++k) {
      int& m = map[sphere.mesh.F(f, k)];
      if (m < 0) m = static_cast<int>(ids.size()), ids.push_back(sphere.mesh.F(f, k));
      g[k] = m;
    }
    faces.push_back(g);
  }
  Mesh half;
  half.V.resize(static_cast<Eigen::Index>(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) half.V.row(static_cast<Eigen::Index>(i)) = sphere.mesh.V.row(ids[i]);
  half.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) half.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  const Topology t = build_topology(half.F, half.num_vertices());
  const Csr nb = solve::lowpass::neighbour_lists(t);
  for (UmbrellaWeights kind : {UmbrellaWeights::Uniform, UmbrellaWeights::InverseDistance, UmbrellaWeights::Cotangent}) {
    const std::vector<double> w = solve::lowpass::umbrella_weights(t, half.F, nb, half.V, kind);
    for (int v = 0; v < t.num_vertices; ++v) {
      if (!t.vertex_boundary[v]) continue;
      double on_boundary = 0;
      int count = 0;
      for (int j = nb.offsets[v]; j < nb.offsets[v + 1]; ++j)
        if (t.is_boundary_edge(t.vertex_edges.row(v)[j - nb.offsets[v]])) on_boundary += w[j], ++count;
        else EXPECT_EQ(w[j], 0.0) << v;
      EXPECT_EQ(count, 2) << v;
      EXPECT_NEAR(on_boundary, 1.0, 1e-12) << v;
    }
  }
  Mesh noisy = half;
  noisy.V = add_gaussian_noise(half, 0.2, 1);
  const double l = mean_edge_length(t, half.V);
  LowPassOptions o;
  o.sigma = 0.2 * l / mean_edge_length(t, noisy.V);
  const LowPassResult r = low_pass(noisy, t, o);
  double rise = 0;
  int boundary = 0;
  for (int v = 0; v < t.num_vertices; ++v)
    if (t.vertex_boundary[v]) rise += (r.V(v, 2) - half.V(v, 2)) / l, ++boundary;
  ASSERT_GT(boundary, 0);
  rise /= boundary;
  const Comparison c = compare_meshes(half, Mesh{r.V, half.F});
  std::printf("boundary rise %.3f l, result %.2f deg / %.4f l\n", rise, *c.normal_error_deg, mean_l(c));
  EXPECT_LT(std::abs(rise), 0.05);
  EXPECT_LT(mean_l(c), 0.062);
}

// The bank keeps the lowest risk, except that the uniform umbrella wins a tie within one
// standard error of the lowest (docs/defaults.md, step 4): its SURE is exact, the
// inverse-distance filter's reads low. The error is asked for once, for the lowest chain,
// and only when that is not uniform.
TEST(LowPass, UniformWinsATieWithinTheRisksError) {
  using solve::lowpass::ChainChoice;
  using solve::lowpass::choose_chain;
  const auto U = UmbrellaWeights::Uniform, D = UmbrellaWeights::InverseDistance;
  const std::vector<ChainChoice> chains{{U, 0.1, 12, 1.00, 0}, {U, 0.05, 9, 0.98, 0}, {D, 0.1, 7, 0.95, 0}, {D, 0.05, 0, 0.5, 0}};
  std::vector<int> asked;
  const auto error = [&](double e) {
    return [&asked, e](int i) {
      asked.push_back(i);
      return e;
    };
  };
  EXPECT_EQ(choose_chain(chains, error(0.05)), 1);  // 0.98 <= 0.95 + 0.05; the chain without iterations never counts
  EXPECT_EQ(asked, std::vector<int>{2});
  asked.clear();
  EXPECT_EQ(choose_chain(chains, error(0.02)), 2);  // 0.98 > 0.95 + 0.02
  EXPECT_EQ(asked, std::vector<int>{2});
  asked.clear();
  const std::vector<ChainChoice> uniform_lowest{{U, 0.1, 3, 0.9, 0}, {D, 0.1, 5, 0.9, 0}, {D, 0.05, 5, 0.95, 0}};
  EXPECT_EQ(choose_chain(uniform_lowest, error(1)), 0);  // the first on a tie, and no error needed
  EXPECT_TRUE(asked.empty());
  EXPECT_EQ(choose_chain({{U, 0.1, 0, 0, 0}}, error(1)), -1);
  // The standard error of terms 1, 2, 3, 4 (risk = their mean 2.5 minus sigma^2 0.5): the
  // population deviation sqrt(1.25) over sqrt(4).
  util::ExactSum square;
  for (double r : {1.0, 2.0, 3.0, 4.0}) square.add(r * r);
  EXPECT_NEAR(solve::lowpass::risk_error(square, 2.0, 0.5, 4), std::sqrt(1.25 / 4), 1e-15);
}

// The relaxed first step (solve/low_pass_chain.h, ChainRisk): along X_0 + t (X_1 - X_0) the
// risk t^2 M + 2 sigma^2 (1 - t + t d) - sigma^2 is lowest at t* = sigma^2 (1 - d) / M. The
// first iterate takes t* when it is below 1; the whole pair otherwise, and every later pair.
TEST(LowPass, RelaxedFirstStepIsTheRisksMinimumAlongTheFirstPair) {
  using solve::lowpass::ChainRisk;
  using solve::lowpass::IterationSums;
  // n = 10 free vertices, sigma^2 = 1; the three probes' sum is 3 times the trace.
  const auto sums = [](double move, double trace) {
    IterationSums s;
    s.move.add(move);
    s.trace.add(3 * trace);
    return s;
  };
  ChainRisk large_move(1.0, 10, 10, LowPassOptions{});
  EXPECT_TRUE(large_move.add(sums(20, 7)));  // M = 2, d = 0.7: t* = 0.3 / 2
  EXPECT_DOUBLE_EQ(large_move.first_step(), 0.15);
  EXPECT_NEAR(large_move.best_risk(), 0.15 * 0.15 * 2 + 2 * (1 - 0.15 + 0.15 * 0.7) - 1, 1e-15);  // 0.955, below the pair's 2.4
  EXPECT_NEAR(large_move.kept_move(), 0.15 * std::sqrt(2.0), 1e-15);
  EXPECT_TRUE(large_move.add(sums(5, 4)));  // a second pair of lower risk, 0.5 + 0.8 - 1: whole pairs again
  EXPECT_EQ(large_move.best_iteration(), 2);
  EXPECT_EQ(large_move.first_step(), 1.0);
  ChainRisk small_move(1.0, 10, 10, LowPassOptions{});
  small_move.add(sums(2, 7));  // M = 0.2: t* = 1.5, so the whole pair
  EXPECT_EQ(small_move.first_step(), 1.0);
  EXPECT_NEAR(small_move.best_risk(), 0.2 + 1.4 - 1, 1e-15);
  EXPECT_EQ(solve::lowpass::relaxed_step(1.0, 0.0, 0.7), 1.0);  // no move: the pair as it is
}

// The one-standard-error rule (ChainRisk): the fewest pairs, from two on, whose risk is
// within one standard error of the lowest. Risks 0.1, -0.1, -0.2, -0.15 (n = 4, sigma^2 = 1):
// the lowest is the third; with its error 0.15 the second is kept, with 0.05 the third.
TEST(LowPass, OneStandardErrorRuleKeepsTheFewestPairsWithinTheError) {
  using solve::lowpass::ChainRisk;
  using solve::lowpass::IterationSums;
  const auto sums = [](double move, double trace, double square) {
    IterationSums s;
    s.move.add(move);
    s.trace.add(3 * trace);
    s.square.add(square);
    return s;
  };
  // The error of the third from its square sum q: sqrt((q / 4 - 0.8^2) / 4).
  for (const auto& [square, kept] : {std::pair{2.92, 2}, std::pair{2.6, 3}}) {
    ChainRisk risk(1.0, 4, 4, LowPassOptions{});
    risk.add(sums(0.4, 2.0, 0));  // M = 0.1, d = 0.5: t* = 5, the whole pair; risk 0.1
    risk.add(sums(0.4, 1.6, 0));  // -0.1
    risk.add(sums(0.8, 1.2, square));  // -0.2, the lowest
    risk.add(sums(1.2, 1.1, 0));  // -0.15
    EXPECT_EQ(risk.best_iteration(), 3);
    EXPECT_NEAR(risk.best_risk(), -0.2, 1e-15);
    EXPECT_EQ(risk.kept_iteration(), kept) << "square " << square;
    EXPECT_NEAR(risk.kept_risk(), kept == 2 ? -0.1 : -0.2, 1e-15);
  }
}

// Clean input is left alone on CAD exports with long thin triangles and fans (issue 13, point
// 8: moved <= 0.02 l, normals <= 1 deg). Their measured noise is tiny (0.0135 l and
// 0.00015 l) and one whole lambda|mu pair moved them 1.9 and 1.5 deg; the relaxed first step
// takes the fraction of it that the noise explains.
TEST(Denoise, CleanIrregularCadLeftAlone) {
  for (const char* name : {"couplingdown", "turbine"}) {
    if (!std::filesystem::exists(cgal_mesh(name))) GTEST_SKIP() << cgal_mesh(name) << " missing (libcgal-demo)";
    const auto [r, c] = denoise_clean(name);
    std::printf("%s: %s, noise %.5f, first step %.3g, moved %.5f l, normals %.4f deg\n", name, model_name(r.model),
                r.noise.sigma, r.low_pass.first_step, mean_l(c), *c.normal_error_deg);
    EXPECT_EQ(r.model, DenoiseModel::LowPass) << name;
    EXPECT_EQ(r.low_pass.iterations, 1) << name;
    EXPECT_LT(r.low_pass.first_step, 1.0) << name;
    EXPECT_LE(*c.normal_error_deg, 1.0) << name;
    EXPECT_LE(mean_l(c), 0.02) << name;
  }
}

// Results do not depend on the thread count.
TEST(Denoise, SameResultForAnyThreadCount) {
  const Shape sphere = make_sphere(4);
  Mesh noisy = sphere.mesh;
  noisy.V = add_gaussian_noise(sphere.mesh, 0.2, 2);
  const Topology t = build_topology(noisy.F, noisy.num_vertices());
  DenoiseOptions one, two;
  one.threads = 1;
  two.threads = 2;
  EXPECT_TRUE(denoise(noisy, t, one).V == denoise(noisy, t, two).V);
}

// m with its vertices in a shuffled order (a fixed Fisher-Yates), faces renumbered: a mesh
// whose file order is scattered, as scans often are.
namespace {
Mesh shuffled(const Mesh& m, std::uint64_t seed) {
  std::vector<int> order(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) order[i] = i;
  std::uint64_t x = seed;
  for (int i = m.num_vertices() - 1; i > 0; --i) {  // Fisher-Yates with a fixed LCG
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    std::swap(order[i], order[static_cast<int>((x >> 33) % static_cast<std::uint64_t>(i + 1))]);
  }
  std::vector<int> rank(order.size());
  for (size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  Mesh out{Positions(m.V.rows(), 3), m.F};
  for (int i = 0; i < m.num_vertices(); ++i) out.V.row(i) = m.V.row(order[i]);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = rank[m.F(f, k)];
  return out;
}
}  // namespace

// The reordering rule (reorder::worth_reordering): a generated cube, listed face by face, is
// local and kept; shuffled, and the subdivided sphere (each level appends its edge midpoints),
// are reordered, and breadth-first order then more than halves their median edge span (what
// the rule stands for without the search).
TEST(Reorder, ScatteredMeshesAreReorderedLocalOnesKept) {
  const Mesh cube = make_cube(20).mesh;
  const Topology t = build_topology(cube.F, cube.num_vertices());
  EXPECT_TRUE(reorder::breadth_first_if_worth(t).empty()) << "span " << reorder::median_edge_span(t);
  for (const Mesh& m : {shuffled(cube, 1), shuffled(cube, 2), make_sphere(5).mesh}) {
    const Topology s = build_topology(m.F, m.num_vertices());
    const std::vector<int> order = reorder::breadth_first_if_worth(s);
    ASSERT_EQ(static_cast<int>(order.size()), m.num_vertices());
    EXPECT_LT(2 * reorder::median_edge_span(s, reorder::inverse(order)), reorder::median_edge_span(s));
  }
}

// denoise_consuming (denoise.h) is denoise bit for bit, and gives the mesh back as it was: on
// meshes in shuffled vertex order (so that both reorder them), for the normal field (its
// labels renumbered back), the low-pass with outliers replaced (step 0 in place), pins, and a
// clean cube, which is left unchanged.
TEST(Denoise, ConsumingIsDenoiseBitForBitAndGivesTheMeshBack) {
    Mesh cube = make_cube(8).mesh;
  cube.V = add_gaussian_noise(cube, 0.2, 3);
  Mesh spiky = make_sphere(4).mesh;
  spiky.V = add_gaussian_noise(spiky, 0.05, 4);
  for (int v = 0; v < spiky.num_vertices(); v += 37) spiky.V.row(v) *= 1.08;  // about 0.8 l out along the normal
  const Shape clean = make_cube(6);  // no noise measured: returned unchanged
  for (const Mesh& m : {shuffled(cube, 1), shuffled(spiky, 2), shuffled(clean.mesh, 3)}) {
    const Topology t = build_topology(m.F, m.num_vertices());
    ASSERT_FALSE(reorder::breadth_first_if_worth(t).empty());
    DenoiseOptions o;
    o.pinned = {3, 50};
    const DenoiseResult a = denoise(m, t, o);
    Mesh lent = m;
    Topology handed = t;
    const DenoiseResult b = denoise_consuming(lent, std::move(handed), o);
    std::printf("%s, %d outliers\n", model_name(a.model), a.outliers);
    EXPECT_TRUE(lent.V == m.V);
    EXPECT_TRUE(lent.F == m.F);
    EXPECT_EQ(a.model, b.model);
    EXPECT_EQ(a.outliers, b.outliers);
    EXPECT_TRUE(a.V == b.V);
    EXPECT_EQ(a.labels, b.labels);
    EXPECT_EQ(a.noise.sigma, b.noise.sigma);
  }
}

// The default ridge detector (issue 15 item 2): on the noisy cube at sigma 0.2 the mean F1
// over the edge benchmark's five noise seeds is >= 0.95 against the clean mesh's edges
// sharper than 30 deg (bench/edge_experiments: the edge process with its defaults about 0.4,
// the plain 60 deg threshold about 0.54; single seeds range 0.946-0.992), and a noisy sphere,
// whose surface the default finds smooth, has no ridge.
TEST(DefaultRidges, CubeF1AndNoneOnTheSphere) {
  const Shape cube = make_cube(10);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  const EdgeLabels truth = threshold_truth(cube.mesh, 30 * kDeg);
  double mean_f1 = 0;
  for (std::uint64_t seed = 101; seed <= 105; ++seed) {
    Mesh noisy = cube.mesh;
    noisy.V = add_gaussian_noise(cube.mesh, 0.2, seed);
    const DefaultRidges r = detect_default_ridges(noisy, t);
    const RidgeScore s = score_ridges(to_edge_labels(t, r.labels), truth);
    std::printf("seed %d: %s\n", static_cast<int>(seed), format_score(s).c_str());
    EXPECT_GE(s.f1, 0.9) << "seed " << seed;
    EXPECT_GT(r.phi0, 0);
    mean_f1 += s.f1 / 5;
  }
  EXPECT_GE(mean_f1, 0.95);
  const Shape sphere = make_sphere(4);
  Mesh noisy = sphere.mesh;
  noisy.V = add_gaussian_noise(sphere.mesh, 0.2, 5);
  const DefaultRidges r = detect_default_ridges(noisy, build_topology(noisy.F, noisy.num_vertices()));
  EXPECT_EQ(std::count(r.labels.begin(), r.labels.end(), 0.0), 0);
}
