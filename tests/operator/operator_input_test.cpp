// The operator-side inputs `telegrasp run` reads (issue 22): the replayed recording's gaps are bounded
// at load, naming the line; the tactile CSV read against the robot refuses actuator values outside the
// hand's limits (file:line:column) and accepts a UTF-8 byte order mark and CRLF line ends as the
// operator CSV does.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "support/test_paths.hpp"
#include "telegrasp/operator/operator_device.hpp"

namespace telegrasp {
namespace {

namespace fs = std::filesystem;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

std::string exact(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// A tactile CSV for `robot`: header, then one row per entry of `actuator_values` (the first actuator's
// value; the others at their minimum), cells at 500.
std::string tactile_csv(const HandModel& robot, const std::vector<std::string>& first_actuator, const std::string& eol = "\n") {
  std::ostringstream s;
  s << "t";
  for (const Actuator& a : robot.actuators) s << "," << a.name;
  for (const Fingertip& f : robot.fingertips)
    for (int k = 0; k < 4; ++k) s << "," << f.name << "_c" << k;
  s << eol;
  for (size_t i = 0; i < first_actuator.size(); ++i) {
    s << 0.01 * static_cast<double>(i);
    for (size_t a = 0; a < robot.actuators.size(); ++a) s << "," << (a == 0 ? first_actuator[i] : exact(robot.actuators[a].min));
    for (size_t f = 0; f < robot.fingertips.size(); ++f)
      for (int k = 0; k < 4; ++k) s << ",500";
    s << eol;
  }
  return s.str();
}

TEST(TactileCsvBadInput, ActuatorValuesOutsideTheHandsLimitsAreRefusedNamingLineAndColumn) {
  const HandModel robot = test::bundled("robotiq_3f");
  const fs::path dir = test::temp_dir("tactile_limits");
  const Actuator& a0 = robot.actuators[0];
  std::ofstream(dir / "ok.csv") << tactile_csv(robot, {exact(a0.min), exact(a0.max), "100"});
  EXPECT_EQ(TactileCsvSource(dir / "ok.csv", robot).frames().size(), 3u);
  for (const std::string bad : {"1e300", "-1", "255.5", "-1e300"}) {
    std::ofstream(dir / "bad.csv") << tactile_csv(robot, {"10", bad});
    const std::string e = error_of([&] { TactileCsvSource s(dir / "bad.csv", robot); });
    EXPECT_NE(e.find("bad.csv:3: " + a0.name + " (column 2): '" + bad + "' is outside " + a0.name + "'s limits [0, 255] counts"),
              std::string::npos)
        << bad << " -> " << e;
  }
  for (const std::string bad : {"inf", "nan"}) {
    std::ofstream(dir / "bad.csv") << tactile_csv(robot, {bad});
    const std::string e = error_of([&] { TactileCsvSource s(dir / "bad.csv", robot); });
    EXPECT_NE(e.find("bad.csv:2: " + a0.name + " (column 2): '" + bad + "' is not a finite number"), std::string::npos)
        << bad << " -> " << e;
  }
  std::ofstream(dir / "bad.csv") << tactile_csv(robot, {"1e999"});
  const std::string huge = error_of([&] { TactileCsvSource s(dir / "bad.csv", robot); });
  EXPECT_NE(huge.find("bad.csv:2: " + a0.name + " (column 2): '1e999' is too large for a number"), std::string::npos) << huge;
  // Without the robot (names only) the values are not judged.
  std::ofstream(dir / "bad.csv") << tactile_csv(robot, {"1e300"});
  EXPECT_EQ(TactileCsvSource(dir / "bad.csv").frames().size(), 1u);
  fs::remove_all(dir);
}

TEST(TactileCsvBadInput, AUtf8ByteOrderMarkAndCrlfAreAcceptedLikeTheOperatorCsv) {
  const HandModel robot = test::bundled("schunk_svh");
  const fs::path dir = test::temp_dir("tactile_bom");
  const std::vector<std::string> values = {"0", "0.1", "0.2"};
  std::ofstream(dir / "plain.csv", std::ios::binary) << tactile_csv(robot, values);
  std::ofstream(dir / "bom.csv", std::ios::binary) << "\xEF\xBB\xBF" << tactile_csv(robot, values, "\r\n");
  const TactileCsvSource plain(dir / "plain.csv", robot), bom(dir / "bom.csv", robot);
  ASSERT_EQ(bom.frames().size(), plain.frames().size());
  EXPECT_EQ(bom.actuator_names(), plain.actuator_names());
  EXPECT_EQ(bom.fingertip_names(), plain.fingertip_names());
  for (size_t i = 0; i < plain.frames().size(); ++i) {
    EXPECT_EQ(bom.frames()[i].t_s, plain.frames()[i].t_s);
    EXPECT_EQ(bom.frames()[i].actuators, plain.frames()[i].actuators);
    EXPECT_EQ(bom.frames()[i].raw, plain.frames()[i].raw);
  }
  fs::remove_all(dir);
}

const char* kHeader = "t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_z\n";
std::string row(const std::string& t) { return t + ",0.02,0.01,0.05,0.03,-0.02,0.09,0.0,-0.02,0.1\n"; }

TEST(ReplayBadInput, AGapLongerThanTheMaximumIsRefusedAtLoadNamingTheLine) {
  const fs::path dir = test::temp_dir("replay_gap");
  std::ofstream(dir / "gap.csv") << kHeader << row("0") << "# a comment\n" << row("0.001") << row("1000000.001") << row("1000000.002");
  const std::string e = error_of([&] { CsvReplayDevice d(dir / "gap.csv"); });
  EXPECT_NE(e.find("gap.csv:5: column 't': 1e+06 s is 1e+06 s after the previous sample (expected at most 60 s between samples)"),
            std::string::npos)
      << e;
  // The maximum itself is accepted, and so are non-finite and decreasing times refused as before.
  std::ofstream(dir / "max.csv") << kHeader << row("0") << row("60");
  EXPECT_EQ(CsvReplayDevice(dir / "max.csv").timeline().samples().size(), 2u);
  std::ofstream(dir / "inf.csv") << kHeader << row("0") << row("inf");
  EXPECT_NE(error_of([&] { CsvReplayDevice d(dir / "inf.csv"); }).find("inf.csv:3: column 't': 'inf' is not a number"), std::string::npos);
  std::ofstream(dir / "back.csv") << kHeader << row("1") << row("0.5");
  EXPECT_NE(error_of([&] { CsvReplayDevice d(dir / "back.csv"); }).find("back.csv:3: time 0.5 s is not after 1 s (line 2): column 't'"),
            std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace telegrasp
