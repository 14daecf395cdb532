#include "telegrasp/operator/udp_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sodium.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "telegrasp/util/excerpt.hpp"

static_assert(telegrasp::kLinkKeyBytes == crypto_auth_KEYBYTES, "crypto_auth key size");
static_assert(telegrasp::kLinkTagBytes == crypto_auth_BYTES, "crypto_auth tag size");
static_assert(sizeof(sockaddr_in) == 16, "sockaddr_in storage");
static_assert(sizeof(double) == 8 && std::numeric_limits<double>::is_iec559, "IEEE-754 doubles");

namespace telegrasp {
namespace {

void ensure_sodium() {
  static const int rc = sodium_init();  // thread-safe once; sodium_init itself is idempotent
  if (rc < 0) throw LinkError("libsodium: sodium_init() failed");
}

// ---- little-endian primitives ----
void put_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t get_u64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
void put_f64(std::uint8_t* p, double d) noexcept {
  std::uint64_t v = 0;
  std::memcpy(&v, &d, 8);
  put_u64(p, v);
}
double get_f64(const std::uint8_t* p) noexcept {
  const std::uint64_t v = get_u64(p);
  double d = 0.0;
  std::memcpy(&d, &v, 8);
  return d;
}

std::uint64_t realtime_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

std::string os_error(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }

// ---- addresses ----
// The problem with an address (empty: none); sa is filled in when it parses.
std::string address_problem(const std::string& address, std::uint16_t port, bool allow_remote, sockaddr_in& sa) {
  sa = sockaddr_in{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port);
  const std::string a = address == "localhost" ? "127.0.0.1" : address;
  if (inet_pton(AF_INET, a.c_str(), &sa.sin_addr) != 1)
    return telegrasp::quoted(address) + " is not a dotted IPv4 address (expected e.g. 127.0.0.1 or localhost; IPv6 is not supported)";
  if ((ntohl(sa.sin_addr.s_addr) >> 24) != 127 && !allow_remote)
    return telegrasp::quoted(address) +
           " is not a loopback address; binding or sending beyond this machine needs allow_remote = true "
           "(the link authenticates but does not encrypt)";
  return {};
}
sockaddr_in parse_checked(const std::string& address, std::uint16_t port, const std::string& field, bool allow_remote) {
  sockaddr_in sa{};
  if (const std::string e = address_problem(address, port, allow_remote, sa); !e.empty()) throw LinkError(field + ": " + e);
  return sa;
}
std::string describe(const sockaddr_in& sa) {
  char buf[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &sa.sin_addr, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(ntohs(sa.sin_port));
}
std::array<std::uint8_t, 16> store(const sockaddr_in& sa) {
  std::array<std::uint8_t, 16> out{};
  std::memcpy(out.data(), &sa, sizeof sa);
  return out;
}
sockaddr_in load(const std::array<std::uint8_t, 16>& bytes) noexcept {
  sockaddr_in sa{};
  std::memcpy(&sa, bytes.data(), sizeof sa);
  return sa;
}

// Opens a non-blocking UDP socket bound to sa; returns the fd and sets port to the bound port.
int open_bound_socket(const sockaddr_in& sa, std::uint16_t& port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw LinkError("udp socket: " + os_error(errno));
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
    const int err = errno;
    ::close(fd);
    throw LinkError("udp bind to " + describe(sa) + ": " + os_error(err));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len);
  port = ntohs(bound.sin_port);
  return fd;
}

bool known_kind(std::uint8_t k) { return k >= 1 && k <= 4; }
std::size_t size_of_kind(LinkKind k) {
  switch (k) {
    case LinkKind::kSample: return kSampleDatagramBytes;
    case LinkKind::kFeedback: return kFeedbackDatagramBytes;
    case LinkKind::kStationHeartbeat:
    case LinkKind::kServiceHeartbeat: return kHeartbeatDatagramBytes;
  }
  return 0;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::string link_address_problem(const std::string& address, bool allow_remote) {
  sockaddr_in sa{};
  return address_problem(address, 0, allow_remote, sa);
}

// ================================ keys ================================

LinkKey::~LinkKey() { sodium_memzero(bytes_.data(), bytes_.size()); }

bool LinkKey::valid() const noexcept {
  std::uint8_t acc = 0;
  for (std::uint8_t b : bytes_) acc = static_cast<std::uint8_t>(acc | b);
  return acc != 0;
}

LinkKey LinkKey::from_bytes(std::span<const std::uint8_t, kLinkKeyBytes> bytes, const std::string& what) {
  LinkKey k;
  std::memcpy(k.bytes_.data(), bytes.data(), kLinkKeyBytes);
  if (!k.valid())
    throw LinkError(what + ": the key is all zeros (expected 32 random bytes, e.g. from `head -c32 /dev/urandom | xxd -p -c64`)");
  return k;
}

LinkKey LinkKey::from_hex(std::string_view hex, const std::string& what) {
  const auto b = hex.find_first_not_of(" \t\r\n");
  const auto e = hex.find_last_not_of(" \t\r\n");
  const std::string_view h = b == std::string_view::npos ? std::string_view{} : hex.substr(b, e - b + 1);
  if (h.size() != 2 * kLinkKeyBytes)
    throw LinkError(what + ": expected " + std::to_string(2 * kLinkKeyBytes) + " hex digits (a 32-byte key), got " +
                    std::to_string(h.size()) + " characters");
  std::array<std::uint8_t, kLinkKeyBytes> raw{};
  for (std::size_t i = 0; i < kLinkKeyBytes; ++i) {
    const int hi = hex_value(h[2 * i]), lo = hex_value(h[2 * i + 1]);
    if (hi < 0 || lo < 0) {
      sodium_memzero(raw.data(), raw.size());
      throw LinkError(what + ": character " + std::to_string(2 * i + (hi < 0 ? 1 : 2)) + " is not a hex digit (expected 0-9, a-f)");
    }
    raw[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  LinkKey k = from_bytes(raw, what);
  sodium_memzero(raw.data(), raw.size());
  return k;
}

LinkKey LinkKey::from_file(const std::filesystem::path& path) {
  const std::string file = telegrasp::quoted(path.string());  // for messages
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw LinkError(file + ": cannot read key file: " + os_error(errno));
  if (!S_ISREG(st.st_mode)) throw LinkError(file + ": key file is not a regular file");
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0)
    throw LinkError(file + ": key file is accessible by group or others (mode " + [&] {
      std::ostringstream m;
      m << std::oct << (st.st_mode & 0777);
      return m.str();
    }() + "); expected owner-only, chmod 600");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LinkError(file + ": cannot open key file");
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (content.size() > 4096) throw LinkError(file + ": key file too large (expected 32 raw bytes or 64 hex digits)");
  if (content.size() == kLinkKeyBytes) {
    std::array<std::uint8_t, kLinkKeyBytes> raw{};
    std::memcpy(raw.data(), content.data(), kLinkKeyBytes);
    sodium_memzero(content.data(), content.size());
    LinkKey k = from_bytes(raw, file);
    sodium_memzero(raw.data(), raw.size());
    return k;
  }
  try {
    LinkKey k = from_hex(content, file + " (expected 32 raw bytes or 64 hex digits)");
    sodium_memzero(content.data(), content.size());
    return k;
  } catch (...) {
    sodium_memzero(content.data(), content.size());
    throw;
  }
}

LinkKey LinkKey::generate() {
  ensure_sodium();
  LinkKey k;
  do randombytes_buf(k.bytes_.data(), k.bytes_.size());
  while (!k.valid());
  return k;
}

std::string LinkKey::to_hex() const {
  std::string s(2 * kLinkKeyBytes, '0');
  static constexpr char kDigits[] = "0123456789abcdef";
  for (std::size_t i = 0; i < kLinkKeyBytes; ++i) {
    s[2 * i] = kDigits[bytes_[i] >> 4];
    s[2 * i + 1] = kDigits[bytes_[i] & 15];
  }
  return s;
}

// ================================ codec ================================
//
// Sample payload (290 bytes, offsets from the payload start):
//   0    f64  t (s)
//   8    u8   fingers (bits 0..4; bits 5..7 must be 0)
//   9    u8   flags (bit 0: has_glove; bits 1..7 must be 0)
//   10   f64[5][3] p_D, finger-major, x y z (m); absent fingers sent as sent (normally 0)
//   130  f64[20] glove_q (rad)
// Feedback payload (135 bytes):
//   0    f64  t_s
//   8    u8   fingers (bits 0..4)
//   9    u8   kinds (bit 0 force, bit 1 vibration; bits 2..7 must be 0)
//   10   f64[5][3] force_N (N, master frame)
//   130  u8[5] vibration_level (each 0..4)

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kTooShort: return "bad_length";
    case DecodeStatus::kAuthFailed: return "auth_failed";
    case DecodeStatus::kBadVersion: return "bad_version";
    case DecodeStatus::kBadKind: return "bad_kind";
    case DecodeStatus::kBadSize: return "bad_size";
    case DecodeStatus::kBadPayload: return "bad_payload";
  }
  return "?";
}

LinkCodec::LinkCodec(const LinkKey& key) {
  ensure_sodium();
  if (!key.valid()) throw LinkError("link key: not set or all zeros (load one with LinkKey::from_hex or from_file)");
  key_ = key.bytes();
}

LinkCodec::~LinkCodec() { sodium_memzero(key_.data(), key_.size()); }

void LinkCodec::tag(std::uint8_t* data, std::size_t n) const noexcept { crypto_auth(data + n, data, n, key_.data()); }

namespace {
void put_header(std::uint8_t* p, LinkKind kind, std::uint64_t seq, std::uint64_t t_ns) noexcept {
  p[0] = kLinkVersion;
  p[1] = static_cast<std::uint8_t>(kind);
  put_u64(p + 2, seq);
  put_u64(p + 10, t_ns);
}
}  // namespace

std::size_t LinkCodec::encode_sample(std::uint64_t seq, std::uint64_t t_ns, const OperatorSample& s, LinkBuffer& buf) const noexcept {
  std::uint8_t* p = buf.data();
  put_header(p, LinkKind::kSample, seq, t_ns);
  std::uint8_t* q = p + kLinkHeaderBytes;
  put_f64(q, s.t);
  q[8] = static_cast<std::uint8_t>(s.fingers & 0x1F);
  q[9] = s.has_glove ? 1 : 0;
  q += 10;
  for (int f = 0; f < kNumOperatorFingers; ++f)
    for (int a = 0; a < 3; ++a, q += 8) put_f64(q, s.p_D[static_cast<std::size_t>(f)][a]);
  for (double v : s.glove_q) {
    put_f64(q, v);
    q += 8;
  }
  const std::size_t n = kLinkHeaderBytes + kSamplePayloadBytes;
  tag(p, n);
  return n + kLinkTagBytes;
}

std::size_t LinkCodec::encode_feedback(std::uint64_t seq, std::uint64_t t_ns, const OperatorFeedback& fb, LinkBuffer& buf) const noexcept {
  std::uint8_t* p = buf.data();
  put_header(p, LinkKind::kFeedback, seq, t_ns);
  std::uint8_t* q = p + kLinkHeaderBytes;
  put_f64(q, fb.t_s);
  q[8] = static_cast<std::uint8_t>(fb.fingers & 0x1F);
  q[9] = static_cast<std::uint8_t>(fb.kinds & 0x03);
  q += 10;
  for (int f = 0; f < kNumOperatorFingers; ++f)
    for (int a = 0; a < 3; ++a, q += 8) put_f64(q, fb.force_N[static_cast<std::size_t>(f)][a]);
  for (std::uint8_t l : fb.vibration_level) *q++ = l > kMaxVibrationLevel ? static_cast<std::uint8_t>(kMaxVibrationLevel) : l;
  const std::size_t n = kLinkHeaderBytes + kFeedbackPayloadBytes;
  tag(p, n);
  return n + kLinkTagBytes;
}

std::size_t LinkCodec::encode_heartbeat(LinkKind kind, std::uint64_t seq, std::uint64_t t_ns, LinkBuffer& buf) const noexcept {
  put_header(buf.data(), kind, seq, t_ns);
  tag(buf.data(), kLinkHeaderBytes);
  return kHeartbeatDatagramBytes;
}

DecodeStatus LinkCodec::decode(std::span<const std::uint8_t> d, LinkHeader& header, OperatorSample* sample,
                               OperatorFeedback* feedback) const noexcept {
  if (d.size() < kHeartbeatDatagramBytes || d.size() > kMaxDatagramBytes) return DecodeStatus::kTooShort;
  const std::size_t n = d.size() - kLinkTagBytes;
  if (crypto_auth_verify(d.data() + n, d.data(), n, key_.data()) != 0) return DecodeStatus::kAuthFailed;
  const std::uint8_t* p = d.data();
  if (p[0] != kLinkVersion) return DecodeStatus::kBadVersion;
  if (!known_kind(p[1])) return DecodeStatus::kBadKind;
  header.kind = static_cast<LinkKind>(p[1]);
  if (d.size() != size_of_kind(header.kind)) return DecodeStatus::kBadSize;
  header.seq = get_u64(p + 2);
  header.sender_time_ns = get_u64(p + 10);
  const std::uint8_t* q = p + kLinkHeaderBytes;
  if (header.kind == LinkKind::kSample) {
    if ((q[8] & 0xE0) != 0 || (q[9] & 0xFE) != 0) return DecodeStatus::kBadPayload;
    if (sample) {
      sample->t = get_f64(q);
      sample->fingers = q[8];
      sample->has_glove = (q[9] & 1) != 0;
      const std::uint8_t* r = q + 10;
      for (int f = 0; f < kNumOperatorFingers; ++f)
        for (int a = 0; a < 3; ++a, r += 8) sample->p_D[static_cast<std::size_t>(f)][a] = get_f64(r);
      for (double& v : sample->glove_q) {
        v = get_f64(r);
        r += 8;
      }
    }
  } else if (header.kind == LinkKind::kFeedback) {
    if ((q[8] & 0xE0) != 0 || (q[9] & 0xFC) != 0) return DecodeStatus::kBadPayload;
    for (int f = 0; f < kNumOperatorFingers; ++f)
      if (q[130 + f] > kMaxVibrationLevel) return DecodeStatus::kBadPayload;
    if (feedback) {
      feedback->t_s = get_f64(q);
      feedback->fingers = q[8];
      feedback->kinds = q[9];
      const std::uint8_t* r = q + 10;
      for (int f = 0; f < kNumOperatorFingers; ++f)
        for (int a = 0; a < 3; ++a, r += 8) feedback->force_N[static_cast<std::size_t>(f)][a] = get_f64(r);
      for (int f = 0; f < kNumOperatorFingers; ++f) feedback->vibration_level[static_cast<std::size_t>(f)] = r[f];
    }
  }
  return DecodeStatus::kOk;
}

std::vector<std::string> link_faults(const LinkCounters& c) {
  std::vector<std::string> out;
  auto add = [&](std::uint64_t n, const char* what) {
    if (n) out.push_back(std::string(what) + ": " + std::to_string(n));
  };
  add(c.auth_failed, "auth_failed (datagrams whose tag did not verify: wrong key, corrupted or forged)");
  add(c.replayed, "replayed (sequence number not above the last accepted: replay or reordering, dropped)");
  add(c.malformed, "malformed (wrong length, version, kind or payload field)");
  add(c.wrong_direction, "wrong_direction (authenticated datagram of a kind this end sends: reflected?)");
  add(c.rejected_content, "rejected_content (samples without glove joint angles on a glove stream)");
  add(c.send_failed, "send_failed (sendto failed or no peer address yet)");
  return out;
}

// ================================ service link ================================

UdpOperatorLink::UdpOperatorLink(const UdpLinkOptions& options) : options_(options), codec_(options.key) {
  const sockaddr_in b = parse_checked(options.bind_address, options.bind_port, "bind_address", options.allow_remote);
  bind_sa_ = store(b);
  if (!options.peer_address.empty()) {
    if (options.peer_port == 0)
      throw LinkError("peer_port: 0 with peer_address " + telegrasp::quoted(options.peer_address) + " (expected 1..65535)");
    const sockaddr_in p = parse_checked(options.peer_address, options.peer_port, "peer_address", options.allow_remote);
    peer_sa_ = store(p);
    has_peer_ = true;
  } else if (options.peer_port != 0) {
    throw LinkError("peer_address: empty with peer_port " + std::to_string(options.peer_port) + " (expected an IPv4 address)");
  }
}

UdpOperatorLink::~UdpOperatorLink() { stop(); }

std::string UdpOperatorLink::name() const {
  return options_.name + ":" + options_.bind_address + ":" + std::to_string(local_port_ ? local_port_ : options_.bind_port);
}

void UdpOperatorLink::start() {
  if (running_.load()) return;
  fd_ = open_bound_socket(load(bind_sa_), local_port_);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw LinkError("udp link: eventfd: " + os_error(err));
  }
  {
    std::lock_guard<PiMutex> lock(mutex_);
    fresh_ = false;
    have_sample_ = heard_ = false;
    last_seq_ = latest_seq_ = latest_sender_ns_ = 0;
    has_learned_ = false;
    counters_ = {};
  }
  {
    std::lock_guard<PiMutex> lock(send_mutex_);
    send_seq_ = realtime_ns();  // see StationClientOptions::first_sequence
  }
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void UdpOperatorLink::stop() noexcept {
  if (!running_.exchange(false)) return;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t w = ::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
  ::close(wake_fd_);
  ::close(fd_);
  wake_fd_ = fd_ = -1;
}

void UdpOperatorLink::run() noexcept {
  pollfd fds[2] = {{fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
  while (running_.load(std::memory_order_relaxed)) {
    fds[0].revents = fds[1].revents = 0;
    const int r = ::poll(fds, 2, 200);
    if (r < 0 && errno != EINTR) break;
    if (fds[1].revents) break;
    if (!(fds[0].revents & POLLIN)) continue;
    for (int burst = 0; burst < 1024; ++burst) {  // drain what is queued
      sockaddr_in from{};
      socklen_t from_len = sizeof from;
      const ssize_t n =
          ::recvfrom(fd_, recv_buf_.data(), recv_buf_.size(), MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &from_len);
      if (n < 0) break;  // EAGAIN (drained) or a transient error (ICMP port unreachable…)
      handle(static_cast<std::size_t>(n), &from, from_len);
    }
  }
}

void UdpOperatorLink::handle(std::size_t n, const void* from, unsigned from_len) noexcept {
  LinkHeader h;
  // n may exceed the buffer (MSG_TRUNC reports the real length): such a datagram is oversized.
  const DecodeStatus st = n > recv_buf_.size() ? DecodeStatus::kTooShort : codec_.decode({recv_buf_.data(), n}, h, &rx_sample_, nullptr);
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<PiMutex> lock(mutex_);
  ++counters_.received;
  if (st == DecodeStatus::kAuthFailed) {
    ++counters_.auth_failed;
    return;
  }
  if (st != DecodeStatus::kOk) {
    ++counters_.malformed;
    return;
  }
  if (h.kind == LinkKind::kFeedback || h.kind == LinkKind::kServiceHeartbeat) {
    ++counters_.wrong_direction;
    return;
  }
  if (h.seq <= last_seq_) {
    ++counters_.replayed;
    return;
  }
  if (h.kind == LinkKind::kSample && options_.require_glove && !rx_sample_.has_glove) {
    ++counters_.rejected_content;
    last_seq_ = h.seq;
    return;
  }
  last_seq_ = h.seq;
  ++counters_.accepted;
  heard_ = true;
  heard_rx_ = now;
  if (from_len == sizeof(sockaddr_in)) {
    std::memcpy(learned_sa_.data(), from, sizeof(sockaddr_in));
    has_learned_ = true;
  }
  if (h.kind == LinkKind::kStationHeartbeat) {
    ++counters_.heartbeats;
    return;
  }
  latest_ = rx_sample_;
  fresh_ = true;
  have_sample_ = true;
  latest_rx_ = now;
  latest_seq_ = h.seq;
  latest_sender_ns_ = h.sender_time_ns;
}

bool UdpOperatorLink::poll(OperatorSample& out) noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (!fresh_) return false;
  out = latest_;
  fresh_ = false;
  return true;
}

bool UdpOperatorLink::send_datagram(std::size_t n, const LinkBuffer& buf) noexcept {
  sockaddr_in to{};
  bool have = false;
  if (has_peer_) {
    to = load(peer_sa_);
    have = true;
  } else {
    std::lock_guard<PiMutex> lock(mutex_);
    if (has_learned_) {
      to = load(learned_sa_);
      have = true;
    }
  }
  bool ok = false;
  if (have && fd_ >= 0 && running_.load(std::memory_order_relaxed))
    ok = ::sendto(fd_, buf.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
         static_cast<ssize_t>(n);
  std::lock_guard<PiMutex> lock(mutex_);
  if (ok) ++counters_.sent;
  else ++counters_.send_failed;
  return ok;
}

void UdpOperatorLink::send_feedback(const OperatorFeedback& fb) noexcept {
  std::lock_guard<PiMutex> lock(send_mutex_);
  const std::size_t n = codec_.encode_feedback(++send_seq_, realtime_ns(), fb, send_buf_);
  send_datagram(n, send_buf_);
}

void UdpOperatorLink::send_heartbeat() noexcept {
  std::lock_guard<PiMutex> lock(send_mutex_);
  const std::size_t n = codec_.encode_heartbeat(LinkKind::kServiceHeartbeat, ++send_seq_, realtime_ns(), send_buf_);
  send_datagram(n, send_buf_);
}

LinkCounters UdpOperatorLink::counters() const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  return counters_;
}

double UdpOperatorLink::latest_sample_age_s() const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (!have_sample_) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - latest_rx_).count();
}

double UdpOperatorLink::last_heard_age_s() const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (!heard_) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - heard_rx_).count();
}

