// The edge process of thesis ch. 8 as a ridge detector on fixed meshes (ch. 9, issue 4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "model/edge_potentials.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/ridge_metrics.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/shapes.h"
#include "sample/edge_coloring.h"
#include "sample/edge_sweep.h"
#include "sample/metropolis.h"
#include "sample/random.h"
#include "solve/edge_model.h"

using namespace mrfmesh;

namespace {

// Canonical names: every formulation once (the last four names are aliases).
std::vector<std::string> canonical_methods() {
  const auto& all = edge_method_names();
  return {all.begin(), all.end() - 4};
}

bool stochastic(const std::string& method) { return parse_edge_method(method).solver == EdgeSolver::Stochastic; }

EdgeOptions with(const std::string& method, double phi0_deg, double T) {
  EdgeOptions o;
  o.formulation = parse_edge_method(method);
  o.phi0 = phi0_deg * kDeg;
  o.temperature = T;
  return o;
}

std::set<std::array<int, 2>> detected_set(const EdgeLabels& l) {
  std::set<std::array<int, 2>> s;
  for (size_t i = 0; i < l.edges.size(); ++i)
    if (l.labels[i] < 0.5) s.insert(l.edges[i]);
  return s;
}

struct Zigzag {
  Shape shape = make_zigzag();
  // Detected edges on the straight ridge (line 0), the zigzag ridge (line 1) and elsewhere.
  std::array<int, 3> count(const EdgeLabels& l) const {
    std::array<int, 3> c{0, 0, 0};
    for (const auto& e : detected_set(l)) {
      const auto it = std::find(shape.ridge_edges.begin(), shape.ridge_edges.end(), e);
      ++c[it == shape.ridge_edges.end() ? 2 : shape.ridge_line[it - shape.ridge_edges.begin()]];
    }
    return c;
  }
};

Mesh noisy_cube(double sigma, std::uint64_t seed) {
  Mesh m = make_cube(10).mesh;
  m.V = add_gaussian_noise(m, sigma, seed);
  return m;
}

}  // namespace

TEST(EdgeMethods, NamesParseAndRoundTrip) {
  EXPECT_EQ(canonical_methods().size(), 15u);  // 3 deterministic + 2 x 2 x 3 stochastic
  for (const auto& name : canonical_methods()) EXPECT_EQ(edge_method_name(parse_edge_method(name)), name);
  EXPECT_EQ(edge_method_name(parse_edge_method("linear")), "linear-linear");
  EXPECT_EQ(edge_method_name(parse_edge_method("linear-binary")), "linear-linear-binary");
  EXPECT_EQ(edge_method_name(parse_edge_method("quadratic")), "quadratic-none");
  EXPECT_EQ(parse_edge_method("quadratic-difference-binary").labels, LabelKind::Binary);
  EXPECT_THROW(parse_edge_method("linear-cubic"), UsageError);
  EXPECT_EQ(EdgeOptions{}.formulation, parse_edge_method("linear"));
}

TEST(EdgeMethods, OptionsAreValidated) {
  const Topology t = build_topology(make_cube(2).mesh.F, make_cube(2).mesh.num_vertices());
  auto bad = [&](auto change) {
    EdgeOptions o;
    change(o);
    EXPECT_THROW(EdgeProcess(t, o), UsageError);
  };
  bad([](EdgeOptions& o) { o.phi0 = 0; });
  bad([](EdgeOptions& o) { o.phi0 = NAN; });
  bad([](EdgeOptions& o) { o.theta0 = 4.0; });
  bad([](EdgeOptions& o) { o.beta = -1; });
  bad([](EdgeOptions& o) { o.s = 0; });
  bad([](EdgeOptions& o) { o.gamma = INFINITY; });
  bad([](EdgeOptions& o) { o.temperature = -0.1; });
  bad([](EdgeOptions& o) { o.k = 0; });
  bad([](EdgeOptions& o) { o.k = 1.5; });
  bad([](EdgeOptions& o) { o.iterations = -1; });
  bad([](EdgeOptions& o) { o.step = 0; });
  EXPECT_DOUBLE_EQ(EdgeOptions{}.support_threshold(), 90 * kDeg);
  EXPECT_DOUBLE_EQ(with("linear-difference", 60, 0).support_threshold(), 40 * kDeg);
}

