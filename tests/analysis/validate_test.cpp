// Offline validation of session logs written with the SessionLogWriter: a clean session, then one
// injected fault at a time (a colliding command, a collision between two clear commands, a limit
// violation, a jump, a colliding plan, a torn final record, a corrupt middle record), each reported
// as such and only that; the independent check against the project's checker; hold replay; the report;
// the speed on a 60 s session; the CLI when the subcommand is registered.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "support/cli_run.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/analysis/report.hpp"
#include "telegrasp/analysis/validate.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/collision/independent_check.hpp"
#include "telegrasp/model/random_actuators.hpp"
#include "telegrasp/session/records.hpp"
#include "telegrasp/session/session_log.hpp"
#include "telegrasp/sim/hold.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
namespace rf = record_field;

std::vector<double> values(const Eigen::VectorXd& a) { return {a.data(), a.data() + a.size()}; }

json header(const std::string& hand, double margin, std::vector<SessionObject> objects = {}) {
  HeaderRecord h;
  h.hand = hand;
  h.rate_hz = 1000;
  h.margin_m = margin;
  h.operator_device = "simulated";
  h.objects = std::move(objects);
  h.started_utc = "2024-01-01T00:00:00Z";
  return h;
}

json tick(double t, const Eigen::VectorXd& a, const std::string& mode = "basic", const std::string& state = "tracking") {
  TickRecord r;
  r.t = t;
  r.a = r.target = values(a);
  r.mode = mode;
  r.state = state;
  r.clearance_m = 0.004;
  r.area_hat = 1e-3;
  r.area_rate = std::sin(7 * t);
  r.d_hat = {0.05, 0.04 + 0.01 * std::sin(t), 0.03, 0.02};
  r.work_us = 12.5;
  return r;
}

json sample(double t, std::uint64_t seq, bool missing_tip) {
  SampleRecord r;
  r.t = t;
  r.seq = seq;
  for (int f = 0; f < 5; ++f)
    r.tips.push_back(missing_tip && f == 4 ? std::nullopt : std::optional<std::array<double, 3>>({0.01 * f, 0.1, 0.02}));
  return r;
}

json hold(double t, bool active, const Eigen::VectorXd& a) {
  HoldRecord r;
  r.t = t;
  r.object = "can";
  r.grasp = "medium_wrap";
  r.active = active;
  r.a = values(a);
  return r;
}

// A fixture per hand: the model, the allowed pairs, the independent check and the project's checker.
struct Hand {
  explicit Hand(const std::string& n)
      : name(n),
        model(test::bundled(n)),
        allowed(compute_allowed_collisions(model)),
        check(model, allowed, 0.001),
        checker(model, allowed) {}
  std::string name;
  HandModel model;
  AllowedCollisions allowed;
  IndependentCollisionCheck check;
  CollisionChecker checker;

  Eigen::VectorXd ready(const std::string& mode) const { return model.modes[static_cast<std::size_t>(model.find_mode(mode))].ready; }
  // Clear with the 1 mm margin at every 0.1 % sample of a0 → a1, by both checks (a precondition).
  bool path_clear(const Eigen::VectorXd& a0, const Eigen::VectorXd& a1) {
    for (int k = 0; k <= 1000; ++k) {
      const Eigen::VectorXd a = a0 + (a1 - a0) * (k / 1000.0);
      const IndependentResult r = check.check(a);
      if (r.collision || r.margin_violation || !checker.valid(a, 0.001)) return false;
    }
    return true;
  }
  // A configuration both checks call colliding (seeded search).
  Eigen::VectorXd colliding(std::uint32_t seed) {
    std::mt19937 rng(seed);
    for (int tries = 0; tries < 20000; ++tries) {
      const Eigen::VectorXd a = random_actuators(model, rng);
      checker.set_configuration(a);
      if (check.collides(a) && checker.in_collision(0.0)) return a;
    }
    ADD_FAILURE() << name << ": no colliding configuration found";
    return model.home_actuators();
  }
};

