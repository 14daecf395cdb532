// What the hand loader's two halves share: the actuation file's reader (loader.cpp) and the URDF's
// kinematic tree and collision geometry (urdf_tree.cpp). Private to src/model.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp::model_detail {

[[noreturn]] inline void fail(const std::string& message) { throw ModelError(message); }

/// An excerpt of a value in quotes (telegrasp::quoted, named so that std::quoted is not found by ADL).
inline std::string q(std::string_view v) { return telegrasp::quoted(v); }

/// A file the loader has opened, as messages name it: printable (a newline in a file name must not
/// split the one error line), not cut (an existing path is at most PATH_MAX long).
inline std::string shown(const std::filesystem::path& p) { return excerpt(p.string(), 4096); }

/// The URDF's text (read from urdf_path) → model.links, joints, collision shapes and inertials, checked
/// whole first (urdf_file.hpp); lengths times scale. Throws ModelError naming file:line and field.
void load_urdf_tree(std::string xml, const std::filesystem::path& urdf_path, const LoadOptions& options, double scale, HandModel& model);

}  // namespace telegrasp::model_detail
