#include "telegrasp/operator/operator_csv.hpp"

#include "telegrasp/util/output_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "telegrasp/util/excerpt.hpp"

namespace telegrasp {
namespace {

constexpr std::array<const char*, kNumGloveJoints> kGlove = {
    "thumb_cmc_abduction", "thumb_cmc_flexion", "thumb_mcp",  "thumb_ip",   "index_abduction", "index_mcp", "index_pip", "index_dip",
    "middle_abduction",    "middle_mcp",        "middle_pip", "middle_dip", "ring_abduction",  "ring_mcp",  "ring_pip",  "ring_dip",
    "little_abduction",    "little_mcp",        "little_pip", "little_dip"};

// Column kinds: 0 = t, 1..15 = finger f (1 + 3f + axis), 100 + j = glove joint j.
constexpr int kTime = 0;
int finger_column(int f, int axis) { return 1 + 3 * f + axis; }
std::string column_name(int f, int axis) {
  std::string s = operator_finger_name(f);
  s.push_back('_');
  s.push_back(static_cast<char>('x' + axis));
  return s;
}

}  // namespace

std::string csv_trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> csv_split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(csv_trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(csv_trim(cur));
  return out;
}

std::span<const char* const> glove_joint_names() { return kGlove; }

OperatorRecording read_operator_csv(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (std::filesystem::is_directory(path)) throw CsvError(file + ": is a directory, expected a CSV file");
  std::ifstream in(path);
  if (!in) throw CsvError(file + ": cannot open");
  std::string line;
  int line_no = 0;
  std::vector<int> kinds;
  std::map<std::string, int> seen;
  // Header: the first line that is neither blank nor a comment.
  while (std::getline(in, line)) {
    ++line_no;
    std::string t = csv_trim(line);
    if (line_no == 1 && t.rfind("\xEF\xBB\xBF", 0) == 0) t = csv_trim(t.substr(3));  // UTF-8 byte order mark
    if (t.empty() || t[0] == '#') continue;
    for (const std::string& name : csv_split_fields(t)) {
      int kind = -1;
      if (name == "t") kind = kTime;
      for (int f = 0; f < kNumOperatorFingers && kind < 0; ++f)
        for (int axis = 0; axis < 3; ++axis)
          if (name == column_name(f, axis)) kind = finger_column(f, axis);
      for (int j = 0; j < kNumGloveJoints && kind < 0; ++j)
        if (name == kGlove[static_cast<size_t>(j)]) kind = 100 + j;
      if (kind < 0)
        throw CsvError(file + ":" + std::to_string(line_no) + ": unknown column " + telegrasp::quoted(name) +
                       " (expected t, {thumb,index,middle,ring,pinky}_{x,y,z}, or human_hand joint names)");
      if (seen.count(name)) throw CsvError(file + ":" + std::to_string(line_no) + ": column " + telegrasp::quoted(name) + " appears twice");
      seen[name] = kind;
      kinds.push_back(kind);
    }
    break;
  }
  if (kinds.empty()) throw CsvError(file + ": empty file (expected a header line starting with t)");
  if (!seen.count("t")) throw CsvError(file + ":" + std::to_string(line_no) + ": no 't' column (time in s)");
  OperatorRecording rec;
  std::uint8_t fingers = 0;
  for (int f = 0; f < kNumOperatorFingers; ++f) {
    int axes = 0;
    for (int axis = 0; axis < 3; ++axis) axes += seen.count(column_name(f, axis)) ? 1 : 0;
    if (axes != 0 && axes != 3)
      throw CsvError(file + ":" + std::to_string(line_no) + ": fingertip '" + operator_finger_name(f) + "' needs all of _x, _y, _z");
    if (axes == 3) fingers = static_cast<std::uint8_t>(fingers | (1U << f));
  }
  rec.has_positions = (fingers & 0b111) == 0b111;
  if ((fingers & 0b111) != 0 && !rec.has_positions)
    throw CsvError(file + ":" + std::to_string(line_no) + ": thumb, index and middle fingertips are all required");
  for (int j = 0; j < kNumGloveJoints; ++j)
    if (seen.count(kGlove[static_cast<size_t>(j)])) rec.glove_columns.emplace_back(kGlove[static_cast<size_t>(j)]);
  rec.has_glove = rec.glove_columns.size() == kNumGloveJoints;
  if (!rec.glove_columns.empty() && !rec.has_glove) {
    std::string missing;
    for (int j = 0; j < kNumGloveJoints; ++j)
      if (!seen.count(kGlove[static_cast<size_t>(j)])) {
        if (!missing.empty()) missing += ',';
        missing += kGlove[static_cast<size_t>(j)];
      }
    throw CsvError(file + ":" + std::to_string(line_no) + ": glove columns must be all 20 human_hand joints (missing: " + missing + ")");
  }
  if (!rec.has_positions && !rec.has_glove) {
    std::string missing;
    for (int j = 0; j < kNumGloveJoints; ++j)
      if (!seen.count(kGlove[static_cast<size_t>(j)])) {
        if (!missing.empty()) missing += ',';
        missing += kGlove[static_cast<size_t>(j)];
      }
    throw CsvError(file + ":" + std::to_string(line_no) +
                   ": needs thumb/index/middle fingertip columns, or every glove joint (missing: " + missing + ")");
  }

  double last_t = -INFINITY;
  int last_line = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string tl = csv_trim(line);
    if (tl.empty() || tl[0] == '#') continue;
    const auto fields = csv_split_fields(tl);
    if (fields.size() != kinds.size())
      throw CsvError(file + ":" + std::to_string(line_no) + ": expected " + std::to_string(kinds.size()) +
                     " fields as in the header, got " + std::to_string(fields.size()));
    OperatorSample s;
    s.has_glove = rec.has_glove;
    for (size_t c = 0; c < fields.size(); ++c) {
      const std::string& text = fields[c];
      // Decimal numbers only (no hex); "nan" marks a dropped value.
      double v = 0.0;
      const char* first = text.data();
      const char* last = text.data() + text.size();
      if (!text.empty() && *first == '+') ++first;
      const auto [end, ec] = std::from_chars(first, last, v, std::chars_format::general);
      const bool is_nan = text == "nan" || text == "NaN" || text == "NAN";
      if (is_nan) v = NAN;
      if (!is_nan && (text.empty() || ec != std::errc() || end != last || std::isinf(v))) {
        std::string name;
        for (const auto& [n, k] : seen)
          if (k == kinds[c]) name = n;
        throw CsvError(file + ":" + std::to_string(line_no) + ": column '" + name + "': " + telegrasp::quoted(text) + " is not a number");
      }
      const int kind = kinds[c];
      if (kind == kTime) {
        s.t = v;
      } else if (kind >= 100) {
        s.glove_q[static_cast<size_t>(kind - 100)] = v;
      } else {
        const int f = (kind - 1) / 3, axis = (kind - 1) % 3;
        s.p_D[static_cast<size_t>(f)][axis] = v;
      }
    }
    if (!std::isfinite(s.t))
      throw CsvError(file + ":" + std::to_string(line_no) + ": time is not a finite number (column 't': expected s, increasing)");
    if (!(s.t > last_t)) {
      std::ostringstream m;
      m << file << ":" << line_no << ": time " << s.t << " s is not after " << last_t << " s (line " << last_line
        << "): column 't' must increase";
      throw CsvError(m.str());
    }
    last_t = s.t;
    last_line = line_no;
    s.fingers = fingers;
    rec.samples.push_back(s);
    rec.lines.push_back(line_no);
  }
  if (rec.samples.empty()) throw CsvError(file + ": no data rows after the header");
  return rec;
}

void write_operator_csv(const std::filesystem::path& path, std::span<const OperatorSample> samples, bool with_glove) {
  OutputFile file(path);  // written whole on commit(): a temporary file renamed into place, every write checked
  std::ostream& out = file.stream();
  const std::uint8_t fingers = samples.empty() ? 0b111 : samples[0].fingers;
  out << "t";
  for (int f = 0; f < kNumOperatorFingers; ++f)
    if ((fingers >> f) & 1U)
      for (char axis : {'x', 'y', 'z'}) out << ',' << operator_finger_name(f) << '_' << axis;
  if (with_glove)
    for (const char* j : kGlove) out << ',' << j;
  out << '\n';
  out.precision(17);
  for (const OperatorSample& s : samples) {
    out << s.t;
    for (int f = 0; f < kNumOperatorFingers; ++f)
      if ((fingers >> f) & 1U)
        for (int axis = 0; axis < 3; ++axis) out << ',' << s.p_D[static_cast<size_t>(f)][axis];
    if (with_glove)
      for (double q : s.glove_q) out << ',' << q;
    out << '\n';
  }
  file.commit();
}

}  // namespace telegrasp
