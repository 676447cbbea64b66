// Speed of the sweeps (issue 6): vertex proposals/s per prior, edge updates/s, 100 coupled
// sweeps and the default pipeline on fandisk, time per vertex over cube sizes, 1 vs 2
// threads. Not a test: timings are printed, nothing is asserted. Usage:
//   perf_sweeps FANDISK.off [max_cube_n=408] [sweeps=20]   all tables
//   perf_sweeps --mem N SWEEPS THREADS                       only SWEEPS vertex sweeps on make_cube(N)
//                                                           (for /usr/bin/time -v), prints RSS stages
//   perf_sweeps --vertex FANDISK.off [sweeps=20]             only the proposals/s table
//   perf_sweeps --coupled FANDISK.off [reps=5]               only 100 coupled sweeps and the default
//   perf_sweeps --coupled-once FANDISK.off [threads=1]       one run of the 100 coupled sweeps (for
//                                                           callgrind), prints a hash of V and labels
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "mrfmesh/coupled.h"
#include "mrfmesh/geometry.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/topology.h"
#include "solve/vertex_process.h"

using namespace mrfmesh;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

long rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return 0;
}

long peak_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

Mesh noisy(const Mesh& m, double sigma = 0.2) {
  Mesh out = m;
  out.V = add_gaussian_noise(m, sigma, 7);
  return out;
}

const char* prior_name(Prior p) {
  switch (p) {
    case Prior::Curvature: return "curvature";
    case Prior::Angle: return "angle";
    case Prior::Quadratic: return "quadratic";
    case Prior::Sqrt: return "sqrt";
    case Prior::Thresholded: return "thresholded";
  }
  return "?";
}

// Seconds per sweep of the vertex process (median of `reps` timings of `sweeps` sweeps),
// temperature fixed at the dummy-sweep estimate as in the thesis's first sweep.
struct VertexTiming {
  double seconds_per_sweep;
  int movable;
  double accepted;
};

VertexTiming time_vertex(const Mesh& mesh, const Topology& topo, Prior prior, int threads, int sweeps,
                         SweepOrder order = SweepOrder::Colored, int reps = 3) {
  SmoothOptions o;
  o.prior.prior = prior;
  o.threads = threads;
  o.sweep = order;
  solve::VertexProcess vp(mesh, topo, o);
  const double T = vp.initial_temperature();
  std::vector<double> t;
  long acc = 0;
  std::uint64_t index = 1;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < sweeps; ++i) acc += vp.sweep(index++, T);
    t.push_back(seconds_since(t0) / sweeps);
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], vp.num_movable(), static_cast<double>(acc) / (reps * sweeps) / vp.num_movable()};
}

// Edge updates per second: stochastic continuous (linear) and binary (Gibbs) sweeps on the
// geometry of the noisy mesh, plus set_geometry (recomputed before every coupled edge sweep).
void edge_table(const char* name, const Mesh& mesh, const Topology& topo, int threads, int sweeps) {
  for (const char* method : {"linear", "linear-binary"}) {
    EdgeOptions eo;
    eo.formulation = parse_edge_method(method);
    eo.threads = threads;
    EdgeProcess ep(topo, eo);
    const double l = mean_edge_length(topo, mesh.V);
    const Positions W = mesh.V / l;
    const Positions W2 = (W.array() + 1e-3).matrix();  // every vertex moved: full recomputation
    ep.init(W);
    std::vector<double> ts, tg;
    for (int r = 0; r < 3; ++r) {
      auto t0 = Clock::now();
      for (int i = 0; i < sweeps; ++i) ep.sweep(1 + r * sweeps + i, eo.temperature);
      ts.push_back(seconds_since(t0) / sweeps);
      t0 = Clock::now();
      for (int i = 0; i < sweeps; ++i) ep.set_geometry(i % 2 ? W : W2);
      tg.push_back(seconds_since(t0) / sweeps);
    }
    std::sort(ts.begin(), ts.end());
    std::sort(tg.begin(), tg.end());
    std::printf("| %-10s | %8d | %-13s | %7d | %10.3f | %10.1f | %10.3f | %10.1f |\n", name, topo.num_edges, method,
                threads, ts[1] * 1e3, topo.num_edges / ts[1] / 1e6, tg[1] * 1e3, topo.num_edges / tg[1] / 1e6);
  }
}

