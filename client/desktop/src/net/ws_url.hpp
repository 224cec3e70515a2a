#pragma once
// The server's address as the user gives it: ws://HOST[:PORT][/PATH] (the port defaults to 80,
// the path to /ws). TLS (wss://) is not spoken: the lab server runs on a local network.

#include <string>
#include <string_view>
#include <variant>

namespace cdp::client {

struct WsUrl {
  std::string host;
  std::string port = "80";
  std::string target = "/ws";
  std::string text() const { return "ws://" + host + ":" + port + target; }
};

// The URL, or the text saying what is wrong with it (naming the URL).
std::variant<WsUrl, std::string> parse_ws_url(std::string_view url);

}  // namespace cdp::client
