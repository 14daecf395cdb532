#include "telegrasp/driver/svh_driver.hpp"

#include "telegrasp/kinematics/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace telegrasp {
namespace {

using clock_type = std::chrono::steady_clock;

clock_type::duration seconds(double s) { return std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(s)); }
double elapsed_s(clock_type::time_point a, clock_type::time_point b) { return std::chrono::duration<double>(b - a).count(); }

constexpr double kWriteTimeoutS = 0.05;  // a 72-byte frame drains in < 1 ms; more means a stuck line
constexpr double kFrameGapS = 782e-6;    // the wire time of 72 bytes at 921600 baud (set-up packets)
constexpr int kSetupTries = 3;
constexpr std::int32_t kHomingTargetTicks = 1000000;  // the position controller's wmx (wmn = −wmx)

std::string fmt_ms(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f ms", s * 1000.0);
  return buf;
}

}  // namespace

std::array<double, kSvhChannels> svh_default_current_limits_ma() noexcept {
  std::array<double, kSvhChannels> out{};
  for (int ch = 0; ch < kSvhChannels; ++ch) out[static_cast<size_t>(ch)] = svh_default_current_settings()[static_cast<size_t>(ch)].wmx;
  return out;
}

SvhDriver::SvhDriver(HandModelPtr model_ptr, SvhDriverOptions options)
    : model_(std::move(model_ptr)), options_(std::move(options)), home_settings_(svh_default_home_settings()) {
  const HandModel& model = *model_;
  const std::string where = model.actuation_path.empty() ? model.name : model.actuation_path.string();
  if (model.num_actuators() != kSvhChannels)
    throw ModelError(where + ": actuators: the SVH driver expects the 9 hardware channels, the model has " +
                     std::to_string(model.num_actuators()));
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const Actuator& a = model.actuators[static_cast<size_t>(ch)];
    if (a.name != svh_channel_name(ch))
      throw ModelError(where + ": actuators[" + std::to_string(ch) + "]: expected channel " + std::string(svh_channel_name(ch)) +
                       " (hardware order), found " + a.name);
    if (a.unit != "rad")
      throw ModelError(where + ": actuators[" + std::to_string(ch) + "] (" + a.name + "): unit rad expected, found " + a.unit);
  }
  const SvhDriverOptions& o = options_;
  auto bad = [](const std::string& what) { throw ModelError("svh driver options: " + what); };
  if (o.device.empty()) bad("device: a serial device path expected");
  if (!(o.rate_hz >= 100.0 && o.rate_hz <= 500.0)) bad("rate_hz = " + std::to_string(o.rate_hz) + ": 100 … 500 Hz expected");
  if (!(o.reply_timeout_s > 0.0 && o.reply_timeout_s <= 1.0))
    bad("reply_timeout_s = " + std::to_string(o.reply_timeout_s) + ": (0, 1] s expected");
  if (!(o.homing_timeout_s > 0.0 && o.homing_timeout_s <= 120.0))
    bad("homing_timeout_s = " + std::to_string(o.homing_timeout_s) + ": (0, 120] s expected");
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const double l = o.current_limit_ma[static_cast<size_t>(ch)];
    if (!(l > 0.0 && l <= 1000.0))
      bad("current_limit_ma[" + std::to_string(ch) + "] (" + std::string(svh_channel_name(ch)) + ") = " + std::to_string(l) +
          ": (0, 1000] mA expected");
  }
  if (!(o.reconnect_backoff_s > 0.0 && o.reconnect_backoff_max_s >= o.reconnect_backoff_s && o.reconnect_backoff_max_s <= 60.0))
    bad("reconnect_backoff_s / reconnect_backoff_max_s: 0 < backoff <= max <= 60 s expected");
  if (o.link_loss_timeouts < 1) bad("link_loss_timeouts: at least 1 expected");

  command_rad_ = Eigen::VectorXd::Zero(kSvhChannels);
  for (HandDriverState* s : {&published_, &back_}) {
    s->actuators = Eigen::VectorXd::Constant(kSvhChannels, std::nan(""));
    s->q = Eigen::VectorXd::Constant(model.num_q(), std::nan(""));
  }
}

SvhDriver::~SvhDriver() { stop(); }

