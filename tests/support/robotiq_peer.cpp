#include "support/robotiq_peer.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <modbus.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace telegrasp::test {
namespace {

using robotiq::FingerStatus;
using robotiq::InitStatus;
using robotiq::Mode;

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

modbus_t* as_ctx(void* p) { return static_cast<modbus_t*>(p); }
modbus_mapping_t* as_map(void* p) { return static_cast<modbus_mapping_t*>(p); }

constexpr int kRtuSpan = robotiq::kRtuStatusAddress + robotiq::kRegisters - robotiq::kRtuCommandAddress;
constexpr int kRtuStatusOffset = robotiq::kRtuStatusAddress - robotiq::kRtuCommandAddress;

void open_pty(int& master, int& slave, std::string& name) {
  char path[128] = {0};
  if (openpty(&master, &slave, path, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
  termios t{};
  tcgetattr(slave, &t);
  cfmakeraw(&t);
  tcsetattr(slave, TCSANOW, &t);
  name = path;
}

}  // namespace

RobotiqPeer::RobotiqPeer(Transport transport, double activation_s, double mode_change_s)
    : transport_(transport), activation_s_(activation_s), mode_change_s_(mode_change_s) {
  if (transport == Transport::kTcp) {
    modbus_t* ctx = modbus_new_tcp("127.0.0.1", 0);
    ctx_ = ctx;
    mapping_ = modbus_mapping_new(0, 0, robotiq::kRegisters, robotiq::kRegisters);
    listen_fd_ = modbus_tcp_listen(ctx, 1);
    if (listen_fd_ < 0) throw std::runtime_error("robotiq peer: cannot listen on 127.0.0.1");
    sockaddr_in addr{};
    socklen_t len = sizeof addr;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    server_ = std::thread([this] { serve_tcp(); });
  } else {
    open_pty(pty_driver_master_, pty_driver_slave_, device_);
    open_pty(pty_server_master_, pty_server_slave_, server_device_);
    modbus_t* ctx = modbus_new_rtu(server_device_.c_str(), robotiq::kRtuBaud, 'N', 8, 1);
    ctx_ = ctx;
    modbus_set_slave(ctx, robotiq::kRtuSlave);
    if (modbus_connect(ctx) != 0) throw std::runtime_error("robotiq peer: cannot open " + server_device_);
    mapping_ = modbus_mapping_new_start_address(0, 0, 0, 0, robotiq::kRtuCommandAddress, kRtuSpan, 0, 0);
    bridge_thread_ = std::thread([this] { bridge(); });
    server_ = std::thread([this] { serve_rtu(); });
  }
  std::lock_guard<std::mutex> lock(mutex_);
  before_reply();
}

RobotiqPeer::~RobotiqPeer() {
  running_ = false;
  if (server_.joinable()) server_.join();
  if (bridge_thread_.joinable()) bridge_thread_.join();
  if (listen_fd_ >= 0) close(listen_fd_);
  if (ctx_) {
    modbus_close(as_ctx(ctx_));
    modbus_free(as_ctx(ctx_));
  }
  if (mapping_) modbus_mapping_free(as_map(mapping_));
  for (int fd : {pty_driver_master_, pty_driver_slave_, pty_server_master_, pty_server_slave_})
    if (fd >= 0) close(fd);
}

std::string RobotiqPeer::uri() const {
  return transport_ == Transport::kTcp ? "robotiq_3f_tcp://127.0.0.1:" + std::to_string(port_) : "robotiq_3f_rtu://" + device_;
}

void RobotiqPeer::set_obstacle(int finger, int position_counts) {
  std::lock_guard<std::mutex> lock(mutex_);
  obstacle_[static_cast<size_t>(finger)] = position_counts;
}
void RobotiqPeer::inject_fault(std::uint8_t gflt) {
  std::lock_guard<std::mutex> lock(mutex_);
  injected_fault_ = gflt;
}
void RobotiqPeer::set_scissor_blocked(bool blocked) {
  std::lock_guard<std::mutex> lock(mutex_);
  scissor_blocked_ = blocked;
}
void RobotiqPeer::set_silent(bool silent) { silent_ = silent; }
void RobotiqPeer::drop_connection() { drop_ = true; }
void RobotiqPeer::corrupt_replies(int n) { corrupt_ = n; }
void RobotiqPeer::set_refuse_connections(bool refuse) { refuse_ = refuse; }

robotiq::Status RobotiqPeer::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}
robotiq::Command RobotiqPeer::last_command() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return command_;
}
std::vector<double> RobotiqPeer::write_intervals_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return intervals_;
}
std::array<int, 4> RobotiqPeer::max_requested() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return max_requested_;
}

