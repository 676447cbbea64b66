// _mrfmesh: the C++ side of the Python package `mrfmesh` (python/mrfmesh/__init__.py).
// Thin wrappers over the library: numpy arrays in (V float64 #V x 3 C-order, F int32 #F x 3
// C-order, already checked and converted by __init__.py), numpy arrays out. smooth()'s
// options go through the library's option table (request_options.h), as the command line's
// do; the other functions take plain values and do what the matching `mrfmesh` command does.
// The GIL is released around every call into the library.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "mrfmesh/coupled.h"
#include "mrfmesh/distance.h"
#include "mrfmesh/edge_labels.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/presets.h"
#include "mrfmesh/request.h"
#include "mrfmesh/request_options.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/trace.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/topology.h"

namespace py = pybind11;
using namespace mrfmesh;

namespace {

using Varr = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Farr = py::array_t<int, py::array::c_style | py::array::forcecast>;

Mesh to_mesh(const Varr& V, const Farr& F) {
  if (V.ndim() != 2 || V.shape(1) != 3) throw InputError("V must be an n x 3 array");
  if (F.ndim() != 2 || F.shape(1) != 3) throw InputError("F must be an m x 3 array");
  Mesh mesh;
  mesh.V.resize(V.shape(0), 3);
  mesh.F.resize(F.shape(0), 3);
  if (V.size()) std::memcpy(mesh.V.data(), V.data(), sizeof(double) * V.size());
  if (F.size()) std::memcpy(mesh.F.data(), F.data(), sizeof(int) * F.size());
  for (int i = 0; i < mesh.F.size(); ++i)
    if (mesh.F.data()[i] < 0 || mesh.F.data()[i] >= mesh.num_vertices())
      throw InputError("F refers to vertex " + std::to_string(mesh.F.data()[i]) + ", but V has " +
                       std::to_string(mesh.num_vertices()) + " rows");
  return mesh;
}

py::array_t<double> from_positions(const Positions& V) {
  py::array_t<double> a({static_cast<py::ssize_t>(V.rows()), py::ssize_t{3}});
  if (V.size()) std::memcpy(a.mutable_data(), V.data(), sizeof(double) * V.size());
  return a;
}

py::array_t<int> from_triangles(const Triangles& F) {
  py::array_t<int> a({static_cast<py::ssize_t>(F.rows()), py::ssize_t{3}});
  if (F.size()) std::memcpy(a.mutable_data(), F.data(), sizeof(int) * F.size());
  return a;
}

py::array_t<int> from_edges(const std::vector<std::array<int, 2>>& e) {
  py::array_t<int> a({static_cast<py::ssize_t>(e.size()), py::ssize_t{2}});
  if (!e.empty()) std::memcpy(a.mutable_data(), e.data(), sizeof(int) * 2 * e.size());
  return a;
}

template <class T>
py::array_t<T> column(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), sizeof(T) * v.size());
  return a;
}

// Trace rows as a dict of numpy columns (the CSV columns of the CLI's --trace).
template <class Row>
py::dict trace_dict(const std::vector<Row>& rows, const std::vector<TraceColumn<Row>>& cols) {
  py::dict d;
  for (const auto& [name, get] : cols) {
    std::vector<double> v;
    v.reserve(rows.size());
    for (const Row& r : rows) v.push_back(get(r));
    d[name] = column(v);
  }
  return d;
}

py::tuple labels_tuple(const EdgeLabels& el) {
  if (el.labels.empty()) return py::make_tuple(py::none(), py::none());
  return py::make_tuple(from_edges(el.edges), column(el.labels));
}

py::tuple labels_tuple(const Topology& topo, const std::vector<double>& labels) {
  return labels_tuple(labels.empty() ? EdgeLabels{} : to_edge_labels(topo, labels));
}

// The labels of a run whose topology was handed over, per edge of the faces (build_topology's order).
py::tuple labels_tuple(const Triangles& F, std::vector<double> labels) {
  return labels_tuple(labels.empty() ? EdgeLabels{} : EdgeLabels{unique_edges(F), std::move(labels)});
}

