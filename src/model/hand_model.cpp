#include "telegrasp/model/hand_model.hpp"

#include <algorithm>
#include <cmath>

namespace telegrasp {
namespace {
template <class Container>
int find_by_name(const Container& items, std::string_view name) {
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

double shape_volume(const CollisionShape& s) {
  switch (s.kind) {
    case CollisionShape::Kind::kBox: return s.box_size.prod();
    case CollisionShape::Kind::kSphere: return 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
    case CollisionShape::Kind::kCylinder: return M_PI * s.radius * s.radius * s.length;
    case CollisionShape::Kind::kCapsule: return M_PI * s.radius * s.radius * (s.length + 4.0 / 3.0 * s.radius);
    case CollisionShape::Kind::kMesh: {
      if (s.vertices_S.empty()) return 0.0;
      Eigen::Vector3d lo = s.vertices_S[0], hi = lo;
      for (const auto& v : s.vertices_S) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      return 0.5 * (hi - lo).prod();
    }
  }
  return 0.0;
}

std::vector<LinkInertia> collision_volume_inertia(const HandModel& model, double density_kg_per_m3, double min_mass_kg) {
  std::vector<LinkInertia> out(model.links.size());
  std::vector<double> volume(model.links.size(), 0.0);
  for (const CollisionShape& s : model.collision) {
    const size_t l = static_cast<size_t>(s.link);
    const double v = shape_volume(s);
    volume[l] += v;
    out[l].com_L += v * s.X_LS.p;
  }
  for (size_t l = 0; l < out.size(); ++l) {
    if (volume[l] > 0) out[l].com_L /= volume[l];
    out[l].mass_kg = std::max(min_mass_kg, volume[l] * density_kg_per_m3);
  }
  return out;
}

std::vector<LinkInertia> urdf_inertia(const HandModel& model) {
  std::vector<LinkInertia> out;
  out.reserve(model.links.size());
  for (const Link& l : model.links) out.push_back(l.inertia);
  return out;
}

int HandModel::find_link(std::string_view n) const { return find_by_name(links, n); }
int HandModel::find_joint(std::string_view n) const { return find_by_name(joints, n); }
int HandModel::find_actuator(std::string_view n) const { return find_by_name(actuators, n); }
int HandModel::find_fingertip(std::string_view n) const { return find_by_name(fingertips, n); }
int HandModel::find_mode(std::string_view n) const { return find_by_name(modes, n); }
int HandModel::find_q(std::string_view n) const {
  const int j = find_joint(n);
  return j < 0 ? -1 : joints[j].q_index;
}

std::vector<int> HandModel::actuators_moving(int fingertip) const {
  std::vector<int> out;
  for (int ji : fingertips.at(fingertip).chain_joints) {
    const int a = couplings[joints[ji].q_index].actuator;
    if (a >= 0 && std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::VectorXd HandModel::default_joints() const {
  Eigen::VectorXd q(num_q());
  for (int i = 0; i < num_q(); ++i) {
    const Joint& j = joints[q_joint[i]];
    q[i] = std::clamp(0.0, j.lower, j.upper);
  }
  return q;
}

Eigen::VectorXd HandModel::home_actuators() const {
  Eigen::VectorXd a(num_actuators());
  for (int i = 0; i < num_actuators(); ++i) a[i] = actuators[i].home;
  return a;
}

void pad_axes(const Fingertip& tip, Eigen::Vector3d& t1_L, Eigen::Vector3d& t2_L) {
  const Eigen::Vector3d n = tip.n_L.normalized();
  Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::UnitZ());
  if (t1.norm() < 1e-6) t1 = n.cross(Eigen::Vector3d::UnitX());
  t1_L = t1.normalized();
  t2_L = n.cross(t1_L);
}

Eigen::Vector3d pad_cell_position(const Fingertip& tip, double pitch_m, int cell) {
  Eigen::Vector3d t1, t2;
  pad_axes(tip, t1, t2);
  const double h = 0.5 * pitch_m;
  return tip.p_LF + ((cell & 1) ? h : -h) * t1 + ((cell & 2) ? h : -h) * t2;
}

}  // namespace telegrasp