// Ticks at 1 kHz along straight segments through the waypoints at `speed` × each actuator's limit.
std::vector<std::pair<double, Eigen::VectorXd>> sweep(const HandModel& m, const std::vector<Eigen::VectorXd>& pts, double t0,
                                                      double speed = 0.8, double dt = 1e-3) {
  std::vector<std::pair<double, Eigen::VectorXd>> out;
  double t = t0;
  out.emplace_back(t, pts.front());
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    double dur = 0.0;
    for (int i = 0; i < m.num_actuators(); ++i)
      dur = std::max(dur, std::abs(pts[k + 1][i] - pts[k][i]) / (speed * m.actuators[static_cast<std::size_t>(i)].max_speed));
    const int n = std::max(1, static_cast<int>(std::ceil(dur / dt)));
    for (int s = 1; s <= n; ++s) {
      t += dt;
      out.emplace_back(t, pts[k] + (pts[k + 1] - pts[k]) * (static_cast<double>(s) / n));
    }
  }
  return out;
}

// A clean path of mode ready poses (and a partly closed basic grasp on the Robotiq), checked clear.
std::vector<Eigen::VectorXd> clean_path(Hand& h) {
  std::vector<Eigen::VectorXd> pts;
  for (const auto& mode : h.model.modes) pts.push_back(mode.ready);
  pts.push_back(h.ready("basic"));
  if (h.name == "robotiq_3f") {
    Eigen::VectorXd a = h.ready("basic");
    a.head(3).setConstant(60.0);
    pts.push_back(a);
    pts.push_back(h.ready("basic"));
  }
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    if (!h.path_clear(pts[k], pts[k + 1])) {
      ADD_FAILURE() << h.name << ": the test's clean path is not clear at segment " << k;
      break;
    }
  }
  return pts;
}

// Writes records with the writer; returns the path.
fs::path write(const fs::path& dir, const std::string& file, const std::vector<json>& records) {
  const fs::path p = dir / file;
  fs::remove(p);  // the writer never overwrites a log
  SessionLogWriter w;
  w.open(p);
  for (const auto& r : records) w.append(r);
  w.close();
  return p;
}

ValidationReport validate_file(const fs::path& p) { return validate_session(read_session(p)); }

// The clean session: header, ticks along the clean path, samples, intents, events, an unknown kind, summary.
std::vector<json> clean_records(Hand& h, double& t_end) {
  std::vector<json> r{header(h.name, 0.001)};
  const auto ticks = sweep(h.model, clean_path(h), 0.0);
  std::size_t seq = 0;
  for (const auto& [t, a] : ticks) {
    r.push_back(tick(t, a));
    if (seq % 4 == 0) r.push_back(sample(t, seq, true));
    ++seq;
  }
  t_end = ticks.back().first;
  r.push_back(IntentRecord{0.5, record_value::kGraspStart, "basic"});
  r.push_back(EventRecord{0.6, "overrun", "tick took 1.2 ms"});
  r.push_back(FeedbackRecord{0.7, {}, {0, 0, 0, 0, 0}});
  r.push_back({{rf::kKind, "some_future_kind"}, {rf::kTime, 0.8}, {"whatever", {1, 2, 3}}});
  r.push_back(SummaryRecord{{{"ticks", ticks.size()}}});
  return r;
}

// Nothing but the named counters may be non-zero.
void expect_only(const ValidationReport& r, const std::map<std::string, std::size_t>& want) {
  const std::map<std::string, std::size_t> got{{"collisions", r.collisions},
                                               {"margin_violations", r.margin_violations},
                                               {"limit_violations", r.limit_violations},
                                               {"discontinuities", r.discontinuities},
                                               {"transition_collisions", r.transition_collisions},
                                               {"transition_margin_violations", r.transition_margin_violations},
                                               {"transition_limit_violations", r.transition_limit_violations},
                                               {"holds_lost", r.holds_lost}};
  std::size_t total = 0;
  for (const auto& [k, v] : got) {
    const auto it = want.find(k);
    EXPECT_EQ(v, it == want.end() ? 0u : it->second) << k << "\n" << r.to_text();
    total += v;
  }
  EXPECT_EQ(r.problems, total);
}

class Validate : public ::testing::TestWithParam<std::string> {
 protected:
  static Hand& hand() {
    static std::map<std::string, std::unique_ptr<Hand>> hands;
    auto& h = hands[GetParam()];
    if (!h) h = std::make_unique<Hand>(GetParam());
    return *h;
  }
};

