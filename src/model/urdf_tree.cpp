// The URDF half of the hand loader: the checked URDF (urdf_file.hpp) → the kinematic tree in
// topological order, collision shapes (primitives and meshes, package:// resolved) and inertials.
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "loader_detail.hpp"
#include "telegrasp/model/urdf_file.hpp"

namespace telegrasp::model_detail {
namespace fs = std::filesystem;
namespace {

// ---------------------------------------------------------------------------------------------
// package:// resolution

fs::path resolve_mesh_uri(const std::string& uri, const fs::path& urdf_dir, const std::vector<fs::path>& extra) {
  const std::string pkg_prefix = "package://";
  const std::string file_prefix = "file://";
  if (uri.rfind(file_prefix, 0) == 0) return fs::path(uri.substr(file_prefix.size()));
  if (uri.rfind(pkg_prefix, 0) == 0) {
    const std::string rest = uri.substr(pkg_prefix.size());
    const auto slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    const std::string rel = slash == std::string::npos ? "" : rest.substr(slash + 1);
    std::vector<fs::path> roots = extra;
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream ss(env);
      for (std::string item; std::getline(ss, item, ':');)
        if (!item.empty()) roots.emplace_back(item);
    }
    // error_code forms: a path the file system refuses (too long) is "not found", not an exception.
    std::error_code ec;
    auto exists = [&](const fs::path& f) { return fs::exists(f, ec); };
    for (const auto& root : roots) {
      if (exists(root / pkg / rel)) return root / pkg / rel;
      if (root.filename() == pkg && exists(root / rel)) return root / rel;
    }
    // Walk up from the URDF: a directory named like the package, or a sibling of an ancestor.
    for (fs::path dir = fs::absolute(urdf_dir, ec); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == pkg && exists(dir / rel)) return dir / rel;
      if (exists(dir / pkg / rel)) return dir / pkg / rel;
      if (dir == dir.parent_path()) break;
    }
    return {};
  }
  fs::path p(uri);
  return p.is_absolute() ? p : urdf_dir / p;
}

Pose pose_from_urdf(const urdf::Pose& pose, double scale) {
  Pose X;
  const auto& r = pose.rotation;
  X.R = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.p = scale * Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// ---------------------------------------------------------------------------------------------
// URDF → kinematic tree

}  // namespace