SvhPositionSettings SvhDriver::position_settings(int channel, bool homing_speed) const noexcept {
  SvhPositionSettings s = svh_default_position_settings()[static_cast<size_t>(channel)];
  if (homing_speed) s.dwmx *= kSvhResetSpeedFactor;
  return s;
}

SvhCurrentSettings SvhDriver::current_settings(int channel) const noexcept {
  SvhCurrentSettings s = svh_default_current_settings()[static_cast<size_t>(channel)];
  const float limit = static_cast<float>(options_.current_limit_ma[static_cast<size_t>(channel)]);
  s.wmn = -limit;
  s.wmx = limit;
  return s;
}

// ---- one request/reply ----

SvhDriver::Xfer SvhDriver::exchange(SvhCommand cmd, int channel, const std::uint8_t* data, std::size_t n, double timeout_s) noexcept {
  // The hand only talks when asked, so a partial frame left from an earlier exchange is a late reply's
  // head or garbage: drop it, so that a bogus length in it cannot swallow this reply.
  parser_.reset();
  const auto index = static_cast<std::uint8_t>(sent_count_ % 255);
  const std::size_t len = svh_encode_frame(index, cmd, channel, data, n, tx_.data());
  last_command_ = static_cast<std::uint8_t>(cmd);
  if (len == 0 || !port_.write_all(tx_.data(), len, kWriteTimeoutS)) return Xfer::kLinkError;
  ++sent_count_;
  frames_sent_.fetch_add(1, std::memory_order_relaxed);
  expect_address_ = svh_address(cmd, channel);
  expect_index_ = index;
  got_reply_ = false;
  const auto deadline = clock_type::now() + seconds(timeout_s);
  auto on_frame = [this](const SvhFrameView& f) {
    if (!got_reply_ && f.address == expect_address_ && f.index == expect_index_) {
      std::memcpy(reply_.data(), f.data, f.length);
      reply_len_ = f.length;
      got_reply_ = true;
    } else {
      stale_replies_.fetch_add(1, std::memory_order_relaxed);
    }
  };
  Xfer result = Xfer::kOk;
  while (!got_reply_) {
    const double left_s = elapsed_s(clock_type::now(), deadline);
    if (left_s <= 0.0) {
      result = Xfer::kTimeout;
      break;
    }
    const long r = port_.read_some(rx_.data(), rx_.size(), left_s);
    if (r == SerialPort::kHangUp) {
      result = Xfer::kLinkError;
      break;
    }
    if (r > 0) parser_.feed(rx_.data(), static_cast<std::size_t>(r), on_frame);
  }
  checksum_errors_.store(parser_.checksum_errors(), std::memory_order_relaxed);
  length_errors_.store(parser_.length_errors(), std::memory_order_relaxed);
  garbage_bytes_.store(parser_.discarded_bytes(), std::memory_order_relaxed);
  if (result == Xfer::kTimeout) {
    reply_timeouts_.fetch_add(1, std::memory_order_relaxed);
    timeout_command_.store(static_cast<std::uint8_t>(cmd), std::memory_order_relaxed);
  }
  return result;
}

SvhDriver::Xfer SvhDriver::exchange_retry(SvhCommand cmd, int channel, const std::uint8_t* data, std::size_t n) noexcept {
  Xfer r = Xfer::kTimeout;
  for (int attempt = 0; attempt < kSetupTries && !stop_requested_; ++attempt) {
    r = exchange(cmd, channel, data, n, std::max(options_.reply_timeout_s, 0.02));
    std::this_thread::sleep_for(seconds(kFrameGapS));
    if (r != Xfer::kTimeout) return r;
  }
  return r;
}

