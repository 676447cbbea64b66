#include "mrfmesh/presets.h"

#include "mrfmesh/errors.h"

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

std::vector<std::pair<std::string, PresetValue>> preset_settings(const std::string& name, const std::set<std::string>& given) {
  const auto found = smooth_presets().find(name);
  if (found == smooth_presets().end()) {
    std::string names;
    for (const std::string& n : smooth_preset_names()) names += (names.empty() ? "" : ", ") + n;
    throw UsageError("unknown preset " + name + " (presets: " + names + ")");
  }
  const SmoothPreset& p = found->second;
  std::vector<std::pair<std::string, PresetValue>> out;
  const auto set = [&](const char* option, PresetValue value) {
    if (!given.count(option)) out.emplace_back(option, std::move(value));
  };
  set("prior", p.prior);
  if (!given.count("alpha")) {
    out.emplace_back("alpha", p.alpha);
    if (p.auto_alpha) out.emplace_back("auto_alpha", true);
  }
  set("sigma_n", p.sigma_n);
  set("sigma_t", p.sigma_t);
  set("iterations", p.iterations);
  if (!given.count("t0") && !given.count("p0")) out.emplace_back("t0", 0.0);  // T_V = 0 in every caption
  set("k", 1.0);
  set("phi0", p.phi0_deg);
  set("edges", p.edges);
  set("edge_phi0", p.edge_phi0_deg);
  set("theta0", p.theta0_deg);
  set("beta", p.beta);
  set("edge_temperature", p.edge_temperature);
  set("edge_k", p.edge_k);
  return out;
}

}  // namespace mrfmesh
