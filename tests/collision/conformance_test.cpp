// One contract for every collision backend: the checker (CollisionChecker, the code the supervisor
// and the planner trust), the independent FCL re-check (IndependentCollisionCheck, offline
// validation) and Bullet's pair distances (BulletPairDistance, the simulator's narrow phase). Each is
// wrapped in a small adapter (the same five questions: set a configuration, is anything in contact,
// the closest tested pair, one pair's distance, which pairs are tested) and the same typed tests run on
// each, on the bundled hands (robotiq_3f, schunk_svh), against a dense independent reference
// (dense_reference.hpp: the cores' surfaces sampled to a covering radius e = 0.07 mm by branch and
// bound, exact point distances):
//
//   1. home and every mode's ready configuration are collision-free, their clearance as the reference's;
//   2. known collisions are detected: every pair the reference finds interpenetrating by >= 1 mm;
//   3. minimum distance and every near pair's distance agree with the reference: with r the
//      reference (clamped at 0), r − e − too_near <= d <= r + too_far; far pairs (a lower bound
//      beyond 5 mm) are at least that bound; the closest pair reported is (within the bounds) a closest pair;
//   4. allowed pairs are ignored: never tested, never the closest pair, never a collision — at home,
//      where allowed pairs do interpenetrate;
//   5. distance consistent with the penetration sign: contact iff the minimum distance is <= 0, the
//      minimum is the least pair distance, a pair at <= 0 is a contact; and monotone: along a sweep into
//      a collision, pair distances order as the reference's (beyond the tolerances);
//   6. symmetric pair order: d(a, b) == d(b, a), bit for bit; the closest pair as (low, high) link index;
//   7. results do not depend on the order of the queries.
//
// Per-backend tolerances (each adapter's kTooFar / kTooNear, the measured errors printed by test 3):
// the checker is exact (1e-9 m); the independent check's FCL distances (libccd GJK, its tolerance set
// to 1e-8; fcl#508 is about the default) within 5 µm; Bullet rounds box edges and corners by its
// 0.5 mm collision margin (up to (√3 − 1) · 0.5 mm per box too far) and works in single precision (in
// millimetre units, see bullet_distance.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dense_reference.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/collision/independent_check.hpp"
#include "telegrasp/model/random_actuators.hpp"
#include "telegrasp/sim/bullet_distance.hpp"

namespace telegrasp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNear_m = 0.005;  // pairs whose lower bound comes this close get the dense reference
constexpr double kDeep_m = 0.001;  // "known collision": interpenetrating by at least this much

struct Closest {
  double distance_m;
  int link_a, link_b;
};

// ---- the adapters: one per backend ----

struct CheckerBackend {
  static constexpr const char* kName = "CollisionChecker";
  static constexpr double kTooFar = 1e-9, kTooNear = 1e-9;
  CheckerBackend(const HandModel& m, const AllowedCollisions& acm) : cc(m, acm) {}
  void set(const Eigen::VectorXd& a) { cc.set_configuration(a); }
  bool collides() { return cc.in_collision(0.0); }
  Closest closest() {
    const CollisionQuery q = cc.query(0.0);
    return {q.min_distance_m, q.closest_a, q.closest_b};
  }
  double pair(int a, int b) { return cc.pair_distance(a, b); }
  CollisionChecker cc;
};

struct IndependentBackend {
  static constexpr const char* kName = "IndependentCollisionCheck";
  // libccd GJK at the check's 1e-8 distance tolerance: measured below 1.5 µm from the exact distance.
  static constexpr double kTooFar = 5e-6, kTooNear = 1e-6;
  // A margin beyond the hand's size: every pair gets its FCL distance.
  IndependentBackend(const HandModel& m, const AllowedCollisions& acm) : check(m, acm, 1.0) {}
  void set(const Eigen::VectorXd& a) { cur = a; }
  bool collides() { return check.collides(cur); }
  Closest closest() {
    const IndependentResult r = check.check(cur);
    return {r.min_distance_m, r.link_a, r.link_b};
  }
  double pair(int a, int b) { return check.pair_distance(cur, a, b); }
  IndependentCollisionCheck check;
  Eigen::VectorXd cur;
};

