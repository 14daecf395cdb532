#include "telegrasp/driver/robotiq_driver.hpp"

#include <arpa/inet.h>
#include <modbus.h>
#include <netdb.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "telegrasp/util/excerpt.hpp"

namespace telegrasp {
namespace {

using Clock = std::chrono::steady_clock;
using robotiq::Command;
using robotiq::Registers;
using robotiq::Status;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

struct RobotiqDriver::Link {
  modbus_t* ctx = nullptr;
  std::string address;  // TCP: the host's IPv4 address (resolved by start())
  ~Link() { close(); }
  void close() {
    if (ctx) {
      modbus_close(ctx);
      modbus_free(ctx);
      ctx = nullptr;
    }
  }
};

RobotiqDriverOptions parse_robotiq_uri(const std::string& uri) {
  RobotiqDriverOptions o;
  const std::string tcp = "robotiq_3f_tcp://", rtu = "robotiq_3f_rtu://";
  if (uri.rfind(tcp, 0) == 0) {
    std::string rest = uri.substr(tcp.size());
    o.transport = RobotiqDriverOptions::Transport::kTcp;
    const auto colon = rest.rfind(':');
    if (colon != std::string::npos) {
      const std::string port = rest.substr(colon + 1);
      char* end = nullptr;
      const long p = port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos
                         ? 0
                         : std::strtol(port.c_str(), &end, 10);
      if (p < 1 || p > 65535) throw DriverError(telegrasp::quoted(uri) + ": port: expected 1 .. 65535, got " + telegrasp::quoted(port));
      o.port = static_cast<int>(p);
      rest = rest.substr(0, colon);
    }
    if (rest.empty()) throw DriverError(telegrasp::quoted(uri) + ": host: empty (expected robotiq_3f_tcp://HOST[:PORT])");
    // A host name (letters, digits, '-', '.') or a dotted IPv4 address: nothing else reaches the resolver.
    if (rest.size() > 253 ||
        rest.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-.") != std::string::npos ||
        rest.front() == '.' || rest.front() == '-')
      throw DriverError(telegrasp::quoted(uri) + ": host: " + telegrasp::quoted(rest) +
                        " is not a host name or an IPv4 address (expected robotiq_3f_tcp://HOST[:PORT])");
    o.host = rest;
    return o;
  }
  if (uri.rfind(rtu, 0) == 0) {
    o.transport = RobotiqDriverOptions::Transport::kRtu;
    o.device = uri.substr(rtu.size());
    if (o.device.empty() || o.device[0] != '/') throw DriverError(telegrasp::quoted(uri) + ": expected robotiq_3f_rtu:///dev/DEVICE");
    return o;
  }
  throw DriverError(telegrasp::quoted(uri) + ": expected robotiq_3f_tcp://HOST[:PORT] or robotiq_3f_rtu:///dev/DEVICE");
}

std::string resolve_robotiq_host(const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_INET;  // libmodbus's TCP context takes an IPv4 address
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || !res)
    throw DriverError("robotiq_3f_tcp://" + excerpt(host) + ": cannot resolve the host " + telegrasp::quoted(host) + ": " +
                      (rc == EAI_SYSTEM ? std::strerror(errno) : ::gai_strerror(rc)) + " (expected a resolvable name or an IPv4 address)");
  char buf[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(res->ai_addr)->sin_addr, buf, sizeof buf);
  ::freeaddrinfo(res);
  return buf;
}

RobotiqDriver::RobotiqDriver(HandModelPtr model_ptr, const RobotiqDriverOptions& options)
    : model_(std::move(model_ptr)), options_(options), link_(std::make_unique<Link>()) {
  const HandModel& model = *model_;
  const char* names[4] = {"finger_a", "finger_b", "finger_c", "scissor"};
  if (model.num_actuators() != 4)
    throw DriverError("robotiq driver: hand '" + model.name + "': expected 4 actuators (finger_a, finger_b, finger_c, scissor), got " +
                      std::to_string(model.num_actuators()));
  for (int i = 0; i < 4; ++i)
    if (model.actuators[static_cast<size_t>(i)].name != names[i])
      throw DriverError("robotiq driver: hand '" + model.name + "': actuator " + std::to_string(i) + ": expected '" + names[i] +
                        "', got '" + model.actuators[static_cast<size_t>(i)].name + "'");
  // The registers hold one byte per actuator: a model whose limits reach outside 0..255 counts would
  // wrap (300 → 44, −10 → 246: closed where open was asked). Such a hand cannot drive this gripper.
  for (int i = 0; i < 4; ++i) {
    const Actuator& act = model.actuators[static_cast<size_t>(i)];
    if (!(act.min >= 0.0 && act.max <= 255.0 && act.min <= act.max) || act.unit != "counts")
      throw DriverError("robotiq driver: hand '" + model.name + "': actuator '" + act.name + "': expected limits within [0, 255] counts " +
                        "(the register byte), got [" + std::to_string(act.min) + ", " + std::to_string(act.max) + "] " + act.unit);
  }
  const bool tcp = options.transport == RobotiqDriverOptions::Transport::kTcp;
  const double max_rate = tcp ? robotiq::kTcpMaxRateHz : robotiq::kRtuMaxRateHz;
  rate_hz_ = options.rate_hz == 0.0 ? max_rate : options.rate_hz;
  if (!(rate_hz_ > 0.0 && rate_hz_ <= max_rate))
    throw DriverError("robotiq driver: rate_hz: expected 0 (the device's limit) or (0, " + std::to_string(max_rate) + "] Hz, got " +
                      std::to_string(options.rate_hz));
  if (!(options.response_timeout_s > 0.0 && options.response_timeout_s <= 5.0))
    throw DriverError("robotiq driver: response_timeout_s: expected (0, 5] s");
  if (!(options.reconnect_initial_s > 0.0 && options.reconnect_max_s >= options.reconnect_initial_s))
    throw DriverError("robotiq driver: reconnect backoff: expected 0 < initial <= max");
  if (options.open_threshold_counts < 0 || options.open_threshold_counts > 255)
    throw DriverError("robotiq driver: open_threshold_counts: expected 0..255");
  command_ = model.home_actuators();
  desired_.individual_fingers = desired_.individual_scissor = true;
  desired_.speed.fill(options.speed);
  desired_.force.fill(options.force);
  published_.actuators = Eigen::VectorXd::Zero(4);
}

RobotiqDriver::~RobotiqDriver() { stop(); }

std::string RobotiqDriver::name() const {
  return options_.transport == RobotiqDriverOptions::Transport::kTcp
             ? "robotiq_3f_tcp://" + options_.host + ":" + std::to_string(options_.port)
             : "robotiq_3f_rtu://" + options_.device;
}

namespace {

// Opens a context and connects; returns null and the reason on failure.
// address: TCP, the host's resolved IPv4 address.
modbus_t* open_link(const RobotiqDriverOptions& o, const std::string& address, std::string& error) {
  modbus_t* ctx = o.transport == RobotiqDriverOptions::Transport::kTcp ? modbus_new_tcp(address.c_str(), o.port)
                                                                       : modbus_new_rtu(o.device.c_str(), o.baud, 'N', 8, 1);
  if (!ctx) {
    error = std::string("cannot create the Modbus context: ") + modbus_strerror(errno);
    return nullptr;
  }
  modbus_set_slave(ctx, o.transport == RobotiqDriverOptions::Transport::kTcp ? o.unit : o.slave);
  const double t = o.response_timeout_s;
  modbus_set_response_timeout(ctx, static_cast<uint32_t>(t), static_cast<uint32_t>((t - std::floor(t)) * 1e6));
  if (modbus_connect(ctx) != 0) {
    error = modbus_strerror(errno);
    modbus_free(ctx);
    return nullptr;
  }
  return ctx;
}

}  // namespace

bool RobotiqDriver::exchange(const Registers& cmd, Registers& st) {
  modbus_t* ctx = link_->ctx;
  if (!ctx) return false;
  if (options_.transport == RobotiqDriverOptions::Transport::kTcp) {
    if (modbus_write_registers(ctx, robotiq::kTcpCommandAddress, robotiq::kRegisters, cmd.data()) != robotiq::kRegisters) return false;
    return modbus_read_input_registers(ctx, robotiq::kTcpStatusAddress, robotiq::kRegisters, st.data()) == robotiq::kRegisters;
  }
  return modbus_write_and_read_registers(ctx, robotiq::kRtuCommandAddress, robotiq::kRegisters, cmd.data(), robotiq::kRtuStatusAddress,
                                         robotiq::kRegisters, st.data()) == robotiq::kRegisters;
}

void RobotiqDriver::start() {
  if (running_) return;
  std::string error;
  if (options_.transport == RobotiqDriverOptions::Transport::kTcp) link_->address = resolve_robotiq_host(options_.host);
  link_->ctx = open_link(options_, link_->address, error);
  if (!link_->ctx) throw DriverError(name() + ": cannot connect: " + error);
  Registers st{};
  const int n = options_.transport == RobotiqDriverOptions::Transport::kTcp
                    ? modbus_read_input_registers(link_->ctx, robotiq::kTcpStatusAddress, robotiq::kRegisters, st.data())
                    : modbus_read_registers(link_->ctx, robotiq::kRtuStatusAddress, robotiq::kRegisters, st.data());
  if (n != robotiq::kRegisters) {
    error = modbus_strerror(errno);
    link_->close();
    throw DriverError(name() + ": no status from the gripper: " + error);
  }
  {
    std::lock_guard<PiMutex> lock(mutex_);
    status_ = robotiq::decode_status(st);
    ++status_seq_;
    // Keep the device's own activation state; hold the measured positions until commanded.
    desired_.activate = status_.activated;
    desired_.go = false;
    desired_.mode = status_.mode;
    for (int i = 0; i < 4; ++i) command_[i] = status_.position[static_cast<size_t>(i)];
  }
  link_up_ = true;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void RobotiqDriver::stop() noexcept {
  {
    // Under the lock: the I/O thread cannot miss the wake-up between its check and its wait.
    std::lock_guard<PiMutex> lock(mutex_);
    if (!running_.exchange(false)) return;
  }
  wake_.notify_all();
  status_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  link_->close();
  link_up_ = false;
}

void RobotiqDriver::command(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (a.size() != 4) {
    ++refused_size_;  // a counter: command() is the tick's and must not allocate
    return;
  }
  for (int i = 0; i < 4; ++i)
    if (std::isfinite(a[i]))
      command_[i] = std::clamp(a[i], model_->actuators[static_cast<size_t>(i)].min, model_->actuators[static_cast<size_t>(i)].max);
  if (desired_.activate && status_.init == robotiq::InitStatus::kReady && !robotiq::fault_blocks_motion(status_.fault)) desired_.go = true;
}

bool RobotiqDriver::read_state(HandDriverState& out) noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (published_.seq == 0) return false;
  copy_state(published_, out);  // no joints and no tactile cells: those stay empty, tactile_seq 0
  return true;
}

std::vector<std::string> RobotiqDriver::faults() const {
  std::lock_guard<PiMutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [reason, n] : faults_) out.push_back(n > 1 ? reason + " (" + std::to_string(n) + "×)" : reason);
  if (refused_size_ > 0)
    out.push_back("command refused: expected 4 actuator values (finger_a, finger_b, finger_c, scissor) (" + std::to_string(refused_size_) +
                  "×)");
  return out;
}

