// The regression suite's runner: the corpus (ordered mode pairs from ready and closed, simulated sessions through the teleoperation
// pipeline) and its metrics. (see telegrasp/regress/regress.hpp and docs/regress.md).
#include "telegrasp/regress/regress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/intent/intent_evaluation.hpp"
#include "telegrasp/mapping/mapper.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/simulated_operator.hpp"
#include "telegrasp/pipeline/teleop_pipeline.hpp"
#include "telegrasp/planning/mode_roadmap.hpp"
#include "telegrasp/planning/supervisor.hpp"
#include "telegrasp/planning/transition_planner.hpp"

#include "regress_support.hpp"

namespace telegrasp {

using namespace regress_detail;

// ---- the runner ----

struct RegressRunner::Hand {
  std::string name;
  std::shared_ptr<const HandModel> model;
  std::unique_ptr<AllowedCollisions> acm;
  std::unique_ptr<TransitionPlanner> planner;
  std::unique_ptr<ModeRoadmap> roadmap;
  // The re-checks' checker: its own instance (the planner owns one), though answers depend only on the
  // configuration, never on what was asked before; its link_clearances give the per-link metrics.
  std::unique_ptr<CollisionChecker> verify;
  double load_s = 0.0, setup_s = 0.0;
  bool ready = false;
};

RegressRunner::RegressRunner(const RegressOptions& options) : options_(options) {
  if (options_.dense_samples < 100)
    throw RegressInputError("dense_samples: expected at least 100, got " + std::to_string(options_.dense_samples));
  if (options_.session_seeds < 0 || options_.session_seeds > 1000)
    throw RegressInputError("--seeds: expected 0..1000, got " + std::to_string(options_.session_seeds));
  if (options_.session_gestures < 1 || options_.session_gestures > 100)
    throw RegressInputError("session_gestures: expected 1..100, got " + std::to_string(options_.session_gestures));
  if (!(options_.margin_m >= 0.0 && options_.margin_m <= 0.1)) throw RegressInputError("margin: expected 0..0.1 m");
}

RegressRunner::~RegressRunner() = default;

json RegressRunner::options_json() const {
  return json{{"session_gestures", options_.session_gestures}, {"margin_m", options_.margin_m}, {"dense_samples", options_.dense_samples}};
}

void RegressRunner::load_hands() {
  if (loaded_) return;
  const fs::path dir = options_.robots_dir ? *options_.robots_dir : bundled_robots_dir();
  std::set<std::string> seen;
  for (const std::string& r : options_.robots) {
    const auto t0 = Clock::now();
    auto h = std::make_unique<Hand>();
    const fs::path bundled = dir / r / "actuation.yaml";
    if (r.find('/') == std::string::npos && fs::exists(bundled)) h->model = std::make_shared<const HandModel>(load_hand(bundled));
    else h->model = std::make_shared<const HandModel>(load_robot(r, std::nullopt));
    h->name = h->model->name;
    h->load_s = seconds_since(t0);
    if (!seen.insert(h->name).second) continue;  // the same hand given twice
    if (h->model->modes.empty()) throw RegressInputError("--robot " + r + ": the hand declares no modes (nothing to regress)");
    hands_.push_back(std::move(h));
  }
  for (size_t hi = 0; hi < hands_.size(); ++hi) {
    const Hand& h = *hands_[hi];
    const HandModel& m = (*h.model);
    auto add = [&](RegressCase c) {
      c.index = static_cast<int>(corpus_.size());
      c.hand = h.name;
      c.hand_index = static_cast<int>(hi);
      corpus_.push_back(std::move(c));
    };
    if (options_.pairs)
      for (size_t a = 0; a < m.modes.size(); ++a)
        for (const bool closed : {false, true})
          for (size_t b = 0; b < m.modes.size(); ++b) {
            if (a == b && !closed) continue;
            RegressCase c;
            c.part = "pairs";
            c.from_mode = static_cast<int>(a);
            c.to_mode = static_cast<int>(b);
            c.from_closed = closed;
            c.id = "pairs/" + h.name + "/" + m.modes[a].name + (closed ? ".closed" : ".ready") + "->" + m.modes[b].name + ".ready";
            add(c);
          }
    for (int k = 1; k <= options_.session_seeds; ++k) {
      RegressCase c;
      c.part = "sessions";
      c.seed = static_cast<std::uint64_t>(k);
      c.id = "sessions/" + h.name + "/seed" + std::to_string(k);
      add(c);
    }
  }
  loaded_ = true;
}

const std::vector<RegressCase>& RegressRunner::corpus() {
  load_hands();
  return corpus_;
}

std::vector<RegressCase> RegressRunner::shard(const ShardSpec& s) {
  std::vector<RegressCase> out;
  for (const RegressCase& c : corpus())
    if (c.index % s.count == s.index) out.push_back(c);
  return out;
}

RegressRunner::Hand& RegressRunner::hand(int index) {
  load_hands();
  Hand& h = *hands_.at(static_cast<size_t>(index));
  if (!h.ready) {
    const auto t0 = Clock::now();
    h.acm = std::make_unique<AllowedCollisions>(compute_allowed_collisions((*h.model)));
    PlanOptions po;
    po.margin_m = options_.margin_m;
    h.planner = std::make_unique<TransitionPlanner>((*h.model), *h.acm, po);
    h.roadmap = std::make_unique<ModeRoadmap>(*h.planner);
    h.verify = std::make_unique<CollisionChecker>((*h.model), *h.acm);
    h.setup_s = h.load_s + seconds_since(t0);
    h.ready = true;
  }
  return h;
}

std::map<std::string, double> RegressRunner::setup_times() const {
  std::map<std::string, double> out;
  for (const auto& h : hands_)
    if (h->ready) out[h->name] = h->setup_s;
  return out;
}

CaseResult RegressRunner::run_pair(Hand& h, const RegressCase& c) {
  CaseResult r;
  const HandModel& m = (*h.model);
  const Eigen::VectorXd from = c.from_closed ? h.roadmap->closed(c.from_mode) : h.roadmap->ready(c.from_mode);
  const Eigen::VectorXd to = h.roadmap->ready(c.to_mode);
  const PlanResult p = h.roadmap->transition(from, to);
  const bool solved = p.status == PlanResult::Status::kSolved;
  r.metrics["status"] = solved ? "solved" : "refused";
  r.detail = p.reason;
  if (!solved) return r;
  const Trajectory& t = p.trajectory;
  double length = 0.0, min_clear = std::numeric_limits<double>::infinity();
  int collisions = 0;
  const int n = options_.dense_samples;
  CollisionChecker& cc = *h.verify;
  // Per link: the smallest distance over the pairs involving it, over the samples (+inf: no tested pair).
  std::vector<double> link_clear(m.links.size(), std::numeric_limits<double>::infinity());
  std::vector<LinkClearance> per_link;
  auto sample = [&](const Eigen::VectorXd& a) {
    cc.set_configuration(a);
    const CollisionQuery q = cc.query(0.0);
    min_clear = std::min(min_clear, q.min_distance_m);
    collisions += q.collision || q.min_distance_m <= 0.0;
    cc.link_clearances(per_link);
    for (size_t l = 0; l < per_link.size(); ++l) link_clear[l] = std::min(link_clear[l], per_link[l].min_distance_m);
  };
  Eigen::VectorXd a(m.num_actuators());
  for (size_t k = 0; k + 1 < t.waypoints.size(); ++k) {
    const Eigen::VectorXd& w0 = t.waypoints[k];
    const Eigen::VectorXd& w1 = t.waypoints[k + 1];
    length += normalised_distance(m, w0, w1);
    for (int j = 0; j <= n; ++j) {
      if (k > 0 && j == 0) continue;  // the previous segment's last sample
      a = w0 + (w1 - w0) * (static_cast<double>(j) / n);
      sample(a);
    }
  }
  if (t.waypoints.size() == 1) sample(t.waypoints[0]);  // start = goal
  for (size_t l = 0; l < link_clear.size(); ++l)
    if (std::isfinite(link_clear[l])) r.metrics["link_clearance_m." + m.links[l].name] = link_clear[l];
  r.metrics["duration_s"] = t.duration();
  r.metrics["path_length"] = length;
  r.metrics["min_clearance_m"] = std::isfinite(min_clear) ? min_clear : 0.0;
  r.metrics["waypoints"] = static_cast<int>(t.waypoints.size());
  r.metrics["dense_collisions"] = collisions;
  r.metrics["margin_m"] = options_.margin_m;
  return r;
}

CaseResult RegressRunner::run_session(Hand& h, const RegressCase& c) {
  CaseResult r;
  const HandModel& m = (*h.model);
  if (!human_) {
    const fs::path dir = options_.robots_dir ? *options_.robots_dir : bundled_robots_dir();
    const fs::path p = dir / "human_hand" / "actuation.yaml";
    human_ = std::make_unique<HandModel>(fs::exists(p) ? load_hand(p) : load_robot("human_hand", std::nullopt));
  }
  const HandModel& human = *human_;
  const OperatorProfile profile = OperatorProfile::draw(c.seed);
  Rng rng(c.seed);
  const std::vector<ControlMode> script = SimulatedOperator::balanced_script(options_.session_gestures, rng);
  SimulatedOperator op(human, profile, script);
  const std::vector<OperatorSample> samples = op.generate();
  if (samples.empty()) throw std::runtime_error("the simulated operator produced no samples");

  // The teleoperation pipeline `telegrasp run` ticks (here without a hand to watch or feedback). It
  // builds its own planner and roadmap; repeatability does not rest on that: collision answers depend
  // only on the configuration, never on the cases checked before in this process.
  PipelineOptions po;
  po.supervisor.margin_m = options_.margin_m;
  po.watch_hand = false;
  // No stale-input watchdog: the session's tail (kSessionTail_s after the last sample) lets the hand
  // settle, as before the pipeline; `run` freezes on stale input, a recording has no live operator.
  po.stale_input_s = std::numeric_limits<double>::infinity();
  TeleopPipeline pipeline(h.model, *h.acm, po);
  const int basic = pipeline.mapper().hand_mode(ControlMode::kBasic);
  const double t0 = samples.front().t;
  if (!pipeline.reset(pipeline.roadmap()->ready(basic), t0))
    throw std::runtime_error("the supervisor refused to start at mode " + m.modes[static_cast<size_t>(basic)].name +
                             "'s ready configuration");
  std::vector<IntentEvent> detected;
  CollisionChecker& cc = *h.verify;
  Eigen::VectorXd prev = pipeline.command();
  double min_clear = std::numeric_limits<double>::infinity(), max_ratio = 0.0;
  int planned = 0, refused = 0, collisions = 0, margin_violations = 0;
  long ticks = 0;
  size_t next = 0;
  double t_prev = t0;
  const double t_end = samples.back().t + kSessionTail_s;
  for (long k = 1;; ++k) {
    const double t = t0 + static_cast<double>(k) * kTick_s;
    if (t > t_end) break;
    const size_t first = next;
    while (next < samples.size() && samples[next].t <= t) ++next;
    PipelineInput in;
    in.t = t;
    in.samples = std::span<const OperatorSample>(samples.data() + first, next - first);
    const PipelineStep& out = pipeline.step(in);
    for (int e = 0; e < out.num_intent_events; ++e)
      if (out.intent_events[static_cast<size_t>(e)].kind == IntentEvent::Kind::kGraspStart)
        detected.push_back(out.intent_events[static_cast<size_t>(e)]);
    ++ticks;
    planned += out.planned && !out.plan_failed;
    refused += out.plan_failed;
    const Eigen::VectorXd& cmd = pipeline.command();
    const double dt = t - t_prev;
    for (int i = 0; i < m.num_actuators(); ++i) {
      const double limit = m.actuators[static_cast<size_t>(i)].max_speed * dt;
      if (limit > 0.0) max_ratio = std::max(max_ratio, std::abs(cmd[i] - prev[i]) / limit);
    }
    cc.set_configuration(cmd);
    const CollisionQuery q = cc.query(0.0);
    min_clear = std::min(min_clear, q.min_distance_m);
    collisions += q.collision || q.min_distance_m <= 0.0;
    margin_violations += q.min_distance_m < options_.margin_m - kMarginSlack_m;
    prev = cmd;
    t_prev = t;
  }
  // Detected grasps against the script: the rule `telegrasp run` and intent-eval use (score_grasps).
  const std::vector<GestureLabel>& labels = op.labels();
  const GraspScore score = score_grasps(detected, labels);
  const int matched = score.matched, correct = score.correct;
  r.metrics["grasps_detected"] = static_cast<int>(detected.size());
  r.metrics["grasps_matched"] = matched;
  r.metrics["modes_correct"] = correct;
  r.metrics["grasps_spurious"] = static_cast<int>(detected.size()) - matched;
  r.metrics["grasps_missed"] = static_cast<int>(labels.size()) - matched;
  r.metrics["transitions_planned"] = planned;
  r.metrics["transitions_refused"] = refused;
  r.metrics["min_clearance_m"] = std::isfinite(min_clear) ? min_clear : 0.0;
  r.metrics["max_step_ratio"] = max_ratio;
  r.metrics["collisions"] = collisions;
  r.metrics["margin_violations"] = margin_violations;
  r.detail =
      std::to_string(labels.size()) + " gestures, " + std::to_string(samples.size()) + " samples, " + std::to_string(ticks) + " ticks";
  return r;
}

CaseResult RegressRunner::run_case(const RegressCase& c) {
  CaseResult r;
  try {
    Hand& h = hand(c.hand_index);  // set-up outside the case's time
    const auto t0 = Clock::now();
    r = c.part == "pairs" ? run_pair(h, c) : run_session(h, c);
    r.time_s = seconds_since(t0);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.id = c.id;
  r.hand = c.hand;
  r.part = c.part;
  r.index = c.index;
  return r;
}

RegressReport RegressRunner::run(const ShardSpec& s, const json* golden) {
  const auto t0 = Clock::now();
  RegressReport rep;
  rep.shard = s;
  rep.corpus_size = static_cast<int>(corpus().size());
  rep.options = options_json();
  for (const RegressCase& c : shard(s)) {
    CaseResult r = run_case(c);
    if (golden) compare(r, golden_case(*golden, r.id));
    else r.failures = check_invariants(r);
    rep.cases.push_back(std::move(r));
  }
  rep.setup_time_s = setup_times();
  rep.wall_time_s = seconds_since(t0);
  return rep;
}

}  // namespace telegrasp
