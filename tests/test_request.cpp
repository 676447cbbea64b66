// The request layer (request.h): what the command line and Python both run. It must give
// exactly what the solvers give when called directly, and refuse bad requests by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "mrfmesh/denoise.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/request.h"
#include "mrfmesh/request_options.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/smooth.h"

using namespace mrfmesh;

namespace {

Mesh noisy_cube() {
  Shape s = make_cube(6);
  s.mesh.V = add_gaussian_noise(s.mesh, 0.2, 3);
  return s.mesh;
}

}  // namespace

TEST(Request, RunsWhatTheSolversRun) {
  const Mesh mesh = noisy_cube();
  const Topology t = build_topology(mesh.F, mesh.num_vertices());

  SmoothRequest q;  // auto
  const SmoothOutcome a = run_smooth(mesh, t, q);
  const DenoiseResult d = denoise(mesh, t);
  EXPECT_TRUE(a.V == d.V);
  EXPECT_EQ(a.labels, d.labels);
  EXPECT_NE(a.summary.find("normal-field"), std::string::npos) << a.summary;

  q.method = "normal-field";
  q.phi0_deg = 50;
  q.pin = {0, 7};
  const SmoothOutcome n = run_smooth(mesh, t, q);
  NormalMrfOptions no;
  no.phi0 = 50 * kDeg;
  no.pinned = {0, 7};
  const NormalMrfResult nr = smooth_normal_mrf(mesh, t, no);
  EXPECT_TRUE(n.V == nr.V);
  EXPECT_EQ(n.normal_field_trace.size(), nr.trace.size());
  EXPECT_TRUE(n.V.row(7) == mesh.V.row(7));

  SmoothRequest m;
  m.method = "metropolis";
  m.prior = "quadratic";
  m.vertex.iterations = 3;
  const SmoothOutcome mo = run_smooth(mesh, t, m);
  SmoothOptions so;
  so.prior = {Prior::Quadratic, 60 * kDeg};
  so.iterations = 3;
  EXPECT_TRUE(mo.V == smooth(mesh, t, so).V);
  EXPECT_EQ(mo.vertex_trace.size(), 4u);  // the input and three sweeps
  EXPECT_TRUE(mo.labels.empty());
  m.edges = "linear";
  EXPECT_EQ(run_smooth(mesh, t, m).labels.size(), static_cast<size_t>(t.num_edges));
}

// The default's summary says why it rejected the normal field: moved further than the noise
// (the coarse elephant at 0.1, step 3), or the data do not show its ridges as creases (the
// smooth mushroom at 0.3, step 3b), with the numbers behind the verdict.
TEST(Request, SummarySaysWhyTheNormalFieldWasRejected) {
  const auto noisy = [](const char* name, double sigma) {
    Mesh m = read_mesh(std::string(MRFMESH_CGAL_MESHES_DIR) + "/" + name + ".off");
    m.V = add_gaussian_noise(m, sigma, 5);
    return m;
  };
  for (const char* name : {"elephant", "mushroom"})
    if (!std::filesystem::exists(std::string(MRFMESH_CGAL_MESHES_DIR) + "/" + name + ".off"))
      GTEST_SKIP() << name << " missing (libcgal-demo)";
  const Mesh elephant = noisy("elephant", 0.1);
  const SmoothOutcome moved = run_smooth(elephant, build_topology(elephant.F, elephant.num_vertices()), SmoothRequest{});
  EXPECT_NE(moved.summary.find("more than the noise, rejected"), std::string::npos) << moved.summary;
  const Mesh mushroom = noisy("mushroom", 0.3);
  const SmoothOutcome o = run_smooth(mushroom, build_topology(mushroom.F, mushroom.num_vertices()), SmoothRequest{});
  EXPECT_NE(o.summary.find("ridge vertices explains"), std::string::npos) << o.summary;
  EXPECT_NE(o.summary.find("not creases, rejected"), std::string::npos) << o.summary;
  EXPECT_NE(o.summary.find("low-pass"), std::string::npos) << o.summary;
}

