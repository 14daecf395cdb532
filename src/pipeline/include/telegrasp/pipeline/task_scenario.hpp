// What the task around the teleoperation knows that the operator's hand does not: which object, if any,
// the operator is closing on. The simulated task (telegrasp/sim/simulated_task.hpp) places the scripted
// objects in the simulated hand and validates their holds; a real task has none (no scenario).
//
// Called from the control tick: every member must be allocation-free, non-blocking and noexcept.
#pragma once

namespace telegrasp {

class TaskScenario {
 public:
  virtual ~TaskScenario() = default;
  /// The object the operator is closing on at time t (s, the tick's time), or −1 when none.
  virtual int object_at(double t) const noexcept = 0;
  /// A grasp started at t on object `object` (object_at's answer): the scenario may validate its hold.
  virtual void grasp_started(int object, double t) noexcept = 0;
};

}  // namespace telegrasp
