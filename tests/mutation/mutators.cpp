#include "mutation/mutators.hpp"

#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace telegrasp::test {
namespace {

using Rng = std::mt19937_64;

size_t pick(Rng& rng, size_t n) {
  if (n == 0) throw std::logic_error("pick from nothing");
  return std::uniform_int_distribution<size_t>(0, n - 1)(rng);
}
template <class T>
const T& pick_of(Rng& rng, const std::vector<T>& v) {
  return v[pick(rng, v.size())];
}

// Values that are not numbers a program may use, and values that are numbers it must handle.
const std::vector<std::string> kBadNumbers{"nan", "NaN", "inf", "-inf", "1e400", "-1e400", "abc", "1.5.2", "0x"};
const std::vector<std::string> kOddNumbers{"4.9e-324", "1e-310", "-0", "0", "1e300", "-1e300", "-1", "1e-9", "123456789"};

bool is_number(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && s.find_first_of("xXnNiI") == std::string::npos;
}

// Zero, a signed zero or a subnormal: numbers every reader must take as they are.
bool is_tiny(const std::string& s) { return s == "4.9e-324" || s == "1e-310" || s == "-0" || s == "0"; }

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    cur += c;
    if (c == '\n') lines.push_back(std::move(cur)), cur.clear();
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}
std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l;
  return s;
}
std::vector<std::string> split_on(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) out.push_back(cur), cur.clear();
    else cur += c;
  }
  out.push_back(cur);
  return out;
}
std::string join_on(const std::vector<std::string>& v, char sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? std::string(1, sep) : "") + v[i];
  return s;
}

// ---------------------------------------------------------------------------------------------------
// URDF
// ---------------------------------------------------------------------------------------------------

std::string print(tinyxml2::XMLDocument& doc) {
  tinyxml2::XMLPrinter p;
  doc.Print(&p);
  return p.CStr();
}

void parse_xml(tinyxml2::XMLDocument& doc, const std::string& text) {
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) throw std::runtime_error("mutation base: not XML");
}

struct XmlNode {
  tinyxml2::XMLElement* e;
  std::string path;
  bool used;  // read by the loader: a joint's origin/axis/limit/mimic/parent/child, a link's collision or inertial
};

std::vector<XmlNode> elements(tinyxml2::XMLDocument& doc) {
  std::vector<XmlNode> out;
  std::function<void(tinyxml2::XMLElement*, const std::string&, bool, int)> walk = [&](tinyxml2::XMLElement* e, const std::string& path,
                                                                                       bool used, int depth) {
    std::map<std::string, int> seen;
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      std::string p = path + "/" + n;
      if (const char* name = c->Attribute("name")) p += "[" + std::string(name) + "]";
      else p += "[" + std::to_string(seen[n]) + "]";
      ++seen[n];
      bool u = used;
      if (depth == 0) u = false;
      if (depth == 1) {
        const std::string top = e->Name();
        u = (top == "joint" && (n == "origin" || n == "axis" || n == "limit" || n == "mimic" || n == "parent" || n == "child")) ||
            (top == "link" && (n == "collision" || n == "inertial"));
      }
      out.push_back({c, p, u || (depth == 0 && (n == "link" || n == "joint"))});
      walk(c, p, u, depth + 1);
    }
  };
  walk(doc.RootElement(), "robot", false, 0);
  return out;
}

// Attributes without which the element cannot be read (urdfdom and the loader require them).
bool required_attribute(const std::string& element, const std::string& attr) {
  static const std::multimap<std::string, std::string> req{
      {"link", "name"},     {"joint", "name"},      {"joint", "type"},      {"parent", "link"},   {"child", "link"},  {"box", "size"},
      {"sphere", "radius"}, {"cylinder", "radius"}, {"cylinder", "length"}, {"mesh", "filename"}, {"mass", "value"},  {"inertia", "ixx"},
      {"inertia", "ixy"},   {"inertia", "ixz"},     {"inertia", "iyy"},     {"inertia", "iyz"},   {"inertia", "izz"}, {"mimic", "joint"}};
  const auto [b, e] = req.equal_range(element);
  for (auto it = b; it != e; ++it)
    if (it->second == attr) return true;
  return false;
}

