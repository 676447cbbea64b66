// Per-element properties of mesh files (attributes.h).
#include "mrfmesh/attributes.h"

namespace mrfmesh {

int Attribute::size() const {
  return is_list() ? static_cast<int>(offsets.size()) - 1 : static_cast<int>(values.size());
}

Attribute reindexed(const Attribute& a, const std::vector<int>& source) {
  Attribute out;
  out.name = a.name;
  out.type = a.type;
  out.count_type = a.count_type;
  if (!a.is_list()) {
    out.values.reserve(source.size());
    for (int s : source) out.values.push_back(a.values[static_cast<size_t>(s)]);
    return out;
  }
  out.offsets.reserve(source.size() + 1);
  out.offsets.push_back(0);
  for (int s : source) {
    out.values.insert(out.values.end(), a.values.begin() + a.offsets[s], a.values.begin() + a.offsets[s + 1]);
    out.offsets.push_back(static_cast<int>(out.values.size()));
  }
  return out;
}

bool is_normal_component(const std::string& name) { return name == "nx" || name == "ny" || name == "nz"; }

}  // namespace mrfmesh
