// The const description of a hand: kinematic tree, actuators and their coupling to joints, fingertip
// frames, control modes and collision geometry. Built once by load_hand() (loader.hpp); every
// real-time algorithm takes it by const reference and writes into a pre-sized workspace.
//
// Units: lengths in m, angles in rad, forces in N, time in s. Actuator values are in the unit the
// actuation file declares (Actuator::unit), e.g. Robotiq position counts 0–255 or SVH channel rad.
// Frames: B is the hand's base link (HandModel::links[0]); L a link; F a fingertip frame.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "telegrasp/util/pose.hpp"

namespace telegrasp {

/// Thrown by set-up code (loading, validation). The message names the file, the element or field and
/// what was expected, e.g. "robots/x/actuation.yaml:12: couplings[3].knots: expected strictly increasing ...".
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

/// A joint connects parent link P to child link C. The child frame is the joint frame J (the URDF
/// <origin>, X_PJ) moved by the joint: rotated by q about axis_J (revolute) or translated by q along it.
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Pose X_PJ;
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();  ///< unit vector in J (and in C)
  int axis_index = -1;                                ///< 0/1/2 when axis_J is ±x/±y/±z (fast path), otherwise -1
  double axis_sign = 1.0;                             ///< sign of that unit axis
  double lower = 0.0;                                 ///< rad or m; -inf for continuous joints
  double upper = 0.0;                                 ///< rad or m; +inf for continuous joints
  double max_velocity = 0.0;                          ///< rad/s or m/s, as the URDF says (0 when absent)
  double max_effort = 0.0;                            ///< N·m or N, as the URDF says (0 when absent)
  int q_index = -1;                                   ///< index into the joint vector q, -1 for fixed joints
  bool movable() const { return type != JointType::kFixed; }
};

struct CollisionShape {
  enum class Kind { kBox, kSphere, kCylinder, kCapsule, kMesh };
  Kind kind = Kind::kBox;
  int link = -1;
  Pose X_LS;                                           ///< shape frame S in link L (URDF <collision><origin>)
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< full edge lengths (box)
  double radius = 0.0;                                 ///< sphere, cylinder, capsule
  double length = 0.0;                                 ///< cylinder/capsule: length of the straight part along S's z
  std::string mesh_uri;                                ///< as written in the URDF
  std::filesystem::path mesh_path;                     ///< resolved file
  std::vector<Eigen::Vector3d> vertices_S;             ///< mesh vertices in S, scale applied (m)
  std::vector<std::array<int, 3>> triangles;           ///< mesh triangles (indices into vertices_S)
};

/// Mass and centre of mass of one link (the gravity term G(q), seed eqs. 12–13).
struct LinkInertia {
  double mass_kg = 0.0;
  Eigen::Vector3d com_L = Eigen::Vector3d::Zero();  ///< centre of mass in the link frame (m)
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< index into HandModel::joints, -1 for the base link
  int parent_link = -1;
  LinkInertia inertia;  ///< the URDF's <inertial> (mass 0 when the link has none)
};

struct Actuator {
  std::string name;
  std::string unit;  ///< e.g. "counts", "rad"
  double min = 0.0;
  double max = 0.0;
  double max_speed = 0.0;  ///< actuator units per second
  double home = 0.0;       ///< the open/rest value, in [min, max]
  /// The actuator drives a chain through a compliant linkage (the Robotiq's fingers): the couplings
  /// describe free motion; when a phalanx is blocked the next joint takes up the motion (simulation).
  bool underactuated = false;
};

/// How one movable joint follows one actuator: q = clamp(interp(a_knots → q_knots, a), lower, upper),
/// piecewise linear between knots and constant beyond the first and last knot. A joint that no
/// actuator drives is "held" at held_value (actuator = -1).
struct Coupling {
  int actuator = -1;
  std::vector<double> a_knots;  ///< strictly increasing actuator values
  std::vector<double> q_knots;  ///< joint values at those knots (rad or m)
  double held_value = 0.0;
};

/// A fingertip frame F: a point on the pad of a distal link and the pad's outward normal.
struct Fingertip {
  std::string name;
  int link = -1;
  Eigen::Vector3d p_LF = Eigen::Vector3d::Zero();  ///< pad centre in the link frame (m)
  Eigen::Vector3d n_L = Eigen::Vector3d::UnitX();  ///< outward pad normal in the link frame (unit)
  double max_force = 0.0;                          ///< N, largest Cartesian force the device renders/exerts at this tip (0: unknown)
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> workspace_B;  ///< AABB (min, max) in B, m
  std::vector<int> chain_joints;                                           ///< movable joints from the base to this tip's link, root first
};

/// Volume of a collision shape (m³): exact for primitives; half the bounding box for a mesh (used
/// only to share a mass among pieces).
double shape_volume(const CollisionShape& s);

