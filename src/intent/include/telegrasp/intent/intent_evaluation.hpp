// How well the intent detector recognises grasps: runs simulated operators (seeded, labelled) through
// IntentDetector and scores segmentation (missed and spurious grasps, start/end timing) and the mode
// choice (confusion matrix), as reported beside seed 001's Table 2.
//
// Matching (score_grasps): a detected start belongs to the labelled gesture whose [closing start −
// 50 ms, opening start] contains its decision time (each label and detection used once); unmatched
// detections are spurious, unmatched labels missed. A detected end belongs to the matched grasp when it falls within
// [opening start − 0.2 s, opening end + 0.3 s].
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/operator/simulated_operator.hpp"
#include "telegrasp/util/histogram.hpp"  // quantile

namespace telegrasp {

/// Detected grasp starts against labelled gestures, the one rule every scorer uses (intent-eval,
/// `telegrasp run`'s summary, the regression sessions): labels in order, each takes the first unused
/// start whose decision time t_decided lies in [closing start − 50 ms, opening start]. Labels whose
/// closing ends after t_end (a run stopped early) are not scored; the others unmatched are missed.
struct GraspScore {
  int scripted = 0;                 ///< labels scored (closed by t_end)
  int detected = 0;                 ///< grasp starts given
  int matched = 0;                  ///< labels with a start in their window (any mode)
  int correct = 0;                  ///< of those, in the labelled mode
  int missed = 0;                   ///< scripted − matched
  int spurious = 0;                 ///< starts matching no label
  std::vector<int> start_of_label;  ///< per label: the index of its start, −1 none (or not scored)
  int wrong_mode() const { return matched - correct; }
};
inline constexpr double kGraspMatchEarly_s = 0.05;  ///< a decision this long before the closing starts still counts
GraspScore score_grasps(const std::vector<IntentEvent>& starts, const std::vector<GestureLabel>& labels,
                        double t_end = std::numeric_limits<double>::infinity());

struct IntentEvaluationOptions {
  int operators = 40;
  std::uint64_t first_seed = 1000;  ///< operators first_seed … first_seed + operators − 1
  int gestures_per_operator = 12;   ///< balanced over the four modes
  OperatorRanges ranges = evaluation_ranges();
  IntentOptions intent{};
};

struct IntentEvaluation {
  std::array<std::array<int, kNumGraspModes>, kNumGraspModes> confusion{};  ///< [true − 1][predicted − 1]
  int real = 0;                                                             ///< labelled gestures
  int missed = 0;                                                           ///< labelled, never detected
  int spurious = 0;                                                         ///< detected, not labelled
  int ends_matched = 0;
  std::vector<double> decision_after_start_s;  ///< t_decided − detected start (the zero crossing)
  std::vector<double> decision_after_onset_s;  ///< t_decided − kinematic onset (5 % of peak speed)
  std::vector<double> start_error_s;           ///< detected start − closing start
  std::vector<double> end_error_s;             ///< detected end − opening start

  int detected() const { return real - missed; }
  double accuracy() const;                       ///< correct modes / detected
  double accuracy_of_all() const;                ///< correct modes / labelled (a missed grasp counts as an error)
  double mode_accuracy(ControlMode mode) const;  ///< row of the confusion matrix
};

IntentEvaluation evaluate_intent(const HandModel& human_hand, const IntentEvaluationOptions& options);

}  // namespace telegrasp
