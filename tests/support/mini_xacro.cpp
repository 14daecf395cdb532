// mini_xacro: subset xacro expander for tests. See mini_xacro.hpp for the
// supported subset; everything outside it throws rather than guessing.
#include "mini_xacro.hpp"

#include <tinyxml2.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace telegrasp::test {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

[[noreturn]] void fail(const std::string& file, const std::string& construct, const std::string& what) {
  throw std::runtime_error("mini_xacro: " + file + ": " + construct + ": " + what);
}

// Thrown inside expression evaluation; rethrown with file/construct context.
struct ExprError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Shortest round-trip text, fixed notation for "normal" magnitudes (like Python repr).
std::string format_number(double v) {
  char buf[64];
  auto sci = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  const std::string_view s(buf, static_cast<size_t>(sci.ptr - buf));
  const size_t epos = s.find('e');
  const int exp = epos == std::string_view::npos ? 0 : std::atoi(std::string(s.substr(epos + 1)).c_str());
  if (exp >= -4 && exp < 16) sci = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  return std::string(buf, sci.ptr);
}

std::optional<double> parse_number(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

struct Value {
  std::string text;           // what gets written into the output
  std::optional<double> num;  // set when the value is numeric
};

Value number(double v) { return {format_number(v), v}; }
Value boolean(bool b) { return {b ? "True" : "False", b ? 1.0 : 0.0}; }

struct Env;
struct Block {
  const XMLElement* elem;  // the element passed to the macro call
  bool contents_only;      // "**name": insert the element's children
  Env* env;                // scope of the call site that supplied it
};

// One lexical scope: the file-level scope or one macro invocation.
struct Env {
  Env* parent = nullptr;
  std::string file;  // for error messages
  std::string dir;   // for relative includes
  std::map<std::string, std::string> props;
  std::map<std::string, Block> blocks;

  const std::string* find_prop(const std::string& n) const {
    for (const Env* e = this; e; e = e->parent)
      if (auto it = e->props.find(n); it != e->props.end()) return &it->second;
    return nullptr;
  }
  const Block* find_block(const std::string& n) const {
    for (const Env* e = this; e; e = e->parent)
      if (auto it = e->blocks.find(n); it != e->blocks.end()) return &it->second;
    return nullptr;
  }
};

// Recursive-descent evaluator for the ${...} expression subset.
class ExprParser {
 public:
  ExprParser(std::string_view s, const Env& env) : s_(s), env_(env) {}
  Value parse() {
    Value v = comparison();
    if (ws(), p_ != s_.size()) throw ExprError("unexpected '" + std::string(s_.substr(p_)) + "'");
    return v;
  }

 private:
  std::string_view s_;
  size_t p_ = 0;
  const Env& env_;

  void ws() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  bool eat(std::string_view tok) {
    ws();
    if (s_.substr(p_, tok.size()) != tok) return false;
    p_ += tok.size();
    return true;
  }
  static double need_num(const Value& v) {
    if (!v.num) throw ExprError("non-numeric operand '" + v.text + "'");
    return *v.num;
  }
  Value comparison() {
    const Value a = additive();
    for (std::string_view op : {"==", "!=", "<=", ">=", "<", ">"}) {
      if (!eat(op)) continue;
      const Value b = additive();
      const bool eq_op = op == "==" || op == "!=";
      if (a.num.has_value() != b.num.has_value() && !eq_op) throw ExprError("cannot order string and number");
      const int c = a.num.has_value() != b.num.has_value() ? 1
                    : a.num                                ? (*a.num < *b.num   ? -1
                                                              : *a.num > *b.num ? 1
                                                                                : 0)
                                                           : a.text.compare(b.text);
      return boolean(op == "==" ? c == 0 : op == "!=" ? c != 0 : op == "<=" ? c <= 0 : op == ">=" ? c >= 0 : op == "<" ? c < 0 : c > 0);
    }
    return a;
  }
  Value additive() {
    for (Value a = term();;) {
      if (eat("+")) {
        const Value b = term();  // string + string concatenates, as in Python
        a = (!a.num && !b.num) ? Value{a.text + b.text, std::nullopt} : number(need_num(a) + need_num(b));
      } else if (eat("-")) {
        a = number(need_num(a) - need_num(term()));
      } else {
        return a;
      }
    }
  }
  Value term() {
    for (Value a = unary();;) {
      if (eat("**")) throw ExprError("'**' is not supported");
      if (eat("*")) {
        a = number(need_num(a) * need_num(unary()));
      } else if (eat("/")) {
        const double d = need_num(unary());
        if (d == 0.0) throw ExprError("division by zero");
        a = number(need_num(a) / d);
      } else {
        return a;
      }
    }
  }
  Value unary() {
    if (eat("-")) return number(-need_num(unary()));
    if (eat("+")) return number(need_num(unary()));
    return primary();
  }
  Value primary() {
    ws();
    if (p_ >= s_.size()) throw ExprError("unexpected end of expression");
    const char c = s_[p_];
    if (eat("(")) {
      Value v = comparison();
      if (!eat(")")) throw ExprError("missing ')'");
      return v;
    }
    if (c == '\'' || c == '"') {
      const size_t end = s_.find(c, p_ + 1);
      if (end == std::string_view::npos) throw ExprError("unterminated string literal");
      Value v{std::string(s_.substr(p_ + 1, end - p_ - 1)), std::nullopt};
      p_ = end + 1;
      return v;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      double v = 0.0;
      auto [ptr, ec] = std::from_chars(s_.data() + p_, s_.data() + s_.size(), v);
      if (ec != std::errc()) throw ExprError("bad number");
      return p_ = static_cast<size_t>(ptr - s_.data()), number(v);
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const size_t start = p_;
      while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_')) ++p_;
      const std::string name(s_.substr(start, p_ - start));
      ws();
      if (p_ < s_.size() && (s_[p_] == '(' || s_[p_] == '.'))
        throw ExprError("function calls / attribute access ('" + name + s_[p_] + "') are not supported");
      if (const std::string* v = env_.find_prop(name)) return {*v, parse_number(*v)};
      if (name == "true" || name == "True") return boolean(true);
      if (name == "false" || name == "False") return boolean(false);
      if (name == "pi") return number(M_PI);
      throw ExprError("undefined name '" + name + "'");
    }
    throw ExprError(std::string("unexpected character '") + c + "'");
  }
};

struct Param {
  std::string name;
  int block = 0;  // 0: plain, 1: "*name", 2: "**name"
  std::optional<std::string> def;
};

struct Macro {
  std::vector<Param> params;
  const XMLElement* body;
  std::string file, dir;
};

std::vector<Param> parse_params(const std::string& spec, const std::string& file, const std::string& macro) {
  std::vector<std::string> tokens(1);  // whitespace-separated, quotes may protect spaces
  char quote = 0;
  for (const char c : spec) {
    if (quote ? c == quote : (c == '\'' || c == '"')) quote = quote ? 0 : c;
    if (quote || !std::isspace(static_cast<unsigned char>(c))) tokens.back() += c;
    else if (!tokens.back().empty()) tokens.emplace_back();
  }
  if (tokens.back().empty()) tokens.pop_back();
  std::vector<Param> out;
  for (const std::string& tok : tokens) {
    Param p;
    const size_t k = tok.find(":=");
    p.name = tok.substr(0, k);
    if (k != std::string::npos) {
      std::string d = tok.substr(k + 2);
      if (!d.empty() && d[0] == '^') fail(file, "xacro:macro " + macro, "'^' parameter forwarding unsupported");
      if (d.size() >= 2 && (d[0] == '\'' || d[0] == '"') && d.back() == d[0]) d = d.substr(1, d.size() - 2);
      p.def = d;
    }
    while (!p.name.empty() && p.name[0] == '*') p.name.erase(0, 1), ++p.block;
    if (p.name.empty() || p.block > 2 || (p.block && p.def) || p.name.find('=') != std::string::npos)
      fail(file, "xacro:macro " + macro, "unsupported parameter spec '" + tok + "'");
    out.push_back(std::move(p));
  }
  return out;
}

std::string read_file(const std::string& path, const std::string& from, const std::string& construct) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(from, construct, "cannot open '" + path + "'");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class Expander {
 public:
  explicit Expander(const XacroOptions& opts) : opts_(opts), args_(opts.args) {}

  std::string run(const std::string& xml, const std::string& file, const std::string& dir) {
    global_.file = file;
    global_.dir = dir;
    global_.props = opts_.args;
    const XMLElement& root = load(xml, file);
    out_.InsertEndChild(out_.NewDeclaration());
    expand_node(root, out_, global_);
    tinyxml2::XMLPrinter printer;
    out_.Print(&printer);
    return printer.CStr();
  }

 private:
  const XacroOptions& opts_;
  std::map<std::string, std::string> args_;
  std::map<std::string, Macro> macros_;
  std::vector<std::unique_ptr<XMLDocument>> docs_;  // keeps macro bodies alive
  XMLDocument out_;
  Env global_;
  int depth_ = 0;

  const XMLElement& load(const std::string& xml, const std::string& file) {
    auto doc = std::make_unique<XMLDocument>(true, tinyxml2::PRESERVE_WHITESPACE);
    if (doc->Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) fail(file, "XML parse", doc->ErrorStr());
    const XMLElement* root = doc->RootElement();
    if (!root || std::string_view(root->Name()) != "robot") fail(file, "root element", "expected <robot>");
    docs_.push_back(std::move(doc));
    return *root;
  }

  // Substitutes ${expr}, $(find pkg), $(arg name) and the $${ escape.
  std::string subst(const std::string& s, const Env& env, const std::string& construct) {
    std::string out;
    size_t i = 0;
    while (i < s.size()) {
      if (s.compare(i, 3, "$${") == 0) {
        out += "${";
        i += 3;
      } else if (s.compare(i, 2, "${") == 0) {
        size_t j = i + 2;
        for (char q = 0; j < s.size() && (q || s[j] != '}'); ++j)
          if (q ? s[j] == q : (s[j] == '\'' || s[j] == '"')) q = q ? 0 : s[j];
        if (j >= s.size()) fail(env.file, construct, "unterminated ${ in '" + s + "'");
        const std::string_view expr = std::string_view(s).substr(i + 2, j - i - 2);
        try {
          out += ExprParser(expr, env).parse().text;
        } catch (const ExprError& err) {
          fail(env.file, construct, "${" + std::string(expr) + "}: " + err.what());
        }
        i = j + 1;
      } else if (s.compare(i, 2, "$(") == 0) {
        const size_t j = s.find(')', i);
        if (j == std::string::npos) fail(env.file, construct, "unterminated $( in '" + s + "'");
        std::istringstream inner(s.substr(i + 2, j - i - 2));
        std::string cmd, name, extra;
        inner >> cmd >> name >> extra;
        const auto& table = cmd == "find" ? opts_.packages : args_;
        auto it = table.find(name);
        if ((cmd != "find" && cmd != "arg") || !extra.empty())
          fail(env.file, construct, "unsupported substitution '" + s.substr(i, j - i + 1) + "'");
        if (it == table.end()) fail(env.file, construct, "unknown " + cmd + " '" + name + "'");
        out += it->second;
        i = j + 1;
      } else {
        out += s[i++];
      }
    }
    return out;
  }

  void expand_children(const XMLNode& src, XMLNode& dst, Env& env) {
    for (const XMLNode* n = src.FirstChild(); n; n = n->NextSibling()) expand_node(*n, dst, env);
  }

  void expand_node(const XMLNode& n, XMLNode& dst, Env& env) {
    if (const auto* t = n.ToText()) {
      auto* nt = out_.NewText(subst(t->Value(), env, "element text").c_str());
      nt->SetCData(t->CData());
      dst.InsertEndChild(nt);
      return;
    }
    const XMLElement* e = n.ToElement();
    if (!e) return;  // comments, declarations and unknown nodes are dropped
    const std::string name = e->Name();
    if (name.starts_with("xacro:")) return directive(*e, name.substr(6), dst, env);
    XMLElement* ne = out_.NewElement(e->Name());
    for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
      if (std::string_view(a->Name()) == "xmlns:xacro") continue;
      ne->SetAttribute(a->Name(), subst(a->Value(), env, "<" + name + " " + a->Name() + ">").c_str());
    }
    dst.InsertEndChild(ne);
    expand_children(*e, *ne, env);
  }

  std::string attr(const XMLElement& e, const char* a, const Env& env) {
    const char* v = e.Attribute(a);
    if (!v) fail(env.file, std::string("<") + e.Name() + ">", std::string("missing attribute '") + a + "'");
    return v;
  }

  void directive(const XMLElement& e, const std::string& tag, XMLNode& dst, Env& env) {
    const std::string construct = "<xacro:" + tag + ">";
    if (tag == "include") {
      fs::path path = subst(attr(e, "filename", env), env, construct);
      if (path.is_relative()) path = fs::path(env.dir) / path;
      if (++depth_ > 64) fail(env.file, construct, "include nesting too deep");
      const XMLElement& root = load(read_file(path.string(), env.file, construct), path.string());
      // Included files share the includer's scope; only file/dir change.
      std::string saved_file = std::exchange(env.file, path.string());
      std::string saved_dir = std::exchange(env.dir, path.parent_path().string());
      expand_children(root, dst, env);
      env.file = std::move(saved_file), env.dir = std::move(saved_dir), --depth_;
    } else if (tag == "property") {
      const std::string name = attr(e, "name", env);
      const char* scope = e.Attribute("scope");
      Env* target = !scope                                              ? &env
                    : std::string_view(scope) == "global"               ? &global_
                    : std::string_view(scope) == "parent" && env.parent ? env.parent
                                                                        : nullptr;
      if (!target) fail(env.file, construct, "unsupported scope for '" + name + "'");
      if (const char* v = e.Attribute("value")) {
        target->props[name] = subst(v, env, construct + " " + name);
      } else if (const char* d = e.Attribute("default")) {
        if (!env.find_prop(name)) target->props[name] = subst(d, env, construct + " " + name);
      } else {
        fail(env.file, construct, "block properties are unsupported ('" + name + "')");
      }
    } else if (tag == "arg") {
      const std::string name = attr(e, "name", env);
      if (const char* d = e.Attribute("default"); d && !args_.count(name)) args_[name] = subst(d, env, construct);
    } else if (tag == "macro") {
      const std::string name = attr(e, "name", env);
      const char* params = e.Attribute("params");
      macros_[name] = Macro{parse_params(params ? params : "", env.file, name), &e, env.file, env.dir};
    } else if (tag == "if" || tag == "unless") {
      const std::string v = subst(attr(e, "value", env), env, construct);
      bool b = false;
      if (v == "true" || v == "True" || v == "false" || v == "False") b = v[0] == 't' || v[0] == 'T';
      else if (auto num = parse_number(v)) b = *num != 0.0;
      else fail(env.file, construct, "value '" + v + "' is not a boolean");
      if (b == (tag == "if")) expand_children(e, dst, env);
    } else if (tag == "insert_block") {
      const std::string name = attr(e, "name", env);
      const Block* b = env.find_block(name);
      if (!b) fail(env.file, construct, "no block parameter '" + name + "' in scope");
      if (b->contents_only) expand_children(*b->elem, dst, *b->env);
      else expand_node(*b->elem, dst, *b->env);
    } else if (auto it = macros_.find(tag); it != macros_.end()) {
      call_macro(e, tag, Macro(it->second), dst, env);  // copy: body may redefine it
    } else {
      fail(env.file, construct, "unknown macro or unsupported xacro construct");
    }
  }

  void call_macro(const XMLElement& e, const std::string& name, const Macro& m, XMLNode& dst, Env& env) {
    const std::string construct = "<xacro:" + name + "> call";
    if (++depth_ > 64) fail(env.file, construct, "macro recursion too deep");
    Env local{&env, m.file, m.dir, {}, {}};
    const XMLElement* next_block = e.FirstChildElement();
    std::set<std::string> plain;
    for (const Param& p : m.params) {
      if (p.block) {
        if (!next_block) fail(env.file, construct, "missing block for parameter '" + p.name + "'");
        local.blocks[p.name] = Block{next_block, p.block == 2, &env};
        next_block = next_block->NextSiblingElement();
        continue;
      }
      plain.insert(p.name);
      if (const char* v = e.Attribute(p.name.c_str())) local.props[p.name] = subst(v, env, construct + " " + p.name);
    }
    if (next_block) fail(env.file, construct, std::string("unused block <") + next_block->Name() + ">");
    for (const auto* a = e.FirstAttribute(); a; a = a->Next())
      if (!plain.count(a->Name())) fail(env.file, construct, std::string("unknown parameter '") + a->Name() + "'");
    // Defaults are evaluated after explicit arguments so they may refer to them.
    for (const Param& p : m.params) {
      if (p.block || local.props.count(p.name)) continue;
      if (!p.def) fail(env.file, construct, "missing parameter '" + p.name + "'");
      local.props[p.name] = subst(*p.def, local, construct + " default " + p.name);
    }
    expand_children(*m.body, dst, local);
    --depth_;
  }
};

}  // namespace

std::string expand_xacro_string(const std::string& xml, const std::string& base_dir, const XacroOptions& opts) {
  return Expander(opts).run(xml, "<string in " + base_dir + ">", base_dir);
}

std::string expand_xacro_file(const std::string& path, const XacroOptions& opts) {
  return Expander(opts).run(read_file(path, path, "expand_xacro_file"), path, fs::absolute(path).parent_path().string());
}

}  // namespace telegrasp::test
