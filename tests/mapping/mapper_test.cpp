// Mapping (seed 000 §III): the contact-sphere mapper against an independent dense re-check, mode
// semantics (Basic, Pinch, Scissor, Ring), limits and bad input; the joint and pose mappers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "support/test_paths.hpp"
#include "telegrasp/geometry/min_sphere.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/mapping/mapper.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp {
namespace {

IntentState intent(ControlMode mode, double closure = 0.0) {
  IntentState s;
  s.mode = mode;
  s.grasp_mode = mode == ControlMode::kHalt ? ControlMode::kBasic : mode;
  s.grasping = mode != ControlMode::kHalt;
  s.closure = closure;
  return s;
}

OperatorSample sample3(double t, const Eigen::Vector3d& th, const Eigen::Vector3d& in, const Eigen::Vector3d& mi) {
  OperatorSample s;
  s.t = t;
  s.set(kThumb, th);
  s.set(kIndex, in);
  s.set(kMiddle, mi);
  return s;
}

std::vector<Eigen::Vector3d> tips(const HandModel& h, const Eigen::VectorXd& a) {
  KinematicsData d(h);
  update_kinematics(h, a, d);
  return d.p_BF;
}

// A random operator hand: thumb opposite index and middle, 20–140 mm apart, anywhere, any orientation.
OperatorSample random_operator(std::mt19937& rng, double t) {
  std::uniform_real_distribution<double> u(-1, 1), open(0.02, 0.14), spread(0.012, 0.05);
  const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  const Eigen::Vector3d p(0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng));
  const double d = open(rng), w = spread(rng);
  return sample3(t, p, p + R * Eigen::Vector3d(d, 0.5 * w, 0.01 * u(rng)), p + R * Eigen::Vector3d(d, -0.5 * w, 0.01 * u(rng)));
}

// ------------------------------------------------------------------ contact sphere
TEST(ContactSphereMapper, OperatorAtItsOpenHandPutsTheHandAtTheModesReadyPose) {
  for (const char* robot : {"robotiq_3f", "schunk_svh"}) {
    const HandModel h = test::bundled(robot);
    // An operator whose open hand has these fingertips, and a calibration that says so.
    const OperatorSample s = sample3(0.0, {0, 0, 0}, {0.11, 0.012, 0.0}, {0.11, -0.012, 0.0});
    std::vector<Eigen::Vector3d> p{s.p_D[0], s.p_D[1], s.p_D[2]};
    const Sphere sph = min_enclosing_sphere(p);
    MapperOptions o;
    for (int f = 0; f < 3; ++f) o.calibration.rho_open[static_cast<size_t>(f)] = (p[static_cast<size_t>(f)] - sph.center).norm();
    o.calibration.rho_open[3] = o.calibration.rho_open[4] = o.calibration.rho_open[2];
    auto m = make_mapper("contact_sphere", h, o);
    const Mode& basic = h.modes[static_cast<size_t>(h.find_mode("basic"))];
    Eigen::VectorXd a = h.home_actuators();
    const MapResult r = m->map(s, intent(ControlMode::kBasic), a);
    EXPECT_FALSE(r.held);
    const auto got = tips(h, a), want = tips(h, basic.ready);
    for (int f = 0; f < 3; ++f) {
      const int tip = h.operator_fingertips[static_cast<size_t>(f)];
      EXPECT_LT((got[static_cast<size_t>(tip)] - want[static_cast<size_t>(tip)]).norm(), 2e-3) << robot << " finger " << f;
    }
  }
}

