// The authenticated UDP link to a remote operator station (operator issue): hand samples in, haptic
// feedback out, every datagram authenticated with a 32-byte pre-shared key (libsodium crypto_auth,
// HMAC-SHA-512-256). Authentication only: the datagrams are NOT encrypted (anyone on the path reads
// the hand samples and forces); see docs/operator_link.md.
//
// Datagram (all integers little-endian, doubles as their IEEE-754 bits in a little-endian uint64):
//   0   u8   version (kLinkVersion = 1)
//   1   u8   kind: 1 sample (station → service), 2 feedback (service → station),
//              3 heartbeat from the station, 4 heartbeat from the service
//   2   u64  sequence number, ≥ 1, increasing per sender
//   10  u64  sender time, ns (the sender's CLOCK_REALTIME; informational)
//   18  ...  payload: sample 290 bytes, feedback 135 bytes, heartbeat 0 bytes (layouts in udp_link.cpp
//              and the doc)
//   end u8[32] crypto_auth tag over every byte before it
// The receiver checks the size (≥ header + tag, ≤ kMaxDatagramBytes), verifies the tag first
// (crypto_auth_verify, constant time), then the version, kind, exact size and payload fields, then
// the sequence: a number ≤ the last accepted one is a replay or arrived out of order and is dropped
// (latest wins). Every rejection is counted; nothing throws on the receive path.
//
// Binding: 127.0.0.1 by default; a non-loopback bind or peer address (including 0.0.0.0) is refused
// unless allow_remote. IPv4 only.
//
// Threading: UdpOperatorLink runs one receive thread that stores the latest accepted sample; poll()
// and send_feedback() are called from the control tick (one thread), are non-blocking, allocation-free
// and never throw. OperatorStationClient has no thread: its calls are made from one thread.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>
#include "telegrasp/util/pi_mutex.hpp"

#include "telegrasp/operator/operator_device.hpp"

namespace telegrasp {

struct LinkError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kLinkKeyBytes = 32;  ///< crypto_auth_KEYBYTES
inline constexpr std::size_t kLinkTagBytes = 32;  ///< crypto_auth_BYTES

/// The pre-shared key. Wiped (sodium_memzero) on destruction.
class LinkKey {
 public:
  LinkKey() = default;
  ~LinkKey();
  LinkKey(const LinkKey&) = default;
  LinkKey& operator=(const LinkKey&) = default;

  /// 64 hex digits (surrounding white space ignored). Throws LinkError for another length, a
  /// non-hex character, or an all-zero key; `what` names the source in the message.
  static LinkKey from_hex(std::string_view hex, const std::string& what = "key");
  /// A key file: exactly 32 raw bytes, or 64 hex digits (a trailing newline allowed). Refused when
  /// it cannot be read, has another size, is all zero, or is readable/writable by group or others
  /// (chmod 600). Messages name the file.
  static LinkKey from_file(const std::filesystem::path& path);
  static LinkKey from_bytes(std::span<const std::uint8_t, kLinkKeyBytes> bytes, const std::string& what = "key");
  /// A fresh random key (randombytes_buf), e.g. for `telegrasp keygen` or tests.
  static LinkKey generate();

  bool valid() const noexcept;  ///< not all zero
  std::string to_hex() const;
  const std::array<std::uint8_t, kLinkKeyBytes>& bytes() const noexcept { return bytes_; }

 private:
  std::array<std::uint8_t, kLinkKeyBytes> bytes_{};
};

/// Wire constants.
inline constexpr std::uint8_t kLinkVersion = 1;
enum class LinkKind : std::uint8_t {
  kSample = 1,
  kFeedback = 2,
  kStationHeartbeat = 3,
  kServiceHeartbeat = 4,
};
inline constexpr std::size_t kLinkHeaderBytes = 18;
inline constexpr std::size_t kSamplePayloadBytes = 8 + 1 + 1 + 8 * 3 * kNumOperatorFingers + 8 * kNumGloveJoints;    // 290
inline constexpr std::size_t kFeedbackPayloadBytes = 8 + 1 + 1 + 8 * 3 * kNumOperatorFingers + kNumOperatorFingers;  // 135
inline constexpr std::size_t kSampleDatagramBytes = kLinkHeaderBytes + kSamplePayloadBytes + kLinkTagBytes;          // 340
inline constexpr std::size_t kFeedbackDatagramBytes = kLinkHeaderBytes + kFeedbackPayloadBytes + kLinkTagBytes;      // 185
inline constexpr std::size_t kHeartbeatDatagramBytes = kLinkHeaderBytes + kLinkTagBytes;                             // 50
inline constexpr std::size_t kMaxDatagramBytes = kSampleDatagramBytes;
using LinkBuffer = std::array<std::uint8_t, kMaxDatagramBytes>;

enum class DecodeStatus : int {
  kOk = 0,
  kTooShort,    ///< shorter than header + tag, or longer than any datagram (malformed)
  kAuthFailed,  ///< tag does not verify (wrong key, corrupted, forged)
  kBadVersion,  ///< authenticated but another protocol version (malformed)
  kBadKind,     ///< authenticated, unknown kind (malformed)
  kBadSize,     ///< authenticated, the size does not match the kind (malformed)
  kBadPayload,  ///< authenticated, a payload field out of range: reserved bits, vibration > 4 (malformed)
};
const char* to_string(DecodeStatus s);

struct LinkHeader {
  LinkKind kind = LinkKind::kSample;
  std::uint64_t seq = 0;
  std::uint64_t sender_time_ns = 0;
};

/// Encoding and authentication of one datagram; stateless apart from the key. Allocation-free,
/// never throws. Not the sequence check (LinkReceiver-side state lives in the link and the client).
class LinkCodec {
 public:
  /// Throws LinkError for an invalid (all-zero) key.
  explicit LinkCodec(const LinkKey& key);
  ~LinkCodec();
  LinkCodec(const LinkCodec&) = default;
  LinkCodec& operator=(const LinkCodec&) = default;

