#include "model/hand_model.hpp"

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

}  // namespace telegrasp
