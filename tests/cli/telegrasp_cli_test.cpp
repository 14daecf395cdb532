// The telegrasp command line, run as a user runs it: JSON shapes, exit codes and error lines.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "support/test_paths.hpp"

namespace telegrasp {
namespace {

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

CliRun run_cli(const std::string& args) {
  const auto dir = test::temp_dir("cli");
  const std::string cmd = test::telegrasp_binary().string() + " " + args + " >" + (dir / "out").string() + " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::filesystem::path& p) {
    std::string s;
    if (FILE* f = std::fopen(p.c_str(), "rb")) {
      std::array<char, 4096> buf{};
      size_t n;
      while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) s.append(buf.data(), n);
      std::fclose(f);
    }
    return s;
  };
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

TEST(TelegraspCli, RobotsJson) {
  const CliRun r = run_cli("robots --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["robots"].size(), 4u);
  for (const auto& robot : j["robots"])
    for (const char* key : {"name", "actuators", "joints", "fingertips", "modes"}) EXPECT_TRUE(robot.contains(key)) << key;
  EXPECT_EQ(j["robots"][2]["name"], "robotiq_3f");
  EXPECT_EQ(j["robots"][2]["actuators"], nlohmann::json({"finger_a", "finger_b", "finger_c", "scissor"}));
}

TEST(TelegraspCli, FkJsonHasEveryLinkAndFingertip) {
  const CliRun r = run_cli("fk --robot robotiq_3f --actuators 100,120,140,132.3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"].size(), 14u);
  EXPECT_EQ(j["joints"].size(), 11u);
  EXPECT_EQ(j["fingertips"].size(), 3u);
  EXPECT_EQ(j["frames"]["palm"]["p"], nlohmann::json({0.0, 0.0, 0.0}));
  EXPECT_EQ(j["frames"]["palm"]["q"], nlohmann::json({1.0, 0.0, 0.0, 0.0}));
  const auto& q = j["frames"]["finger_1_link_3"]["q"];
  const double qn = std::sqrt(q[0].get<double>() * q[0].get<double>() + q[1].get<double>() * q[1].get<double>() +
                              q[2].get<double>() * q[2].get<double>() + q[3].get<double>() * q[3].get<double>());
  EXPECT_NEAR(qn, 1.0, 1e-9);          // a unit quaternion [w, x, y, z]
  EXPECT_GE(q[0].get<double>(), 0.0);  // w >= 0 as documented
  EXPECT_NEAR(j["joints"]["finger_middle_joint_1"].get<double>(), 100 * 1.2218 / 140, 1e-12);
}

TEST(TelegraspCli, FkWithJointsIgnoresTheCoupling) {
  const CliRun r = run_cli("fk --robot schunk_svh --joints right_hand_j15=0.3,right_hand_Thumb_Flexion=0.2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["joints"]["right_hand_j15"], 0.3);
  EXPECT_EQ(j["joints"]["right_hand_j3"], 0.0);  // not coupled to Thumb_Flexion here
  EXPECT_FALSE(j.contains("actuators"));
}

TEST(TelegraspCli, IkRoundTripThroughTheCommandLine) {
  const CliRun fk = run_cli("fk --robot robotiq_3f --actuators 90,150,200,132.3 --json");
  ASSERT_EQ(fk.code, 0);
  const auto tips = nlohmann::json::parse(fk.out)["fingertips"];
  std::string args = "ik --robot robotiq_3f --mode basic --json";
  for (const char* f : {"finger_a", "finger_b", "finger_c"}) {
    const auto& p = tips[f];
    args += " --fingertip " + std::string(f) + "=" + std::to_string(p[0].get<double>()) + "," + std::to_string(p[1].get<double>()) + "," +
            std::to_string(p[2].get<double>());
  }
  const CliRun r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_LT(j["residual_m"].get<double>(), 1e-4);
  EXPECT_NEAR(j["actuators"][0].get<double>(), 90, 0.5);
  EXPECT_NEAR(j["actuators"][2].get<double>(), 200, 0.5);
  EXPECT_EQ(j["actuators"][3].get<double>(), 132.3);  // the mode's scissor
  const CliRun far = run_cli("ik --robot robotiq_3f --mode basic --fingertip finger_a=1,1,1 --json");
  ASSERT_EQ(far.code, 0);  // it ran; the verdict is in the JSON
  EXPECT_EQ(nlohmann::json::parse(far.out)["status"], "unreachable");
}

TEST(TelegraspCli, BadInputExitsTwoWithOneErrorLine) {
  for (const char* args : {"fk --robot nosuchhand --json", "fk --robot robotiq_3f --actuators 1,2,3 --json",
                           "fk --robot robotiq_3f --actuators 0,0,0,300 --json", "fk --robot robotiq_3f --actuators 0,0,nan,0",
                           "fk --robot robotiq_3f --joints finger_1_joint_1=5", "fk --robot robotiq_3f --joints nojoint=0",
                           "ik --robot robotiq_3f --fingertip finger_z=0,0,0", "ik --robot robotiq_3f --fingertip finger_a=0,0",
                           "ik --robot robotiq_3f --mode fist --fingertip finger_a=0,0,0", "fk --json",
                           "fk --robot human_hand --hand-length 2", "frobnicate", "fk --robot /nonexistent/hand.urdf"}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

TEST(TelegraspCli, TourRunsOnEveryBundledHand) {
  const CliRun r = run_cli("--json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["robots"].size(), 4u);
  for (const auto& robot : j["robots"]) {
    EXPECT_EQ(robot["ik_round_trip"]["solved"], robot["ik_round_trip"]["tried"]) << robot["name"];
  }
  const CliRun help = run_cli("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("position counts"), std::string::npos);
}

}  // namespace
}  // namespace telegrasp