TEST(ContactSphereMapper, RobotiqMatchesAnIndependentDenseRecheck) {
  // Independent path: the operator sphere by brute force over support sets is not needed (checked
  // elsewhere); here the scale factors and targets are recomputed explicitly, and each finger's best
  // actuator value is found by scanning its whole range in 0.05-count steps.
  const HandModel h = test::bundled("robotiq_3f");
  const MapperOptions o;
  auto m = make_mapper("contact_sphere", h, o);
  const Mode& basic = h.modes[static_cast<size_t>(h.find_mode("basic"))];
  KinematicsData d(h);
  // Hand sphere at ready, through an explicit circumcircle of A, B, C.
  const auto ready_tips = tips(h, basic.ready);
  std::vector<Eigen::Vector3d> abc;
  for (int f = 0; f < 3; ++f) abc.push_back(ready_tips[static_cast<size_t>(h.operator_fingertips[static_cast<size_t>(f)])]);
  const Sphere hand_sphere = min_enclosing_sphere(abc);
  const double s_thumb = (abc[0] - hand_sphere.center).norm() / o.calibration.rho_open[0];
  const double s_fingers = 0.5 * ((abc[1] - hand_sphere.center).norm() + (abc[2] - hand_sphere.center).norm()) /
                           (0.5 * (o.calibration.rho_open[1] + o.calibration.rho_open[2]));
  std::mt19937 rng(5);
  double worst = 0.0;
  for (int n = 0; n < 300; ++n) {
    const OperatorSample s = random_operator(rng, 0.01 * n);
    Eigen::VectorXd a = basic.ready;
    m = make_mapper("contact_sphere", h, o);  // fresh guard: samples are unrelated
    ASSERT_FALSE(m->map(s, intent(ControlMode::kBasic), a).held);
    std::vector<Eigen::Vector3d> p{s.p_D[0], s.p_D[1], s.p_D[2]};
    const Sphere op = min_enclosing_sphere(p);
    for (int f = 0; f < 3; ++f) {
      const int tip = h.operator_fingertips[static_cast<size_t>(f)];
      const Eigen::Vector3d u = (abc[static_cast<size_t>(f)] - hand_sphere.center).normalized();
      const double rho = std::min((f == 0 ? s_thumb : s_fingers) * (p[static_cast<size_t>(f)] - op.center).norm(),
                                  1.5 * (abc[static_cast<size_t>(f)] - hand_sphere.center).norm());
      const Eigen::Vector3d target = hand_sphere.center + rho * u;
      // Dense scan of this finger's actuator.
      Eigen::VectorXd b = a;
      double best = 1e9;
      for (double x = 0; x <= 255.0; x += 0.05) {
        b[f] = x;
        actuators_to_joints(h, b, d);
        forward_kinematics(h, d);
        best = std::min(best, (d.p_BF[static_cast<size_t>(tip)] - target).norm());
      }
      const auto got = tips(h, a);
      const double err = (got[static_cast<size_t>(tip)] - target).norm();
      worst = std::max(worst, err - best);
      EXPECT_LE(err, best + 2e-4) << "sample " << n << " finger " << f;
    }
    EXPECT_EQ(a[3], basic.ready[3]);  // Basic holds the scissor: B and C stay side by side
  }
  RecordProperty("worst_excess_m", std::to_string(worst));
}

