// Paths the tests use: the bundled robots, the reference material in ../shared (optional), the CLI binary.
#pragma once

#include <filesystem>
#include <string>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp::test {

std::filesystem::path robots_dir();
/// ../shared, or empty when absent (tests that need it call GTEST_SKIP()).
std::filesystem::path shared_dir();
std::filesystem::path telegrasp_binary();
/// A bundled hand by name (robotiq_3f, schunk_svh, human_hand, haptic_3f).
HandModel bundled(const std::string& name);
/// A one-finger test hand written to a temporary directory: a base box and a 20 × 20 mm tip box on a
/// prismatic joint along +y (0…10 mm, one actuator `m` in m), fingertip `tip` on the box's top face at
/// (0, 0.03, 0) with normal +y, 100 N. A flat pad for the tactile tests' closed forms.
HandModel flat_pad_hand();
/// A fresh temporary directory for the calling test.
std::filesystem::path temp_dir(const std::string& tag);

}  // namespace telegrasp::test

#define TELEGRASP_REQUIRE_SHARED(path_var)                                \
  const std::filesystem::path path_var = ::telegrasp::test::shared_dir(); \
  if (path_var.empty()) GTEST_SKIP() << "../shared reference material is absent; skipping"
