#include "support/svh_peer.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace telegrasp::test {
namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Little-endian helpers of the peer's own (independent of svh_protocol.cpp's).
void le32(std::uint8_t* p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}
void le16(std::uint8_t* p, int v) {
  const auto u = static_cast<std::uint16_t>(v);
  p[0] = static_cast<std::uint8_t>(u & 0xFF);
  p[1] = static_cast<std::uint8_t>(u >> 8);
}
std::int32_t rd32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                                   (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24));
}
std::uint16_t rd16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }

}  // namespace

SvhPeerOptions svh_peer_default_options() {
  SvhPeerOptions o;
  const auto& home = svh_default_home_settings();
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const auto c = static_cast<size_t>(ch);
    const SvhHomeSettings& h = home[c];
    const std::int32_t stop = 7000 * ch - 31000 + 123;  // the homing stop, different per channel
    if (h.direction > 0) {
      o.stop_max_ticks[c] = stop;
      o.stop_min_ticks[c] = stop + h.min_offset_ticks - 3000;
      o.start_ticks[c] = stop - 4000;
    } else {
      o.stop_min_ticks[c] = stop;
      o.stop_max_ticks[c] = stop + h.max_offset_ticks + 3000;
      o.start_ticks[c] = stop + 4000;
    }
  }
  return o;
}

SvhPeer::SvhPeer(const SvhPeerOptions& options) : options_(options) {
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const auto c = static_cast<size_t>(ch);
    pos_[c] = options_.start_ticks[c];
    target_[c] = options_.start_ticks[c];
    cur_settings_[c].wmx = 500.0f;
    cur_settings_[c].wmn = -500.0f;
  }
  clear_seen();
  char tmpl[] = "/tmp/svh_peer_XXXXXX";
  if (::mkdtemp(tmpl) == nullptr) throw std::runtime_error(std::string("svh peer: mkdtemp: ") + std::strerror(errno));
  dir_ = tmpl;
  link_path_ = dir_ + "/ttySVH0";
  open_pty();
  thread_ = std::thread([this] { run(); });
}

SvhPeer::~SvhPeer() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  close_pty();
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void SvhPeer::open_pty() {
  termios tio{};
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  int m = -1, s = -1;
  char name[256] = {0};
  if (::openpty(&m, &s, name, &tio, nullptr) != 0) throw std::runtime_error(std::string("svh peer: openpty: ") + std::strerror(errno));
  ::fcntl(m, F_SETFL, ::fcntl(m, F_GETFL) | O_NONBLOCK);
  master_ = m;
  slave_ = s;  // kept open: the master then never reads EIO while the driver reconnects
  std::error_code ec;
  std::filesystem::remove(link_path_, ec);
  std::filesystem::create_symlink(name, link_path_);
}

void SvhPeer::close_pty() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
  std::error_code ec;
  std::filesystem::remove(link_path_, ec);
}

// ---- observers ----

std::int32_t SvhPeer::position(int ch) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<std::int32_t>(std::lround(pos_.at(static_cast<size_t>(ch))));
}
std::int32_t SvhPeer::target(int ch) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return target_.at(static_cast<size_t>(ch));
}
std::uint16_t SvhPeer::enabled_mask() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (ctrl_.pos_ctrl == 0 || ctrl_.cur_ctrl == 0 || (ctrl_.pwm_reset & 0x200) == 0) return 0;
  return static_cast<std::uint16_t>(ctrl_.pwm_reset & 0x1FF);
}
std::uint64_t SvhPeer::frames(SvhCommand cmd) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_[static_cast<size_t>(cmd)];
}
std::uint64_t SvhPeer::frames_while_silent(SvhCommand cmd) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return silent_frames_[static_cast<size_t>(cmd)];
}
std::uint64_t SvhPeer::bad_frames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bad_frames_;
}
std::uint64_t SvhPeer::host_frames_not_72_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return not_72_;
}
std::vector<SvhPeerStateRecord> SvhPeer::controller_states() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ctrl_history_;
}
SvhPositionSettings SvhPeer::position_settings(int ch) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pos_settings_.at(static_cast<size_t>(ch));
}
SvhCurrentSettings SvhPeer::current_settings(int ch) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cur_settings_.at(static_cast<size_t>(ch));
}
std::pair<std::int32_t, std::int32_t> SvhPeer::target_range_seen(int ch) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return seen_.at(static_cast<size_t>(ch));
}
void SvhPeer::clear_seen() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& s : seen_) s = {std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min()};
}

// ---- fault injection ----

