// The collision checker (contract in collision_checker.hpp): bodies and pairs, culling by lower bounds,
// the exact narrow phase (narrow_phase.hpp for boxes, capsules and spheres; FCL for cylinders and
// meshes), the queries and the conservative-advancement step check.
#include "telegrasp/collision/collision_checker.hpp"

#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "fcl_geometry.hpp"

namespace telegrasp {

namespace {

using fcl::CollisionObjectd;

// Bounding sphere of a shape about its own frame origin.
double shape_radius(const CollisionShape& s) {
  using K = CollisionShape::Kind;
  switch (s.kind) {
    case K::kBox: return 0.5 * s.box_size.norm();
    case K::kSphere: return s.radius;
    case K::kCylinder: return std::hypot(s.radius, 0.5 * s.length);
    case K::kCapsule: return 0.5 * s.length + s.radius;
    case K::kMesh: {
      double r = 0;
      for (const auto& v : s.vertices_S) r = std::max(r, v.norm());
      return r;
    }
  }
  return 0;
}

// The oriented bounding box (and, for capsules and spheres, the segment and radius) of a body.
template <class B>
void set_obb(B& b, const CollisionShape& s) {
  using K = CollisionShape::Kind;
  b.is_box = s.kind != K::kMesh;
  b.is_true_box = s.kind == K::kBox;
  switch (s.kind) {
    case K::kBox: b.half = 0.5 * s.box_size; break;
    case K::kSphere:
      b.half = Eigen::Vector3d::Constant(s.radius);
      b.is_sphere = true;
      b.cap_r = s.radius;
      b.cap_half = 0.0;
      break;
    case K::kCylinder: b.half = Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length); break;
    case K::kCapsule:
      b.half = Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length + s.radius);
      b.is_capsule = true;
      b.cap_r = s.radius;
      b.cap_half = 0.5 * s.length;
      break;
    case K::kMesh: break;
  }
}
}  // namespace

struct CollisionChecker::Impl {
  struct Body {
    int link = -1;        // −1 for objects
    int object = -1;      // object id for objects
    Pose X_LS;            // shape in its link (objects: in B)
    double radius = 0.0;  // bounding sphere about the shape origin
    std::unique_ptr<CollisionObjectd> obj;
    Eigen::Vector3d c_B = Eigen::Vector3d::Zero();  // shape origin in B at the current configuration
    Eigen::Matrix3d R_BS = Eigen::Matrix3d::Identity();
    bool is_box = false;  // has an oriented bounding box (every primitive; not meshes)
    bool is_capsule = false;
    bool is_sphere = false;
    bool is_true_box = false;
    double cap_r = 0.0, cap_half = 0.0;              // capsule/sphere radius, half segment length (along S's z)
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  // OBB half extents in S
    bool active = true;
  };
  struct LinkGroup {  // the shape pairs of one (link|object, link|object) pair, contiguous in pairs
    int la, lb;
    int first, count;
  };
  struct Pair {
    int i, j;    // bodies
    int la, lb;  // report indices (link, or −1 − object)
    int group;   // index into coeff_ (per link pair) for the motion bound
  };
  struct Object {
    std::string name;
    std::vector<int> touch_allowed;
  };

  explicit Impl(const HandModel& m) : model(m), data(m) {}

  const HandModel& model;
  AllowedCollisions acm_copy;
  KinematicsData data;
  std::vector<Body> bodies;
  std::vector<Object> objects;
  std::vector<Pair> pairs;
  std::vector<LinkGroup> groups;
  // Bounding sphere of each link's shapes (centre in the link frame, radius) and its centre in B.
  std::vector<Eigen::Vector3d> link_c_L, link_c_B;
  std::vector<double> link_r;
  std::vector<double> group_bound;
  Eigen::VectorXd lo, hi, a_cur, a_tmp, da, a_step0;
  // Motion bound: disp(link L) ≤ Σ_j reach(L, j)·s_j·|Δa_act(j)|, s_j the largest coupling slope of
  // joint j over the step's actuator interval (piecewise-linear knots), reach the lever arm bound.
  Eigen::MatrixXd reach;                    // links × nq (prismatic joints: 1)
  Eigen::VectorXd step_slope, piece_slope;  // nq, per step (rest of the step, current piece)
  Eigen::VectorXd link_step, link_piece;    // links, per step
  std::vector<double> group_piece;
  std::vector<int> q_actuator;      // nq
  std::vector<unsigned char> hint;  // per pair: the separating axis to try first (speed only; see lower_bound)
  fcl::DistanceRequestd dreq;
  fcl::DistanceResultd dres;

