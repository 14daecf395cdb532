// A simulated operator: the human-hand model performing labelled grasp gestures, sampled the way a
// real operator device samples (seed 001's user study: open → close → hold → open, repeated).
//
// Everything that differs between people and devices is a parameter drawn per operator from a seed:
// hand size (the human-hand model scaled to hand_length), speed (closing/opening durations), amplitude
// (how far the hand closes), per-person posture offsets, timing offsets between thumb, index and middle,
// involuntary co-motion of fingers that should stay (the index following the middle in Ring, as in the
// seed's Basic/Ring confusion), hold-still wiggles, physiological tremor (8–12 Hz), sensor noise, the
// hand's pose in the device workspace (any orientation) and its slow drift, the device's sample rate
// (100 Hz – 1 kHz) with jitter, dropped samples and dropped bursts.
//
// The operator is a deterministic function of its seed: hand_at(t) gives the noise-free hand at any
// time, generate() the sampled stream. Frames: fingertips in the device frame D (m).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/operator/operator_sample.hpp"

namespace telegrasp {

/// Small deterministic generator (splitmix64 seeding a xoshiro256**): the same numbers on every
/// platform and standard library, unlike std::*_distribution.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  double uniform();                      ///< [0, 1)
  double uniform(double lo, double hi);  ///< [lo, hi)
  double normal();                       ///< N(0, 1), Box–Muller
  int integer(int lo, int hi);           ///< [lo, hi]
 private:
  std::array<std::uint64_t, 4> s_{};
  bool have_spare_ = false;
  double spare_ = 0.0;
};

/// Ranges the operator parameters are drawn from (uniformly). The defaults are the held-out
/// evaluation ranges; training_ranges() is the narrower set the classifier was tuned on;
/// stress_ranges() widens how inconsistently a person performs the gestures beyond both.
struct OperatorRanges {
  double hand_length_m[2] = {0.150, 0.230};
  double close_s[2] = {0.35, 1.00};  ///< closing duration
  double open_s[2] = {0.35, 1.00};   ///< opening duration
  double hold_s[2] = {0.40, 1.60};
  double pause_s[2] = {0.30, 1.20};         ///< open hand between grasps
  double amplitude[2] = {0.75, 1.00};       ///< fraction of the full closure reached
  double posture_sd_rad[2] = {0.03, 0.08};  ///< per-person posture offsets (sd)
  double timing_sd_s[2] = {0.00, 0.025};    ///< per-trial start offsets of thumb / index / middle (sd)
  double co_motion[2] = {0.00, 0.25};       ///< involuntary motion of fingers that should stay
  double ring_coupling[2] = {0.15, 0.45};   ///< how far the index follows the middle in Ring (seed 001 §4)
  double wiggle[2] = {0.005, 0.030};        ///< hold-still closure wobble (fraction of closure)
  double tremor_m[2] = {0.00002, 0.00025};  ///< physiological tremor amplitude at the fingertip (m)
  double noise_m[2] = {0.00005, 0.0005};    ///< sensor noise sd per coordinate (m)
  double rate_hz[2] = {100.0, 1000.0};
  double jitter[2] = {0.0, 0.30};      ///< sample period jitter (fraction of the period)
  double drop[2] = {0.0, 0.05};        ///< probability a sample is lost
  double burst_per_s[2] = {0.0, 0.5};  ///< dropped bursts of 10–30 ms, per second
};
OperatorRanges evaluation_ranges();
OperatorRanges training_ranges();
OperatorRanges stress_ranges();

struct OperatorProfile {
  std::uint64_t seed = 0;
  double hand_length_m = 0.19;
  double close_s = 0.6, open_s = 0.6, hold_s = 1.0, pause_s = 0.6;
  double amplitude = 0.9;
  double posture_sd_rad = 0.05;
  double timing_sd_s = 0.015;
  double co_motion = 0.1;
  double ring_coupling = 0.4;
  double wiggle = 0.01;
  double tremor_m = 0.0003, tremor_hz = 10.0;
  double noise_m = 0.0002;
  double rate_hz = 200.0, jitter = 0.1, drop = 0.01, burst_per_s = 0.2;
  Eigen::Matrix3d R_DW = Eigen::Matrix3d::Identity();  ///< hand (wrist) orientation in the device frame
  Eigen::Vector3d p_DW = Eigen::Vector3d::Zero();      ///< m

  static OperatorProfile draw(std::uint64_t seed, const OperatorRanges& ranges = evaluation_ranges());
};

/// One labelled gesture of the script.
struct GestureLabel {
  ControlMode mode = ControlMode::kBasic;
  double t_close = 0.0;   ///< the fingers start closing (s)
  double t_onset = 0.0;   ///< closing speed passes 5 % of its peak (the usual kinematic motion onset)
  double t_closed = 0.0;  ///< closing ends, the hold begins
  double t_open = 0.0;    ///< the fingers start opening
  double t_opened = 0.0;  ///< opening ends
};

class SimulatedOperator {
 public:
  /// human_hand: the bundled human-hand model at its nominal length (it is rescaled to the profile's
  /// hand length internally). script: the gestures to perform in order; the stream starts with the
  /// hand open for one pause and ends with one more pause.
  SimulatedOperator(const HandModel& human_hand, const OperatorProfile& profile, std::span<const ControlMode> script);
  ~SimulatedOperator();
  SimulatedOperator(SimulatedOperator&&) noexcept;

  const OperatorProfile& profile() const { return profile_; }
  const std::vector<GestureLabel>& labels() const { return labels_; }
  double duration() const { return duration_; }

  /// Noise-free glove joint angles (human_hand actuator order, rad) and fingertips in D at time t.
  void hand_at(double t, Eigen::Ref<Eigen::VectorXd> q, std::array<Eigen::Vector3d, kNumOperatorFingers>& p_D);

  /// The sampled stream over [0, duration()]: irregular times, drops, tremor and noise; every sample
  /// has all five fingertips and the glove joints (with 0.01 rad glove noise).
  std::vector<OperatorSample> generate();

  /// A gesture script of n gestures, each mode equally often, shuffled by rng.
  static std::vector<ControlMode> balanced_script(int n, Rng& rng);

 private:
  struct Trial;
  std::unique_ptr<HandModel> hand_;
  std::unique_ptr<KinematicsData> data_;
  OperatorProfile profile_;
  std::vector<Trial> trials_;
  std::vector<GestureLabel> labels_;
  double duration_ = 0.0;
  std::array<Eigen::Vector3d, kNumOperatorFingers> tremor_dir_{};
  std::array<double, kNumOperatorFingers> tremor_phase_{};
  Eigen::VectorXd person_offset_;
  std::array<int, kNumOperatorFingers> tip_index_{};
};

}  // namespace telegrasp