struct BulletBackend {
  static constexpr const char* kName = "BulletPairDistance";
  // Box edges and corners rounded by the 0.5 mm margin: up to (√3 − 1) · 0.5 mm per box too far
  // (measured up to 0.59 mm on box pairs); single precision otherwise (~1 µm).
  static constexpr double kTooFar = 0.75e-3, kTooNear = 2e-6;
  BulletBackend(const HandModel& m, const AllowedCollisions& acm) : bullet(m, acm) {}
  void set(const Eigen::VectorXd& a) { bullet.set_configuration(a); }
  bool collides() { return bullet.in_collision(); }
  Closest closest() {
    const BulletDistanceResult r = bullet.min_distance();
    return {r.distance_m, r.link_a, r.link_b};
  }
  double pair(int a, int b) { return bullet.pair_distance(a, b); }
  BulletPairDistance bullet;
};

// ---- the reference data, computed once per hand and shared by the backends ----

struct PairRef {
  int la, lb;
  double bound;       // a lower bound on max(distance, 0) (bounding spheres, coarse samples)
  double ref = kInf;  // the dense reference (+inf: not computed, the pair is far)
};

struct ConfigRef {
  std::string label;
  Eigen::VectorXd a;
  std::vector<PairRef> pairs;  // every tested link pair
  double min_ref = kInf;       // over the tested pairs
};

struct HandData {
  HandModel model;
  AllowedCollisions acm;
  double e = 0.0;
  std::vector<std::pair<int, int>> tested, allowed;  // link pairs with shapes on both links
  std::vector<ConfigRef> free_poses;                 // home and each mode's ready configuration
  std::vector<ConfigRef> random;                     // seeded uniform configurations
  std::vector<ConfigRef> deep;                       // configurations with a pair interpenetrating >= kDeep_m
  ConfigRef home_allowed;                            // home, the reference over the allowed pairs
  struct Sweep {                                     // home → a known collision, for its deepest pair
    std::string label;
    int la, lb;
    std::vector<Eigen::VectorXd> a;
    std::vector<double> ref;  // clamped at 0
  };
  std::vector<Sweep> sweeps;
};

ConfigRef evaluate(test::DenseReference& ref, const std::vector<std::pair<int, int>>& pairs, const std::string& label,
                   const Eigen::VectorXd& a) {
  ConfigRef c{label, a, {}, kInf};
  ref.set_configuration(a);
  for (const auto& [la, lb] : pairs) c.pairs.push_back({la, lb, ref.lower_bound(la, lb)});
  std::vector<size_t> order(c.pairs.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return c.pairs[x].bound < c.pairs[y].bound; });
  for (size_t k : order) {
    PairRef& p = c.pairs[k];
    if (p.bound >= kNear_m && p.bound > c.min_ref) break;  // the rest are farther than both
    p.ref = ref.pair(p.la, p.lb);
    c.min_ref = std::min(c.min_ref, p.ref);
  }
  return c;
}