void SvhPeer::drop_replies(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  drop_ = n;
}
void SvhPeer::corrupt_replies(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  corrupt_ = n;
}
void SvhPeer::inject_garbage(const std::vector<std::uint8_t>& bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  garbage_.insert(garbage_.end(), bytes.begin(), bytes.end());
}
void SvhPeer::set_silent(bool silent) {
  std::lock_guard<std::mutex> lock(mutex_);
  silent_ = silent;
}
void SvhPeer::set_current_override(int ch, std::optional<int> current_ma) {
  std::lock_guard<std::mutex> lock(mutex_);
  current_override_.at(static_cast<size_t>(ch)) = current_ma;
}
void SvhPeer::hang_up() {
  request_ = 1;
  while (request_ != 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
}
void SvhPeer::resume() {
  request_ = 2;
  while (request_ != 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
}

// ---- the hand ----

void SvhPeer::run() {
  double last = now_s();
  std::uint8_t buf[512];
  while (running_) {
    if (const int r = request_.load(); r != 0) {
      if (r == 1) close_pty();
      else if (master_ < 0) open_pty();
      pstate_ = 0;
      request_ = 0;
    }
    if (master_ < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    } else {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 1) > 0 && (p.revents & POLLIN)) {
        const ssize_t n = ::read(master_, buf, sizeof buf);
        const double t = now_s();
        for (ssize_t i = 0; i < n; ++i) byte(buf[i], t);
      }
    }
    const double t = now_s();
    std::lock_guard<std::mutex> lock(mutex_);
    move(t - last);
    last = t;
  }
}

void SvhPeer::byte(std::uint8_t b, double t) {
  switch (pstate_) {
    case 0:
      if (b == 0x4C) pstate_ = 1;
      break;
    case 1: pstate_ = b == 0xAA ? 2 : (b == 0x4C ? 1 : 0); break;
    case 2: p_index_ = b, pstate_ = 3; break;
    case 3: p_address_ = b, pstate_ = 4; break;
    case 4: p_len_ = b, pstate_ = 5; break;
    case 5:
      p_len_ |= static_cast<std::size_t>(b) << 8;
      p_got_ = 0;
      if (p_len_ > p_data_.size()) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++bad_frames_;
        pstate_ = 0;
      } else {
        pstate_ = p_len_ == 0 ? 7 : 6;
      }
      break;
    case 6:
      p_data_[p_got_++] = b;
      if (p_got_ == p_len_) pstate_ = 7;
      break;
    case 7: p_ck1_ = b, pstate_ = 8; break;
    case 8: {
      pstate_ = 0;
      unsigned sum = 0, x = 0;
      for (std::size_t i = 0; i < p_len_; ++i) sum += p_data_[i], x ^= p_data_[i];
      if ((sum & 0xFF) != p_ck1_ || x != b) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++bad_frames_;
        break;
      }
      handle(p_index_, p_address_, p_data_.data(), p_len_, t);
      break;
    }
    default: pstate_ = 0;
  }
}

SvhFeedbackAll SvhPeer::feedback_locked() const {
  SvhFeedbackAll f;
  for (size_t c = 0; c < kSvhChannels; ++c) {
    f.position_ticks[c] = static_cast<std::int32_t>(std::lround(pos_[c]));
    f.current_ma[c] = static_cast<std::int16_t>(current_override_[c] ? *current_override_[c] : current_[c]);
  }
  return f;
}