struct Tree {
  std::map<std::string, std::string> parent_of;  // child link → parent link
  std::vector<std::string> links;
  std::string root;
};
Tree tree_of(tinyxml2::XMLDocument& doc) {
  Tree t;
  for (auto* l = doc.RootElement()->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
    t.links.emplace_back(l->Attribute("name"));
  for (auto* j = doc.RootElement()->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
    t.parent_of[j->FirstChildElement("child")->Attribute("link")] = j->FirstChildElement("parent")->Attribute("link");
  for (const auto& l : t.links)
    if (!t.parent_of.count(l)) t.root = l;
  return t;
}

tinyxml2::XMLElement* add_joint(tinyxml2::XMLDocument& doc, const std::string& name, const std::string& parent, const std::string& child) {
  auto* j = doc.NewElement("joint");
  j->SetAttribute("name", name.c_str());
  j->SetAttribute("type", "fixed");
  auto* p = doc.NewElement("parent");
  p->SetAttribute("link", parent.c_str());
  auto* c = doc.NewElement("child");
  c->SetAttribute("link", child.c_str());
  j->InsertEndChild(p);
  j->InsertEndChild(c);
  doc.RootElement()->InsertEndChild(j);
  return j;
}

Mutant urdf_mutant(const std::string& base, Rng& rng) {
  tinyxml2::XMLDocument doc;
  parse_xml(doc, base);
  auto nodes = elements(doc);
  Mutant m;
  m.allowed = kUsedOrRejected;
  const int kind = static_cast<int>(pick(rng, 16));
  auto numeric_attrs = [&](bool multi_only) {
    std::vector<std::pair<XmlNode, const tinyxml2::XMLAttribute*>> out;
    for (const auto& n : nodes)
      for (auto* a = n.e->FirstAttribute(); a; a = a->Next()) {
        const auto toks = split_on(a->Value(), ' ');
        bool all = !toks.empty();
        for (const auto& t : toks) all = all && is_number(t);
        if (all && (!multi_only || toks.size() > 1)) out.emplace_back(n, a);
      }
    return out;
  };
  switch (kind) {
    case 0:
    case 1:
    case 2: {  // a number made not a number
      const auto [n, a] = pick_of(rng, numeric_attrs(false));
      auto toks = split_on(a->Value(), ' ');
      const size_t i = pick(rng, toks.size());
      toks[i] = pick_of(rng, kBadNumbers);
      m.name = n.path + "@" + a->Name() + " token " + std::to_string(i) + " -> " + toks[i];
      n.e->SetAttribute(a->Name(), join_on(toks, ' ').c_str());
      m.allowed = n.used ? kReject : kUsedOrRejected;
      break;
    }
    case 3:
    case 4: {  // a number made an odd but valid number
      const auto [n, a] = pick_of(rng, numeric_attrs(false));
      auto toks = split_on(a->Value(), ' ');
      const size_t i = pick(rng, toks.size());
      toks[i] = pick_of(rng, kOddNumbers);
      m.name = n.path + "@" + a->Name() + " token " + std::to_string(i) + " -> " + toks[i];
      // An origin's position and angles have no range: a subnormal or a signed zero there is a valid
      // number and must load (cause 11).
      if (n.used && std::string(n.e->Name()) == "origin" && is_tiny(toks[i])) m.allowed = {0};
      n.e->SetAttribute(a->Name(), join_on(toks, ' ').c_str());
      break;
    }
    case 5: {  // the wrong number of values
      const auto [n, a] = pick_of(rng, numeric_attrs(false));
      auto toks = split_on(a->Value(), ' ');
      if (toks.size() > 1 && pick(rng, 2) == 0) {
        toks.erase(toks.begin() + static_cast<std::ptrdiff_t>(pick(rng, toks.size())));
        m.name = n.path + "@" + a->Name() + " one value fewer";
      } else {
        toks.push_back("0.5");
        m.name = n.path + "@" + a->Name() + " one value more";
      }
      n.e->SetAttribute(a->Name(), join_on(toks, ' ').c_str());
      m.allowed = n.used ? kReject : kUsedOrRejected;
      break;
    }
    case 6: {  // an attribute removed or emptied
      std::vector<std::pair<XmlNode, std::string>> attrs;
      for (const auto& n : nodes)
        for (auto* a = n.e->FirstAttribute(); a; a = a->Next()) attrs.emplace_back(n, a->Name());
      const auto [n, a] = pick_of(rng, attrs);
      const bool empty = pick(rng, 2) == 0;
      m.name = n.path + "@" + a + (empty ? " emptied" : " removed");
      const bool required = required_attribute(n.e->Name(), a);
      if (empty) n.e->SetAttribute(a.c_str(), "");
      else n.e->DeleteAttribute(a.c_str());
      m.allowed = (n.used && required) ? kReject : kUsedOrRejected;
      break;
    }
    case 7: {  // an element removed
      const XmlNode& n = pick_of(rng, nodes);
      const std::string name = n.e->Name();
      const std::string parent = n.e->Parent()->ToElement()->Name();
      m.name = n.path + " removed";
      const bool only_geometry = parent == "geometry" && n.e->Parent()->FirstChildElement() == n.e->Parent()->LastChildElement();
      const bool must = (parent == "joint" && (name == "parent" || name == "child")) ||
                        (n.e->Parent() == doc.RootElement() && (name == "joint" || name == "link")) ||
                        (parent == "collision" && name == "geometry") || (n.used && only_geometry) ||
                        (parent == "inertial" && (name == "mass" || name == "inertia"));
      n.e->Parent()->DeleteChild(n.e);
      m.allowed = must ? kReject : kUsedOrRejected;
      break;
    }
    case 8: {  // an element duplicated
      const XmlNode& n = pick_of(rng, nodes);
      m.name = n.path + " duplicated";
      const bool top = n.e->Parent() == doc.RootElement();
      n.e->Parent()->InsertAfterChild(n.e, n.e->DeepClone(&doc));
      // Two links or joints of one name cannot both be meant.
      m.allowed = top && (std::string(n.e->Name()) == "link" || std::string(n.e->Name()) == "joint") ? kReject : kUsedOrRejected;
      break;
    }
    case 9: {  // siblings reordered: the same robot
      std::vector<tinyxml2::XMLElement*> parents{doc.RootElement()};
      for (const auto& n : nodes)
        if (n.e->FirstChildElement() && n.e->FirstChildElement()->NextSiblingElement()) parents.push_back(n.e);
      auto* p = pick_of(rng, parents);
      std::vector<tinyxml2::XMLElement*> kids;
      for (auto* c = p->FirstChildElement(); c; c = c->NextSiblingElement()) kids.push_back(c);
      const size_t i = pick(rng, kids.size() - 1);
      p->InsertAfterChild(kids[i + 1], kids[i]);  // moves kids[i] after kids[i+1]
      m.name = std::string("children ") + std::to_string(i) + "," + std::to_string(i + 1) + " of <" + p->Name() + "> swapped";
      m.neutral = true;
      break;
    }
    case 10: {  // a cycle: a joint makes an ancestor the child of its descendant
      const Tree t = tree_of(doc);
      std::vector<std::string> nonroot;
      for (const auto& l : t.links)
        if (l != t.root) nonroot.push_back(l);
      const std::string leaf = pick_of(rng, nonroot);
      std::vector<std::string> ancestors;
      for (std::string a = t.parent_of.at(leaf);; a = t.parent_of.at(a)) {
        ancestors.push_back(a);
        if (!t.parent_of.count(a)) break;
      }
      const std::string anc = pick_of(rng, ancestors);
      add_joint(doc, "mutation_cycle", leaf, anc);
      m.name = "cycle: joint " + leaf + " -> " + anc;
      m.allowed = kReject;
      break;
    }
    case 11: {  // a second parent for a link
      const Tree t = tree_of(doc);
      std::vector<std::string> nonroot;
      for (const auto& l : t.links)
        if (l != t.root) nonroot.push_back(l);
      const std::string child = pick_of(rng, nonroot);
      std::vector<std::string> others;
      for (const auto& l : t.links)
        if (l != child && l != t.parent_of.at(child)) others.push_back(l);
      const std::string other = pick_of(rng, others);
      add_joint(doc, "mutation_second_parent", other, child);
      m.name = "second parent: " + other + " -> " + child;
      m.allowed = kReject;
      break;
    }
    case 12: {  // a joint naming a link that does not exist, or itself
      std::vector<tinyxml2::XMLElement*> joints;
      for (auto* j = doc.RootElement()->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) joints.push_back(j);
      auto* j = pick_of(rng, joints);
      const int how = static_cast<int>(pick(rng, 3));
      if (how == 0) j->FirstChildElement("parent")->SetAttribute("link", "no_such_link");
      if (how == 1) j->FirstChildElement("child")->SetAttribute("link", "no_such_link");
      if (how == 2) j->FirstChildElement("child")->SetAttribute("link", j->FirstChildElement("parent")->Attribute("link"));
      m.name = std::string("joint ") + j->Attribute("name") +
               (how == 0   ? " parent dangling"
                : how == 1 ? " child dangling"
                           : " its own parent");
      m.allowed = kReject;
      break;
    }
    case 13: {  // an unknown joint type
      std::vector<tinyxml2::XMLElement*> joints;
      for (auto* j = doc.RootElement()->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) joints.push_back(j);
      auto* j = pick_of(rng, joints);
      j->SetAttribute("type", pick(rng, 2) ? "bogus" : "REVOLUTE");
      m.name = std::string("joint ") + j->Attribute("name") + " type " + j->Attribute("type");
      m.allowed = kReject;
      break;
    }
    case 14: {  // extension elements and attributes other tools use: ignored
      if (pick(rng, 2)) {
        auto* g = doc.NewElement("gazebo");
        g->SetAttribute("reference", tree_of(doc).root.c_str());
        g->InsertEndChild(doc.NewElement("selfCollide"));
        doc.RootElement()->InsertFirstChild(g);
        m.name = "a <gazebo> extension element";
      } else {
        const XmlNode& n = pick_of(rng, nodes);
        n.e->SetAttribute("mutation_extension", "1");
        m.name = n.path + " with an unknown attribute";
      }
      m.neutral = true;
      break;
    }
    default: {  // a very long or binary name where a reference belongs
      std::vector<tinyxml2::XMLElement*> refs;
      for (const auto& n : nodes)
        if (std::string(n.e->Name()) == "parent" || std::string(n.e->Name()) == "child") refs.push_back(n.e);
      auto* r = pick_of(rng, refs);
      const std::string v = pick(rng, 2) ? std::string(4000, 'x') : std::string("\x01\x02\xc3\x28 bad \x7f");
      r->SetAttribute("link", v.c_str());
      m.name = "a joint's <" + std::string(r->Name()) + "> names a " + (v.size() > 100 ? "4000-character" : "binary") + " link";
      m.allowed = kReject;
      break;
    }
  }
  m.text = print(doc);
  return m;
}

// ---------------------------------------------------------------------------------------------------
// YAML
// ---------------------------------------------------------------------------------------------------

std::string emit(const YAML::Node& n) {
  YAML::Emitter out;
  out << n;
  return std::string(out.c_str()) + "\n";
}

struct YamlPlace {
  YAML::Node node;    // the value
  YAML::Node parent;  // the map or sequence holding it (undefined for the root)
  std::string key;    // its key in a map parent
  size_t index = 0;   // its index in a sequence parent
  bool in_map = false;
  std::string path;
  long parent_index = -1;  // the parent's place
};

void collect(const YAML::Node& n, const YAML::Node& parent, const std::string& key, size_t index, bool in_map, const std::string& path,
             long parent_index, std::vector<YamlPlace>& out) {
  const long me = static_cast<long>(out.size());
  out.push_back({n, parent, key, index, in_map, path, parent_index});
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : "?";
      collect(it->second, n, k, 0, true, path + "." + k, me, out);
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) collect(n[i], n, "", i, false, path + "[" + std::to_string(i) + "]", me, out);
  }
}

