#include "telegrasp/collision/independent_check.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fcl_geometry.hpp"
#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

struct IndependentCollisionCheck::Impl {
  explicit Impl(const HandModel& m) : data(m) {}
  KinematicsData data;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;  // one per model.collision entry
};

namespace {

// Largest gap between two AABBs along a world axis: a lower bound on the distance of what they enclose.
double aabb_gap(const fcl::AABBd& a, const fcl::AABBd& b) {
  double gap = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) gap = std::max({gap, a.min_[k] - b.max_[k], b.min_[k] - a.max_[k]});
  return gap;
}

}  // namespace

IndependentCollisionCheck::IndependentCollisionCheck(HandModelPtr model_ptr, const AllowedCollisions& allowed, double margin_m)
    : model_(std::move(model_ptr)), margin_(margin_m), impl_(std::make_unique<Impl>(*model_)) {
  const HandModel& model = *model_;
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) throw ModelError("independent check: margin must be finite and >= 0");
  for (std::size_t k = 0; k < model.collision.size(); ++k) {
    const auto& s = model.collision[k];
    if (s.link < 0 || s.link >= static_cast<int>(model.links.size()))
      throw ModelError("collision shape " + std::to_string(k) + ": link index out of range");
    impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(make_fcl_geometry(s, "collision shape " + std::to_string(k))));
  }
  for (std::size_t i = 0; i < model.collision.size(); ++i)
    for (std::size_t j = i + 1; j < model.collision.size(); ++j) {
      const int la = model.collision[i].link, lb = model.collision[j].link;
      if (la == lb || allowed.allowed(std::min(la, lb), std::max(la, lb))) continue;
      pairs_.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
}

IndependentCollisionCheck::~IndependentCollisionCheck() = default;

std::string IndependentCollisionCheck::pair_name(int link_a, int link_b) const {
  auto name = [&](int l) {
    return l >= 0 && l < static_cast<int>(model_->links.size()) ? model_->links[static_cast<std::size_t>(l)].name : std::string("?");
  };
  return name(link_a) + " and " + name(link_b);
}

IndependentResult IndependentCollisionCheck::check(const Eigen::Ref<const Eigen::VectorXd>& a) { return run(a, false); }

bool IndependentCollisionCheck::collides(const Eigen::Ref<const Eigen::VectorXd>& a) { return run(a, true).collision; }

// Shapes i and j belong to links a and b (in either order).
bool IndependentCollisionCheck::joins(int i, int j, int link_a, int link_b) const {
  const int la = model_->collision[static_cast<std::size_t>(i)].link;
  const int lb = model_->collision[static_cast<std::size_t>(j)].link;
  return (la == link_a && lb == link_b) || (la == link_b && lb == link_a);
}

bool IndependentCollisionCheck::pair_collides(const Eigen::Ref<const Eigen::VectorXd>& a, int link_a, int link_b) {
  pose(a);
  Impl& I = *impl_;
  for (const auto& [i, j] : pairs_) {
    if (!joins(i, j, link_a, link_b)) continue;
    const auto& oi = *I.objects[static_cast<std::size_t>(i)];
    const auto& oj = *I.objects[static_cast<std::size_t>(j)];
    if (!oi.getAABB().overlap(oj.getAABB())) continue;
    fcl::CollisionRequestd creq;
    fcl::CollisionResultd cres;
    if (fcl::collide(&oi, &oj, creq, cres) > 0) return true;
  }
  return false;
}

double IndependentCollisionCheck::pair_distance(const Eigen::Ref<const Eigen::VectorXd>& a, int link_a, int link_b) {
  pose(a);
  Impl& I = *impl_;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [i, j] : pairs_) {
    if (!joins(i, j, link_a, link_b)) continue;
    const auto& oi = *I.objects[static_cast<std::size_t>(i)];
    const auto& oj = *I.objects[static_cast<std::size_t>(j)];
    fcl::CollisionRequestd creq;
    fcl::CollisionResultd cres;
    if (fcl::collide(&oi, &oj, creq, cres) > 0) return 0.0;
    fcl::DistanceRequestd dreq;
    dreq.enable_nearest_points = false;
    dreq.distance_tolerance = 1e-8;
    fcl::DistanceResultd dres;
    const double d = fcl::distance(&oi, &oj, dreq, dres);
    if (std::isfinite(d)) best = std::min(best, std::max(d, 0.0));
  }
  return best;
}

// Every shape posed at actuators a, with its AABB.
void IndependentCollisionCheck::pose(const Eigen::Ref<const Eigen::VectorXd>& a) {
  Impl& I = *impl_;
  actuators_to_joints(*model_, a, I.data);
  forward_kinematics(*model_, I.data);
  for (std::size_t k = 0; k < model_->collision.size(); ++k) {
    const auto& s = model_->collision[k];
    const Pose X = I.data.X_BL[static_cast<std::size_t>(s.link)] * s.X_LS;
    I.objects[k]->setTransform(to_fcl(X));
    I.objects[k]->computeAABB();
  }
}

IndependentResult IndependentCollisionCheck::run(const Eigen::Ref<const Eigen::VectorXd>& a, bool early_exit) {
  pose(a);
  Impl& I = *impl_;
  IndependentResult r;
  const double cull = early_exit ? 0.0 : margin_;
  for (const auto& [i, j] : pairs_) {
    const auto& oi = *I.objects[static_cast<std::size_t>(i)];
    const auto& oj = *I.objects[static_cast<std::size_t>(j)];
    if (aabb_gap(oi.getAABB(), oj.getAABB()) > cull) continue;
    const int la = model_->collision[static_cast<std::size_t>(i)].link;
    const int lb = model_->collision[static_cast<std::size_t>(j)].link;
    fcl::CollisionRequestd creq;
    fcl::CollisionResultd cres;
    if (fcl::collide(&oi, &oj, creq, cres) > 0) {
      if (!r.collision) {
        r.collision = true;
        r.min_distance_m = 0.0;
        r.link_a = std::min(la, lb);
        r.link_b = std::max(la, lb);
      }
      if (early_exit) return r;
      continue;
    }
    if (r.collision || early_exit || margin_ <= 0.0) continue;
    fcl::DistanceRequestd dreq;
    dreq.enable_nearest_points = false;
    dreq.distance_tolerance = 1e-8;
    fcl::DistanceResultd dres;
    double d = fcl::distance(&oi, &oj, dreq, dres);
    if (!std::isfinite(d)) continue;
    d = std::max(d, 0.0);
    if (d < r.min_distance_m) {
      r.min_distance_m = d;
      r.link_a = std::min(la, lb);
      r.link_b = std::max(la, lb);
    }
  }
  if (!r.collision) r.margin_violation = r.min_distance_m < margin_;
  return r;
}

}  // namespace telegrasp