void load_urdf_tree(std::string xml, const fs::path& urdf_path, const LoadOptions& options, double scale, HandModel& model) {
  const std::string file = shown(urdf_path);
  const CheckedUrdf checked = parse_checked_urdf(std::move(xml), file);
  const urdf::ModelInterfaceSharedPtr& urdf_model = checked.model;
  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();  // the file's one root (checked)

  const fs::path urdf_dir = urdf_path.parent_path();
  auto link_line = [&](const std::string& name) { return file + ":" + std::to_string(checked.link_lines.at(name)); };
  auto joint_line = [&](const std::string& name) { return file + ":" + std::to_string(checked.joint_lines.at(name)); };
  // Depth-first over the tree with an explicit stack (a long chain needs no deeper call stack);
  // urdfdom's child lists are in joint-name order, so the order is deterministic. The DFS pushes a
  // link right after its parent joint, so links[i + 1] has parent joint i.
  struct Pending {
    urdf::LinkConstSharedPtr link;
    int parent_link;
    urdf::JointConstSharedPtr joint;  // null for the root
  };
  std::vector<Pending> stack{{root, -1, nullptr}};
  std::set<std::string> visited;
  while (!stack.empty()) {
    const Pending item = stack.back();
    stack.pop_back();
    const urdf::LinkConstSharedPtr link = item.link;
    if (!link || !visited.insert(link->name).second)
      fail(file + ": the joints do not form a tree (link " + q(link ? link->name : "?") + " reached twice); expected a tree");
    int parent_joint = -1;
    if (item.joint) {
      const auto& child_joint = item.joint;
      Joint j;
      j.name = child_joint->name;
      j.parent_link = item.parent_link;
      j.X_PJ = pose_from_urdf(child_joint->parent_to_joint_origin_transform, scale);
      const std::string ctx = joint_line(j.name) + ": joint " + q(j.name);
      switch (child_joint->type) {
        case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
        case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
        default: fail(ctx + ": unsupported type; expected revolute, continuous, prismatic or fixed");
      }
      if (j.movable()) {
        const auto& a = child_joint->axis;
        Eigen::Vector3d axis(a.x, a.y, a.z);
        if (!(axis.norm() > 1e-9) || !axis.allFinite()) fail(ctx + " <axis>: expected a non-zero direction");
        j.axis_J = axis.normalized();
        for (int k = 0; k < 3; ++k) {
          Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
          if ((j.axis_J - e).norm() < 1e-12) {
            j.axis_index = k;
            j.axis_sign = 1.0;
          }
          if ((j.axis_J + e).norm() < 1e-12) {
            j.axis_index = k;
            j.axis_sign = -1.0;
          }
        }
        if (j.type == JointType::kContinuous) {
          j.lower = -INFINITY;
          j.upper = INFINITY;
        } else {
          if (!child_joint->limits)
            fail(ctx + ": missing <limit>; expected lower and upper for a " + (j.type == JointType::kPrismatic ? "prismatic" : "revolute") +
                 " joint");
          const double lin = j.type == JointType::kPrismatic ? scale : 1.0;
          j.lower = lin * child_joint->limits->lower;
          j.upper = lin * child_joint->limits->upper;
          if (!(j.lower <= j.upper)) fail(ctx + " <limit>: expected lower <= upper");
        }
        if (child_joint->limits) {
          j.max_velocity = child_joint->limits->velocity;
          j.max_effort = child_joint->limits->effort;
        }
      }
      parent_joint = static_cast<int>(model.joints.size());
      model.joints.push_back(j);
    }

    const int li = static_cast<int>(model.links.size());
    model.links.push_back({link->name, parent_joint, item.parent_link, {}});
    const std::string lctx = link_line(link->name) + ": link " + q(link->name);
    if (link->inertial) {
      const double mass = link->inertial->mass;
      const auto& c = link->inertial->origin.position;
      if (!std::isfinite(mass) || mass < 0) fail(lctx + " <inertial><mass>: expected a finite value >= 0 kg");
      if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) fail(lctx + " <inertial><origin>: expected finite xyz");
      model.links.back().inertia.mass_kg = mass;
      model.links.back().inertia.com_L = scale * Eigen::Vector3d(c.x, c.y, c.z);
    }

    for (const auto& col : link->collision_array) {
      if (!col || !col->geometry) fail(lctx + " <collision>: no geometry read; expected a <box>, <sphere>, <cylinder> or <mesh>");
      CollisionShape s;
      s.link = li;
      s.X_LS = pose_from_urdf(col->origin, scale);
      const std::string ctx = lctx + " <collision>";
      switch (col->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto* b = dynamic_cast<const urdf::Box*>(col->geometry.get());
          s.kind = CollisionShape::Kind::kBox;
          s.box_size = scale * Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
          if (!(s.box_size.minCoeff() > 0) || !s.box_size.allFinite()) fail(ctx + " <box size>: expected three positive lengths");
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto* b = dynamic_cast<const urdf::Sphere*>(col->geometry.get());
          s.kind = CollisionShape::Kind::kSphere;
          s.radius = scale * b->radius;
          if (!(s.radius > 0) || !std::isfinite(s.radius)) fail(ctx + " <sphere radius>: expected a positive radius");
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto* b = dynamic_cast<const urdf::Cylinder*>(col->geometry.get());
          // Convention (robots/README.md): a cylinder in a <collision name="capsule..."> is the straight
          // part of a capsule with hemispherical caps of the same radius.
          s.kind = col->name.rfind("capsule", 0) == 0 ? CollisionShape::Kind::kCapsule : CollisionShape::Kind::kCylinder;
          s.radius = scale * b->radius;
          s.length = scale * b->length;
          if (!(s.radius > 0) || !(s.length >= 0) || !std::isfinite(s.radius) || !std::isfinite(s.length))
            fail(ctx + " <cylinder>: expected radius > 0 and length >= 0");
          break;
        }
        case urdf::Geometry::MESH: {
          const auto* m = dynamic_cast<const urdf::Mesh*>(col->geometry.get());
          s.kind = CollisionShape::Kind::kMesh;
          s.mesh_uri = m->filename;
          s.mesh_path = resolve_mesh_uri(m->filename, urdf_dir, options.package_paths);
          if (options.load_meshes) {
            const std::string mctx = ctx + " <mesh filename=" + q(m->filename) + ">";
            std::error_code ec;
            if (s.mesh_path.empty() || !fs::exists(s.mesh_path, ec))
              fail(mctx + ": file not found" +
                   (s.mesh_path.empty() ? std::string(" (package not found; pass its parent directory as a package path)")
                                        : " (looked at " + q(s.mesh_path.string()) + ")"));
            if (!fs::is_regular_file(s.mesh_path, ec))
              fail(mctx + ": " + q(s.mesh_path.string()) + " is not a regular file; expected a mesh file");
            const Eigen::Vector3d mesh_scale = scale * Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z);
            try {
              load_mesh_file(s.mesh_path, mesh_scale, s.vertices_S, s.triangles);
            } catch (const ModelError& e) {
              fail(mctx + ": " + e.what());
            }
          }
          break;
        }
      }
      model.collision.push_back(std::move(s));
    }

    // Children in reverse so the first (in joint-name order) is taken first.
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      const auto child_link = urdf_model->getLink((*it)->child_link_name);
      stack.push_back({child_link, li, *it});
    }
  }
  // The DFS pushes a link after its parent joint, so links[i + 1] has parent joint i as documented.
  for (size_t i = 1; i < model.links.size(); ++i) {
    if (model.links[i].parent_joint != static_cast<int>(i - 1)) fail("internal: link/joint ordering");
    model.joints[i - 1].child_link = static_cast<int>(i);
  }
  for (auto& j : model.joints) {
    if (j.movable()) {
      j.q_index = static_cast<int>(model.q_joint.size());
      model.q_joint.push_back(static_cast<int>(&j - model.joints.data()));
    }
  }
}

}  // namespace telegrasp::model_detail
