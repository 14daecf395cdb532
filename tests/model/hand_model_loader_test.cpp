// Loading the bundled hands, users' own hands (with STL meshes), and every kind of bad file.
#include <gtest/gtest.h>

#include <fstream>

#include "support/test_paths.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp {
namespace {
namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

TEST(HandModelLoader, BundledHandsHaveTheUpstreamNamesAndTheirParts) {
  const HandModel r = test::bundled("robotiq_3f");
  EXPECT_EQ(r.base_link(), "palm");
  for (const char* l : {"palm", "tool0", "finger_1_link_0", "finger_2_link_3", "finger_middle_link_3"}) EXPECT_GE(r.find_link(l), 0) << l;
  for (const char* j : {"palm_finger_1_joint", "palm_finger_2_joint", "finger_1_joint_1", "finger_middle_joint_3"})
    EXPECT_GE(r.find_q(j), 0) << j;
  EXPECT_EQ(r.num_q(), 11);
  ASSERT_EQ(r.num_actuators(), 4);
  EXPECT_EQ(r.actuators[0].name, "finger_a");
  EXPECT_EQ(r.actuators[3].name, "scissor");
  // Physical finger A is finger_middle, B is finger_2, C is finger_1.
  EXPECT_EQ(r.links[r.fingertips[r.find_fingertip("finger_a")].link].name, "finger_middle_link_3");
  EXPECT_EQ(r.links[r.fingertips[r.find_fingertip("finger_b")].link].name, "finger_2_link_3");
  EXPECT_EQ(r.links[r.fingertips[r.find_fingertip("finger_c")].link].name, "finger_1_link_3");
  for (const char* mode : {"basic", "pinch", "wide", "scissor", "ring"}) EXPECT_GE(r.find_mode(mode), 0) << mode;

  const HandModel s = test::bundled("schunk_svh");
  const std::vector<std::string> channels{"Thumb_Flexion",        "Thumb_Opposition",       "Index_Finger_Distal", "Index_Finger_Proximal",
                                          "Middle_Finger_Distal", "Middle_Finger_Proximal", "Ring_Finger",         "Pinky",
                                          "Finger_Spread"};
  ASSERT_EQ(s.num_actuators(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(s.actuators[i].name, channels[i]);
    EXPECT_GE(s.find_q("right_hand_" + channels[i]), 0);
  }
  EXPECT_EQ(s.num_fingertips(), 5);
  for (const char* mode : {"basic", "pinch", "scissor", "ring"}) EXPECT_GE(s.find_mode(mode), 0) << mode;

  for (const char* name : {"robotiq_3f", "schunk_svh", "human_hand", "haptic_3f"}) {
    const HandModel m = test::bundled(name);
    EXPECT_FALSE(m.collision.empty()) << name;
    EXPECT_FALSE(m.modes.empty()) << name;
    for (const Mode& md : m.modes) EXPECT_NEAR(md.closing.norm(), 1.0, 1e-12);
  }
}

// A user's own hand: a URDF with STL meshes and a sibling actuation file, loaded through load_robot.
TEST(HandModelLoader, LoadsAUsersUrdfWithStlMeshes) {
  const fs::path dir = test::temp_dir("user_hand");
  fs::create_directories(dir / "my_hand_description/meshes");
  // A 1 cm cube as an ASCII STL, 12 triangles.
  std::ofstream stl(dir / "my_hand_description/meshes/cube.stl");
  stl << "solid cube\n";
  const double v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  for (const auto& t : f) {
    stl << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) stl << "vertex " << v[t[k]][0] << " " << v[t[k]][1] << " " << v[t[k]][2] << "\n";
    stl << "endloop\nendfacet\n";
  }
  stl << "endsolid cube\n";
  stl.close();
  write(dir / "my_hand_description/hand.urdf", R"(<robot name="gripper">
  <link name="base"><collision><geometry><mesh filename="package://my_hand_description/meshes/cube.stl" scale="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="finger"><collision><geometry><mesh filename="meshes/cube.stl" scale="0.02 0.01 0.01"/></geometry></collision></link>
  <joint name="j" type="prismatic"><parent link="base"/><child link="finger"/><axis xyz="1 0 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/></joint>
</robot>)");
  write(dir / "my_hand_description/actuation.yaml", R"(format: telegrasp-actuation/1
name: gripper
actuators: [{name: slide, unit: mm, min: 0, max: 50, max_speed: 100}]
couplings: [{joint: j, actuator: slide, knots: [[0, 0], [50, 0.05]]}]
fingertips: [{name: tip, link: finger, position: [0.02, 0.005, 0.005]}]
)");
  const HandModel m = load_robot((dir / "my_hand_description/hand.urdf").string(), std::nullopt);
  ASSERT_EQ(m.collision.size(), 2u);
  EXPECT_EQ(m.collision[0].kind, CollisionShape::Kind::kMesh);
  EXPECT_EQ(m.collision[0].triangles.size(), 12u);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1);
  for (const auto& p : m.collision[1].vertices_S) hi = hi.cwiseMax(p);
  EXPECT_NEAR(hi.x(), 0.02, 1e-9);  // scale applied
  EXPECT_NEAR(hi.y(), 0.01, 1e-9);
  fs::remove_all(dir);
}

