// The collision model is conservative against the real geometry: on random configurations, whenever
// the upstream meshes (with the reference kinematics, an independent code path) collide on a tested
// link pair, the project reports a collision; and its false alarms on mesh-clear configurations are
// measured and bounded.
#include <gtest/gtest.h>

#include <random>

#include "support/reference_collision.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {
namespace {

struct Rates {
  int configs = 0, mesh_collide = 0, missed = 0, clear = 0, false_alarms = 0;
};

Rates compare(const std::string& robot, const std::filesystem::path& shared, int n, std::uint64_t seed) {
  const HandModel m = test::bundled(robot);
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  test::ReferenceCollision ref(robot, shared, m);
  KinematicsData d(m);
  std::mt19937_64 rng(seed);
  Rates r;
  const int nl = static_cast<int>(m.links.size());
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd a = random_actuators(m, rng);
    actuators_to_joints(m, a, d);
    ref.set_joints(d.q);
    bool meshes = false;
    for (int la = 0; la < nl && !meshes; ++la)
      for (int lb = la + 1; lb < nl && !meshes; ++lb)
        if (!acm.allowed(la, lb) && ref.collide(la, lb)) meshes = true;
    cc.set_configuration(a);
    const bool ours = cc.in_collision(0.0);
    ++r.configs;
    if (meshes) {
      ++r.mesh_collide;
      if (!ours) ++r.missed;
    } else {
      ++r.clear;
      if (ours) ++r.false_alarms;
    }
  }
  return r;
}

void report(const std::string& robot, const Rates& r) {
  ::testing::Test::RecordProperty(robot + "_mesh_collisions", r.mesh_collide);
  ::testing::Test::RecordProperty(robot + "_missed", r.missed);
  ::testing::Test::RecordProperty(robot + "_false_alarm_rate", std::to_string(static_cast<double>(r.false_alarms) / std::max(1, r.clear)));
  std::printf("%s: %d configurations, meshes collide in %d (missed %d), clear in %d, false alarms %d (%.1f %%)\n", robot.c_str(), r.configs,
              r.mesh_collide, r.missed, r.clear, r.false_alarms, 100.0 * r.false_alarms / std::max(1, r.clear));
}

TEST(CollisionConservative, RobotiqNeverMissesAMeshCollision) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const Rates r = compare("robotiq_3f", shared, 1500, 7);
  report("robotiq_3f", r);
  EXPECT_GT(r.mesh_collide, 50);  // the sample exercises collisions
  EXPECT_EQ(r.missed, 0);
  EXPECT_LE(r.false_alarms, 0.25 * r.clear);
}

TEST(CollisionConservative, SvhNeverMissesAMeshCollision) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const Rates r = compare("schunk_svh", shared, 800, 9);
  report("schunk_svh", r);
  EXPECT_EQ(r.missed, 0);
  EXPECT_LE(r.false_alarms, 0.25 * r.clear);
}

}  // namespace
}  // namespace telegrasp