// `mrfmesh smooth` on arrays: the request (mrfmesh/request.h) as Python filled it. Returns
// (V, edges, labels, trace, info): edges/labels None without an edge process; the trace of the
// method that ran (auto, normal-field, low-pass: the normal field's, empty when it did not
// run); info {t0, alpha, stopped_early} for metropolis.
py::tuple smooth_request(const Varr& Va, const Farr& Fa, const SmoothRequest& q) {
  Mesh mesh = to_mesh(Va, Fa);  // the module's own copy: the default may reorder it in place
  SmoothOutcome r;
  {
    py::gil_scoped_release release;
    // The topology handed over (denoise_consuming): one mesh and one topology at a time on a
    // mesh in scattered order; the labels below come from the faces.
    r = run_smooth_consuming(mesh, build_topology(mesh.F, mesh.num_vertices()), q);
  }
  py::dict info;
  py::dict trace;
  if (q.method != "metropolis") {
    trace = trace_dict(r.normal_field_trace, normal_field_trace_columns());
  } else {
    trace = q.edges != "none" ? trace_dict(r.coupled_trace, coupled_trace_columns())
                              : trace_dict(r.vertex_trace, vertex_trace_columns());
    info["t0"] = r.t0;
    info["alpha"] = r.alpha;
    info["stopped_early"] = r.stopped_early;
  }
  py::tuple l = labels_tuple(mesh.F, std::move(r.labels));
  return py::make_tuple(from_positions(r.V), l[0], l[1], trace, info);
}

// `mrfmesh ridges`: returns (edges, labels, trace, converged, flickering).
py::tuple ridges(const Varr& Va, const Farr& Fa, const std::string& method, double phi0, std::optional<double> theta0,
                 double beta, double s, double gamma, double temperature, double k, int iterations, double step,
                 std::uint64_t seed, int threads) {
  EdgeOptions e;
  e.formulation = parse_edge_method(method);
  e.phi0 = phi0;
  e.theta0 = theta0;
  e.beta = beta;
  e.s = s;
  e.gamma = gamma;
  e.temperature = temperature;
  e.k = k;
  e.iterations = iterations;
  e.step = step;
  e.seed = seed;
  e.threads = threads;
  validate_edge_options(e);
  const Mesh mesh = to_mesh(Va, Fa);
  RidgeResult r;
  {
    py::gil_scoped_release release;
    r = detect_ridges(mesh, e);
  }
  py::dict trace = trace_dict(r.trace, ridge_trace_columns());
  return py::make_tuple(from_edges(r.labels.edges), column(r.labels.labels), trace, r.converged, r.flickering);
}

py::array_t<double> noise(const Varr& Va, const Farr& Fa, double sigma, std::uint64_t seed, const std::string& direction) {
  if (direction != "iso" && direction != "normal")
    throw UsageError("direction must be 'iso' or 'normal', not '" + direction + "'");
  const Mesh mesh = to_mesh(Va, Fa);
  Positions V;
  {
    py::gil_scoped_release release;
    V = add_gaussian_noise(mesh, sigma, seed, direction == "normal" ? NoiseDirection::Normal : NoiseDirection::Isotropic);
  }
  return from_positions(V);
}

py::dict distances(const OneSidedDistance& d, double l) {
  const double unit = l > 0 ? l : 1.0;
  py::dict j;
  j["hausdorff"] = d.hausdorff;
  j["mean"] = d.mean;
  j["rms"] = d.rms;
  j["hausdorff_l"] = d.hausdorff / unit;
  j["mean_l"] = d.mean / unit;
  j["rms_l"] = d.rms / unit;
  return j;
}

// The keys of `mrfmesh compare --json`.
py::dict compare(const Varr& Vr, const Farr& Fr, const Varr& V, const Farr& F) {
  const Mesh ref = to_mesh(Vr, Fr);
  const Mesh res = to_mesh(V, F);
  Comparison c;
  {
    py::gil_scoped_release release;
    c = compare_meshes(ref, res);
  }
  py::dict j = distances(c.symmetric, c.reference_mean_edge);
  j["reference_mean_edge"] = c.reference_mean_edge;
  j["result_to_reference"] = distances(c.result_to_reference, c.reference_mean_edge);
  j["reference_to_result"] = distances(c.reference_to_result, c.reference_mean_edge);
  if (c.normal_error_deg) j["normal_error_deg"] = *c.normal_error_deg;
  if (c.flipped_faces) j["flipped_faces"] = *c.flipped_faces;
  return j;
}

