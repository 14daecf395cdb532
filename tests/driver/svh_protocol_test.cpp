// The SVH serial protocol (src/driver/svh_protocol.hpp): frames byte for byte against the fact sheet's
// worked example, payload round trips, the receive parser under chunking, garbage and corruption, and
// the ticks ↔ rad conversion from the default home settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "telegrasp/driver/svh_protocol.hpp"

namespace telegrasp {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes frame(std::uint8_t index, SvhCommand cmd, int ch, const Bytes& data, std::size_t pad_to = kSvhHostDataBytes) {
  Bytes out(kSvhFrameOverhead + std::max(data.size(), pad_to));
  const std::size_t n = svh_encode_frame(index, cmd, ch, data.empty() ? nullptr : data.data(), data.size(), out.data(), pad_to);
  out.resize(n);
  return out;
}

struct Got {
  std::uint8_t index, address;
  Bytes data;
};

struct Collector {
  SvhParser parser;
  std::vector<Got> got;
  void feed(const std::uint8_t* p, std::size_t n) {
    parser.feed(p, n, [&](const SvhFrameView& f) { got.push_back({f.index, f.address, Bytes(f.data, f.data + f.length)}); });
  }
  void feed(const Bytes& b) { feed(b.data(), b.size()); }
};

// ---- framing ----

TEST(SvhFrame, WorkedExampleFromTheFactSheet) {
  // SET_CONTROL_COMMAND, channel 2 (index distal), target −8000 ticks, index 5.
  std::uint8_t payload[4];
  ASSERT_EQ(svh_put_control_command(-8000, payload), 4u);
  const Bytes f = frame(5, SvhCommand::kSetControlCommand, 2, Bytes(payload, payload + 4));
  Bytes expected = {0x4C, 0xAA, 0x05, 0x21, 0x40, 0x00, 0xC0, 0xE0, 0xFF, 0xFF};
  expected.insert(expected.end(), 60, 0x00);
  expected.push_back(0x9E);
  expected.push_back(0x20);
  ASSERT_EQ(f.size(), 72u);
  EXPECT_EQ(f, expected);
}

TEST(SvhFrame, AddressNibblesLengthAndChecksumsOfAnUnpaddedFrame) {
  EXPECT_EQ(svh_address(SvhCommand::kSetControlCommandAll, 0), 0x03);
  EXPECT_EQ(svh_address(SvhCommand::kSetCurrentSettings, 8), 0x87);
  const Bytes data = {0x01, 0x02, 0xF0, 0x80};
  const Bytes f = frame(254, SvhCommand::kGetFirmwareInfo, 0, data, 0);
  ASSERT_EQ(f.size(), 12u);
  EXPECT_EQ(f[2], 254);
  EXPECT_EQ(f[3], 0x0C);
  EXPECT_EQ(f[4], 4);
  EXPECT_EQ(f[5], 0);
  EXPECT_EQ(f[10], static_cast<std::uint8_t>((0x01 + 0x02 + 0xF0 + 0x80) & 0xFF));  // 0x73
  EXPECT_EQ(f[11], 0x01 ^ 0x02 ^ 0xF0 ^ 0x80);
  // Out-of-range channel or length: nothing written.
  std::uint8_t buf[2 * kSvhMaxDataBytes];
  EXPECT_EQ(svh_encode_frame(0, SvhCommand::kGetControlFeedback, 16, nullptr, 0, buf), 0u);
  EXPECT_EQ(svh_encode_frame(0, SvhCommand::kGetControlFeedback, 0, buf, kSvhMaxDataBytes + 1, buf), 0u);
}

TEST(SvhFrame, LongerDataIsNotTruncatedByThePadding) {
  Bytes data(100);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 7);
  const Bytes f = frame(1, SvhCommand::kSetEncoderValues, 0, data);
  ASSERT_EQ(f.size(), 108u);
  EXPECT_EQ(f[4] | (f[5] << 8), 100);
  Collector c;
  c.feed(f);
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_EQ(c.got[0].data, data);
}

// ---- payload round trips ----

