#pragma once
// Parameter sets of the thesis's figures for `mrfmesh smooth --preset` and the Python
// module's smooth(preset=...): the captions of Figs. 11.5-11.9.
//
// Where a caption is silent: 100 sweeps (11.6, 11.7, 11.8: "100 iterations"; 11.5 likewise),
// T_V = 0 and the steps of 11.5 for 11.8 and 11.9, alpha by the 7.5 rule (auto_alpha) for 11.8
// and 11.9, and the first of the thresholds the figures sweep (11.8: phi_0 85 of 85/95/105/115;
// 11.9: 65 of 65/75/85); give --edge-phi0 / --phi0 for the others. The noise of the figure is
// not part of the preset. Every preset also sets T_V = 0 (t0) and k = 1 unless given.

#include <map>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace mrfmesh {

/// Option values of one preset, in the units of the command line (degrees).
struct SmoothPreset {
  std::string prior;
  double alpha;  ///< ignored when auto_alpha
  bool auto_alpha;
  double sigma_n, sigma_t;
  int iterations;
  std::string edges;  ///< "none": pure vertex process
  double edge_phi0_deg, theta0_deg, beta, edge_temperature, edge_k;
  double phi0_deg;  ///< vertex: the thresholded prior's phi_0
};

/// Every preset by name ("thesis-11.5" ... "thesis-11.9").
const std::map<std::string, SmoothPreset>& smooth_presets();

/// The names of smooth_presets(), sorted.
std::vector<std::string> smooth_preset_names();

/// A value a preset sets: a number, a flag or a name.
using PresetValue = std::variant<double, int, bool, std::string>;

/// \brief What preset `name` sets, as (option, value) pairs, for every option not in `given`:
/// the one place of the rules for both front ends. Options are named as the Python keywords
/// (the CLI's --sigma-n is sigma_n), angles in degrees. Beyond the table: alpha brings
/// auto_alpha = true where the preset uses the 7.5 rule; t0 = 0 unless t0 or p0 is given;
/// k = 1 unless given. Throws UsageError for an unknown preset.
std::vector<std::pair<std::string, PresetValue>> preset_settings(const std::string& name, const std::set<std::string>& given);

}  // namespace mrfmesh
