// Objects from files: the YCB and pybullet object URDFs of ../shared load as they are (pieces, masses
// and sizes as the MANIFEST measured them), OBJ groups become convex pieces, and malformed files are
// refused with the file and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "support/test_paths.hpp"
#include "telegrasp/sim/object_file.hpp"

namespace telegrasp {
namespace {

// Axis-aligned bounds of all the object's mesh vertices (m), in O, or in the mesh frame (without the
// URDF collision origin: the frame the MANIFEST measured in).
std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds(const SimObject& o, bool mesh_frame = false) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const CollisionShape& s : o.pieces)
    for (const Eigen::Vector3d& v : s.vertices_S) {
      const Eigen::Vector3d p = mesh_frame ? v : (s.X_LS * v).eval();
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
  return {lo, hi};
}

TEST(ObjectFile, TheReferenceObjectUrdfsLoadAsTheyAre) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const std::filesystem::path root = shared / "reference/objects";
  const std::string ycb = "eleramp_pybullet-object-models/pybullet_object_models/ycb_objects/";
  const std::string chen = "ChenEating716_pybullet-URDF-models/urdf_models/models/";
  struct Row {
    std::string path;
    size_t pieces;
    double mass;
    Eigen::Vector3d bbox_mm;
  };
  const std::vector<Row> rows = {
      {ycb + "YcbTennisBall/model.urdf", 1, 0.058, {63, 64, 63}},     {ycb + "YcbChipsCan/model.urdf", 1, 0.205, {75, 75, 242}},
      {ycb + "YcbScissors/model.urdf", 14, 0.082, {205, 88, 20}},     {ycb + "YcbMustardBottle/model.urdf", 4, 0.603, {99, 59, 190}},
      {ycb + "YcbTomatoSoupCan/model.urdf", 1, 0.349, {65, 66, 102}}, {chen + "phillips_screwdriver/model.urdf", 4, 0.1, {217, 35, 35}},
      {chen + "large_marker/model.urdf", 3, 0.1, {121, 20, 19}},      {chen + "knife/model.urdf", 17, 0.1, {215, 21, 17}},
      {chen + "plate/model.urdf", 48, 0.1, {261, 263, 29}},           {chen + "mug/model.urdf", 62, 0.1, {118, 94, 82}},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.path);
    const std::filesystem::path p = root / r.path;
    if (!std::filesystem::exists(p)) {
      ADD_FAILURE() << "missing " << p;
      continue;
    }
    const SimObject o = load_object_file(p);
    EXPECT_EQ(o.pieces.size(), r.pieces);
    EXPECT_NEAR(o.mass_kg, r.mass, 1e-9);
    const auto [lo, hi] = bounds(o, true);
    const Eigen::Vector3d size_mm = 1e3 * (hi - lo);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(size_mm[i], r.bbox_mm[i], 1.0) << "axis " << i;
  }
  // The mustard bottle's collision origin (rpy 0 0 1.57) is applied: in O its x and y extents swap.
  {
    const auto [lo, hi] = bounds(load_object_file(root / (ycb + "YcbMustardBottle/model.urdf")));
    EXPECT_NEAR(1e3 * (hi - lo).x(), 59.0, 1.5);
    EXPECT_NEAR(1e3 * (hi - lo).y(), 99.0, 1.5);
  }
  // The tray: five boxes, static (mass 0); the test tube: two links joined by fixed joints.
  const SimObject tray = load_object_file(root / "bulletphysics_bullet3/examples/pybullet/gym/pybullet_data/tray/traybox.urdf");
  EXPECT_EQ(tray.pieces.size(), 5u);
  EXPECT_EQ(tray.mass_kg, 0.0);
  for (const CollisionShape& s : tray.pieces) EXPECT_EQ(s.kind, CollisionShape::Kind::kBox);
  const SimObject tube = load_object_file(root / "ColinKohler_BulletArm/bulletarm/pybullet/urdf/object/test_tube/test_tube1.urdf");
  EXPECT_EQ(tube.pieces.size(), 6u);  // container 3 + cap 3 surface patches
  EXPECT_NEAR(tube.mass_kg, 0.03, 1e-9);
  // The mass override.
  EXPECT_NEAR(load_object_file(root / (chen + "knife/model.urdf"), 0.031).mass_kg, 0.031, 1e-12);
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string cube_obj(const std::string& name, double x0, int base) {
  std::string s = "o " + name + "\n";
  for (int k = 0; k < 8; ++k)
    s += "v " + std::to_string(x0 + (k & 1 ? 0.01 : 0.0)) + " " + std::to_string(k & 2 ? 0.01 : 0.0) + " " +
         std::to_string(k & 4 ? 0.01 : 0.0) + "\n";
  const int f[12][3] = {{1, 3, 2}, {2, 3, 4}, {5, 6, 7}, {6, 8, 7}, {1, 2, 5}, {2, 6, 5},
                        {3, 7, 4}, {4, 7, 8}, {1, 5, 3}, {3, 5, 7}, {2, 4, 6}, {4, 8, 6}};
  for (const auto& t : f)
    s += "f " + std::to_string(base + t[0]) + " " + std::to_string(base + t[1]) + " " + std::to_string(base + t[2]) + "\n";
  return s;
}