TEST(SvhPayload, ControlCommandAllRoundTripLittleEndian) {
  const std::array<std::int32_t, kSvhChannels> t = {-175000, 1, -1, 0x12345678, -8000, 42000, 0, -2147483647 - 1, 2147483647};
  std::uint8_t buf[64];
  ASSERT_EQ(svh_put_control_command_all(t, buf), 36u);
  EXPECT_EQ(buf[12], 0x78);  // channel 3, lowest byte first
  EXPECT_EQ(buf[15], 0x12);
  const Bytes f = frame(9, SvhCommand::kSetControlCommandAll, 0, Bytes(buf, buf + 36));
  Collector c;
  c.feed(f);
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_EQ(c.got[0].address, 0x03);
  EXPECT_EQ(c.got[0].data.size(), 64u);
  std::array<std::int32_t, kSvhChannels> back{};
  ASSERT_TRUE(svh_parse_control_command_all(c.got[0].data.data(), c.got[0].data.size(), back));
  EXPECT_EQ(back, t);
  EXPECT_FALSE(svh_parse_control_command_all(buf, 35, back));
}

TEST(SvhPayload, FeedbackAllIsNinePositionsThenNineCurrents) {
  SvhFeedbackAll fb;
  for (int i = 0; i < kSvhChannels; ++i) {
    fb.position_ticks[static_cast<size_t>(i)] = -1000 * i - 7;
    fb.current_ma[static_cast<size_t>(i)] = static_cast<std::int16_t>(50 * i - 200);
  }
  std::uint8_t buf[64];
  ASSERT_EQ(svh_put_feedback_all(fb, buf), 54u);
  // current of channel 0 (−200 = 0xFF38) right after the 36 position bytes
  EXPECT_EQ(buf[36], 0x38);
  EXPECT_EQ(buf[37], 0xFF);
  SvhFeedbackAll back;
  ASSERT_TRUE(svh_parse_feedback_all(buf, 54, back));
  EXPECT_EQ(back.position_ticks, fb.position_ticks);
  EXPECT_EQ(back.current_ma, fb.current_ma);
  EXPECT_FALSE(svh_parse_feedback_all(buf, 53, back));

  SvhChannelFeedback one{-123456, -321}, one_back;
  ASSERT_EQ(svh_put_channel_feedback(one, buf), 6u);
  ASSERT_TRUE(svh_parse_channel_feedback(buf, 6, one_back));
  EXPECT_EQ(one_back.position_ticks, -123456);
  EXPECT_EQ(one_back.current_ma, -321);
}

TEST(SvhPayload, ControllerStateAndSettingsRoundTrip) {
  const SvhControllerState s{0x001F, 0x001E, 0x0203, 0x0201, 1, 0};
  std::uint8_t buf[64];
  ASSERT_EQ(svh_put_controller_state(s, buf), 12u);
  EXPECT_EQ(buf[4], 0x03);
  EXPECT_EQ(buf[5], 0x02);
  SvhControllerState sb;
  ASSERT_TRUE(svh_parse_controller_state(buf, 12, sb));
  EXPECT_EQ(sb, s);

  const SvhPositionSettings p = svh_default_position_settings()[3];
  ASSERT_EQ(svh_put_position_settings(p, buf), 40u);
  float kd = 0;
  std::memcpy(&kd, buf + 36, 4);  // little-endian host: the raw IEEE-754 bits
  EXPECT_EQ(kd, 1000.0f);
  SvhPositionSettings pb;
  ASSERT_TRUE(svh_parse_position_settings(buf, 40, pb));
  EXPECT_EQ(pb.dwmx, 40.0e3f);
  EXPECT_EQ(pb.kp, 0.8f);
  EXPECT_EQ(pb.wmn, -1.0e6f);

  const SvhCurrentSettings c = svh_default_current_settings()[8];
  ASSERT_EQ(svh_put_current_settings(c, buf), 40u);
  SvhCurrentSettings cb;
  ASSERT_TRUE(svh_parse_current_settings(buf, 40, cb));
  EXPECT_EQ(cb.wmx, 500.0f);
  EXPECT_EQ(cb.imn, -4.0f);
  EXPECT_EQ(cb.ki, 60.0f);
  EXPECT_EQ(cb.umx, 255.0f);
  EXPECT_FALSE(svh_parse_current_settings(buf, 39, cb));
}

