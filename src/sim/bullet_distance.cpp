// Bullet's pair distances over a hand's collision primitives (contract in bullet_distance.hpp).
#include "telegrasp/sim/bullet_distance.hpp"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "bullet_shapes.hpp"
#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

namespace {

// Bullet units per metre here: millimetres. Bullet's GJK and EPA tolerances are absolute single-precision
// values tuned for metre-sized bodies (GJK takes support points within 1e-2 units for duplicates and
// stops); in metres they cost millimetres on a hand's phalanges, in millimetres they are below 1 µm.
constexpr double kScale = 1000.0;

btTransform to_bt(const Pose& X) {
  const Eigen::Matrix3d& R = X.R;
  auto f = [](double v) { return static_cast<btScalar>(v); };
  return btTransform(
      btMatrix3x3(f(R(0, 0)), f(R(0, 1)), f(R(0, 2)), f(R(1, 0)), f(R(1, 1)), f(R(1, 2)), f(R(2, 0)), f(R(2, 1)), f(R(2, 2))),
      btVector3(f(kScale * X.p.x()), f(kScale * X.p.y()), f(kScale * X.p.z())));
}

}  // namespace

struct BulletPairDistance::Impl {
  explicit Impl(const HandModel& m) : data(m) {}
  struct Shape {
    int link = -1;
    std::unique_ptr<btCollisionShape> shape;
    btTransform X_BS = btTransform::getIdentity();  // at the current configuration (Bullet units)
    Eigen::Vector3d centre_S;                       // bounding sphere (Bullet's), in the shape frame (m)
    double radius = 0.0;                            // m
    Eigen::Vector3d centre_B = Eigen::Vector3d::Zero();
  };
  struct Pair {
    int i, j;    // shapes, link(i) < link(j)
    int la, lb;  // links, la < lb
  };
  KinematicsData data;
  std::vector<Shape> shapes;
  std::vector<Pair> pairs;
  Eigen::VectorXd lo, hi;

  // Bullet's GJK–EPA solver (btGjkEpaSolver2) on the two convex shapes' cores (a box less its margin, a
  // capsule's segment, a sphere's centre): GJK's core distance when apart, EPA's core penetration depth
  // when the cores overlap; the shapes are the cores swept by their margins, so the signed distance is
  // that less both margins. No state is carried between calls. (btGjkPairDetector, the detector
  // Bullet's convex–convex algorithm uses, stopped on degenerate simplices in metres, millimetres off;
  // btGjkEpaSolver2 is the more robust of the two.)
  double distance(const Pair& p) const {
    const Shape& A = shapes[static_cast<size_t>(p.i)];
    const Shape& B = shapes[static_cast<size_t>(p.j)];
    const auto* a = static_cast<const btConvexShape*>(A.shape.get());
    const auto* b = static_cast<const btConvexShape*>(B.shape.get());
    btGjkEpaSolver2::sResults r;
    const btVector3 guess = B.X_BS.getOrigin() - A.X_BS.getOrigin();
    const bool ok = btGjkEpaSolver2::SignedDistance(a, A.X_BS, b, B.X_BS, guess, r);
    // Not ok only when EPA fails on overlapping cores: in contact, depth unknown.
    if (!ok) return 0.0;
    return (static_cast<double>(r.distance) - static_cast<double>(a->getMargin()) - static_cast<double>(b->getMargin())) / kScale;
  }
  double sphere_bound(const Pair& p) const {
    const Shape& A = shapes[static_cast<size_t>(p.i)];
    const Shape& B = shapes[static_cast<size_t>(p.j)];
    return (A.centre_B - B.centre_B).norm() - A.radius - B.radius;
  }
};

BulletPairDistance::BulletPairDistance(const HandModel& model, const AllowedCollisions& allowed)
    : model_(model), impl_(std::make_unique<Impl>(model)) {
  Impl& I = *impl_;
  const int nl = static_cast<int>(model.links.size());
  for (size_t k = 0; k < model.collision.size(); ++k) {
    const CollisionShape& s = model.collision[k];
    if (s.link < 0 || s.link >= nl) throw ModelError("collision shape " + std::to_string(k) + ": link index out of range");
    Impl::Shape sh;
    sh.link = s.link;
    sh.shape =
        make_bt_shape(s, "collision shape " + std::to_string(k) + " on link " + model.links[static_cast<size_t>(s.link)].name, kScale);
    btVector3 c;
    btScalar r;
    sh.shape->getBoundingSphere(c, r);
    sh.centre_S = Eigen::Vector3d(c.x(), c.y(), c.z()) / kScale;
    sh.radius = static_cast<double>(r) / kScale * (1.0 + 1e-5) + 1e-6;  // single precision: a little room
    I.shapes.push_back(std::move(sh));
  }
  for (size_t i = 0; i < I.shapes.size(); ++i)
    for (size_t j = i + 1; j < I.shapes.size(); ++j) {
      int la = I.shapes[i].link, lb = I.shapes[j].link;
      if (la == lb || allowed.allowed(la, lb)) continue;
      Impl::Pair p{static_cast<int>(i), static_cast<int>(j), la, lb};
      if (la > lb) std::swap(p.i, p.j), std::swap(p.la, p.lb);
      I.pairs.push_back(p);
    }
  const int na = model.num_actuators();
  I.lo.resize(na);
  I.hi.resize(na);
  for (int i = 0; i < na; ++i) {
    I.lo[i] = model.actuators[static_cast<size_t>(i)].min;
    I.hi[i] = model.actuators[static_cast<size_t>(i)].max;
  }
  set_configuration(model.home_actuators());
}

BulletPairDistance::~BulletPairDistance() = default;

int BulletPairDistance::num_tested_pairs() const { return static_cast<int>(impl_->pairs.size()); }

void BulletPairDistance::set_configuration(const Eigen::Ref<const Eigen::VectorXd>& a) {
  Impl& I = *impl_;
  actuators_to_joints(model_, a.cwiseMax(I.lo).cwiseMin(I.hi), I.data);
  forward_kinematics(model_, I.data);
  for (size_t k = 0; k < I.shapes.size(); ++k) {
    Impl::Shape& sh = I.shapes[k];
    const Pose X_BS = I.data.X_BL[static_cast<size_t>(sh.link)] * model_.collision[k].X_LS;
    sh.X_BS = to_bt(X_BS);
    sh.centre_B = X_BS * sh.centre_S;
  }
}

double BulletPairDistance::pair_distance(int link_a, int link_b) {
  Impl& I = *impl_;
  if (link_a > link_b) std::swap(link_a, link_b);
  double d = std::numeric_limits<double>::infinity();
  for (const Impl::Pair& p : I.pairs)
    if (p.la == link_a && p.lb == link_b && I.sphere_bound(p) < d) d = std::min(d, I.distance(p));
  return d;
}

BulletDistanceResult BulletPairDistance::min_distance() {
  Impl& I = *impl_;
  BulletDistanceResult r;
  r.distance_m = std::numeric_limits<double>::infinity();
  for (const Impl::Pair& p : I.pairs) {
    if (I.sphere_bound(p) >= r.distance_m) continue;
    const double d = I.distance(p);
    if (d < r.distance_m) r = BulletDistanceResult{d, p.la, p.lb};
  }
  return r;
}

bool BulletPairDistance::in_collision() {
  Impl& I = *impl_;
  for (const Impl::Pair& p : I.pairs)
    if (I.sphere_bound(p) <= 0.0 && I.distance(p) <= 0.0) return true;
  return false;
}

}  // namespace telegrasp
