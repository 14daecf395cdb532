// The collision regression suite (docs/regress.md): the corpus against the committed golden results,
// sharding (--shard, Slurm, Kubernetes), the merge of shard results, JUnit XML, the comparison with
// tolerances, and the key property: a hand whose finger link is 2 mm longer fails the suite.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "support/test_paths.hpp"
#include "telegrasp/regress/regress.hpp"

namespace telegrasp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path golden_path() { return test::robots_dir().parent_path() / "regress" / "golden.json"; }

const json& committed_golden() {
  static const json g = load_golden(golden_path());
  return g;
}

// CI subset: the whole mode-pair part of both hands and one session per hand (the CLI runs 3).
RegressOptions ci_options() {
  RegressOptions o;
  o.robots_dir = test::robots_dir();
  o.session_seeds = 1;
  return o;
}

/// The golden file restricted to the cases of a corpus (for merges of the CI subset).
json golden_for(const std::vector<RegressCase>& corpus) {
  json g = committed_golden();
  json cases = json::object();
  for (const RegressCase& c : corpus)
    if (const json* e = golden_case(g, c.id)) cases[c.id] = *e;
  g["cases"] = cases;
  return g;
}

const RegressReport& ci_report() {
  static const RegressReport rep = [] {
    RegressRunner runner(ci_options());
    return runner.run(ShardSpec{}, &committed_golden());
  }();
  return rep;
}

std::string all_failures(const RegressReport& rep) {
  std::ostringstream s;
  for (const CaseResult& c : rep.cases) {
    if (!c.error.empty()) s << c.id << ": error: " << c.error << "\n";
    for (const auto& f : c.failures) s << c.id << ": " << f << "\n";
  }
  return s.str();
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---- the corpus ----

TEST(RegressCorpus, StableIdsInADeterministicOrder) {
  RegressRunner a(ci_options()), b(ci_options());
  const auto& ca = a.corpus();
  const auto& cb = b.corpus();
  ASSERT_EQ(ca.size(), cb.size());
  std::set<std::string> ids;
  int pairs_robotiq = 0, pairs_svh = 0, sessions = 0;
  for (size_t i = 0; i < ca.size(); ++i) {
    EXPECT_EQ(ca[i].id, cb[i].id);
    EXPECT_EQ(ca[i].index, static_cast<int>(i));
    EXPECT_TRUE(ids.insert(ca[i].id).second) << "duplicate id " << ca[i].id;
    pairs_robotiq += ca[i].id.rfind("pairs/robotiq_3f/", 0) == 0;
    pairs_svh += ca[i].id.rfind("pairs/schunk_svh/", 0) == 0;
    sessions += ca[i].part == "sessions";
  }
  // 5 modes each: 5 × 5 from closed + 5 × 4 from ready (ready → its own ready is no transition).
  EXPECT_EQ(pairs_robotiq, 45);
  EXPECT_EQ(pairs_svh, 45);
  EXPECT_EQ(sessions, 2);
  EXPECT_EQ(ca.front().id, "pairs/robotiq_3f/basic.ready->pinch.ready");
  EXPECT_TRUE(ids.count("pairs/robotiq_3f/basic.closed->basic.ready"));
  EXPECT_TRUE(ids.count("sessions/schunk_svh/seed1"));
}

TEST(RegressCorpus, TheGoldenFileCoversExactlyTheDefaultCorpus) {
  RegressOptions o;
  o.robots_dir = test::robots_dir();  // the CLI's defaults: both hands, 3 sessions each
  RegressRunner runner(o);
  std::set<std::string> corpus, golden;
  for (const RegressCase& c : runner.corpus()) corpus.insert(c.id);
  for (const auto& [id, e] : committed_golden()["cases"].items()) {
    (void)e;
    golden.insert(id);
  }
  EXPECT_EQ(corpus, golden) << "regenerate regress/golden.json with telegrasp regress --update-golden";
  EXPECT_NO_THROW(check_golden_options(committed_golden(), runner.options_json(), "golden"));
}

TEST(RegressCorpus, PassesAgainstTheCommittedGolden) {
  const RegressReport& rep = ci_report();
  ASSERT_EQ(rep.cases.size(), 92u);
  EXPECT_EQ(rep.failed(), 0) << all_failures(rep);
  EXPECT_EQ(rep.errors(), 0) << all_failures(rep);
  for (const CaseResult& c : rep.cases) {
    if (c.part == "pairs") {
      EXPECT_EQ(c.metrics.value("status", ""), "solved") << c.id << ": " << c.detail;
      EXPECT_EQ(c.metrics.value("dense_collisions", -1), 0) << c.id;
      EXPECT_GE(c.metrics.value("min_clearance_m", 0.0), 0.001 - 1e-9) << c.id;
      EXPECT_GT(c.metrics.size(), 10u) << c.id << ": per-link clearances missing";
    } else {
      EXPECT_EQ(c.metrics.value("collisions", -1), 0) << c.id;
      EXPECT_LE(c.metrics.value("max_step_ratio", 9.0), 1.0 + 1e-6) << c.id;
      EXPECT_GE(c.metrics.value("grasps_detected", 0), 1) << c.id;
      EXPECT_GE(c.metrics.value("transitions_planned", 0), 1) << c.id << ": the session changed no mode";
    }
  }
}

TEST(RegressCorpus, RunsAreReproducibleWhateverRanBefore) {
  // Two runners (fresh roadmaps; the OMPL global RNG already started), the same cases in opposite
  // orders: a case's metrics do not depend on the cases run before it (what sharding relies on).
  RegressRunner a(ci_options()), b(ci_options());
  const std::vector<int> order{0, 7, 44, 45, 52, 89};
  std::map<int, json> first;
  for (int i : order) first[i] = a.run_case(a.corpus()[static_cast<size_t>(i)]).metrics;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const CaseResult r = b.run_case(b.corpus()[static_cast<size_t>(*it)]);
    EXPECT_TRUE(r.error.empty()) << r.id << ": " << r.error;
    EXPECT_EQ(r.metrics, first[*it]) << r.id;
  }
}

