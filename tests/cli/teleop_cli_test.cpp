// detect, calibrate, map, simulate-operator and intent-eval as a user runs them: outputs, exit codes,
// error lines that name the file and line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "support/test_paths.hpp"

namespace telegrasp {
namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

CliRun run_cli(const std::string& args, const std::filesystem::path& dir) {
  const std::string cmd = test::telegrasp_binary().string() + " " + args + " >" + (dir / "out").string() + " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "out"), slurp(dir / "err")};
}

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> v;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);)
    if (!line.empty()) v.push_back(nlohmann::json::parse(line));
  return v;
}

TEST(TeleopCli, SimulateDetectCalibrateMap) {
  const auto dir = test::temp_dir("teleop_cli");
  const std::string op = (dir / "op.csv").string(), labels = (dir / "labels.jsonl").string();
  CliRun r = run_cli("simulate-operator --seed 3 --gestures 8 --ranges training --output " + op + " --labels " + labels + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["gestures"], 8);
  const auto truth = json_lines(slurp(labels));
  ASSERT_EQ(truth.size(), 8u);

  r = run_cli("detect --input " + op + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto grasps = json_lines(r.out);
  ASSERT_EQ(grasps.size(), truth.size());
  int correct = 0;
  for (size_t k = 0; k < grasps.size(); ++k) {
    for (const char* key : {"t_start", "t_end", "mode"}) ASSERT_TRUE(grasps[k].contains(key)) << key;
    EXPECT_NEAR(grasps[k]["t_start"].get<double>(), truth[k]["t_close"].get<double>(), 0.5);
    // The end: the last zero crossing of dA/dt before the opening is confirmed, within the opening.
    EXPECT_GE(grasps[k]["t_end"].get<double>(), truth[k]["t_open"].get<double>() - 0.2);
    EXPECT_LE(grasps[k]["t_end"].get<double>(), truth[k]["t_opened"].get<double>());
    correct += grasps[k]["mode"] == truth[k]["mode"];
  }
  EXPECT_GE(correct, 7);

  const std::string cal = (dir / "cal.yaml").string();
  r = run_cli("calibrate --input " + op + " --output " + cal + " --operator alice --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(cal).find("telegrasp-calibration/1"), std::string::npos);
  r = run_cli("detect --input " + op + " --calibration " + cal + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_lines(r.out).size(), truth.size());

  for (const char* robot : {"robotiq_3f", "schunk_svh"}) {
    for (const char* mapper : {"contact_sphere", "joint", "pose"}) {
      const std::string out = (dir / (std::string(robot) + mapper + ".csv")).string();
      r = run_cli(std::string("map --input ") + op + " --robot " + robot + " --mapper " + mapper + " --output " + out + " --json", dir);
      ASSERT_EQ(r.code, 0) << robot << " " << mapper << ": " << r.err;
      std::ifstream in(out);
      std::string header;
      std::getline(in, header);
      EXPECT_EQ(header,
                std::string("t,mode,") + (std::string(robot) == "robotiq_3f" ? "finger_a,finger_b,finger_c,scissor"
                                                                             : "Thumb_Flexion,Thumb_Opposition,Index_Finger_Distal,"
                                                                               "Index_Finger_Proximal,Middle_Finger_Distal,"
                                                                               "Middle_Finger_Proximal,Ring_Finger,Pinky,Finger_Spread"));
      int rows = 0, modes_seen = 0;
      std::set<std::string> modes;
      for (std::string line; std::getline(in, line); ++rows) {
        std::stringstream ss(line);
        std::string t, mode;
        std::getline(ss, t, ',');
        std::getline(ss, mode, ',');
        modes.insert(mode);
      }
      modes_seen = static_cast<int>(modes.size());
      EXPECT_EQ(rows, summary["samples"].get<int>());
      EXPECT_EQ(modes_seen, 5) << robot << " " << mapper;  // halt and the four grasp modes
    }
  }
}

TEST(TeleopCli, BadInputGetsOneErrorLineAndExitTwo) {
  const auto dir = test::temp_dir("teleop_cli_bad");
  const std::string bad = (dir / "bad.csv").string();
  std::ofstream(bad) << "t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_z\n"
                        "0,0,0,0,0.1,0,0,0.1,0.02,0\n0.01,0,0,0,0.1,0,0,0.1,0.02,zz\n";
  CliRun r = run_cli("detect --input " + bad, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv:3: column 'middle_z': 'zz' is not a number"), std::string::npos) << r.err;
  r = run_cli("detect --input " + (dir / "missing.csv").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.csv: cannot open"), std::string::npos) << r.err;
  const std::string good = (dir / "good.csv").string();
  std::ofstream(good) << "t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_z\n"
                         "0,0,0,0,0.1,0,0,0.1,0.02,0\n0.01,0,0,0,0.1,0,0,0.1,0.02,0\n";
  r = run_cli("map --input " + good + " --robot robotiq_3f --mapper magic --output x.csv", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error:"), std::string::npos) << r.err;
  r = run_cli("map --input " + good + " --robot no_such_hand --output " + (dir / "x.csv").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robot 'no_such_hand': unknown"), std::string::npos) << r.err;
  const std::string badcal = (dir / "cal.yaml").string();
  std::ofstream(badcal) << "format: telegrasp-calibration/1\nd0: [0.1, 0.02]\n";
  r = run_cli("detect --input " + good + " --calibration " + badcal, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cal.yaml"), std::string::npos) << r.err;
  r = run_cli("simulate-operator --output " + (dir / "o.csv").string() + " --ranges nope", dir);
  EXPECT_EQ(r.code, 2);
  // A glove-only file gets an error if a glove joint is missing, naming it.
  std::ofstream(dir / "glove.csv") << "t,thumb_mcp\n0,0.1\n";
  r = run_cli("detect --input " + (dir / "glove.csv").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing: thumb_cmc_abduction"), std::string::npos) << r.err;
}

TEST(TeleopCli, IntentEvalReportsAConfusionMatrix) {
  const auto dir = test::temp_dir("teleop_cli_eval");
  const CliRun r = run_cli("intent-eval --operators 4 --first-seed 0 --ranges training --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["gestures"], 48);
  int total = 0;
  for (const char* t : {"basic", "pinch", "scissor", "ring"})
    for (const char* p : {"basic", "pinch", "scissor", "ring"}) total += j["confusion"][t][p].get<int>();
  EXPECT_EQ(total, 48 - j["missed"].get<int>());
  EXPECT_GT(j["accuracy"].get<double>(), 0.8);
}

}  // namespace
}  // namespace telegrasp
