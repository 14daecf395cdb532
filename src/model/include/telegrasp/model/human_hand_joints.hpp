// The joints of the bundled human hand (robots/human_hand) that a data glove measures, in the order of
// its actuators: the glove-joint names of operator CSVs and of an actuation file's joint_mapping.
// (tests/model/bad_input_test.cpp holds this list equal to the human_hand model and to the operator CSV's.)
#pragma once

#include <array>
#include <string_view>

namespace telegrasp {

inline constexpr std::array<std::string_view, 20> kHumanHandJointNames = {
    "thumb_cmc_abduction", "thumb_cmc_flexion", "thumb_mcp",  "thumb_ip",   "index_abduction", "index_mcp", "index_pip", "index_dip",
    "middle_abduction",    "middle_mcp",        "middle_pip", "middle_dip", "ring_abduction",  "ring_mcp",  "ring_pip",  "ring_dip",
    "little_abduction",    "little_mcp",        "little_pip", "little_dip"};

}  // namespace telegrasp
