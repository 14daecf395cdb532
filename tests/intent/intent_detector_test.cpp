// Grasp segmentation and mode choice (seed 001 §3): scripted gestures, a still hand, bad samples,
// the simulated-operator evaluation (training and held-out operators) and the real Leap recordings.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "support/test_paths.hpp"
#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/intent/intent_evaluation.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/calibration.hpp"
#include "telegrasp/operator/glove_fk.hpp"
#include "telegrasp/operator/operator_csv.hpp"
#include "telegrasp/operator/simulated_operator.hpp"

namespace telegrasp {
namespace {

struct Detected {
  std::vector<IntentEvent> starts, ends;
};

Detected run(const std::vector<OperatorSample>& samples, const std::optional<OperatorCalibration>& cal = std::nullopt) {
  IntentDetector det({}, cal);
  Detected d;
  for (const auto& s : samples) {
    const IntentState& st = det.update(s);
    if (st.event.kind == IntentEvent::Kind::kGraspStart) d.starts.push_back(st.event);
    if (st.event.kind == IntentEvent::Kind::kGraspEnd) d.ends.push_back(st.event);
  }
  return d;
}

// A clean, deliberate operator: no co-motion, no timing offsets, little noise.
OperatorProfile clean_profile(std::uint64_t seed) {
  OperatorProfile p = OperatorProfile::draw(seed, training_ranges());
  p.co_motion = 0.0;
  p.timing_sd_s = 0.0;
  p.ring_coupling = 0.2;
  p.noise_m = 0.0001;
  p.tremor_m = 0.00005;
  p.drop = 0.0;
  p.burst_per_s = 0.0;
  return p;
}

TEST(IntentDetector, SegmentsAndClassifiesEachModeOfACleanOperator) {
  const HandModel human = test::bundled("human_hand");
  const std::vector<ControlMode> script{ControlMode::kBasic, ControlMode::kPinch,   ControlMode::kScissor, ControlMode::kRing,
                                        ControlMode::kRing,  ControlMode::kScissor, ControlMode::kPinch,   ControlMode::kBasic};
  SimulatedOperator op(human, clean_profile(5), script);
  const Detected d = run(op.generate());
  ASSERT_EQ(d.starts.size(), script.size());
  ASSERT_EQ(d.ends.size(), script.size());
  for (size_t k = 0; k < script.size(); ++k) {
    const GestureLabel& L = op.labels()[k];
    EXPECT_EQ(d.starts[k].mode, L.mode) << "gesture " << k;
    // The start is the zero crossing of dA/dt: within the closing (Ring's triangle first widens).
    EXPECT_GE(d.starts[k].t, L.t_close - 0.1) << k;
    EXPECT_LE(d.starts[k].t, L.t_closed) << k;
    EXPECT_LE(d.starts[k].t_decided, L.t_closed + 0.05) << k;
    // The end: the hand starts opening.
    EXPECT_GE(d.ends[k].t, L.t_open - 0.1) << k;
    EXPECT_LE(d.ends[k].t, L.t_opened) << k;
  }
}

TEST(IntentDetector, AStillHandWithTremorAndWigglesStartsNothing) {
  const HandModel human = test::bundled("human_hand");
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    OperatorProfile p = OperatorProfile::draw(seed);
    p.tremor_m = 0.00025;  // the top of the physiological range
    p.noise_m = 0.0005;
    SimulatedOperator op(human, p, {});
    // No gestures: 0.6 s of open hand. Stretch it by repeating with shifted time.
    std::vector<OperatorSample> s;
    for (int rep = 0; rep < 40; ++rep)
      for (OperatorSample x : op.generate()) {
        x.t += rep * op.duration();
        if (s.empty() || x.t > s.back().t) s.push_back(x);
      }
    const Detected d = run(s);
    EXPECT_TRUE(d.starts.empty()) << "seed " << seed << ": " << d.starts.size() << " spurious grasps in " << s.back().t << " s";
  }
}

TEST(IntentDetector, BadSamplesAreRejectedAndHeldWithoutEvents) {
  const HandModel human = test::bundled("human_hand");
  SimulatedOperator op(human, clean_profile(9), std::vector<ControlMode>{ControlMode::kBasic});
  std::vector<OperatorSample> s = op.generate();
  IntentDetector det;
  int faults = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    OperatorSample x = s[i];
    if (i % 50 == 25) x.p_D[kIndex].x() = NAN;
    if (i % 50 == 30) x.p_D[kThumb] += Eigen::Vector3d(0.3, 0, 0);  // a corrupt frame: 30 cm jump
    if (i % 50 == 35) x.t = s[i - 1].t;                             // time not increasing
    const IntentState before = det.state();
    const IntentState& st = det.update(x);
    if (st.fault != SampleFault::kNone) {
      ++faults;
      EXPECT_EQ(st.event.kind, IntentEvent::Kind::kNone);
      EXPECT_EQ(st.t, before.t);  // state held
      EXPECT_EQ(st.grasping, before.grasping);
    }
    EXPECT_TRUE(std::isfinite(st.area_rate));
    EXPECT_TRUE(std::isfinite(st.closure));
  }
  EXPECT_GE(faults, 3 * static_cast<int>(s.size() / 50) - 3);
  // Missing middle finger and out-of-range positions.
  OperatorSample m = s.back();
  m.t += 1.0;
  m.fingers = 0b011;
  EXPECT_EQ(det.update(m).fault, SampleFault::kMissingFinger);
  m.fingers = 0b111;
  m.p_D[kMiddle] = Eigen::Vector3d(5.0, 0, 0);
  EXPECT_EQ(det.update(m).fault, SampleFault::kOutOfRange);
}