// `mrfmesh generate`: (V, F, truth edges, truth labels).
py::tuple generate(const std::string& model, int n, double angle) {
  Shape s;
  EdgeLabels truth;
  {
    py::gil_scoped_release release;
    s = make_shape(model, n, angle);
    truth = ridge_truth(s);
  }
  return py::make_tuple(from_positions(s.mesh.V), from_triangles(s.mesh.F), from_edges(truth.edges),
                        column(truth.labels));
}

// read_mesh: (V, F, repairs, vertices_renumbered).
// Attributes as plain rows for __init__.py, which turns them into numpy arrays of their
// dtypes: (element, name, type, count_type, values float64, offsets int32 or None).
py::list attribute_rows(const MeshAttributes& attributes) {
  py::list rows;
  for (const auto* list : {&attributes.vertex, &attributes.face})
    for (const Attribute& a : *list) {
      py::array_t<double> values(static_cast<py::ssize_t>(a.values.size()));
      if (!a.values.empty()) std::memcpy(values.mutable_data(), a.values.data(), sizeof(double) * a.values.size());
      py::object offsets = py::none();
      if (a.is_list()) offsets = py::array_t<int>(static_cast<py::ssize_t>(a.offsets.size()), a.offsets.data());
      rows.append(py::make_tuple(list == &attributes.vertex ? "vertex" : "face", a.name, a.type, a.count_type, values, offsets));
    }
  return rows;
}

MeshAttributes attributes_from_rows(const py::list& rows) {
  MeshAttributes out;
  for (const py::handle row : rows) {
    const auto t = row.cast<py::tuple>();
    Attribute a;
    const std::string element = t[0].cast<std::string>();
    a.name = t[1].cast<std::string>();
    a.type = t[2].cast<std::string>();
    a.count_type = t[3].cast<std::string>();
    a.values = t[4].cast<std::vector<double>>();
    if (!t[5].is_none()) a.offsets = t[5].cast<std::vector<int>>();
    (element == "vertex" ? out.vertex : out.face).push_back(std::move(a));
  }
  return out;
}

// OBJ extras as a dict (None when the file had none): texcoords (k x 3 float64), texcoord_dims,
// corner_texcoords (m x 3 int32, -1 none; None when no corner has one), normals (bool),
// statements (list of (faces before it, text)).
py::object obj_dict(const ObjExtras& obj) {
  if (obj.empty()) return py::none();
  py::dict d;
  py::array_t<double> t({static_cast<py::ssize_t>(obj.texcoords.size()), py::ssize_t{3}});
  if (!obj.texcoords.empty()) std::memcpy(t.mutable_data(), obj.texcoords.data(), sizeof(double) * 3 * obj.texcoords.size());
  d["texcoords"] = t;
  d["texcoord_dims"] = obj.texcoord_dims;
  if (obj.corner_texcoord.empty()) {
    d["corner_texcoords"] = py::none();
  } else {
    py::array_t<int> c({static_cast<py::ssize_t>(obj.corner_texcoord.size() / 3), py::ssize_t{3}});
    std::memcpy(c.mutable_data(), obj.corner_texcoord.data(), sizeof(int) * obj.corner_texcoord.size());
    d["corner_texcoords"] = c;
  }
  d["normals"] = obj.normals;
  py::list statements;
  for (const auto& [face, text] : obj.statements) statements.append(py::make_tuple(face, text));
  d["statements"] = statements;
  return d;
}

ObjExtras obj_from_dict(const py::object& o) {
  ObjExtras obj;
  if (o.is_none()) return obj;
  const py::dict d = o.cast<py::dict>();
  if (d.contains("texcoords"))
    for (const auto& row : d["texcoords"].cast<std::vector<std::vector<double>>>()) {
      std::array<double, 3> t{};
      for (size_t k = 0; k < std::min<size_t>(3, row.size()); ++k) t[k] = row[k];
      obj.texcoords.push_back(t);
    }
  if (d.contains("texcoord_dims")) obj.texcoord_dims = d["texcoord_dims"].cast<int>() == 3 ? 3 : 2;
  if (d.contains("corner_texcoords") && !d["corner_texcoords"].is_none())
    for (const auto& row : d["corner_texcoords"].cast<std::vector<std::vector<int>>>())
      obj.corner_texcoord.insert(obj.corner_texcoord.end(), row.begin(), row.end());
  if (d.contains("normals")) obj.normals = d["normals"].cast<bool>();
  if (d.contains("statements"))
    for (const auto& [face, text] : d["statements"].cast<std::vector<std::pair<int, std::string>>>())
      obj.statements.emplace_back(face, text);
  return obj;
}