  int report_index(const Body& b) const { return b.link >= 0 ? b.link : -1 - b.object; }

  void rebuild_pairs() {
    pairs.clear();
    groups.clear();
    std::vector<Pair> all;
    for (size_t i = 0; i < bodies.size(); ++i)
      for (size_t j = i + 1; j < bodies.size(); ++j) {
        const Body& A = bodies[i];
        const Body& B = bodies[j];
        if (!A.active || !B.active) continue;
        if (A.link >= 0 && B.link >= 0) {
          if (A.link == B.link || acm_copy.allowed(A.link, B.link)) continue;
        } else if (A.link < 0 && B.link < 0) {
          continue;  // objects do not move relative to each other here
        } else {
          const Body& obj = A.link < 0 ? A : B;
          const Body& lnk = A.link < 0 ? B : A;
          const auto& ta = objects[static_cast<size_t>(obj.object)].touch_allowed;
          if (std::find(ta.begin(), ta.end(), lnk.link) != ta.end()) continue;
        }
        Pair p{static_cast<int>(i), static_cast<int>(j), report_index(A), report_index(B), 0};
        if (p.la > p.lb) std::swap(p.la, p.lb), std::swap(p.i, p.j);
        all.push_back(p);
      }
    std::stable_sort(all.begin(), all.end(), [](const Pair& x, const Pair& y) { return std::tie(x.la, x.lb) < std::tie(y.la, y.lb); });
    for (const Pair& p : all) {
      if (groups.empty() || groups.back().la != p.la || groups.back().lb != p.lb)
        groups.push_back({p.la, p.lb, static_cast<int>(pairs.size()), 0});
      pairs.push_back(p);
      ++groups.back().count;
    }
    group_bound.assign(groups.size(), 0.0);
    group_piece.assign(groups.size(), 0.0);
    hint.assign(pairs.size(), 0);
  }

  void pose_bodies() {
    for (Body& b : bodies) {
      if (b.link < 0) continue;
      const Pose X_BS = data.X_BL[static_cast<size_t>(b.link)] * b.X_LS;
      b.c_B = X_BS.p;
      b.R_BS = X_BS.R;
      // FCL's transform is needed only for the shapes FCL decides (cylinders, meshes): set lazily.
    }
    for (size_t l = 0; l < link_c_L.size(); ++l) link_c_B[l] = data.X_BL[l] * link_c_L[l];
  }

  // Whether two spheres (centre offset d, radii summing to r) are farther apart than `enough`:
  // |d| − r > enough, decided on squares (no square root for the many pairs that are far apart).
  static bool sphere_beyond(const Eigen::Vector3d& d, double r, double enough) {
    const double reach = enough + r;
    return reach < 0.0 || d.squaredNorm() > reach * reach;
  }

  // Centre and radius of a group member's bounding sphere in B: links use their link sphere; objects
  // (report index −1 − id) their own shape's.
  double member_sphere(int idx, Eigen::Vector3d& c) const {
    if (idx >= 0) {
      c = link_c_B[static_cast<size_t>(idx)];
      return link_r[static_cast<size_t>(idx)];
    }
    for (const Body& b : bodies)
      if (b.link < 0 && b.object == -1 - idx) {
        c = b.c_B;
        return b.radius;
      }
    c.setZero();
    return 1e9;
  }
  // The gap between the group's two bounding spheres (a lower bound on all its pairs' distances).
  double group_lower_bound(const LinkGroup& g) const {
    Eigen::Vector3d ca, cb;
    const double ra = member_sphere(g.la, ca), rb = member_sphere(g.lb, cb);
    return (ca - cb).norm() - ra - rb;
  }
  // group_lower_bound(g) > enough.
  bool group_beyond(const LinkGroup& g, double enough) const {
    Eigen::Vector3d ca, cb;
    const double ra = member_sphere(g.la, ca), rb = member_sphere(g.lb, cb);
    return sphere_beyond(ca - cb, ra + rb, enough);
  }

