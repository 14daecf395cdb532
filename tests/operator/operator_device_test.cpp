// Operator devices: CSV replay (a file the test writes and, when ../shared is present, a real Leap
// Motion recording converted to the intent CSV format), the simulated operator, feedback recording,
// and the tactile CSV reader's line-numbered errors. The replay clock is stepped by the tests except in
// one real-time test that only waits (generously) for playback to finish.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/test_paths.hpp"
#include "telegrasp/operator/operator_csv.hpp"
#include "telegrasp/operator/operator_device.hpp"

namespace telegrasp {
namespace {

std::vector<OperatorSample> ramp(int n, double dt) {
  std::vector<OperatorSample> out;
  for (int i = 0; i < n; ++i) {
    OperatorSample s;
    s.t = 1.0 + i * dt;  // a recording need not start at 0
    for (int f = 0; f < 3; ++f) s.set(f, Eigen::Vector3d(0.01 * f, 0.001 * i, 0.1));
    out.push_back(s);
  }
  return out;
}

ReplayOptions stepped(bool loop = false) {
  ReplayOptions o;
  o.clock = ReplayOptions::Clock::kStepped;
  o.loop = loop;
  return o;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CsvReplayDevice, PlaysAWrittenRecordingAtItsTimestampsLatestWins) {
  const auto dir = test::temp_dir("csv_replay");
  const auto file = dir / "rec.csv";
  const auto samples = ramp(5, 0.01);
  write_operator_csv(file, samples, false);
  CsvReplayDevice dev(file, stepped());
  EXPECT_NE(dev.name().find("rec.csv"), std::string::npos);
  OperatorSample s;
  EXPECT_FALSE(dev.poll(s)) << "nothing before start()";
  dev.start();
  ASSERT_TRUE(dev.poll(s));  // playback time 0: the first sample
  EXPECT_DOUBLE_EQ(s.t, 1.0);
  EXPECT_EQ(s.fingers, 0b111);
  EXPECT_FALSE(dev.poll(s)) << "returned once";
  dev.timeline().advance(0.005);
  EXPECT_FALSE(dev.poll(s)) << "the next sample is not due yet";
  dev.timeline().advance(0.021);  // 0.026 s: samples 1 and 2 are due, 2 wins
  ASSERT_TRUE(dev.poll(s));
  EXPECT_DOUBLE_EQ(s.t, 1.02);
  EXPECT_DOUBLE_EQ(s.p_D[1].y(), samples[2].p_D[1].y());
  EXPECT_EQ(dev.timeline().skipped(), 1u);
  EXPECT_FALSE(dev.timeline().finished());
  dev.timeline().set_time(10.0);
  ASSERT_TRUE(dev.poll(s));
  EXPECT_DOUBLE_EQ(s.t, 1.04);
  EXPECT_FALSE(dev.poll(s));
  EXPECT_TRUE(dev.timeline().finished());
  dev.timeline().set_time(0.0);  // never backwards
  EXPECT_FALSE(dev.poll(s));
  EXPECT_TRUE(dev.faults().empty());

  // Feedback is recorded.
  OperatorFeedback fb, got;
  EXPECT_FALSE(dev.last_feedback(got));
  fb.t_s = 1.5;
  fb.set_force(kIndex, Eigen::Vector3d(0.1, 0.2, 0.3));
  fb.set_vibration(kThumb, 9);  // clamped
  dev.send_feedback(fb);
  ASSERT_TRUE(dev.last_feedback(got));
  EXPECT_EQ(dev.feedback_count(), 1u);
  EXPECT_EQ(got.force_N[kIndex], fb.force_N[kIndex]);
  EXPECT_EQ(got.vibration_level[kThumb], kMaxVibrationLevel);
  EXPECT_EQ(got.kinds, kFeedbackForce | kFeedbackVibration);
  EXPECT_EQ(got.fingers, 0b011);
  dev.stop();
  EXPECT_FALSE(dev.poll(s));
  std::filesystem::remove_all(dir);
}

TEST(CsvReplayDevice, LoopKeepsTimesIncreasing) {
  OperatorRecording rec;
  rec.samples = ramp(4, 0.1);
  rec.has_positions = true;
  CsvReplayDevice dev(rec, "loop", stepped(true));
  dev.start();
  double last_t = -1.0;
  int n = 0;
  OperatorSample s;
  for (int k = 0; k < 200; ++k, dev.timeline().advance(0.01))
    if (dev.poll(s)) {
      EXPECT_GT(s.t, last_t);
      last_t = s.t;
      ++n;
    }
  // Period 0.4 s (duration 0.3 + one interval 0.1): samples due at 0, 0.1, …, 1.9 within 1.99 s,
  // each polled on its own (steps of 0.01 s).
  EXPECT_EQ(n, 20);
  EXPECT_EQ(static_cast<int>(dev.timeline().delivered()), n);
  EXPECT_FALSE(dev.timeline().finished());
}

TEST(CsvReplayDevice, RealTimeClockPlaysToTheEnd) {
  OperatorRecording rec;
  rec.samples = ramp(10, 0.1);  // 0.9 s of recording
  ReplayOptions o;
  o.speed = 10.0;  // ≈ 90 ms of wall time
  CsvReplayDevice dev(rec, "rt", o);
  dev.start();
  OperatorSample s;
  double last_t = 0.0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < end && !(last_t >= 1.9 - 1e-12)) {
    if (dev.poll(s)) last_t = s.t;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_DOUBLE_EQ(last_t, rec.samples.back().t);
  EXPECT_TRUE(dev.timeline().finished());
  EXPECT_EQ(dev.timeline().delivered() + dev.timeline().skipped(), 10u);
}

TEST(CsvReplayDevice, BadRecordingsAndOptionsAreRefusedClearly) {
  const auto dir = test::temp_dir("csv_replay_bad");
  const auto file = dir / "bad.csv";
  std::ofstream(file) << "t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_z\n"
                      << "0,0,0,0,0,0,0,0,0,0\n"
                      << "0.1,0,0,0,0,x,0,0,0,0\n";
  const std::string e = error_of([&] { CsvReplayDevice dev(file); });
  EXPECT_NE(e.find("bad.csv:3"), std::string::npos) << e;  // the intent loader's line-numbered error
  EXPECT_NE(e.find("index_y"), std::string::npos) << e;
  OperatorRecording rec;
  rec.samples = ramp(3, 0.1);
  ReplayOptions fast;
  fast.speed = 1000.0;
  EXPECT_NE(error_of([&] { CsvReplayDevice dev(rec, "x", fast); }).find("speed"), std::string::npos);
  OperatorRecording empty;
  EXPECT_NE(error_of([&] { CsvReplayDevice dev(empty, "empty", {}); }).find("no samples"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A real recording: Leap Motion fingertips (mm) from ../shared, converted to the intent CSV format (m)
// the way a recording tool would write it, then replayed sample by sample.
TEST(CsvReplayDevice, PlaysARealLeapRecordingFromShared) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto leap = shared / "reference/hand/leapmotion_leapjs-playback/extracted_csv/grab_tips.csv";
  if (!std::filesystem::exists(leap)) GTEST_SKIP() << leap << " absent";
  std::ifstream in(leap);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) header.push_back(c);
  }
  auto col = [&](const std::string& n) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == n) return i;
    ADD_FAILURE() << "no column " << n;
    return size_t{0};
  };
  const size_t ct = col("t_s");
  const char* leap_names[5] = {"thumb", "index", "middle", "ring", "pinky"};
  std::vector<OperatorSample> samples;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::atof(c.c_str()));
    OperatorSample s;
    s.t = v[ct];
    for (int f = 0; f < 5; ++f) {
      const size_t c = col(std::string(leap_names[f]) + "_tip_x");
      s.set(f, 1e-3 * Eigen::Vector3d(v[c], v[c + 1], v[c + 2]));
    }
    if (!samples.empty() && !(s.t > samples.back().t)) continue;
    samples.push_back(s);
  }
  ASSERT_GT(samples.size(), 100u);
  const auto dir = test::temp_dir("leap_replay");
  write_operator_csv(dir / "grab.csv", samples, false);
  CsvReplayDevice dev(dir / "grab.csv", stepped());
  ASSERT_EQ(dev.recording().samples.size(), samples.size());
  dev.start();
  size_t k = 0;
  OperatorSample s;
  SampleGuard guard;
  int faults = 0;
  const double duration = samples.back().t - samples.front().t;
  for (double e = 0.0; e <= duration + 0.002; e += 0.001, dev.timeline().set_time(e))
    if (dev.poll(s)) {
      ASSERT_LT(k, samples.size());
      EXPECT_DOUBLE_EQ(s.t, samples[k].t);
      EXPECT_DOUBLE_EQ(s.p_D[kIndex].x(), samples[k].p_D[kIndex].x());
      EXPECT_EQ(s.fingers, 0b11111);
      faults += guard.check(s) == SampleFault::kNone ? 0 : 1;
      ++k;
    }
  EXPECT_EQ(k, samples.size()) << "Leap samples are ~8.6 ms apart: at 1 ms steps none is skipped";
  EXPECT_EQ(faults, 0) << "a real hand recording passes the sample guard";
  std::filesystem::remove_all(dir);
}

