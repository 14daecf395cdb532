#include "support/reference_collision.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <Eigen/Geometry>
#include <map>
#include <stdexcept>

#include "fcl_geometry.hpp"  // src/collision's private FCL geometry factory (meshes as BVHs)
#include "support/reference_models.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp::test {

struct ReferenceCollision::Impl {
  const HandModel* model = nullptr;
  urdf::ModelInterfaceSharedPtr ref;
  std::string root;
  // Per model link: the link's meshes in the link frame.
  std::map<int, std::vector<std::unique_ptr<fcl::CollisionObjectd>>> objects;
  std::map<int, std::vector<Eigen::Isometry3d>> X_LM;
};

ReferenceCollision::ReferenceCollision(const std::string& robot, const std::filesystem::path& shared, const HandModel& model)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.model = &model;
  std::filesystem::path package_root;
  std::string package;
  if (robot == "robotiq_3f") {
    I.ref = reference_robotiq(shared);
    package_root = shared / "reference/robots/ros-industrial_robotiq/robotiq_3f_gripper_visualization";
    package = "robotiq_3f_gripper_visualization";
  } else if (robot == "schunk_svh") {
    I.ref = reference_svh(shared);
    package_root = shared / "reference/robots/SCHUNK-SE-Co-KG_schunk_svh_ros_driver/schunk_svh_description";
    package = "schunk_svh_description";
  } else {
    throw std::invalid_argument("ReferenceCollision: no reference for " + robot);
  }
  I.root = model.base_link();
  for (size_t li = 0; li < model.links.size(); ++li) {
    const auto link = I.ref->getLink(model.links[li].name);
    if (!link) continue;
    for (const auto& col : link->collision_array) {
      const auto* mesh = dynamic_cast<const urdf::Mesh*>(col->geometry.get());
      if (!mesh) continue;
      const std::string rel = mesh->filename.substr(std::string("package://").size() + package.size() + 1);
      std::vector<Eigen::Vector3d> v;
      std::vector<std::array<int, 3>> t;
      load_mesh_file(package_root / rel, Eigen::Vector3d(mesh->scale.x, mesh->scale.y, mesh->scale.z), v, t);
      I.objects[static_cast<int>(li)].push_back(std::make_unique<fcl::CollisionObjectd>(make_fcl_mesh(v, t)));
      const auto& o = col->origin;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).toRotationMatrix();
      X.translation() = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
      I.X_LM[static_cast<int>(li)].push_back(X);
    }
  }
}

ReferenceCollision::~ReferenceCollision() = default;

bool ReferenceCollision::has_mesh(int link) const { return impl_->objects.count(link) > 0; }

void ReferenceCollision::set_joints(const Eigen::VectorXd& q) {
  Impl& I = *impl_;
  const HandModel& m = *I.model;
  std::map<std::string, double> named;
  for (int i = 0; i < m.num_q(); ++i) named[m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(i)])].name] = q[i];
  const auto poses = reference_fk(*I.ref, I.root, named);
  for (auto& [li, objs] : I.objects) {
    const Eigen::Isometry3d& X_BL = poses.at(m.links[static_cast<size_t>(li)].name);
    for (size_t k = 0; k < objs.size(); ++k) {
      const Eigen::Isometry3d X = X_BL * I.X_LM[li][k];
      objs[k]->setTransform(fcl::Transform3d(X.matrix()));
      objs[k]->computeAABB();
    }
  }
}

bool ReferenceCollision::collide(int a, int b) {
  Impl& I = *impl_;
  if (!has_mesh(a) || !has_mesh(b)) return false;
  for (auto& oa : I.objects[a])
    for (auto& ob : I.objects[b]) {
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(oa.get(), ob.get(), req, res) > 0) return true;
    }
  return false;
}

}  // namespace telegrasp::test
