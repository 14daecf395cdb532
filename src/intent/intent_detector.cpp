#include "telegrasp/intent/intent_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace telegrasp {

void IntentOptions::validate() const {
  auto positive = [](double v, const char* field, double max) {
    if (!std::isfinite(v) || v <= 0.0 || v > max)
      throw std::invalid_argument(std::string("intent.") + field + ": expected a value in (0, " + std::to_string(max) + "], got " +
                                  std::to_string(v));
  };
  positive(window_s, "window_s", 1.0);
  positive(start_threshold, "start_threshold", 100.0);
  positive(end_threshold, "end_threshold", 100.0);
  positive(start_hysteresis, "start_hysteresis", 1.0);
  positive(end_hysteresis, "end_hysteresis", 1.0);
  positive(min_open_area, "min_open_area", 1.0);
  positive(decide_fall, "decide_fall", 1.0);
  positive(decide_wait_s, "decide_wait_s", 1.0);
  positive(opening_veto, "opening_veto", 1.0);
  positive(end_signal_rise, "end_signal_rise", 1.0);
  positive(reset_rate, "reset_rate", 100.0);
  positive(min_gesture_fall, "min_gesture_fall", 1.0);
  positive(settle_rate, "settle_rate", 100.0);
  positive(settle_s, "settle_s", 2.0);
  positive(scissor_d0_ratio, "scissor_d0_ratio", 10.0);
  positive(pinch_d1_ratio, "pinch_d1_ratio", 10.0);
  positive(ring_d2_ratio, "ring_d2_ratio", 10.0);
  positive(ring_d1_ratio, "ring_d1_ratio", 10.0);
  positive(guard.max_position_m, "guard.max_position_m", 100.0);
  positive(guard.max_speed_m_s, "guard.max_speed_m_s", 1000.0);
  positive(guard.rebase_after_s, "guard.rebase_after_s", 10.0);
}

ControlMode classify_gesture(const GestureFeatures& f, const IntentOptions& o) {
  // Relative falls: each distance against its own value at the crossing, so the rule does not depend
  // on how wide a range the normalisation has seen (d1's range spans side-by-side to Ring's spread).
  const double g0 = f.relative[0], g1 = f.relative[1], g2 = f.relative[2], g3 = f.relative[3];
  if (g1 > 0.0 && g0 < o.scissor_d0_ratio * g1) return ControlMode::kScissor;
  if (g0 > 0.0 && g1 > 0.0 && g1 >= o.pinch_d1_ratio * g0) return ControlMode::kPinch;
  // Ring: d2 lags d3 (the thumb goes to the middle, the index stays out), or the middle leaves the index.
  if (g3 > 0.0 && (g2 < o.ring_d2_ratio * g3 || -g1 > o.ring_d1_ratio * g3)) return ControlMode::kRing;
  return ControlMode::kBasic;
}

IntentDetector::IntentDetector(const IntentOptions& options, const std::optional<OperatorCalibration>& calibration)
    : options_(options),
      initial_(calibration ? *calibration : typical_calibration()),
      typical_(typical_calibration()),
      guard_(options.guard),
      diff_(options.window_s) {
  options_.validate();
  initial_.validate(calibration ? "calibration '" + initial_.operator_name + "'" : "typical calibration");
  reset();
}

void IntentDetector::reset() {
  ranges_ = initial_;
  guard_.reset();
  diff_.reset();
  state_ = IntentState{};
  have_run_ = false;
  have_base_ = false;
  deciding_ = false;
  armed_ = true;
  settle_since_ = 0.0;
  {
    // Normalised area of the open hand with index and middle side by side: d̂2 = d̂3 = 1 and d1 at
    // the middle of its range's lower third (fingers together but not crossed).
    initial_ref_area_ = heron_area(0.3, 1.0, 1.0);
    ref_area_ = initial_ref_area_;
  }
  seen_any_ = false;
  adapted_ = false;
}

double IntentDetector::norm_d(int k, double x) const {
  const MetricRange& r = ranges_.d[static_cast<size_t>(k)];
  return normalise(x, r.lo, r.hi);
}

// How far an uncalibrated range may widen. d1 grows past the open hand's spread only in gestures
// (Ring's index stays out while the middle closes): letting that set d1's scale would squeeze
// fingers-side-by-side and Scissor into the bottom few percent of it, so d1 stops at its typical top.
// d0, d2, d3 scale with hand size and may double.
double IntentDetector::widen_cap(int k) const {
  const MetricRange& t = typical_.d[static_cast<size_t>(k)];
  return k == 1 ? std::max(t.hi, initial_.d[1].hi) : 2.0 * t.hi;
}

void IntentDetector::adapt_after_grasp() {
  if (!options_.adapt || initial_.measured || adapted_ || !seen_any_) return;
  adapted_ = true;
  for (int k = 0; k < kNumGraspDistances; ++k) {
    MetricRange s = seen_d_[static_cast<size_t>(k)];
    s.hi = std::min(s.hi, widen_cap(k));
    const MetricRange& t = typical_.d[static_cast<size_t>(k)];
    if (s.hi - s.lo >= 0.3 * (t.hi - t.lo) && s.hi > s.lo) ranges_.d[static_cast<size_t>(k)] = s;
  }
}

