#include "telegrasp/model/grasp_taxonomy.hpp"

#include <array>

namespace telegrasp {
namespace {

using enum GraspType;
constexpr std::array<GraspDefinition, 12> kTable{{
    {"large_diameter", "Large Diameter", kPower, ControlMode::kBasic, 1, 1, 1},
    {"small_diameter", "Small Diameter", kPower, ControlMode::kBasic, 2, 2, 2},
    {"medium_wrap", "Medium Wrap", kPower, ControlMode::kBasic, 3, 3, 3},
    {"prismatic_2_finger", "Prismatic 2-Finger", kPrecision, ControlMode::kBasic, 8, 8, 4},
    {"power_disk", "Power Disk", kPower, ControlMode::kBasic, 10, 10, 5},
    {"power_sphere", "Power Sphere", kPower, ControlMode::kBasic, 11, 11, 6},
    {"precision_disk", "Precision Disk", kPrecision, ControlMode::kBasic, 12, 12, 7},
    {"palmar_pinch", "Palmar Pinch", kPrecision, ControlMode::kPinch, 9, 9, 8},
    {"precision_sphere", "Precision Sphere", kPrecision, ControlMode::kPinch, 13, 13, 9},
    {"parallel_extension", "Parallel Extension", kPrecision, ControlMode::kPinch, 22, 0, 10},
    {"adduction_grip", "Adduction Grip", kPrecision, ControlMode::kScissor, 23, 0, 11},
    {"tip_pinch", "Tip Pinch", kPrecision, ControlMode::kRing, 24, 0, 12},
}};

}  // namespace

const char* to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::kHalt: return "halt";
    case ControlMode::kBasic: return "basic";
    case ControlMode::kPinch: return "pinch";
    case ControlMode::kScissor: return "scissor";
    case ControlMode::kRing: return "ring";
  }
  return "?";
}

std::optional<ControlMode> parse_control_mode(std::string_view name) {
  for (ControlMode m : {ControlMode::kHalt, ControlMode::kBasic, ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing})
    if (name == to_string(m)) return m;
  return std::nullopt;
}

int closing_metric(ControlMode mode) {
  switch (mode) {
    case ControlMode::kBasic:
    case ControlMode::kPinch: return 0;
    case ControlMode::kScissor: return 1;
    case ControlMode::kRing: return 3;
    case ControlMode::kHalt: break;
  }
  return -1;
}

std::span<const GraspDefinition> grasp_table() { return kTable; }

const GraspDefinition* find_grasp(std::string_view name) {
  for (const auto& g : kTable)
    if (g.name == name) return &g;
  return nullptr;
}

const GraspDefinition& default_grasp(ControlMode mode) {
  switch (mode) {
    case ControlMode::kPinch: return kTable[7];
    case ControlMode::kScissor: return kTable[10];
    case ControlMode::kRing: return kTable[11];
    default: return kTable[2];
  }
}

}  // namespace telegrasp