void replace(YamlPlace& p, const YAML::Node& v) {
  if (p.in_map) p.parent[p.key] = v;
  else p.parent[p.index] = v;
}

Mutant yaml_mutant(const std::string& base, const std::set<int>& unknown_keys, Rng& rng) {
  YAML::Node root = YAML::Load(base);
  std::vector<YamlPlace> places;
  collect(root, YAML::Node(), "", 0, false, "", -1, places);
  std::vector<size_t> numeric, scalars, maps, seqs, bools, inner;
  for (size_t i = 0; i < places.size(); ++i) {
    const YAML::Node& n = places[i].node;
    if (i > 0) inner.push_back(i);
    if (n.IsScalar() && i > 0) {
      scalars.push_back(i);
      if (is_number(n.Scalar())) numeric.push_back(i);
      if (n.Scalar() == "true" || n.Scalar() == "false") bools.push_back(i);
    }
    if (n.IsMap()) maps.push_back(i);
    if (n.IsSequence() && n.size() > 0) seqs.push_back(i);
  }
  Mutant m;
  m.allowed = kUsedOrRejected;
  const int kind = static_cast<int>(pick(rng, 12));
  switch (kind) {
    case 0:
    case 1:
    case 2: {  // a number made not a number
      YamlPlace& p = places[pick_of(rng, numeric)];
      static const std::vector<std::string> bad{".nan", "nan", ".inf", "-.inf", "inf", "1e400", "abc", "1,5"};
      const std::string v = pick_of(rng, bad);
      replace(p, YAML::Node(v));
      m.name = p.path + " -> " + v;
      m.allowed = kReject;
      break;
    }
    case 3:
    case 4: {  // a number made an odd but valid number
      YamlPlace& p = places[pick_of(rng, numeric)];
      const std::string v = pick_of(rng, kOddNumbers);
      replace(p, YAML::Node(v));
      m.name = p.path + " -> " + v;
      break;
    }
    case 5: {  // a scalar made a map or a sequence, or a boolean a word
      if (!bools.empty() && pick(rng, 3) == 0) {
        YamlPlace& p = places[pick_of(rng, bools)];
        replace(p, YAML::Node("maybe"));
        m.name = p.path + " -> maybe";
      } else {
        YamlPlace& p = places[pick_of(rng, scalars)];
        YAML::Node v;
        if (pick(rng, 2)) {
          v["mutation"] = 1;
          m.name = p.path + " -> a map";
        } else {
          v.push_back(1);
          v.push_back(2);
          m.name = p.path + " -> a sequence";
        }
        replace(p, v);
      }
      m.allowed = kReject;
      break;
    }
    case 6: {  // a map or sequence made a scalar, or one the other
      std::vector<size_t> containers;
      for (size_t i : inner)
        if (places[i].node.IsMap() || places[i].node.IsSequence()) containers.push_back(i);
      YamlPlace& p = places[pick_of(rng, containers)];
      const bool was_map = p.node.IsMap();
      if (pick(rng, 2)) {
        replace(p, YAML::Node("5"));
        m.name = p.path + " -> a scalar";
      } else if (was_map) {
        YAML::Node v;
        v.push_back(1);
        replace(p, v);
        m.name = p.path + " (a map) -> a sequence";
      } else {
        YAML::Node v;
        v["mutation"] = 1;
        replace(p, v);
        m.name = p.path + " (a sequence) -> a map";
      }
      m.allowed = kReject;
      break;
    }
    case 7: {  // a key removed, or a sequence element removed
      YamlPlace& p = places[pick_of(rng, inner)];
      if (p.in_map) {
        p.parent.remove(p.key);
      } else {
        YAML::Node seq(YAML::NodeType::Sequence);
        for (size_t i = 0; i < p.parent.size(); ++i)
          if (i != p.index) seq.push_back(p.parent[i]);
        if (p.parent_index <= 0) root = seq;
        else replace(places[static_cast<size_t>(p.parent_index)], seq);
      }
      m.name = p.path + " removed";
      break;
    }
    case 8: {  // an unknown key
      YamlPlace& p = places[pick_of(rng, maps)];
      p.node["mutation_unknown_key"] = 1;
      m.name = (p.path.empty() ? "the document" : p.path) + " with an unknown key";
      m.allowed = unknown_keys;
      break;
    }
    case 9: {  // a key given twice: with the same value it means the same; with another it is ambiguous
      std::vector<size_t> keyed;
      for (size_t i : inner)
        if (places[i].in_map) keyed.push_back(i);
      YamlPlace& p = places[pick_of(rng, keyed)];
      const bool same = pick(rng, 2) == 0;
      YAML::Node v = YAML::Clone(p.node);
      if (!same) v = YAML::Node(v.IsScalar() && is_number(v.Scalar()) ? "7" : "mutation");
      p.parent.force_insert(p.key, v);
      m.name = p.path + " given twice" + (same ? " (same value)" : " (another value)");
      m.allowed = same ? kUsedOrRejected : kReject;
      break;
    }
    case 10: {  // keys of a map reordered: the same document
      std::vector<size_t> multi;
      for (size_t i : maps)
        if (places[i].node.size() > 1) multi.push_back(i);
      YamlPlace& p = places[pick_of(rng, multi)];
      // Shuffle positions, not nodes: assigning a YAML::Node rebinds what it refers to (std::swap would
      // alias the tree's nodes).
      std::vector<std::pair<YAML::Node, YAML::Node>> items;
      for (auto it = p.node.begin(); it != p.node.end(); ++it) items.emplace_back(YAML::Clone(it->first), YAML::Clone(it->second));
      std::vector<size_t> order(items.size());
      for (size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::shuffle(order.begin(), order.end(), rng);
      YAML::Node fresh(YAML::NodeType::Map);
      for (size_t i : order) fresh.force_insert(items[i].first, items[i].second);
      if (&p == &places[0]) root = fresh;
      else replace(p, fresh);
      m.name = (p.path.empty() ? "the document" : p.path) + ": keys reordered";
      m.neutral = true;
      break;
    }
    default: {  // a key that is not a scalar
      YamlPlace& p = places[pick_of(rng, maps)];
      YAML::Node key;
      key.push_back("a");
      key.push_back("b");
      p.node.force_insert(key, 1);
      m.name = (p.path.empty() ? "the document" : p.path) + " with a sequence as a key";
      m.allowed = kReject;
      break;
    }
  }
  m.text = emit(root);
  return m;
}

// ---------------------------------------------------------------------------------------------------
// CSV
// ---------------------------------------------------------------------------------------------------

Mutant csv_mutant(const std::string& base, const CsvRules& rules, Rng& rng) {
  auto lines = split_lines(base);
  std::vector<std::vector<std::string>> rows;
  for (auto l : lines) {
    while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.pop_back();
    rows.push_back(split_on(l, ','));
  }
  const size_t cols = rows[0].size();
  const size_t nrows = rows.size();
  size_t tcol = 0;
  for (size_t c = 0; c < cols; ++c)
    if (rows[0][c] == rules.time_column) tcol = c;
  Mutant m;
  m.allowed = kUsedOrRejected;
  const size_t r = 1 + pick(rng, nrows - 1);
  const int kind = static_cast<int>(pick(rng, 13));
  switch (kind) {
    case 0:
    case 1:
    case 2: {  // a cell made not a number
      const size_t c = pick(rng, 4) == 0 ? tcol : pick(rng, cols);
      static const std::vector<std::string> bad{"nan", "inf", "-inf", "1e400", "abc", "", "1;2", "0x1p3", "--1"};
      const std::string v = pick_of(rng, bad);
      rows[r][c] = v;
      m.name = "line " + std::to_string(r + 1) + " column " + rows[0][c] + " -> '" + v + "'";
      m.allowed = (v == "nan" && rules.nan_is_dropped && c != tcol) ? kUsedOrRejected : kReject;
      break;
    }
    case 3: {  // a cell made an odd but valid number
      const size_t c = pick(rng, cols);
      rows[r][c] = pick_of(rng, kOddNumbers);
      m.name = "line " + std::to_string(r + 1) + " column " + rows[0][c] + " -> " + rows[r][c];
      if (rules.any_finite_value && c != tcol && is_tiny(rows[r][c])) m.allowed = {0};  // cause 11: a subnormal is a number
      break;
    }
    case 4: {  // a column deleted
      const size_t c = pick(rng, cols);
      m.name = "column " + rows[0][c] + " deleted";
      for (auto& row : rows)
        if (c < row.size()) row.erase(row.begin() + static_cast<std::ptrdiff_t>(c));
      break;
    }
    case 5: {  // a column duplicated: which one is meant?
      const size_t c = pick(rng, cols);
      m.name = "column " + rows[0][c] + " duplicated";
      for (auto& row : rows) row.push_back(row[c]);
      m.allowed = kReject;
      break;
    }
    case 6:
    case 7: {  // columns reordered: the same data
      const size_t a = pick(rng, cols), b = pick(rng, cols);
      for (auto& row : rows) std::swap(row[a], row[b]);
      m.name = "columns " + rows[0][a] + " and " + rows[0][b] + " swapped";
      m.neutral = true;
      break;
    }
    case 8: {  // a row too short or too long
      if (pick(rng, 2)) {
        rows[r].pop_back();
        m.name = "line " + std::to_string(r + 1) + " one cell short";
      } else {
        rows[r].push_back("0");
        m.name = "line " + std::to_string(r + 1) + " one cell long";
      }
      m.allowed = kReject;
      break;
    }
    case 9: {  // two rows swapped: time goes back
      if (nrows < 3) return csv_mutant(base, rules, rng);
      const size_t a = 1 + pick(rng, nrows - 2);
      std::swap(rows[a], rows[a + 1]);
      m.name = "lines " + std::to_string(a + 1) + " and " + std::to_string(a + 2) + " swapped";
      m.allowed = rows[a][tcol] == rows[a + 1][tcol] ? kUsedOrRejected : kReject;
      break;
    }
    case 10: {  // a row repeated or deleted
      if (pick(rng, 2)) {
        rows.insert(rows.begin() + static_cast<std::ptrdiff_t>(r), rows[r]);
        m.name = "line " + std::to_string(r + 1) + " repeated";
      } else {
        rows.erase(rows.begin() + static_cast<std::ptrdiff_t>(r));
        m.name = "line " + std::to_string(r + 1) + " deleted";
      }
      break;
    }
    case 11: {  // an unknown column
      for (size_t i = 0; i < rows.size(); ++i) rows[i].push_back(i == 0 ? "mutation_extra" : "0.25");
      m.name = "an unknown column";
      m.allowed = rules.unknown_column;
      break;
    }
    default: {  // only the header
      rows.resize(1);
      m.name = "no data rows";
      break;
    }
  }
  std::string text;
  for (const auto& row : rows) text += join_on(row, ',') + "\n";
  m.text = text;
  return m;
}

// ---------------------------------------------------------------------------------------------------
// Session log
// ---------------------------------------------------------------------------------------------------

struct LogLine {
  std::string json_text;
  nlohmann::json j;
};

std::vector<LogLine> parse_log(const std::string& log) {
  std::vector<LogLine> out;
  for (auto l : split_lines(log)) {
    if (l.empty() || l.back() != '\n' || l.size() < 10) throw std::runtime_error("mutation base: a torn session log");
    l.pop_back();
    out.push_back({l.substr(9), nlohmann::json::parse(l.substr(9))});
  }
  return out;
}

// A record's text with its fields in reverse order (JSON objects are unordered).
std::string reversed_fields(const nlohmann::json& j) {
  std::vector<std::string> items;
  for (auto it = j.begin(); it != j.end(); ++it) items.push_back(nlohmann::json(it.key()).dump() + ":" + it.value().dump());
  std::reverse(items.begin(), items.end());
  return "{" + join_on(items, ',') + "}";
}

Mutant log_mutant(const std::string& base, Rng& rng) {
  std::vector<LogLine> recs = parse_log(base);
  std::vector<size_t> ticks;
  for (size_t i = 1; i + 1 < recs.size(); ++i)
    if (recs[i].j.value("k", "") == "tick") ticks.push_back(i);
  Mutant m;
  m.allowed = {0, 2, 3};
  std::optional<std::string> raw;  // a mutant made on the bytes
  const int kind = static_cast<int>(pick(rng, 14));
  auto rewrite = [&](size_t i) { recs[i].json_text = recs[i].j.dump(); };
  switch (kind) {
    case 0: {  // a bit flipped in a middle record, the CRC not updated: corruption
      auto lines = split_lines(base);
      const size_t i = 1 + pick(rng, lines.size() - 2);
      const size_t b = pick(rng, lines[i].size() - 1);  // not the newline
      lines[i][b] = static_cast<char>(lines[i][b] ^ (1 << pick(rng, 8)));
      raw = join_lines(lines);
      m.name = "line " + std::to_string(i + 1) + " byte " + std::to_string(b) + " bit-flipped";
      m.allowed = kReject;
      break;
    }
    case 1: {  // a torn end: every earlier record is read
      const size_t header_end = base.find('\n') + 1;
      const size_t at = 1 + pick(rng, base.size() - 1);
      raw = base.substr(0, at);
      m.name = "truncated at byte " + std::to_string(at);
      m.allowed = at < header_end ? kReject : std::set<int>{0, 3};
      break;
    }
    case 2: {  // a required field removed
      const size_t i = pick_of(rng, ticks);
      const std::string f = pick(rng, 2) ? "t" : "a";
      recs[i].j.erase(f);
      rewrite(i);
      m.name = "line " + std::to_string(i + 1) + " tick without " + f;
      m.allowed = kReject;
      break;
    }
    case 3: {  // a field of the wrong type
      const size_t i = pick_of(rng, ticks);
      const std::string f = pick(rng, 2) ? "t" : "a";
      recs[i].j[f] = "mutation";
      rewrite(i);
      m.name = "line " + std::to_string(i + 1) + " tick." + f + " a string";
      m.allowed = kReject;
      break;
    }
    case 4: {  // a non-finite command (null reads as NaN): never clean
      const size_t i = pick_of(rng, ticks);
      recs[i].j["a"][pick(rng, recs[i].j["a"].size())] = nullptr;
      rewrite(i);
      m.name = "line " + std::to_string(i + 1) + " tick.a with a null";
      m.allowed = {2, 3};
      break;
    }
    case 5: {  // a command far outside the limits: never clean
      const size_t i = pick_of(rng, ticks);
      recs[i].j["a"][pick(rng, recs[i].j["a"].size())] = pick(rng, 2) ? 1e300 : -1e300;
      rewrite(i);
      m.name = "line " + std::to_string(i + 1) + " tick.a at 1e300";
      m.allowed = {2, 3};
      break;
    }
    case 6: {  // a tick record duplicated: the validator must see it
      const size_t i = pick_of(rng, ticks);
      recs.insert(recs.begin() + static_cast<std::ptrdiff_t>(i), recs[i]);
      m.name = "line " + std::to_string(i + 1) + " (a tick) duplicated";
      m.allowed = {2, 3};
      break;
    }
    case 7: {  // two ticks swapped: time goes back
      const size_t a = ticks[pick(rng, ticks.size() - 1)];
      size_t b = a + 1;
      while (b < recs.size() && recs[b].j.value("k", "") != "tick") ++b;
      if (b + 1 >= recs.size()) return log_mutant(base, rng);
      std::swap(recs[a], recs[b]);
      m.name = "ticks on lines " + std::to_string(a + 1) + " and " + std::to_string(b + 1) + " swapped";
      m.allowed = {2, 3};
      break;
    }
    case 8: {  // a middle record deleted
      const size_t i = 1 + pick(rng, recs.size() - 2);
      recs.erase(recs.begin() + static_cast<std::ptrdiff_t>(i));
      m.name = "line " + std::to_string(i + 1) + " deleted";
      m.allowed = {0, 3};
      break;
    }
    case 9: {  // an unknown field: ignored
      const size_t i = pick(rng, recs.size());
      recs[i].j["mutation_unknown_field"] = 1;
      rewrite(i);
      m.name = "line " + std::to_string(i + 1) + " with an unknown field";
      m.neutral = true;
      break;
    }
    case 10: {  // a record of an unknown kind: ignored
      const size_t i = 1 + pick(rng, recs.size() - 1);
      nlohmann::json j = {{"k", "mutation_kind"}, {"t", recs[i].j.value("t", 0.0)}};
      recs.insert(recs.begin() + static_cast<std::ptrdiff_t>(i), LogLine{j.dump(), j});
      m.name = "a record of an unknown kind before line " + std::to_string(i + 1);
      m.neutral = true;
      break;
    }
    case 11: {  // fields reordered: the same record
      const size_t i = pick(rng, recs.size());
      recs[i].json_text = reversed_fields(recs[i].j);
      m.name = "line " + std::to_string(i + 1) + " fields reversed";
      m.neutral = true;
      break;
    }
    case 12: {  // the header names what does not exist
      const int how = static_cast<int>(pick(rng, 3));
      if (how == 0) recs[0].j["hand"] = "no_such_hand";
      if (how == 1) recs[0].j["format"] = "telegrasp-session/99";
      if (how == 2) recs[0].j["hand"] = std::string(3000, 'h');
      rewrite(0);
      m.name = how == 0 ? "header.hand unknown" : how == 1 ? "header.format unknown" : "header.hand 3000 characters";
      m.allowed = kReject;
      break;
    }
    default: {  // a tick's time made null or negative
      const size_t i = pick_of(rng, ticks);
      const bool null = pick(rng, 2);
      if (null) recs[i].j["t"] = nullptr;
      else recs[i].j["t"] = -5.0;
      rewrite(i);
      m.name = "line " + std::to_string(i + 1) + (null ? " tick.t null" : " tick.t negative");
      m.allowed = null ? kReject : std::set<int>{2, 3};
      break;
    }
  }
  if (raw) {
    m.text = *raw;
  } else {
    for (const auto& r : recs) m.text += session_log_line(r.json_text);
  }
  return m;
}

}  // namespace