TEST(ObjectFile, EachObjGroupIsAConvexPiece) {
  const auto dir = test::temp_dir("object_obj");
  write(dir / "two.obj", cube_obj("left", 0.0, 0) + cube_obj("right", 0.05, 8));
  const SimObject o = load_object_file(dir / "two.obj", 0.2);
  ASSERT_EQ(o.pieces.size(), 2u);
  const auto [lo, hi] = bounds(o);
  EXPECT_NEAR(lo.x(), 0.0, 1e-6);  // assimp reads single precision
  EXPECT_NEAR(hi.x(), 0.06, 1e-6);
  EXPECT_NEAR(o.mass_kg, 0.2, 1e-12);
}

void expect_error(const std::filesystem::path& p, const std::string& needle) {
  try {
    load_object_file(p);
    ADD_FAILURE() << p << " was accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
  }
}

TEST(ObjectFile, MalformedFilesAreRefusedWithTheFileAndTheReason) {
  const auto dir = test::temp_dir("object_bad");
  write(dir / "cube.obj", cube_obj("c", 0.0, 0));
  const std::string head = "<?xml version=\"1.0\"?><robot name=\"o\">";
  write(dir / "missing_mesh.urdf", head +
                                       "<link name=\"a\"><inertial><mass value=\"0.1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
                                       "iyz=\"0\" izz=\"1\"/></inertial>"
                                       "<collision><geometry><mesh filename=\"nothere.obj\"/></geometry></collision></link></robot>");
  expect_error(dir / "missing_mesh.urdf", "nothere.obj");
  write(dir / "hinge.urdf", head +
                                "<link name=\"a\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>"
                                "<link name=\"b\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>"
                                "<joint name=\"lid\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
                                "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>");
  expect_error(dir / "hinge.urdf", "lid");
  write(dir / "empty.urdf", head + "<link name=\"a\"/></robot>");
  expect_error(dir / "empty.urdf", "no <collision>");
  write(dir / "garbage.urdf", "this is not xml");
  expect_error(dir / "garbage.urdf", "URDF");
  write(dir / "model.ply", "ply\n");
  expect_error(dir / "model.ply", "expected an object");
  expect_error(dir / "absent.urdf", "no such file");
  EXPECT_THROW(load_object_file(dir / "cube.obj", std::nan("")), ModelError);
}

// Issue 22, cause 1 for object files: urdfdom accepts a link given a second parent (a cycle below the
// root); the walk from the root then went round it for ever (hold and grasp-plan hung). Object files go
// through the hand loader's URDF check: the same message, naming the joints and links of the cycle.
TEST(ObjectFile, AnObjectUrdfWithACycleIsRefusedNamingItsJointsAndLinks) {
  const auto dir = test::temp_dir("object_cycle");
  const std::string box = "<collision><geometry><box size=\"0.05 0.05 0.05\"/></geometry></collision>";
  write(dir / "cycle.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"o\">\n<link name=\"a\">" + box + "</link>\n<link name=\"b\">" + box +
                                "</link>\n<link name=\"c\">" + box +
                                "</link>\n<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
                                "<joint name=\"bc\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n"
                                "<joint name=\"cb\" type=\"fixed\"><parent link=\"c\"/><child link=\"b\"/></joint>\n</robot>\n");
  try {
    (void)load_object_file(dir / "cycle.urdf");
    ADD_FAILURE() << "a cycle was accepted";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    // The wording of the hand loader's check (tests/model/bad_input_test.cpp), with the line of the joint.
    EXPECT_NE(what.find("cycle.urdf:8: joint 'cb' <child link>: the joints 'bc' (line 7), 'cb' (line 8) form a cycle through "
                        "the links 'b' -> 'c' -> 'b'"),
              std::string::npos)
        << what;
  }
}

