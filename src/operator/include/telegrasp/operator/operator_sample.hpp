// One sample of the operator's hand: time-stamped fingertip positions (3-finger haptic master, data
// glove through the human-hand FK, or a tracker), optionally the glove's joint angles.
//
// Frame: the operator device's frame D (any fixed frame; the intent metrics are distances and the
// contact-sphere mapper uses distances from the sphere centre, so neither depends on where the hand is
// or how it is turned). Units: s and m; glove joints in rad in the human-hand model's actuator order.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace telegrasp {

enum OperatorFinger : int { kThumb = 0, kIndex = 1, kMiddle = 2, kRingFinger = 3, kPinky = 4 };
inline constexpr int kNumOperatorFingers = 5;
inline constexpr int kNumGloveJoints = 20;  ///< human_hand actuators: 5 fingers × 4 joints
/// "thumb", "index", "middle", "ring", "pinky" (the CSV column prefixes).
const char* operator_finger_name(int finger);

struct OperatorSample {
  OperatorSample() {
    for (auto& p : p_D) p.setZero();
  }
  double t = 0.0;                                        ///< s, strictly increasing along a stream
  std::array<Eigen::Vector3d, kNumOperatorFingers> p_D;  ///< fingertip positions in D (m)
  std::uint8_t fingers = 0;                              ///< bit f set: p_D[f] is present
  bool has_glove = false;                                ///< glove_q holds joint angles
  std::array<double, kNumGloveJoints> glove_q{};         ///< rad, human_hand actuator order

  bool has(int finger) const { return (fingers >> finger) & 1U; }
  void set(int finger, const Eigen::Vector3d& p) {
    p_D[static_cast<size_t>(finger)] = p;
    fingers = static_cast<std::uint8_t>(fingers | (1U << finger));
  }
};

/// Why a sample was not used (the last valid one is held instead).
enum class SampleFault : int {
  kNone = 0,
  kNonFinite,          ///< NaN or infinity in a used field
  kTimeNotIncreasing,  ///< t ≤ the previous accepted t
  kMissingFinger,      ///< thumb, index or middle absent
  kOutOfRange,         ///< a fingertip farther than max_position_m from D's origin (glove joints far
                       ///< outside the human-hand range are refused earlier, by GloveFk)
  kJump,               ///< a fingertip moved faster than max_speed_m_s since the last accepted sample
};
const char* to_string(SampleFault fault);

/// Rejects NaN, time going backwards, missing fingers, positions far outside any device workspace and
/// jumps faster than a hand moves. A jump that persists (the device re-homed, the tracker re-acquired)
/// is accepted after `rebase_after_s` of consistent samples, so a real relocation never locks the
/// stream. Allocation-free, never throws.
class SampleGuard {
 public:
  struct Options {
    double max_position_m = 2.0;   ///< |p_D| above this is a corrupt frame
    double max_speed_m_s = 6.0;    ///< fastest plausible fingertip speed (human peak ≈ 2–3 m/s)
    double rebase_after_s = 0.05;  ///< a jump that stays put this long is accepted
  };
  SampleGuard() = default;
  explicit SampleGuard(const Options& options) : options_(options) {}

  /// kNone when s may be used; otherwise the reason it must not.
  SampleFault check(const OperatorSample& s);
  void reset() {
    have_last_ = false;
    pending_ = false;
  }

 private:
  Options options_{};
  bool have_last_ = false;
  OperatorSample last_{};
  bool pending_ = false;  // a jump seen; waiting to see whether it stays
  double pending_since_ = 0.0;
  OperatorSample pending_sample_{};
};

}  // namespace telegrasp
