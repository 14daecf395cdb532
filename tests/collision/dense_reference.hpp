// A dense, independent reference for collision distances (tests only): every primitive is a core (a
// box, a segment, a point) swept by a radius (0 for boxes; capsules and spheres their radius); the
// surface of one shape's core is sampled densely (a box's six faces, a segment along its length) and
// each sample's exact signed point-to-core distance to the other shape is taken, in both directions.
// The sampling is a branch and bound: cells of the surface are split until their half-diagonal is at
// most e, and a cell is dropped only when the distance being 1-Lipschitz proves that none of its
// points can beat the best sample (so it is the dense grid of covering radius e, without evaluating
// the cells that cannot hold the minimum). It shares no code with any backend (only the model and
// telegrasp's forward kinematics).
//
// What it proves, per shape pair (units m, frame the hand base B), with e = spacing/√2:
//   ref >= 0:  the true distance d lies in [ref − e, ref] (the sampled minimum is an upper bound);
//   ref < 0:   the shapes interpenetrate, by a penetration depth of at least −ref (a sample lies −ref
//              deep inside the other shape);
//   and when the shapes interpenetrate, ref <= e.
// A coarse pass (8 e) gives cheap lower bounds for pairs that need no exact value.
// Supports boxes, capsules and spheres (the bundled hands' primitives); throws for other kinds.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "telegrasp/collision/allowed_collisions.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp::test {

class DenseReference {
 public:
  explicit DenseReference(const HandModel& model, double spacing_m = 0.1e-3);
  /// Poses the shapes for actuators a (clamped to the limits, as the backends do).
  void set_configuration(const Eigen::VectorXd& a);
  /// The signed reference value of link pair (a, b) (any pair, allowed or not; min over its shape pairs);
  /// +infinity when a link has no shapes.
  double pair(int link_a, int link_b);
  /// A lower bound on the pair's distance (clamped at 0: a lower bound on max(distance, 0)) from
  /// bounding spheres and the coarse sampling; +infinity when a link has no shapes.
  double lower_bound(int link_a, int link_b) const;
  double covering_radius() const { return e_; }
  bool has_shapes(int link) const;

 private:
  struct Cell {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();  // in S
  };
  struct Shape {
    int link;
    int kind;                                        // 0 box, 1 segment (capsule, sphere)
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box half extents
    double half_length = 0.0, radius = 0.0;          // segment half length (along S's z), sweep radius
    double bound_r = 0.0;                            // bounding sphere about the shape origin
    std::vector<Cell> cells;                         // the core's surface, the initial grid
    Pose X_BS;
  };
  double surface_min(const Shape& P, const Shape& Q, double e, double* lower) const;
  double shape_pair(const Shape& A, const Shape& B, double e, double* lower) const;
  double shape_lower_bound(const Shape& A, const Shape& B) const;
  double to_core(const Eigen::Vector3d& p_B, const Shape& S) const;  // signed point-to-core distance
  const HandModel& model_;
  KinematicsData data_;
  std::vector<Shape> shapes_;
  Eigen::VectorXd lo_, hi_;
  double e_ = 0.0, e_coarse_ = 0.0;
};

}  // namespace telegrasp::test