void RobotiqDriver::note_fault(const std::string& reason) { ++faults_[reason]; }

robotiq::Status RobotiqDriver::status() const {
  std::lock_guard<PiMutex> lock(mutex_);
  return status_;
}

double RobotiqDriver::measured_rate_hz() const {
  std::lock_guard<PiMutex> lock(mutex_);
  return rate_measured_;
}

void RobotiqDriver::set_force_limit(double force_n) noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  desired_.force.fill(robotiq::force_request_from_newtons(force_n));
}

void RobotiqDriver::run() {
  const auto t0 = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz_));
  auto next = Clock::now();
  double backoff = options_.reconnect_initial_s;
  int timeouts = 0;
  std::uint64_t window_cycles = 0;
  auto window_start = Clock::now();
  Registers cmd{}, st{};
  while (running_) {
    if (!link_->ctx) {
      // Reconnect with exponential backoff; nothing is commanded meanwhile.
      std::string error;
      link_->ctx = open_link(options_, link_->address, error);
      if (!link_->ctx) {
        std::unique_lock<PiMutex> lock(mutex_);
        wake_.wait_for(lock, std::chrono::duration<double>(backoff), [this] { return !running_.load(); });
        backoff = std::min(2.0 * backoff, options_.reconnect_max_s);
        continue;
      }
      backoff = options_.reconnect_initial_s;
      timeouts = 0;
      next = Clock::now();
      // The first exchange after reconnecting holds the measured positions: read first.
      const int n = options_.transport == RobotiqDriverOptions::Transport::kTcp
                        ? modbus_read_input_registers(link_->ctx, robotiq::kTcpStatusAddress, robotiq::kRegisters, st.data())
                        : modbus_read_registers(link_->ctx, robotiq::kRtuStatusAddress, robotiq::kRegisters, st.data());
      if (n != robotiq::kRegisters) {
        link_->close();
        continue;
      }
      std::lock_guard<PiMutex> lock(mutex_);
      status_ = robotiq::decode_status(st);
      for (int i = 0; i < 4; ++i) command_[i] = status_.position[static_cast<size_t>(i)];
      desired_.go = false;
      note_fault("link restored");
      link_up_ = true;
    }
    {
      std::lock_guard<PiMutex> lock(mutex_);
      Command c = desired_;
      if (want_mode_change_) {
        // Firmware mode change: simplified control, hand kept open (the change was allowed only open).
        c.individual_fingers = c.individual_scissor = false;
        c.position.fill(0);
        c.go = true;
      } else {
        for (int i = 0; i < 4; ++i)
          c.position[static_cast<size_t>(i)] = static_cast<std::uint8_t>(std::lround(std::clamp(command_[i], 0.0, 255.0)));
      }
      if (!c.activate || robotiq::fault_blocks_motion(status_.fault)) c.go = false;
      cmd = robotiq::encode(c);
    }
    const bool ok = exchange(cmd, st);
    if (!ok) {
      const int err = errno;
      std::lock_guard<PiMutex> lock(mutex_);
      // A lost or corrupt reply is counted and the exchange retried next cycle; three in a row, or a
      // connection error, is a lost link.
      const bool corrupt = err == EMBBADCRC || err == EMBBADDATA || err == EMBBADEXC || err == EMBMDATA || err == EMBBADSLAVE;
      const bool timeout = err == ETIMEDOUT;
      if (timeout) note_fault("response timeout");
      if (corrupt) {
        note_fault(std::string("corrupt reply: ") + modbus_strerror(err));
        modbus_flush(link_->ctx);
      }
      if (!(timeout || corrupt) || ++timeouts >= 3) {
        note_fault(std::string("link lost: ") + modbus_strerror(err));
        link_up_ = false;
        published_.ready = false;
        link_->close();
        status_cv_.notify_all();
        continue;
      }
    } else {
      timeouts = 0;
      const Status s = robotiq::decode_status(st);
      std::lock_guard<PiMutex> lock(mutex_);
      status_ = s;
      ++status_seq_;
      if (s.fault != last_gflt_ && s.fault != 0) note_fault("gripper: " + robotiq::fault_name(s.fault));
      last_gflt_ = s.fault;
      published_.t_s = seconds_since(t0);
      ++published_.seq;
      for (int i = 0; i < 4; ++i) published_.actuators[i] = s.position[static_cast<size_t>(i)];
      published_.ready = s.activated && s.init == robotiq::InitStatus::kReady && !robotiq::fault_blocks_motion(s.fault);
      published_.fault = s.fault != 0 && robotiq::fault_blocks_motion(s.fault);
      ++cycles_;
      ++window_cycles;
      const double w = seconds_since(window_start);
      if (w >= 1.0) {
        rate_measured_ = static_cast<double>(window_cycles) / w;
        window_cycles = 0;
        window_start = Clock::now();
      }
      status_cv_.notify_all();
    }
    next += period;
    const auto now = Clock::now();
    if (next < now) next = now;  // overran: do not try to catch up with a burst
    std::unique_lock<PiMutex> lock(mutex_);
    wake_.wait_until(lock, next, [this] { return !running_.load(); });
  }
}

