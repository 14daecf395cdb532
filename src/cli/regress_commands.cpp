// regress: the collision regression suite from the command line (docs/regress.md).
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/regress/regress.hpp"

namespace telegrasp::cli {
namespace {

using nlohmann::json;

void write_file(const std::string& path, const std::string& text, const char* flag) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(std::string(flag) + " " + path + ": cannot write");
  out << text;
  out.close();
  if (!out) throw InputError(std::string(flag) + " " + path + ": write failed");
}

}  // namespace

int cmd_regress(const RegressArgs& args, bool as_json) {
  return run_guarded([&] {
    const std::filesystem::path golden_path = args.golden ? std::filesystem::path(*args.golden) : default_golden_path();
    RegressReport report;
    if (!args.merge.empty()) {
      if (args.shard) throw InputError("--merge and --shard: a merge combines shard results, it runs no shard");
      if (!args.robots.empty()) throw InputError("--merge and --robot: the hands are those the shards ran");
      std::vector<std::pair<std::string, RegressReport>> shards;
      for (const std::string& f : args.merge) {
        std::ifstream in(f);
        if (!in) throw InputError("--merge " + f + ": cannot open");
        json j;
        try {
          j = json::parse(in);
        } catch (const json::parse_error& e) {
          throw InputError("--merge " + f + ": not valid JSON: " + e.what());
        }
        shards.emplace_back(f, report_from_json(j, f));
      }
      if (args.update_golden) {
        report = merge_reports(shards, nullptr);
        if (report.errors() > 0) {
          std::cout << summary_text(report);
          std::cerr << "error: golden file not written: " << report.errors() << " cases could not run\n";
          return 1;
        }
        json golden = make_golden(report);
        write_file(golden_path.string(), golden_text(golden), "--golden");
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
        write_file(golden_path.string(), golden_text(golden), "--golden");
        for (CaseResult& c : report.cases) compare(c, golden_case(golden, c.id));
      } else {
        const json golden = load_golden(golden_path);
        check_golden_options(golden, runner.options_json(), "golden file " + golden_path.string());
        report = runner.run(shard, &golden);
      }
    }
    if (args.output) write_file(*args.output, report_json(report).dump(2) + "\n", "--output");
    if (args.junit) write_file(*args.junit, junit_xml(report), "--junit");
    if (as_json) {
      json s = summary_json(report);
      s["golden"] = golden_path.string();
      s["golden_updated"] = args.update_golden;
      std::cout << s.dump(2) << "\n";
    } else {
      std::cout << summary_text(report);
      if (args.update_golden) std::cout << "golden results written to " << golden_path.string() << "\n";
    }
    return report.failed() + report.errors() > 0 ? 1 : 0;
  });
}

}  // namespace telegrasp::cli