const HandData& hand(const std::string& name) {
  static std::map<std::string, std::unique_ptr<HandData>> cache;
  auto& h = cache[name];
  if (h) return *h;
  h = std::make_unique<HandData>();
  h->model = test::bundled(name);
  h->acm = compute_allowed_collisions(h->model);
  const HandModel& m = h->model;
  test::DenseReference ref(m);
  h->e = ref.covering_radius();
  const int nl = static_cast<int>(m.links.size());
  for (int a = 0; a < nl; ++a)
    for (int b = a + 1; b < nl; ++b)
      if (ref.has_shapes(a) && ref.has_shapes(b)) (h->acm.allowed(a, b) ? h->allowed : h->tested).emplace_back(a, b);
  h->free_poses.push_back(evaluate(ref, h->tested, "home", m.home_actuators()));
  for (const Mode& mode : m.modes) h->free_poses.push_back(evaluate(ref, h->tested, mode.name + ".ready", mode.ready));
  h->home_allowed = evaluate(ref, h->allowed, "home (allowed pairs)", m.home_actuators());
  std::mt19937_64 rng(11);
  for (int k = 0; k < 60; ++k) h->random.push_back(evaluate(ref, h->tested, "random " + std::to_string(k), random_actuators(m, rng)));
  for (const ConfigRef& c : h->random)
    if (c.min_ref <= -kDeep_m) h->deep.push_back(c);
  for (int k = 0; h->deep.size() < 12 && k < 400; ++k) {
    ConfigRef c = evaluate(ref, h->tested, "deep " + std::to_string(k), random_actuators(m, rng));
    if (c.min_ref <= -kDeep_m) h->deep.push_back(std::move(c));
  }
  for (size_t k = 0; k < std::min<size_t>(h->deep.size(), 4); ++k) {
    const ConfigRef& hit = h->deep[k];
    const auto deepest =
        std::min_element(hit.pairs.begin(), hit.pairs.end(), [](const PairRef& x, const PairRef& y) { return x.ref < y.ref; });
    HandData::Sweep sw{hit.label, deepest->la, deepest->lb, {}, {}};
    const Eigen::VectorXd& a0 = h->free_poses.front().a;
    for (int s = 0; s <= 24; ++s) {
      sw.a.push_back(a0 + (s / 24.0) * (hit.a - a0));
      ref.set_configuration(sw.a.back());
      sw.ref.push_back(std::max(ref.pair(sw.la, sw.lb), 0.0));
    }
    h->sweeps.push_back(std::move(sw));
  }
  return *h;
}

// ---- the typed suite ----

template <class Backend>
class CollisionConformance : public ::testing::Test {
 protected:
  static void check_distance(const HandData& h, double d, double ref, const std::string& what) {
    const double r = std::max(ref, 0.0), got = std::max(d, 0.0);
    EXPECT_LE(got, r + Backend::kTooFar) << Backend::kName << " " << what << ": " << d << " m, reference " << ref << " m";
    EXPECT_GE(got, r - h.e - Backend::kTooNear) << Backend::kName << " " << what << ": " << d << " m, reference " << ref << " m";
  }
};

using Backends = ::testing::Types<CheckerBackend, IndependentBackend, BulletBackend>;
class BackendNames {
 public:
  template <class T>
  static std::string GetName(int) {
    return T::kName;
  }
};
TYPED_TEST_SUITE(CollisionConformance, Backends, BackendNames);

const std::vector<std::string> kHands = {"robotiq_3f", "schunk_svh"};

TYPED_TEST(CollisionConformance, HomeAndReadyConfigurationsAreCollisionFree) {
  for (const std::string& name : kHands) {
    const HandData& h = hand(name);
    TypeParam b(h.model, h.acm);
    for (const ConfigRef& c : h.free_poses) {
      ASSERT_GT(c.min_ref, h.e) << name << " " << c.label << ": the reference itself sees contact";
      b.set(c.a);
      EXPECT_FALSE(b.collides()) << name << " " << c.label;
      const Closest q = b.closest();
      EXPECT_GT(q.distance_m, 0.0) << name << " " << c.label;
      this->check_distance(h, q.distance_m, c.min_ref, name + " " + c.label + " minimum distance");
    }
  }
}

