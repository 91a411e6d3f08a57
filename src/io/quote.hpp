#pragma once
/// @file quote.hpp
/// Internal to the io module: a value quoted for an error message. Not installed.

#include <string>
#include <string_view>

namespace arplace::io::detail {

/// `s` in single quotes for a message: at most 40 characters ("..." after), control characters
/// as '?'.
inline std::string quoteForMessage(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : s[i];
  }
  if (s.size() > kMax) out += "...";
  return out + "'";
}

}  // namespace arplace::io::detail