const char* SvhDriver::bring_up(int& failed_channel) noexcept {
  failed_channel = -1;
  std::uint8_t buf[kSvhSettingsBytes];
  auto state_packet = [&](const SvhControllerState& s) {
    svh_put_controller_state(s, buf);
    return exchange_retry(SvhCommand::kSetControllerState, 0, buf, kSvhControllerStateBytes) == Xfer::kOk;
  };
  if (!state_packet(svh_disable_all_state())) return "SET_CONTROLLER_STATE (disable all)";
  const bool homed = homed_.load();
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    failed_channel = ch;
    if (exchange_retry(SvhCommand::kGetControlFeedback, ch, nullptr, 0) != Xfer::kOk) return "GET_CONTROL_FEEDBACK";
    svh_put_position_settings(position_settings(ch, !homed), buf);
    if (exchange_retry(SvhCommand::kSetPositionSettings, ch, buf, kSvhSettingsBytes) != Xfer::kOk) return "SET_POSITION_SETTINGS";
    svh_put_current_settings(current_settings(ch), buf);
    if (exchange_retry(SvhCommand::kSetCurrentSettings, ch, buf, kSvhSettingsBytes) != Xfer::kOk) return "SET_CURRENT_SETTINGS";
  }
  failed_channel = -1;
  if (exchange_retry(SvhCommand::kGetFirmwareInfo, 0, nullptr, 0) != Xfer::kOk) return "GET_FIRMWARE_INFO";
  {
    SvhFirmwareInfo fw;
    if (svh_parse_firmware_info(reply_.data(), reply_len_, fw)) {
      std::lock_guard<PiMutex> lock(mutex_);
      firmware_ = fw;
    }
  }
  for (const SvhControllerState& s : svh_fault_reset_sequence()) {
    if (!state_packet(s)) return "SET_CONTROLLER_STATE (fault reset / power up)";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::uint16_t mask = 0;
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    failed_channel = ch;
    mask = static_cast<std::uint16_t>(mask | (1u << ch));
    if (!state_packet(svh_enable_state(mask, false))) return "SET_CONTROLLER_STATE (enable channel)";
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    if (!state_packet(svh_enable_state(mask, true))) return "SET_CONTROLLER_STATE (enable channel, controllers on)";
  }
  failed_channel = -1;
  return nullptr;
}

// ---- set-up ----

void SvhDriver::start() {
  if (running_) return;
  if (thread_.joinable()) thread_.join();
  stop_requested_ = false;
  cycles_ = frames_sent_ = reply_timeouts_ = checksum_errors_ = length_errors_ = garbage_bytes_ = stale_replies_ = 0;
  link_losses_ = reconnects_ = refused_wrong_size_ = refused_unhomed_ = 0;
  for (auto& c : over_current_) c = 0;
  for (auto& c : over_current_ma_) c = 0;
  measured_rate_hz_ = 0.0;
  homed_ = false;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    homed_mask_ = 0;
    calibration_ = {};
    homing_requested_ = false;
    homing_result_ = 0;
    homing_error_.clear();
    link_error_.clear();
    refused_size_ = 0;
    has_command_ = false;
    published_.seq = 0;
    published_.ready = false;
    have_published_feedback_ = false;
  }
  parser_ = SvhParser{};
  sent_count_ = 0;
  mode_ = Mode::kPoll;
  have_feedback_ = false;
  consecutive_timeouts_ = 0;
  back_.seq = 0;
  port_.open(options_.device);  // throws DriverError naming the path
  int ch = -1;
  if (const char* failed = bring_up(ch)) {
    port_.close();
    throw DriverError(name() + ": bring-up: no reply to " + failed +
                      (ch >= 0 ? " for channel " + std::string(svh_channel_name(ch)) : std::string()) + " after " +
                      std::to_string(kSetupTries) + " tries (is the hand powered and on " + options_.device + "?)");
  }
  link_up_ = true;
  start_time_ = rate_window_start_ = clock_type::now();
  rate_window_cycles_ = 0;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void SvhDriver::stop() noexcept {
  {
    std::lock_guard<PiMutex> lock(mutex_);
    stop_requested_ = true;
  }
  wake_.notify_all();
  homing_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  running_ = false;
  link_up_ = false;
  homed_ = false;
  port_.close();
}

void SvhDriver::home() {
  if (!running_ || stop_requested_) throw DriverError(name() + ": home() needs a started driver");
  std::unique_lock<PiMutex> lock(mutex_);
  homing_requested_ = true;
  homing_result_ = 0;
  homing_error_.clear();
  const auto limit = clock_type::now() + seconds(kSvhChannels * (options_.homing_timeout_s + 60.0));
  const bool done = homing_cv_.wait_until(lock, limit, [this] { return homing_result_ != 0 || stop_requested_.load(); });
  if (homing_result_ == 1) return;
  if (stop_requested_) throw DriverError(name() + ": homing interrupted by stop()");
  if (!done) throw DriverError(name() + ": homing did not finish in time");
  throw DriverError(name() + ": " + homing_error_);
}

