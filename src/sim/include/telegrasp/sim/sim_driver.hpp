// The simulated gripper: the Bullet world behind the HandDriver interface (issue 5), the embedded
// default "hardware" of the main job. Its thread steps the world in real time (or faster, for tests
// and offline runs), takes the latest actuator command at every physics step, publishes the state at
// the device's rate and the TakkTile cells at theirs (60 Hz).
//
// Measured actuator positions: for each actuator, the value whose free-motion joint positions are
// nearest (least squares) to the measured positions of the joints it drives. A Robotiq finger stopped
// by an object therefore reads below its command, as the real gripper's position echo does.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>

#include <thread>
#include "telegrasp/util/pi_mutex.hpp"

#include "telegrasp/driver/hand_driver.hpp"
#include "telegrasp/sim/sim_world.hpp"
#include "telegrasp/sim/tactile.hpp"

namespace telegrasp {

struct SimDriverOptions {
  double rate_hz = 100.0;         ///< state publication rate (the Robotiq over Modbus TCP: 100 Hz)
  double real_time_factor = 1.0;  ///< simulated s per wall s, 0.01 … 1000; 0: as fast as the machine steps
  TactileOptions tactile;
};

class SimHandDriver final : public HandDriver {
 public:
  /// Throws ModelError for a rate outside (0, 10 kHz] or a real-time factor other than 0 or 0.01 … 1000.
  SimHandDriver(HandModelPtr model, const SimOptions& sim = {}, const SimDriverOptions& options = {});
  /// Shares a copy of model.
  SimHandDriver(const HandModel& model, const SimOptions& sim = {}, const SimDriverOptions& options = {})
      : SimHandDriver(share(model), sim, options) {}
  ~SimHandDriver() override;

  /// The world, for set-up before start() (objects, table, gravity). Throws DriverError once started.
  SimWorld& world();
  /// Runs a task on the simulation thread between two physics steps (add or remove an object while the
  /// world runs); before start() it runs at once. Set-up use only: it allocates (not for the tick).
  void post(std::function<void(SimWorld&)> task);

  std::string name() const override { return "sim:" + model_->name; }
  double rate_hz() const override { return options_.rate_hz; }
  void start() override;
  void command(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept override;
  bool read_state(HandDriverState& out) noexcept override;
  std::vector<std::string> faults() const override;
  void stop() noexcept override;

 private:
  void run();
  void measure(HandDriverState& s);

  HandModelPtr model_;
  SimDriverOptions options_;
  std::unique_ptr<SimWorld> world_;
  TactileSim tactile_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  mutable PiMutex mutex_;             // guards command_, has_command_, published_, refused_*
  std::condition_variable_any wake_;  // stop() interrupts the pacing sleep
  Eigen::VectorXd command_;
  bool has_command_ = false;
  HandDriverState published_, back_;
  // Faults as counters (command() must not allocate): refused commands and the last refused size.
  long refused_commands_ = 0;
  long refused_size_ = 0;
  Eigen::VectorXd q_scratch_, qd_scratch_;
  std::vector<std::function<void(SimWorld&)>> tasks_;  // guarded by mutex_
  std::string task_error_;                             // guarded by mutex_
};

}  // namespace telegrasp
