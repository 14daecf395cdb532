// Grasp planning (issue 5): candidate grasps from the taxonomy for the object's shape class, sampled
// placements, a kinematic closing that predicts the contacts, the Ferrari–Canny epsilon of those
// contacts, and the best few validated by the Bullet hold test.
//
// 1. Shape class from the object's principal extents a ≥ b ≥ c (its pieces' vertices and primitive
//    extents in its principal frame P): sphere (a < 1.25 c), disk (c < 0.5 b, a < 1.25 b), long
//    (a > 1.6 b; thin when b < 45 mm), else box. Candidate grasps per class (seed 001 Table 1 names,
//    those the hand has a mode for): sphere → power_sphere, precision_sphere; disk → power_disk,
//    precision_disk; long → large_diameter or small_diameter, medium_wrap, prismatic_2_finger,
//    palmar_pinch; box → medium_wrap, palmar_pinch, parallel_extension; anything whose middle
//    extent is under 6 cm (thin enough to pinch) adds tip_pinch and palmar_pinch.
// 2. Placements: each grasp's make_hold_case placement of the object (its longest axis as the object
//    axis), then offsets along the approach (0, 5, 10, 15, 20 mm), shifts along the object axis
//    (0, ±10 mm) and turns about the approach (0°, 30°, 60°, 90°): 60 per grasp, sampled (seeded) to
//    `candidates` in all, every grasp's unperturbed placement kept (when the budget allows: candidates
//    ≥ the number of grasps).
// 3. Kinematic closing: from the open configuration every closing actuator advances in 5 % steps
//    of its travel; an actuator stops when one of the links it moves touches the object; the contacts
//    at the end (points, normals into the object) give epsilon (μ = the object's friction, else the
//    sim's; epsilon below 1e-9 counts as 0; torques about
//    the centre of mass over ρ = the object's radius about it). A placement that touches the open hand
//    scores 0.
// 4. `validate` candidates — the best of each grasp first, then each grasp's unperturbed placement
//    (even at epsilon 0 when two of fingers/palm touch: the kinematic closing can miss a closure the
//    dynamic one finds), then the rest by epsilon — are run through
//    evaluate_hold (shortened phases: options.validation); the result is the held one with the largest
//    epsilon, else the best epsilon (found = false).
#pragma once

#include <string>
#include <vector>

#include "telegrasp/sim/grasp_quality.hpp"
#include "telegrasp/sim/hold.hpp"

namespace telegrasp {

enum class ShapeClass { kSphere, kDisk, kLong, kBox };
const char* to_string(ShapeClass c);

struct ObjectShape {
  ShapeClass shape_class = ShapeClass::kBox;
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();  ///< (a, b, c) = longest, middle, shortest: along P's z, y, x
  Pose X_OP;                                            ///< principal frame P in O: origin at the extents' centre, z along the longest axis
};

/// The object's principal extents and class (see above). Throws ModelError for an empty object.
ObjectShape classify_object(const SimObject& object);

/// The taxonomy grasps for a shape class that the hand can do (it has the grasp's mode).
std::vector<std::string> candidate_grasps(const HandModel& model, const ObjectShape& shape);

struct GraspPlanOptions {
  std::vector<std::string> grasps;  ///< candidate grasps to use instead of the shape class's (empty: by class)
  int candidates = 100;
  int validate = 5;
  unsigned seed = 1;
  HoldOptions validation;  ///< defaults set by the constructor: 0.5 s phases, 0.1 s turns, no load test
  GraspPlanOptions();
};

struct GraspCandidate {
  std::string grasp;
  HoldCase hold;  ///< object (re-framed in P) placed in the hand frame
  Pose X_OH;      ///< the hand base in the object's own frame O
  double epsilon = 0.0;
  int contacts = 0;
  int touching_groups = 0;    ///< fingers and palm touching after the kinematic closing
  Eigen::VectorXd a_contact;  ///< actuators where the kinematic closing stopped
  bool unperturbed = false;   ///< the grasp's own hold-case placement (no offset, shift or turn)
};

struct GraspPlan {
  bool found = false;  ///< a validated candidate held
  std::string reason;
  ObjectShape shape;
  GraspCandidate best;
  HoldReport best_report;              ///< the validation of `best` (empty when it was not validated)
  std::vector<GraspCandidate> ranked;  ///< every candidate, best epsilon first
  std::vector<HoldReport> validated;   ///< the reports of the validated ones, in ranked order
  std::vector<int> validated_index;    ///< their indices in ranked
  double scoring_wall_s = 0.0, validation_wall_s = 0.0;
};

GraspPlan plan_grasp(const HandModel& model, const SimObject& object, const GraspPlanOptions& options = {});

}  // namespace telegrasp
