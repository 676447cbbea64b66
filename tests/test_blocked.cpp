// The default denoiser in blocks with halos (mrfmesh/blocked.h, issue 16): the same bits as
// in core, with the blocks in memory or on disk, on a noisy fandisk, on a mesh with
// boundaries and several components, with pins, with blocks that own nothing, for both of
// its models (the normal field and the low-pass); and a halo narrower than the rounds or a
// batch reach does change the result (so the comparison can fail).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "block/blocked_low_pass.h"
#include "block/blocks.h"
#include "mesh/reorder.h"
#include "mrfmesh/blocked.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/topology.h"

using namespace mrfmesh;

namespace {

bool same_bits(const Positions& a, const Positions& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

void expect_same(const DenoiseResult& in_core, const DenoiseResult& blocked) {
  EXPECT_EQ(in_core.model, blocked.model);
  EXPECT_EQ(in_core.noise.sigma, blocked.noise.sigma);
  EXPECT_EQ(in_core.outliers, blocked.outliers);
  EXPECT_TRUE(same_bits(in_core.V, blocked.V)) << "positions differ";
  EXPECT_EQ(in_core.labels, blocked.labels);
  EXPECT_EQ(in_core.low_pass.iterations, blocked.low_pass.iterations);
  EXPECT_EQ(in_core.low_pass.first_step, blocked.low_pass.first_step);
  EXPECT_EQ(in_core.low_pass.risk, blocked.low_pass.risk);
  EXPECT_EQ(in_core.low_pass.weights, blocked.low_pass.weights);
  EXPECT_EQ(in_core.low_pass.pass_band, blocked.low_pass.pass_band);
  EXPECT_EQ(in_core.low_pass.normal_move, blocked.low_pass.normal_move);
  ASSERT_EQ(in_core.normal_field.trace.size(), blocked.normal_field.trace.size());
  for (size_t i = 0; i < in_core.normal_field.trace.size(); ++i) {
    const NormalMrfRound &a = in_core.normal_field.trace[i], &b = blocked.normal_field.trace[i];
    EXPECT_EQ(a.phi0, b.phi0) << "round " << a.round;
    EXPECT_EQ(a.normal_energy, b.normal_energy) << "round " << a.round;
    EXPECT_EQ(a.ridge_edges, b.ridge_edges) << "round " << a.round;
    EXPECT_EQ(a.normal_move, b.normal_move) << "round " << a.round;
    EXPECT_EQ(a.mean_displacement, b.mean_displacement) << "round " << a.round;
    EXPECT_EQ(a.ridge_vertices, b.ridge_vertices) << "round " << a.round;
    EXPECT_EQ(a.curve_vertices, b.curve_vertices) << "round " << a.round;
  }
  EXPECT_EQ(in_core.normal_field.ridge_creases.vertices, blocked.normal_field.ridge_creases.vertices);
  EXPECT_EQ(in_core.normal_field.ridge_creases.mean_gain, blocked.normal_field.ridge_creases.mean_gain);
  EXPECT_EQ(in_core.normal_field.ridge_creases.gain_error, blocked.normal_field.ridge_creases.gain_error);
  EXPECT_EQ(in_core.normal_field_verdict, blocked.normal_field_verdict);
}

DenoiseResult in_core(const Mesh& m, const DenoiseOptions& o = {}) { return denoise(m, build_topology(m.F, m.num_vertices()), o); }

Mesh noisy(Mesh m, double sigma, std::uint64_t seed) {
  m.V = add_gaussian_noise(m, sigma, seed);
  return m;
}

// Two shapes side by side in one mesh: a closed sphere and an open ridge (with a boundary).
Mesh two_components(double sigma) {
  const Mesh a = make_sphere(4).mesh;
  Mesh b = make_ridge(60.0, 8, 16).mesh;
  Mesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, (b.V.rowwise() + Vec3(30, 0, 0).transpose());
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return noisy(m, sigma, 5);
}

std::string scratch_dir() {
  const auto dir = std::filesystem::temp_directory_path() / ("mrfmesh-test-blocks-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace

TEST(Blocked, NoisyFandiskInMemoryAndOnDiskIsBitIdentical) {
  const std::string path = std::string(MRFMESH_CGAL_MESHES_DIR) + "/fandisk.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing (libcgal-demo)";
  const Mesh m = noisy(read_mesh(path), 0.2, 3);
  const DenoiseResult want = in_core(m);
  ASSERT_EQ(want.model, DenoiseModel::NormalField);
  BlockedReport report;
  expect_same(want, denoise_in_blocks(m, {}, {.blocks = 6}, &report));
  EXPECT_EQ(report.blocks, 6);
  const std::string dir = scratch_dir();
  expect_same(want, denoise_in_blocks(m, {}, {.blocks = 6, .scratch = dir}, &report));
  EXPECT_GT(report.bytes_written, 0u);
  EXPECT_GT(report.bytes_read, 0u);
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "the blocks' files must be removed";
  std::filesystem::remove_all(dir);
}

// With fewer, shorter rounds the halo is narrow enough that the blocks really cut the mesh:
// each holds a part of the cube, and the cut runs through the faces, edges and ridges.
// (Three rounds of one vertex iteration left the field labelling noise, a web of ridges
// that the default now rejects, step 3a: five rounds of three make its ridges curves.)
TEST(Blocked, CutsThroughTheMeshAndTheHaloMatters) {
  const Mesh m = noisy(make_cube(60).mesh, 0.2, 1);
  DenoiseOptions o;
  o.normal_field.rounds = 5;
  o.normal_field.label_updates = 2;
  o.normal_field.normal_iterations = 1;
  o.normal_field.vertex_iterations = 3;
  const DenoiseResult want = in_core(m, o);
  ASSERT_EQ(want.model, DenoiseModel::NormalField) << want.normal_field.trace.back().curve_vertices << " of "
                                                   << want.normal_field.trace.back().ridge_vertices << " ridge vertices on curves";
  BlockedReport report;
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 8}, &report));
  EXPECT_LT(report.largest_part, m.num_vertices() / 2) << "the blocks should not each hold most of the mesh";
  EXPECT_GT(report.largest_part, m.num_vertices() / 8) << "a block holds its eighth and a halo";
  // A halo of 3 rings is far less than the rounds reach: the blocks' own vertices see
  // different neighbours than in core, and the result changes.
  const DenoiseResult narrow = denoise_in_blocks(m, o, {.blocks = 8, .halo = 3});
  EXPECT_FALSE(same_bits(want.V, narrow.V));
}

TEST(Blocked, BoundariesComponentsAndPinsAreBitIdentical) {
  const Mesh m = two_components(0.2);
  DenoiseOptions o;
  o.pinned = {0, 5, static_cast<int>(m.V.rows()) - 1};
  const DenoiseResult want = in_core(m, o);
  const std::string dir = scratch_dir();
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 5, .scratch = dir}));
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 3}));
  std::filesystem::remove_all(dir);
}