// ---- the key test: 2 mm longer ----

// Copies the bundled robots to a temporary directory and lengthens finger C's middle phalanx
// (finger_1_link_2) by 2 mm: the distal joint's origin moves 2 mm along the phalanx.
fs::path lengthened_robots(bool lengthen) {
  const fs::path dir = test::temp_dir(lengthen ? "regress_2mm" : "regress_copy");
  fs::copy(test::robots_dir(), dir / "robots", fs::copy_options::recursive);
  if (lengthen) {
    const fs::path urdf = dir / "robots" / "robotiq_3f" / "robotiq_3f.urdf";
    std::string s = read(urdf);
    const auto joint = s.find("<joint name=\"finger_1_joint_3\"");
    const auto end = s.find("</joint>", joint);
    const std::string from = "<origin xyz=\"0.039 0 0\"";
    const auto at = s.find(from, joint);
    if (joint == std::string::npos || at == std::string::npos || at > end)
      throw std::runtime_error("the Robotiq URDF changed: finger_1_joint_3's origin is not at 0.039 0 0");
    s.replace(at, from.size(), "<origin xyz=\"0.041 0 0\"");
    std::ofstream(urdf) << s;
  }
  return dir / "robots";
}

RegressReport robotiq_pairs(const fs::path& robots) {
  RegressOptions o;
  o.robots = {"robotiq_3f"};
  o.robots_dir = robots;
  o.session_seeds = 0;
  RegressRunner runner(o);
  return runner.run(ShardSpec{}, &committed_golden());
}

TEST(RegressGeometry, AnUnchangedCopyOfTheRobotsPasses) {
  const fs::path robots = lengthened_robots(false);
  const RegressReport rep = robotiq_pairs(robots);
  fs::remove_all(robots.parent_path());
  ASSERT_EQ(rep.cases.size(), 45u);
  EXPECT_EQ(rep.failed() + rep.errors(), 0) << all_failures(rep);
}

