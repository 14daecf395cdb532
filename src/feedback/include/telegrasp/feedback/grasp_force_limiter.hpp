// Grasp-force limiting (issue 6): a per-object maximum contact force that stops further closing.
//
// Each fingertip's force (TactileEstimator output) is compared with the object's limit; when a
// fingertip carries limit × (1 − margin) or more, every actuator that moves that fingertip's chain may
// not close beyond where it is now (its measured value): a command further along its closing direction
// is clamped to the measured value; above the limit itself the clamp opens by backoff_fraction of the
// actuator's range from the measured value (holding the position would keep the squeeze the finger
// already has); opening commands pass. Closing direction per actuator: the sign of
// its component in the hand's `basic` mode closing vector (+ when the mode does not move it).
// Allocation-free; never throws after construction.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "telegrasp/feedback/tactile_estimator.hpp"

namespace telegrasp {

class GraspForceLimiter {
 public:
  /// Throws ModelError for a non-positive limit, a margin outside [0, 1) or a back-off outside [0, 0.1].
  GraspForceLimiter(HandModelPtr model, double max_force_n, double margin = 0.1, double backoff_fraction = 0.002);
  /// Shares a copy of model.
  GraspForceLimiter(const HandModel& model, double max_force_n, double margin = 0.1, double backoff_fraction = 0.002)
      : GraspForceLimiter(share(model), max_force_n, margin, backoff_fraction) {}
  void set_max_force(double max_force_n);  ///< non-positive or non-finite values are ignored
  double max_force() const { return max_force_; }

  /// a_cmd: the command about to be sent; a_measured: the measured actuator values; contacts: per
  /// fingertip. Writes the limited command into a_out (same size). Non-finite command values become the
  /// measured value. Returns whether any actuator was clamped.
  bool limit(const Eigen::Ref<const Eigen::VectorXd>& a_cmd, const Eigen::Ref<const Eigen::VectorXd>& a_measured,
             const std::vector<FingertipContact>& contacts, Eigen::Ref<Eigen::VectorXd> a_out) const;

 private:
  HandModelPtr model_;
  double max_force_, margin_, backoff_fraction_;
  std::vector<double> closing_sign_;             // per actuator
  std::vector<std::vector<int>> tip_actuators_;  // per fingertip: actuators that move its chain
};

}  // namespace telegrasp