TEST(Blocked, BlocksThatOwnNothingChangeNothing) {
  const Mesh m = noisy(make_cube(10).mesh, 0.2, 2);  // 602 vertices
  DenoiseOptions o;
  o.threads = 1;  // 650 tiny blocks, each holding most of the mesh: short rounds, no thread team
  o.normal_field.rounds = 2;
  o.normal_field.label_updates = 2;
  const DenoiseResult want = in_core(m, o);
  BlockedReport report;
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 650}, &report));
  EXPECT_EQ(report.blocks, 650);
}

// The low-pass in blocks: the normal field's rounds are short (so its halo is 12 rings and
// a batch runs 5 lambda|mu pairs) and its result always rejected (a discrepancy bound no
// result meets), so the blocks cut the sphere and the smooth model runs in many batches.
DenoiseOptions forced_low_pass() {
  DenoiseOptions o;
  o.max_discrepancy = 1e-6;
  o.normal_field.rounds = 1;
  o.normal_field.label_updates = 1;
  o.normal_field.normal_iterations = 1;
  o.normal_field.vertex_iterations = 1;
  return o;
}

namespace {

// A mesh, the forced low-pass's options and its in-core result (which must be the low-pass).
struct ForcedLowPass {
  Mesh m;
  DenoiseOptions o;
  DenoiseResult want;
};
ForcedLowPass forced_low_pass_of(Mesh m) {
  ForcedLowPass f{std::move(m), forced_low_pass(), {}};
  f.want = in_core(f.m, f.o);
  EXPECT_EQ(f.want.model, DenoiseModel::LowPass);
  return f;
}

}  // namespace