void RobotiqDriver::wait_for(const char* what, double timeout_s, const std::function<bool(const Status&)>& done, bool fault_aborts) {
  std::unique_lock<PiMutex> lock(mutex_);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::uint64_t seen = status_seq_;
  while (true) {
    if (!running_) throw DriverError(name() + ": " + what + ": the driver is not running");
    if (status_seq_ != seen) {
      seen = status_seq_;
      if (done(status_)) return;
      if (fault_aborts && robotiq::fault_blocks_motion(status_.fault))
        throw DriverError(name() + ": " + what + ": " + robotiq::fault_name(status_.fault));
    }
    if (status_cv_.wait_until(lock, deadline) == std::cv_status::timeout)
      throw DriverError(name() + ": " + what + ": timed out after " + std::to_string(timeout_s) + " s" + (link_up_ ? "" : " (link down)"));
  }
}

void RobotiqDriver::activate(double timeout_s) {
  {
    std::lock_guard<PiMutex> lock(mutex_);
    if (status_.activated && status_.init == robotiq::InitStatus::kReady && status_.fault == 0) return;
    desired_.activate = false;  // a reset first clears a latched fault
    desired_.go = false;
  }
  wait_for(
      "activation (reset)", timeout_s, [](const Status& s) { return !s.activated && s.init == robotiq::InitStatus::kReset; }, false);
  {
    std::lock_guard<PiMutex> lock(mutex_);
    desired_.activate = true;
  }
  wait_for("activation", timeout_s, [](const Status& s) { return s.activated && s.init == robotiq::InitStatus::kReady; });
  std::lock_guard<PiMutex> lock(mutex_);
  for (int i = 0; i < 4; ++i) command_[i] = status_.position[static_cast<size_t>(i)];
}

