// Inverse kinematics from fingertip targets to actuator values, honouring actuator limits, joint
// limits and the coupling (the search runs in actuator space, so every answer is a reachable
// configuration of the real hand).
//
// Two solvers:
//  - FingerIk: a fingertip that, with the other actuators fixed, moves with one actuator only (a
//    Robotiq finger with the scissor given by the mode). One-dimensional: a table of the tip curve
//    built at set-up gives the global basin, a safeguarded Gauss–Newton step on the exact FK refines.
//  - HandIk: several fingertips over all free actuators (the SVH's 9 channels), a bounded
//    Levenberg–Marquardt with an active set, restarted from the hand's home and mid-range on failure.
// Both are set up once (allocating), then solve() allocates nothing and never throws; each object
// holds its own scratch, so use one per thread.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <span>
#include <vector>

#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

enum class IkStatus {
  kSolved,        ///< every target reached within tolerance
  kUnreachable,   ///< best reachable configuration returned; residual_m says how far it is
  kInvalidInput,  ///< non-finite target or actuator value, unknown fingertip; actuators left unchanged
};
const char* to_string(IkStatus status);

struct IkTarget {
  int fingertip = -1;                              ///< index into HandModel::fingertips
  Eigen::Vector3d p_BF = Eigen::Vector3d::Zero();  ///< target position in the base frame B (m)
};

struct IkResult {
  IkStatus status = IkStatus::kInvalidInput;
  double residual_m = 0.0;  ///< largest distance between a fingertip and its target (m)
  int iterations = 0;
};

struct IkOptions {
  double tolerance_m = 1e-5;  ///< a target counts as reached within this distance
  int max_iterations = 60;    ///< per start
  int starts = 5;             ///< HandIk: the caller's seed, then home, mid-range and quarter points (1 = seed only,
                              ///< for tracking a continuous stream from the previous solution)
  double stall = 1e-6;        ///< HandIk: stop when an accepted step lowers the cost by less than this fraction
};

class FingerIk {
 public:
  /// Throws ModelError when `actuator` does not alone drive the end of the fingertip's chain (every
  /// joint it drives must lie below every other movable joint of the chain).
  FingerIk(HandModelPtr model, int fingertip, int actuator, int table_samples = 129);
  /// Shares a copy of model.
  FingerIk(const HandModel& model, int fingertip, int actuator, int table_samples = 129)
      : FingerIk(share(model), fingertip, actuator, table_samples) {}

  /// Solves for actuator `actuator()`; the other entries of `a` stay as given and fix the rest of the
  /// chain (e.g. the scissor). On success or unreachable, a[actuator()] holds the best value in range.
  IkResult solve(const Eigen::Vector3d& p_BF_target, Eigen::Ref<Eigen::VectorXd> a, const IkOptions& options = {}) const;

  int fingertip() const { return fingertip_; }
  int actuator() const { return actuator_; }

 private:
  // Tip position in the sub-chain base frame S and its derivative along the actuator.
  void tip_in_base(double a, Eigen::Vector3d& p_SF, Eigen::Vector3d* dp_da) const;
  // Safeguarded Gauss–Newton on |p_SF(x) − t|² within [lo, hi] (the bracket may grow by table steps).
  double refine(const Eigen::Vector3d& t, double& x, double lo, double hi, double tol2, int max_iterations, int& iterations) const;

  HandModelPtr model_;
  int fingertip_;
  int actuator_;
  int base_link_;                // S: parent link of the first joint this actuator drives
  std::vector<int> base_chain_;  // all joints root → S
  std::vector<int> sub_chain_;   // all joints S → tip link
  double a_min_, a_max_, step_;
  std::vector<double> tx_, ty_, tz_;  // table of p_SF at a_min + k·step
};

class HandIk {
 public:
  explicit HandIk(HandModelPtr model);
  /// Shares a copy of model.
  explicit HandIk(const HandModel& model) : HandIk(share(model)) {}

  /// Moves the free actuators (free[i] true; all when `free` is empty) so the fingertips reach their
  /// targets; `a` is the start point on input and holds the answer on output (within actuator limits).
  /// Targets for at most every fingertip once.
  IkResult solve(std::span<const IkTarget> targets, Eigen::Ref<Eigen::VectorXd> a, const IkOptions& options = {},
                 std::span<const bool> free = {});

 private:
  double run(std::span<const IkTarget> targets, Eigen::VectorXd& a, const IkOptions& options, int& iterations);
  double evaluate(std::span<const IkTarget> targets, const Eigen::VectorXd& a, bool with_jacobian);

  HandModelPtr model_;
  KinematicsData data_;
  Eigen::VectorXd lo_, hi_, a_try_, a_best_, x_, start_, step_, g_;
  Eigen::VectorXd r_;  // 3·nt residual
  Eigen::MatrixXd J_;  // 3·nt × na
  Eigen::MatrixXd H_;  // na × na
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  std::vector<char> active_;  // actuators the current problem may move
};

/// Chooses the solver: when every target fingertip has exactly one free actuator moving it and no two
/// targets share one, per-finger FingerIk (built on the fly: set-up cost, for tools and the CLI);
/// otherwise HandIk over the free actuators.
IkResult solve_ik(const HandModel& model, std::span<const IkTarget> targets, Eigen::Ref<Eigen::VectorXd> a, std::span<const bool> free,
                  const IkOptions& options = {});

}  // namespace telegrasp
