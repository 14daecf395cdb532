// telegrasp feedback as a user runs it: a tactile CSV in, one JSON object per sample out with the
// master's forces; malformed rows are refused with their line number.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_run.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {
namespace {

const char* kHeader =
    "t,finger_a,finger_b,finger_c,scissor,finger_a_c0,finger_a_c1,finger_a_c2,finger_a_c3,finger_b_c0,finger_b_c1,finger_b_c2,"
    "finger_b_c3,finger_c_c0,finger_c_c1,finger_c_c2,finger_c_c3\n";

TEST(FeedbackCli, ACentredPressOnFingerAReachesTheThumbScaledToTheMaster) {
  const auto dir = test::temp_dir("feedback_cli");
  // 46 counts on each of finger A's cells = a contact at the pad centre: F = 4·46 / (40 · 4·e^(−9/16))
  // = 2.02 N; the thumb (finger A) feels 3/60 of it.
  const double F = 4 * 46.0 / (40.0 * 4 * std::exp(-2.0 * 0.003 * 0.003 / (2 * 0.004 * 0.004)));
  std::ofstream(dir / "in.csv") << kHeader << "0.0,150,150,150,132.3,800,800,800,800,800,800,800,800,800,800,800,800\n"
                                << "0.0167,150,150,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n";
  const auto r = test::run_telegrasp("feedback --robot robotiq_3f --operator haptic_3f --input " + (dir / "in.csv").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::vector<nlohmann::json> rows;
  while (std::getline(lines, line)) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 2u);
  const auto thumb = rows[1]["forces"]["thumb"];
  const double norm =
      std::sqrt(std::pow(thumb[0].get<double>(), 2) + std::pow(thumb[1].get<double>(), 2) + std::pow(thumb[2].get<double>(), 2));
  EXPECT_NEAR(norm, std::min(0.05 * F, 100.0 * 0.0167), 0.01 * F);
  for (const char* f : {"index", "middle"})
    for (int i = 0; i < 3; ++i) EXPECT_EQ(rows[1]["forces"][f][i].get<double>(), 0.0);
}

TEST(FeedbackCli, MalformedInputIsRefusedWithTheLine) {
  const auto dir = test::temp_dir("feedback_cli_bad");
  std::ofstream(dir / "bad.csv") << kHeader << "0.0,150,150,150,132.3,800,800,800,800,800,800,800,800,800,800,800,800\n"
                                 << "0.0167,150,150,150,132.3,846,846,nan,846,800,800,800,800,800,800,800,800\n";
  auto r = test::run_telegrasp("feedback --robot robotiq_3f --input " + (dir / "bad.csv").string() + " --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv:3"), std::string::npos) << r.err;
  std::ofstream(dir / "short.csv") << "t,finger_a\n0,1\n";
  r = test::run_telegrasp("feedback --robot robotiq_3f --input " + (dir / "short.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing column 'finger_b'"), std::string::npos) << r.err;
  std::ofstream(dir / "range.csv") << kHeader << "0.0,150,150,150,132.3,800,800,800,800,800,800,800,800,800,800,800,2000\n";
  r = test::run_telegrasp("feedback --robot robotiq_3f --input " + (dir / "range.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("range.csv:2: finger_c_c3"), std::string::npos) << r.err;
  // The glove needs the operator's joint angles too.
  std::ofstream(dir / "noglove.csv") << kHeader << "0.0,150,150,150,132.3,800,800,800,800,800,800,800,800,800,800,800,800\n";
  r = test::run_telegrasp("feedback --robot robotiq_3f --operator human_hand --input " + (dir / "noglove.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("noglove.csv:1: missing column '"), std::string::npos) << r.err;
}

TEST(FeedbackCli, TheGloveGetsVibrationLevelsPerFinger) {
  const HandModel human = test::bundled("human_hand");
  const auto dir = test::temp_dir("feedback_cli_glove");
  std::string header = std::string(kHeader);
  header.pop_back();
  std::string angles;
  for (int qi = 0; qi < human.num_q(); ++qi) {
    const Joint& j = human.joints[static_cast<size_t>(human.q_joint[static_cast<size_t>(qi)])];
    header.append(",").append(j.name);
    angles.append(",").append(std::to_string(j.lower + 0.4 * (j.upper - j.lower)));
  }
  std::ofstream out(dir / "glove.csv");
  out << header << "\n"
      << "0.0,150,150,150,132.3,800,800,800,800,800,800,800,800,800,800,800,800" << angles << "\n";
  for (int k = 1; k <= 10; ++k)
    out << 0.0167 * k << ",150,150,150,132.3,1000,1000,1000,1000,800,800,800,800,800,800,800,800" << angles << "\n";
  out.close();
  const auto r =
      test::run_telegrasp("feedback --robot robotiq_3f --operator human_hand --input " + (dir / "glove.csv").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line, last;
  int n = 0;
  while (std::getline(lines, line)) last = line, ++n;
  EXPECT_EQ(n, 11);
  const auto j = nlohmann::json::parse(last);
  // Finger A (the thumb) presses 200 counts per cell (≈ 8.8 N); the index and middle fingers are free.
  EXPECT_GT(j["vibration"]["thumb"].get<int>(), 0);
  EXPECT_EQ(j["vibration"]["index"].get<int>(), 0);
  EXPECT_EQ(j["vibration"]["middle"].get<int>(), 0);
  EXPECT_FALSE(j["vibration"].contains("ring")) << "the Robotiq maps no ring finger";
}

}  // namespace
}  // namespace telegrasp