TEST(IntentDetector, AJumpThatStaysIsAcceptedAfterTheRebaseTime) {
  SampleGuard g;
  OperatorSample s;
  for (int f = 0; f < 3; ++f) s.set(f, Eigen::Vector3d(0.1 * f, 0, 0));
  s.t = 0.0;
  ASSERT_EQ(g.check(s), SampleFault::kNone);
  OperatorSample j = s;
  for (int f = 0; f < 3; ++f) j.p_D[static_cast<size_t>(f)] += Eigen::Vector3d(0, 0.4, 0);  // device re-homed
  int accepted_at = -1;
  for (int k = 1; k <= 20; ++k) {
    j.t = 0.01 * k;
    if (g.check(j) == SampleFault::kNone) {
      accepted_at = k;
      break;
    }
  }
  // After 50 ms of samples that agree with each other (the 6th or, by rounding of 0.06 − 0.01, the 7th).
  EXPECT_GE(accepted_at, 6);
  EXPECT_LE(accepted_at, 7);
}

TEST(IntentDetector, ClassifierRulesFollowTheSeedsGestures) {
  const IntentOptions o;
  GestureFeatures f;
  auto mode = [&](double g0, double g1, double g2, double g3) {
    f.relative = {g0, g1, g2, g3};
    return classify_gesture(f, o);
  };
  EXPECT_EQ(mode(0.30, 0.00, 0.30, 0.30), ControlMode::kBasic);     // thumb closes, d1 steady
  EXPECT_EQ(mode(0.30, 0.30, 0.30, 0.30), ControlMode::kPinch);     // d0 and d1 fall
  EXPECT_EQ(mode(0.00, 0.40, -0.02, 0.02), ControlMode::kScissor);  // d1 falls, d0 steady
  EXPECT_EQ(mode(0.20, -0.30, 0.02, 0.40), ControlMode::kRing);     // d3 falls, d2 steady, middle leaves index
  // Pinch needs d0 and d1 both to fall: a thumb moving away with the middle closing is not a pinch.
  EXPECT_NE(mode(-0.05, -0.01, 0.10, 0.30), ControlMode::kPinch);
  EXPECT_NE(mode(0.0, 0.0, 0.0, 0.0), ControlMode::kPinch);
}

