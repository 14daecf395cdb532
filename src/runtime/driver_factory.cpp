#include "telegrasp/runtime/driver_factory.hpp"

#include "telegrasp/driver/svh_driver.hpp"
#include "telegrasp/sim/sim_driver.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp {

const char* gripper_uri_forms() {
  return "sim, sim://robotiq_3f, sim://schunk_svh, robotiq_3f_tcp://HOST[:PORT], robotiq_3f_rtu:///dev/DEVICE or schunk_svh:///dev/DEVICE";
}

GripperUri parse_gripper_uri(const std::string& uri) {
  GripperUri g;
  g.uri = uri;
  auto starts = [&](const char* p) { return uri.rfind(p, 0) == 0; };
  if (uri == "sim" || starts("sim://")) {
    g.kind = GripperUri::Kind::kSim;
    g.hand = uri == "sim" ? "robotiq_3f" : uri.substr(6);
    if (g.hand != "robotiq_3f" && g.hand != "schunk_svh")
      throw GripperUriError(telegrasp::quoted(uri) + ": unknown simulated hand " + telegrasp::quoted(g.hand) +
                            " (expected sim, sim://robotiq_3f or sim://schunk_svh)");
    return g;
  }
  if (starts("robotiq_3f_tcp://") || starts("robotiq_3f_rtu://")) {
    try {
      g.robotiq = parse_robotiq_uri(uri);
    } catch (const DriverError& e) {
      throw GripperUriError(e.what());
    }
    g.hand = "robotiq_3f";
    g.kind = g.robotiq.transport == RobotiqDriverOptions::Transport::kTcp ? GripperUri::Kind::kRobotiqTcp : GripperUri::Kind::kRobotiqRtu;
    return g;
  }
  if (starts("schunk_svh://")) {
    g.kind = GripperUri::Kind::kSvh;
    g.hand = "schunk_svh";
    g.device = uri.substr(std::string("schunk_svh://").size());
    if (g.device.empty() || g.device[0] != '/') throw GripperUriError(telegrasp::quoted(uri) + ": expected schunk_svh:///dev/DEVICE");
    return g;
  }
  throw GripperUriError(telegrasp::quoted(uri) + ": expected " + gripper_uri_forms());
}

std::unique_ptr<HandDriver> make_hand_driver(const GripperUri& g, HandModelPtr model, const DriverFactoryOptions& options) {
  const HandModel& m = *model;
  switch (g.kind) {
    case GripperUri::Kind::kSim: {
      SimDriverOptions sdo;
      sdo.real_time_factor = options.sim_real_time_factor;
      return std::make_unique<SimHandDriver>(model, SimOptions{}, sdo);
    }
    case GripperUri::Kind::kRobotiqTcp:
    case GripperUri::Kind::kRobotiqRtu:
      if (m.num_actuators() != 4)
        throw GripperUriError(telegrasp::quoted(g.uri) + " is a Robotiq 3F, but the hand '" + m.name + "' has " +
                              std::to_string(m.num_actuators()) + " actuators (expected hand: robotiq_3f)");
      return std::make_unique<RobotiqDriver>(model, g.robotiq);
    case GripperUri::Kind::kSvh: {
      if (m.num_actuators() != 9)
        throw GripperUriError(telegrasp::quoted(g.uri) + " is a Schunk SVH, but the hand '" + m.name + "' has " +
                              std::to_string(m.num_actuators()) + " actuators (expected hand: schunk_svh)");
      SvhDriverOptions o;
      o.device = g.device;
      return std::make_unique<SvhDriver>(model, o);
    }
  }
  throw GripperUriError(telegrasp::quoted(g.uri) + ": expected " + gripper_uri_forms());
}

}  // namespace telegrasp
