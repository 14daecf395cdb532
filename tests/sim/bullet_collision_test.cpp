// The collision suite against Bullet (issue 4's "run against FCL and, once the Bullet issue exists,
// against Bullet too, with tolerances"): on 300 random configurations of each hand, every link pair
// the project's checker tests is compared with Bullet's narrow phase (contactPairTest on the same
// collision primitives, 0.5 mm margins). Tolerance 1 mm: a pair counts as disagreeing when Bullet has
// it penetrating and the checker farther than 1 mm, or the checker colliding and Bullet farther than
// 1 mm. Asserted: Bullet never finds a collision the checker misses (the unsafe direction), and
// where they disagree FCL's exact primitive test (an independent path) sides with the checker.
// Measured: Robotiq 58 of 991 colliding pairs, SVH 4 of 96, that Bullet reports 1–3 mm apart or not
// at all (its compound–compound narrow phase misses them); FCL confirms every one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "support/independent_check.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp {
namespace {

class BulletCollisionSuite : public ::testing::TestWithParam<std::string> {};

TEST_P(BulletCollisionSuite, BulletNeverSeesACollisionTheCheckerMissesAndFclArbitratesTheRest) {
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  test::IndependentCheck fcl_check(m, acm);
  SimWorld sim(m);
  std::vector<char> has_shape(m.links.size(), 0);
  for (const CollisionShape& s : m.collision) has_shape[static_cast<size_t>(s.link)] = 1;
  std::mt19937_64 rng(17);
  std::vector<std::pair<int, int>> ours0, ours1;
  int bullet_colliding = 0, ours_colliding = 0, disagreements = 0, configs_in_collision = 0, fcl_sides_with_checker = 0;
  const int n = 300;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd a(m.num_actuators());
    for (int i = 0; i < a.size(); ++i)
      a[i] = std::uniform_real_distribution<double>(m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max)(rng);
    cc.set_configuration(a);
    cc.colliding_pairs(ours0, 0.0);
    cc.colliding_pairs(ours1, 0.001);
    sim.reset_hand(a);
    auto in = [](const std::vector<std::pair<int, int>>& v, int x, int y) {
      return std::any_of(v.begin(), v.end(),
                         [&](const auto& p) { return (p.first == x && p.second == y) || (p.first == y && p.second == x); });
    };
    configs_in_collision += !ours0.empty();
    for (int x = 0; x < static_cast<int>(m.links.size()); ++x)
      for (int y = x + 1; y < static_cast<int>(m.links.size()); ++y) {
        if (!has_shape[static_cast<size_t>(x)] || !has_shape[static_cast<size_t>(y)] || acm.allowed(x, y)) continue;
        const double d = sim.link_pair_distance(x, y, 0.001);
        const bool bullet_hit = d < 0.0, bullet_near = d < 0.001;
        const bool ours_hit = in(ours0, x, y), ours_near = in(ours1, x, y);
        bullet_colliding += bullet_hit;
        ours_colliding += ours_hit;
        if ((bullet_hit && !ours_near) || (ours_hit && !bullet_near)) {
          ++disagreements;
          const bool fcl_hit = fcl_check.pair_collides(a, x, y);
          fcl_sides_with_checker += fcl_hit == ours_hit;
          std::printf("  %s - %s config %d: Bullet %.2f mm, checker %s, FCL %s\n", m.links[static_cast<size_t>(x)].name.c_str(),
                      m.links[static_cast<size_t>(y)].name.c_str(), k, d * 1e3,
                      ours_hit    ? "colliding"
                      : ours_near ? "within 1 mm"
                                  : "clear",
                      fcl_hit ? "colliding" : "clear");
          // Bullet finding a collision the checker does not see would be unsafe: never allowed.
          EXPECT_FALSE(bullet_hit && !ours_near);
        }
      }
  }
  std::printf(
      "%s: %d configurations (%d in self-collision), colliding pairs: Bullet %d, checker %d, disagreements %d (FCL sides with the checker "
      "in %d)\n",
      GetParam().c_str(), n, configs_in_collision, bullet_colliding, ours_colliding, disagreements, fcl_sides_with_checker);
  // Where they disagree, FCL's exact primitive test is the arbiter: it must side with the checker.
  EXPECT_EQ(fcl_sides_with_checker, disagreements);
  EXPECT_GT(ours_colliding, 10) << "the suite must include colliding configurations";
}

INSTANTIATE_TEST_SUITE_P(Hands, BulletCollisionSuite, ::testing::Values("robotiq_3f", "schunk_svh"));

}  // namespace
}  // namespace telegrasp
