#include "telegrasp/sim/object_file.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "telegrasp/model/loader.hpp"
#include "telegrasp/model/urdf_file.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp {

namespace {

Pose to_pose(const urdf::Pose& p) {
  Pose X;
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  X.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.p = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

std::string lower_ext(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

void add_mesh_pieces(const std::filesystem::path& file, const Eigen::Vector3d& scale, const Pose& X_OM, SimObject& out) {
  if (!std::filesystem::exists(file)) throw ModelError(file.string() + ": no such mesh file");
  for (MeshPart& part : load_mesh_parts(file, scale)) {
    if (part.vertices.size() < 4) continue;  // a degenerate part has no volume to collide with
    CollisionShape s;
    s.kind = CollisionShape::Kind::kMesh;
    s.X_LS = X_OM;
    s.vertices_S = std::move(part.vertices);
    s.triangles = std::move(part.triangles);
    out.pieces.push_back(std::move(s));
  }
}

}  // namespace

SimObject load_object_file(const std::filesystem::path& path, std::optional<double> mass_kg) {
  const std::string file = excerpt(path.string(), 4096);  // printable: a newline in a path must not split the line
  if (mass_kg && !(*mass_kg >= 0.0 && std::isfinite(*mass_kg))) throw ModelError(file + ": mass override: expected a finite value >= 0 kg");
  if (!std::filesystem::exists(path)) throw ModelError(file + ": no such file; expected an object .urdf, .obj or .stl file");
  const std::string ext = lower_ext(path);
  SimObject out;
  out.name = path.stem().string();
  if (ext == ".obj" || ext == ".stl") {
    add_mesh_pieces(path, Eigen::Vector3d::Ones(), Pose{}, out);
    out.mass_kg = mass_kg.value_or(0.1);
    if (out.pieces.empty()) throw ModelError(file + ": no mesh part with 4 or more vertices; expected a mesh with volume");
    return out;
  }
  if (ext != ".urdf") throw ModelError(file + ": expected an object .urdf, .obj or .stl file");

  // The hand loader's URDF check, the same rule and wording for objects (issue 22): every number
  // finite and in its range (box sizes and radii > 0, masses >= 0), required attributes present, one
  // tree of links (a cycle or a second parent named with its joints), and what urdfdom kept compared with
  // what the file holds (it logs and drops an element it cannot parse). Its log lines are captured.
  const CheckedUrdf checked = read_checked_urdf(path, file);
  const urdf::ModelInterface& model = *checked.model;
  auto link_at = [&](const std::string& name) { return file + ":" + std::to_string(checked.link_lines.at(name)); };
  auto joint_at = [&](const std::string& name) { return file + ":" + std::to_string(checked.joint_lines.at(name)); };
  out.name = model.getName().empty() ? out.name : model.getName();
  if (out.name == "model.urdf" || out.name == "model") out.name = path.parent_path().filename().string();
  const std::filesystem::path dir = path.parent_path();
  double mass = 0.0;
  // Walk the tree from the root through fixed joints (the check has made it a tree: each link is
  // reached once).
  std::vector<std::pair<urdf::LinkConstSharedPtr, Pose>> stack{{model.getLink(checked.root_link), Pose{}}};
  while (!stack.empty()) {
    const auto [link, X_OL] = stack.back();
    stack.pop_back();
    const std::string where = link_at(link->name) + ": link " + telegrasp::quoted(link->name);
    if (link->inertial) mass += link->inertial->mass;
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      const Pose X_OC = X_OL * to_pose(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::MESH: {
          const auto* mesh = static_cast<const urdf::Mesh*>(c->geometry.get());
          std::string uri = mesh->filename;
          if (uri.rfind("file://", 0) == 0) uri = uri.substr(7);
          if (uri.rfind("package://", 0) == 0)
            throw ModelError(where + " <mesh filename>: " + telegrasp::quoted(uri) +
                             ": package:// URIs are not supported for objects; expected a path relative to the URDF");
          const std::filesystem::path fp = std::filesystem::path(uri).is_absolute() ? std::filesystem::path(uri) : dir / uri;
          const Eigen::Vector3d scale(mesh->scale.x, mesh->scale.y, mesh->scale.z);
          // A hand's mesh may be mirrored (a negative factor); an object's convex pieces may not.
          if (!(scale.array() > 0).all())
            throw ModelError(where + " <mesh scale>: a factor is not positive; expected three positive factors for an object");
          if (!std::filesystem::exists(fp))
            throw ModelError(where + " <mesh filename>: " + telegrasp::quoted(fp.string()) + ": no such file; expected a mesh file");
          try {
            add_mesh_pieces(fp, scale, X_OC, out);
          } catch (const ModelError& e) {
            throw ModelError(where + ": " + e.what());
          }
          break;
        }
        case urdf::Geometry::BOX: {
          const auto* b = static_cast<const urdf::Box*>(c->geometry.get());
          CollisionShape s;
          s.kind = CollisionShape::Kind::kBox;
          s.box_size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
          s.X_LS = X_OC;
          out.pieces.push_back(s);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto* cy = static_cast<const urdf::Cylinder*>(c->geometry.get());
          CollisionShape s;
          s.kind = CollisionShape::Kind::kCylinder;
          s.radius = cy->radius;
          s.length = cy->length;
          s.X_LS = X_OC;
          out.pieces.push_back(s);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto* sp = static_cast<const urdf::Sphere*>(c->geometry.get());
          CollisionShape s;
          s.kind = CollisionShape::Kind::kSphere;
          s.radius = sp->radius;
          s.X_LS = X_OC;
          out.pieces.push_back(s);
          break;
        }
      }
    }
    for (const urdf::JointSharedPtr& j : link->child_joints) {
      if (j->type != urdf::Joint::FIXED)
        throw ModelError(joint_at(j->name) + ": joint " + telegrasp::quoted(j->name) +
                         " <joint type>: not fixed; expected fixed joints only (articulated objects are not supported)");
      const urdf::LinkConstSharedPtr child = model.getLink(j->child_link_name);
      if (child) stack.emplace_back(child, X_OL * to_pose(j->parent_to_joint_origin_transform));
    }
  }
  for (const CollisionShape& s : out.pieces)
    if (!s.X_LS.p.allFinite() || !s.X_LS.R.allFinite())
      throw ModelError(file + ": a collision origin is not finite; expected finite poses");
  if (out.pieces.empty()) throw ModelError(file + ": robot: no <collision> geometry in any link; expected at least one shape");
  out.mass_kg = mass_kg.value_or(mass);
  return out;
}

}  // namespace telegrasp