TEST(IntentDetector, AGlitchThatPassesTheGuardBarelyMovesTheRanges) {
  const HandModel human = test::bundled("human_hand");
  OperatorProfile p = clean_profile(12);
  p.rate_hz = 100.0;
  p.jitter = 0.0;
  SimulatedOperator op(human, p, std::vector<ControlMode>{ControlMode::kBasic});
  std::vector<OperatorSample> s = op.generate();
  IntentDetector clean, glitched;
  for (const auto& x : s) clean.update(x);
  for (size_t i = 0; i < s.size(); ++i) {
    OperatorSample x = s[i];
    if (i >= 40 && i < 43) x.p_D[kThumb] += Eigen::Vector3d(0.05, 0, 0);  // 5 cm for 3 samples at 100 Hz
    glitched.update(x);
  }
  EXPECT_LT(std::abs(glitched.ranges().d[0].hi - clean.ranges().d[0].hi), 0.008);
  // A calibration is authoritative: the detector does not widen it.
  OperatorCalibration c = typical_calibration();
  c.measured = true;
  IntentDetector calibrated({}, c);
  for (const auto& x : s) calibrated.update(x);
  EXPECT_EQ(calibrated.ranges().d[0].hi, c.d[0].hi);
}

TEST(IntentDetector, OptionsAreValidated) {
  IntentOptions o;
  o.window_s = 0.0;
  EXPECT_THROW(IntentDetector{o}, std::invalid_argument);
  o = {};
  o.start_threshold = NAN;
  EXPECT_THROW(IntentDetector{o}, std::invalid_argument);
}

// ------------------------------------------------------------------ evaluation on simulated operators
TEST(IntentEvaluation, TrainingOperators) {
  const HandModel human = test::bundled("human_hand");
  IntentEvaluationOptions o;
  o.operators = 40;
  o.first_seed = 0;
  o.ranges = training_ranges();
  const IntentEvaluation ev = evaluate_intent(human, o);
  EXPECT_EQ(ev.real, 480);
  EXPECT_GE(ev.accuracy(), 0.97);
  for (ControlMode m : {ControlMode::kBasic, ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing})
    EXPECT_GE(ev.mode_accuracy(m), 0.95) << to_string(m);
  EXPECT_LE(ev.spurious, 0.05 * ev.real);
  EXPECT_LE(ev.missed, 0.06 * ev.real);
}

TEST(IntentEvaluation, HeldOutOperators) {
  // Other seeds and wider ranges (hand size, speed, rate, noise, execution variability) than the
  // classifier was tuned on. The target is ≥ 97 % overall and ≥ 95 % per mode; this guards
  // the figures reached (see the closing note of issue 3), which fall short of it.
  const HandModel human = test::bundled("human_hand");
  IntentEvaluationOptions o;
  o.operators = 60;
  o.first_seed = 1000;
  const IntentEvaluation ev = evaluate_intent(human, o);
  EXPECT_EQ(ev.real, 720);
  EXPECT_GE(ev.accuracy(), 0.92);
  for (ControlMode m : {ControlMode::kBasic, ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing})
    EXPECT_GE(ev.mode_accuracy(m), 0.84) << to_string(m);
  EXPECT_LE(ev.spurious, 0.05 * ev.real);  // the limit
  EXPECT_LE(ev.missed, 0.08 * ev.real);
  EXPECT_GE(ev.ends_matched, ev.detected() - ev.detected() / 20);
  EXPECT_LE(quantile(ev.decision_after_start_s, 0.5), 0.20);
}

