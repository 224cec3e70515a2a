#pragma once
// The live link to cdp-server: a Beast WebSocket client on its own thread (MuJoCo simulate's
// split: the network thread owns the connection and the live Snapshot; the render loop never
// touches a socket). Once a frame, at its one sync point, the render loop hands over the
// requests its panels made (the hider's action, the inspector's pause / step / resume) and takes
// a copy of the latest snapshot. Nothing the render loop does can block on the network.

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "model/snapshot.hpp"
#include "net/ws_url.hpp"

namespace cdp::client {

// What the panels ask of the server: the hider's action, the inspector's pause / step / resume,
// the debugger's questions and breakpoints.
using Request =
    std::variant<session::ActionInput, session::Control, session::Question, session::Breakpoints>;

struct ConnectOptions {
  WsUrl url;
  Role role = Role::Inspector;
  std::optional<std::string>
      room;  // without one: the newest room this role can join (GET /api/rooms)
  std::optional<std::string> token;  // the inspector's
};

class Connection {
 public:
  explicit Connection(ConnectOptions options);
  ~Connection();  // closes the WebSocket (briefly waiting for the close handshake) and joins
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // The sync point: queues `requests` (and clears it), returns the latest snapshot.
  Snapshot sync(std::vector<Request>& requests);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Picks the room to join from GET /api/rooms's answer: the newest running or paused room for an
// inspector or a spectator (else the newest), the newest waiting room with a person hider for a
// hider. `why` says why none fits, or what is wrong with the answer.
struct RoomPick {
  std::optional<std::string> room;
  std::string why;
};
RoomPick pick_room(const std::string& rooms_json, Role role);

}  // namespace cdp::client