TYPED_TEST(CollisionConformance, KnownCollisionsAreDetected) {
  for (const std::string& name : kHands) {
    const HandData& h = hand(name);
    ASSERT_GE(h.deep.size(), 8u) << name << ": too few deeply colliding configurations in the sample";
    std::printf("%s on %s: %zu configurations with a pair interpenetrating by >= %.0f mm\n", TypeParam::kName, name.c_str(), h.deep.size(),
                kDeep_m * 1e3);
    TypeParam b(h.model, h.acm);
    for (const ConfigRef& c : h.deep) {
      b.set(c.a);
      EXPECT_TRUE(b.collides()) << name << " " << c.label;
      EXPECT_LE(b.closest().distance_m, 0.0) << name << " " << c.label;
      for (const PairRef& p : c.pairs) {
        if (p.ref > -kDeep_m) continue;
        EXPECT_LE(b.pair(p.la, p.lb), 0.0) << name << " " << c.label << ": " << h.model.links[static_cast<size_t>(p.la)].name << " - "
                                           << h.model.links[static_cast<size_t>(p.lb)].name << " interpenetrate by >= " << -p.ref * 1e3
                                           << " mm";
      }
    }
  }
}

TYPED_TEST(CollisionConformance, DistancesAgreeWithTheDenseReference) {
  for (const std::string& name : kHands) {
    const HandData& h = hand(name);
    TypeParam b(h.model, h.acm);
    double too_far = 0.0, too_near = 0.0;  // the largest measured errors beyond the reference's bounds
    int near_pairs = 0;
    for (const ConfigRef& c : h.random) {
      b.set(c.a);
      const Closest q = b.closest();
      this->check_distance(h, q.distance_m, c.min_ref, name + " " + c.label + " minimum distance");
      // The reported pair is a closest one: its reference lies within the bounds of the minimum.
      const auto it = std::find_if(c.pairs.begin(), c.pairs.end(), [&](const PairRef& p) { return p.la == q.link_a && p.lb == q.link_b; });
      ASSERT_NE(it, c.pairs.end()) << name << " " << c.label << ": closest pair " << q.link_a << "-" << q.link_b << " is not a tested pair";
      if (std::isfinite(it->ref)) {
        EXPECT_LE(std::max(it->ref, 0.0), std::max(c.min_ref, 0.0) + h.e + TypeParam::kTooFar + TypeParam::kTooNear)
            << name << " " << c.label;
      }
      for (const PairRef& p : c.pairs) {
        const double d = b.pair(p.la, p.lb);
        if (std::isfinite(p.ref)) {
          ++near_pairs;
          const std::string what = name + " " + c.label + " " + h.model.links[static_cast<size_t>(p.la)].name + " - " +
                                   h.model.links[static_cast<size_t>(p.lb)].name;
          this->check_distance(h, d, p.ref, what);
          too_far = std::max(too_far, std::max(d, 0.0) - std::max(p.ref, 0.0));
          too_near = std::max(too_near, std::max(p.ref, 0.0) - h.e - std::max(d, 0.0));
        } else {
          EXPECT_GE(d, p.bound - TypeParam::kTooNear) << name << " " << c.label;  // far: at least the lower bound
        }
      }
    }
    std::printf("%s on %s: %d near pairs on %zu configurations; largest error above the reference %.4f mm, below its bound %.4f mm\n",
                TypeParam::kName, name.c_str(), near_pairs, h.random.size(), too_far * 1e3, too_near * 1e3);
  }
}

TYPED_TEST(CollisionConformance, AllowedPairsAreIgnored) {
  for (const std::string& name : kHands) {
    const HandData& h = hand(name);
    TypeParam b(h.model, h.acm);
    // At home some allowed pairs interpenetrate (links overlapping at their joints), none tested does.
    const ConfigRef& home = h.home_allowed;
    const bool overlapping = std::any_of(home.pairs.begin(), home.pairs.end(), [](const PairRef& p) { return p.ref < 0.0; });
    ASSERT_TRUE(overlapping) << name << ": no allowed pair interpenetrates at home (the test would prove nothing)";
    b.set(home.a);
    EXPECT_FALSE(b.collides()) << name;
    for (const auto& [la, lb] : h.allowed) EXPECT_EQ(b.pair(la, lb), kInf) << name << " allowed pair " << la << "-" << lb;
    for (const ConfigRef& c : h.random) {
      b.set(c.a);
      const Closest q = b.closest();
      EXPECT_FALSE(h.acm.allowed(q.link_a, q.link_b)) << name << " " << c.label;
    }
  }
}

