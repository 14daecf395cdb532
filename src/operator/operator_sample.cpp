#include "telegrasp/operator/operator_sample.hpp"

#include <cmath>

namespace telegrasp {

const char* operator_finger_name(int finger) {
  static constexpr const char* kNames[kNumOperatorFingers] = {"thumb", "index", "middle", "ring", "pinky"};
  return finger >= 0 && finger < kNumOperatorFingers ? kNames[finger] : "?";
}

const char* to_string(SampleFault fault) {
  switch (fault) {
    case SampleFault::kNone: return "none";
    case SampleFault::kNonFinite: return "non_finite";
    case SampleFault::kTimeNotIncreasing: return "time_not_increasing";
    case SampleFault::kMissingFinger: return "missing_finger";
    case SampleFault::kOutOfRange: return "out_of_range";
    case SampleFault::kJump: return "jump";
  }
  return "?";
}

namespace {
double max_step(const OperatorSample& a, const OperatorSample& b) {
  double m = 0.0;
  for (int f = 0; f < kNumOperatorFingers; ++f)
    if (a.has(f) && b.has(f)) m = std::max(m, (a.p_D[f] - b.p_D[f]).norm());
  return m;
}
}  // namespace

SampleFault SampleGuard::check(const OperatorSample& s) {
  if (!std::isfinite(s.t)) return SampleFault::kNonFinite;
  for (int f = 0; f < kNumOperatorFingers; ++f) {
    if (!s.has(f)) continue;
    if (!s.p_D[f].allFinite()) return SampleFault::kNonFinite;
    if (s.p_D[f].norm() > options_.max_position_m) return SampleFault::kOutOfRange;
  }
  if (s.has_glove)
    for (double q : s.glove_q)
      if (!std::isfinite(q)) return SampleFault::kNonFinite;
  if (!s.has(kThumb) || !s.has(kIndex) || !s.has(kMiddle)) return SampleFault::kMissingFinger;
  if (have_last_ && !(s.t > last_.t)) return SampleFault::kTimeNotIncreasing;
  if (have_last_) {
    const double dt = s.t - last_.t;
    if (max_step(s, last_) > options_.max_speed_m_s * dt + 1e-3) {
      // A jump: accept it only once the stream has stayed near the new place for rebase_after_s.
      if (pending_ && max_step(s, pending_sample_) <= options_.max_speed_m_s * (s.t - pending_sample_.t) + 1e-3) {
        pending_sample_ = s;
        if (s.t - pending_since_ >= options_.rebase_after_s) {
          pending_ = false;
          last_ = s;
          return SampleFault::kNone;
        }
      } else {
        pending_ = true;
        pending_since_ = s.t;
        pending_sample_ = s;
      }
      return SampleFault::kJump;
    }
  }
  pending_ = false;
  have_last_ = true;
  last_ = s;
  return SampleFault::kNone;
}

}  // namespace telegrasp