TEST(SvhPayload, FirmwareInfo) {
  SvhFirmwareInfo fw;
  std::memcpy(fw.id.data(), "svh", 4);
  fw.version_major = 2;
  fw.version_minor = 3;
  std::snprintf(fw.text.data(), fw.text.size(), "test firmware");
  std::uint8_t buf[64];
  ASSERT_EQ(svh_put_firmware_info(fw, buf), 56u);
  EXPECT_EQ(buf[4], 2);
  EXPECT_EQ(buf[6], 3);
  SvhFirmwareInfo back;
  ASSERT_TRUE(svh_parse_firmware_info(buf, 56, back));
  EXPECT_STREQ(back.id.data(), "svh");
  EXPECT_EQ(back.version_major, 2);
  EXPECT_EQ(back.version_minor, 3);
  EXPECT_STREQ(back.text.data(), "test firmware");
}

TEST(SvhPayload, EnableSequence) {
  const auto seq = svh_fault_reset_sequence();
  EXPECT_EQ(seq[0], (SvhControllerState{0x1F, 0x1F, 0, 0, 0, 0}));
  EXPECT_EQ(seq[1], (SvhControllerState{0x1F, 0x1F, 0x200, 0x200, 0, 0}));
  EXPECT_EQ(seq[2], (SvhControllerState{0x1F, 0x1F, 0x200, 0x200, 1, 1}));
  EXPECT_EQ(svh_enable_state(0x005, false), (SvhControllerState{0x1F, 0x1F, 0x205, 0x205, 0, 0}));
  EXPECT_EQ(svh_enable_state(0xFFFF, true), (SvhControllerState{0x1F, 0x1F, 0x3FF, 0x3FF, 1, 1}));
  EXPECT_EQ(svh_disable_all_state(), (SvhControllerState{0x1F, 0x1F, 0, 0, 0, 0}));
}

// ---- parser ----

std::vector<Bytes> sample_frames(int n) {
  std::vector<Bytes> frames;
  for (int i = 0; i < n; ++i) {
    SvhFeedbackAll fb;
    for (int ch = 0; ch < kSvhChannels; ++ch) {
      // 0x4C and 0xAA inside the data on purpose
      fb.position_ticks[static_cast<size_t>(ch)] = static_cast<std::int32_t>(0x4CAA4C00 + i * 31 + ch);
      fb.current_ma[static_cast<size_t>(ch)] = static_cast<std::int16_t>(0x4C4C - i);
    }
    std::uint8_t buf[64];
    const std::size_t len = svh_put_feedback_all(fb, buf);
    frames.push_back(frame(static_cast<std::uint8_t>(i), SvhCommand::kSetControlCommandAll, 0, Bytes(buf, buf + len), 0));
  }
  return frames;
}

Bytes concat(const std::vector<Bytes>& frames) {
  Bytes all;
  for (const Bytes& f : frames) all.insert(all.end(), f.begin(), f.end());
  return all;
}

void expect_all(const Collector& c, const std::vector<Bytes>& frames) {
  ASSERT_EQ(c.got.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(c.got[i].index, frames[i][2]) << i;
    EXPECT_EQ(c.got[i].data, Bytes(frames[i].begin() + 6, frames[i].end() - 2)) << i;
  }
}

TEST(SvhParser, ByteByByte) {
  const auto frames = sample_frames(20);
  Collector c;
  for (std::uint8_t b : concat(frames)) c.feed(&b, 1);
  expect_all(c, frames);
  EXPECT_EQ(c.parser.checksum_errors(), 0u);
  EXPECT_EQ(c.parser.discarded_bytes(), 0u);
}

TEST(SvhParser, RandomChunks) {
  const auto frames = sample_frames(200);
  const Bytes all = concat(frames);
  std::mt19937 rng(7);
  Collector c;
  for (std::size_t i = 0; i < all.size();) {
    const std::size_t n = std::min<std::size_t>(all.size() - i, std::uniform_int_distribution<std::size_t>(1, 150)(rng));
    c.feed(all.data() + i, n);
    i += n;
  }
  expect_all(c, frames);
}

TEST(SvhParser, LeadingGarbageAndARepeatedHeaderByte) {
  const auto frames = sample_frames(3);
  Bytes stream = {0x00, 0xFF, 0xAA, 0x4C, 0x00, 0x4C, 0x4C, 0x4C};  // ends in repeated 0x4C
  Bytes rest = concat(frames);
  rest.erase(rest.begin());  // the stream's last 0x4C starts the first frame
  stream.insert(stream.end(), rest.begin(), rest.end());
  Collector c;
  c.feed(stream);
  expect_all(c, frames);
  EXPECT_EQ(c.parser.discarded_bytes(), 7u);
}

