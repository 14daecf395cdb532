#include "telegrasp/planning/mode_roadmap.hpp"
#include "telegrasp/model/random_actuators.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

namespace telegrasp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kClosedRoom = 0.002;   // m beyond the margin at a mode's closed configuration
constexpr int kAdvances = 200;          // conservative-advancement steps per segment while building
constexpr int kQuickAdvances = 60;      // online: a segment that needs more is not worth proving
constexpr int kDirectAdvances = 32;     // online: the straight segment from start to goal
constexpr int kCheapAdvances = 16;      // online first tries (entries, shortcuts): most that pass need few
constexpr double kSampleRoom = 0.0005;  // m beyond the margin around a corridor sample
constexpr double kEscapeRoom = 0.002;   // m beyond the margin an end point is moved out to
}  // namespace

double ModeRoadmap::cost(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  double dt = 0.0;
  for (int i = 0; i < a.size(); ++i) {
    const double v = model_->actuators[static_cast<size_t>(i)].max_speed;
    if (v > 0) dt = std::max(dt, std::abs(b[i] - a[i]) / v);
  }
  return dt + 1e-6;  // a tiny per-segment cost prefers fewer segments among equals
}

int ModeRoadmap::add_node(const Eigen::VectorXd& a, int mode, double closure) {
  nodes_.push_back({a, mode, closure});
  return static_cast<int>(nodes_.size()) - 1;
}

