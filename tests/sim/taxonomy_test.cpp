// The seed's grasping test (seed 000 §VI): the eleven Cutkosky objects, both hands, a power and a
// precision grasp each; the report's table and its check of the seed's conclusions. The YCB models
// come from ../shared when present (primitives otherwise — the test runs either way).
#include <gtest/gtest.h>

#include <cstdio>

#include "support/test_paths.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/sim/grasping_test.hpp"

namespace telegrasp {
namespace {

TEST(TaxonomyTest, TheSeedsObjectsBothHandsPowerAndPrecision) {
  const std::filesystem::path shared = test::shared_dir();
  const std::vector<TestObject> objects = cutkosky_test_objects(shared.empty() ? std::filesystem::path() : shared / "reference/objects");
  const std::vector<std::string> names = {"disk",
                                          "ball",
                                          "large-diameter cylinder",
                                          "tray",
                                          "small-diameter cylinder",
                                          "pen/pencil",
                                          "screwdriver",
                                          "cutting tool",
                                          "test tube",
                                          "large tank",
                                          "small tank"};
  ASSERT_EQ(objects.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(objects[i].name, names[i]);
    EXPECT_GT(objects[i].object.mass_kg, 0.0);
    EXPECT_EQ(find_grasp(objects[i].power_grasp)->type, GraspType::kPower) << objects[i].power_grasp;
    EXPECT_EQ(find_grasp(objects[i].precision_grasp)->type, GraspType::kPrecision) << objects[i].precision_grasp;
    if (!shared.empty() && names[i] != "disk" && names[i] != "tray") {
      EXPECT_NE(objects[i].source.find("primitive"), 0u) << "a model from ../shared";
    }
  }
  const HandModel robotiq = test::bundled("robotiq_3f"), svh = test::bundled("schunk_svh");
  const GraspingReport rep = run_grasping_test({&robotiq, &svh}, objects, 2);
  ASSERT_EQ(rep.results.size(), names.size() * 2 * 2);
  int held = 0;
  for (const GraspingResult& r : rep.results) {
    held += r.planned && r.hold.held;
    if (!r.planned) {
      EXPECT_FALSE(r.hold.reason.empty());
    }
  }
  const std::string md = rep.markdown();
  std::printf("%s\n", md.c_str());
  for (const std::string& n : names) EXPECT_NE(md.find("| " + n + " |"), std::string::npos) << n;
  EXPECT_NE(md.find("## The seed's conclusions against the simulation"), std::string::npos);
  EXPECT_GT(held, 5) << "the simulation holds at least some of the seed's grasps";
}

}  // namespace
}  // namespace telegrasp
