// The checks every reader of a YAML mapping makes on its keys, with one wording for the whole program.
// yaml-cpp keeps a repeated key (a lookup answers with the first), a key that is a list or a mapping
// and an unknown key without a word; which value a reader then sees is an accident, so each is refused
// with a message naming the file, the line and the field: `FILE:LINE: FIELD: what is wrong; expected ...`.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>
#include <vector>

namespace telegrasp::yaml {

/// How a message names what a node is: "a list", "a mapping", "a scalar" or "nothing" (null or absent).
const char* kind_of(const YAML::Node& node);

/// Where a node is, as messages name it: "FILE:LINE" (1-based), or FILE alone when the node has no mark.
std::string place(std::string_view file, const YAML::Node& node);

/// A field's dotted name below `parent` ("" at the top level): "operator" + "udp" is "operator.udp".
std::string child_field(std::string_view parent, std::string_view key);

/// The first problem with the keys of the mapping `map`, as one message, or "" when there is none:
/// - a key that is not a plain scalar: "FILE:LINE: FIELD: a key that is a list; expected a plain name"
/// - a key given twice: "FILE:LINE: FIELD.KEY: given twice (first at line N); expected each key once"
/// - when `known` is not empty, a key not in it: "FILE:LINE: FIELD: unknown key 'KEY'; expected one of: a, b"
/// `file` is the file as messages name it, `field` the mapping's dotted name ("" for the document,
/// which messages call "(top level)"). Keys are quoted with telegrasp::quoted / excerpt (printable,
/// short). A node that is not a mapping has no keys: "".
std::string key_problem(const YAML::Node& map, std::string_view file, std::string_view field, const std::vector<std::string>& known = {});

/// key_problem(), thrown as the reader's own error type (constructible from a std::string) when there is one.
template <class Error>
void check_keys(const YAML::Node& map, std::string_view file, std::string_view field, const std::vector<std::string>& known = {}) {
  if (std::string problem = key_problem(map, file, field, known); !problem.empty()) throw Error(problem);
}

}  // namespace telegrasp::yaml
