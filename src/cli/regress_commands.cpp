// regress: the collision regression suite from the command line (docs/regress.md).
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/regress/regress.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp::cli {
namespace {

using nlohmann::json;

// The outputs of one regress invocation: never one of its inputs (the merged results files, the golden
// file it compares against), never the same file twice. Checked before anything runs.
void check_outputs(const RegressArgs& args, const std::filesystem::path& golden_path, const std::vector<std::filesystem::path>& merged) {
  std::vector<std::pair<std::filesystem::path, std::string>> outputs;
  if (args.output) outputs.emplace_back(*args.output, "--output");
  if (args.junit) outputs.emplace_back(*args.junit, "--junit");
  if (args.update_golden) outputs.emplace_back(golden_path, "--golden (--update-golden writes it)");
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [path, flag] = outputs[i];
    check_output_path(path, flag);
    for (const std::filesystem::path& in : merged) refuse_output_onto_input(path, flag, in, "--merge");
    if (!args.update_golden) refuse_output_onto_input(path, flag, golden_path, "--golden");
    for (std::size_t k = 0; k < i; ++k) refuse_same_output(path, flag, outputs[k].first, outputs[k].second);
  }
}

}  // namespace

int cmd_regress(const RegressArgs& args, bool as_json) {
  return run_guarded([&] {
    const std::filesystem::path golden_path = args.golden ? std::filesystem::path(*args.golden) : default_golden_path();
    RegressReport report;
    const std::vector<std::filesystem::path> merged =
        args.merge.empty() ? std::vector<std::filesystem::path>{} : merge_input_files(args.merge);
    check_outputs(args, golden_path, merged);
    if (!args.merge.empty()) {
      if (args.shard) throw InputError("--merge and --shard: a merge combines shard results, it runs no shard");
      if (!args.robots.empty()) throw InputError("--merge and --robot: the hands are those the shards ran");
      std::vector<std::pair<std::string, RegressReport>> shards;
      for (const std::filesystem::path& f : merged) shards.emplace_back(f.string(), read_results_file(f));
      if (args.update_golden) {
        report = merge_reports(shards, nullptr);
        if (report.errors() > 0) {
          std::cout << summary_text(report);
          std::cerr << "error: golden file not written: " << report.errors() << " cases could not run\n";
          return 1;
        }
        json golden = make_golden(report);
        write_output_file(golden_path, golden_text(golden));
        for (CaseResult& c : report.cases) compare(c, golden_case(golden, c.id));
      } else {
        const json golden = load_golden(golden_path);
        report = merge_reports(shards, &golden);
      }
    } else {
      RegressOptions o;
      for (const auto& r : args.robots) o.robots.push_back(r);
      o.session_seeds = args.seeds;
      ShardSpec shard;
      if (args.shard) shard = parse_shard(*args.shard, "--shard");
      else if (auto env = shard_from_env([](const char* name) { return std::getenv(name); })) shard = *env;
      if (args.update_golden && !shard.whole())
        throw InputError("--update-golden needs the whole corpus, but this process runs shard " + std::to_string(shard.index) + "/" +
                         std::to_string(shard.count) + " (" + shard.source +
                         "); run unsharded, or merge the shards' --output files with --merge ... --update-golden");
      RegressRunner runner(o);
      if (args.update_golden) {
        report = runner.run(shard, nullptr);
        if (report.errors() > 0) {
          std::cout << summary_text(report);
          std::cerr << "error: golden file not written: " << report.errors() << " cases could not run\n";
          return 1;
        }
        json golden = make_golden(report);
        write_output_file(golden_path, golden_text(golden));
        for (CaseResult& c : report.cases) compare(c, golden_case(golden, c.id));
      } else {
        const json golden = load_golden(golden_path);
        check_golden_options(golden, runner.options_json(), "golden file " + golden_path.string());
        report = runner.run(shard, &golden);
      }
    }
    if (args.output) write_output_file(*args.output, report_json(report).dump(2) + "\n");
    if (args.junit) write_output_file(*args.junit, junit_xml(report));
    if (as_json) {
      json s = summary_json(report);
      s["golden"] = golden_path.string();
      s["golden_updated"] = args.update_golden;
      std::cout << s.dump(2) << "\n";
    } else {
      std::cout << summary_text(report);
      if (args.update_golden) std::cout << "golden results written to " << golden_path.string() << "\n";
    }
    // A validator's exit: 3 when a case failed (out of tolerance, an invariant broken); 1 when a case
    // could not run (a runtime fault).
    if (report.errors() > 0) return 1;
    return report.failed() > 0 ? 3 : 0;
  });
}

}  // namespace telegrasp::cli