TEST(SimulatedOperatorDevice, ProducesTheSimulatedStream) {
  const HandModel human = test::bundled("human_hand");
  OperatorProfile p = OperatorProfile::draw(7);
  const std::vector<ControlMode> script = {ControlMode::kBasic, ControlMode::kPinch};
  SimulatedOperatorDevice dev(human, p, script, stepped());
  EXPECT_EQ(dev.labels().size(), 2u);
  EXPECT_NE(dev.name().find("seed 7"), std::string::npos);
  SimulatedOperator reference(human, p, script);
  const std::vector<OperatorSample> expected = reference.generate();
  ASSERT_FALSE(expected.empty());
  dev.start();
  OperatorSample s;
  size_t n = 0;
  double last_t = -INFINITY;
  const double t0 = expected.front().t;
  for (double e = 0.0; e <= reference.duration() + 0.01; e += 0.0005, dev.timeline().set_time(e))
    if (dev.poll(s)) {
      EXPECT_GT(s.t, last_t);
      last_t = s.t;
      EXPECT_TRUE(s.has_glove);
      EXPECT_EQ(s.fingers, 0b11111);
      ++n;
    }
  EXPECT_GT(n, expected.size() / 2);
  EXPECT_EQ(n + dev.timeline().skipped(), expected.size());
  EXPECT_DOUBLE_EQ(last_t, expected.back().t);
  EXPECT_GE(t0, 0.0);
  OperatorFeedback fb;
  fb.set_vibration(kMiddle, 2);
  dev.send_feedback(fb);
  OperatorFeedback got;
  ASSERT_TRUE(dev.last_feedback(got));
  EXPECT_EQ(got.vibration_level[kMiddle], 2);
}