  // Lower bound on the distance of a shape pair, B: the larger of the bounding-sphere gap and — for two
  // capsules — their exact segment distance less the radii, or — for two shapes with oriented bounding
  // boxes — the largest separating-axis gap of those boxes (box_separation; a projection gap of
  // enclosing boxes never exceeds the distance). Meshes: the sphere gap only.
  //
  // Returns B when B <= enough, else +infinity ("beyond enough"). So the value is a function of the
  // configuration and `enough` only: callers compare it with `enough` or use it when it is within.
  // hint[k] (the axis with the largest gap when pair k was last bounded) is tried first: it only
  // decides how soon an axis beyond `enough` is found; when none is, every axis is evaluated and B is
  // their maximum, whatever the order.
  double lower_bound(const Pair& p, double enough = std::numeric_limits<double>::infinity()) {
    constexpr double kBeyond = std::numeric_limits<double>::infinity();
    const Body& A = bodies[static_cast<size_t>(p.i)];
    const Body& B = bodies[static_cast<size_t>(p.j)];
    const Eigen::Vector3d t = B.c_B - A.c_B;
    if (sphere_beyond(t, A.radius + B.radius, enough)) return kBeyond;
    const double lb = t.norm() - A.radius - B.radius;
    if (lb > enough) return kBeyond;
    if (!A.is_box || !B.is_box) return lb;
    if (A.is_capsule && B.is_capsule) {  // exact: segment distance minus the radii
      const double d =
          std::max(lb, segment_distance(A.c_B, A.cap_half * A.R_BS.col(2), B.c_B, B.cap_half * B.R_BS.col(2)) - A.cap_r - B.cap_r);
      return d > enough ? kBeyond : d;
    }
    unsigned char& first = hint[static_cast<size_t>(&p - pairs.data())];
    double gap = box_axis_gap(A.R_BS, A.half, B.R_BS, B.half, t, first);
    if (gap > enough) return kBeyond;
    int best = first;
    for (int axis = 0; axis < kBoxAxes; ++axis) {
      if (axis == first) continue;
      const double g = box_axis_gap(A.R_BS, A.half, B.R_BS, B.half, t, axis);
      if (g > gap) {
        gap = g, best = axis;
        if (gap > enough) {
          first = static_cast<unsigned char>(axis);
          return kBeyond;
        }
      }
    }
    first = static_cast<unsigned char>(best);  // the largest gap: the likeliest to separate next time
    return std::max(lb, gap);
  }

  // The narrow phase: the exact distance of a pair (0 when touching or interpenetrating). Boxes,
  // capsules and spheres by narrow_phase.hpp (box–box: the separating-axis test decides overlap, else
  // vertex–face and edge–edge distances; capsule/sphere–box: the segment–box distance less the radius;
  // capsules and spheres: segment distances); cylinders and meshes by FCL's distance.
  double exact(const Pair& p) {
    const Body& A = bodies[static_cast<size_t>(p.i)];
    const Body& B = bodies[static_cast<size_t>(p.j)];
    const bool a_seg = A.is_capsule || A.is_sphere, b_seg = B.is_capsule || B.is_sphere;
    const bool a_box = A.is_true_box, b_box = B.is_true_box;
    if (a_seg && b_seg)
      return std::max(0.0, segment_distance(A.c_B, A.cap_half * A.R_BS.col(2), B.c_B, B.cap_half * B.R_BS.col(2)) - A.cap_r - B.cap_r);
    if (a_box && b_box) {
      if (box_separation(A.R_BS, A.half, B.R_BS, B.half, B.c_B - A.c_B) <= 0.0) return 0.0;  // no separating axis: they intersect
      return box_box_distance(A.c_B, A.R_BS, A.half, B.c_B, B.R_BS, B.half);
    }
    if ((a_seg && b_box) || (a_box && b_seg)) {
      const Body& S = a_seg ? A : B;
      const Body& X = a_seg ? B : A;
      return std::max(0.0, segment_box_distance(S.c_B, S.cap_half * S.R_BS.col(2), X.c_B, X.R_BS, X.half) - S.cap_r);
    }
    for (const Body* b : {&A, &B}) b->obj->setTransform(to_fcl(Pose{b->R_BS, b->c_B}));
    dres.clear();
    const double d = fcl::distance(A.obj.get(), B.obj.get(), dreq, dres);
    return std::isfinite(d) ? std::max(d, 0.0) : 0.0;  // FCL: −1 when overlapping (GJK path) → contact
  }