  /// Each returns the datagram size written into buf.
  std::size_t encode_sample(std::uint64_t seq, std::uint64_t sender_time_ns, const OperatorSample& s, LinkBuffer& buf) const noexcept;
  std::size_t encode_feedback(std::uint64_t seq, std::uint64_t sender_time_ns, const OperatorFeedback& fb, LinkBuffer& buf) const noexcept;
  std::size_t encode_heartbeat(LinkKind kind, std::uint64_t seq, std::uint64_t sender_time_ns, LinkBuffer& buf) const noexcept;

  /// Verifies and parses a datagram. On kOk, header is set and, for a sample / feedback, *sample /
  /// *feedback (when non-null) hold the payload; on any other status the outputs are unspecified.
  DecodeStatus decode(std::span<const std::uint8_t> datagram, LinkHeader& header, OperatorSample* sample,
                      OperatorFeedback* feedback) const noexcept;

 private:
  void tag(std::uint8_t* data, std::size_t n) const noexcept;
  std::array<std::uint8_t, kLinkKeyBytes> key_{};
};

/// Receive counters (both ends).
struct LinkCounters {
  std::uint64_t received = 0;          ///< datagrams read from the socket
  std::uint64_t accepted = 0;          ///< authenticated, well-formed, in sequence (samples/feedback/heartbeats)
  std::uint64_t heartbeats = 0;        ///< of the accepted, heartbeats
  std::uint64_t auth_failed = 0;       ///< tag did not verify
  std::uint64_t replayed = 0;          ///< sequence ≤ the last accepted (replay or reordering)
  std::uint64_t malformed = 0;         ///< wrong size / version / kind / payload field
  std::uint64_t wrong_direction = 0;   ///< authenticated, but a kind this end sends itself (reflected)
  std::uint64_t rejected_content = 0;  ///< link only: sample without glove joints when require_glove
  std::uint64_t sent = 0;              ///< datagrams sent
  std::uint64_t send_failed = 0;       ///< sendto failed (buffer full, no route, no peer yet)
};
/// Named, counted reasons for the non-zero fault counters (empty when there are none).
std::vector<std::string> link_faults(const LinkCounters& c);

/// What is wrong with `address` as a link address (bind or peer): empty when it is a dotted IPv4
/// address or "localhost", and loopback unless allow_remote. The link's own check, for configuration
/// validation.
std::string link_address_problem(const std::string& address, bool allow_remote);

struct UdpLinkOptions {
  std::string bind_address = "127.0.0.1";  ///< dotted IPv4 or "localhost"
  std::uint16_t bind_port = 0;             ///< 0: an ephemeral port (local_port() after start())
  /// Where feedback goes. Empty: to the source address of the latest accepted datagram.
  std::string peer_address;
  std::uint16_t peer_port = 0;
  bool allow_remote = false;   ///< required for a non-loopback bind or peer address
  LinkKey key;                 ///< required (an all-zero key is refused)
  bool require_glove = false;  ///< the data-glove stream: samples without glove joints are refused
  std::string name = "udp";    ///< name() prefix
};

/// The service end: an OperatorDevice fed by a remote operator station.
class UdpOperatorLink final : public OperatorDevice {
 public:
  /// Validates the options: throws LinkError naming the field and value for an unparsable or
  /// non-loopback address without allow_remote, a peer address without a port, or an invalid key.
  explicit UdpOperatorLink(const UdpLinkOptions& options);
  ~UdpOperatorLink() override;
  UdpOperatorLink(const UdpOperatorLink&) = delete;
  UdpOperatorLink& operator=(const UdpOperatorLink&) = delete;

  std::string name() const override;
  /// Opens and binds the socket and starts the receive thread. Throws LinkError naming the address
  /// and the OS error.
  void start() override;
  bool poll(OperatorSample& out) noexcept override;
  /// An authenticated feedback datagram to the peer (non-blocking sendto).
  void send_feedback(const OperatorFeedback& fb) noexcept override;
  std::vector<std::string> faults() const override { return link_faults(counters()); }
  void stop() noexcept override;