TEST(EdgePotentials, CutoffFunctions) {
  const double phi0 = 60 * kDeg, s = 4;
  EXPECT_DOUBLE_EQ(model::cutoff_h(phi0, phi0, s), 0.5);
  EXPECT_DOUBLE_EQ(model::cutoff_h(0, phi0, s), 1.0);
  const double d = 1e-6;  // erratum 3: h'(phi_0) = -s / (4 phi_0)
  EXPECT_NEAR((model::cutoff_h(phi0 + d, phi0, s) - model::cutoff_h(phi0 - d, phi0, s)) / (2 * d), -s / (4 * phi0), 1e-6);
  EXPECT_DOUBLE_EQ(model::support_g(0, 2), 0.5);
  EXPECT_NEAR((model::support_g(d, 2) - model::support_g(-d, 2)) / (2 * d), 2 / std::numbers::pi, 1e-6);
  EXPECT_GT(model::support_g(100, 2), 0.99);
  EXPECT_LT(model::support_g(-100, 2), 0.01);
  EXPECT_NEAR(sample::gibbs_p0(0, 0.1), 0.5, 1e-15);
  EXPECT_EQ(sample::gibbs_p0(1e6, 1e-3), 0.0);
  for (double x : {-3.7, -1.0, -0.2, 0.0, 0.3, 1.0, 1.4, 2.5, 7.9}) {
    const double r = model::reflect_unit(x);
    EXPECT_GE(r, 0.0);
    EXPECT_LE(r, 1.0);
  }
  EXPECT_DOUBLE_EQ(model::reflect_unit(1.25), 0.75);
  EXPECT_DOUBLE_EQ(model::reflect_unit(-0.25), 0.25);
  // The one-reflection shortcut gives the bits of the plain period-2 formula.
  for (double x = -5.0; x <= 6.0; x += 0.01237) {
    const double m = std::fmod(std::fabs(x), 2.0);
    EXPECT_EQ(model::reflect_unit(x), x >= 0 && x <= 1 ? x : m > 1.0 ? 2.0 - m : m) << x;
  }
}

TEST(EdgeGeometry, SupportAnglesOnTheCube) {
  const Shape cube = make_cube(4);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  sample::EdgeField field(t, solve::edge_model(EdgeOptions{}), 1);
  field.set_geometry(cube.mesh.V);
  const Csr& nb = field.neighbors();
  const auto& theta = field.theta();
  for (int e = 0; e < t.num_edges; ++e)
    for (int k = nb.offsets[e]; k < nb.offsets[e + 1]; ++k) {
      const int n = nb.indices[k];
      const auto row = nb.row(n);
      const int back = nb.offsets[n] + static_cast<int>(std::find(row.begin(), row.end(), e) - row.begin());
      EXPECT_EQ(theta[k], theta[back]) << "theta is symmetric bit for bit";
      EXPECT_GE(theta[k], 0.0);
      EXPECT_LE(theta[k], std::numbers::pi);
    }
  // Along a cube edge: consecutive ridge edges continue straight on (theta 0); at a cube
  // corner the three ridges are mutually orthogonal (theta 90).
  std::set<std::array<int, 2>> ridge(cube.ridge_edges.begin(), cube.ridge_edges.end());
  int straight = 0, orthogonal = 0;
  for (int e = 0; e < t.num_edges; ++e) {
    const auto [a, b] = t.edge_vertices[e];
    if (!ridge.count({std::min(a, b), std::max(a, b)})) continue;
    for (int k = nb.offsets[e]; k < nb.offsets[e + 1]; ++k) {
      const auto [c, d] = t.edge_vertices[nb.indices[k]];
      if (!ridge.count({std::min(c, d), std::max(c, d)})) continue;
      if (std::abs(theta[k]) < 1e-12) ++straight;
      if (std::abs(theta[k] - 90 * kDeg) < 1e-12) ++orthogonal;
    }
  }
  EXPECT_EQ(straight, 12 * 3 * 2);   // 3 inner vertices per cube edge, each pair seen from both sides
  EXPECT_EQ(orthogonal, 8 * 3 * 2);  // 8 corners, 3 pairs each
}

