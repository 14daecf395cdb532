#include "urdf_check.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <locale.h>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/model/third_party_log.hpp"
#include "telegrasp/model/urdf_file.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp::model_detail {
namespace {

using tinyxml2::XMLElement;

[[noreturn]] void fail(const std::string& message) { throw ModelError(message); }

// An excerpt of a value in quotes (telegrasp::quoted, named so that std::quoted is not found by ADL).
std::string q(std::string_view v) { return telegrasp::quoted(v); }

// The most links a URDF may have (a hand has tens): bounds the work of every later stage (the
// collision checker's pairs grow with its square).
constexpr size_t kMaxLinks = 10000;

bool is_xml_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

enum class Range { kAny, kPositive, kNonNegative, kNonZero, kUnit };

const char* range_text(Range r) {
  switch (r) {
    case Range::kPositive: return "positive";
    case Range::kNonNegative: return "non-negative";
    case Range::kNonZero: return "non-zero";
    case Range::kUnit: return "within [0, 1]";
    case Range::kAny: break;
  }
  return "";
}

bool in_range(double v, Range r) {
  switch (r) {
    case Range::kPositive: return v > 0;
    case Range::kNonNegative: return v >= 0;
    case Range::kNonZero: return v != 0;
    case Range::kUnit: return v >= 0 && v <= 1;
    case Range::kAny: break;
  }
  return true;
}

class Checker {
 public:
  Checker(tinyxml2::XMLDocument& doc, const std::string& file) : doc_(doc), file_(file) {}

  UrdfSummary run();

 private:
  std::string at(const XMLElement* e) const { return file_ + ":" + std::to_string(e->GetLineNum()); }
  std::string element(const XMLElement* e, const char* attr = nullptr) const {
    return std::string("<") + e->Name() + (attr ? std::string(" ") + attr : std::string()) + ">";
  }
  [[noreturn]] void fail_at(const XMLElement* e, const std::string& ctx, const char* attr, const std::string& what) const {
    fail(at(e) + ": " + ctx + " " + element(e, attr) + ": " + what);
  }

  /// The one child `tag` of e (nullptr when absent); a second one is an error (urdfdom reads the first only).
  XMLElement* single(XMLElement* e, const char* tag, const std::string& ctx, bool required) const {
    XMLElement* c = e->FirstChildElement(tag);
    if (!c && required) fail(at(e) + ": " + ctx + ": missing <" + tag + ">; expected one");
    if (c && c->NextSiblingElement(tag))
      fail(at(c->NextSiblingElement(tag)) + ": " + ctx + ": a second <" + tag + "> (the first is at line " +
           std::to_string(c->GetLineNum()) + "); expected at most one");
    return c;
  }

  /// A required or optional non-empty string attribute.
  std::optional<std::string> text(const XMLElement* e, const char* attr, const std::string& ctx, bool required) const {
    const char* v = e->Attribute(attr);
    if (!v) {
      if (required) fail_at(e, ctx, attr, "missing; expected a non-empty value");
      return std::nullopt;
    }
    if (!*v) fail_at(e, ctx, attr, "empty; expected a non-empty value");
    return std::string(v);
  }

  /// Attribute `attr` of e as `count` numbers, each finite and within `range`; nullopt when absent and
  /// not required. `expected` describes the value for the message (e.g. "three positive lengths in m").
  std::optional<std::vector<double>> numbers(XMLElement* e, const char* attr, size_t count, Range range, bool required,
                                             const std::string& ctx, const std::string& expected);
  std::optional<double> number(XMLElement* e, const char* attr, Range range, bool required, const std::string& ctx,
                               const std::string& expected) {
    const auto v = numbers(e, attr, 1, range, required, ctx, expected);
    return v ? std::optional<double>((*v)[0]) : std::nullopt;
  }

  void origin(XMLElement* parent, const std::string& ctx);
  void geometry(XMLElement* parent, const std::string& ctx);
  void material(XMLElement* m, const std::string& ctx, bool top_level);
  void link(XMLElement* l, UrdfLinkCounts& counts, const std::string& name);
  void joint(XMLElement* j, const std::string& name);
  void tree();

  struct JointInfo {
    std::string name;
    XMLElement* e = nullptr;
    XMLElement* parent_e = nullptr;
    XMLElement* child_e = nullptr;
    int parent = -1;
    int child = -1;
  };

