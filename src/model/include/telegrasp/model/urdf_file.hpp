// A URDF read as the hand loader reads it, for every caller of urdfdom (the loader's hands and the
// simulator's object files): the document's XML is checked element by element first (every number
// finite, with the right count and in its range, sizes positive, required attributes present, names
// unique, links forming one tree), then urdfdom reads it with its log captured, and what urdfdom kept
// is compared with what the file holds. Every refusal is a ModelError naming file:line, the link or
// joint, the element and attribute, and a short quoted excerpt of the bad value (issue 22). urdfdom's
// types stay out of this header: a caller that walks the model includes <urdf_model/model.h> itself.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace urdf {
class ModelInterface;
}

namespace telegrasp {

struct CheckedUrdf {
  /// urdfdom's reading of the checked document: every link, joint, shape and inertial of the file.
  std::shared_ptr<urdf::ModelInterface> model;
  /// The line of each link's and joint's element, by name (for messages about them).
  std::map<std::string, int> link_lines;
  std::map<std::string, int> joint_lines;
  /// The one link that is no joint's child.
  std::string root_link;
};

/// Checks `xml` (the text of a URDF; `file` is how messages name it) and reads it with urdfdom.
/// Throws ModelError on anything the check or urdfdom refuses.
CheckedUrdf parse_checked_urdf(std::string xml, const std::string& file);

/// Reads the regular file `path` and parse_checked_urdf's it; `file` is how messages name it.
CheckedUrdf read_checked_urdf(const std::filesystem::path& path, const std::string& file);

}  // namespace telegrasp
