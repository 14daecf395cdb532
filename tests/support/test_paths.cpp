#include "support/test_paths.hpp"

#include <cstdlib>
#include <random>

#include "model/loader.hpp"

namespace telegrasp::test {
namespace fs = std::filesystem;

fs::path robots_dir() { return fs::path(TELEGRASP_TEST_ROBOTS_DIR); }

fs::path shared_dir() {
  if (const char* env = std::getenv("TELEGRASP_SHARED_DIR"); env && *env) return fs::exists(env) ? fs::path(env) : fs::path();
  const fs::path p(TELEGRASP_TEST_SHARED_DIR);
  return fs::exists(p / "reference") ? p : fs::path();
}

fs::path telegrasp_binary() { return fs::path(TELEGRASP_TEST_BINARY); }

HandModel bundled(const std::string& name) { return load_hand(robots_dir() / name / "actuation.yaml"); }

fs::path temp_dir(const std::string& tag) {
  std::random_device rd;
  const fs::path p = fs::temp_directory_path() / ("telegrasp_" + tag + "_" + std::to_string(rd()));
  fs::create_directories(p);
  return p;
}

}  // namespace telegrasp::test
