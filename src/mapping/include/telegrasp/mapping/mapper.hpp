// Operator hand → robot hand actuator commands (seed 000 §III; seed 001 §3.2 for the modes).
//
// Three mappers behind one interface, selectable per hand:
//  - contact_sphere (default; seed 000's hybrid fingertip + pose mapping): the minimal enclosing sphere
//    of the operator's fingertips in use; each fingertip's distance from the sphere centre, scaled by
//    the thumb factor (operator thumb → hand thumb) or the finger factor (operator fingers 2–3 → hand
//    fingers 2–3), places the hand's fingertip along its own direction from the hand's sphere centre
//    (the sphere of the hand's fingertips at the mode's ready pose); IK gives joint angles, the
//    coupling gives actuator values. Scale factors: hand open-pose distance / operator open-hand
//    distance (from the calibration, else typical dimensions).
//  - joint: joint-to-joint (glove angles → actuators by the hand's joint_mapping table).
//  - pose: a predefined pose per taxonomy grasp (the hand's grasp_poses, else the mode's ready pose
//    and its closing direction to the limit), blended by the operator's closure.
//
// Modes: Halt keeps the mode of the last grasp (the hand follows the opening). Basic holds the
// distance between the hand's fingers 2 and 3 at the mode's ready value (the actuators the mode does
// not close stay at ready); Pinch drives fingers 2 and 3 as one (both from the mean distance of
// index and middle); Scissor maps the closure of d1 along the mode's closing direction (a lateral
// adduction has no contact sphere); Ring uses thumb and middle only, the hand's finger 2 stays at ready.
// On the Robotiq the Ring mode is individual finger control: A and C close, B parked open at its
// ready value (the firmware has no Ring mode; see robots/robotiq_3f). On the SVH, Ring closes thumb and
// middle; Scissor closes the finger spread; with 3-finger input the SVH ring and pinky follow the
// middle's distance.
//
// Real time: map() allocates nothing and never throws. A rejected sample (NaN, jump, time going
// backwards, missing fingers, no glove for the joint mapper) leaves the previous command in place and
// says why; every output is finite and within the actuator limits.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/kinematics/ik.hpp"
#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/operator/calibration.hpp"
#include "telegrasp/operator/operator_sample.hpp"

namespace telegrasp {

struct MapperOptions {
  OperatorCalibration calibration = typical_calibration();
  std::string grasp;  ///< pose mapper: use this grasp's pose in every mode (empty: default per mode)
  /// Targets within 0.5 mm count as reached; one warm start from the previous command (the stream is
  /// continuous), at most 15 iterations, stop when a step gains less than 0.1 %.
  IkOptions ik{5e-4, 15, 1, 1e-3};
  SampleGuard::Options guard{};
};

struct MapResult {
  bool held = false;                       ///< the previous command was kept
  SampleFault fault = SampleFault::kNone;  ///< why, when held because of the input
  bool no_glove = false;                   ///< joint mapper: the sample had no glove angles
  bool unreachable = false;                ///< IK returned the nearest reachable configuration
  double residual_m = 0.0;                 ///< largest fingertip target error (m)
  bool clamped = false;                    ///< some actuator value was clamped to its limits
  bool wrong_size = false;                 ///< the command vector does not have one entry per actuator
};

class Mapper {
 public:
  virtual ~Mapper() = default;
  virtual std::string_view name() const = 0;
  const HandModel& hand() const { return *hand_; }

  /// a: in, the previous command (held on rejection); out, the new command, within actuator limits.
  /// intent gives the mode (Halt: its grasp_mode) and the closure.
  MapResult map(const OperatorSample& sample, const IntentState& intent, Eigen::Ref<Eigen::VectorXd> a);

  /// Hand mode index used for a control mode (after fallbacks).
  int hand_mode(ControlMode mode) const { return mode_index_[static_cast<size_t>(mode)]; }

 protected:
  Mapper(HandModelPtr hand, const MapperOptions& options);
  virtual MapResult compute(const OperatorSample& s, ControlMode mode, double closure, Eigen::Ref<Eigen::VectorXd> a) = 0;
  /// Distance from ready along the mode's closing direction to the first actuator limit.
  double travel(int hand_mode) const;

  HandModelPtr hand_;
  MapperOptions options_;
  std::array<int, 5> mode_index_{};  // ControlMode → hand mode
  SampleGuard guard_;
  Eigen::VectorXd scratch_;
};

/// "contact_sphere", "joint" or "pose". Throws std::invalid_argument naming the valid mappers for an
/// unknown name, and ModelError when the hand lacks what the mapper needs (no basic mode; the joint
/// mapper without a joint_mapping table; a grasp_poses entry with an unknown grasp).
std::unique_ptr<Mapper> make_mapper(std::string_view name, HandModelPtr hand, const MapperOptions& options = {});
/// Shares a copy of hand.
inline std::unique_ptr<Mapper> make_mapper(std::string_view name, const HandModel& hand, const MapperOptions& options = {}) {
  return make_mapper(name, share(hand), options);
}

/// The mapper names, for help texts.
std::vector<std::string> mapper_names();

}  // namespace telegrasp