  // The group (tested link or object pair) of report indices a < b, or −1.
  int find_group(int a, int b) const {
    for (size_t g = 0; g < groups.size(); ++g)
      if (groups[g].la == a && groups[g].lb == b) return static_cast<int>(g);
    return -1;
  }

  // Slope bound of coupling c over [lo, hi]: the pieces overlapping the open interval (a piece that only
  // touches an end does not count), or those containing lo when the interval is a point.
  static double piece_slope_bound(const Coupling& c, double lo, double hi) {
    double m = 0.0;
    for (size_t k = 1; k < c.a_knots.size(); ++k) {
      const bool overlaps = lo < hi ? (c.a_knots[k] > lo && c.a_knots[k - 1] < hi) : (c.a_knots[k] >= lo && c.a_knots[k - 1] <= lo);
      if (overlaps) m = std::max(m, std::abs((c.q_knots[k] - c.q_knots[k - 1]) / (c.a_knots[k] - c.a_knots[k - 1])));
    }
    return 1.01 * m;
  }
  // Motion bounds per unit of step fraction from fraction s of the step a0 → a0 + step: link_step over
  // the rest of the step [s, 1], link_piece up to the next coupling knot any moving joint reaches
  // (returned; within it every joint moves at a constant rate, so the bound there is tight).
  double prepare_at(const Eigen::VectorXd& a0, const Eigen::VectorXd& step, double s) {
    double s_knot = 1.0;
    for (int qi = 0; qi < step_slope.size(); ++qi) {
      const int act = q_actuator[static_cast<size_t>(qi)];
      if (act < 0 || step[act] == 0.0) continue;
      const Coupling& c = model.couplings[static_cast<size_t>(qi)];
      const double x = a0[act] + s * step[act];
      for (double k : c.a_knots) {
        const double sk = s + (k - x) / step[act];
        if (sk > s + 1e-12 && sk < s_knot) s_knot = sk;
      }
    }
    for (int qi = 0; qi < step_slope.size(); ++qi) {
      const int act = q_actuator[static_cast<size_t>(qi)];
      if (act < 0 || step[act] == 0.0) {
        step_slope[qi] = piece_slope[qi] = 0.0;
        continue;
      }
      const Coupling& c = model.couplings[static_cast<size_t>(qi)];
      const double x = a0[act] + s * step[act], x1 = a0[act] + step[act], xk = a0[act] + s_knot * step[act];
      step_slope[qi] = piece_slope_bound(c, std::min(x, x1), std::max(x, x1)) * std::abs(step[act]);
      piece_slope[qi] = piece_slope_bound(c, std::min(x, xk), std::max(x, xk)) * std::abs(step[act]);
    }
    link_step.noalias() = reach * step_slope;
    link_piece.noalias() = reach * piece_slope;
    return s_knot;
  }
  double link_bound(int link) const { return link < 0 ? 0.0 : link_step[link]; }
  double link_piece_bound(int link) const { return link < 0 ? 0.0 : link_piece[link]; }
};

