#include "telegrasp/util/excerpt.hpp"

#include <algorithm>

namespace telegrasp {
namespace {

void append_printable(std::string& out, unsigned char c) {
  static constexpr char kHex[] = "0123456789abcdef";
  if (c >= 0x20 && c < 0x7f) {
    out += static_cast<char>(c);
  } else {
    out.push_back('\\');
    out.push_back('x');
    out.push_back(kHex[c >> 4]);
    out.push_back(kHex[c & 0xf]);
  }
}

}  // namespace

std::string excerpt(std::string_view value, std::size_t max_chars) {
  constexpr std::string_view kCut = "...";
  max_chars = std::max(max_chars, kCut.size() + 1);
  // Escaping at most quadruples a byte, so this prefix decides whether everything fits.
  std::string out;
  const std::size_t scan = std::min(value.size(), max_chars + 1);
  for (std::size_t i = 0; i < scan; ++i) append_printable(out, static_cast<unsigned char>(value[i]));
  if (scan == value.size() && out.size() <= max_chars) return out;
  // Cut: whole pieces (never half an escape) that leave room for the mark.
  out.clear();
  for (std::size_t i = 0; i < value.size(); ++i) {
    std::string piece;
    append_printable(piece, static_cast<unsigned char>(value[i]));
    if (out.size() + piece.size() + kCut.size() > max_chars) break;
    out += piece;
  }
  out += kCut;
  return out;
}

std::string quoted(std::string_view value, std::size_t max_chars) {
  std::string out(1, '\'');
  out.append(excerpt(value, max_chars));
  out.push_back('\'');
  return out;
}

}  // namespace telegrasp
