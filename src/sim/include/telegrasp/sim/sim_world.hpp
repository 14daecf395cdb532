// The simulated world (issue 5): a hand, objects and optionally a table in Bullet 3.24.
//
// The hand is a fixed-base btMultiBody built from the same HandModel as everything else: one link per
// URDF link, revolute/prismatic/fixed joints with the URDF's frames and limits, the collision
// primitives as colliders, and a position motor per movable joint whose force is limited (below).
// Actuator commands go through the hand's couplings to joint targets, so SVH couplings are enforced
// by construction. An actuator marked under-actuated in the actuation file (the Robotiq's fingers)
// is emulated: when a phalanx is blocked, it keeps pressing where it stopped and the next joint
// driven by the same actuator takes up the travel it could not make (see SimWorld::command).
//
// Frames and units: W is the world frame (z up, gravity −z by default); the hand's base B sits at
// SimOptions::X_WB; object poses X_WO are the pose of the object's own frame O (its URDF/mesh frame,
// not its centre of mass). SI units throughout; actuator values in the actuation file's units.
//
// Bullet headers stay inside sim_world.cpp (they are slow to compile).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

// Contact and solver settings (docs/sim.md shows how they were chosen): a 4 ms step with 15 solver
// iterations, friction anchors on every hand link and object (Bullet keeps a sticking contact point
// where it first touched and corrects drift back to it, so a held object does not creep or jitter
// through the fingers; it still slides once the friction cone is exceeded), no rolling or spinning
// friction, split impulse for penetration recovery, 0.5 mm collision margins.
struct SimOptions {
  double time_step_s = 1.0 / 250.0;  ///< fixed physics step
  int solver_iterations = 15;
  bool friction_anchors = true;
  Pose X_WB;  ///< hand base in the world
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0.0, 0.0, -9.81);
  double friction = 1.0;  ///< Coulomb coefficient, fingers and objects (rubber pads on plastic)
  double restitution = 0.0;
  double link_density = 1500.0;  ///< kg/m³ for hand links (URDF inertias are placeholders)
  double motor_gain = 0.3;       ///< position gain of the joint motors (Bullet's velocity-level kp)
  /// Joint torque limit = a fingertip's max_force_n × its lever arm from the joint (N·m), times this
  /// factor; the URDF effort limits are placeholders on the bundled hands.
  double torque_scale = 1.0;
  double block_error_rad = 0.03;  ///< under-actuation: a joint this far behind its target is blocked
  /// Under-actuated drives are not back-drivable (the Robotiq's worm gear): a stalled joint holds its
  /// position. 0: rigidly (a joint stop); > 0: against up to this factor times its torque limit, then
  /// it gives way. The gear's holding torque is not in the data sheets; the finite setting makes held
  /// objects jitter (34 mm/s spikes at 2.0 on the can of tests/sim), so the default is rigid.
  double backdrive_torque_factor = 0.0;
};

/// An object: one or more convex pieces (primitives or hulls), posed in the object frame O.
struct SimObject {
  std::string name;
  std::vector<CollisionShape> pieces;  ///< X_LS is the piece's pose in O; kMesh pieces use vertices_S (hull)
  double mass_kg = 0.1;                ///< 0: static (a table, an obstacle)
  double friction = -1.0;              ///< < 0: SimOptions::friction
};

SimObject make_sphere(const std::string& name, double radius_m, double mass_kg);
SimObject make_box(const std::string& name, const Eigen::Vector3d& size_m, double mass_kg);
/// A cylinder along O's z (a disk is a short one).
SimObject make_cylinder(const std::string& name, double radius_m, double length_m, double mass_kg);

struct SimContact {
  int link = -1;                                  ///< hand link index (HandModel::links), −1 when neither body is a hand link
  int object = -1;                                ///< object id, −1 for the hand itself
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< contact point on the object (or the other body)
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  ///< unit normal, pointing from the hand link into the object
  double normal_force_n = 0.0;                    ///< last step's normal impulse / time step
};