TEST(RegressGeometry, ALinkTwoMillimetresLongerFails) {
  const fs::path robots = lengthened_robots(true);
  const RegressReport rep = robotiq_pairs(robots);
  fs::remove_all(robots.parent_path());
  ASSERT_EQ(rep.cases.size(), 45u);
  EXPECT_EQ(rep.errors(), 0) << all_failures(rep);
  EXPECT_GT(rep.failed(), 0) << "a 2 mm longer finger went unnoticed";
  // Reported by case id and metric, with the expected value, what it got and the tolerance.
  bool distal = false;
  for (const CaseResult& c : rep.cases)
    for (const auto& f : c.failures) {
      EXPECT_NE(f.find(": expected "), std::string::npos) << f;
      EXPECT_NE(f.find(", got "), std::string::npos) << f;
      EXPECT_NE(f.find("tolerance"), std::string::npos) << f;
      distal = distal || f.rfind("link_clearance_m.finger_1_link_3: expected", 0) == 0;
    }
  EXPECT_TRUE(distal) << all_failures(rep);
  const std::string xml = junit_xml(rep);
  EXPECT_NE(xml.find("<failure message=\""), std::string::npos);
  EXPECT_NE(xml.find("link_clearance_m.finger_1_link_3"), std::string::npos);
  std::cout
      << "2 mm longer: " << rep.failed() << " of " << rep.cases.size() << " cases out of tolerance, e.g.\n  "
      << rep.cases[static_cast<size_t>(std::find_if(rep.cases.begin(), rep.cases.end(), [](const CaseResult& c) { return !c.passed(); }) -
                                       rep.cases.begin())]
             .failures.front()
      << "\n";
}

// ---- sharding ----

TEST(RegressShard, ShardsPartitionTheCorpus) {
  RegressRunner runner(ci_options());
  const auto& all = runner.corpus();
  for (int n : {1, 2, 3, 7, 200}) {
    std::vector<int> seen(all.size(), 0);
    for (int i = 0; i < n; ++i)
      for (const RegressCase& c : runner.shard(ShardSpec{i, n, "--shard"})) {
        EXPECT_EQ(c.index % n, i);
        ++seen[static_cast<size_t>(c.index)];
      }
    for (size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k], 1) << "case " << all[k].id << " with N = " << n;
  }
  // Balanced: shard sizes differ by at most one.
  EXPECT_LE(runner.shard({0, 3, ""}).size() - runner.shard({2, 3, ""}).size(), 1u);
}

TEST(RegressShard, ParsesIOverN) {
  const ShardSpec s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(parse_shard("0/1").count, 1);
  for (const char* bad : {"", "3", "5/5", "6/5", "1/0", "-1/3", "a/3", "1/b", "1/3/4", " 1/3", "1.0/3"})
    EXPECT_THROW(parse_shard(bad), RegressInputError) << bad;
  try {
    parse_shard("4/4");
  } catch (const RegressInputError& e) {
    EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos) << e.what();
  }
}

