#include "support/independent_check.hpp"

#include "telegrasp/collision/independent_check.hpp"

namespace telegrasp::test {

// The tests' oracle is the project's independent FCL path (src/collision/independent_check), which
// shares none of CollisionChecker's code; at zero margin only interpenetration counts.
struct IndependentCheck::Impl {
  Impl(const HandModel& m, const AllowedCollisions& a) : check(m, a, 0.0) {}
  IndependentCollisionCheck check;
};

IndependentCheck::IndependentCheck(const HandModel& model, const AllowedCollisions& allowed)
    : impl_(std::make_unique<Impl>(model, allowed)) {}

IndependentCheck::~IndependentCheck() = default;

bool IndependentCheck::collides(const Eigen::VectorXd& a) { return impl_->check.collides(a); }

bool IndependentCheck::pair_collides(const Eigen::VectorXd& a, int link_a, int link_b) {
  return impl_->check.pair_collides(a, link_a, link_b);
}

}  // namespace telegrasp::test