class SimWorld {
 public:
  SimWorld(HandModelPtr model, const SimOptions& options = {});
  /// Shares a copy of model.
  SimWorld(const HandModel& model, const SimOptions& options = {}) : SimWorld(share(model), options) {}
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// Adds an object at X_WO; returns its id. Throws ModelError naming the piece for an empty object, a
  /// mass outside 0 (static) or 1e-4 … 1e4 kg, non-finite poses or vertices, sizes outside (0, 10] m.
  int add_object(const SimObject& object, const Pose& X_WO);
  /// A static box whose top face is at height z_top (W), 1 m square.
  int add_table(double z_top_m);
  void remove_object(int id);
  Pose object_pose(int id) const;
  Eigen::Vector3d object_velocity(int id) const;   ///< linear velocity of the centre of mass (m/s)
  Eigen::Vector3d object_com(int id) const;        ///< centre of mass in W (m)
  void set_object_pose(int id, const Pose& X_WO);  ///< also zeroes its velocity
  /// A force on the object's centre of mass for the next steps (until changed), in W (N).
  void set_object_force(int id, const Eigen::Vector3d& f_W);
  /// A fixture for tests and calibration: the object may only translate along the world axes flagged
  /// and turn only when rotate (a plunger in a guide). All true: free (the default).
  void set_object_guide(int id, bool x, bool y, bool z, bool rotate);
  double object_mass(int id) const;
  void set_object_mass(int id, double mass_kg);

  void set_gravity(const Eigen::Vector3d& g_W);

  /// Actuator targets (clamped to the actuators' limits; non-finite values keep the previous target; a
  /// vector of the wrong size is ignored — drivers report it as a fault).
  void command(const Eigen::Ref<const Eigen::VectorXd>& a);
  /// Sets every joint to the coupled configuration of a (no dynamics) and makes it the target.
  void reset_hand(const Eigen::Ref<const Eigen::VectorXd>& a);
  void step(int steps = 1);
  double time_s() const;

  /// Joint positions (HandModel q order) and velocities.
  void joint_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) const;
  /// The joint targets the motors track after under-actuation (HandModel q order).
  const Eigen::VectorXd& joint_targets() const;
  /// Pose of a hand link frame in W.
  Pose link_pose(int link) const;
  /// Runs collision detection at the current state (no dynamics): does the object overlap a hand link
  /// (penetration deeper than depth_m)?
  bool object_touches_hand(int id, double depth_m = 0.0);
  /// The smallest signed distance between two hand links' colliders at the current state (m; < 0 in
  /// penetration), as Bullet's narrow phase computes it; +infinity when they are farther apart than
  /// max_m (or a link has no collider). For checking the collision layer against Bullet.
  double link_pair_distance(int link_a, int link_b, double max_m = 0.001);
  /// Collision detection at the current state without a step (kinematic use: grasp planning closes
  /// fingers with reset_hand and asks where they touch); the contacts carry no forces.
  const std::vector<SimContact>& detect_contacts();
  /// Contacts of the last step between the hand and objects (and between objects).
  const std::vector<SimContact>& contacts() const;
  /// Largest joint torque the motor of q index i may apply (N·m or N). Throws ModelError out of range.
  double joint_torque_limit(int qi) const;

  /// Torque (N·m, or N for a prismatic joint) the last step applied at joint qi (HandModel q order)
  /// through its motor, its limit stops and, on a ratcheted joint, its pressing torque — the hand's side
  /// of seed eq. 12 (τ = G(q) − J_cᵀ λ at rest). Throws ModelError out of range.
  double joint_torque(int qi) const;
  /// The mass and centre of mass of every hand link as built (collision_volume_inertia at
  /// SimOptions::link_density).
  const std::vector<LinkInertia>& link_inertia() const;

  const HandModel& model() const { return *model_; }
  const SimOptions& options() const { return options_; }

 private:
  struct Impl;  // Bullet state (sim_world.cpp)
  /// Fills impl_->contacts from the dispatcher's manifolds (forces = impulse / dt; 0 when dt is 0).
  void collect_contacts(double dt);

  HandModelPtr model_;
  SimOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace telegrasp
