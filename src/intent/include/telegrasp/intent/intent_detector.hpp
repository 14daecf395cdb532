// Grasp intent detection (seed 001 §3.1–3.2): segmentation of the operator's grasps from the area of
// the thumb–index–middle triangle, and the choice of control mode at grasp start.
//
// Per sample (allocation-free, never throws; docs/intent.md has the derivations and measurements):
//  1. Reject bad samples (SampleGuard: NaN, time going backwards, corrupt positions, jumps); the state
//     of the last good sample is held and the fault reported.
//  2. Distances d0..d3 (eq. 1, p_c the midpoint of index and middle) through a 100 ms line-fit
//     low-pass differentiator (LineFitDifferentiator: exact time stamps, so jitter and dropped samples
//     change the noise, not the answer).
//  3. Normalisation (eq. 2) with the operator's ranges: from a calibration (as loaded), or from typical
//     hand dimensions that adapt online (each range follows smoothed values beyond it with a 50 ms time
//     constant; after the first complete grasp each range becomes the span seen so far if that span is
//     ≥ 30 % of the typical one).
//  4. The area A is Heron's formula (eq. 3) on the normalised distances d̂1, d̂2, d̂3 (clamped to [0, 1]),
//     the reading under which the seed's threshold "0.4" is in normalised units. (On metric distances
//     the triangle first grows in a Ring gesture, since the index stays out while the middle leaves
//     it; on normalised ones it falls.) Rates and hysteresis are in units of the operator's open-hand
//     area Â_open (initially the area of d̂ = (0.3, 1, 1), then following the areas grasps start from).
//  5. Segmentation: in Halt, a grasp starts at the last zero crossing of dA/dt going negative, once
//     −dÂ/dt ≥ start_threshold (0.4 /s) and Â has fallen start_hysteresis below its largest value since
//     the hand last opened briskly. It ends at the last zero crossing going positive once
//     dÂ/dt ≥ end_threshold, Â has risen end_hysteresis above its least value since the hand last closed
//     briskly, and the mode's own closing distance (d0, d1 or d3) has reopened end_signal_rise of its
//     depth. After an end, Halt re-arms only when the hand has stopped opening (every rate below
//     settle_rate for settle_s): these hystereses are what keep a still hand's wiggles, and the bulges
//     of the normalised triangle while a hand opens, from ending or starting grasps.
//  6. The mode, from the finger motion between the crossing and the decision (classify_gesture on the
//     relative fall of each distance), decided once some distance has fallen by decide_fall or
//     decide_wait_s after the start was confirmed; a "start" whose thumb distances all grow (opening)
//     or whose fingers hardly moved is dropped.
#pragma once

#include <array>
#include <optional>

#include "telegrasp/intent/line_fit_differentiator.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/operator/calibration.hpp"
#include "telegrasp/operator/grasp_metrics.hpp"
#include "telegrasp/operator/operator_sample.hpp"

