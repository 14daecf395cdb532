// The collision regression suite (`telegrasp regress`, docs/regress.md): a corpus of cases with stable
// ids in a deterministic order, run against golden results committed to the repository
// (regress/golden.json) with per-metric tolerances, JUnit XML for CI, sharding across machines
// (--shard I/N, Slurm job arrays, Kubernetes indexed Jobs) and the merge of the shards' results.
//
// Corpus, per hand (robotiq_3f, schunk_svh, then any extra hand), in this order:
//  - "pairs/<hand>/<from>.<ready|closed>-><to>.ready": the mode roadmap's transition between every
//    ordered pair of the hand's modes from the ready and from the closed configuration (as
//    `telegrasp transitions`; ready → the same mode's ready is skipped). Metrics: status, duration_s,
//    path_length (actuator space normalised to [0, 1] per actuator), min_clearance_m (the checker's
//    distance on a dense re-check, ≥ 100 samples per segment), link_clearance_m.<link> (the same per
//    link: its distance to every body it is tested against; what a geometry change moves), waypoints,
//    dense_collisions.
//  - "sessions/<hand>/seed<k>", k = 1..K: a seeded simulated operator (OperatorProfile::draw(k), a
//    balanced script from Rng(k)) through IntentDetector → contact_sphere mapper → TransitionSupervisor
//    ticked at 1 kHz with the latest sample. Metrics: grasps detected / matched / in the scripted mode /
//    spurious / missed, transitions planned and refused, min clearance of the emitted commands, largest
//    per-tick step as a fraction of the speed limit, commands in collision and within the margin.
//
// Verdict: each metric against the golden value and tolerance (exact, ± absolute, ± relative with an
// absolute floor), plus invariants that hold whatever the golden file says (no collision along a
// solved path or in a session, every session step within the speed limits).
//
// Errors in the input (a bad shard spec, an unreadable or malformed golden or results file, duplicate
// or missing cases in a merge) throw RegressInputError (a std::invalid_argument) naming the file and
// field.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace telegrasp {

class HandModel;

/// Bad input to the regression suite (the CLI exits 2).
struct RegressInputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// The command line of `telegrasp regress` (docs/regress.md).
struct RegressArgs {
  std::optional<std::string> golden;  ///< --golden FILE (default: default_golden_path())
  bool update_golden = false;         ///< --update-golden: run the whole corpus and rewrite the golden file
  std::optional<std::string> output;  ///< --output FILE: every case's metrics and verdict (the input of --merge)
  std::optional<std::string> junit;   ///< --junit FILE: JUnit XML
  std::optional<std::string> shard;   ///< --shard I/N (0-based); else the Slurm / Kubernetes variables
  std::vector<std::string> merge;     ///< --merge A.json B.json ...: combine shard results instead of running
  std::vector<std::string> robots;    ///< --robot R (repeatable): extra hands besides the bundled two
  int seeds = 3;                      ///< --seeds K: simulated-operator sessions per hand (0: none)
};

/// Which part of the corpus this process runs: the cases whose index % count == index.
struct ShardSpec {
  int index = 0;
  int count = 1;
  std::string source = "none";  ///< "none", "--shard", "SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"
  bool whole() const { return count == 1; }
};

/// "I/N" with 0 ≤ I < N; throws RegressInputError naming `what`.
ShardSpec parse_shard(const std::string& text, const std::string& what = "--shard");
/// The shard from the batch scheduler's environment, looked up through getenv (std::getenv in the
/// CLI; a map in the tests):
///  - Slurm job arrays: SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT, or with SLURM_ARRAY_TASK_MIN /
///    SLURM_ARRAY_TASK_MAX (and SLURM_ARRAY_TASK_STEP) giving index (ID − MIN) / STEP and count
///    (MAX − MIN) / STEP + 1;
///  - Kubernetes indexed Jobs: JOB_COMPLETION_INDEX with TELEGRASP_SHARD_COUNT (Kubernetes does not
///    inject the completion count: set it to the Job's spec.completions).
/// std::nullopt when neither is set; RegressInputError when they are set but inconsistent.
using EnvLookup = std::function<const char*(const char*)>;
std::optional<ShardSpec> shard_from_env(const EnvLookup& getenv);

