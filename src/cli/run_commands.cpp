// `telegrasp run`: the teleoperation service. With no arguments, the embedded default: the simulated
// operator performs a scripted task with the Bullet-simulated Robotiq 3F for about a minute.
#include <signal.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/driver/hand_driver.hpp"
#include "telegrasp/operator/calibration.hpp"
#include "telegrasp/operator/operator_csv.hpp"
#include "telegrasp/operator/operator_device.hpp"
#include "telegrasp/operator/udp_link.hpp"
#include "telegrasp/runtime/service.hpp"
#include "telegrasp/session/session_log.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp::cli {
namespace {

// The run's requests, set by the signal handlers (lock-free atomics: async-signal-safe).
RunControl g_control;
extern "C" void on_stop_signal(int) { g_control.stop.store(true); }
extern "C" void on_estop_signal(int) { g_control.estop.store(true); }

// The run's signal handlers, installed for its whole length (start-up included) and the caller's
// restored when it ends, however it ends. The signals are unblocked too: one that arrived while they were
// blocked (before the handlers existed) is delivered, as a stop or an e-stop, the moment they are installed.
class RunSignals {
 public:
  RunSignals() {
    for (size_t i = 0; i < kSignals.size(); ++i) {
      struct sigaction sa = {};
      sa.sa_handler = kSignals[i] == SIGUSR1 ? on_estop_signal : on_stop_signal;
      sigemptyset(&sa.sa_mask);
      sigaction(kSignals[i], &sa, &old_[i]);
    }
    sigset_t set;
    sigemptyset(&set);
    for (int sig : kSignals) sigaddset(&set, sig);
    pthread_sigmask(SIG_UNBLOCK, &set, &old_mask_);
  }
  ~RunSignals() {
    pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
    for (size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &old_[i], nullptr);
  }
  RunSignals(const RunSignals&) = delete;
  RunSignals& operator=(const RunSignals&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGUSR1};
  std::array<struct sigaction, 3> old_{};
  sigset_t old_mask_{};
};

// A figure for people: at most one decimal.
std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  std::string s = buf;
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}
std::string fmt(const nlohmann::json& v) { return v.is_number() ? fmt(v.get<double>()) : v.dump(); }

std::string default_session_name() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "telegrasp-session-%Y%m%d-%H%M%S.log", std::localtime(&t));
  return buf;
}

}  // namespace

namespace {
// One printable "error:" line (error_line: control bytes escaped, length bounded), then the status.
int say(const std::exception& e, int status) {
  std::cerr << "error: " << error_line(e.what()) << "\n";
  return status;
}
}  // namespace

int cmd_run(const RunArgs& a, bool json_out) {
  // First thing: from here on, start-up included, SIGINT/SIGTERM is a clean stop and SIGUSR1 the e-stop.
  g_control.stop = false;
  g_control.estop = false;
  const RunSignals signals;
  bool started = false;  // past set-up: a session-log failure from here on is a runtime fault, not a bad path
  try {
    ServiceConfig config;
    if (a.config) config = load_service_config(*a.config);
    if (a.duration_s) config.duration_s = *a.duration_s, config.set_by_option("duration_s", "--duration");
    if (a.gripper) config.gripper = *a.gripper, config.set_by_option("gripper", "--gripper");
    if (a.hand) config.hand = *a.hand, config.set_by_option("hand", "--robot");
    config.validate();
    const std::string session = a.session.value_or(default_session_name());
    TeleopService service(config, session, &g_control);
    started = true;
    if (!json_out && !a.quiet)
      std::cerr << "telegrasp run: " << config.hand << " on " << config.gripper << ", operator " << config.operator_device << ", "
                << config.rate_hz << " Hz, "
                << (config.duration_s > 0 ? fmt(config.duration_s) + " s" : std::string("until the stream ends")) << "; session log "
                << session << " (Ctrl-C stops cleanly; SIGUSR1 is the e-stop)\n";
    const nlohmann::json s = service.run(
        [&](const ServiceProgress& p) {
          if (json_out || a.quiet) return;
          std::cerr << "  t " << static_cast<int>(p.t_s) << " s  grasps " << p.grasps << "/" << p.scripted_grasps << "  mode " << p.mode
                    << "  " << p.state << "  plans " << p.transitions << "  tick p99 " << p.tick_p99_us << " us  overruns " << p.overruns
                    << "\n";
        },
        5.0);
    if (json_out) {
      std::cout << s.dump() << "\n";
    } else {
      const auto& g = s["grasps"];
      const auto& tk = s["tick"];
      const double clear = s["min_clearance_m"].get<double>();
      std::cout << "telegrasp run: " << s["end"].get<std::string>() << " after " << fmt(s["duration_s"]) << " s\n"
                << "  grasps detected " << g["detected"] << " of " << g["scripted"] << " scripted (" << g["matched"]
                << " in the scripted mode, " << g["wrong_mode"] << " in another)\n"
                << "  mode switches " << s["mode_switches"] << ", transitions planned " << s["transitions"]["planned"] << " (refused "
                << s["transitions"]["refused"] << ")\n"
                << "  holds validated " << s["holds"]["validated"] << " (held " << s["holds"]["held"] << ")\n"
                << "  minimum clearance " << (clear >= 0 ? fmt(1e3 * clear) + " mm" : std::string("n/a")) << "\n"
                << "  tick work p50 " << fmt(tk["work_p50_us"]) << " us, p99 " << fmt(tk["work_p99_us"]) << " us, max "
                << fmt(tk["work_max_us"]) << " us; deadline overruns " << tk["overruns"] << " of " << tk["ticks"] << " ticks\n"
                << "  wake-up lateness (the OS scheduler) p50 " << fmt(tk["wake_late_p50_us"]) << " us, p99 " << fmt(tk["wake_late_p99_us"])
                << " us, max " << fmt(tk["wake_late_max_us"]) << " us\n"
                << "  stale-input events " << s["safety"]["stale_input_events"] << ", halts " << s["safety"]["halts"] << ", e-stop "
                << (s["safety"]["estop"].get<bool>() ? "yes" : "no") << "\n"
                << "  session log " << session << " (" << s["log_records"] << " records), summary " << session << ".summary.json\n";
    }
    // The run ended, its log and summary are written; a fault that stopped commanding is exit 1.
    if (s.contains("fault")) {
      std::cerr << "error: " << error_line(s["fault"].get<std::string>()) << " (session log " << error_line(session) << ")\n";
      return 1;
    }
    return 0;
  } catch (const ConfigError& e) {
    return say(e, 2);
  } catch (const ModelError& e) {
    return say(e, 2);
  } catch (const CsvError& e) {
    return say(e, 2);
  } catch (const CalibrationError& e) {
    return say(e, 2);
  } catch (const OperatorDeviceError& e) {
    return say(e, 2);
  } catch (const LinkError& e) {
    return say(e, 2);
  } catch (const InputError& e) {
    return say(e, 2);
  } catch (const SessionLogError& e) {
    // Set-up: the log exists already or its path cannot be created (bad input). Later: a write, sync
    // or the summary failed (a full disk): a runtime fault.
    return say(e, started ? 1 : 2);
  } catch (const OutputFileError& e) {
    return say(e, 1);
  } catch (const DriverError& e) {
    return say(e, 1);
  } catch (const std::invalid_argument& e) {  // e.g. OutputPathError: a path that cannot be an output
    return say(e, 2);
  } catch (const std::filesystem::filesystem_error& e) {  // a path the file system refuses (too long, unreadable)
    return say(e, 2);
  }
}

}  // namespace telegrasp::cli
