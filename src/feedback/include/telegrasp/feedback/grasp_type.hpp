// Power or precision from where the tactile cells see the contact (seed 001, Basic mode: "the
// differentiation between power and precision grasp is accomplished using the position where the
// tactile sensors detect the contact").
//
// The cells sit on the fingertip pads only (seed 001 §2.3), so "where" is where the pads are and which
// way they press at the measured configuration: a power grasp presses the object against the palm —
// the fingertips' net force points into the palm — while a precision grasp holds it between opposed
// fingertips, whose forces cancel across the palm. The classifier takes the force-weighted mean of the
// contacting pads' normals along the palm's outward normal n_P (the actuation file's `palm` entry):
//   press = Σ F_i (n_i · n_P) / Σ F_i   (−1: every pad presses straight into the palm),
// power when press ≤ press_cos (default −0.5: a net push within 60° of the palm's inward normal),
// precision otherwise, none without a pad contact of at least min_force_n.
// Measured in Bullet through the simulated cells (tests/feedback/grasp_type_test.cpp, the taxonomy's
// hold placements): power grasps −0.56 … −0.98, precision grasps −0.48 … +0.35 — a narrow margin;
// precision grasps whose opposed fingers touch with the fingertip ends (off the pads) leave only the
// thumb's pad to judge by.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "telegrasp/feedback/tactile_estimator.hpp"
#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

enum class ContactGrasp { kNone, kPower, kPrecision };
const char* to_string(ContactGrasp g);

struct GraspTypeOptions {
  double press_cos = -0.5;   ///< power when the force-weighted pad direction · n_P ≤ this (in (−1, 1))
  double min_force_n = 0.2;  ///< pad contacts below this do not count (N)
};

class GraspTypeClassifier {
 public:
  /// Throws ModelError when the hand declares no palm or an option is out of range.
  explicit GraspTypeClassifier(HandModelPtr model, const GraspTypeOptions& options = {});
  /// Shares a copy of model.
  explicit GraspTypeClassifier(const HandModel& model, const GraspTypeOptions& options = {}) : GraspTypeClassifier(share(model), options) {}
  /// data: the measured configuration (data.X_BL from forward_kinematics). Never throws.
  ContactGrasp classify(const KinematicsData& data, const std::vector<FingertipContact>& contacts) const;
  /// Σ F_i (n_i · n_P) / Σ F_i over the counted contacts; NaN when there are none.
  double palm_press(const KinematicsData& data, const std::vector<FingertipContact>& contacts) const;

 private:
  HandModelPtr model_;
  GraspTypeOptions options_;
};

}  // namespace telegrasp