// ---- the control tick's side ----

void SvhDriver::command(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (a.size() != kSvhChannels) {
    refused_wrong_size_.fetch_add(1, std::memory_order_relaxed);
    refused_size_ = static_cast<long>(a.size());
    return;
  }
  if (!homed_) {
    refused_unhomed_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  for (int i = 0; i < kSvhChannels; ++i) {
    if (!std::isfinite(a[i])) continue;  // keeps the previous target
    const Actuator& act = model_->actuators[static_cast<size_t>(i)];
    command_rad_[i] = std::clamp(a[i], act.min, act.max);
  }
  has_command_ = true;
}

bool SvhDriver::read_state(HandDriverState& out) noexcept {
  bool any_fault = refused_wrong_size_ > 0 || refused_unhomed_ > 0 || reply_timeouts_ > 0 || checksum_errors_ > 0 || length_errors_ > 0 ||
                   garbage_bytes_ > 0 || link_losses_ > 0;
  for (const auto& c : over_current_) any_fault = any_fault || c > 0;
  std::lock_guard<PiMutex> lock(mutex_);
  if (published_.seq == 0) return false;
  copy_state(published_, out);  // no tactile cells: tactile_raw empty, tactile_seq 0
  out.fault = any_fault || homing_result_ == -1;
  return true;
}

bool SvhDriver::read_feedback(SvhFeedbackAll& out) const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (!have_published_feedback_) return false;
  out = published_feedback_;
  return true;
}

std::array<SvhChannelCalibration, kSvhChannels> SvhDriver::calibration() const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  return calibration_;
}

SvhFirmwareInfo SvhDriver::firmware() const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  return firmware_;
}

SvhDriverStats SvhDriver::stats() const noexcept {
  SvhDriverStats s;
  s.cycles = cycles_;
  s.frames_sent = frames_sent_;
  s.reply_timeouts = reply_timeouts_;
  s.checksum_errors = checksum_errors_;
  s.length_errors = length_errors_;
  s.garbage_bytes = garbage_bytes_;
  s.stale_replies = stale_replies_;
  s.link_losses = link_losses_;
  s.reconnects = reconnects_;
  s.refused_wrong_size = refused_wrong_size_;
  s.refused_unhomed = refused_unhomed_;
  for (const auto& c : over_current_) s.over_current += c;
  s.link_up = link_up_;
  s.homed = homed_;
  return s;
}

std::vector<std::string> SvhDriver::faults() const {
  std::vector<std::string> out;
  const std::string n = name();
  if (const auto k = reply_timeouts_.load(); k > 0)
    out.push_back(n + ": reply timeout: " + std::to_string(k) + " repl" + (k == 1 ? "y" : "ies") + " missing after " +
                  fmt_ms(options_.reply_timeout_s) + " (last to " + std::string(svh_command_name(timeout_command_)) + ")");
  if (const auto k = checksum_errors_.load(); k > 0)
    out.push_back(n + ": checksum: " + std::to_string(k) + " received frame(s) with a bad checksum");
  if (const auto k = length_errors_.load(); k > 0)
    out.push_back(n + ": framing: " + std::to_string(k) + " frame header(s) with a length over " + std::to_string(kSvhMaxDataBytes) +
                  " bytes");
  if (const auto k = garbage_bytes_.load(); k > 0)
    out.push_back(n + ": framing: " + std::to_string(k) + " byte(s) outside any valid frame discarded");
  std::string link_error, homing_error;
  long refused_size = 0;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    link_error = link_error_;
    if (homing_result_ == -1) homing_error = homing_error_;
    refused_size = refused_size_;
  }
  if (const auto k = link_losses_.load(); k > 0)
    out.push_back(n + ": link lost " + std::to_string(k) + " time(s), reconnected " + std::to_string(reconnects_.load()) + " time(s)" +
                  (link_up_ ? "" : ", currently down") + "; last: " + link_error);
  for (int ch = 0; ch < kSvhChannels; ++ch)
    if (const auto k = over_current_[static_cast<size_t>(ch)].load(); k > 0)
      out.push_back(n + ": over current: " + std::string(svh_channel_name(ch)) + " read " +
                    std::to_string(over_current_ma_[static_cast<size_t>(ch)].load()) + " mA, over its " +
                    std::to_string(static_cast<int>(options_.current_limit_ma[static_cast<size_t>(ch)])) + " mA limit, in " +
                    std::to_string(k) + " sample(s)");
  if (const auto k = refused_wrong_size_.load(); k > 0)
    out.push_back(n + ": command refused " + std::to_string(k) + " time(s): last one had " + std::to_string(refused_size) +
                  " actuator values, expected " + std::to_string(kSvhChannels));
  if (const auto k = refused_unhomed_.load(); k > 0)
    out.push_back(n + ": command refused " + std::to_string(k) + " time(s): the hand is not homed (call home())");
  if (!homing_error.empty()) out.push_back(n + ": " + homing_error);
  return out;
}