  tinyxml2::XMLDocument& doc_;
  const std::string& file_;
  UrdfSummary summary_;
  std::vector<std::string> link_names_;
  std::vector<XMLElement*> link_elements_;
  std::unordered_map<std::string, int> link_index_;
  std::unordered_map<std::string, XMLElement*> materials_;
  std::vector<JointInfo> joints_;
  std::unordered_map<std::string, int> joint_index_;
};

std::optional<std::vector<double>> Checker::numbers(XMLElement* e, const char* attr, size_t count, Range range, bool required,
                                                    const std::string& ctx, const std::string& expected) {
  const char* raw = e->Attribute(attr);
  if (!raw) {
    if (required) fail_at(e, ctx, attr, "missing; expected " + expected);
    return std::nullopt;
  }
  const std::string_view s(raw);
  std::vector<double> out;
  bool other_space = false;
  for (size_t i = 0; i < s.size();) {
    if (is_xml_space(s[i])) {
      other_space = other_space || s[i] != ' ';
      ++i;
      continue;
    }
    size_t j = i;
    while (j < s.size() && !is_xml_space(s[j])) ++j;
    std::string_view tok = s.substr(i, j - i);
    i = j;
    if (tok.size() > 1 && tok[0] == '+' && tok[1] != '-' && tok[1] != '+') tok.remove_prefix(1);  // as urdfdom's stream reads it
    double v = 0.0;
    const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (r.ptr != tok.data() + tok.size() || r.ec == std::errc::invalid_argument)
      fail_at(e, ctx, attr, q(s) + " is not a number list; expected " + expected);
    if (r.ec == std::errc::result_out_of_range) {
      // from_chars refuses both ends of the range; the program's rule (README, "Numbers") is that a
      // magnitude above the largest double is refused and one below the smallest subnormal rounds to 0
      // (as the CLI, the service config and yaml-cpp read it). Then the field's own range decides (a size must be > 0).
      static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", locale_t{});  // not the process's locale
      const std::string copy(tok);
      const double u = strtod_l(copy.c_str(), nullptr, c_locale);
      if (std::isinf(u) || std::abs(u) > std::numeric_limits<double>::max())
        fail_at(e, ctx, attr, q(s) + " is outside the range of a double; expected " + expected);
      v = u;  // 0 (or a subnormal) with the token's sign: urdfdom's stream reads it the same way
    }
    if (!std::isfinite(v)) fail_at(e, ctx, attr, q(s) + " is not finite; expected " + expected);
    if (!in_range(v, range)) fail_at(e, ctx, attr, q(s) + " is not " + range_text(range) + "; expected " + expected);
    out.push_back(v);
    if (out.size() > count) break;
  }
  if (out.size() != count)
    fail_at(e, ctx, attr,
            q(s) + " has " + (out.size() > count ? "more than " + std::to_string(count) : std::to_string(out.size())) + " value" +
                (out.size() == 1 ? "" : "s") + "; expected " + expected);
  if (other_space) {
    // XML attribute-value normalisation: urdfdom splits at spaces only.
    std::string normalized(s);
    for (char& c : normalized)
      if (is_xml_space(c)) c = ' ';
    e->SetAttribute(attr, normalized.c_str());
    summary_.normalized = true;
  }
  return out;
}

void Checker::origin(XMLElement* parent, const std::string& ctx) {
  XMLElement* o = single(parent, "origin", ctx, false);
  if (!o) return;
  numbers(o, "xyz", 3, Range::kAny, false, ctx, "three finite numbers \"x y z\" in m");
  numbers(o, "rpy", 3, Range::kAny, false, ctx, "three finite angles \"roll pitch yaw\" in rad");
}

void Checker::geometry(XMLElement* parent, const std::string& ctx) {
  XMLElement* g = single(parent, "geometry", ctx, true);
  XMLElement* shape = g->FirstChildElement();
  if (!shape) fail(at(g) + ": " + ctx + " <geometry>: empty; expected one of <box>, <sphere>, <cylinder>, <mesh>");
  if (XMLElement* second = shape->NextSiblingElement())
    fail(at(second) + ": " + ctx + " <geometry>: a second shape " + element(second) +
         " (urdfdom reads only the first); expected exactly one of <box>, <sphere>, <cylinder>, <mesh>");
  const std::string kind = shape->Name();
  const std::string sctx = ctx + " <geometry>";
  if (kind == "box") {
    numbers(shape, "size", 3, Range::kPositive, true, sctx, "three positive lengths \"x y z\" in m");
  } else if (kind == "sphere") {
    number(shape, "radius", Range::kPositive, true, sctx, "a positive radius in m");
  } else if (kind == "cylinder") {
    number(shape, "radius", Range::kPositive, true, sctx, "a positive radius in m");
    number(shape, "length", Range::kNonNegative, true, sctx, "a non-negative length in m");
  } else if (kind == "mesh") {
    text(shape, "filename", sctx, true);
    numbers(shape, "scale", 3, Range::kNonZero, false, sctx, "three finite non-zero factors \"x y z\"");
  } else {
    fail(at(shape) + ": " + sctx + ": unknown shape " + q(kind) + "; expected one of <box>, <sphere>, <cylinder>, <mesh>");
  }
}

void Checker::material(XMLElement* m, const std::string& ctx, bool top_level) {
  const std::string mctx = top_level ? ctx : ctx + " <material>";
  const auto name = text(m, "name", ctx, true);
  XMLElement* color = single(m, "color", mctx, false);
  if (color) numbers(color, "rgba", 4, Range::kUnit, true, mctx, "four values \"r g b a\" within [0, 1]");
  XMLElement* texture = single(m, "texture", mctx, false);
  if (texture) text(texture, "filename", mctx, true);
  if (top_level) {
    if (!color && !texture) fail(at(m) + ": " + ctx + ": neither <color> nor <texture>; expected one");
    if (!materials_.emplace(*name, m).second)
      fail(at(m) + ": " + ctx + ": duplicate material " + q(*name) + " (first at line " + std::to_string(materials_[*name]->GetLineNum()) +
           "); expected unique names");
  } else if (!color && !texture && !materials_.count(*name)) {
    fail(at(m) + ": " + ctx + " <material name>: no material named " + q(*name) +
         " at the top level; expected a defined material or a <color>/<texture>");
  }
}

void Checker::link(XMLElement* l, UrdfLinkCounts& counts, const std::string& name) {
  const std::string ctx = "link " + q(name);
  if (XMLElement* in = single(l, "inertial", ctx, false)) {
    counts.inertial = true;
    const std::string ictx = ctx + " <inertial>";
    origin(in, ictx);
    XMLElement* mass = single(in, "mass", ictx, true);
    number(mass, "value", Range::kNonNegative, true, ictx, "a finite mass >= 0 in kg");
    XMLElement* inertia = single(in, "inertia", ictx, true);
    for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
      number(inertia, a, Range::kAny, true, ictx, "a finite number in kg m^2");
  }
  for (XMLElement* v = l->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual")) {
    ++counts.visuals;
    const std::string vctx = ctx + " <visual> (line " + std::to_string(v->GetLineNum()) + ")";
    origin(v, vctx);
    geometry(v, vctx);
    if (XMLElement* m = single(v, "material", vctx, false)) material(m, vctx, false);
  }
  for (XMLElement* c = l->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
    ++counts.collisions;
    const std::string cctx = ctx + " <collision> (line " + std::to_string(c->GetLineNum()) + ")";
    origin(c, cctx);
    geometry(c, cctx);
  }
}

void Checker::joint(XMLElement* j, const std::string& name) {
  const std::string ctx = "joint " + q(name);
  const auto type = text(j, "type", ctx, true);
  if (*type == "floating" || *type == "planar")
    fail(at(j) + ": " + ctx + " <joint type>: type '" + *type + "' is not supported; expected revolute, continuous, prismatic or fixed");
  if (*type != "revolute" && *type != "continuous" && *type != "prismatic" && *type != "fixed")
    fail(at(j) + ": " + ctx + " <joint type>: unknown type " + q(*type) + "; expected revolute, continuous, prismatic or fixed");
  const bool movable = *type != "fixed";
  origin(j, ctx);
  JointInfo info;
  info.name = name;
  info.e = j;
  for (const char* tag : {"parent", "child"}) {
    XMLElement* pc = single(j, tag, ctx, true);
    const std::string link_name = *text(pc, "link", ctx, true);
    const auto it = link_index_.find(link_name);
    if (it == link_index_.end())
      fail(at(pc) + ": " + ctx + " " + element(pc, "link") + ": no link named " + q(link_name) +
           "; expected one of the file's <link> names");
    (std::string(tag) == "parent" ? info.parent : info.child) = it->second;
    (std::string(tag) == "parent" ? info.parent_e : info.child_e) = pc;
  }
  if (info.parent == info.child)
    fail(at(info.child_e) + ": " + ctx + ": parent and child are the same link " + q(link_names_[info.parent]) +
         " (a link that is its own parent); expected two different links");
  if (XMLElement* axis = single(j, "axis", ctx, false)) {
    const auto xyz = numbers(axis, "xyz", 3, Range::kAny, true, ctx, "three finite numbers \"x y z\", not all zero");
    if (movable && !(std::abs((*xyz)[0]) + std::abs((*xyz)[1]) + std::abs((*xyz)[2]) > 1e-9))
      fail_at(axis, ctx, "xyz", q(axis->Attribute("xyz")) + " is a zero vector; expected a non-zero direction");
  }
  XMLElement* limit = single(j, "limit", ctx, false);
  if (!limit && (*type == "revolute" || *type == "prismatic"))
    fail(at(j) + ": " + ctx + ": missing <limit>; expected lower, upper, effort and velocity for a " + *type + " joint");
  if (limit) {
    const std::string unit = *type == "prismatic" ? "m" : "rad";
    const bool bounded = *type == "revolute" || *type == "prismatic";  // urdfdom would take a missing bound as 0
    const double lower = number(limit, "lower", Range::kAny, bounded, ctx, "a finite lower bound in " + unit).value_or(0.0);
    const double upper = number(limit, "upper", Range::kAny, bounded, ctx, "a finite upper bound in " + unit).value_or(0.0);
    number(limit, "effort", Range::kNonNegative, true, ctx, "a finite effort >= 0");
    number(limit, "velocity", Range::kNonNegative, true, ctx, "a finite velocity >= 0");
    if (bounded && !(lower <= upper))
      fail(at(limit) + ": " + ctx + " <limit>: lower " + q(limit->Attribute("lower")) + " > upper " + q(limit->Attribute("upper")) +
           "; expected lower <= upper");
  }
  if (XMLElement* d = single(j, "dynamics", ctx, false)) {
    const auto damping = number(d, "damping", Range::kAny, false, ctx, "a finite number");
    const auto friction = number(d, "friction", Range::kAny, false, ctx, "a finite number");
    if (!damping && !friction) fail(at(d) + ": " + ctx + " <dynamics>: neither damping nor friction; expected at least one");
  }
  if (XMLElement* c = single(j, "calibration", ctx, false)) {
    number(c, "rising", Range::kAny, false, ctx, "a finite number");
    number(c, "falling", Range::kAny, false, ctx, "a finite number");
  }
  if (XMLElement* s = single(j, "safety_controller", ctx, false)) {
    number(s, "soft_lower_limit", Range::kAny, false, ctx, "a finite number");
    number(s, "soft_upper_limit", Range::kAny, false, ctx, "a finite number");
    number(s, "k_position", Range::kAny, false, ctx, "a finite number");
    number(s, "k_velocity", Range::kAny, true, ctx, "a finite number");
  }
  if (XMLElement* m = single(j, "mimic", ctx, false)) {
    text(m, "joint", ctx, true);  // resolved once every joint is known
    number(m, "multiplier", Range::kAny, false, ctx, "a finite number");
    number(m, "offset", Range::kAny, false, ctx, "a finite number");
  }
  joints_.push_back(info);
}

// One tree: no cycle, at most one parent per link, exactly one root. Iterative (a long chain is no
// deeper on the stack than a short one).
void Checker::tree() {
  const int n = static_cast<int>(link_names_.size());
  std::vector<std::vector<int>> out(static_cast<size_t>(n));
  for (size_t k = 0; k < joints_.size(); ++k) out[static_cast<size_t>(joints_[k].parent)].push_back(static_cast<int>(k));

  auto joint_ref = [&](int k) {
    return q(joints_[static_cast<size_t>(k)].name) + " (line " + std::to_string(joints_[static_cast<size_t>(k)].e->GetLineNum()) + ")";
  };
  std::vector<char> colour(static_cast<size_t>(n), 0);  // 0 unseen, 1 on the path, 2 done
  for (int s = 0; s < n; ++s) {
    if (colour[static_cast<size_t>(s)]) continue;
    std::vector<std::pair<int, size_t>> stack{{s, 0}};  // link, next out-edge
    std::vector<int> via{-1};                           // the joint that led to each stack entry
    colour[static_cast<size_t>(s)] = 1;
    while (!stack.empty()) {
      auto& [l, next] = stack.back();
      if (next < out[static_cast<size_t>(l)].size()) {
        const int k = out[static_cast<size_t>(l)][next++];
        const int c = joints_[static_cast<size_t>(k)].child;
        if (colour[static_cast<size_t>(c)] == 1) {
          // A cycle: the path from c's entry to the top, closed by joint k.
          size_t from = 0;
          while (stack[from].first != c) ++from;
          std::vector<int> cycle_joints(via.begin() + static_cast<long>(from) + 1, via.end());
          cycle_joints.push_back(k);
          std::string links, joints;
          constexpr size_t kNamed = 8;
          for (size_t i = from; i < stack.size() && i - from < kNamed; ++i)
            links += q(link_names_[static_cast<size_t>(stack[i].first)]) + " -> ";
          if (stack.size() - from > kNamed) links += "... -> ";
          links += q(link_names_[static_cast<size_t>(c)]);
          for (size_t i = 0; i < cycle_joints.size() && i < kNamed; ++i) joints += (i ? ", " : "") + joint_ref(cycle_joints[i]);
          if (cycle_joints.size() > kNamed) joints += ", ... (" + std::to_string(cycle_joints.size()) + " joints)";
          fail(at(joints_[static_cast<size_t>(k)].child_e) + ": joint " + q(joints_[static_cast<size_t>(k)].name) +
               " <child link>: the joints " + joints + " form a cycle through the links " + links +
               "; expected a tree (each link the child of at most one joint, none its own ancestor)");
        }
        if (colour[static_cast<size_t>(c)] == 0) {
          colour[static_cast<size_t>(c)] = 1;
          stack.emplace_back(c, 0);
          via.push_back(k);
        }
      } else {
        colour[static_cast<size_t>(l)] = 2;
        stack.pop_back();
        via.pop_back();
      }
    }
  }

  std::vector<int> parent_joint(static_cast<size_t>(n), -1);
  for (size_t k = 0; k < joints_.size(); ++k) {
    const JointInfo& j = joints_[k];
    int& p = parent_joint[static_cast<size_t>(j.child)];
    if (p >= 0)
      fail(at(j.child_e) + ": joint " + q(j.name) + " <child link>: link " + q(link_names_[static_cast<size_t>(j.child)]) +
           " already has the parent joint " + joint_ref(p) + " from link " +
           q(link_names_[static_cast<size_t>(joints_[static_cast<size_t>(p)].parent)]) + "; expected one parent per link (a tree)");
    p = static_cast<int>(k);
  }
  std::vector<int> roots;
  for (int l = 0; l < n; ++l)
    if (parent_joint[static_cast<size_t>(l)] < 0) roots.push_back(l);
  if (roots.size() > 1) {
    std::string names;
    for (size_t i = 0; i < roots.size() && i < 8; ++i)
      names += (i ? ", " : "") + q(link_names_[static_cast<size_t>(roots[i])]) + " (line " +
               std::to_string(link_elements_[static_cast<size_t>(roots[i])]->GetLineNum()) + ")";
    if (roots.size() > 8) names += ", ... (" + std::to_string(roots.size()) + " links)";
    fail(at(link_elements_[static_cast<size_t>(roots[1])]) + ": link " + q(link_names_[static_cast<size_t>(roots[1])]) +
         ": no joint has it as child, so the file has " + std::to_string(roots.size()) + " root links: " + names +
         "; expected one root (every other link the child of a joint)");
  }
  summary_.root_link = link_names_[static_cast<size_t>(roots.at(0))];
}

UrdfSummary Checker::run() {
  XMLElement* robot = doc_.RootElement();
  text(robot, "name", "robot", true);
  if (const auto version = text(robot, "version", "robot", false); version && *version != "1.0")
    fail_at(robot, "robot", "version", q(*version) + " is not supported; expected 1.0 (the one URDF version urdfdom reads)");
  for (XMLElement* m = robot->FirstChildElement("material"); m; m = m->NextSiblingElement("material"))
    material(m, "material " + q(m->Attribute("name") ? m->Attribute("name") : ""), true);
  for (XMLElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const std::string name = *text(l, "name", "link", true);
    const auto [it, fresh] = link_index_.emplace(name, static_cast<int>(link_names_.size()));
    if (!fresh)
      fail(at(l) + ": link " + q(name) + ": duplicate link name (first at line " +
           std::to_string(link_elements_[static_cast<size_t>(it->second)]->GetLineNum()) + "); expected unique link names");
    if (link_names_.size() == kMaxLinks)
      fail(at(l) + ": link " + q(name) + ": more than " + std::to_string(kMaxLinks) + " links; expected a hand of at most " +
           std::to_string(kMaxLinks));
    link_names_.push_back(name);
    link_elements_.push_back(l);
    UrdfLinkCounts& counts = summary_.links[name];
    counts.line = l->GetLineNum();
    link(l, counts, name);
  }
  if (link_names_.empty()) fail(at(robot) + ": robot: no <link>; expected at least one link");
  for (XMLElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const std::string name = *text(j, "name", "joint", true);
    const auto [it, fresh] = joint_index_.emplace(name, static_cast<int>(joints_.size()));
    if (!fresh)
      fail(at(j) + ": joint " + q(name) + ": duplicate joint name (first at line " +
           std::to_string(joints_[static_cast<size_t>(it->second)].e->GetLineNum()) + "); expected unique joint names");
    joint(j, name);
    summary_.joint_lines[name] = j->GetLineNum();
  }
  for (const JointInfo& j : joints_) {
    XMLElement* m = j.e->FirstChildElement("mimic");
    if (!m) continue;
    const std::string target = m->Attribute("joint");
    if (!joint_index_.count(target))
      fail(at(m) + ": joint " + q(j.name) + " <mimic joint>: no joint named " + q(target) + "; expected one of the file's joints");
    if (target == j.name) fail(at(m) + ": joint " + q(j.name) + " <mimic joint>: mimics itself; expected another joint");
  }
  tree();
  return summary_;
}

}  // namespace