py::tuple read_file(const std::string& path, bool attributes) {
  MeshWithAttributes m;
  ReadReport report;
  {
    py::gil_scoped_release release;
    if (attributes) m = read_mesh_with_attributes(path, &report);
    else m.mesh = read_mesh(path, &report);
  }
  return py::make_tuple(from_positions(m.mesh.V), from_triangles(m.mesh.F), report.repairs, report.vertices_renumbered,
                        attribute_rows(m.attributes), obj_dict(m.attributes.obj));
}

void write_file(const std::string& path, const Varr& Va, const Farr& Fa, const std::string& encoding, const py::list& rows,
                const py::object& obj) {
  if (encoding != "" && encoding != "ascii" && encoding != "binary")
    throw UsageError("encoding must be None, 'ascii' or 'binary', not '" + encoding + "'");
  const Mesh mesh = to_mesh(Va, Fa);
  const Encoding e = encoding == "ascii" ? Encoding::Ascii : encoding == "binary" ? Encoding::Binary : Encoding::Default;
  MeshAttributes attributes = attributes_from_rows(rows);
  attributes.obj = obj_from_dict(obj);
  py::gil_scoped_release release;
  write_mesh(path, mesh, e, attributes);
}

py::array_t<int> edges_of(const Farr& F, int num_vertices) {
  if (F.ndim() != 2 || F.shape(1) != 3) throw InputError("F must be an m x 3 array");
  Triangles T(F.shape(0), 3);
  if (F.size()) std::memcpy(T.data(), F.data(), sizeof(int) * F.size());
  for (int i = 0; i < T.size(); ++i)
    if (T.data()[i] < 0 || T.data()[i] >= num_vertices) throw InputError("F refers to a vertex out of range");
  return from_edges(unique_edges(T));
}

void write_labels(const std::string& path, py::array_t<int, py::array::c_style | py::array::forcecast> edges,
                  py::array_t<double, py::array::c_style | py::array::forcecast> labels) {
  if (edges.ndim() != 2 || edges.shape(1) != 2) throw InputError("edges must be an m x 2 array");
  if (labels.ndim() != 1 || labels.shape(0) != edges.shape(0)) throw InputError("labels must have one value per edge");
  EdgeLabels el;
  el.edges.resize(edges.shape(0));
  if (edges.size()) std::memcpy(el.edges.data(), edges.data(), sizeof(int) * edges.size());
  el.labels.assign(labels.data(), labels.data() + labels.size());
  py::gil_scoped_release release;
  write_edge_labels(path, el);
}

py::tuple read_labels(const std::string& path) {
  EdgeLabels el;
  {
    py::gil_scoped_release release;
    el = read_edge_labels(path);
  }
  return py::make_tuple(from_edges(el.edges), column(el.labels));
}

py::dict presets() {
  py::dict d;
  for (const auto& [name, p] : smooth_presets()) {
    py::dict q;
    q["prior"] = p.prior;
    q["alpha"] = p.alpha;
    q["auto_alpha"] = p.auto_alpha;
    q["sigma_n"] = p.sigma_n;
    q["sigma_t"] = p.sigma_t;
    q["iterations"] = p.iterations;
    q["edges"] = p.edges;
    q["edge_phi0"] = p.edge_phi0_deg;
    q["theta0"] = p.theta0_deg;
    q["beta"] = p.beta;
    q["edge_temperature"] = p.edge_temperature;
    q["edge_k"] = p.edge_k;
    q["phi0"] = p.phi0_deg;
    d[py::str(name)] = q;
  }
  return d;
}

}  // namespace

