// Bad command-line input, as a hostile user gives it (issue 22): every numeric option refuses NaN, inf,
// overflow, out-of-range and empty values at parse time; numbers accept every finite double; plan's
// missing ends, out-of-limit actuators and unknown modes are bad input; values are quoted short and
// printable; the tactile CSV of `feedback` is read like the operator CSV. Each refusal is exit 2 with
// exactly one line on stderr, starting "error:", and nothing from a library.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <cctype>
#include <fstream>
#include <sstream>

#include "support/cli_run.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/planning/transition_planner.hpp"

namespace telegrasp {
namespace {

using test::CliRun;
using test::run_telegrasp;

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Exit 2 and stderr exactly one line, "error: ...", holding every needle, printable and short.
void expect_bad_input(const CliRun& r, const std::vector<std::string>& needles, const std::string& args) {
  EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 1u) << args << "\n" << r.err;
  EXPECT_EQ(lines[0].rfind("error: ", 0), 0u) << args << "\n" << r.err;
  EXPECT_EQ(lines[0].find("internal"), std::string::npos) << args << "\n" << r.err;
  for (const auto& n : needles) EXPECT_NE(lines[0].find(n), std::string::npos) << args << "\nwanted: " << n << "\ngot: " << r.err;
  for (unsigned char c : lines[0]) EXPECT_TRUE(std::isprint(c)) << args << ": unprintable byte " << int(c) << " in " << r.err;
  EXPECT_LT(lines[0].size(), 600u) << args;
}

CliRun expect_refused(const std::string& args, const std::vector<std::string>& needles) {
  const CliRun r = run_telegrasp(args);
  expect_bad_input(r, needles, args);
  return r;
}

const char* kTactileHeader =
    "t,finger_a,finger_b,finger_c,scissor,finger_a_c0,finger_a_c1,finger_a_c2,finger_a_c3,finger_b_c0,finger_b_c1,finger_b_c2,"
    "finger_b_c3,finger_c_c0,finger_c_c1,finger_c_c2,finger_c_c3";
const char* kTactileZero = "0.0,150,150,150,132.3,800,800,800,800,800,800,800,800,800,800,800,800";
const char* kTactilePress = "0.0167,150,150,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800";

// ---- cause 6: plan's missing ends ----

TEST(BadInput, PlanWithFromButNoToIsRefusedNamingTheMissingOption) {
  expect_refused("plan --robot robotiq_3f --from basic", {"--to MODE or --to-actuators", "is required"});
  expect_refused("plan --robot robotiq_3f --from-actuators 0,0,0,132.3", {"--to MODE or --to-actuators", "is required"});
}

TEST(BadInput, PlanWithToButNoFromIsRefusedNamingTheMissingOption) {
  expect_refused("plan --robot robotiq_3f --to pinch", {"--from MODE or --from-actuators", "is required"});
  expect_refused("plan --robot robotiq_3f --to-actuators 0,0,0,132.3", {"--from MODE or --from-actuators", "is required"});
}

// ---- cause 10: every numeric option, checked at parse time ----

TEST(BadInput, IkToleranceNanIsRefusedNamingTheOptionAndRange) {
  expect_refused("ik --robot robotiq_3f --fingertip finger_a=0.08,0.15,0 --tolerance nan", {"--tolerance", "'nan'", "[1e-09, 1] m"});
}

struct NumericOption {
  std::string command;  ///< the command line up to the option (required options given), {dir} a temporary directory
  std::string option;
  std::string out_of_range;
  std::string range;  ///< as the message writes it
  bool integer = false;
};

TEST(BadInput, EveryNumericOptionRefusesNonFiniteHugeOutOfRangeAndEmptyValues) {
  const std::string dir = test::temp_dir("bad_numeric").string();
  const std::string csv = dir + "/op.csv";
  const std::vector<NumericOption> options = {
      {"ik --robot robotiq_3f --fingertip finger_a=0.08,0.15,0", "--tolerance", "2", "[1e-09, 1] m"},
      {"check --robot robotiq_3f", "--margin", "0.5", "[0, 0.1] m"},
      {"plan --robot robotiq_3f --from basic --to pinch", "--margin", "-0.001", "[0, 0.1] m"},
      {"transitions --robot robotiq_3f", "--margin", "1", "[0, 0.1] m"},
      {"fk --robot human_hand", "--hand-length", "0.5", "[0.1, 0.3] m"},
      {"hold --robot robotiq_3f --object sphere --grasp power_sphere", "--mass", "0", "[0.001, 1000] kg"},
      {"hold --robot robotiq_3f --object sphere --grasp power_sphere", "--radius", "0", "(0, 0.5] m"},
      {"hold --robot robotiq_3f --object cylinder --grasp medium_wrap", "--length", "-1", "(0, 1] m"},
      {"grasp-plan --robot robotiq_3f --object sphere", "--mass", "2000", "[0.001, 1000] kg"},
      {"grasp-plan --robot robotiq_3f --object sphere", "--radius", "0.6", "(0, 0.5] m"},
      {"grasp-plan --robot robotiq_3f --object disk", "--length", "0", "(0, 1] m"},
      {"grasp-plan --robot robotiq_3f --object sphere", "--candidates", "0", "[1, 10000]", true},
      {"grasp-plan --robot robotiq_3f --object sphere", "--validate", "101", "[0, 100]", true},
      {"taxonomy-test --objects none --output " + dir + "/tt.md", "--threads", "65", "[1, 64]", true},
      {"run --session " + dir + "/s.log", "--duration", "-1", "[0, 86400] s"},
      {"driver --gripper sim", "--timeout", "0", "(0, 600] s"},
      {"detect --input " + csv, "--glove-hand-length", "0.05", "[0.1, 0.3] m"},
      {"calibrate --input " + csv + " --output " + dir + "/cal.yaml", "--glove-hand-length", "0.31", "[0.1, 0.3] m"},
      {"map --input " + csv + " --robot robotiq_3f --output " + dir + "/map.csv", "--glove-hand-length", "1", "[0.1, 0.3] m"},
      {"simulate-operator --output " + dir + "/sim.csv", "--seed", "-1", "[0, 18446744073709551615]", true},
      {"simulate-operator --output " + dir + "/sim.csv", "--gestures", "0", "[1, 10000]", true},
      {"intent-eval", "--operators", "10001", "[1, 10000]", true},
      {"intent-eval", "--first-seed", "-5", "[0, 18446744073709551615]", true},
      {"regress --output " + dir + "/r.json", "--seeds", "1001", "[0, 1000]", true},
  };
  for (const NumericOption& o : options) {
    for (const std::string& v : std::vector<std::string>{"nan", "inf", "-inf", "1e400", "NaN", "0x1p-3", "1.5.2", o.out_of_range, ""}) {
      // --option=value (a value starting with '-' is a value); the empty value as a separate argument.
      const std::string args = o.command + " " + o.option + (v.empty() ? " ''" : "='" + v + "'");
      std::vector<std::string> needles = {o.option + ": ", o.range};
      needles.push_back(v.empty() ? "empty value" : "'" + v + "'");
      expect_refused(args, needles);
    }
    if (o.integer) expect_refused(o.command + " " + o.option + " 2.5", {o.option + ": ", "'2.5' is not an integer", o.range});
  }
  // The value used is the value checked: a subnormal margin is a margin (clear of collisions at home).
  const CliRun r = run_telegrasp("check --robot robotiq_3f --margin 1e-310 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"margin_m\":1e-310"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

// ---- cause 11: numbers ----

TEST(BadInput, SubnormalActuatorValuesAreAcceptedAsTheNumbersTheyAre) {
  const CliRun sub = run_telegrasp("fk --robot robotiq_3f --actuators 1e-310,0,0,0 --json");
  ASSERT_EQ(sub.code, 0) << sub.err;
  EXPECT_TRUE(sub.err.empty()) << sub.err;
  EXPECT_NE(sub.out.find("1e-310"), std::string::npos) << sub.out;
  // Below the smallest subnormal a decimal rounds to zero: the same pose as 0.
  const CliRun tiny = run_telegrasp("fk --robot robotiq_3f --actuators 1e-400,0,0,0 --json");
  const CliRun zero = run_telegrasp("fk --robot robotiq_3f --actuators 0,0,0,0 --json");
  ASSERT_EQ(tiny.code, 0) << tiny.err;
  EXPECT_EQ(tiny.out, zero.out);
  // Surrounding blanks and a leading '+' are a number too.
  const CliRun plus = run_telegrasp("fk --robot robotiq_3f --actuators '+0, 0 ,0,0' --json");
  ASSERT_EQ(plus.code, 0) << plus.err;
  EXPECT_EQ(plus.out, zero.out);
}

TEST(BadInput, NonNumbersInAnActuatorListAreRefusedNamingActuatorAndValue) {
  for (const auto& [v, why] :
       std::vector<std::pair<std::string, std::string>>{{"nan", "is not a finite number"},
                                                        {"-inf", "is not a finite number"},
                                                        {"1e400", "is too large"},
                                                        {"0x1p3", "is not a decimal number (hexadecimal is not accepted)"},
                                                        {"1.5abc", "is not a number"},
                                                        {"1e", "is not a number"},
                                                        {"--", "is not a number"}})
    expect_refused("fk --robot robotiq_3f --actuators='0," + v + ",0,0'", {"--actuators finger_b: '" + v + "' " + why});
  expect_refused("fk --robot robotiq_3f --actuators=',0,0,0'", {"--actuators finger_a: empty value"});
  expect_refused("check --robot robotiq_3f --joints finger_1_joint_1=inf", {"--joints finger_1_joint_1: 'inf' is not a finite number"});
  expect_refused("ik --robot robotiq_3f --fingertip finger_a=0,nan,0", {"--fingertip finger_a: 'nan' is not a finite number"});
}

// ---- out-of-limit actuators and unknown modes ----

TEST(BadInput, PlanToActuatorsOutsideTheLimitsIsBadInputNamingActuatorValueAndLimits) {
  expect_refused("plan --robot robotiq_3f --from basic --to-actuators 300,0,0,0",
                 {"--to-actuators finger_a: 300 is outside [0, 255] counts"});
  expect_refused("plan --robot robotiq_3f --from-actuators 0,0,-1,0 --to basic",
                 {"--from-actuators finger_c: -1 is outside [0, 255] counts"});
  expect_refused("check --robot robotiq_3f --actuators 0,0,0,256", {"--actuators scissor: 256 is outside [0, 255] counts"});
  expect_refused("fk --robot robotiq_3f --actuators 0,1e300,0,0", {"--actuators finger_b: 1e+300 is outside [0, 255] counts"});
  expect_refused("driver --gripper sim --actuators 0,0,0,999", {"--actuators scissor: 999 is outside [0, 255] counts"});
}

TEST(BadInput, UnknownModeNamesAreRefusedListingTheKnownOnes) {
  expect_refused("plan --robot robotiq_3f --from basic --to fist", {"--to: no mode 'fist'", "basic, pinch, wide, scissor, ring"});
  expect_refused("ik --robot robotiq_3f --fingertip finger_a=0.08,0.15,0 --mode fist",
                 {"--mode: no mode 'fist'", "basic, pinch, wide, scissor, ring"});
  expect_refused("driver --gripper robotiq_3f_tcp://127.0.0.1:1 --mode fist", {"--mode: 'fist'", "basic, pinch, wide or scissor"});
}

// ---- messages quote short, printable excerpts ----

TEST(BadInput, LongOrBinaryValuesAreQuotedAsShortPrintableExcerpts) {
  const std::string huge(100000, '7');
  const std::string bin = "\"$(printf 'a\\001\\033[31m\\377b')\"";  // through sh: control bytes, an escape, a non-UTF-8 byte
  for (const std::string& args :
       {"fk --robot robotiq_3f --actuators 1," + huge + "x,0,0", "fk --robot robotiq_3f --actuators 1," + bin + ",0,0",
        "ik --robot robotiq_3f --fingertip " + bin + "=0,0,0", "ik --robot robotiq_3f --fingertip finger_a=" + huge,
        "check --robot robotiq_3f --joints " + bin + "=1", "plan --robot robotiq_3f --from basic --to " + bin,
        "check --robot robotiq_3f --margin " + huge, "check --robot robotiq_3f --bogus " + huge, "check --robot robotiq_3f " + bin,
        "driver --gripper sim --mode " + bin}) {
    const CliRun r = run_telegrasp(args);
    expect_bad_input(r, {}, args.substr(0, 120));
    EXPECT_LT(r.err.size(), 400u) << args.substr(0, 120);
  }
}

TEST(BadInput, MessagesFromEveryLayerAreOnePrintableLine) {
  // A value with a newline and an "error:" of its own, and raw bytes, through the model loader's and the
  // driver's messages: still one line on stderr, the bytes written \xHH.
  const std::string nl = "\"$(printf 'x\\nerror: second line\\001\\377')\"";
  for (const std::string& args : {"fk --robot " + nl, "check --robot " + nl + ".urdf", "fk --robot robotiq_3f --actuation " + nl,
                                  "driver --gripper " + nl, "driver --gripper robotiq_3f_tcp://" + nl})
    expect_refused(args, {});
}

// ---- the tactile CSV of feedback ----

std::string write(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

TEST(BadInput, TactileCsvWithBomAndCrlfReadsAsThePlainOne) {
  const std::string dir = test::temp_dir("bad_tactile_bom").string();
  const std::string plain = std::string(kTactileHeader) + "\n" + kTactileZero + "\n" + kTactilePress + "\n";
  const std::string bom = "\xEF\xBB\xBF" + std::string(kTactileHeader) + "\r\n" + kTactileZero + "\r\n" + kTactilePress + "\r\n";
  const CliRun a = run_telegrasp("feedback --robot robotiq_3f --input " + write(dir, "plain.csv", plain) + " --json");
  const CliRun b = run_telegrasp("feedback --robot robotiq_3f --input " + write(dir, "bom.csv", bom) + " --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(lines_of(a.out).size(), 2u);
  EXPECT_EQ(a.out, b.out);
  EXPECT_TRUE(b.err.empty()) << b.err;
}

TEST(BadInput, TactileCsvActuatorOutsideTheLimitsOrNonFiniteIsRefusedWithFileLineColumn) {
  const std::string dir = test::temp_dir("bad_tactile_limits").string();
  const std::string head = std::string(kTactileHeader) + "\n" + kTactileZero + "\n";
  auto f = write(dir, "huge.csv", head + "0.0167,150,150,1e300,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n");
  expect_refused("feedback --robot robotiq_3f --input " + f,
                 {"huge.csv:3: finger_c (column 4): '1e300' is outside finger_c's limits [0, 255]"});
  f = write(dir, "neg.csv", head + "0.0167,150,150,150,-0.5,846,846,846,846,800,800,800,800,800,800,800,800\n");
  expect_refused("feedback --robot robotiq_3f --input " + f, {"neg.csv:3: scissor (column 5): '-0.5' is outside"});
  f = write(dir, "nan.csv", head + "0.0167,nan,150,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n");
  expect_refused("feedback --robot robotiq_3f --input " + f, {"nan.csv:3: finger_a (column 2): 'nan' is not a finite number"});
  f = write(dir, "t.csv", head + "inf,150,150,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n");
  expect_refused("feedback --robot robotiq_3f --input " + f, {"t.csv:3: t (column 1): 'inf' is not a finite number"});
}

TEST(BadInput, TactileCsvCountsOutside0To1023AreRefusedWithFileLineColumn) {
  const std::string dir = test::temp_dir("bad_tactile_counts").string();
  const std::string head = std::string(kTactileHeader) + "\n" + kTactileZero + "\n";
  for (const std::string& v : std::vector<std::string>{"1024", "-1", "12.5", "1e9"}) {
    const auto f = write(dir, "c.csv", head + "0.0167,150,150,150,132.3,846,846," + v + ",846,800,800,800,800,800,800,800,800\n");
    expect_refused("feedback --robot robotiq_3f --input " + f, {"c.csv:3: finger_a_c2 (column 8): '" + v + "'", "0..1023"});
  }
}

TEST(BadInput, TactileCsvShortLongEmptyAndHeaderOnlyFilesAreEachNamed) {
  const std::string dir = test::temp_dir("bad_tactile_shape").string();
  const std::string head = std::string(kTactileHeader) + "\n" + kTactileZero + "\n";
  expect_refused("feedback --robot robotiq_3f --input " + write(dir, "short.csv", head + "0.0167,150,150\n"),
                 {"short.csv:3: short row: 3 values, expected 17"});
  expect_refused("feedback --robot robotiq_3f --input " + write(dir, "long.csv", head + kTactilePress + ",1\n"),
                 {"long.csv:3: long row: 18 values, expected 17"});
  expect_refused("feedback --robot robotiq_3f --input " + write(dir, "empty.csv", ""), {"empty.csv:1: empty file"});
  expect_refused("feedback --robot robotiq_3f --input " + write(dir, "head.csv", std::string(kTactileHeader) + "\n"),
                 {"head.csv: no samples after the header line"});
  expect_refused("feedback --robot robotiq_3f --input " + write(dir, "cols.csv", "t,finger_a,finger_b\n0,1,2\n"),
                 {"cols.csv:1: missing column 'finger_c'"});
  expect_refused("feedback --robot robotiq_3f --input " + write(dir, "dup.csv", "t,t\n0,0\n"),
                 {"dup.csv:1: column 2: duplicate column 't'"});
  expect_refused("feedback --robot robotiq_3f --input " + dir, {"is a directory"});
  expect_refused("feedback --robot robotiq_3f --input " +
                     write(dir, "back.csv", head + "0.0,150,150,150,132.3,846,846,846,846,800,800,800,800,800,800,800,800\n"),
                 {"back.csv:3: t (column 1): '0.0' is not after the previous row's 0 s", "expected t to increase"});
}

// ---- third-party output ----

TEST(BadInput, OmplPrintsNothingOnceAPlannerExists) {
  const HandModel m = test::bundled("robotiq_3f");
  const TransitionPlanner planner(share(m), compute_allowed_collisions(m), PlanOptions{});
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  OMPL_WARN("a warning OMPL would print");
  OMPL_ERROR("an error OMPL would print");
  OMPL_INFORM("information OMPL would print");
  const std::string err = testing::internal::GetCapturedStderr();
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_TRUE(err.empty()) << err;
  EXPECT_TRUE(out.empty()) << out;
}

// Object URDFs go through the hand loader's URDF check (tests/sim/object_file_test.cpp): the field is
// named with file:line before urdfdom could log and drop it.
TEST(BadInput, ObjectUrdfUrdfdomCannotParseIsRefusedNamingTheFieldAndNoLibraryLines) {
  const std::string dir = test::temp_dir("bad_object_urdf").string();
  const std::string link =
      "<link name=\"a\"><inertial><mass value=\"MASS\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" "
      "izz=\"1e-4\"/></inertial><collision><geometry>GEOM</geometry></collision></link>";
  auto object = [&](const std::string& name, const std::string& mass, const std::string& geom, const std::string& extra = "") {
    std::string l = link;
    l.replace(l.find("MASS"), 4, mass);
    l.replace(l.find("GEOM"), 4, geom);
    return write(dir, name, "<robot name=\"o\">" + l + extra + "</robot>");
  };
  const std::string box = "<box size=\"0.05 0.05 0.05\"/>";
  for (const std::string& verb : {std::string("hold"), std::string("grasp-plan")}) {
    const std::string cmd = verb + " --robot robotiq_3f " + (verb == "hold" ? "--grasp power_sphere " : "--candidates 2 --validate 0 ");
    expect_refused(cmd + "--object " + object("nanmass.urdf", "nan", box),
                   {"nanmass.urdf:1: link 'a' <inertial> <mass value>: 'nan' is not finite"});
    expect_refused(cmd + "--object " + object("flatbox.urdf", "0.1", "<box size=\"0.05 0.05\"/>"),
                   {"flatbox.urdf:1: link 'a'", "<box size>: '0.05 0.05' has 2 values"});
    expect_refused(
        cmd + "--object " +
            object("dangling.urdf", "0.1", box, "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"z\"/></joint>"),
        {"dangling.urdf:1: joint 'j' <child link>: no link named 'z'"});
  }
}

TEST(BadInput, InfeasiblePlansAndTransitionsPrintNoLibraryLines) {
  for (const char* args : {"plan --robot robotiq_3f --from-actuators 200,200,200,250 --to basic",
                           "plan --robot robotiq_3f --from basic --to-actuators 255,255,255,255 --margin 0.1",
                           "transitions --robot robotiq_3f --margin 0.1"}) {
    const CliRun r = run_telegrasp(args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    EXPECT_TRUE(r.err.empty()) << args << "\n" << r.err;
  }
}

}  // namespace
}  // namespace telegrasp
