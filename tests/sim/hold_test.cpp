// Hold validation: the procedure of src/sim/hold.hpp on primitive objects.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/hold.hpp"
#include "support/test_paths.hpp"

namespace telegrasp {
namespace {

void print(const char* what, const HoldReport& r) {
  std::printf("%s: grasped %d held %d slip %.2f mm rot %.2f deg payload %.2f kg%s max force %.1f N sim %.1f s wall %.2f s %s\n", what,
              r.grasped, r.held, r.slip_m * 1e3, r.rotation_rad * 180 / M_PI, r.max_payload_kg, r.payload_at_cap ? " (cap)" : "",
              r.max_contact_force_n, r.sim_time_s, r.wall_time_s, r.reason.c_str());
  for (const HoldPhase& p : r.phases) std::printf("   %s slip %.2f mm rot %.2f deg\n", p.name.c_str(), p.slip_m * 1e3, p.rotation_rad * 180 / M_PI);
  for (size_t f = 0; f < r.finger_names.size(); ++f) std::printf("   %s: %d links\n", r.finger_names[f].c_str(), r.contacts_per_finger[f]);
}

TEST(Hold, RobotiqWrapsACanAndHoldsIt) {
  const HandModel m = test::bundled("robotiq_3f");
  const HoldCase c = make_hold_case(m, "medium_wrap", make_cylinder("can", 0.033, 0.12, 0.3));
  const HoldReport r = evaluate_hold(m, c);
  print("robotiq medium_wrap can", r);
  EXPECT_TRUE(r.held) << r.reason;
}

}  // namespace
}  // namespace telegrasp