struct RegressOptions {
  /// Hands: bundled names (looked up in robots_dir) or actuation / URDF paths (load_robot).
  std::vector<std::string> robots{"robotiq_3f", "schunk_svh"};
  /// Directory of the bundled hands (and of human_hand for the sessions); default bundled_robots_dir().
  std::optional<std::filesystem::path> robots_dir;
  int session_seeds = 3;     ///< seeds 1..K per hand
  int session_gestures = 8;  ///< gestures per session (balanced over the four grasp modes)
  double margin_m = 0.001;   ///< planning and supervisor margin
  int dense_samples = 100;   ///< re-check samples per path segment (≥ 100)
  bool pairs = true;         ///< run the mode-pair part
};

struct RegressCase {
  std::string id;    ///< stable: "pairs/robotiq_3f/basic.closed->pinch.ready", "sessions/schunk_svh/seed2"
  std::string hand;  ///< the hand's name (actuation file)
  std::string part;  ///< "pairs" or "sessions"
  int index = 0;     ///< position in the corpus (sharding: index % N)
  int hand_index = 0;
  int from_mode = -1, to_mode = -1;
  bool from_closed = false;
  std::uint64_t seed = 0;
  std::string suite() const { return part + "." + hand; }  ///< the JUnit testsuite
};

struct CaseResult {
  std::string id, hand, part;
  int index = 0;
  nlohmann::json metrics = nlohmann::json::object();  ///< name → number (or string: status)
  std::string detail;                                 ///< e.g. the planner's reason for a refusal
  std::string error;                                  ///< the case could not run (an exception), else ""
  std::vector<std::string> failures;                  ///< metric out of tolerance / invariant broken; empty = pass
  double time_s = 0.0;
  bool passed() const { return error.empty() && failures.empty(); }
  std::string suite() const { return part + "." + hand; }
};

struct RegressReport {
  std::vector<CaseResult> cases;  ///< corpus order
  ShardSpec shard;
  int corpus_size = 0;                         ///< cases in the whole (unsharded) corpus
  std::map<std::string, double> setup_time_s;  ///< per hand: loading, allowed collisions, roadmap
  double wall_time_s = 0.0;
  nlohmann::json options = nlohmann::json::object();  ///< what the metrics depend on (checked against the golden file)
  int failed() const;
  int errors() const;
};

/// Runs cases of the corpus. Hands, allowed-collision matrices, planners and roadmaps are set up once
/// per hand, on first use.
class RegressRunner {
 public:
  explicit RegressRunner(const RegressOptions& options = {});
  ~RegressRunner();
  RegressRunner(const RegressRunner&) = delete;
  RegressRunner& operator=(const RegressRunner&) = delete;

  /// The whole corpus (loads the hands; throws ModelError for a hand that cannot be loaded).
  const std::vector<RegressCase>& corpus();
  /// The cases of one shard, in corpus order.
  std::vector<RegressCase> shard(const ShardSpec& s);
  /// Runs one case (metrics only; compare() gives the verdict). Never throws: an exception becomes
  /// CaseResult::error.
  CaseResult run_case(const RegressCase& c);
  /// Runs the cases of shard s and compares them with golden (when given; else only the invariants).
  RegressReport run(const ShardSpec& s, const nlohmann::json* golden);

  const RegressOptions& options() const { return options_; }
  /// The options the metrics depend on, as stored in the golden file.
  nlohmann::json options_json() const;
  std::map<std::string, double> setup_times() const;

 private:
  struct Hand;
  Hand& hand(int index);
  void load_hands();
  CaseResult run_pair(Hand& h, const RegressCase& c);
  CaseResult run_session(Hand& h, const RegressCase& c);

  RegressOptions options_;
  std::vector<std::unique_ptr<Hand>> hands_;
  std::unique_ptr<HandModel> human_;  // the simulated operator's hand (sessions)
  std::vector<RegressCase> corpus_;
  bool loaded_ = false;
};