TEST_P(Validate, CleanSessionHasNoProblems) {
  Hand& h = hand();
  const auto dir = test::temp_dir("validate_clean");
  double t_end = 0;
  const auto recs = clean_records(h, t_end);
  const ValidationReport r = validate_file(write(dir, "clean.log", recs));
  std::cout << r.to_text();
  expect_only(r, {});
  EXPECT_TRUE(r.clean());
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.records, recs.size());
  EXPECT_GT(r.commands, 500u);
  EXPECT_EQ(r.commands, r.ticks);
  EXPECT_GT(r.samples, 100u);
  EXPECT_EQ(r.events.at("overrun"), 1u);
  EXPECT_GE(r.min_clearance_m, 0.001);
  EXPECT_NEAR(r.duration_s, t_end, 1e-9);
  const json j = r.to_json();
  for (const char* k : {"commands", "collisions", "margin_violations", "limit_violations", "discontinuities", "transitions",
                        "holds_checked", "holds_lost", "truncated", "records", "first_problems"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["first_problems"].empty());
}

TEST_P(Validate, InjectedCollidingCommandIsACollision) {
  Hand& h = hand();
  const auto dir = test::temp_dir("validate_collision");
  double t_end = 0;
  auto recs = clean_records(h, t_end);
  const Eigen::VectorXd bad = h.colliding(7);
  const Eigen::VectorXd back = h.ready("basic");
  // Reached and left slowly enough (a 2 s gap each way) that only the collision is wrong.
  recs.insert(recs.end() - 1, tick(t_end + 2.0, bad));
  recs.insert(recs.end() - 1, tick(t_end + 4.0, back));
  const ValidationReport r = validate_file(write(dir, "collision.log", recs));
  expect_only(r, {{"collisions", 1}});
  ASSERT_EQ(r.first_problems.size(), 1u);
  EXPECT_EQ(r.first_problems[0].kind, "collision");
  EXPECT_DOUBLE_EQ(r.first_problems[0].t, t_end + 2.0);
  EXPECT_NE(r.first_problems[0].detail.find("interpenetrate"), std::string::npos) << r.first_problems[0].detail;
  std::cout << r.to_text();
}

TEST_P(Validate, CollisionBetweenTwoClearCommandsIsFoundByDenseChecking) {
  Hand& h = hand();
  // Two clear commands whose straight segment passes through a collision: from a colliding
  // configuration, walk both ways along a random direction until clear (inside the limits).
  Eigen::VectorXd a0, a1;
  bool found = false;
  std::mt19937 rng(5);
  auto clear = [&](const Eigen::VectorXd& a) {
    const IndependentResult r = h.check.check(a);
    return !r.collision && !r.margin_violation;
  };
  auto inside = [&](const Eigen::VectorXd& a) {
    for (int i = 0; i < a.size(); ++i)
      if (a[i] < h.model.actuators[static_cast<std::size_t>(i)].min || a[i] > h.model.actuators[static_cast<std::size_t>(i)].max)
        return false;
    return true;
  };
  for (std::uint32_t seed = 1; seed < 40 && !found; ++seed) {
    const Eigen::VectorXd c = h.colliding(seed);
    for (int dir_try = 0; dir_try < 30 && !found; ++dir_try) {
      Eigen::VectorXd d(c.size());
      for (int i = 0; i < d.size(); ++i) {
        const auto& act = h.model.actuators[static_cast<std::size_t>(i)];
        d[i] = std::normal_distribution<double>()(rng) * (act.max - act.min) * 0.01;
      }
      Eigen::VectorXd lo = c, hi = c;
      bool lo_ok = false, hi_ok = false;
      for (int k = 0; k < 100 && !lo_ok && inside(lo); ++k) lo -= d, lo_ok = inside(lo) && clear(lo);
      for (int k = 0; k < 100 && !hi_ok && inside(hi); ++k) hi += d, hi_ok = inside(hi) && clear(hi);
      if (lo_ok && hi_ok) a0 = lo, a1 = hi, found = true;
    }
  }
  ASSERT_TRUE(found) << "no clear pair around a collision";
  const auto dir = test::temp_dir("validate_between");
  std::vector<json> recs{header(h.name, 0.001), tick(0.0, a0), tick(10.0, a1)};
  const ValidationReport r = validate_file(write(dir, "between.log", recs));
  expect_only(r, {{"collisions", 1}});
  ASSERT_EQ(r.first_problems.size(), 1u);
  EXPECT_EQ(r.first_problems[0].kind, "collision_between");
  EXPECT_GT(r.first_problems[0].t, 0.0);
  EXPECT_LT(r.first_problems[0].t, 10.0);
  EXPECT_GE(r.configurations_checked, 3u);  // the step was subdivided
}