UrdfSummary check_urdf(tinyxml2::XMLDocument& doc, const std::string& file) { return Checker(doc, file).run(); }

namespace {

// The offset of the first byte that is not part of a well-formed UTF-8 sequence, if any.
std::optional<size_t> first_invalid_utf8(const std::string& s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  for (size_t i = 0; i < s.size();) {
    const unsigned c = b[i];
    size_t n = 0;
    unsigned min = 0;
    if (c >= 0x80) {
      if ((c & 0xE0) == 0xC0) {
        n = 1;
        min = 0x80;
      } else if ((c & 0xF0) == 0xE0) {
        n = 2;
        min = 0x800;
      } else if ((c & 0xF8) == 0xF0) {
        n = 3;
        min = 0x10000;
      } else {
        return i;
      }
    }
    unsigned cp = n == 0 ? c : c & (0x3Fu >> n);
    for (size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size() || (b[i + k] & 0xC0) != 0x80) return i;
      cp = (cp << 6) | (b[i + k] & 0x3Fu);
    }
    if (n > 0 && (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))) return i;
    i += n + 1;
  }
  return std::nullopt;
}

}  // namespace

}  // namespace telegrasp::model_detail

namespace telegrasp {

using model_detail::fail;
using model_detail::q;

CheckedUrdf parse_checked_urdf(std::string xml, const std::string& file) {
  model_detail::UrdfSummary summary;
  {
    // XML is UTF-8 here (tinyxml2 and urdfdom read nothing else); urdfdom's reader trips on bytes tinyxml2 lets pass.
    if (const auto bad = model_detail::first_invalid_utf8(xml))
      fail(file + ":" + std::to_string(1 + std::count(xml.begin(), xml.begin() + static_cast<long>(*bad), '\n')) +
           ": not valid UTF-8 (byte " + excerpt(xml.substr(*bad, 1)) + "); expected a UTF-8 XML document");
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
      if (doc.ErrorID() == tinyxml2::XML_ERROR_EMPTY_DOCUMENT) fail(file + ": empty file; expected a URDF <robot> document");
      fail(file + (doc.ErrorLineNum() > 0 ? ":" + std::to_string(doc.ErrorLineNum()) : std::string()) + ": malformed XML (" +
           doc.ErrorName() + "); expected a well-formed URDF document");
    }
    if (!doc.RootElement() || std::string(doc.RootElement()->Name()) != "robot")
      fail(file + ": root element: expected <robot>, got " + (doc.RootElement() ? q(doc.RootElement()->Name()) : std::string("none")));
    summary = model_detail::check_urdf(doc, file);
    if (summary.normalized) {
      tinyxml2::XMLPrinter printer;
      doc.Print(&printer);
      xml = printer.CStr();
    }
  }
  if (xml.rfind("\xEF\xBB\xBF", 0) == 0) xml.erase(0, 3);  // a UTF-8 BOM: tinyxml2 skips it, urdfdom's reader may not