// ---- the I/O thread ----

bool SvhDriver::wait_or_stop(clock_type::time_point until) noexcept {
  std::unique_lock<PiMutex> lock(mutex_);
  wake_.wait_until(lock, until, [this] { return stop_requested_.load(); });
  return !stop_requested_;
}

void SvhDriver::run() noexcept {
  const auto period = seconds(1.0 / options_.rate_hz);
  auto next = clock_type::now();
  while (!stop_requested_) {
    if (!link_up_) {
      if (!reconnect()) break;  // stopping
      next = clock_type::now();
      continue;
    }
    cycle(clock_type::now());
    next += period;
    const auto now = clock_type::now();
    if (now - next > period) next = now;  // fell behind: do not try to catch up
    if (!wait_or_stop(next)) break;
  }
  if (link_up_) {  // leave the hand with its motors off
    std::uint8_t buf[kSvhControllerStateBytes];
    svh_put_controller_state(svh_disable_all_state(), buf);
    exchange(SvhCommand::kSetControllerState, 0, buf, kSvhControllerStateBytes, std::min(options_.reply_timeout_s, 0.02));
  }
  port_.close();
  link_up_ = false;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    if (homing_requested_ || homing_result_ == 0) homing_cv_.notify_all();
  }
}

void SvhDriver::cycle(clock_type::time_point now) noexcept {
  bool start_homing = false;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    if (homing_requested_ && have_feedback_) {
      homing_requested_ = false;
      start_homing = true;
    }
    if (mode_ == Mode::kCommand && has_command_) {
      for (int i = 0; i < kSvhChannels; ++i) command_local_[static_cast<size_t>(i)] = command_rad_[i];
      has_command_ = false;
    }
  }
  if (start_homing) {
    homed_ = false;
    {
      std::lock_guard<PiMutex> lock(mutex_);
      homed_mask_ = 0;
    }
    target_ticks_ = feedback_.position_ticks;  // everything holds where it is
    homing_index_ = 0;
    homing_hits_ = 0;
    homing_step_start_ = now;
    homing_last_ticks_ = feedback_.position_ticks[static_cast<size_t>(svh_homing_order()[0])];
    mode_ = Mode::kHoming;
  }
  if (mode_ == Mode::kHoming) {
    const int ch = svh_homing_order()[static_cast<size_t>(homing_index_)];
    target_ticks_[static_cast<size_t>(ch)] =
        home_settings_[static_cast<size_t>(ch)].direction > 0 ? kHomingTargetTicks : -kHomingTargetTicks;
  } else if (mode_ == Mode::kCommand) {
    std::array<SvhChannelCalibration, kSvhChannels> cal;
    {
      std::lock_guard<PiMutex> lock(mutex_);
      cal = calibration_;
    }
    for (size_t i = 0; i < kSvhChannels; ++i) target_ticks_[i] = cal[i].clamp(cal[i].to_ticks(command_local_[i]));
  }
  Xfer r;
  if (mode_ == Mode::kPoll) {
    r = exchange(SvhCommand::kGetControlFeedbackAll, 0, nullptr, 0, options_.reply_timeout_s);
  } else {
    svh_put_control_command_all(target_ticks_, payload_.data());
    r = exchange(SvhCommand::kSetControlCommandAll, 0, payload_.data(), 4 * kSvhChannels, options_.reply_timeout_s);
  }
  const auto t = clock_type::now();
  if (r == Xfer::kLinkError) {
    link_lost(false);
    return;
  }
  if (r == Xfer::kTimeout) {
    if (++consecutive_timeouts_ >= options_.link_loss_timeouts) link_lost(true);
    return;
  }
  if (!svh_parse_feedback_all(reply_.data(), reply_len_, feedback_)) {  // a short reply: count it as missing
    reply_timeouts_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  consecutive_timeouts_ = 0;
  have_feedback_ = true;
  cycles_.fetch_add(1, std::memory_order_relaxed);
  ++rate_window_cycles_;
  if (elapsed_s(rate_window_start_, t) >= 0.5) {
    measured_rate_hz_ = static_cast<double>(rate_window_cycles_) / elapsed_s(rate_window_start_, t);
    rate_window_start_ = t;
    rate_window_cycles_ = 0;
  }
  on_feedback(t);
}