double IntentDetector::normalised_area(const GraspMetrics& m) const {
  std::array<double, kNumGraspDistances> n{};
  for (int k = 1; k < kNumGraspDistances; ++k) n[static_cast<size_t>(k)] = std::clamp(norm_d(k, m.d[static_cast<size_t>(k)]), 0.0, 1.0);
  return heron_area(n[1], n[2], n[3]);
}

void IntentDetector::widen(const GraspMetrics& smoothed, double dt) {
  // A range follows values beyond it with a 50 ms time constant, so a few-sample tracker glitch that
  // passed the guard moves it by a fraction of the excess, while a real larger hand widens it within
  // a grasp. A calibration is authoritative: without adaptation the ranges stay as loaded.
  const double alpha = 1.0 - std::exp(-std::clamp(dt, 0.0, 0.1) / 0.05);
  for (int k = 0; k < kNumGraspDistances; ++k) {
    const double v = smoothed.d[static_cast<size_t>(k)];
    MetricRange& seen = seen_d_[static_cast<size_t>(k)];
    if (!seen_any_) seen = {v, v};
    seen.lo += alpha * std::min(0.0, v - seen.lo);
    seen.hi += alpha * std::max(0.0, v - seen.hi);
    if (options_.adapt && !initial_.measured) {
      MetricRange& r = ranges_.d[static_cast<size_t>(k)];
      r.lo += alpha * std::min(0.0, v - r.lo);
      r.hi = std::min(r.hi + alpha * std::max(0.0, v - r.hi), widen_cap(k));
    }
  }
  seen_any_ = true;
}

