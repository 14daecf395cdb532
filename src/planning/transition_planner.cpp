#include "telegrasp/planning/transition_planner.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace telegrasp {

const char* to_string(PlanResult::Status s) { return s == PlanResult::Status::kSolved ? "solved" : "infeasible"; }

void time_parameterize(const HandModel& model, Trajectory& t) {
  t.times_s.assign(t.waypoints.size(), 0.0);
  for (size_t k = 1; k < t.waypoints.size(); ++k) {
    double dt = 0.0;
    for (int i = 0; i < model.num_actuators(); ++i) {
      const double v = model.actuators[static_cast<size_t>(i)].max_speed;
      const double d = std::abs(t.waypoints[k][i] - t.waypoints[k - 1][i]);
      if (v > 0) dt = std::max(dt, d / v);
    }
    t.times_s[k] = t.times_s[k - 1] + dt;
  }
}

struct TransitionPlanner::Ompl {
  std::shared_ptr<ob::RealVectorStateSpace> space;
  std::unique_ptr<og::SimpleSetup> ss;
  Eigen::VectorXd lo, span, tmp;
};

TransitionPlanner::TransitionPlanner(HandModelPtr model_ptr, const AllowedCollisions& allowed, const PlanOptions& options)
    : model_(std::move(model_ptr)), checker_(model_, allowed), options_(options), ompl_(std::make_unique<Ompl>()) {
  const HandModel& model = *model_;
  if (!(options.margin_m >= 0.0 && options.margin_m <= 0.1))
    throw std::invalid_argument("planning margin: expected 0..0.1 m, got " + std::to_string(options.margin_m));
  if (!(options.time_limit_s > 0.0 && options.time_limit_s <= 60.0))
    throw std::invalid_argument("planning time limit: expected (0, 60] s, got " + std::to_string(options.time_limit_s));
  if (!(options.resolution > 0.0 && options.resolution < 0.5))
    throw std::invalid_argument("planning resolution: expected (0, 0.5), got " + std::to_string(options.resolution));
  // OMPL's console prints its own "Warning:"/"Error:" lines on stderr, beside the one error line a command
  // may print (issue 22): every outcome the planner needs comes back through OMPL's return values (the
  // planner status, the path), so OMPL's output is off, process-wide.
  static std::once_flag quiet;
  std::call_once(quiet, [] {
    ompl::msg::noOutputHandler();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  });
  // OMPL's seed is process-wide and can only be set before its first random number: set it once (a
  // second planner in the same process — the service has two — would only get OMPL's error message).
  static std::once_flag seeded;
  std::call_once(seeded, [&] { ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options.seed)); });
  const int na = model.num_actuators();
  Ompl& O = *ompl_;
  O.lo.resize(na);
  O.span.resize(na);
  O.tmp.resize(na);
  for (int i = 0; i < na; ++i) {
    O.lo[i] = model.actuators[static_cast<size_t>(i)].min;
    O.span[i] = model.actuators[static_cast<size_t>(i)].max - O.lo[i];
  }
  O.space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(na));
  ob::RealVectorBounds bounds(static_cast<unsigned>(na));
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  O.space->setBounds(bounds);
  O.ss = std::make_unique<og::SimpleSetup>(O.space);
  O.ss->setStateValidityChecker([this](const ob::State* s) {
    Ompl& P = *ompl_;
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    for (int i = 0; i < P.tmp.size(); ++i) P.tmp[i] = P.lo[i] + v->values[i] * P.span[i];
    checker_.set_configuration(P.tmp);
    return !checker_.in_collision(options_.margin_m);
  });
  O.ss->getSpaceInformation()->setStateValidityCheckingResolution(options.resolution);
  O.ss->setPlanner(std::make_shared<og::RRTConnect>(O.ss->getSpaceInformation()));
  O.ss->setup();
}

TransitionPlanner::~TransitionPlanner() = default;

std::string TransitionPlanner::refuse(const Eigen::VectorXd& a, const char* role) {
  std::ostringstream s;
  if (a.size() != model_->num_actuators()) {
    s << role << ": expected " << model_->num_actuators() << " actuator values, got " << a.size();
    return s.str();
  }
  for (int i = 0; i < a.size(); ++i) {
    const Actuator& act = model_->actuators[static_cast<size_t>(i)];
    if (!std::isfinite(a[i])) {
      s << role << ": " << act.name << " is not finite";
      return s.str();
    }
    if (a[i] < act.min - 1e-9 || a[i] > act.max + 1e-9) {
      s << role << ": " << act.name << " = " << a[i] << " is outside [" << act.min << ", " << act.max << "] " << act.unit;
      return s.str();
    }
  }
  checker_.set_configuration(a);
  const CollisionQuery q = checker_.query(options_.margin_m);
  if (q.collision) {
    s << role << " in collision (or within the " << options_.margin_m * 1000 << " mm margin): " << checker_.body_name(q.colliding[0].first)
      << " and " << checker_.body_name(q.colliding[0].second);
    return s.str();
  }
  return "";
}

