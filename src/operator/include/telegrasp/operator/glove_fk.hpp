// Data-glove joint angles → fingertip positions through the human-hand model (seed 000 eq. 3 DH),
// scaled to the operator's hand length. Fingertips come out in the human hand's base frame (the
// glove's wrist), which then plays the role of the device frame D.
#pragma once

#include <array>
#include <memory>

#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/operator/operator_sample.hpp"

namespace telegrasp {

class GloveFk {
 public:
  /// human_hand: the human-hand model (already scaled to the operator). Throws ModelError when it lacks
  /// the five fingertips or the 20 glove joints.
  explicit GloveFk(HandModelPtr human_hand);
  /// Shares a copy of human_hand.
  explicit GloveFk(const HandModel& human_hand) : GloveFk(share(human_hand)) {}
  /// Fills s.p_D for all five fingers from s.glove_q (joint values clamped to the model's limits).
  /// Returns false (s untouched) when s has no glove data, a joint is not finite, or a joint lies more
  /// than kGloveSlack outside the human-hand joint range (a corrupt frame). Allocation-free.
  static constexpr double kGloveSlack = 0.35;  ///< rad
  bool apply(OperatorSample& s);

 private:
  HandModelPtr model_;
  KinematicsData data_;
  Eigen::VectorXd a_;
  std::array<int, kNumOperatorFingers> tip_{};
};

}  // namespace telegrasp
