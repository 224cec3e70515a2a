#pragma once
// The CSV rule both exports of the session log follow (session_log.cpp's steps, study_log.cpp's
// study tables): RFC 4180, a field holding a comma, a quote or a line break is quoted, its quotes
// doubled. Internal to the session library.

#include <string>

namespace cdp::session::detail {

inline void append_csv_text(std::string& out, const std::string& v) {
  if (v.find_first_of(",\"\r\n") == std::string::npos) {
    out += v;
    return;
  }
  out += '"';
  for (const char c : v) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace cdp::session::detail
