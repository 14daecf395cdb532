#include "telegrasp/yaml/keys.hpp"

#include <algorithm>
#include <unordered_map>

#include "telegrasp/util/excerpt.hpp"

namespace telegrasp::yaml {

const char* kind_of(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

std::string place(std::string_view file, const YAML::Node& node) {
  std::string out(file);
  if (node.IsDefined() && node.Mark().line >= 0) {
    out += ':';  // not ":" + std::to_string(): GCC 12 warns of an overlap there (-Wrestrict, a false positive)
    out += std::to_string(node.Mark().line + 1);
  }
  return out;
}

std::string child_field(std::string_view parent, std::string_view key) {
  std::string out(parent);
  if (!out.empty()) out += ".";
  out += excerpt(key);
  return out;
}

std::string key_problem(const YAML::Node& map, std::string_view file, std::string_view field, const std::vector<std::string>& known) {
  if (!map.IsMap()) return "";
  const std::string shown_field = field.empty() ? std::string("(top level)") : std::string(field);
  auto names = [&] {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + excerpt(k);
    return list;
  };
  std::unordered_map<std::string, int> first_line;
  for (const auto& kv : map) {
    const YAML::Node& key = kv.first;
    if (!key.IsScalar())
      return place(file, key) + ": " + shown_field + ": a key that is " + kind_of(key) + "; expected a plain name" +
             (known.empty() ? std::string() : " (one of: " + names() + ")");
    const std::string& name = key.Scalar();
    const auto [it, fresh] = first_line.emplace(name, key.Mark().line + 1);
    if (!fresh)
      return place(file, key) + ": " + child_field(field, name) + ": given twice (first at line " + std::to_string(it->second) +
             "); expected each key once";
    if (!known.empty() && std::find(known.begin(), known.end(), name) == known.end())
      return place(file, key) + ": " + shown_field + ": unknown key " + quoted(name) + "; expected one of: " + names();
  }
  return "";
}

}  // namespace telegrasp::yaml
