// The upstream reference descriptions in ../shared/reference/robots, expanded from their xacro files and
// parsed with urdfdom, with an independent forward kinematics (Eigen::Isometry3d along urdfdom's tree) so
// tests can compare the project's own models against them.
#pragma once

#include <urdf_model/model.h>
#include <urdf_world/types.h>
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <string>

namespace telegrasp::test {

/// Robotiq 3F articulated description (ros-industrial/robotiq), prefix "".
urdf::ModelInterfaceSharedPtr reference_robotiq(const std::filesystem::path& shared);
/// Schunk SVH right hand (schunk_svh_ros_driver ros2), name "right_hand", side +1.
urdf::ModelInterfaceSharedPtr reference_svh(const std::filesystem::path& shared);

/// Poses of every link relative to `root_link` for joint values by name (missing joints are 0).
std::map<std::string, Eigen::Isometry3d> reference_fk(const urdf::ModelInterface& model, const std::string& root_link,
                                                      const std::map<std::string, double>& q);

}  // namespace telegrasp::test