TEST(Blocked, LowPassCutsThroughTheMeshAndIsBitIdentical) {
  const Mesh m = noisy(make_sphere(5).mesh, 0.2, 4);  // 10242 vertices
  DenoiseOptions o = forced_low_pass();
  o.pinned = {3, 700, 10000};
  const DenoiseResult want = in_core(m, o);
  ASSERT_EQ(want.model, DenoiseModel::LowPass);
  ASSERT_GT(want.low_pass.iterations, 5) << "a single batch would not test the halo refreshes";
  BlockedReport report;
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 8}, &report));
  EXPECT_EQ(report.halo, 12);
  EXPECT_LT(report.largest_part, m.num_vertices() / 2) << "the blocks should not each hold most of the mesh";
  // Six chains of at least patience + 1 iterations, the pilot and the kept one again.
  EXPECT_GE(report.low_pass_batches, 6 * 2 + 2);
  const std::string dir = scratch_dir();
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 8, .scratch = dir}, &report));
  EXPECT_GT(report.bytes_read, 0u);
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "the blocks' files must be removed";
  std::filesystem::remove_all(dir);
}

TEST(Blocked, LowPassOnBoundariesComponentsAndPinsIsBitIdentical) {
  const Mesh m = two_components(0.2);
  DenoiseOptions o = forced_low_pass();
  o.pinned = {0, 5, static_cast<int>(m.V.rows()) - 1};
  const DenoiseResult want = in_core(m, o);
  ASSERT_EQ(want.model, DenoiseModel::LowPass);
  for (int v : o.pinned) EXPECT_EQ(want.V.row(v), m.V.row(v));
  const std::string dir = scratch_dir();
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 5, .scratch = dir}));
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 3}));
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 700}));  // more blocks than vertices
  std::filesystem::remove_all(dir);
}

// The tie rule (solve/low_pass_chain.h, choose_chain) in blocks: on noisy elephant the
// inverse-distance bank reaches the lowest risk, the uniform chain is kept within its
// standard error, and the error (the lowest chain rerun with its square sums) adds up over
// the blocks to the in-core bits.
TEST(Blocked, LowPassTieRuleIsBitIdentical) {
  const std::string path = std::string(MRFMESH_CGAL_MESHES_DIR) + "/elephant.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing (libcgal-demo)";
  // Seed 2: with the one-standard-error rule the inverse-distance chain's kept risk is the
  // lowest there (seed 1's no longer is).
  const auto [m, o, want] = forced_low_pass_of(noisy(read_mesh(path), 0.3, 2));
  ASSERT_EQ(want.low_pass.weights, UmbrellaWeights::Uniform);
  LowPassOptions inverse;
  inverse.sigma = want.low_pass.sigma;
  inverse.weightings = {UmbrellaWeights::InverseDistance};
  const LowPassResult alone = low_pass(m, build_topology(m.F, m.num_vertices()), inverse);
  ASSERT_LT(alone.risk, want.low_pass.risk) << "the uniform chain was the lowest: the tie rule was not exercised";
  BlockedReport report;
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 6}, &report));
  // 12-ring halos on 2775 vertices: each block holds most of the mesh, but none all of it.
  EXPECT_LT(report.largest_part, m.num_vertices()) << "a block held the whole mesh: nothing was cut";
}