TEST(EdgeColoring, NeighboursHaveDifferentColours) {
  for (const Mesh& m : {make_cube(6).mesh, make_edgy().mesh, make_zigzag().mesh}) {
  const Topology t = build_topology(m.F, m.num_vertices());
  const Csr neighbors = build_edge_neighbors(t);
  const Csr colors = sample::color_edges(neighbors);
  std::vector<int> color(t.num_edges, -1);
  for (int c = 0; c < colors.rows(); ++c)
    for (int e : colors.row(c)) {
      EXPECT_EQ(color[e], -1) << "every edge has one colour";
      color[e] = c;
    }
  for (int e = 0; e < t.num_edges; ++e) {
    ASSERT_GE(color[e], 0);
    for (int n : neighbors.row(e)) EXPECT_NE(color[e], color[n]);
  }
  EXPECT_LE(colors.rows(), 16);
  }
}

// Issue 4, "done means" 1: on the clean cube every formulation finds exactly the 120 ridge
// edges at phi_0 = 60 (other parameters at their defaults). At T = 0 all do; at the default
// T_E = 0.05 also every binary or linear-sharpness one. Continuous labels under the quadratic
// sharpness fluctuate by about sqrt(T/2) = 0.16 around h(phi), so a few cross 0.5: that is
// sampling, not a wrong minimum.
TEST(CleanCube, EveryMethodDetectsExactlyTheRidges) {
  const Shape cube = make_cube(10);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  const auto truth = detected_set(ridge_truth(cube));
  ASSERT_EQ(truth.size(), 120u);
  for (const auto& m : canonical_methods()) {
    EXPECT_EQ(detected_set(detect_ridges(cube.mesh, t, with(m, 60, 0)).labels), truth) << m << " at T = 0";
    const EdgeFormulation f = parse_edge_method(m);
    if (f.labels == LabelKind::Binary || f.sharpness == Sharpness::Linear)
      EXPECT_EQ(detected_set(detect_ridges(cube.mesh, t, with(m, 60, 0.05)).labels), truth) << m << " at T = 0.05";
  }
  // And the generator's truth equals the threshold truth of the clean mesh.
  EXPECT_EQ(detected_set(threshold_truth(cube.mesh, 60 * kDeg)), truth);
}

// Issue 4, "done means" 2 (thesis Fig. 9.3): the straight ridge (55 deg) is less sharp than the
// zigzag (65 deg). A threshold at 60 finds only the zigzag; the linear support (phi_0 50,
// theta_0 60, beta 1) finds the whole straight ridge and at most every other zigzag edge,
// because consecutive zigzag edges bend by 90 > theta_0 and un-support each other.
TEST(Zigzag, SupportPicksTheStraightRidgeThresholdPicksTheZigzag) {
  const Zigzag z;
  const auto thr = z.count(detect_ridges(z.shape.mesh, with("threshold", 60, 0)).labels);
  EXPECT_EQ(thr[0], 0);
  EXPECT_EQ(thr[1], 12);
  EXPECT_EQ(thr[2], 0);
  for (const char* m : {"linear", "linear-binary"})
    for (double T : {0.0, 0.05}) {
      EdgeOptions o = with(m, 50, T);
      o.theta0 = 60 * kDeg;
      o.beta = 1;
      const auto c = z.count(detect_ridges(z.shape.mesh, o).labels);
      EXPECT_EQ(c[0], 12) << m << " T " << T;
      // At T = 0 no two consecutive zigzag edges stay detected; sampling at T > 0 may hold a
      // pair for a while.
      EXPECT_LE(c[1], T == 0 ? 6 : 8) << m << " T " << T;
    }
}