CollisionChecker::CollisionChecker(HandModelPtr model_ptr, const AllowedCollisions& allowed)
    : model_(std::move(model_ptr)), impl_(std::make_unique<Impl>(*model_)) {
  const HandModel& model = *model_;
  Impl& I = *impl_;
  I.acm_copy = allowed;
  const int na = model.num_actuators();
  I.lo.resize(na);
  I.hi.resize(na);
  for (int i = 0; i < na; ++i) {
    I.lo[i] = model.actuators[static_cast<size_t>(i)].min;
    I.hi[i] = model.actuators[static_cast<size_t>(i)].max;
  }
  I.a_cur = model.home_actuators();
  I.a_tmp = I.a_step0 = I.a_cur;
  I.da = Eigen::VectorXd::Zero(na);
  std::vector<double> link_radius(model.links.size(), 0.0);
  for (const CollisionShape& s : model.collision) {
    Impl::Body b;
    b.link = s.link;
    b.X_LS = s.X_LS;
    b.radius = shape_radius(s) * (1.0 + 1e-9) + 1e-9;
    b.obj = std::make_unique<CollisionObjectd>(
        make_fcl_geometry(s, "collision shape on link " + model.links[static_cast<size_t>(s.link)].name));
    set_obb(b, s);
    I.bodies.push_back(std::move(b));
    link_radius[static_cast<size_t>(s.link)] = std::max(link_radius[static_cast<size_t>(s.link)], s.X_LS.p.norm() + shape_radius(s));
  }
  // Lever-arm bounds: reach(L, j) = the sum of the joint offsets between j and L plus L's geometry
  // radius (prismatic travel downstream added to the reach; a prismatic joint itself moves points by
  // |Δq|, reach 1).
  const int nq = model.num_q();
  I.reach = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(model.links.size()), nq);
  I.step_slope = I.piece_slope = Eigen::VectorXd::Zero(nq);
  I.link_step = I.link_piece = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.links.size()));
  I.q_actuator.assign(static_cast<size_t>(nq), -1);
  for (int qi = 0; qi < nq; ++qi) I.q_actuator[static_cast<size_t>(qi)] = model.couplings[static_cast<size_t>(qi)].actuator;
  for (size_t L = 1; L < model.links.size(); ++L) {
    double r = link_radius[L];
    int link = static_cast<int>(L);
    while (link > 0) {
      const Joint& j = model.joints[static_cast<size_t>(model.links[static_cast<size_t>(link)].parent_joint)];
      if (j.movable()) {
        I.reach(static_cast<Eigen::Index>(L), j.q_index) = j.type == JointType::kPrismatic ? 1.0 : r;
        if (j.type == JointType::kPrismatic) r += std::max(std::abs(j.lower), std::abs(j.upper));
      }
      r += j.X_PJ.p.norm();
      link = j.parent_link;
    }
  }
  // Bounding sphere per link: centre at the mean of its shape origins, radius reaching every shape.
  I.link_c_L.assign(model.links.size(), Eigen::Vector3d::Zero());
  I.link_c_B = I.link_c_L;
  I.link_r.assign(model.links.size(), 0.0);
  std::vector<int> count(model.links.size(), 0);
  for (const auto& b : I.bodies) I.link_c_L[static_cast<size_t>(b.link)] += b.X_LS.p, ++count[static_cast<size_t>(b.link)];
  for (size_t l = 0; l < model.links.size(); ++l)
    if (count[l]) I.link_c_L[l] /= count[l];
  for (const auto& b : I.bodies)
    I.link_r[static_cast<size_t>(b.link)] =
        std::max(I.link_r[static_cast<size_t>(b.link)], (b.X_LS.p - I.link_c_L[static_cast<size_t>(b.link)]).norm() + b.radius);
  I.dreq.enable_nearest_points = false;
  I.dreq.enable_signed_distance = false;
  I.rebuild_pairs();
  set_configuration(I.a_cur);
}

CollisionChecker::~CollisionChecker() = default;

