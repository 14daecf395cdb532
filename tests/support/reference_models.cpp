#include "support/reference_models.hpp"

#include <urdf_parser/urdf_parser.h>
#include <functional>
#include <stdexcept>

#include "support/mini_xacro.hpp"

namespace telegrasp::test {
namespace fs = std::filesystem;

namespace {
urdf::ModelInterfaceSharedPtr parse(const std::string& xml, const char* what) {
  auto m = urdf::parseURDF(xml);
  if (!m) throw std::runtime_error(std::string("urdfdom could not parse the expanded ") + what);
  return m;
}

Eigen::Isometry3d iso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}
}  // namespace

urdf::ModelInterfaceSharedPtr reference_robotiq(const fs::path& shared) {
  const fs::path pkg = shared / "reference/robots/ros-industrial_robotiq/robotiq_3f_gripper_visualization";
  XacroOptions opt;
  opt.packages["robotiq_3f_gripper_visualization"] = pkg.string();
  return parse(expand_xacro_file((pkg / "cfg/robotiq-3f-gripper_articulated.xacro").string(), opt), "Robotiq xacro");
}

urdf::ModelInterfaceSharedPtr reference_svh(const fs::path& shared) {
  const fs::path pkg = shared / "reference/robots/SCHUNK-SE-Co-KG_schunk_svh_ros_driver/schunk_svh_description";
  XacroOptions opt;
  opt.packages["schunk_svh_description"] = pkg.string();
  const std::string wrapper = R"(<robot name="svh" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="$(find schunk_svh_description)/urdf/svh.urdf.xacro"/>
  <link name="base_link"/>
  <xacro:svh parent="base_link" name="right_hand" side="1"><origin xyz="0 0 0" rpy="0 0 0"/></xacro:svh>
</robot>)";
  return parse(expand_xacro_string(wrapper, (pkg / "urdf").string(), opt), "SVH xacro");
}

std::map<std::string, Eigen::Isometry3d> reference_fk(const urdf::ModelInterface& model, const std::string& root_link,
                                                      const std::map<std::string, double>& q) {
  std::map<std::string, Eigen::Isometry3d> out;
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> walk = [&](const urdf::LinkConstSharedPtr& link,
                                                                                            const Eigen::Isometry3d& X) {
    out[link->name] = X;
    for (const auto& j : link->child_joints) {
      const auto it = q.find(j->name);
      const double v = it == q.end() ? 0.0 : it->second;
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
      if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS)
        M.linear() = Eigen::AngleAxisd(v, axis.normalized()).toRotationMatrix();
      else if (j->type == urdf::Joint::PRISMATIC) M.translation() = v * axis;
      walk(model.getLink(j->child_link_name), X * iso(j->parent_to_joint_origin_transform) * M);
    }
  };
  const auto root = model.getLink(root_link);
  if (!root) throw std::runtime_error("reference model has no link " + root_link);
  walk(root, Eigen::Isometry3d::Identity());
  return out;
}

}  // namespace telegrasp::test
