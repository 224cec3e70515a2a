#pragma once
// Lists of names as text, for messages and labels.

#include <string>
#include <string_view>
#include <vector>

namespace cdp {

// The items with `sep` between them: join({"a", "b"}, ", ") is "a, b"; "" for none.
inline std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

}  // namespace cdp
