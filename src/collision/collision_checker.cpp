#include "telegrasp/collision/collision_checker.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

namespace telegrasp {

// ------------------------------------------------------------------------------ allowed collisions
bool AllowedCollisions::allowed(int a, int b) const {
  if (a > b) std::swap(a, b);
  for (const Entry& e : entries)
    if (e.link_a == a && e.link_b == b) return true;
  return false;
}

const char* AllowedCollisions::to_string(Reason r) {
  switch (r) {
    case Reason::kAdjacent: return "adjacent";
    case Reason::kDefault: return "default";
    case Reason::kAlways: return "always";
  }
  return "?";
}

namespace {

using fcl::CollisionGeometryd;
using fcl::CollisionObjectd;

std::shared_ptr<CollisionGeometryd> make_geometry(const CollisionShape& s) {
  using K = CollisionShape::Kind;
  switch (s.kind) {
    case K::kBox: return std::make_shared<fcl::Boxd>(s.box_size.x(), s.box_size.y(), s.box_size.z());
    case K::kSphere: return std::make_shared<fcl::Sphered>(s.radius);
    case K::kCylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case K::kCapsule: return std::make_shared<fcl::Capsuled>(s.radius, s.length);
    case K::kMesh: {
      if (s.vertices_S.empty() || s.triangles.empty())
        throw ModelError("collision mesh " + s.mesh_uri + ": no vertices loaded (load the model with meshes)");
      auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      m->beginModel(static_cast<int>(s.triangles.size()), static_cast<int>(s.vertices_S.size()));
      std::vector<Eigen::Vector3d> v(s.vertices_S.begin(), s.vertices_S.end());
      std::vector<fcl::Triangle> t;
      for (const auto& tri : s.triangles) t.emplace_back(tri[0], tri[1], tri[2]);
      m->addSubModel(v, t);
      m->endModel();
      return m;
    }
  }
  throw ModelError("unknown collision shape kind");
}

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

// Distance between segments p0 + s·u and q0 + t·v, s, t ∈ [−1, 1] (Ericson, Real-Time Collision Detection 5.1.9).
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& u, const Eigen::Vector3d& q, const Eigen::Vector3d& v) {
  // Parametrise as P(s) = p − u + s·2u, s ∈ [0, 1].
  const Eigen::Vector3d p1 = p - u, d1 = 2 * u, q1 = q - v, d2 = 2 * v, r = p1 - q1;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-18 && e <= 1e-18) return r.norm();
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (q1 + t * d2)).norm();
}

// Distance from point p to an oriented box (centre c, axes R columns, half extents h); 0 inside.
double point_box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = R.transpose() * (p - c);
  return (q.cwiseAbs() - h).cwiseMax(0.0).norm();
}

// Exact distance between two separated oriented boxes: the closest points of two disjoint convex
// polyhedra lie on a vertex–face, edge–edge (or lower-dimensional) pair, so the minimum over the 16
// vertex-to-box distances and the 144 edge–edge segment distances is the distance.
double box_box_distance(const Eigen::Vector3d& ca, const Eigen::Matrix3d& Ra, const Eigen::Vector3d& ha,
                        const Eigen::Vector3d& cb, const Eigen::Matrix3d& Rb, const Eigen::Vector3d& hb) {
  std::array<Eigen::Vector3d, 8> va, vb;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d s((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    va[static_cast<size_t>(k)] = ca + Ra * s.cwiseProduct(ha);
    vb[static_cast<size_t>(k)] = cb + Rb * s.cwiseProduct(hb);
  }
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {
    d = std::min(d, point_box_distance(va[static_cast<size_t>(k)], cb, Rb, hb));
    d = std::min(d, point_box_distance(vb[static_cast<size_t>(k)], ca, Ra, ha));
  }
  // Edges: vertex pairs differing in one bit; as (midpoint, half vector) for segment_distance.
  auto edges = [](const std::array<Eigen::Vector3d, 8>& v, std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 12>& e) {
    int n = 0;
    for (int k = 0; k < 8; ++k)
      for (int bit : {1, 2, 4})
        if (!(k & bit)) {
          const Eigen::Vector3d& a = v[static_cast<size_t>(k)];
          const Eigen::Vector3d& b = v[static_cast<size_t>(k | bit)];
          e[static_cast<size_t>(n++)] = {0.5 * (a + b), 0.5 * (b - a)};
        }
  };
  std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 12> ea, eb;
  edges(va, ea);
  edges(vb, eb);
  for (const auto& x : ea)
    for (const auto& y : eb) d = std::min(d, segment_distance(x.first, x.second, y.first, y.second));
  return d;
}

// Distance from the segment c ± u to an oriented box: the point–box distance is convex along the
// segment, so a ternary search converges to its minimum (to ~1e-12 of the segment length).
double segment_box_distance(const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& cb,
                            const Eigen::Matrix3d& Rb, const Eigen::Vector3d& hb) {
  double lo = -1.0, hi = 1.0;
  for (int it = 0; it < 80; ++it) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (point_box_distance(c + m1 * u, cb, Rb, hb) < point_box_distance(c + m2 * u, cb, Rb, hb)) hi = m2;
    else lo = m1;
  }
  return point_box_distance(c + 0.5 * (lo + hi) * u, cb, Rb, hb);
}