TEST(Request, RefusesBadRequestsByName) {
  const Mesh mesh = noisy_cube();
  const Topology t = build_topology(mesh.F, mesh.num_vertices());
  const auto message = [&](const SmoothRequest& q) {
    try {
      run_smooth(mesh, t, q);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SmoothRequest q;
  q.method = "magic";
  EXPECT_NE(message(q).find("unknown method 'magic'"), std::string::npos);
  q.method = "metropolis";
  q.prior = "cubic";
  EXPECT_NE(message(q).find("unknown prior 'cubic'"), std::string::npos);
  q.prior = "angle";
  q.edges = "zigzag";
  EXPECT_NE(message(q).find("zigzag"), std::string::npos);
  SmoothRequest p;
  p.pin = {mesh.num_vertices()};
  EXPECT_NE(message(p).find("does not exist"), std::string::npos);
}

namespace {

const RequestSyntax& test_syntax() {
  static const RequestSyntax s{[](const SmoothOption& o) { return o.name; },
                               [](const std::string& m) { return "method " + m; }, "give edges"};
  return s;
}

// The message of the UsageError make_smooth_request throws, or "no error".
std::string refusal(const std::string& method, const std::string& preset, const std::vector<GivenOption>& given) {
  try {
    make_smooth_request(method, preset, given, test_syntax());
  } catch (const UsageError& e) {
    return e.what();
  }
  return "no error";
}

// A valid value of the option that differs from its default.
OptionValue other_value(const SmoothOption& o, const OptionValue& current) {
  switch (o.kind) {
    case OptionKind::Flag: return !std::get<bool>(current);
    case OptionKind::Integer: return static_cast<long long>(o.lo) + 2;
    case OptionKind::Seed: return std::uint64_t{987654321};
    case OptionKind::Number:
    case OptionKind::OptionalNumber: return o.hi < 1e300 ? o.lo + 0.37 * (o.hi - o.lo) : o.lo + 3.25;
    case OptionKind::Name: return o.choices.back() != std::get<std::string>(current) ? o.choices.back() : o.choices.front();
    case OptionKind::VertexList: return std::vector<int>{0, 2};
  }
  return {};
}

}  // namespace

// Every row of the table reaches the request field it names, for its own method.
TEST(Request, EveryOptionReachesTheRequest) {
  const SmoothRequest defaults;
  for (const SmoothOption& o : smooth_options()) {
    const OptionValue v = other_value(o, o.get(defaults));
    std::vector<GivenOption> given{{o.name, v}};
    std::string method = "auto";
    if (o.group == OptionGroup::NormalField) method = "normal-field";
    if (o.group == OptionGroup::Metropolis || o.group == OptionGroup::Edges) method = "metropolis";
    if (o.group == OptionGroup::Edges) given.push_back({"edges", std::string("linear")});
    const SmoothRequest q = make_smooth_request(method, "", given, test_syntax());
    EXPECT_EQ(option_value_text(o.get(q)), option_value_text(v)) << o.name;
    EXPECT_NE(option_value_text(o.get(q)), option_value_text(o.get(defaults))) << o.name;
    EXPECT_EQ(o.flag.rfind("--", 0), 0u) << o.name;
  }
}

// Which option belongs to which method, domains and exclusions: one table for both front ends.
TEST(Request, MakeRequestRefusesByName) {
  EXPECT_EQ(refusal("", "", {{"rounds", 3LL}, {"lambda_", 0.2}, {"threads", 1LL}, {"pin", std::vector<int>{1}}}), "no error");
  EXPECT_EQ(refusal("auto", "", {{"rounds", 3LL}, {"alpha", 0.3}}), "alpha applies to method metropolis, not to method auto");
  EXPECT_EQ(refusal("low-pass", "", {{"lambda_", 0.2}}),
            "lambda_ applies to method auto or normal-field, not to method low-pass");
  EXPECT_EQ(refusal("metropolis", "", {{"alpha", 0.3}, {"beta", 0.2}}), "beta needs an edge process: give edges");
  EXPECT_EQ(refusal("metropolis", "", {{"alpha", 0.3}, {"beta", 0.2}, {"edges", std::string("linear")}}), "no error");
  // Another method's option is reported before a missing edge process.
  EXPECT_EQ(refusal("metropolis", "", {{"beta", 0.2}, {"rounds", 3LL}}),
            "rounds applies to method auto or normal-field, not to method metropolis");
  EXPECT_EQ(refusal("metropolis", "", {{"k", 2.0}}), "k = 2 is out of range: must be a finite number > 0 and <= 1");
  EXPECT_NE(refusal("metropolis", "", {{"alpha", std::nan("")}}).find("out of range"), std::string::npos);
  EXPECT_EQ(refusal("metropolis", "", {{"iterations", 0LL}}), "iterations = 0 is out of range: must be an integer >= 1");
  EXPECT_EQ(refusal("metropolis", "", {{"iterations", 2.5}}), "iterations must be an integer");
  EXPECT_EQ(refusal("metropolis", "", {{"prior", std::string("cubic")}}),
            "prior must be one of curvature, angle, quadratic, sqrt, thresholded; got 'cubic'");
  EXPECT_EQ(refusal("metropolis", "", {{"t0", 1.0}, {"p0", 0.3}}), "t0 and p0 exclude each other");
  EXPECT_EQ(refusal("metropolis", "", {{"t0", OptionValue{}}, {"p0", 0.3}}), "no error");  // t0 left unset
  EXPECT_EQ(refusal("metropolis", "", {{"auto_alpha", true}, {"alpha", 0.3}}), "auto_alpha and alpha exclude each other");
  EXPECT_EQ(refusal("magic", "", {}), "unknown method 'magic' (methods: auto, normal-field, low-pass, metropolis)");
  EXPECT_EQ(refusal("", "", {{"sigmaN", 0.1}}), "unknown option 'sigmaN'");
  EXPECT_EQ(refusal("normal-field", "thesis-11.5", {}),
            "preset thesis-11.5 runs the thesis's model: use it with method metropolis");
  EXPECT_NE(refusal("", "thesis-12", {}).find("unknown preset"), std::string::npos);
}

// A preset fills what was not given; what was given wins; no early stop overrides stop_fraction.
TEST(Request, PresetsAndFlagsCompose) {
  const SmoothRequest p = make_smooth_request("", "thesis-11.8", {{"iterations", 5LL}}, test_syntax());
  EXPECT_EQ(p.method, "metropolis");
  EXPECT_EQ(p.vertex.iterations, 5);
  EXPECT_EQ(p.prior, "quadratic");
  EXPECT_TRUE(p.auto_alpha);
  EXPECT_EQ(p.edge_phi0_deg, 85);
  EXPECT_EQ(p.vertex.t0, 0.0);
  const SmoothRequest a = make_smooth_request("", "thesis-11.8", {{"alpha", 0.2}}, test_syntax());
  EXPECT_FALSE(a.auto_alpha);
  EXPECT_EQ(a.vertex.alpha, 0.2);
  const SmoothRequest e =
      make_smooth_request("metropolis", "", {{"early_stop", false}, {"stop_fraction", 0.2}}, test_syntax());
  EXPECT_EQ(e.vertex.stop_fraction, 0);
}
