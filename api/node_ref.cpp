#include "api/node_ref.hpp"

#include "api/validate.hpp"

namespace scole::api {

int resolve_node_ref(const json& ref, const std::string& path, const Structure& s) {
  const long n = static_cast<long>(s.nodes.size());
  if (ref.is_number_integer()) {
    const long k = ref.get<long>();
    if (k < 0 || k >= n) throw invalid_field(path, "node index out of range 0.." + std::to_string(n - 1));
    return static_cast<int>(k);
  }
  if (ref.is_string()) {
    const auto it = s.node_tags.find(ref.get<std::string>());
    if (it != s.node_tags.end()) return it->second;
    std::string known;
    for (const auto& [name, index] : s.node_tags) known += (known.empty() ? "" : ", ") + name;
    throw invalid_field(path, "unknown node name (known: " + (known.empty() ? std::string("none") : known) + ")");
  }
  throw invalid_field(path, "must be a node index (integer) or a node name (string)");
}

json node_ref_schema() {
  return {{"description", "a node: its index in nodes, or a name from node_names"},
          {"oneOf", json::array({{{"type", "integer"}, {"minimum", 0}}, {{"type", "string"}}})}};
}

}  // namespace scole::api
