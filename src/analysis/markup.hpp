// (private to telegrasp::analysis) Text in HTML and SVG output: escaping and the figures' spelling.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "telegrasp/util/xml_escape.hpp"

namespace telegrasp::analysis_detail {

/// s escaped for element text and attribute values (the one XML escaper, telegrasp/util).
inline std::string escape_markup(const std::string& s) { return xml_escape(s); }

/// A figure for people: %.*g; "–" for NaN, "∞" / "−∞" for infinities.
inline std::string markup_number(double v, int digits = 4) {
  if (!std::isfinite(v)) return std::isnan(v) ? "–" : (v > 0 ? "∞" : "−∞");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace telegrasp::analysis_detail
