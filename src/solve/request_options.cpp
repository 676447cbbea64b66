// The options of `smooth`, once (request_options.h).
#include "mrfmesh/request_options.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "mrfmesh/errors.h"
#include "mrfmesh/presets.h"

namespace mrfmesh {
namespace {

// A field of the request as an option value and back (the value is already checked).
OptionValue to_value(int v) { return static_cast<long long>(v); }
OptionValue to_value(double v) { return v; }
OptionValue to_value(bool v) { return v; }
OptionValue to_value(std::uint64_t v) { return v; }
OptionValue to_value(const std::string& v) { return v; }
OptionValue to_value(const std::vector<int>& v) { return v; }
OptionValue to_value(const std::optional<double>& v) { return v ? OptionValue(*v) : OptionValue(); }

void assign(int& f, const OptionValue& v) { f = static_cast<int>(std::get<long long>(v)); }
void assign(double& f, const OptionValue& v) { f = std::get<double>(v); }
void assign(bool& f, const OptionValue& v) { f = std::get<bool>(v); }
void assign(std::uint64_t& f, const OptionValue& v) { f = std::get<std::uint64_t>(v); }
void assign(std::string& f, const OptionValue& v) { f = std::get<std::string>(v); }
void assign(std::vector<int>& f, const OptionValue& v) { f = std::get<std::vector<int>>(v); }
void assign(std::optional<double>& f, const OptionValue& v) {
  f = std::holds_alternative<double>(v) ? std::optional<double>(std::get<double>(v)) : std::nullopt;
}

SmoothOption describe(const char* name, const char* flag, OptionKind kind, OptionGroup group, const char* help) {
  SmoothOption o;
  o.name = name;
  o.flag = flag;
  o.kind = kind;
  o.group = group;
  o.help = help;
  return o;
}

// One row: `field` maps a request to the member the option sets.
template <class Field>
SmoothOption row(const char* name, const char* flag, OptionKind kind, OptionGroup group, const char* help, Field field) {
  SmoothOption o = describe(name, flag, kind, group, help);
  if (kind == OptionKind::Integer) o.hi = INT_MAX;  // every integer option is an int field
  o.get = [field](const SmoothRequest& q) { return to_value(field(const_cast<SmoothRequest&>(q))); };
  o.set = [field](SmoothRequest& q, const OptionValue& v) { assign(field(q), v); };
  return o;
}

SmoothOption ranged(SmoothOption o, double lo, double hi, bool lo_open = false, bool hi_open = false) {
  o.lo = lo;
  o.hi = hi;
  o.lo_open = lo_open;
  o.hi_open = hi_open;
  return o;
}

SmoothOption at_least(SmoothOption o, double lo) {
  const double hi = o.hi;
  return ranged(std::move(o), lo, hi);
}

SmoothOption positive(SmoothOption o) {
  const double hi = o.hi;
  return ranged(std::move(o), 0, hi, true);
}

SmoothOption named(SmoothOption o, std::vector<std::string> choices) {
  o.choices = std::move(choices);
  return o;
}

SmoothOption excluding(SmoothOption o, const char* other) {
  o.excludes = other;
  return o;
}

std::vector<std::string> edge_choices() {
  std::vector<std::string> v{"none"};
  for (const auto& n : edge_method_names()) v.push_back(n);
  return v;
}

std::vector<SmoothOption> make_table() {
  using K = OptionKind;
  using G = OptionGroup;
  using Q = SmoothRequest;
  std::vector<SmoothOption> t;
  t.push_back(ranged(row("phi0", "--phi0", K::OptionalNumber, G::Common,
                         "feature angle in degrees: auto, normal-field: a fixed ridge threshold instead of the "
                         "automatic one; metropolis: the threshold of the thresholded prior (default 60)",
                         [](Q& q) -> auto& { return q.phi0_deg; }),
                     0, 179, true));
  // auto, normal-field (normal_mrf.h)
  t.push_back(at_least(row("rounds", "--rounds", K::Integer, G::NormalField,
                           "rounds of normal smoothing and vertex fitting", [](Q& q) -> auto& { return q.normal_field.rounds; }),
                       1));
  t.push_back(at_least(row("lambda_", "--lambda", K::Number, G::NormalField, "data weight on the face normals",
                           [](Q& q) -> auto& { return q.normal_field.lambda; }),
                       0));
  t.push_back(at_least(row("vertex_iterations", "--vertex-iterations", K::Integer, G::NormalField,
                           "vertex-update sweeps per round (the fit of the vertices to the smoothed normals)",
                           [](Q& q) -> auto& { return q.normal_field.vertex_iterations; }),
                       1));
  // metropolis (smooth.h, thesis ch. 6-7)
  t.push_back(named(row("prior", "--prior", K::Name, G::Metropolis,
                        "smoothness prior f(e): curvature (6.3), angle (6.4), quadratic, sqrt (6.4.1), thresholded (6.4.2)",
                        [](Q& q) -> auto& { return q.prior; }),
                    prior_names()));
  t.push_back(at_least(row("alpha", "--alpha", K::Number, G::Metropolis, "data weight alpha (6.5)",
                           [](Q& q) -> auto& { return q.vertex.alpha; }),
                       0));
  t.push_back(at_least(row("iterations", "--iterations", K::Integer, G::Metropolis, "number of sweeps at most",
                           [](Q& q) -> auto& { return q.vertex.iterations; }),
                       1));
  t.push_back(ranged(row("k", "--k", K::Number, G::Metropolis, "annealing constant, T_i = k T_(i-1) (6.7.2)",
                         [](Q& q) -> auto& { return q.vertex.k; }),
                     0, 1, true));
  t.push_back(excluding(at_least(row("t0", "--t0", K::OptionalNumber, G::Metropolis,
                                     "initial temperature (0 = greedy); default: estimated with p0",
                                     [](Q& q) -> auto& { return q.vertex.t0; }),
                                 0),
                        "p0"));
  t.push_back(ranged(row("p0", "--p0", K::Number, G::Metropolis,
                         "estimate T0 so that the worst move of a dummy sweep is accepted with this probability (6.7.2)",
                         [](Q& q) -> auto& { return q.vertex.p0; }),
                     0, 1, true));
  t.push_back(positive(row("sigma_n", "--sigma-n", K::Number, G::Metropolis,
                           "proposal step along the vertex normal, in mean edge lengths",
                           [](Q& q) -> auto& { return q.vertex.sigma_n; })));
  t.push_back(at_least(row("sigma_t", "--sigma-t", K::Number, G::Metropolis,
                           "proposal step in the tangent plane, in mean edge lengths",
                           [](Q& q) -> auto& { return q.vertex.sigma_t; }),
                       0));
  t.push_back(named(row("proposal", "--proposal", K::Name, G::Metropolis,
                        "normal: Gaussian elongated along the vertex normal (6.7.1); iso: isotropic with sigma_n; "
                        "face: per-face variant of Fig. 6.8",
                        [](Q& q) -> auto& { return q.proposal; }),
                    proposal_names()));
  t.push_back(named(row("sweep", "--sweep", K::Name, G::Metropolis,
                        "colored: exact, vertices with disjoint stencils move together; synchronous: the thesis's, "
                        "scored against the previous sweep",
                        [](Q& q) -> auto& { return q.sweep; }),
                    sweep_names()));
  t.push_back(ranged(row("stop_fraction", "--stop-fraction", K::Number, G::Metropolis,
                         "stop when a sweep accepts fewer than this fraction of vertices",
                         [](Q& q) -> auto& { return q.vertex.stop_fraction; }),
                     0, 1));
  // After stop_fraction: no early stop sets it to 0 whatever it was given as.
  SmoothOption early = describe("early_stop", "--no-early-stop", K::Flag, G::Metropolis,
                                "stop by stop_fraction; off (--no-early-stop, early_stop=False): run exactly `iterations` sweeps");
  early.flag_negates = true;
  early.get = [](const Q& q) { return OptionValue(q.vertex.stop_fraction > 0); };
  early.set = [](Q& q, const OptionValue& v) {
    if (!std::get<bool>(v)) q.vertex.stop_fraction = 0;
  };
  t.push_back(early);
  t.push_back(row("seed", "--seed", K::Seed, G::Metropolis, "random seed; the same seed gives the same output",
                  [](Q& q) -> auto& { return q.vertex.seed; }));
  t.push_back(excluding(row("auto_alpha", "--auto-alpha", K::Flag, G::Metropolis,
                            "data weight = mean initial edge potential f(e) of the input (thesis 7.5)",
                            [](Q& q) -> auto& { return q.auto_alpha; }),
                        "alpha"));
  t.push_back(named(row("edges", "--edges", K::Name, G::Metropolis,
                        "couple the vertex process with this edge process (thesis ch. 10), the names of `ridges "
                        "--method` (e.g. linear, the thesis's choice); none: the pure vertex process",
                        [](Q& q) -> auto& { return q.edges; }),
                    edge_choices()));
  // the coupled model (ridges.h, coupled.h)
  t.push_back(ranged(row("edge_phi0", "--edge-phi0", K::Number, G::Edges, "sharpness threshold phi_0, degrees",
                         [](Q& q) -> auto& { return q.edge_phi0_deg; }),
                     0, 180, true));
  t.push_back(ranged(row("theta0", "--theta0", K::Number, G::Edges, "support threshold theta_0, degrees",
                         [](Q& q) -> auto& { return q.theta0_deg; }),
                     0, 180));
  t.push_back(at_least(row("beta", "--beta", K::Number, G::Edges, "support weight beta (8.5)",
                           [](Q& q) -> auto& { return q.edge.beta; }),
                       0));
  t.push_back(at_least(row("edge_temperature", "--edge-temperature", K::Number, G::Edges,
                           "edge temperature T_E of the first edge sweep (0 = greedy)",
                           [](Q& q) -> auto& { return q.edge.temperature; }),
                       0));
  t.push_back(ranged(row("edge_k", "--edge-k", K::Number, G::Edges, "edge cooling, T_E,j = k T_E,(j-1)",
                         [](Q& q) -> auto& { return q.edge.k; }),
                     0, 1, true));
  t.push_back(at_least(row("vertex_only_sweeps", "--vertex-only-sweeps", K::Integer, G::Edges,
                           "sweeps of the vertex process alone before the edge process starts (11.2: for very "
                           "noisy input)",
                           [](Q& q) -> auto& { return q.vertex_only_sweeps; }),
                       0));
  t.push_back(at_least(row("edges_off_sweeps", "--edges-off-sweeps", K::Integer, G::Edges,
                           "final sweeps with the edge process off (labels frozen at their last values, 11.2)",
                           [](Q& q) -> auto& { return q.edges_off_sweeps; }),
                       0));
  // every method
  t.push_back(row("pin", "--pin", K::VertexList, G::Common, "vertices (0-based indices) that must not move",
                  [](Q& q) -> auto& { return q.pin; }));
  t.push_back(row("pin_boundary", "--pin-boundary", K::Flag, G::Common,
                  "keep boundary vertices in place (default: they are smoothed like the others)",
                  [](Q& q) -> auto& { return q.pin_boundary; }));
  t.push_back(at_least(row("threads", "--threads", K::Integer, G::Common,
                           "threads (0 = all cores); the output does not depend on it",
                           [](Q& q) -> auto& { return q.threads; }),
                       0));
  return t;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

bool in_domain(const SmoothOption& o, double x) {
  return (o.lo_open ? x > o.lo : x >= o.lo) && (o.hi_open ? x < o.hi : x <= o.hi);
}

// The value in the alternative its kind stores (an integer is a number too), or an error.
OptionValue checked(const SmoothOption& o, const OptionValue& v, const RequestSyntax& syntax) {
  const std::string spelled = syntax.option(o);
  const auto wrong = [&](const char* what) { return UsageError(fmt::format("{} must be {}", spelled, what)); };
  const auto out_of_range = [&](const std::string& text, const char* what) {
    const std::string domain = option_domain_text(o);
    return UsageError(fmt::format("{} = {} is out of range: must be {}{}{}", spelled, text, what,
                                  domain.empty() ? "" : " ", domain));
  };
  switch (o.kind) {
    case OptionKind::Flag:
      if (!std::holds_alternative<bool>(v)) throw wrong("true or false");
      return v;
    case OptionKind::Integer: {
      if (!std::holds_alternative<long long>(v)) throw wrong("an integer");
      const long long x = std::get<long long>(v);
      if (!in_domain(o, static_cast<double>(x))) throw out_of_range(std::to_string(x), "an integer");
      return v;
    }
    case OptionKind::Seed:
      if (std::holds_alternative<std::uint64_t>(v)) return v;
      if (std::holds_alternative<long long>(v) && std::get<long long>(v) >= 0)
        return static_cast<std::uint64_t>(std::get<long long>(v));
      throw wrong("an integer in [0, 2^64)");
    case OptionKind::OptionalNumber:
      if (std::holds_alternative<std::monostate>(v)) return v;
      [[fallthrough]];
    case OptionKind::Number: {
      double x = 0;
      if (std::holds_alternative<double>(v)) x = std::get<double>(v);
      else if (std::holds_alternative<long long>(v)) x = static_cast<double>(std::get<long long>(v));
      else throw wrong("a number");
      if (!std::isfinite(x) || !in_domain(o, x)) throw out_of_range(fmt::format("{}", x), "a finite number");
      return x;
    }
    case OptionKind::Name: {
      if (!std::holds_alternative<std::string>(v)) throw wrong(("one of " + join(o.choices)).c_str());
      const std::string& s = std::get<std::string>(v);
      if (std::find(o.choices.begin(), o.choices.end(), s) == o.choices.end())
        throw UsageError(fmt::format("{} must be one of {}; got '{}'", spelled, join(o.choices), s));
      return v;
    }
    case OptionKind::VertexList:
      if (!std::holds_alternative<std::vector<int>>(v)) throw wrong("a list of vertex indices");
      return v;
  }
  return v;
}

// A preset's value as an option value (presets.h names its options as the table does).
OptionValue from_preset(const PresetValue& p) {
  return std::visit(
      [](const auto& x) -> OptionValue {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, int>) return static_cast<long long>(x);
        else return x;
      },
      p);
}

bool is_set(const OptionValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return false;
  if (std::holds_alternative<bool>(v)) return std::get<bool>(v);
  return true;
}

}  // namespace

const std::vector<SmoothOption>& smooth_options() {
  static const std::vector<SmoothOption> table = make_table();
  return table;
}

const SmoothOption* find_smooth_option(const std::string& name) {
  for (const SmoothOption& o : smooth_options())
    if (o.name == name) return &o;
  return nullptr;
}

const char* option_group_methods(OptionGroup group) {
  switch (group) {
    case OptionGroup::Common: return "";
    case OptionGroup::NormalField: return "auto or normal-field";
    case OptionGroup::Metropolis: return "metropolis";
    case OptionGroup::Edges: return "metropolis with an edge process";
  }
  return "";
}

bool has_edge_process(const SmoothRequest& q) {
  return q.method == "auto" || q.method == "normal-field" || (q.method == "metropolis" && q.edges != "none");
}

SmoothRequest make_smooth_request(const std::string& method, const std::string& preset,
                                  const std::vector<GivenOption>& given, const RequestSyntax& syntax) {
  SmoothRequest q;
  if (!method.empty()) q.method = method;
  const auto& methods = smooth_method_names();
  if (std::find(methods.begin(), methods.end(), q.method) == methods.end())
    throw UsageError(fmt::format("unknown method '{}' (methods: {})", q.method, join(methods)));
  std::set<std::string> names;
  for (const GivenOption& g : given) {
    if (!find_smooth_option(g.name)) throw UsageError(fmt::format("unknown option '{}'", g.name));
    names.insert(g.name);
  }
  if (!preset.empty()) {
    if (!method.empty() && method != "metropolis")
      throw UsageError(fmt::format("preset {} runs the thesis's model: use it with {}", preset, syntax.method("metropolis")));
    q.method = "metropolis";
    for (const auto& [name, value] : preset_settings(preset, names)) {
      const SmoothOption& o = *find_smooth_option(name);
      o.set(q, checked(o, from_preset(value), syntax));
    }
  }
  const auto value_of = [&](const std::string& name) -> const OptionValue* {
    for (const GivenOption& g : given)
      if (g.name == name) return &g.value;
    return nullptr;
  };
  for (const SmoothOption& o : smooth_options())  // the table's order (early_stop after stop_fraction)
    if (const OptionValue* v = value_of(o.name)) o.set(q, checked(o, *v, syntax));

  // Options of another method, then edge options without an edge process.
  const bool metropolis = q.method == "metropolis";
  const bool normal_field = q.method == "auto" || q.method == "normal-field";
  for (const SmoothOption& o : smooth_options()) {
    if (!names.count(o.name)) continue;
    const bool wrong = (o.group == OptionGroup::NormalField && !normal_field) ||
                       ((o.group == OptionGroup::Metropolis || o.group == OptionGroup::Edges) && !metropolis);
    if (wrong) {
      const OptionGroup owner = o.group == OptionGroup::Edges ? OptionGroup::Metropolis : o.group;
      throw UsageError(fmt::format("{} applies to {}, not to {}", syntax.option(o),
                                   syntax.method(option_group_methods(owner)), syntax.method(q.method)));
    }
  }
  if (metropolis && q.edges == "none")
    for (const SmoothOption& o : smooth_options())
      if (names.count(o.name) && o.group == OptionGroup::Edges)
        throw UsageError(fmt::format("{} needs an edge process: {}", syntax.option(o), syntax.give_edges));
  for (const SmoothOption& o : smooth_options()) {
    if (o.excludes.empty() || !names.count(o.name) || !names.count(o.excludes) || !is_set(*value_of(o.name))) continue;
    throw UsageError(fmt::format("{} and {} exclude each other", syntax.option(o), syntax.option(*find_smooth_option(o.excludes))));
  }
  return q;
}

std::string option_value_text(const OptionValue& value) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) return "none";
        else if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return x;
        else if constexpr (std::is_same_v<T, std::vector<int>>) {
          if (x.empty()) return "none";
          return fmt::format("{}", fmt::join(x, ","));
        } else return fmt::format("{}", x);
      },
      value);
}

std::string option_domain_text(const SmoothOption& o) {
  if (o.kind != OptionKind::Integer && o.kind != OptionKind::Number && o.kind != OptionKind::OptionalNumber) return "";
  std::string s;
  if (o.lo > -1e300) s = fmt::format("{} {}", o.lo_open ? ">" : ">=", o.lo);
  if (o.hi < 1e300 && !(o.kind == OptionKind::Integer && o.hi == INT_MAX))
    s += fmt::format("{}{} {}", s.empty() ? "" : " and ", o.hi_open ? "<" : "<=", o.hi);
  return s;
}

}  // namespace mrfmesh