// Thesis 9.2: the deterministic labeling with support alternates between configurations.
TEST(Zigzag, DeterministicSupportFlickersAndSaysSo) {
  const Zigzag z;
  EdgeOptions o = with("support", 50, 0);
  o.theta0 = 60 * kDeg;
  o.beta = 1;
  o.iterations = 20;
  const RidgeResult r = detect_ridges(z.shape.mesh, o);
  EXPECT_TRUE(r.flickering);
  EXPECT_FALSE(r.converged);
  const RidgeResult clean = detect_ridges(make_cube(10).mesh, with("support", 60, 0));
  EXPECT_FALSE(clean.flickering);
}

// Issue 4, "done means" 3: the local energy change of one label is the difference of full
// energies, for every stochastic formulation, on a noisy cube with random labels.
TEST(EdgeEnergy, LocalChangeEqualsFullEnergyDifference) {
  const Mesh m = noisy_cube(0.2, 3);
  const Topology t = build_topology(m.F, m.num_vertices());
  const RandomStream rng(11, Purpose::Noise);
  for (const auto& name : canonical_methods()) {
    if (!stochastic(name)) continue;
    EdgeOptions o = with(name, 70, 0);
    o.beta = 0.7;
    sample::EdgeField field(t, solve::edge_model(o), 1);
    field.set_geometry(m.V);
    const bool binary = o.formulation.labels == LabelKind::Binary;
    for (int e = 0; e < t.num_edges; ++e) {
      const double u = rng.uniforms(0, e)[0];
      field.eps[e] = binary ? (u < 0.3 ? 0.0 : 1.0) : u;
    }
    for (int e = 0; e < t.num_edges; e += 37) {
      const double from = field.eps[e];
      const double to = binary ? 1.0 - from : rng.uniforms(1, e)[0];
      const EdgeEnergy before = field.full_energy();
      const EdgeEnergy local = field.local_delta(e, from, to);
      field.eps[e] = to;
      const EdgeEnergy after = field.full_energy();
      const double full = after.total() - before.total();
      EXPECT_NEAR(local.total(), full, 1e-9 * std::max(1.0, std::abs(full))) << name << " edge " << e;
      EXPECT_NEAR(local.sharpness, after.sharpness - before.sharpness, 1e-9 * std::max(1.0, std::abs(full)));
      EXPECT_NEAR(local.support, after.support - before.support, 1e-9 * std::max(1.0, std::abs(full)));
    }
  }
}

// The trace's energies are kept incrementally; they must equal a full evaluation.
TEST(EdgeEnergy, TracedEnergyEqualsFullEvaluation) {
  const Mesh m = noisy_cube(0.2, 4);
  const Topology t = build_topology(m.F, m.num_vertices());
  for (const char* name : {"linear", "linear-binary", "quadratic-difference", "support"}) {
    EdgeOptions o = with(name, 80, 0.05);
    EdgeProcess p(t, o);
    EdgeSweepStats s = p.init(m.V);
    for (int i = 1; i <= 5; ++i) s = p.sweep(static_cast<std::uint64_t>(i), 0.05);
    const EdgeEnergy full = p.energy();
    EXPECT_NEAR(s.energy.sharpness, full.sharpness, 1e-9 * std::max(1.0, std::abs(full.sharpness))) << name;
    EXPECT_NEAR(s.energy.support, full.support, 1e-9 * std::max(1.0, std::abs(full.support))) << name;
    int detected = 0;
    for (double x : p.labels()) detected += x < 0.5;
    EXPECT_EQ(s.detected, detected) << name;
  }
}

