// The simulated task of `telegrasp run`'s embedded default: for each scripted gesture of the simulated
// operator, one of the seed's objects (a soup can for Basic, a tennis ball for Pinch, a pen for
// Scissor, a marble for Ring, as primitives) is placed in the simulated hand shortly before the
// operator closes on it and removed once the hand has opened again; the hold of each grasp is
// validated in a separate Bullet world (telegrasp/sim/hold.hpp) on a worker thread.
//
// A TaskScenario: the teleoperation pipeline asks it, at each grasp start, which object the operator is
// closing on. Its threads: a placement thread (posting to the simulated hand) and a hold worker.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/operator/simulated_operator.hpp"
#include "telegrasp/pipeline/task_scenario.hpp"
#include "telegrasp/sim/hold.hpp"

namespace telegrasp {

class SimHandDriver;

struct SimulatedTaskOptions {
  bool hold_validation = true;  ///< validate each grasp's hold in Bullet (worker thread)
  double place_before_s = 0.4;  ///< the object appears this long before the closing starts
  double remove_after_s = 0.3;  ///< and goes this long after the opening ends
  double grasp_window_s = 0.5;  ///< a grasp starting this long before the closing still closes on the object
};

/// One scripted object.
struct TaskObject {
  std::string name;   ///< "<object> #<gesture index>"
  std::string grasp;  ///< the taxonomy grasp (telegrasp/model/grasp_taxonomy.hpp)
  SimObject object;
  Pose X_HO;  ///< where it is placed in the hand's base frame
  HoldCase hold;
};

struct HoldCheck {
  int object = -1;
  bool held = false;
  double slip_m = 0.0, rotation_rad = 0.0;
  std::string reason;
  std::string error;  ///< non-empty: the check could not run (then nothing else is set)
};

class SimulatedTask final : public TaskScenario {
 public:
  /// One object per label (the mode's object; the wrap when the hand lacks the mode); the task shares
  /// the hand. Throws ModelError when no hold case can be made.
  SimulatedTask(HandModelPtr hand, std::vector<GestureLabel> labels, const SimulatedTaskOptions& options = {});
  /// Shares a copy of hand.
  SimulatedTask(const HandModel& hand, std::vector<GestureLabel> labels, const SimulatedTaskOptions& options = {})
      : SimulatedTask(share(hand), std::move(labels), options) {}
  ~SimulatedTask() override;
  SimulatedTask(const SimulatedTask&) = delete;
  SimulatedTask& operator=(const SimulatedTask&) = delete;

  const std::vector<TaskObject>& objects() const { return objects_; }
  const std::vector<GestureLabel>& labels() const { return labels_; }

  /// Starts placing the objects in `hand` (the labels' times counted from t0) and the hold worker;
  /// on_check is called from the worker with each result, `now` gives the service time for it.
  void start(SimHandDriver& hand, std::chrono::steady_clock::time_point t0, std::function<void(const HoldCheck&)> on_check,
             std::function<double()> now);
  /// Lets a running hold check finish, then stops both threads. Idempotent.
  void stop();

  int object_at(double t) const noexcept override;
  void grasp_started(int object, double t) noexcept override;

  int holds_checked() const { return checked_.load(); }
  int holds_held() const { return held_.load(); }

 private:
  void place_loop(SimHandDriver* hand, std::chrono::steady_clock::time_point t0);
  void hold_loop();

  HandModelPtr hand_;
  std::vector<GestureLabel> labels_;
  SimulatedTaskOptions options_;
  std::vector<TaskObject> objects_;
  std::function<void(const HoldCheck&)> on_check_;
  std::function<double()> now_;
  std::atomic<int> job_{-1};
  std::atomic<bool> running_{false};
  std::atomic<int> checked_{0}, held_{0};
  std::thread placer_, worker_;
};

}  // namespace telegrasp
