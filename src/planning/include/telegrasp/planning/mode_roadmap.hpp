// A per-hand roadmap of mode configurations for fast online transitions (issue 4: ≤ 1 ms p99 on the
// Robotiq, ≤ 5 ms on the SVH, smoothing and timing included).
//
// Nodes: each mode's ready configuration and closed configurations along its closing direction (at
// 1/3, 2/3 and all of the farthest closure whose straight segment from ready is provably safe), and
// seeded random valid configurations with room around them (so that a start anywhere finds a node
// nearby). Edges: every pair of mode nodes, and each sample to its nearest nodes, whose straight
// segment passes the conservative step check; modes whose
// ready configurations end up in different components are joined by OMPL paths, whose waypoints
// become nodes. All-pairs shortest times (Floyd–Warshall) are precomputed. Built at start-up
// (tens of ms; measured in bench/planning_bench), so nothing is cached on disk.
//
// Online: the straight segment when safe; otherwise the cheapest way in (a node reachable by a safe
// straight segment from the start, nearest first), along the roadmap, and out (a node from which the
// goal is reachable), then greedy shortcutting with the step check and timing at the speed limits.
// Every segment of every returned path has passed the conservative step check. When no node is
// reachable the full planner (OMPL) is the fallback.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "telegrasp/planning/transition_planner.hpp"

namespace telegrasp {

struct RoadmapOptions {
  int entry_candidates = 6;   ///< nearest nodes tried for the way in and the way out
  int shortcut_attempts = 3;  ///< step checks spent on shortcutting
  int samples = 30;           ///< seeded random valid configurations added as corridor nodes (clearance ≥ margin + 0.5 mm)
  int neighbours = 6;         ///< each sample node is connected to this many nearest nodes
  std::uint64_t seed = 7;
};

class ModeRoadmap {
 public:
  struct Node {
    Eigen::VectorXd a;
    int mode = -1;         ///< hand mode index, −1 for corridor waypoints
    double closure = 0.0;  ///< fraction of the mode's safe closing travel
  };

  ModeRoadmap(TransitionPlanner& planner, const RoadmapOptions& options = {});

  /// The farthest configuration along mode m's closing direction whose straight segment from the
  /// mode's ready configuration is safe (the mode's "closed" configuration).
  const Eigen::VectorXd& closed(int mode) const { return closed_[static_cast<size_t>(mode)]; }
  const Eigen::VectorXd& ready(int mode) const { return ready_[static_cast<size_t>(mode)]; }
  bool mode_usable(int mode) const { return usable_[static_cast<size_t>(mode)]; }

  /// A collision-free, timed path from → to (see above); to must be valid.
  PlanResult transition(const Eigen::VectorXd& from, const Eigen::VectorXd& to);

  const std::vector<Node>& nodes() const { return nodes_; }
  int num_edges() const { return edges_; }
  double build_time_s() const { return build_time_s_; }

 private:
  double cost(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;  // segment duration (s)
  int add_node(const Eigen::VectorXd& a, int mode, double closure);
  void connect_all();
  void shortest_paths();
  void escape(const Eigen::VectorXd& start, std::vector<Eigen::VectorXd>& out, int& checks);

  TransitionPlanner* planner_;
  HandModelPtr model_;
  RoadmapOptions options_;
  std::vector<Node> nodes_;
  std::vector<Eigen::VectorXd> ready_, closed_;
  std::vector<char> usable_;
  std::vector<double> dist_;  // n × n shortest times
  std::vector<int> next_;     // n × n next hop
  int edges_ = 0;
  int mode_nodes_ = 0;  // nodes_[0, mode_nodes_) are mode nodes; the rest samples and corridor waypoints
  double build_time_s_ = 0.0;
  std::vector<int> order_;
  std::vector<Eigen::VectorXd> head_, tail_;
  double escape_below_ = 0.0;
  std::vector<double> key_;
};

}  // namespace telegrasp
