// The per-sample path (intent detector + mapper + IK) allocates nothing after set-up: counted by
// replacing global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/mapping/mapper.hpp"
#include "telegrasp/operator/simulated_operator.hpp"

namespace telegrasp {
namespace {

using test::CountAllocations;

TEST(TeleopNoAlloc, DetectorAndMappersPerSample) {
  const HandModel human = test::bundled("human_hand");
  Rng rng(4);
  SimulatedOperator op(human, OperatorProfile::draw(4), SimulatedOperator::balanced_script(8, rng));
  std::vector<OperatorSample> samples = op.generate();
  // Sprinkle bad samples: the rejection path must not allocate either.
  for (size_t i = 7; i < samples.size(); i += 97) samples[i].p_D[kThumb].x() = NAN;
  for (const char* robot : {"robotiq_3f", "schunk_svh"}) {
    const HandModel hand = test::bundled(robot);
    for (const char* name : {"contact_sphere", "joint", "pose"}) {
      IntentDetector det;
      auto mapper = make_mapper(name, hand);
      Eigen::VectorXd a = hand.home_actuators();
      int grasps = 0;
      long allocations = 0;
      {
        CountAllocations count;
        for (const OperatorSample& s : samples) {
          const IntentState& st = det.update(s);
          grasps += st.event.kind == IntentEvent::Kind::kGraspStart ? 1 : 0;
          (void)mapper->map(s, st, a);
        }
        allocations = count.count();
      }
      EXPECT_EQ(allocations, 0) << robot << " " << name;
      EXPECT_GE(grasps, 6) << robot << " " << name;  // the loop really ran through grasps and modes
    }
  }
}

}  // namespace
}  // namespace telegrasp
