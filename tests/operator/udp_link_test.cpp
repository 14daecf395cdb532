// The authenticated UDP operator link on real loopback sockets: round trips preserve every bit,
// corrupted / wrong-key / replayed / reordered / malformed datagrams are counted and dropped without a
// crash, binding rules and key parsing give clear errors. No timing assertions: waits are generous
// wait-until loops (a loaded 2-core machine).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "support/alloc_counter.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/operator/udp_link.hpp"

namespace telegrasp {
namespace {

bool wait_until(const std::function<bool()>& pred, double timeout_s = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

const LinkKey& test_key() {
  static const LinkKey k = LinkKey::from_hex("00112233445566778899aabbccddeeff0f1e2d3c4b5a69788796a5b4c3d2e1f0");
  return k;
}

UdpLinkOptions link_options(const LinkKey& key = test_key()) {
  UdpLinkOptions o;
  o.key = key;
  return o;
}

StationClientOptions client_options(std::uint16_t port, const LinkKey& key = test_key()) {
  StationClientOptions o;
  o.service_port = port;
  o.key = key;
  return o;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

OperatorSample odd_sample(double t) {
  OperatorSample s;
  s.t = t;
  for (int f = 0; f < kNumOperatorFingers; ++f) s.set(f, Eigen::Vector3d(0.1 * f + 1e-17, -0.0, std::nextafter(0.05 * f, 1.0)));
  s.p_D[4].z() = std::numeric_limits<double>::denorm_min();
  s.p_D[3].y() = std::numeric_limits<double>::quiet_NaN();  // dropped device value: passed through
  s.has_glove = true;
  for (int j = 0; j < kNumGloveJoints; ++j) s.glove_q[static_cast<size_t>(j)] = 0.01 * j - 0.1 + 1e-13 * j;
  return s;
}

void expect_same(const OperatorSample& a, const OperatorSample& b) {
  EXPECT_TRUE(same_bits(a.t, b.t));
  EXPECT_EQ(a.fingers, b.fingers);
  EXPECT_EQ(a.has_glove, b.has_glove);
  for (int f = 0; f < kNumOperatorFingers; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(a.p_D[static_cast<size_t>(f)][k], b.p_D[static_cast<size_t>(f)][k])) << f << "," << k;
  for (int j = 0; j < kNumGloveJoints; ++j)
    EXPECT_TRUE(same_bits(a.glove_q[static_cast<size_t>(j)], b.glove_q[static_cast<size_t>(j)])) << j;
}

TEST(UdpLinkWire, DatagramSizesAreFixed) {
  EXPECT_EQ(kSampleDatagramBytes, 340u);
  EXPECT_EQ(kFeedbackDatagramBytes, 185u);
  EXPECT_EQ(kHeartbeatDatagramBytes, 50u);
  LinkCodec codec(test_key());
  LinkBuffer buf{};
  EXPECT_EQ(codec.encode_sample(1, 2, odd_sample(1.0), buf), kSampleDatagramBytes);
  EXPECT_EQ(buf[0], kLinkVersion);
  EXPECT_EQ(buf[1], 1);
  EXPECT_EQ(buf[2], 1);  // sequence, little-endian
  EXPECT_EQ(buf[10], 2);
  EXPECT_EQ(codec.encode_feedback(1, 2, OperatorFeedback{}, buf), kFeedbackDatagramBytes);
  EXPECT_EQ(codec.encode_heartbeat(LinkKind::kStationHeartbeat, 1, 2, buf), kHeartbeatDatagramBytes);
}

TEST(UdpLinkWire, CodecRoundTripAndEveryFlippedBitFailsAuthentication) {
  LinkCodec codec(test_key());
  LinkBuffer buf{};
  const OperatorSample s = odd_sample(3.25);
  const size_t n = codec.encode_sample(42, 1234567890123ULL, s, buf);
  LinkHeader h;
  OperatorSample got;
  ASSERT_EQ(codec.decode({buf.data(), n}, h, &got, nullptr), DecodeStatus::kOk);
  EXPECT_EQ(h.kind, LinkKind::kSample);
  EXPECT_EQ(h.seq, 42u);
  EXPECT_EQ(h.sender_time_ns, 1234567890123ULL);
  expect_same(s, got);
  for (size_t bit = 0; bit < 8 * n; ++bit) {
    LinkBuffer c = buf;
    c[bit / 8] = static_cast<std::uint8_t>(c[bit / 8] ^ (1U << (bit % 8)));
    ASSERT_EQ(codec.decode({c.data(), n}, h, &got, nullptr), DecodeStatus::kAuthFailed) << "bit " << bit;
  }
}

TEST(UdpLink, RoundTripSampleInFeedbackOutPreservesValuesExactly) {
  UdpOperatorLink link(link_options());
  link.start();
  ASSERT_NE(link.local_port(), 0);
  OperatorStationClient client(client_options(link.local_port()));
  EXPECT_TRUE(std::isinf(link.latest_sample_age_s()));
  const OperatorSample s = odd_sample(12.5);
  ASSERT_TRUE(client.send_sample(s));
  OperatorSample got;
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  expect_same(s, got);
  EXPECT_FALSE(link.poll(got)) << "a sample is returned once";
  EXPECT_GE(link.latest_sample_age_s(), 0.0);
  EXPECT_LT(link.latest_sample_age_s(), 60.0);
  EXPECT_GT(link.latest_sequence(), 0u);
  EXPECT_GT(link.latest_sender_time_ns(), 0u);

  OperatorFeedback fb;
  fb.t_s = 7.125;
  fb.set_force(kThumb, Eigen::Vector3d(0.5, -1.25, 1e-300));
  fb.set_force(kIndex, Eigen::Vector3d(-0.0, 3.0, std::nextafter(2.0, 3.0)));
  fb.set_vibration(kMiddle, 3);
  fb.set_vibration(kPinky, 4);
  link.send_feedback(fb);  // to the learned peer: the sample's source
  OperatorFeedback back;
  ASSERT_TRUE(client.receive_feedback(back, 10.0));
  EXPECT_TRUE(same_bits(back.t_s, fb.t_s));
  EXPECT_EQ(back.fingers, fb.fingers);
  EXPECT_EQ(back.kinds, fb.kinds);
  for (int f = 0; f < kNumOperatorFingers; ++f) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(back.force_N[static_cast<size_t>(f)][k], fb.force_N[static_cast<size_t>(f)][k]));
    EXPECT_EQ(back.vibration_level[static_cast<size_t>(f)], fb.vibration_level[static_cast<size_t>(f)]);
  }
  const LinkCounters c = link.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.sent, 1u);
  EXPECT_TRUE(link.faults().empty());
  EXPECT_TRUE(client.faults().empty());
  link.stop();
}

// The tick's side of the link — poll() and send_feedback() — allocates nothing (operator new and malloc
// counted) once the link runs, while the receive thread takes samples.
TEST(UdpLink, TheTickSideAllocatesNothing) {
  UdpOperatorLink link(link_options());
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  OperatorSample got;
  ASSERT_TRUE(client.send_sample(odd_sample(1.0)));
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  OperatorFeedback fb;
  fb.set_force(kThumb, Eigen::Vector3d(0.1, 0.2, 0.3));
  link.send_feedback(fb);
  ASSERT_TRUE(client.receive_feedback(fb, 10.0));
  long allocations = 0;
  int polled = 0;
  for (int i = 2; i < 50; ++i) {
    ASSERT_TRUE(client.send_sample(odd_sample(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    test::CountAllocations count;
    polled += link.poll(got);
    fb.t_s = i;
    link.send_feedback(fb);
    allocations += count.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(polled, 10);
  link.stop();
}

TEST(UdpLink, LatestSampleWinsWhenSeveralArriveBetweenPolls) {
  UdpOperatorLink link(link_options());
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  for (int i = 1; i <= 20; ++i) ASSERT_TRUE(client.send_sample(odd_sample(i)));
  ASSERT_TRUE(wait_until([&] { return link.counters().accepted == 20; }));
  OperatorSample got;
  ASSERT_TRUE(link.poll(got));
  EXPECT_EQ(got.t, 20.0);
  EXPECT_FALSE(link.poll(got));
}

TEST(UdpLink, ConfiguredPeerReceivesFeedbackAndHeartbeats) {
  // The station first (its port is the peer), then the link with a fixed peer.
  StationClientOptions co = client_options(9);  // service port fixed below by a second client
  OperatorStationClient station(co);
  UdpLinkOptions lo = link_options();
  lo.peer_address = "127.0.0.1";
  lo.peer_port = station.local_port();
  UdpOperatorLink link(lo);
  link.start();
  link.send_heartbeat();
  OperatorFeedback fb;
  fb.set_vibration(kThumb, 2);
  link.send_feedback(fb);
  OperatorFeedback back;
  ASSERT_TRUE(station.receive_feedback(back, 10.0));
  EXPECT_EQ(back.vibration_level[0], 2);
  EXPECT_EQ(station.counters().heartbeats, 1u);
  EXPECT_EQ(station.counters().accepted, 2u);

  // A station heartbeat: heard, but no sample.
  OperatorStationClient client(client_options(link.local_port()));
  ASSERT_TRUE(client.send_heartbeat());
  ASSERT_TRUE(wait_until([&] { return link.counters().heartbeats == 1; }));
  EXPECT_TRUE(std::isfinite(link.last_heard_age_s()));
  EXPECT_TRUE(std::isinf(link.latest_sample_age_s()));
  OperatorSample s;
  EXPECT_FALSE(link.poll(s));
}

TEST(UdpLink, FlippedBitDatagramIsRejectedAndCounted) {
  UdpOperatorLink link(link_options());
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  LinkBuffer buf{};
  const size_t n = client.codec().encode_sample(100, 1, odd_sample(1.0), buf);
  const size_t positions[] = {0, 1, 5, 20, 200, n - 33, n - 1};
  for (size_t byte : positions) {
    LinkBuffer c = buf;
    c[byte] = static_cast<std::uint8_t>(c[byte] ^ 0x10);
    ASSERT_TRUE(client.send_raw({c.data(), n}));
  }
  const std::uint64_t flipped = std::size(positions);
  ASSERT_TRUE(wait_until([&] { return link.counters().auth_failed == flipped; }));
  OperatorSample got;
  EXPECT_FALSE(link.poll(got));
  EXPECT_EQ(link.counters().accepted, 0u);
  ASSERT_FALSE(link.faults().empty());
  EXPECT_NE(link.faults()[0].find("auth_failed"), std::string::npos);
  // The intact datagram still gets through: a forgery does not poison the stream.
  ASSERT_TRUE(client.send_raw({buf.data(), n}));
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  EXPECT_EQ(got.t, 1.0);
}

TEST(UdpLink, WrongKeyIsRejected) {
  UdpOperatorLink link(link_options());
  link.start();
  OperatorStationClient intruder(client_options(link.local_port(), LinkKey::generate()));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(intruder.send_sample(odd_sample(i + 1)));
  ASSERT_TRUE(wait_until([&] { return link.counters().auth_failed == 5; }));
  OperatorSample got;
  EXPECT_FALSE(link.poll(got));
  EXPECT_EQ(link.counters().accepted, 0u);
  // And the station with the wrong key rejects the link's feedback.
  OperatorStationClient good(client_options(link.local_port()));
  ASSERT_TRUE(good.send_sample(odd_sample(1)));
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  UdpLinkOptions lo = link_options(LinkKey::generate());
  lo.peer_address = "127.0.0.1";
  lo.peer_port = good.local_port();
  UdpOperatorLink other(lo);
  other.start();
  other.send_feedback(OperatorFeedback{});
  OperatorFeedback fb;
  EXPECT_FALSE(good.receive_feedback(fb, 0.5));
  EXPECT_TRUE(wait_until([&] {
    good.receive_feedback(fb, 0.01);
    return good.counters().auth_failed == 1;
  }));
}

TEST(UdpLink, ReplayedDatagramIsRejected) {
  UdpOperatorLink link(link_options());
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  ASSERT_TRUE(client.send_sample(odd_sample(1.0)));
  OperatorSample got;
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  const std::vector<std::uint8_t> captured(client.last_sent().begin(), client.last_sent().end());
  ASSERT_EQ(captured.size(), kSampleDatagramBytes);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(client.send_raw(captured));
  ASSERT_TRUE(wait_until([&] { return link.counters().replayed == 3; }));
  EXPECT_FALSE(link.poll(got)) << "a replay must not deliver the sample again";
  EXPECT_EQ(link.counters().accepted, 1u);
  bool named = false;
  for (const std::string& f : link.faults()) named = named || f.find("replayed") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(UdpLink, ReorderedDatagramIsDroppedLatestWins) {
  UdpOperatorLink link(link_options());
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  LinkBuffer b5{}, b3{};
  const size_t n5 = client.codec().encode_sample(5, 0, odd_sample(5.0), b5);
  const size_t n3 = client.codec().encode_sample(3, 0, odd_sample(3.0), b3);
  ASSERT_TRUE(client.send_raw({b5.data(), n5}));
  ASSERT_TRUE(client.send_raw({b3.data(), n3}));
  ASSERT_TRUE(wait_until([&] { return link.counters().received == 2; }));
  const LinkCounters c = link.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.replayed, 1u);
  OperatorSample got;
  ASSERT_TRUE(link.poll(got));
  EXPECT_EQ(got.t, 5.0);
  EXPECT_EQ(link.latest_sequence(), 5u);
  EXPECT_FALSE(link.poll(got));
}

TEST(UdpLink, MalformedAndReflectedDatagramsAreCounted) {
  UdpOperatorLink link(link_options());
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  const LinkCodec& codec = client.codec();
  LinkBuffer buf{};
  const size_t n = codec.encode_sample(10, 0, odd_sample(1.0), buf);
  ASSERT_TRUE(client.send_raw({buf.data(), 0}));   // empty
  ASSERT_TRUE(client.send_raw({buf.data(), 20}));  // shorter than header + tag
  std::vector<std::uint8_t> big(1400, 0xAB);
  ASSERT_TRUE(client.send_raw(big));  // oversized
  std::vector<std::uint8_t> extra(buf.begin(), buf.begin() + static_cast<long>(n));
  extra.push_back(0);
  ASSERT_TRUE(client.send_raw(extra));  // one byte too many
  LinkBuffer h{};
  codec.encode_heartbeat(LinkKind::kSample, 11, 0, h);  // authenticated, sample kind with no payload
  ASSERT_TRUE(client.send_raw({h.data(), kHeartbeatDatagramBytes}));
  codec.encode_heartbeat(static_cast<LinkKind>(9), 12, 0, h);  // authenticated, unknown kind
  ASSERT_TRUE(client.send_raw({h.data(), kHeartbeatDatagramBytes}));
  const std::uint64_t malformed = 6;
  ASSERT_TRUE(wait_until([&] { return link.counters().malformed == malformed; }));
  const size_t nf = codec.encode_feedback(13, 0, OperatorFeedback{}, h);  // service → station kind, reflected
  ASSERT_TRUE(client.send_raw({h.data(), nf}));
  ASSERT_TRUE(wait_until([&] { return link.counters().wrong_direction == 1; }));
  OperatorSample got;
  EXPECT_FALSE(link.poll(got));
  EXPECT_EQ(link.counters().accepted, 0u);
  EXPECT_EQ(link.counters().auth_failed, 0u);  // wrong lengths are refused before the tag; the rest carry valid tags
  ASSERT_TRUE(client.send_raw({buf.data(), n}));
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
}

TEST(UdpLink, FuzzedDatagramsAreCountedWithoutCrash) {
  UdpOperatorLink link(link_options());
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  LinkBuffer valid{};
  const size_t n = client.codec().encode_sample(1000, 0, odd_sample(1.0), valid);
  std::mt19937_64 rng(12345);
  std::vector<std::uint8_t> d;
  const int total = 3000;
  int sent = 0;
  for (int batch = 0; batch < total / 100; ++batch) {
    for (int i = 0; i < 100; ++i) {
      const int mode = static_cast<int>(rng() % 3);
      if (mode == 0) {  // random bytes of random length
        d.resize(rng() % 600);
        for (auto& b : d) b = static_cast<std::uint8_t>(rng());
      } else if (mode == 1) {  // a valid datagram with a few random bytes changed
        d.assign(valid.begin(), valid.begin() + static_cast<long>(n));
        const int k = 1 + static_cast<int>(rng() % 4);
        for (int j = 0; j < k; ++j) d[rng() % n] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      } else {  // a valid datagram truncated or extended
        d.assign(valid.begin(), valid.begin() + static_cast<long>(n));
        d.resize(rng() % (2 * n));
        if (d.size() == n) d.push_back(1);
      }
      if (d.size() >= 2) d[0] = kLinkVersion;                                             // get past the cheapest check more often
      if (d.size() == n && std::equal(d.begin(), d.end(), valid.begin())) d[n - 1] ^= 1;  // changes cancelled out
      ASSERT_TRUE(client.send_raw(d));
      ++sent;
    }
    // Pace the batches so the receive buffer never overflows (then every datagram is counted).
    ASSERT_TRUE(wait_until([&] { return link.counters().received == static_cast<std::uint64_t>(sent); }, 30.0)) << batch;
  }
  const LinkCounters c = link.counters();
  EXPECT_EQ(c.accepted, 0u);
  EXPECT_EQ(c.auth_failed + c.malformed, static_cast<std::uint64_t>(total));
  EXPECT_GT(c.auth_failed, 0u);
  EXPECT_GT(c.malformed, 0u);
  OperatorSample got;
  EXPECT_FALSE(link.poll(got));
  ASSERT_TRUE(client.send_raw({valid.data(), n}));
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  expect_same(got, odd_sample(1.0));
}

TEST(UdpLink, GloveStreamRefusesSamplesWithoutGloveJoints) {
  UdpOperatorLink link(glove_stream_options(link_options()));
  EXPECT_EQ(link.name().rfind("glove-udp:", 0), 0u) << link.name();
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  OperatorSample no_glove = odd_sample(1.0);
  no_glove.has_glove = false;
  ASSERT_TRUE(client.send_sample(no_glove));
  ASSERT_TRUE(wait_until([&] { return link.counters().rejected_content == 1; }));
  OperatorSample got;
  EXPECT_FALSE(link.poll(got));
  ASSERT_TRUE(client.send_sample(odd_sample(2.0)));
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  EXPECT_TRUE(got.has_glove);
  EXPECT_EQ(got.glove_q[5], odd_sample(2.0).glove_q[5]);
}

TEST(UdpLink, RestartedStationIsAcceptedAndSendBeforeStartIsCounted) {
  UdpOperatorLink link(link_options());
  link.send_feedback(OperatorFeedback{});  // not started: counted, no crash
  EXPECT_EQ(link.counters().send_failed, 1u);
  link.start();
  OperatorSample got;
  {
    OperatorStationClient first(client_options(link.local_port()));
    ASSERT_TRUE(first.send_sample(odd_sample(1.0)));
    ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  }
  OperatorStationClient second(client_options(link.local_port()));  // sequence from the clock: higher
  ASSERT_TRUE(second.send_sample(odd_sample(2.0)));
  ASSERT_TRUE(wait_until([&] { return link.poll(got); }));
  EXPECT_EQ(got.t, 2.0);
  // Without a learned or configured peer the first send failed; now it goes to the second station.
  link.send_feedback(OperatorFeedback{});
  OperatorFeedback fb;
  EXPECT_TRUE(second.receive_feedback(fb, 10.0));
  link.stop();
  link.stop();  // idempotent
}

TEST(UdpLinkSetup, NonLoopbackBindIsRefusedWithoutAllowRemote) {
  for (const char* addr : {"0.0.0.0", "192.168.1.10", "10.1.2.3"}) {
    UdpLinkOptions o = link_options();
    o.bind_address = addr;
    try {
      UdpOperatorLink link(o);
      ADD_FAILURE() << addr << " accepted";
    } catch (const LinkError& e) {
      EXPECT_NE(std::string(e.what()).find(addr), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("allow_remote"), std::string::npos) << e.what();
    }
  }
  UdpLinkOptions peer = link_options();
  peer.peer_address = "203.0.113.5";
  peer.peer_port = 4000;
  EXPECT_THROW(UdpOperatorLink{peer}, LinkError);
  UdpLinkOptions bad = link_options();
  bad.bind_address = "not-an-address";
  try {
    UdpOperatorLink link(bad);
    ADD_FAILURE();
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("not-an-address"), std::string::npos) << e.what();
  }
  UdpLinkOptions no_port = link_options();
  no_port.peer_address = "127.0.0.1";
  EXPECT_THROW(UdpOperatorLink{no_port}, LinkError);
  StationClientOptions co = client_options(1234);
  co.service_address = "198.51.100.7";
  EXPECT_THROW(OperatorStationClient{co}, LinkError);

  // With allow_remote the wildcard bind works (and is still reachable on loopback).
  UdpLinkOptions any = link_options();
  any.bind_address = "0.0.0.0";
  any.allow_remote = true;
  UdpOperatorLink link(any);
  link.start();
  OperatorStationClient client(client_options(link.local_port()));
  ASSERT_TRUE(client.send_sample(odd_sample(1.0)));
  OperatorSample got;
  EXPECT_TRUE(wait_until([&] { return link.poll(got); }));
}

TEST(UdpLinkSetup, BindFailureNamesTheAddress) {
  UdpOperatorLink a(link_options());
  a.start();
  UdpLinkOptions o = link_options();
  o.bind_port = a.local_port();
  UdpOperatorLink b(o);
  try {
    b.start();
    ADD_FAILURE() << "second bind to the same port succeeded";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(a.local_port())), std::string::npos) << e.what();
  }
}

void expect_key_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error (expected one mentioning '" << needle << "')";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(UdpLinkSetup, KeyParsingErrorsAreClear) {
  const std::string hex = test_key().to_hex();
  EXPECT_EQ(LinkKey::from_hex("  " + hex + "\n").bytes(), test_key().bytes());
  EXPECT_EQ(LinkKey::from_hex(hex).to_hex(), hex);
  expect_key_error([] { LinkKey::from_hex("abcd"); }, "expected 64 hex digits");
  expect_key_error([&] { LinkKey::from_hex(hex + "00"); }, "got 66");
  expect_key_error([&] { LinkKey::from_hex(hex.substr(0, 10) + "zz" + hex.substr(12)); }, "character 11");
  expect_key_error([] { LinkKey::from_hex(std::string(64, '0'), "TELEGRASP_KEY"); }, "TELEGRASP_KEY: the key is all zeros");
  expect_key_error([] { LinkCodec c{LinkKey{}}; }, "all zeros");
  expect_key_error([] { UdpOperatorLink l{UdpLinkOptions{}}; }, "link key");

  const auto dir = test::temp_dir("link_keys");
  const auto hex_file = dir / "station.key";
  std::ofstream(hex_file) << hex << "\n";
  ::chmod(hex_file.c_str(), 0600);
  EXPECT_EQ(LinkKey::from_file(hex_file).to_hex(), hex);
  ::chmod(hex_file.c_str(), 0644);
  expect_key_error([&] { LinkKey::from_file(hex_file); }, "chmod 600");
  const auto raw_file = dir / "raw.key";
  {
    std::ofstream out(raw_file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(test_key().bytes().data()), 32);
  }
  ::chmod(raw_file.c_str(), 0600);
  EXPECT_EQ(LinkKey::from_file(raw_file).to_hex(), hex);
  const auto short_file = dir / "short.key";
  std::ofstream(short_file) << "0123456789abcdef\n";
  ::chmod(short_file.c_str(), 0600);
  expect_key_error([&] { LinkKey::from_file(short_file); }, short_file.string());
  const auto zero_file = dir / "zero.key";
  std::ofstream(zero_file) << std::string(64, '0');
  ::chmod(zero_file.c_str(), 0600);
  expect_key_error([&] { LinkKey::from_file(zero_file); }, "all zeros");
  expect_key_error([&] { LinkKey::from_file(dir / "missing.key"); }, "missing.key");
  std::filesystem::remove_all(dir);

  const LinkKey a = LinkKey::generate(), b = LinkKey::generate();
  EXPECT_TRUE(a.valid());
  EXPECT_NE(a.to_hex(), b.to_hex());
  EXPECT_EQ(LinkKey::from_hex(a.to_hex()).to_hex(), a.to_hex());
}

}  // namespace
}  // namespace telegrasp