fcl::Transform3d to_fcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.R;
  T.translation() = X.p;
  return T;
}

}  // namespace

namespace {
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
    bool is_box = false;   // has an oriented bounding box (every primitive; not meshes)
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
    int i, j;        // bodies
    int la, lb;      // report indices (link, or −1 − object)
    int group;       // index into coeff_ (per link pair) for the motion bound
  };
  struct Object {
    std::string name;
    std::vector<int> touch_allowed;
  };

  explicit Impl(const HandModel& m) : model(m), data(m) {}

  const HandModel& model;
  const AllowedCollisions* acm = nullptr;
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
  Eigen::MatrixXd reach;       // links × nq (prismatic joints: 1)
  Eigen::VectorXd step_slope, piece_slope;  // nq, per step (rest of the step, current piece)
  Eigen::VectorXd link_step, link_piece;    // links, per step
  std::vector<double> group_piece;
  std::vector<int> q_actuator; // nq
  std::vector<int> witness;  // last separating axis per box pair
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
    witness.assign(pairs.size(), 0);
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

  // Centre and radius of a group member's bounding sphere in B: links use their link sphere; objects
  // (report index −1 − id) their own shape's.
  double group_lower_bound(const LinkGroup& g) const {
    auto sphere = [&](int idx, Eigen::Vector3d& c) -> double {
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
    };
    Eigen::Vector3d ca, cb;
    const double ra = sphere(g.la, ca), rb = sphere(g.lb, cb);
    return (ca - cb).norm() - ra - rb;
  }

  // Lower bound on the distance of a shape pair: bounding spheres; two capsules their exact segment
  // distance less the radii; otherwise the largest gap along the 15 separating axes of the shapes'
  // oriented bounding boxes (a projection gap of enclosing boxes never exceeds the distance). Returns as soon as the
  // bound exceeds `enough`; the pair's last separating axis is tried first (temporal coherence).
  double box_gap(const Body& A, const Body& B, const Eigen::Vector3d& t, int axis) const {
    const Eigen::Vector3d& a = A.half;
    const Eigen::Vector3d& b = B.half;
    Eigen::Vector3d L;
    if (axis < 3) {
      L = A.R_BS.col(axis);
    } else if (axis < 6) {
      L = B.R_BS.col(axis - 3);
    } else {
      L = A.R_BS.col((axis - 6) / 3).cross(B.R_BS.col((axis - 6) % 3));
      const double n = L.norm();
      if (n < 1e-9) return -1e9;
      L /= n;
    }
    const double ra = a.x() * std::abs(L.dot(A.R_BS.col(0))) + a.y() * std::abs(L.dot(A.R_BS.col(1))) +
                      a.z() * std::abs(L.dot(A.R_BS.col(2)));
    const double rb = b.x() * std::abs(L.dot(B.R_BS.col(0))) + b.y() * std::abs(L.dot(B.R_BS.col(1))) +
                      b.z() * std::abs(L.dot(B.R_BS.col(2)));
    return std::abs(L.dot(t)) - ra - rb;
  }
  double lower_bound(const Pair& p, double enough = std::numeric_limits<double>::infinity()) {
    const Body& A = bodies[static_cast<size_t>(p.i)];
    const Body& B = bodies[static_cast<size_t>(p.j)];
    const Eigen::Vector3d t = B.c_B - A.c_B;
    const double lb = t.norm() - A.radius - B.radius;
    if (lb > enough || !A.is_box || !B.is_box) return lb;
    if (A.is_capsule && B.is_capsule)  // exact: segment distance minus the radii
      return std::max(lb, segment_distance(A.c_B, A.cap_half * A.R_BS.col(2), B.c_B, B.cap_half * B.R_BS.col(2)) -
                              A.cap_r - B.cap_r);
    const size_t k = static_cast<size_t>(&p - pairs.data());
    int& cached = witness[k];
    double gap = box_gap(A, B, t, cached);
    if (gap > enough) return std::max(lb, gap);
    for (int axis = 0; axis < 15; ++axis) {
      if (axis == cached) continue;
      const double g = box_gap(A, B, t, axis);
      if (g > gap) {
        gap = g;
        cached = axis;
        if (gap > enough) break;
      }
    }
    return std::max(lb, gap);
  }

  // The narrow phase. Boxes, capsules and spheres are decided exactly here: FCL 0.7's default
  // (libccd GJK) box–box distance can come out millimetres too large near contact (upstream
  // fcl#508; seen on the Robotiq's boxes), which would let a step check pass a pair that is within
  // the margin. Box–box: SAT decides overlap exactly, otherwise vertex–face and edge–edge distances;
  // capsule/sphere–box: a convex 1-D minimisation of the point–box distance; capsule–capsule and
  // spheres: segment distances. Cylinders and meshes go to FCL.
  double exact(const Pair& p) {
    const Body& A = bodies[static_cast<size_t>(p.i)];
    const Body& B = bodies[static_cast<size_t>(p.j)];
    const bool a_seg = A.is_capsule || A.is_sphere, b_seg = B.is_capsule || B.is_sphere;
    const bool a_box = A.is_true_box, b_box = B.is_true_box;
    if (a_seg && b_seg)
      return std::max(0.0, segment_distance(A.c_B, A.cap_half * A.R_BS.col(2), B.c_B, B.cap_half * B.R_BS.col(2)) - A.cap_r - B.cap_r);
    if (a_box && b_box) {
      const Eigen::Vector3d t = B.c_B - A.c_B;
      double gap = -1e9;
      for (int axis = 0; axis < 15; ++axis) gap = std::max(gap, box_gap(A, B, t, axis));
      if (gap <= 0.0) return 0.0;  // no separating axis: the boxes intersect
      return box_box_distance(A.c_B, A.R_BS, A.half, B.c_B, B.R_BS, B.half);
    }
    if ((a_seg && b_box) || (a_box && b_seg)) {
      const Body& S = a_seg ? A : B;
      const Body& X = a_seg ? B : A;
      return std::max(0.0, segment_box_distance(S.c_B, S.cap_half * S.R_BS.col(2), X.c_B, X.R_BS, X.half) - S.cap_r);
    }
    for (const Body* b : {&A, &B}) {
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.linear() = b->R_BS;
      T.translation() = b->c_B;
      b->obj->setTransform(T);
    }
    dres.clear();
    const double d = fcl::distance(A.obj.get(), B.obj.get(), dreq, dres);
    return std::isfinite(d) ? std::max(d, 0.0) : 0.0;  // FCL: −1 when overlapping (GJK path) → contact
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

CollisionChecker::CollisionChecker(const HandModel& model, const AllowedCollisions& allowed)
    : model_(&model), impl_(std::make_unique<Impl>(model)) {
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
    b.obj = std::make_unique<CollisionObjectd>(make_geometry(s));
    set_obb(b, s);
    I.bodies.push_back(std::move(b));
    link_radius[static_cast<size_t>(s.link)] =
        std::max(link_radius[static_cast<size_t>(s.link)], s.X_LS.p.norm() + shape_radius(s));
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
    I.link_r[static_cast<size_t>(b.link)] = std::max(I.link_r[static_cast<size_t>(b.link)],
                                                     (b.X_LS.p - I.link_c_L[static_cast<size_t>(b.link)]).norm() + b.radius);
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
  b.obj = std::make_unique<CollisionObjectd>(make_geometry(shape));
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
  I.bodies.erase(std::remove_if(I.bodies.begin(), I.bodies.end(), [](const Impl::Body& b) { return b.link < 0; }),
                 I.bodies.end());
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
    if (I.group_lower_bound(g) > margin) continue;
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
    const double glb = I.group_lower_bound(g);
    if (glb > margin && glb >= q.min_distance_m) continue;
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
      const double glb = I.group_lower_bound(g);
      if (it == 0) out.start_clearance_m = std::min(out.start_clearance_m, std::max(glb, 0.0));
      if (glb > need) continue;
      for (int k = g.first; k < g.first + g.count; ++k) {
        const Impl::Pair& p = I.pairs[static_cast<size_t>(k)];
        double d = I.lower_bound(p, margin + (advance <= piece ? bp : b) * advance);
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

double box_distance(const Pose& X_A, const Eigen::Vector3d& size_A, const Pose& X_B, const Eigen::Vector3d& size_B) {
  const Eigen::Vector3d ha = 0.5 * size_A, hb = 0.5 * size_B;
  // Separating-axis test for overlap (exact for boxes).
  const Eigen::Vector3d t = X_B.p - X_A.p;
  double gap = -1e9;
  auto test = [&](Eigen::Vector3d L) {
    const double n = L.norm();
    if (n < 1e-9) return;
    L /= n;
    const double ra = ha.x() * std::abs(L.dot(X_A.R.col(0))) + ha.y() * std::abs(L.dot(X_A.R.col(1))) + ha.z() * std::abs(L.dot(X_A.R.col(2)));
    const double rb = hb.x() * std::abs(L.dot(X_B.R.col(0))) + hb.y() * std::abs(L.dot(X_B.R.col(1))) + hb.z() * std::abs(L.dot(X_B.R.col(2)));
    gap = std::max(gap, std::abs(L.dot(t)) - ra - rb);
  };
  for (int i = 0; i < 3; ++i) test(X_A.R.col(i)), test(X_B.R.col(i));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) test(X_A.R.col(i).cross(X_B.R.col(j)));
  if (gap <= 0.0) return 0.0;
  return box_box_distance(X_A.p, X_A.R, ha, X_B.p, X_B.R, hb);
}

// ------------------------------------------------------------------------------ the ACM by sampling
AllowedCollisions compute_allowed_collisions(const HandModel& model, const AllowedCollisionOptions& options) {
  AllowedCollisions acm;
  const int nl = static_cast<int>(model.links.size());
  // Rigid groups: links joined through fixed joints.
  std::vector<int> group(static_cast<size_t>(nl));
  for (int l = 0; l < nl; ++l) {
    int g = l;
    while (g > 0) {
      const Joint& j = model.joints[static_cast<size_t>(model.links[static_cast<size_t>(g)].parent_joint)];
      if (j.movable()) break;
      g = j.parent_link;
    }
    group[static_cast<size_t>(l)] = g;
  }
  auto parent_group = [&](int g) {
    if (g == 0) return -1;
    const Joint& j = model.joints[static_cast<size_t>(model.links[static_cast<size_t>(g)].parent_joint)];
    return group[static_cast<size_t>(j.parent_link)];
  };
  std::set<std::pair<int, int>> done;
  auto add = [&](int a, int b, AllowedCollisions::Reason r) {
    if (a > b) std::swap(a, b);
    if (a == b || done.count({a, b})) return;
    done.insert({a, b});
    acm.entries.push_back({a, b, r});
  };
  for (int a = 0; a < nl; ++a)
    for (int b = a + 1; b < nl; ++b) {
      const int ga = group[static_cast<size_t>(a)], gb = group[static_cast<size_t>(b)];
      if (ga == gb || parent_group(ga) == gb || parent_group(gb) == ga) add(a, b, AllowedCollisions::Reason::kAdjacent);
    }
  // Which link pairs have shapes at all.
  std::vector<char> has_shape(static_cast<size_t>(nl), 0);
  for (const auto& s : model.collision) has_shape[static_cast<size_t>(s.link)] = 1;
  CollisionChecker cc(model, acm);
  std::vector<std::pair<int, int>> pairs;
  auto contacts = [&](const Eigen::VectorXd& a, std::map<std::pair<int, int>, int>& count) {
    cc.set_configuration(a);
    cc.colliding_pairs(pairs, 0.0);
    for (const auto& pr : pairs) ++count[pr];
  };
  std::map<std::pair<int, int>, int> at_home, sampled;
  cc.set_configuration(model.home_actuators());
  cc.colliding_pairs(pairs, options.default_margin_m);
  for (const auto& pr : pairs) ++at_home[pr];
  for (const auto& [pr, c] : at_home) add(pr.first, pr.second, AllowedCollisions::Reason::kDefault);
  std::mt19937_64 rng(options.seed);
  Eigen::VectorXd a(model.num_actuators());
  for (int n = 0; n < options.samples; ++n) {
    for (int i = 0; i < a.size(); ++i)
      a[i] = std::uniform_real_distribution<double>(model.actuators[static_cast<size_t>(i)].min,
                                                    model.actuators[static_cast<size_t>(i)].max)(rng);
    contacts(a, sampled);
  }
  for (const auto& [pr, c] : sampled)
    if (c >= options.always_fraction * options.samples) add(pr.first, pr.second, AllowedCollisions::Reason::kAlways);
  std::sort(acm.entries.begin(), acm.entries.end(), [](const auto& x, const auto& y) {
    return std::tie(x.link_a, x.link_b) < std::tie(y.link_a, y.link_b);
  });
  return acm;
}

}  // namespace telegrasp
