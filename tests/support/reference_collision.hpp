// The upstream collision meshes (../shared/reference/robots) as an FCL scene posed by the reference
// kinematics (reference_models.hpp): an independent code path to check the project's collision model
// against the real geometry. Slow (mesh–mesh); for tests only.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp::test {

class ReferenceCollision {
 public:
  /// robot: "robotiq_3f" or "schunk_svh"; shared: the ../shared directory. Throws when files are absent.
  ReferenceCollision(const std::string& robot, const std::filesystem::path& shared, const HandModel& model);
  ~ReferenceCollision();
  /// Poses the meshes for joint vector q of `model` (joint names shared with the reference).
  void set_joints(const Eigen::VectorXd& q);
  /// Do the meshes of links a and b (model link indices) intersect? false when either has no mesh.
  bool collide(int link_a, int link_b);
  bool has_mesh(int link) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace telegrasp::test