/// The tolerance a metric is compared with. kind: "exact", "abs" (|got − expected| ≤ abs), "rel"
/// (≤ max(abs, rel·|expected|)).
struct Tolerance {
  std::string kind = "exact";
  double abs = 0.0;
  double rel = 0.0;
  nlohmann::json to_json() const;
  static Tolerance from_json(const nlohmann::json& j, const std::string& where);
  std::string describe() const;  ///< "exact", "±0.0003", "±10% (at least ±0.005)"
};
/// The default tolerance of a metric (docs/regress.md explains each).
Tolerance default_tolerance(const std::string& metric);
/// The key a metric's tolerance is stored under in a golden entry: the metric's name, or for a family
/// of metrics ("link_clearance_m.<link>") the pattern "link_clearance_m.*" (an entry may still give
/// one member its own tolerance by its full name).
std::string tolerance_key(const std::string& metric);

/// Invariant failures of a case (independent of the golden file).
std::vector<std::string> check_invariants(const CaseResult& r);
/// Verdict of one case against its golden entry (nullptr: no entry): fills r.failures with
/// "metric: expected X, got Y, tolerance T" messages (and the invariants).
void compare(CaseResult& r, const nlohmann::json* golden_case);
/// The golden entry of a case, or nullptr.
const nlohmann::json* golden_case(const nlohmann::json& golden, const std::string& id);

/// The default golden file: <bundled robots dir>/../regress/golden.json (the repository's
/// regress/golden.json for a build tree), or $TELEGRASP_REGRESS_GOLDEN when set.
std::filesystem::path default_golden_path();
/// Reads and checks a golden file (format, cases, each entry's metrics and tolerances).
nlohmann::json load_golden(const std::filesystem::path& path);
/// The golden document for a report of the whole corpus (tolerances from default_tolerance()).
nlohmann::json make_golden(const RegressReport& report);
/// The golden document as written to the file: header fields first, then the cases by id.
std::string golden_text(const nlohmann::json& golden);
/// Throws RegressInputError when the golden file was made with options the metrics depend on that
/// differ from these (gestures per session, margin, dense samples), naming the field.
void check_golden_options(const nlohmann::json& golden, const nlohmann::json& options, const std::string& where);

/// The results document (--output) and back.
nlohmann::json report_json(const RegressReport& report);
RegressReport report_from_json(const nlohmann::json& j, const std::string& where);

/// The results files a --merge list names (docs/regress.md, "Merge"): a file is itself; a directory
/// means every regular file directly in it whose name ends in ".json", in name order (its other files,
/// e.g. the shards' JUnit .xml, are not results). The same file named twice (a directory and a file in
/// it) counts once. Throws RegressInputError naming a path that does not exist and a directory
/// without any .json file.
std::vector<std::filesystem::path> merge_input_files(const std::vector<std::string>& merge_args);
/// Reads one results file (a --output document): RegressInputError naming the file and field.
RegressReport read_results_file(const std::filesystem::path& path);

/// Combines shard results: every case once (RegressInputError naming duplicated cases and their
/// files, and the golden cases no shard ran), verdicts recomputed against golden, corpus order.
/// With golden == nullptr (merging to regenerate the golden file) only the corpus indices are checked.
RegressReport merge_reports(const std::vector<std::pair<std::string, RegressReport>>& shards, const nlohmann::json* golden);

/// JUnit XML: one testsuite per part and hand ("pairs.robotiq_3f"), one testcase per case, a
/// <failure> (out of tolerance) or <error> (could not run) with the messages.
std::string junit_xml(const RegressReport& report);
/// Human-readable summary (failures listed with their messages).
std::string summary_text(const RegressReport& report);
nlohmann::json summary_json(const RegressReport& report);

}  // namespace telegrasp

namespace telegrasp::cli {
/// `telegrasp regress`: 0 every case passed, 1 some case failed, 2 bad input.
int cmd_regress(const RegressArgs& args, bool json);
}  // namespace telegrasp::cli
