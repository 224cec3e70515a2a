#pragma once
// The connections in a room by role, and what each role is sent when the room broadcasts: the
// hider and the spectators get `state`, the inspectors `inspect`, and all of them the messages for
// everyone (`end`, errors). A room holds its members weakly: a connection that closes leaves by
// itself, and is dropped the next time the room counts its members.
//
// A template over the connection type (WebsocketSession in the server; anything with
// send(std::shared_ptr<const std::string>) in its tests).

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "session_names.hpp"

namespace cdp::server {

template <class Connection>
class RoomMembers {
 public:
  using Message = std::shared_ptr<const std::string>;

  bool hider_connected() const { return !hider_.expired(); }
  std::shared_ptr<Connection> hider() const { return hider_.lock(); }
  bool is_hider(const std::shared_ptr<Connection>& c) const { return same(hider_, c); }
  void set_hider(const std::shared_ptr<Connection>& c) { hider_ = c; }
  // A spectator or an inspector (a hider is set_hider's).
  void add_watcher(Role role, const std::shared_ptr<Connection>& c) {
    (role == Role::Inspector ? inspectors_ : spectators_).push_back(c);
  }
  // Removes the connection from every role; true when it was the hider.
  bool remove(const std::shared_ptr<Connection>& c) {
    for (auto* list : {&spectators_, &inspectors_})
      std::erase_if(*list, [&](const auto& w) { return same(w, c); });
    if (!same(hider_, c)) return false;
    hider_.reset();
    return true;
  }

  // A step's messages: `state` to the hider and the spectators, `inspect` to the inspectors.
  void send_step(const Message& state, const Message& inspect) const {
    if (auto h = hider_.lock()) h->send(state);
    send_to(spectators_, state);
    send_to(inspectors_, inspect);
  }
  void send_inspectors(const Message& message) const { send_to(inspectors_, message); }
  void send_all(const Message& message) const {
    if (auto h = hider_.lock()) h->send(message);
    send_to(spectators_, message);
    send_to(inspectors_, message);
  }

  // The spectators and inspectors still connected; the gone are dropped.
  int spectators() { return count(spectators_); }
  int inspectors() { return count(inspectors_); }

 private:
  using Weak = std::weak_ptr<Connection>;
  static bool same(const Weak& a, const std::shared_ptr<Connection>& b) {
    return !a.owner_before(b) && !b.owner_before(a);
  }
  static void send_to(const std::vector<Weak>& list, const Message& m) {
    for (const auto& w : list)
      if (auto c = w.lock()) c->send(m);
  }
  static int count(std::vector<Weak>& list) {
    std::erase_if(list, [](const Weak& w) { return w.expired(); });
    return static_cast<int>(list.size());
  }

  Weak hider_;
  std::vector<Weak> spectators_;
  std::vector<Weak> inspectors_;
};

}  // namespace cdp::server