bool TransitionPlanner::verify(const std::vector<Eigen::VectorXd>& path, int* checks) {
  for (size_t k = 1; k < path.size(); ++k) {
    if (checks) ++*checks;
    if (!checker_.check_step(path[k - 1], path[k], options_.margin_m, 200).safe) return false;
  }
  return true;
}

PlanResult TransitionPlanner::plan(const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r;
  auto finish = [&]() {
    r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  if (std::string why = refuse(from, "start"); !why.empty()) return r.reason = why, finish();
  if (std::string why = refuse(to, "goal"); !why.empty()) return r.reason = why, finish();
  Trajectory& traj = r.trajectory;
  // The straight segment, when it is already provably safe.
  if (checker_.check_step(from, to, options_.margin_m, 200).safe) {
    traj.waypoints = {from, to};
  } else {
    Ompl& O = *ompl_;
    O.ss->clear();
    ob::ScopedState<ob::RealVectorStateSpace> s(O.space), g(O.space);
    for (int i = 0; i < from.size(); ++i) {
      s[static_cast<unsigned>(i)] = (from[i] - O.lo[i]) / O.span[i];
      g[static_cast<unsigned>(i)] = (to[i] - O.lo[i]) / O.span[i];
    }
    O.ss->setStartAndGoalStates(s, g);
    const ob::PlannerStatus st = O.ss->solve(options_.time_limit_s);
    if (st != ob::PlannerStatus::EXACT_SOLUTION) {
      r.reason = "no collision-free path found within " + std::to_string(options_.time_limit_s) + " s (" + st.asString() + ")";
      return finish();
    }
    og::PathGeometric path = O.ss->getSolutionPath();
    auto to_actuators = [&](const og::PathGeometric& p) {
      std::vector<Eigen::VectorXd> w;
      for (size_t k = 0; k < p.getStateCount(); ++k) {
        const auto* v = p.getState(k)->as<ob::RealVectorStateSpace::StateType>();
        Eigen::VectorXd a(from.size());
        for (int i = 0; i < a.size(); ++i) a[i] = O.lo[i] + v->values[i] * O.span[i];
        w.push_back(a);
      }
      w.front() = from;
      w.back() = to;
      return w;
    };
    std::vector<Eigen::VectorXd> raw = to_actuators(path);
    if (options_.simplify) {
      og::PathSimplifier simplifier(O.ss->getSpaceInformation());
      og::PathGeometric simple = path;
      simplifier.simplifyMax(simple);
      traj.waypoints = to_actuators(simple);
      // OMPL's simplifier checks at its resolution and can graze an obstacle: keep the simplified path
      // only if every segment passes the conservative step check; else fall back to the raw path.
      if (!verify(traj.waypoints, &r.segment_checks)) traj.waypoints = raw;
    } else {
      traj.waypoints = raw;
    }
  }
  // Dense re-check of the path that will be used; segments the conservative check cannot prove are
  // split until it can (the planner's states are valid with margin, so halving converges) or refused.
  std::vector<Eigen::VectorXd> checked{traj.waypoints.front()};
  for (size_t k = 1; k < traj.waypoints.size(); ++k) {
    std::vector<Eigen::VectorXd> stack{traj.waypoints[k]};
    int splits = 0;
    while (!stack.empty()) {
      const Eigen::VectorXd& next = stack.back();
      ++r.segment_checks;
      if (checker_.check_step(checked.back(), next, options_.margin_m, 200).safe) {
        checked.push_back(next);
        stack.pop_back();
      } else if (++splits > 64) {
        r.reason = "a planned segment could not be proven collision-free";
        traj.waypoints.clear();
        return finish();
      } else {
        const Eigen::VectorXd mid = 0.5 * (checked.back() + next);
        checker_.set_configuration(mid);
        if (checker_.in_collision(options_.margin_m)) {
          r.reason = "a planned segment passes within the margin of a collision";
          traj.waypoints.clear();
          return finish();
        }
        stack.push_back(mid);
      }
    }
  }
  traj.waypoints = checked;
  time_parameterize(*model_, traj);
  traj.min_clearance_m = std::numeric_limits<double>::infinity();
  for (const auto& w : traj.waypoints) {
    checker_.set_configuration(w);
    traj.min_clearance_m = std::min(traj.min_clearance_m, checker_.query(options_.margin_m).min_distance_m);
  }
  r.status = PlanResult::Status::kSolved;
  return finish();
}

}  // namespace telegrasp