/// A fingertip pad's in-plane axes in the link frame (unit): t1 = n × z_L (n × x_L when n ∥ z_L),
/// t2 = n × t1, n the pad normal. The tactile cells (simulated and estimated) are laid out on them.
void pad_axes(const Fingertip& tip, Eigen::Vector3d& t1_L, Eigen::Vector3d& t2_L);
/// Centre of tactile cell k (0…3) of a 2 × 2 grid of the given pitch centred on the pad, in the link
/// frame: c0 (−,−), c1 (+,−), c2 (−,+), c3 (+,+) in (t1, t2).
Eigen::Vector3d pad_cell_position(const Fingertip& tip, double pitch_m, int cell);

/// A control mode: a ready configuration (hand open, scissor/spread at the mode's angle) and the
/// actuator-space direction in which the mode closes (unit norm, zero for actuators the mode holds).
struct Mode {
  std::string name;
  std::string description;
  Eigen::VectorXd ready;    ///< na actuator values
  Eigen::VectorXd closing;  ///< na, unit norm
};

/// Linear glove → actuator map for the joint-to-joint mapper: a = offset + Σ gain_j · q_human_j.
struct JointMapEntry {
  int actuator = -1;
  std::vector<std::pair<std::string, double>> from;  ///< human_hand joint name, gain (actuator unit / rad)
  double offset = 0.0;                               ///< actuator unit
};

/// A predefined pose for one taxonomy grasp (pose mapper): the hand moves from open to closed as the
/// operator closes. Actuator values in the actuation file's units; unnamed actuators take the mode's
/// ready value (open) or the open value (closed).
struct GraspPose {
  std::string grasp;       ///< snake_case grasp name (seed 001 Table 1)
  Eigen::VectorXd open;    ///< na
  Eigen::VectorXd closed;  ///< na
  std::string where;       ///< "file:line" of the entry, for error messages
};

/// The palm, for placing objects (hold validation, grasp planning): a point on the palm's centre line
/// and the palm's outward normal, in the base frame B. Declared by the actuation file's optional
/// `palm` entry; when absent, declared = false and users derive one (hold.cpp: the base origin and the
/// direction from it to the fingertips' centroid).
struct Palm {
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_B = Eigen::Vector3d::UnitZ();
  bool declared = false;
};

class HandModel {
 public:
  std::string name;
  std::string description;
  std::filesystem::path urdf_path;
  std::filesystem::path actuation_path;
  std::optional<double> nominal_hand_length;  ///< m; human hands scale with the operator's hand length
  double length_scale = 1.0;                  ///< applied to every length at load

  std::vector<Link> links;    ///< topological order; links[0] is the base link B
  std::vector<Joint> joints;  ///< joints[i] is the parent joint of links[i + 1]
  std::vector<int> q_joint;   ///< q index → joint index
  std::vector<Actuator> actuators;
  std::vector<Coupling> couplings;  ///< one per q index
  std::vector<Fingertip> fingertips;
  std::vector<Mode> modes;
  std::vector<CollisionShape> collision;
  /// Operator finger (thumb, index, middle, ring, pinky) → fingertip index or −1. From the actuation
  /// file's operator_fingers, else by equal names ("little" counts as pinky).
  std::array<int, 5> operator_fingertips{{-1, -1, -1, -1, -1}};
  std::vector<JointMapEntry> joint_mapping;  ///< empty: the hand has no joint-to-joint map
  std::vector<GraspPose> grasp_poses;        ///< may be empty (the pose mapper then uses the modes)
  Palm palm;

  int num_q() const { return static_cast<int>(q_joint.size()); }
  int num_actuators() const { return static_cast<int>(actuators.size()); }
  int num_fingertips() const { return static_cast<int>(fingertips.size()); }
  const std::string& base_link() const { return links.front().name; }

  /// Index lookups; -1 when absent.
  int find_link(std::string_view link_name) const;
  int find_joint(std::string_view joint_name) const;
  int find_q(std::string_view joint_name) const;
  int find_actuator(std::string_view actuator_name) const;
  int find_fingertip(std::string_view fingertip_name) const;
  int find_mode(std::string_view mode_name) const;

  /// Actuators whose value moves fingertip f (sorted).
  std::vector<int> actuators_moving(int fingertip) const;

  /// Default joint vector for analysis: 0, or the nearest limit when 0 is outside the limits.
  Eigen::VectorXd default_joints() const;
  /// Actuator home values.
  Eigen::VectorXd home_actuators() const;
};

/// A hand model shared, immutably, by everything built on it: every object that keeps a model (checkers,
/// planners, mappers, drivers, the Bullet world, the feedback) holds one of these, so no object outlives
/// its model whatever the destruction order. Their overloads taking `const HandModel&` share a copy.
using HandModelPtr = std::shared_ptr<const HandModel>;
/// A shared copy of model (set-up only).
inline HandModelPtr share(const HandModel& model) { return std::make_shared<const HandModel>(model); }

/// Per link: mass = density × the volume of its collision shapes (at least min_mass_kg), centre of
/// mass at their volume-weighted centre. The Bullet world builds its links from this; the feedback's
/// gravity term uses the same numbers so that the two agree.
std::vector<LinkInertia> collision_volume_inertia(const HandModel& model, double density_kg_per_m3, double min_mass_kg);

/// Per link: the URDF's <inertial> values (Link::inertia).
std::vector<LinkInertia> urdf_inertia(const HandModel& model);

}  // namespace telegrasp