void SvhPeer::handle(std::uint8_t index, std::uint8_t address, const std::uint8_t* data, std::size_t n, double t) {
  const int cmd = address & 0x0F, ch = address >> 4;
  std::uint8_t out[64] = {0};
  std::size_t len = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (n + kSvhFrameOverhead != kSvhHostFrameBytes) ++not_72_;
    if (silent_) {
      ++silent_frames_[static_cast<size_t>(cmd)];
      return;
    }
    ++frames_[static_cast<size_t>(cmd)];
    const bool per_channel_ok = ch >= 0 && ch < kSvhChannels;
    auto put_all = [&] {
      const SvhFeedbackAll f = feedback_locked();
      for (size_t c = 0; c < kSvhChannels; ++c) le32(out + 4 * c, f.position_ticks[c]);
      for (size_t c = 0; c < kSvhChannels; ++c) le16(out + 36 + 2 * c, f.current_ma[c]);
      len = 54;
    };
    auto put_one = [&] {
      const SvhFeedbackAll f = feedback_locked();
      le32(out, f.position_ticks[static_cast<size_t>(ch)]);
      le16(out + 4, f.current_ma[static_cast<size_t>(ch)]);
      len = 6;
    };
    switch (cmd) {
      case 0x00:
        if (!per_channel_ok) return;
        put_one();
        break;
      case 0x01:
        if (!per_channel_ok || n < 4) return;
        target_[static_cast<size_t>(ch)] = rd32(data);
        put_one();
        break;
      case 0x02: put_all(); break;
      case 0x03:
        if (n < 36) return;
        for (size_t c = 0; c < kSvhChannels; ++c) {
          target_[c] = rd32(data + 4 * c);
          seen_[c].first = std::min(seen_[c].first, target_[c]);
          seen_[c].second = std::max(seen_[c].second, target_[c]);
        }
        put_all();
        break;
      case 0x04:
      case 0x06: {
        if (!per_channel_ok) return;
        const auto c = static_cast<size_t>(ch);
        len = cmd == 0x04 ? svh_put_position_settings(pos_settings_[c], out) : svh_put_current_settings(cur_settings_[c], out);
        break;
      }
      case 0x05:
      case 0x07: {
        if (!per_channel_ok || n < 40) return;
        float v[10];
        for (int i = 0; i < 10; ++i) {
          const auto u = static_cast<std::uint32_t>(rd32(data + 4 * i));
          std::memcpy(&v[i], &u, 4);
        }
        const auto c = static_cast<size_t>(ch);
        if (cmd == 0x05) pos_settings_[c] = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
        else cur_settings_[c] = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
        std::memcpy(out, data, 40);
        len = 40;
        break;
      }
      case 0x08: len = svh_put_controller_state(ctrl_, out); break;
      case 0x09: {
        if (n < 12) return;
        ctrl_ = {rd16(data), rd16(data + 2), rd16(data + 4), rd16(data + 6), rd16(data + 8), rd16(data + 10)};
        ctrl_history_.push_back({t, ctrl_});
        std::memcpy(out, data, 12);
        len = 12;
        break;
      }
      case 0x0A:
      case 0x0B:
        for (size_t c = 0; c < kSvhChannels; ++c) le32(out + 4 * c, 1);
        len = 36;
        break;
      case 0x0C:
        std::memcpy(out, "svh", 4);
        le16(out + 4, options_.firmware_major);
        le16(out + 6, options_.firmware_minor);
        std::snprintf(reinterpret_cast<char*>(out + 8), 48, "telegrasp svh peer");
        len = 56;
        break;
      default: return;
    }
  }
  reply(index, address, out, len);
}

void SvhPeer::reply(std::uint8_t index, std::uint8_t address, const std::uint8_t* data, std::size_t n) {
  std::vector<std::uint8_t> bytes;
  bool corrupt = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (drop_ > 0) {
      --drop_;
      return;
    }
    corrupt = corrupt_ > 0;
    if (corrupt) --corrupt_;
    bytes.swap(garbage_);
  }
  const std::size_t start = bytes.size();
  bytes.resize(start + n + kSvhFrameOverhead);
  std::uint8_t* f = bytes.data() + start;
  f[0] = 0x4C;
  f[1] = 0xAA;
  f[2] = index;
  f[3] = address;
  le16(f + 4, static_cast<int>(n));
  unsigned sum = 0, x = 0;
  for (std::size_t i = 0; i < n; ++i) f[6 + i] = data[i], sum += data[i], x ^= data[i];
  f[6 + n] = static_cast<std::uint8_t>((sum + (corrupt ? 1 : 0)) & 0xFF);
  f[7 + n] = static_cast<std::uint8_t>(x);
  std::size_t done = 0;
  while (done < bytes.size() && master_ >= 0) {
    const ssize_t w = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (w <= 0) break;  // the driver is gone or not reading: the reply is lost, as on a real line
    done += static_cast<std::size_t>(w);
  }
}

void SvhPeer::move(double dt_s) {
  const bool power = ctrl_.pos_ctrl != 0 && ctrl_.cur_ctrl != 0 && (ctrl_.pwm_reset & 0x200) != 0;
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const auto c = static_cast<size_t>(ch);
    const bool on = power && (ctrl_.pwm_reset & (1u << ch)) != 0;
    const double lo = options_.stop_min_ticks[c], hi = options_.stop_max_ticks[c];
    const double goal = std::clamp(static_cast<double>(target_[c]), lo, hi);
    const double stop_current = 0.95 * std::abs(static_cast<double>(cur_settings_[c].wmx));
    if (!on) {
      current_[c] = 0;
      continue;
    }
    const double step = options_.speed_ticks_per_s * dt_s;
    const double d = goal - pos_[c];
    if (std::abs(d) > 0.5) {
      pos_[c] += std::clamp(d, -step, step);
      current_[c] = d > 0 ? options_.free_current_ma : -options_.free_current_ma;
    } else {
      pos_[c] = goal;
      if (target_[c] > hi && pos_[c] >= hi) current_[c] = static_cast<int>(stop_current);
      else if (target_[c] < lo && pos_[c] <= lo) current_[c] = -static_cast<int>(stop_current);
      else current_[c] = 0;
    }
  }
}

}  // namespace telegrasp::test
