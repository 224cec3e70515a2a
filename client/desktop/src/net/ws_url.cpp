#include "net/ws_url.hpp"

#include <cctype>

namespace cdp::client {

std::variant<WsUrl, std::string> parse_ws_url(std::string_view url) {
  const std::string shown = "\"" + std::string(url.substr(0, 200)) + "\"";
  constexpr std::string_view scheme = "ws://";
  if (url.starts_with("wss://"))
    return "the URL " + shown + " asks for wss://, which this client does not speak; use ws://";
  if (!url.starts_with(scheme))
    return "the URL " + shown + " must start with ws:// (e.g. ws://127.0.0.1:8080/ws)";
  std::string_view rest = url.substr(scheme.size());
  WsUrl u;
  const auto slash = rest.find('/');
  std::string_view authority = rest.substr(0, slash);
  if (slash != std::string_view::npos) u.target = std::string(rest.substr(slash));
  if (authority.find('@') != std::string_view::npos)
    return "the URL " + shown + " has user information, which the server does not take";
  if (authority.starts_with("[")) {
    const auto close = authority.find(']');
    if (close == std::string_view::npos)
      return "the URL " + shown + " has an unclosed [ in its host";
    u.host = std::string(authority.substr(1, close - 1));
    authority = authority.substr(close + 1);
    if (!authority.empty() && authority.front() != ':')
      return "the URL " + shown + " has something after its host that is not :PORT";
    if (!authority.empty())
      u.port = std::string(authority.substr(1));
    else
      u.port = "80";
  } else {
    const auto colon = authority.rfind(':');
    u.host = std::string(authority.substr(0, colon));
    if (colon != std::string_view::npos) u.port = std::string(authority.substr(colon + 1));
  }
  if (u.host.empty()) return "the URL " + shown + " has no host";
  for (char c : u.host) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == ':' ||
          c == '_'))
      return "the URL " + shown + " has the character '" + std::string(1, c) + "' in its host";
  }
  if (u.port.empty()) return "the URL " + shown + " has an empty port after ':'";
  long port = 0;
  for (char c : u.port) {
    if (!std::isdigit(static_cast<unsigned char>(c)))
      return "the URL " + shown + " has the port \"" + u.port + "\", which is not a number";
    port = port * 10 + (c - '0');
    if (port > 65535) break;
  }
  if (port < 1 || port > 65535)
    return "the URL " + shown + " has the port " + u.port + ", not between 1 and 65535";
  return u;
}

}  // namespace cdp::client
