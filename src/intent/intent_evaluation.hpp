// How well the intent detector recognises grasps: runs simulated operators (seeded, labelled) through
// IntentDetector and scores segmentation (missed and spurious grasps, start/end timing) and the mode
// choice (confusion matrix), as reported beside seed 001's Table 2.
//
// Matching: a detected start belongs to the labelled gesture whose [closing start − 50 ms, opening
// start] contains its decision time (each label and detection used once); unmatched detections are
// spurious, unmatched labels missed. A detected end belongs to the matched grasp when it falls within
// [opening start − 0.2 s, opening end + 0.3 s].
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "intent/intent_detector.hpp"
#include "intent/simulated_operator.hpp"

namespace telegrasp {

struct IntentEvaluationOptions {
  int operators = 40;
  std::uint64_t first_seed = 1000;  ///< operators first_seed … first_seed + operators − 1
  int gestures_per_operator = 12;   ///< balanced over the four modes
  OperatorRanges ranges = evaluation_ranges();
  IntentOptions intent{};
};

struct IntentEvaluation {
  std::array<std::array<int, kNumGraspModes>, kNumGraspModes> confusion{};  ///< [true − 1][predicted − 1]
  int real = 0;      ///< labelled gestures
  int missed = 0;    ///< labelled, never detected
  int spurious = 0;  ///< detected, not labelled
  int ends_matched = 0;
  std::vector<double> decision_after_start_s;  ///< t_decided − detected start (the zero crossing)
  std::vector<double> decision_after_onset_s;  ///< t_decided − kinematic onset (5 % of peak speed)
  std::vector<double> start_error_s;           ///< detected start − closing start
  std::vector<double> end_error_s;             ///< detected end − opening start

  int detected() const { return real - missed; }
  double accuracy() const;                     ///< correct modes / detected
  double accuracy_of_all() const;              ///< correct modes / labelled (a missed grasp counts as an error)
  double mode_accuracy(ControlMode mode) const;  ///< row of the confusion matrix
};

IntentEvaluation evaluate_intent(const HandModel& human_hand, const IntentEvaluationOptions& options);

/// q-quantile (0..1) of values (copied and sorted); 0 for none.
double quantile(std::vector<double> values, double q);

}  // namespace telegrasp
