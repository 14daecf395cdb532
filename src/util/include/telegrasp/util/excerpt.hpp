// How an error message quotes a bad value: short and printable, whatever the input held.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace telegrasp {

/// The longest excerpt an error message quotes, in characters.
inline constexpr std::size_t kMaxExcerpt = 80;

/// `value` as an error message may quote it (without surrounding quotes): printable ASCII kept, any
/// other byte (control characters, bytes of non-ASCII UTF-8, binary) written as \xHH, and cut to at most
/// max_chars characters, "..." marking a cut (the "..." counts toward max_chars).
std::string excerpt(std::string_view value, std::size_t max_chars = kMaxExcerpt);

/// excerpt() in single quotes: 'value'.
std::string quoted(std::string_view value, std::size_t max_chars = kMaxExcerpt);

}  // namespace telegrasp