std::uint64_t UdpOperatorLink::latest_sequence() const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  return latest_seq_;
}

std::uint64_t UdpOperatorLink::latest_sender_time_ns() const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  return latest_sender_ns_;
}

UdpLinkOptions glove_stream_options(UdpLinkOptions options) {
  options.require_glove = true;
  if (options.name == "udp") options.name = "glove-udp";
  return options;
}

// ================================ station client ================================

OperatorStationClient::OperatorStationClient(const StationClientOptions& options) : codec_(options.key) {
  const sockaddr_in b = parse_checked(options.bind_address, options.bind_port, "bind_address", options.allow_remote);
  if (options.service_port == 0) throw LinkError("service_port: 0 (expected the service link's port, 1..65535)");
  const sockaddr_in s = parse_checked(options.service_address, options.service_port, "service_address", options.allow_remote);
  service_sa_ = store(s);
  seq_ = options.first_sequence ? options.first_sequence : realtime_ns();
  fd_ = open_bound_socket(b, local_port_);
}

OperatorStationClient::~OperatorStationClient() {
  if (fd_ >= 0) ::close(fd_);
}

bool OperatorStationClient::send(std::size_t n) noexcept {
  last_sent_size_ = n;
  const sockaddr_in to = load(service_sa_);
  const bool ok = ::sendto(fd_, send_buf_.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
                  static_cast<ssize_t>(n);
  if (ok) ++counters_.sent;
  else ++counters_.send_failed;
  return ok;
}

bool OperatorStationClient::send_sample(const OperatorSample& s) noexcept {
  return send(codec_.encode_sample(seq_++, realtime_ns(), s, send_buf_));
}

bool OperatorStationClient::send_heartbeat() noexcept {
  return send(codec_.encode_heartbeat(LinkKind::kStationHeartbeat, seq_++, realtime_ns(), send_buf_));
}

bool OperatorStationClient::send_raw(std::span<const std::uint8_t> bytes) noexcept {
  const sockaddr_in to = load(service_sa_);
  const bool ok = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&to),
                           sizeof to) == static_cast<ssize_t>(bytes.size());
  if (ok) ++counters_.sent;
  else ++counters_.send_failed;
  return ok;
}