ModeRoadmap::ModeRoadmap(TransitionPlanner& planner, const RoadmapOptions& options)
    : planner_(&planner), model_(planner.model_ptr()), options_(options) {
  const auto t0 = std::chrono::steady_clock::now();
  const HandModel& m = *model_;
  CollisionChecker& cc = planner.checker();
  const double margin = planner.options().margin_m;
  const size_t nm = m.modes.size();
  ready_.resize(nm);
  closed_.resize(nm);
  usable_.assign(nm, 0);
  for (size_t mi = 0; mi < nm; ++mi) {
    const Mode& mode = m.modes[mi];
    Eigen::VectorXd r = mode.ready;
    for (int i = 0; i < r.size(); ++i)
      r[i] = std::clamp(r[i], m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
    ready_[mi] = r;
    closed_[mi] = r;
    if (!cc.valid(r, margin)) continue;  // a mode whose ready pose is not collision-free is not offered
    usable_[mi] = 1;
    // Travel to the first actuator limit along the closing direction.
    double travel = kInf;
    for (int i = 0; i < r.size(); ++i) {
      const double c = mode.closing[i];
      if (std::abs(c) < 1e-12) continue;
      const auto& act = m.actuators[static_cast<size_t>(i)];
      travel = std::min(travel, c > 0 ? (act.max - r[i]) / c : (act.min - r[i]) / c);
    }
    if (!std::isfinite(travel)) travel = 0.0;
    // Bisection for the farthest closure whose segment from ready is safe with room to spare (the
    // closed pose keeps margin + kClosedRoom, so the step check can also prove segments leaving it).
    cc.set_configuration(r);
    const double ready_clearance = cc.query(margin).min_distance_m;
    const double room = margin + std::min(kClosedRoom, 0.5 * std::max(0.0, ready_clearance - margin));
    double lo = 0.0, hi = 1.0;
    if (cc.check_step(r, r + travel * mode.closing, room, kAdvances).safe) lo = 1.0;
    else
      for (int it = 0; it < 12; ++it) {
        const double mid = 0.5 * (lo + hi);
        (cc.check_step(r, r + mid * travel * mode.closing, room, kAdvances).safe ? lo : hi) = mid;
      }
    closed_[mi] = r + lo * travel * mode.closing;
    add_node(r, static_cast<int>(mi), 0.0);
    if (lo > 0.0)
      for (double f : {1.0 / 3.0, 2.0 / 3.0, 1.0}) add_node(r + f * lo * travel * mode.closing, static_cast<int>(mi), f);
  }
  mode_nodes_ = static_cast<int>(nodes_.size());
  // Corridor samples with room around them.
  std::mt19937_64 rng(options.seed);
  Eigen::VectorXd sample(m.num_actuators());
  for (int tries = 0; tries < 40 * options.samples && static_cast<int>(nodes_.size()) - mode_nodes_ < options.samples; ++tries) {
    sample = random_actuators(m, rng);
    if (cc.valid(sample, margin + kSampleRoom)) add_node(sample, -1, 0.0);
  }
  connect_all();
  // Join modes whose ready configurations are not connected, with OMPL paths.
  for (size_t a = 0; a < nm; ++a)
    for (size_t b = a + 1; b < nm; ++b) {
      if (!usable_[a] || !usable_[b]) continue;
      int ia = -1, ib = -1;
      for (size_t k = 0; k < nodes_.size(); ++k) {
        if (nodes_[k].mode == static_cast<int>(a) && nodes_[k].closure == 0.0) ia = static_cast<int>(k);
        if (nodes_[k].mode == static_cast<int>(b) && nodes_[k].closure == 0.0) ib = static_cast<int>(k);
      }
      if (ia < 0 || ib < 0 || std::isfinite(dist_[static_cast<size_t>(ia) * nodes_.size() + static_cast<size_t>(ib)])) continue;
      const PlanResult p = planner.plan(ready_[a], ready_[b]);
      if (p.status != PlanResult::Status::kSolved) continue;
      for (size_t k = 1; k + 1 < p.trajectory.waypoints.size(); ++k) add_node(p.trajectory.waypoints[k], -1, 0.0);
      connect_all();
    }
  // Ends closer than this get room before planning: 1 mm beyond the margin, or half the roadmap's
  // median room when the hand's fingers sit closer than that anyway (the SVH's do side by side).
  std::vector<double> room;
  for (const Node& node : nodes_) {
    cc.set_configuration(node.a);
    room.push_back(cc.query(margin).min_distance_m - margin);
  }
  std::sort(room.begin(), room.end());
  const double median = room.empty() ? 0.0 : room[room.size() / 2];
  escape_below_ = margin + std::min(0.001, 0.5 * std::max(0.0, median));
  build_time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ModeRoadmap::connect_all() {
  CollisionChecker& cc = planner_->checker();
  const double margin = planner_->options().margin_m;
  const size_t n = nodes_.size();
  std::vector<double> w(n * n, kInf);
  edges_ = 0;
  auto try_edge = [&](size_t i, size_t j) {
    if (i == j || std::isfinite(w[i * n + j])) return;
    if (cc.check_step(nodes_[i].a, nodes_[j].a, margin, kAdvances).safe) {
      w[i * n + j] = w[j * n + i] = cost(nodes_[i].a, nodes_[j].a);
      ++edges_;
    }
  };
  for (size_t i = 0; i < n; ++i) w[i * n + i] = 0.0;
  const size_t modes = static_cast<size_t>(mode_nodes_);
  for (size_t i = 0; i < std::min(modes, n); ++i)
    for (size_t j = i + 1; j < std::min(modes, n); ++j) try_edge(i, j);
  // Samples (and OMPL corridor waypoints): their nearest nodes only.
  std::vector<std::pair<double, size_t>> near;
  for (size_t i = modes; i < n; ++i) {
    near.clear();
    for (size_t j = 0; j < n; ++j)
      if (j != i) near.push_back({cost(nodes_[i].a, nodes_[j].a), j});
    const size_t k = std::min(near.size(), static_cast<size_t>(std::max(1, options_.neighbours)));
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
    for (size_t q = 0; q < k; ++q) try_edge(i, near[q].second);
  }
  dist_ = w;
  next_.assign(n * n, -1);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      if (std::isfinite(w[i * n + j])) next_[i * n + j] = static_cast<int>(j);
  shortest_paths();
}

void ModeRoadmap::shortest_paths() {
  const size_t n = nodes_.size();
  for (size_t k = 0; k < n; ++k)
    for (size_t i = 0; i < n; ++i) {
      const double dik = dist_[i * n + k];
      if (!std::isfinite(dik)) continue;
      for (size_t j = 0; j < n; ++j) {
        const double d = dik + dist_[k * n + j];
        if (d < dist_[i * n + j]) {
          dist_[i * n + j] = d;
          next_[i * n + j] = next_[i * n + k];
        }
      }
    }
}

// From a configuration within kEscapeRoom of the margin, a few short proven steps up the gradient of
// the clearance (forward differences in normalised actuator space), so that the long segments that
// follow start with room: conservative advancement from near contact needs many tiny advances.
void ModeRoadmap::escape(const Eigen::VectorXd& start, std::vector<Eigen::VectorXd>& out, int& checks) {
  CollisionChecker& cc = planner_->checker();
  const HandModel& m = *model_;
  const double margin = planner_->options().margin_m;
  out.clear();
  out.push_back(start);
  Eigen::VectorXd q = start, g(q.size()), trial(q.size());
  for (int it = 0; it < 4; ++it) {
    cc.set_configuration(q);
    const double d0 = cc.query(margin).min_distance_m;
    if (d0 >= margin + kEscapeRoom) return;
    for (int i = 0; i < q.size(); ++i) {
      const auto& act = m.actuators[static_cast<size_t>(i)];
      const double h = 0.002 * (act.max - act.min);
      trial = q;
      trial[i] = q[i] + h <= act.max ? q[i] + h : q[i] - h;
      cc.set_configuration(trial);
      g[i] = (cc.query(margin).min_distance_m - d0) / (trial[i] - q[i]) * (act.max - act.min);  // per normalised unit
    }
    if (!(g.norm() > 1e-9)) return;
    g.normalize();
    bool moved = false;
    for (double len : {0.04, 0.02, 0.01}) {
      for (int i = 0; i < q.size(); ++i) {
        const auto& act = m.actuators[static_cast<size_t>(i)];
        trial[i] = std::clamp(q[i] + len * g[i] * (act.max - act.min), act.min, act.max);
      }
      ++checks;
      if (!cc.check_step(q, trial, margin, kQuickAdvances).safe) continue;
      cc.set_configuration(trial);
      if (cc.query(margin).min_distance_m <= d0) continue;
      q = trial;
      out.push_back(q);
      moved = true;
      break;
    }
    if (!moved) return;
  }
}

PlanResult ModeRoadmap::transition(const Eigen::VectorXd& from_in, const Eigen::VectorXd& to_in) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r;
  CollisionChecker& cc = planner_->checker();
  const double margin = planner_->options().margin_m;
  auto finish = [&]() {
    r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  if (std::string why = planner_->refuse(from_in, "start"); !why.empty()) return r.reason = why, finish();
  if (std::string why = planner_->refuse(to_in, "goal"); !why.empty()) return r.reason = why, finish();
  std::vector<Eigen::VectorXd>& path = r.trajectory.waypoints;
  ++r.segment_checks;
  if (cc.check_step(from_in, to_in, margin, kDirectAdvances).safe) {
    path = {from_in, to_in};
  } else {
    head_.assign(1, from_in);
    tail_.assign(1, to_in);
    // Ends within 1 mm of the margin get room first: every long segment from there is hard to prove.
    auto near_contact = [&](const Eigen::VectorXd& q) {
      cc.set_configuration(q);
      return cc.query(margin).min_distance_m < escape_below_;
    };
    if (near_contact(from_in)) escape(from_in, head_, r.segment_checks);
    if (near_contact(to_in)) escape(to_in, tail_, r.segment_checks);
    Eigen::VectorXd from = head_.back(), to = tail_.back();
    const size_t n = nodes_.size();
    // Nearest-first candidates for the way in and the way out.
    auto nearest = [&](const Eigen::VectorXd& q, bool into, std::vector<std::pair<int, double>>& out, int advances, int candidates) {
      order_.resize(n);
      key_.resize(n);
      for (size_t k = 0; k < n; ++k) {
        order_[k] = static_cast<int>(k);
        key_[k] = cost(q, nodes_[k].a);
      }
      std::sort(order_.begin(), order_.end(), [&](int x, int y) { return key_[static_cast<size_t>(x)] < key_[static_cast<size_t>(y)]; });
      for (size_t k = 0; k < n && static_cast<int>(k) < candidates; ++k) {
        const int node = order_[k];
        ++r.segment_checks;
        const bool ok = into ? cc.check_step(q, nodes_[static_cast<size_t>(node)].a, margin, advances).safe
                             : cc.check_step(nodes_[static_cast<size_t>(node)].a, q, margin, advances).safe;
        if (ok) out.push_back({node, key_[static_cast<size_t>(node)]});
        if (out.size() >= 1) break;  // the nearest reachable node is enough
      }
    };
    std::vector<std::pair<int, double>> ins, outs;
    // Cheap tries first; the nearest few again with the full budget when none passed.
    nearest(from, true, ins, kCheapAdvances, options_.entry_candidates);
    if (ins.empty()) nearest(from, true, ins, kQuickAdvances, 3);
    nearest(to, false, outs, kCheapAdvances, options_.entry_candidates);
    if (outs.empty()) nearest(to, false, outs, kQuickAdvances, 3);
    // An end with no way in or out is usually near contact: give it some room (a few short proven
    // steps up the clearance gradient; the goal's are walked backwards at the end) and try again.
    if (ins.empty() && head_.size() == 1) {
      escape(from_in, head_, r.segment_checks);
      from = head_.back();
      nearest(from, true, ins, kQuickAdvances, options_.entry_candidates);
    }
    if (outs.empty() && tail_.size() == 1) {
      escape(to_in, tail_, r.segment_checks);
      to = tail_.back();
      nearest(to, false, outs, kQuickAdvances, options_.entry_candidates);
    }
    double best = kInf;
    int bi = -1, bo = -1;
    for (const auto& [i, ci] : ins)
      for (const auto& [o, co] : outs) {
        const double c = ci + dist_[static_cast<size_t>(i) * n + static_cast<size_t>(o)] + co;
        if (c < best) best = c, bi = i, bo = o;
      }
    if (bi < 0) {
      // Off the roadmap: the full planner between the escaped ends.
      PlanResult p = planner_->plan(from, to);
      if (p.status == PlanResult::Status::kSolved) {
        std::vector<Eigen::VectorXd> w(head_.begin(), head_.end() - 1);
        w.insert(w.end(), p.trajectory.waypoints.begin(), p.trajectory.waypoints.end() - 1);
        for (auto it = tail_.rbegin(); it != tail_.rend(); ++it) w.push_back(*it);
        p.trajectory.waypoints = w;
        time_parameterize(*model_, p.trajectory);
      }
      p.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return p;
    }
    path.assign(head_.begin(), head_.end());
    for (int k = bi; k != bo; k = next_[static_cast<size_t>(k) * n + static_cast<size_t>(bo)])
      path.push_back(nodes_[static_cast<size_t>(k)].a);
    path.push_back(nodes_[static_cast<size_t>(bo)].a);
    for (auto it = tail_.rbegin(); it != tail_.rend(); ++it) path.push_back(*it);
    // Greedy shortcutting: from each waypoint, jump to the farthest later one reachable safely.
    int budget = options_.shortcut_attempts;
    std::vector<Eigen::VectorXd> shortcut{path.front()};
    size_t i = 0;
    while (i + 1 < path.size()) {
      // Every segment of `path` is proven; a shortcut i → j only when its own check passes.
      size_t next = i + 1;
      for (size_t j = path.size() - 1; j > i + 1 && budget > 0; --j) {
        --budget;
        ++r.segment_checks;
        if (cc.check_step(path[i], path[j], margin, kCheapAdvances).safe) {
          next = j;
          break;
        }
      }
      const size_t j = next;
      shortcut.push_back(path[j]);
      i = j;
    }
    path = shortcut;
  }
  time_parameterize(*model_, r.trajectory);
  r.trajectory.min_clearance_m = kInf;
  for (const auto& w : path) {
    cc.set_configuration(w);
    r.trajectory.min_clearance_m = std::min(r.trajectory.min_clearance_m, cc.query(margin).min_distance_m);
  }
  r.status = PlanResult::Status::kSolved;
  return finish();
}

}  // namespace telegrasp