TYPED_TEST(CollisionConformance, DistanceIsConsistentWithThePenetrationSignAndMonotone) {
  for (const std::string& name : kHands) {
    const HandData& h = hand(name);
    TypeParam b(h.model, h.acm);
    std::vector<const ConfigRef*> all;
    for (const auto* set : {&h.free_poses, &h.random, &h.deep})
      for (const ConfigRef& c : *set) all.push_back(&c);
    for (const ConfigRef* c : all) {
      b.set(c->a);
      const Closest q = b.closest();
      const bool contact = b.collides();
      EXPECT_EQ(contact, q.distance_m <= 0.0) << name << " " << c->label;
      double least = kInf;
      for (const auto& [la, lb] : h.tested) {
        const double d = b.pair(la, lb);
        least = std::min(least, d);
        if (d <= 0.0) {
          EXPECT_TRUE(contact) << name << " " << c->label;
        }
      }
      // The minimum is the least pair distance (unsigned backends: 0 on contact).
      EXPECT_EQ(q.distance_m, least) << name << " " << c->label;
    }
    // Monotone: sweep from home into each known collision; wherever the reference orders two samples
    // of the colliding pair by more than the tolerances, the backend orders them the same way.
    const double band = 2.0 * h.e + TypeParam::kTooFar + TypeParam::kTooNear;
    int ordered = 0;
    for (const HandData::Sweep& sw : h.sweeps) {
      const std::vector<double>& r = sw.ref;
      std::vector<double> d;
      for (const Eigen::VectorXd& a : sw.a) {
        b.set(a);
        d.push_back(std::max(b.pair(sw.la, sw.lb), 0.0));
      }
      for (size_t i = 0; i < r.size(); ++i)
        for (size_t j = 0; j < r.size(); ++j)
          if (r[i] + band < r[j]) {
            ++ordered;
            EXPECT_LT(d[i], d[j]) << name << " sweep to " << sw.label << " samples " << i << ", " << j;
          }
      EXPECT_EQ(d.back(), 0.0) << name << " sweep to " << sw.label;
    }
    EXPECT_GT(ordered, 20) << name;
  }
}

TYPED_TEST(CollisionConformance, PairOrderIsSymmetric) {
  for (const std::string& name : kHands) {
    const HandData& h = hand(name);
    TypeParam b(h.model, h.acm);
    for (size_t k = 0; k < 10; ++k) {
      const ConfigRef& c = h.random[k];
      b.set(c.a);
      for (const auto& [la, lb] : h.tested) {
        const double ab = b.pair(la, lb), ba = b.pair(lb, la);
        EXPECT_EQ(ab, ba) << name << " " << c.label << " " << la << "-" << lb;
      }
      const Closest q = b.closest();
      EXPECT_LT(q.link_a, q.link_b) << name << " " << c.label;
    }
  }
}

TYPED_TEST(CollisionConformance, ResultsDoNotDependOnTheOrderOfQueries) {
  for (const std::string& name : kHands) {
    const HandData& h = hand(name);
    TypeParam b(h.model, h.acm);
    auto record = [&](const ConfigRef& c) {
      b.set(c.a);
      const Closest q = b.closest();
      std::vector<double> v{q.distance_m, static_cast<double>(q.link_a), static_cast<double>(q.link_b), b.collides() ? 1.0 : 0.0};
      for (const auto& [la, lb] : h.tested) v.push_back(b.pair(la, lb));
      return v;
    };
    std::vector<std::vector<double>> forward;
    for (const ConfigRef& c : h.random) forward.push_back(record(c));
    for (size_t k = h.random.size(); k-- > 0;) EXPECT_EQ(record(h.random[k]), forward[k]) << name << " " << h.random[k].label;
  }
}

}  // namespace
}  // namespace telegrasp