void RobotiqDriver::change_mode(robotiq::Mode mode, double timeout_s) {
  {
    std::lock_guard<PiMutex> lock(mutex_);
    if (!status_.activated || status_.init != robotiq::InitStatus::kReady)
      throw DriverError(name() + ": mode change refused: the gripper is not activated");
    const auto& p = status_.position;
    const int open = options_.open_threshold_counts;
    if (p[robotiq::kA] > open || p[robotiq::kB] > open || p[robotiq::kC] > open)
      throw DriverError(name() + ": mode change refused: the hand is not open (A " + std::to_string(p[robotiq::kA]) + ", B " +
                        std::to_string(p[robotiq::kB]) + ", C " + std::to_string(p[robotiq::kC]) +
                        " counts; open is <= " + std::to_string(open) + ")");
    if (status_.mode == mode) return;
    desired_.mode = mode;
    want_mode_change_ = true;
  }
  try {
    // The change starts (gIMC = 2) and completes (gIMC = 3 with gMOD = mode).
    wait_for("mode change", timeout_s, [mode](const Status& s) { return s.mode == mode && s.init == robotiq::InitStatus::kReady; });
  } catch (...) {
    std::lock_guard<PiMutex> lock(mutex_);
    want_mode_change_ = false;
    desired_.go = false;
    throw;
  }
  std::lock_guard<PiMutex> lock(mutex_);
  want_mode_change_ = false;
  for (int i = 0; i < 4; ++i) command_[i] = status_.position[static_cast<size_t>(i)];
}

}  // namespace telegrasp
