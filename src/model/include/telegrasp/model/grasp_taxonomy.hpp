// The control modes of seed 001 (Suárez-Ruiz et al., §3.2) and the equivalent grasps of its Table 1.
//
// Every grasp is named by its snake_case name everywhere (files, command line, logs). Table 1 of the
// paper says 12 grasps but prints 11 (the continuation row is lost); the twelfth belongs to Ring mode,
// the two-finger mode that reproduces a classic parallel gripper. We take Feix's Tip Pinch (GRASP
// taxonomy #24: precision, pad opposition, thumb against one finger): it is the one two-finger
// precision grasp of Feix's table that is not already in Table 1 (Palmar Pinch #9 is, in Pinch mode),
// and Ring mode's thumb + one finger closing along d3 is exactly a tip-to-tip opposition.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace telegrasp {

/// Control modes. kHalt: no grasp in progress (the hand is open or opening); the others are chosen at
/// grasp start from the finger motion and name the hand's mode of the same name in its actuation file.
enum class ControlMode : int { kHalt = 0, kBasic = 1, kPinch = 2, kScissor = 3, kRing = 4 };
inline constexpr int kNumGraspModes = 4;  ///< basic, pinch, scissor, ring (indices mode − 1)

/// "halt", "basic", "pinch", "scissor", "ring".
const char* to_string(ControlMode mode);
/// Inverse of to_string; nullopt for an unknown name.
std::optional<ControlMode> parse_control_mode(std::string_view name);

/// The distance of seed 001 eq. 1 that opens and closes the hand in a mode: d0 for Basic and Pinch,
/// d1 for Scissor, d3 for Ring (−1 for Halt).
int closing_metric(ControlMode mode);

enum class GraspType { kPower, kPrecision };

struct GraspDefinition {
  std::string_view name;   ///< snake_case, e.g. "medium_wrap"
  std::string_view title;  ///< as printed, e.g. "Medium Wrap"
  GraspType type;
  ControlMode mode;
  int feix_id;      ///< Feix et al. 2016 GRASP taxonomy number
  int cutkosky_id;  ///< Cutkosky 1989 number, 0 when Cutkosky has no such grasp
  int table1_row;   ///< row of seed 001 Table 1 (12 for the chosen Ring grasp)
};

/// The 12 equivalent grasps in Table 1 order.
std::span<const GraspDefinition> grasp_table();
/// nullptr for an unknown name.
const GraspDefinition* find_grasp(std::string_view name);
/// The grasp the pose mapper uses for a mode when none is chosen: basic → medium_wrap,
/// pinch → palmar_pinch, scissor → adduction_grip, ring → tip_pinch.
const GraspDefinition& default_grasp(ControlMode mode);

}  // namespace telegrasp
