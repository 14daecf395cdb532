// hold, grasp-plan and taxonomy-test as a user runs them: the JSON fields the issue names, exit 0
// whenever the evaluation ran (held or not), and bad input refused with one error line and exit 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"

namespace telegrasp {
namespace {

using test::run_telegrasp;

TEST(SimCli, HoldReportsTheIssuesFieldsAndExitsZeroHeldOrNot) {
  auto r = run_telegrasp("hold --robot robotiq_3f --object cylinder --radius 0.033 --length 0.12 --mass 0.3 --grasp medium_wrap --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"held", "slip_m", "rotation_rad", "max_payload_kg", "max_contact_force_n", "sim_time_s", "wall_time_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["held"].get<bool>());
  EXPECT_EQ(j["phases"].size(), 7u);
  // A 500 kg can is not held, and that is a result, not an error.
  r = run_telegrasp("hold --robot robotiq_3f --object cylinder --mass 500 --grasp medium_wrap --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["held"].get<bool>());
}

TEST(SimCli, BadInputIsOneErrorLineAndExitTwo) {
  const char* bad[] = {
      "hold --robot robotiq_3f --object sphere --radius -1 --grasp power_sphere",
      "hold --robot robotiq_3f --object sphere --mass 0 --grasp power_sphere",
      "hold --robot robotiq_3f --object sphere --mass 1e-300 --grasp power_sphere",
      "hold --robot robotiq_3f --object sphere --size 1,2 --grasp power_sphere",
      "hold --robot robotiq_3f --object box --size 0.05,0.05 --grasp medium_wrap",
      "hold --robot robotiq_3f --object box --length 0.1 --grasp medium_wrap",
      "hold --robot robotiq_3f --object /nonexistent/object.urdf --grasp medium_wrap",
      "hold --robot robotiq_3f --object cone --grasp medium_wrap",
      "hold --robot robotiq_3f --object sphere --grasp power_spear",
      "hold --robot nosuchhand --object sphere --grasp power_sphere",
      "grasp-plan --robot robotiq_3f --object sphere --candidates 0",
      "taxonomy-test --robots nosuchhand --output /tmp/telegrasp_tt_never.md",
      "taxonomy-test --robots robotiq_3f --output /nonexistent/dir/report.md",
      "taxonomy-test --robots robotiq_3f --objects /tmp --output /tmp/telegrasp_tt_never.md",
  };
  for (const char* args : bad) {
    const auto r = run_telegrasp(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

TEST(SimCli, GraspPlanPrintsTheBestGraspWithItsPoseAndTargets) {
  const auto r = run_telegrasp("grasp-plan --robot robotiq_3f --object sphere --radius 0.035 --mass 0.2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["found"].get<bool>());
  EXPECT_EQ(j["mode"].get<std::string>(), "basic");
  EXPECT_EQ(j["X_OH"]["quaternion_wxyz"].size(), 4u);
  EXPECT_EQ(j["actuators_close"].size(), 4u);
  EXPECT_GT(j["epsilon"].get<double>(), 0.0);
  EXPECT_EQ(j["candidates"].get<int>(), 100);
}

}  // namespace
}  // namespace telegrasp
