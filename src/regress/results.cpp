// The regression suite's results documents: written, read back, and shards merged.
// (see telegrasp/regress/regress.hpp and docs/regress.md).
#include "telegrasp/regress/regress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include "regress_support.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp {

using namespace regress_detail;

// ---- results documents ----

json report_json(const RegressReport& rep) {
  json cases = json::array();
  for (const CaseResult& c : rep.cases)
    cases.push_back({{"id", c.id},
                     {"hand", c.hand},
                     {"part", c.part},
                     {"index", c.index},
                     {"metrics", c.metrics},
                     {"detail", c.detail},
                     {"error", c.error},
                     {"failures", c.failures},
                     {"passed", c.passed()},
                     {"time_s", c.time_s}});
  return json{{"format", kResultsFormat},
              {"shard", {{"index", rep.shard.index}, {"count", rep.shard.count}, {"source", rep.shard.source}}},
              {"corpus_size", rep.corpus_size},
              {"options", rep.options},
              {"setup_time_s", rep.setup_time_s},
              {"wall_time_s", rep.wall_time_s},
              {"passed", rep.failed() == 0 && rep.errors() == 0},
              {"cases", cases}};
}

std::vector<fs::path> merge_input_files(const std::vector<std::string>& merge_args) {
  std::vector<fs::path> files;
  auto add = [&](const fs::path& f) {
    for (const fs::path& g : files)
      if (same_regular_file(f, g)) return;
    files.push_back(f);
  };
  for (const std::string& arg : merge_args) {
    const fs::path p(arg);
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (!fs::exists(st)) throw RegressInputError("--merge " + arg + ": no such file or directory");
    if (!fs::is_directory(st)) {
      add(p);
      continue;
    }
    std::vector<fs::path> in_dir;
    for (fs::directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code e2;
      if (it->path().extension() == ".json" && it->is_regular_file(e2)) in_dir.push_back(it->path());
    }
    if (ec) throw RegressInputError("--merge " + arg + ": cannot list the directory: " + ec.message());
    if (in_dir.empty())
      throw RegressInputError("--merge " + arg +
                              ": the directory holds no results files (*.json, the shards' --output files); a directory given to "
                              "--merge means the .json files directly in it");
    std::sort(in_dir.begin(), in_dir.end());
    for (const fs::path& f : in_dir) add(f);
  }
  return files;
}

RegressReport read_results_file(const fs::path& path) {
  return report_from_json(read_json_file(path, "--merge"), "--merge " + path.string());
}

RegressReport report_from_json(const json& j, const std::string& where) {
  if (!j.is_object()) throw RegressInputError(where + ": expected a JSON object");
  if (string_field(j, "format", where) != kResultsFormat)
    throw RegressInputError(where + ".format: expected '" + std::string(kResultsFormat) + "' (a telegrasp regress --output file)");
  RegressReport rep;
  const json& sh = field(j, "shard", where);
  const double si = number_field(sh, "index", where + ".shard"), sc = number_field(sh, "count", where + ".shard");
  const double size = number_field(j, "corpus_size", where);
  if (!(sc >= 1.0 && sc < 1e9 && si >= 0.0 && si < sc) || !(size >= 0.0 && size < 1e9))
    throw RegressInputError(where + ".shard: expected 0 <= index < count and a corpus_size, got " + sh.dump());
  rep.shard.index = static_cast<int>(si);
  rep.shard.count = static_cast<int>(sc);
  rep.shard.source = sh.value("source", "none");
  rep.corpus_size = static_cast<int>(size);
  rep.options = j.value("options", json::object());
  rep.wall_time_s = j.contains("wall_time_s") ? number_field(j, "wall_time_s", where) : 0.0;
  if (j.contains("setup_time_s") && j["setup_time_s"].is_object())
    for (const auto& [k, v] : j["setup_time_s"].items())
      if (v.is_number()) rep.setup_time_s[k] = v.get<double>();
  const json& cases = field(j, "cases", where);
  if (!cases.is_array()) throw RegressInputError(where + ".cases: expected an array");
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string w = where + ".cases[" + std::to_string(i) + "]";
    const json& c = cases[i];
    CaseResult r;
    r.id = string_field(c, "id", w);
    r.hand = string_field(c, "hand", w);
    r.part = string_field(c, "part", w);
    const double index = number_field(c, "index", w);
    if (!(index >= 0.0 && index < 1e9) || index != std::floor(index))
      throw RegressInputError(w + ".index: expected a non-negative integer, got " + c["index"].dump());
    r.index = static_cast<int>(index);
    r.metrics = field(c, "metrics", w);
    if (!r.metrics.is_object()) throw RegressInputError(w + ".metrics: expected an object");
    r.detail = c.value("detail", "");
    r.error = c.value("error", "");
    r.time_s = c.contains("time_s") ? number_field(c, "time_s", w) : 0.0;
    if (c.contains("failures") && c["failures"].is_array())
      for (const auto& f : c["failures"])
        if (f.is_string()) r.failures.push_back(f.get<std::string>());
    rep.cases.push_back(std::move(r));
  }
  return rep;
}

