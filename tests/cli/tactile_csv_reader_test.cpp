// One tactile-CSV reader (issue 22): `telegrasp feedback` reads its input through the library's
// TactileCsvSource, the reader the service's tactile path uses, so a file is accepted or refused by the
// same rules and a refusal is the same message in both — the command's one error line is "error: "
// followed by the library's CsvError.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/operator/operator_csv.hpp"
#include "telegrasp/operator/operator_device.hpp"

namespace telegrasp {
namespace {

namespace fs = std::filesystem;

const std::string kHeader =
    "t,finger_a,finger_b,finger_c,scissor,finger_a_c0,finger_a_c1,finger_a_c2,finger_a_c3,finger_b_c0,finger_b_c1,finger_b_c2,"
    "finger_b_c3,finger_c_c0,finger_c_c1,finger_c_c2,finger_c_c3";
const std::string kZero = "0.0,150,150,150,132.3,800,800,800,800,800,800,800,800,800,800,800,800";
const std::string kPress = "0.0167,150,150,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800";

std::string write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name, std::ios::binary) << text;
  return (dir / name).string();
}

// The library's message for `file` read against the Robotiq (empty when it is accepted).
std::string library_error(const std::string& file) {
  const HandModel robot = test::bundled("robotiq_3f");
  try {
    const TactileCsvSource s(file, robot);
  } catch (const CsvError& e) {
    return e.what();
  }
  return {};
}

TEST(TactileCsv, FeedbackAndTheServiceReaderRefuseEachBadFileWithTheSameMessage) {
  const fs::path dir = test::temp_dir("tactile_one_reader");
  const std::string head = kHeader + "\n" + kZero + "\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"limits.csv", head + "0.0167,150,150,1e300,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n"},
      {"nan.csv", head + "0.0167,nan,150,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n"},
      {"count.csv", head + "0.0167,150,150,150,132.3,846,846,1024,846,800,800,800,800,800,800,800,800\n"},
      {"short.csv", head + "0.0167,150,150\n"},
      {"back.csv", head + kZero + "\n"},
      {"missing.csv", "t,finger_a,finger_b\n0,1,2\n"},
      {"dup.csv", "t,t\n0,0\n"},
      {"unknown.csv", kHeader + ",pressure\n" + kZero + ",1\n"},
      {"empty.csv", ""},
      {"head.csv", kHeader + "\n"},
      {"hex.csv", head + "0.0167,0x10,150,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n"},
  };
  for (const auto& [name, text] : cases) {
    const std::string file = write(dir, name, text);
    const std::string lib = library_error(file);
    ASSERT_FALSE(lib.empty()) << name << " was accepted by the library reader";
    EXPECT_NE(lib.find(file + ":"), std::string::npos) << lib;
    const test::CliRun r = test::run_telegrasp("feedback --robot robotiq_3f --input " + file + " --json");
    EXPECT_EQ(r.code, 2) << name << ": " << r.err;
    EXPECT_EQ(r.err, "error: " + lib + "\n") << name;
    EXPECT_TRUE(r.out.empty()) << name << ": nothing is written for a file that is refused: " << r.out;
  }
  fs::remove_all(dir);
}

TEST(TactileCsv, FeedbackRefusesAnUnknownColumnAsTheServiceReaderDoes) {
  const fs::path dir = test::temp_dir("tactile_unknown_column");
  const std::string file = write(dir, "extra.csv", kHeader + ",finger_d_c0\n" + kZero + ",800\n" + kPress + ",800\n");
  const test::CliRun r = test::run_telegrasp("feedback --robot robotiq_3f --input " + file + " --json");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.err,
            "error: " + file + ":1: column 18: unknown column 'finger_d_c0' (expected t, the hand's actuators, <fingertip>_c0..c3)\n");
  fs::remove_all(dir);
}

TEST(TactileCsv, FeedbackSkipsCommentLinesAsTheServiceReaderDoes) {
  const fs::path dir = test::temp_dir("tactile_comments");
  const std::string plain = write(dir, "plain.csv", kHeader + "\n" + kZero + "\n" + kPress + "\n");
  const std::string commented =
      write(dir, "commented.csv", "# a grasp recorded on the bench\n" + kHeader + "\n" + kZero + "\n# pressed\n" + kPress + "\n");
  const test::CliRun a = test::run_telegrasp("feedback --robot robotiq_3f --input " + plain + " --json");
  const test::CliRun b = test::run_telegrasp("feedback --robot robotiq_3f --input " + commented + " --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(library_error(commented), "");
  fs::remove_all(dir);
}

TEST(TactileCsv, SubnormalAndUnderflowingValuesReadAsOnTheCommandLine) {
  const fs::path dir = test::temp_dir("tactile_subnormal");
  // 1e-310 is a subnormal double; 1e-400 is below the smallest one and rounds to zero (number_problem's rule).
  const std::string file = write(
      dir, "tiny.csv", kHeader + "\n" + kZero + "\n" + "0.0167,1e-310,1e-400,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n");
  const HandModel robot = test::bundled("robotiq_3f");
  const TactileCsvSource s(file, robot);
  ASSERT_EQ(s.frames().size(), 2u);
  EXPECT_EQ(s.frames()[1].actuators[0], 1e-310);
  EXPECT_EQ(s.frames()[1].actuators[1], 0.0);
  const test::CliRun r = test::run_telegrasp("feedback --robot robotiq_3f --input " + file + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  fs::remove_all(dir);
}

TEST(TactileCsv, TheLibraryReaderReadsTheGloveJointAnglesAndRequiresThem) {
  const HandModel robot = test::bundled("robotiq_3f");
  const HandModel human = test::bundled("human_hand");
  std::vector<std::string> joints;
  std::string header = kHeader, angles;
  for (int qi = 0; qi < human.num_q(); ++qi) {
    joints.push_back(human.joints[static_cast<size_t>(human.q_joint[static_cast<size_t>(qi)])].name);
    header += "," + joints.back();
    angles += "," + std::to_string(0.01 * qi);
  }
  const fs::path dir = test::temp_dir("tactile_glove");
  const std::string file = write(dir, "glove.csv", header + "\n" + kZero + angles + "\n");
  const TactileCsvSource s(file, robot, joints);
  EXPECT_EQ(s.glove_joint_names(), joints);
  ASSERT_EQ(s.frames().size(), 1u);
  ASSERT_EQ(s.frames()[0].glove.size(), joints.size());
  for (size_t i = 0; i < joints.size(); ++i) EXPECT_DOUBLE_EQ(s.frames()[0].glove[i], 0.01 * static_cast<double>(i));
  // Without the glove the angle columns are unknown; with it, a missing one is named.
  EXPECT_NE(library_error(file).find("unknown column '" + joints[0] + "'"), std::string::npos) << library_error(file);
  const std::string plain = write(dir, "plain.csv", kHeader + "\n" + kZero + "\n");
  try {
    const TactileCsvSource g(plain, robot, joints);
    ADD_FAILURE() << "a glove recording without the angles was accepted";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find(plain + ":1: missing column '" + joints[0] + "'"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace telegrasp