TEST(ContactSphereMapper, ModeSemanticsOnTheRobotiq) {
  const HandModel h = test::bundled("robotiq_3f");
  auto m = make_mapper("contact_sphere", h);
  const int A = h.find_actuator("finger_a"), B = h.find_actuator("finger_b"), C = h.find_actuator("finger_c"),
            S = h.find_actuator("scissor");
  // A half-closed hand, index and middle apart.
  const OperatorSample s = sample3(0.0, {0, 0, 0}, {0.05, 0.015, 0.0}, {0.05, -0.015, 0.0});
  Eigen::VectorXd a = h.home_actuators();
  // Pinch: B and C as one finger, scissor at the pinch mode's ready value.
  ASSERT_FALSE(m->map(s, intent(ControlMode::kPinch), a).held);
  EXPECT_NEAR(a[B], a[C], 1.0);
  EXPECT_EQ(a[S], h.modes[static_cast<size_t>(h.find_mode("pinch"))].ready[S]);
  EXPECT_GT(a[A], 10.0);
  // Ring: individual finger control, A and C close, B parked at ready (open).
  OperatorSample s2 = s;
  s2.t = 0.01;
  ASSERT_FALSE(m->map(s2, intent(ControlMode::kRing), a).held);
  const Mode& ring = h.modes[static_cast<size_t>(h.find_mode("ring"))];
  EXPECT_EQ(a[B], ring.ready[B]);
  EXPECT_GT(a[A], 10.0);
  EXPECT_GT(a[C], 10.0);
  // Scissor: the closure of d1 along the mode's closing direction, fingers at ready.
  const Mode& sc = h.modes[static_cast<size_t>(h.find_mode("scissor"))];
  for (double closure : {0.0, 0.3, 1.0}) {
    OperatorSample s3 = s;
    s3.t = 0.02 + closure;
    ASSERT_FALSE(m->map(s3, intent(ControlMode::kScissor, closure), a).held);
    EXPECT_NEAR(a[S], std::clamp(sc.ready[S] + closure * 255.0, 0.0, 255.0), 1e-9);
    EXPECT_EQ(a[A], sc.ready[A]);
  }
  // Halt keeps the last grasp's mode.
  IntentState halt = intent(ControlMode::kHalt);
  halt.grasp_mode = ControlMode::kPinch;
  OperatorSample s4 = s;
  s4.t = 2.0;
  ASSERT_FALSE(m->map(s4, halt, a).held);
  EXPECT_EQ(a[S], h.modes[static_cast<size_t>(h.find_mode("pinch"))].ready[S]);
}

TEST(ContactSphereMapper, RobotiqIgnoresRingAndPinkyAndAWrongSizeVectorIsRefused) {
  const HandModel h = test::bundled("robotiq_3f");
  auto m3 = make_mapper("contact_sphere", h), m5 = make_mapper("contact_sphere", h);
  const OperatorSample s3 = sample3(0.0, {0, 0, 0}, {0.06, 0.012, 0}, {0.06, -0.012, 0});
  OperatorSample s5 = s3;
  s5.set(kRingFinger, {0.05, -0.03, 0.0});
  s5.set(kPinky, {0.04, -0.05, 0.0});
  Eigen::VectorXd a3 = h.home_actuators(), a5 = a3;
  ASSERT_FALSE(m3->map(s3, intent(ControlMode::kBasic), a3).held);
  ASSERT_FALSE(m5->map(s5, intent(ControlMode::kBasic), a5).held);
  EXPECT_LT((a3 - a5).norm(), 1e-9);  // a 3-finger hand uses thumb, index, middle only
  Eigen::VectorXd small(2);
  small.setZero();
  const MapResult r = m3->map(s3, intent(ControlMode::kBasic), small);
  EXPECT_TRUE(r.held);
  EXPECT_TRUE(r.wrong_size);
  EXPECT_EQ(small, Eigen::VectorXd::Zero(2));
}

TEST(ContactSphereMapper, ClosingTheOperatorsHandClosesTheGripper) {
  const HandModel h = test::bundled("robotiq_3f");
  auto m = make_mapper("contact_sphere", h);
  Eigen::VectorXd a = h.home_actuators();
  double last = -1.0;
  for (int k = 0; k <= 10; ++k) {
    const double d = 0.13 - 0.011 * k;  // thumb to fingers: 130 mm → 20 mm
    const OperatorSample s = sample3(0.01 * k, {0, 0, 0}, {d, 0.012, 0}, {d, -0.012, 0});
    ASSERT_FALSE(m->map(s, intent(ControlMode::kBasic), a).held);
    EXPECT_GE(a[0] + 1e-6, last) << k;  // finger A closes monotonically
    last = a[0];
  }
  EXPECT_GT(last, 60.0);
}

