#pragma once
// One `smooth` request, as every front end (the `mrfmesh smooth` command, the Python module)
// receives it: the method and the names of priors, proposals and edge methods as strings,
// angles in degrees, lengths in mean edge lengths, pins as given. run_smooth validates it,
// translates it into the option structs of the solvers, runs the chosen method and returns
// positions, labels, trace and a one-line summary. Every default lives in the structs below;
// the front ends fill a request through the option table of request_options.h.

#include <optional>
#include <string>
#include <vector>

#include "mrfmesh/blocked.h"
#include "mrfmesh/coupled.h"
#include "mrfmesh/mesh.h"
#include "mrfmesh/normal_mrf.h"
#include "mrfmesh/ridges.h"
#include "mrfmesh/smooth.h"
#include "mrfmesh/topology.h"

namespace mrfmesh {

struct SmoothRequest {
  std::string method = "auto";  ///< auto | normal-field | low-pass | metropolis
  /// auto, normal-field: a fixed feature threshold instead of the automatic one; metropolis:
  /// the thresholded prior's phi_0 (empty: 60). Degrees.
  std::optional<double> phi0_deg;
  NormalMrfOptions normal_field;  ///< auto, normal-field: rounds and lambda (its pins and threads are the request's)

  // metropolis (thesis ch. 6; with `edges` the coupled model of ch. 10)
  SmoothOptions vertex;  ///< alpha, iterations, k, t0 / p0, sigma_n, sigma_t, stop_fraction, seed, on_sweep
  std::string prior = "curvature";    ///< curvature | angle | quadratic | sqrt | thresholded
  std::string proposal = "normal";    ///< normal | iso | face
  std::string sweep = "colored";      ///< colored | synchronous
  bool auto_alpha = false;            ///< alpha = the mean initial edge potential (thesis 7.5)
  std::string edges = "none";         ///< an edge_method_names() name, or none
  EdgeOptions edge;                   ///< with edges: beta, temperature, k (phi_0 and theta_0 below)
  double edge_phi0_deg = 60;
  double theta0_deg = 90;
  int vertex_only_sweeps = 0, edges_off_sweeps = 0;

  // every method
  std::vector<int> pin;       ///< vertices that never move
  bool pin_boundary = false;  ///< also pin every boundary vertex
  int threads = 0;            ///< 0 = all cores; the result does not depend on it
};

struct SmoothOutcome {
  Positions V;                 ///< #V by 3, the input's vertex order
  std::vector<double> labels;  ///< per topology edge (0 = ridge); empty when the method has no edge process
  std::string summary;         ///< one line: what ran and what it found
  /// The trace of the method that ran (the others stay empty): auto and normal-field fill
  /// normal_field_trace (auto: empty when the mesh was too small to measure), metropolis
  /// vertex_trace, metropolis with edges coupled_trace.
  std::vector<NormalMrfRound> normal_field_trace;
  std::vector<SweepRecord> vertex_trace;
  std::vector<CoupledSweepRecord> coupled_trace;
  double t0 = 0, alpha = 0;    ///< metropolis: the initial temperature and the data weight used
  bool stopped_early = false;  ///< metropolis: the sweeps stopped before the limit
};

/// \brief Runs the request on the mesh (above). Throws UsageError for a request outside its
/// domain (unknown names, options of another method, absurd values), InputError for a mesh
/// the method cannot use.
SmoothOutcome run_smooth(const Mesh& mesh, const Topology& topology, const SmoothRequest& request);

/// \brief run_smooth with the topology handed over (denoise_consuming for the default): the
/// same outcome bit for bit in less memory; `mesh` comes back as it went in, `topology` empty.
SmoothOutcome run_smooth_consuming(Mesh& mesh, Topology&& topology, const SmoothRequest& request);

/// \brief run_smooth for the default (method auto) in blocks (mrfmesh/blocked.h): the same
/// outcome bit for bit, without the whole mesh's topology. UsageError for another method.
SmoothOutcome run_smooth_in_blocks(const Mesh& mesh, const SmoothRequest& request, const BlockedOptions& blocks,
                                   BlockedReport* report = nullptr);

/// \brief run_smooth_in_blocks from a binary PLY file to one (denoise_file_in_blocks): the
/// outcome without V and labels (the result is in `output`). UsageError for another method,
/// for --pin-boundary (its boundary needs the whole mesh's edges) and for a pin that does not
/// exist; InputError when the file cannot be run from (denoise_file_in_blocks).
SmoothOutcome run_smooth_file_in_blocks(const std::string& input, const std::string& output, const SmoothRequest& request,
                                        const BlockedOptions& blocks, BlockedReport* report = nullptr);

/// The pinned vertices of a request: `pin` (each checked to exist) and, with pin_boundary,
/// every boundary vertex.
std::vector<int> pinned_vertices(const std::vector<int>& pin, bool pin_boundary, const Mesh& mesh,
                                 const Topology& topology);

/// The names run_smooth accepts for `method`, `prior`, `proposal` and `sweep`.
const std::vector<std::string>& smooth_method_names();
const std::vector<std::string>& prior_names();
const std::vector<std::string>& proposal_names();
const std::vector<std::string>& sweep_names();

}  // namespace mrfmesh
