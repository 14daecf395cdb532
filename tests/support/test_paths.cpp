#include "support/test_paths.hpp"

#include <cstdlib>
#include <fstream>
#include <random>

#include "telegrasp/model/loader.hpp"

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

HandModel flat_pad_hand() {
  const auto dir = temp_dir("flat_pad");
  std::ofstream(dir / "pad.urdf") << R"(<?xml version="1.0"?>
<robot name="pad">
  <link name="base"><collision><geometry><box size="0.04 0.01 0.04"/></geometry></collision></link>
  <link name="tip"><collision><origin xyz="0 0.025 0"/><geometry><box size="0.02 0.01 0.02"/></geometry></collision></link>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="tip"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.01" effort="100" velocity="1"/></joint>
</robot>)";
  std::ofstream(dir / "actuation.yaml") << R"(format: telegrasp-actuation/1
name: flat_pad
urdf: pad.urdf
actuators:
  - {name: m, unit: m, min: 0, max: 0.01, max_speed: 0.05, home: 0}
couplings:
  - {joint: slide, actuator: m, multiplier: 1.0, offset: 0}
fingertips:
  - {name: tip, link: tip, position: [0, 0.03, 0], normal: [0, 1, 0], max_force_n: 100}
modes:
  - {name: basic, ready: {m: 0}, closing: {m: 1}}
)";
  return load_hand(dir / "actuation.yaml", LoadOptions{});
}

}  // namespace telegrasp::test
