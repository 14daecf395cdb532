#include "telegrasp/sim/object_file.hpp"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include "telegrasp/model/loader.hpp"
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

// urdfdom reports what it cannot parse through console_bridge (its own "Error:" lines on stderr) and
// goes on without the element — an object whose mass or collision geometry was dropped. While an object
// URDF is parsed its log is captured instead: nothing reaches stderr, and an error it logged refuses the
// file with urdfdom's words in the one error message (issue 22). console_bridge's handler is process-
// wide, so parses are serialized.
class CapturedUrdfLog : public console_bridge::OutputHandler {
 public:
  CapturedUrdfLog() { console_bridge::useOutputHandler(this); }
  ~CapturedUrdfLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedUrdfLog(const CapturedUrdfLog&) = delete;
  CapturedUrdfLog& operator=(const CapturedUrdfLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

std::mutex& urdf_parse_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

SimObject load_object_file(const std::filesystem::path& path, std::optional<double> mass_kg) {
  if (mass_kg && !(*mass_kg >= 0.0 && std::isfinite(*mass_kg)))
    throw ModelError(path.string() + ": mass override: expected a finite value >= 0 kg");
  if (!std::filesystem::exists(path)) throw ModelError(path.string() + ": no such file");
  const std::string ext = lower_ext(path);
  SimObject out;
  out.name = path.stem().string();
  if (ext == ".obj" || ext == ".stl") {
    add_mesh_pieces(path, Eigen::Vector3d::Ones(), Pose{}, out);
    out.mass_kg = mass_kg.value_or(0.1);
    if (out.pieces.empty()) throw ModelError(path.string() + ": no mesh part with 4 or more vertices");
    return out;
  }
  if (ext != ".urdf") throw ModelError(path.string() + ": expected an object .urdf, .obj or .stl file");

  urdf::ModelInterfaceSharedPtr model;
  std::string urdf_error;
  {
    const std::lock_guard<std::mutex> lock(urdf_parse_mutex());
    CapturedUrdfLog log;
    model = urdf::parseURDFFile(path.string());
    urdf_error = log.first_error;
  }
  if (!urdf_error.empty()) throw ModelError(path.string() + ": not a valid URDF: " + excerpt(urdf_error, 160));
  if (!model || !model->getRoot()) throw ModelError(path.string() + ": not a valid URDF");
  out.name = model->getName().empty() ? out.name : model->getName();
  if (out.name == "model.urdf" || out.name == "model") out.name = path.parent_path().filename().string();
  const std::filesystem::path dir = path.parent_path();
  double mass = 0.0;
  // Walk the tree from the root through fixed joints.
  // A link reached twice is a cycle or a second parent (urdfdom accepts both): refused, never walked for
  // ever.
  std::vector<std::pair<urdf::LinkConstSharedPtr, Pose>> stack{{model->getRoot(), Pose{}}};
  std::set<std::string> visited;
  while (!stack.empty()) {
    const auto [link, X_OL] = stack.back();
    stack.pop_back();
    const std::string where = path.string() + ": link " + telegrasp::quoted(link->name);
    if (!visited.insert(link->name).second) {
      const std::string parent = link->getParent() ? link->getParent()->name : std::string("?");
      throw ModelError(where + " is reached twice from the root (a cycle or a second parent, e.g. through joint " +
                       telegrasp::quoted(link->parent_joint ? link->parent_joint->name : std::string("?")) + " from " +
                       telegrasp::quoted(parent) + "): an object's links must form a tree");
    }
    if (link->inertial) {
      if (!(link->inertial->mass >= 0.0) || !std::isfinite(link->inertial->mass))
        throw ModelError(where + ": <mass>: expected a finite value >= 0");
      mass += link->inertial->mass;
    }
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      const Pose X_OC = X_OL * to_pose(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::MESH: {
          const auto* mesh = static_cast<const urdf::Mesh*>(c->geometry.get());
          std::string file = mesh->filename;
          if (file.rfind("file://", 0) == 0) file = file.substr(7);
          if (file.rfind("package://", 0) == 0)
            throw ModelError(where + ": mesh '" + file +
                             "': package:// URIs are not supported for objects; use a path relative to the URDF");
          const std::filesystem::path fp = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : dir / file;
          const Eigen::Vector3d scale(mesh->scale.x, mesh->scale.y, mesh->scale.z);
          if (!scale.allFinite() || !(scale.array() > 0).all()) throw ModelError(where + ": mesh scale: expected three values > 0");
          if (!std::filesystem::exists(fp)) throw ModelError(where + ": mesh '" + fp.string() + "': no such file");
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
        throw ModelError(path.string() + ": joint '" + j->name + "' is not fixed: articulated objects are not supported");
      const urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name);
      if (child) stack.emplace_back(child, X_OL * to_pose(j->parent_to_joint_origin_transform));
    }
  }
  for (const CollisionShape& s : out.pieces)
    if (!s.X_LS.p.allFinite() || !s.X_LS.R.allFinite()) throw ModelError(path.string() + ": a collision origin is not finite");
  if (out.pieces.empty()) throw ModelError(path.string() + ": no <collision> geometry");
  out.mass_kg = mass_kg.value_or(mass);
  return out;
}

}  // namespace telegrasp