std::string session_log_line(const std::string& json_text) {
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, reinterpret_cast<const Bytef*>(json_text.data()), static_cast<uInt>(json_text.size()));
  char hex[16];
  std::snprintf(hex, sizeof hex, "%08lx", static_cast<unsigned long>(crc & 0xffffffffUL));
  return std::string(hex) + " " + json_text + "\n";
}

std::vector<Mutant> text_mutants(const std::string& base, const TextRules& rules, Rng& rng, int count) {
  std::vector<Mutant> out;
  auto crlf = [](const std::string& s) {
    std::string o;
    for (char c : s) {
      if (c == '\n') o += '\r';
      o += c;
    }
    return o;
  };
  const std::string bom = "\xEF\xBB\xBF";
  out.push_back({"a UTF-8 byte order mark", bom + base, rules.bom_neutral ? std::set<int>{} : rules.damaged, rules.bom_neutral});
  out.push_back({"CRLF line ends", crlf(base), rules.crlf_neutral ? std::set<int>{} : rules.damaged, rules.crlf_neutral});
  out.push_back({"BOM and CRLF", bom + crlf(base), rules.bom_neutral && rules.crlf_neutral ? std::set<int>{} : rules.damaged,
                 rules.bom_neutral && rules.crlf_neutral});
  out.push_back({"empty", "", rules.empty, false});
  out.push_back({"one newline", "\n", rules.empty, false});
  const auto lines = split_lines(base);
  while (static_cast<int>(out.size()) < count) {
    Mutant m;
    m.allowed = rules.damaged;
    std::string t = base;
    switch (pick(rng, 7)) {
      case 0: {
        const size_t at = pick(rng, t.size());
        t.resize(at);
        m.name = "truncated at byte " + std::to_string(at);
        break;
      }
      case 1: {
        const size_t at = pick(rng, t.size());
        const int bit = static_cast<int>(pick(rng, 8));
        t[at] = static_cast<char>(t[at] ^ (1 << bit));
        m.name = "byte " + std::to_string(at) + " bit " + std::to_string(bit) + " flipped";
        break;
      }
      case 2: {
        const size_t at = pick(rng, t.size());
        std::string junk;
        const size_t n = 1 + pick(rng, 16);
        for (size_t i = 0; i < n; ++i) junk += static_cast<char>(pick(rng, 256));
        t.insert(at, junk);
        m.name = std::to_string(n) + " random bytes at " + std::to_string(at);
        break;
      }
      case 3: {
        const size_t at = pick(rng, t.size());
        t.insert(at, std::string(1 + pick(rng, 4), '\0'));
        m.name = "NUL bytes at " + std::to_string(at);
        break;
      }
      case 4: {
        auto l = lines;
        const size_t i = pick(rng, l.size());
        l.erase(l.begin() + static_cast<std::ptrdiff_t>(i));
        t = join_lines(l);
        m.name = "line " + std::to_string(i + 1) + " deleted";
        break;
      }
      case 5: {
        auto l = lines;
        const size_t i = pick(rng, l.size());
        l.insert(l.begin() + static_cast<std::ptrdiff_t>(i), l[i]);
        t = join_lines(l);
        m.name = "line " + std::to_string(i + 1) + " repeated";
        break;
      }
      default: {
        auto l = lines;
        if (l.size() < 2) continue;
        const size_t i = pick(rng, l.size() - 1);
        std::swap(l[i], l[i + 1]);
        t = join_lines(l);
        m.name = "lines " + std::to_string(i + 1) + " and " + std::to_string(i + 2) + " swapped";
        break;
      }
    }
    m.text = std::move(t);
    out.push_back(std::move(m));
  }
  return out;
}