TEST(ContactSphereMapper, OutputsStayWithinLimitsAndBadInputIsHeld) {
  for (const char* robot : {"robotiq_3f", "schunk_svh"}) {
    const HandModel h = test::bundled(robot);
    auto m = make_mapper("contact_sphere", h);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    Eigen::VectorXd a = h.home_actuators();
    double t = 0.0;
    for (int n = 0; n < 400; ++n) {
      t += 1.0;  // far apart in time: no jump rejection, every sample is used
      OperatorSample s = sample3(t, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
      const ControlMode mode = static_cast<ControlMode>(1 + n % 4);
      const MapResult r = m->map(s, intent(mode, std::fmod(0.37 * n, 1.0)), a);
      EXPECT_FALSE(r.held) << robot << " " << n;
      for (int i = 0; i < h.num_actuators(); ++i) {
        EXPECT_TRUE(std::isfinite(a[i]));
        EXPECT_GE(a[i], h.actuators[static_cast<size_t>(i)].min);
        EXPECT_LE(a[i], h.actuators[static_cast<size_t>(i)].max);
      }
      // NaN, a corrupt jump and a missing finger: the previous command is held and the reason given.
      const Eigen::VectorXd before = a;
      OperatorSample bad = s;
      bad.t = t + 0.001;
      bad.p_D[kMiddle].y() = NAN;
      MapResult rb = m->map(bad, intent(mode), a);
      EXPECT_TRUE(rb.held);
      EXPECT_EQ(rb.fault, SampleFault::kNonFinite);
      bad.p_D[kMiddle] = s.p_D[kMiddle] + Eigen::Vector3d(0.5, 0, 0);
      rb = m->map(bad, intent(mode), a);
      EXPECT_TRUE(rb.held);
      EXPECT_EQ(rb.fault, SampleFault::kJump);
      EXPECT_EQ(a, before);
      IntentState nan_intent = intent(mode, NAN);
      bad = s;
      bad.t = t + 0.002;
      EXPECT_FALSE(m->map(bad, nan_intent, a).held);  // a NaN closure counts as open, never reaches a
      for (int i = 0; i < h.num_actuators(); ++i) EXPECT_TRUE(std::isfinite(a[i]));
    }
  }
}

TEST(ContactSphereMapper, SvhFromFiveGloveFingersAndFromTheThreeFingerMaster) {
  const HandModel h = test::bundled("schunk_svh");
  const HandModel human = test::bundled("human_hand");
  auto m = make_mapper("contact_sphere", h);
  KinematicsData hd(human);
  Eigen::VectorXd q = human.home_actuators();
  const char* tips5[5] = {"thumb", "index", "middle", "ring", "little"};
  double prev_thumb = -1;
  for (int k = 0; k <= 8; ++k) {
    const double c = k / 8.0;  // close every finger together
    for (int i = 0; i < human.num_actuators(); ++i) {
      const auto& act = human.actuators[static_cast<size_t>(i)];
      if (act.name.find("abduction") == std::string::npos) q[i] = act.min + c * 0.6 * (act.max - act.min);
    }
    q[human.find_actuator("thumb_cmc_abduction")] = 0.7;
    update_kinematics(human, q, hd);
    OperatorSample s;
    s.t = 0.05 * k;
    for (int f = 0; f < 5; ++f) s.set(f, hd.p_BF[static_cast<size_t>(human.find_fingertip(tips5[f]))]);
    Eigen::VectorXd a = h.home_actuators();
    const MapResult r = m->map(s, intent(ControlMode::kBasic), a);
    ASSERT_FALSE(r.held);
    EXPECT_GE(a[h.find_actuator("Thumb_Flexion")] + 1e-3, prev_thumb);
    prev_thumb = a[h.find_actuator("Thumb_Flexion")];
    // 3-finger master: same hand with ring and pinky absent; they follow the middle.
    OperatorSample s3 = s;
    s3.fingers = 0b111;
    Eigen::VectorXd b = h.home_actuators();
    auto m3 = make_mapper("contact_sphere", h);
    ASSERT_FALSE(m3->map(s3, intent(ControlMode::kBasic), b).held);
    {
      // Ring and pinky follow the middle's distance: their targets sit at the middle's ρ, so closing
      // the operator's middle closes them too (checked against a wider middle below).
      OperatorSample wide = s3;
      wide.t += 10.0;
      wide.p_D[kMiddle] += 0.03 * (wide.p_D[kMiddle] - wide.p_D[kThumb]).normalized();
      Eigen::VectorXd w = b;
      auto mw = make_mapper("contact_sphere", h);
      ASSERT_FALSE(mw->map(wide, intent(ControlMode::kBasic), w).held);
      if (k >= 4) {
        EXPECT_LE(w[h.find_actuator("Ring_Finger")], b[h.find_actuator("Ring_Finger")] + 1e-6) << k;
        EXPECT_LE(w[h.find_actuator("Pinky")], b[h.find_actuator("Pinky")] + 1e-6) << k;
      }
    }
    for (int i = 0; i < h.num_actuators(); ++i) {
      EXPECT_GE(b[i], h.actuators[static_cast<size_t>(i)].min);
      EXPECT_LE(b[i], h.actuators[static_cast<size_t>(i)].max);
    }
  }
  EXPECT_GT(prev_thumb, 0.05);
}

// ------------------------------------------------------------------ joint and pose mappers
TEST(JointMapper, FollowsTheHandsTableAndNeedsAGlove) {
  const HandModel h = test::bundled("robotiq_3f");
  const HandModel human = test::bundled("human_hand");
  auto m = make_mapper("joint", h);
  OperatorSample s = sample3(0.0, {0, 0, 0}, {0.1, 0.01, 0}, {0.1, -0.01, 0});
  s.has_glove = true;
  std::mt19937 rng(2);
  for (int n = 0; n < 100; ++n) {
    for (int j = 0; j < kNumGloveJoints; ++j) {
      const auto& act = human.actuators[static_cast<size_t>(j)];
      s.glove_q[static_cast<size_t>(j)] = std::uniform_real_distribution<double>(act.min, act.max)(rng);
    }
    s.t = 0.01 * n;
    Eigen::VectorXd a = h.home_actuators();
    ASSERT_FALSE(m->map(s, intent(ControlMode::kBasic), a).held);
    for (const JointMapEntry& e : h.joint_mapping) {
      double v = e.offset;
      for (const auto& [name, gain] : e.from) v += gain * s.glove_q[static_cast<size_t>(human.find_actuator(name))];
      const auto& act = h.actuators[static_cast<size_t>(e.actuator)];
      EXPECT_NEAR(a[e.actuator], std::clamp(v, act.min, act.max), 1e-9);
    }
  }
  s.has_glove = false;
  s.t = 5.0;
  Eigen::VectorXd a = h.home_actuators();
  const MapResult r = m->map(s, intent(ControlMode::kBasic), a);
  EXPECT_TRUE(r.held);
  EXPECT_TRUE(r.no_glove);
  EXPECT_EQ(a, h.home_actuators());
  EXPECT_THROW((void)make_mapper("joint", test::bundled("haptic_3f")), ModelError);  // no joint_mapping table
}

TEST(PoseMapper, BlendsTheGraspsPredefinedPoseByClosure) {
  const HandModel h = test::bundled("robotiq_3f");
  auto m = make_mapper("pose", h);
  const OperatorSample s = sample3(0.0, {0, 0, 0}, {0.1, 0.01, 0}, {0.1, -0.01, 0});
  const GraspPose* wrap = nullptr;
  for (const auto& p : h.grasp_poses)
    if (p.grasp == "medium_wrap") wrap = &p;
  ASSERT_NE(wrap, nullptr);
  for (double c : {0.0, 0.5, 1.0}) {
    Eigen::VectorXd a = h.home_actuators();
    OperatorSample x = s;
    x.t = c;
    ASSERT_FALSE(m->map(x, intent(ControlMode::kBasic, c), a).held);
    EXPECT_LT((a - (wrap->open + c * (wrap->closed - wrap->open))).norm(), 1e-9);
  }
  // A chosen grasp applies in every mode; unknown grasps and mappers are refused by name.
  MapperOptions o;
  o.grasp = "tip_pinch";
  auto tp = make_mapper("pose", h, o);
  Eigen::VectorXd a = h.home_actuators();
  ASSERT_FALSE(tp->map(s, intent(ControlMode::kBasic, 1.0), a).held);
  EXPECT_NEAR(a[h.find_actuator("finger_a")], 135.0, 1e-9);
  EXPECT_NEAR(a[h.find_actuator("finger_b")], 0.0, 1e-9);
  o.grasp = "no_such_grasp";
  EXPECT_THROW((void)make_mapper("pose", h, o), std::invalid_argument);
  EXPECT_THROW((void)make_mapper("fingertip", h), std::invalid_argument);
  // SVH: a grasp without a listed pose follows its mode (ready → closing direction to the limit).
  const HandModel svh = test::bundled("schunk_svh");
  MapperOptions o2;
  o2.grasp = "adduction_grip";
  auto sc = make_mapper("pose", svh, o2);
  Eigen::VectorXd b = svh.home_actuators();
  ASSERT_FALSE(sc->map(s, intent(ControlMode::kScissor, 1.0), b).held);
  EXPECT_NEAR(b[svh.find_actuator("Finger_Spread")], 0.0, 1e-9);  // closing −1 from 0.5829 to the limit 0
}

TEST(MappingTables, BadEntriesNameFileAndField) {
  const auto dir = test::temp_dir("mapping_tables");
  const std::filesystem::path src = test::robots_dir() / "robotiq_3f";
  auto with = [&](const std::string& extra) {
    std::ifstream in(src / "actuation.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Drop the bundled teleoperation sections, append the test's.
    text = text.substr(0, text.find("\n# Teleoperation"));
    const auto p = dir / "actuation.yaml";
    std::ofstream(p) << text << "\n" << extra;
    std::filesystem::copy_file(src / "robotiq_3f.urdf", dir / "robotiq_3f.urdf", std::filesystem::copy_options::overwrite_existing);
    return p;
  };
  LoadOptions lo;
  lo.load_meshes = false;
  auto expect_load_error = [&](const std::string& extra, const std::string& needle) {
    const auto p = with(extra);
    try {
      (void)load_hand(p, lo);
      ADD_FAILURE() << "no error for " << extra;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("actuation.yaml"), std::string::npos) << e.what();
    }
  };
  expect_load_error("operator_fingers: {toe: finger_a}\n", "unknown finger 'toe'");
  expect_load_error("operator_fingers: {thumb: finger_z}\n", "no fingertip named 'finger_z'");
  expect_load_error("joint_mapping:\n  - {actuator: nope, from: {index_mcp: 1}}\n", "joint_mapping[0].actuator");
  expect_load_error("grasp_poses:\n  - {grasp: medium_wrap, open: {}, closed: {finger_a: 300}}\n", "grasp_poses[0].closed.finger_a");
  // Glove-joint and grasp names are resolved at load (issue 22), not first by the mappers.
  expect_load_error("joint_mapping:\n  - {actuator: finger_a, from: {elbow: 1}}\n", "joint_mapping[0].from: unknown glove joint 'elbow'");
  expect_load_error("grasp_poses:\n  - {grasp: fist, open: {}, closed: {finger_a: 100}}\n", "grasp_poses[0].grasp: unknown grasp 'fist'");
  // Without operator_fingers the Robotiq's fingertips (finger_a…) match no operator finger.
  const HandModel no_map = load_hand(with(""), lo);
  EXPECT_THROW((void)make_mapper("contact_sphere", no_map), ModelError);
}

}  // namespace
}  // namespace telegrasp