  /// A service heartbeat to the peer (lets the station see the link alive when no feedback flows).
  void send_heartbeat() noexcept;
  /// The bound port (after start()).
  std::uint16_t local_port() const noexcept { return local_port_; }
  LinkCounters counters() const noexcept;
  /// Seconds since the latest accepted sample arrived (receiver's steady clock); +inf before any.
  /// Stale-input policy is the service's; this is the measurement.
  double latest_sample_age_s() const noexcept;
  /// Seconds since any authenticated datagram (sample or heartbeat) arrived; +inf before any.
  double last_heard_age_s() const noexcept;
  /// Sequence number and sender time of the latest accepted sample (0 before any).
  std::uint64_t latest_sequence() const noexcept;
  std::uint64_t latest_sender_time_ns() const noexcept;

 private:
  void run() noexcept;
  void handle(std::size_t n, const void* from, unsigned from_len) noexcept;
  bool send_datagram(std::size_t n, const LinkBuffer& buf) noexcept;

  UdpLinkOptions options_;
  LinkCodec codec_;
  std::array<std::uint8_t, 16> bind_sa_{}, peer_sa_{};  // sockaddr_in
  bool has_peer_ = false;
  int fd_ = -1;
  int wake_fd_ = -1;  // eventfd: stop() wakes the receive thread
  std::uint16_t local_port_ = 0;
  std::thread thread_;
  std::atomic<bool> running_{false};

  mutable PiMutex mutex_;  // guards everything below
  OperatorSample latest_{};
  bool fresh_ = false;
  std::uint64_t last_seq_ = 0;  // last accepted sequence from the station
  std::uint64_t latest_seq_ = 0, latest_sender_ns_ = 0;
  std::chrono::steady_clock::time_point latest_rx_{}, heard_rx_{};
  bool have_sample_ = false, heard_ = false;
  std::array<std::uint8_t, 16> learned_sa_{};
  bool has_learned_ = false;
  LinkCounters counters_{};

  PiMutex send_mutex_;  // guards send_buf_, send_seq_ (feedback and heartbeats keep their order)
  LinkBuffer send_buf_{};
  std::uint64_t send_seq_ = 0;
  LinkBuffer recv_buf_{};  // receive thread only (one byte larger datagrams are detected by MSG_TRUNC)
  OperatorSample rx_sample_{};
};

/// The data-glove joint-angle stream: the UDP link with require_glove (samples must carry glove_q).
UdpLinkOptions glove_stream_options(UdpLinkOptions options);

struct StationClientOptions {
  std::string bind_address = "127.0.0.1";
  std::uint16_t bind_port = 0;  ///< 0: ephemeral
  std::string service_address = "127.0.0.1";
  std::uint16_t service_port = 0;  ///< required
  bool allow_remote = false;
  LinkKey key;
  /// The first sequence number sent; 0: the CLOCK_REALTIME in ns, so that a restarted station keeps
  /// sending numbers above those of its previous run (the service drops numbers ≤ the last accepted).
  std::uint64_t first_sequence = 0;
};

/// The operator-station end (used by a remote station and by the tests): sends samples and
/// heartbeats, receives feedback; same encoding and checks as the link. No thread; not thread-safe.
class OperatorStationClient {
 public:
  /// Opens and binds the socket. Throws LinkError as UdpOperatorLink does.
  explicit OperatorStationClient(const StationClientOptions& options);
  ~OperatorStationClient();
  OperatorStationClient(const OperatorStationClient&) = delete;
  OperatorStationClient& operator=(const OperatorStationClient&) = delete;

  /// Non-blocking; false when the send failed (counted).
  bool send_sample(const OperatorSample& s) noexcept;
  bool send_heartbeat() noexcept;
  /// Sends arbitrary bytes to the service (tests: replays, corruption, fuzzing).
  bool send_raw(std::span<const std::uint8_t> bytes) noexcept;
  /// Reads every pending datagram, waiting up to timeout_s for the first; true when at least one
  /// new authenticated feedback arrived (out = the latest). Never throws.
  bool receive_feedback(OperatorFeedback& out, double timeout_s) noexcept;
  /// The last datagram this client sent (tests replay it byte for byte).
  std::span<const std::uint8_t> last_sent() const noexcept { return {send_buf_.data(), last_sent_size_}; }
  std::uint64_t next_sequence() const noexcept { return seq_; }
  std::uint16_t local_port() const noexcept { return local_port_; }
  const LinkCounters& counters() const noexcept { return counters_; }
  std::vector<std::string> faults() const { return link_faults(counters_); }
  const LinkCodec& codec() const noexcept { return codec_; }

 private:
  bool send(std::size_t n) noexcept;
  LinkCodec codec_;
  std::array<std::uint8_t, 16> service_sa_{};
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::uint64_t seq_ = 1;
  std::uint64_t last_rx_seq_ = 0;
  LinkBuffer send_buf_{}, recv_buf_{};
  std::size_t last_sent_size_ = 0;
  LinkCounters counters_{};
};

}  // namespace telegrasp