RegressReport merge_reports(const std::vector<std::pair<std::string, RegressReport>>& shards, const json* golden) {
  if (shards.empty()) throw RegressInputError("--merge: no shard result files given");
  RegressReport out;
  out.shard = ShardSpec{0, 1, "merge"};
  out.corpus_size = shards.front().second.corpus_size;
  out.options = shards.front().second.options;
  std::map<std::string, std::string> where;  // id → file
  std::vector<std::string> duplicates;
  for (const auto& [file, rep] : shards) {
    if (rep.corpus_size != out.corpus_size)
      throw RegressInputError("--merge: " + file + " was cut from a corpus of " + std::to_string(rep.corpus_size) + " cases, " +
                              shards.front().first + " from one of " + std::to_string(out.corpus_size) +
                              " (different --robot or --seeds?)");
    if (rep.options != out.options)
      throw RegressInputError("--merge: " + file + " ran with options " + rep.options.dump() + ", " + shards.front().first + " with " +
                              out.options.dump());
    for (const CaseResult& c : rep.cases) {
      const auto [it, fresh] = where.emplace(c.id, file);
      if (!fresh) {
        duplicates.push_back(c.id + " (" + it->second + " and " + file + ")");
        continue;
      }
      out.cases.push_back(c);
    }
    for (const auto& [hand, t] : rep.setup_time_s) out.setup_time_s[hand] += t;
    out.wall_time_s = std::max(out.wall_time_s, rep.wall_time_s);
  }
  if (!duplicates.empty())
    throw RegressInputError("--merge: " + std::to_string(duplicates.size()) +
                            " cases appear in more than one shard: " + join(duplicates, ", ", 20));
  std::sort(out.cases.begin(), out.cases.end(), [](const CaseResult& a, const CaseResult& b) { return a.index < b.index; });
  std::vector<std::string> missing;
  if (golden) {
    check_golden_options(*golden, out.options, "golden file");
    if (!golden->contains("cases") || !(*golden)["cases"].is_object()) throw RegressInputError("golden file: missing the 'cases' object");
    for (const auto& [id, entry] : (*golden)["cases"].items()) {
      (void)entry;
      if (!where.count(id)) missing.push_back(id);
    }
  }
  std::set<int> indices;
  for (const CaseResult& c : out.cases) indices.insert(c.index);
  std::vector<std::string> missing_indices;
  for (int i = 0; i < out.corpus_size; ++i)
    if (!indices.count(i)) missing_indices.push_back(std::to_string(i));
  if (!missing.empty())
    throw RegressInputError("--merge: " + std::to_string(missing.size()) +
                            " cases of the golden file are in no shard (a shard missing?): " + join(missing, ", ", 20));
  if (!missing_indices.empty())
    throw RegressInputError("--merge: the shards cover " + std::to_string(indices.size()) + " of the corpus's " +
                            std::to_string(out.corpus_size) + " cases; missing corpus indices " + join(missing_indices, ", ", 20) +
                            " (a shard missing?)");
  for (CaseResult& c : out.cases) {
    if (golden) compare(c, golden_case(*golden, c.id));
    else if (c.error.empty()) c.failures = check_invariants(c);
  }
  return out;
}

}  // namespace telegrasp