double time_coupled(const Mesh& mesh, const Topology& topo, int threads, int reps = 5) {
  CoupledOptions c;
  c.vertex.threads = threads;
  c.vertex.iterations = 100;
  c.vertex.stop_fraction = 0;
  c.edge.formulation = parse_edge_method("linear");
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const CoupledResult res = smooth_coupled(mesh, topo, c);
    t.push_back(seconds_since(t0));
    if (res.trace.size() != 101) std::printf("unexpected trace length %zu\n", res.trace.size());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// One coupled run as time_coupled's, with an FNV-1a hash of the output positions and labels
// (same hash = bit-identical output).
int coupled_once(const Mesh& mesh, const Topology& topo, int threads) {
  CoupledOptions c;
  c.vertex.threads = threads;
  c.vertex.iterations = 100;
  c.vertex.stop_fraction = 0;
  c.edge.formulation = parse_edge_method("linear");
  const CoupledResult res = smooth_coupled(mesh, topo, c);
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    for (int i = 0; i < 8; ++i) h = (h ^ ((b >> (8 * i)) & 0xff)) * 1099511628211ULL;
  };
  for (Eigen::Index i = 0; i < res.V.size(); ++i) mix(res.V.data()[i]);
  for (double x : res.labels) mix(x);
  int detected = 0;
  for (double x : res.labels) detected += x < 0.5;
  std::printf("coupled, %d threads: hash %016llx, detected %d, final energy %.17g\n", threads,
              static_cast<unsigned long long>(h), detected,
              res.trace.back().likelihood + res.trace.back().smoothness + res.trace.back().sharpness +
                  res.trace.back().support);
  return 0;
}