// The gripper's behaviour over dt seconds (mutex held).
void RobotiqPeer::step_emulation(double dt) {
  robotiq::Status& s = status_;
  const robotiq::Command& c = command_;
  if (!c.activate) {
    s.activated = false;
    s.init = InitStatus::kReset;
    s.going = false;
    injected_fault_ = 0;
    s.fault = 0;
    init_timer_ = 0.0;
  } else if (!s.activated) {
    if (s.init != InitStatus::kActivating) {
      s.init = InitStatus::kActivating;
      init_timer_ = activation_s_;
    }
    init_timer_ -= dt;
    if (init_timer_ <= 0.0) {
      s.activated = true;
      s.init = InitStatus::kReady;
      s.mode = c.mode;
    }
  } else if (!c.individual_scissor && c.mode != s.mode) {
    // A firmware mode change: the scissor axis runs to the new configuration.
    if (scissor_blocked_) {
      s.fault = 0x0A;
      s.init = InitStatus::kModeChange;
    } else {
      if (s.init != InitStatus::kModeChange) {
        s.init = InitStatus::kModeChange;
        init_timer_ = mode_change_s_;
      }
      init_timer_ -= dt;
      if (init_timer_ <= 0.0) {
        s.mode = c.mode;
        s.init = InitStatus::kReady;
      }
    }
  }
  const bool changing = s.init == InitStatus::kModeChange;
  if (s.fault != 0x0A) s.fault = injected_fault_;
  // Motion requested during a mode change is delayed (0x06).
  std::array<int, 4> target{};
  for (int f = 0; f < 3; ++f)
    target[static_cast<size_t>(f)] = c.individual_fingers ? c.position[static_cast<size_t>(f)] : c.position[robotiq::kA];
  if (c.individual_scissor) target[robotiq::kScissorAxis] = c.position[robotiq::kScissorAxis];
  else
    target[robotiq::kScissorAxis] = s.mode == Mode::kBasic   ? 137
                                    : s.mode == Mode::kPinch ? 220
                                    : s.mode == Mode::kWide  ? 30
                                                             : c.position[robotiq::kA];
  if (changing && c.go)
    for (int f = 0; f < 3; ++f)
      if (target[static_cast<size_t>(f)] > std::lround(position_[static_cast<size_t>(f)])) s.fault = 0x06;
  const bool may_move = s.activated && s.init == InitStatus::kReady && c.go && !robotiq::fault_blocks_motion(s.fault);
  s.going = may_move;
  int moving = 0, reached = 0;
  for (int f = 0; f < 4; ++f) {
    const size_t i = static_cast<size_t>(f);
    double& p = position_[i];
    const double before = p;
    const double v = 50.0 + 450.0 * c.speed[i] / 255.0;  // counts/s
    const double goal = target[i];
    FingerStatus st = std::abs(p - goal) < 0.5 ? FingerStatus::kReached : FingerStatus::kMoving;
    if (may_move) {
      const double stop = goal > p ? std::min(goal, static_cast<double>(obstacle_[i])) : goal;
      p += std::clamp(stop - p, -v * dt, v * dt);
      if (std::abs(p - goal) < 0.5) st = FingerStatus::kReached;
      else if (std::abs(p - stop) < 0.5) st = FingerStatus::kContactClosing;  // on the obstacle
      else st = FingerStatus::kMoving;
    }
    if (changing && std::abs(p - before) > 1e-9 && f < 3) moved_in_change_ = true;
    s.finger[i] = st;
    s.request_echo[i] = static_cast<std::uint8_t>(c.position[i]);
    s.position[i] = static_cast<std::uint8_t>(std::clamp(std::lround(p), 0L, 255L));
    s.current[i] = static_cast<std::uint8_t>(st == FingerStatus::kContactClosing ? 40 : st == FingerStatus::kMoving ? 10 : 0);
    moving += st == FingerStatus::kMoving;
    reached += st == FingerStatus::kReached;
  }
  s.motion = moving > 0     ? robotiq::MotionStatus::kMoving
             : reached == 4 ? robotiq::MotionStatus::kAllReached
             : reached == 0 ? robotiq::MotionStatus::kAllStopped
                            : robotiq::MotionStatus::kSomeStopped;
}