/// load_object_file's message for the one-link object whose collision shape is `shape`, or "".
std::string object_error(const std::string& tag, const std::string& shape) {
  const auto dir = test::temp_dir(tag);
  const std::filesystem::path p = dir / (tag + ".urdf");
  write(p, "<?xml version=\"1.0\"?>\n<robot name=\"o\">\n  <link name=\"body\">\n    <collision>\n      <geometry>\n        " + shape +
               "\n      </geometry>\n    </collision>\n  </link>\n</robot>\n");
  try {
    (void)load_object_file(p);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

void expect_has(const std::string& msg, std::initializer_list<const char*> needles) {
  EXPECT_FALSE(msg.empty()) << "accepted";
  for (const char* n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << msg << "' lacks '" << n << "'";
}

// Zero or negative sizes were accepted silently (object_file checked only masses and mesh scales): an
// object with a flat or inside-out box went into the grasp simulation.
TEST(ObjectFile, AnObjectUrdfWithAZeroBoxSizeIsRefusedNamingFileLineAndField) {
  expect_has(object_error("zero_box", "<box size=\"0.05 0 0.05\"/>"),
             {"zero_box.urdf:6: link 'body' <collision> (line 4) <geometry> <box size>: '0.05 0 0.05' is not positive; expected three "
              "positive lengths"});
  expect_has(object_error("neg_box", "<box size=\"0.05 0.05 -0.05\"/>"), {"neg_box.urdf:6:", "<box size>", "not positive"});
  EXPECT_EQ(object_error("good_box", "<box size=\"0.05 0.05 0.05\"/>"), "");
}

TEST(ObjectFile, AnObjectUrdfWithANegativeOrZeroRadiusIsRefusedNamingFileLineAndField) {
  expect_has(object_error("neg_sphere", "<sphere radius=\"-0.02\"/>"),
             {"neg_sphere.urdf:6: link 'body' <collision> (line 4) <geometry> <sphere radius>: '-0.02' is not positive; expected a "
              "positive radius in m"});
  expect_has(object_error("neg_cyl", "<cylinder radius=\"-0.02\" length=\"0.1\"/>"),
             {"neg_cyl.urdf:6:", "<cylinder radius>", "not positive"});
  expect_has(object_error("zero_cyl", "<cylinder radius=\"0\" length=\"0.1\"/>"),
             {"zero_cyl.urdf:6:", "<cylinder radius>", "not positive"});
  expect_has(object_error("nan_len", "<cylinder radius=\"0.02\" length=\"nan\"/>"), {"nan_len.urdf:6:", "<cylinder length>", "not finite"});
  EXPECT_EQ(object_error("good_cyl", "<cylinder radius=\"0.02\" length=\"0.1\"/>"), "");
}

// The rest of the hand loader's check holds for objects too: urdfdom's own log lines never decide alone,
// an empty <geometry> or a mesh without a file name is named, a mirrored mesh is refused for an object.
TEST(ObjectFile, AnObjectUrdfWithMalformedGeometryIsRefusedWithTheHandLoadersWording) {
  expect_has(object_error("empty_geom", ""), {"empty_geom.urdf:5:", "<geometry>: empty"});
  expect_has(object_error("no_file", "<mesh/>"), {"no_file.urdf:6:", "<mesh filename>", "missing"});
  expect_has(object_error("mirrored", "<mesh filename=\"m.obj\" scale=\"-1 1 1\"/>"),
             {"mirrored.urdf:3: link 'body' <mesh scale>", "not positive"});
  expect_has(object_error("two_values", "<box size=\"0.05 0.05\"/>"), {"two_values.urdf:6:", "has 2 values"});
}

}  // namespace
}  // namespace telegrasp
