// Hold validation in the Bullet world (issue 5): close a grasp on an object until the contact forces
// settle, then test it.
//
// Procedure (all in the hand's base frame H, which is the world frame of the simulation; gravity is
// turned instead of the hand, the equivalent of holding the hand in six orientations):
//  1. Close. Gravity off; the object at X_HO, held in place (fix_object_while_closing); the hand at
//     the grasp's open configuration; the command moves from open towards close at the actuators'
//     speed limits. close is normally beyond the object (the Robotiq closes to its stops; every motor
//     is force-limited), so the fingers stop on the object and press with their force limit. Settled
//     when every joint turns slower than 0.05 rad/s and the object moves slower than 2 mm/s for 50 ms
//     (at most settle_max_s after the command has arrived); then the object is released into the
//     fingers and settles again. Grasped: at least two of {fingers, palm} touch the object and it
//     moved < 3 cm.
//  2. Gravity in six directions (+x, +y, +z, −x, −y, −z of H, in that order so that each turn is 90°),
//     turned over turn_s, then held phase_s each. Per phase: slip = largest displacement of the centre
//     of mass from where it was before the turn, rotation = largest rotation angle (a non-finite state
//     counts as infinite slip).
//  3. Shake: gravity along the approach axis (pulling the object out of the hand) plus a sinusoidal
//     hand acceleration, shake_accel_mps2 at shake_hz, along x, y and z of H in turn (phase_s in all).
//     The hand is fixed-base in the simulation, so the shake acts on the object as the pseudo-force
//     −m·a(t); the hand's own links do not feel it (their motors are far stronger than the fingers'
//     inertial loads).
//  4. Growing load (a fresh close): gravity along the approach axis plus a force along it that grows
//     as W·(2^(t/load_doubling_s) − 1), W the object's weight, until the object slips (slip > slip_limit
//     or rotation > rotation_limit) or the force reaches load_max_n. Maximum payload: the total load
//     (weight + force) when the displacement first passed 1 mm, divided by g.
// Held: the grasp closed and every gravity and shake phase stayed within slip_limit_m (5 mm) and
// rotation_limit_rad (5°) — the "slip < 5 mm and rotation < 5° over 2 s" per phase.
// Maximum contact force: the largest total normal force one hand link exerts on the object at any
// step of any phase (N), to compare with a per-object damage limit.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp {

struct HoldOptions {
  SimOptions sim;
  double settle_max_s = 1.0;
  /// Hold the object in place while the fingers close (as a fixture or the table would; a light object
  /// is otherwise knocked away by the first finger to arrive), release it once the joints settle.
  bool fix_object_while_closing = true;
  double turn_s = 0.2;
  double phase_s = 2.0;
  double slip_limit_m = 0.005;
  double rotation_limit_rad = 5.0 * 3.14159265358979323846 / 180.0;
  bool gravity_test = true;
  bool shake_test = true;
  bool load_test = true;
  double shake_accel_mps2 = 5.0;
  double shake_hz = 3.0;
  double load_doubling_s = 0.5;
  double load_max_n = 400.0;
  double g_mps2 = 9.81;
};

/// What to hold and how: the object posed in the hand base frame, the open configuration to start
/// from and the command to close towards (actuator units of the hand's actuation file).
struct HoldCase {
  std::string grasp;  ///< for reports
  SimObject object;
  Pose X_HO;
  Eigen::VectorXd a_open, a_close;
  Eigen::Vector3d approach_H = Eigen::Vector3d::UnitY();  ///< unit: from the palm towards the object
};

struct HoldPhase {
  std::string name;  ///< "gravity +x", ..., "shake"
  double slip_m = 0.0, rotation_rad = 0.0;
  bool held = false;
};

struct HoldReport {
  bool grasped = false;
  bool held = false;
  std::string reason;                       ///< why not held (empty when held)
  double slip_m = 0.0, rotation_rad = 0.0;  ///< worst phase
  double max_payload_kg = 0.0;
  bool payload_at_cap = false;  ///< the load reached load_max_n without a slip
  double max_contact_force_n = 0.0;
  std::vector<std::string> finger_names;  ///< the hand's fingertips, then "palm"
  std::vector<int> contacts_per_finger;   ///< hand links of each finger touching the object after closing
  std::vector<HoldPhase> phases;
  Eigen::VectorXd q_settled;  ///< joint positions after closing (HandModel q order)
  double sim_time_s = 0.0, wall_time_s = 0.0;
};

/// Per hand link: the fingertip whose chain moves it, or −1 (palm and fixed links).
std::vector<int> finger_of_links(const HandModel& model);

/// The hold validation above. Throws ModelError for a malformed case (wrong vector sizes, non-finite
/// values, an empty object, a mass outside 1e-4 … 1e4 kg) or options out of range (including a
/// non-identity sim.X_WB); everything the physics does is reported, never thrown.
HoldReport evaluate_hold(const HandModel& model, const HoldCase& c, const HoldOptions& options = {});

/// The approach axis of a grasp, unit, in H: the declared palm normal (actuation file `palm`), else
/// the direction from the base link's origin to the centroid of the fingertips at a_closed.
Eigen::Vector3d grasp_approach(const HandModel& model, const Eigen::VectorXd& a_closed);

/// The direction in H along which the fingers of a grasp mostly close (perpendicular to the approach):
/// the principal axis of the fingertip displacements from open to closed. A cylinder is placed with its
/// axis along approach × closing so the fingers wrap around it.
Eigen::Vector3d grasp_closing_axis(const HandModel& model, const Eigen::VectorXd& a_open, const Eigen::VectorXd& a_closed);

/// The command a hold closes towards: from open through closed, extended until an actuator reaches
/// its limit (the fingers stop on the object and press with their force limit).
Eigen::VectorXd closing_command(const HandModel& model, const Eigen::VectorXd& a_open, const Eigen::VectorXd& a_closed);

/// A hold case for one of the hand's grasp poses (grasp_poses by snake_case name) and an object: the
/// object's symmetry axis (its O z) along approach × closing axis; for power grasps on the approach
/// axis through the palm point, its back against the palm; for precision grasps half-way between the
/// two opposing groups of the closed pose's moving fingertips (split along the closing axis); then moved out along the approach (and
/// shifted along its axis by up to ±3 cm) until 2 mm clear of the open hand. A grasp the hand has no pose for uses its mode (seed 001 Table
/// 1): open at the mode's ready configuration, closed half-way along the mode's closing direction to the actuator limits. A pose named in
/// the actuation file but not in the taxonomy is placed as a power grasp. Throws ModelError naming the grasp when it is neither, when the
/// hand lacks the grasp's mode, or when no placement within 20 cm of the palm clears the open hand.
HoldCase make_hold_case(const HandModel& model, const std::string& grasp, const SimObject& object);

/// The support of an object along a unit direction d of its frame O: max over its pieces of p·d (m).
double object_support(const SimObject& object, const Eigen::Vector3d& d_O);

}  // namespace telegrasp