// ------------------------------------------------------------------ calibration
TEST(Calibration, FromARecordingRoundTripsAndDrivesTheDetector) {
  const HandModel human = test::bundled("human_hand");
  Rng rng(21);
  SimulatedOperator op(human, OperatorProfile::draw(21), SimulatedOperator::balanced_script(8, rng));
  const std::vector<OperatorSample> s = op.generate();
  const OperatorCalibration c = calibration_from_samples(s, "op21");
  EXPECT_TRUE(c.measured);
  for (int k = 0; k < 4; ++k) EXPECT_LT(c.d[static_cast<size_t>(k)].lo, c.d[static_cast<size_t>(k)].hi);
  EXPECT_GT(c.d[0].hi - c.d[0].lo, 0.05);  // the hand opened and closed
  const auto path = test::temp_dir("calibration") / "op21.yaml";
  save_calibration(c, path);
  const OperatorCalibration r = load_calibration(path);
  EXPECT_EQ(r.operator_name, "op21");
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.d[static_cast<size_t>(k)].lo, c.d[static_cast<size_t>(k)].lo, 1e-6);
    EXPECT_NEAR(r.d[static_cast<size_t>(k)].hi, c.d[static_cast<size_t>(k)].hi, 1e-6);
  }
  for (int f = 0; f < 5; ++f) EXPECT_NEAR(r.rho_open[static_cast<size_t>(f)], c.rho_open[static_cast<size_t>(f)], 1e-6);
  // With its own calibration the detector finds every gesture of the same operator.
  const Detected d = run(s, r);
  EXPECT_EQ(d.starts.size(), op.labels().size());
}

TEST(Calibration, BadFilesNameTheField) {
  const auto dir = test::temp_dir("calibration_bad");
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    const auto p = dir / "c.yaml";
    std::ofstream(p) << text;
    try {
      (void)load_calibration(p);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const CalibrationError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  };
  const std::string ok = "format: telegrasp-calibration/1\nd0: [0.02, 0.1]\nd1: [0.01, 0.05]\nd2: [0.02, 0.1]\nd3: [0.02, 0.12]\n";
  EXPECT_NO_THROW(std::ofstream(dir / "ok.yaml") << ok);
  EXPECT_NO_THROW((void)load_calibration(dir / "ok.yaml"));
  expect_error("format: other/1\n", "format");
  expect_error("format: telegrasp-calibration/1\nd0: [0.02, 0.1]\n", "d1");
  expect_error("format: telegrasp-calibration/1\nd0: [0.1, 0.02]\nd1: [0.01, 0.05]\nd2: [0.02, 0.1]\nd3: [0.02, 0.12]\n", "d0");
  expect_error("format: telegrasp-calibration/1\nd0: [0.02, abc]\nd1: [0.01, 0.05]\nd2: [0.02, 0.1]\nd3: [0.02, 0.12]\n", "d0");
  expect_error(ok + "rho_open: {thumb: -1}\n", "rho_open.thumb");
  expect_error(ok + "rho_open: {toe: 0.05}\n", "toe");
  expect_error("d0: [0.02\n", "YAML");
  // A key given twice or a key that is not a name: which value is meant cannot be known (issue 22).
  expect_error(ok + "d1: [0.01, 0.06]\n", "c.yaml:6: d1: given twice (first at line 3); expected each key once");
  expect_error(ok + "? [a, b]\n: 1\n",
               "c.yaml:6: (top level): a key that is a list; expected a plain name (one of: format, operator, rho_open, d0");
  expect_error(ok + "rho_open: {thumb: 0.05, thumb: 0.06}\n",
               "c.yaml:6: rho_open.thumb: given twice (first at line 6); expected each key once");
  expect_error(ok + "d4: [0.01, 0.06]\n",
               "c.yaml:6: (top level): unknown key 'd4'; expected one of: format, operator, rho_open, d0, d1, d2, d3");
  expect_error("format: telegrasp-calibration/1\nd0: [0.02, .nan]\nd1: [0.01, 0.05]\nd2: [0.02, 0.1]\nd3: [0.02, 0.12]\n", "d0");
  EXPECT_THROW((void)load_calibration(dir / "missing.yaml"), CalibrationError);
  // A recording that never closes the hand cannot calibrate.
  std::vector<OperatorSample> still;
  for (int i = 0; i < 100; ++i) {
    OperatorSample s;
    s.t = 0.01 * i;
    s.set(kThumb, {0, 0, 0});
    s.set(kIndex, {0.1, 0.01, 0});
    s.set(kMiddle, {0.1, -0.01, 0});
    still.push_back(s);
  }
  EXPECT_THROW((void)calibration_from_samples(still, "still"), CalibrationError);
}

