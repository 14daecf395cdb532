#include "dense_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace telegrasp::test {

namespace {

constexpr double kCoarse = 8.0;           // the lower bounds' covering radius, in fine ones
constexpr double kInitialCell_m = 0.004;  // the first grid on each face / segment

}  // namespace

DenseReference::DenseReference(const HandModel& model, double spacing_m) : model_(model), data_(model) {
  e_ = spacing_m / std::sqrt(2.0);
  e_coarse_ = kCoarse * e_;
  for (const CollisionShape& s : model.collision) {
    Shape sh;
    sh.link = s.link;
    switch (s.kind) {
      case CollisionShape::Kind::kBox:
        sh.kind = 0;
        sh.half = 0.5 * s.box_size;
        sh.bound_r = sh.half.norm();
        break;
      case CollisionShape::Kind::kCapsule:
      case CollisionShape::Kind::kSphere:
        sh.kind = 1;
        sh.radius = s.radius;
        sh.half_length = s.kind == CollisionShape::Kind::kCapsule ? 0.5 * s.length : 0.0;
        sh.bound_r = sh.half_length + sh.radius;
        break;
      default: throw std::invalid_argument("DenseReference: only boxes, capsules and spheres");
    }
    // The sampling domain, as cells (centre, half extents) on the core's surface, in S: a box's six
    // faces (2-D cells), a segment (1-D cells along z), a point (one cell of size 0).
    auto grid = [&](double lo, double hi) {
      const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / kInitialCell_m)));
      std::vector<std::pair<double, double>> c;  // centre, half width
      for (int k = 0; k < n; ++k) c.emplace_back(lo + (hi - lo) * (k + 0.5) / n, 0.5 * (hi - lo) / n);
      return c;
    };
    if (sh.kind == 0) {
      for (int ax = 0; ax < 3; ++ax) {
        const int u = (ax + 1) % 3, v = (ax + 2) % 3;
        for (double side : {-1.0, 1.0})
          for (const auto& [cu, hu] : grid(-sh.half[u], sh.half[u]))
            for (const auto& [cv, hv] : grid(-sh.half[v], sh.half[v])) {
              Cell c;
              c.centre[ax] = side * sh.half[ax];
              c.centre[u] = cu;
              c.centre[v] = cv;
              c.half[u] = hu;
              c.half[v] = hv;
              sh.cells.push_back(c);
            }
      }
    } else if (sh.half_length > 0) {
      for (const auto& [cz, hz] : grid(-sh.half_length, sh.half_length)) {
        Cell c;
        c.centre.z() = cz;
        c.half.z() = hz;
        sh.cells.push_back(c);
      }
    } else {
      sh.cells.push_back(Cell{});
    }
    shapes_.push_back(std::move(sh));
  }
  lo_.resize(model.num_actuators());
  hi_.resize(model.num_actuators());
  for (int i = 0; i < model.num_actuators(); ++i) {
    lo_[i] = model.actuators[static_cast<size_t>(i)].min;
    hi_[i] = model.actuators[static_cast<size_t>(i)].max;
  }
}

bool DenseReference::has_shapes(int link) const {
  return std::any_of(shapes_.begin(), shapes_.end(), [&](const Shape& s) { return s.link == link; });
}

void DenseReference::set_configuration(const Eigen::VectorXd& a) {
  actuators_to_joints(model_, a.cwiseMax(lo_).cwiseMin(hi_), data_);
  forward_kinematics(model_, data_);
  for (size_t k = 0; k < shapes_.size(); ++k) shapes_[k].X_BS = data_.X_BL[static_cast<size_t>(shapes_[k].link)] * model_.collision[k].X_LS;
}

