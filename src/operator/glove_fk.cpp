#include "telegrasp/operator/glove_fk.hpp"

#include <algorithm>
#include <cmath>

namespace telegrasp {

GloveFk::GloveFk(HandModelPtr human_hand_ptr) : model_(std::move(human_hand_ptr)), data_(*model_), a_(model_->num_actuators()) {
  const HandModel& human_hand = *model_;
  if (human_hand.num_actuators() != kNumGloveJoints)
    throw ModelError(human_hand.name + ": a glove needs the human_hand model with 20 joints, this has " +
                     std::to_string(human_hand.num_actuators()) + " actuators");
  const char* tips[kNumOperatorFingers] = {"thumb", "index", "middle", "ring", "little"};
  for (int f = 0; f < kNumOperatorFingers; ++f) {
    tip_[static_cast<size_t>(f)] = human_hand.find_fingertip(tips[f]);
    if (tip_[static_cast<size_t>(f)] < 0) throw ModelError(human_hand.name + ": no fingertip '" + tips[f] + "'");
  }
}

bool GloveFk::apply(OperatorSample& s) {
  if (!s.has_glove) return false;
  for (int i = 0; i < kNumGloveJoints; ++i) {
    const double q = s.glove_q[static_cast<size_t>(i)];
    if (!std::isfinite(q)) return false;
    const Actuator& act = model_->actuators[static_cast<size_t>(i)];
    if (q < act.min - kGloveSlack || q > act.max + kGloveSlack) return false;  // a corrupt glove frame
    a_[i] = std::clamp(q, act.min, act.max);
  }
  actuators_to_joints(*model_, a_, data_);
  forward_kinematics(*model_, data_);
  for (int f = 0; f < kNumOperatorFingers; ++f) s.set(f, data_.p_BF[static_cast<size_t>(tip_[static_cast<size_t>(f)])]);
  return true;
}

}  // namespace telegrasp
