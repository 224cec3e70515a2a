#pragma once
// One open connection, counted against Limits::max_connections and against its address's
// connections (rate_limits.hpp) for as long as it lives: each HTTP session holds one and hands it
// on to the WebSocket session it upgrades to, so that the counts go down whenever a session ends,
// however it ends. Its requests draw on its address's bucket. ServerState::open_connection()
// makes them. Move-only.

#include <atomic>
#include <cstddef>
#include <memory>

#include "rate_limits.hpp"

namespace cdp::server {

class ConnectionSlot {
 public:
  ConnectionSlot(ConnectionSlot&& other) noexcept = default;
  ConnectionSlot& operator=(ConnectionSlot&& other) noexcept {
    if (this != &other) {
      release();
      count_ = std::move(other.count_);
      address_ = std::move(other.address_);
    }
    return *this;
  }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  ~ConnectionSlot() { release(); }

  // May this connection make one more request (an HTTP request, a WebSocket message) now, as
  // its address's bucket goes?
  bool take_request(RateClock::time_point now = RateClock::now()) { return address_.take(now); }

 private:
  friend class ServerState;
  ConnectionSlot(std::shared_ptr<std::atomic<std::size_t>> count, AddressBook::Slot address)
      : count_(std::move(count)), address_(std::move(address)) {}
  void release() {
    if (count_) count_->fetch_sub(1);
    count_.reset();
  }
  // Shared with the state, so that a slot may outlive it (a session freed late) without harm.
  std::shared_ptr<std::atomic<std::size_t>> count_;
  AddressBook::Slot address_;
};

}  // namespace cdp::server