// ------------------------------------------------------------------ CSV and the glove path
TEST(OperatorCsv, MalformedInputNamesTheLine) {
  const auto dir = test::temp_dir("csv");
  const std::string header = "t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_z\n";
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    const auto p = dir / "in.csv";
    std::ofstream(p) << text;
    try {
      (void)read_operator_csv(p);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const CsvError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(header + "0,0,0,0,0.1,0,0,0.1,0.02,0\n0.01,0,0,0,0.1,x,0,0.1,0.02,0\n", ":3: column 'index_y': 'x' is not a number");
  expect_error(header + "0,0,0,0,0.1,0,0,0.1,0.02\n", ":2: expected 10 fields");
  expect_error(header + "0.1,0,0,0,0.1,0,0,0.1,0.02,0\n0.1,0,0,0,0.1,0,0,0.1,0.02,0\n", ":3: time 0.1 s is not after 0.1 s (line 2)");
  expect_error("t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z\n0,0,0,0,0,0,0\n", "thumb, index and middle");
  expect_error("t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_q\n", "unknown column 'middle_q'");
  expect_error("t,thumb_x,thumb_y\n", "_x, _y, _z");
  expect_error(header, "no data rows");
  expect_error("", "empty file");
  expect_error(header + "0x10,0,0,0,0.1,0,0,0.1,0.02,0\n", "'0x10' is not a number");  // decimal only
  expect_error(header + "0,inf,0,0,0.1,0,0,0.1,0.02,0\n", "'inf' is not a number");
  expect_error("t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_z,index_mcp\n0,0,0,0,0.1,0,0,0.1,0.02,0,0.1\n",
               "glove columns must be all 20");
  {
    std::ofstream(dir / "bom.csv") << "\xEF\xBB\xBF" << header << "0,0,0,0,0.1,0,0,0.1,0.02,0\n";
    EXPECT_EQ(read_operator_csv(dir / "bom.csv").samples.size(), 1u);
    expect_error("", "empty file");
    try {
      (void)read_operator_csv(dir);
      ADD_FAILURE();
    } catch (const CsvError& e) {
      EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
    }
  }
  // NaN is a dropped device value: read, then rejected by the pipeline (not an error here).
  std::ofstream(dir / "nan.csv") << "# comment\n" << header << "0,0,0,0,0.1,0,0,0.1,0.02,0\n\n0.01,nan,0,0,0.1,0,0,0.1,0.02,0\n";
  const OperatorRecording r = read_operator_csv(dir / "nan.csv");
  ASSERT_EQ(r.samples.size(), 2u);
  EXPECT_TRUE(std::isnan(r.samples[1].p_D[kThumb].x()));
}

TEST(OperatorCsv, GloveOnlyInputGivesTheSameGraspsAsFingertips) {
  const HandModel human = test::bundled("human_hand");
  OperatorProfile p = clean_profile(31);
  p.R_DW.setIdentity();
  p.p_DW.setZero();
  const std::vector<ControlMode> script{ControlMode::kBasic, ControlMode::kPinch, ControlMode::kRing};
  SimulatedOperator op(human, p, script);
  const std::vector<OperatorSample> samples = op.generate();
  const auto dir = test::temp_dir("glove");
  write_operator_csv(dir / "full.csv", samples, true);
  // Rewrite with glove columns only.
  {
    std::ifstream in(dir / "full.csv");
    std::ofstream out(dir / "glove.csv");
    std::string line;
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string cell;
      std::vector<std::string> cells;
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      out << cells[0];
      for (size_t c = 1 + 15; c < cells.size(); ++c) out << ',' << cells[c];
      out << '\n';
    }
  }
  OperatorRecording rec = read_operator_csv(dir / "glove.csv");
  ASSERT_FALSE(rec.has_positions);
  ASSERT_TRUE(rec.has_glove);
  LoadOptions lo;
  lo.hand_length = p.hand_length_m;
  const HandModel scaled = load_robot("human_hand", std::nullopt, lo);
  GloveFk fk(scaled);
  for (auto& s : rec.samples) ASSERT_TRUE(fk.apply(s));
  const Detected a = run(samples), b = run(rec.samples);
  ASSERT_EQ(a.starts.size(), script.size());
  ASSERT_EQ(b.starts.size(), script.size());
  for (size_t k = 0; k < script.size(); ++k) {
    EXPECT_EQ(b.starts[k].mode, script[k]);
    EXPECT_NEAR(b.starts[k].t, a.starts[k].t, 0.1);
  }
}

