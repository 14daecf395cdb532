// `telegrasp driver`: bring-up and diagnostics of one gripper — connect, activate (Robotiq) or home
// (SVH), change the firmware mode, command a position and wait until the device reports it reached,
// print status, faults and the measured cycle rate.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/driver/robotiq_driver.hpp"
#include "telegrasp/driver/svh_driver.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/runtime/driver_factory.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp::cli {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

enum class Kind { kRobotiq, kSvh, kSim };

struct Opened {
  Kind kind = Kind::kSim;
  HandModel model;
  std::unique_ptr<HandDriver> driver;
  RobotiqDriver* robotiq = nullptr;
  SvhDriver* svh = nullptr;
};

HandModel bundled(const std::string& name) {
  RobotArgs r;
  r.robot = name;
  return load_hand(r, false);
}

// One URI parser and driver factory (telegrasp/runtime/driver_factory.hpp); the device-specific
// diagnostics (Robotiq status registers, SVH homing, firmware modes) use the concrete driver.
void open_driver(const std::string& uri, Opened& o) {
  GripperUri g;
  try {
    g = parse_gripper_uri(uri);
  } catch (const GripperUriError& e) {
    throw InputError(std::string("--gripper: ") + e.what());
  }
  o.kind = g.kind == GripperUri::Kind::kSim ? Kind::kSim : g.kind == GripperUri::Kind::kSvh ? Kind::kSvh : Kind::kRobotiq;
  o.model = bundled(g.hand);
  o.driver = make_hand_driver(g, share(o.model));
  o.robotiq = dynamic_cast<RobotiqDriver*>(o.driver.get());
  o.svh = dynamic_cast<SvhDriver*>(o.driver.get());
}