bool OperatorStationClient::receive_feedback(OperatorFeedback& out, double timeout_s) noexcept {
  bool got = false;
  OperatorFeedback fb;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(timeout_s > 0 ? std::min(timeout_s, 3600.0) : 0.0));
  for (;;) {
    const ssize_t n = ::recv(fd_, recv_buf_.data(), recv_buf_.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (got || (errno != EAGAIN && errno != EWOULDBLOCK)) return got;
      const double left_ms = std::chrono::duration<double, std::milli>(deadline - std::chrono::steady_clock::now()).count();
      if (left_ms <= 0) return false;
      pollfd pfd{fd_, POLLIN, 0};
      if (::poll(&pfd, 1, static_cast<int>(std::ceil(left_ms))) < 0 && errno != EINTR) return false;
      continue;
    }
    ++counters_.received;
    LinkHeader h;
    const std::size_t len = static_cast<std::size_t>(n);
    const DecodeStatus st = len > recv_buf_.size() ? DecodeStatus::kTooShort : codec_.decode({recv_buf_.data(), len}, h, nullptr, &fb);
    if (st == DecodeStatus::kAuthFailed) {
      ++counters_.auth_failed;
    } else if (st != DecodeStatus::kOk) {
      ++counters_.malformed;
    } else if (h.kind == LinkKind::kSample || h.kind == LinkKind::kStationHeartbeat) {
      ++counters_.wrong_direction;
    } else if (h.seq <= last_rx_seq_) {
      ++counters_.replayed;
    } else {
      last_rx_seq_ = h.seq;
      ++counters_.accepted;
      if (h.kind == LinkKind::kServiceHeartbeat) {
        ++counters_.heartbeats;
      } else {
        out = fb;
        got = true;
      }
    }
  }
}

}  // namespace telegrasp
