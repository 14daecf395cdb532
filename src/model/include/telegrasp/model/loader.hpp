// Loading hand descriptions: a URDF (kinematics, limits, collision geometry) plus the project's
// actuation file (actuators, couplings, fingertips, modes). The schema is documented in
// robots/README.md. Every failure throws ModelError naming the file, the element and what was expected.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

struct LoadOptions {
  /// Overrides the actuation file's `urdf:` entry.
  std::optional<std::filesystem::path> urdf_path;
  /// For hands whose actuation file declares nominal_hand_length_m (the human hand): scale every
  /// length by hand_length / nominal. Rejected for hands that declare none.
  std::optional<double> hand_length;
  /// Load STL/DAE/OBJ collision meshes (assimp). Off: mesh shapes keep their path but no vertices.
  bool load_meshes = true;
  /// Extra directories searched for package://NAME/... URIs (besides ROS_PACKAGE_PATH and the
  /// URDF's ancestors).
  std::vector<std::filesystem::path> package_paths;
  /// Where the robot (a name or a path) came from, e.g. "--robot" or "config.yaml:3: hand": named in
  /// messages about that path itself (missing, a directory, not a regular file). Empty: the path alone.
  std::string source;
  /// The same for a separately given actuation file (e.g. "--actuation").
  std::string actuation_source;
};

/// Loads a hand from its actuation file.
HandModel load_hand(const std::filesystem::path& actuation_file, const LoadOptions& options = {});

/// The directory that holds the bundled hands: $TELEGRASP_ROBOTS_DIR if set; else, for an installed
/// program, <prefix>/share/telegrasp/robots beside its <prefix>/bin; else the source tree's robots/.
std::filesystem::path bundled_robots_dir();
/// Names of the bundled hands (sub-directories of bundled_robots_dir() with an actuation.yaml), sorted.
std::vector<std::string> bundled_robot_names();

/// Resolves what a user passes as --robot: a bundled name ("robotiq_3f"), a path to an actuation
/// file (*.yaml), or a path to a URDF whose actuation file is `actuation_file` if given, else
/// `<stem>.actuation.yaml` or `actuation.yaml` beside it.
HandModel load_robot(const std::string& robot, const std::optional<std::filesystem::path>& actuation_file, LoadOptions options = {});

/// One mesh of a file (an OBJ `o` group, an STL solid, a COLLADA geometry), in the file's frame.
struct MeshPart {
  std::string name;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};
/// The meshes of a file (assimp), each on its own, node transforms applied, times `scale`. Throws
/// ModelError when the file cannot be read, holds no triangles or has a non-finite vertex.
std::vector<MeshPart> load_mesh_parts(const std::filesystem::path& path, const Eigen::Vector3d& scale);

/// Loads the triangles of a mesh file (assimp), in the file's own units times `scale`.
/// Throws ModelError when the file cannot be read or holds no triangles.
void load_mesh_file(const std::filesystem::path& path, const Eigen::Vector3d& scale, std::vector<Eigen::Vector3d>& vertices,
                    std::vector<std::array<int, 3>>& triangles);

}  // namespace telegrasp