// Issue 4, "done means" 4: continuous labels stay in [0, 1] (binary ones in {0, 1}), even
// with large steps at high temperature; at T = 0 the energy never increases.
TEST(EdgeSampler, LabelsStayInRangeAndZeroTemperatureNeverIncreasesEnergy) {
  const Mesh m = noisy_cube(0.2, 5);
  const Topology t = build_topology(m.F, m.num_vertices());
  for (const auto& name : canonical_methods()) {
    if (!stochastic(name)) continue;
    EdgeOptions o = with(name, 80, 1.0);
    o.step = 1.7;
    EdgeProcess hot(t, o);
    hot.init(m.V);
    for (int i = 1; i <= 5; ++i) hot.sweep(static_cast<std::uint64_t>(i), 1.0);
    for (double x : hot.labels()) {
      ASSERT_GE(x, 0.0) << name;
      ASSERT_LE(x, 1.0) << name;
      if (o.formulation.labels == LabelKind::Binary) ASSERT_TRUE(x == 0.0 || x == 1.0) << name;
    }
    // T = 0, starting from the hot (disordered) state.
    EdgeProcess cold(t, with(name, 80, 0));
    cold.set_geometry(m.V);
    cold.set_labels(hot.labels());
    double previous = cold.energy().total();
    for (int i = 1; i <= 8; ++i) {
      const EdgeSweepStats s = cold.sweep(static_cast<std::uint64_t>(i), 0.0);
      const double now = cold.energy().total();
      EXPECT_LE(now, previous + 1e-12 * std::abs(previous)) << name << " sweep " << i;
      EXPECT_NEAR(s.energy.total(), now, 1e-9 * std::max(1.0, std::abs(now)));
      previous = now;
    }
  }
}

TEST(EdgeSampler, ReproducibleFromTheSeed) {
  const Mesh m = noisy_cube(0.2, 6);
  const Topology t = build_topology(m.F, m.num_vertices());
  for (const char* name : {"linear", "linear-binary"}) {
    EdgeOptions o = with(name, 80, 0.2);
    const RidgeResult a = detect_ridges(m, t, o), b = detect_ridges(m, t, o);
    EXPECT_EQ(a.labels.labels, b.labels.labels) << name;
    o.seed = 2;
    EXPECT_NE(detect_ridges(m, t, o).labels.labels, a.labels.labels) << name;
  }
}

// The coupled model sweeps with positions that change between sweeps.
TEST(EdgeProcessApi, SweepWithPositionsRecomputesGeometry) {
  const Shape cube = make_cube(10);
  const Topology t = build_topology(cube.mesh.F, cube.mesh.num_vertices());
  EdgeProcess p(t, with("linear-binary", 60, 0));
  EXPECT_EQ(p.init(cube.mesh.V).detected, 120);
  const Positions noisy = add_gaussian_noise(cube.mesh, 0.3, 1);
  const EdgeSweepStats s = p.sweep(noisy, 1, 0.0);
  EXPECT_NE(p.dihedral_angles(), dihedral_angles(t, cube.mesh.V));
  EXPECT_EQ(p.dihedral_angles(), dihedral_angles(t, noisy));
  EXPECT_NEAR(s.energy.total(), p.energy().total(), 1e-9 * std::abs(p.energy().total()));
  EXPECT_THROW(p.set_labels(std::vector<double>(t.num_edges, 0.5)), UsageError);  // binary labels
  EXPECT_THROW(p.set_labels({1.0}), UsageError);
  EXPECT_THROW(p.set_geometry(Positions::Zero(3, 3)), InputError);
}

TEST(RidgeMetrics, PrecisionRecallF1) {
  EdgeLabels truth{{{0, 1}, {1, 2}, {2, 3}, {3, 4}}, {0, 0, 1, 1}};
  EdgeLabels labels{{{2, 3}, {0, 1}, {1, 2}, {3, 4}}, {0.2, 0.1, 0.9, 1}};  // order does not matter
  RidgeScore s = score_ridges(labels, truth);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_EQ(s.false_positives, 1);
  EXPECT_EQ(s.false_negatives, 1);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.f1, 0.5);
  // Nothing detected: precision 1 by convention, recall 0, F1 0.
  s = score_ridges({labels.edges, {1, 1, 1, 1}}, truth);
  EXPECT_DOUBLE_EQ(s.precision, 1);
  EXPECT_DOUBLE_EQ(s.recall, 0);
  EXPECT_DOUBLE_EQ(s.f1, 0);
  // A truth listing only its ridges is enough; a ridge that is not an edge is an error.
  EXPECT_DOUBLE_EQ(score_ridges(labels, {{{0, 1}, {2, 3}}, {0, 0}}).f1, 1.0);
  EXPECT_THROW(score_ridges(labels, {{{0, 7}}, {0}}), InputError);
}
