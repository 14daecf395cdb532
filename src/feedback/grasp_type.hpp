// Power or precision from where the tactile cells see the contact (seed 001, Basic mode: "the
// differentiation between power and precision grasp is accomplished using the position where the
// tactile sensors detect the contact").
//
// The cells sit on the fingertip pads only, so the position is the contact's place along the distal
// phalanx: the pad's phalanx axis runs from the fingertip link's own joint towards the pad centre
// (projected onto the pad plane). A contact towards the tip (u_along ≥ −split_m) is a fingertip contact;
// one towards the joint (u_along < −split_m) means the object sits in the finger's curl. The grasp is
// precision when every contacting fingertip touches with its tip part, power when any touches with
// its joint part, none without contact.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "feedback/tactile_estimator.hpp"

namespace telegrasp {

enum class ContactGrasp { kNone, kPower, kPrecision };
const char* to_string(ContactGrasp g);

class GraspTypeClassifier {
 public:
  /// split_m: where on the pad (from its centre, along the phalanx axis, m) tip contacts end.
  explicit GraspTypeClassifier(const HandModel& model, double split_m = 0.0);
  ContactGrasp classify(const std::vector<FingertipContact>& contacts) const;
  /// The pad's phalanx axis in the fingertip link's frame (unit, towards the tip).
  const Eigen::Vector3d& axis_L(int fingertip) const { return axis_[static_cast<size_t>(fingertip)]; }
  /// A contact's coordinate along that axis from the pad centre (m).
  double along(int fingertip, const FingertipContact& c) const;

 private:
  const HandModel* model_;
  double split_;
  std::vector<Eigen::Vector3d> axis_;
};

}  // namespace telegrasp