  // urdfdom reports through console_bridge: its lines are captured, never printed; an error it logs
  // (it may log and drop an element) refuses the file.
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string thrown;
  const std::string logged = run_capturing_console_bridge([&] {
    try {
      urdf_model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      thrown = e.what();
    }
  });
  const std::string errors = logged + (logged.empty() || thrown.empty() ? "" : "; ") + thrown;
  if (!urdf_model || !errors.empty()) fail(file + ": invalid URDF: urdfdom: " + excerpt(errors.empty() ? "rejected it" : errors, 200));

  // What urdfdom kept must be what the file holds: a link, joint, shape or inertial it left out would
  // make a hand with fewer collision pairs or a lighter link, an object with a missing piece.
  if (urdf_model->links_.size() != summary.links.size() || urdf_model->joints_.size() != summary.joint_lines.size())
    fail(file + ": invalid URDF: urdfdom read " + std::to_string(urdf_model->links_.size()) + " links and " +
         std::to_string(urdf_model->joints_.size()) + " joints of the file's " + std::to_string(summary.links.size()) + " and " +
         std::to_string(summary.joint_lines.size()));
  CheckedUrdf out;
  for (const auto& [name, counts] : summary.links) {
    const auto link = urdf_model->getLink(name);
    const std::string ctx = file + ":" + std::to_string(counts.line) + ": link " + q(name);
    if (!link) fail(ctx + ": urdfdom left the link out; expected every link read");
    if (static_cast<int>(link->collision_array.size()) != counts.collisions)
      fail(ctx + ": urdfdom read " + std::to_string(link->collision_array.size()) + " of its " + std::to_string(counts.collisions) +
           " <collision> elements; expected all");
    if (static_cast<int>(link->visual_array.size()) != counts.visuals)
      fail(ctx + ": urdfdom read " + std::to_string(link->visual_array.size()) + " of its " + std::to_string(counts.visuals) +
           " <visual> elements; expected all");
    if (static_cast<bool>(link->inertial) != counts.inertial) fail(ctx + ": urdfdom did not read its <inertial>; expected it read");
    out.link_lines[name] = counts.line;
  }
  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root || root->name != summary.root_link) fail(file + ": no root link; expected the link that is no joint's child");
  out.model = std::move(urdf_model);
  out.joint_lines = std::move(summary.joint_lines);
  out.root_link = std::move(summary.root_link);
  return out;
}

CheckedUrdf read_checked_urdf(const std::filesystem::path& path, const std::string& file) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found) fail(file + ": no such file; expected an existing URDF file");
  if (ec) fail(file + ": cannot be read (" + ec.message() + "); expected a readable URDF file");
  if (st.type() == std::filesystem::file_type::directory) fail(file + ": is a directory; expected a URDF file");
  if (st.type() != std::filesystem::file_type::regular) fail(file + ": is not a regular file; expected a URDF file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(file + ": cannot open it (" + std::strerror(errno) + "); expected a readable URDF file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(file + ": read error (" + std::strerror(errno) + ")");
  return parse_checked_urdf(s.str(), file);
}

}  // namespace telegrasp