int CollisionChecker::add_object(const std::string& name, const CollisionShape& shape, const Pose& X_BO,
                                 const std::vector<int>& touch_allowed) {
  Impl& I = *impl_;
  Impl::Body b;
  b.object = static_cast<int>(I.objects.size());
  b.X_LS = X_BO;
  b.radius = shape_radius(shape) * (1.0 + 1e-9) + 1e-9;
  b.obj = std::make_unique<CollisionObjectd>(make_fcl_geometry(shape, "object " + name));
  b.obj->setTransform(to_fcl(X_BO));
  b.c_B = X_BO.p;
  b.R_BS = X_BO.R;
  set_obb(b, shape);
  I.objects.push_back({name, touch_allowed});
  I.bodies.push_back(std::move(b));
  I.rebuild_pairs();
  return static_cast<int>(I.objects.size()) - 1;
}

void CollisionChecker::set_object_pose(int id, const Pose& X_BO) {
  for (auto& b : impl_->bodies)
    if (b.link < 0 && b.object == id) {
      b.X_LS = X_BO;
      b.c_B = X_BO.p;
      b.R_BS = X_BO.R;
      b.obj->setTransform(to_fcl(X_BO));
    }
}

void CollisionChecker::remove_object(int id) {
  Impl& I = *impl_;
  I.bodies.erase(std::remove_if(I.bodies.begin(), I.bodies.end(), [id](const Impl::Body& b) { return b.link < 0 && b.object == id; }),
                 I.bodies.end());
  if (id >= 0 && id < static_cast<int>(I.objects.size())) I.objects[static_cast<size_t>(id)].name += " (removed)";
  I.rebuild_pairs();
}

void CollisionChecker::remove_objects() {
  Impl& I = *impl_;
  I.bodies.erase(std::remove_if(I.bodies.begin(), I.bodies.end(), [](const Impl::Body& b) { return b.link < 0; }), I.bodies.end());
  I.objects.clear();
  I.rebuild_pairs();
}

int CollisionChecker::num_objects() const { return static_cast<int>(impl_->objects.size()); }
const std::string& CollisionChecker::object_name(int id) const { return impl_->objects.at(static_cast<size_t>(id)).name; }
int CollisionChecker::num_tested_pairs() const { return static_cast<int>(impl_->pairs.size()); }

std::string CollisionChecker::body_name(int index) const {
  if (index >= 0) return model_->links.at(static_cast<size_t>(index)).name;
  return "object:" + object_name(-1 - index);
}

void CollisionChecker::set_configuration(const Eigen::Ref<const Eigen::VectorXd>& a) {
  Impl& I = *impl_;
  I.a_cur = a.cwiseMax(I.lo).cwiseMin(I.hi);
  actuators_to_joints(*model_, I.a_cur, I.data);
  forward_kinematics(*model_, I.data);
  I.pose_bodies();
}

void CollisionChecker::set_joints(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Impl& I = *impl_;
  I.data.q = q;
  forward_kinematics(*model_, I.data);
  I.pose_bodies();
}

bool CollisionChecker::in_collision(double margin) {
  Impl& I = *impl_;
  if (!(margin >= 0.0)) return true;  // NaN or negative margin: nothing is provably clear
  for (const Impl::LinkGroup& g : I.groups) {
    if (I.group_beyond(g, margin)) continue;
    for (int k = g.first; k < g.first + g.count; ++k) {
      const Impl::Pair& p = I.pairs[static_cast<size_t>(k)];
      if (I.lower_bound(p, margin) > margin) continue;
      if (I.exact(p) <= margin) return true;
    }
  }
  return false;
}

CollisionQuery CollisionChecker::query(double margin) {
  Impl& I = *impl_;
  CollisionQuery q;
  if (!(margin >= 0.0)) margin = 0.0;  // a NaN/negative margin reports plain contact
  q.min_distance_m = std::numeric_limits<double>::infinity();
  // Exact distances only for pairs whose lower bound could beat the current minimum or lies within
  // the margin (link-pair spheres first, then each shape pair's sphere/SAT/segment bound).
  for (const Impl::LinkGroup& g : I.groups) {
    if (I.group_beyond(g, std::max(margin, q.min_distance_m))) continue;
    for (int k = g.first; k < g.first + g.count; ++k) {
      const Impl::Pair& p = I.pairs[static_cast<size_t>(k)];
      const double enough = std::max(margin, std::min(q.min_distance_m, 1e9));
      const double lb = I.lower_bound(p, enough);
      if (lb > margin && lb >= q.min_distance_m) continue;
      const double d = I.exact(p);
      if (d < q.min_distance_m) {
        q.min_distance_m = d;
        q.closest_a = p.la;
        q.closest_b = p.lb;
      }
      if (d <= margin) {
        q.collision = true;
        if (q.num_colliding < CollisionQuery::kMaxReported) q.colliding[static_cast<size_t>(q.num_colliding)] = {p.la, p.lb};
        ++q.num_colliding;
      }
    }
  }
  if (!std::isfinite(q.min_distance_m)) q.min_distance_m = 0.0;  // nothing to test
  return q;
}