void SvhDriver::on_feedback(clock_type::time_point now) noexcept {
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const int i_ma = feedback_.current_ma[static_cast<size_t>(ch)];
    if (std::abs(static_cast<double>(i_ma)) > options_.current_limit_ma[static_cast<size_t>(ch)]) {
      over_current_[static_cast<size_t>(ch)].fetch_add(1, std::memory_order_relaxed);
      over_current_ma_[static_cast<size_t>(ch)] = i_ma;
    }
  }
  if (mode_ == Mode::kHoming) homing_step(now);
  publish(now);
}

void SvhDriver::homing_step(clock_type::time_point now) noexcept {
  const int ch = svh_homing_order()[static_cast<size_t>(homing_index_)];
  const auto c = static_cast<size_t>(ch);
  const SvhHomeSettings& h = home_settings_[c];
  const double threshold_ma = h.reset_current_factor * options_.current_limit_ma[c];
  if (std::abs(static_cast<double>(feedback_.current_ma[c])) > threshold_ma) ++homing_hits_;
  else homing_hits_ = 0;
  // The timeout runs while the encoder stands still (as the library does): a slow finger on a long way
  // to its stop is not cut short.
  if (feedback_.position_ticks[c] != homing_last_ticks_) homing_step_start_ = now;
  homing_last_ticks_ = feedback_.position_ticks[c];
  if (homing_hits_ >= kSvhHardStopSamples) {
    const SvhChannelCalibration cal = svh_calibrate(h, feedback_.position_ticks[c]);
    {
      std::lock_guard<PiMutex> lock(mutex_);
      calibration_[c] = cal;
      homed_mask_ = static_cast<std::uint16_t>(homed_mask_ | (1u << ch));
    }
    target_ticks_[c] = cal.home_ticks;  // goes home while the next channel homes
    homing_hits_ = 0;
    homing_step_start_ = now;
    homing_last_ticks_ =
        feedback_
            .position_ticks[static_cast<size_t>(svh_homing_order()[static_cast<size_t>(std::min(homing_index_ + 1, kSvhChannels - 1))])];
    if (++homing_index_ == kSvhChannels) finish_homing(true, -1);
    return;
  }
  if (elapsed_s(homing_step_start_, now) > options_.homing_timeout_s) {
    target_ticks_[c] = feedback_.position_ticks[c];  // stop pushing
    finish_homing(false, ch);
  }
}

void SvhDriver::finish_homing(bool ok, int channel) noexcept {
  if (!ok) {
    mode_ = Mode::kHold;
    std::string why;
    try {
      if (channel >= 0) {
        const auto c = static_cast<size_t>(channel);
        char num[32];
        std::snprintf(num, sizeof num, "%.1f", options_.homing_timeout_s);
        why = "homing: " + std::string(svh_channel_name(channel)) + " found no hard stop: the encoder stood still for " + num + " s at " +
              std::to_string(feedback_.position_ticks[c]) + " ticks, " + std::to_string(feedback_.current_ma[c]) +
              " mA (the stop needs |current| > " +
              std::to_string(static_cast<int>(home_settings_[c].reset_current_factor * options_.current_limit_ma[c])) + " mA on " +
              std::to_string(kSvhHardStopSamples) + " replies in a row)";
      } else {
        why = "homing: the link was lost";
      }
    } catch (...) {}
    std::lock_guard<PiMutex> lock(mutex_);
    homing_error_ = std::move(why);
    homing_result_ = -1;
    homing_cv_.notify_all();
    return;
  }
  // The normal speed from now on.
  std::uint8_t buf[kSvhSettingsBytes];
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    svh_put_position_settings(position_settings(ch, false), buf);
    exchange_retry(SvhCommand::kSetPositionSettings, ch, buf, kSvhSettingsBytes);
  }
  {
    std::lock_guard<PiMutex> lock(mutex_);
    for (int i = 0; i < kSvhChannels; ++i) {
      const auto c = static_cast<size_t>(i);
      const Actuator& act = model_->actuators[c];
      command_rad_[i] = std::clamp(calibration_[c].to_rad(target_ticks_[c]), act.min, act.max);
      command_local_[c] = command_rad_[i];
    }
    has_command_ = false;
    homing_result_ = 1;
    homed_ = true;
  }
  mode_ = Mode::kCommand;
  homing_cv_.notify_all();
}

