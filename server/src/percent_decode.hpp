#pragma once
// A URL path's percent escapes decoded ("%2F" to '/', "%20" to ' '), or none when an escape is
// broken ("%ZZ", a '%' at the end). The HTTP routes decode whole paths with it; the study's
// decode a participant's ID only once the path is split at its slashes, since an ID may hold one.

#include <optional>
#include <string>
#include <string_view>

namespace cdp::server {

inline std::optional<std::string> percent_decode(std::string_view s) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    if (i + 2 >= s.size()) return std::nullopt;
    const int hi = hex(s[i + 1]);
    const int lo = hex(s[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return out;
}

}  // namespace cdp::server