// Signed distance from q (in S's frame) to S's core: negative inside a box (minus the depth). 1-Lipschitz.
double DenseReference::to_core(const Eigen::Vector3d& q, const Shape& S) const {
  if (S.kind == 0) {
    const Eigen::Vector3d out = q.cwiseAbs() - S.half;
    if ((out.array() <= 0.0).all()) return out.maxCoeff();
    return out.cwiseMax(0.0).norm();
  }
  const double z = std::clamp(q.z(), -S.half_length, S.half_length);
  return (q - Eigen::Vector3d(0.0, 0.0, z)).norm();
}

// The minimum over P's core surface of the signed distance to Q's core, by branch and bound over the
// cells: a cell's points lie within its half-diagonal r of its centre, so (the distance being
// 1-Lipschitz) none is below f(centre) − r. Cells that cannot beat the best value found are dropped,
// the others split until r <= e. Returns the best value at a real surface point (an upper bound on the
// minimum) and sets *lower to a lower bound on it (>= the returned value − e).
double DenseReference::surface_min(const Shape& P, const Shape& Q, double e, double* lower) const {
  const Pose X_QP = Q.X_BS.inverse() * P.X_BS;
  struct Open {
    Cell c;
    double f, r;
  };
  std::vector<Open> stack;
  double best = std::numeric_limits<double>::infinity();
  auto push = [&](const Cell& c) {
    const double f = to_core(X_QP * c.centre, Q);
    best = std::min(best, f);
    stack.push_back({c, f, c.half.norm()});
  };
  for (const Cell& c : P.cells) push(c);
  double low = std::numeric_limits<double>::infinity();
  while (!stack.empty()) {
    const Open o = stack.back();
    stack.pop_back();
    if (o.f - o.r >= best) continue;  // nothing in it is below the best
    if (o.r <= e) {
      low = std::min(low, o.f - o.r);
      continue;
    }
    // Split along every non-degenerate axis (4 children on a face, 2 on a segment).
    int axes[3], n = 0;
    for (int k = 0; k < 3; ++k)
      if (o.c.half[k] > 0.0) axes[n++] = k;
    for (int mask = 0; mask < (1 << n); ++mask) {
      Cell c = o.c;
      for (int i = 0; i < n; ++i) {
        c.half[axes[i]] *= 0.5;
        c.centre[axes[i]] += ((mask >> i) & 1 ? 1.0 : -1.0) * c.half[axes[i]];
      }
      push(c);
    }
  }
  *lower = std::min(low, best);
  return best;
}

double DenseReference::shape_pair(const Shape& A, const Shape& B, double e, double* lower) const {
  double la, lb;
  const double ua = surface_min(A, B, e, &la), ub = surface_min(B, A, e, &lb);
  *lower = std::min(la, lb) - A.radius - B.radius;
  return std::min(ua, ub) - A.radius - B.radius;
}

// max(distance, 0) >= the sphere gap, and >= the coarse lower bound of the sampled minimum.
double DenseReference::shape_lower_bound(const Shape& A, const Shape& B) const {
  const double gap = (A.X_BS.p - B.X_BS.p).norm() - A.bound_r - B.bound_r;
  if (gap > 0.02) return gap;  // far enough for any use here
  double lower;
  (void)shape_pair(A, B, e_coarse_, &lower);
  return std::max({gap, lower, 0.0});
}

double DenseReference::lower_bound(int link_a, int link_b) const {
  double b = std::numeric_limits<double>::infinity();
  for (const Shape& A : shapes_)
    for (const Shape& B : shapes_)
      if (A.link == link_a && B.link == link_b) b = std::min(b, shape_lower_bound(A, B));
  return b;
}

double DenseReference::pair(int link_a, int link_b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Shape& A : shapes_)
    for (const Shape& B : shapes_) {
      if (A.link != link_a || B.link != link_b) continue;
      // A pair whose lower bound is positive and above the best cannot lower it.
      if ((A.X_BS.p - B.X_BS.p).norm() - A.bound_r - B.bound_r > std::max(best, 0.0)) continue;
      double lower;
      best = std::min(best, shape_pair(A, B, e_, &lower));
    }
  return best;
}

}  // namespace telegrasp::test