TEST(HandModelLoader, LoadsTheUpstreamRobotiqMeshesThroughPackageUris) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const fs::path dir = test::temp_dir("upstream_mesh");
  write(dir / "palm_only.urdf", R"(<robot name="r">
  <link name="palm"><collision><geometry><mesh filename="package://robotiq_3f_gripper_visualization/meshes/robotiq-3f-gripper_articulated/collision/palm.STL"/></geometry></collision></link>
</robot>)");
  write(dir / "palm_only.actuation.yaml",
        "format: telegrasp-actuation/1\nname: r\nactuators: [{name: none, unit: '-', min: 0, max: 1, max_speed: 1}]\n");
  LoadOptions opt;
  opt.package_paths.push_back(shared / "reference/robots/ros-industrial_robotiq");
  const HandModel m = load_robot((dir / "palm_only.urdf").string(), std::nullopt, opt);
  ASSERT_EQ(m.collision.size(), 1u);
  EXPECT_GT(m.collision[0].triangles.size(), 1000u);
  fs::remove_all(dir);
}

// Every bad file names the file, the element or field, and what was expected.
struct BadCase {
  const char* label;
  const char* urdf;
  const char* actuation;
  std::vector<const char*> must_mention;
};

const char* kGoodUrdf = R"(<robot name="t">
  <link name="base"/><link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
const char* kGoodActuation = R"(format: telegrasp-actuation/1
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
)";

class HandModelLoaderBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(HandModelLoaderBadInput, NamesFileElementAndExpectation) {
  const BadCase& c = GetParam();
  const fs::path dir = test::temp_dir("bad");
  write(dir / "hand.urdf", c.urdf ? c.urdf : kGoodUrdf);
  write(dir / "actuation.yaml", c.actuation ? c.actuation : kGoodActuation);
  try {
    load_hand(dir / "actuation.yaml");
    ADD_FAILURE() << c.label << ": loaded without error";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    for (const char* needle : c.must_mention)
      EXPECT_NE(msg.find(needle), std::string::npos) << c.label << ": '" << msg << "' lacks '" << needle << "'";
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, HandModelLoaderBadInput,
    ::testing::Values(
        BadCase{"malformed xml", "<robot name='t'><link name='base'>", nullptr, {"hand.urdf", "malformed XML"}},
        BadCase{"not a robot", "<hand/>", nullptr, {"hand.urdf", "expected <robot>"}},
        BadCase{"nan limit",
                R"(<robot name="t"><link name="base"/><link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="nan" upper="1" effort="1" velocity="1"/></joint></robot>)",
                nullptr,
                {"hand.urdf", "j1", "lower", "finite"}},
        BadCase{"missing parent link",
                R"(<robot name="t"><link name="base"/>
  <joint name="j1" type="fixed"><parent link="nowhere"/><child link="base"/></joint></robot>)",
                nullptr,
                {"hand.urdf:2", "j1", "<parent link>", "no link named 'nowhere'"}},
        BadCase{"floating joint",
                R"(<robot name="t"><link name="base"/><link name="l1"/>
  <joint name="j1" type="floating"><parent link="base"/><child link="l1"/></joint></robot>)",
                nullptr,
                {"hand.urdf", "j1", "floating", "expected revolute"}},
        BadCase{"inverted limits",
                R"(<robot name="t"><link name="base"/><link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>)",
                nullptr,
                {"hand.urdf", "j1", "lower <= upper"}},
        BadCase{
            "missing mesh",
            R"(<robot name="t"><link name="base"><collision><geometry><mesh filename="nope.stl"/></geometry></collision></link><link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)",
            nullptr,
            {"hand.urdf", "base", "nope.stl", "not found"}},
        BadCase{"malformed yaml", nullptr, "format: [unclosed\n", {"actuation.yaml", "malformed YAML"}},
        BadCase{"underactuated not a boolean",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators:
  - {name: m, unit: rad, min: -1, max: 1, max_speed: 1, underactuated: maybe}
couplings:
  - {joint: j1, actuator: m, multiplier: 1}
modes:
  - {name: basic, ready: {m: 0}, closing: {m: 1}}
)",
                {"actuation.yaml", "actuators[0].underactuated", "true or false"}},
        BadCase{"wrong format", nullptr, "format: other/2\nname: t\n", {"actuation.yaml", "format", "telegrasp-actuation/1"}},
        BadCase{"unknown joint",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: -1, max: 1, max_speed: 1}]