TEST(SvhParser, BadChecksumIsCountedAndTheNextFrameStillParses) {
  auto frames = sample_frames(3);
  frames[1][frames[1].size() - 2] ^= 0x01;  // ck1
  Collector c;
  c.feed(concat(frames));
  ASSERT_EQ(c.got.size(), 2u);
  EXPECT_EQ(c.got[0].index, 0);
  EXPECT_EQ(c.got[1].index, 2);
  EXPECT_EQ(c.parser.checksum_errors(), 1u);
  // A flipped data byte is caught by the checksums too.
  auto more = sample_frames(2);
  more[0][10] ^= 0x40;
  c.feed(concat(more));
  ASSERT_EQ(c.got.size(), 3u);
  EXPECT_EQ(c.got[2].index, 1);
  EXPECT_EQ(c.parser.checksum_errors(), 2u);
}

TEST(SvhParser, TruncatedFrameFollowedByAGoodOne) {
  const auto frames = sample_frames(2);
  Bytes stream(frames[0].begin(), frames[0].begin() + 30);  // cut off mid-data
  stream.insert(stream.end(), frames[1].begin(), frames[1].end());
  // Bytes after it complete the bogus candidates (the cut frame, and 4C AA patterns inside its data whose
  // "length" can reach 1024): only then are they rejected and the good frame found by the rescan.
  stream.insert(stream.end(), kSvhMaxDataBytes + kSvhFrameOverhead, 0x00);
  Collector c;
  c.feed(stream);
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_EQ(c.got[0].index, 1);
  EXPECT_GE(c.parser.checksum_errors(), 1u);
  // A frame truncated at the end of the stream yields nothing (yet), and reset() forgets it.
  Collector d;
  d.feed(Bytes(frames[0].begin(), frames[0].end() - 1));
  EXPECT_TRUE(d.got.empty());
  d.parser.reset();
  d.feed(frames[1]);
  ASSERT_EQ(d.got.size(), 1u);
}

TEST(SvhParser, AbsurdLengthIsRejectedAndResynced) {
  const auto frames = sample_frames(1);
  Bytes stream = {0x4C, 0xAA, 0x01, 0x03, 0x01, 0x04};  // length 0x0401 = 1025
  stream.insert(stream.end(), frames[0].begin(), frames[0].end());
  Collector c;
  c.feed(stream);
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_EQ(c.parser.length_errors(), 1u);
  // A smaller bound set by the user applies too.
  SvhParser small(64);
  int n = 0;
  Bytes big = frame(0, SvhCommand::kSetEncoderValues, 0, Bytes(65, 1));
  small.feed(big.data(), big.size(), [&](const SvhFrameView&) { ++n; });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(small.length_errors(), 1u);
}

TEST(SvhParser, GoodFramesSurviveRandomGarbageBetweenThem) {
  const auto frames = sample_frames(100);
  std::mt19937 rng(11);
  Bytes stream;
  for (const Bytes& f : frames) {
    const int g = std::uniform_int_distribution<int>(0, 40)(rng);
    for (int i = 0; i < g; ++i) {
      const int r = std::uniform_int_distribution<int>(0, 9)(rng);
      stream.push_back(r == 0 ? 0x4C : (r == 1 ? 0xAA : static_cast<std::uint8_t>(rng())));
    }
    stream.insert(stream.end(), f.begin(), f.end());
  }
  stream.insert(stream.end(), 1100, 0x00);  // flushes any bogus candidate still open at the end
  Collector c;
  c.feed(stream);
  expect_all(c, frames);
  // And pure garbage never crashes nor yields frames with bad checksums.
  Collector g;
  Bytes noise(200000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng() % 3 == 0 ? (rng() % 2 ? 0x4C : 0xAA) : rng());
  g.feed(noise);
  // (a random candidate passes both checksums by chance, about 1 in 65536)
  EXPECT_LT(g.got.size(), 10u);
  EXPECT_GT(g.parser.discarded_bytes(), 150000u);
}

// ---- ticks ↔ rad ----