void RobotiqPeer::before_reply() {
  const double t = now_s();
  step_emulation(last_step_t_ < 0 ? 0.0 : t - last_step_t_);
  last_step_t_ = t;
  const robotiq::Registers r = robotiq::encode(status_);
  modbus_mapping_t* m = as_map(mapping_);
  for (int k = 0; k < robotiq::kRegisters; ++k) {
    if (transport_ == Transport::kTcp) m->tab_input_registers[k] = r[static_cast<size_t>(k)];
    else m->tab_registers[kRtuStatusOffset + k] = r[static_cast<size_t>(k)];
  }
}

void RobotiqPeer::after_request(const std::uint8_t* query, int /*length*/) {
  const int fc = query[modbus_get_header_length(as_ctx(ctx_))];
  if (fc != 0x10 && fc != 0x17 && fc != 0x06) return;
  robotiq::Registers r{};
  for (int k = 0; k < robotiq::kRegisters; ++k) r[static_cast<size_t>(k)] = as_map(mapping_)->tab_registers[k];
  command_ = robotiq::decode_command(r);
  if (command_.go)
    for (int f = 0; f < 4; ++f) {
      const bool used = f == 0 || (f == 3 ? command_.individual_scissor : command_.individual_fingers);
      if (used)
        max_requested_[static_cast<size_t>(f)] =
            std::max<int>(max_requested_[static_cast<size_t>(f)], command_.position[static_cast<size_t>(f)]);
    }
  const double t = now_s();
  if (last_write_t_ >= 0) {
    intervals_.push_back(t - last_write_t_);
    if (intervals_.size() > 1000) intervals_.erase(intervals_.begin());
  }
  last_write_t_ = t;
  ++writes_;
}

void RobotiqPeer::serve_tcp() {
  modbus_t* ctx = as_ctx(ctx_);
  std::uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
  int client = -1;
  while (running_) {
    if (client < 0) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      int fd = listen_fd_;
      client = modbus_tcp_accept(ctx, &fd);
      if (client < 0) continue;
      ++connections_;
      if (refuse_) {
        close(client);
        client = -1;
        continue;
      }
    }
    if (drop_.exchange(false)) {
      close(client);
      client = -1;
      continue;
    }
    pollfd p{client, POLLIN, 0};
    if (poll(&p, 1, 20) <= 0) continue;
    const int rc = modbus_receive(ctx, query);
    if (rc <= 0) {  // the driver closed its side (or sent garbage)
      close(client);
      client = -1;
      continue;
    }
    ++requests_;
    if (silent_) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    before_reply();
    modbus_reply(ctx, query, rc, as_map(mapping_));
    after_request(query, rc);
  }
  if (client >= 0) close(client);
}

void RobotiqPeer::serve_rtu() {
  modbus_t* ctx = as_ctx(ctx_);
  std::uint8_t query[MODBUS_RTU_MAX_ADU_LENGTH];
  const int fd = modbus_get_socket(ctx);
  while (running_) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 20) <= 0) continue;
    const int rc = modbus_receive(ctx, query);
    if (rc <= 0) {
      modbus_flush(ctx);
      continue;
    }
    ++requests_;
    if (silent_) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    before_reply();
    modbus_reply(ctx, query, rc, as_map(mapping_));
    after_request(query, rc);
  }
}

// Copies bytes between the two pseudo-terminal masters (the wire), corrupting replies on request.
void RobotiqPeer::bridge() {
  std::uint8_t buf[512];
  while (running_) {
    pollfd p[2] = {{pty_driver_master_, POLLIN, 0}, {pty_server_master_, POLLIN, 0}};
    if (poll(p, 2, 20) <= 0) continue;
    if (p[0].revents & POLLIN) {
      const ssize_t n = read(pty_driver_master_, buf, sizeof buf);
      if (n > 0 && write(pty_server_master_, buf, static_cast<size_t>(n)) != n) continue;
    }
    if (p[1].revents & POLLIN) {
      const ssize_t n = read(pty_server_master_, buf, sizeof buf);
      if (n > 0) {
        if (corrupt_.load() > 0) {
          --corrupt_;
          buf[n - 1] ^= 0x5A;
        }
        if (write(pty_driver_master_, buf, static_cast<size_t>(n)) != n) continue;
      }
    }
  }
}

}  // namespace telegrasp::test