bool wait_state(HandDriver& d, HandDriverState& s, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    if (d.read_state(s)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Reached: Robotiq — every commanded finger reports gDT = 3 or a contact stop (and the echo matches the
// request, so a status from before the command does not count); SVH and sim — every actuator within
// tolerance of its target, or all of them still for 0.3 s (stopped on contact).
struct Reach {
  bool reached = false;
  bool contact = false;
  std::string reason;
};

Reach wait_reached(Opened& o, const Eigen::VectorXd& target, double timeout_s) {
  Reach r;
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::duration<double>(timeout_s);
  HandDriverState s;
  Eigen::VectorXd last;
  auto still_since = Clock::now();
  while (Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!o.driver->read_state(s)) continue;
    if (s.fault) {
      r.reason = "device fault";
      return r;
    }
    if (o.kind == Kind::kRobotiq) {
      const robotiq::Status st = o.robotiq->status();
      bool all = st.going;
      bool contact = false;
      for (int f = 0; f < 4 && all; ++f) {
        if (st.request_echo[static_cast<size_t>(f)] != static_cast<std::uint8_t>(std::lround(target[f]))) all = false;
        const auto dt = st.finger[static_cast<size_t>(f)];
        if (dt == robotiq::FingerStatus::kMoving) all = false;
        if (dt == robotiq::FingerStatus::kContactClosing || dt == robotiq::FingerStatus::kContactOpening) contact = true;
      }
      if (all) {
        r.reached = true;
        r.contact = contact;
        return r;
      }
      continue;
    }
    const double tol = o.kind == Kind::kSvh ? 0.02 : 2.0 * (o.model.actuators[0].max - o.model.actuators[0].min) / 255.0;
    if ((s.actuators - target).cwiseAbs().maxCoeff() <= tol) {
      r.reached = true;
      return r;
    }
    if (last.size() == s.actuators.size() && (s.actuators - last).cwiseAbs().maxCoeff() > 1e-4) still_since = Clock::now();
    if (last.size() == 0) still_since = Clock::now();
    last = s.actuators;
    if (Clock::now() - still_since > std::chrono::milliseconds(300) && Clock::now() - t0 > std::chrono::milliseconds(500)) {
      r.reached = true;
      r.contact = true;
      return r;
    }
  }
  r.reason = "timed out after " + std::to_string(timeout_s) + " s";
  return r;
}

}  // namespace

int cmd_driver(const DriverArgs& a, bool json_out) {
  return run_guarded([&]() -> int {
    if (!(a.timeout_s > 0.0 && a.timeout_s <= 600.0)) throw InputError("--timeout: expected (0, 600] s");
    Opened o;
    open_driver(a.gripper, o);
    if (a.activate && o.kind == Kind::kSvh) throw InputError("--activate: the Robotiq's activation; the SVH is brought up with --home");
    if (a.home && o.kind == Kind::kRobotiq) throw InputError("--home: the SVH's homing; the Robotiq is brought up with --activate");
    std::optional<robotiq::Mode> mode;
    if (a.mode) {
      if (o.kind != Kind::kRobotiq) throw InputError("--mode: firmware modes are the Robotiq's (basic, pinch, wide, scissor)");
      mode = robotiq::parse_mode(*a.mode);
      if (!mode) throw InputError("--mode: " + telegrasp::quoted(*a.mode) + ": expected basic, pinch, wide or scissor");
    }
    std::optional<Eigen::VectorXd> target;
    if (a.actuators) {
      target = parse_actuators(o.model, *a.actuators, "--actuators");
      // The hardware is never commanded into a self-collision: the same check the supervisor keeps
      // (no margin here: a bring-up position may touch, not interpenetrate).
      CollisionChecker cc(o.model, compute_allowed_collisions(o.model));
      cc.set_configuration(*target);
      const CollisionQuery q = cc.query(0.0);
      if (q.collision)
        throw InputError("--actuators: the position puts " + cc.body_name(q.colliding[0].first) + " and " +
                         cc.body_name(q.colliding[0].second) + " of " + o.model.name +
                         " into each other; refused (telegrasp check --robot " + o.model.name + " shows the pairs)");
    }

    json out = {{"gripper", a.gripper}, {"hand", o.model.name}};
    json steps = json::array();
    int code = 0;
    std::string failure;
    HandDriverState s;
    std::uint64_t seq0 = 0;
    auto t_first = Clock::now();
    try {
      o.driver->start();
      if (!wait_state(*o.driver, s, 2.0)) throw DriverError(o.driver->name() + ": no state within 2 s");
      seq0 = s.seq;
      t_first = Clock::now();
      if (a.activate) {
        if (o.robotiq) o.robotiq->activate(a.timeout_s);
        steps.push_back(o.robotiq ? "activated" : "activated (the simulated gripper needs none)");
      }
      if (a.home) {
        if (o.svh) o.svh->home();
        steps.push_back(o.svh ? "homed" : "homed (the simulated hand needs none)");
      }
      if (mode) {
        o.robotiq->change_mode(*mode, a.timeout_s);
        steps.push_back(std::string("mode ") + robotiq::to_string(*mode));
      }
      if (target) {
        if (!wait_state(*o.driver, s, 1.0) || !s.ready)
          throw DriverError(o.driver->name() + ": not ready for commands (" +
                            (o.kind == Kind::kRobotiq ? "activate it with --activate"
                             : o.kind == Kind::kSvh   ? "home it with --home"
                                                      : "") +
                            ")");
        o.driver->command(*target);
        const Reach r = wait_reached(o, *target, a.timeout_s);
        out["reached"] = r.reached;
        out["stopped_on_contact"] = r.contact;
        if (!r.reached) {
          code = 1;
          failure = r.reason;
        } else {
          steps.push_back(r.contact ? "reached (stopped on contact)" : "reached");
        }
      }
      // Let the cycle-rate estimate cover at least half a second.
      const auto min_end = t_first + std::chrono::milliseconds(500);
      if (Clock::now() < min_end) std::this_thread::sleep_until(min_end);
    } catch (const DriverError& e) {
      code = 1;
      failure = e.what();
    }
    const bool have = o.driver->read_state(s);
    const double elapsed = std::chrono::duration<double>(Clock::now() - t_first).count();
    out["steps"] = steps;
    out["ready"] = have && s.ready;
    out["fault"] = have && s.fault;
    out["actuators"] = json::object();
    if (have)
      for (int i = 0; i < o.model.num_actuators() && i < s.actuators.size(); ++i)
        out["actuators"][o.model.actuators[static_cast<size_t>(i)].name] = s.actuators[i];
    out["cycle_rate_hz"] = have && elapsed > 0 && s.seq > seq0 ? static_cast<double>(s.seq - seq0) / elapsed : 0.0;
    out["device_rate_hz"] = o.driver->rate_hz();
    if (o.robotiq && have) {
      const robotiq::Status st = o.robotiq->status();
      const char* fs[4] = {"A", "B", "C", "S"};
      json fingers = json::object();
      for (int f = 0; f < 4; ++f)
        fingers[fs[f]] = {{"status", static_cast<int>(st.finger[static_cast<size_t>(f)])},
                          {"request", st.request_echo[static_cast<size_t>(f)]},
                          {"position", st.position[static_cast<size_t>(f)]},
                          {"current", st.current[static_cast<size_t>(f)]}};
      out["status"] = {{"gACT", st.activated},
                       {"gMOD", robotiq::to_string(st.mode)},
                       {"gGTO", st.going},
                       {"gIMC", static_cast<int>(st.init)},
                       {"gSTA", static_cast<int>(st.motion)},
                       {"gFLT", st.fault},
                       {"fault", robotiq::fault_name(st.fault)},
                       {"fingers", fingers}};
    }
    out["faults"] = o.driver->faults();
    if (!failure.empty()) out["error"] = failure;
    // Leave the hand holding what it has: no release, no deactivation — only the link closes.
    o.driver->stop();
    if (json_out) {
      std::cout << out.dump() << "\n";
    } else {
      std::cout << "gripper " << a.gripper << " (" << o.model.name << ")\n";
      for (const auto& st : steps) std::cout << "  " << st.get<std::string>() << "\n";
      std::cout << "  ready " << (out["ready"].get<bool>() ? "yes" : "no") << ", cycle rate " << out["cycle_rate_hz"].get<double>()
                << " Hz (device limit " << o.driver->rate_hz() << " Hz)\n  actuators " << out["actuators"].dump() << "\n";
      for (const auto& f : out["faults"]) std::cout << "  fault: " << f.get<std::string>() << "\n";
    }
    if (code != 0) std::cerr << "error: " << failure << "\n";
    return code;
  });
}

}  // namespace telegrasp::cli
