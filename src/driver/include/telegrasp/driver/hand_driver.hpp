// The one interface every hand driver implements (issue 7 builds the Robotiq Modbus and SVH serial
// drivers on it; the Bullet world implements it as the embedded default, src/sim/sim_driver.hpp).
//
// Threading: a driver does its I/O (or its simulation) on its own thread at the device's rate. The
// control tick calls command() and read_state() only; both are non-blocking (a short mutex-guarded
// copy into caller-owned storage, no allocation once the sizes match) and never throw. start(),
// bring_up() and stop() are set-up calls: start() and bring_up() throw DriverError when the device
// cannot be brought up. Drivers are made from a URI by telegrasp/runtime/driver_factory.hpp.
//
// Units: actuator values in the unit the hand's actuation file declares (Robotiq position counts,
// SVH rad); joint positions in rad / m; tactile cells in raw ADC counts (TakkTile, 0…1023), per
// fingertip in HandModel order, cells c0…c3 (layout: src/sim/tactile.hpp). Zeroing the cells before a
// grasp is the consumer's (the feedback layer keeps the calibration), so drivers report raw counts.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace telegrasp {

struct DriverError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct HandDriverState {
  double t_s = 0.0;                             ///< device time of the sample (s since start)
  std::uint64_t seq = 0;                        ///< state sample number (0: none yet)
  Eigen::VectorXd actuators;                    ///< measured actuator positions
  Eigen::VectorXd q;                            ///< joint positions, HandModel q order (empty when the device reports none)
  std::vector<std::array<int, 4>> tactile_raw;  ///< per fingertip (empty without tactile sensors)
  std::uint64_t tactile_seq = 0;                ///< tactile sample number (advances at the sensor's rate)
  double tactile_t_s = 0.0;
  bool ready = false;  ///< activated / homed and accepting commands
  bool fault = false;  ///< a fault is latched (faults() says which)
};

/// Copies every field of `from` into `to` — what read_state() hands out. Allocation-free once `to`'s
/// vectors have from's sizes (the tick's state object after its first read); never throws.
void copy_state(const HandDriverState& from, HandDriverState& to) noexcept;

class HandDriver {
 public:
  virtual ~HandDriver() = default;
  virtual std::string name() const = 0;
  /// The rate the driver exchanges commands and state with the device (Hz).
  virtual double rate_hz() const = 0;
  virtual void start() = 0;
  /// After start(): makes the device ready to accept commands — the Robotiq's activation, the SVH's
  /// homing to its hard stops; nothing for a device that is ready once started (the simulated hand).
  /// Set-up call: may block for seconds; throws DriverError (timeout, fault) naming the device.
  virtual void bring_up() {}
  /// The latest actuator command (the previous one is dropped if the device has not taken it yet).
  /// Non-finite values keep the previous command; values outside the limits are clamped; a vector of
  /// the wrong size is refused and latched as a fault.
  virtual void command(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept = 0;
  /// Copies the latest state; false when none has arrived yet.
  virtual bool read_state(HandDriverState& out) noexcept = 0;
  /// The faults latched since start, as named reasons.
  virtual std::vector<std::string> faults() const = 0;
  virtual void stop() noexcept = 0;
};

}  // namespace telegrasp