TEST_P(Validate, InjectedLimitViolationIsALimitViolation) {
  Hand& h = hand();
  const auto dir = test::temp_dir("validate_limit");
  double t_end = 0;
  auto recs = clean_records(h, t_end);
  // One actuator beyond its maximum (300 counts on the Robotiq; 300/255 of the range on the SVH)
  // from a base configuration (a mode's ready pose, else a seeded random one) where that actuator's
  // travel to the maximum stays clear, reached and left slowly.
  std::vector<Eigen::VectorXd> bases;
  for (const auto& mode : h.model.modes) bases.push_back(mode.ready);
  std::mt19937 rng(9);
  for (int k = 0; k < 200; ++k) bases.push_back(random_actuators(h.model, rng));
  int chosen = -1;
  Eigen::VectorXd bad, base;
  for (std::size_t b = 0; b < bases.size() && chosen < 0; ++b) {
    for (int i = 0; i < bases[b].size() && chosen < 0; ++i) {
      const auto& act = h.model.actuators[static_cast<std::size_t>(i)];
      Eigen::VectorXd a = bases[b];
      a[i] = act.min + (act.max - act.min) * 300.0 / 255.0;
      Eigen::VectorXd at_max = bases[b];
      at_max[i] = act.max;
      const IndependentResult r = h.check.check(a);
      if (!r.margin_violation && !r.collision && h.path_clear(h.ready("basic"), bases[b]) && h.path_clear(bases[b], at_max))
        chosen = i, bad = a, base = bases[b];
    }
  }
  ASSERT_GE(chosen, 0);
  if (h.name == "robotiq_3f") {
    EXPECT_DOUBLE_EQ(bad[chosen], 300.0);
  }
  recs.insert(recs.end() - 1, tick(t_end + 5.0, base));
  recs.insert(recs.end() - 1, tick(t_end + 10.0, bad));
  recs.insert(recs.end() - 1, tick(t_end + 15.0, base));
  const ValidationReport r = validate_file(write(dir, "limit.log", recs));
  expect_only(r, {{"limit_violations", 1}});
  ASSERT_EQ(r.first_problems.size(), 1u);
  EXPECT_EQ(r.first_problems[0].kind, "limit");
  EXPECT_NE(r.first_problems[0].detail.find(h.model.actuators[static_cast<std::size_t>(chosen)].name), std::string::npos);
  // Within the 1e-9 · range tolerance is fine.
  auto recs2 = clean_records(h, t_end);
  Eigen::VectorXd edge = base;
  const auto& act = h.model.actuators[static_cast<std::size_t>(chosen)];
  edge[chosen] = act.max + 0.5e-9 * (act.max - act.min);
  recs2.insert(recs2.end() - 1, tick(t_end + 5.0, base));
  recs2.insert(recs2.end() - 1, tick(t_end + 10.0, edge));
  expect_only(validate_file(write(dir, "edge.log", recs2)), {});
}

