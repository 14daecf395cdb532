#include "telegrasp/intent/intent_evaluation.hpp"

#include <algorithm>

namespace telegrasp {

double IntentEvaluation::accuracy() const {
  int correct = 0, total = 0;
  for (int i = 0; i < kNumGraspModes; ++i)
    for (int j = 0; j < kNumGraspModes; ++j) {
      total += confusion[static_cast<size_t>(i)][static_cast<size_t>(j)];
      if (i == j) correct += confusion[static_cast<size_t>(i)][static_cast<size_t>(j)];
    }
  return total > 0 ? static_cast<double>(correct) / total : 0.0;
}

double IntentEvaluation::accuracy_of_all() const {
  int correct = 0;
  for (int i = 0; i < kNumGraspModes; ++i) correct += confusion[static_cast<size_t>(i)][static_cast<size_t>(i)];
  return real > 0 ? static_cast<double>(correct) / real : 0.0;
}

double IntentEvaluation::mode_accuracy(ControlMode mode) const {
  const auto& row = confusion[static_cast<size_t>(static_cast<int>(mode) - 1)];
  int total = 0;
  for (int n : row) total += n;
  return total > 0 ? static_cast<double>(row[static_cast<size_t>(static_cast<int>(mode) - 1)]) / total : 0.0;
}

GraspScore score_grasps(const std::vector<IntentEvent>& starts, const std::vector<GestureLabel>& labels, double t_end) {
  GraspScore g;
  g.detected = static_cast<int>(starts.size());
  g.start_of_label.assign(labels.size(), -1);
  std::vector<bool> used(starts.size(), false);
  for (size_t l = 0; l < labels.size(); ++l) {
    const GestureLabel& label = labels[l];
    if (label.t_closed > t_end) continue;
    ++g.scripted;
    for (size_t i = 0; i < starts.size(); ++i)
      if (!used[i] && starts[i].t_decided >= label.t_close - kGraspMatchEarly_s && starts[i].t_decided <= label.t_open) {
        used[i] = true;
        g.start_of_label[l] = static_cast<int>(i);
        ++g.matched;
        g.correct += starts[i].mode == label.mode;
        break;
      }
  }
  g.missed = g.scripted - g.matched;
  g.spurious = g.detected - g.matched;
  return g;
}

IntentEvaluation evaluate_intent(const HandModel& human_hand, const IntentEvaluationOptions& o) {
  IntentEvaluation ev;
  for (int k = 0; k < o.operators; ++k) {
    const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(k);
    Rng rng(seed);
    const std::vector<ControlMode> script = SimulatedOperator::balanced_script(o.gestures_per_operator, rng);
    SimulatedOperator op(human_hand, OperatorProfile::draw(seed, o.ranges), script);
    const std::vector<OperatorSample> samples = op.generate();
    IntentDetector detector(o.intent);
    std::vector<IntentEvent> starts, ends;
    for (const OperatorSample& s : samples) {
      const IntentState& st = detector.update(s);
      if (st.event.kind == IntentEvent::Kind::kGraspStart) starts.push_back(st.event);
      if (st.event.kind == IntentEvent::Kind::kGraspEnd) ends.push_back(st.event);
    }
    const GraspScore score = score_grasps(starts, op.labels());
    std::vector<bool> end_used(ends.size(), false);
    for (size_t l = 0; l < op.labels().size(); ++l) {
      const GestureLabel& label = op.labels()[l];
      ++ev.real;
      const int hit = score.start_of_label[l];
      if (hit < 0) {
        ++ev.missed;
        continue;
      }
      const IntentEvent& e = starts[static_cast<size_t>(hit)];
      ++ev.confusion[static_cast<size_t>(static_cast<int>(label.mode) - 1)][static_cast<size_t>(static_cast<int>(e.mode) - 1)];
      ev.decision_after_start_s.push_back(e.t_decided - e.t);
      ev.decision_after_onset_s.push_back(e.t_decided - label.t_onset);
      ev.start_error_s.push_back(e.t - label.t_close);
      for (size_t i = 0; i < ends.size(); ++i)
        if (!end_used[i] && ends[i].t >= label.t_open - 0.2 && ends[i].t <= label.t_opened + 0.3) {
          end_used[i] = true;
          ++ev.ends_matched;
          ev.end_error_s.push_back(ends[i].t - label.t_open);
          break;
        }
    }
    ev.spurious += score.spurious;
  }
  return ev;
}

}  // namespace telegrasp