double CollisionChecker::pair_distance(int body_a, int body_b) {
  Impl& I = *impl_;
  if (body_a > body_b) std::swap(body_a, body_b);
  const int gi = I.find_group(body_a, body_b);
  if (gi < 0) return std::numeric_limits<double>::infinity();
  const Impl::LinkGroup& g = I.groups[static_cast<size_t>(gi)];
  double d = std::numeric_limits<double>::infinity();
  for (int k = g.first; k < g.first + g.count; ++k) {
    const Impl::Pair& p = I.pairs[static_cast<size_t>(k)];
    if (I.lower_bound(p, d) >= d) continue;  // cannot be closer than the pair's closest so far
    d = std::min(d, I.exact(p));
  }
  return d;
}

void CollisionChecker::link_clearances(std::vector<LinkClearance>& out) {
  Impl& I = *impl_;
  out.assign(model_->links.size(), LinkClearance{std::numeric_limits<double>::infinity(), -1, -1});
  // What a pair must beat to lower one of its links' clearances (objects have none of their own).
  auto need = [&](int la, int lb) {
    const double a = la >= 0 ? out[static_cast<size_t>(la)].min_distance_m : -1.0;
    return std::max(a, out[static_cast<size_t>(lb)].min_distance_m);
  };
  auto update = [&](int l, double d, int la, int lb) {
    if (l < 0) return;
    LinkClearance& c = out[static_cast<size_t>(l)];
    if (d < c.min_distance_m) c = LinkClearance{d, la, lb};
  };
  for (const Impl::LinkGroup& g : I.groups) {
    if (I.group_beyond(g, need(g.la, g.lb))) continue;
    for (int k = g.first; k < g.first + g.count; ++k) {
      const Impl::Pair& p = I.pairs[static_cast<size_t>(k)];
      const double enough = need(p.la, p.lb);
      if (I.lower_bound(p, enough) >= enough) continue;
      const double d = I.exact(p);
      update(p.la, d, p.la, p.lb);
      update(p.lb, d, p.la, p.lb);
    }
  }
}

void CollisionChecker::colliding_pairs(std::vector<std::pair<int, int>>& out, double margin) {
  Impl& I = *impl_;
  out.clear();
  for (const Impl::Pair& p : I.pairs) {
    if (I.lower_bound(p, margin) > margin) continue;
    if (I.exact(p) <= margin) {
      std::pair<int, int> pr{p.la, p.lb};
      if (pr.first > pr.second) std::swap(pr.first, pr.second);
      if (std::find(out.begin(), out.end(), pr) == out.end()) out.push_back(pr);
    }
  }
}

bool CollisionChecker::valid(const Eigen::Ref<const Eigen::VectorXd>& a, double margin) {
  Impl& I = *impl_;
  if (!a.allFinite()) return false;
  for (int i = 0; i < a.size(); ++i)
    if (a[i] < I.lo[i] - 1e-9 || a[i] > I.hi[i] + 1e-9) return false;
  set_configuration(a);
  return !in_collision(margin);
}

