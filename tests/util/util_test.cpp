// The shared utilities: quantiles (closed forms), the fixed histogram against exact order statistics,
// the single-producer ring across two threads, and random actuator configurations within the limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "support/test_paths.hpp"
#include "telegrasp/model/random_actuators.hpp"
#include "telegrasp/util/excerpt.hpp"
#include "telegrasp/util/histogram.hpp"
#include "telegrasp/util/pose.hpp"
#include "telegrasp/util/spsc_ring.hpp"

namespace telegrasp {
namespace {

TEST(Quantile, LinearInterpolationBetweenOrderStatistics) {
  EXPECT_EQ(quantile({}, 0.5), 0.0);
  EXPECT_EQ(quantile({3.0}, 0.9), 3.0);
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.5);  // position 1.5 of 1, 2, 3, 4
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({0.0, 10.0}, 0.25), 2.5);
  EXPECT_DOUBLE_EQ(quantile({0.0, 10.0}, 7.0), 10.0);  // clamped
}

TEST(Histogram, PercentilesWithinOneBinOfTheExactOrderStatistic) {
  Histogram h(0.1, 1000);  // 0 … 100
  std::mt19937 rng(5);
  std::exponential_distribution<double> d(0.2);
  std::vector<double> v;
  for (int i = 0; i < 20000; ++i) {
    const double x = std::min(d(rng), 99.0);
    v.push_back(x);
    h.add(x);
  }
  std::sort(v.begin(), v.end());
  for (double q : {0.01, 0.5, 0.9, 0.99}) {
    const double exact = v[static_cast<size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1];
    EXPECT_LE(h.quantile(q), exact + 1e-12) << q;
    EXPECT_GT(h.quantile(q), exact - 0.1 - 1e-12) << q;
  }
  EXPECT_DOUBLE_EQ(h.max(), v.back());
  EXPECT_EQ(h.count(), 20000U);
  h.add(1e9);  // beyond the range: the last bin, the exact max
  EXPECT_DOUBLE_EQ(h.max(), 1e9);
  EXPECT_NEAR(h.quantile(1.0), 99.9, 1e-9);
  h.clear();
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.quantile(0.5), 0.0);
}

TEST(SpscRing, FullRingRefusesAndCountsAndOrderIsKeptAcrossThreads) {
  SpscRing<int> small(4);
  EXPECT_EQ(small.capacity(), 3U);
  EXPECT_TRUE(small.push(1) && small.push(2) && small.push(3));
  EXPECT_FALSE(small.push(4));
  EXPECT_EQ(small.dropped(), 1U);
  int x = 0;
  EXPECT_TRUE(small.pop(x));
  EXPECT_EQ(x, 1);

  SpscRing<long> ring(64);
  constexpr long kN = 200000;
  std::thread producer([&] {
    for (long i = 0; i < kN;)
      if (ring.push(i)) ++i;
  });
  long expected = 0, bad = 0;
  while (expected < kN) {
    long v = 0;
    if (ring.pop(v)) bad += v != expected++;
  }
  producer.join();
  EXPECT_EQ(bad, 0);
}

TEST(RandomActuators, WithinLimitsAndTheSameDrawsAsTheLoopItReplaces) {
  const HandModel m = test::bundled("schunk_svh");
  std::mt19937 a(9), b(9);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd x = random_actuators(m, a);
    ASSERT_EQ(x.size(), m.num_actuators());
    for (int i = 0; i < m.num_actuators(); ++i) {
      const auto& act = m.actuators[static_cast<size_t>(i)];
      EXPECT_GE(x[i], act.min);
      EXPECT_LE(x[i], act.max);
      EXPECT_EQ(x[i], std::uniform_real_distribution<double>(act.min, act.max)(b));
    }
  }
}

TEST(Pose, CompositionAndInverse) {
  Pose X_AB;
  X_AB.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_AB.p = Eigen::Vector3d(0.1, -0.2, 0.3);
  const Eigen::Vector3d p_B(0.5, 0.25, -1.0);
  EXPECT_LT(((X_AB.inverse() * X_AB) * p_B - p_B).norm(), 1e-12);
  EXPECT_LT((X_AB * p_B - (X_AB.R * p_B + X_AB.p)).norm(), 1e-15);
}

}  // namespace
}  // namespace telegrasp

TEST(Excerpt, ShortPrintableValuesAreQuotedWhole) {
  EXPECT_EQ(telegrasp::excerpt("finger_a"), "finger_a");
  EXPECT_EQ(telegrasp::quoted("1e-310x"), "'1e-310x'");
  const std::string exactly(telegrasp::kMaxExcerpt, 'a');
  EXPECT_EQ(telegrasp::excerpt(exactly), exactly);  // fits exactly: nothing cut
}

TEST(Excerpt, LongValuesAreCutToTheLimitWithAMark) {
  const std::string two_mb(2u << 20, '7');
  const std::string e = telegrasp::excerpt(two_mb);
  EXPECT_EQ(e.size(), telegrasp::kMaxExcerpt);
  EXPECT_EQ(e.substr(e.size() - 3), "...");
  EXPECT_EQ(e.substr(0, e.size() - 3), std::string(telegrasp::kMaxExcerpt - 3, '7'));
  EXPECT_EQ(telegrasp::excerpt(std::string(81, 'b')).size(), 80u);
}

TEST(Excerpt, BinaryBytesAreEscapedAndNeverSplit) {
  const std::string bin = std::string("a\0b\n\xff", 5);
  EXPECT_EQ(telegrasp::excerpt(bin), "a\\x00b\\x0a\\xff");
  // 30 bytes of 0xfe escape to 120 characters: cut at whole escapes.
  const std::string e = telegrasp::excerpt(std::string(30, '\xfe'));
  EXPECT_LE(e.size(), telegrasp::kMaxExcerpt);
  EXPECT_EQ(e.substr(e.size() - 3), "...");
  EXPECT_EQ((e.size() - 3) % 4, 0u);
  for (char c : e) EXPECT_TRUE(c >= 0x20 && c < 0x7f);
}
