// The seed's grasping test (seed 000 §VI and its conclusions), in the Bullet world: Cutkosky's test
// objects × hands × a power and a precision grasp each → success (held by the full hold validation:
// six gravity directions and the shake) and payload (the growing load), written as Markdown.
//
// Objects: the YCB / pybullet models of ../shared/reference/objects where one fits (masses from its
// MANIFEST: the literature masses where the URDF carries a 0.1 kg placeholder), primitives otherwise
// (the disk — a 9 cm lid; the tray — no hand-held tray exists in the set, the pybullet tray is a 0.6 m
// bin; and every object when the directory is absent). Per object the power and the precision grasp
// of seed 001 Table 1 that Cutkosky's taxonomy gives its shape. For each (object, hand, grasp): the
// grasp planner restricted to that grasp places the hand (100 candidates, the best 3 validated), then
// the full hold validation of the planned grasp gives held, slip, payload and contact force.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "telegrasp/sim/grasp_planner.hpp"

namespace telegrasp {

struct TestObject {
  std::string name;    ///< Cutkosky's: "disk", "ball", ...
  std::string source;  ///< "YCB 056 tennis ball (…/model.urdf)" or "primitive: …"
  SimObject object;
  std::string power_grasp, precision_grasp;
};

/// The eleven objects; objects_dir: ../shared/reference/objects (empty or absent: primitives only).
std::vector<TestObject> cutkosky_test_objects(const std::filesystem::path& objects_dir);

struct GraspingResult {
  std::string object, hand, grasp;
  bool power = false;
  bool planned = false;  ///< the planner found a placement that held in its short validation
  HoldReport hold;       ///< the full validation of the planned grasp (empty when not planned)
  double epsilon = 0.0;
};

struct GraspingReport {
  std::vector<TestObject> objects;
  std::vector<std::string> hands;
  std::vector<double> tip_force_n;  ///< per hand, its first fingertip's max_force_n (for the report)
  std::vector<GraspingResult> results;
  double wall_s = 0.0;
  /// The table, the per-hand summary and the check of the seed's conclusions.
  std::string markdown() const;
};

/// Runs the test on `threads` threads (each (object, hand, grasp) is independent). A job that throws
/// (a malformed hand or object) is recorded and the whole run then throws ModelError with the first
/// message, after every worker has finished.
GraspingReport run_grasping_test(const std::vector<const HandModel*>& hands, const std::vector<TestObject>& objects, int threads = 2);

}  // namespace telegrasp