EnvLookup env(const std::map<std::string, std::string>& vars) {
  return [vars](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST(RegressShard, ReadsSlurmArrays) {
  auto s = shard_from_env(env({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_MIN", "0"}}));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 4);
  EXPECT_EQ(s->source, "SLURM_ARRAY_TASK_ID");
  // --array=3-6: MIN/MAX give the count, the index is relative to MIN.
  s = shard_from_env(env({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_MIN", "3"}, {"SLURM_ARRAY_TASK_MAX", "6"}}));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 4);
  // --array=1-10 with COUNT and MIN (Slurm sets all of them).
  s = shard_from_env(env(
      {{"SLURM_ARRAY_TASK_ID", "10"}, {"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_MAX", "10"}, {"SLURM_ARRAY_TASK_COUNT", "10"}}));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 9);
  EXPECT_EQ(s->count, 10);
  // --array=0-12:4 → tasks 0, 4, 8, 12.
  s = shard_from_env(
      env({{"SLURM_ARRAY_TASK_ID", "8"}, {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_MAX", "12"}, {"SLURM_ARRAY_TASK_STEP", "4"}}));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 4);
  // Without a count, beyond it, or not a number: bad input naming the variable.
  EXPECT_THROW(shard_from_env(env({{"SLURM_ARRAY_TASK_ID", "1"}})), RegressInputError);
  EXPECT_THROW(shard_from_env(env({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})), RegressInputError);
  try {
    shard_from_env(env({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
    ADD_FAILURE() << "accepted a non-numeric task id";
  } catch (const RegressInputError& e) {
    EXPECT_NE(std::string(e.what()).find("SLURM_ARRAY_TASK_ID"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(shard_from_env(env({})));
  EXPECT_FALSE(shard_from_env(env({{"SLURM_ARRAY_TASK_ID", ""}})));
}

TEST(RegressShard, ReadsKubernetesIndexedJobs) {
  auto s = shard_from_env(env({{"JOB_COMPLETION_INDEX", "1"}, {"TELEGRASP_SHARD_COUNT", "3"}}));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 1);
  EXPECT_EQ(s->count, 3);
  EXPECT_EQ(s->source, "JOB_COMPLETION_INDEX");
  try {
    shard_from_env(env({{"JOB_COMPLETION_INDEX", "1"}}));
    ADD_FAILURE() << "accepted an index without a count";
  } catch (const RegressInputError& e) {
    EXPECT_NE(std::string(e.what()).find("TELEGRASP_SHARD_COUNT"), std::string::npos) << e.what();
  }
  EXPECT_THROW(shard_from_env(env({{"JOB_COMPLETION_INDEX", "3"}, {"TELEGRASP_SHARD_COUNT", "3"}})), RegressInputError);
  EXPECT_THROW(shard_from_env(env({{"JOB_COMPLETION_INDEX", "0"}, {"TELEGRASP_SHARD_COUNT", "0"}})), RegressInputError);
  // Slurm wins when both are present (a Slurm job on a Kubernetes node).
  s = shard_from_env(
      env({{"JOB_COMPLETION_INDEX", "0"}, {"TELEGRASP_SHARD_COUNT", "2"}, {"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}}));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->source, "SLURM_ARRAY_TASK_ID");
  EXPECT_EQ(s->index, 1);
}

// ---- merge ----

std::vector<std::pair<std::string, RegressReport>> ci_shards(int n) {
  std::vector<std::pair<std::string, RegressReport>> out;
  for (int i = 0; i < n; ++i) {
    RegressRunner runner(ci_options());  // each shard its own process state, as on separate machines
    const RegressReport rep = runner.run(ShardSpec{i, n, "--shard"}, &committed_golden());
    // Through the results file format, as --output writes it and --merge reads it.
    const std::string file = "shard" + std::to_string(i) + ".json";
    out.emplace_back(file, report_from_json(json::parse(report_json(rep).dump(2)), file));
  }
  return out;
}

TEST(RegressMerge, MergedShardsEqualTheUnshardedRun) {
  const auto shards = ci_shards(3);
  RegressRunner runner(ci_options());
  const json golden = golden_for(runner.corpus());
  const RegressReport merged = merge_reports(shards, &golden);
  const RegressReport& whole = ci_report();
  ASSERT_EQ(merged.cases.size(), whole.cases.size());
  for (size_t i = 0; i < whole.cases.size(); ++i) {
    const CaseResult &m = merged.cases[i], &w = whole.cases[i];
    EXPECT_EQ(m.id, w.id);
    EXPECT_EQ(m.index, w.index);
    EXPECT_EQ(m.metrics, w.metrics) << m.id;
    EXPECT_EQ(m.passed(), w.passed()) << m.id;
    EXPECT_EQ(m.failures, w.failures) << m.id;
  }
  EXPECT_EQ(merged.failed(), whole.failed());
  EXPECT_EQ(summary_json(merged)["suites"].size(), summary_json(whole)["suites"].size());
  // The merged JUnit counts every case once.
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(junit_xml(merged).c_str()), tinyxml2::XML_SUCCESS);
  EXPECT_EQ(doc.RootElement()->IntAttribute("tests"), static_cast<int>(whole.cases.size()));
}

TEST(RegressMerge, NamesDuplicatedAndMissingCases) {
  RegressRunner runner(ci_options());
  const json golden = golden_for(runner.corpus());
  // Cheap shard results: the cases' ids and indices without running them.
  auto shard = [&](int i, int n) {
    RegressReport r;
    r.shard = {i, n, "--shard"};
    r.corpus_size = static_cast<int>(runner.corpus().size());
    r.options = runner.options_json();
    for (const RegressCase& c : runner.shard(r.shard)) {
      CaseResult cr;
      cr.id = c.id;
      cr.hand = c.hand;
      cr.part = c.part;
      cr.index = c.index;
      cr.metrics = golden_case(golden, c.id)->at("metrics");
      r.cases.push_back(cr);
    }
    return r;
  };
  const RegressReport s0 = shard(0, 3), s1 = shard(1, 3), s2 = shard(2, 3);
  EXPECT_EQ(merge_reports({{"a.json", s0}, {"b.json", s1}, {"c.json", s2}}, &golden).failed(), 0);
  try {
    merge_reports({{"a.json", s0}, {"b.json", s1}, {"c.json", s2}, {"a2.json", s0}}, &golden);
    ADD_FAILURE() << "accepted a shard twice";
  } catch (const RegressInputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(s0.cases.front().id), std::string::npos) << w;
    EXPECT_NE(w.find("a2.json"), std::string::npos) << w;
  }
  try {
    merge_reports({{"a.json", s0}, {"b.json", s1}}, &golden);
    ADD_FAILURE() << "accepted a missing shard";
  } catch (const RegressInputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(s2.cases.front().id), std::string::npos) << w;
    EXPECT_NE(w.find("in no shard"), std::string::npos) << w;
  }
  // Without a golden file (merging to regenerate it) the corpus indices still have to be complete.
  EXPECT_THROW(merge_reports({{"a.json", s0}, {"c.json", s2}}, nullptr), RegressInputError);
  EXPECT_NO_THROW(merge_reports({{"a.json", s0}, {"b.json", s1}, {"c.json", s2}}, nullptr));
  // Shards cut from different corpora.
  RegressReport other = s1;
  other.corpus_size += 1;
  EXPECT_THROW(merge_reports({{"a.json", s0}, {"b.json", other}, {"c.json", s2}}, &golden), RegressInputError);
  EXPECT_THROW(merge_reports({}, &golden), RegressInputError);
}

// ---- comparison with tolerances ----

CaseResult pair_case(double clearance, double duration) {
  CaseResult r;
  r.id = "pairs/x/a.ready->b.ready";
  r.hand = "x";
  r.part = "pairs";
  r.metrics = {{"status", "solved"},
               {"min_clearance_m", clearance},
               {"duration_s", duration},
               {"waypoints", 3},
               {"dense_collisions", 0},
               {"margin_m", 0.001},
               {"link_clearance_m.tip", clearance + 0.001}};
  return r;
}

json golden_entry(double clearance, double duration) {
  json metrics = {{"status", "solved"}, {"min_clearance_m", clearance}, {"duration_s", duration},
                  {"waypoints", 3},     {"dense_collisions", 0},        {"link_clearance_m.tip", clearance + 0.001}};
  json tol = json::object();
  for (const auto& [k, v] : metrics.items()) {
    (void)v;
    tol[tolerance_key(k)] = default_tolerance(k).to_json();
  }
  return {{"metrics", metrics}, {"tolerances", tol}};
}

TEST(RegressCompare, TolerancesAndMessages) {
  const json g = golden_entry(0.003, 1.0);
  CaseResult r = pair_case(0.00325, 1.09);  // + 0.25 mm, + 9 %
  compare(r, &g);
  EXPECT_TRUE(r.passed()) << r.failures.front();
  r = pair_case(0.0026, 1.0);  // − 0.4 mm
  compare(r, &g);
  ASSERT_EQ(r.failures.size(), 2u);  // min clearance and the link's clearance
  EXPECT_EQ(r.failures[0].rfind("link_clearance_m.tip: expected 0.004, got 0.0036 (off by -0.0004), tolerance ±0.0003", 0), 0u)
      << r.failures[0];
  EXPECT_EQ(r.failures[1], "min_clearance_m: expected 0.003, got 0.0026 (off by -0.0004), tolerance ±0.0003");
  r = pair_case(0.003, 1.11);  // + 11 %
  compare(r, &g);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("duration_s: expected 1, got 1.11"), std::string::npos) << r.failures[0];
  EXPECT_NE(r.failures[0].find("±10%"), std::string::npos) << r.failures[0];
  // The relative tolerance's floor: a zero-length transition may become 4 ms, not 6 ms.
  const json g0 = golden_entry(0.003, 0.0);
  r = pair_case(0.003, 0.004);
  compare(r, &g0);
  EXPECT_TRUE(r.passed());
  r = pair_case(0.003, 0.006);
  compare(r, &g0);
  EXPECT_FALSE(r.passed());
  // Counts: ± 1.
  r = pair_case(0.003, 1.0);
  r.metrics["waypoints"] = 5;
  compare(r, &g);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0], "waypoints: expected 3, got 5 (off by 2), tolerance ±1");
  // A changed status is reported alone, with the planner's reason.
  r = pair_case(0.003, 1.0);
  r.metrics = {{"status", "refused"}};
  r.detail = "goal in collision";
  compare(r, &g);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0], "status: expected 'solved', got 'refused', tolerance exact (goal in collision)");
  // A case the golden file does not know.
  r = pair_case(0.003, 1.0);
  compare(r, nullptr);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("--update-golden"), std::string::npos);
  // An entry's own tolerance wins over the default.
  json loose = g;
  loose["tolerances"]["link_clearance_m.*"] = {{"abs", 0.001}};
  loose["tolerances"]["min_clearance_m"] = {{"abs", 0.001}};
  r = pair_case(0.0026, 1.0);
  compare(r, &loose);
  EXPECT_TRUE(r.passed()) << r.failures.front();
}

TEST(RegressCompare, InvariantsHoldWhateverTheGoldenSays) {
  json g = golden_entry(0.003, 1.0);
  g["metrics"]["dense_collisions"] = 2;
  CaseResult r = pair_case(0.003, 1.0);
  r.metrics["dense_collisions"] = 2;
  compare(r, &g);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].rfind("invariant: dense_collisions", 0), 0u) << r.failures[0];
  CaseResult s;
  s.id = "sessions/x/seed1";
  s.part = "sessions";
  s.metrics = {{"collisions", 0}, {"margin_violations", 0}, {"max_step_ratio", 1.2}};
  compare(s, nullptr);
  EXPECT_EQ(std::count_if(s.failures.begin(), s.failures.end(),
                          [](const std::string& f) { return f.rfind("invariant: max_step_ratio", 0) == 0; }),
            1);
}

TEST(RegressCompare, BadGoldenFilesNameTheField) {
  const fs::path dir = test::temp_dir("regress_golden");
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    std::ofstream(dir / "g.json") << text;
    try {
      load_golden(dir / "g.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const RegressInputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("g.json"), std::string::npos) << e.what();
    }
  };
  expect_error("{", "not valid JSON");
  expect_error(R"({"format": "x", "cases": {}})", ".format");
  expect_error(R"({"format": "telegrasp-regress-golden/1"})", "'cases'");
  expect_error(R"({"format": "telegrasp-regress-golden/1", "cases": {"a": {"metrics": {"m": [1]}}}})", "cases['a'].metrics.m");
  expect_error(R"({"format": "telegrasp-regress-golden/1", "cases": {"a": {"metrics": {"m": 1}, "tolerances": {"m": {"abs": -1}}}}})",
               "cases['a'].tolerances.m");
  expect_error(R"({"format": "telegrasp-regress-golden/1", "cases": {"a": {"metrics": {"m": 1}, "tolerances": {"q": "exact"}}}})",
               "tolerances.q");
  EXPECT_THROW(load_golden(dir / "absent.json"), RegressInputError);
  // Options the metrics depend on.
  json g = committed_golden();
  g["options"]["session_gestures"] = 4;
  RegressRunner runner(ci_options());
  EXPECT_THROW(check_golden_options(g, runner.options_json(), "golden"), RegressInputError);
}

/// A fifth of the CI corpus (pairs of both hands and the Robotiq's session).
const RegressReport& small_report() {
  static const RegressReport rep = [] {
    RegressRunner runner(ci_options());
    return runner.run(ShardSpec{0, 5, "--shard"}, &committed_golden());
  }();
  return rep;
}

TEST(RegressCompare, GoldenRoundTrip) {
  // make_golden of a run passes that run (what --update-golden writes is what the next run reads).
  const RegressReport& rep = small_report();
  ASSERT_EQ(rep.failed() + rep.errors(), 0) << all_failures(rep);
  const fs::path dir = test::temp_dir("regress_update");
  std::ofstream(dir / "golden.json") << golden_text(make_golden(rep));
  const json g = load_golden(dir / "golden.json");
  for (CaseResult c : rep.cases) {
    compare(c, golden_case(g, c.id));
    EXPECT_TRUE(c.passed()) << c.id << ": " << (c.failures.empty() ? c.error : c.failures.front());
  }
}

// ---- JUnit ----

TEST(RegressJUnit, WellFormedWithTheRightCounts) {
  RegressReport rep = small_report();
  // One case out of tolerance, one that could not run.
  json g = committed_golden();
  CaseResult& bad = rep.cases[3];
  g["cases"][bad.id]["metrics"]["min_clearance_m"] = bad.metrics["min_clearance_m"].get<double>() + 0.001;
  compare(bad, golden_case(g, bad.id));
  ASSERT_FALSE(bad.passed());
  rep.cases[10].error = "a <test> error & more";
  const std::string xml = junit_xml(rep);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_STREQ(root->Name(), "testsuites");
  EXPECT_EQ(root->IntAttribute("tests"), static_cast<int>(rep.cases.size()));
  EXPECT_EQ(root->IntAttribute("failures"), 1);
  EXPECT_EQ(root->IntAttribute("errors"), 1);
  std::set<std::string> suites;
  int tests = 0, cases = 0, failures = 0, errors = 0;
  for (const auto* s = root->FirstChildElement("testsuite"); s; s = s->NextSiblingElement("testsuite")) {
    suites.insert(s->Attribute("name"));
    tests += s->IntAttribute("tests");
    int here = 0;
    for (const auto* c = s->FirstChildElement("testcase"); c; c = c->NextSiblingElement("testcase")) {
      ++here;
      EXPECT_GE(c->DoubleAttribute("time", -1.0), 0.0);
      if (const auto* f = c->FirstChildElement("failure")) {
        ++failures;
        EXPECT_STREQ(c->Attribute("name"), bad.id.c_str());
        EXPECT_EQ(std::string(f->Attribute("message")).rfind("min_clearance_m: expected", 0), 0u) << f->Attribute("message");
      }
      if (const auto* e = c->FirstChildElement("error")) {
        ++errors;
        EXPECT_STREQ(e->Attribute("message"), "a <test> error & more");
      }
    }
    EXPECT_EQ(here, s->IntAttribute("tests"));
    cases += here;
  }
  std::set<std::string> expected_suites;
  for (const CaseResult& c : rep.cases) expected_suites.insert(c.suite());
  EXPECT_EQ(suites, expected_suites);
  EXPECT_EQ(suites, (std::set<std::string>{"pairs.robotiq_3f", "sessions.robotiq_3f", "pairs.schunk_svh"}));
  EXPECT_EQ(tests, static_cast<int>(rep.cases.size()));
  EXPECT_EQ(cases, static_cast<int>(rep.cases.size()));
  EXPECT_EQ(failures, 1);
  EXPECT_EQ(errors, 1);
}

}  // namespace
}  // namespace telegrasp