std::string xml_base(const std::string& urdf) {
  tinyxml2::XMLDocument doc;
  parse_xml(doc, urdf);
  return print(doc);
}

std::vector<Mutant> urdf_mutants(const std::string& urdf, Rng& rng, int count) {
  const std::string base = xml_base(urdf);
  std::vector<Mutant> out;
  while (static_cast<int>(out.size()) < count) out.push_back(urdf_mutant(base, rng));
  return out;
}

std::string yaml_base(const std::string& yaml) { return emit(YAML::Load(yaml)); }

std::vector<Mutant> yaml_mutants(const std::string& yaml, const std::set<int>& unknown_keys, Rng& rng, int count) {
  const std::string base = yaml_base(yaml);
  std::vector<Mutant> out;
  while (static_cast<int>(out.size()) < count) out.push_back(yaml_mutant(base, unknown_keys, rng));
  return out;
}

std::vector<Mutant> csv_mutants(const std::string& csv, const CsvRules& rules, Rng& rng, int count) {
  std::vector<Mutant> out;
  while (static_cast<int>(out.size()) < count) out.push_back(csv_mutant(csv, rules, rng));
  return out;
}

std::vector<Mutant> session_log_mutants(const std::string& log, Rng& rng, int count) {
  std::vector<Mutant> out;
  while (static_cast<int>(out.size()) < count) out.push_back(log_mutant(log, rng));
  return out;
}

}  // namespace telegrasp::test
