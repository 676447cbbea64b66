#include "mrfmesh/presets.h"

namespace mrfmesh {

const std::map<std::string, SmoothPreset>& smooth_presets() {
  static const std::map<std::string, SmoothPreset> p{
      // prior      alpha  auto   sN    sT    it   edges     phi0 th0 beta TE    kE  prior-phi0
      {"thesis-11.5", {"quadratic", 0.5, false, 0.1, 0.05, 100, "linear", 60, 90, 0.5, 0.05, 1, 60}},
      {"thesis-11.6", {"quadratic", 0.1, false, 0.05, 0.02, 100, "linear", 80, 90, 0.5, 0.05, 1, 60}},
      {"thesis-11.7", {"quadratic", 0.2, false, 0.05, 0.02, 100, "linear", 70, 90, 0.5, 0.05, 1, 60}},
      {"thesis-11.8", {"quadratic", 0.5, true, 0.1, 0.05, 100, "linear", 85, 90, 0.5, 0.05, 1, 60}},
      {"thesis-11.9", {"thresholded", 0.5, true, 0.1, 0.05, 300, "none", 60, 90, 0.5, 0.05, 1, 65}},
  };
  return p;
}

std::vector<std::string> smooth_preset_names() {
  std::vector<std::string> names;
  for (const auto& [name, preset] : smooth_presets()) names.push_back(name);
  return names;
}

}  // namespace mrfmesh