// The in-core result `want` again in 6 blocks in memory, none holding the whole mesh, and in
// 4 blocks on disk.
void expect_same_in_cut_blocks(const Mesh& m, const DenoiseOptions& o, const DenoiseResult& want) {
  BlockedReport report;
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 6}, &report));
  EXPECT_LT(report.largest_part, m.num_vertices()) << "a block held the whole mesh: nothing was cut";
  const std::string dir = scratch_dir();
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 4, .scratch = dir}, &report));
  EXPECT_GT(report.bytes_read, 0u);
  std::filesystem::remove_all(dir);
}

// The cotangent chains in blocks: on noisy turbine (long thin triangles and fans) the
// bank keeps a cotangent chain, whose weights are measured on the pilot's rows (the best
// iterate of the other chains, kept per block with its halo rows): the in-core bits.
TEST(Blocked, LowPassCotangentOnThePilotIsBitIdentical) {
  const std::string path = std::string(MRFMESH_CGAL_MESHES_DIR) + "/turbine.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing (libcgal-demo)";
  const auto [m, o, want] = forced_low_pass_of(noisy(read_mesh(path), 0.2, 1));
  ASSERT_EQ(want.low_pass.weights, UmbrellaWeights::Cotangent);
  expect_same_in_cut_blocks(m, o, want);
}

// The relaxed first step in blocks: on the clean turbine (noise 0.00015 l) the kept chain
// takes a fraction of its first pair (the pilot too), applied to each block's rows before
// its sums: the in-core bits.
TEST(Blocked, LowPassRelaxedFirstStepIsBitIdentical) {
  const std::string path = std::string(MRFMESH_CGAL_MESHES_DIR) + "/turbine.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing (libcgal-demo)";
  const auto [m, o, want] = forced_low_pass_of(read_mesh(path));
  ASSERT_EQ(want.low_pass.iterations, 1);
  ASSERT_LT(want.low_pass.first_step, 1.0) << "the whole pair was kept: the relaxed step was not exercised";
  expect_same_in_cut_blocks(m, o, want);
}

// Step 0 in blocks (src/mesh/outliers.h): on a sphere with a vertex in 20 thrown 1 l, cut
// into 8 blocks with 3-ring halos, each pass tests the blocks' own candidates on positions
// with the earlier passes' replacements; the outliers, the mean edge length of the replaced
// mesh (from the exact sum, without a copy) and both models' bits are the in-core ones, with
// pins among the outliers.
TEST(Blocked, OutliersAreReplacedAsInCore) {
  Mesh m = noisy(make_sphere(5).mesh, 0.05, 4);
  const Topology t = build_topology(m.F, m.num_vertices());
  const double l = mean_edge_length(t, m.V);
  const Positions n = vertex_normals(m.V, m.F);
  for (int v = 0; v < m.num_vertices(); v += 20) m.V.row(v) += ((v / 20) % 2 ? 1.0 : -1.0) * l * n.row(v);
  DenoiseOptions o;
  o.pinned = {0, 40, 41};
  const DenoiseResult want = in_core(m, o);
  ASSERT_GT(want.outliers, 100);
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 8}));
  const std::string dir = scratch_dir();
  expect_same(want, denoise_in_blocks(m, o, {.blocks = 3, .scratch = dir}));
  std::filesystem::remove_all(dir);
}

