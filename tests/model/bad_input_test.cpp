// Issue 22, the hand-model loader's part: hostile URDFs, actuation files and meshes are refused with one
// message naming the file, the line and the field (exit 2 through the program), never a crash, never a
// hand with fewer collision shapes than its file describes. Mutated copies of the bundled hands are
// written to a temporary directory.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_run.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/model/human_hand_joints.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/model/third_party_log.hpp"
#include "telegrasp/operator/operator_csv.hpp"

namespace telegrasp {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// `text` with the first `from` replaced by `to` (which must be there).
std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "mutation anchor not found: " << from;
    return text;
  }
  return text.substr(0, at) + to + text.substr(at + from.size());
}

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

/// A copy of a bundled hand in a fresh directory: <dir>/<name>.urdf beside its actuation.yaml.
struct HandCopy {
  fs::path dir, urdf;
  std::string xml;
};
HandCopy copy_hand(const std::string& name, const std::string& tag) {
  HandCopy c;
  c.dir = test::temp_dir(tag);
  c.urdf = c.dir / (name + ".urdf");
  c.xml = slurp(test::robots_dir() / name / (name + ".urdf"));
  write(c.urdf, c.xml);
  fs::copy_file(test::robots_dir() / name / "actuation.yaml", c.dir / "actuation.yaml", fs::copy_options::overwrite_existing);
  return c;
}