TEST_P(Validate, InjectedJumpIsADiscontinuity) {
  Hand& h = hand();
  const auto dir = test::temp_dir("validate_jump");
  // The clean sweep with 30 ticks' worth of motion skipped in one tick: the commands stay on the clean
  // path, only their timing is wrong.
  std::vector<json> recs{header(h.name, 0.001)};
  const auto ticks = sweep(h.model, clean_path(h), 0.0);
  ASSERT_GT(ticks.size(), 400u);
  const std::size_t skip_at = 200;
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    if (k > skip_at && k <= skip_at + 30) continue;
    const double t = k > skip_at ? ticks[k].first - 30e-3 : ticks[k].first;
    recs.push_back(tick(t, ticks[k].second));
  }
  const ValidationReport r = validate_file(write(dir, "jump.log", recs));
  expect_only(r, {{"discontinuities", 1}});
  ASSERT_EQ(r.first_problems.size(), 1u);
  EXPECT_EQ(r.first_problems[0].kind, "discontinuity");
  EXPECT_NEAR(r.first_problems[0].t, ticks[skip_at].first + 1e-3, 1e-9);
  // At the speed limit exactly: no discontinuity.
  std::vector<json> recs2{header(h.name, 0.001)};
  for (const auto& [t, a] : sweep(h.model, clean_path(h), 0.0, 1.0)) recs2.push_back(tick(t, a));
  expect_only(validate_file(write(dir, "limit_speed.log", recs2)), {});
}

TEST_P(Validate, TornFinalRecordIsTruncatedOnly) {
  Hand& h = hand();
  const auto dir = test::temp_dir("validate_torn");
  double t_end = 0;
  auto recs = clean_records(h, t_end);
  recs.pop_back();  // no summary: the service crashed
  const fs::path p = write(dir, "torn.log", recs);
  fs::resize_file(p, fs::file_size(p) - 17);
  const SessionLog log = read_session(p);
  EXPECT_TRUE(log.truncated);
  EXPECT_EQ(log.records.size(), recs.size() - 1);
  const ValidationReport r = validate_session(log);
  EXPECT_TRUE(r.truncated);
  expect_only(r, {});
  EXPECT_TRUE(r.to_json()["truncated"].get<bool>());
}

TEST_P(Validate, CorruptMiddleRecordIsAnErrorNamingTheLine) {
  Hand& h = hand();
  const auto dir = test::temp_dir("validate_corrupt");
  double t_end = 0;
  const auto recs = clean_records(h, t_end);
  const fs::path p = write(dir, "corrupt.log", recs);
  std::string text;
  {
    std::ifstream in(p, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::size_t pos = 0;
  for (int line = 1; line < 42; ++line) pos = text.find('\n', pos) + 1;  // start of line 42
  text[pos + 30] = static_cast<char>(text[pos + 30] ^ 0x04);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  try {
    validate_file(p);
    ADD_FAILURE() << "no error";
  } catch (const SessionLogError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p.string() + ":42:", 0), 0u) << e.what();
  }
}

TEST_P(Validate, SolvedPlansAreRecheckedAlongTheirWaypoints) {
  Hand& h = hand();
  const auto dir = test::temp_dir("validate_plan");
  const auto pts = clean_path(h);
  auto plan = [&](double t, const std::vector<Eigen::VectorXd>& wps) {
    PlanRecord p;
    p.t = t;
    p.from_mode = "basic";
    p.to_mode = "pinch";
    p.status = record_value::kPlanSolved;
    for (std::size_t k = 0; k < wps.size(); ++k) p.waypoints.push_back(values(wps[k])), p.times_s.push_back(0.5 * static_cast<double>(k));
    p.min_clearance_m = 0.002;
    p.planning_s = 0.01;
    return json(p);
  };
  std::vector<json> recs{header(h.name, 0.001), tick(0.0, pts[0]), plan(0.0, pts)};
  PlanRecord refused;
  refused.t = 0.1;
  refused.from_mode = "basic";
  refused.to_mode = "wide";
  refused.status = record_value::kPlanRefused;
  refused.reason = "goal in collision";
  recs.push_back(refused);
  const ValidationReport clean = validate_file(write(dir, "plan.log", recs));
  expect_only(clean, {});
  EXPECT_EQ(clean.transitions, 1u);
  EXPECT_EQ(clean.plans_refused, 1u);
  // The same plan through a colliding configuration, and one beyond the limits.
  std::vector<Eigen::VectorXd> bad = pts;
  bad.insert(bad.begin() + 1, h.colliding(11));
  recs.push_back(plan(1.0, bad));
  std::vector<Eigen::VectorXd> out = pts;
  out[1][0] = h.model.actuators[0].max * 2 + 1;
  recs.push_back(plan(2.0, out));
  const ValidationReport r = validate_file(write(dir, "plan_bad.log", recs));
  expect_only(r, {{"transition_collisions", 1}, {"transition_limit_violations", 1}});
  EXPECT_EQ(r.transitions, 3u);
}