StepCheck CollisionChecker::check_step(const Eigen::Ref<const Eigen::VectorXd>& a0, const Eigen::Ref<const Eigen::VectorXd>& a1,
                                       double margin, int max_advances) {
  Impl& I = *impl_;
  StepCheck out;
  if (!a0.allFinite() || !a1.allFinite() || !(margin >= 0.0)) return out;  // refused, never "safe" by NaN
  const Eigen::VectorXd& lo = I.lo;
  const Eigen::VectorXd& hi = I.hi;
  I.da = a1.cwiseMax(lo).cwiseMin(hi) - a0.cwiseMax(lo).cwiseMin(hi);
  I.a_step0 = a0.cwiseMax(lo).cwiseMin(hi);
  I.prepare_at(I.a_step0, I.da, 0.0);
  // Motion bound per link pair for the whole step (the same for all its shape pairs).
  for (size_t g = 0; g < I.groups.size(); ++g)
    out.motion_bound_m = std::max(out.motion_bound_m, I.link_bound(I.groups[g].la) + I.link_bound(I.groups[g].lb));
  double s = 0.0;
  out.start_clearance_m = std::numeric_limits<double>::infinity();
  for (int it = 0; it < max_advances; ++it) {
    out.advances = it + 1;
    // Bounds from here: over the rest of the step (b), and up to the next coupling knot (bp, tighter,
    // valid for an advance of at most `piece`). A pair at distance d allows the advance
    // max((d − margin)/b, min((d − margin)/bp, piece)).
    const double piece = I.prepare_at(I.a_step0, I.da, s) - s;
    for (size_t g = 0; g < I.groups.size(); ++g) {
      I.group_bound[g] = I.link_bound(I.groups[g].la) + I.link_bound(I.groups[g].lb);
      I.group_piece[g] = I.link_piece_bound(I.groups[g].la) + I.link_piece_bound(I.groups[g].lb);
    }
    I.a_tmp = I.a_step0 + s * I.da;
    set_configuration(I.a_tmp);
    const double remaining = 1.0 - s;
    auto allowed = [&](double d, double b, double bp) {
      const double room = d - margin;
      const double far = b > 0 ? room / b : remaining;
      const double near = bp > 0 ? std::min(room / bp, piece) : piece;
      return std::max(far, near);
    };
    // The largest safe advance is the least allowed advance over pairs; anything ≥ remaining is
    // enough, so each pair's lower bound is refined only while it could still lower the current best.
    double advance = remaining;
    for (size_t gi = 0; gi < I.groups.size(); ++gi) {
      const Impl::LinkGroup& g = I.groups[gi];
      const double b = I.group_bound[gi], bp = I.group_piece[gi];
      // A pair farther than this cannot shorten the advance.
      const double need = margin + (advance <= piece ? bp : b) * advance;
      if (it == 0) {
        const double glb = I.group_lower_bound(g);
        out.start_clearance_m = std::min(out.start_clearance_m, std::max(glb, 0.0));
        if (glb > need) continue;
      } else if (I.group_beyond(g, need)) {
        continue;
      }
      for (int k = g.first; k < g.first + g.count; ++k) {
        const Impl::Pair& p = I.pairs[static_cast<size_t>(k)];
        // Farther than `need` (lower_bound's +infinity) the pair cannot shorten the advance.
        const double need_pair = margin + (advance <= piece ? bp : b) * advance;
        double d = I.lower_bound(p, need_pair);
        if (d > need_pair) continue;
        if (d <= margin) {
          // The bound cannot exclude a contact within the margin: the exact distance decides.
          d = I.exact(p);
          if (d <= margin) {
            out.reached = s;
            out.blocking_a = p.la;
            out.blocking_b = p.lb;
            if (it == 0) out.start_clearance_m = std::min(out.start_clearance_m, d);
            return out;
          }
        }
        const double adv = allowed(d, b, bp);
        if (adv < advance) {
          advance = adv;
          out.blocking_a = p.la;
          out.blocking_b = p.lb;
        }
      }
    }
    if (advance >= remaining) {
      out.safe = true;
      out.start_clearance_m = std::isfinite(out.start_clearance_m) ? out.start_clearance_m : 0.0;
      out.reached = 1.0;
      out.blocking_a = out.blocking_b = -1;
      set_configuration(a1);
      return out;
    }
    if (advance < 1e-6) break;  // creeping towards contact: not provably safe
    s += advance;
  }
  out.reached = s;
  return out;
}

}  // namespace telegrasp