// A Python value as the option's kind reads it (the library checks the domain): flags by
// truth value, integers by __index__ (not bool), numbers by float(), None for an unset
// optional number or an empty pin list, pins as anything numpy makes an integer array of.
OptionValue python_value(const SmoothOption& o, const py::handle& v) {
  const auto wrong = [&](const char* what) {
    return UsageError(fmt::format("{} must be {}, got {}", o.name, what, py::repr(v).cast<std::string>()));
  };
  switch (o.kind) {
    case OptionKind::Flag: return static_cast<bool>(py::bool_(py::reinterpret_borrow<py::object>(v)));
    case OptionKind::Integer:
    case OptionKind::Seed: {
      if (py::isinstance<py::bool_>(v) || !py::hasattr(v, "__index__")) throw wrong("an integer");
      const py::int_ i = v.attr("__index__")();
      if (i < py::int_(0)) {
        if (o.kind == OptionKind::Seed) throw wrong("an integer in [0, 2**64)");
      } else if (i > py::int_(LLONG_MAX)) {
        if (o.kind == OptionKind::Integer || i >= py::int_(1).attr("__lshift__")(64)) throw wrong("a smaller integer");
        return i.cast<std::uint64_t>();
      }
      if (i < py::int_(LLONG_MIN)) throw wrong("a smaller integer");
      return i.cast<long long>();
    }
    case OptionKind::OptionalNumber:
      if (v.is_none()) return std::monostate{};
      [[fallthrough]];
    case OptionKind::Number:
      try {
        return py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
      } catch (const py::error_already_set&) {
        throw wrong("a number");
      }
    case OptionKind::Name:
      return py::isinstance<py::str>(v) ? v.cast<std::string>() : py::repr(v).cast<std::string>();
    case OptionKind::VertexList: {
      std::vector<int> pins;
      if (v.is_none()) return pins;
      for (const py::handle x : py::module_::import("numpy").attr("asarray")(v).attr("ravel")()) {
        const long long p = py::int_(py::reinterpret_borrow<py::object>(x)).cast<long long>();
        if (p < INT_MIN || p > INT_MAX) throw UsageError(fmt::format("pinned vertex {} does not exist", p));
        pins.push_back(static_cast<int>(p));
      }
      return pins;
    }
  }
  return std::monostate{};
}

const RequestSyntax& python_syntax() {
  static const RequestSyntax s{[](const SmoothOption& o) { return o.name; },
                               [](std::string method) {  // "auto or normal-field" -> method='auto' or 'normal-field'
                                 for (size_t p = method.find(" or "); p != std::string::npos; p = method.find(" or ", p + 6))
                                   method.replace(p, 4, "' or '");
                                 return "method='" + method + "'";
                               }, "give edges=METHOD"};
  return s;
}

// smooth()'s request from its keywords: method and preset ("" when None), options by name.
SmoothRequest make_request(const std::string& method, const std::string& preset, const py::dict& options) {
  std::vector<GivenOption> given;
  for (const auto& [key, value] : options) {
    const std::string name = key.cast<std::string>();
    const SmoothOption* o = find_smooth_option(name);
    if (!o) throw UsageError(fmt::format("unknown option '{}'", name));
    given.push_back({name, python_value(*o, value)});
  }
  return make_smooth_request(method, preset, given, python_syntax());
}

// The option table (request_options.h) for the docstring and the keyword check.
py::list smooth_option_rows() {
  static const char* kinds[] = {"flag", "integer", "seed", "number", "optional number", "name", "vertex list"};
  const SmoothRequest defaults;
  py::list out;
  for (const SmoothOption& o : smooth_options()) {
    py::dict d;
    d["name"] = o.name;
    d["flag"] = o.flag;
    d["kind"] = kinds[static_cast<int>(o.kind)];
    d["methods"] = option_group_methods(o.group);
    d["help"] = o.help;
    d["default"] = option_value_text(o.get(defaults));
    d["domain"] = option_domain_text(o);
    d["choices"] = o.choices;
    out.append(d);
  }
  return out;
}

