// The regression suite's sharding: --shard I/N and the Slurm / Kubernetes array variables.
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

namespace telegrasp {

using namespace regress_detail;

// ---- sharding ----

ShardSpec parse_shard(const std::string& text, const std::string& what) {
  const auto slash = text.find('/');
  const auto i = slash == std::string::npos ? std::nullopt : parse_index(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : parse_index(text.substr(slash + 1));
  if (!i || !n) throw RegressInputError(what + ": expected I/N (0-based shard I of N, e.g. 0/4), got '" + text + "'");
  if (*n < 1) throw RegressInputError(what + ": the shard count N must be at least 1, got '" + text + "'");
  if (*i >= *n) throw RegressInputError(what + ": the shard index I must be below N (0-based), got '" + text + "'");
  return ShardSpec{static_cast<int>(*i), static_cast<int>(*n), what};
}

std::optional<ShardSpec> shard_from_env(const EnvLookup& getenv) {
  if (env_set(getenv, "SLURM_ARRAY_TASK_ID")) {
    const long id = env_integer(getenv, "SLURM_ARRAY_TASK_ID");
    long index = id, count = 0;
    const long step = env_set(getenv, "SLURM_ARRAY_TASK_STEP") ? env_integer(getenv, "SLURM_ARRAY_TASK_STEP") : 1;
    if (step < 1) throw RegressInputError("SLURM_ARRAY_TASK_STEP: expected at least 1, got " + std::to_string(step));
    const bool have_min = env_set(getenv, "SLURM_ARRAY_TASK_MIN");
    const long min = have_min ? env_integer(getenv, "SLURM_ARRAY_TASK_MIN") : 0;
    if (id < min)
      throw RegressInputError("SLURM_ARRAY_TASK_ID " + std::to_string(id) + " is below SLURM_ARRAY_TASK_MIN " + std::to_string(min));
    if ((id - min) % step != 0)
      throw RegressInputError("SLURM_ARRAY_TASK_ID " + std::to_string(id) + " is not on the array's step " + std::to_string(step) +
                              " from SLURM_ARRAY_TASK_MIN " + std::to_string(min));
    index = (id - min) / step;
    if (env_set(getenv, "SLURM_ARRAY_TASK_COUNT")) {
      count = env_integer(getenv, "SLURM_ARRAY_TASK_COUNT");
    } else if (have_min && env_set(getenv, "SLURM_ARRAY_TASK_MAX")) {
      const long max = env_integer(getenv, "SLURM_ARRAY_TASK_MAX");
      if (max < min) throw RegressInputError("SLURM_ARRAY_TASK_MAX " + std::to_string(max) + " is below SLURM_ARRAY_TASK_MIN");
      count = (max - min) / step + 1;
    } else {
      throw RegressInputError(
          "SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MIN/MAX: cannot tell the shard count "
          "(give --shard I/N)");
    }
    if (count < 1 || index >= count)
      throw RegressInputError("SLURM_ARRAY_TASK_ID " + std::to_string(id) + ": shard index " + std::to_string(index) +
                              " is not below the array's task count " + std::to_string(count) +
                              " (a sparse --array list? give --shard I/N)");
    return ShardSpec{static_cast<int>(index), static_cast<int>(count), "SLURM_ARRAY_TASK_ID"};
  }
  if (env_set(getenv, "JOB_COMPLETION_INDEX")) {
    const long index = env_integer(getenv, "JOB_COMPLETION_INDEX");
    if (!env_set(getenv, "TELEGRASP_SHARD_COUNT"))
      throw RegressInputError(
          "JOB_COMPLETION_INDEX is set but TELEGRASP_SHARD_COUNT is not: Kubernetes does not inject the completion count; set "
          "TELEGRASP_SHARD_COUNT to the Job's spec.completions (or give --shard I/N)");
    const long count = env_integer(getenv, "TELEGRASP_SHARD_COUNT");
    if (count < 1) throw RegressInputError("TELEGRASP_SHARD_COUNT: expected at least 1, got 0");
    if (index >= count)
      throw RegressInputError("JOB_COMPLETION_INDEX " + std::to_string(index) + " is not below TELEGRASP_SHARD_COUNT " +
                              std::to_string(count));
    return ShardSpec{static_cast<int>(index), static_cast<int>(count), "JOB_COMPLETION_INDEX"};
  }
  return std::nullopt;
}

}  // namespace telegrasp
