// mini_xacro: a small, honest subset of ROS xacro for test support only.
//
// Used by tests to expand upstream xacro robot descriptions into plain URDF
// XML so our hand models can be cross-checked against them.
//
// Supported subset (anything else throws std::runtime_error naming the file
// and the construct):
//   * <xacro:include filename=".."/>  - relative to the including file, or via
//     $(find pkg) from XacroOptions::packages; the included root's children
//     are merged in place (macros/properties become visible).
//   * <xacro:property name=".." value=".." [default=".."] [scope="parent|global"]/>
//     - value evaluated eagerly at definition; properties defined inside a
//     macro are local to that call unless scope says otherwise.
//   * <xacro:arg name=".." default=".."/> and $(arg name); XacroOptions::args
//     win over defaults and are also visible as global properties.
//   * <xacro:macro name=".." params="a *blk **blks b:=1 c:='x y'"> and calls
//     <xacro:NAME a=".." ...>children bound to block params</xacro:NAME>,
//     <xacro:insert_block name=".."/>; macros may call macros. Blocks are
//     expanded in the scope of the call site that supplied them.
//   * <xacro:if value=".."> / <xacro:unless value="..">.
//   * ${expr} in attribute values and element text: numbers, 'strings',
//     property names, true/false, pi, + - * /, unary minus, parentheses,
//     == != < > <= >=. Mixed literal text concatenates. $${ yields a literal ${.
//     Numeric results use shortest round-trip formatting (-0.0169, not
//     -0.016900000000000002).
// Not supported: functions (sin, radians, ...), python builtins, lazy
// property evaluation, block properties, xacro:element/attribute/call,
// ^ parameter forwarding, $(env)/$(eval). Comments are dropped.
// The xacro namespace prefix must be spelled "xacro:"; the xmlns:xacro
// attribute is stripped from the output <robot> root. Non-xacro content is
// passed through unchanged, including upstream oddities (e.g. the Robotiq
// palm macro's <inertial> directly under <robot>; urdfdom ignores it).
#pragma once

#include <map>
#include <string>

namespace telegrasp::test {

struct XacroOptions {
  std::map<std::string, std::string> packages;  // "$(find pkg)" -> absolute directory of that package
  std::map<std::string, std::string> args;      // top-level properties/args
};

// Expands xacro XML text (as if it were a file located in base_dir, for
// relative includes). Returns the URDF XML as a string. Throws
// std::runtime_error naming the file and construct on anything unsupported.
std::string expand_xacro_string(const std::string& xml, const std::string& base_dir, const XacroOptions& opts);
std::string expand_xacro_file(const std::string& path, const XacroOptions& opts);

}  // namespace telegrasp::test