// The defaults of `mrfmesh ridges` from EdgeOptions (angles in degrees; theta0 None: the
// formulation's default), so that the Python signature cannot drift from the C++ one.
py::dict ridges_defaults() {
  constexpr double deg = 180 / std::numbers::pi;
  const EdgeOptions e;
  py::dict d;
  d["phi0"] = e.phi0 * deg;
  d["beta"] = e.beta;
  d["s"] = e.s;
  d["gamma"] = e.gamma;
  d["temperature"] = e.temperature;
  d["k"] = e.k;
  d["iterations"] = e.iterations;
  d["step"] = e.step;
  d["seed"] = e.seed;
  d["threads"] = e.threads;
  return d;
}

PYBIND11_MODULE(_mrfmesh, m) {
  m.doc() = "C++ core of the mrfmesh package; use the functions of `mrfmesh` instead.";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<UsageError>(m, "UsageError", PyExc_ValueError);

  m.def("ridges_defaults", &ridges_defaults);
  m.def("estimate_noise", [](const Varr& Va, const Farr& Fa, int threads) {
    const Mesh mesh = to_mesh(Va, Fa);
    NoiseEstimate e;
    {
      py::gil_scoped_release release;
      e = estimate_noise(mesh, build_topology(mesh.F, mesh.num_vertices()), threads);
    }
    return py::make_tuple(e.sigma, e.fits, e.dof);
  }, py::arg("V"), py::arg("F"), py::arg("threads") = 0);
  // The request: opaque to Python, built from keywords by the library's table.
  py::class_<SmoothRequest>(m, "SmoothRequest").def_property_readonly("method", [](const SmoothRequest& q) { return q.method; });
  m.def("make_request", &make_request, py::arg("method"), py::arg("preset"), py::arg("options"));
  m.def("has_edge_process", &has_edge_process, py::arg("request"));
  m.def("smooth_options", &smooth_option_rows);
  m.def("smooth", &smooth_request, py::arg("V"), py::arg("F"), py::arg("request"));
  m.def(
      "default_ridges",
      [](const Varr& Va, const Farr& Fa, int threads) {
        const Mesh mesh = to_mesh(Va, Fa);
        std::optional<Topology> topo;
        DefaultRidges r;
        {
          py::gil_scoped_release release;
          topo = build_topology(mesh.F, mesh.num_vertices());
          DenoiseOptions d;
          d.threads = threads;
          r = detect_default_ridges(mesh, *topo, d);
        }
        py::tuple l = labels_tuple(*topo, r.labels);
        return py::make_tuple(l[0], l[1], trace_dict(r.denoised.normal_field.trace, normal_field_trace_columns()));
      },
      py::arg("V"), py::arg("F"), py::arg("threads"));
  m.def("ridges", &ridges, py::arg("V"), py::arg("F"), py::arg("method"), py::arg("phi0"), py::arg("theta0"),
        py::arg("beta"), py::arg("s"), py::arg("gamma"), py::arg("temperature"), py::arg("k"), py::arg("iterations"),
        py::arg("step"), py::arg("seed"), py::arg("threads"));
  m.def("noise", &noise, py::arg("V"), py::arg("F"), py::arg("sigma"), py::arg("seed"), py::arg("direction"));
  m.def("compare", &compare, py::arg("V_ref"), py::arg("F_ref"), py::arg("V"), py::arg("F"));
  m.def("generate", &generate, py::arg("model"), py::arg("n"), py::arg("angle"));
  m.def("read", &read_file, py::arg("path"), py::arg("attributes") = false);
  m.def("write", &write_file, py::arg("path"), py::arg("V"), py::arg("F"), py::arg("encoding"), py::arg("attributes") = py::list(),
        py::arg("obj") = py::none());
  m.def("attributes_dropped", [](const std::string& path, const py::list& rows, const py::object& obj) {
    MeshAttributes a = attributes_from_rows(rows);
    a.obj = obj_from_dict(obj);
    return attributes_dropped(path, a);
  }, py::arg("path"), py::arg("rows"), py::arg("obj") = py::none());
  m.def("unique_edges", &edges_of, py::arg("F"), py::arg("num_vertices"));
  m.def("write_labels", &write_labels, py::arg("path"), py::arg("edges"), py::arg("labels"));
  m.def("read_labels", &read_labels, py::arg("path"));
  m.def("presets", &presets);
  m.def("edge_method_names", &edge_method_names);
}