TEST_P(Validate, BadInputIsAnErrorNamingLineAndField) {
  Hand& h = hand();
  const auto dir = test::temp_dir("validate_bad");
  auto expect_error = [&](const std::vector<json>& recs, const std::string& what) {
    const fs::path p = write(dir, "bad.log", recs);
    try {
      validate_file(p);
      ADD_FAILURE() << "no error, wanted " << what;
    } catch (const SessionLogError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const Eigen::VectorXd a = h.ready("basic");
  expect_error({tick(0.0, a)}, ":1: the first record is not a header");
  expect_error({header("no_such_hand", 0.001), tick(0.0, a)}, ":1: header.hand: unknown hand 'no_such_hand'");
  expect_error({header(h.name, 0.001), tick(0.0, a), tick(0.001, a.head(a.size() - 1))}, ":3: tick.a: expected");
  json t = tick(0.0, a);
  t[rf::kActuators][0] = "x";
  expect_error({header(h.name, 0.001), t}, ":2: tick.a[0]: expected a number");
  json hd = header(h.name, 0.001);
  hd[rf::kFormat] = "something-else/2";
  expect_error({hd}, ":1: header.format");
  // A file that is not a session log at all.
  std::ofstream(dir / "notes.txt") << "just some notes\n";
  EXPECT_THROW(validate_file(dir / "notes.txt"), SessionLogError);
  EXPECT_THROW(validate_file(dir / "missing.log"), SessionLogError);
}

INSTANTIATE_TEST_SUITE_P(Hands, Validate, ::testing::Values("robotiq_3f", "schunk_svh"));

TEST(IndependentCheck, AgreesWithTheProjectCheckerAwayFromTheBoundary) {
  for (const std::string name : {"robotiq_3f", "schunk_svh"}) {
    Hand h(name);
    std::mt19937 rng(3);
    int collide = 0, disagree = 0, margin_disagree = 0, n = 600;
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd a = random_actuators(h.model, rng);
      const IndependentResult r = h.check.check(a);
      h.checker.set_configuration(a);
      const CollisionQuery q = h.checker.query(0.001);
      const double d = q.min_distance_m;
      collide += r.collision;
      if (d > 1e-5 && r.collision) ++disagree;                                 // we call it colliding, the checker sees a gap
      if (d <= 0.0 && !r.collision && !(r.min_distance_m < 1e-5)) ++disagree;  // the checker sees contact, we a gap
      const bool ours = r.collision || r.margin_violation;
      if (std::abs(d - 0.001) > 2e-4 && ours != (d < 0.001)) ++margin_disagree;
    }
    std::cout << name << ": " << collide << " of " << n << " colliding; disagreements " << disagree << ", on the margin " << margin_disagree
              << "\n";
    EXPECT_GT(collide, 20);
    EXPECT_EQ(disagree, 0);
    EXPECT_EQ(margin_disagree, 0);
  }
}

TEST(Holds, HoldOverlappingATransitionIsReplayedInBullet) {
  const HandModel m = test::bundled("robotiq_3f");
  const SimObject can = make_cylinder("can", 0.033, 0.12, 0.3);
  const HoldCase c = make_hold_case(m, "medium_wrap", can);
  auto session = [&](const Pose& X_BO) {
    SessionObject obj;
    obj.name = "can";
    obj.shape = record_value::kShapeCylinder;
    obj.radius = 0.033;
    obj.length = 0.12;
    obj.mass = 0.3;
    obj.X_BO.p = {X_BO.p.x(), X_BO.p.y(), X_BO.p.z()};
    for (int i = 0; i < 9; ++i) obj.X_BO.R[static_cast<std::size_t>(i)] = X_BO.R(i / 3, i % 3);
    std::vector<json> recs{header("robotiq_3f", 0.001, {obj})};
    recs.push_back(hold(0.0, true, c.a_close));
    // A "transition" of 0.3 s during the hold in which the command stays at the grasp.
    for (int k = 0; k <= 500; ++k) recs.push_back(tick(k * 1e-3, c.a_close, "basic", k >= 100 && k < 400 ? "transition" : "tracking"));
    recs.push_back(hold(0.5, false, c.a_close));
    return recs;
  };
  const auto dir = test::temp_dir("validate_hold");
  const ValidationReport held = validate_file(write(dir, "held.log", session(c.X_HO)));
  EXPECT_EQ(held.holds, 1u);
  EXPECT_EQ(held.holds_checked, 1u);
  std::cout << held.to_text();
  // The same object 30 cm away from the hand: nothing holds it, gravity takes it.
  Pose far = c.X_HO;
  far.p += Eigen::Vector3d(0.3, 0.3, 0.3);
  const ValidationReport lost = validate_file(write(dir, "lost.log", session(far)));
  EXPECT_EQ(lost.holds_checked, 1u);
  EXPECT_EQ(lost.holds_lost, 1u);
  // (The grasp's closing command is beyond the object, so it self-collides in free space: counted
  // as collisions as well; here only the hold matters.)
  EXPECT_TRUE(std::any_of(lost.first_problems.begin(), lost.first_problems.end(),
                          [](const ValidationProblem& p) { return p.kind == "hold_lost"; }));
  EXPECT_EQ(held.holds_lost, 0u) << held.to_text();
  // A hold with no transition during it is not replayed.
  auto recs = session(c.X_HO);
  for (auto& r : recs)
    if (r[rf::kKind] == record_kind::kTick) r[rf::kState] = "tracking";
  EXPECT_EQ(validate_file(write(dir, "no_transition.log", recs)).holds_checked, 0u);
}

TEST(Report, IsSelfContainedHtmlWithPlotsAndMarks) {
  Hand h("robotiq_3f");
  const auto dir = test::temp_dir("validate_report");
  double t_end = 0;
  auto recs = clean_records(h, t_end);
  recs.insert(recs.end() - 1, tick(t_end + 2.0, h.colliding(7)));
  const fs::path p = write(dir, "s.log", recs);
  const SessionLog log = read_session(p);
  const ValidationReport r = validate_session(log);
  ASSERT_EQ(r.collisions, 1u);
  const fs::path html = dir / "report.html";
  write_session_report(html, log.records, r);
  std::ifstream in(html);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(text.find("</html>"), std::string::npos);
  std::size_t svgs = 0;
  for (std::size_t pos = text.find("<svg"); pos != std::string::npos; pos = text.find("<svg", pos + 1)) ++svgs;
  EXPECT_GE(svgs, 4u);
  EXPECT_NE(text.find("dÂ/dt"), std::string::npos);
  EXPECT_NE(text.find("margin"), std::string::npos);
  EXPECT_NE(text.find("collision at"), std::string::npos);  // the mark's tooltip
  EXPECT_EQ(text.find("<script"), std::string::npos);
  EXPECT_EQ(text.find("src="), std::string::npos);
  EXPECT_EQ(text.find("href="), std::string::npos);
  EXPECT_THROW(write_session_report(dir / "no" / "dir" / "r.html", log.records, r), OutputPathError);
}

TEST(Report, DownsamplingKeepsExtremesAndGaps) {
  std::vector<double> t, v;
  for (int i = 0; i < 100000; ++i) {
    t.push_back(i * 1e-3);
    v.push_back(std::sin(i * 1e-3));
  }
  v[31337] = 50.0;
  v[77777] = -40.0;
  v[50000] = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> to, vo;
  downsample_minmax(t, v, 2000, to, vo);
  EXPECT_LE(to.size(), 2000u + 1000u);  // + gap markers
  double mx = -1e9, mn = 1e9;
  bool gap = false;
  for (double x : vo) {
    if (std::isnan(x)) gap = true;
    else mx = std::max(mx, x), mn = std::min(mn, x);
  }
  EXPECT_EQ(mx, 50.0);
  EXPECT_EQ(mn, -40.0);
  EXPECT_TRUE(gap);
  EXPECT_TRUE(std::is_sorted(to.begin(), to.end()));
}

// 60 s at 1 kHz (60,000 ticks and 60,000 samples), every command moving: well under a minute.
class Performance : public ::testing::TestWithParam<std::string> {};

TEST_P(Performance, SixtySecondSessionValidatesQuickly) {
  Hand h(GetParam());
  const auto pts = clean_path(h);
  std::vector<json> recs{header(h.name, 0.001)};
  std::vector<std::pair<double, Eigen::VectorXd>> ticks;
  double t = 0.0;
  while (ticks.size() < 60000) {
    auto part = sweep(h.model, pts, t, 0.9);
    for (auto& p : part) {
      if (!ticks.empty() && p.first <= ticks.back().first) continue;
      ticks.push_back(std::move(p));
      if (ticks.size() == 60000) break;
    }
    t = ticks.back().first;
  }
  std::size_t seq = 0;
  for (const auto& [tt, a] : ticks) {
    recs.push_back(tick(tt, a));
    recs.push_back(sample(tt, seq++, false));
  }
  const auto dir = test::temp_dir("validate_perf");
  const auto w0 = std::chrono::steady_clock::now();
  const fs::path p = write(dir, "long.log", recs);
  const auto w1 = std::chrono::steady_clock::now();
  const SessionLog log = read_session(p);
  const auto w2 = std::chrono::steady_clock::now();
  const ValidationReport r = validate_session(log);
  const auto w3 = std::chrono::steady_clock::now();
  write_session_report(dir / "long.html", log.records, r);
  const auto w4 = std::chrono::steady_clock::now();
  auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::printf(
      "%s (%zu shapes, %d tested pairs), 60 s session: %zu records, %.1f MB; write %.2f s, read %.2f s, validate %.2f s (%zu "
      "configurations), report %.2f s (%.1f kB)\n",
      h.name.c_str(), h.model.collision.size(), h.check.num_pairs(), log.records.size(), static_cast<double>(fs::file_size(p)) / 1e6,
      s(w0, w1), s(w1, w2), s(w2, w3), r.configurations_checked, s(w3, w4), static_cast<double>(fs::file_size(dir / "long.html")) / 1e3);
  expect_only(r, {});
  EXPECT_EQ(r.commands, 60000u);
  EXPECT_LT(s(w1, w3), 60.0);
  EXPECT_LT(fs::file_size(dir / "long.html"), 3'000'000u);
}

INSTANTIATE_TEST_SUITE_P(Hands, Performance, ::testing::Values("robotiq_3f", "schunk_svh"));

// The CLI (the binary is a dependency of the tests; `validate --help` must document --report).
TEST(Cli, ValidateCommand) {
  if (!fs::exists(test::telegrasp_binary())) GTEST_SKIP() << "telegrasp binary not built";
  const test::CliRun help = test::run_telegrasp("validate --help");
  ASSERT_EQ(help.code, 0) << help.err;
  EXPECT_NE(help.out.find("--report"), std::string::npos) << help.out;
  Hand h("robotiq_3f");
  const auto dir = test::temp_dir("validate_cli");
  double t_end = 0;
  auto recs = clean_records(h, t_end);
  const fs::path clean = write(dir, "clean.log", recs);
  auto run = test::run_telegrasp("validate " + clean.string() + " --json --report " + (dir / "r.html").string());
  EXPECT_EQ(run.code, 0) << run.err;
  const json j = json::parse(run.out);
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_EQ(j["truncated"], false);
  EXPECT_TRUE(fs::exists(dir / "r.html"));
  recs.insert(recs.end() - 1, tick(t_end + 2.0, h.colliding(7)));
  const fs::path bad = write(dir, "bad.log", recs);
  run = test::run_telegrasp("validate " + bad.string() + " --json");
  EXPECT_EQ(run.code, 3) << run.err;  // problems found: exit 3; the JSON says what
  EXPECT_EQ(json::parse(run.out)["collisions"], 1);
  run = test::run_telegrasp("validate " + bad.string());
  EXPECT_NE(run.out.find("PROBLEMS FOUND"), std::string::npos) << run.out;
  EXPECT_EQ(test::run_telegrasp("validate " + (dir / "missing.log").string()).code, 2);
  std::string text;
  {
    std::ifstream in(clean, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  text[text.find('\n') + 20] ^= 0x01;  // line 2
  std::ofstream(dir / "corrupt.log", std::ios::binary) << text;
  run = test::run_telegrasp("validate " + (dir / "corrupt.log").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("corrupt.log:2:"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace telegrasp