const IntentState& IntentDetector::update(const OperatorSample& s) {
  state_.event = IntentEvent{};
  state_.fault = guard_.check(s);
  if (state_.fault != SampleFault::kNone) return state_;

  if (!diff_.size()) last_t_ = s.t;
  state_.t = s.t;
  state_.metrics = compute_grasp_metrics(s.p_D[kThumb], s.p_D[kIndex], s.p_D[kMiddle]);
  std::array<double, kNumGraspDistances + 1> x{};
  for (int k = 0; k < kNumGraspDistances; ++k) x[static_cast<size_t>(k)] = state_.metrics.d[static_cast<size_t>(k)];
  x[kNumGraspDistances] = normalised_area(state_.metrics);
  diff_.push(s.t, x);
  for (int k = 0; k < kNumGraspDistances; ++k) state_.smoothed.d[static_cast<size_t>(k)] = diff_.value(k);
  state_.smoothed.area = state_.metrics.area;  // real area (m²) for display; the detector uses the normalised one
  state_.ready = diff_.ready();
  if (!state_.ready) return state_;
  widen(state_.smoothed, s.t - last_t_);
  last_t_ = s.t;

  for (int k = 0; k < kNumGraspDistances; ++k)
    state_.d_hat[static_cast<size_t>(k)] = std::clamp(norm_d(k, state_.smoothed.d[static_cast<size_t>(k)]), 0.0, 1.0);
  const double area_n = std::max(0.0, diff_.value(kNumGraspDistances));
  const double slope = diff_.slope(kNumGraspDistances);
  // Rates and falls are in units of the open hand's area: the area when this closing (or, for the
  // end, this grasp) began, floored so that noise on a nearly closed hand cannot pass for motion.
  const double floor = options_.min_open_area;  // fraction of ref_area_

  // The zero crossing that counts is the last one: the run snapshot holds the last sample at which
  // the area was not falling (in Halt) or not rising (in a grasp); a run of the other sign starts there.
  const bool falling = slope < 0.0;
  if (!state_.grasping && !deciding_ && !armed_) {
    // After a grasp ends, Halt watches for a new one only once the hand has finished opening: the
    // area and every distance have been still (|rate| below settle_rate) for settle_s.
    double fastest = std::abs(slope) / ref_area_;
    for (int k = 0; k < kNumGraspDistances; ++k) {
      const MetricRange& r = ranges_.d[static_cast<size_t>(k)];
      fastest = std::max(fastest, std::abs(diff_.slope(k)) / (r.hi - r.lo));
    }
    if (fastest > options_.settle_rate) settle_since_ = s.t;
    if (s.t - settle_since_ >= options_.settle_s) armed_ = true;
    state_.area_rate = slope / ref_area_;
    state_.area_hat = area_n / ref_area_;
    have_run_ = false;
    have_base_ = false;
  } else if (!state_.grasping && !deciding_) {
    if (!falling || !have_run_) {
      have_run_ = true;
      run_t_ = s.t;
      run_smoothed_ = state_.smoothed;
      run_area_ = area_n;
    }
    state_.area_rate = slope / ref_area_;
    state_.area_hat = area_n / ref_area_;
    // Baseline: the largest area since the hand last opened briskly (noise dips do not reset it).
    base_area_ = state_.area_rate > options_.reset_rate || !have_base_ ? area_n : std::max(base_area_, area_n);
    have_base_ = true;
    if (falling && base_area_ >= floor * ref_area_ && -state_.area_rate >= options_.start_threshold &&
        (base_area_ - area_n) / ref_area_ >= options_.start_hysteresis) {
      deciding_ = true;  // a grasp has started; the mode waits until the fingers have said enough
      confirm_t_ = s.t;
    }
  } else if (!state_.grasping) {
    state_.area_rate = slope / ref_area_;
    state_.area_hat = area_n / ref_area_;
  }
  if (deciding_) {
    GestureFeatures& f = state_.features;
    double largest = 0.0;
    for (int k = 0; k < kNumGraspDistances; ++k) {
      const MetricRange& r = ranges_.d[static_cast<size_t>(k)];
      const double span = r.hi - r.lo;
      f.fall[static_cast<size_t>(k)] = (run_smoothed_.d[static_cast<size_t>(k)] - state_.smoothed.d[static_cast<size_t>(k)]) / span;
      f.rate[static_cast<size_t>(k)] = -diff_.slope(k) / span;
      f.relative[static_cast<size_t>(k)] =
          1.0 - state_.smoothed.d[static_cast<size_t>(k)] / std::max(run_smoothed_.d[static_cast<size_t>(k)], 1e-3);
      largest = std::max(largest, std::abs(f.relative[static_cast<size_t>(k)]));
    }
    f.area_fall = (run_area_ - area_n) / ref_area_;
    f.elapsed_s = s.t - run_t_;
    // Opening, not grasping: every thumb distance (d0, d2, d3) grows.
    const double thumb_closing = std::max({f.fall[0], f.fall[2], f.fall[3]});
    const bool timed_out = s.t - confirm_t_ >= options_.decide_wait_s;
    if (thumb_closing < -options_.opening_veto || (timed_out && largest < options_.min_gesture_fall)) {
      // The thumb is moving away from the fingers (the hand is opening), or no finger distance has
      // changed enough to be a gesture: not a grasp.
      deciding_ = false;
      have_run_ = false;
      have_base_ = false;
    } else if (largest >= options_.decide_fall || timed_out) {
      const ControlMode mode = classify_gesture(f, options_);
      state_.grasping = true;
      state_.mode = mode;
      state_.grasp_mode = mode;
      state_.event = {IntentEvent::Kind::kGraspStart, run_t_, s.t, mode};
      have_base_ = false;
      grasp_open_signal_ = run_smoothed_.d[static_cast<size_t>(closing_metric(mode))];
      grasp_min_signal_ = state_.smoothed.d[static_cast<size_t>(closing_metric(mode))];
      // The open-hand area scale follows the areas grasps start from (slowly, bounded).
      ref_area_ = std::clamp(0.7 * ref_area_ + 0.3 * run_area_, 0.5 * initial_ref_area_, 3.0 * initial_ref_area_);
      deciding_ = false;
      have_run_ = false;
    }
  } else if (state_.grasping) {
    if (slope <= 0.0 || !have_run_) {
      have_run_ = true;
      run_t_ = s.t;
      run_area_ = area_n;
      run_smoothed_ = state_.smoothed;
    }
    const double depth = ref_area_;
    state_.area_rate = slope / depth;
    state_.area_hat = area_n / ref_area_;
    // Baseline: the least area since the hand last closed briskly.
    base_area_ = state_.area_rate < -options_.reset_rate || !have_base_ ? area_n : std::min(base_area_, area_n);
    have_base_ = true;
    // The hand opens in the mode's own signal too (d0, d1 or d3 grows): a grasp is not ended by the
    // area bulging while the fingers are still closing (Ring's triangle can widen mid-closing).
    const int km = closing_metric(state_.grasp_mode);
    const double dk = state_.smoothed.d[static_cast<size_t>(km)];
    grasp_min_signal_ = std::min(grasp_min_signal_, dk);
    const MetricRange& rk = ranges_.d[static_cast<size_t>(km)];
    const double signal_depth = std::max(grasp_open_signal_ - grasp_min_signal_, 0.05 * (rk.hi - rk.lo));
    const double opened_k = (dk - grasp_min_signal_) / signal_depth;
    if (slope > 0.0 && state_.area_rate >= options_.end_threshold && (area_n - base_area_) / depth >= options_.end_hysteresis &&
        diff_.slope(km) > 0.0 && opened_k >= options_.end_signal_rise) {
      state_.event = {IntentEvent::Kind::kGraspEnd, run_t_, s.t, state_.grasp_mode};
      state_.grasping = false;
      state_.mode = ControlMode::kHalt;
      have_run_ = false;
      have_base_ = false;
      armed_ = false;
      settle_since_ = s.t;
      adapt_after_grasp();
    }
  }
  const int k = closing_metric(state_.grasp_mode);
  state_.closure = std::clamp(1.0 - state_.d_hat[static_cast<size_t>(k)], 0.0, 1.0);
  return state_;
}

}  // namespace telegrasp