// A batch of (halo - 1) / 2 pairs is exact only with the whole halo: blocks cut with fewer
// rings than the batch assumes give other bits.
TEST(Blocked, LowPassBatchNeedsItsHalo) {
  const Mesh m = noisy(make_sphere(5).mesh, 0.2, 4);
  const Topology t = build_topology(m.F, m.num_vertices());
  LowPassOptions o;
  o.sigma = 0.2;
  o.threads = 2;
  const LowPassResult want = low_pass(m, t, o);
  ASSERT_GT(want.iterations, 5);
  // The in-core bank runs in breadth-first order (mesh/reorder.h): the blocks are cut from
  // the mesh in that order.
  const reorder::Reordered ordered(m, t, {});
  const Mesh& P = ordered.mesh();
  const Csr vf = block::checked_vertex_faces(P.F, P.num_vertices());
  const std::vector<int> owner = block::morton_blocks(P.V, 6);
  block::ExtractScratch ex;
  const double l = mean_edge_length(t, m.V);
  const auto run = [&](int cut) {
    block::LowPassBlocks in{P.num_vertices(), 6, 11, [&](int b) { return block::extract_block(P, vf, owner, b, cut, ex); },
                            {}, l, "", {}};
    block::Communicator one;
    BlockedReport report;
    LowPassResult r = block::low_pass_in_blocks(in, o, one, true, nullptr, report);
    r.V = ordered.to_caller(r.V);
    return r;
  };
  const LowPassResult whole = run(11), narrow = run(4);
  EXPECT_EQ(whole.iterations, want.iterations);
  EXPECT_EQ(whole.weights, want.weights);
  EXPECT_EQ(whole.pass_band, want.pass_band);
  EXPECT_TRUE(same_bits(want.V, whole.V)) << "11 rings: the in-core bits";
  EXPECT_FALSE(same_bits(want.V, narrow.V)) << "4 rings for a batch of 5 pairs";
}

TEST(Blocked, BadMeshesAreRefusedAsInCore) {
  // Two faces of opposite orientation across edge (1, 2), and an edge of three faces: the
  // whole mesh's message (global numbers), not a block's.
  Mesh flipped = make_cube(10).mesh;
  flipped.F.row(0) = Eigen::RowVector3i(flipped.F(0, 0), flipped.F(0, 2), flipped.F(0, 1));
  std::string in_core, blocked;
  try { build_topology(flipped.F, flipped.num_vertices()); } catch (const InputError& e) { in_core = e.what(); }
  try { denoise_in_blocks(flipped, {}, {.blocks = 4}); } catch (const InputError& e) { blocked = e.what(); }
  EXPECT_FALSE(in_core.empty());
  EXPECT_EQ(in_core, blocked);
  Mesh fan = make_cube(10).mesh;
  fan.F.conservativeResize(fan.F.rows() + 1, 3);
  fan.F.row(fan.F.rows() - 1) = fan.F.row(0);
  in_core.clear(), blocked.clear();
  try { build_topology(fan.F, fan.num_vertices()); } catch (const InputError& e) { in_core = e.what(); }
  try { denoise_in_blocks(fan, {}, {.blocks = 4}); } catch (const InputError& e) { blocked = e.what(); }
  EXPECT_NE(in_core.find("non-manifold edge"), std::string::npos) << in_core;
  EXPECT_EQ(in_core, blocked);
  Mesh bad = make_cube(10).mesh;
  bad.F(3, 1) = 100000;
  EXPECT_THROW(denoise_in_blocks(bad, {}, {.blocks = 2}), InputError);
}

TEST(Blocked, BadRequestsAreRefused) {
  const Mesh m = noisy(make_cube(10).mesh, 0.2, 2);
  EXPECT_THROW(denoise_in_blocks(m, {}, {.blocks = -1}), UsageError);
  EXPECT_THROW(denoise_in_blocks(m, {}, {.halo = -2}), UsageError);
  try {
    denoise_in_blocks(m, {}, {.blocks = 2, .scratch = "/nonexistent/dir/for/blocks"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/for/blocks"), std::string::npos) << e.what();
  }
}