const char* kTactileHeader = "t,a0,a1,finger_1_c0,finger_1_c1,finger_1_c2,finger_1_c3,thumb_c0,thumb_c1,thumb_c2,thumb_c3\n";

TEST(TactileCsvSource, ReadsFramesOfRawCounts) {
  const auto dir = test::temp_dir("tactile_csv");
  const auto file = dir / "tactile.csv";
  std::ofstream(file) << "# a recorded grasp\n"
                      << kTactileHeader << "0.0,10,20,800,801,802,803,700,701,702,703\n"
                      << "\n"
                      << "0.1, 11 ,21,900,901,902,903,0,1,2,1023\n";
  TactileCsvSource src(file);
  ASSERT_EQ(src.fingertip_names(), (std::vector<std::string>{"finger_1", "thumb"}));
  ASSERT_EQ(src.actuator_names(), (std::vector<std::string>{"a0", "a1"}));
  ASSERT_EQ(src.frames().size(), 2u);
  const TactileCsvFrame& f = src.frames()[1];
  EXPECT_EQ(f.line, 5);
  EXPECT_DOUBLE_EQ(f.t_s, 0.1);
  EXPECT_EQ(f.actuators, (std::vector<double>{11, 21}));
  EXPECT_EQ(f.raw[0], (std::array<int, 4>{900, 901, 902, 903}));
  EXPECT_EQ(f.raw[1], (std::array<int, 4>{0, 1, 2, 1023}));
  EXPECT_EQ(src.frame_at(-1.0), -1);
  EXPECT_EQ(src.frame_at(0.05), 0);
  EXPECT_EQ(src.frame_at(5.0), 1);

  // With the robot's names: the order follows the names, unknown columns are refused.
  const std::vector<std::string> tips = {"thumb", "finger_1"}, acts = {"a1", "a0"};
  TactileCsvSource named(file, tips, acts);
  EXPECT_EQ(named.frames()[0].raw[0], (std::array<int, 4>{700, 701, 702, 703}));
  EXPECT_EQ(named.frames()[0].actuators, (std::vector<double>{20, 10}));
  const std::vector<std::string> one_act = {"a0"};
  const std::string e = error_of([&] { TactileCsvSource s(file, tips, one_act); });
  EXPECT_NE(e.find("tactile.csv:2: column 3: unknown column 'a1'"), std::string::npos) << e;
  const std::vector<std::string> missing_tip = {"finger_2"};
  EXPECT_NE(error_of([&] { TactileCsvSource s(file, missing_tip); }).find("missing column 'finger_2_c0'"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(TactileCsvSource, MalformedRowsReportTheirLineNumber) {
  const auto dir = test::temp_dir("tactile_bad");
  struct Case {
    std::string rows;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {"0,1,2,1,2,3,4,5,6,7,8\n0.1,1,2,1,2,3,1024,5,6,7,8\n",
       "bad.csv:3: finger_1_c3 (column 7): '1024' is not a raw count; expected an integer 0..1023"},
      {"0,1,2,1,2,3,4,5,6,7,8\n0.1,1,2,1,2,3,4.5,5,6,7,8\n", "bad.csv:3: finger_1_c3 (column 7): '4.5' is not a raw count"},
      {"0,1,2,1,2,3,4,5,6,7,8\n\n0.1,1,2,1,2,3,4,5,6,7\n", "bad.csv:4: short row: 10 values, expected 11"},
      {"0,1,2,1,2,3,4,5,6,7,8\n0.1,1,abc,1,2,3,4,5,6,7,8\n", "bad.csv:3: a1 (column 3): 'abc' is not a number"},
      {"0.2,1,2,1,2,3,4,5,6,7,8\n0.1,1,2,1,2,3,4,5,6,7,8\n",
       "bad.csv:3: t (column 1): '0.1' is not after the previous row's 0.2 s; expected t to increase"},
      {"0,1,2,1,2,3,-1,5,6,7,8\n", "bad.csv:2: finger_1_c3 (column 7): '-1' is not a raw count"},
      {"", "bad.csv: no samples after the header line"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / "bad.csv") << kTactileHeader << c.rows;
    const std::string e = error_of([&] { TactileCsvSource s(dir / "bad.csv"); });
    EXPECT_NE(e.find(c.needle), std::string::npos) << "got: " << e << "\nexpected: " << c.needle;
  }
  std::ofstream(dir / "bad.csv") << "t,a0,x_c0,x_c1,x_c3\n0,1,2,3,4\n";
  EXPECT_NE(error_of([&] { TactileCsvSource s(dir / "bad.csv"); }).find("missing column 'x_c2'"), std::string::npos);
  std::ofstream(dir / "bad.csv") << "a0,x_c0\n";
  EXPECT_NE(error_of([&] { TactileCsvSource s(dir / "bad.csv"); }).find("bad.csv:1: missing column 't'"), std::string::npos);
  std::ofstream(dir / "bad.csv") << "t,t,x_c0\n";
  EXPECT_NE(error_of([&] { TactileCsvSource s(dir / "bad.csv"); }).find("bad.csv:1: column 2: duplicate column 't'"), std::string::npos);
  EXPECT_NE(error_of([&] { TactileCsvSource s(dir / "absent.csv"); }).find("absent.csv: cannot open"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(OperatorFeedback, SettersMarkFingersAndKinds) {
  OperatorFeedback fb;
  EXPECT_EQ(fb.fingers, 0);
  EXPECT_EQ(fb.force_N[4], Eigen::Vector3d::Zero());
  fb.set_vibration(kPinky, -3);
  EXPECT_EQ(fb.vibration_level[kPinky], 0);
  EXPECT_TRUE(fb.has(kPinky));
  EXPECT_FALSE(fb.has(kThumb));
  EXPECT_EQ(fb.kinds, kFeedbackVibration);
}

}  // namespace
}  // namespace telegrasp