couplings: [{joint: j9, actuator: m, multiplier: 1}]
)",
                {"actuation.yaml:5", "couplings[0].joint", "j9"}},
        BadCase{"unknown actuator",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: -1, max: 1, max_speed: 1}]
couplings: [{joint: j1, actuator: motor, multiplier: 1}]
)",
                {"couplings[0].actuator", "motor"}},
        BadCase{"uncoupled joint",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: -1, max: 1, max_speed: 1}]
)",
                {"actuation.yaml", "j1", "neither coupled", "held"}},
        BadCase{"nan number",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: .nan, max: 1, max_speed: 1}]
)",
                {"actuation.yaml:4", "actuators[0].min", "finite"}},
        BadCase{"text for number",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: low, max: 1, max_speed: 1}]
)",
                {"actuators[0].min", "expected a number", "low"}},
        BadCase{"knots not increasing",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: -1, max: 1, max_speed: 1}]
couplings: [{joint: j1, actuator: m, knots: [[0, 0], [0, 1]]}]
)",
                {"couplings[0].knots[1]", "strictly increasing"}},
        BadCase{"unknown key",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: -1, max: 1, max_speed: 1, speed: 3}]
)",
                {"actuators[0]: unknown key 'speed'; expected one of: name, unit, min, max, max_speed"}},
        BadCase{"mode out of range",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: -1, max: 1, max_speed: 1}]
couplings: [{joint: j1, actuator: m, multiplier: 1}]
modes: [{name: basic, ready: {m: 7}, closing: {m: 1}}]
)",
                {"modes[0].ready.m", "expected within"}},
        BadCase{"fingertip on unknown link",
                nullptr,
                R"(format: telegrasp-actuation/1
name: t
urdf: hand.urdf
actuators: [{name: m, unit: rad, min: -1, max: 1, max_speed: 1}]
couplings: [{joint: j1, actuator: m, multiplier: 1}]
fingertips: [{name: tip, link: l7, position: [0, 0, 0]}]
)",
                {"fingertips[0].link", "l7"}},
        BadCase{"missing urdf",
                nullptr,
                "format: telegrasp-actuation/1\nname: t\nurdf: gone.urdf\nactuators: []\n",
                {"gone.urdf", "cannot open"}}));

TEST(HandModelLoader, UnknownRobotNameListsTheBundledOnes) {
  try {
    load_robot("robotiq_4f", std::nullopt);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("robotiq_3f"), std::string::npos) << e.what();
  }
  LoadOptions opt;
  opt.hand_length = 0.18;
  EXPECT_THROW(load_robot("robotiq_3f", std::nullopt, opt), ModelError);  // only the human hand scales
}

}  // namespace
}  // namespace telegrasp
