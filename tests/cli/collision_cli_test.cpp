// check, plan and transitions as a user runs them: JSON shapes, exit codes, refusals with reasons.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"
#include "support/test_paths.hpp"

namespace telegrasp {
namespace {

using test::CliRun;
CliRun run_cli(const std::string& args) { return test::run_telegrasp(args); }

TEST(CollisionCli, CheckReportsCollisionDistanceAndPairs) {
  CliRun r = run_cli("check --robot robotiq_3f --actuators 0,0,0,132.3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["collision"].get<bool>());
  EXPECT_GT(j["min_distance_m"].get<double>(), 0.005);
  EXPECT_EQ(j["closest_pair"].size(), 2u);
  EXPECT_TRUE(j["colliding_pairs"].empty());
  r = run_cli("check --robot robotiq_3f --actuators 200,200,200,250 --json");  // closed and turned
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["collision"].get<bool>());
  EXPECT_EQ(j["min_distance_m"].get<double>(), 0.0);
  EXPECT_FALSE(j["colliding_pairs"].empty());
  for (const auto& p : j["colliding_pairs"]) EXPECT_EQ(p.size(), 2u);
  // A margin turns near misses into collisions.
  r = run_cli("check --robot robotiq_3f --actuators 0,0,0,132.3 --margin 0.05 --json");
  EXPECT_TRUE(nlohmann::json::parse(r.out)["collision"].get<bool>());
  r = run_cli("check --robot robotiq_3f --actuators 0,0,0,300");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("scissor: 300 is outside [0, 255] counts"), std::string::npos) << r.err;
}

TEST(CollisionCli, PlanBetweenModesAndRefusals) {
  CliRun r = run_cli("plan --robot robotiq_3f --from basic --to pinch --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  for (const char* k : {"reason", "path", "times_s", "min_clearance_m", "planning_time_s"}) EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_GE(j["path"].size(), 2u);
  EXPECT_EQ(j["path"].size(), j["times_s"].size());
  EXPECT_EQ(j["path"][0].size(), 4u);
  r = run_cli("plan --robot robotiq_3f --from basic --to-actuators 200,200,200,250 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_NE(j["reason"].get<std::string>().find("goal in collision"), std::string::npos);
  EXPECT_LT(j["planning_time_s"].get<double>(), 0.1);
  r = run_cli("plan --robot robotiq_3f --from basic --to fist");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no mode 'fist'"), std::string::npos) << r.err;
}

TEST(CollisionCli, TransitionsMatrixSolvesEveryPair) {
  const CliRun r = run_cli("transitions --robot schunk_svh --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const size_t modes = 5;
  EXPECT_EQ(j["transitions"].size(), modes * modes * 2 - modes);
  for (const auto& t : j["transitions"]) EXPECT_EQ(t["status"], "solved") << t.dump();
  EXPECT_LT(j["roadmap_build_time_s"].get<double>(), 1.0);
}

}  // namespace
}  // namespace telegrasp
