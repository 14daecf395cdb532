// The complete check of a URDF's XML before urdfdom reads it (private to the loader). urdfdom logs and
// drops what it cannot parse (a <collision> with a NaN box size is left out of the link, the hand then
// has fewer collision pairs), accepts cycles and second parents that send a tree walk into unbounded
// recursion, and reads the first of duplicated elements. This check reads every element and attribute
// the loader uses, with the line it is on, and refuses the URDF with a ModelError naming
// file:line, the link or joint, the element, the attribute and the (quoted) bad value.
#pragma once

#include <map>
#include <string>

namespace tinyxml2 {
class XMLDocument;
}

namespace telegrasp::model_detail {

/// What the check found per link, to compare with what urdfdom kept.
struct UrdfLinkCounts {
  int line = 0;
  int collisions = 0;
  int visuals = 0;
  bool inertial = false;
};

struct UrdfSummary {
  std::map<std::string, UrdfLinkCounts> links;
  std::map<std::string, int> joint_lines;
  std::string root_link;
  /// The check replaced tab, CR or LF inside attribute values by spaces (XML attribute-value
  /// normalisation; urdfdom splits number lists at spaces only): hand urdfdom the printed document.
  bool normalized = false;
};

/// Checks the document (its root element must be <robot>): every number finite and with the right count,
/// sizes positive, required attributes present, names unique, at most one of each single element, joint
/// types supported, links of joints existing and forming one tree (no cycle, one parent per link, one root).
/// Throws ModelError naming `file`, the line and the field.
UrdfSummary check_urdf(tinyxml2::XMLDocument& doc, const std::string& file);

}  // namespace telegrasp::model_detail
