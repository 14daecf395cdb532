// Hand drivers from a gripper URI — the one place a URI is parsed:
//   sim | sim://robotiq_3f | sim://schunk_svh   the Bullet-simulated hand (telegrasp/sim/sim_driver.hpp): `sim`
//                                                simulates the hand it is given; `sim://<hand>` names that hand
//                                                (`telegrasp run` refuses one that is not its configured hand)
//   robotiq_3f_tcp://HOST[:PORT]                 Robotiq 3F over Modbus TCP (port 502 by default)
//   robotiq_3f_rtu:///dev/DEVICE                 Robotiq 3F over Modbus RTU (115200 8N1, slave 9)
//   schunk_svh:///dev/DEVICE                     Schunk SVH over its serial protocol (921600 8N1)
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "telegrasp/driver/hand_driver.hpp"
#include "telegrasp/driver/robotiq_driver.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

/// A malformed or unknown gripper URI (bad input, not a device fault).
struct GripperUriError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct GripperUri {
  enum class Kind { kSim, kRobotiqTcp, kRobotiqRtu, kSvh };
  Kind kind = Kind::kSim;
  std::string uri;               ///< as given
  std::string hand;              ///< the bundled hand the device is: robotiq_3f or schunk_svh
  RobotiqDriverOptions robotiq;  ///< Robotiq: the transport, host and port or serial device
  std::string device;            ///< SVH: the serial device
};
/// The forms above, for messages.
const char* gripper_uri_forms();
/// Throws GripperUriError naming the URI and the expected forms.
GripperUri parse_gripper_uri(const std::string& uri);

struct DriverFactoryOptions {
  double sim_real_time_factor = 1.0;  ///< the simulated hand: simulated seconds per wall second
};

/// The driver for `uri` on `model` (which must be the hand the device is: GripperUriError otherwise,
/// compared by actuator count); the driver shares the model.
std::unique_ptr<HandDriver> make_hand_driver(const GripperUri& uri, HandModelPtr model, const DriverFactoryOptions& options = {});

}  // namespace telegrasp