TEST(SvhTicks, ScaleAndSignFromTheDefaultHomeSettings) {
  const auto& h = svh_default_home_settings();
  EXPECT_NEAR(svh_rad_per_tick(h[3]), +2.000e-5, 1e-9);  // index proximal
  EXPECT_NEAR(svh_rad_per_tick(h[5]), +2.000e-5, 1e-9);  // middle proximal
  EXPECT_NEAR(svh_rad_per_tick(h[0]), -5.706e-6, 1e-9);  // thumb flexion
  EXPECT_NEAR(svh_rad_per_tick(h[1]), -6.828e-6, 1e-9);  // thumb opposition
  EXPECT_NEAR(svh_rad_per_tick(h[2]), -2.956e-5, 1e-8);  // index distal
  EXPECT_NEAR(svh_rad_per_tick(h[6]), -2.178e-5, 1e-8);  // ring
  EXPECT_NEAR(svh_rad_per_tick(h[8]), -1.289e-5, 1e-8);  // spread
  EXPECT_EQ(svh_homing_order(), (std::array<int, kSvhChannels>{3, 5, 1, 0, 8, 4, 2, 6, 7}));
  const auto& cur = svh_default_current_settings();
  const std::array<float, kSvhChannels> wmx = {500, 500, 300, 350, 300, 350, 300, 300, 500};
  for (int ch = 0; ch < kSvhChannels; ++ch) EXPECT_EQ(cur[static_cast<size_t>(ch)].wmx, wmx[static_cast<size_t>(ch)]) << ch;
}

TEST(SvhTicks, CalibrationFromTheHardStop) {
  const auto& h = svh_default_home_settings();
  // Thumb flexion (direction +1): the stop is the upper end; rad 0 at pos_max, 0.97 at pos_min.
  const SvhChannelCalibration t = svh_calibrate(h[0], 100000);
  EXPECT_EQ(t.pos_min_ticks, 100000 - 175000);
  EXPECT_EQ(t.pos_max_ticks, 100000 - 5000);
  EXPECT_EQ(t.home_ticks, 100000 - 15000);
  EXPECT_EQ(t.ref_ticks, t.pos_max_ticks);
  EXPECT_NEAR(t.to_rad(t.pos_max_ticks), 0.0, 1e-12);
  EXPECT_NEAR(t.to_rad(t.pos_min_ticks), 0.97, 1e-9);
  EXPECT_NEAR(t.to_rad(t.home_ticks), 10000 * 5.70588e-6, 1e-6);
  // Index proximal (direction −1): the stop is the lower end; rad 0 at pos_min, 0.8 at pos_max.
  const SvhChannelCalibration p = svh_calibrate(h[3], -20000);
  EXPECT_EQ(p.pos_min_ticks, -18000);
  EXPECT_EQ(p.pos_max_ticks, 22000);
  EXPECT_EQ(p.home_ticks, -18000);  // P − 8000 lies past the stop: clamped to pos_min
  EXPECT_EQ(p.ref_ticks, p.pos_min_ticks);
  EXPECT_NEAR(p.to_rad(p.pos_max_ticks), 0.8, 1e-12);
  EXPECT_NEAR(p.to_rad(-18000 + 1), 2.0e-5, 1e-12);
  // Round trips: ticks → rad → ticks exact; rad → ticks → rad within half a tick.
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const SvhChannelCalibration c = svh_calibrate(h[static_cast<size_t>(ch)], 1234 * ch - 5000);
    for (std::int32_t k = c.pos_min_ticks; k <= c.pos_max_ticks; k += 997) EXPECT_EQ(c.to_ticks(c.to_rad(k)), k) << ch;
    for (double r = 0.0; r <= h[static_cast<size_t>(ch)].range_rad; r += 0.01)
      EXPECT_NEAR(c.to_rad(c.to_ticks(r)), r, 0.5 * std::abs(c.rad_per_tick) + 1e-12) << ch;
    EXPECT_EQ(c.clamp(c.to_ticks(-0.5)), c.ref_ticks);  // past open → the open limit
    EXPECT_EQ(c.clamp(c.to_ticks(10.0)), h[static_cast<size_t>(ch)].direction > 0 ? c.pos_min_ticks : c.pos_max_ticks);
    EXPECT_EQ(c.to_ticks(std::nan("")), c.ref_ticks);
  }
}

}  // namespace
}  // namespace telegrasp
