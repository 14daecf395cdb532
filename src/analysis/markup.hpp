// (private to telegrasp::analysis) Text in HTML and SVG output: escaping and the figures' spelling.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace telegrasp::analysis_detail {

/// s with & < > " escaped for element text and attribute values.
inline std::string escape_markup(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

/// A figure for people: %.*g; "–" for NaN, "∞" / "−∞" for infinities.
inline std::string markup_number(double v, int digits = 4) {
  if (!std::isfinite(v)) return std::isnan(v) ? "–" : (v > 0 ? "∞" : "−∞");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace telegrasp::analysis_detail