// ------------------------------------------------------------------ real recordings (Leap Motion)
struct LeapClip {
  std::vector<OperatorSample> samples;
  std::vector<double> t, grab, pinch;
};

LeapClip read_leap(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) head.push_back(c);
  }
  auto col = [&](const std::string& n) {
    for (size_t i = 0; i < head.size(); ++i)
      if (head[i] == n) return i;
    throw std::runtime_error(p.string() + ": no column " + n);
  };
  const size_t ct = col("t_s"), cg = col("grabStrength"), cp = col("pinchStrength");
  const size_t cf[3] = {col("thumb_tip_x"), col("index_tip_x"), col("middle_tip_x")};
  LeapClip clip;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::atof(c.c_str()));
    OperatorSample s;
    s.t = v[ct];
    for (int f = 0; f < 3; ++f) s.set(f, 1e-3 * Eigen::Vector3d(v[cf[f]], v[cf[f] + 1], v[cf[f] + 2]));  // Leap mm → m
    clip.samples.push_back(s);
    clip.t.push_back(v[ct]);
    clip.grab.push_back(v[cg]);
    clip.pinch.push_back(v[cp]);
  }
  return clip;
}

// Times at which a strength signal first rises through `up` and later falls through `down`.
std::vector<std::pair<double, double>> episodes(const LeapClip& c, const std::vector<double>& s, double up, double down) {
  std::vector<std::pair<double, double>> out;
  bool on = false;
  for (size_t i = 0; i < s.size(); ++i) {
    if (!on && s[i] >= up) {
      on = true;
      out.push_back({c.t[i], NAN});
    } else if (on && s[i] <= down) {
      on = false;
      out.back().second = c.t[i];
    }
  }
  return out;
}

TEST(IntentRealData, LeapGrabStartsAndEndsLineUpWithTheRecordedClosingAndOpening) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto path = shared / "reference/hand/leapmotion_leapjs-playback/extracted_csv/grab_tips.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const LeapClip clip = read_leap(path);
  const auto closed = episodes(clip, clip.grab, 0.5, 0.05);  // Leap's own fist estimate
  ASSERT_EQ(closed.size(), 2u);
  const Detected d = run(clip.samples);
  ASSERT_EQ(d.starts.size(), 2u);
  ASSERT_EQ(d.ends.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    // The fingers start closing before Leap's grab strength rises (it lags the motion), and after the
    // previous opening ended; they start opening before the strength has fallen back.
    const double prev_open = k == 0 ? 0.0 : closed[k - 1].second;
    EXPECT_GE(d.starts[k].t, prev_open - 0.05) << k;
    EXPECT_LE(d.starts[k].t, closed[k].first) << k;
    EXPECT_LE(closed[k].first - d.starts[k].t, 0.6) << k;
    EXPECT_LE(d.ends[k].t, closed[k].second) << k;
    EXPECT_GE(d.ends[k].t, closed[k].second - 0.4) << k;
    EXPECT_EQ(d.starts[k].mode, ControlMode::kBasic) << k;  // a fist: all fingers close on the thumb
  }
}

TEST(IntentRealData, LeapPinchIsOneGrasp) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto path = shared / "reference/hand/leapmotion_leapjs-playback/extracted_csv/pinch_tips.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const LeapClip clip = read_leap(path);
  const auto pinched = episodes(clip, clip.pinch, 0.5, 0.1);
  ASSERT_EQ(pinched.size(), 1u);
  const Detected d = run(clip.samples);
  ASSERT_EQ(d.starts.size(), 1u);
  ASSERT_EQ(d.ends.size(), 1u);
  EXPECT_LE(d.starts[0].t, pinched[0].first);
  EXPECT_LE(d.ends[0].t, pinched[0].second);
  EXPECT_GE(d.ends[0].t, pinched[0].second - 0.4);
}

}  // namespace
}  // namespace telegrasp