void SvhDriver::publish(clock_type::time_point now) noexcept {
  std::uint16_t mask;
  std::array<SvhChannelCalibration, kSvhChannels> cal;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    mask = homed_mask_;
    cal = calibration_;
  }
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const auto c = static_cast<size_t>(ch);
    back_.actuators[ch] = (mask & (1u << ch)) ? cal[c].to_rad(feedback_.position_ticks[c]) : std::nan("");
  }
  joints_from_actuators(back_.actuators, back_.q);
  back_.t_s = elapsed_s(start_time_, now);
  back_.seq += 1;
  back_.ready = homed_ && mode_ == Mode::kCommand;
  std::lock_guard<PiMutex> lock(mutex_);
  std::swap(published_.actuators, back_.actuators);
  std::swap(published_.q, back_.q);
  published_.t_s = back_.t_s;
  published_.seq = back_.seq;
  published_.ready = back_.ready;
  published_feedback_ = feedback_;
  have_published_feedback_ = true;
}

void SvhDriver::joints_from_actuators(const Eigen::VectorXd& a, Eigen::VectorXd& q) const noexcept {
  // The couplings as the kinematics evaluate them (knots, clamped to each joint's limits; a NaN
  // channel — not homed — gives NaN joints).
  const HandModel& m = *model_;
  for (int qi = 0; qi < m.num_q(); ++qi) {
    const Coupling& c = m.couplings[static_cast<size_t>(qi)];
    q[qi] = evaluate_coupling(c, m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(qi)])], c.actuator >= 0 ? a[c.actuator] : 0.0,
                              nullptr);
  }
}

// ---- link loss ----

void SvhDriver::link_lost(bool from_timeouts) noexcept {
  link_up_ = false;
  link_losses_.fetch_add(1, std::memory_order_relaxed);
  try {
    std::string why = from_timeouts ? std::to_string(consecutive_timeouts_) + " replies in a row missing" : port_.last_error();
    std::lock_guard<PiMutex> lock(mutex_);
    link_error_ = std::move(why);
  } catch (...) {}
  consecutive_timeouts_ = 0;
  port_.close();
  if (mode_ == Mode::kHoming) {
    target_ticks_ = feedback_.position_ticks;
    finish_homing(false, -1);
  }
}

bool SvhDriver::reconnect() noexcept {
  double backoff = options_.reconnect_backoff_s;
  while (true) {
    if (!wait_or_stop(clock_type::now() + seconds(backoff))) return false;
    backoff = std::min(2.0 * backoff, options_.reconnect_backoff_max_s);
    try {
      port_.open(options_.device);
    } catch (const std::exception& e) {
      try {
        std::string why = std::string("reopen: ") + e.what();
        std::lock_guard<PiMutex> lock(mutex_);
        link_error_ = std::move(why);
      } catch (...) {}
      continue;
    }
    parser_.reset();
    int ch = -1;
    if (const char* failed = bring_up(ch)) {
      if (stop_requested_) return false;
      try {
        std::string why = std::string("reopened, but no reply to ") + failed;
        std::lock_guard<PiMutex> lock(mutex_);
        link_error_ = std::move(why);
      } catch (...) {}
      port_.close();
      continue;
    }
    reconnects_.fetch_add(1, std::memory_order_relaxed);
    consecutive_timeouts_ = 0;
    link_up_ = true;  // the mode is kept: commanding (homed), holding (failed homing) or polling
    return true;
  }
}

}  // namespace telegrasp
