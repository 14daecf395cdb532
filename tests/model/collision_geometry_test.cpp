// The bundled collision primitives cover the upstream collision meshes (every vertex inside), and not by
// much: the volume ratio per link is recorded and bounded. Meshes load through the project's assimp path.
#include <gtest/gtest.h>

#include <urdf_model/model.h>
#include <cmath>

#include "support/reference_models.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp {
namespace {
namespace fs = std::filesystem;

/// Signed distance from p (in the link frame) to a primitive: ≤ 0 inside.
double signed_distance(const CollisionShape& s, const Eigen::Vector3d& p_L) {
  const Eigen::Vector3d p = s.X_LS.inverse() * p_L;
  switch (s.kind) {
    case CollisionShape::Kind::kSphere: return p.norm() - s.radius;
    case CollisionShape::Kind::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * s.box_size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case CollisionShape::Kind::kCapsule: {
      const double z = std::clamp(p.z(), -0.5 * s.length, 0.5 * s.length);
      return (p - Eigen::Vector3d(0, 0, z)).norm() - s.radius;
    }
    case CollisionShape::Kind::kCylinder: {
      const double radial = std::hypot(p.x(), p.y()) - s.radius;
      const double axial = std::abs(p.z()) - 0.5 * s.length;
      return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) + std::min(std::max(radial, axial), 0.0);
    }
    case CollisionShape::Kind::kMesh: return INFINITY;
  }
  return INFINITY;
}

double volume(const CollisionShape& s) {
  switch (s.kind) {
    case CollisionShape::Kind::kSphere: return 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
    case CollisionShape::Kind::kBox: return s.box_size.prod();
    case CollisionShape::Kind::kCapsule: return M_PI * s.radius * s.radius * s.length + 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
    case CollisionShape::Kind::kCylinder: return M_PI * s.radius * s.radius * s.length;
    case CollisionShape::Kind::kMesh: return 0.0;
  }
  return 0.0;
}

void check_coverage(const HandModel& m, const urdf::ModelInterface& ref, const fs::path& package_root, const std::string& package) {
  int links_checked = 0;
  for (size_t li = 0; li < m.links.size(); ++li) {
    const auto link = ref.getLink(m.links[li].name);
    if (!link || link->collision_array.empty()) continue;
    std::vector<const CollisionShape*> prims;
    double prim_volume = 0.0;
    for (const auto& s : m.collision)
      if (s.link == static_cast<int>(li)) {
        prims.push_back(&s);
        prim_volume += volume(s);
      }
    ASSERT_FALSE(prims.empty()) << m.links[li].name << " has an upstream mesh but no primitive";
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    double worst = -INFINITY;
    size_t vertices = 0;
    for (const auto& col : link->collision_array) {
      const auto* mesh = dynamic_cast<const urdf::Mesh*>(col->geometry.get());
      ASSERT_TRUE(mesh);
      std::string rel = mesh->filename.substr(std::string("package://").size() + package.size() + 1);
      std::vector<Eigen::Vector3d> v;
      std::vector<std::array<int, 3>> t;
      load_mesh_file(package_root / rel, Eigen::Vector3d(mesh->scale.x, mesh->scale.y, mesh->scale.z), v, t);
      const auto& o = col->origin;
      Pose X_LM;
      X_LM.R = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).toRotationMatrix();
      X_LM.p = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
      for (const auto& p_M : v) {
        const Eigen::Vector3d p_L = X_LM * p_M;
        double d = INFINITY;
        for (const auto* s : prims) d = std::min(d, signed_distance(*s, p_L));
        worst = std::max(worst, d);
        lo = lo.cwiseMin(p_L);
        hi = hi.cwiseMax(p_L);
        ++vertices;
      }
    }
    EXPECT_LE(worst, 0.0) << m.links[li].name << ": a mesh vertex lies " << worst * 1e3 << " mm outside the primitives";
    // Not by much: the primitives' volume stays within the mesh's bounding box volume times 1.6.
    const double box_volume = (hi - lo).prod();
    EXPECT_LT(prim_volume, 1.6 * box_volume) << m.links[li].name;
    ::testing::Test::RecordProperty(m.links[li].name + "_volume_over_aabb", std::to_string(prim_volume / box_volume));
    ++links_checked;
    (void)vertices;
  }
  EXPECT_GT(links_checked, 4);
}

TEST(CollisionGeometry, RobotiqPrimitivesCoverTheUpstreamMeshes) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto ref = test::reference_robotiq(shared);
  check_coverage(test::bundled("robotiq_3f"), *ref, shared / "reference/robots/ros-industrial_robotiq/robotiq_3f_gripper_visualization",
                 "robotiq_3f_gripper_visualization");
}

TEST(CollisionGeometry, SvhPrimitivesCoverTheUpstreamMeshes) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto ref = test::reference_svh(shared);
  check_coverage(test::bundled("schunk_svh"), *ref,
                 shared / "reference/robots/SCHUNK-SE-Co-KG_schunk_svh_ros_driver/schunk_svh_description", "schunk_svh_description");
}

// The fingertip pad normals face the grasp: part-closed in basic mode, finger A's pad looks toward B and C.
TEST(CollisionGeometry, RobotiqPadNormalsFaceTheOpposingFingers) {
  const HandModel m = test::bundled("robotiq_3f");
  KinematicsData d(m);
  Eigen::VectorXd a = m.modes[m.find_mode("basic")].ready;
  a.head<3>().setConstant(60);  // before the fingertips pass each other
  update_kinematics(m, a, d);
  const int A = m.find_fingertip("finger_a"), B = m.find_fingertip("finger_b");
  const Eigen::Vector3d n_A = d.X_BL[m.fingertips[A].link].R * m.fingertips[A].n_L;
  const Eigen::Vector3d n_B = d.X_BL[m.fingertips[B].link].R * m.fingertips[B].n_L;
  EXPECT_GT(n_A.dot((d.p_BF[B] - d.p_BF[A]).normalized()), 0.7);
  EXPECT_GT(n_B.dot((d.p_BF[A] - d.p_BF[B]).normalized()), 0.7);
}

TEST(CollisionGeometry, EveryBundledLinkWithAMeshUpstreamHasPrimitives) {
  for (const char* name : {"robotiq_3f", "schunk_svh", "human_hand", "haptic_3f"}) {
    const HandModel m = test::bundled(name);
    for (const auto& s : m.collision) {
      EXPECT_NE(s.kind, CollisionShape::Kind::kMesh) << name;
      EXPECT_GT(volume(s), 0.0) << name;
    }
  }
}

}  // namespace
}  // namespace telegrasp