namespace telegrasp {

struct IntentOptions {
  double window_s = 0.1;  ///< differentiator window (s), seed 001: 100 ms
  // Â is the normalised-distance triangle area in units of the operator's open-hand area.
  double start_threshold = 0.4;    ///< −dÂ/dt (1/s) that confirms a start (seed 001: 0.4)
  double end_threshold = 0.4;      ///< +dÂ/dt (1/s) that confirms an end
  double start_hysteresis = 0.05;  ///< fall of Â below its baseline (largest since the hand last opened) for a start
  double end_hysteresis = 0.15;    ///< rise of Â above its baseline (least since the hand last closed) for an end
  double end_signal_rise = 0.10;   ///< and the mode's closing distance (d0/d1/d3) must have reopened this
                                   ///< fraction of the way from its least value back to its value at the start
  double reset_rate = 0.3;         ///< |dÂ/dt| (1/s) in the opposite direction that resets the hysteresis baseline
  double min_open_area = 0.3;      ///< a grasp cannot start from an area below this × the open-hand area
  double decide_fall = 0.20;       ///< the mode is chosen once some distance has fallen by this fraction …
  double decide_wait_s = 0.15;     ///< … or this long after the start was confirmed, whichever comes first
  double settle_rate = 0.5;        ///< after an end, Halt re-arms once every normalised rate is below this (1/s) …
  double settle_s = 0.08;          ///< … for this long (the hand has finished opening)
  double min_gesture_fall = 0.04;  ///< at the deadline, a start whose largest distance fall is below this is noise
  double opening_veto = 0.03;      ///< d0, d2 and d3 all growing by this much (normalised) means the thumb is
                                   ///< moving away from both fingers: the hand is opening, not grasping
  bool adapt = true;               ///< without a calibration, widen the typical ranges to the values observed
  // Gesture classifier (classify_gesture); tuned on training operators, see tests/intent.
  // Ratios of relative falls (GestureFeatures::relative).
  double scissor_d0_ratio = 0.30;  ///< Scissor when d1 falls and d0 falls less than this × d1's fall
  double pinch_d1_ratio = 0.80;    ///< Pinch when d1 falls at least this × d0's fall
  double ring_d2_ratio = 0.60;     ///< Ring when d2 falls less than this × d3's fall …
  double ring_d1_ratio = 1.00;     ///< … or d1 grows by more than this × d3's fall
  SampleGuard::Options guard{};

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// What the operator's fingers did between the zero crossing and the decision.
struct GestureFeatures {
  std::array<double, kNumGraspDistances> fall{};      ///< normalised fall of d0..d3 (positive = closing)
  std::array<double, kNumGraspDistances> rate{};      ///< −dd̂_k/dt at the decision (1/s)
  std::array<double, kNumGraspDistances> relative{};  ///< fall of d_k as a fraction of its value at the crossing
  double area_fall = 0.0;                             ///< normalised fall of A
  double elapsed_s = 0.0;                             ///< decision time − crossing time
};

/// The mode rules of seed 001 §3.2 on the falls of the distances:
///   Scissor: d1 falls, d0 steady;  Pinch: d0 and d1 fall;  Ring: d3 falls, d2 steady;  else Basic.
ControlMode classify_gesture(const GestureFeatures& f, const IntentOptions& options);

struct IntentEvent {
  enum class Kind { kNone, kGraspStart, kGraspEnd };
  Kind kind = Kind::kNone;
  double t = 0.0;                         ///< the zero crossing of dA/dt that began the start or end (s)
  double t_decided = 0.0;                 ///< the sample at which it was confirmed (s)
  ControlMode mode = ControlMode::kHalt;  ///< the grasp's mode
};

struct IntentState {
  double t = 0.0;
  bool grasping = false;
  ControlMode mode = ControlMode::kHalt;           ///< kHalt between grasps
  ControlMode grasp_mode = ControlMode::kBasic;    ///< mode of the current or last grasp (mapping follows it)
  GraspMetrics metrics{};                          ///< raw, m / m²
  GraspMetrics smoothed{};                         ///< d: the differentiator's line at the newest sample; area: raw
  std::array<double, kNumGraspDistances> d_hat{};  ///< smoothed and normalised (eq. 2), clamped to [0, 1]
  double area_hat = 0.0;                           ///< Â: Heron on d̂1..d̂3, in units of the open-hand area
  double area_rate = 0.0;                          ///< dÂ/dt (1/s)
  double closure = 0.0;                            ///< 1 − d̂ of grasp_mode's closing distance, clamped to [0, 1]
  bool ready = false;                              ///< the differentiator window has filled
  IntentEvent event{};                             ///< set on the sample that confirms a start or end
  SampleFault fault = SampleFault::kNone;          ///< why this sample was rejected (state held)
  GestureFeatures features{};                      ///< of the last grasp start
};

class IntentDetector {
 public:
  explicit IntentDetector(const IntentOptions& options = {}, const std::optional<OperatorCalibration>& calibration = std::nullopt);

  const IntentState& update(const OperatorSample& sample);
  const IntentState& state() const { return state_; }
  /// Current normalisation ranges (after adaptation).
  const OperatorCalibration& ranges() const { return ranges_; }
  void reset();

 private:
  void adapt_after_grasp();
  void widen(const GraspMetrics& smoothed, double dt);
  double widen_cap(int k) const;
  double norm_d(int k, double x) const;
  double normalised_area(const GraspMetrics& raw) const;

  IntentOptions options_;
  OperatorCalibration initial_;
  OperatorCalibration ranges_;
  OperatorCalibration typical_;
  SampleGuard guard_;
  LineFitDifferentiator<kNumGraspDistances + 1> diff_;
  IntentState state_{};
  bool have_run_ = false;
  bool have_base_ = false;
  bool armed_ = true;  // Halt watches for a start (false while the hand is still opening)
  double settle_since_ = 0.0;
  double base_area_ = 0.0;  // hysteresis baseline (see update())
  bool deciding_ = false;   // start confirmed, mode not yet chosen
  double confirm_t_ = 0.0;
  double run_t_ = 0.0;                                       // the last zero crossing (see update())
  double run_area_ = 0.0;                                    // normalised area there
  double grasp_open_signal_ = 0.0, grasp_min_signal_ = 0.0;  // the mode's closing distance (m)
  double ref_area_ = 0.15;                                   // normalised area of the operator's open hand (the unit of Â)
  double initial_ref_area_ = 0.15;
  GraspMetrics run_smoothed_{};
  // Smoothed extremes seen (for adaptation).
  std::array<MetricRange, kNumGraspDistances> seen_d_{};
  bool seen_any_ = false;
  double last_t_ = 0.0;
  bool adapted_ = false;
};

}  // namespace telegrasp