double time_default(const Mesh& mesh, const Topology& topo, int threads, int reps = 5) {
  NormalMrfOptions n;
  n.threads = threads;
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    smooth_normal_mrf(mesh, topo, n);
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

int mem_mode(int n, int sweeps, int threads) {
  const long base = rss_kb();
  const Mesh mesh = noisy(make_cube(n).mesh);
  const long after_mesh = rss_kb();
  const Topology topo = build_topology(mesh.F, mesh.num_vertices());
  const long after_topo = rss_kb();
  SmoothOptions o;
  o.threads = threads;
  o.t0 = 0.05;
  o.prior.prior = Prior::Quadratic;
  const auto t0 = Clock::now();
  solve::VertexProcess vp(mesh, topo, o);
  const double setup = seconds_since(t0);
  const long after_vp = rss_kb();
  const auto t1 = Clock::now();
  long acc = 0;
  for (int i = 1; i <= sweeps; ++i) acc += vp.sweep(i, 0.05);
  const double run = seconds_since(t1);
  const double nv = mesh.num_vertices();
  std::printf("cube n=%d: %d vertices, %d faces, %d edges, %d threads\n", n, mesh.num_vertices(), mesh.num_faces(),
              topo.num_edges, threads);
  std::printf("RSS kB: start %ld, +mesh %ld, +topology %ld, +vertex process %ld; peak %ld\n", base, after_mesh,
              after_topo, after_vp, peak_kb());
  std::printf("bytes/vertex: mesh %.0f, topology %.0f, vertex process %.0f, peak beyond mesh %.0f\n",
              (after_mesh - base) * 1024.0 / nv, (after_topo - after_mesh) * 1024.0 / nv,
              (after_vp - after_topo) * 1024.0 / nv, (peak_kb() - after_mesh) * 1024.0 / nv);
  std::printf("setup %.3f s, %d sweeps %.3f s (%.1f M proposals/s), accepted %.3f\n", setup, sweeps, run,
              vp.num_movable() * double(sweeps) / run / 1e6, acc / (double(sweeps) * vp.num_movable()));
  return 0;
}

void vertex_table(const Mesh& fandisk, const Topology& ftopo, int sweeps) {
  std::printf("## Vertex proposals per second (fandisk, noise 0.2 l, colored sweep, T = dummy-sweep T0)\n\n");
  std::printf("| prior       | threads | ms/sweep | M proposals/s | per core | accepted |\n|---|---|---|---|---|---|\n");
  for (Prior p : {Prior::Quadratic, Prior::Sqrt, Prior::Angle, Prior::Curvature, Prior::Thresholded})
    for (int th : {1, 2}) {
      const VertexTiming t = time_vertex(fandisk, ftopo, p, th, sweeps * 5);
      const double rate = t.movable / t.seconds_per_sweep / 1e6;
      std::printf("| %-11s | %7d | %8.3f | %13.2f | %8.2f | %8.3f |\n", prior_name(p), th, t.seconds_per_sweep * 1e3,
                  rate, rate / th, t.accepted);
    }
}

void end_to_end_table(const Mesh& fandisk, const Topology& ftopo, int reps) {
  std::printf("## fandisk end to end (library calls, median of %d)\n\n| run | threads | seconds |\n|---|---|---|\n", reps);
  for (int th : {1, 2}) {
    std::printf("| 100 coupled sweeps (--edges linear) | %d | %.4f |\n", th, time_coupled(fandisk, ftopo, th, reps));
  }
  for (int th : {1, 2})
    std::printf("| default pipeline (normal-field) | %d | %.4f |\n", th, time_default(fandisk, ftopo, th, reps));
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  if (argc >= 2 && std::string(argv[1]) == "--mem")
    return mem_mode(argc > 2 ? std::atoi(argv[2]) : 408, argc > 3 ? std::atoi(argv[3]) : 100,
                    argc > 4 ? std::atoi(argv[4]) : 0);
  if (argc < 2) {
    std::fprintf(stderr, "usage: perf_sweeps FANDISK.off [max_cube_n] [sweeps] | --mem N SWEEPS THREADS\n");
    return 2;
  }
  const std::string mode = argv[1];
  if (mode == "--coupled-once") {
    if (argc < 3) return 2;
    const Mesh fandisk = noisy(read_mesh(argv[2]));
    const Topology ftopo = build_topology(fandisk.F, fandisk.num_vertices());
    const int th = argc > 3 ? std::atoi(argv[3]) : 1;
    return coupled_once(fandisk, ftopo, th);
  }
  if (mode == "--vertex" || mode == "--coupled") {
    if (argc < 3) return 2;
    const Mesh fandisk = noisy(read_mesh(argv[2]));
    const Topology ftopo = build_topology(fandisk.F, fandisk.num_vertices());
    const int n = argc > 3 ? std::atoi(argv[3]) : mode == "--vertex" ? 20 : 5;
    if (mode == "--vertex") vertex_table(fandisk, ftopo, n);
    else end_to_end_table(fandisk, ftopo, n);
    return 0;
  }
  const int max_n = argc > 2 ? std::atoi(argv[2]) : 408;
  const int sweeps = argc > 3 ? std::atoi(argv[3]) : 20;
  const Mesh fandisk = noisy(read_mesh(argv[1]));
  const Topology ftopo = build_topology(fandisk.F, fandisk.num_vertices());

  vertex_table(fandisk, ftopo, sweeps);
  {
    std::printf("\nsynchronous sweep, quadratic:\n\n| threads | ms/sweep | M proposals/s |\n|---|---|---|\n");
    for (int th : {1, 2}) {
      const VertexTiming t = time_vertex(fandisk, ftopo, Prior::Quadratic, th, sweeps * 5, SweepOrder::Synchronous);
      std::printf("| %7d | %8.3f | %13.2f |\n", th, t.seconds_per_sweep * 1e3, t.movable / t.seconds_per_sweep / 1e6);
    }
  }

  std::printf("\n## Scaling over mesh size (noisy cubes, quadratic prior, colored sweep)\n\n");
  std::printf("| mesh | vertices | threads | s/sweep | ns/vertex/sweep | M proposals/s | 100 sweeps s |\n"
              "|---|---|---|---|---|---|---|\n");
  std::vector<std::pair<std::string, Mesh>> meshes;
  for (int n : {41, 129, 408})
    if (n <= max_n) meshes.emplace_back("cube" + std::to_string(n), noisy(make_cube(n).mesh));
  for (auto& [name, mesh] : meshes) {
    const Topology topo = build_topology(mesh.F, mesh.num_vertices());
    const int sw = std::max(2, static_cast<int>(sweeps * 100000.0 / mesh.num_vertices()));
    for (int th : {1, 2}) {
      const VertexTiming t = time_vertex(mesh, topo, Prior::Quadratic, th, std::min(sw, 200));
      std::printf("| %s | %d | %d | %.4f | %.1f | %.2f | %.2f |\n", name.c_str(), mesh.num_vertices(), th,
                  t.seconds_per_sweep, t.seconds_per_sweep / mesh.num_vertices() * 1e9,
                  t.movable / t.seconds_per_sweep / 1e6, 100 * t.seconds_per_sweep);
    }
  }

  std::printf("\n## Edge updates per second (edge sweep alone; set_geometry = phi, h, theta per edge)\n\n");
  std::printf("| mesh | edges | method | threads | ms/sweep | M edges/s | ms/geometry | M edges/s |\n"
              "|---|---|---|---|---|---|---|---|\n");
  for (int th : {1, 2}) {
    edge_table("fandisk", fandisk, ftopo, th, sweeps * 5);
    for (auto& [name, mesh] : meshes) {
      if (mesh.num_vertices() < 50000) continue;
      const Topology topo = build_topology(mesh.F, mesh.num_vertices());
      edge_table(name.c_str(), mesh, topo, th, std::max(2, sweeps / 4));
    }
  }

  std::printf("\n");
  end_to_end_table(fandisk, ftopo, 5);
  return 0;
}