/// load_robot's ModelError message, or "" when it loaded.
std::string load_error(const fs::path& robot) {
  try {
    load_robot(robot.string(), std::nullopt);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

void expect_mentions(const std::string& msg, std::initializer_list<const char*> needles, const std::string& label) {
  EXPECT_FALSE(msg.empty()) << label << ": loaded without error";
  for (const char* n : needles) EXPECT_NE(msg.find(n), std::string::npos) << label << ": '" << msg << "' lacks '" << n << "'";
}

/// The command refuses with exit 2 and exactly one line on stderr, `error: ` followed by the needles.
void expect_refused(const std::string& args, std::initializer_list<const char*> needles, const std::string& label) {
  const test::CliRun r = test::run_telegrasp(args);
  EXPECT_EQ(r.code, 2) << label << ": " << args << "\n" << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << label << ": stderr must be our one line:\n" << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << label << ": " << r.err;
  EXPECT_EQ(r.err.find("internal"), std::string::npos) << label << ": " << r.err;
  for (const char* n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << label << ": '" << r.err << "' lacks '" << n << "'";
}

// ------------------------------------------------------------------------------------------ cause 1

TEST(BadInput, UrdfWithACycleIsRefusedNamingItsJointsAndLinks) {
  HandCopy h = copy_hand("robotiq_3f", "cycle");
  // finger_1_link_0 gets a second parent below itself: link_0 → link_1 → link_2 → link_3 → link_0.
  write(h.urdf, replaced(h.xml, "</robot>",
                         "  <joint name=\"loop_back\" type=\"fixed\"><parent link=\"finger_1_link_3\"/>"
                         "<child link=\"finger_1_link_0\"/></joint>\n</robot>"));
  const std::string msg = load_error(h.urdf);
  expect_mentions(msg, {"robotiq_3f.urdf:", "cycle", "'loop_back'", "'finger_1_link_0'", "'finger_1_link_1'", "'finger_1_link_3'"},
                  "cycle");
  // Every command that loads a hand refuses it the same way (it crashed with SIGSEGV).
  for (const std::string& args : {"check --robot " + h.urdf.string(), "fk --robot " + h.urdf.string() + " --actuators 0,0,0,0"})
    expect_refused(args, {"robotiq_3f.urdf:", "cycle", "loop_back"}, args);
  // run --config: the service refuses it before starting, and writes no session log.
  write(h.dir / "config.yaml", "hand: " + h.urdf.string() + "\n");
  expect_refused("run --config " + (h.dir / "config.yaml").string() + " --duration 1 --session " + (h.dir / "s.log").string(),
                 {"robotiq_3f.urdf:", "cycle", "loop_back"}, "run --config");
  EXPECT_FALSE(fs::exists(h.dir / "s.log"));
  fs::remove_all(h.dir);
}

TEST(BadInput, UrdfWithTwoRootsAJointToAnUnknownLinkOrASelfParentIsRefusedBeforeAnyTreeWalk) {
  HandCopy h = copy_hand("robotiq_3f", "structure");
  struct Case {
    const char* label;
    std::string xml;
    std::initializer_list<const char*> needles;
  };
  const Case cases[] = {
      {"second parent without a cycle",
       replaced(h.xml, "</robot>",
                "<joint name=\"again\" type=\"fixed\"><parent link=\"tool0\"/><child link=\"finger_2_link_0\"/></joint></robot>"),
       {"'again'", "'finger_2_link_0'", "already has the parent joint", "one parent per link"}},
      {"two roots",
       replaced(h.xml, "</robot>", "<link name=\"stray\"/></robot>"),
       {"'stray'", "'palm'", "root links", "expected one root"}},
      {"unknown child link",
       replaced(h.xml, "</robot>",
                "<joint name=\"dangling\" type=\"fixed\"><parent link=\"palm\"/><child link=\"nowhere\"/></joint></robot>"),
       {"'dangling'", "<child link>", "no link named 'nowhere'"}},
      {"unknown parent link",
       replaced(h.xml, "</robot>",
                "<link name=\"x\"/><joint name=\"dangling\" type=\"fixed\"><parent link=\"nowhere\"/><child link=\"x\"/></joint></robot>"),
       {"'dangling'", "<parent link>", "no link named 'nowhere'"}},
      {"own parent",
       replaced(h.xml, "</robot>", "<joint name=\"selfie\" type=\"fixed\"><parent link=\"tool0\"/><child link=\"tool0\"/></joint></robot>"),
       {"'selfie'", "'tool0'", "its own parent"}},
      {"duplicate link",
       replaced(h.xml, "<link name=\"tool0\"/>", "<link name=\"tool0\"/><link name=\"tool0\"/>"),
       {"'tool0'", "duplicate link name", "first at line"}},
      {"duplicate joint",
       replaced(h.xml, "</robot>",
                "<link name=\"x\"/><joint name=\"palm_finger_1_joint\" type=\"fixed\"><parent link=\"palm\"/><child "
                "link=\"x\"/></joint></robot>"),
       {"'palm_finger_1_joint'", "duplicate joint name", "first at line"}},
  };
  for (const Case& c : cases) {
    write(h.urdf, c.xml);
    const std::string msg = load_error(h.urdf);
    EXPECT_NE(msg.find("robotiq_3f.urdf:"), std::string::npos) << c.label << ": no file:line in '" << msg << "'";
    expect_mentions(msg, c.needles, c.label);
  }
  fs::remove_all(h.dir);
}

TEST(BadInput, UrdfWithALongChainLoadsWithoutDeepRecursion) {
  const fs::path dir = test::temp_dir("chain");
  std::ostringstream x;
  constexpr int kLinks = 10000;  // the most a URDF may have
  x << "<robot name=\"chain\">\n<link name=\"l0\"/>\n";
  for (int i = 1; i < kLinks; ++i)
    x << "<link name=\"l" << i << "\"/><joint name=\"j" << i << "\" type=\"fixed\"><parent link=\"l" << i - 1 << "\"/><child link=\"l" << i
      << "\"/><origin xyz=\"0 0 0.001\"/></joint>\n";
  x << "</robot>\n";
  write(dir / "chain.urdf", x.str());
  write(dir / "chain.actuation.yaml",
        "format: telegrasp-actuation/1\nname: chain\nactuators: [{name: none, unit: '-', min: 0, max: 1, max_speed: 1}]\n");
  const HandModel m = load_robot((dir / "chain.urdf").string(), std::nullopt);
  EXPECT_EQ(m.links.size(), static_cast<size_t>(kLinks));
  EXPECT_EQ(m.links.back().name, "l" + std::to_string(kLinks - 1));
  // One more is refused by name, not taken on into quadratic work.
  write(dir / "chain.urdf", replaced(x.str(), "</robot>", "<link name=\"extra\"/></robot>"));
  expect_mentions(load_error(dir / "chain.urdf"), {"chain.urdf:", "link 'extra'", "more than 10000 links"}, "too many links");
  fs::remove_all(dir);
}

// ------------------------------------------------------------------------------------------ cause 2

int tested_pairs(const std::string& robot) {
  const test::CliRun r = test::run_telegrasp("check --robot " + robot + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  if (r.code != 0) return -1;
  return nlohmann::json::parse(r.out)["tested_pairs"].get<int>();
}

TEST(BadInput, MalformedCollisionVisualOrInertialIsRefusedNotDroppedFromTheCheck) {
  HandCopy h = copy_hand("robotiq_3f", "geometry");
  // The unmutated copy checks the same pairs as the bundled hand, so a dropped shape would show.
  const int bundled_pairs = tested_pairs("robotiq_3f");
  ASSERT_GT(bundled_pairs, 0);
  EXPECT_EQ(tested_pairs(h.urdf.string()), bundled_pairs);

  const std::string palm_box = "<box size=\"0.13364 0.10518 0.13057\"/>";
  const std::string palm_origin = "<origin xyz=\"-0.00378 -0.00159 0.00000\" rpy=\"0.00000 -0.00000 0.00000\"/>";
  struct Case {
    const char* label;
    std::string from, to;
    std::initializer_list<const char*> needles;
  };
  const Case cases[] = {
      {"NaN box size", palm_box, "<box size=\"nan 0.10518 0.13057\"/>", {"<box size>", "'nan 0.10518 0.13057'", "not finite"}},
      {"2-value box size", palm_box, "<box size=\"0.13364 0.10518\"/>", {"<box size>", "has 2 values", "three positive lengths"}},
      {"negative box size", palm_box, "<box size=\"0.13364 -0.1 0.13057\"/>", {"<box size>", "not positive"}},
      {"box size text", palm_box, "<box size=\"wide tall deep\"/>", {"<box size>", "not a number"}},
      {"box size missing", palm_box, "<box/>", {"<box size>", "missing"}},
      {"cylinder without length", palm_box, "<cylinder radius=\"0.05\"/>", {"<cylinder length>", "missing"}},
      {"zero cylinder radius", palm_box, "<cylinder radius=\"0\" length=\"0.1\"/>", {"<cylinder radius>", "not positive"}},
      {"empty geometry", "<geometry>" + palm_box + "</geometry>", "<geometry></geometry>", {"<geometry>", "empty"}},
      {"two shapes", palm_box, palm_box + "<sphere radius=\"0.1\"/>", {"second shape"}},
      {"unknown shape", palm_box, "<capsule radius=\"0.01\" length=\"0.1\"/>", {"unknown shape 'capsule'"}},
      {"mesh without filename", palm_box, "<mesh/>", {"<mesh filename>", "missing"}},
      {"NaN mesh scale", palm_box, "<mesh filename=\"palm.stl\" scale=\"nan 1 1\"/>", {"<mesh scale>", "not finite"}},
      {"NaN sphere radius", palm_box, "<sphere radius=\"nan\"/>", {"<sphere radius>", "not finite"}},
      {"huge sphere radius", palm_box, "<sphere radius=\"1e999\"/>", {"<sphere radius>", "range of a double"}},
      {"NaN origin", palm_origin, "<origin xyz=\"-0.00378 nan 0.00000\" rpy=\"0 0 0\"/>", {"<origin xyz>", "not finite"}},
      {"2-value rpy", palm_origin, "<origin xyz=\"0 0 0\" rpy=\"0 0\"/>", {"<origin rpy>", "has 2 values"}},
      {"second origin", palm_origin, palm_origin + palm_origin, {"a second <origin>"}},
      {"NaN mass", "<mass value=\"1.3\"/>", "<mass value=\"nan\"/>", {"<inertial>", "<mass value>", "not finite"}},
      {"negative mass", "<mass value=\"1.3\"/>", "<mass value=\"-1\"/>", {"<inertial>", "<mass value>", "non-negative"}},
      {"no mass", "<mass value=\"1.3\"/>", "", {"<inertial>", "missing <mass>"}},
      {"NaN inertia", "ixx=\"0.006012\"", "ixx=\"nan\"", {"<inertia ixx>", "not finite"}},
      {"bad visual",
       "<collision name=\"box\">",
       "<visual><geometry><box size=\"1 1\"/></geometry></visual><collision name=\"box\">",
       {"<visual>", "<box size>", "has 2 values"}},
      {"visual with undefined material",
       "<collision name=\"box\">",
       "<visual><geometry><box size=\"1 1 1\"/></geometry><material name=\"chrome\"/></visual><collision name=\"box\">",
       {"<visual>", "no material named 'chrome'"}},
  };
  for (const Case& c : cases) {
    write(h.urdf, replaced(h.xml, c.from, c.to));
    // The palm is the URDF's first link: every case names it, the file and a line.
    const std::string msg = load_error(h.urdf);
    expect_mentions(msg, {"robotiq_3f.urdf:", "link 'palm'"}, c.label);
    expect_mentions(msg, c.needles, c.label);
    expect_refused("check --robot " + h.urdf.string(), {"robotiq_3f.urdf:", "link 'palm'"}, c.label);
  }
  fs::remove_all(h.dir);
}

TEST(BadInput, MalformedJointAxisLimitOrMimicIsRefusedNamingTheJoint) {
  HandCopy h = copy_hand("schunk_svh", "joints");
  const std::string xml = h.xml;
  const auto axis_at = xml.find("<axis xyz=\"");
  ASSERT_NE(axis_at, std::string::npos);
  const std::string axis = xml.substr(axis_at, xml.find("/>", axis_at) + 2 - axis_at);
  const auto limit_at = xml.find("<limit ");
  const std::string limit = xml.substr(limit_at, xml.find("/>", limit_at) + 2 - limit_at);
  struct Case {
    const char* label;
    std::string from, to;
    std::initializer_list<const char*> needles;
  };
  const Case cases[] = {
      {"NaN axis", axis, "<axis xyz=\"nan 0 1\"/>", {"<axis xyz>", "not finite"}},
      {"zero axis", axis, "<axis xyz=\"0 0 0\"/>", {"<axis xyz>", "zero vector"}},
      {"2-value axis", axis, "<axis xyz=\"0 1\"/>", {"<axis xyz>", "has 2 values"}},
      {"NaN limit", limit, "<limit lower=\"nan\" upper=\"1\" effort=\"1\" velocity=\"1\"/>", {"<limit lower>", "not finite"}},
      {"limit without effort", limit, "<limit lower=\"0\" upper=\"1\" velocity=\"1\"/>", {"<limit effort>", "missing"}},
      {"inverted limit", limit, "<limit lower=\"1\" upper=\"0\" effort=\"1\" velocity=\"1\"/>", {"<limit>", "expected lower <= upper"}},
      {"missing limit", limit, "", {"missing <limit>"}},
      {"unknown type", "type=\"revolute\"", "type=\"hinge\"", {"<joint type>", "unknown type 'hinge'"}},
      {"empty dynamics", limit, limit + "<dynamics/>", {"<dynamics>", "neither damping nor friction"}},
      {"NaN damping", limit, limit + "<dynamics damping=\"nan\"/>", {"<dynamics damping>", "not finite"}},
      {"safety controller without k_velocity",
       limit,
       limit + "<safety_controller k_position=\"1\"/>",
       {"<safety_controller k_velocity>", "missing"}},
      {"mimic of an unknown joint",
       limit,
       limit + "<mimic joint=\"ghost\" multiplier=\"1\"/>",
       {"<mimic joint>", "no joint named 'ghost'"}},
      {"NaN mimic multiplier",
       limit,
       limit + "<mimic joint=\"right_hand_Pinky\" multiplier=\"nan\"/>",
       {"<mimic multiplier>", "not finite"}},
  };
  for (const Case& c : cases) {
    write(h.urdf, replaced(xml, c.from, c.to));
    const std::string msg = load_error(h.urdf);
    expect_mentions(msg, {"schunk_svh.urdf:", "joint '"}, c.label);
    expect_mentions(msg, c.needles, c.label);
  }
  write(h.urdf, replaced(xml, limit, "<limit lower=\"nan\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"));
  expect_refused("fk --robot " + h.urdf.string() + " --actuators 0,0,0,0,0,0,0,0,0", {"schunk_svh.urdf:", "<limit lower>"}, "fk");
  fs::remove_all(h.dir);
}

TEST(BadInput, NeutralUrdfMutationsGiveTheSameHand) {
  HandCopy h = copy_hand("robotiq_3f", "neutral");
  const HandModel ref = load_robot(h.urdf.string(), std::nullopt);
  std::string crlf;
  for (char c : h.xml) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::string tabs = h.xml;
  for (size_t at = 0; (at = tabs.find("xyz=\"", at)) != std::string::npos; at += 5) {
    const size_t sp = tabs.find(' ', at);
    if (sp != std::string::npos && sp < tabs.find('"', at + 5)) tabs[sp] = '\t';
  }
  const std::pair<const char*, std::string> variants[] = {{"CRLF", crlf}, {"BOM", "\xEF\xBB\xBF" + h.xml}, {"tabs in number lists", tabs}};
  for (const auto& [label, text] : variants) {
    write(h.urdf, text);
    const HandModel m = load_robot(h.urdf.string(), std::nullopt);
    ASSERT_EQ(m.links.size(), ref.links.size()) << label;
    ASSERT_EQ(m.collision.size(), ref.collision.size()) << label;
    for (size_t i = 0; i < m.links.size(); ++i) EXPECT_EQ(m.links[i].name, ref.links[i].name) << label;
    for (size_t i = 0; i < m.joints.size(); ++i) EXPECT_TRUE(m.joints[i].X_PJ.p.isApprox(ref.joints[i].X_PJ.p)) << label;
    for (size_t i = 0; i < m.collision.size(); ++i) EXPECT_TRUE(m.collision[i].box_size.isApprox(ref.collision[i].box_size)) << label;
  }
  // Subnormal and signed numbers are numbers (urdfdom's stream reads them too).
  write(h.urdf, replaced(h.xml, "<origin xyz=\"-0.00378 -0.00159 0.00000\"", "<origin xyz=\"-0.00378 -0.00159 1e-310\""));
  EXPECT_EQ(load_error(h.urdf), "");
  write(h.urdf, replaced(h.xml, "<box size=\"0.13364 0.10518 0.13057\"/>", "<box size=\"+0.13364 0.10518 0.13057\"/>"));
  EXPECT_EQ(load_error(h.urdf), "");
  fs::remove_all(h.dir);
}

// One underflow rule for every number the program reads (README, "Numbers"): a value below the smallest
// subnormal rounds to 0 (as the CLI, the service config and yaml-cpp read it), then the field's own range
// decides; only a magnitude above the largest double is outside the range. The URDF check refused 1e-400
// as "outside the range of a double".
TEST(BadInput, UrdfNumberBelowTheSmallestSubnormalRoundsToZeroThenTheFieldsRangeDecides) {
  HandCopy h = copy_hand("robotiq_3f", "underflow");
  const HandModel ref = load_robot(h.urdf.string(), std::nullopt);
  const std::string palm_origin = "<origin xyz=\"-0.00378 -0.00159 0.00000\"";
  const std::string palm_box = "<box size=\"0.13364 0.10518 0.13057\"/>";
  // Where 0 is in range the value is 0: the same hand as with "0.00000".
  for (const char* tiny : {"1e-400", "-1e-400", "+1e-400", "2.4703282292062e-324"}) {
    SCOPED_TRACE(tiny);
    write(h.urdf, replaced(h.xml, palm_origin, "<origin xyz=\"-0.00378 -0.00159 " + std::string(tiny) + "\""));
    ASSERT_EQ(load_error(h.urdf), "");
    const HandModel m = load_robot(h.urdf.string(), std::nullopt);
    ASSERT_EQ(m.collision.size(), ref.collision.size());
    for (size_t i = 0; i < m.collision.size(); ++i) EXPECT_TRUE(m.collision[i].X_LS.p.isApprox(ref.collision[i].X_LS.p));
  }
  write(h.urdf, replaced(h.xml, "<mass value=\"1.3\"/>", "<mass value=\"1e-400\"/>"));
  EXPECT_EQ(load_error(h.urdf), "") << "a mass >= 0 may be 0";
  // Where 0 is not in range the field's own check refuses it, naming the field (not "outside the range").
  write(h.urdf, replaced(h.xml, palm_box, "<box size=\"0.13364 1e-400 0.13057\"/>"));
  std::string msg = load_error(h.urdf);
  expect_mentions(msg, {"robotiq_3f.urdf:", "link 'palm'", "<box size>", "'0.13364 1e-400 0.13057' is not positive"}, "box 1e-400");
  EXPECT_EQ(msg.find("range of a double"), std::string::npos) << msg;
  write(h.urdf, replaced(h.xml, palm_box, "<sphere radius=\"1e-400\"/>"));
  expect_mentions(load_error(h.urdf), {"<sphere radius>", "'1e-400' is not positive"}, "sphere 1e-400");
  // Above the largest double is still outside the range.
  write(h.urdf, replaced(h.xml, palm_origin, "<origin xyz=\"-0.00378 -0.00159 -1e400\""));
  expect_mentions(load_error(h.urdf), {"<origin xyz>", "outside the range of a double"}, "origin -1e400");
  fs::remove_all(h.dir);
}

TEST(BadInput, UrdfdomLogLinesAreCapturedIntoTheMessageNotPrinted) {
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  urdf::ModelInterfaceSharedPtr m;
  const std::string logged =
      run_capturing_console_bridge([&] { m = urdf::parseURDF("<robot name='x'><link name='a'/><link name='a'/></robot>"); });
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(m);
  EXPECT_NE(logged.find("not unique"), std::string::npos) << logged;
  EXPECT_EQ(err, "");
  EXPECT_EQ(out, "");
}

// ------------------------------------------------------------------------------------------ cause 3

TEST(BadInput, UrdfPathThatIsADirectoryOrMissingOrNotARegularFileSaysSo) {
  const fs::path dir = test::temp_dir("urdf_path");
  fs::create_directories(dir / "hand.urdf");
  fs::copy_file(test::robots_dir() / "robotiq_3f" / "actuation.yaml", dir / "actuation.yaml");
  std::string msg = load_error(dir / "hand.urdf");
  expect_mentions(msg, {"hand.urdf", "is a directory", "expected a regular file"}, "directory");
  EXPECT_EQ(msg.find("malformed XML"), std::string::npos) << msg;
  expect_refused("check --robot " + (dir / "hand.urdf").string(), {"hand.urdf", "is a directory"}, "directory via check");

  msg = load_error(dir / "gone.urdf");
  expect_mentions(msg, {"gone.urdf", "no such file"}, "missing");

  ASSERT_EQ(mkfifo((dir / "pipe.urdf").c_str(), 0600), 0);
  msg = load_error(dir / "pipe.urdf");  // would block on open
  expect_mentions(msg, {"pipe.urdf", "not a regular file"}, "fifo");

  // The actuation file's urdf: field names the field and its line.
  fs::create_directories(dir / "sub" / "robotiq_3f.urdf");
  fs::copy_file(test::robots_dir() / "robotiq_3f" / "actuation.yaml", dir / "sub" / "actuation.yaml");
  msg = load_error(dir / "sub" / "actuation.yaml");
  expect_mentions(msg, {"actuation.yaml:", ": urdf: URDF", "robotiq_3f.urdf", "is a directory"}, "urdf field");

  // A directory given as the actuation file.
  fs::create_directories(dir / "act.yaml");
  msg = load_error(dir / "act.yaml");
  expect_mentions(msg, {"act.yaml", "is a directory"}, "actuation directory");
  fs::remove_all(dir);
}

TEST(BadInput, LongOrBinaryPathsAreQuotedShortAndPrintable) {
  for (const std::string& robot :
       {std::string(100000, 'a') + ".urdf", std::string("bad\nname\x01.urdf"), std::string(5000, 'b') + ".yaml", std::string(3000, 'c')}) {
    const std::string msg = load_error(robot);
    EXPECT_FALSE(msg.empty());
    EXPECT_LT(msg.size(), 400u) << msg.substr(0, 400);
    for (char ch : msg) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << "unprintable byte in '" << msg << "'";
  }
  // A mesh filename the file system refuses (too long) is "not found", not a filesystem exception.
  const fs::path dir = test::temp_dir("long_mesh");
  write(dir / "actuation.yaml",
        "format: telegrasp-actuation/1\nname: m\nactuators: [{name: none, unit: '-', min: 0, max: 1, max_speed: 1}]\n");
  for (const std::string& mesh : {std::string(5000, 'm') + ".stl", "package://" + std::string(5000, 'p') + "/x.stl"}) {
    write(dir / "hand.urdf", "<robot name=\"m\"><link name=\"mesh_link\"><collision><geometry><mesh filename=\"" + mesh +
                                 "\"/></geometry></collision></link></robot>");
    const std::string msg = load_error(dir / "hand.urdf");
    expect_mentions(msg, {"hand.urdf:1", "link 'mesh_link'", "not found"}, "long mesh name");
    EXPECT_LT(msg.size(), 600u) << msg.substr(0, 600);
  }
  fs::remove_all(dir);
}

// ------------------------------------------------------------------------------------------ cause 4

const char* kUrdf = R"(<robot name="t">
  <link name="base"/><link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
const char* kActuation = R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators:
  - {name: m, unit: rad, min: -1, max: 1, max_speed: 1}
couplings:
  - {joint: j1, actuator: m, multiplier: 1}
fingertips:
  - {name: tip, link: l1, position: [0.1, 0, 0]}
modes:
  - {name: basic, ready: {m: 0}, closing: {m: 1}}
joint_mapping:
  - {actuator: m, from: {index_mcp: 0.5}}
grasp_poses:
  - {grasp: medium_wrap, mode: basic, open: {}, closed: {m: 0.8}}
)";

std::string actuation_error(const std::string& yaml) {
  const fs::path dir = test::temp_dir("actuation");
  write(dir / "hand.urdf", kUrdf);
  write(dir / "actuation.yaml", yaml);
  std::string msg;
  try {
    load_hand(dir / "actuation.yaml");
  } catch (const ModelError& e) {
    msg = e.what();
  }
  fs::remove_all(dir);
  return msg;
}

TEST(BadInput, ActuationUnknownGloveJointOrGraspIsRefusedAtLoadWithFileLineAndField) {
  ASSERT_EQ(actuation_error(kActuation), "");
  expect_mentions(actuation_error(replaced(kActuation, "index_mcp", "index_knuckle")),
                  {"actuation.yaml:13", "joint_mapping[0].from", "unknown glove joint 'index_knuckle'", "human_hand joint"}, "glove joint");
  expect_mentions(actuation_error(replaced(kActuation, "medium_wrap", "bear_hug")),
                  {"actuation.yaml:15", "grasp_poses[0].grasp", "unknown grasp 'bear_hug'", "medium_wrap"}, "grasp");
  expect_mentions(actuation_error(std::string(kActuation) + "  - {grasp: medium_wrap, closed: {m: 0.5}}\n"),
                  {"actuation.yaml:16", "grasp_poses[1].grasp", "already given"}, "duplicate grasp");
  expect_mentions(actuation_error(replaced(kActuation, "  - {actuator: m, from: {index_mcp: 0.5}}",
                                           "  - {actuator: m, from: {index_mcp: 0.5}}\n  - {actuator: m, from: {index_pip: 0.5}}")),
                  {"actuation.yaml:14", "joint_mapping[1].actuator", "already has a joint_mapping entry"}, "duplicate joint_mapping");
}

TEST(BadInput, ActuationDuplicateOrNonScalarKeysWrongTypesAndHugeNumbersAreRefusedNamingTheField) {
  struct Case {
    const char* label;
    std::string from, to;
    std::initializer_list<const char*> needles;
  };
  const Case cases[] = {
      {"duplicate key",
       "max_speed: 1}",
       "max_speed: 1, min: -2}",
       {"actuation.yaml:5: actuators[0].min: given twice (first at line 5); expected each key once"}},
      {"duplicate top-level key",
       "name: t\n",
       "name: t\nname: u\n",
       {"actuation.yaml:3: name: given twice (first at line 2); expected each key once"}},
      {"non-scalar key",
       "ready: {m: 0}",
       "ready: {[m]: 0}",
       {"actuation.yaml:11: modes[0].ready: a key that is a list; expected a plain name"}},
      {"mapping for a number", "min: -1", "min: {low: -1}", {"actuation.yaml:5", "actuators[0].min", "expected a number, got a mapping"}},
      {"list for a string",
       "name: tip",
       "name: [tip]",
       {"actuation.yaml:9", "fingertips[0].name", "expected a non-empty string, got a list"}},
      {"scalar for a mapping entry",
       "  - {name: basic, ready: {m: 0}, closing: {m: 1}}",
       "  - basic",
       {"actuation.yaml:11", "modes[0]", "expected a mapping, got a scalar"}},
      {"list for a mapping entry",
       "  - {name: basic, ready: {m: 0}, closing: {m: 1}}",
       "  - [basic]",
       {"actuation.yaml:11", "modes[0]", "expected a mapping, got a list"}},
      {"huge number",
       "max_speed: 1}",
       "max_speed: 1e300}",
       {"actuation.yaml:5", "actuators[0].max_speed", "magnitude at most 1e9", "'1e300'"}},
      {"overflowing number", "max_speed: 1}", "max_speed: 1e999}", {"actuation.yaml:5", "actuators[0].max_speed", "expected a number"}},
      {"infinite number", "position: [0.1, 0, 0]", "position: [.inf, 0, 0]", {"actuation.yaml:9", "fingertips[0].position[0]", "finite"}},
      {"negative max_speed", "max_speed: 1}", "max_speed: -1}", {"actuation.yaml:5", "actuators[0].max_speed", "expected > 0"}},
      {"missing field", "unit: rad, ", "", {"actuation.yaml:5", "actuators[0].unit", "missing"}},
      {"unknown key",
       "position: [0.1, 0, 0]}",
       "position: [0.1, 0, 0], colour: red}",
       {"actuation.yaml:9: fingertips[0]: unknown key 'colour'; expected one of: name, link, position"}},
      {"offset with knots",
       "multiplier: 1}",
       "knots: [[-1, -1], [1, 1]], offset: 0.1}",
       {"actuation.yaml:7", "couplings[0].offset", "no offset with knots"}},
      {"long non-ASCII value",
       "link: l1",
       "link: " + std::string(3000, 'x') + "\xC3\xA9",
       {"actuation.yaml:9", "fingertips[0].link", "no link 'xxx"}},
  };
  for (const Case& c : cases) {
    const std::string msg = actuation_error(replaced(kActuation, c.from, c.to));
    expect_mentions(msg, c.needles, c.label);
    EXPECT_LT(msg.size(), 400u) << c.label << ": the message quotes too much: " << msg.size() << " characters";
    for (char ch : msg) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << c.label << ": unprintable byte in '" << msg << "'";
  }
}

TEST(BadInput, ActuationSubnormalNumbersAreValidNumbers) {
  EXPECT_EQ(actuation_error(replaced(kActuation, "position: [0.1, 0, 0]", "position: [0.1, 1e-310, 0]")), "");
}

TEST(BadInput, ActuationCrlfBomAndReorderedKeysGiveTheSameHand) {
  const fs::path dir = test::temp_dir("actuation_neutral");
  fs::copy_file(test::robots_dir() / "robotiq_3f" / "robotiq_3f.urdf", dir / "robotiq_3f.urdf");
  const std::string yaml = slurp(test::robots_dir() / "robotiq_3f" / "actuation.yaml");
  write(dir / "actuation.yaml", yaml);
  const HandModel ref = load_hand(dir / "actuation.yaml");
  std::string crlf;
  for (char c : yaml) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  // The top-level sections in reverse order (each starts at a line that begins with a letter).
  std::vector<std::string> sections{""};
  std::istringstream in(yaml);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && std::isalpha(static_cast<unsigned char>(line[0])) && !sections.back().empty()) sections.emplace_back();
    sections.back() += line + "\n";
  }
  ASSERT_GT(sections.size(), 5u);
  std::string reordered;
  for (auto it = sections.rbegin(); it != sections.rend(); ++it) reordered += *it;
  const std::pair<const char*, std::string> variants[] = {{"CRLF", crlf}, {"BOM", "\xEF\xBB\xBF" + yaml}, {"reordered", reordered}};
  for (const auto& [label, text] : variants) {
    write(dir / "actuation.yaml", text);
    const HandModel m = load_hand(dir / "actuation.yaml");
    ASSERT_EQ(m.num_actuators(), ref.num_actuators()) << label;
    for (int i = 0; i < m.num_actuators(); ++i) EXPECT_EQ(m.actuators[i].name, ref.actuators[i].name) << label;
    ASSERT_EQ(m.modes.size(), ref.modes.size()) << label;
    for (size_t i = 0; i < m.modes.size(); ++i) EXPECT_TRUE(m.modes[i].ready.isApprox(ref.modes[i].ready)) << label;
    EXPECT_EQ(m.fingertips.size(), ref.fingertips.size()) << label;
  }
  fs::remove_all(dir);
}

TEST(BadInput, GloveJointNamesAreTheHumanHandsAndTheOperatorCsvs) {
  const HandModel human = test::bundled("human_hand");
  const auto csv = glove_joint_names();
  ASSERT_EQ(csv.size(), kHumanHandJointNames.size());
  ASSERT_EQ(static_cast<size_t>(human.num_q()), kHumanHandJointNames.size());
  for (size_t i = 0; i < kHumanHandJointNames.size(); ++i) {
    EXPECT_EQ(kHumanHandJointNames[i], csv[i]);
    const int j = human.find_joint(std::string(kHumanHandJointNames[i]));
    EXPECT_TRUE(j >= 0 && human.joints[static_cast<size_t>(j)].movable()) << kHumanHandJointNames[i];
  }
}

// ------------------------------------------------------------------------------------------ meshes

TEST(BadInput, MeshFileTruncatedEmptyGarbageOrNonFiniteIsRefusedNamingTheMeshAndTheLink) {
  const fs::path dir = test::temp_dir("meshes");
  write(dir / "actuation.yaml",
        "format: telegrasp-actuation/1\nname: m\nactuators: [{name: none, unit: '-', min: 0, max: 1, max_speed: 1}]\n");
  const std::string ascii_stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
  std::string binary_stl(80, ' ');
  const uint32_t n = 100;  // claims 100 triangles, holds one
  binary_stl.append(reinterpret_cast<const char*>(&n), 4);
  binary_stl.append(50, '\0');
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 7919 + 13) & 0xff);
  const std::pair<const char*, std::string> meshes[] = {
      {"empty.stl", ""},
      {"garbage.stl", garbage},
      {"truncated.stl", binary_stl},
      {"nan.stl", replaced(ascii_stl, "vertex 1 0 0", "vertex nan 0 0")},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"},
      {"empty.obj", "# nothing\n"},
      {"truncated.dae",
       "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\"><library_geometries>"},
      {"garbage.dae", garbage},
  };
  for (const auto& [name, content] : meshes) {
    write(dir / name, content);
    write(dir / "hand.urdf", std::string("<robot name=\"m\"><link name=\"mesh_link\"><collision><geometry><mesh filename=\"") + name +
                                 "\"/></geometry></collision></link></robot>");
    const std::string msg = load_error(dir / "hand.urdf");
    expect_mentions(msg, {"hand.urdf:1", "link 'mesh_link'", name}, name);
    expect_refused("check --robot " + (dir / "hand.urdf").string(), {"link 'mesh_link'", name}, name);
  }
  // A directory named like a mesh.
  fs::create_directories(dir / "dir.stl");
  write(
      dir / "hand.urdf",
      "<robot name=\"m\"><link name=\"mesh_link\"><collision><geometry><mesh filename=\"dir.stl\"/></geometry></collision></link></robot>");
  expect_mentions(load_error(dir / "hand.urdf"), {"link 'mesh_link'", "dir.stl", "not a regular file"}, "directory mesh");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace telegrasp
