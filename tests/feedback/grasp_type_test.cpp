// Power or precision from the contact's place on the pads: tip contacts are precision, a contact
// towards the fingertip link's joint is power, no contact is none; the phalanx axis points from the
// joint to the pad.
#include <gtest/gtest.h>

#include "feedback/grasp_type.hpp"
#include "support/test_paths.hpp"

namespace telegrasp {
namespace {

FingertipContact at(const HandModel& m, const GraspTypeClassifier& g, int f, double along_m) {
  FingertipContact c;
  c.contact = true;
  c.normal_force_n = 2.0;
  c.p_L = m.fingertips[static_cast<size_t>(f)].p_LF + along_m * g.axis_L(f);
  return c;
}

TEST(GraspType, TipContactsArePrecisionAndJointSideContactsPower) {
  for (const char* hand : {"robotiq_3f", "schunk_svh"}) {
    const HandModel m = test::bundled(hand);
    const GraspTypeClassifier g(m);
    const int nf = m.num_fingertips();
    for (int f = 0; f < nf; ++f) {
      const Fingertip& tip = m.fingertips[static_cast<size_t>(f)];
      // The axis points away from the joint (the link origin): the pad centre is ahead of it.
      EXPECT_GT(tip.p_LF.dot(g.axis_L(f)), 0.0) << hand << " " << tip.name;
      EXPECT_NEAR(g.axis_L(f).dot(tip.n_L.normalized()), 0.0, 1e-12);
    }
    std::vector<FingertipContact> c(static_cast<size_t>(nf));
    EXPECT_EQ(g.classify(c), ContactGrasp::kNone) << hand;
    c[0] = at(m, g, 0, 0.003);
    c[1] = at(m, g, 1, 0.001);
    EXPECT_EQ(g.classify(c), ContactGrasp::kPrecision) << hand;
    c[1] = at(m, g, 1, -0.004);
    EXPECT_EQ(g.classify(c), ContactGrasp::kPower) << hand;
    c[1].normal_force_n = 0.0;  // a released contact does not count
    EXPECT_EQ(g.classify(c), ContactGrasp::kPrecision) << hand;
  }
  EXPECT_THROW(GraspTypeClassifier(test::bundled("robotiq_3f"), 0.5), ModelError);
}

}  // namespace
}  // namespace telegrasp
