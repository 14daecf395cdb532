// Uses the installed library: loads the bundled Robotiq from the installed data, checks a
// configuration, plans a mode change and verifies the plan. Prints one line; exit 0 on success.
#include <Eigen/Core>
#include <filesystem>
#include <iostream>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/planning/mode_roadmap.hpp"
#include "telegrasp/planning/transition_planner.hpp"

int main() {
  using namespace telegrasp;
  const std::filesystem::path data = CONSUMER_DATA_DIR;
  const HandModel hand = load_hand(data / "robots" / "robotiq_3f" / "actuation.yaml");
  const AllowedCollisions acm = compute_allowed_collisions(hand);
  CollisionChecker checker(hand, acm);
  checker.set_configuration(hand.home_actuators());
  const CollisionQuery q = checker.query(0.0);
  if (q.collision || !(q.min_distance_m > 0.0)) {
    std::cerr << "consumer: the home configuration collides\n";
    return 1;
  }
  TransitionPlanner planner(hand, acm);
  ModeRoadmap roadmap(planner);
  const int basic = hand.find_mode("basic"), pinch = hand.find_mode("pinch");
  if (basic < 0 || pinch < 0) return 1;
  const PlanResult r = planner.plan(roadmap.ready(basic), roadmap.ready(pinch));
  if (r.status != PlanResult::Status::kSolved || !planner.verify(r.trajectory.waypoints)) {
    std::cerr << "consumer: no verified plan basic -> pinch: " << r.reason << "\n";
    return 1;
  }
  std::cout << "consumer: " << hand.name << " home clearance " << q.min_distance_m << " m, basic -> pinch planned with "
            << r.trajectory.waypoints.size() << " waypoints\n";
  return 0;
}
